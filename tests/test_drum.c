/* test_drum.c: the seed-000 drum-shoe model against the seed's published numbers, and against
 * the closed-form undamped characteristic polynomial for a parameter set of our own. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "lumped/lm.h"

#define SEED_CFG "vehicle_configs/drum_shoe_2dof.yaml"

static lm_config load(const char *const *sets, int n)
{
    lm_config c;
    sq_error e;
    int rc;
    sq_error_clear(&e);
    rc = lm_config_load(SEED_CFG, sets, n, &c, &e);
    cr_assert_eq(rc, SQ_OK, "config: %s", e.what);
    return c;
}

static double max_real(const lm_config *c, double mu, double d)
{
    lm_point p;
    double m = -HUGE_VAL;
    int i;
    cr_assert_eq(lm_point_solve(c, mu, d, &p, NULL), SQ_OK);
    for (i = 0; i < p.n_modes; i++) m = fmax(m, p.modes[i].real_per_s);
    return m;
}

/* Seed 000 Fig. 6(a): static modes 1415 and 2659 Hz; DESIGN.md 5.1 with lambda = 2: 1414 / 2655. */
Test(drum_seed, static_modes_match_seed)
{
    lm_config c = load(NULL, 0);
    lm_point p;
    cr_assert_eq(lm_point_solve(&c, 0.0, 0.010, &p, NULL), SQ_OK);
    cr_assert_eq(p.n_modes, 2);
    cr_expect(fabs(p.modes[0].freq_hz - 1414) <= 5, "f1 = %g", p.modes[0].freq_hz);
    cr_expect(fabs(p.modes[1].freq_hz - 2652) <= 8, "f2 = %g", p.modes[1].freq_hz);
}

/* Seed 000 3.1: squeal for mu > 0.45 at d = 0.010 m, unstable mode 1767 Hz. */
Test(drum_seed, critical_mu_and_unstable_mode_match_seed)
{
    lm_config c = load(NULL, 0);
    double mu_c, f_c;
    cr_assert_eq(lm_critical_mu(&c, 0.010, 2.0, 1e-6, &mu_c, &f_c, NULL), SQ_OK);
    cr_expect(fabs(mu_c - 0.446) <= 0.005, "mu_c = %g", mu_c);
    cr_expect(fabs(f_c - 1763) <= 10, "f_c = %g", f_c);
    /* the bisection brackets the sign change of the largest real part to 1e-4 */
    cr_expect(max_real(&c, mu_c - 1e-4, 0.010) < 0);
    cr_expect(max_real(&c, mu_c + 1e-4, 0.010) > 0);
}

/* Seed 000 Fig. 7(a): stable at d = 0.005 m even at mu = 0.5 (modes 1478 / 2550 Hz). */
Test(drum_seed, stable_at_small_pressure_centre)
{
    lm_config c = load(NULL, 0);
    lm_point p;
    cr_assert_eq(lm_point_solve(&c, 0.5, 0.005, &p, NULL), SQ_OK);
    cr_expect(!p.modes[0].unstable && !p.modes[1].unstable);
    cr_expect(fabs(p.modes[0].freq_hz - 1478) < 10, "f1 = %g", p.modes[0].freq_hz);
    cr_expect(fabs(p.modes[1].freq_hz - 2550) < 20, "f2 = %g", p.modes[1].freq_hz);
}

/* Seed 000 Fig. 7(c): unstable at d = 0.015 m, mu = 0.5. */
Test(drum_seed, unstable_at_large_pressure_centre)
{
    lm_config c = load(NULL, 0);
    cr_expect(max_real(&c, 0.5, 0.015) > 0);
}

/* Seed 000 Fig. 7(b): limit cycle 0.90 rad at mu = 0.5, d = 0.010 m; DESIGN.md: 0.97 with
 * lambda = 2. Within 10% of 0.97; the PSD peak is the unstable mode (seed 1767 Hz). */
Test(drum_seed, limit_cycle_matches_design_value, .timeout = 120)
{
    lm_config c = load(NULL, 0);
    lm_transient t;
    cr_assert_eq(lm_transient_run(&c, &t, NULL), SQ_OK);
    cr_expect(fabs(t.limit_cycle - 0.97) <= 0.097, "limit cycle = %g rad", t.limit_cycle);
    cr_assert(t.n_peaks >= 1);
    cr_expect(fabs(t.peaks_hz[0] - 1767) < 30, "PSD peak = %g Hz", t.peaks_hz[0]);
    sq_free(t.t); sq_free(t.q); sq_free(t.psd_f); sq_free(t.psd);
}

/* The transient's small-amplitude growth rate is the CEA real part of the unstable mode: the
 * nonlinear integration and the linear eigenproblem are independent paths to one number. */
Test(drum_seed, transient_growth_rate_equals_cea_real_part, .timeout = 120)
{
    const char *sets[] = {"transient.initial_rad=[1e-6, 0]"};
    lm_config c = load(sets, 1);
    lm_transient t;
    double re = max_real(&c, 0.5, 0.010);
    cr_assert_eq(lm_transient_run(&c, &t, NULL), SQ_OK);
    cr_expect(fabs(t.growth_rate - re) < 0.03 * re, "growth %g vs CEA %g", t.growth_rate, re);
    sq_free(t.t); sq_free(t.q); sq_free(t.psd_f); sq_free(t.psd);
}

