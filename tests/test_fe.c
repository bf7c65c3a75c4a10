/* test_fe.c: the FE engine -- patch tests of every solid element, beam frequencies against
 * Euler-Bernoulli under refinement, rigid modes of a free solid, CalculiX on the same .inp,
 * condensation against beam theory, Gmsh input, units and orientations, the gyroscopic matrix,
 * subspace iteration and the planned factorisation (bad decks: test_inp.c). */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe.h"
#include "fe/fe_impl.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include "meshgen.h"

static fe_mesh *read_spec(const char *dir, const mg_spec *s, const char *extra)
{
    char path[1200];
    FILE *f;
    fe_mesh *m = NULL;
    sq_error e;
    char msg[1200];
    snprintf(path, sizeof path, "%s/mesh.inp", dir);
    f = fopen(path, "w");
    cr_assert_not_null(f);
    cr_assert(mg_write(f, s) > 0);
    if (extra) fputs(extra, f);
    fclose(f);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return m;
}

/* Modes of mesh m with node set fixed (or free-free when NULL): count of them, below f_max (0: no
 * bound), with the Sturm count when count_check (issue 16), by the eigensolver method (FE_MODES_METHOD_*)
 * in blocks of block columns (0: the default), shifted to -(2 pi shift_hz)^2 (0: the default); the mass-orthonormality of the shapes into *orth
 * (max |Phi^T M Phi - I|) when orth is not NULL. */
