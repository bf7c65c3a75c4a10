/* test_cea_reference.c: the modal CEA against independent references -- on all modes the
 * projection is the unreduced quadratic eigenproblem (LAPACK on the full pencil), a truncated
 * basis keeps the frequencies, CalculiX's friction CEA on the same disc-pad deck, and the lateral
 * stiffness of a sliding contact against its closed form. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include <lapacke.h>
#include "meshgen.h"

static void projection_case(const char *fmax, int full)
{
    mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 50, 0.010, 0.005, 2, 24, 1, 2, 3, 1, 1, NULL};
    char dbuf[1024], cfg[4096], msg[512];
    const char *dir = th_tmpdir(full ? "proj_full" : "proj_40k", dbuf);
    FILE *f;
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    const char *sets[] = {"cea.mu=[0.5]", "cea.modes=2000", fmax, "output.vtu_modes=0"};
    fe_int n, j, q;
    double *A, *B, *ar, *ai, *be;
    const double mu = 0.5;
    int k, checked = 0;
    char path[1200];
    snprintf(path, sizeof path, "%s/small.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write_disc_pad(f, &d) > 0);
    fclose(f);
    snprintf(cfg, sizeof cfg, /* beside the mesh: mesh.inp is relative to the config */
             "mesh: {inp: small.inp}\nboundary:\n  - {nset: NHUB, dofs: [1, 3]}\n  - {nset: NPADTOP, dofs: [1, 2]}\n"
             "brake: {pressure_MPa: 1.0}\ncontact: {penalty_Pa_per_m: 1.0e13, search_m: 0.001}\n");
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load(th_write(dir, "small.yaml", cfg), sets, 4, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    n = r.dof;
    cr_assert(n > 300 && n < 1500, "%lld DOF", (long long)n);
    A = sq_calloc((size_t)(n * n), sizeof *A);
    B = sq_calloc((size_t)(n * n), sizeof *B);
    ar = sq_malloc(3 * (size_t)n * sizeof *ar);
    cr_assert(A && B && ar);
    ai = ar + n;
    be = ai + n;
    for (j = 0; j < n; j++) /* column-major, both triangles from the upper CSC */
        for (q = r.contact.sys.K->p[j]; q < r.contact.sys.K->p[j + 1]; q++) {
            fe_int i = r.contact.sys.K->i[q];
            A[j * n + i] = A[i * n + j] = r.contact.sys.K->x[q];
        }
    for (j = 0; j < n; j++)
        for (q = r.contact.sys.M->p[j]; q < r.contact.sys.M->p[j + 1]; q++) {
            fe_int i = r.contact.sys.M->i[q];
            B[j * n + i] = B[i * n + j] = r.contact.sys.M->x[q];
        }
    for (k = 0; k < r.cs.np; k++) { /* + mu kn a_t b^T over (slave, master nodes), through T */
        const fe_contact_pair *p = &r.cs.pairs[k];
        fe_int dof[3 * (FE_MAX_MASTER + 1)];
        double av[3 * (FE_MAX_MASTER + 1)], bv[3 * (FE_MAX_MASTER + 1)];
        int nd = 0, a, b, dd, m2;
        if (!r.contact.active[k]) continue;
        for (dd = 0; dd < 3; dd++, nd++) { dof[nd] = 6 * p->slave + dd; av[nd] = p->t[dd]; bv[nd] = p->n[dd]; }
        for (m2 = 0; m2 < p->nm; m2++)
            for (dd = 0; dd < 3; dd++, nd++) {
                dof[nd] = 6 * p->master[m2] + dd;
                av[nd] = -p->w[m2] * p->t[dd];
                bv[nd] = -p->w[m2] * p->n[dd];
            }
        for (a = 0; a < nd; a++)
            for (b = 0; b < nd; b++) {
                fe_int pa, pb;
                const fe_dofmap *mp = r.dofs;
                for (pa = mp->ptr[dof[a]]; pa < mp->ptr[dof[a] + 1]; pa++)
                    for (pb = mp->ptr[dof[b]]; pb < mp->ptr[dof[b] + 1]; pb++)
                        A[mp->col[pb] * n + mp->col[pa]] += mp->coef[pa] * mu * p->kn * av[a] * bv[b] * mp->coef[pb];
            }
    }
    cr_assert_eq(LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, A, (lapack_int)n, B, (lapack_int)n, ar, ai, be,
                               NULL, 1, NULL, 1), 0);
    for (k = 0; k < r.ncmodes[0]; k++) {
        const fe_cea_mode *cm = &r.cmodes[0][k];
        double best = HUGE_VAL, bg = 0;
        fe_int i;
        if (!cm->unstable || cm->freq_hz <= 0 || cm->freq_hz > 12000 || cm->real_per_s < 10) continue;
        for (i = 0; i < n; i++) { /* s^2 = -lambda: s = i sqrt(lambda), frequency Im s / 2 pi, growth Re s */
            double complex lam = (ar[i] + I * ai[i]) / be[i], sr = I * csqrt(lam);
            double fr = fabs(cimag(sr)) / (2 * 3.14159265358979), g = fabs(creal(sr));
            if (!(be[i] != 0) || fabs(fr - cm->freq_hz) >= fabs(best - cm->freq_hz)) continue;
            best = fr;
            bg = g;
        }
        cr_log_info("unstable %.2f Hz %+.2f 1/s; full problem %.2f Hz, growth %.2f 1/s", cm->freq_hz, cm->real_per_s, best, bg);
        cr_expect(fabs(best - cm->freq_hz) < (full ? 1e-6 : 1e-4) * cm->freq_hz,
                  "%.2f Hz: the full problem's nearest is %.2f Hz", cm->freq_hz, best);
        cr_expect(fabs(bg - cm->real_per_s) < (full ? 1e-6 * 2 * 3.14159265358979 * cm->freq_hz : 0.25 * bg + 2),
                  "%.2f Hz: growth %.4f vs full %.4f 1/s", cm->freq_hz, cm->real_per_s, bg);
        checked++;
    }
    cr_expect(checked >= 1, "no unstable mode to compare");
    cr_log_info("%lld DOF, %d real modes up to %.0f Hz, %d unstable modes compared", (long long)n, r.modes.n,
                r.modes.freq_hz[r.modes.n - 1], checked);
    sq_free(A);
    sq_free(B);
    sq_free(ar);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

