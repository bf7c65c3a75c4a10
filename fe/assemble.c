/* assemble.c: element matrices of every element (solids, springs, connectors, masses), scattered
 * through the constraint elimination u = T q + g into the reduced K, M (upper CSC) and f. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXED 60 /* DOFs of the largest element (C3D20) */

/* The element's full-DOF list (the order of its matrices); its count, 0 for an element without
 * stiffness or mass (FE_SKIN). */
static int element_dofs(const fe_mesh *m, fe_int e, fe_int *dofs)
{
    int t = m->etype[e], n = (int)(m->eptr[e + 1] - m->eptr[e]), a, d, nn = 0, nd = 3;
    const fe_int *c = m->conn + m->eptr[e];
    if (fe_is_solid(t)) nn = n;
    else if (t == FE_MASS) nn = 1;
    else if (t == FE_SPRINGA) nn = 2;
    else if (t == FE_CONN3D2) nn = 2, nd = 6;
    else if (t == FE_SPRING2) {
        const fe_elprop *p = &m->prop[m->esec[e]];
        dofs[0] = 6 * c[0] + p->dof1;
        dofs[1] = 6 * c[1] + p->dof2;
        return 2;
    }
    for (a = 0; a < nn; a++)
        for (d = 0; d < nd; d++) dofs[nd * a + d] = 6 * c[a] + d;
    return nd * nn;
}

/* Element matrices and their full-DOF list. Returns the DOF count, < 0 on error. */
static int element(const fe_mesh *m, fe_int e, int with_mass, double *ke, double *me, fe_int *dofs,
                   sq_error *err)
{
    int t = m->etype[e], n = (int)(m->eptr[e + 1] - m->eptr[e]), a, d, rc;
    const fe_int *c = m->conn + m->eptr[e];
    (void)element_dofs(m, e, dofs);
    if (fe_is_solid(t)) {
        double xe[3 * 20], D[36], cen[3] = {0, 0, 0};
        const fe_section *s = &m->sec[m->esec[e]];
        const fe_material *mt = &m->mat[s->material];
        for (a = 0; a < n; a++)
            for (d = 0; d < 3; d++) {
                xe[3 * a + d] = m->x[3 * c[a] + d];
                cen[d] += xe[3 * a + d] / n;
            }
        if (with_mass && !mt->has_rho) {
            sq_error_set(err, SQ_ERR_INPUT, m->path, mt->line, 0, NULL, NULL, NULL,
                         "material %s has no *DENSITY (needed for modes; element %lld)", mt->name,
                         (long long)m->elabel[e]);
            return -1;
        }
        if ((rc = fe_material_global_D(m, m->esec[e], cen, D, err)) != SQ_OK) return -1;
        rc = fe_solid_matrices((fe_etype)t, xe, D, mt->rho, ke, with_mass ? me : NULL, err);
        if (rc == SQ_ERR_INPUT) {
            sq_error_set(err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                         "element %lld (%s) has a non-positive Jacobian (inverted or degenerate)",
                         (long long)m->elabel[e], fe_etype_name(t));
            return -1;
        }
        if (rc != SQ_OK) return -1;
        return 3 * n;
    }
    if (t == FE_SKIN) return 0;
    {
        const fe_elprop *p = &m->prop[m->esec[e]];
        int nd = 0, i, j;
        if (t == FE_MASS) {
            memset(ke, 0, 9 * sizeof *ke);
            if (me) {
                memset(me, 0, 9 * sizeof *me);
                for (d = 0; d < 3; d++) me[4 * d] = p->k;
            }
            return 3;
        }
        if (t == FE_SPRINGA) { /* k n n^T on the axial direction */
            double v[3], L = 0;
            for (d = 0; d < 3; d++) {
                v[d] = m->x[3 * c[1] + d] - m->x[3 * c[0] + d];
                L += v[d] * v[d];
            }
            L = sqrt(L);
            if (!(L > 0)) {
                sq_error_set(err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                             "SPRINGA element %lld has coincident nodes (no axis)", (long long)m->elabel[e]);
                return -1;
            }
            for (d = 0; d < 3; d++) v[d] /= L;
            nd = 6;
            for (i = 0; i < 6; i++)
                for (j = 0; j < 6; j++) {
                    double s = ((i < 3) == (j < 3)) ? 1.0 : -1.0;
                    ke[i * 6 + j] = s * p->k * v[i % 3] * v[j % 3];
                }
        } else if (t == FE_SPRING2) {
            nd = 2;
            ke[0] = ke[3] = p->k;
            ke[1] = ke[2] = -p->k;
        } else if (t == FE_CONN3D2) { /* [[K, -K], [-K, K]] on the relative motion u2 - u1 */
            nd = 12;
            for (i = 0; i < 12; i++)
                for (j = 0; j < 12; j++) {
                    double s = ((i < 6) == (j < 6)) ? 1.0 : -1.0;
                    ke[i * 12 + j] = s * p->K6[6 * (i % 6) + j % 6];
                }
        }
        if (me) memset(me, 0, (size_t)nd * nd * sizeof *me);
        return nd;
    }
}

