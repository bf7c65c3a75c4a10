/* test_cea.c: friction linearisation and the modal CEA of the FE engine, on the two-DOF
 * pad-on-belt model built from FE springs, a point mass and one contact pair: the critical mu
 * and the eigenvalues against the closed form (the same formulas as the lumped model's test);
 * the disc-pad study: the clamp force's balance, bad input named at its key, materials replaced,
 * friction damping, the stability map, the complex vectors, the gyroscopic terms, the budgets.
 * Against other codes and the unreduced problem: test_cea_reference.c; damping:
 * test_cea_damping.c. */
#include <criterion/criterion.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe.h"
#include "helpers.h"

typedef struct belt { double m, k1, a1, k2, a2, k3, c; } belt;

/* The deck: pad node 1 with mass m, springs to anchors 2 and 3 along (cos a_i, sin a_i), a belt
 * point 4 below it; everything but the pad's x and y is held. */
static fe_mesh *belt_mesh(const belt *b)
{
    char dbuf[1024], text[2048], msg[1024];
    const char *dir = th_tmpdir("belt", dbuf), *path;
    fe_mesh *m = NULL;
    sq_error e;
    double a1 = b->a1 * SQ_PI / 180, a2 = b->a2 * SQ_PI / 180;
    snprintf(text, sizeof text,
             "*NODE\n1, 0, 0, 0\n2, %.15g, %.15g, 0\n3, %.15g, %.15g, 0\n4, 0, -0.01, 0\n"
             "*ELEMENT, TYPE=SPRINGA, ELSET=S1\n1, 1, 2\n*ELEMENT, TYPE=SPRINGA, ELSET=S2\n2, 1, 3\n"
             "*ELEMENT, TYPE=MASS, ELSET=PAD\n3, 1\n*SPRING, ELSET=S1\n%.15g\n*SPRING, ELSET=S2\n%.15g\n"
             "*MASS, ELSET=PAD\n%.15g\n*BOUNDARY\n2, 1, 3\n3, 1, 3\n4, 1, 3\n1, 3, 3\n",
             0.1 * cos(a1), 0.1 * sin(a1), 0.1 * cos(a2), 0.1 * sin(a2), b->k1, b->k2, b->m);
    path = th_write(dir, "belt.inp", text);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return m;
}

/* Real modes of K + K_n and the contact pair: slave pad, master the belt point, n = +y, t = +x. */
static void belt_setup(const belt *b, fe_mesh **m, fe_dofmap **map, fe_modes *md, fe_contact_pair *p)
{
    fe_system sys;
    fe_modes_opts o;
    *m = belt_mesh(b);
    cr_assert_eq(fe_dofmap_build(*m, NULL, 0, map, NULL), SQ_OK);
    cr_assert_eq((*map)->nfree, 2);
    cr_assert_eq(fe_assemble(*m, *map, 1, NULL, &sys, NULL, NULL), SQ_OK);
    memset(p, 0, sizeof *p);
    p->slave = fe_mesh_node(*m, 1);
    p->nm = 1;
    p->master[0] = fe_mesh_node(*m, 4);
    p->w[0] = 1;
    p->n[1] = 1;
    p->t[0] = 1;
    p->kn = b->k3;
    cr_assert_eq(fe_contact_add_normal(&sys.K, *map, p, 1, NULL), SQ_OK);
    fe_modes_opts_defaults(&o);
    o.count = 2;
    cr_assert_eq(fe_modes_solve(&sys, &o, md, NULL, NULL), SQ_OK);
    cr_assert_eq(md->n, 2);
    fe_system_free(&sys);
}

/* closed form (tests/test_belt.c): D(mu) = (K11 - K22)^2 + 4 k12 (k12 + mu k3),
 * critical where D = -2 c^2 (K11 + K22) / m */
