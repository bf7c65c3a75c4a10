/* modes.c: real modes K phi = w^2 M phi by shift-invert Lanczos (ARPACK dsaupd/dseupd, mode 3)
 * on a CHOLMOD factorisation of K - sigma M; mass-normalised shapes and residuals. The only file
 * that includes ARPACK. */
#include "fe.h"
#include "fe_impl.h"

#include <arpack/arpack.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void fe_modes_opts_defaults(fe_modes_opts *o)
{
    o->count = 20;
    o->f_min_hz = 0;
    o->f_max_hz = 0;
    o->shift_hz = 1.0;
    o->tol = 0;
    o->max_restarts = 0;
    o->max_memory_gb = 0;
    o->method = FE_MODES_METHOD_BLOCK;
    o->block = 0;
}

/* Half of the machine's memory, bytes (8 GiB when it cannot be read). */
static double half_memory(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? 0.5 * (double)pages * (double)size : 8.0 * 1073741824.0;
}

void fe_modes_free(fe_modes *md)
{
    if (!md) return;
    sq_free(md->freq_hz);
    sq_free(md->omega2);
    sq_free(md->phi);
    sq_free(md->residual);
    memset(md, 0, sizeof *md);
}

double fe_modes_residual(fe_int n, const double *kx, const double *mx, double lam)
{
    double nr = 0, nk = 0;
    fe_int q;
    for (q = 0; q < n; q++) {
        nr += (kx[q] - lam * mx[q]) * (kx[q] - lam * mx[q]);
        nk += kx[q] * kx[q];
    }
    return nk > 0 ? sqrt(nr / nk) : sqrt(nr);
}

static const double *sort_vals; /* qsort has no context argument in C11 */
static int cmp_idx(const void *a, const void *b)
{
    double x = sort_vals[*(const int *)a], y = sort_vals[*(const int *)b];
    return (x > y) - (x < y);
}

/* Small models: all modes by LAPACK dsygv on dense K, M. */
static int dense_modes(const fe_system *sys, const fe_modes_opts *o, fe_modes *out, sq_error *err)
{
    fe_int n = sys->K->n, j, k;
    double *K = sq_calloc((size_t)(n * n), sizeof *K), *M = sq_calloc((size_t)(n * n), sizeof *M);
    double *w = sq_malloc((size_t)n * sizeof *w), *x = sq_malloc((size_t)n * sizeof *x);
    double *y = sq_malloc((size_t)n * sizeof *y), *z = sq_malloc((size_t)n * sizeof *z);
    int rc = SQ_OK, m = 0, i;
    if (!K || !M || !w || !x || !y || !z) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (j = 0; j < n; j++)
        for (k = sys->K->p[j]; k < sys->K->p[j + 1]; k++) {
            K[sys->K->i[k] * n + j] = K[j * n + sys->K->i[k]] = sys->K->x[k];
        }
    for (j = 0; j < n; j++)
        for (k = sys->M->p[j]; k < sys->M->p[j + 1]; k++) {
            M[sys->M->i[k] * n + j] = M[j * n + sys->M->i[k]] = sys->M->x[k];
        }
    if ((rc = sq_dense_sym_geneig((int)n, K, M, w, err)) != SQ_OK) goto done;
    out->freq_hz = sq_malloc((size_t)n * sizeof *out->freq_hz);
    out->omega2 = sq_malloc((size_t)n * sizeof *out->omega2);
    out->residual = sq_malloc((size_t)n * sizeof *out->residual);
    out->phi = sq_malloc((size_t)(n * n) * sizeof *out->phi);
    if (!out->freq_hz || !out->omega2 || !out->residual || !out->phi) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (i = 0; i < (int)n && m < o->count; i++) {
        double f = w[i] > 0 ? sqrt(w[i]) / (2 * SQ_PI) : 0;
        if (f < o->f_min_hz || (o->f_max_hz > 0 && f > o->f_max_hz)) continue;
        for (k = 0; k < n; k++) x[k] = K[k * n + i];
        out->omega2[m] = w[i];
        out->freq_hz[m] = f;
        memcpy(out->phi + (size_t)m * (size_t)n, x, (size_t)n * sizeof *x);
        fe_csc_symv(sys->K, x, y);
        fe_csc_symv(sys->M, x, z);
        out->residual[m] = fe_modes_residual(n, y, z, w[i]);
        m++;
    }
    out->n = m;
    out->nfree = n;
done:
    sq_free(K);
    sq_free(M);
    sq_free(w);
    sq_free(x);
    sq_free(y);
    sq_free(z);
    if (rc < 0) fe_modes_free(out);
    return rc;
}