Test(fe_cea, modal_projection_on_all_modes_is_the_unreduced_problem, .timeout = 300)
{
    projection_case("cea.f_max_hz=1e6", 1);
}

Test(fe_cea, modal_projection_to_40khz_keeps_frequencies_not_growth, .timeout = 300)
{
    projection_case("cea.f_max_hz=40000", 0);
}

/* ---- CalculiX's friction CEA on the same .inp ---------------------------------------------
 * The procedure (DESIGN.md 5.7): a static step with the brake pressure; a second static step that
 * turns the hub by theta so every contact point slips; a perturbation *FREQUENCY after *CHANGE
 * FRICTION to 0.95 mu, compared at that effective mu. Node-to-surface contact (squeal's), linear
 * pressure-overclosure 1e13 Pa/m with a 1 Pa tension at large clearance (CalculiX's default,
 * E/70000 of the first material = 1.6 MPa, keeps open nodes near the pad's edge in tension with up
 * to half the penalty stiffness; squeal's contact is sharp). CalculiX's Coulomb law is a return
 * map with a stick slope; at a slipping point its perturbation stiffness (springstiff_n2f.f) keeps
 * mu_pert / mu x the slope across the slip direction, none along it, and mu_pert t (x) dN/du --
 * squeal's friction stiffness. squeal runs with that lateral stiffness
 * (contact.lateral_stiffness_Pa_per_m = 0.95 slope) and with the static sliding friction mu.
 * The slide is 1 mm at the pad (1e-2 rad): CalculiX's slip direction follows the total tangential
 * displacement, which includes the ~20 um the disc's bending under the clamp leaves on the pad in
 * the first step; at a 0.1 mm slide that tilts the friction ~14 degrees off the rotation direction
 * and adds an unstable pair (13.7 kHz on the benchmark mesh) squeal's rotating disc does not have.
 * Elements C3D8: CalculiX's C3D8I keeps its incompatible modes as dynamic DOFs and differs from
 * squeal's condensed C3D8I by up to 2 % in the frictionless modes (test_fe.c), which would use up
 * the whole tolerance. Mesh: the benchmark disc-pad, coarser (disc 3 x 36 x 2, pad 2 x 6 x 3). */
