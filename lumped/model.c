/* model.c: the two lumped models -- linearised matrices, nonlinear right-hand sides, modes
 * from the state-space eigenproblem and the critical friction coefficient. */
#include "lm_impl.h"

#include <math.h>
#include <string.h>

/* Belt spring stiffness Ks = sum k_i e_i e_i^T (row-major 2x2). */
static void belt_springs(const lm_belt *b, double *Ks)
{
    int i;
    memset(Ks, 0, 4 * sizeof *Ks);
    for (i = 0; i < 2; i++) {
        double c = cos(b->angle_deg[i] * SQ_DEG), s = sin(b->angle_deg[i] * SQ_DEG);
        Ks[0] += b->k_spring[i] * c * c;
        Ks[1] += b->k_spring[i] * c * s;
        Ks[2] += b->k_spring[i] * c * s;
        Ks[3] += b->k_spring[i] * s * s;
    }
}

void lm_linear_matrices(const lm_config *cfg, double mu, double d, double *M, double *C,
                        double *K)
{
    if (cfg->model == LM_DRUM_SHOE) {
        const lm_drum *p = &cfg->drum;
        double c = cos(p->alpha_deg * SQ_DEG), s = sin(p->alpha_deg * SQ_DEG);
        double f = mu * p->k_contact * (p->lever * d) * (p->lever * d) * s; /* dM_f/dr */
        M[0] = p->inertia[0]; M[1] = 0; M[2] = 0; M[3] = p->inertia[1];
        /* row 1: Cr1 r', row 2: -Cr1 r' + Cr2 th2' with r' = th1' - c th2' */
        C[0] = p->damping[0];  C[1] = -c * p->damping[0];
        C[2] = -p->damping[0]; C[3] = c * p->damping[0] + p->damping[1];
        /* K = K_s + mu k (lambda d)^2 s [[0, 0], [1, -c]] (unsymmetric) */
        K[0] = p->stiffness[0];      K[1] = -c * p->stiffness[0];
        K[2] = -p->stiffness[0] + f; K[3] = c * p->stiffness[0] + p->stiffness[1] - c * f;
    } else {
        const lm_belt *b = &cfg->belt;
        double Ks[4];
        (void)d;
        belt_springs(b, Ks);
        M[0] = b->mass; M[1] = 0; M[2] = 0; M[3] = b->mass;
        C[0] = b->damping; C[1] = 0; C[2] = 0; C[3] = b->damping;
        /* friction mu N = mu (N0 - k3 y): K_xy gains + mu k3; contact adds k3 to K_yy */
        K[0] = Ks[0]; K[1] = Ks[1] + mu * b->k_contact;
        K[2] = Ks[2]; K[3] = Ks[3] + b->k_contact;
    }
}

void lm_rhs(const lm_config *cfg, double mu, double d, const double *y, double *ydot)
{
    ydot[0] = y[2];
    ydot[1] = y[3];
    if (cfg->model == LM_DRUM_SHOE) {
        const lm_drum *p = &cfg->drum;
        double c = cos(p->alpha_deg * SQ_DEG), s = sin(p->alpha_deg * SQ_DEG);
        double r = y[0] - c * y[1], rd = y[2] - c * y[3];
        double Nd = p->normal_force * d;
        double Mf = mu * p->k_contact * (p->lever * d) * (p->lever * d) * s * sin(r);
        double t1 = p->damping[0] * rd + p->stiffness[0] * r;
        ydot[2] = (Nd - t1) / p->inertia[0];
        ydot[3] = (Nd * c - Mf + t1 - p->damping[1] * y[3] - p->stiffness[1] * y[1]) /
                  p->inertia[1];
    } else {
        const lm_belt *b = &cfg->belt;
        double Ks[4], N, vrel, sgn;
        belt_springs(b, Ks);
        N = b->normal_force - b->k_contact * y[1];
        if (N < 0) N = 0; /* contact lost */
        vrel = b->belt_velocity - y[2];
        sgn = tanh(vrel / (1e-3 * b->belt_velocity)); /* Coulomb, regularised near stick */
        ydot[2] = (-Ks[0] * y[0] - Ks[1] * y[1] - b->damping * y[2] + mu * N * sgn) / b->mass;
        ydot[3] = (-Ks[2] * y[0] - Ks[3] * y[1] - b->damping * y[3] + N - b->normal_force) /
                  b->mass;
    }
}

