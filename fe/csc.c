/* csc.c: the upper-triangle CSC matrices of the assembly: copy, free, entry lookup and the
 * symmetric products with one vector or a block of columns. */
#include "fe.h"

#include <string.h>

fe_csc *fe_csc_copy(const fe_csc *a)
{
    fe_csc *c = sq_calloc(1, sizeof *c);
    if (!c) return NULL;
    c->n = a->n;
    c->nnz = a->nnz;
    c->p = sq_malloc((size_t)(a->n + 1) * sizeof *c->p);
    c->i = sq_malloc((size_t)(a->nnz ? a->nnz : 1) * sizeof *c->i);
    c->x = sq_malloc((size_t)(a->nnz ? a->nnz : 1) * sizeof *c->x);
    if (!c->p || !c->i || !c->x) {
        fe_csc_free(&c);
        return NULL;
    }
    memcpy(c->p, a->p, (size_t)(a->n + 1) * sizeof *c->p);
    memcpy(c->i, a->i, (size_t)a->nnz * sizeof *c->i);
    memcpy(c->x, a->x, (size_t)a->nnz * sizeof *c->x);
    return c;
}

void fe_csc_free(fe_csc **a)
{
    if (!a || !*a) return;
    sq_free((*a)->p);
    sq_free((*a)->i);
    sq_free((*a)->x);
    sq_free(*a);
    *a = NULL;
}

fe_int fe_csc_entry(const fe_csc *a, fe_int row, fe_int col)
{
    fe_int lo = a->p[col], hi = a->p[col + 1] - 1;
    while (lo <= hi) {
        fe_int mid = lo + (hi - lo) / 2;
        if (a->i[mid] < row) lo = mid + 1;
        else hi = mid - 1;
    }
    return lo < a->p[col + 1] && a->i[lo] == row ? lo : -1;
}

void fe_csc_symv(const fe_csc *a, const double *x, double *y)
{
    fe_int j, k;
    memset(y, 0, (size_t)a->n * sizeof *y);
    for (j = 0; j < a->n; j++)
        for (k = a->p[j]; k < a->p[j + 1]; k++) {
            fe_int i = a->i[k];
            y[i] += a->x[k] * x[j];
            if (i != j) y[j] += a->x[k] * x[i];
        }
}

int fe_csc_symm(const fe_csc *a, int nc, const double *X, double *Y, sq_error *err)
{
    const fe_int n = a->n;
    enum { CH = 64 }; /* columns a pass: a row of the chunk stays in cache */
    const size_t wmax = nc < CH ? (size_t)(nc > 0 ? nc : 1) : CH; /* the panels as wide as the columns asked */
    double *xr = sq_malloc((size_t)(n ? n : 1) * wmax * sizeof *xr), *yr = sq_malloc((size_t)(n ? n : 1) * wmax * sizeof *yr);
    int c0, c, w;
    fe_int j, k, q;
    if (!xr || !yr) {
        sq_free(xr);
        sq_free(yr);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (c0 = 0; c0 < nc; c0 += CH) { /* row-major copies: the inner loops run along a row */
        w = nc - c0 < CH ? nc - c0 : CH;
        for (c = 0; c < w; c++)
            for (q = 0; q < n; q++) xr[(size_t)q * w + c] = X[(size_t)(c0 + c) * n + q];
        memset(yr, 0, (size_t)n * (size_t)w * sizeof *yr);
        for (j = 0; j < n; j++) {
            const double *xj = xr + (size_t)j * w;
            double *yj = yr + (size_t)j * w;
            for (k = a->p[j]; k < a->p[j + 1]; k++) {
                const fe_int i = a->i[k];
                const double v = a->x[k];
                double *yi = yr + (size_t)i * w;
                const double *xi = xr + (size_t)i * w;
                for (c = 0; c < w; c++) yi[c] += v * xj[c];
                if (i != j)
                    for (c = 0; c < w; c++) yj[c] += v * xi[c];
            }
        }
        for (c = 0; c < w; c++)
            for (q = 0; q < n; q++) Y[(size_t)(c0 + c) * n + q] = yr[(size_t)q * w + c];
    }
    sq_free(xr);
    sq_free(yr);
    return SQ_OK;
}