/* Triplet list of the upper triangle. */
typedef struct trip {
    fe_int n, cap;
    fe_int *r, *c;
    double *v;
} trip;

static int trip_add(trip *t, fe_int r, fe_int c, double v)
{
    if (t->n == t->cap) {
        fe_int nc = t->cap ? 2 * t->cap : 1 << 16;
        fe_int *a = sq_realloc(t->r, (size_t)nc * sizeof *a), *b;
        double *x;
        if (!a) return SQ_ERR_NOMEM;
        t->r = a;
        b = sq_realloc(t->c, (size_t)nc * sizeof *b);
        if (!b) return SQ_ERR_NOMEM;
        t->c = b;
        x = sq_realloc(t->v, (size_t)nc * sizeof *x);
        if (!x) return SQ_ERR_NOMEM;
        t->v = x;
        t->cap = nc;
    }
    t->r[t->n] = r;
    t->c[t->n] = c;
    t->v[t->n++] = v;
    return SQ_OK;
}

static void trip_free(trip *t)
{
    sq_free(t->r);
    sq_free(t->c);
    sq_free(t->v);
    memset(t, 0, sizeof *t);
}

/* Compresses triplets (duplicates summed) into CSC with sorted rows. */
static fe_csc *compress(const trip *t, fe_int n)
{
    fe_csc *a = sq_calloc(1, sizeof *a);
    fe_int *cnt = NULL, *mark = NULL, k, j, nz = 0;
    fe_int *ti = NULL;
    double *tx = NULL;
    if (!a) return NULL;
    a->n = n;
    a->p = sq_calloc((size_t)n + 1, sizeof *a->p);
    cnt = sq_calloc((size_t)n + 1, sizeof *cnt);
    ti = sq_malloc((size_t)(t->n ? t->n : 1) * sizeof *ti);
    tx = sq_malloc((size_t)(t->n ? t->n : 1) * sizeof *tx);
    mark = sq_malloc((size_t)(n ? n : 1) * sizeof *mark);
    if (!a->p || !cnt || !ti || !tx || !mark) goto fail;
    for (k = 0; k < t->n; k++) cnt[t->c[k] + 1]++;
    for (j = 0; j < n; j++) cnt[j + 1] += cnt[j];
    for (k = 0; k < t->n; k++) {
        fe_int q = cnt[t->c[k]]++;
        ti[q] = t->r[k];
        tx[q] = t->v[k];
    }
    /* cnt[j] is now the end of column j; sum duplicates with a marker per row */
    for (j = 0; j < n; j++) mark[j] = -1;
    {
        fe_int start = 0;
        for (j = 0; j < n; j++) {
            fe_int end = cnt[j], colstart = nz;
            for (k = start; k < end; k++) {
                fe_int r = ti[k];
                if (mark[r] >= colstart) tx[mark[r]] += tx[k];
                else {
                    mark[r] = nz;
                    ti[nz] = r;
                    tx[nz++] = tx[k];
                }
            }
            a->p[j + 1] = nz;
            start = end;
        }
    }
    /* sort rows within each column (insertion sort: columns are short) */
    for (j = 0; j < n; j++) {
        fe_int s = a->p[j], e = a->p[j + 1], q, r;
        for (q = s + 1; q < e; q++) {
            fe_int ri = ti[q];
            double xv = tx[q];
            for (r = q - 1; r >= s && ti[r] > ri; r--) {
                ti[r + 1] = ti[r];
                tx[r + 1] = tx[r];
            }
            ti[r + 1] = ri;
            tx[r + 1] = xv;
        }
    }
    a->nnz = nz;
    a->i = sq_realloc(ti, (size_t)(nz ? nz : 1) * sizeof *ti);
    a->x = sq_realloc(tx, (size_t)(nz ? nz : 1) * sizeof *tx);
    if (!a->i) a->i = ti;
    if (!a->x) a->x = tx;
    sq_free(cnt);
    sq_free(mark);
    return a;
fail:
    sq_free(cnt);
    sq_free(mark);
    sq_free(ti);
    sq_free(tx);
    fe_csc_free(&a);
    return NULL;
}