static double mu_closed(const belt *b)
{
    double a1 = b->a1 * SQ_PI / 180, a2 = b->a2 * SQ_PI / 180;
    double K11 = b->k1 * cos(a1) * cos(a1) + b->k2 * cos(a2) * cos(a2);
    double k12 = b->k1 * cos(a1) * sin(a1) + b->k2 * cos(a2) * sin(a2);
    double K22 = b->k1 * sin(a1) * sin(a1) + b->k2 * sin(a2) * sin(a2) + b->k3;
    double target = -2 * b->c * b->c * (K11 + K22) / b->m;
    return (target - (K11 - K22) * (K11 - K22) - 4 * k12 * k12) / (4 * k12 * b->k3);
}

static double critical_mu(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p,
                          const fe_cea_opts *o)
{
    double lo = 0, hi = 2;
    int it;
    for (it = 0; it < 80; it++) {
        double mid = 0.5 * (lo + hi);
        fe_cea_mode modes[4];
        int n, k, un = 0;
        cr_assert_eq(fe_cea_solve(md, map, p, 1, mid, o, modes, &n, NULL), SQ_OK);
        for (k = 0; k < n; k++) un |= modes[k].unstable;
        if (un) hi = mid;
        else lo = mid;
    }
    return 0.5 * (lo + hi);
}

Test(fe_cea, pad_on_belt_from_fe_elements_gives_closed_form_critical_mu)
{
    belt b = {1.0, 1.0e6, 30, 2.0e6, 150, 2.0e6, 0};
    fe_mesh *m;
    fe_dofmap *map;
    fe_modes md;
    fe_contact_pair p;
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL, NULL};
    double mu_x = mu_closed(&b), mu_c;
    belt_setup(&b, &m, &map, &md, &p);
    mu_c = critical_mu(&md, map, &p, &o);
    cr_expect(fabs(mu_c - mu_x) < 1e-6 * mu_x, "undamped mu_c %.10f vs closed form %.10f", mu_c, mu_x);
    /* mass-proportional damping C = alpha M = c I with c = alpha m: the damped closed form */
    b.c = 25;
    o.rayleigh_alpha = b.c / b.m;
    mu_c = critical_mu(&md, map, &p, &o);
    mu_x = mu_closed(&b);
    cr_expect(fabs(mu_c - mu_x) < 1e-6 * mu_x, "damped mu_c %.10f vs closed form %.10f", mu_c, mu_x);
    fe_modes_free(&md);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

Test(fe_cea, pad_on_belt_eigenvalues_match_closed_form)
{
    belt b = {0.4, 8e5, 40, 1.5e6, 135, 1.2e6, 0};
    fe_mesh *m;
    fe_dofmap *map;
    fe_modes md;
    fe_contact_pair p;
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL, NULL};
    fe_cea_mode modes[4];
    int n, i, j;
    double mu = 0.9, a1 = b.a1 * SQ_PI / 180, a2 = b.a2 * SQ_PI / 180;
    double K11 = b.k1 * cos(a1) * cos(a1) + b.k2 * cos(a2) * cos(a2);
    double k12 = b.k1 * cos(a1) * sin(a1) + b.k2 * cos(a2) * sin(a2);
    double K22 = b.k1 * sin(a1) * sin(a1) + b.k2 * sin(a2) * sin(a2) + b.k3;
    double complex disc = csqrt((K11 - K22) * (K11 - K22) + 4 * k12 * (k12 + mu * b.k3));
    double complex kap[2] = {0.5 * (K11 + K22 - disc), 0.5 * (K11 + K22 + disc)};
    belt_setup(&b, &m, &map, &md, &p);
    cr_assert_eq(fe_cea_solve(&md, map, &p, 1, mu, &o, modes, &n, NULL), SQ_OK);
    cr_assert_eq(n, 2);
    for (i = 0; i < 2; i++) { /* undamped: lambda = +- i sqrt(kappa / m) */
        double complex lam = I * csqrt(kap[i] / b.m);
        int found = 0;
        if (cimag(lam) < 0) lam = -lam;
        for (j = 0; j < 2; j++)
            if (fabs(modes[j].freq_hz - cimag(lam) / (2 * SQ_PI)) < 1e-8 * cabs(lam) &&
                fabs(fabs(modes[j].real_per_s) - fabs(creal(lam))) < 1e-8 * cabs(lam))
                found = 1;
        cr_expect(found, "closed-form lambda %g%+gi not found", creal(lam), cimag(lam));
    }
    { /* flutter exactly when the discriminant is negative */
        double D = (K11 - K22) * (K11 - K22) + 4 * k12 * (k12 + mu * b.k3);
        cr_expect((modes[0].unstable || modes[1].unstable) == (D < 0), "D = %g", D);
    }
    fe_modes_free(&md);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