static int ccx_friction_cea(const char *dir, const fe_mesh *m, double mu, double slope, double theta, int n,
                            double (*pairs)[2], int max, double *ftop)
{
    const fe_set *hub = fe_mesh_nset(m, "NHUB");
    char path[1200], cmd[2600], line[512];
    FILE *d;
    fe_int k;
    int np = 0, in = 0;
    if (!hub) return -1;
    snprintf(path, sizeof path, "%s/ccx.inp", dir);
    if (!(d = fopen(path, "w"))) return -1;
    fprintf(d, "*INCLUDE, INPUT=mesh.inp\n*SURFACE INTERACTION, NAME=SI\n*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n"
               "1.0e13, 1.0\n*FRICTION\n%.6g, %.6g\n*CONTACT PAIR, INTERACTION=SI, TYPE=NODE TO SURFACE\nSPAD, SDISC\n"
               "*BOUNDARY\nNHUB, 1, 3\nNPADTOP, 1, 2\n*STEP, NLGEOM=NO\n*STATIC\n*DSLOAD\nSPADTOP, P, 1.0e6\n*END STEP\n"
               "*STEP, NLGEOM=NO\n*STATIC\n0.0625, 1.\n*BOUNDARY\n", mu, slope); /* a first increment that converges */
    for (k = 0; k < hub->n; k++) { /* u = theta (-y, x, 0): the hub turned about +z */
        fe_int i = hub->items[k];
        fprintf(d, "%lld, 1, 1, %.10e\n%lld, 2, 2, %.10e\n", (long long)m->nlabel[i], -theta * m->x[3 * i + 1],
                (long long)m->nlabel[i], theta * m->x[3 * i]);
    }
    fprintf(d, "*END STEP\n*STEP, PERTURBATION\n*CHANGE FRICTION, INTERACTION=SI\n*FRICTION\n%.6g, %.6g\n"
               "*FREQUENCY\n%d\n*END STEP\n", 0.95 * mu, slope, n);
    fclose(d);
    snprintf(cmd, sizeof cmd, "cd '%s' && OMP_NUM_THREADS=2 ccx -i ccx > ccx.log 2>&1", dir);
    if (system(cmd) != 0) return -1;
    snprintf(path, sizeof path, "%s/ccx.dat", dir);
    if (!(d = fopen(path, "r"))) return -1;
    while (fgets(line, sizeof line, d)) { /* mode, Re omega (rad/s), f (Hz), Im omega: < 0 grows */
        int mode;
        double wr, fc, wi;
        if (strstr(line, "E I G E N V A L U E   O U T P U T")) { in = 1; continue; }
        if (strstr(line, "P A R T I C I P A T I O N")) break;
        if (!in || sscanf(line, "%d %lf %lf %lf", &mode, &wr, &fc, &wi) != 4) continue;
        *ftop = fmax(*ftop, fc);
        if (wi < 0 && np < max) {
            pairs[np][0] = fc;
            pairs[np++][1] = -wi;
        }
    }
    fclose(d);
    return np;
}

