/* inp_resolve.c: resolution of a read .inp deck -- labels to indices, sets (nested), surfaces,
 * sections, properties, couplings, ties and boundary conditions, each reference checked with the
 * line that made it. */
#include "fe.h"
#include "fe_impl.h"
#include "inp_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- resolution ---------------------------------------------------------------------- */

static int cmp_int(const void *a, const void *b)
{
    fe_int x = *(const fe_int *)a, y = *(const fe_int *)b;
    return (x > y) - (x < y);
}

static fe_int sort_unique(fe_int *v, fe_int n)
{
    fe_int i, k = 0;
    if (n == 0) return 0;
    qsort(v, (size_t)n, sizeof *v, cmp_int);
    for (i = 1; i < n; i++)
        if (v[i] != v[k]) v[++k] = v[i];
    return k + 1;
}

static int ref_err(reader *r, const rawref *ref, const char *fmt, const char *arg)
{
    return sq_error_set(r->err, SQ_ERR_INPUT, ref->file, ref->line, 0, NULL, NULL, NULL, fmt, arg);
}

/* Resolves raw set i (recursively through named members) into the mesh set. depth guards loops. */
static int resolve_set(reader *r, int i, int depth)
{
    rawset *s = &r->sets[i];
    fe_mesh *m = r->m;
    fe_set *out = s->is_elem ? &m->elsets[i] : &m->nsets[i];
    fe_int k, n = 0, cap;
    int j;
    if (out->items || depth > 32) return depth > 32 ? SQ_ERR_INPUT : SQ_OK;
    cap = s->n;
    for (j = 0; j < s->nnames; j++) {
        int q;
        for (q = 0; q < r->nsets; q++)
            if (r->sets[q].is_elem == s->is_elem && !strcmp(r->sets[q].name, s->names[j])) break;
        if (q == r->nsets)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s: member set %s does not exist", s->name, s->names[j]);
        if (q == i) continue;
        if (resolve_set(r, q, depth + 1) != SQ_OK)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s includes itself", s->name);
        cap += s->is_elem ? m->elsets[q].n : m->nsets[q].n;
    }
    out->items = sq_malloc((size_t)(cap ? cap : 1) * sizeof *out->items);
    if (!out->items) return fe_inp_nomem(r);
    snprintf(out->name, sizeof out->name, "%s", s->name);
    for (k = 0; k < s->n; k++) {
        fe_int idx = s->is_elem ? fe_impl_elem(m, s->labels[k]) : fe_mesh_node(m, s->labels[k]);
        if (idx < 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s: %s %lld does not exist", s->name,
                                s->is_elem ? "element" : "node", (long long)s->labels[k]);
        out->items[n++] = idx;
    }
    for (j = 0; j < s->nnames; j++) {
        int q;
        for (q = 0; q < r->nsets; q++)
            if (r->sets[q].is_elem == s->is_elem && !strcmp(r->sets[q].name, s->names[j])) break;
        if (q == i) continue;
        {
            const fe_set *src = s->is_elem ? &m->elsets[q] : &m->nsets[q];
            memcpy(out->items + n, src->items, (size_t)src->n * sizeof *out->items);
            n += src->n;
        }
    }
    out->n = sort_unique(out->items, n);
    return SQ_OK;
}

/* Abaqus face node lists (1-based corner indices). */
static const int hex_faces[6][4] = {{1, 2, 3, 4}, {5, 8, 7, 6}, {1, 5, 6, 2},
                                    {2, 6, 7, 3}, {3, 7, 8, 4}, {4, 8, 5, 1}};
static const int tet_faces[4][3] = {{1, 2, 3}, {1, 4, 2}, {2, 4, 3}, {3, 4, 1}};
/* mid-side nodes of the faces (1-based), quadratic elements */
static const int hex20_mid[6][4] = {{9, 10, 11, 12}, {16, 15, 14, 13}, {17, 13, 18, 9},
                                    {18, 14, 19, 10}, {19, 15, 20, 11}, {20, 16, 17, 12}};
