/* modes_block.c: the lowest eigenpairs of OP = (K - sigma M)^-1 M by block Lanczos with thick
 * restarts (the symmetric block Krylov-Schur method: Stewart, SIAM J. Matrix Anal. Appl. 23, 2001;
 * the block form as in Zhou & Saad, Numer. Algorithms 47, 2008), on the factor of K - sigma M
 * fe_modes_solve made. OP is symmetric in the M inner product; its largest eigenvalues
 * theta = 1 / (w^2 - sigma) belong to the lowest modes.
 *
 * Each step solves b columns through the factor at once (BLAS-3: the factor is read once a block,
 * where single-vector Lanczos reads it once a vector and is bound by memory) and orthogonalises
 * them against the whole basis twice (classical Gram-Schmidt in the M inner product, as tall
 * matrix products). With V M-orthonormal and the next block V+ = (OP V_last - V C) R^-1,
 *   OP V = V H + V+ E,  E = [0 .. 0 R],
 * H = V^T M OP V is read off the orthogonalisation's coefficients (its upper triangle; symmetric
 * in exact arithmetic). When the basis holds m vectors, Rayleigh-Ritz: H Y = Y Theta; Ritz pair i
 * has the residual OP x - theta x = V+ E y_i, of M-norm |R y_i(last block)|, converged where that
 * is at most tol |theta|. Unless the nev largest have converged, the k best Ritz vectors are
 * kept (V <- V Y_k, H <- Theta_k), V+ follows them and the basis grows again: OP V_k = V_k Theta_k
 * + V+ E Y_k, so the next block's coefficients against V_k fill H's new border, as in Krylov-Schur.
 * Directions a block adds nothing to (an invariant subspace reached, a multiplicity of a random
 * start) are replaced by random ones orthogonal to the basis. No printing; the progress meter counts
 * solved columns. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <string.h>

#define ROWS 1024 /* rows of the basis a time where it is turned in place (V <- V Y) */

typedef struct bk {
    const fe_csc *M;
    fe_int n;
    double *C, *G, *Q, *w, *T; /* coefficient blocks: C (m + b) x b, G Q T b x b, w b */
    double *Cv;                /* (m + b) x b: a block's coefficients against V, column by column */
    double *tmp;               /* n x b and ROWS x m */
    unsigned long long rng;
} bk;

static void random_columns(bk *k, double *X, int nc)
{
    size_t q, len = (size_t)k->n * (size_t)nc;
    for (q = 0; q < len; q++) {
        k->rng = k->rng * 6364136223846793005ull + 1442695040888963407ull;
        X[q] = (double)(k->rng >> 11) / 9007199254740992.0 - 0.5;
    }
}

/* W (n x nc, M W in MW) against V's c columns: first against columns from..c-1 (those a Lanczos
 * step couples with in exact arithmetic: the two blocks before it, or every kept Ritz vector just
 * after a restart), then against all c (the full reorthogonalisation that keeps V orthonormal in
 * floating point); the coefficients of rows from..c-1 added to Hc (leading dimension ldh) when
 * non-NULL, as ARPACK keeps only the tridiagonal's.
 * MW is M W after. */
static int against(bk *k, const double *V, int c, int from, double *W, double *MW, int nc, double *Hc, int ldh,
                   sq_error *err)
{
    const int n = (int)k->n;
    int pass, i, j, rc;
    for (pass = 0; pass < 2 && c > 0; pass++) {
        const int f = pass == 0 ? from : 0, w = c - f;
        if (w <= 0) continue;
        sq_gemm(1, w, nc, n, 1.0, V + (size_t)f * (size_t)n, n, MW, n, 0.0, k->C, w);
        sq_gemm(0, n, nc, w, -1.0, V + (size_t)f * (size_t)n, n, k->C, w, 1.0, W, n);
        if (Hc) /* only the coupling a Lanczos step has in exact arithmetic enters H (rows from..c-1); the
                 * rest is round-off, and the solves' along the lowest modes, which would otherwise
                 * spread over H and hold the Ritz vectors' last-block parts (the estimates) above it */
            for (j = 0; j < nc; j++)
                for (i = (f < from ? from - f : 0); i < w; i++)
                    Hc[(size_t)j * (size_t)ldh + (size_t)(f + i)] += k->C[(size_t)j * (size_t)w + (size_t)i];
        if ((rc = fe_csc_symm(k->M, nc, W, MW, err)) != SQ_OK) return rc;
    }
    return SQ_OK;
}