Test(fe_cea, disc_pad_unstable_pairs_match_calculix_within_two_percent, .timeout = 600)
{
    mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 50, 0.010, 0.005, 3, 36, 2, 2, 6, 2, 1, "C3D8"};
    const double mu = 0.5, slope = 1e10, theta = 1e-2;
    char dbuf[1024], cfg[2048], msg[512], path[1200];
    const char *dir = th_tmpdir("ccx_cea", dbuf);
    const char *sets[] = {"cea.mu=[0.475]", "cea.modes=400", "cea.f_max_hz=60000", "output.vtu_modes=0",
                          "contact.friction_coefficient=0.5", "contact.lateral_stiffness_Pa_per_m=0.95e10"};
    double cc[64][2], ftop = 0;
    FILE *f;
    fe_mesh *m = NULL;
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    int nc, k, strong = 0;
    snprintf(path, sizeof path, "%s/mesh.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write_disc_pad(f, &d) > 0);
    fclose(f);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    nc = ccx_friction_cea(dir, m, mu, slope, theta, 40, cc, 64, &ftop);
    fe_mesh_free(&m);
    cr_assert(nc >= 0, "CalculiX failed (see %s/ccx.log)", dir);
    snprintf(cfg, sizeof cfg,
             "mesh: {inp: mesh.inp}\nboundary:\n  - {nset: NHUB, dofs: [1, 3]}\n  - {nset: NPADTOP, dofs: [1, 2]}\n"
             "brake: {pressure_MPa: 1.0}\ncontact: {penalty_Pa_per_m: 1.0e13, search_m: 0.001}\n");
    cr_assert_eq(fe_cea_study_load(th_write(dir, "disc_pad.yaml", cfg), sets, 6, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < nc; k++) {
        double best = HUGE_VAL, bg = 0;
        int j;
        for (j = 0; j < r.ncmodes[0]; j++) {
            const fe_cea_mode *cm = &r.cmodes[0][j];
            if (!cm->unstable || fabs(cm->freq_hz - cc[k][0]) >= fabs(best - cc[k][0])) continue;
            best = cm->freq_hz;
            bg = cm->real_per_s;
        }
        cr_log_info("CalculiX %.1f Hz %.1f 1/s; squeal's nearest unstable %.1f Hz %.1f 1/s (%+.2f %%)", cc[k][0], cc[k][1],
                    best, bg, 100 * (best - cc[k][0]) / cc[k][0]);
        if (cc[k][1] <= 100) continue;
        strong++;
        cr_expect(fabs(best - cc[k][0]) <= 0.02 * cc[k][0], "CalculiX's %.1f Hz (%.1f 1/s): squeal's nearest unstable is %.1f Hz",
                  cc[k][0], cc[k][1], best);
        /* growth converges slowly with the modal basis (the projection tests above): 10 % */
        cr_expect(fabs(bg - cc[k][1]) <= 0.10 * cc[k][1], "CalculiX's %.1f Hz grows at %.1f 1/s, squeal's %.1f Hz at %.1f 1/s",
                  cc[k][0], cc[k][1], best, bg);
    }
    for (k = 0; k < r.ncmodes[0]; k++) { /* and the other way: none of squeal's strong pairs is extra */
        const fe_cea_mode *cm = &r.cmodes[0][k];
        double best = HUGE_VAL;
        int j;
        if (!cm->unstable || cm->real_per_s <= 100 || cm->freq_hz > ftop) continue;
        for (j = 0; j < nc; j++)
            if (fabs(cc[j][0] - cm->freq_hz) < fabs(best - cm->freq_hz)) best = cc[j][0];
        cr_expect(fabs(best - cm->freq_hz) <= 0.02 * cm->freq_hz,
                  "squeal's %.1f Hz (%.1f 1/s) has no CalculiX pair within 2 %% (nearest %.1f Hz; CalculiX's modes reach %.0f Hz)",
                  cm->freq_hz, cm->real_per_s, best, ftop);
    }
    cr_expect(strong >= 1, "CalculiX has no pair growing faster than 100 1/s: nothing compared (see %s)", dir);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* The lateral stiffness (contact.lateral_stiffness_Pa_per_m, CalculiX's slipping point): the same
 * small disc-pad pressed with and without it has the same static state, and the two systems differ
 * by exactly sum over closed points of k_l A (T^T a)(T^T a)^T with a = [b; -w_j b], b = n x t / |n x t|
 * -- assembled here from the pairs, apart from fe_contact_add_normal. */
Test(fe_cea, lateral_stiffness_adds_k_a_a_across_the_slip_direction_only, .timeout = 300)
{
    mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 50, 0.010, 0.005, 2, 24, 1, 2, 3, 1, 1, NULL};
    char dbuf[1024], cfg[4096], msg[512], path[1200];
    const char *dir = th_tmpdir("lateral", dbuf);
    const double kl = 3e10;
    const char *sets0[] = {"cea.mu=[0.5]", "cea.modes=10", "cea.f_max_hz=1e5", "output.vtu_modes=0",
                           "contact.friction_coefficient=0.5"};
    const char *sets1[] = {"cea.mu=[0.5]", "cea.modes=10", "cea.f_max_hz=1e5", "output.vtu_modes=0",
                           "contact.friction_coefficient=0.5", "contact.lateral_stiffness_Pa_per_m=3e10"};
    fe_cea_study s0, s1;
    fe_cea_run r0, r1;
    sq_error e;
    FILE *f;
    double *D, dmax = 0, emax = 0;
    fe_int n, j, q;
    int k, i;
    snprintf(path, sizeof path, "%s/small.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write_disc_pad(f, &d) > 0);
    fclose(f);
    snprintf(cfg, sizeof cfg,
             "mesh: {inp: small.inp}\nboundary:\n  - {nset: NHUB, dofs: [1, 3]}\n  - {nset: NPADTOP, dofs: [1, 2]}\n"
             "brake: {pressure_MPa: 1.0}\ncontact: {penalty_Pa_per_m: 1.0e13, search_m: 0.001}\n");
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load(th_write(dir, "small.yaml", cfg), sets0, 5, &s0, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s0, &r0, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_load(th_write(dir, "small.yaml", cfg), sets1, 6, &s1, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s1, &r1, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    n = r0.dof;
    cr_assert_eq(r1.dof, n);
    for (k = 0; k < r0.cs.np; k++) cr_assert_eq(r0.contact.active[k], r1.contact.active[k], "point %d: the static state moved", k);
    D = sq_calloc((size_t)(n * n), sizeof *D);
    cr_assert(D);
    for (j = 0; j < n; j++) { /* D = K1 - K0, both triangles */
        for (q = r1.contact.sys.K->p[j]; q < r1.contact.sys.K->p[j + 1]; q++) {
            fe_int r = r1.contact.sys.K->i[q];
            D[j * n + r] += r1.contact.sys.K->x[q];
            if (r != j) D[r * n + j] += r1.contact.sys.K->x[q];
        }
        for (q = r0.contact.sys.K->p[j]; q < r0.contact.sys.K->p[j + 1]; q++) {
            fe_int r = r0.contact.sys.K->i[q];
            D[j * n + r] -= r0.contact.sys.K->x[q];
            if (r != j) D[r * n + j] -= r0.contact.sys.K->x[q];
        }
    }
    for (k = 0; k < r1.cs.np; k++) { /* - k_l A a a^T through T */
        const fe_contact_pair *p = &r1.cs.pairs[k];
        fe_int dof[3 * (FE_MAX_MASTER + 1)];
        double av[3 * (FE_MAX_MASTER + 1)], b[3], len;
        int nd = 0, a, c, dd, m2;
        if (!r1.contact.active[k]) continue;
        b[0] = p->n[1] * p->t[2] - p->n[2] * p->t[1];
        b[1] = p->n[2] * p->t[0] - p->n[0] * p->t[2];
        b[2] = p->n[0] * p->t[1] - p->n[1] * p->t[0];
        len = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        cr_assert(len > 0.99 && len < 1.01, "point %d: n and t not orthogonal unit vectors", k);
        for (dd = 0; dd < 3; dd++, nd++) { dof[nd] = 6 * p->slave + dd; av[nd] = b[dd] / len; }
        for (m2 = 0; m2 < p->nm; m2++)
            for (dd = 0; dd < 3; dd++, nd++) { dof[nd] = 6 * p->master[m2] + dd; av[nd] = -p->w[m2] * b[dd] / len; }
        for (a = 0; a < nd; a++)
            for (c = 0; c < nd; c++) {
                fe_int pa, pb;
                const fe_dofmap *mp = r1.dofs;
                for (pa = mp->ptr[dof[a]]; pa < mp->ptr[dof[a] + 1]; pa++)
                    for (pb = mp->ptr[dof[c]]; pb < mp->ptr[dof[c] + 1]; pb++) {
                        double v = mp->coef[pa] * kl * r1.cs.area[k] * av[a] * av[c] * mp->coef[pb];
                        D[mp->col[pb] * n + mp->col[pa]] -= v;
                        emax = fmax(emax, fabs(v));
                    }
            }
    }
    for (i = 0; i < n * n; i++) dmax = fmax(dmax, fabs(D[i]));
    cr_expect(emax > 0, "no lateral term assembled");
    cr_expect(dmax <= 1e-9 * emax, "K(lateral) - K(0) - sum k A a a^T: %.3g against entries of %.3g", dmax, emax);
    sq_free(D);
    fe_cea_run_free(&r0);
    fe_cea_run_free(&r1);
    fe_cea_study_free(&s0);
    fe_cea_study_free(&s1);
}

