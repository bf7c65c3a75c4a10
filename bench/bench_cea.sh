#!/bin/sh
# Friction CEA on the disc-pad benchmark mesh: squeal against CalculiX (ccx) in the same run, on
# the same .inp, at the same effective friction. CalculiX procedure (DESIGN.md 5.7): static step
# with the brake pressure; a second static step that turns the hub by theta so every contact point
# slips (first increment 1/16: a full one does not converge); a perturbation *FREQUENCY after
# *CHANGE FRICTION to 0.95 mu. The stick slope must be repeated on the *CHANGE FRICTION card:
# without it ccx falls back to 5.75e10 Pa/m and points linearise as sticking.
# Both codes on the same contact law and linearisation (test fe_cea/disc_pad_unstable_pairs_...):
#  - linear pressure-overclosure 1e13 Pa/m with TENSION (default 1 Pa) at large clearance: ccx's
#    default, E/70000 of the first material (1.6 MPa), keeps open edge nodes in tension with up to
#    half the penalty stiffness; squeal's contact is sharp;
#  - at a slipping point ccx's return-mapped Coulomb law keeps mu_pert/mu x its stick slope across
#    the slip direction (springstiff_n2f.f): squeal runs with contact.lateral_stiffness_Pa_per_m =
#    0.95 slope and with the static sliding friction mu (contact.friction_coefficient);
#  - ccx's slip direction is that of the total tangential displacement, which includes the ~20 um
#    of shear the disc's bending under the clamp leaves on the pad before the slide: a 0.1 mm slide
#    (theta 1e-3) tilts the friction ~14 degrees off the rotation direction, a 1 mm slide (1e-2,
#    the default) ~1 degree.
# Prints the unstable modes of both, the time ratio and peak memory.
# Usage: sh bench/bench_cea.sh [mu] [modes] [hub rotation, rad] [stick slope, Pa/m] [contact type]
# (from the repository root; contact type NODE TO SURFACE (squeal's, default) or SURFACE TO
# SURFACE); MESH=path for another mesh with the benchmark's names (build/meshgen disc_pad C3D8 ...),
# TENSION=Pa, KEEP=1 keeps the work directory.
set -eu
mu=${1:-0.5}
modes=${2:-40}
theta=${3:-1e-2}
slope=${4:-1.0e10}
ctype=${5:-NODE TO SURFACE}
tension=${TENSION:-1.0}
mesh=${MESH:-data/meshes/disc_pad_coarse.inp}
case "$mesh" in /*) absmesh=$mesh ;; *) absmesh=$PWD/$mesh ;; esac
dir=$(mktemp -d)
[ -n "${KEEP:-}" ] && echo "keeping $dir" || trap 'rm -rf "$dir"' EXIT
cp "$mesh" "$dir/mesh.inp"
mueff=$(awk -v m="$mu" 'BEGIN{printf "%.6g", 0.95 * m}')
ktlat=$(awk -v s="$slope" 'BEGIN{printf "%.6g", 0.95 * s}')
# hub rotation by theta about z: u = theta (-y, x, 0) on the NHUB nodes
awk -v th="$theta" '
    /^\*/ { insec = 0 }
    /^\*NODE/ { nodes = 1; next }
    /^\*/ { nodes = 0 }
    nodes && NF { gsub(/,/, " "); x[$1] = $2; y[$1] = $3 }
    /^\*NSET, NSET=NHUB/ { insec = 1; next }
    insec { n = split($0, a, ","); for (i = 1; i <= n; i++) if (a[i] ~ /[0-9]/) hub[a[i] + 0] = 1 }
    END { for (k in hub) printf "%d, 1, 1, %.10e\n%d, 2, 2, %.10e\n%d, 3, 3, 0.\n", k, -th * y[k], k, th * x[k], k }
' "$mesh" | sort -n > "$dir/slide.txt"
{
    printf '*INCLUDE, INPUT=mesh.inp\n*SURFACE INTERACTION, NAME=SI\n*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n1.0e13, %s\n' "$tension"
    printf '*FRICTION\n%s, %s\n*CONTACT PAIR, INTERACTION=SI, TYPE=%s\nSPAD, SDISC\n' "$mu" "$slope" "$ctype"
    printf '*BOUNDARY\nNHUB, 1, 3\nNPADTOP, 1, 2\n'
    printf '*STEP, NLGEOM=NO\n*STATIC\n*DSLOAD\nSPADTOP, P, 1.0e6\n*END STEP\n'
    printf '*STEP, NLGEOM=NO\n*STATIC\n0.0625, 1.\n*BOUNDARY\n'
    cat "$dir/slide.txt"
    printf '*END STEP\n*STEP, PERTURBATION\n*CHANGE FRICTION, INTERACTION=SI\n*FRICTION\n%s, %s\n' "$mueff" "$slope"
    printf '*FREQUENCY\n%s\n*END STEP\n' "$modes"
} > "$dir/ccx.inp"
/usr/bin/time -f "%e %M" -o "$dir/t_ours" build/squeal cea vehicle_configs/benchmarks/disc_pad.yaml \
    --set mesh.inp="$absmesh" --set "cea.mu=[$mueff]" --set cea.modes="$modes" --set cea.f_max_hz=1e6 \
    --set output.vtu_modes=0 --set contact.friction_coefficient="$mu" --set contact.lateral_stiffness_Pa_per_m="$ktlat" \
    --json > "$dir/ours.json" 2>/dev/null
(cd "$dir" && OMP_NUM_THREADS=2 /usr/bin/time -f "%e %M" -o t_ccx ccx -i ccx > ccx.log 2>&1)
read -r ts ms < "$dir/t_ours"
read -r tc mc < "$dir/t_ccx"
dof=$(grep -m1 '"dof"' "$dir/ours.json" | tr -dc '0-9')
echo "disc-pad friction CEA, mu_eff = $mueff, $modes real modes, hub turned $theta rad; squeal $dof DOF"
echo "  CalculiX unstable (Hz, growth 1/s):"
awk '/E I G E N V A L U E   O U T P U T/{f=1;next} /P A R T I C/{f=0} f&&NF==4&&$4+0<0{printf "    %.1f  %.1f\n", $3, -$4}' "$dir/ccx.dat"
echo "  squeal unstable (Hz, growth 1/s):"
awk -F': *' '/"freq_hz"/{f=$2+0} /"real_per_s"/{r=$2+0} /"unstable": true/{printf "    %.1f  %.1f\n", f, r}' "$dir/ours.json"
echo "  squeal:   ${ts} s, peak ${ms} KB"
echo "  CalculiX: ${tc} s, peak ${mc} KB"
awk -v a="$ts" -v b="$tc" -v c="$ms" -v d="$mc" 'BEGIN{printf "  time ratio squeal/CalculiX = %.3f (goal <= 0.1), memory ratio = %.2f\n", a/b, c/d}'