Test(fe_cea, friction_outside_range_is_an_error)
{
    fe_modes md = {0};
    double w2 = 1, ph[1] = {1}, f = 1;
    fe_cea_mode modes[2];
    int n;
    sq_error e;
    md.n = 1;
    md.nfree = 1;
    md.omega2 = &w2;
    md.freq_hz = &f;
    md.phi = ph;
    sq_error_clear(&e);
    cr_expect_eq(fe_cea_solve(&md, NULL, NULL, 0, 2.5, NULL, modes, &n, &e), SQ_ERR_INPUT);
    cr_expect(strstr(e.expected, "[0, 2]") != NULL);
}

/* The disc-pad benchmark: the pad's contact forces carry the brake pressure's resultant (0.5 %);
 * at mu = 0 the complex modes are the real modes of the pressed system, none unstable. */
#include "fe/fe_study.h"

Test(fe_cea, disc_pad_contact_balances_the_clamp_force_and_mu_zero_is_stable, .timeout = 120)
{
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[1024];
    /* undamped: at mu = 0 the complex modes are the real ones */
    const char *sets[] = {"cea.mu=[0.0, 0.5]", "cea.modes=30", "damping.material=false"};
    int k;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 3, &s, &e), SQ_OK,
                 "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(fabs(r.stats.normal_force - r.applied_force) < 0.005 * r.applied_force, "%g vs %g N",
              r.stats.normal_force, r.applied_force);
    /* 1 MPa on the backplate: the mean pad pressure is 1 MPa (same area top and bottom) */
    cr_expect(fabs(r.stats.mean_pressure - 1e6) < 0.005e6, "mean %g Pa", r.stats.mean_pressure);
    cr_expect(r.stats.contact_ratio > 0.5 && r.stats.contact_ratio <= 1.0);
    cr_assert_eq(r.ncmodes[0], r.modes.n);
    for (k = 0; k < r.ncmodes[0]; k++) {
        cr_expect(!r.cmodes[0][k].unstable, "mode %d unstable at mu = 0", k);
        cr_expect(fabs(r.cmodes[0][k].freq_hz - r.modes.freq_hz[k]) < 1e-6 * r.modes.freq_hz[k]);
    }
    {
        int nu = 0;
        for (k = 0; k < r.ncmodes[1]; k++) nu += r.cmodes[1][k].unstable;
        cr_expect(nu > 0, "friction couples modes at mu = 0.5");
    }
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

