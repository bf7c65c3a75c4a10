#!/bin/sh
# A steering sweep's cases from the basis case (pipeline.reuse, the default) against each case
# solved from scratch (pipeline.reuse=false), the same cases of the same config in the same run:
# per case the wall-clock seconds of every stage (cases/NAME/timing.csv) and the ratio, and every
# unstable mode of the reused run matched to the scratch run's (frequency 0.1 %, real part 1 % or
# 1 1/s: the accuracy rule of vehicle_configs/README.md).
# Usage: sh bench/bench_sweep.sh [CONFIG [LEVEL [CASE ...]]]   (from the repository root)
#   CONFIG  vehicle config (vehicle_configs/compact_ehps.yaml); LEVEL the generated corner's
#   pipeline.corner_level (medium); CASEs the cases (straight right_480 right_480_measured; "all":
#   the config's eight). BENCH_KEEP=1 keeps the two runs' directories.
set -eu
config=${1:-vehicle_configs/compact_ehps.yaml}
level=${2:-medium}
[ $# -gt 2 ] && shift 2 || set --
[ $# -gt 0 ] || set -- straight right_480 right_480_measured
dir=$(mktemp -d)
echo "bench_sweep: runs in $dir (kept if this script fails)" >&2
cases=""
if [ "$1" != all ]; then for c in "$@"; do cases="$cases --case $c"; done; fi
for mode in scratch reuse; do
    reuse=true; [ $mode = scratch ] && reuse=false
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e" -o "$dir/t_$mode" build/squeal run "$config" --quiet --out "$dir/$mode" \
        --set pipeline.corner_level=$level --set pipeline.reuse=$reuse $cases > /dev/null
done
python3 - "$dir" "$config" "$level" <<'PY'
import csv, json, os, sys
d, config, level = sys.argv[1:4]
def timing(mode, case):
    rows = list(csv.reader(open(os.path.join(d, mode, "cases", case, "timing.csv"))))[1:]
    return {r[0]: r[1] for r in rows}
cases = sorted(os.listdir(os.path.join(d, "reuse", "cases")))
print("steering sweep, %s, corner %s: each case from the basis case against from scratch, same run" % (config, level))
stages = ["vehicle and MBD", "static contact", "real modes", "complex modes", "sensitivities and shapes", "attribution", "files"]
sum_r = sum_s = 0.0
worst_f = worst_r = 0.0
bad = 0
for c in cases:
    ts, tr = timing("scratch", c), timing("reuse", c)
    s = sum(float(ts[k]) for k in stages); r = sum(float(tr[k]) for k in stages)
    sol = json.load(open(os.path.join(d, "reuse", "cases", c, "case.json")))["solution"]
    started = sol["started_from"] or "(scratch)"
    print("  %-20s scratch %7.1f s, reuse %7.1f s: x%.3f  (from %s; modes: %s)" % (c, s, r, r / s, started, sol["real_modes_method"]))
    print("  %-20s " % "" + ", ".join("%s %.1f/%.1f" % (k, float(tr[k]), float(ts[k])) for k in stages))
    if started != "(scratch)":
        sum_r += r; sum_s += s
    def modes(mode):  # every complex mode per mu: (freq, real, unstable)
        out = {}
        for row in csv.DictReader(open(os.path.join(d, mode, "cases", c, "cea_modes.csv"))):
            f = float(row["freq_hz"])
            if f > 0:
                out.setdefault(row["mu"], []).append((f, float(row["real_per_s"]), row["unstable"] == "1"))
        return out
    ma, mb = modes("reuse"), modes("scratch")
    for mu in mb:
        # every mode unstable in either run, against the other run's nearest mode (stable or not)
        for one, other, tag in ((mb[mu], ma.get(mu, []), "scratch"), (ma.get(mu, []), mb[mu], "reuse")):
            for f, r, un in one:
                if not un or not other:
                    continue
                g, q, _ = min(other, key=lambda x: abs(x[0] - f))
                df = abs(g - f) / f
                dr = abs(q - r)
                worst_f = max(worst_f, df)
                worst_r = max(worst_r, min(dr, dr / abs(r)))
                if df > 1e-3 or (dr > 1 and dr > 0.01 * abs(r)):
                    bad += 1
                    print("  %s mu %s: unstable in the %s run at %.2f Hz, %.4g 1/s; the other's nearest %.2f Hz, %.4g 1/s"
                          % (c, mu, tag, f, r, g, q))
print("  cases from the basis: %.1f s against %.1f s from scratch: time ratio = %.3f (goal <= 0.2)" %
      (sum_r, sum_s, sum_r / sum_s if sum_s else float("nan")))
print("  every mode unstable in either run against the other's nearest: worst frequency %.2g relative, worst real part "
      "%.2g (1/s or relative, the smaller); %d outside the rule" % (worst_f, worst_r, bad))
PY
awk -v a="$(cat "$dir/t_reuse")" -v b="$(cat "$dir/t_scratch")" \
    'BEGIN{printf "  whole run (the basis case too, meshing, report): %.1f s against %.1f s: ratio %.3f\n", a, b, a/b}'
[ -n "${BENCH_KEEP:-}" ] || rm -rf "$dir"