int fe_reduced_load(const fe_mesh *m, const fe_dofmap *map, const double *f_ext, double *f, sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke), *fr = sq_calloc((size_t)map->nfull, sizeof *fr);
    fe_int e, dofs[MAXED], i, k;
    int rc = SQ_OK;
    if (!ke || !fr) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if (f_ext) memcpy(fr, f_ext, (size_t)map->nfull * sizeof *fr);
    for (e = 0; e < m->ne; e++) {
        const fe_int *c = m->conn + m->eptr[e];
        fe_int n = m->eptr[e + 1] - m->eptr[e], j;
        int any = 0, nd, a, b;
        for (j = 0; j < n && !any; j++) /* only elements on a prescribed (or coupled) DOF */
            for (a = 0; a < 6; a++) any |= map->g[6 * c[j] + a] != 0;
        if (!any) continue;
        if ((nd = element(m, e, 0, ke, NULL, dofs, err)) < 0) {
            rc = err && err->status ? err->status : SQ_ERR_INPUT;
            goto done;
        }
        for (a = 0; a < nd; a++) { /* f_ext - K g, as fe_assemble */
            double sm = 0;
            for (b = 0; b < nd; b++) sm += ke[a * nd + b] * map->g[dofs[b]];
            fr[dofs[a]] -= sm;
        }
    }
    memset(f, 0, (size_t)map->nfree * sizeof *f);
    for (i = 0; i < map->nfull; i++)
        for (k = map->ptr[i]; k < map->ptr[i + 1]; k++) f[map->col[k]] += map->coef[k] * fr[i];
done:
    sq_free(ke);
    sq_free(fr);
    return rc;
}

int fe_part_bilinear(const fe_mesh *m, const int *part_of, int np, int nvec, const double complex *const *vec,
                     int npair, const int *px, const int *py, const int *kind, double complex *kb, double complex *mb,
                     sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke), *me = sq_malloc(MAXED * MAXED * sizeof *me);
    double complex *kx = sq_malloc((size_t)(nvec ? nvec : 1) * MAXED * sizeof *kx);
    double complex *mx = sq_malloc((size_t)(nvec ? nvec : 1) * MAXED * sizeof *mx);
    unsigned char *need = sq_calloc((size_t)(nvec ? nvec : 1), 2);
    fe_int e, dofs[MAXED];
    int rc = SQ_OK, v, pr;
    memset(kb, 0, (size_t)npair * (size_t)np * sizeof *kb);
    memset(mb, 0, (size_t)npair * (size_t)np * sizeof *mb);
    if (!ke || !me || !kx || !mx || !need) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (pr = 0; pr < npair; pr++) { /* which x need K_e x, which M_e x */
        if (kind[pr] != 1) need[2 * px[pr]] = 1;
        if (kind[pr] != 0) need[2 * px[pr] + 1] = 1;
    }
    for (e = 0; e < m->ne; e++) {
        int p = part_of[e], nd, a, b;
        if (p < 0 || p >= np) continue;
        if ((nd = element(m, e, 1, ke, me, dofs, err)) < 0) { rc = err && err->status ? err->status : SQ_ERR_INPUT; goto done; }
        for (v = 0; v < nvec; v++) /* each vector through the element's matrices once */
            for (a = 0; a < nd; a++) {
                double complex sk = 0, sm = 0;
                if (need[2 * v])
                    for (b = 0; b < nd; b++) sk += ke[a * nd + b] * vec[v][dofs[b]];
                if (need[2 * v + 1])
                    for (b = 0; b < nd; b++) sm += me[a * nd + b] * vec[v][dofs[b]];
                kx[(size_t)v * MAXED + a] = sk;
                mx[(size_t)v * MAXED + a] = sm;
            }
        for (pr = 0; pr < npair; pr++) {
            const double complex *y = vec[py[pr]];
            const double complex *ky = kx + (size_t)px[pr] * MAXED, *my = mx + (size_t)px[pr] * MAXED;
            double complex sk = 0, sm = 0;
            for (a = 0; a < nd; a++) {
                sk += y[dofs[a]] * ky[a];
                sm += y[dofs[a]] * my[a];
            }
            if (kind[pr] != 1) kb[(size_t)pr * np + p] += sk;
            if (kind[pr] != 0) mb[(size_t)pr * np + p] += sm;
        }
    }
done:
    sq_free(ke);
    sq_free(me);
    sq_free(kx);
    sq_free(mx);
    sq_free(need);
    return rc;
}

int fe_part_apply(const fe_mesh *m, const int *part_of, int part, const double *u, double *y, sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke);
    fe_int e, dofs[MAXED];
    int rc = SQ_OK;
    if (!ke) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (e = 0; e < m->ne; e++) {
        int nd, a, b;
        if (part_of[e] != part) continue;
        if ((nd = element(m, e, 0, ke, NULL, dofs, err)) < 0) { rc = err && err->status ? err->status : SQ_ERR_INPUT; break; }
        for (a = 0; a < nd; a++) {
            double s = 0;
            for (b = 0; b < nd; b++) s += ke[a * nd + b] * u[dofs[b]];
            y[dofs[a]] += s;
        }
    }
    sq_free(ke);
    return rc;
}

void fe_system_free(fe_system *s)
{
    if (!s) return;
    fe_csc_free(&s->K);
    fe_csc_free(&s->M);
    sq_free(s->f);
    memset(s, 0, sizeof *s);
}

