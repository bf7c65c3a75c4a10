/* track.c: the modal assurance criterion of complex mode shapes (seed 001 eq. 8) and the
 * identity of complex modes along a sequence of eigen-solutions (the mu list of a CEA).
 *
 * MAC(a, b) = |a^H W b|^2 / ((a^H W a)(b^H W b)): 1 for b = c a with any complex c (phase- and
 * scale-invariant), 0 for W-orthogonal shapes. W is the identity, a diagonal, or the mass matrix.
 * On the M-orthonormal real-mode basis of a CEA, the plain MAC of the modal coordinates q is the
 * mass-weighted MAC of the physical shapes Phi q (Phi^T M Phi = I).
 *
 * Tracking rule (fe_track_step): a mode of the new step takes the identity of a mode of the old
 * step when their MAC is at least mac_min; the pairs are taken in order of decreasing MAC (a
 * greedy matching; a MAC tie within 1e-6 goes to the smaller relative frequency change), each
 * mode at most once; a new mode left over gets a new identity. */
#include "fe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double fe_mac(const double complex *a, const double complex *b, size_t n, const double *w)
{
    double complex ab = 0;
    double aa = 0, bb = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        ab += wi * conj(a[i]) * b[i];
        aa += wi * (creal(a[i]) * creal(a[i]) + cimag(a[i]) * cimag(a[i]));
        bb += wi * (creal(b[i]) * creal(b[i]) + cimag(b[i]) * cimag(b[i]));
    }
    if (!(aa > 0) || !(bb > 0)) return 0;
    return (creal(ab) * creal(ab) + cimag(ab) * cimag(ab)) / (aa * bb);
}

int fe_mac_m(const fe_csc *M, const double complex *a, const double complex *b, double *mac, sq_error *err)
{
    size_t n = (size_t)M->n, i;
    double *w = sq_malloc(4 * (n ? n : 1) * sizeof *w), *ar, *ai, *y;
    double complex ab = 0;
    double aa = 0, bb = 0;
    if (!w) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    ar = w;
    ai = w + n;
    y = w + 2 * n; /* M x, then M y for the second vector */
    /* a^H M b = (ar - i ai)^T M (br + i bi); M symmetric: form M ar and M ai once */
    for (i = 0; i < n; i++) {
        ar[i] = creal(a[i]);
        ai[i] = cimag(a[i]);
    }
    fe_csc_symv(M, ar, y);            /* y = M ar */
    fe_csc_symv(M, ai, y + n);        /* y + n = M ai */
    for (i = 0; i < n; i++) {
        ab += (y[i] - I * y[n + i]) * b[i];
        aa += ar[i] * y[i] + ai[i] * y[n + i];
    }
    for (i = 0; i < n; i++) { /* b^H M b */
        ar[i] = creal(b[i]);
        ai[i] = cimag(b[i]);
    }
    fe_csc_symv(M, ar, y);
    fe_csc_symv(M, ai, y + n);
    for (i = 0; i < n; i++) bb += ar[i] * y[i] + ai[i] * y[n + i];
    sq_free(w);
    *mac = aa > 0 && bb > 0 ? (creal(ab) * creal(ab) + cimag(ab) * cimag(ab)) / (aa * bb) : 0;
    return SQ_OK;
}

typedef struct cand {
    int a, b;
    double mac, df;
} cand;

static int cmp_cand(const void *x, const void *y)
{
    const cand *p = x, *q = y;
    if (fabs(p->mac - q->mac) > 1e-6) return p->mac > q->mac ? -1 : 1;
    if (p->df != q->df) return p->df < q->df ? -1 : 1;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return p->b < q->b ? -1 : p->b > q->b;
}

int fe_track_step(const double *mac, int na, int nb, const double *fa, const double *fb, const int *ida,
                  double mac_min, int *idb, double *macb, int *next_id, sq_error *err)
{
    cand *c = sq_malloc((size_t)(na > 0 && nb > 0 ? na * nb : 1) * sizeof *c);
    char *used = sq_calloc((size_t)(na > 0 ? na : 1), 1);
    int i, j, n = 0;
    if (!c || !used) {
        sq_free(c);
        sq_free(used);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (j = 0; j < nb; j++) {
        idb[j] = 0;
        macb[j] = 0;
    }
    for (i = 0; i < na; i++)
        for (j = 0; j < nb; j++)
            if (mac[(size_t)i * nb + j] >= mac_min)
                c[n++] = (cand){i, j, mac[(size_t)i * nb + j], fabs(fb[j] - fa[i]) / fmax(fabs(fa[i]), 1e-300)};
    qsort(c, (size_t)n, sizeof *c, cmp_cand);
    for (i = 0; i < n; i++) {
        if (used[c[i].a] || idb[c[i].b]) continue;
        used[c[i].a] = 1;
        idb[c[i].b] = ida[c[i].a];
        macb[c[i].b] = c[i].mac;
    }
    for (j = 0; j < nb; j++)
        if (!idb[j]) idb[j] = (*next_id)++;
    sq_free(c);
    sq_free(used);
    return SQ_OK;
}
