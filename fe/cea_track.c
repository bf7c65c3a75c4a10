/* cea_track.c: the identities of a CEA run's complex modes along its mu list (by MAC of the
 * modal coordinates, fe/track.c's rule) and their shapes at a spread of the mesh's nodes, kept so
 * that modes of different runs (the load cases of a pipeline run) can be matched by MAC. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <string.h>

/* The tracking points: every k-th node (in mesh order) whose translations carry stiffness, k
 * chosen to keep at most output.mode_shape_nodes; their DOFs' weights are the mass matrix's
 * diagonal (a lumped stand-in for the mass-weighted MAC). */
int fe_cea_track_points(const fe_cea_study *s, fe_cea_run *r, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = r->dofs;
    const fe_csc *M = r->contact.sys.M;
    fe_int n, used = 0, step, k = 0;
    int d;
    r->nsn = 0;
    if (s->shape_nodes <= 0 || !map || !M) return SQ_OK;
    for (n = 0; n < m->nn; n++) used += map->used[6 * n] && map->used[6 * n + 1] && map->used[6 * n + 2];
    if (used == 0) return SQ_OK;
    step = (used + s->shape_nodes - 1) / s->shape_nodes;
    r->sn_node = sq_malloc((size_t)(used / step + 1) * sizeof *r->sn_node);
    r->sn_w = sq_malloc(3 * (size_t)(used / step + 1) * sizeof *r->sn_w);
    if (!r->sn_node || !r->sn_w) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (n = 0; n < m->nn; n++) {
        if (!(map->used[6 * n] && map->used[6 * n + 1] && map->used[6 * n + 2])) continue;
        if (k++ % step) continue;
        for (d = 0; d < 3; d++) { /* the diagonal of M at the DOF's free index (0: not free) */
            fe_int f = map->free_of[6 * n + d], p;
            double w = 0;
            if (f >= 0)
                for (p = M->p[f]; p < M->p[f + 1]; p++)
                    if (M->i[p] == f) w = M->x[p];
            r->sn_w[3 * r->nsn + d] = w;
        }
        r->sn_node[r->nsn++] = n;
    }
    return SQ_OK;
}

/* The shapes Phi q of step i's positive-frequency modes (the unstable ones alone with
 * only_unstable) at the nodes' translations (full DOFs: the free values through the DOF map's
 * dependencies; prescribed parts are not shapes), each divided by its largest component with
 * normalise: their count into *count, their index in cmodes[i] into *kk, the shapes into *shape.
 * The basis' rows at the nodes are gathered a block of rows at a time (each mode's column read
 * in order) and multiplied with the modes' coordinates, real and imaginary parts side by side,
 * in one BLAS-3 product per block. */
enum { SHAPE_ROWS = 1024 };