/* Scatters k (nd x nd, full DOFs) into the reduced triplets: K_ab += T_ia k_ij T_jb (a <= b).
 * With keep_zeros a zero k_ij is an entry too: the stiffness' pattern is then its elements',
 * whatever their values (the hub unit's linearisation fills blocks that are zero at the
 * preload), so one analysis serves each assembly of a mesh (fe_chol_factor_planned). The mass
 * drops them (a solid's consistent mass couples no two directions). */
static int scatter(const fe_dofmap *map, const double *k, const fe_int *dofs, int nd, int keep_zeros, trip *t)
{
    int i, j;
    for (i = 0; i < nd; i++) {
        fe_int di = dofs[i], pi;
        for (pi = map->ptr[di]; pi < map->ptr[di + 1]; pi++) {
            fe_int a = map->col[pi];
            double ca = map->coef[pi];
            for (j = 0; j < nd; j++) {
                fe_int dj = dofs[j], pj;
                double kij = k[i * nd + j];
                if (kij == 0 && !keep_zeros) continue;
                for (pj = map->ptr[dj]; pj < map->ptr[dj + 1]; pj++) {
                    fe_int b = map->col[pj];
                    if (a > b) continue;
                    if (trip_add(t, a, b, ca * kij * map->coef[pj]) != SQ_OK) return SQ_ERR_NOMEM;
                }
            }
        }
    }
    return SQ_OK;
}

fe_csc *fe_csc_with_node_blocks(const fe_csc *a, const fe_dofmap *map, const fe_int *nodes, int n)
{
    static const double zero[9] = {0};
    trip t = {0};
    fe_csc *out = NULL;
    fe_int j, k;
    int q;
    for (j = 0; j < a->n; j++)
        for (k = a->p[j]; k < a->p[j + 1]; k++)
            if (trip_add(&t, a->i[k], j, a->x[k]) != SQ_OK) goto done;
    for (q = 0; q < n; q++) {
        fe_int dofs[3] = {6 * nodes[q], 6 * nodes[q] + 1, 6 * nodes[q] + 2};
        if (scatter(map, zero, dofs, 3, 1, &t) != SQ_OK) goto done;
    }
    out = compress(&t, a->n);
done:
    trip_free(&t);
    return out;
}

static int cmp_int(const void *a, const void *b)
{
    fe_int x = *(const fe_int *)a, y = *(const fe_int *)b;
    return (x > y) - (x < y);
}

/* The upper pattern of the reduced stiffness, values zero: every pair of free DOFs that two full
 * DOFs of one element depend on (through u = T q + g), whatever the element's values (scatter's
 * keep_zeros pattern), built without triplets: each element's free DOFs, their transpose (each free
 * DOF's elements), then each column's rows by a marker, sorted. Memory: the pattern and the two
 * lists, about a twentieth of the triplets it replaces on a C3D10 mesh. */
static fe_csc *pattern(const fe_mesh *m, const fe_dofmap *map)
{
    const fe_int nf = map->nfree, ne = m->ne;
    fe_int *ep = sq_calloc((size_t)ne + 1, sizeof *ep), *mark = sq_malloc((size_t)(nf ? nf : 1) * sizeof *mark);
    fe_int *dp = sq_calloc((size_t)nf + 1, sizeof *dp), *ef = NULL, *de = NULL, e, j, k, q, pass;
    fe_int dofs[MAXED];
    fe_csc *a = sq_calloc(1, sizeof *a);
    if (!ep || !mark || !dp || !a) goto fail;
    a->n = nf;
    for (pass = 0; pass < 2; pass++) { /* the elements' free DOFs: counted, then listed */
        for (j = 0; j < nf; j++) mark[j] = -1;
        for (e = 0; e < ne; e++) {
            int nd = element_dofs(m, e, dofs), i;
            fe_int cnt = 0;
            for (i = 0; i < nd; i++)
                for (k = map->ptr[dofs[i]]; k < map->ptr[dofs[i] + 1]; k++) {
                    fe_int b = map->col[k];
                    if (mark[b] == e) continue;
                    mark[b] = e;
                    if (pass) ef[ep[e] + cnt] = b;
                    cnt++;
                }
            if (!pass) ep[e + 1] = ep[e] + cnt;
        }
        if (!pass && !(ef = sq_malloc((size_t)(ep[ne] ? ep[ne] : 1) * sizeof *ef))) goto fail;
    }
    if (!(de = sq_malloc((size_t)(ep[ne] ? ep[ne] : 1) * sizeof *de))) goto fail;
    for (q = 0; q < ep[ne]; q++) dp[ef[q] + 1]++; /* each free DOF's elements */
    for (j = 0; j < nf; j++) dp[j + 1] += dp[j];
    for (j = 0; j < nf; j++) mark[j] = dp[j];
    for (e = 0; e < ne; e++)
        for (q = ep[e]; q < ep[e + 1]; q++) de[mark[ef[q]]++] = e;
    if (!(a->p = sq_calloc((size_t)nf + 1, sizeof *a->p))) goto fail;
    for (pass = 0; pass < 2; pass++) { /* each column's rows i <= j: counted, then listed */
        for (j = 0; j < nf; j++) mark[j] = -1;
        for (j = 0; j < nf; j++) {
            fe_int cnt = 0, *col = pass ? a->i + a->p[j] : NULL;
            for (k = dp[j]; k < dp[j + 1]; k++)
                for (e = de[k], q = ep[e]; q < ep[e + 1]; q++) {
                    fe_int i = ef[q];
                    if (i > j || mark[i] == j) continue;
                    mark[i] = j;
                    if (pass) col[cnt] = i;
                    cnt++;
                }
            if (!pass) a->p[j + 1] = a->p[j] + cnt;
            else if (cnt > 1) qsort(col, (size_t)cnt, sizeof *col, cmp_int);
        }
        if (!pass) {
            a->nnz = a->p[nf];
            a->i = sq_malloc((size_t)(a->nnz ? a->nnz : 1) * sizeof *a->i);
            a->x = sq_calloc((size_t)(a->nnz ? a->nnz : 1), sizeof *a->x);
            if (!a->i || !a->x) goto fail;
        }
    }
    sq_free(ep);
    sq_free(mark);
    sq_free(dp);
    sq_free(ef);
    sq_free(de);
    return a;
fail:
    sq_free(ep);
    sq_free(mark);
    sq_free(dp);
    sq_free(ef);
    sq_free(de);
    fe_csc_free(&a);
    return NULL;
}

