/* modes_ritz.c: real modes from an earlier solution of a nearby model (the next case of a sweep,
 * whose contact and joint stiffness moved a little): Rayleigh-Ritz on
 * V = [Phi0, (K - sigma M)^-1 M Phi0], the earlier modes and one block inverse-iteration step
 * from them (one multi-column solve through the factor, BLAS-3, where Lanczos streams the factor
 * once per vector). Accepted only when every mode's residual ||K x - w^2 M x|| / ||K x|| is at
 * most tol and Sylvester's inertia of K - w_c^2 M at the top of the band counts exactly the modes
 * found below it (no mode of the band outside the span); else the caller solves afresh. */
#include "fe.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define FE_RITZ_MAX_STEPS 8 /* subspace-iteration steps before the caller solves afresh */

static int nomem(sq_error *err)
{
    return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
}

int fe_modes_ritz(const fe_system *sys, const fe_modes_opts *o, const fe_modes *prev, double tol, fe_modes *out,
                  int *accepted, fe_chol **factor, double *sigma_out, const sq_progress *prog, sq_error *err)
{
    const fe_int n = sys->K->n;
    const int m0 = prev ? prev->n : 0, bmax = m0 + (m0 / 2 > 8 ? m0 / 2 : 8), kmax = 2 * bmax;
    double sigma = -pow(2 * SQ_PI * (o->shift_hz > 0 ? o->shift_hz : 1.0), 2), *V = NULL, *MV = NULL, *G = NULL, *w = NULL;
    double *T = NULL, *W = NULL, *Kr = NULL, *th = NULL, *Y = NULL, *X = NULL, *kx = NULL, *mx = NULL, worst = 0;
    fe_chol *F = NULL;
    int rc = SQ_OK, i, j, r = 0, m = 0, iter, b = m0, k;
    fe_int q;
    char msg[160];
    memset(out, 0, sizeof *out);
    *accepted = 0;
    if (factor) *factor = NULL;
    if (!sys->M) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "no mass matrix");
    if (!prev || m0 < 1 || prev->nfree != n || (fe_int)kmax >= n)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "modes", NULL, NULL,
                            "the earlier modes (%d of %lld DOFs) are not of this model (%lld DOFs)", m0,
                            (long long)(prev ? prev->nfree : 0), (long long)n);
    snprintf(msg, sizeof msg, "real modes: subspace iteration from %d earlier modes", m0);
    sq_progress_report(prog, msg, 0.0);
    V = sq_malloc((size_t)n * (size_t)kmax * sizeof *V);
    MV = sq_malloc((size_t)n * (size_t)kmax * sizeof *MV);
    W = sq_malloc((size_t)n * (size_t)kmax * sizeof *W);
    X = sq_malloc((size_t)n * (size_t)kmax * sizeof *X); /* K W first, then the Ritz vectors */
    G = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *G);
    T = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *T);
    Kr = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *Kr);
    Y = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *Y);
    w = sq_malloc((size_t)kmax * sizeof *w);
    th = sq_malloc((size_t)kmax * sizeof *th);
    kx = sq_malloc((size_t)n * sizeof *kx);
    mx = sq_malloc((size_t)n * sizeof *mx);
    out->freq_hz = sq_malloc((size_t)kmax * sizeof *out->freq_hz);
    out->omega2 = sq_malloc((size_t)kmax * sizeof *out->omega2);
    out->residual = sq_malloc((size_t)kmax * sizeof *out->residual);
    out->phi = sq_malloc((size_t)n * (size_t)(o->count < kmax ? o->count : kmax) * sizeof *out->phi);
    if (!V || !MV || !W || !X || !G || !T || !Kr || !Y || !w || !th || !kx || !mx || !out->freq_hz || !out->omega2 ||
        !out->residual || !out->phi) {
        rc = nomem(err);
        goto done;
    }
    if ((rc = fe_chol_factor(sys->K, sys->M, sigma, &F, NULL, err)) != SQ_OK) goto done;
    memcpy(V, prev->phi, (size_t)n * (size_t)m0 * sizeof *V);
    for (iter = 1; iter <= FE_RITZ_MAX_STEPS; iter++) { /* until every mode's residual passes */
        double wmax = 0;
        k = 2 * b;
        /* V = [X, (K - sigma M)^-1 M X], X the b lowest vectors so far (the earlier modes first) */
        for (j = 0; j < b; j++) fe_csc_symv(sys->M, V + (size_t)j * (size_t)n, V + (size_t)(b + j) * (size_t)n);
        if ((rc = fe_chol_solve(F, V + (size_t)b * (size_t)n, b, err)) != SQ_OK) goto done;
        for (j = 0; j < k; j++) { /* each column of unit M-norm: the step's are 1 / (w^2 - sigma) long */
            double *v = V + (size_t)j * (size_t)n, *mv = MV + (size_t)j * (size_t)n, nm = 0;
            fe_csc_symv(sys->M, v, mv);
            for (q = 0; q < n; q++) nm += v[q] * mv[q];
            nm = nm > 0 ? 1 / sqrt(nm) : 0;
            for (q = 0; q < n; q++) {
                v[q] *= nm;
                mv[q] *= nm;
            }
        }
        /* M-orthonormal W = V Q D^-1/2 of V^T M V = Q D Q^T, without the directions below 1e-12 of
         * the largest (what a step added nothing new to) */
        sq_gemm(1, k, k, (int)n, 1.0, V, (int)n, MV, (int)n, 0.0, G, k);
        if ((rc = sq_dense_sym_eig(k, G, w, 1, err)) != SQ_OK) goto done;
        for (j = 0; j < k; j++) wmax = fmax(wmax, w[j]);
        for (j = 0, r = 0; j < k; j++) {
            if (!(w[j] > 1e-12 * wmax)) continue;
            for (i = 0; i < k; i++) T[(size_t)r * (size_t)k + (size_t)i] = G[(size_t)i * (size_t)k + (size_t)j] / sqrt(w[j]);
            r++;
        }
        /* the projected K W^T K W, its eigenpairs, the Ritz vectors X = W Y */
        sq_gemm(0, (int)n, r, k, 1.0, V, (int)n, T, k, 0.0, W, (int)n);
        for (j = 0; j < r; j++) fe_csc_symv(sys->K, W + (size_t)j * (size_t)n, X + (size_t)j * (size_t)n);
        sq_gemm(1, r, r, (int)n, 1.0, W, (int)n, X, (int)n, 0.0, Kr, r);
        for (i = 0; i < r; i++) /* symmetric to round-off: its mean */
            for (j = i + 1; j < r; j++)
                Kr[(size_t)i * (size_t)r + (size_t)j] = Kr[(size_t)j * (size_t)r + (size_t)i] =
                    0.5 * (Kr[(size_t)i * (size_t)r + (size_t)j] + Kr[(size_t)j * (size_t)r + (size_t)i]);
        if ((rc = sq_dense_sym_eig(r, Kr, th, 1, err)) != SQ_OK) goto done;
        for (j = 0; j < r; j++) /* column-major: vector j */
            for (i = 0; i < r; i++) Y[(size_t)j * (size_t)r + (size_t)i] = Kr[(size_t)i * (size_t)r + (size_t)j];
        sq_gemm(0, (int)n, r, r, 1.0, W, (int)n, Y, r, 0.0, X, (int)n);
        /* the band's modes, ascending, at most count, with their residuals */
        for (j = 0, m = 0, worst = 0; j < r && m < o->count; j++) {
            const double lam = th[j], f = lam > 0 ? sqrt(lam) / (2 * SQ_PI) : 0, *x = X + (size_t)j * (size_t)n;
            double nr = 0, nk = 0;
            if (f < o->f_min_hz || (o->f_max_hz > 0 && f > o->f_max_hz)) continue;
            fe_csc_symv(sys->K, x, kx);
            fe_csc_symv(sys->M, x, mx);
            for (q = 0; q < n; q++) {
                nr += (kx[q] - lam * mx[q]) * (kx[q] - lam * mx[q]);
                nk += kx[q] * kx[q];
            }
            out->omega2[m] = lam;
            out->freq_hz[m] = f;
            out->residual[m] = nk > 0 ? sqrt(nr / nk) : sqrt(nr);
            worst = fmax(worst, out->residual[m]);
            memcpy(out->phi + (size_t)m * (size_t)n, x, (size_t)n * sizeof *x);
            m++;
        }
        out->ritz_steps = iter;
        if (worst <= tol) break;
        b = r < bmax ? r : bmax; /* the next step from the lowest Ritz vectors, with guards above */
        memcpy(V, X, (size_t)n * (size_t)b * sizeof *V);
    }
    out->n = m;
    out->nfree = n;
    out->requested = o->count;
    out->converged = m;
    if (m > 0 && worst <= tol) { /* the span holds every mode of the band: Sylvester's count */
        double wc = out->omega2[m - 1] * (1 + 1e-6);
        fe_int neg;
        long below = 0;
        if (o->f_max_hz > 0 && m < o->count && r > m) wc = pow(2 * SQ_PI * o->f_max_hz, 2); /* the band's top */
        for (j = 0; j < m; j++) below += out->omega2[j] < wc;
        sq_progress_report(prog, "Sturm count (CHOLMOD LDL')", 0.0);
        if ((rc = fe_chol_inertia(sys->K, sys->M, wc, &neg, err)) != SQ_OK) goto done;
        out->count_hz = sqrt(wc) / (2 * SQ_PI);
        out->count_inertia = (long)neg;
        out->count_found = below;
        *accepted = (long)neg == below;
    }
    sq_progress_report(prog, *accepted ? "modes (subspace iteration, accepted)" : "modes (subspace iteration, not accepted)", 1.0);
done:
    if (factor && rc == SQ_OK) {
        *factor = F;
        *sigma_out = sigma;
        F = NULL;
    }
    fe_chol_free(&F);
    sq_free(V);
    sq_free(MV);
    sq_free(W);
    sq_free(X);
    sq_free(G);
    sq_free(T);
    sq_free(Kr);
    sq_free(Y);
    sq_free(w);
    sq_free(th);
    sq_free(kx);
    sq_free(mx);
    if (rc != SQ_OK) fe_modes_free(out);
    return rc;
}
