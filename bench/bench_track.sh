#!/bin/sh
# What following the complex modes costs (issue 13: at most 20 % of a case): the default corner's
# full analysis (static contact, real modes to 16 kHz, CEA at six mu) with the modes tracked
# (identities along mu from the complex eigenvectors, shapes at 1000 nodes for MAC across cases,
# modes_shapes.bin written), the parts' energies and the eigenvalue sensitivities (cea.sensitivities:
# the left eigenvectors, the basis' change, every parameter's slope), then the same without the
# sensitivities, against the same analysis with cea.track_modes and cea.sensitivities false
# (eigenvalues alone), in the same run. Prints the times, the ratios and the shapes file's size.
# Usage: sh bench/bench_track.sh [coarse|medium|fine]   (from the repository root; default medium)
set -eu
level=${1:-medium}
mesh=data/meshes/corner_$level.inp
[ -f "build/meshes/corner_$level.inp" ] || make "build/meshes/corner_$level.inp" >/dev/null
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() { # name, extra settings
    name=$1
    shift
    /usr/bin/time -f "%e %M" -o "$dir/t_$name" build/squeal cea vehicle_configs/corner_compact_ehps.yaml \
        --set "mesh.inp=../$mesh" --set output.vtu_modes=0 "$@" --out "$dir/$name" --quiet > /dev/null 2>&1
}
run on
run nosens --set cea.sensitivities=false
run off --set cea.track_modes=false --set cea.sensitivities=false
read -r ton mon < "$dir/t_on"
read -r tns mns < "$dir/t_nosens"
read -r toff moff < "$dir/t_off"
size=$(wc -c < "$dir/on/modes_shapes.bin")
echo "corner ($level): tracked with sensitivities $ton s / $mon kB, without $tns s / $mns kB, eigenvalues alone $toff s / $moff kB"
awk -v a="$ton" -v n="$tns" -v b="$toff" -v s="$size" 'BEGIN { printf "tracking, energies and sensitivities cost x%.3f of the untracked case (%+.1f %%; without the sensitivities x%.3f); modes_shapes.bin %.1f MB\n", a / b, 100 * (a / b - 1), n / b, s / 1e6 }'