/* Drops the entries no nonzero element value reached (hit[k] == 0), in place: the mass' pattern
 * (a solid's consistent mass couples no two directions), as the triplets without keep_zeros. */
static void compact(fe_csc *a, const unsigned char *hit)
{
    fe_int j, k, nz = 0, s = 0;
    for (j = 0; j < a->n; j++) {
        fe_int e = a->p[j + 1];
        for (k = s; k < e; k++)
            if (hit[k]) {
                a->i[nz] = a->i[k];
                a->x[nz++] = a->x[k];
            }
        s = e;
        a->p[j + 1] = nz;
    }
    a->nnz = nz;
    {
        fe_int *ii = sq_realloc(a->i, (size_t)(nz ? nz : 1) * sizeof *ii);
        double *xx = sq_realloc(a->x, (size_t)(nz ? nz : 1) * sizeof *xx);
        if (ii) a->i = ii;
        if (xx) a->x = xx;
    }
}

static int scatter_add(fe_csc *K, const fe_dofmap *map, const fe_int *dofs, int nd, const double *ke, double scale,
                       unsigned char *hit, fe_int *ra, fe_int *rb);

int fe_assemble(const fe_mesh *m, const fe_dofmap *map, int with_mass, const double *f_ext,
                fe_system *sys, const sq_progress *prog, sq_error *err)
{
    double *ke = NULL, *me = NULL, *fr = NULL;
    unsigned char *hit = NULL;
    fe_int e, dofs[MAXED], i, k, ra, rb;
    int rc = SQ_OK;
    memset(sys, 0, sizeof *sys);
    ke = sq_malloc(MAXED * MAXED * sizeof *ke);
    me = sq_malloc(MAXED * MAXED * sizeof *me);
    fr = sq_calloc((size_t)map->nfull, sizeof *fr);
    sys->f = sq_calloc((size_t)(map->nfree ? map->nfree : 1), sizeof *sys->f);
    if (!ke || !me || !fr || !sys->f || !(sys->K = pattern(m, map)) ||
        (with_mass && (!(sys->M = fe_csc_copy(sys->K)) || !(hit = sq_calloc((size_t)(sys->K->nnz ? sys->K->nnz : 1), 1))))) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if (with_mass) memset(sys->M->x, 0, (size_t)sys->M->nnz * sizeof *sys->M->x);
    if (f_ext) memcpy(fr, f_ext, (size_t)map->nfull * sizeof *fr);
    for (e = 0; e < m->ne; e++) {
        int nd = element(m, e, with_mass, ke, me, dofs, err), a, b;
        if (nd < 0) {
            rc = err && err->status ? err->status : SQ_ERR_INPUT;
            goto done;
        }
        if (nd == 0) continue;
        /* f_ext - K g at element level */
        for (a = 0; a < nd; a++) {
            double s = 0;
            for (b = 0; b < nd; b++) s += ke[a * nd + b] * map->g[dofs[b]];
            fr[dofs[a]] -= s;
        }
        if (scatter_add(sys->K, map, dofs, nd, ke, 1, NULL, &ra, &rb) ||
            (with_mass && scatter_add(sys->M, map, dofs, nd, me, 1, hit, &ra, &rb))) {
            rc = sq_error_set(err, SQ_ERR_ARG, m->path, 0, 0, "assembly", NULL, NULL,
                              "element %lld has an entry (%lld, %lld) outside its own pattern",
                              (long long)m->elabel[e], (long long)ra, (long long)rb);
            goto done;
        }
        if (with_mass) /* total mass: the sum of the x-translation block of M */
            for (a = 0; a < nd; a++)
                for (b = 0; b < nd; b++)
                    if (dofs[a] % 6 == 0 && dofs[b] % 6 == 0) sys->mass_total += me[a * nd + b];
        if (prog && (e & 4095) == 0) sq_progress_report(prog, "assembly", (double)e / (double)m->ne);
    }
    for (i = 0; i < map->nfull; i++)
        for (k = map->ptr[i]; k < map->ptr[i + 1]; k++) sys->f[map->col[k]] += map->coef[k] * fr[i];
    if (with_mass) compact(sys->M, hit);
    sq_progress_report(prog, "assembly", 1.0);
done:
    sq_free(ke);
    sq_free(me);
    sq_free(fr);
    sq_free(hit);
    if (rc != SQ_OK) fe_system_free(sys);
    return rc;
}