int fe_modes_solve(const fe_system *sys, const fe_modes_opts *o, fe_modes *out,
                   const sq_progress *prog, sq_error *err)
{
    return fe_modes_solve_keep(sys, o, out, NULL, NULL, prog, err);
}

/* ARPACK's shift-invert Lanczos (dsaupd / dseupd, mode 3) on the factor F of K - sigma M: the
 * converged eigenvalues w^2 into d[nev], their M-normalised vectors into z (n x nev). */
static int arpack(const fe_system *sys, fe_chol *F, double sigma, a_int nev, a_int ncv, const fe_modes_opts *o,
                  double *d, double *z, int *nconv, const sq_progress *prog, sq_error *err)
{
    const fe_int n = sys->K->n;
    a_int ido = 0, info = 0, iparam[11] = {0}, ipntr[14] = {0}, lworkl = ncv * (ncv + 8), *select = NULL;
    double *resid = NULL, *v = NULL, *workd = NULL, *workl = NULL;
    int rc = SQ_OK, iter = 0;
    sq_meter meter;
    *nconv = 0;
    resid = sq_malloc((size_t)n * sizeof *resid);
    v = sq_malloc((size_t)n * (size_t)ncv * sizeof *v);
    workd = sq_malloc(3 * (size_t)n * sizeof *workd);
    workl = sq_malloc((size_t)lworkl * sizeof *workl);
    select = sq_calloc((size_t)ncv, sizeof *select);
    if (!resid || !v || !workd || !workl || !select) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL,
                          "out of memory for %d Lanczos vectors of %lld DOFs", (int)ncv, (long long)n);
        goto done;
    }
    { /* a fixed starting vector (info = 1): the same modes whatever ARPACK ran before in this
       * process, so a resumed study reproduces an uninterrupted one digit for digit */
        unsigned long long x = 0x9E3779B97F4A7C15ull;
        fe_int q;
        for (q = 0; q < n; q++) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            resid[q] = (double)(x >> 11) / 9007199254740992.0 - 0.5;
        }
        info = 1;
    }
    iparam[0] = 1;    /* exact shifts */
    iparam[2] = o->max_restarts > 0 ? o->max_restarts : 1000; /* maximum Arnoldi restarts */
    iparam[6] = 3;    /* shift-invert: OP = (K - sigma M)^-1 M, B = M */
    /* shift-invert converges in one to three restarts of ncv - nev solves after the first ncv:
     * the estimate the meter's time left counts on */
    sq_meter_start(&meter, prog, "Lanczos iterations (ARPACK)", (long)ncv + 2L * (long)(ncv - nev), "solves (estimate)");
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)n, "LM", nev, o->tol, resid, ncv, v, (a_int)n, iparam, ipntr,
                 workd, workl, lworkl, &info);
        if (ido == -1 || ido == 1) {
            double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
            if (ido == -1) fe_csc_symv(sys->M, x, y);
            else memcpy(y, workd + ipntr[2] - 1, (size_t)n * sizeof *y);
            if ((rc = fe_chol_solve(F, y, 1, err)) != SQ_OK) goto done;
            sq_meter_step(&meter, ++iter);
        } else if (ido == 2) {
            fe_csc_symv(sys->M, workd + ipntr[0] - 1, workd + ipntr[1] - 1);
        } else {
            break;
        }
    }
    if (info < 0 || (info == 1 && iparam[4] == 0)) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "ARPACK dsaupd", NULL, NULL,
                          "failed with info = %d", (int)info);
        goto done;
    }
    dseupd_c(1, "A", select, d, z, (a_int)n, sigma, "G", (a_int)n, "LM", nev, o->tol, resid, ncv,
             v, (a_int)n, iparam, ipntr, workd, workl, lworkl, &info);
    if (info != 0) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "ARPACK dseupd", NULL, NULL,
                          "failed with info = %d", (int)info);
        goto done;
    }
    *nconv = (int)iparam[4];