/* Below the critical mu the transient decays at the rate of the least damped mode. */
Test(drum_seed, stable_transient_decays_at_cea_rate, .timeout = 120)
{
    const char *sets[] = {"contact.friction_coefficient=0.3", "transient.duration_s=0.05"};
    lm_config c = load(sets, 2);
    lm_transient t;
    double re = max_real(&c, 0.3, 0.010);
    cr_assert(re < 0);
    cr_assert_eq(lm_transient_run(&c, &t, NULL), SQ_OK);
    cr_expect(fabs(t.growth_rate - re) < 0.05 * fabs(re), "decay %g vs CEA %g", t.growth_rate,
              re);
    sq_free(t.t); sq_free(t.q); sq_free(t.psd_f); sq_free(t.psd);
}

/* Other parameters, no damping: with the seed's equations written out,
 *   K = [[Kr1, -c Kr1], [-Kr1 + f, c Kr1 + Kr2 - c f]],  f = mu k (lambda d)^2 s,
 * det K = Kr1 Kr2 does not depend on f, and det(K - w^2 M) = 0 reads
 *   I1 I2 w^4 - P(f) w^2 + Kr1 Kr2 = 0,  P(f) = I1 (c Kr1 + Kr2 - c f) + I2 Kr1.
 * The two frequencies merge (flutter) when P^2 = 4 I1 I2 Kr1 Kr2, i.e. at
 *   f_c = (P(0) - 2 sqrt(I1 I2 Kr1 Kr2)) / (I1 c),  w_c^4 = Kr1 Kr2 / (I1 I2). */
Test(drum_other, undamped_critical_mu_matches_closed_form)
{
    const char *sets[] = {"shoe.inertia_kgm2=[3.0e-4, 2.5e-4]",
                          "shoe.torsion_stiffness_Nm_per_rad=[4.0e4, 3.0e4]",
                          "shoe.torsion_damping_Nms_per_rad=[0, 0]", "shoe.axis_angle_deg=30",
                          "contact.stiffness_N_per_m=4.0e8", "contact.pressure_centre_m=0.010",
                          "contact.lever_factor=2"};
    lm_config c = load(sets, 7);
    double I1 = 3.0e-4, I2 = 2.5e-4, K1 = 4.0e4, K2 = 3.0e4, al = 30 * SQ_PI / 180;
    double cs = cos(al), sn = sin(al), ld = 2 * 0.010;
    double P0 = I1 * (cs * K1 + K2) + I2 * K1;
    double fc = (P0 - 2 * sqrt(I1 * I2 * K1 * K2)) / (I1 * cs);
    double mu_exact = fc / (4.0e8 * ld * ld * sn);
    double wc = pow(K1 * K2 / (I1 * I2), 0.25);
    double mu_c, f_c, w1, w2;
    lm_point p;
    cr_assert_eq(lm_critical_mu(&c, 0.010, 2.0, 1e-8, &mu_c, &f_c, NULL), SQ_OK);
    cr_expect(fabs(mu_c - mu_exact) < 1e-6 * mu_exact + 1e-8, "mu_c %.8f vs %.8f", mu_c,
              mu_exact);
    cr_expect(fabs(f_c - wc / (2 * SQ_PI)) < 2e-3 * wc / (2 * SQ_PI), "f_c %g vs %g", f_c,
              wc / (2 * SQ_PI));
    /* mu = 0: w^2 = (P0 -+ sqrt(P0^2 - 4 I1 I2 K1 K2)) / (2 I1 I2) */
    w1 = sqrt((P0 - sqrt(P0 * P0 - 4 * I1 * I2 * K1 * K2)) / (2 * I1 * I2));
    w2 = sqrt((P0 + sqrt(P0 * P0 - 4 * I1 * I2 * K1 * K2)) / (2 * I1 * I2));
    cr_assert_eq(lm_point_solve(&c, 0.0, 0.010, &p, NULL), SQ_OK);
    cr_expect(fabs(p.modes[0].freq_hz - w1 / (2 * SQ_PI)) < 1e-9 * w1);
    cr_expect(fabs(p.modes[1].freq_hz - w2 / (2 * SQ_PI)) < 1e-9 * w2);
    cr_expect(fabs(p.modes[0].real_per_s) < 1e-6 * w1, "undamped: real part %g", p.modes[0].real_per_s);
}

/* The whole study runs and its sweep is laid out d-major with every mode. */
Test(drum_seed, study_sweep_layout)
{
    lm_config c = load((const char *const[]){"transient.enabled=false"}, 1);
    lm_result r;
    cr_assert_eq(lm_run(&c, &r, NULL, NULL), SQ_OK);
    cr_expect_eq(r.n_points, 51 * 3);
    cr_expect(fabs(r.points[51].d - 0.010) < 1e-12 && r.points[51].mu == 0.0);
    cr_expect(fabs(r.points[50].mu - 0.5) < 1e-9);
    cr_expect(!r.tr.ran);
    lm_result_free(&r);
}