Test(fe_cea, disc_pad_bad_inputs_name_the_key)
{
    fe_cea_study s;
    sq_error e;
    char msg[1024];
    struct { const char *set, *expect; } cases[] = {
        {"sets.pressure_surface=SBACK", "sets.pressure_surface = SBACK, expected a *SURFACE of the mesh"},
        {"cea.mu=[0.3, 2.5]", "cea.mu[1] = 2.5, expected in [0, 2]"},
        {"disc.axis_direction=[0, 0, 0]", "disc.axis_direction, expected a non-zero vector"},
        {"materials=[{name: LINNG, elastic: [1e9, 0.3]}]", "materials[0].name = LINNG, expected a *MATERIAL of the mesh"},
        {"materials=[{name: LINING, elastic: [1e9, 0.6]}]", "materials[0].elastic, expected the constants of a stable elastic solid: LINING, E = 1e+09, nu = 0.6"},
        {"materials=[{name: LINING, elastic: [1e9]}]", "materials[0].elastic, expected the constants of a stable elastic solid: LINING, expected 2 values (got 1)"},
        {"materials=[{name: LINING, elastic: [1e9, 0.3], engineering_constants: [1, 1, 1, 0, 0, 0, 1, 1, 1]}]",
         "materials[0].engineering_constants, expected elastic or engineering_constants, not both"},
        /* a misspelt set is refused when the study loads, whether or not a mode grows */
        {"energy.element_sets=EDISC, ELINNG", "energy.element_sets = ELINNG, expected an *ELSET of the mesh"},
        {"cea.arpack_max_restarts=0", "cea.arpack_max_restarts = 0, expected"},
        {"cea.modes_method=lanczos", "cea.modes_method = lanczos, expected one of block or arpack"},
        {"cea.modes_block=65", "cea.modes_block = 65, expected in [0, 64]"},
        {"output.mode_shape_nodes=-1", "output.mode_shape_nodes = -1, expected"},
        /* a loss factor of a material the deck lacks, and one out of range */
        {"damping.loss_factors=[{material: GREY_IRON, eta: 0.003}, {material: GRAY_IRON, eta: 0.003}]",
         "damping.loss_factors[1].material = GRAY_IRON, expected a *MATERIAL of the mesh"},
        {"damping.loss_factors=[{material: LINING, eta: -0.1}]", "damping.loss_factors[0].eta = -0.1, expected"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sq_error_clear(&e);
        cr_expect_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", &cases[i].set, 1, &s, &e),
                     SQ_ERR_INPUT, "case %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, cases[i].expect) != NULL, "case %zu:\n  got      %s\n  expected %s", i, msg, cases[i].expect);
    }
}

/* materials: the config's constants replace the deck's. A closed-form scaling law checks it on the
 * disc-pad benchmark: with every material's E and the contact penalty x4 the pressed system's K is
 * x4 (the same pressure closes the same points), with every density x4 M is x4, so each real mode's
 * frequency doubles or halves; to 1e-8 (the eigen-solver's residual). */
Test(fe_cea, materials_replace_the_decks_constants, .timeout = 120)
{
    const char *base[] = {"cea.mu=[0.3]", "cea.modes=12", "output.vtu_modes=0"};
    const char *stiff[] = {"cea.mu=[0.3]", "cea.modes=12", "output.vtu_modes=0", "contact.penalty_Pa_per_m=4e13",
                           "materials=[{name: GREY_IRON, elastic: [4.6e11, 0.26]}, {name: LINING, elastic: [2.0e10, 0.25]},"
                           " {name: STEEL, elastic: [8.4e11, 0.3]}]"};
    const char *heavy[] = {"cea.mu=[0.3]", "cea.modes=12", "output.vtu_modes=0",
                           "materials=[{name: GREY_IRON, density_kg_per_m3: 28800}, {name: LINING, density_kg_per_m3: 10000},"
                           " {name: STEEL, density_kg_per_m3: 31400}]"};
    const char *const *sets[3] = {base, stiff, heavy};
    const int nsets[3] = {3, 5, 4};
    const double ratio[3] = {1, 2, 0.5};
    double f0[12];
    int v, k, n0 = 0;
    for (v = 0; v < 3; v++) {
        fe_cea_study s;
        fe_cea_run r;
        sq_error e;
        char msg[1024];
        sq_error_clear(&e);
        cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets[v], nsets[v], &s, &e), SQ_OK,
                     "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        if (v == 0) {
            n0 = r.modes.n;
            for (k = 0; k < n0; k++) f0[k] = r.modes.freq_hz[k];
        } else {
            cr_expect_eq(r.modes.n, n0);
            for (k = 0; k < n0 && k < r.modes.n; k++)
                cr_expect(fabs(r.modes.freq_hz[k] - ratio[v] * f0[k]) < 1e-8 * ratio[v] * f0[k],
                          "variant %d mode %d: %.10g Hz against %.10g x %.10g", v, k, r.modes.freq_hz[k], ratio[v], f0[k]);
        }
        fe_cea_run_free(&r);
        fe_cea_study_free(&s);
    }
}

