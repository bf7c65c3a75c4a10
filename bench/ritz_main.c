/* ritz_main.c: the real modes of a sweep's next case by subspace iteration from the previous
 * case's modes (fe_modes_ritz) against a fresh shift-invert Lanczos (fe_modes_solve) on the same
 * pressed corner, in the same run: the default corner study at brake pressure 1.0 MPa gives the
 * earlier modes, the case is the corner at P MPa (the interface's stiffness and the closed set
 * move with it). Prints both times, their ratio, the steps, whether the Sturm count accepted it,
 * and the worst frequency difference and residual.
 * Usage: build/bench_ritz MESH.inp [MODES [P_MPa [TOL]]]   (from the repository root; MESH relative
 * to vehicle_configs/, e.g. ../data/meshes/corner_coarse.inp) */
#include "fe/fe.h"
#include "fe/fe_study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int load_run(const char *mesh, const char *modes, const char *pressure, fe_cea_study *s, fe_cea_run *r)
{
    char m[1200], n[64], p[64], msg[1024];
    const char *sets[7];
    sq_error e;
    snprintf(m, sizeof m, "mesh.inp=%s", mesh);
    snprintf(n, sizeof n, "cea.modes=%s", modes);
    snprintf(p, sizeof p, "brake.pressure_MPa=%s", pressure);
    sets[0] = m;
    sets[1] = n;
    sets[2] = p;
    sets[3] = "cea.mu=[0.3]";
    sets[4] = "cea.sensitivities=false";
    sets[5] = "cea.track_modes=false";
    sets[6] = "output.vtu_modes=0";
    sq_error_clear(&e);
    if (fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 7, s, &e) != SQ_OK ||
        fe_cea_study_run(s, r, NULL, &e) < 0) {
        fprintf(stderr, "bench_ritz: %s\n", sq_error_format(&e, msg, sizeof msg));
        return 1;
    }
    return 0;
}

static void stamp(void *ctx, const char *stage, double fraction)
{
    if (fraction == 0 || fraction >= 1) fprintf(stderr, "%8.2f s  %s%s\n", sq_seconds() - *(double *)ctx, stage,
                                                 fraction >= 1 ? " (done)" : "");
}

int main(int argc, char **argv)
{
    static double start;
    sq_progress pg = {stamp, &start};
    static fe_cea_study sa, sb;
    static fe_cea_run ra, rb;
    fe_modes lz, rz;
    sq_error e;
    const char *modes = argc > 2 ? argv[2] : "170", *pressure = argc > 3 ? argv[3] : "1.5";
    double tol = argc > 4 ? atof(argv[4]) : 1e-4, t0, tl, tr, wf = 0, wr = 0;
    int acc, i;
    start = sq_seconds();
    if (argc < 2) {
        fprintf(stderr, "usage: bench_ritz MESH.inp [MODES [P_MPa [TOL]]]\n");
        return 1;
    }
    if (load_run(argv[1], modes, "1.0", &sa, &ra) || load_run(argv[1], modes, pressure, &sb, &rb)) return 1;
    sq_error_clear(&e);
    t0 = sq_seconds();
    if (fe_modes_solve(&rb.contact.sys, &sb.modes, &lz, &pg, &e) < 0) return 1;
    tl = sq_seconds() - t0;
    t0 = sq_seconds();
    if (fe_modes_ritz(&rb.contact.sys, &sb.modes, &ra.modes, tol, &rz, &acc, NULL, NULL, &pg, &e) != SQ_OK) return 1;
    tr = sq_seconds() - t0;
    for (i = 0; i < rz.n && i < lz.n; i++) {
        wf = fmax(wf, fabs(rz.freq_hz[i] - lz.freq_hz[i]) / lz.freq_hz[i]);
        wr = fmax(wr, rz.residual[i]);
    }
    printf("corner %s, %lld DOF, %s modes, case at %s MPa from 1.0 MPa: Lanczos %.2f s (%d modes), subspace iteration "
           "%.2f s (%d modes, %d steps, %s; Sturm %ld of %ld): x%.3f; worst frequency %.2g relative, residual %.2g\n",
           argv[1], (long long)rb.contact.sys.K->n, modes, pressure, tl, lz.n, tr, rz.n, rz.ritz_steps,
           acc ? "accepted" : "NOT accepted", rz.count_inertia, rz.count_found, tr / tl, wf, wr);
    fe_modes_free(&lz);
    fe_modes_free(&rz);
    fe_cea_run_free(&ra);
    fe_cea_run_free(&rb);
    fe_cea_study_free(&sa);
    fe_cea_study_free(&sb);
    return 0;
}
