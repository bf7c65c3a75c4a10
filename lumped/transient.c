/* transient.c: nonlinear time integration of a lumped model with Dormand-Prince 5(4) and error
 * control (core/ode.c); limit cycle, growth rate and PSD. */
#include "lm_impl.h"

#include <math.h>
#include <string.h>

typedef struct rhs_ctx {
    const lm_config *cfg;
    double mu, d;
    lm_transient *tr;
    size_t i;       /* next sample */
    double vmax;    /* largest contact velocity seen */
} rhs_ctx;

static int rhs(double t, const double *y, double *ydot, void *user)
{
    const rhs_ctx *c = user;
    (void)t;
    lm_rhs(c->cfg, c->mu, c->d, y, ydot);
    return 0;
}

static int sample(double t, const double *y, void *user)
{
    rhs_ctx *c = user;
    double v;
    if (c->i >= c->tr->n) return 0;
    c->tr->t[c->i] = t;
    c->tr->q[2 * c->i] = y[0];
    c->tr->q[2 * c->i + 1] = y[1];
    c->i++;
    v = lm_contact_velocity(c->cfg, c->d, y);
    if (v > c->vmax) c->vmax = v;
    return 0;
}

/* Growth rate from the envelope of q1: half peak-to-peak amplitudes a_k at the times of the
 * extrema, least-squares slope of ln a over the linear (small-amplitude) part of the record. */
static double growth_rate(const double *t, const double *q, size_t n)
{
    size_t i, ne = 0, cap = n / 2 + 2, k0, k1, k;
    double *te, *ae, amax = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, last = NAN, rate;
    int m = 0;
    te = sq_malloc(2 * cap * sizeof *te);
    if (!te) return NAN;
    ae = te + cap;
    for (i = 1; i + 1 < n; i++) {
        double a = q[2 * (i - 1)], b = q[2 * i], c = q[2 * (i + 1)];
        if ((b > a && b >= c) || (b < a && b <= c)) {
            if (!isnan(last) && ne < cap) {
                te[ne] = t[i];
                ae[ne] = 0.5 * fabs(b - last);
                if (ae[ne] > amax) amax = ae[ne];
                ne++;
            }
            last = b;
        }
    }
    if (ne < 8 || amax <= 0) {
        sq_free(te);
        return NAN;
    }
    /* Window: growing records up to where the amplitude first passes 20% of its maximum;
     * decaying records down to 1e-6 of the first amplitude. The first 10% is skipped (the
     * second mode's transient). */
    if (ae[ne - 1] > ae[0]) {
        for (k1 = 0; k1 < ne && ae[k1] < 0.2 * amax; k1++) {}
    } else {
        for (k1 = 0; k1 < ne && ae[k1] > 1e-6 * ae[0]; k1++) {}
    }
    k0 = k1 / 10;
    if (k1 < k0 + 6) {
        k0 = 0;
        k1 = ne < 8 ? ne : 8;
    }
    for (k = k0; k < k1; k++) {
        double x = te[k], y = log(ae[k]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
        m++;
    }
    rate = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    sq_free(te);
    return rate;
}

int lm_transient_run(const lm_config *cfg, lm_transient *tr, sq_error *err)
{
    rhs_ctx rc_ctx;
    sq_ode_problem pb;
    double q0[2], y0[4];
    size_t i, n;
    int rc = SQ_OK;
    memset(tr, 0, sizeof *tr);
    memset(&rc_ctx, 0, sizeof rc_ctx);
    rc_ctx.cfg = cfg;
    rc_ctx.mu = cfg->mu;
    rc_ctx.d = cfg->model == LM_DRUM_SHOE ? cfg->drum.d : 0.0;
    rc_ctx.tr = tr;
    n = (size_t)floor(cfg->duration * cfg->sample_rate + 1e-9) + 1;
    if (n < 16)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "transient.duration_s", NULL, NULL,
                            "fewer than 16 samples at transient.sample_rate_hz");
    tr->n = n;
    tr->dt = 1.0 / cfg->sample_rate;
    tr->t = sq_malloc(n * sizeof *tr->t);
    tr->q = sq_malloc(2 * n * sizeof *tr->q);
    if (!tr->t || !tr->q) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((rc = lm_equilibrium(cfg, cfg->mu, rc_ctx.d, q0, err)) != SQ_OK) goto done;
    /* start from the static equilibrium plus the configured disturbance, at rest */
    y0[0] = q0[0] + cfg->initial[0];
    y0[1] = q0[1] + cfg->initial[1];
    y0[2] = y0[3] = 0;
    memset(&pb, 0, sizeof pb);
    pb.n = 4;
    pb.f = rhs;
    pb.ctx = &rc_ctx;
    pb.y0 = y0;
    pb.t_end = (double)(n - 1) * tr->dt;
    pb.dt_out = tr->dt;
    pb.rtol = cfg->rtol;
    pb.atol = cfg->rtol * 1e-6 * (fabs(cfg->initial[0]) + fabs(cfg->initial[1]) + 1e-12);
    pb.y_limit = 1e6; /* rad, m or their rates */
    pb.sample = sample;
    pb.sample_ctx = &rc_ctx;
    if ((rc = sq_ode_dopri(&pb, err)) != SQ_OK) goto done;
    tr->n = rc_ctx.i; /* samples actually written */
    tr->max_contact_velocity = rc_ctx.vmax;
    tr->sliding_reversed = rc_ctx.vmax > lm_sliding_velocity(cfg);
    { /* limit cycle: half peak-to-peak of q1 over the last half */
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (i = n / 2; i < n; i++) {
            if (tr->q[2 * i] < lo) lo = tr->q[2 * i];
            if (tr->q[2 * i] > hi) hi = tr->q[2 * i];
        }
        tr->limit_cycle = 0.5 * (hi - lo);
    }
    tr->growth_rate = growth_rate(tr->t, tr->q, n);
    {
        double *x = sq_malloc(n * sizeof *x);
        int seg = cfg->psd_segment;
        if (!x) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (i = 0; i < n; i++) x[i] = tr->q[2 * i];
        while ((size_t)seg > n && seg > 16) seg /= 2;
        rc = lm_psd_welch(x, n, cfg->sample_rate, seg, &tr->psd_f, &tr->psd, &tr->n_psd, err);
        sq_free(x);
        if (rc != SQ_OK) goto done;
        tr->n_peaks = lm_psd_peaks(tr->psd_f, tr->psd, tr->n_psd, tr->peaks_hz, LM_MAX_PEAKS);
    }
    tr->ran = 1;
done:
    if (rc != SQ_OK) {
        sq_free(tr->t);
        sq_free(tr->q);
        sq_free(tr->psd_f);
        sq_free(tr->psd);
        memset(tr, 0, sizeof *tr);
    }
    return rc;
}