/* Friction damping: with springs along x and y (no mode coupling: K is triangular) a falling
 * friction curve adds dmu/dv N0 to the x damping, so the x mode has Re(lambda) = -(c + dmu/dv N0) / 2m
 * and goes unstable once dmu/dv N0 < -c. */
Test(fe_cea, friction_damping_from_the_slope_of_mu)
{
    belt b = {0.5, 4.0e5, 0, 9.0e5, 90, 1.0e6, 0};
    fe_mesh *m;
    fe_dofmap *map;
    fe_modes md;
    fe_contact_pair p;
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL, NULL};
    fe_cea_mode modes[4];
    const double c = 3.0, N0 = 200, slope = -0.05; /* s/m */
    double fx = sqrt(b.k1 / b.m) / (2 * SQ_PI);
    int n, k, found = 0;
    belt_setup(&b, &m, &map, &md, &p);
    o.rayleigh_alpha = c / b.m;
    p.N0 = N0;
    p.dmu_dv = slope;
    cr_assert_eq(fe_cea_solve(&md, map, &p, 1, 0.4, &o, modes, &n, NULL), SQ_OK);
    for (k = 0; k < n; k++)
        if (fabs(modes[k].freq_hz - fx) < 0.01 * fx) {
            double re = -(c + slope * N0) / (2 * b.m);
            cr_expect(fabs(modes[k].real_per_s - re) < 1e-8 * fabs(re), "Re %.12g vs %.12g (%.2e)", modes[k].real_per_s, re,
                      fabs(modes[k].real_per_s - re) / fabs(re));
            cr_log_info("falling friction: Re %.12g 1/s against the closed form -(c + N dmu/dv) / 2m = %.12g (%.2e)",
                        modes[k].real_per_s, re, fabs(modes[k].real_per_s - re) / fabs(re));
            cr_expect(modes[k].unstable, "falling friction: negative damping");
            found = 1;
        }
    cr_expect(found, "x mode at %g Hz not found", fx);
    fe_modes_free(&md);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

static int map_count(const fe_cea_run *r, double p, double v)
{
    int q, n = 0;
    for (q = 0; q < r->nmap; q++)
        if (r->map[q][1] == p && r->map[q][2] == v) n++;
    return n;
}

/* The stability map: with a constant mu the linear contact makes the unstable set independent of
 * pressure and speed; with a falling mu(v) the low speed has at least as many unstable modes. */
Test(fe_cea, stability_map_over_pressure_and_speed, .timeout = 120)
{
    const char *flat[] = {"cea.mu=[0.3]", "cea.modes=20", "map.enabled=true", "map.pressure_MPa=[0.5, 1.5]",
                          "map.speed_kmh=[0.04, 0.4]", "damping.modal_ratio=0.02"};
    const char *falling[] = {"cea.mu=[0.3]", "cea.modes=20", "map.enabled=true", "map.pressure_MPa=[0.5, 1.5]",
                             "map.speed_kmh=[0.04, 0.4]", "damping.modal_ratio=0.02",
                             "friction.static_excess=0.15", "friction.stribeck_velocity_m_per_s=0.005"};
    fe_cea_study s;
    fe_cea_run r;
    int n0;
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", flat, 6, &s, NULL), SQ_OK);
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, NULL), SQ_OK);
    n0 = map_count(&r, 0.5, 0.04);
    cr_expect(map_count(&r, 1.5, 0.04) == n0 && map_count(&r, 0.5, 0.4) == n0 && map_count(&r, 1.5, 0.4) == n0,
              "constant mu: the unstable set depends on p or v");
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", falling, 8, &s, NULL), SQ_OK);
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, NULL), SQ_OK);
    cr_expect(map_count(&r, 1.5, 0.04) >= map_count(&r, 1.5, 0.4), "falling friction: low speed less stable");
    cr_expect(map_count(&r, 1.5, 0.04) > n0, "negative friction damping adds unstable modes (%d vs %d)",
              map_count(&r, 1.5, 0.04), n0);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* The complex modal coordinates solve the modal quadratic eigenproblem:
 * (lambda^2 I + lambda C + W^2 + k_f) q = 0, with k_f = mu kn (a_t.phi_i)(b.phi_j). */