int fe_assemble_loss(const fe_mesh *m, const fe_dofmap *map, fe_csc **Keta, sq_error *err)
{
    double *ke = NULL;
    unsigned char *hit = NULL;
    fe_csc *K = NULL;
    fe_int e, dofs[MAXED], ra, rb;
    int rc = SQ_OK, a, any = 0;
    *Keta = NULL;
    for (a = 0; a < m->nmat; a++) any |= m->mat[a].eta > 0;
    for (e = 0; m->eta_elem && e < m->ne; e++) any |= m->eta_elem[e] > 0;
    if (!any) return SQ_OK;
    /* on the stiffness' pattern, then only the entries a damped element reached (as fe_assemble's mass) */
    if (!(ke = sq_malloc(MAXED * MAXED * sizeof *ke)) || !(K = pattern(m, map)) ||
        !(hit = sq_calloc((size_t)(K->nnz ? K->nnz : 1), 1))) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (e = 0; e < m->ne; e++) {
        double eta;
        int nd, i;
        if (m->esec[e] < 0 || m->etype[e] == FE_MASS || m->etype[e] == FE_SKIN) continue;
        eta = fe_element_eta(m, e); /* solids, springs and connectors (an elastomer bush's set) */
        if (!(eta > 0)) continue;
        if ((nd = element(m, e, 0, ke, NULL, dofs, err)) < 0) {
            rc = err && err->status ? err->status : SQ_ERR_INPUT;
            goto done;
        }
        for (i = 0; i < nd * nd; i++) ke[i] *= eta;
        if (scatter_add(K, map, dofs, nd, ke, 1, hit, &ra, &rb)) {
            rc = sq_error_set(err, SQ_ERR_ARG, m->path, 0, 0, "assembly", NULL, NULL,
                              "element %lld has an entry (%lld, %lld) outside its own pattern", (long long)m->elabel[e],
                              (long long)ra, (long long)rb);
            goto done;
        }
    }
    compact(K, hit);
    *Keta = K;
    K = NULL;
done:
    fe_csc_free(&K);
    sq_free(hit);
    sq_free(ke);
    return rc;
}

int fe_internal_force(const fe_mesh *m, const fe_dofmap *map, const double *u, double *r,
                      sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke);
    fe_int e, dofs[MAXED];
    (void)map;
    if (!ke) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    memset(r, 0, (size_t)map->nfull * sizeof *r);
    for (e = 0; e < m->ne; e++) {
        int nd = element(m, e, 0, ke, NULL, dofs, err), a, b;
        if (nd < 0) {
            sq_free(ke);
            return err && err->status ? err->status : SQ_ERR_INPUT;
        }
        for (a = 0; a < nd; a++) {
            double s = 0;
            for (b = 0; b < nd; b++) s += ke[a * nd + b] * u[dofs[b]];
            r[dofs[a]] += s;
        }
    }
    sq_free(ke);
    return SQ_OK;
}

/* Modal gyroscopic matrix of the elements in es (all when NULL) spinning about the unit axis a, per
 * unit spin rate: G = 2 * integral rho N^T [a x] N dV, i.e. G_(ap)(bq) = 2 m_ab [a x]_pq with the
 * scalar mass m_ab = int rho N_a N_b dV (a, b nodes; p, q components). C3D8I: its compatible
 * field only (the bubbles' Coriolis coupling is left out; their inertia is in M). g = Phi^T G Phi (m x m, row-major, skew-symmetric). */