static const int tet10_mid[4][3] = {{5, 6, 7}, {8, 9, 5}, {9, 10, 6}, {10, 8, 7}};

int fe_face_nodes(const fe_mesh *m, fe_int e, int face, fe_int *nodes)
{
    const fe_int *c = m->conn + m->eptr[e];
    int t = m->etype[e], j, n = 0;
    if (t == FE_C3D8 || t == FE_C3D8I || t == FE_C3D20 || t == FE_C3D20R) {
        if (face < 0 || face > 5) return -1;
        for (j = 0; j < 4; j++) nodes[n++] = c[hex_faces[face][j] - 1];
        if (t == FE_C3D20 || t == FE_C3D20R)
            for (j = 0; j < 4; j++) nodes[n++] = c[hex20_mid[face][j] - 1];
        return n;
    }
    if (t == FE_C3D4 || t == FE_C3D10) {
        if (face < 0 || face > 3) return -1;
        for (j = 0; j < 3; j++) nodes[n++] = c[tet_faces[face][j] - 1];
        if (t == FE_C3D10)
            for (j = 0; j < 3; j++) nodes[n++] = c[tet10_mid[face][j] - 1];
        return n;
    }
    return -1;
}

static int find_named(const char (*names)[80], int n, size_t stride, const char *name)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp((const char *)names + (size_t)i * stride, name)) return i;
    return -1;
}

static int resolve_surfaces(reader *r)
{
    fe_mesh *m = r->m;
    int i, j;
    m->surf = sq_calloc((size_t)(r->nsurfs ? r->nsurfs : 1), sizeof *m->surf);
    if (!m->surf) return fe_inp_nomem(r);
    m->nsurf = r->nsurfs;
    for (i = 0; i < r->nsurfs; i++) {
        rawsurf *s = &r->surfs[i];
        fe_surface *o = &m->surf[i];
        fe_int nf = 0, capf = 0, nn = 0, capn = 0;
        snprintf(o->name, sizeof o->name, "%s", s->name);
        o->node_based = s->node_based;
        for (j = 0; j < s->n; j++) {
            const fe_set *set = s->node_based ? fe_mesh_nset(m, s->ref[j]) : fe_mesh_elset(m, s->ref[j]);
            fe_int single = -1, k, cnt;
            if (!set) {
                fe_int lab;
                char *end;
                lab = strtoll(s->ref[j], &end, 10);
                if (*end || end == s->ref[j])
                    return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                        "surface %s: %s set %s does not exist", s->name,
                                        s->node_based ? "node" : "element", s->ref[j]);
                single = s->node_based ? fe_mesh_node(m, lab) : fe_impl_elem(m, lab);
                if (single < 0)
                    return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                        "surface %s: %s %s does not exist", s->name,
                                        s->node_based ? "node" : "element", s->ref[j]);
            }
            cnt = set ? set->n : 1;
            for (k = 0; k < cnt; k++) {
                fe_int idx = set ? set->items[k] : single;
                if (s->node_based) {
                    GROW(o->nodes, nn, capn, 1, fail);
                    o->nodes[nn++] = idx;
                } else {
                    fe_int fn[8];
                    int q, c = fe_face_nodes(m, idx, s->face[j], fn);
                    if (c < 0) {
                        if (m->etype[idx] == FE_SKIN) continue; /* Gmsh skins in the set */
                        return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                            "surface %s: element %lld (%s) has no face S%d", s->name,
                                            (long long)m->elabel[idx], fe_etype_name(m->etype[idx]),
                                            s->face[j] + 1);
                    }
                    GROW(o->faces, nf, capf, 1, fail);
                    o->faces[nf].elem = idx;
                    o->faces[nf].face = s->face[j];
                    nf++;
                    GROW(o->nodes, nn, capn, (fe_int)c, fail);
                    for (q = 0; q < c; q++) o->nodes[nn++] = fn[q];
                }
            }
        }
        o->n = nf;
        o->nn = sort_unique(o->nodes, nn);
        if (o->nn == 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "surface %s is empty", s->name);
    }
    return SQ_OK;