double lm_contact_velocity(const lm_config *cfg, double d, const double *y)
{
    if (cfg->model == LM_DRUM_SHOE) {
        const lm_drum *p = &cfg->drum;
        double c = cos(p->alpha_deg * SQ_DEG), s = sin(p->alpha_deg * SQ_DEG);
        return fabs(p->lever * d * s * (y[2] - c * y[3]));
    }
    return fabs(y[2]);
}

double lm_sliding_velocity(const lm_config *cfg)
{
    return cfg->model == LM_DRUM_SHOE ? cfg->drum.sliding_velocity : cfg->belt.belt_velocity;
}

int lm_equilibrium(const lm_config *cfg, double mu, double d, double *q, sq_error *err)
{
    double M[4], C[4], K[4], f[2];
    lm_linear_matrices(cfg, mu, d, M, C, K);
    if (cfg->model == LM_DRUM_SHOE) {
        double c = cos(cfg->drum.alpha_deg * SQ_DEG);
        f[0] = cfg->drum.normal_force * d;
        f[1] = cfg->drum.normal_force * d * c;
    } else {
        f[0] = mu * cfg->belt.normal_force;
        f[1] = 0;
    }
    /* small static deflection: K q = f (sin r ~ r) */
    if (sq_dense_solve(2, 1, K, f, err) != SQ_OK) return err ? err->status : SQ_ERR_NUMERIC;
    q[0] = f[0];
    q[1] = f[1];
    return SQ_OK;
}

static int cmp_mode(const lm_mode *a, const lm_mode *b)
{
    if (a->freq_hz != b->freq_hz) return a->freq_hz < b->freq_hz ? -1 : 1;
    return a->real_per_s < b->real_per_s ? -1 : a->real_per_s > b->real_per_s;
}

int lm_cea_modes(int n, const double *M, const double *C, const double *K, const double *dM, const double *dC,
                 const double *dK, lm_mode *modes, int *n_modes, sq_error *err)
{
    double A[4 * LM_NDOF * LM_NDOF], Mi[LM_NDOF * LM_NDOF], MK[2 * LM_NDOF * LM_NDOF], MT[LM_NDOF * LM_NDOF];
    double complex lam[2 * LM_NDOF], VL[4 * LM_NDOF * LM_NDOF], VR[4 * LM_NDOF * LM_NDOF];
    int sens = dM && dC && dK;
    int i, j, m = 2 * n, rc, cnt = 0;
    if (n < 1 || n > LM_NDOF)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "lm_cea_modes: n = %d outside 1..%d", n, LM_NDOF);
    /* [M^-1 K | M^-1 C] by one solve with 2n right-hand sides */
    memcpy(Mi, M, (size_t)(n * n) * sizeof *Mi);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            MK[i * 2 * n + j] = K[i * n + j];
            MK[i * 2 * n + n + j] = C[i * n + j];
        }
    if ((rc = sq_dense_solve(n, 2 * n, Mi, MK, err)) != SQ_OK) return rc;
    /* A = [[0, I], [-M^-1 K, -M^-1 C]] */
    memset(A, 0, sizeof A);
    for (i = 0; i < n; i++) {
        A[i * m + n + i] = 1.0;
        for (j = 0; j < n; j++) {
            A[(n + i) * m + j] = -MK[i * 2 * n + j];
            A[(n + i) * m + n + j] = -MK[i * 2 * n + n + j];
        }
    }
    if ((rc = sens ? sq_dense_eigvecs_lr(m, A, lam, VL, VR, err) : sq_dense_eigvals(m, A, lam, err)) != SQ_OK)
        return rc;
    for (i = 0; i < m; i++) {
        double re = creal(lam[i]), im = cimag(lam[i]), mag = cabs(lam[i]);
        if (im < 0) continue;                             /* one of each conjugate pair */
        modes[cnt].freq_hz = im / (2 * SQ_PI);
        modes[cnt].real_per_s = re;
        modes[cnt].damping_ratio = mag > 0 ? -re / mag : 0.0;
        modes[cnt].unstable = re > LM_UNSTABLE_TOL * mag;
        modes[cnt].d_real = modes[cnt].d_freq = 0;
        if (sens) { /* u^H A = lambda u^H: u2^H M^-1 (lambda^2 M + lambda C + K) = 0, y = M^-T conj(u2) */
            double complex x[LM_NDOF], y[LM_NDOF], num = 0, den = 0, l = lam[i];
            int a, c2;
            memcpy(MT, M, (size_t)(n * n) * sizeof *MT);
            for (a = 0; a < n; a++) {
                x[a] = VR[a * m + i];
                y[a] = conj(VL[(n + a) * m + i]);
            }
            { /* y <- M^-T y: M^T y' = y, real and imaginary parts */
                double B[2 * LM_NDOF], Tm[LM_NDOF * LM_NDOF];
                for (a = 0; a < n; a++)
                    for (c2 = 0; c2 < n; c2++) Tm[a * n + c2] = MT[c2 * n + a];
                for (a = 0; a < n; a++) {
                    B[a * 2] = creal(y[a]);
                    B[a * 2 + 1] = cimag(y[a]);
                }
                if ((rc = sq_dense_solve(n, 2, Tm, B, err)) != SQ_OK) return rc;
                for (a = 0; a < n; a++) y[a] = B[a * 2] + I * B[a * 2 + 1];
            }
            for (a = 0; a < n; a++)
                for (c2 = 0; c2 < n; c2++) {
                    num += y[a] * (l * l * dM[a * n + c2] + l * dC[a * n + c2] + dK[a * n + c2]) * x[c2];
                    den += y[a] * (2 * l * M[a * n + c2] + C[a * n + c2]) * x[c2];
                }
            if (den != 0) {
                modes[cnt].d_real = creal(-num / den);
                modes[cnt].d_freq = cimag(-num / den) / (2 * SQ_PI);
            }
        }
        cnt++;
    }
    /* insertion sort, at most 2n entries */
    for (i = 1; i < cnt; i++) {
        lm_mode t = modes[i];
        for (j = i - 1; j >= 0 && cmp_mode(&modes[j], &t) > 0; j--) modes[j + 1] = modes[j];
        modes[j + 1] = t;
    }
    *n_modes = cnt;
    return SQ_OK;
}

