#!/bin/sh
# The medium corner's full case (static contact with the hub unit's Newton, 200 real modes to
# 16 kHz, CEA at six mu, sensitivities, mode tracking: `squeal cea` on the corner config as it
# stands) by this tree's build/squeal against an earlier revision's, built in a temporary worktree,
# in the same run: the ratio is what the revisions between them bought on a whole case. The earlier
# one runs with cea.modes_method=arpack unless OLD_METHOD says otherwise (the path of the issue
# that asked for a 3x faster case: ARPACK on the initial-stiffness contact iteration).
# Prints each run's seconds, peak memory, its static contact iterations and factorisations, and
# the largest differences of the pads' Sq and of the unstable modes' frequencies and real parts.
# Usage: sh bench/bench_case.sh [REV] [coarse|medium]   (from the repository root; REV default
# 79caa81, the last commit before the secant contact iteration; default medium)
set -eu
rev=${1:-79caa81}
level=${2:-medium}
old_method=${OLD_METHOD:-arpack}
[ -f "build/meshes/corner_$level.inp" ] || make "build/meshes/corner_$level.inp" >/dev/null
[ -x build/squeal ] || make build/squeal >/dev/null
dir=$(mktemp -d)
trap 'git worktree remove --force "$dir/old" >/dev/null 2>&1 || true; rm -rf "$dir"' EXIT
git worktree add --detach "$dir/old" "$rev" >/dev/null 2>&1
(cd "$dir/old" && make -j2 build/squeal >/dev/null 2>&1)
run() { # binary, out, extra --set
    bin=$1; out=$2; shift 2
    /usr/bin/time -f "%e %M" -o "$out.t" "$bin" cea vehicle_configs/corner_compact_ehps.yaml \
        --set "mesh.inp=../data/meshes/corner_$level.inp" --set output.vtu_modes=0 "$@" --out "$out" \
        > /dev/null 2> "$out.log"
}
run build/squeal "$dir/new"
run "$dir/old/build/squeal" "$dir/old_run" --set "cea.modes_method=$old_method"
read -r tn mn < "$dir/new.t"
read -r to mo < "$dir/old_run.t"
python3 - "$dir/new/cea.json" "$dir/old_run/cea.json" "$tn" "$mn" "$to" "$mo" "$rev" "$old_method" <<'EOT'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
tn, mn, to, mo = map(float, sys.argv[3:7])
rev, meth = sys.argv[7:9]
print("corner case: %d DOF, %d real modes" % (a["dof"], len(a["real_modes_hz"])))
print("  this tree  : %7.1f s  %6.0f MB  contact %d iterations, %d factorisations (last solve)"
      % (tn, mn / 1024, a["contact_iterations"], a["contact_factorisations"]))
print("  %-10s : %7.1f s  %6.0f MB  contact %d iterations, %d factorisations (last solve), modes %s"
      % (rev, to, mo / 1024, b["contact_iterations"], b["contact_factorisations"], meth))
print("  time ratio this / %s: %.3f (%.2fx faster)" % (rev, tn / to, to / tn))
dsq = max(abs(p["sq_Pa"] - q["sq_Pa"]) / q["sq_Pa"] for p, q in zip(a["pads"], b["pads"]))
print("  pads' Sq: largest relative difference %.2g" % dsq)
def unstable(r):
    out = []
    for m in r["cea"]:
        for e in m.get("modes", []):
            if e.get("unstable"):
                out.append((m["mu"], e["freq_hz"], e["real_per_s"]))
    return out
ua, ub = unstable(a), unstable(b)
print("  unstable (mode, mu) pairs: %d / %d" % (len(ua), len(ub)))
wf = wr = 0.0
for mu, f, re in ub:
    c = [x for x in ua if x[0] == mu]
    if not c:
        continue
    g = min(c, key=lambda x: abs(x[1] - f))
    wf = max(wf, abs(g[1] - f) / f)
    wr = max(wr, abs(g[2] - re) / max(abs(re), 1.0))
print("  nearest unstable mode: frequency within %.2g relative, real part within %.2g (of max(|re|, 1 1/s))" % (wf, wr))
EOT