fail:
    return fe_inp_nomem(r);
}

/* Nodes of a surface or node set named by ref (surfaces first, as Abaqus does). */
static int nodes_of(reader *r, const rawref *ref, const fe_int **nodes, fe_int *n)
{
    int s = fe_mesh_surface(r->m, ref->name);
    const fe_set *ns;
    if (s >= 0) {
        *nodes = r->m->surf[s].nodes;
        *n = r->m->surf[s].nn;
        return SQ_OK;
    }
    ns = fe_mesh_nset(r->m, ref->name);
    if (ns) {
        *nodes = ns->items;
        *n = ns->n;
        return SQ_OK;
    }
    return ref_err(r, ref, "surface or node set %s does not exist", ref->name);
}

int fe_inp_resolve(reader *r)
{
    fe_mesh *m = r->m;
    fe_int e, k;
    int i, rc;
    if ((rc = fe_impl_index(m)) != SQ_OK) return rc == SQ_ERR_NOMEM ? fe_inp_nomem(r) : rc;
    { /* duplicate labels */
        fe_int dup = fe_impl_duplicate_node(m);
        if (dup >= 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, 0, 0, NULL, NULL, NULL,
                                "node %lld is defined twice", (long long)dup);
        dup = fe_impl_duplicate_elem(m);
        if (dup >= 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, 0, 0, NULL, NULL, NULL,
                                "element %lld is defined twice", (long long)dup);
    }
    m->conn = sq_malloc((size_t)(r->nconn ? r->nconn : 1) * sizeof *m->conn);
    m->esec = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *m->esec);
    if (!m->conn || !m->esec) return fe_inp_nomem(r);
    for (e = 0; e < m->ne; e++) {
        m->esec[e] = -1;
        for (k = m->eptr[e]; k < m->eptr[e + 1]; k++) {
            fe_int idx = fe_mesh_node(m, r->conn_labels[k]);
            if (idx < 0)
                return sq_error_set(r->err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                                    "element %lld: node %lld does not exist", (long long)m->elabel[e],
                                    (long long)r->conn_labels[k]);
            m->conn[k] = idx;
        }
    }
    /* sets: node sets and element sets share the raw list; split into the mesh arrays */
    m->nsets = sq_calloc((size_t)(r->nsets ? r->nsets : 1), sizeof *m->nsets);
    m->elsets = sq_calloc((size_t)(r->nsets ? r->nsets : 1), sizeof *m->elsets);
    if (!m->nsets || !m->elsets) return fe_inp_nomem(r);
    m->nnsets = m->nelsets = r->nsets; /* slots by raw index; the unused kind stays empty */
    for (i = 0; i < r->nsets; i++)
        if ((rc = resolve_set(r, i, 0)) != SQ_OK) return rc;
    if ((rc = resolve_surfaces(r)) != SQ_OK) return rc;
    /* sections */
    m->sec = sq_calloc((size_t)(r->nsecs ? r->nsecs : 1), sizeof *m->sec);
    if (!m->sec) return fe_inp_nomem(r);
    m->nsec = r->nsecs;
    for (i = 0; i < r->nsecs; i++) {
        rawsec *s = &r->secs[i];
        const fe_set *es = fe_mesh_elset(m, s->elset.name);
        int mi = find_named((const char (*)[80])m->mat, m->nmat, sizeof *m->mat, s->material);
        int oi = -1;
        if (!es) return ref_err(r, &s->elset, "*SOLID SECTION: element set %s does not exist", s->elset.name);
        if (mi < 0) return ref_err(r, &s->elset, "*SOLID SECTION: material %s does not exist", s->material);
        if (m->mat[mi].E < 0 && !m->mat[mi].ortho)
            return ref_err(r, &s->elset, "*SOLID SECTION: material %s has no *ELASTIC", s->material);
        if (s->orientation[0]) {
            oi = find_named((const char (*)[80])m->ori, m->nori, sizeof *m->ori, s->orientation);
            if (oi < 0) return ref_err(r, &s->elset, "*SOLID SECTION: orientation %s does not exist", s->orientation);
        }
        snprintf(m->sec[i].elset, sizeof m->sec[i].elset, "%s", s->elset.name);
        m->sec[i].material = mi;
        m->sec[i].orientation = oi;
        m->sec[i].line = s->elset.line;
        for (k = 0; k < es->n; k++) {
            fe_int el = es->items[k];
            int t = m->etype[el];
            if (t == FE_SKIN) continue;
            if (t != FE_C3D4 && t != FE_C3D10 && t != FE_C3D8 && t != FE_C3D8I && t != FE_C3D20 &&
                t != FE_C3D20R)
                return ref_err(r, &s->elset, "*SOLID SECTION on element set %s holds non-solid elements", s->elset.name);
            if (m->esec[el] >= 0) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &s->elset, "element %s has two sections", lab);
            }
            m->esec[el] = i;
        }
    }
    /* spring, connector and mass properties */
    m->prop = sq_calloc((size_t)(r->nprops ? r->nprops : 1), sizeof *m->prop);
    if (!m->prop) return fe_inp_nomem(r);
    m->nprop = r->nprops;
    for (i = 0; i < r->nprops; i++) {
        rawprop *p = &r->props[i];
        const fe_set *es = fe_mesh_elset(m, p->elset.name);
        fe_elprop *o = &m->prop[i];
        if (!es) return ref_err(r, &p->elset, "element set %s does not exist", p->elset.name);
        snprintf(o->elset, sizeof o->elset, "%s", p->elset.name);
        o->type = p->type;
        o->dof1 = p->dof1;
        o->dof2 = p->dof2;
        o->k = p->k;
        o->line = p->elset.line;
        if (p->type == FE_CONN3D2) {
            int b;
            for (b = 0; b < r->nbehs; b++)
                if (!strcmp(r->behs[b].name, p->behavior)) break;
            if (b == r->nbehs) return ref_err(r, &p->elset, "connector behavior %s does not exist", p->behavior);
            memcpy(o->K6, r->behs[b].K6, sizeof o->K6);
        }
        for (k = 0; k < es->n; k++) {
            fe_int el = es->items[k];
            int t = m->etype[el];
            int ok = (p->type == FE_MASS && t == FE_MASS) || (p->type == FE_CONN3D2 && t == FE_CONN3D2) ||
                     (p->type == FE_NTYPES && (t == FE_SPRINGA || t == FE_SPRING2));
            if (!ok) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &p->elset, "element %s in the set does not match its property", lab);
            }
            if (t == FE_SPRING2 && p->dof1 < 0)
                return ref_err(r, &p->elset, "*SPRING for SPRING2 elements of %s needs the DOF line", p->elset.name);
            if (m->esec[el] >= 0) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &p->elset, "element %s has two properties", lab);
            }
            m->esec[el] = i;
            if (p->type == FE_NTYPES) o->type = (fe_etype)t;
        }
    }
    for (e = 0; e < m->ne; e++)
        if (m->esec[e] < 0 && m->etype[e] != FE_SKIN)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                                "element %lld (%s) has no section or property", (long long)m->elabel[e],
                                fe_etype_name(m->etype[e]));
    /* couplings */
    m->coup = sq_calloc((size_t)(r->ncoups ? r->ncoups : 1), sizeof *m->coup);
    if (!m->coup) return fe_inp_nomem(r);
    m->ncoup = r->ncoups;
    for (i = 0; i < r->ncoups; i++) {
        rawcoup *c = &r->coups[i];
        fe_coupling *o = &m->coup[i];
        const fe_int *nodes = NULL;
        fe_int n = 0;
        if (c->dof_mask == -1) return ref_err(r, &c->surface, "*COUPLING %s has no *KINEMATIC or *DISTRIBUTING", c->name);
        snprintf(o->name, sizeof o->name, "%s", c->name);
        o->ref = fe_mesh_node(m, c->ref_label);
        if (o->ref < 0) {
            char lab[32];
            snprintf(lab, sizeof lab, "%lld", (long long)c->ref_label);
            return ref_err(r, &c->surface, "*COUPLING: reference node %s does not exist", lab);
        }
        if ((rc = nodes_of(r, &c->surface, &nodes, &n)) != SQ_OK) return rc;
        o->nodes = sq_malloc((size_t)n * sizeof *o->nodes);
        if (!o->nodes) return fe_inp_nomem(r);
        o->n = 0;
        for (k = 0; k < n; k++)
            if (nodes[k] != o->ref) o->nodes[o->n++] = nodes[k];
        o->distributing = c->distributing;
        o->dof_mask = c->dof_mask;
        o->line = c->surface.line;
        for (k = 0; k < i; k++)
            if (!strcmp(m->coup[k].name, o->name))
                return ref_err(r, &c->surface, "*COUPLING name %s is used twice", o->name);
    }
    /* ties */
    m->tie = sq_calloc((size_t)(r->nties ? r->nties : 1), sizeof *m->tie);
    if (!m->tie) return fe_inp_nomem(r);
    m->ntie = r->nties;
    for (i = 0; i < r->nties; i++) {
        rawtie *t = &r->ties[i];
        fe_tie *o = &m->tie[i];
        snprintf(o->name, sizeof o->name, "%s", t->name);
        o->slave = fe_mesh_surface(m, t->slave.name);
        o->master = fe_mesh_surface(m, t->master.name);
        o->tol = t->tol;
        o->line = t->slave.line;
        if (o->slave < 0) return ref_err(r, &t->slave, "*TIE: surface %s does not exist", t->slave.name);
        if (o->master < 0) return ref_err(r, &t->master, "*TIE: surface %s does not exist", t->master.name);
        if (m->surf[o->master].node_based)
            return ref_err(r, &t->master, "*TIE: master surface %s must be element-based", t->master.name);
    }
    /* boundary conditions */
    {
        size_t b;
        fe_int cnt = 0;
        for (b = 0; b < r->nbcs; b++) {
            const fe_set *ns = r->bcs[b].target.name[0] ? fe_mesh_nset(r->m, r->bcs[b].target.name) : NULL;
            if (r->bcs[b].target.name[0] && !ns)
                return ref_err(r, &r->bcs[b].target, "*BOUNDARY: node set %s does not exist", r->bcs[b].target.name);
            cnt += (ns ? ns->n : 1) * (r->bcs[b].last - r->bcs[b].first + 1);
        }
        m->bc = sq_malloc((size_t)(cnt ? cnt : 1) * sizeof *m->bc);
        if (!m->bc) return fe_inp_nomem(r);
        for (b = 0; b < r->nbcs; b++) {
            rawbc *rb = &r->bcs[b];
            const fe_set *ns = rb->target.name[0] ? fe_mesh_nset(r->m, rb->target.name) : NULL;
            fe_int n = ns ? ns->n : 1, q;
            for (q = 0; q < n; q++) {
                fe_int node = ns ? ns->items[q] : fe_mesh_node(m, rb->label);
                int d;
                if (node < 0) {
                    char lab[32];
                    snprintf(lab, sizeof lab, "%lld", (long long)rb->label);
                    return ref_err(r, &rb->target, "*BOUNDARY: node %s does not exist", lab);
                }
                for (d = rb->first; d <= rb->last; d++) {
                    m->bc[m->nbc].node = node;
                    m->bc[m->nbc].dof = d - 1;
                    m->bc[m->nbc].value = rb->value;
                    m->nbc++;
                }
            }
        }
    }
    return SQ_OK;
}