/* W (n x r, MW = M W) column by column: each against V's c columns and the block's columns kept
 * before it, twice, with M W computed afresh after each pass (a column that cancels to 1e-9 of
 * itself keeps its own scale, and so does its orthogonality to V, which a block transformation
 * would magnify); kept where it keeps more than 1e-13 of its length. Kept columns first in W and
 * MW; the step's R (rows the kept, W_before = V Cv + W_after R) into k->Q as in within(), the
 * coefficients against V into Cv (c x r). Returns how many were kept. */
static int columnwise(bk *k, const double *V, int c, double *W, double *MW, int r, int nc, double *Cv)
{
    const fe_int n = k->n;
    double *x = k->tmp, *mx = k->tmp + n;
    int j, i, pass, rr = 0;
    fe_int q;
    for (j = 0; j < r; j++)
        for (i = 0; i < r; i++) k->Q[(size_t)j * (size_t)nc + (size_t)i] = 0; /* column j, row i */
    memset(Cv, 0, (size_t)c * (size_t)r * sizeof *Cv);
    for (j = 0; j < r; j++) {
        double nu0 = 0, nu = 0;
        memcpy(x, W + (size_t)j * (size_t)n, (size_t)n * sizeof *x);
        memcpy(mx, MW + (size_t)j * (size_t)n, (size_t)n * sizeof *mx);
        for (q = 0; q < n; q++) nu0 += x[q] * mx[q];
        for (pass = 0; pass < 2; pass++) {
            if (c > 0) { /* against V */
                sq_gemm(1, c, 1, (int)n, 1.0, V, (int)n, mx, (int)n, 0.0, k->C, c);
                sq_gemm(0, (int)n, 1, c, -1.0, V, (int)n, k->C, c, 1.0, x, (int)n);
                for (i = 0; i < c; i++) Cv[(size_t)j * (size_t)c + (size_t)i] += k->C[i];
            }
            for (i = 0; i < rr; i++) { /* against the block's kept columns (M-orthogonal to V too) */
                const double *qi = W + (size_t)i * (size_t)n;
                double cf = 0;
                for (q = 0; q < n; q++) cf += qi[q] * mx[q];
                k->Q[(size_t)j * (size_t)nc + (size_t)i] += cf;
                k->C[c + i] = cf;
            }
            for (i = 0; i < rr; i++) {
                const double *qi = W + (size_t)i * (size_t)n, cf = k->C[c + i];
                for (q = 0; q < n; q++) x[q] -= cf * qi[q];
            }
            fe_csc_symv(k->M, x, mx);
        }
        for (q = 0; q < n; q++) nu += x[q] * mx[q];
        if (!(nu > 1e-26 * nu0) || !(nu > 0)) continue; /* nothing of its own: deflated */
        nu = sqrt(nu);
        for (q = 0; q < n; q++) {
            W[(size_t)rr * (size_t)n + (size_t)q] = x[q] / nu;
            MW[(size_t)rr * (size_t)n + (size_t)q] = mx[q] / nu;
        }
        k->Q[(size_t)j * (size_t)nc + (size_t)rr] = nu;
        rr++;
    }
    return rr;
}