done:
    sq_free(resid);
    sq_free(v);
    sq_free(workd);
    sq_free(workl);
    sq_free(select);
    return rc;
}

int fe_modes_solve_keep(const fe_system *sys, const fe_modes_opts *o, fe_modes *out, fe_chol **factor,
                        double *sigma_out, const sq_progress *prog, sq_error *err)
{
    const fe_int n = sys->K->n;
    fe_chol *F = NULL;
    double sigma = -pow(2 * SQ_PI * (o->shift_hz > 0 ? o->shift_hz : 1.0), 2);
    a_int nev, ncv;
    double *d = NULL, *z = NULL, *kx = NULL, *mx = NULL;
    int rc = SQ_OK, i, k, nconv = 0, bsize = o->block, band = 0;
    int block = o->method == FE_MODES_METHOD_BLOCK;
    memset(out, 0, sizeof *out);
    if (factor) *factor = NULL;
    if (!sys->M) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "no mass matrix");
    if (n < 2) return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, NULL, NULL, NULL,
                                   "the model has %lld free DOFs", (long long)n);
    nev = o->count;
    if (nev > n - 1) nev = (a_int)(n - 1);
    ncv = 2 * nev + 20;
    /* the block: a twelfth of the modes, 4 to 16 columns (a 131,100-DOF C3D10 bracket: 50 modes in
     * 21.5 s with 4, 23.5 s with 8, 28.7 s with 16; 200 modes 53.4 s with 8, 49.5 s with 16) */
    if (bsize <= 0) bsize = (int)nev / 12 < 4 ? 4 : (int)nev / 12 > FE_MODES_BLOCK ? FE_MODES_BLOCK : (int)nev / 12;
    /* the block basis: as many vectors as ARPACK's, whole blocks, at least two blocks beyond the modes */
    if (block) {
        ncv = ((ncv + bsize - 1) / bsize) * bsize;
        if (ncv < nev + 2 * bsize) ncv = nev + 2 * bsize;
    }
    /* ARPACK needs nev < n; where its basis would span the model (small models, or modes asked
     * of most of a model's DOFs: 2000 of 2664 ran > 200 s in Lanczos restarts), every mode
     * exactly by LAPACK on the dense matrices, some seconds at FE_MODES_DENSE_MAX DOFs */
    if (n <= 64 || ((ncv + (block ? bsize : 0)) >= n && n <= FE_MODES_DENSE_MAX)) {
        char msg[128];
        snprintf(msg, sizeof msg, "real modes: all of %lld DOFs, dense (LAPACK dsygv)", (long long)n);
        sq_progress_report(prog, msg, 0.0);
        rc = dense_modes(sys, o, out, err);
        out->requested = out->converged = out->n;
        if (rc == SQ_OK) sq_progress_report(prog, "modes", 1.0);
        return rc;
    }
    if (block && ncv + bsize > n) { /* a basis past the model's size (modes asked of most of a
                                     * model above the dense limit): ARPACK's, which fits */
        block = 0;
        ncv = 2 * nev + 20;
    }
    if (ncv > n) ncv = (a_int)n;
    if (ncv <= nev) ncv = nev + 1;
    { /* the Lanczos arrays against the budget, before they are asked for */
        double bytes = block ? 8.0 * ((double)n * ((double)ncv + 4.0 * bsize + (double)nev + 2) + 3.0 * (double)ncv * ncv)
                             : 8.0 * ((double)n * ((double)ncv + (double)nev + 6) + (double)ncv * (ncv + 8));
        double budget = o->max_memory_gb > 0 ? o->max_memory_gb * 1073741824.0 : half_memory();
        char msg[200];
        if (bytes > budget)
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "modes", NULL, NULL,
                                "%d modes of %lld DOFs need %d Lanczos vectors, %.3g GB, above the budget of "
                                "%.3g GB (half of this machine's memory, or the config's max_memory_gb): ask for "
                                "fewer modes (a band: f_max_hz) or raise the budget",
                                (int)nev, (long long)n, (int)ncv, bytes / 1e9, budget / 1e9);
        if (block)
            snprintf(msg, sizeof msg, "real modes: %d of %lld DOFs, block Lanczos, %d vectors in blocks of %d (%.0f MB)",
                     (int)nev, (long long)n, (int)ncv, bsize, bytes / 1e6);
        else
            snprintf(msg, sizeof msg, "real modes: %d of %lld DOFs, %d Lanczos vectors (%.0f MB)", (int)nev, (long long)n,
                     (int)ncv, bytes / 1e6);
        sq_progress_report(prog, msg, 0.0);
    }
    d = sq_malloc((size_t)nev * sizeof *d);
    z = sq_malloc((size_t)n * (size_t)nev * sizeof *z);
    if (!d || !z) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL,
                          "out of memory for %d modes of %lld DOFs", (int)nev, (long long)n);
        goto done;
    }
    sq_progress_report(prog, "factorisation of K - sigma M (CHOLMOD)", 0.0);
    if ((rc = fe_chol_factor(sys->K, sys->M, sigma, &F, NULL, err)) != SQ_OK) goto done;
    sq_progress_report(prog, "factorisation of K - sigma M (CHOLMOD)", 1.0);
    if (block) {
        int restarts, stalled;
        double tol = o->tol > 0 ? o->tol : FE_MODES_BLOCK_TOL, wmax = 2 * SQ_PI * o->f_max_hz;
        /* a band (f_max_hz): stop once it is complete, not at the nev-th mode beyond it */
        double theta_min = o->f_max_hz > 0 && wmax * wmax > sigma ? 1 / (wmax * wmax - sigma) : 0;
        if ((rc = fe_modes_block_lanczos(sys->M, F, sigma, (int)nev, bsize, (int)ncv, tol,
                                         o->max_restarts > 0 ? o->max_restarts : 1000, theta_min, d, z, &nconv,
                                         &restarts, &stalled, &band, prog, err)) != SQ_OK)
            goto done;
        for (i = 0; i < nconv; i++) d[i] = sigma + 1 / d[i]; /* theta = 1 / (w^2 - sigma) */
        out->restarts = restarts;
        if (stalled) { /* ARPACK's single vectors on the same factor (a free-free model at a small shift) */
            sq_progress_report(prog, stalled == 2 ? "real modes: modes at the shift (rigid ones?) too far below the rest for block Lanczos: ARPACK"
                                                  : "real modes: block Lanczos stalled: ARPACK", 0.0);
            out->fallback = 1;
            ncv = 2 * nev + 20 < n ? 2 * nev + 20 : (a_int)n;
            if ((rc = arpack(sys, F, sigma, nev, ncv, o, d, z, &nconv, prog, err)) != SQ_OK) goto done;
        }
    } else if ((rc = arpack(sys, F, sigma, nev, ncv, o, d, z, &nconv, prog, err)) != SQ_OK) {
        goto done;
    }
     if (!(kx = sq_malloc((size_t)n * FE_MODES_BLOCK * sizeof *kx)) || !(mx = sq_malloc((size_t)n * FE_MODES_BLOCK * sizeof *mx))) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    {
        int *order = sq_malloc((size_t)(nconv ? nconv : 1) * sizeof *order), m = 0;
        if (!order) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (i = 0; i < nconv; i++) order[i] = i;
        sort_vals = d;
        qsort(order, (size_t)nconv, sizeof *order, cmp_idx);
        out->freq_hz = sq_malloc((size_t)(nconv ? nconv : 1) * sizeof *out->freq_hz);
        out->omega2 = sq_malloc((size_t)(nconv ? nconv : 1) * sizeof *out->omega2);
        out->residual = sq_malloc((size_t)(nconv ? nconv : 1) * sizeof *out->residual);
        out->phi = sq_malloc((size_t)n * (size_t)(nconv ? nconv : 1) * sizeof *out->phi);
        if (!out->freq_hz || !out->omega2 || !out->residual || !out->phi) {
            sq_free(order);
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (i = 0; i < nconv; i++) {
            double lam = d[order[i]], f = lam > 0 ? sqrt(lam) / (2 * SQ_PI) : 0;
            const double *ph = z + (size_t)order[i] * (size_t)n;
            if (f < o->f_min_hz || (o->f_max_hz > 0 && f > o->f_max_hz)) continue;
            out->omega2[m] = lam;
            out->freq_hz[m] = f;
            memcpy(out->phi + (size_t)m * (size_t)n, ph, (size_t)n * sizeof *ph);
            m++;
        }
        for (i = 0; i < m; i += FE_MODES_BLOCK) { /* residual ||K phi - lam M phi|| / ||K phi||, a block at a time */
            int nb = m - i < FE_MODES_BLOCK ? m - i : FE_MODES_BLOCK, j;
            const double *ph = out->phi + (size_t)i * (size_t)n;
            if ((rc = fe_csc_symm(sys->K, nb, ph, kx, err)) != SQ_OK || (rc = fe_csc_symm(sys->M, nb, ph, mx, err)) != SQ_OK) {
                sq_free(order);
                goto done;
            }
            for (j = 0; j < nb; j++)
                out->residual[i + j] = fe_modes_residual(n, kx + (size_t)j * (size_t)n, mx + (size_t)j * (size_t)n,
                                                         out->omega2[i + j]);
        }
        out->n = m;
        for (i = 0; i < nconv; i++) { /* the converged modes above the band, after the band's: the
                                       * guards of a nearby model's subspace iteration (fe_modes_ritz) */
            double lam = d[order[i]], f = lam > 0 ? sqrt(lam) / (2 * SQ_PI) : 0;
            if (!(o->f_max_hz > 0 && f > o->f_max_hz)) continue;
            out->omega2[m] = lam;
            out->freq_hz[m] = f;
            out->residual[m] = 0; /* not computed */
            memcpy(out->phi + (size_t)m * (size_t)n, z + (size_t)order[i] * (size_t)n, (size_t)n * sizeof *out->phi);
            m++;
        }
        out->nguard = m - out->n;
        out->nfree = n;
        out->requested = (int)nev;
        out->converged = nconv;
        sq_free(order);
        if (nconv < nev && !band) rc = SQ_WARN_NOT_CONVERGED;
        if (o->count_check && nconv > 0) {
            /* every mode below a frequency found once: the band's top where the basis reaches past
             * it, else just above the highest mode (a doublet's partner cut off counts there) */
            double top = 0, wc;
            fe_int neg;
            long below = 0;
            for (i = 0; i < nconv; i++) top = fmax(top, d[i]);
            wc = o->f_max_hz > 0 && top > pow(2 * SQ_PI * o->f_max_hz, 2) ? pow(2 * SQ_PI * o->f_max_hz, 2)
                                                                          : top * (1 + 1e-6);
            for (i = 0; i < nconv; i++) below += d[i] < wc;
            sq_progress_report(prog, "Sturm count (CHOLMOD LDL')", 0.0);
            if ((k = fe_chol_inertia(sys->K, sys->M, wc, &neg, err)) != SQ_OK) { rc = k; goto done; }
            out->count_hz = sqrt(wc) / (2 * SQ_PI);
            out->count_inertia = (long)neg;
            out->count_found = below;
        }
    }
    sq_progress_report(prog, "modes", 1.0);
done:
    if (factor && rc >= 0) { /* the caller's now */
        *factor = F;
        *sigma_out = sigma;
        F = NULL;
    }
    fe_chol_free(&F);
    sq_free(kx);
    sq_free(mx);
    sq_free(d);
    sq_free(z);
    if (rc < 0) fe_modes_free(out);
    return rc;
}
