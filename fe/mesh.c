/* mesh.c: the mesh object -- label indices, set and surface look-up, unit conversion, freeing. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <string.h>
#include <strings.h>

/* Open-addressing hash of labels to indices. */
typedef struct hmap {
    fe_int cap;     /* power of two */
    fe_int *key;    /* label, or INT64_MIN for empty */
    fe_int *val;
    fe_int dup;     /* a duplicated label, or -1 */
} hmap;

typedef struct mesh_index {
    hmap nodes, elems;
} mesh_index;

#define EMPTY INT64_MIN

static fe_int hash(fe_int k, fe_int cap)
{
    uint64_t x = (uint64_t)k * 0x9E3779B97F4A7C15ull;
    return (fe_int)((x >> 17) & (uint64_t)(cap - 1));
}

static int hmap_build(hmap *h, const fe_int *labels, fe_int n)
{
    fe_int i, cap = 16;
    while (cap < 2 * n + 16) cap *= 2;
    h->cap = cap;
    h->dup = -1;
    h->key = sq_malloc((size_t)cap * sizeof *h->key);
    h->val = sq_malloc((size_t)cap * sizeof *h->val);
    if (!h->key || !h->val) return SQ_ERR_NOMEM;
    for (i = 0; i < cap; i++) h->key[i] = EMPTY;
    for (i = 0; i < n; i++) {
        fe_int s = hash(labels[i], cap);
        while (h->key[s] != EMPTY && h->key[s] != labels[i]) s = (s + 1) & (cap - 1);
        if (h->key[s] == labels[i]) {
            if (h->dup < 0) h->dup = labels[i];
            continue;
        }
        h->key[s] = labels[i];
        h->val[s] = i;
    }
    return SQ_OK;
}

static fe_int hmap_get(const hmap *h, fe_int k)
{
    fe_int s;
    if (!h->cap) return -1;
    s = hash(k, h->cap);
    while (h->key[s] != EMPTY) {
        if (h->key[s] == k) return h->val[s];
        s = (s + 1) & (h->cap - 1);
    }
    return -1;
}

int fe_impl_index(fe_mesh *m)
{
    mesh_index *ix = sq_calloc(1, sizeof *ix);
    if (!ix) return SQ_ERR_NOMEM;
    m->index = ix;
    if (hmap_build(&ix->nodes, m->nlabel, m->nn) != SQ_OK) return SQ_ERR_NOMEM;
    if (hmap_build(&ix->elems, m->elabel, m->ne) != SQ_OK) return SQ_ERR_NOMEM;
    return SQ_OK;
}

fe_int fe_mesh_node(const fe_mesh *m, fe_int label)
{
    return m->index ? hmap_get(&((const mesh_index *)m->index)->nodes, label) : -1;
}

fe_int fe_impl_elem(const fe_mesh *m, fe_int label)
{
    return m->index ? hmap_get(&((const mesh_index *)m->index)->elems, label) : -1;
}

fe_int fe_impl_duplicate_node(const fe_mesh *m) { return ((const mesh_index *)m->index)->nodes.dup; }
fe_int fe_impl_duplicate_elem(const fe_mesh *m) { return ((const mesh_index *)m->index)->elems.dup; }

int fe_is_solid(int t)
{
    return t == FE_C3D4 || t == FE_C3D10 || t == FE_C3D8 || t == FE_C3D8I || t == FE_C3D20 ||
           t == FE_C3D20R;
}

static const fe_set *find_set(const fe_set *sets, int n, const char *name)
{
    int i;
    for (i = 0; i < n; i++)
        if (sets[i].items && !strcasecmp(sets[i].name, name)) return &sets[i];
    return NULL;
}

const fe_set *fe_mesh_nset(const fe_mesh *m, const char *name) { return find_set(m->nsets, m->nnsets, name); }
const fe_set *fe_mesh_elset(const fe_mesh *m, const char *name) { return find_set(m->elsets, m->nelsets, name); }

int fe_mesh_surface(const fe_mesh *m, const char *name)
{
    int i;
    for (i = 0; i < m->nsurf; i++)
        if (!strcasecmp(m->surf[i].name, name)) return i;
    return -1;
}

const fe_coupling *fe_mesh_coupling(const fe_mesh *m, const char *name)
{
    int i;
    for (i = 0; i < m->ncoup; i++)
        if (!strcasecmp(m->coup[i].name, name)) return &m->coup[i];
    return NULL;
}

