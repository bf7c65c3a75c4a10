/* skin.c: the outer surface of each solid section of a mesh as triangles, for drawing (the
 * report's 3-D viewer). A face of a solid is on its section's skin when no other element of the
 * same section has it (the same corner nodes); parts that touch each keep their own closed skin,
 * so hiding one shows the next. Corner nodes only: a quadratic face is drawn flat. */
#include "fe.h"
#include "fe_impl.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct face_rec {
    fe_int key[4]; /* the corner nodes ascending (a triangle's 4th: INT64_MAX) */
    fe_int e;
    int face, part;
} face_rec;

static int face_cmp(const void *pa, const void *pb)
{
    const face_rec *a = pa, *b = pb;
    int k;
    if (a->part != b->part) return a->part < b->part ? -1 : 1;
    for (k = 0; k < 4; k++)
        if (a->key[k] != b->key[k]) return a->key[k] < b->key[k] ? -1 : 1;
    return 0;
}

static int is_solid(int t)
{
    return t == FE_C3D4 || t == FE_C3D10 || t == FE_C3D8 || t == FE_C3D8I || t == FE_C3D20 || t == FE_C3D20R;
}

static int node_cmp(const void *pa, const void *pb)
{
    fe_int a = *(const fe_int *)pa, b = *(const fe_int *)pb;
    return a < b ? -1 : a > b;
}

void fe_skin_free(fe_skin *sk)
{
    if (!sk) return;
    sq_free(sk->tri);
    sq_free(sk->part);
    sq_free(sk->node);
    memset(sk, 0, sizeof *sk);
}

int fe_mesh_skin(const fe_mesh *m, fe_skin *sk, sq_error *err)
{
    face_rec *f = NULL;
    size_t nf = 0, cap = 0, a, b;
    fe_int e, t = 0, nt = 0;
    int rc = SQ_OK;
    memset(sk, 0, sizeof *sk);
    for (e = 0; e < m->ne; e++) cap += is_solid(m->etype[e]) && m->esec[e] >= 0 ? 6 : 0;
    if (cap == 0) return SQ_OK;
    if (!(f = sq_malloc(cap * sizeof *f))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (e = 0; e < m->ne; e++) {
        int face;
        if (!is_solid(m->etype[e]) || m->esec[e] < 0) continue;
        for (face = 0; face < 6; face++) {
            fe_int nd[8];
            int n = fe_face_nodes(m, e, face, nd), nc, i, j;
            if (n < 0) break;
            nc = n == 3 || n == 6 ? 3 : 4;
            for (i = 0; i < 4; i++) f[nf].key[i] = i < nc ? nd[i] : INT64_MAX;
            for (i = 1; i < nc; i++) /* insertion sort of the corners */
                for (j = i; j > 0 && f[nf].key[j - 1] > f[nf].key[j]; j--) {
                    fe_int x = f[nf].key[j];
                    f[nf].key[j] = f[nf].key[j - 1];
                    f[nf].key[j - 1] = x;
                }
            f[nf].e = e;
            f[nf].face = face;
            f[nf++].part = m->esec[e];
        }
    }
    qsort(f, nf, sizeof *f, face_cmp);
    for (a = 0; a < nf; a = b) { /* count the triangles of the faces seen once */
        for (b = a + 1; b < nf && !face_cmp(&f[a], &f[b]); b++) {}
        if (b == a + 1) nt += f[a].key[3] == INT64_MAX ? 1 : 2;
    }
    sk->tri = sq_malloc(3 * (size_t)(nt ? nt : 1) * sizeof *sk->tri);
    sk->part = sq_malloc((size_t)(nt ? nt : 1) * sizeof *sk->part);
    sk->node = sq_malloc(3 * (size_t)(nt ? nt : 1) * sizeof *sk->node);
    if (!sk->tri || !sk->part || !sk->node) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (a = 0; a < nf; a = b) {
        fe_int nd[8], c[4];
        double ce[3] = {0, 0, 0}, cf[3] = {0, 0, 0}, u[3], v[3], nrm[3], dot = 0;
        const fe_int *en;
        int n, nc, i, k, ne;
        for (b = a + 1; b < nf && !face_cmp(&f[a], &f[b]); b++) {}
        if (b != a + 1) continue;
        n = fe_face_nodes(m, f[a].e, f[a].face, nd);
        nc = n == 3 || n == 6 ? 3 : 4;
        en = m->conn + m->eptr[f[a].e];
        ne = (int)(m->eptr[f[a].e + 1] - m->eptr[f[a].e]);
        /* outward: the face's normal (corner order) points away from the element's centroid */
        for (i = 0; i < ne; i++)
            for (k = 0; k < 3; k++) ce[k] += m->x[3 * en[i] + k] / ne;
        for (i = 0; i < nc; i++)
            for (k = 0; k < 3; k++) cf[k] += m->x[3 * nd[i] + k] / nc;
        for (k = 0; k < 3; k++) {
            u[k] = m->x[3 * nd[1] + k] - m->x[3 * nd[0] + k];
            v[k] = m->x[3 * nd[2] + k] - m->x[3 * nd[0] + k];
        }
        nrm[0] = u[1] * v[2] - u[2] * v[1];
        nrm[1] = u[2] * v[0] - u[0] * v[2];
        nrm[2] = u[0] * v[1] - u[1] * v[0];
        for (k = 0; k < 3; k++) dot += nrm[k] * (cf[k] - ce[k]);
        for (i = 0; i < nc; i++) c[i] = dot >= 0 ? nd[i] : nd[nc - 1 - i];
        sk->tri[3 * t] = c[0];
        sk->tri[3 * t + 1] = c[1];
        sk->tri[3 * t + 2] = c[2];
        sk->part[t++] = f[a].part;
        if (nc == 4) {
            sk->tri[3 * t] = c[0];
            sk->tri[3 * t + 1] = c[2];
            sk->tri[3 * t + 2] = c[3];
            sk->part[t++] = f[a].part;
        }
    }
    sk->nt = nt;
    memcpy(sk->node, sk->tri, 3 * (size_t)nt * sizeof *sk->node);
    qsort(sk->node, 3 * (size_t)nt, sizeof *sk->node, node_cmp);
    for (a = 0, b = 0; a < 3 * (size_t)nt; a++)
        if (b == 0 || sk->node[b - 1] != sk->node[a]) sk->node[b++] = sk->node[a];
    sk->nn = (fe_int)b;
done:
    sq_free(f);
    if (rc != SQ_OK) fe_skin_free(sk);
    return rc;
}
