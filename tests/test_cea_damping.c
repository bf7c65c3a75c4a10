/* test_cea_damping.c: structural damping per material in the CEA (the hysteretic complex
 * stiffness K + i K_eta): a lone mode's closed-form decay, the modal damping against each part's
 * strain energy, and the disc-pad benchmark's unstable set with and without the default damping. */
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
#include "meshgen.h"

/* ---- structural damping per material (issue 18 item 4) ------------------------------------- */
/* A clamped steel block with one loss factor eta (the deck's *DAMPING, STRUCTURAL=) and no
 * friction: every mode is a lone hysteretic oscillator, m x'' + k (1 + i eta) x = 0, whose root
 * is lambda = i w sqrt(1 + i eta) (Re = -eta w / 2 to first order). Checked for the twelve lowest
 * modes to 1e-9 of |lambda|, and that no mode grows (the mirror roots, Im < 0, are not modes). */
Test(fe_cea, a_lone_mode_with_a_loss_factor_decays_at_minus_eta_omega_over_two, .timeout = 120)
{
    mg_spec sp = {"C3D8", {8, 2, 2}, 0, 1.0, 0.1, 0.1, 2.1e11, 0.3, 7850, 0};
    const double eta = 0.02;
    char dbuf[1024], path[1200], msg[1024], *text, *sec;
    const char *dir = th_tmpdir("struct_damp", dbuf);
    fe_bc_extra bc = {"NX0", -1, 1, 3, 0};
    fe_mesh *m = NULL;
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts mo;
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL, NULL};
    fe_cea_mode cm[64];
    double *c = NULL;
    sq_error e;
    FILE *f;
    int n = 0, i, k, checked = 0;
    snprintf(path, sizeof path, "%s/block.inp", dir);
    cr_assert_not_null(f = fopen(path, "w"));
    cr_assert(mg_write(f, &sp) > 0);
    fclose(f);
    cr_assert_not_null(text = th_read(path));
    cr_assert_not_null(sec = strstr(text, "*SOLID SECTION"));
    {
        char *patched = malloc(strlen(text) + 64);
        cr_assert_not_null(patched);
        snprintf(patched, strlen(text) + 64, "%.*s*DAMPING, STRUCTURAL=%g\n%s", (int)(sec - text), text, eta, sec);
        cr_assert_not_null(th_write(dir, "block.inp", patched));
        free(patched);
    }
    free(text);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(m->nmat, 1);
    cr_expect_eq(m->mat[0].eta, eta, "*DAMPING read as %g", m->mat[0].eta);
    cr_assert_eq(fe_dofmap_build(m, &bc, 1, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_modes_opts_defaults(&mo);
    mo.count = 12;
    cr_assert_eq(fe_modes_solve(&sys, &mo, &md, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_structural_modal(m, map, &md, &c, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_not_null(c);
    o.cstruct = c;
    cr_assert_eq(fe_cea_solve(&md, map, NULL, 0, 0.0, &o, cm, &n, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < n; k++) {
        double bd = HUGE_VAL;
        double complex lam = cm[k].real_per_s + I * 2 * SQ_PI * cm[k].freq_hz, lh = 0;
        cr_expect(!cm[k].unstable, "%.2f Hz grows at %g 1/s", cm[k].freq_hz, cm[k].real_per_s);
        for (i = 0; i < md.n; i++) { /* its real mode: the closed-form root nearest */
            double complex l2 = I * sqrt(md.omega2[i]) * csqrt(1 + I * eta);
            if (cabs(l2 - lam) < bd) {
                bd = cabs(l2 - lam);
                lh = l2;
            }
        }
        cr_expect(bd <= 1e-9 * cabs(lh), "%.3f Hz: lambda %.12g %+.12gi, i w sqrt(1 + i eta) = %.12g %+.12gi",
                  cm[k].freq_hz, creal(lam), cimag(lam), creal(lh), cimag(lh));
        cr_expect(fabs(creal(lh) + eta * cimag(lh) / 2) <= 1e-4 * fabs(creal(lh)), "first order: %g", creal(lh));
        checked++;
    }
    cr_expect_eq(checked, md.n, "%d of %d modes", checked, md.n);
    free(c);
    fe_modes_free(&md);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* Three parts with their own loss factors (the disc-pad benchmark's grey iron, lining, steel): the
 * modal hysteretic stiffness's diagonal is each mode's strain energy in the parts weighted by their
 * loss factors, h_ii = sum_p eta_p phi_i^T K_p phi_i, with each part's strain energy from its own
 * element loop (fe_part_apply), to 1e-9 of the largest; it is symmetric. */
Test(fe_cea, the_modal_damping_is_the_parts_strain_energy_times_their_loss_factors, .timeout = 120)
{
    const char *sets[] = {"cea.mu=[0.3]", "cea.sensitivities=false", "output.vtu_modes=0",
                          "damping.loss_factors=[{material: GREY_IRON, eta: 0.003}, {material: LINING, eta: 0.1}, "
                          "{material: STEEL, eta: 0.001}]"};
    const char *part[3] = {"EDISC", "ELINING", "EBACK"};
    const double eta[3] = {0.003, 0.1, 0.001};
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[1024];
    int i, j, p, nm;
    double cmax = 0;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 4, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_not_null(r.cstruct);
    nm = r.modes.n;
    for (i = 0; i < nm * nm; i++) cmax = fmax(cmax, fabs(r.cstruct[i]));
    {
        const fe_mesh *m = s.base.mesh;
        const fe_dofmap *map = r.dofs;
        int *part_of = malloc((size_t)m->ne * sizeof *part_of);
        double *u = calloc((size_t)map->nfull, sizeof *u), *y = calloc((size_t)map->nfull, sizeof *y);
        cr_assert(part_of && u && y);
        for (i = 0; i < nm; i++) {
            double want = 0;
            fe_int f2;
            for (f2 = 0; f2 < map->nfull; f2++) u[f2] = 0;
            for (f2 = 0; f2 < map->nfree; f2++) y[f2] = r.modes.phi[(size_t)i * map->nfree + f2];
            fe_expand(map, y, u);
            for (f2 = 0; f2 < map->nfull; f2++) u[f2] -= map->g[f2];
            for (p = 0; p < 3; p++) {
                const fe_set *es = fe_mesh_elset(m, part[p]);
                fe_int k2;
                double U = 0;
                cr_assert_not_null(es);
                for (k2 = 0; k2 < m->ne; k2++) part_of[k2] = -1;
                for (k2 = 0; k2 < es->n; k2++) part_of[es->items[k2]] = 0;
                for (f2 = 0; f2 < map->nfull; f2++) y[f2] = 0;
                cr_assert_eq(fe_part_apply(m, part_of, 0, u, y, &e), SQ_OK);
                for (f2 = 0; f2 < map->nfull; f2++) U += u[f2] * y[f2];
                want += eta[p] * U;
            }
            cr_expect(fabs(r.cstruct[(size_t)i * nm + i] - want) <= 1e-9 * cmax, "mode %d (%.1f Hz): h_ii %.12g, sum eta U %.12g",
                      i + 1, r.modes.freq_hz[i], r.cstruct[(size_t)i * nm + i], want);
            for (j = 0; j < nm; j++)
                cr_expect_eq(r.cstruct[(size_t)i * nm + j], r.cstruct[(size_t)j * nm + i]);
        }
        free(part_of);
        free(u);
        free(y);
    }
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* The disc-pad benchmark's unstable set with its configs' loss factors (grey iron 0.003, steel
 * 0.001, lining 0.1) and without (damping.material=false), per mu 0.2 ... 0.6 as README.md states
 * it: damping removes every pair growing slower than about 6 1/s undamped (the 7.5, 10.9 and
 * 13.6 kHz pairs at +0.9 to +9.9 1/s) and all of mu = 0.2; what remains grows more slowly. */
Test(fe_cea, disc_pad_unstable_set_with_and_without_the_default_damping, .timeout = 120)
{
    static const int want[2][5] = {{0, 4, 4, 5, 6}, {7, 9, 9, 10, 11}};
    const char *undamped[] = {"cea.sensitivities=false", "damping.material=false"};
    int v, i, k;
    double grow[2][5];
    for (v = 0; v < 2; v++) {
        fe_cea_study s;
        fe_cea_run r;
        sq_error e;
        char msg[1024];
        sq_error_clear(&e);
        cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", undamped, v ? 2 : 1, &s, &e), SQ_OK,
                     "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(r.nmu, 5);
        for (i = 0; i < 5; i++) {
            int nu = 0;
            grow[v][i] = 0;
            for (k = 0; k < r.ncmodes[i]; k++)
                if (r.cmodes[i][k].unstable && r.cmodes[i][k].freq_hz > 0) {
                    nu++;
                    grow[v][i] = fmax(grow[v][i], r.cmodes[i][k].real_per_s);
                }
            cr_expect_eq(nu, want[v][i], "%s, mu %.1f: %d unstable", v ? "undamped" : "damped", s.mu[i], nu);
        }
        fe_cea_run_free(&r);
        fe_cea_study_free(&s);
    }
    for (i = 1; i < 5; i++)
        cr_expect(grow[0][i] < grow[1][i], "mu index %d: the fastest grows at %g damped, %g undamped", i, grow[0][i],
                  grow[1][i]);
}

/* Loss factors per element set (issue 18 item 4: the joints' elastomer bushes): a mass on two
 * axial springs in two element sets, each with its own loss factor given to the set
 * (fe_mesh_set_eta, what damping.loss_factors' elset does), no material. The hysteretic system
 * m x'' + (K1 (1 + i eta1) + K2 (1 + i eta2)) x = 0 has lambda^2 = -mu / m, mu the eigenvalues of
 * the complex 2 x 2 matrix A = K1 (1 + i eta1) + K2 (1 + i eta2): tr/2 +- sqrt(tr^2/4 - det). The
 * CEA's two roots equal it to 1e-9 of |lambda|; without the sets' loss factors the roots are
 * undamped (Re = 0 to 1e-9 |lambda|). */
Test(fe_cea, an_element_sets_loss_factor_damps_its_springs_at_the_closed_form)
{
    const double m = 0.5, k1 = 2e6, k2 = 5e5, a1 = 20 * SQ_PI / 180, a2 = 110 * SQ_PI / 180, eta1 = 0.1, eta2 = 0.3;
    char dbuf[1024], text[2048], msg[1024];
    const char *dir = th_tmpdir("set_damp", dbuf), *path;
    fe_mesh *mesh = NULL;
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts mo;
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL, NULL};
    fe_cea_mode cm[8];
    double *c = NULL, K1[4], K2[4];
    double complex A[4], tr, det, mu[2];
    sq_error e;
    int n = 0, k, pass;
    snprintf(text, sizeof text,
             "*NODE\n1, 0, 0, 0\n2, %.15g, %.15g, 0\n3, %.15g, %.15g, 0\n"
             "*ELEMENT, TYPE=SPRINGA, ELSET=BUSH_A\n1, 1, 2\n*ELEMENT, TYPE=SPRINGA, ELSET=BUSH_B\n2, 1, 3\n"
             "*ELEMENT, TYPE=MASS, ELSET=PAD\n3, 1\n*SPRING, ELSET=BUSH_A\n%.15g\n*SPRING, ELSET=BUSH_B\n%.15g\n"
             "*MASS, ELSET=PAD\n%.15g\n*BOUNDARY\n2, 1, 3\n3, 1, 3\n1, 3, 3\n",
             0.1 * cos(a1), 0.1 * sin(a1), 0.1 * cos(a2), 0.1 * sin(a2), k1, k2, m);
    path = th_write(dir, "bush.inp", text);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &mesh, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_mesh_set_eta(mesh, "NO_SUCH_SET", 0.1, &e), -1, "an unknown set is refused");
    cr_assert_eq(fe_dofmap_build(mesh, NULL, 0, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(map->nfree, 2);
    cr_assert_eq(fe_assemble(mesh, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_modes_opts_defaults(&mo);
    mo.count = 2;
    cr_assert_eq(fe_modes_solve(&sys, &mo, &md, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(md.n, 2);
    K1[0] = k1 * cos(a1) * cos(a1), K1[1] = K1[2] = k1 * cos(a1) * sin(a1), K1[3] = k1 * sin(a1) * sin(a1);
    K2[0] = k2 * cos(a2) * cos(a2), K2[1] = K2[2] = k2 * cos(a2) * sin(a2), K2[3] = k2 * sin(a2) * sin(a2);
    for (pass = 0; pass < 2; pass++) { /* without, then with the sets' loss factors */
        double e1 = pass ? eta1 : 0, e2 = pass ? eta2 : 0;
        if (pass) {
            cr_assert_eq(fe_mesh_set_eta(mesh, "BUSH_A", eta1, &e), SQ_OK);
            cr_assert_eq(fe_mesh_set_eta(mesh, "BUSH_B", eta2, &e), SQ_OK);
            cr_assert_eq(mesh->elabel[0], 1);
            cr_expect_eq(fe_element_eta(mesh, 0), eta1, "spring 1 (BUSH_A) has %g", fe_element_eta(mesh, 0));
        }
        free(c);
        c = NULL;
        cr_assert_eq(fe_cea_structural_modal(mesh, map, &md, &c, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_expect((c != NULL) == pass, "the modal loss matrix exists with the sets' loss factors only");
        o.cstruct = c;
        cr_assert_eq(fe_cea_solve(&md, map, NULL, 0, 0.0, &o, cm, &n, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(n, 2, "%d roots", n);
        for (k = 0; k < 4; k++) A[k] = K1[k] * (1 + I * e1) + K2[k] * (1 + I * e2);
        tr = A[0] + A[3];
        det = A[0] * A[3] - A[1] * A[2];
        mu[0] = tr / 2 - csqrt(tr * tr / 4 - det);
        mu[1] = tr / 2 + csqrt(tr * tr / 4 - det);
        for (k = 0; k < 2; k++) {
            double complex lam = cm[k].real_per_s + I * 2 * SQ_PI * cm[k].freq_hz, best = 0;
            double bd = HUGE_VAL;
            int j;
            for (j = 0; j < 2; j++) { /* the root with Im >= 0 of lambda^2 = -mu/m */
                double complex l = csqrt(-mu[j] / m);
                if (cimag(l) < 0) l = -l;
                if (cabs(l - lam) < bd) bd = cabs(l - lam), best = l;
            }
            cr_expect(bd <= 1e-9 * cabs(best), "pass %d, root %d: %.12g %+.12gi, closed form %.12g %+.12gi", pass, k,
                      creal(lam), cimag(lam), creal(best), cimag(best));
            if (pass) cr_expect(creal(lam) < 0, "a damped root decays (%g 1/s)", creal(lam));
        }
    }
    free(c);
    fe_modes_free(&md);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&mesh);
}

/* The study's damping.loss_factors entries name a material or an element set, one of the two: an
 * unknown set, both, or neither is refused at the entry's key, naming what was given. */
Test(fe_cea, a_loss_factor_names_one_material_or_one_element_set)
{
    static const char *const bad[3][2] = {
        {"damping.loss_factors=[{elset: NO_SUCH_SET, eta: 0.1}]", "damping.loss_factors[0].elset = NO_SUCH_SET"},
        {"damping.loss_factors=[{material: STEEL, elset: EBACK, eta: 0.1}]", "damping.loss_factors[0]"},
        {"damping.loss_factors=[{eta: 0.1}]", "damping.loss_factors[0]"}};
    fe_cea_study s;
    sq_error e;
    char msg[1024];
    int i;
    for (i = 0; i < 3; i++) {
        sq_error_clear(&e);
        cr_expect_neq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", &bad[i][0], 1, &s, &e), SQ_OK, "%s accepted",
                      bad[i][0]);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, bad[i][1]) != NULL, "%s: %s", bad[i][0], msg);
        if (e.status == SQ_OK) fe_cea_study_free(&s);
    }
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml",
                                   (const char *[]){"damping.loss_factors=[{elset: EBACK, eta: 0.25}]"}, 1, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    {
        const fe_set *es = fe_mesh_elset(s.base.mesh, "EBACK");
        cr_assert_not_null(es);
        cr_expect_eq(fe_element_eta(s.base.mesh, es->items[0]), 0.25);
    }
    fe_cea_study_free(&s);
}
