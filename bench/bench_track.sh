#!/bin/sh
# What following the complex modes costs (issue 13: at most 20 % of a case): the default corner's
# full analysis (static contact, real modes to 16 kHz, CEA at six mu) with the modes tracked
# (identities along mu from the complex eigenvectors, shapes at 1000 nodes for MAC across cases,
# modes_shapes.bin written) against the same analysis with cea.track_modes false (eigenvalues
# alone), in the same run. Prints both times, the ratio and the shapes file's size.
# Usage: sh bench/bench_track.sh [coarse|medium|fine]   (from the repository root; default medium)
set -eu
level=${1:-medium}
mesh=data/meshes/corner_$level.inp
[ -f "build/meshes/corner_$level.inp" ] || make "build/meshes/corner_$level.inp" >/dev/null
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/time -f "%e %M" -o "$dir/t_on" build/squeal cea vehicle_configs/corner_compact_ehps.yaml \
    --set "mesh.inp=../$mesh" --set output.vtu_modes=0 --out "$dir/on" --quiet > /dev/null 2>&1
/usr/bin/time -f "%e %M" -o "$dir/t_off" build/squeal cea vehicle_configs/corner_compact_ehps.yaml \
    --set "mesh.inp=../$mesh" --set output.vtu_modes=0 --set cea.track_modes=false --out "$dir/off" --quiet \
    > /dev/null 2>&1
read -r ton mon < "$dir/t_on"
read -r toff moff < "$dir/t_off"
size=$(wc -c < "$dir/on/modes_shapes.bin")
echo "corner ($level): tracked $ton s / $mon kB, eigenvalues alone $toff s / $moff kB"
awk -v a="$ton" -v b="$toff" -v s="$size" 'BEGIN { printf "tracking costs x%.3f of the untracked case (%+.1f %%); modes_shapes.bin %.1f MB\n", a / b, 100 * (a / b - 1), s / 1e6 }'
