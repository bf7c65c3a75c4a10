#!/bin/sh
# Modal extraction on one >= 50,000-DOF mesh: squeal against CalculiX (ccx) in the same run,
# the same mesh, boundary conditions and number of modes. Prints the time ratio and peak memory.
# Usage: sh bench/bench_modes.sh [modes]   (run from the repository root; `make bench` does)
set -eu
modes=${1:-30}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# annular brake disc r 70-140 mm, 12 mm thick, grey iron, C3D10, clamped at the hub
build/meshgen C3D10 annulus 7 96 3 0.07 0.14 0.012 1.15e11 0.26 7200 > "$dir/mesh.inp"
cat > "$dir/study.yaml" <<YAML
mesh: {inp: mesh.inp}
modes: {count: $modes, count_check: false}   # the extraction alone, as CalculiX does it (the count: README)
output: {vtu: false}
boundary:
  - {nset: NINNER, dofs: [1, 3]}
YAML
printf '*INCLUDE, INPUT=mesh.inp\n*BOUNDARY\nNINNER, 1, 3\n*STEP\n*FREQUENCY\n%s\n*END STEP\n' "$modes" > "$dir/ccx.inp"
/usr/bin/time -f "%e %M" -o "$dir/t_ours" build/squeal modes "$dir/study.yaml" --quiet --json > "$dir/ours.json"
(cd "$dir" && OMP_NUM_THREADS=2 /usr/bin/time -f "%e %M" -o t_ccx ccx -i ccx > ccx.log 2>&1)
dof=$(grep '"dof"' "$dir/ours.json" | tr -dc '0-9')
read -r ts ms < "$dir/t_ours"
read -r tc mc < "$dir/t_ccx"
f_ours=$(grep '"freq_hz"' "$dir/ours.json" | tail -1 | tr -dc '0-9.')
f_ccx=$(awk '/E I G E N V A L U E   O U T P U T/{f=1;next} f&&NF==5&&$1+0>0{x=$4} END{print x}' "$dir/ccx.dat")
echo "modal extraction, $dof DOF (C3D10 disc), $modes modes; last mode: squeal $f_ours Hz, CalculiX $f_ccx Hz"
echo "  squeal:   ${ts} s, peak ${ms} KB"
echo "  CalculiX: ${tc} s, peak ${mc} KB"
awk -v a="$ts" -v b="$tc" -v c="$ms" -v d="$mc" 'BEGIN{printf "  time ratio squeal/CalculiX = %.2f (goal <= 0.5), memory ratio = %.2f\n", a/b, c/d}'