/* W <- W T M-orthonormal (MW with it), W_before = W_after R (R nc x nc column-major, leading
 * dimension ldr): the eigenvectors of the Gram matrix scaled to a unit diagonal, again until it is
 * the identity to 1e-12 (a second pass mends what the first lost to its conditioning; three at
 * most); where the scaled Gram matrix is too ill-conditioned for that (its eigenvalues spread over
 * more than 1e8: the columns nearly dependent, as the first block of a free-free model, whose
 * rigid-body part dwarfs the rest), column by column against V's c columns and each other instead,
 * its coefficients against V's columns from..c-1 added to Hc (leading dimension ldh; NULL: dropped).
 * Returns the directions kept, first; the others have zero rows in R and columns for the caller to
 * fill. */
static int within(bk *k, const double *V, int c, int from, double *W, double *MW, int nc, double *R, int ldr, double *Hc,
                  int ldh, sq_error *err)
{
    const int n = (int)k->n;
    int pass, i, j, l, r = nc, rc;
    for (j = 0; j < nc; j++)
        for (i = 0; i < nc; i++) R[(size_t)j * (size_t)ldr + (size_t)i] = i == j;
    for (pass = 0; pass < 3; pass++) {
        double wmax = 0, wmin = HUGE_VAL, off = 0, d[64];
        int rr = 0, zero = 0;
        sq_gemm(1, r, r, n, 1.0, W, n, MW, n, 0.0, k->G, r);
        for (i = 0; i < r; i++)
            for (j = i; j < r; j++) {
                k->G[(size_t)i * (size_t)r + (size_t)j] = k->G[(size_t)j * (size_t)r + (size_t)i] =
                    0.5 * (k->G[(size_t)i * (size_t)r + (size_t)j] + k->G[(size_t)j * (size_t)r + (size_t)i]);
                off = fmax(off, fabs(k->G[(size_t)i * (size_t)r + (size_t)j] - (i == j)));
            }
        if (pass > 0 && off < 1e-12) break; /* orthonormal already */
        for (i = 0; i < r; i++) {
            double g = k->G[(size_t)i * (size_t)r + (size_t)i];
            zero += !(g > 0);
            d[i] = g > 0 ? 1 / sqrt(g) : 0;
        }
        for (i = 0; i < r; i++)
            for (j = 0; j < r; j++) k->G[(size_t)i * (size_t)r + (size_t)j] *= d[i] * d[j];
        if (!zero) {
            if ((rc = sq_dense_sym_eig(r, k->G, k->w, 1, err)) != SQ_OK) return rc;
            for (j = 0; j < r; j++) {
                wmax = fmax(wmax, k->w[j]);
                wmin = fmin(wmin, k->w[j]);
            }
        }
        if (zero || !(wmin > 1e-8 * wmax)) { /* Hc += Cv R (the coefficients against V, of W before) */
            int a;
            rr = columnwise(k, V, c, W, MW, r, nc, k->Cv);
            if (Hc)
                for (j = 0; j < nc; j++)
                    for (i = from; i < c; i++) {
                        double sum = 0;
                        for (a = 0; a < r; a++) sum += k->Cv[(size_t)a * (size_t)c + (size_t)i] * R[(size_t)j * (size_t)ldr + (size_t)a];
                        Hc[(size_t)j * (size_t)ldh + (size_t)i] += sum;
                    }
        } else {
            /* T = D Q L^-1/2 (largest first), the step's R = L^1/2 Q^T D^-1 */
            for (l = r - 1; l >= 0; l--, rr++)
                for (i = 0; i < r; i++) {
                    double qi = k->G[(size_t)i * (size_t)r + (size_t)l];
                    k->T[(size_t)rr * (size_t)r + (size_t)i] = d[i] * qi / sqrt(k->w[l]);
                    k->Q[(size_t)i * (size_t)nc + (size_t)rr] = sqrt(k->w[l]) * qi / d[i]; /* row rr, column i */
                }
            sq_gemm(0, n, rr, r, 1.0, W, n, k->T, r, 0.0, k->tmp, n);
            memcpy(W, k->tmp, (size_t)n * (size_t)rr * sizeof *W);
            sq_gemm(0, n, rr, r, 1.0, MW, n, k->T, r, 0.0, k->tmp, n);
            memcpy(MW, k->tmp, (size_t)n * (size_t)rr * sizeof *MW);
        }
        /* R <- R_step R on the first r rows (R_step rr x r) */
        for (j = 0; j < nc; j++) {
            double col[64]; /* nc <= 64: the caller's check */
            for (i = 0; i < rr; i++) {
                double sum = 0;
                for (l = 0; l < r; l++) sum += k->Q[(size_t)l * (size_t)nc + (size_t)i] * R[(size_t)j * (size_t)ldr + (size_t)l];
                col[i] = sum;
            }
            for (i = 0; i < nc; i++) R[(size_t)j * (size_t)ldr + (size_t)i] = i < rr ? col[i] : 0;
        }
        r = rr;
    }
    return r;
}