Test(fe_cea, complex_mode_vectors_solve_the_quadratic_eigenproblem)
{
    belt b = {1.0, 1.0e6, 30, 2.0e6, 150, 2.0e6, 0};
    fe_mesh *m;
    fe_dofmap *map;
    fe_modes md;
    fe_contact_pair p;
    fe_cea_opts o = {5.0, 0, 0, NULL, 0, NULL, NULL};
    fe_cea_mode modes[4];
    double complex q[16];
    int n, k, checked = 0;
    const double mu = 0.5;
    belt_setup(&b, &m, &map, &md, &p);
    cr_assert_eq(fe_cea_solve_vectors(&md, map, &p, 1, mu, &o, modes, &n, q, NULL), SQ_OK);
    for (k = 0; k < n; k++) {
        double complex lam = modes[k].real_per_s + I * 2 * SQ_PI * modes[k].freq_hz, r[2], *qq = q + 2 * modes[k].index;
        double kf[4], am[2], bm[2], res = 0, scale = 0;
        int i, j;
        for (i = 0; i < 2; i++) { /* the pair's projections: a_t = t (slave only), b = n */
            const double *ph = md.phi + (size_t)i * md.nfree;
            am[i] = ph[0];
            bm[i] = ph[1];
        }
        for (i = 0; i < 2; i++)
            for (j = 0; j < 2; j++) kf[2 * i + j] = mu * b.k3 * am[i] * bm[j];
        for (i = 0; i < 2; i++) {
            r[i] = (lam * lam + lam * o.rayleigh_alpha + md.omega2[i]) * qq[i];
            for (j = 0; j < 2; j++) r[i] += kf[2 * i + j] * qq[j];
            res += cabs(r[i]);
            scale += cabs(lam * lam * qq[i]);
        }
        cr_expect(res < 1e-9 * scale, "mode %d: residual %g (scale %g)", k, res, scale);
        checked++;
    }
    cr_expect_eq(checked, 2);
    fe_modes_free(&md);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* Gyroscopic term: a point mass on two equal orthogonal springs (the belt deck with a1 = 0, a2 = 90
 * deg, no contact) spinning about z. Closed form of m u'' + 2 m Omega (z x u') + k u = 0: the two
 * circular modes split to w = sqrt(w0^2 + Omega^2) -/+ Omega, undamped. */
Test(fe_cea, gyroscopic_term_splits_a_point_mass_into_the_closed_form_whirl_pair)
{
    belt b = {0.5, 2.0e6, 0, 0, 90, 0, 0};
    fe_mesh *m;
    fe_dofmap *map;
    fe_modes md;
    fe_contact_pair p;
    fe_cea_opts o = {0};
    fe_cea_mode out[4];
    double g[4], axis[3] = {0, 0, 1}, w0, Om = 300.0, hi, lo;
    int n;
    b.k2 = b.k1;
    belt_setup(&b, &m, &map, &md, &p);
    cr_assert_eq(fe_gyro_modal(m, map, &md, NULL, axis, g, NULL), SQ_OK);
    /* skew, and |g12| = 2 (mass-normalised shapes of an isotropic pair) */
    cr_assert_float_eq(g[0], 0, 1e-12);
    cr_assert_float_eq(g[3], 0, 1e-12);
    cr_assert_float_eq(g[1] + g[2], 0, 1e-12);
    cr_assert_float_eq(fabs(g[1]), 2.0, 1e-12);
    o.gyro = g;
    o.omega = Om;
    cr_assert_eq(fe_cea_solve(&md, map, &p, 0, 0.0, &o, out, &n, NULL), SQ_OK);
    cr_assert_eq(n, 2);
    w0 = sqrt(b.k1 / b.m);
    lo = sqrt(w0 * w0 + Om * Om) - Om;
    hi = sqrt(w0 * w0 + Om * Om) + Om;
    cr_assert_float_eq(2 * SQ_PI * out[0].freq_hz, lo, 1e-8 * hi);
    cr_assert_float_eq(2 * SQ_PI * out[1].freq_hz, hi, 1e-8 * hi);
    cr_assert_float_eq(out[0].real_per_s, 0, 1e-8 * hi);
    cr_assert_float_eq(out[1].real_per_s, 0, 1e-8 * hi);
    /* switched off (omega = 0): the degenerate pair at w0 */
    o.omega = 0;
    cr_assert_eq(fe_cea_solve(&md, map, &p, 0, 0.0, &o, out, &n, NULL), SQ_OK);
    cr_assert_float_eq(2 * SQ_PI * out[0].freq_hz, w0, 1e-8 * w0);
    cr_assert_float_eq(2 * SQ_PI * out[1].freq_hz, w0, 1e-8 * w0);
    fe_modes_free(&md);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* The gyroscopic matrix on the disc-pad benchmark: skew-symmetric, so at mu = 0 (K symmetric,
 * positive definite) every complex mode stays neutral however fast the disc spins; a wrong-named
 * disc element set is an error naming the key. */
Test(fe_cea, disc_pad_gyroscopic_term_is_conservative, .timeout = 120)
{
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[1024];
    /* undamped: the gyroscopic term alone does no work */
    const char *sets[] = {"cea.mu=[0.0]", "cea.modes=30", "disc.gyroscopic=true", "disc.speed_kmh=250", "damping.material=false"};
    const char *bad[] = {"disc.gyroscopic=true", "sets.disc_elements=NOPE"};
    int k, i, j, nm;
    double gmax = 0, asym = 0;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 5, &s, &e), SQ_OK,
                 "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_not_null(r.gyro);
    nm = r.modes.n;
    for (i = 0; i < nm; i++)
        for (j = 0; j < nm; j++) {
            gmax = fmax(gmax, fabs(r.gyro[i * nm + j]));
            asym = fmax(asym, fabs(r.gyro[i * nm + j] + r.gyro[j * nm + i]));
        }
    cr_expect(gmax > 0.1, "the disc's modes couple (max |g| = %g)", gmax);
    cr_expect(asym < 1e-10 * gmax, "skew to %g", asym / gmax);
    cr_assert_eq(r.ncmodes[0], nm);
    for (k = 0; k < nm; k++) {
        double w = 2 * SQ_PI * r.cmodes[0][k].freq_hz;
        cr_expect(fabs(r.cmodes[0][k].real_per_s) < 1e-8 * w, "mode %d: Re %g at %g Hz", k,
                  r.cmodes[0][k].real_per_s, r.cmodes[0][k].freq_hz);
    }
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
    sq_error_clear(&e);
    cr_expect_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", bad, 2, &s, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "sets.disc_elements = NOPE, expected an *ELSET of the mesh") != NULL, "%s", msg);
}

/* Issue 17: a map of 64 mu x 64 pressures x 256 speeds (1,048,576 complex eigenproblems, each
 * key within its range) ran > 10 min without a word. More points than map.max_points is an error
 * at load, before the mesh is read. */
Test(fe_cea, a_stability_map_beyond_its_budget_is_refused_at_load)
{
    const char *sets[] = {"map.enabled=true", "map.max_points=1000", "cea.mu=[0.3, 0.4, 0.5, 0.6, 0.7]",
                          "map.speed_kmh=[0.04, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1, 2, 3, 4, 5, 6, 7, "
                          "8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]"};
    fe_cea_study s;
    sq_error e;
    char msg[1024];
    sq_error_clear(&e);
    cr_expect_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 4, &s, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "map.speed_kmh = 1050, expected at most map.max_points points: the map has 5 mu x 7 "
                          "pressures x 30 speeds = 1050 points") != NULL, "%s", msg);
}

