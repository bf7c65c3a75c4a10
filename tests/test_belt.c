/* test_belt.c: the pad-on-belt mode-coupling model against its closed-form critical mu and
 * eigenvalues, undamped and with equal viscous damping in both directions. */
#include <criterion/criterion.h>
#include <complex.h>
#include <math.h>

#include "lumped/lm.h"

#define CFG "vehicle_configs/pad_on_belt_2dof.yaml"

static lm_config load(const char *const *sets, int n)
{
    lm_config c;
    sq_error e;
    sq_error_clear(&e);
    cr_assert_eq(lm_config_load(CFG, sets, n, &c, &e), SQ_OK, "config: %s", e.what);
    cr_assert_eq(c.model, LM_PAD_ON_BELT);
    return c;
}

/* Stiffness terms written out from the model of DESIGN.md 5.1 (not from the library). */
typedef struct { double K11, k12, K22, k3, m, c; } belt_k;
static belt_k terms(double m, double k1, double a1, double k2, double a2, double k3, double c)
{
    belt_k t;
    a1 *= SQ_PI / 180; a2 *= SQ_PI / 180;
    t.K11 = k1 * cos(a1) * cos(a1) + k2 * cos(a2) * cos(a2);
    t.k12 = k1 * cos(a1) * sin(a1) + k2 * cos(a2) * sin(a2);
    t.K22 = k1 * sin(a1) * sin(a1) + k2 * sin(a2) * sin(a2) + k3;
    t.k3 = k3; t.m = m; t.c = c;
    return t;
}

/* Undamped: det(K - m w^2 I) = 0 has complex roots when
 *   D(mu) = (K11 - K22)^2 + 4 k12 (k12 + mu k3) < 0  ->  mu_c = (-k12 - (K11-K22)^2/(4 k12))/k3.
 * With M = m I and C = c I the roots are lambda = (-c +- sqrt(c^2 - 4 m kappa)) / 2m for the
 * eigenvalues kappa = a +- i b of K; Re lambda = 0 at b^2 = c^2 a / m, i.e.
 *   D(mu_c) = -2 c^2 (K11 + K22) / m. */
static double mu_closed_form(belt_k t)
{
    double target = -2 * t.c * t.c * (t.K11 + t.K22) / t.m;
    return (target - (t.K11 - t.K22) * (t.K11 - t.K22) - 4 * t.k12 * t.k12) / (4 * t.k12 * t.k3);
}

Test(belt, undamped_critical_mu_matches_closed_form)
{
    lm_config c = load((const char *const[]){"damping_Ns_per_m=0"}, 1);
    belt_k t = terms(1.0, 1.0e6, 30, 2.0e6, 150, 2.0e6, 0.0);
    double mu_c, f_c, mu_x = mu_closed_form(t);
    cr_assert_eq(lm_critical_mu(&c, 0, 2.0, 1e-10, &mu_c, &f_c, NULL), SQ_OK);
    cr_expect(fabs(mu_c - mu_x) < 1e-6 * mu_x, "mu_c %.10f vs closed form %.10f", mu_c, mu_x);
    /* at coalescence w^2 = (K11 + K22) / 2m */
    cr_expect(fabs(f_c - sqrt((t.K11 + t.K22) / (2 * t.m)) / (2 * SQ_PI)) < 1e-3 * f_c);
}

Test(belt, damped_critical_mu_matches_closed_form)
{
    const char *sets[] = {"mass_kg=0.4", "springs.stiffness_N_per_m=[8e5, 1.5e6]",
                          "springs.angle_deg=[40, 135]", "contact.stiffness_N_per_m=1.2e6",
                          "damping_Ns_per_m=25"};
    lm_config c = load(sets, 5);
    belt_k t = terms(0.4, 8e5, 40, 1.5e6, 135, 1.2e6, 25);
    double mu_c, f_c, mu_x = mu_closed_form(t);
    cr_assert(t.k12 < 0);
    cr_assert_eq(lm_critical_mu(&c, 0, 2.0, 1e-10, &mu_c, &f_c, NULL), SQ_OK);
    cr_expect(fabs(mu_c - mu_x) < 1e-6 * mu_x, "mu_c %.10f vs closed form %.10f", mu_c, mu_x);
}

/* Eigenvalues at one mu against lambda = (-c +- sqrt(c^2 - 4 m kappa)) / 2m. */
Test(belt, eigenvalues_match_closed_form)
{
    lm_config c = load(NULL, 0);
    belt_k t = terms(1.0, 1.0e6, 30, 2.0e6, 150, 2.0e6, 2.0);
    double mu = 0.45, tr = t.K11 + t.K22;
    double complex disc = csqrt((t.K11 - t.K22) * (t.K11 - t.K22) + 4 * t.k12 * (t.k12 + mu * t.k3));
    double complex kap[2] = {0.5 * (tr - disc), 0.5 * (tr + disc)};
    lm_point p;
    int i, j, found;
    cr_assert_eq(lm_point_solve(&c, mu, 0, &p, NULL), SQ_OK);
    cr_assert_eq(p.n_modes, 2);
    for (i = 0; i < 2; i++) {
        double complex lam = (-t.c + csqrt(t.c * t.c - 4 * t.m * kap[i])) / (2 * t.m);
        if (cimag(lam) < 0) lam = conj(lam);
        if (cimag(lam) < 0.5) lam = (-t.c - csqrt(t.c * t.c - 4 * t.m * kap[i])) / (2 * t.m);
        if (cimag(lam) < 0) lam = conj(lam);
        for (found = 0, j = 0; j < 2; j++)
            if (fabs(p.modes[j].freq_hz - cimag(lam) / (2 * SQ_PI)) < 1e-6 * cabs(lam) &&
                fabs(p.modes[j].real_per_s - creal(lam)) < 1e-6 * cabs(lam))
                found = 1;
        cr_expect(found, "closed-form lambda %g%+gi not among the modes", creal(lam), cimag(lam));
    }
}

/* Contact loss bounds the flutter: the transient settles on a limit cycle, and its early growth
 * is the CEA real part. */
Test(belt, transient_grows_at_cea_rate_and_saturates, .timeout = 120)
{
    lm_config c = load((const char *const[]){"transient.initial_m=[0, 1e-9]"}, 1);
    lm_transient tr;
    lm_point p;
    double re;
    cr_assert_eq(lm_point_solve(&c, c.mu, 0, &p, NULL), SQ_OK);
    re = fmax(p.modes[0].real_per_s, p.modes[1].real_per_s);
    cr_assert(re > 0);
    cr_assert_eq(lm_transient_run(&c, &tr, NULL), SQ_OK);
    cr_expect(fabs(tr.growth_rate - re) < 0.05 * re, "growth %g vs CEA %g", tr.growth_rate, re);
    /* bounded: the normal gap opens at y = N0 / k3 = 5e-5 m */
    cr_expect(tr.limit_cycle > 1e-5 && tr.limit_cycle < 1e-3, "limit cycle %g m", tr.limit_cycle);
    sq_free(tr.t); sq_free(tr.q); sq_free(tr.psd_f); sq_free(tr.psd);
}