/* The next block at V + c n from OP applied to the block before it (its M product in MVl; the
 * first nlock columns locked, the last restart's kept Ritz vectors ending at column kept):
 * coefficients into H's column block c - b (the rows a Lanczos step couples with) and R into rows
 * c..c+b-1; MVl becomes the new block's M product. */
static int step(bk *k, fe_chol *F, double *V, int c, int nlock, int kept, int b, double *MVl, double *MW, double *H, int ldh, sq_error *err)
{
    const fe_int n = k->n;
    double *W = V + (size_t)c * (size_t)n;
    int rc, r;
    const int from = c - b == kept ? nlock : (c - 2 * b > nlock ? c - 2 * b : nlock);
    memcpy(W, MVl, (size_t)n * (size_t)b * sizeof *W);
    if ((rc = fe_chol_solve(F, W, b, err)) != SQ_OK) return rc;
    if ((rc = fe_csc_symm(k->M, b, W, MW, err)) != SQ_OK) return rc;
    if ((rc = against(k, V, c, from, W, MW, b, H + (size_t)(c - b) * (size_t)ldh, ldh, err)) != SQ_OK) return rc;
    if ((r = within(k, V, c, from, W, MW, b, H + (size_t)(c - b) * (size_t)ldh + c, ldh, H + (size_t)(c - b) * (size_t)ldh, ldh, err)) < 0)
        return r;
    if (r < b) { /* deflated: random directions orthogonal to the basis and the kept ones */
        double *X = W + (size_t)r * (size_t)n, *MX = MW + (size_t)r * (size_t)n, R2[64 * 64];
        int r2;
        if (b > 64) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "modes", NULL, NULL, "block of %d columns", b);
        random_columns(k, X, b - r);
        if ((rc = fe_csc_symm(k->M, b - r, X, MX, err)) != SQ_OK) return rc;
        if ((rc = against(k, V, c + r, 0, X, MX, b - r, NULL, 0, err)) != SQ_OK) return rc;
        if ((r2 = within(k, V, c + r, 0, X, MX, b - r, R2, 64, NULL, 0, err)) < 0) return r2;
        if (r2 < b - r)
            return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "modes", NULL, NULL,
                                "block Lanczos: random directions fell in the basis (%d of %d kept)", r2, b - r);
    }
    memcpy(MVl, MW, (size_t)n * (size_t)b * sizeof *MVl);
    return SQ_OK;
}

/* V[:, 0..kk) <- V[:, 0..c) Y[:, 0..kk) in place, ROWS rows a time (Y c x kk, leading dimension ldy). */
static void turn(bk *k, double *V, int c, const double *Y, int ldy, int kk)
{
    const fe_int n = k->n;
    fe_int r0;
    int j;
    for (r0 = 0; r0 < n; r0 += ROWS) {
        int nr = (int)(n - r0 < ROWS ? n - r0 : ROWS);
        sq_gemm(0, nr, kk, c, 1.0, V + r0, (int)n, Y, ldy, 0.0, k->tmp, nr);
        for (j = 0; j < kk; j++) memcpy(V + (size_t)j * (size_t)n + (size_t)r0, k->tmp + (size_t)j * (size_t)nr, (size_t)nr * sizeof *V);
    }
}