/* Issue 17: cea.modes = 2000 ran minutes in the complex step without a word. Its size (states,
 * mu values, map points) and time on this machine are now estimated once the basis is known
 * (timed dense eigenproblems scaled as n^3) and shown; beyond cea.max_minutes the study stops
 * there, with the sizes in the message and no complex mode computed. */
Test(fe_cea, a_complex_step_beyond_its_time_budget_is_refused_before_it_starts, .timeout = 120)
{
    const char *sets[] = {"cea.sensitivities=false", "map.enabled=true", "cea.max_minutes=1e-7"};
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[1024], want[256];
    int nmodes, npts;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 2, &s, &e), SQ_OK);
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    nmodes = r.modes.n;
    npts = s.n_mu * s.n_map_p * s.n_map_v;
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 3, &s, &e), SQ_OK);
    cr_expect_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    snprintf(want, sizeof want, "(%d mu values with eigenvectors, %d map points: dense eigenproblems of order %d, ", s.n_mu,
             npts, 2 * nmodes);
    cr_expect(strstr(msg, "cea.max_minutes: the complex step would take about ") != NULL && strstr(msg, want) != NULL &&
              strstr(msg, "more than cea.max_minutes = 1e-07; raise it (0: no limit)") != NULL, "%s\nwanted %s", msg, want);
    fe_cea_study_free(&s);
}

