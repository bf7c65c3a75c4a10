/* test_cea.c: friction linearisation and the modal CEA of the FE engine, on the two-DOF
 * pad-on-belt model built from FE springs, a point mass and one contact pair: the critical mu
 * and the eigenvalues against the closed form (the same formulas as the lumped model's test). */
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
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL};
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
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL};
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
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL};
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
            cr_expect(fabs(modes[k].real_per_s - re) < 1e-6 * fabs(re), "Re %g vs %g", modes[k].real_per_s, re);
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
    fe_cea_opts o = {5.0, 0, 0, NULL, 0, NULL};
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
    fe_cea_opts o = {0, 0, 0, NULL, 0, NULL};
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