int lm_point_solve(const lm_config *cfg, double mu, double d, lm_point *pt, sq_error *err)
{
    double M[4], C[4], K[4], M0[4], C0[4], K0[4], M1[4], C1[4], K1[4], dM[4], dC[4], dK[4];
    int k;
    lm_linear_matrices(cfg, mu, d, M, C, K);
    lm_linear_matrices(cfg, 0, d, M0, C0, K0); /* both models are linear in mu: the derivative exactly */
    lm_linear_matrices(cfg, 1, d, M1, C1, K1);
    for (k = 0; k < 4; k++) {
        dM[k] = M1[k] - M0[k];
        dC[k] = C1[k] - C0[k];
        dK[k] = K1[k] - K0[k];
    }
    pt->mu = mu;
    pt->d = d;
    return lm_cea_modes(LM_NDOF, M, C, K, dM, dC, dK, pt->modes, &pt->n_modes, err);
}

/* Largest real part, the frequency of that mode, and whether any mode is unstable. */
static int max_real(const lm_config *cfg, double mu, double d, double *re, double *f,
                    int *unstable, sq_error *err)
{
    lm_point pt;
    int i, rc = lm_point_solve(cfg, mu, d, &pt, err);
    if (rc != SQ_OK) return rc;
    *re = -HUGE_VAL;
    *f = NAN;
    *unstable = 0;
    for (i = 0; i < pt.n_modes; i++) {
        if (pt.modes[i].unstable) *unstable = 1;
        if (pt.modes[i].real_per_s > *re) {
            *re = pt.modes[i].real_per_s;
            *f = pt.modes[i].freq_hz;
        }
    }
    return SQ_OK;
}

int lm_critical_mu(const lm_config *cfg, double d, double mu_max, double tol, double *mu_c,
                   double *f_c, sq_error *err)
{
    const int nscan = 200;
    double lo = 0, hi = NAN, re, f;
    int i, rc, un;
    *mu_c = NAN;
    *f_c = NAN;
    if ((rc = max_real(cfg, 0.0, d, &re, &f, &un, err)) != SQ_OK) return rc;
    if (un) { /* unstable without friction */
        *mu_c = 0.0;
        *f_c = f;
        return SQ_OK;
    }
    for (i = 1; i <= nscan; i++) {
        double mu = mu_max * i / nscan;
        if ((rc = max_real(cfg, mu, d, &re, &f, &un, err)) != SQ_OK) return rc;
        if (un) {
            hi = mu;
            break;
        }
        lo = mu;
    }
    if (isnan(hi)) return SQ_OK;
    while (hi - lo > tol) { /* invariant: stable at lo, unstable at hi */
        double mid = 0.5 * (lo + hi);
        if ((rc = max_real(cfg, mid, d, &re, &f, &un, err)) != SQ_OK) return rc;
        if (un) hi = mid;
        else lo = mid;
    }
    if ((rc = max_real(cfg, hi, d, &re, &f, &un, err)) != SQ_OK) return rc;
    *mu_c = 0.5 * (lo + hi);
    *f_c = f;
    return SQ_OK;
}