int fe_gyro_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, const fe_set *es,
                  const double axis[3], double *g, sq_error *err)
{
    int nm = md->n, i, j, rc = SQ_OK;
    fe_int k, ne = es ? es->n : m->ne, d, nblk = 0, cap = 0;
    double S[9] = {0, -axis[2], axis[1], axis[2], 0, -axis[0], -axis[1], axis[0], 0};
    double *me = sq_malloc(400 * sizeof *me);
    double *pf = sq_malloc((size_t)map->nfull * sizeof *pf), *y = sq_malloc((size_t)map->nfull * sizeof *y);
    double *yr = sq_malloc((size_t)map->nfree * sizeof *yr), *mab = NULL;
    fe_int *na = NULL, *nb = NULL; /* node pairs (first full DOF) and 2 m_ab */
    memset(g, 0, (size_t)nm * (size_t)nm * sizeof *g);
    if (!me || !pf || !y || !yr) goto nomem;
    for (k = 0; k < ne; k++) { /* the scalar mass blocks, once */
        fe_int e = es ? es->items[k] : k;
        int t = m->etype[e], n = (int)(m->eptr[e + 1] - m->eptr[e]), a, b, dd;
        const fe_int *c = m->conn + m->eptr[e];
        if (fe_is_solid(t)) {
            double xe[3 * 20];
            const fe_material *mt = &m->mat[m->sec[m->esec[e]].material];
            if (!mt->has_rho) {
                rc = sq_error_set(err, SQ_ERR_INPUT, m->path, mt->line, 0, NULL, NULL, NULL,
                                  "material %s has no *DENSITY (needed for the gyroscopic term; element %lld)",
                                  mt->name, (long long)m->elabel[e]);
                goto done;
            }
            for (a = 0; a < n; a++)
                for (dd = 0; dd < 3; dd++) xe[3 * a + dd] = m->x[3 * c[a] + dd];
            if (fe_solid_scalar_mass((fe_etype)t, xe, mt->rho, me) != SQ_OK) {
                rc = sq_error_set(err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                                  "element %lld (%s) has a non-positive Jacobian (inverted or degenerate)",
                                  (long long)m->elabel[e], fe_etype_name(t));
                goto done;
            }
            if (t == FE_C3D8I) n = 8;
        } else if (t == FE_MASS) {
            n = 1;
            me[0] = m->prop[m->esec[e]].k;
        } else {
            continue;
        }
        for (a = 0; a < n; a++)
            for (b = 0; b < n; b++) {
                double v = me[a * n + b];
                if (v == 0) continue;
                if (nblk == cap) {
                    fe_int c2 = cap ? 2 * cap : 4096;
                    void *p1 = sq_realloc(na, (size_t)c2 * sizeof *na), *p2, *p3;
                    if (!p1) goto nomem;
                    na = p1;
                    if (!(p2 = sq_realloc(nb, (size_t)c2 * sizeof *nb))) goto nomem;
                    nb = p2;
                    if (!(p3 = sq_realloc(mab, (size_t)c2 * sizeof *mab))) goto nomem;
                    mab = p3;
                    cap = c2;
                }
                na[nblk] = 6 * c[a];
                nb[nblk] = 6 * c[b];
                mab[nblk++] = 2 * v;
            }
    }
    for (j = 0; j < nm; j++) { /* y = G_full T phi_j, then g_ij = phi_i^T T^T y */
        int p, q;
        for (d = 0; d < map->nfull; d++) {
            double s = 0;
            for (k = map->ptr[d]; k < map->ptr[d + 1]; k++)
                s += map->coef[k] * md->phi[(size_t)j * md->nfree + map->col[k]];
            pf[d] = s;
        }
        memset(y, 0, (size_t)map->nfull * sizeof *y);
        for (k = 0; k < nblk; k++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++)
                    if (S[3 * p + q] != 0) y[na[k] + p] += mab[k] * S[3 * p + q] * pf[nb[k] + q];
        memset(yr, 0, (size_t)map->nfree * sizeof *yr);
        for (d = 0; d < map->nfull; d++)
            for (k = map->ptr[d]; k < map->ptr[d + 1]; k++) yr[map->col[k]] += map->coef[k] * y[d];
        for (i = 0; i < nm; i++) {
            const double *ph = md->phi + (size_t)i * md->nfree;
            double s = 0;
            for (d = 0; d < map->nfree; d++) s += ph[d] * yr[d];
            g[(size_t)i * nm + j] = s;
        }
    }
    goto done;
nomem:
    rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
done:
    sq_free(me);
    sq_free(pf);
    sq_free(y);
    sq_free(yr);
    sq_free(na);
    sq_free(nb);
    sq_free(mab);
    return rc;
}

