#!/bin/sh
# Brake moan on the corner *on its suspension* with its road wheel (issue 14, the fourth done-when):
# `squeal run` of the default vehicle (vehicle_configs/compact_ehps.yaml) with one straight braking
# case at creep speed, the FE corner from vehicle_configs/moan_compact_ehps.yaml (medium corner,
# rim A or B, the tyre on the road, modes to 2.5 kHz, the stability map over seed 002's Table 1)
# and pipeline.suspension: coupled (the connections held by the MBD's links at the case's
# equilibrium instead of at its displacements). Timed whole, MBD, knuckle condensation and corner
# meshing included, against the same run without the map; the goal: under 10 minutes. Prints the run's summary, the moan band's
# stability-map line and the band's real modes by part.
# Usage: sh bench/bench_moan_coupled.sh [a|b] (from the repository root; KEEP=1 keeps build/bench_moan_coupled)
set -eu
rim=${1:-a}
make -s build/squeal build/meshes/rim_a_medium.inp build/meshes/rim_b_medium.inp >/dev/null
out=build/bench_moan_coupled/rim_$rim
rm -rf "$out" && mkdir -p "$(dirname "$out")"
# the run with the map, then its peer without (corner.map.enabled=false) in the same session
for map in true false; do
    o=$out; [ $map = true ] || o=${out}_nomap
    /usr/bin/time -f "%e %M" -o "$o.time" build/squeal run vehicle_configs/compact_ehps.yaml \
        --set pipeline.corner_config=moan_compact_ehps.yaml --set pipeline.suspension=coupled \
        --set pipeline.attribution=false --set corner.wheel.rim=../data/meshes/rim_${rim}_medium.inp \
        --set corner.map.enabled=$map \
        --set 'cases=[{name: moan, speed_kmh: 0.2, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: 0}]' \
        --set transient.case=moan --out "$o" > "$o.txt" 2> "$o.err"
done
read t m < "$out.time"
read tp mp < "${out}_nomap.time"
cat "$out.txt"
awk -v t="$t" -v m="$m" -v p="$tp" -v r="$rim" 'BEGIN { printf "rim %s, coupled: %.1f s with the map (%s 10 min), peak %.0f MB; without %.1f s; ratio %.2f\n", r, t, t < 600 ? "under" : "OVER", m / 1024, p, t / p }'
python3 - "$out/cases/moan/cea.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
b = d.get("stability_map_band", {})
print(f"band {b.get('low_hz')}-{b.get('high_hz')} Hz: {b.get('unstable')} of {b.get('modes')} map points unstable; strongest {b.get('strongest')}")
for m in d.get("band_modes", {}).get("modes", []):
    top = sorted(((v, n) for n, v in m["kinetic"].items()), reverse=True)[:3]
    print(f"  {m['freq_hz']:7.1f} Hz  {m['class']:34s} " + ", ".join(f"{n} {v:.2f}" for v, n in top))
PY
[ -n "${KEEP:-}" ] || rm -rf "$(dirname "$out")"