void fe_mesh_to_si(fe_mesh *m, fe_units units)
{
    fe_int i;
    int k;
    if (units != FE_UNITS_MM_N_T_S) return;
    /* mm -> m, MPa -> Pa, t/mm^3 -> kg/m^3, N/mm -> N/m, N mm/rad -> N m/rad, t -> kg */
    for (i = 0; i < 3 * m->nn; i++) m->x[i] *= 1e-3;
    for (k = 0; k < m->nmat; k++) {
        int q;
        m->mat[k].E *= 1e6;
        for (q = 0; q < 36; q++) m->mat[k].D[q] *= 1e6;
        m->mat[k].rho *= 1e12;
    }
    for (k = 0; k < m->nori; k++) {
        int q;
        for (q = 0; q < 3; q++) {
            m->ori[k].a[q] *= 1e-3;
            m->ori[k].b[q] *= 1e-3;
        }
    }
    for (k = 0; k < m->ntie; k++) m->tie[k].tol *= 1e-3;
    for (k = 0; k < m->nprop; k++) {
        fe_elprop *p = &m->prop[k];
        int r, c;
        if (p->type == FE_MASS) p->k *= 1e3;
        else if (p->type == FE_SPRINGA) p->k *= 1e3;
        else if (p->type == FE_SPRING2) {
            /* force/displacement 1e3; moment/rotation 1e-3; mixed 1 */
            int tr1 = p->dof1 < 3, tr2 = p->dof2 < 3;
            p->k *= (tr1 && tr2) ? 1e3 : (!tr1 && !tr2) ? 1e-3 : 1.0;
        } else if (p->type == FE_CONN3D2) {
            for (r = 0; r < 6; r++)
                for (c = 0; c < 6; c++)
                    p->K6[6 * r + c] *= (r < 3 && c < 3) ? 1e3 : (r >= 3 && c >= 3) ? 1e-3 : 1.0;
        }
    }
    for (i = 0; i < m->nbc; i++)
        if (m->bc[i].dof < 3) m->bc[i].value *= 1e-3;
}

double fe_element_eta(const fe_mesh *m, fe_int e)
{
    if (m->eta_elem && !isnan(m->eta_elem[e])) return m->eta_elem[e];
    if (fe_is_solid(m->etype[e]) && m->esec[e] >= 0) return m->mat[m->sec[m->esec[e]].material].eta;
    return 0;
}

int fe_mesh_set_eta(fe_mesh *m, const char *elset, double eta, sq_error *err)
{
    const fe_set *es = fe_mesh_elset(m, elset);
    fe_int e;
    if (!es) return -1;
    if (!m->eta_elem) {
        if (!(m->eta_elem = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *m->eta_elem)))
            return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        for (e = 0; e < m->ne; e++) m->eta_elem[e] = NAN;
    }
    for (e = 0; e < es->n; e++) m->eta_elem[es->items[e]] = eta;
    return SQ_OK;
}

void fe_mesh_free(fe_mesh **mp)
{
    fe_mesh *m;
    int i;
    if (!mp || !*mp) return;
    m = *mp;
    sq_free(m->nlabel);
    sq_free(m->x);
    sq_free(m->elabel);
    sq_free(m->etype);
    sq_free(m->eptr);
    sq_free(m->conn);
    sq_free(m->esec);
    sq_free(m->eline);
    sq_free(m->eta_elem);
    for (i = 0; m->nsets && i < m->nnsets; i++) sq_free(m->nsets[i].items);
    for (i = 0; m->elsets && i < m->nelsets; i++) sq_free(m->elsets[i].items);
    sq_free(m->nsets);
    sq_free(m->elsets);
    for (i = 0; m->surf && i < m->nsurf; i++) {
        sq_free(m->surf[i].faces);
        sq_free(m->surf[i].nodes);
    }
    sq_free(m->surf);
    sq_free(m->mat);
    sq_free(m->ori);
    sq_free(m->sec);
    for (i = 0; m->coup && i < m->ncoup; i++) sq_free(m->coup[i].nodes);
    sq_free(m->coup);
    for (i = 0; m->tie && i < m->ntie; i++) fe_tie_proj_free(&m->tie[i].proj);
    sq_free(m->tie);
    sq_free(m->bc);
    sq_free(m->prop);
    if (m->index) {
        mesh_index *ix = m->index;
        sq_free(ix->nodes.key);
        sq_free(ix->nodes.val);
        sq_free(ix->elems.key);
        sq_free(ix->elems.val);
        sq_free(ix);
    }
    sq_free(m);
    *mp = NULL;
}