int fe_part_quadratic(const fe_mesh *m, const fe_dofmap *map, const int *part_of, int np, int nv, const double *ur,
                      const double *ui, double *kq, double *mq, sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke), *me = sq_malloc(MAXED * MAXED * sizeof *me);
    fe_int e, dofs[MAXED];
    int rc = SQ_OK, v;
    memset(kq, 0, (size_t)nv * (size_t)np * sizeof *kq);
    memset(mq, 0, (size_t)nv * (size_t)np * sizeof *mq);
    if (!ke || !me) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (e = 0; e < m->ne; e++) {
        int p = part_of[e], nd, a, b;
        if (p < 0 || p >= np) continue;
        if ((nd = element(m, e, 1, ke, me, dofs, err)) < 0) { rc = err && err->status ? err->status : SQ_ERR_INPUT; goto done; }
        for (v = 0; v < nv; v++) {
            const double *xr = ur + (size_t)v * (size_t)map->nfull, *xi = ui + (size_t)v * (size_t)map->nfull;
            double sk = 0, sm = 0;
            for (a = 0; a < nd; a++) {
                double kr = 0, ki = 0, mr = 0, mi = 0;
                for (b = 0; b < nd; b++) {
                    kr += ke[a * nd + b] * xr[dofs[b]];
                    ki += ke[a * nd + b] * xi[dofs[b]];
                    mr += me[a * nd + b] * xr[dofs[b]];
                    mi += me[a * nd + b] * xi[dofs[b]];
                }
                sk += xr[dofs[a]] * kr + xi[dofs[a]] * ki; /* u^H K u of a real symmetric K */
                sm += xr[dofs[a]] * mr + xi[dofs[a]] * mi;
            }
            kq[(size_t)v * np + p] += sk;
            mq[(size_t)v * np + p] += sm;
        }
    }
done:
    sq_free(ke);
    sq_free(me);
    return rc;
}

/* K_ab += scale T_ia k_ij T_jb (a <= b) over the full DOFs dofs[0..nd-1], on K's entries; 1 and
 * (a, b) for an entry outside the pattern. With hit, a zero k_ij is skipped and every entry a
 * nonzero one reaches is marked (hit[entry] = 1). The sums run in scatter's order, element by
 * element, so the matrix is the triplets' to the last bit. */
static int scatter_add(fe_csc *K, const fe_dofmap *map, const fe_int *dofs, int nd, const double *ke, double scale,
                       unsigned char *hit, fe_int *ra, fe_int *rb)
{
    int i, j;
    for (i = 0; i < nd; i++) {
        fe_int pi;
        for (pi = map->ptr[dofs[i]]; pi < map->ptr[dofs[i] + 1]; pi++)
            for (j = 0; j < nd; j++) {
                fe_int pj;
                if (hit && ke[i * nd + j] == 0) continue;
                for (pj = map->ptr[dofs[j]]; pj < map->ptr[dofs[j] + 1]; pj++) {
                    fe_int a = map->col[pi], b = map->col[pj], at;
                    if (a > b) continue;
                    if ((at = fe_csc_entry(K, a, b)) < 0) {
                        *ra = a;
                        *rb = b;
                        return 1;
                    }
                    K->x[at] += scale * map->coef[pi] * ke[i * nd + j] * map->coef[pj];
                    if (hit) hit[at] = 1;
                }
            }
    }
    return 0;
}

int fe_assemble_element_add(fe_csc *K, const fe_mesh *m, const fe_dofmap *map, fe_int e, double scale, sq_error *err)
{
    double *ke = sq_malloc(MAXED * MAXED * sizeof *ke);
    fe_int dofs[MAXED], a, b;
    int nd, rc = SQ_OK;
    if (!ke) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if ((nd = element(m, e, 0, ke, NULL, dofs, err)) < 0) {
        sq_free(ke);
        return err && err->status ? err->status : SQ_ERR_INPUT;
    }
    if (scatter_add(K, map, dofs, nd, ke, scale, NULL, &a, &b))
        rc = sq_error_set(err, SQ_ERR_ARG, m->path, 0, 0, "assembly", NULL, NULL,
                          "element %lld has an entry (%lld, %lld) outside the assembled pattern",
                          (long long)m->elabel[e], (long long)a, (long long)b);
    sq_free(ke);
    return rc;
}

int fe_assemble_node_block_add(fe_csc *K, const fe_mesh *m, const fe_dofmap *map, fe_int node, int first, int n,
                               const double *kb, const char *what, sq_error *err)
{
    fe_int dofs[6], a, b;
    int i;
    if (node < 0 || node >= m->nn || first < 0 || n < 1 || first + n > 6)
        return sq_error_set(err, SQ_ERR_ARG, m->path, 0, 0, what, NULL, NULL, "no DOFs %d..%d of node %lld", first + 1,
                            first + n, (long long)node);
    for (i = 0; i < n; i++) dofs[i] = 6 * node + first + i;
    if (scatter_add(K, map, dofs, n, kb, 1, NULL, &a, &b))
        return sq_error_set(err, SQ_ERR_ARG, m->path, 0, 0, what, NULL, NULL,
                            "node %lld's spring has an entry (%lld, %lld) outside the assembled pattern",
                            (long long)m->nlabel[node], (long long)a, (long long)b);
    return SQ_OK;
}
