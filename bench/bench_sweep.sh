#!/bin/sh
# A steering sweep's cases from the basis case (pipeline.reuse, the default) against each case
# solved from scratch (pipeline.reuse=false), the same cases of the same config in the same run:
# per case the wall-clock seconds of every stage (cases/NAME/timing.csv) and the ratio, and every
# unstable mode of the reused run matched to the scratch run's (frequency 0.1 %, real part 1 % or
# 1 1/s: the accuracy rule of vehicle_configs/README.md).
# Usage: sh bench/bench_sweep.sh [CONFIG [LEVEL [CASE ...]]]   (from the repository root)
#   CONFIG  vehicle config (vehicle_configs/compact_ehps.yaml); LEVEL the generated corner's
#   pipeline.corner_level (medium); CASEs the cases (straight right_480 right_480_measured; "all":
#   the config's eight).
set -eu
config=${1:-vehicle_configs/compact_ehps.yaml}
level=${2:-medium}
[ $# -gt 2 ] && shift 2 || set --
[ $# -gt 0 ] || set -- straight right_480 right_480_measured
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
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
    started = tr["started from"]
    print("  %-20s scratch %7.1f s, reuse %7.1f s: x%.3f  (from %s; modes: %s)" % (c, s, r, r / s, started, tr["real modes"]))
    print("  %-20s " % "" + ", ".join("%s %.1f/%.1f" % (k, float(tr[k]), float(ts[k])) for k in stages))
    if started != "(scratch)":
        sum_r += r; sum_s += s
    a = json.load(open(os.path.join(d, "reuse", "cases", c, "case.json")))
    b = json.load(open(os.path.join(d, "scratch", "cases", c, "case.json")))
    for ma, mb in zip(a["cea"], b["cea"]):
        if len(ma["unstable"]) != len(mb["unstable"]):
            bad += 1
            print("  %s mu %g: %d unstable modes, %d from scratch" % (c, mb["mu"], len(ma["unstable"]), len(mb["unstable"])))
        for m in mb["unstable"]:
            near = min(ma["unstable"], key=lambda x: abs(x["freq_hz"] - m["freq_hz"]), default=None)
            if near is None:
                continue
            df = abs(near["freq_hz"] - m["freq_hz"]) / m["freq_hz"]
            dr = abs(near["real_per_s"] - m["real_per_s"])
            worst_f = max(worst_f, df)
            worst_r = max(worst_r, min(dr, dr / abs(m["real_per_s"])))
            if df > 1e-3 or (dr > 1 and dr > 0.01 * abs(m["real_per_s"])):
                bad += 1
print("  cases from the basis: %.1f s against %.1f s from scratch: time ratio = %.3f (goal <= 0.2)" %
      (sum_r, sum_s, sum_r / sum_s if sum_s else float("nan")))
print("  unstable modes: worst frequency %.2g relative, worst real part %.2g (min of 1/s and relative); %d outside the rule" %
      (worst_f, worst_r, bad))
PY
awk -v a="$(cat "$dir/t_reuse")" -v b="$(cat "$dir/t_scratch")" \
    'BEGIN{printf "  whole run (the basis case too, meshing, report): %.1f s against %.1f s: ratio %.3f\n", a, b, a/b}'
