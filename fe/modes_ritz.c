/* modes_ritz.c: real modes from an earlier solution of a nearby model (the next case of a sweep,
 * whose contact and joint stiffness moved a little): Rayleigh-Ritz on
 * V = [Phi0, (K - sigma M)^-1 M Phi0], the earlier modes with the guards above their band and one
 * block inverse-iteration step from them (one multi-column solve through the factor, BLAS-3, where
 * Lanczos streams the factor once per vector; the sparse products a block at a time), repeated
 * from the lowest Ritz vectors. A step needs one product with M and none with K: the Ritz vectors
 * carry their M X and K X, and K Y = M X + sigma M Y for Y = (K - sigma M)^-1 M X, so V^T K V and
 * the new K X come from the Gram products; the accepted modes' residuals are computed once more
 * with K and M themselves (the identity holds only as exactly as the solve). Accepted
 * only when every mode's residual ||K x - w^2 M x|| / ||K x|| is at most tol and, with
 * count_check, Sylvester's inertia of K - w_c^2 M at the top of the band counts exactly the modes
 * found below it (no mode of the band outside the span); else the caller solves afresh -- refused
 * as soon as the worst residual's fall per step says tol is out of reach in the steps allowed. A
 * mode that enters the band from above starts near a guard. */
#include "fe.h"
#include "fe_impl.h"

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
    const int m0 = prev ? prev->n : 0, b0 = prev ? prev->n + prev->nguard : 0;
    const int bmax = b0 > m0 + m0 / 4 + 8 ? b0 : m0 + m0 / 4 + 8, kmax = 2 * bmax;
    double sigma = -pow(2 * SQ_PI * (o->shift_hz > 0 ? o->shift_hz : 1.0), 2), *A = NULL, *B = NULL, *C = NULL;
    double *D = NULL, *G = NULL, *w = NULL, *T = NULL, *Kr = NULL, *th = NULL, *Y = NULL, *sc = NULL, worst = 0, prev_worst = 0;
    fe_chol *F = NULL;
    int rc = SQ_OK, i, j, r = 0, m = 0, g = 0, iter, b = b0, k, nkeep, nx = 0;
    fe_int q;
    char msg[200];
    memset(out, 0, sizeof *out);
    *accepted = 0;
    if (factor) *factor = NULL;
    if (!sys->M) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "no mass matrix");
    if (!prev || m0 < 1 || prev->nfree != n || (fe_int)kmax >= n)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "modes", NULL, NULL,
                            "the earlier modes (%d of %lld DOFs) are not of this model (%lld DOFs)", m0,
                            (long long)(prev ? prev->nfree : 0), (long long)n);
    nkeep = o->count + bmax;
    snprintf(msg, sizeof msg, "real modes: subspace iteration from %d earlier modes and %d above the band", m0, b0 - m0);
    sq_progress_report(prog, msg, 0.0);
    /* four n x kmax blocks, reused: V and M V; W = V T and M W; K W; the Ritz vectors X, K X, M X */
    A = sq_malloc((size_t)n * (size_t)kmax * sizeof *A);
    B = sq_malloc((size_t)n * (size_t)kmax * sizeof *B);
    C = sq_malloc((size_t)n * (size_t)kmax * sizeof *C);
    D = sq_malloc((size_t)n * (size_t)kmax * sizeof *D);
    G = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *G);
    T = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *T);
    Kr = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *Kr);
    Y = sq_malloc((size_t)kmax * (size_t)kmax * sizeof *Y);
    w = sq_malloc((size_t)kmax * sizeof *w);
    th = sq_malloc((size_t)kmax * sizeof *th);
    sc = sq_malloc((size_t)kmax * sizeof *sc);
    out->freq_hz = sq_malloc((size_t)nkeep * sizeof *out->freq_hz);
    out->omega2 = sq_malloc((size_t)nkeep * sizeof *out->omega2);
    out->residual = sq_malloc((size_t)nkeep * sizeof *out->residual);
    out->phi = sq_malloc((size_t)n * (size_t)(kmax < nkeep ? kmax : nkeep) * sizeof *out->phi);
    if (!A || !B || !C || !D || !G || !T || !Kr || !Y || !w || !th || !sc || !out->freq_hz || !out->omega2 ||
        !out->residual || !out->phi) {
        rc = nomem(err);
        goto done;
    }
    sq_progress_report(prog, "real modes: factorisation of K - sigma M (CHOLMOD)", 0.0);
    if ((rc = fe_chol_factor(sys->K, sys->M, sigma, &F, NULL, err)) != SQ_OK) goto done;
    memcpy(A, prev->phi, (size_t)n * (size_t)b0 * sizeof *A);
    /* the earlier modes' M X and K X; later steps carry them along with their Ritz vectors */
    if ((rc = fe_csc_symm(sys->M, b, A, B, err)) != SQ_OK) goto done;
    if ((rc = fe_csc_symm(sys->K, b, A, C, err)) != SQ_OK) goto done;
    for (iter = 1; iter <= FE_RITZ_MAX_STEPS; iter++) { /* until every mode's residual passes */
        double wmax = 0, *t;
        k = 2 * b;
        snprintf(msg, sizeof msg, "real modes: subspace step %d: %d-column solve", iter, b);
        sq_progress_report(prog, msg, 0.0);
        /* V = [X, Y] in A, Y = (K - sigma M)^-1 M X; M V in B; K V in C, K Y = M X + sigma M Y */
        memcpy(A + (size_t)b * (size_t)n, B, (size_t)n * (size_t)b * sizeof *A);
        if ((rc = fe_chol_solve(F, A + (size_t)b * (size_t)n, b, err)) != SQ_OK) goto done;
        if ((rc = fe_csc_symm(sys->M, b, A + (size_t)b * (size_t)n, B + (size_t)b * (size_t)n, err)) != SQ_OK) goto done;
        for (q = 0; q < (fe_int)b * n; q++) C[(size_t)b * (size_t)n + (size_t)q] = B[q] + sigma * B[(size_t)b * (size_t)n + (size_t)q];
        /* M-orthonormal coefficients T of (S V^T M V S) = Q D Q^T, S the columns' M-norms' inverse
         * (a step's are 1 / (w^2 - sigma) long), without the directions below 1e-12 of the largest
         * (what a step added nothing new to): W = V T */
        sq_progress_report(prog, "real modes: Rayleigh-Ritz", 0.0);
        sq_gemm(1, k, k, (int)n, 1.0, A, (int)n, B, (int)n, 0.0, G, k);
        /* V^T K V from the same products: X^T K X, and X^T K Y = X^T M X + sigma X^T M Y,
         * Y^T K Y = Y^T M X + sigma Y^T M Y */
        sq_gemm(1, b, b, (int)n, 1.0, A, (int)n, C, (int)n, 0.0, Kr, k);
        for (j = b; j < k; j++) /* the Y columns, then the Y rows of the X columns by symmetry */
            for (i = 0; i < k; i++)
                Kr[(size_t)j * (size_t)k + (size_t)i] = G[(size_t)(j - b) * (size_t)k + (size_t)i] + sigma * G[(size_t)j * (size_t)k + (size_t)i];
        for (j = 0; j < b; j++)
            for (i = b; i < k; i++) Kr[(size_t)j * (size_t)k + (size_t)i] = Kr[(size_t)i * (size_t)k + (size_t)j];
        for (i = 0; i < k; i++) /* symmetric to round-off: its mean */
            for (j = i + 1; j < k; j++)
                Kr[(size_t)i * (size_t)k + (size_t)j] = Kr[(size_t)j * (size_t)k + (size_t)i] =
                    0.5 * (Kr[(size_t)i * (size_t)k + (size_t)j] + Kr[(size_t)j * (size_t)k + (size_t)i]);
        for (j = 0; j < k; j++) sc[j] = G[(size_t)j * (size_t)k + (size_t)j] > 0 ? 1 / sqrt(G[(size_t)j * (size_t)k + (size_t)j]) : 0;
        for (j = 0; j < k; j++)
            for (i = 0; i < k; i++) G[(size_t)j * (size_t)k + (size_t)i] *= sc[i] * sc[j];
        if ((rc = sq_dense_sym_eig(k, G, w, 1, err)) != SQ_OK) goto done;
        for (j = 0; j < k; j++) wmax = fmax(wmax, w[j]);
        for (j = 0, r = 0; j < k; j++) {
            if (!(w[j] > 1e-12 * wmax)) continue;
            for (i = 0; i < k; i++)
                T[(size_t)r * (size_t)k + (size_t)i] = sc[i] * G[(size_t)i * (size_t)k + (size_t)j] / sqrt(w[j]);
            r++;
        }
        /* the projected stiffness T^T (V^T K V) T, its eigenvectors Z; the Ritz vectors V T Z */
        sq_gemm(0, k, r, k, 1.0, Kr, k, T, k, 0.0, Y, k);
        sq_gemm(1, r, r, k, 1.0, T, k, Y, k, 0.0, G, r);
        for (i = 0; i < r; i++)
            for (j = i + 1; j < r; j++)
                G[(size_t)i * (size_t)r + (size_t)j] = G[(size_t)j * (size_t)r + (size_t)i] =
                    0.5 * (G[(size_t)i * (size_t)r + (size_t)j] + G[(size_t)j * (size_t)r + (size_t)i]);
        if ((rc = sq_dense_sym_eig(r, G, th, 1, err)) != SQ_OK) goto done;
        for (j = 0; j < r; j++) /* column-major: vector j */
            for (i = 0; i < r; i++) Kr[(size_t)j * (size_t)r + (size_t)i] = G[(size_t)i * (size_t)r + (size_t)j];
        /* the Ritz vectors the band, its guards and the next step use (ascending: those below the
         * band, then at most max(count, bmax)); the rest of the span is not formed */
        for (j = 0, nx = 0; j < r; j++) nx += th[j] <= 0 || sqrt(th[j]) / (2 * SQ_PI) < o->f_min_hz;
        nx += o->count > bmax ? o->count : bmax;
        if (nx > r) nx = r;
        sq_gemm(0, k, nx, r, 1.0, T, k, Kr, r, 0.0, Y, k); /* coefficients of the Ritz vectors in V */
        sq_gemm(0, (int)n, nx, k, 1.0, A, (int)n, Y, k, 0.0, D, (int)n); /* X */
        sq_gemm(0, (int)n, nx, k, 1.0, B, (int)n, Y, k, 0.0, A, (int)n); /* M X */
        sq_gemm(0, (int)n, nx, k, 1.0, C, (int)n, Y, k, 0.0, B, (int)n); /* K X */
        t = A; /* the blocks turn: X in A, M X in B, K X in C */
        A = D;
        D = C;
        C = B;
        B = t;
        /* the band's modes, ascending, at most count, with their residuals; then the vectors above
         * the band (guards) up to bmax in all */
        for (j = 0, m = 0, g = 0, worst = 0; j < nx; j++) {
            const double lam = th[j], f = lam > 0 ? sqrt(lam) / (2 * SQ_PI) : 0;
            int above = (o->f_max_hz > 0 && f > o->f_max_hz) || m == o->count, slot;
            if (f < o->f_min_hz) continue;
            if (above && m + g >= bmax) break;
            slot = m + g;
            if (!above && g > 0) break; /* a mode of the band above a guard: not expected (ascending) */
            out->omega2[slot] = lam;
            out->freq_hz[slot] = f;
            out->residual[slot] = fe_modes_residual(n, C + (size_t)j * (size_t)n, B + (size_t)j * (size_t)n, lam);
            if (slot < kmax && slot < nkeep)
                memcpy(out->phi + (size_t)slot * (size_t)n, A + (size_t)j * (size_t)n, (size_t)n * sizeof *out->phi);
            if (above) {
                g++;
            } else {
                worst = fmax(worst, out->residual[slot]);
                m++;
            }
        }
        out->ritz_steps = iter;
        snprintf(msg, sizeof msg, "real modes: subspace step %d: %d modes, worst residual %.3g (accept at %.3g)", iter, m,
                 worst, tol);
        sq_progress_report(prog, msg, 0.0);
        if (worst <= tol) break;
        if (iter >= 2) { /* the residual's fall per step so far: refused now where tol is out of reach */
            double rate = prev_worst > 0 ? worst / prev_worst : 1;
            if (rate >= 1 || iter + log(tol / worst) / log(rate) > FE_RITZ_MAX_STEPS + 0.5) {
                snprintf(msg, sizeof msg, "real modes: the residual falls x%.3g a step: %.3g out of reach in %d steps",
                         rate, tol, FE_RITZ_MAX_STEPS);
                sq_progress_report(prog, msg, 0.0);
                break;
            }
        }
        prev_worst = worst;
        b = nx < bmax ? nx : bmax; /* the next step from the lowest Ritz vectors, with guards above, and their
                                  * M X and K X: the blocks' first columns */
    }
    if (m > 0 && worst <= tol) { /* the residuals of the modes kept with K and M themselves (the steps' K X is
                                  * M X + sigma M Y: as exact as the solve) */
        int nk = m + g < kmax && m + g < nkeep ? m + g : (kmax < nkeep ? kmax : nkeep);
        if ((rc = fe_csc_symm(sys->K, nk, out->phi, D, err)) != SQ_OK) goto done;
        if ((rc = fe_csc_symm(sys->M, nk, out->phi, C, err)) != SQ_OK) goto done;
        for (j = 0, worst = 0; j < nk; j++) {
            out->residual[j] = fe_modes_residual(n, D + (size_t)j * (size_t)n, C + (size_t)j * (size_t)n, out->omega2[j]);
            if (j < m) worst = fmax(worst, out->residual[j]);
        }
    }
    out->n = m;
    out->nguard = g;
    out->nfree = n;
    out->requested = o->count;
    out->converged = m;
    *accepted = m > 0 && worst <= tol;
    if (*accepted && o->count_check) { /* the span holds every mode of the band: Sylvester's count */
        double wc = out->omega2[m - 1] * (1 + 1e-6);
        fe_int neg;
        long below = 0;
        if (o->f_max_hz > 0 && g > 0) wc = pow(2 * SQ_PI * o->f_max_hz, 2); /* the band's top */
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
    sq_free(A);
    sq_free(B);
    sq_free(C);
    sq_free(D);
    sq_free(G);
    sq_free(T);
    sq_free(Kr);
    sq_free(Y);
    sq_free(w);
    sq_free(th);
    sq_free(sc);
    if (rc != SQ_OK) fe_modes_free(out);
    return rc;
}