int fe_modes_block_lanczos(const fe_csc *M, fe_chol *F, double sigma, int nev, int b, int m, double tol, int max_restarts,
                           double theta_min, double *theta, double *X, int *nconv, int *restarts, int *stalled,
                           int *band, const sq_progress *prog, sq_error *err)
{
    bk k;
    const fe_int n = M->n;
    const int ldh = m + b;
    double *V = NULL, *MVl = NULL, *MW = NULL, *H = NULL, *Hs = NULL, *th = NULL, *Y = NULL, *res = NULL, *thk = NULL;
    int rc = SQ_OK, c, i, j, cycle, solved = 0, kept = 0, nlock = 0, stall = 0;
    double front_prev = HUGE_VAL;
    sq_meter meter;
    memset(&k, 0, sizeof k);
    *nconv = 0;
    *restarts = 0;
    *stalled = 0;
    *band = 0;
    if (b < 1 || b > 64 || m < nev + 2 * b || (fe_int)(m + b) > n)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "modes", NULL, NULL,
                            "block Lanczos: %d modes, blocks of %d, a basis of %d on %lld DOFs", nev, b, m,
                            (long long)n);
    k.M = M;
    k.n = n;
    k.rng = 0x9E3779B97F4A7C15ull; /* a fixed start: the same modes whatever ran before */
    V = sq_malloc((size_t)n * (size_t)(m + b) * sizeof *V);
    MVl = sq_malloc((size_t)n * (size_t)b * sizeof *MVl);
    MW = sq_malloc((size_t)n * (size_t)b * sizeof *MW);
    k.tmp = sq_malloc((size_t)(n * b > (fe_int)ROWS * (m + b) ? n * b : (fe_int)ROWS * (m + b)) * sizeof *k.tmp);
    k.C = sq_malloc((size_t)(m + 2 * b) * (size_t)b * sizeof *k.C);
    k.Cv = sq_malloc((size_t)(m + b) * (size_t)b * sizeof *k.Cv);
    k.G = sq_malloc((size_t)b * (size_t)b * sizeof *k.G);
    k.Q = sq_malloc((size_t)b * (size_t)b * sizeof *k.Q);
    k.T = sq_malloc((size_t)b * (size_t)b * sizeof *k.T);
    k.w = sq_malloc((size_t)b * sizeof *k.w);
    H = sq_calloc((size_t)ldh * (size_t)ldh, sizeof *H);
    Hs = sq_malloc((size_t)m * (size_t)m * sizeof *Hs);
    Y = sq_malloc((size_t)m * (size_t)m * sizeof *Y);
    th = sq_malloc((size_t)m * sizeof *th);
    res = sq_malloc((size_t)m * sizeof *res);
    thk = sq_malloc((size_t)m * sizeof *thk);
    if (!V || !MVl || !MW || !k.tmp || !k.C || !k.Cv || !k.G || !k.Q || !k.T || !k.w || !H || !Hs || !Y || !th || !res || !thk) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL,
                          "out of memory for %d block-Lanczos vectors of %lld DOFs", m + b, (long long)n);
        goto done;
    }
    random_columns(&k, V, b);
    if ((rc = fe_csc_symm(M, b, V, MVl, err)) != SQ_OK) goto done;
    if ((i = within(&k, V, 0, 0, V, MVl, b, Hs, b, NULL, 0, err)) < 0) { rc = i; goto done; }
    if (i < b) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "modes", NULL, NULL, "block Lanczos: a singular start");
        goto done;
    }
    sq_meter_start(&meter, prog, "block Lanczos iterations", (long)m + 2L * (long)(m - nev), "columns solved (estimate)");
    c = b;
    for (cycle = 0; cycle <= max_restarts; cycle++) {
        const int a0 = nlock, wanted = nev - nlock;
        int kk, nnew, na, space, q;
        for (;;) { /* grow the basis to at most m, the next block beyond it */
            if ((rc = step(&k, F, V, c, nlock, kept, b, MVl, MW, H, ldh, err)) != SQ_OK) goto done;
            solved += b;
            sq_meter_step(&meter, solved);
            if (c + b > m) break;
            c += b;
        }
        /* Rayleigh-Ritz on the active part of H (columns nlock..c-1, upper triangle); theta descending */
        na = c - a0;
        for (j = 0; j < na; j++)
            for (i = 0; i <= j; i++)
                Hs[(size_t)i * (size_t)na + (size_t)j] = Hs[(size_t)j * (size_t)na + (size_t)i] =
                    H[(size_t)(a0 + j) * (size_t)ldh + (size_t)(a0 + i)];
        if ((rc = sq_dense_sym_eig(na, Hs, th, 1, err)) != SQ_OK) goto done;
        for (j = 0; j < na; j++) { /* column j of Y: the j-th largest */
            int src = na - 1 - j;
            for (i = 0; i < na; i++) Y[(size_t)j * (size_t)na + (size_t)i] = Hs[(size_t)i * (size_t)na + (size_t)src];
            res[j] = th[src];
        }
        memcpy(th, res, (size_t)na * sizeof *th);
        for (j = 0; j < na; j++) { /* |R y(last block)| */
            double s2 = 0;
            for (q = 0; q < b; q++) {
                double sum = 0;
                for (i = 0; i < b; i++)
                    sum += H[(size_t)(c - b + i) * (size_t)ldh + (size_t)(c + q)] * Y[(size_t)j * (size_t)na + (size_t)(c - b - a0 + i)];
                s2 += sum * sum;
            }
            res[j] = sqrt(s2);
        }
        /* the converged among the wanted are locked (V's first columns, out of later Rayleigh-Ritz:
         * the small Ritz values keep their own scale), the next best kept; Y's columns in that order */
        if (cycle == 0 && th[0] > 0.1 / -sigma && th[0] > FE_MODES_BLOCK_SPREAD * th[(wanted < na ? wanted : na) - 1]) {
            /* modes at the shift (theta above 0.1 / -sigma: a free-free model's rigid ones at 0,
             * sigma at 1 Hz) far above the rest: each solve's round-off along them, magnified by
             * this spread of theta, holds the others' estimates up and spoils their vectors
             * (measured: frequencies off by 3.6e-7 on a free-free cube at a spread of 1.8e9,
             * residuals of 1.7e-6 on a free-free beam at 4e6), where ARPACK's three-term recurrence
             * is spared: the caller solves otherwise. A clamped corner (lowest mode 50 times the
             * shift's frequency, spread 3e4) converges to ARPACK's frequencies within 1e-11. */
            *stalled = 2;
            *nconv = 0;
            goto done;
        }
        { /* a stall: where the shift lies far below the modes (a free-free model's rigid ones at 0
           * next to elastic ones at kHz, sigma at 1 Hz), each solve's round-off along the lowest
           * modes, magnified by their theta, bounds what the estimates can reach (measured about
           * 1e-11 theta on a free-free cube, with frequencies off by up to 5e-7 where they were
           * taken as converged there); when 10 cycles lock nothing and the wanted's best
           * unconverged estimate has not halved, the caller is told (*stalled) and solves otherwise */
            double front = HUGE_VAL;
            for (j = 0; j < wanted; j++)
                if (!(res[j] <= tol * fabs(th[j]))) front = fmin(front, res[j] / fabs(th[j]));
            for (j = 0, nnew = 0; j < wanted; j++) nnew += res[j] <= tol * fabs(th[j]);
            if (front < 0.5 * front_prev || nnew > 0) {
                front_prev = front;
                stall = 0;
            } else if (++stall >= 10) {
                *stalled = 1;
                *nconv = 0;
                goto done;
            }
        }
        for (j = 0, nnew = 0; j < wanted; j++) nnew += res[j] <= tol * fabs(th[j]);
        space = m - (nlock + nnew);
        kk = wanted - nnew + (space - (wanted - nnew)) / 2;
        if (kk > space - b) kk = space - b;
        if (theta_min > 0 && nlock + nnew > 0) { /* the band: nothing left that could reach into it */
            int open = 0, beyond = 0;
            for (j = 0; j < na; j++) {
                int conv = j < wanted && res[j] <= tol * fabs(th[j]);
                if (!conv && th[j] + res[j] >= theta_min) open = 1;
                if (conv && th[j] < theta_min) beyond++;
            }
            for (j = 0; j < nlock; j++) beyond += theta[j] < theta_min;
            if (!open && beyond >= b) *band = 1;
        }
        if (nlock + nnew == nev || cycle == max_restarts || *band) kk = 0;
        for (j = 0, i = 0; j < na && i < nnew + kk; j++) {
            if (!(j < wanted && res[j] <= tol * fabs(th[j]))) continue;
            memcpy(Hs + (size_t)i * (size_t)na, Y + (size_t)j * (size_t)na, (size_t)na * sizeof *Hs);
            theta[nlock + i] = th[j];
            for (q = 0; q < b; q++) { /* its residual's coefficients on the next block, over theta */
                double sum = 0;
                int ii;
                for (ii = 0; ii < b; ii++)
                    sum += H[(size_t)(c - b + ii) * (size_t)ldh + (size_t)(c + q)] * Y[(size_t)j * (size_t)na + (size_t)(c - b - a0 + ii)];
                k.Cv[(size_t)i * (size_t)b + (size_t)q] = sum / th[j];
            }
            i++;
        }
        for (j = 0, i = nnew; j < na && i < nnew + kk; j++) {
            if (j < wanted && res[j] <= tol * fabs(th[j])) continue;
            memcpy(Hs + (size_t)i * (size_t)na, Y + (size_t)j * (size_t)na, (size_t)na * sizeof *Hs);
            thk[i - nnew] = th[j]; /* the kept Ritz values, for H below */
            i++;
        }
        turn(&k, V + (size_t)a0 * (size_t)n, na, Hs, na, nnew + kk);
        /* the locked purified (Ericsson & Ruhe 1980, as ARPACK's dseupd): x + V+ s / theta = OP x / theta,
         * one more application of OP, which damps what the basis holds of the mesh's highest modes
         * (theta near 0) and so the residual ||K x - w^2 M x||, by the factor |s| / theta <= tol */
        if (nnew > 0) sq_gemm(0, (int)n, nnew, b, 1.0, V + (size_t)c * (size_t)n, (int)n, k.Cv, b, 1.0, V + (size_t)a0 * (size_t)n, (int)n);
        nlock += nnew;
        if (kk == 0) break;
        /* thick restart: the next block after the kept */
        memmove(V + (size_t)(nlock + kk) * (size_t)n, V + (size_t)c * (size_t)n, (size_t)n * (size_t)b * sizeof *V);
        memset(H, 0, (size_t)ldh * (size_t)ldh * sizeof *H);
        for (j = 0; j < kk; j++) H[(size_t)(nlock + j) * (size_t)ldh + (size_t)(nlock + j)] = thk[j];
        kept = nlock + kk;
        c = kept + b;
        (*restarts)++;
    }
    memcpy(X, V, (size_t)n * (size_t)nlock * sizeof *X);
    *nconv = nlock;
done:
    sq_free(V);
    sq_free(MVl);
    sq_free(MW);
    sq_free(k.tmp);
    sq_free(k.C);
    sq_free(k.Cv);
    sq_free(k.G);
    sq_free(k.Q);
    sq_free(k.T);
    sq_free(k.w);
    sq_free(H);
    sq_free(Hs);
    sq_free(Y);
    sq_free(th);
    sq_free(res);
    sq_free(thk);
    return rc;
}