static int shapes_at(fe_cea_run *r, int i, const double complex *q, const fe_int *node, fe_int nnode, int only_unstable,
                     int normalise, int *count, int **kk, float complex **shape, sq_error *err)
{
    const fe_dofmap *map = r->dofs;
    int nm = r->modes.n, k, nk = 0, j, c, pass;
    size_t ns = 3 * (size_t)nnode, t0, t;
    double *Q = NULL, *P = NULL, *V = NULL, *big = NULL;
    *count = 0;
    if (nnode == 0) return SQ_OK;
    for (k = 0; k < r->ncmodes[i]; k++) nk += r->cmodes[i][k].freq_hz > 0 && (!only_unstable || r->cmodes[i][k].unstable);
    *kk = sq_malloc((size_t)(nk ? nk : 1) * sizeof **kk);
    *shape = sq_malloc((size_t)(nk ? nk : 1) * ns * sizeof **shape);
    if (!*kk || !*shape) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (k = 0; k < r->ncmodes[i]; k++) {
        const fe_cea_mode *md = &r->cmodes[i][k];
        if (md->freq_hz > 0 && (!only_unstable || md->unstable)) (*kk)[(*count)++] = k;
    }
    if (nk == 0 || nm == 0) {
        for (t = 0; t < (size_t)nk * ns; t++) (*shape)[t] = 0;
        return SQ_OK;
    }
    Q = sq_malloc(2 * (size_t)nm * (size_t)nk * sizeof *Q);      /* [Re q_k | Im q_k], nm x 2nk */
    P = sq_malloc((size_t)SHAPE_ROWS * (size_t)nm * sizeof *P);   /* the basis' rows of a block */
    V = sq_malloc((size_t)SHAPE_ROWS * 2 * (size_t)nk * sizeof *V);
    big = sq_calloc((size_t)nk, sizeof *big);
    if (!Q || !P || !V || !big) {
        sq_free(Q);
        sq_free(P);
        sq_free(V);
        sq_free(big);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (c = 0; c < nk; c++) {
        const double complex *qk = q + (size_t)r->cmodes[i][(*kk)[c]].index * nm;
        for (j = 0; j < nm; j++) {
            Q[(size_t)c * nm + j] = creal(qk[j]);
            Q[(size_t)(nk + c) * nm + j] = cimag(qk[j]);
        }
    }
    for (pass = normalise ? 0 : 1; pass < 2; pass++) /* normalise: the largest components first */
        for (t0 = 0; t0 < ns; t0 += SHAPE_ROWS) {
            int nr = (int)(ns - t0 < SHAPE_ROWS ? ns - t0 : SHAPE_ROWS), a;
            for (j = 0; j < nm; j++) {
                const double *phi = r->modes.phi + (size_t)j * r->modes.nfree;
                double *pj = P + (size_t)j * nr;
                for (a = 0; a < nr; a++) {
                    size_t tt = t0 + (size_t)a;
                    fe_int full = 6 * node[tt / 3] + (fe_int)(tt % 3), p;
                    double v = 0;
                    for (p = map->ptr[full]; p < map->ptr[full + 1]; p++) v += map->coef[p] * phi[map->col[p]];
                    pj[a] = v;
                }
            }
            sq_gemm(0, nr, 2 * nk, nm, 1.0, P, nr, Q, nm, 0.0, V, nr);
            for (c = 0; c < nk; c++) {
                float complex *out = *shape + (size_t)c * ns + t0;
                const double *vr = V + (size_t)c * nr, *vi = V + (size_t)(nk + c) * nr;
                double d = pass == 0 || big[c] == 0 ? 1 : big[c];
                for (a = 0; a < nr; a++) {
                    if (pass == 0) big[c] = fmax(big[c], hypot(vr[a], vi[a]));
                    else out[a] = (float complex)((vr[a] + I * vi[a]) / d);
                }
            }
        }
    sq_free(Q);
    sq_free(P);
    sq_free(V);
    sq_free(big);
    return SQ_OK;
}

static int keep_shapes(fe_cea_run *r, int i, const double complex *q, sq_error *err)
{
    if (r->nsn == 0) return SQ_OK;
    return shapes_at(r, i, q, r->sn_node, r->nsn, 0, 0, &r->sn_count[i], &r->sn_k[i], &r->sn_shape[i], err);
}

int fe_cea_view_mu(const fe_cea_study *s, fe_cea_run *r, int i, const double complex *q, sq_error *err)
{
    int rc;
    if (!s->viewer || !r->dofs) return SQ_OK;
    if (i == 0 && (rc = fe_mesh_skin(s->base.mesh, &r->skin, err)) != SQ_OK) return rc;
    return shapes_at(r, i, q, r->skin.node, r->skin.nn, 1, 1, &r->vw_count[i], &r->vw_k[i], &r->vw_shape[i], err);
}

/* The identities of the complex modes at mu step i (fe/track.c): the first step's modes by
 * frequency, each later step's by MAC of the modal coordinates (on the M-orthonormal basis: the
 * mass-weighted MAC of the shapes) with the previous step's (its coordinates in qprev); then the
 * pairs that have coalesced: neighbours whose frequencies are equal to 1e-6 while their real parts
 * split (> 1e-9 |lambda|: one grows, one decays; the frequencies of a merged pair are equal to
 * round-off, those of a disc's doublet 1e-3 apart on the benchmark). */
int fe_cea_track_mu(const fe_cea_study *s, fe_cea_run *out, int i, const double complex *q, const double complex *qprev,
                    int *next_id, sq_error *err)
{
    int m = out->modes.n, n = out->ncmodes[i], np = i > 0 ? out->ncmodes[i - 1] : 0, k, j, na = 0, nb = 0, rc = SQ_OK;
    fe_cea_mode *cm = out->cmodes[i], *pm = i > 0 ? out->cmodes[i - 1] : NULL;
    int *ia = sq_malloc((size_t)(np + n + 2) * 2 * sizeof *ia), *ib, *ida, *idb;
    double *fa = sq_malloc((size_t)(np + n + 2) * 2 * sizeof *fa), *fb, *macb, *mac = NULL;
    (void)s;
    if (!ia || !fa) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    ib = ia + np + 1;
    ida = ib + n + 1;
    idb = ida + np + 1;
    fb = fa + np + 1;
    macb = fb + n + 1;
    for (k = 0; k < n; k++) {
        cm[k].id = cm[k].coalesced = 0;
        cm[k].mac_prev = 0;
        if (cm[k].freq_hz > 0) { ib[nb] = k; fb[nb++] = cm[k].freq_hz; }
    }
    for (k = 0; k < np; k++)
        if (pm[k].freq_hz > 0 && pm[k].id > 0) { ia[na] = k; fa[na] = pm[k].freq_hz; ida[na++] = pm[k].id; }
    if (na == 0) {
        for (k = 0; k < nb; k++) idb[k] = (*next_id)++, macb[k] = 0;
    } else {
        if (!(mac = sq_malloc((size_t)na * (size_t)(nb ? nb : 1) * sizeof *mac))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (k = 0; k < na; k++)
            for (j = 0; j < nb; j++)
                mac[(size_t)k * nb + j] = fe_mac(qprev + (size_t)pm[ia[k]].index * m, q + (size_t)cm[ib[j]].index * m,
                                                 (size_t)m, NULL);
        if ((rc = fe_track_step(mac, na, nb, fa, fb, ida, FE_TRACK_MAC_MIN, idb, macb, next_id, err)) != SQ_OK) goto done;
    }
    for (k = 0; k < nb; k++) {
        cm[ib[k]].id = idb[k];
        cm[ib[k]].mac_prev = macb[k];
    }
    for (k = 0; k + 1 < nb; k++) { /* neighbours in frequency (cm is sorted by it) that merged */
        const fe_cea_mode *x = &cm[ib[k]], *y = &cm[ib[k + 1]];
        double lam = hypot(x->freq_hz * 2 * SQ_PI, x->real_per_s);
        if (fabs(y->freq_hz - x->freq_hz) <= 1e-6 * x->freq_hz && fabs(y->real_per_s - x->real_per_s) > 1e-9 * lam) {
            cm[ib[k]].coalesced = y->id;
            cm[ib[k + 1]].coalesced = x->id;
        }
    }
    if (rc == SQ_OK) rc = keep_shapes(out, i, q, err);
done:
    sq_free(ia);
    sq_free(fa);
    sq_free(mac);
    return rc;
}