static fe_modes solved_modes(const fe_mesh *m, const char *fixed, int count, double f_max, int count_check, int method,
                             int block, double shift_hz, double *orth)
{
    fe_bc_extra bc = {fixed, -1, 1, 3, 0};
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts o;
    sq_error e;
    char msg[1200];
    sq_error_clear(&e);
    cr_assert_eq(fe_dofmap_build(m, &bc, fixed ? 1 : 0, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_modes_opts_defaults(&o);
    o.count = count;
    o.f_max_hz = f_max;
    o.count_check = count_check;
    o.method = method;
    o.block = block;
    if (shift_hz > 0) o.shift_hz = shift_hz;
    cr_assert_eq(fe_modes_solve(&sys, &o, &md, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    if (orth) {
        const fe_int n = md.nfree;
        double *mp = malloc((size_t)n * (size_t)md.n * sizeof *mp);
        int i, j;
        fe_int q;
        cr_assert_not_null(mp);
        cr_assert_eq(fe_csc_symm(sys.M, md.n, md.phi, mp, &e), SQ_OK);
        *orth = 0;
        for (i = 0; i < md.n; i++)
            for (j = 0; j < md.n; j++) {
                double g = 0;
                for (q = 0; q < n; q++) g += md.phi[(size_t)i * (size_t)n + (size_t)q] * mp[(size_t)j * (size_t)n + (size_t)q];
                *orth = fmax(*orth, fabs(g - (i == j)));
            }
        free(mp);
    }
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    return md;
}

static fe_modes counted_modes(const fe_mesh *m, const char *fixed, int count, double f_max, int count_check)
{
    return solved_modes(m, fixed, count, f_max, count_check, FE_MODES_METHOD_BLOCK, 0, 0, NULL);
}

static fe_modes modes_of(const fe_mesh *m, const char *fixed, int count)
{
    return counted_modes(m, fixed, count, 0, 0);
}

/* ---- patch tests ------------------------------------------------------------------------ */

/* A linear field u = A x + b imposed on the boundary of a distorted 2x2x2 patch must be
 * reproduced exactly inside (constant strain), for every solid element type. */
static void patch(const char *type)
{
    char dbuf[1024];
    const char *dir = th_tmpdir("patch", dbuf);
    mg_spec s = {type, {2, 2, 2}, 0, 1.0, 0.8, 0.6, 2.0e11, 0.3, 7800, 0.12};
    fe_mesh *m = read_spec(dir, &s, NULL);
    const double A[9] = {1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, -4e-4, 3e-4, 1.5e-3}, b[3] = {1e-4, -2e-4, 3e-4};
    fe_bc_extra *bc = calloc(3 * (size_t)m->nn, sizeof *bc);
    fe_static_result r;
    fe_dofmap *map = NULL;
    fe_int i, nb = 0, nin = 0;
    sq_error e;
    char msg[1200];
    double maxerr = 0, scale = 0;
    for (i = 0; i < m->nn; i++) {
        const double *x = m->x + 3 * i;
        int d, onb = fabs(x[0]) < 1e-12 || fabs(x[0] - 1.0) < 1e-12 || fabs(x[1]) < 1e-12 ||
                     fabs(x[1] - 0.8) < 1e-12 || fabs(x[2]) < 1e-12 || fabs(x[2] - 0.6) < 1e-12;
        if (!onb) { nin++; continue; }
        for (d = 0; d < 3; d++) {
            bc[nb].nset = NULL;
            bc[nb].node_label = m->nlabel[i];
            bc[nb].first = bc[nb].last = d + 1;
            bc[nb].value = A[3 * d] * x[0] + A[3 * d + 1] * x[1] + A[3 * d + 2] * x[2] + b[d];
            nb++;
        }
    }
    cr_assert(nin > 0, "%s patch has no interior node", type);
    sq_error_clear(&e);
    cr_assert_eq(fe_dofmap_build(m, bc, (int)nb, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_static_solve(m, map, NULL, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (i = 0; i < m->nn; i++) {
        int d;
        for (d = 0; d < 3; d++) {
            const double *x = m->x + 3 * i;
            double ex = A[3 * d] * x[0] + A[3 * d + 1] * x[1] + A[3 * d + 2] * x[2] + b[d];
            maxerr = fmax(maxerr, fabs(r.u[6 * i + d] - ex));
            scale = fmax(scale, fabs(ex));
        }
    }
    cr_expect(maxerr < 1e-10 * scale, "%s: patch test error %g (scale %g)", type, maxerr, scale);
    { /* reactions balance: no external load, so the boundary forces sum to zero */
        double sum[3] = {0, 0, 0}, mag = 0;
        for (i = 0; i < m->nn; i++) {
            int d;
            for (d = 0; d < 3; d++) {
                sum[d] += r.reaction[6 * i + d];
                mag += fabs(r.reaction[6 * i + d]);
            }
        }
        cr_expect(fabs(sum[0]) + fabs(sum[1]) + fabs(sum[2]) < 1e-9 * mag, "%s: reactions do not balance", type);
    }
    fe_static_result_free(&r);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
    free(bc);
}

Test(fe_patch, c3d4_constant_strain) { patch("C3D4"); }
Test(fe_patch, c3d10_constant_strain) { patch("C3D10"); }
Test(fe_patch, c3d8_constant_strain) { patch("C3D8"); }
Test(fe_patch, c3d8i_constant_strain) { patch("C3D8I"); }
Test(fe_patch, c3d20_constant_strain) { patch("C3D20"); }
Test(fe_patch, c3d20r_constant_strain) { patch("C3D20R"); }

/* ---- beams ------------------------------------------------------------------------------- */

/* Euler-Bernoulli: f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)); cantilever beta L =
 * 1.87510, free-free 4.73004. L/h = 40 keeps shear and rotary inertia below 0.1 % (Timoshenko). */
static double euler_hz(double bl, double L, double h, double E, double rho)
{
    return bl * bl / (2 * SQ_PI * L * L) * sqrt(E * h * h / 12 / rho);
}

Test(fe_beam, cantilever_first_bending_converges_to_euler_bernoulli, .timeout = 120)
{
    /* levels of C3D8I and C3D20 meshes along the length (2 x 2 through the section) */
    const int levels[3] = {10, 20, 40};
    const char *types[2] = {"C3D8I", "C3D20"};
    double L = 1.0, h = 0.025, E = 2.1e11, rho = 7850, fe = euler_hz(1.87510, L, h, E, rho);
    int t, l;
    for (t = 0; t < 2; t++) {
        double prev_err = HUGE_VAL;
        for (l = 0; l < 3; l++) {
            char dbuf[1024];
            mg_spec s = {types[t], {levels[l], 2, 2}, 0, L, h, h, E, 0.3, rho, 0};
            fe_mesh *m = read_spec(th_tmpdir("cant", dbuf), &s, NULL);
            fe_modes md = modes_of(m, "NX0", 2);
            double err = fabs(md.freq_hz[0] - fe) / fe;
            cr_log_info("%s n = %d: f1 = %.4f Hz, Euler %.4f Hz, error %.3f %%", types[t], levels[l],
                        md.freq_hz[0], fe, 100 * err);
            cr_expect(err <= prev_err * 1.05 + 1e-4, "%s: no convergence at level %d", types[t], l);
            prev_err = err;
            if (l == 2) cr_expect(err < 0.005, "%s: f1 %.4f vs %.4f Hz", types[t], md.freq_hz[0], fe);
            fe_modes_free(&md);
            fe_mesh_free(&m);
        }
    }
}

Test(fe_beam, free_free_has_six_rigid_modes_and_euler_bending, .timeout = 120)
{
    char dbuf[1024];
    double L = 1.0, h = 0.025, E = 2.1e11, rho = 7850, ff = euler_hz(4.73004, L, h, E, rho);
    mg_spec s = {"C3D20", {40, 2, 2}, 0, L, h, h, E, 0.3, rho, 0};
    fe_mesh *m = read_spec(th_tmpdir("ff", dbuf), &s, NULL);
    fe_modes md = modes_of(m, NULL, 10);
    int i;
    cr_assert(md.n >= 8);
    for (i = 0; i < 6; i++) cr_expect(md.freq_hz[i] < 1e-3 * md.freq_hz[6], "rigid mode %d at %g Hz", i + 1, md.freq_hz[i]);
    cr_expect(fabs(md.freq_hz[6] - ff) < 0.005 * ff, "free-free f1 %.4f vs Euler %.4f", md.freq_hz[6], ff);
    cr_expect(md.residual[6] < 1e-6, "residual %g", md.residual[6]);
    fe_modes_free(&md);
    fe_mesh_free(&m);
}

/* Issue 17: cea.modes = 2000 of a 2664-DOF model ran > 200 s in ARPACK's restarts. Where the
 * Lanczos basis would span the model, every mode comes from LAPACK on the dense matrices: its
 * modes equal ARPACK's shift-invert ones of a partial solve (1e-9 relative: both converge to
 * machine precision; the six rigid ones both below 1e-5 of the first elastic), residuals < 1e-9;
 * and a basis beyond the memory budget is an error before it is allocated. */
Test(fe_modes, a_spectrum_asked_of_most_dofs_is_dense_and_matches_lanczos, .timeout = 120)
{
    char dbuf[1024], msg[1200];
    mg_spec s = {"C3D8", {8, 2, 2}, 0, 1.0, 0.1, 0.1, 2.1e11, 0.3, 7850, 0};
    fe_mesh *m = read_spec(th_tmpdir("dense", dbuf), &s, NULL);
    fe_modes part = modes_of(m, NULL, 30), all = modes_of(m, NULL, 200);
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts o;
    sq_error e;
    int i;
    cr_assert_eq(all.nfree, 243, "a model of %lld DOFs", (long long)all.nfree); /* 9 x 3 x 3 nodes */
    cr_expect_eq(all.n, 200);
    cr_assert(part.n >= 30);
    for (i = 0; i < 6; i++) /* rigid: zero to round-off, sqrt(eps |K| / |M|) / 2 pi ~ 1e-3 Hz here */
        cr_expect(all.freq_hz[i] < 1e-5 * part.freq_hz[6] && part.freq_hz[i] < 1e-5 * part.freq_hz[6],
                  "rigid mode %d: dense %g Hz, Lanczos %g Hz", i + 1, all.freq_hz[i], part.freq_hz[i]);
    for (i = 6; i < 30; i++)
        cr_expect(fabs(all.freq_hz[i] - part.freq_hz[i]) <= 1e-9 * part.freq_hz[i],
                  "mode %d: dense %.12g Hz, Lanczos %.12g Hz", i + 1, all.freq_hz[i], part.freq_hz[i]);
    for (i = 6; i < all.n; i++) cr_expect(all.residual[i] < 1e-9, "mode %d residual %g", i + 1, all.residual[i]);
    fe_modes_free(&part);
    fe_modes_free(&all);
    /* the budget: 30 modes of 243 DOFs need 80 vectors, 0.16 MB */
    sq_error_clear(&e);
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, &e), SQ_OK);
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK);
    fe_modes_opts_defaults(&o);
    o.count = 30;
    o.max_memory_gb = 1e-4;
    cr_expect_eq(fe_modes_solve(&sys, &o, &md, NULL, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "30 modes of 243 DOFs need 80 Lanczos vectors, 0.000") != NULL, "%s", msg);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* Issue 16: every mode of a band found exactly once, proved by Sylvester's inertia of K - w^2 M
 * (the negative pivots of its LDL'), on models with exactly repeated eigenvalues: the symmetric
 * disc's doublets (1548.67 Hz twice, ...) and a free-free cube's multiplets. Where the mode count
 * cuts a doublet at the top (30 modes: the 30th is half of the 11541.74 Hz pair) the count says
 * one is missing; a band that the basis reaches past (f_max) is complete; no mode is held twice
 * (the shapes are M-orthonormal: a repeat would give an off-diagonal of 1). */
Test(fe_modes, the_sturm_count_proves_a_band_complete_with_repeated_modes, .timeout = 120)
{
    char dbuf[1024], msg[1200];
    fe_mesh *disc = NULL, *cube;
    fe_modes md;
    mg_spec s = {"C3D8", {4, 4, 4}, 0, 0.1, 0.1, 0.1, 2.1e11, 0.3, 7850, 0};
    sq_error e;
    int i;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp("data/meshes/disc_c3d8i_coarse.inp", &disc, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    md = counted_modes(disc, "NINNER", 30, 0, 1);
    cr_expect_eq(md.n, 30);
    cr_expect(fabs(md.freq_hz[28] - md.freq_hz[29]) > 1 && md.count_inertia == 31 && md.count_found == 30,
              "a doublet cut at the top: %ld counted, %ld found below %.2f Hz", md.count_inertia, md.count_found, md.count_hz);
    fe_modes_free(&md);
    md = counted_modes(disc, "NINNER", 31, 0, 1);
    cr_expect(md.count_inertia == 31 && md.count_found == 31, "%ld counted, %ld found", md.count_inertia, md.count_found);
    fe_modes_free(&md);
    md = counted_modes(disc, "NINNER", 40, 10000, 1);
    cr_expect(md.n == 23 && md.count_inertia == 23 && md.count_found == 23 && fabs(md.count_hz - 10000) < 1e-6,
              "the band to 10 kHz: %d modes, %ld counted, %ld found below %.2f Hz", md.n, md.count_inertia, md.count_found,
              md.count_hz);
    /* the block solver stopped once the band was complete (fewer than the 40 asked, no warning:
     * counted_modes asserts SQ_OK), with converged guards beyond it */
    cr_expect(md.converged < 40 && md.converged > md.n, "the band's stop: %d converged of %d asked, %d in the band",
              md.converged, md.requested, md.n);
    fe_modes_free(&md);
    fe_mesh_free(&disc);
    cube = read_spec(th_tmpdir("cube", dbuf), &s, NULL);
    md = counted_modes(cube, NULL, 40, 0, 1); /* 40 cuts a triplet at 43.07 kHz: two partners missing */
    cr_expect(md.count_inertia == 42 && md.count_found == 40, "the cube: %ld counted, %ld found below %.1f Hz",
              md.count_inertia, md.count_found, md.count_hz);
    fe_modes_free(&md);
    md = counted_modes(cube, NULL, 42, 0, 1);
    cr_expect(md.count_inertia == 42 && md.count_found == 42, "the cube: %ld counted, %ld found below %.1f Hz",
              md.count_inertia, md.count_found, md.count_hz);
    {
        int triplets = 0;
        for (i = 7; i + 1 < md.n; i++) triplets += fabs(md.freq_hz[i] - md.freq_hz[i - 1]) < 1e-6 * md.freq_hz[i] &&
                                                  fabs(md.freq_hz[i + 1] - md.freq_hz[i]) < 1e-6 * md.freq_hz[i];
        cr_expect(triplets > 0, "the cube has repeated elastic modes");
    }
    fe_modes_free(&md);
    fe_mesh_free(&cube);
}

/* Issue 16: the block shift-invert Lanczos (fe/modes_block.c, the default) against ARPACK's
 * single-vector one, on the symmetric disc (clamped at its bore; doublets) and the free-free cube
 * (six rigid modes, triplets), for blocks of 1, 3, 16 and 64 columns (3: smaller than the cube's
 * multiplets; 64: a basis of two blocks past the modes). The cube shifted to 2 kHz: at the
 * default 1 Hz its rigid modes' theta = 1 / (0 - sigma) is 1.8e9 times the 42nd mode's, each
 * solve's round-off along them, magnified by that, spoils the block method (frequencies off by up
 * to 3.6e-7 measured), so beyond a spread of FE_MODES_BLOCK_SPREAD it hands over to ARPACK on the
 * same factor (ARPACK's residuals there up to 1.4e-7): the second part checks that it does and
 * that every mode is still found, within 1e-7 of the shifted solve. Every elastic mode within 1e-9 relative of ARPACK's (both
 * converge far below that), the rigid ones below 1e-5 of the first elastic, every residual
 * ||K x - w^2 M x|| / ||K x|| below 1e-8 (the bound; measured 2.7e-11 on the disc, 2.5e-10
 * on the cube), the shapes M-orthonormal to 1e-10, and the Sturm count equal to the modes found. */
Test(fe_modes, block_lanczos_finds_arpacks_modes_and_repeated_ones, .timeout = 300)
{
    char dbuf[1024], msg[1200];
    static const int blocks[4] = {1, 3, 16, 64};
    mg_spec s = {"C3D8", {4, 4, 4}, 0, 0.1, 0.1, 0.1, 2.1e11, 0.3, 7850, 0};
    fe_mesh *disc = NULL, *cube;
    sq_error e;
    int model, b, i;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp("data/meshes/disc_c3d8i_coarse.inp", &disc, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cube = read_spec(th_tmpdir("cube_block", dbuf), &s, NULL);
    for (model = 0; model < 2; model++) {
        const fe_mesh *m = model == 0 ? disc : cube;
        const char *fixed = model == 0 ? "NINNER" : NULL, *name = model == 0 ? "disc" : "cube";
        const int count = model == 0 ? 31 : 42, rigid = model == 0 ? 0 : 6;
        const double shift = model == 0 ? 0 : 2000;
        fe_modes ref = solved_modes(m, fixed, count, 0, 1, FE_MODES_METHOD_ARPACK, 0, shift, NULL);
        int repeated = 0;
        cr_assert_eq(ref.n, count, "%s: ARPACK found %d of %d", name, ref.n, count);
        for (i = rigid + 1; i < ref.n; i++) repeated += fabs(ref.freq_hz[i] - ref.freq_hz[i - 1]) < 1e-6 * ref.freq_hz[i];
        cr_expect(repeated >= 2, "%s: %d repeated pairs", name, repeated);
        for (b = 0; b < 4; b++) {
            double orth = 1, worst = 0;
            fe_modes md = solved_modes(m, fixed, count, 0, 1, FE_MODES_METHOD_BLOCK, blocks[b], shift, &orth);
            cr_assert_eq(md.n, count, "%s, blocks of %d: %d of %d modes", name, blocks[b], md.n, count);
            for (i = 0; i < md.n; i++) {
                if (i < rigid) {
                    cr_expect(md.freq_hz[i] < 1e-5 * ref.freq_hz[rigid], "%s, blocks of %d: rigid mode %d at %g Hz", name,
                              blocks[b], i + 1, md.freq_hz[i]);
                    continue;
                }
                cr_expect(fabs(md.freq_hz[i] - ref.freq_hz[i]) <= 1e-9 * ref.freq_hz[i],
                          "%s, blocks of %d: mode %d %.12g Hz, ARPACK %.12g Hz", name, blocks[b], i + 1, md.freq_hz[i],
                          ref.freq_hz[i]);
                worst = fmax(worst, md.residual[i]);
            }
            cr_expect(worst < 1e-8, "%s, blocks of %d: worst residual %g", name, blocks[b], worst);
            cr_expect(orth < 1e-10, "%s, blocks of %d: |Phi^T M Phi - I| = %g", name, blocks[b], orth);
            cr_expect(md.count_inertia == md.count_found && md.count_found == count,
                      "%s, blocks of %d: Sturm count %ld, found %ld", name, blocks[b], md.count_inertia, md.count_found);
            cr_expect(!md.fallback, "%s, blocks of %d: the block method stalled", name, blocks[b]);
            if (model == 1) { /* the default 1 Hz shift: every mode still, to the accuracy it allows */
                fe_modes lo = solved_modes(m, fixed, count, 0, 1, FE_MODES_METHOD_BLOCK, blocks[b], 0, NULL);
                cr_assert_eq(lo.n, count, "cube at 1 Hz, blocks of %d: %d of %d modes", blocks[b], lo.n, count);
                cr_expect(lo.fallback, "cube at 1 Hz, blocks of %d: the block method did not hand over", blocks[b]);
                for (i = rigid; i < lo.n; i++)
                    cr_expect(fabs(lo.freq_hz[i] - md.freq_hz[i]) <= 1e-7 * md.freq_hz[i],
                              "cube at 1 Hz, blocks of %d: mode %d %.12g Hz, at 2 kHz %.12g Hz", blocks[b], i + 1,
                              lo.freq_hz[i], md.freq_hz[i]);
                cr_expect(lo.count_inertia == lo.count_found && lo.count_found == count,
                          "cube at 1 Hz, blocks of %d: Sturm count %ld, found %ld", blocks[b], lo.count_inertia,
                          lo.count_found);
                fe_modes_free(&lo);
            }
            fe_modes_free(&md);
        }
        fe_modes_free(&ref);
    }
    fe_mesh_free(&disc);
    fe_mesh_free(&cube);
}

/* ---- CalculiX on the same .inp ------------------------------------------------------------ */

/* Runs ccx on mesh.inp in dir with *FREQUENCY n and the given boundary lines; fills f[]. */
static int ccx_modes(const char *dir, const char *boundary, int n, double *f)
{
    char path[1200], cmd[2600], line[512];
    FILE *d;
    int k = 0, in = 0;
    snprintf(path, sizeof path, "%s/ccx.inp", dir);
    d = fopen(path, "w");
    if (!d) return -1;
    fprintf(d, "*INCLUDE, INPUT=mesh.inp\n%s*STEP\n*FREQUENCY\n%d\n*END STEP\n", boundary ? boundary : "", n);
    fclose(d);
    snprintf(cmd, sizeof cmd, "cd '%s' && OMP_NUM_THREADS=2 ccx -i ccx > ccx.log 2>&1", dir);
    if (system(cmd) != 0) return -1;
    snprintf(path, sizeof path, "%s/ccx.dat", dir);
    d = fopen(path, "r");
    if (!d) return -1;
    while (fgets(line, sizeof line, d) && k < n) {
        int mode;
        double ev, wr, fc;
        if (strstr(line, "E I G E N V A L U E   O U T P U T")) { in = 1; continue; }
        if (in && sscanf(line, "%d %lf %lf %lf", &mode, &ev, &wr, &fc) == 4 && mode == k + 1) f[k++] = fc;
    }
    fclose(d);
    return k;
}

static void compare_ccx(const char *type, int shape, const char *fixed, int skip, double tol)
{
    char dbuf[1024], bnd[128] = "";
    const char *dir = th_tmpdir("ccx", dbuf);
    /* disc: r 0.07..0.14 m, 12 mm thick (grey iron); bracket: L-shaped block (nodular iron) */
    mg_spec disc = {type, {4, 48, 2}, 1, 0.07, 0.14, 0.012, 1.15e11, 0.26, 7200, 0};
    mg_spec brk = {type, {9, 3, 9}, 2, 0.12, 0.03, 0.10, 1.70e11, 0.28, 7100, 0};
    fe_mesh *m;
    double fc[40];
    int n = 20 + skip, k, got;
    fe_modes md;
    /* C3D8I: its bubble modes carry inertia as internal DOFs in CalculiX and through the static
     * condensation here; the two agree as the mesh resolves the modes, so a finer bracket */
    if (!strcmp(type, "C3D8I")) {
        brk.n[0] = 24; brk.n[1] = 6; brk.n[2] = 20;
    }
    m = read_spec(dir, shape == 1 ? &disc : &brk, NULL);
    md = modes_of(m, fixed, n);
    if (fixed) snprintf(bnd, sizeof bnd, "*BOUNDARY\n%s, 1, 3\n", fixed);
    got = ccx_modes(dir, bnd, n, fc);
    cr_assert_eq(got, n, "CalculiX gave %d of %d modes (see %s/ccx.log)", got, n, dir);
    cr_assert(md.n >= n);
    for (k = skip; k < n; k++)
        cr_expect(fabs(md.freq_hz[k] - fc[k]) <= tol * fc[k], "%s mode %d: %.3f Hz vs CalculiX %.3f Hz",
                  type, k + 1, md.freq_hz[k], fc[k]);
    cr_log_info("%s %s: mode %d %.2f / %.2f Hz ... mode %d %.2f / %.2f Hz (ours / CalculiX)", type,
                shape == 1 ? "disc" : "bracket", skip + 1, md.freq_hz[skip], fc[skip], n, md.freq_hz[n - 1], fc[n - 1]);
    fe_modes_free(&md);
    fe_mesh_free(&m);
}

Test(fe_calculix, clamped_disc_c3d10_within_half_percent, .timeout = 120) { compare_ccx("C3D10", 1, "NINNER", 0, 0.005); }
Test(fe_calculix, clamped_disc_c3d8_within_half_percent, .timeout = 120) { compare_ccx("C3D8", 1, "NINNER", 0, 0.005); }
Test(fe_calculix, clamped_disc_c3d8i_within_two_percent, .timeout = 120) { compare_ccx("C3D8I", 1, "NINNER", 0, 0.02); }
Test(fe_calculix, free_bracket_c3d10_within_half_percent, .timeout = 120) { compare_ccx("C3D10", 2, NULL, 6, 0.005); }
Test(fe_calculix, free_bracket_c3d8_within_half_percent, .timeout = 120) { compare_ccx("C3D8", 2, NULL, 6, 0.005); }
Test(fe_calculix, free_bracket_c3d8i_within_two_percent, .timeout = 120) { compare_ccx("C3D8I", 2, NULL, 6, 0.02); }

/* ---- condensation ------------------------------------------------------------------------ */

static const char *tip_coupling =
    "*NODE\n999999, 1.0, 0.025, 0.025\n"
    "*SURFACE, NAME=STIP, TYPE=NODE\nNX1\n"
    "*COUPLING, CONSTRAINT NAME=TIP, REF NODE=999999, SURFACE=STIP\n*KINEMATIC\n";

/* Tip stiffness of a clamped square cantilever (L = 1, a = 0.05) onto a kinematic coupling at
 * the tip, against Timoshenko beam theory: deflection L^3/3EI + L/(kappa G A) (kappa = 5/6),
 * rotation under a tip moment L/EI, axial L/EA, twist L/(G J) with J = 0.1406 a^4. */
Test(fe_condense, cantilever_tip_stiffness_matches_beam_theory, .timeout = 120)
{
    char dbuf[1024];
    const double L = 1.0, a = 0.05, E = 2.1e11, nu = 0.3, G = E / (2 * (1 + nu)), A = a * a,
                 Ib = a * a * a * a / 12, J = 0.1406 * a * a * a * a;
    mg_spec s = {"C3D20", {20, 3, 3}, 0, L, a, a, E, nu, 7850, 0};
    fe_mesh *m = read_spec(th_tmpdir("cond", dbuf), &s, tip_coupling);
    fe_bc_extra bc = {"NX0", -1, 1, 3, 0};
    const char *names[1] = {"TIP"};
    br_condensed c;
    double F[36], I6[36] = {0}, ref[6];
    sq_error e;
    char msg[1200];
    int i;
    sq_error_clear(&e);
    cr_assert_eq(fe_condense(m, names, 1, &bc, 1, &c, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(c.nref, 1);
    for (i = 0; i < 6; i++) I6[7 * i] = 1;
    memcpy(F, c.K, sizeof F);
    cr_assert_eq(sq_dense_solve(6, 6, F, I6, NULL), SQ_OK); /* flexibility = K^-1 */
    ref[0] = L / (E * A);
    ref[1] = ref[2] = L * L * L / (3 * E * Ib) + L / (5.0 / 6 * G * A);
    ref[3] = L / (G * J);
    ref[4] = ref[5] = L / (E * Ib);
    for (i = 0; i < 6; i++)
        cr_expect(fabs(I6[7 * i] - ref[i]) < 0.02 * ref[i], "flexibility %d: %.6g vs beam %.6g", i + 1, I6[7 * i], ref[i]);
    for (i = 0; i < 36; i++) cr_expect(c.K[i] == c.K[6 * (i % 6) + i / 6], "not symmetric");
    { /* positive definite (clamped): every eigenvalue > 0 */
        double Kc[36];
        double complex lam[6];
        memcpy(Kc, c.K, sizeof Kc);
        cr_assert_eq(sq_dense_eigvals(6, Kc, lam, NULL), SQ_OK);
        for (i = 0; i < 6; i++) cr_expect(creal(lam[i]) > 0);
    }
    { /* the versioned file round-trips */
        char path[1200];
        br_condensed back;
        snprintf(path, sizeof path, "%s/k.txt", dbuf);
        cr_assert_eq(br_condensed_write(path, &c, "test", NULL), SQ_OK);
        cr_assert_eq(br_condensed_read(path, &back, NULL), SQ_OK);
        for (i = 0; i < 36; i++) cr_expect(back.K[i] == c.K[i]);
        cr_expect_str_eq(back.names[0], "TIP");
        br_condensed_free(&back);
    }
    br_condensed_free(&c);
    fe_mesh_free(&m);
}

/* A free part condensed onto two couplings: six zero eigenvalues (rigid motion), the other six
 * positive. */
Test(fe_condense, free_part_is_positive_definite_once_rigid_motion_is_removed, .timeout = 120)
{
    char dbuf[1024];
    const char *two =
        "*NODE\n999998, 0.0, 0.025, 0.025\n999999, 1.0, 0.025, 0.025\n"
        "*SURFACE, NAME=S0, TYPE=NODE\nNX0\n*SURFACE, NAME=S1, TYPE=NODE\nNX1\n"
        "*COUPLING, CONSTRAINT NAME=END0, REF NODE=999998, SURFACE=S0\n*KINEMATIC\n"
        "*COUPLING, CONSTRAINT NAME=END1, REF NODE=999999, SURFACE=S1\n*KINEMATIC\n";
    mg_spec s = {"C3D8I", {20, 2, 2}, 0, 1.0, 0.05, 0.05, 2.1e11, 0.3, 7850, 0};
    fe_mesh *m = read_spec(th_tmpdir("cond2", dbuf), &s, two);
    const char *names[2] = {"END0", "END1"};
    br_condensed c;
    double complex lam[12];
    double K[144], lmax = 0;
    int i, nzero = 0, npos = 0;
    cr_assert_eq(fe_condense(m, names, 2, NULL, 0, &c, NULL, NULL, NULL), SQ_OK);
    memcpy(K, c.K, sizeof K);
    cr_assert_eq(sq_dense_eigvals(12, K, lam, NULL), SQ_OK);
    for (i = 0; i < 12; i++) lmax = fmax(lmax, fabs(creal(lam[i])));
    for (i = 0; i < 12; i++) {
        double l = creal(lam[i]);
        if (fabs(l) < 1e-8 * lmax) nzero++;
        else if (l > 0) npos++;
    }
    cr_expect_eq(nzero, 6, "zero eigenvalues: %d", nzero);
    cr_expect_eq(npos, 6);
    br_condensed_free(&c);
    fe_mesh_free(&m);
}

/* ---- Gmsh input --------------------------------------------------------------------------- */

Test(fe_input, gmsh_inp_reads_as_it_comes_and_matches_calculix, .timeout = 120)
{
    char dbuf[1024], cmd[2400], path[1200];
    const char *dir = th_tmpdir("gmsh", dbuf);
    FILE *f;
    fe_mesh *m = NULL;
    sq_error e;
    char msg[1200];
    double fc[16];
    fe_modes md;
    int k;
    snprintf(path, sizeof path, "%s/box.geo", dir);
    f = fopen(path, "w");
    fputs("SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 0.1, 0.03, 0.02};\n"
          "Physical Volume(\"PART\") = {1};\nPhysical Surface(\"END\") = {1};\n"
          "Mesh.CharacteristicLengthMax = 0.008;\nMesh.ElementOrder = 2;\nMesh.SaveGroupsOfNodes = 1;\n", f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd '%s' && gmsh -3 box.geo -format inp -o gmsh.inp > gmsh.log 2>&1", dir);
    cr_assert_eq(system(cmd), 0, "gmsh failed");
    /* ours reads Gmsh's file as it comes; CalculiX gets a copy without the CPS6 skin elements
     * (it would take them for plane-stress elements) */
    snprintf(path, sizeof path, "%s/ours.inp", dir);
    f = fopen(path, "w");
    fputs("*INCLUDE, INPUT=gmsh.inp\n*MATERIAL, NAME=AL\n*ELASTIC\n7.0e10, 0.33\n*DENSITY\n2700\n"
          "*SOLID SECTION, ELSET=PART, MATERIAL=AL\n", f);
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && awk 'BEGIN{IGNORECASE=1} /^\\*/{skip=0} /^\\*ELEMENT.*CPS/{skip=1} !skip' gmsh.inp > mesh.inp"
             " && printf '*MATERIAL, NAME=AL\\n*ELASTIC\\n7.0e10, 0.33\\n*DENSITY\\n2700\\n"
             "*SOLID SECTION, ELSET=PART, MATERIAL=AL\\n' >> mesh.inp", dir);
    cr_assert_eq(system(cmd), 0);
    snprintf(path, sizeof path, "%s/ours.inp", dir);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert(fe_mesh_nset(m, "END") != NULL, "Gmsh's node group END");
    md = modes_of(m, "END", 12);
    cr_assert_eq(ccx_modes(dir, "*BOUNDARY\nEND, 1, 3\n", 12, fc), 12);
    for (k = 0; k < 12; k++)
        cr_expect(fabs(md.freq_hz[k] - fc[k]) < 0.005 * fc[k], "mode %d %.3f vs %.3f", k + 1, md.freq_hz[k], fc[k]);
    fe_modes_free(&md);
    fe_mesh_free(&m);
}

/* mm-N-t-s decks: the same disc in millimetres, MPa and t/mm^3 gives the SI frequencies. */
Test(fe_input, mm_n_t_s_deck_gives_the_si_frequencies, .timeout = 120)
{
    char dbuf[1024];
    const char *dir = th_tmpdir("units", dbuf);
    mg_spec si = {"C3D8I", {3, 24, 1}, 1, 0.07, 0.14, 0.012, 1.15e11, 0.26, 7200, 0};
    mg_spec mm = {"C3D8I", {3, 24, 1}, 1, 70, 140, 12, 1.15e5, 0.26, 7.2e-9, 0};
    fe_mesh *a = read_spec(dir, &si, NULL), *b;
    fe_modes ma, mb;
    int k;
    ma = modes_of(a, "NINNER", 8);
    b = read_spec(dir, &mm, NULL);
    fe_mesh_to_si(b, FE_UNITS_MM_N_T_S);
    mb = modes_of(b, "NINNER", 8);
    for (k = 0; k < 8; k++)
        cr_expect(fabs(ma.freq_hz[k] - mb.freq_hz[k]) < 1e-8 * ma.freq_hz[k], "mode %d: %g vs %g Hz", k + 1,
                  ma.freq_hz[k], mb.freq_hz[k]);
    fe_modes_free(&ma);
    fe_modes_free(&mb);
    fe_mesh_free(&a);
    fe_mesh_free(&b);
}

/* Orthotropic material in a rotated orientation: a block under uniform tension along global x
 * stretches by sigma / E where E is the modulus of the local axis lying along x (local 2 here). */
Test(fe_input, orthotropic_block_follows_its_orientation)
{
    char dbuf[1024], text[2048], msg[1024];
    const char *dir = th_tmpdir("ortho", dbuf), *path;
    fe_mesh *m = NULL;
    fe_dofmap *map = NULL;
    fe_static_result r;
    sq_error e;
    double *f;
    const double E1 = 9e9, E2 = 3e9, sigma = 1e6;
    snprintf(text, sizeof text,
             "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n8, 0, 1, 1\n"
             "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
             "*MATERIAL, NAME=LINING\n*ELASTIC, TYPE=ENGINEERING CONSTANTS\n"
             "%g, %g, 1.5e9, 0.25, 0.2, 0.2, 1.2e9, 0.8e9,\n0.7e9\n"
             "*ORIENTATION, NAME=ROT, SYSTEM=RECTANGULAR\n0, 1, 0, -1, 0, 0\n"
             "*SOLID SECTION, ELSET=E, MATERIAL=LINING, ORIENTATION=ROT\n"
             "*NSET, NSET=X0\n1, 4, 5, 8\n*NSET, NSET=Y0\n1, 2, 5, 6\n*NSET, NSET=Z0\n1, 2, 3, 4\n"
             "*ELSET, ELSET=EFACE\n1\n*SURFACE, NAME=SX1\nEFACE, S4\n"
             "*BOUNDARY\nX0, 1, 1\nY0, 2, 2\nZ0, 3, 3\n", E1, E2);
    path = th_write(dir, "ortho.inp", text);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "SX1"), -sigma, f, NULL), SQ_OK); /* tension */
    cr_assert_eq(fe_static_solve(m, map, f, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    /* local 1 = global y, local 2 = -global x: the x stretch is sigma / E2 */
    cr_expect(fabs(r.u[6 * fe_mesh_node(m, 7)] - sigma / E2) < 1e-9 * sigma / E2, "u_x %g vs %g", r.u[6 * fe_mesh_node(m, 7)], sigma / E2);
    sq_free(f);
    fe_static_result_free(&r);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* Gyroscopic matrix of solids: for rigid translations e_p, e_p^T G e_q = 2 M [a x]_pq with M the
 * body's mass rho a b c (closed form; distorted interior nodes keep the brick's volume), for any
 * unit axis a. Checks the scalar mass, its assembly, the factor 2 and the sign. */
Test(fe_gyro, rigid_translations_couple_through_twice_the_mass)
{
    const char *types[] = {"C3D8I", "C3D20", "C3D10"};
    double axis[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3};
    double S[9] = {0, -axis[2], axis[1], axis[2], 0, -axis[0], -axis[1], axis[0], 0};
    size_t t;
    char dbuf[1024];
    const char *dir = th_tmpdir("gyro", dbuf);
    for (t = 0; t < sizeof types / sizeof types[0]; t++) {
        mg_spec s = {types[t], {3, 2, 2}, 0, 0.3, 0.2, 0.1, 2.0e11, 0.3, 7800, 0.2};
        fe_mesh *m = read_spec(dir, &s, NULL);
        fe_dofmap *map = NULL;
        fe_modes md;
        double g[9], M = 7800 * 0.3 * 0.2 * 0.1;
        fe_int f;
        int p, q;
        cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
        memset(&md, 0, sizeof md);
        md.n = 3;
        md.nfree = map->nfree;
        md.phi = calloc(3 * (size_t)map->nfree, sizeof *md.phi);
        cr_assert_not_null(md.phi);
        for (f = 0; f < map->nfree; f++)
            for (p = 0; p < 3; p++)
                if (map->full_of[f] % 6 == p) md.phi[(size_t)p * map->nfree + f] = 1;
        cr_assert_eq(fe_gyro_modal(m, map, &md, fe_mesh_elset(m, "EALL"), axis, g, NULL), SQ_OK);
        for (p = 0; p < 3; p++)
            for (q = 0; q < 3; q++)
                cr_expect(fabs(g[3 * p + q] - 2 * M * S[3 * p + q]) < 1e-10 * M, "%s g[%d][%d] = %.12g, expected %.12g",
                          types[t], p, q, g[3 * p + q], 2 * M * S[3 * p + q]);
        free(md.phi);
        fe_dofmap_free(&map);
        fe_mesh_free(&m);
    }
}

/* Issue 15 item 2 (fast sweeps), the modal part: the modes of a nearby model by subspace iteration
 * from an earlier solution's modes (fe_modes_ritz: Rayleigh-Ritz on [X, (K - sigma M)^-1 M X]
 * with guard vectors). The disc-pad benchmark pressed with a 30 % stiffer pad interface (the
 * change a steered case makes to the contact) from the modes of the benchmark as it is: every
 * mode of the fresh Lanczos solution is found, frequencies to 1e-9 relative, every residual at
 * most 1e-4 (the stiff interface's DOFs keep the residual above the eigenvalue error: 2.6e-5
 * against 5e-12 measured), the Sturm count equal to the modes found. From only the lower half of
 * the modes the span cannot hold the upper half in the steps allowed: refused. */
Test(fe_modes, a_nearby_models_modes_by_subspace_iteration_or_refused, .timeout = 300)
{
    const char *a[] = {"cea.mu=[0.3]", "cea.sensitivities=false", "cea.track_modes=false", "output.vtu_modes=0"};
    const char *b[] = {"cea.mu=[0.3]", "cea.sensitivities=false", "cea.track_modes=false", "output.vtu_modes=0",
                       "contact.penalty_Pa_per_m=1.3e13"};
    static fe_cea_study sa, sb;
    static fe_cea_run ra, rb;
    fe_modes rz, half;
    sq_error e;
    char msg[512];
    int acc, i;
    double worst_f = 0, worst_r = 0;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", a, 4, &sa, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&sa, &ra, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", b, 5, &sb, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&sb, &rb, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    sb.modes.count_check = 1; /* the Sturm count proves the band complete */
    cr_assert_eq(fe_modes_ritz(&rb.contact.sys, &sb.modes, &ra.modes, 1e-4, &rz, &acc, NULL, NULL, NULL, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_expect_eq(rz.n, rb.modes.n, "subspace iteration %d modes, Lanczos %d", rz.n, rb.modes.n);
    for (i = 0; i < rz.n && i < rb.modes.n; i++) {
        worst_f = fmax(worst_f, fabs(rz.freq_hz[i] - rb.modes.freq_hz[i]) / rb.modes.freq_hz[i]);
        worst_r = fmax(worst_r, rz.residual[i]);
    }
    cr_expect(acc, "not accepted: worst residual %g, count %ld of %ld", worst_r, rz.count_inertia, rz.count_found);
    cr_expect(worst_f <= 1e-9, "frequencies off by %g", worst_f);
    cr_expect(worst_r <= 1e-4, "residual %g", worst_r);
    cr_expect(rz.count_inertia == rz.count_found && rz.count_found == rz.n, "Sturm count %ld, found %ld of %d",
              rz.count_inertia, rz.count_found, rz.n);
    cr_log_info("subspace iteration from the nearby model: %d modes in %d steps, worst frequency %.3g relative, "
                "worst residual %.3g", rz.n, rz.ritz_steps, worst_f, worst_r);
    fe_modes_free(&rz);
    half = ra.modes; /* the earlier solution's lower half only */
    half.n = ra.modes.n / 2;
    half.nguard = 0;
    cr_assert_eq(fe_modes_ritz(&rb.contact.sys, &sb.modes, &half, 1e-4, &rz, &acc, NULL, NULL, NULL, &e), SQ_OK);
    cr_expect(!acc, "accepted %d modes from %d earlier ones (worst residual %g)", rz.n, half.n, rz.n ? rz.residual[rz.n - 1] : 0);
    fe_modes_free(&rz);
    fe_cea_run_free(&ra);
    fe_cea_run_free(&rb);
    fe_cea_study_free(&sa);
    fe_cea_study_free(&sb);
}

/* An upper-triangle CSC of a tridiagonal n x n: d on the diagonal, o above it, an explicit zero
 * at (0, n-1) with corner set (a wider pattern, same values). */
static fe_csc *tridiagonal(fe_int n, double d, double o, int corner)
{
    fe_csc *a = sq_calloc(1, sizeof *a);
    fe_int j, nz = 0;
    cr_assert_not_null(a);
    a->n = n;
    a->p = sq_calloc((size_t)n + 1, sizeof *a->p);
    a->i = sq_malloc((size_t)(2 * n + 1) * sizeof *a->i);
    a->x = sq_malloc((size_t)(2 * n + 1) * sizeof *a->x);
    cr_assert(a->p && a->i && a->x);
    for (j = 0; j < n; j++) {
        if (corner && j == n - 1) { a->i[nz] = 0; a->x[nz++] = 0; }
        if (j > 0) { a->i[nz] = j - 1; a->x[nz++] = o; }
        a->i[nz] = j;
        a->x[nz++] = d + 1e-3 * (double)j;
        a->p[j + 1] = nz;
    }
    a->nnz = nz;
    return a;
}

/* fe_chol_factor_planned: the matrices of one pattern share one analysis (the plan is kept: the
 * same object after the second factorisation) and each solves as its own fresh factorisation
 * does (closed form check: A x = b with x recomputed by fe_chol_factor, to 1e-12); a matrix of
 * another pattern gets a plan of its own; a plan is no factor (a solve with it is refused). */
Test(fe_chol, one_analysis_serves_every_matrix_of_its_pattern)
{
    fe_csc *A = tridiagonal(200, 4, -1, 0), *B = tridiagonal(200, 9, 2.5, 0), *C = tridiagonal(200, 4, -1, 1);
    fe_chol *plan = NULL, *F = NULL, *G = NULL, *kept;
    double x[200], y[200];
    sq_error e;
    int i, k;
    sq_error_clear(&e);
    cr_assert_eq(fe_chol_factor_planned(&plan, A, &F, NULL, &e), SQ_OK);
    kept = plan;
    cr_assert_not_null(plan);
    fe_chol_free(&F);
    for (k = 0; k < 2; k++) { /* B on A's plan, then C (a wider pattern, same numbers as A) on its own */
        const fe_csc *M = k == 0 ? B : C;
        cr_assert_eq(fe_chol_factor_planned(&plan, M, &F, NULL, &e), SQ_OK);
        cr_assert_eq(fe_chol_factor(M, NULL, 0, &G, NULL, &e), SQ_OK);
        if (k == 0) cr_expect(plan == kept, "a matrix of the same pattern was analysed again");
        else cr_expect(plan != kept, "a wider pattern kept the narrower one's analysis");
        for (i = 0; i < 200; i++) x[i] = y[i] = sin(0.1 * i) + 1;
        cr_assert_eq(fe_chol_solve(F, x, 1, &e), SQ_OK);
        cr_assert_eq(fe_chol_solve(G, y, 1, &e), SQ_OK);
        for (i = 0; i < 200; i++) cr_expect(fabs(x[i] - y[i]) <= 1e-12 * fabs(y[i]), "%d: %.17g vs %.17g", i, x[i], y[i]);
        fe_chol_free(&F);
        fe_chol_free(&G);
    }
    cr_expect_neq(fe_chol_solve(plan, x, 1, &e), SQ_OK, "a solve with a plan (no numbers) was not refused");
    fe_chol_free(&plan);
    fe_csc_free(&A);
    fe_csc_free(&B);
    fe_csc_free(&C);
}

/* The assembly (a pattern from the elements' free DOFs, then each element's entries added into
 * it) against the elements applied one by one through the constraints: every column b of the
 * reduced K is T^T K_full T e_b (fe_internal_force, element by element), on the C3D20 link whose
 * tip is a kinematic coupling (its reference node's six columns take every tip node's rows: the
 * long columns). Only the upper triangle is stored; fe_csc_symv gives the whole column. The mass
 * keeps only the entries a nonzero element value reached: a consistent solid mass couples no two
 * directions, so away from the coupling M holds about a third of K's entries. */
Test(fe, the_assembled_stiffness_is_the_elements_through_the_constraints)
{
    fe_mesh *m = NULL;
    fe_dofmap *map = NULL;
    fe_bc_extra bc = {"NX0", -1, 1, 3, 0};
    fe_system sys;
    sq_error e;
    char msg[1200];
    double *q, *u, *r, *col, *ref, kmax = 0, worst = 0;
    fe_int b, k, nf, ncol = 0, cross = 0, refn = -1;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp("data/meshes/link_c3d20.inp", &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < m->nn; k++)
        if (m->nlabel[k] == 999999) refn = k;
    cr_assert(refn >= 0);
    cr_assert_eq(fe_dofmap_build(m, &bc, 1, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    nf = map->nfree;
    q = calloc((size_t)nf, sizeof *q);
    col = calloc((size_t)nf, sizeof *col);
    ref = calloc((size_t)nf, sizeof *ref);
    u = calloc((size_t)map->nfull, sizeof *u);
    r = calloc((size_t)map->nfull, sizeof *r);
    cr_assert(q && col && ref && u && r);
    for (k = 0; k < sys.K->nnz; k++) kmax = fmax(kmax, fabs(sys.K->x[k]));
    for (b = 0; b < nf; b++) {
        fe_int full = map->full_of[b];
        int coupled = full / 6 == refn; /* the reference node 999999 */
        if (!coupled && b % 53 != 0) continue; /* every reference DOF, and a spread of the others */
        memset(q, 0, (size_t)nf * sizeof *q);
        q[b] = 1;
        fe_csc_symv(sys.K, q, col);
        fe_expand(map, q, u);
        cr_assert_eq(fe_internal_force(m, map, u, r, &e), SQ_OK);
        memset(ref, 0, (size_t)nf * sizeof *ref);
        fe_restrict_add(map, r, ref);
        for (k = 0; k < nf; k++) worst = fmax(worst, fabs(col[k] - ref[k]));
        ncol++;
    }
    cr_expect(ncol > 60, "%lld columns checked", (long long)ncol);
    cr_expect(worst <= 1e-12 * kmax, "largest difference %.3g of max |K| %.3g", worst, kmax);
    for (b = 0; b < nf; b++) /* the mass: no stored entry between two directions of plain nodes */
        for (k = sys.M->p[b]; k < sys.M->p[b + 1]; k++) {
            fe_int fa = map->full_of[sys.M->i[k]], fb = map->full_of[b];
            if (fa / 6 != refn && fb / 6 != refn && fa % 6 != fb % 6) cross++;
        }
    cr_expect_eq(cross, 0, "%lld mass entries couple two directions", (long long)cross);
    cr_expect(sys.M->nnz < sys.K->nnz / 2, "M %lld, K %lld entries", (long long)sys.M->nnz, (long long)sys.K->nnz);
    free(q);
    free(col);
    free(ref);
    free(u);
    free(r);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}