/* Issue 17: contact.search_m = 1e-18 m (inside its range) paired 1.507e-3 of the pad's 4.006e-3
 * m^2 and gave Sq 1.088 MPa instead of 0.357 MPa without a word. The static step now says how much
 * of the face paired; the default search pairs all of it and says nothing. */
Test(fe_cea, a_pad_face_that_pairs_in_part_is_a_warning, .timeout = 120)
{
    const char *tiny[] = {"contact.search_m=1e-18", "cea.sensitivities=false"};
    const char *dflt[] = {"cea.sensitivities=false"};
    int v, i;
    for (v = 0; v < 2; v++) {
        fe_cea_study s;
        fe_cea_run r;
        sq_error e;
        char msg[1024];
        int found = 0;
        sq_error_clear(&e);
        cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", v ? dflt : tiny, v ? 1 : 2, &s, &e),
                     SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        memset(&r, 0, sizeof r);
        cr_assert_eq(fe_cea_study_static(&s, &r, NULL, 0, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        for (i = 0; i < r.warn.n; i++)
            if (strstr(r.warn.w[i].what, "of the pad face SPAD (0.001507 of 0.004006 m^2) lies within contact.search_m = 1e-18 m"))
                found++;
        if (v == 0) {
            cr_expect_eq(found, 1, "the warning, once (%d warnings)", r.warn.n);
            cr_expect(fabs(r.pad_stats[0].nominal_area - 1.507e-3) < 1e-6, "paired area %g", r.pad_stats[0].nominal_area);
        } else {
            cr_expect_eq(r.warn.n, 0, "%s", r.warn.n ? r.warn.w[0].what : "");
            cr_expect(fabs(r.pad_stats[0].nominal_area - 4.006e-3) < 1e-6, "paired area %g", r.pad_stats[0].nominal_area);
        }
        fe_cea_run_free(&r);
        fe_cea_study_free(&s);
    }
}
