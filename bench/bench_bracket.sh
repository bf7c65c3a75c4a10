#!/bin/sh
# Issue 16's modal engine: an L-bracket of C3D10 (build/meshgen, about 138,000 DOF), clamped on
# its x = 0 face, N modes: squeal's block Lanczos (the default), squeal's ARPACK path and CalculiX
# (ccx: SPOOLES + ARPACK) on the same mesh, supports and mode count, in one run. Prints each
# one's wall time and peak memory, the ratios against CalculiX, the worst frequency difference
# of the block solve from squeal's ARPACK solve (tolerance machine precision: the reference) and
# from CalculiX's, and the worst residual ||K x - w^2 M x|| / ||K x||.
# Usage: sh bench/bench_bracket.sh [MODES ...]   (from the repository root; default 50 200)
#   BRACKET="n0 n1 n2" sets the grid (28 12 28: 138,090 DOF).
set -eu
[ $# -gt 0 ] || set -- 50 200
grid=${BRACKET:-28 12 28}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# 0.3 x 0.1 x 0.3 m steel L (the corner x >= 0.1, z >= 0.1 cut away), clamped at x = 0
# shellcheck disable=SC2086
build/meshgen C3D10 bracket $grid 0.3 0.1 0.3 2.1e11 0.3 7850 > "$dir/mesh.inp"
for modes in "$@"; do
    for method in block arpack; do
        cat > "$dir/$method.yaml" <<YAML
mesh: {inp: mesh.inp}
modes: {count: $modes, count_check: false, method: $method}
output: {vtu: false}
boundary:
  - {nset: NX0, dofs: [1, 3]}
YAML
        /usr/bin/time -f "%e %M" -o "$dir/t_$method" build/squeal modes "$dir/$method.yaml" --quiet --json > "$dir/$method.json"
    done
    printf '*INCLUDE, INPUT=mesh.inp\n*BOUNDARY\nNX0, 1, 3\n*STEP\n*FREQUENCY\n%s\n*END STEP\n' "$modes" > "$dir/ccx.inp"
    (cd "$dir" && OMP_NUM_THREADS=2 /usr/bin/time -f "%e %M" -o t_ccx ccx -i ccx > ccx.log 2>&1)
    awk '/E I G E N V A L U E   O U T P U T/{f=1;next} /P A R T I C I P/{f=0} f&&NF==5&&$1+0>0{print $4}' "$dir/ccx.dat" > "$dir/ccx.txt"
    python3 - "$dir" "$modes" <<'PY'
import json, os, sys
d, modes = sys.argv[1], int(sys.argv[2])
def t(name):
    s, m = open(os.path.join(d, "t_" + name)).read().split()
    return float(s), float(m) / 1024
blk, arp = (json.load(open(os.path.join(d, k + ".json"))) for k in ("block", "arpack"))
fb = [m["freq_hz"] for m in blk["modes"]]
fa = [m["freq_hz"] for m in arp["modes"]]
fc = [float(x) for x in open(os.path.join(d, "ccx.txt")).read().split()][:modes]
(tb, mb), (ta, ma), (tc, mc) = t("block"), t("arpack"), t("ccx")
n = min(len(fb), len(fa))
print("modal extraction, %d DOF (C3D10 L-bracket, clamped), %d modes; block found %d, ARPACK %d, CalculiX %d"
      % (blk["dof"], modes, len(fb), len(fa), len(fc)))
print("  squeal block Lanczos: %7.1f s, peak %6.0f MB" % (tb, mb))
print("  squeal ARPACK:        %7.1f s, peak %6.0f MB" % (ta, ma))
print("  CalculiX:             %7.1f s, peak %6.0f MB" % (tc, mc))
print("  time ratio block/CalculiX = %.3f (goal <= 0.1), memory ratio = %.2f (goal <= 0.5); block/ARPACK time %.3f"
      % (tb / tc, mb / mc, tb / ta))
print("  block against ARPACK: worst frequency %.2e relative; against CalculiX %.2e; worst residual %.2e (goal < 1e-8)"
      % (max(abs(a - b) / a for a, b in zip(fa[:n], fb[:n])),
         max(abs(a - b) / a for a, b in zip(fc, fb)), max(m["residual"] for m in blk["modes"])))
PY
done
