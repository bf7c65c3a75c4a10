/* dofs.c: the DOF map -- which DOFs exist, which are prescribed, and the exact elimination of
 * kinematic and distributing couplings and ties: every full DOF u_i = sum_k T_ik q_k + g_i. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { K_UNUSED = 0, K_FREE = 1, K_FIXED = 2, K_DEP = 3 };

/* Relations of dependent DOFs on other full DOFs, before expansion. */
typedef struct rel {
    fe_int dof;
    fe_int n, cap;
    fe_int *on;
    double *c;
    double g;
    const char *by; /* constraint name, for messages */
} rel;

typedef struct builder {
    const fe_mesh *m;
    fe_int nfull;
    unsigned char *kind;
    unsigned char *used;
    double *val;           /* prescribed values */
    fe_int *relof;         /* [nfull] index into rels or -1 */
    rel *rels;
    fe_int nrel, caprel;
    const char **who;      /* [nfull] what fixed or coupled the DOF first */
    sq_error *err;
} builder;

static const char *const dof_names[6] = {"1 (x)", "2 (y)", "3 (z)", "4 (rx)", "5 (ry)", "6 (rz)"};

static int conflict(builder *b, fe_int d, const char *what)
{
    return sq_error_set(b->err, SQ_ERR_INPUT, b->m->path, 0, 0, NULL, NULL, NULL,
                        "node %lld DOF %s is constrained twice: by %s and by %s",
                        (long long)b->m->nlabel[d / 6], dof_names[d % 6], b->who[d], what);
}

static int fix(builder *b, fe_int d, double v, const char *what)
{
    if (b->kind[d] == K_FIXED) {
        if (b->val[d] != v) return conflict(b, d, what);
        return SQ_OK;
    }
    if (b->kind[d] == K_DEP) return conflict(b, d, what);
    b->kind[d] = K_FIXED;
    b->val[d] = v;
    b->used[d] = 1;
    b->who[d] = what;
    return SQ_OK;
}

/* Starts a relation for dependent DOF d. */
static rel *dep(builder *b, fe_int d, const char *what)
{
    rel *r;
    if (b->kind[d] == K_FIXED || b->kind[d] == K_DEP) {
        conflict(b, d, what);
        return NULL;
    }
    if (b->nrel == b->caprel) {
        fe_int nc = b->caprel ? 2 * b->caprel : 256;
        rel *p = sq_realloc(b->rels, (size_t)nc * sizeof *p);
        if (!p) return NULL;
        b->rels = p;
        b->caprel = nc;
    }
    r = &b->rels[b->nrel];
    memset(r, 0, sizeof *r);
    r->dof = d;
    r->by = what;
    b->relof[d] = b->nrel++;
    b->kind[d] = K_DEP;
    b->used[d] = 1;
    b->who[d] = what;
    return r;
}

static int term(builder *b, rel *r, fe_int on, double c)
{
    if (c == 0) return SQ_OK;
    if (r->n == r->cap) {
        fe_int nc = r->cap ? 2 * r->cap : 8;
        fe_int *o = sq_realloc(r->on, (size_t)nc * sizeof *o);
        double *cc;
        if (!o) return SQ_ERR_NOMEM;
        r->on = o;
        cc = sq_realloc(r->c, (size_t)nc * sizeof *cc);
        if (!cc) return SQ_ERR_NOMEM;
        r->c = cc;
        r->cap = nc;
    }
    r->on[r->n] = on;
    r->c[r->n++] = c;
    b->used[on] = 1;
    return SQ_OK;
}

#define NOMEM(b) sq_error_set((b)->err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL)

/* Kinematic coupling: u_s = u_r + theta_r x (x_s - x_r) on the constrained DOFs; theta_s =
 * theta_r where the slave has rotations. */
static int kinematic(builder *b, const fe_coupling *c)
{
    const fe_mesh *m = b->m;
    fe_int k;
    for (k = 0; k < c->n; k++) {
        fe_int s = c->nodes[k];
        const double *xs = m->x + 3 * s, *xr = m->x + 3 * c->ref;
        double r[3] = {xs[0] - xr[0], xs[1] - xr[1], xs[2] - xr[2]};
        int i;
        for (i = 0; i < 3; i++) {
            rel *q;
            fe_int d = 6 * s + i, R = 6 * c->ref;
            if (!(c->dof_mask & (1 << i)) || !b->used[d]) continue;
            if (!(q = dep(b, d, c->name))) return b->err && b->err->status ? b->err->status : NOMEM(b);
            /* (theta x r)_x = ty rz - tz ry, _y = tz rx - tx rz, _z = tx ry - ty rx */
            if (term(b, q, R + i, 1.0) != SQ_OK) return NOMEM(b);
            if (i == 0 && (term(b, q, R + 4, r[2]) || term(b, q, R + 5, -r[1]))) return NOMEM(b);
            if (i == 1 && (term(b, q, R + 5, r[0]) || term(b, q, R + 3, -r[2]))) return NOMEM(b);
            if (i == 2 && (term(b, q, R + 3, r[1]) || term(b, q, R + 4, -r[0]))) return NOMEM(b);
        }
        for (i = 3; i < 6; i++) {
            rel *q;
            fe_int d = 6 * s + i;
            if (!(c->dof_mask & (1 << i)) || !b->used[d]) continue;
            if (!(q = dep(b, d, c->name))) return b->err && b->err->status ? b->err->status : NOMEM(b);
            if (term(b, q, 6 * c->ref + i, 1.0) != SQ_OK) return NOMEM(b);
        }
    }
    return SQ_OK;
}

/* Distributing coupling (uniform weights): the reference follows the least-squares rigid motion
 * of the coupled nodes: theta_r = J^-1 sum w r_i x (u_i - u_bar), J = sum w (|r_i|^2 I - r_i r_i^T),
 * u_r = u_bar + theta_r x (x_r - x_bar). */
static int distributing(builder *b, const fe_coupling *c)
{
    const fe_mesh *m = b->m;
    double xb[3] = {0, 0, 0}, J[9] = {0}, Ji[9], w = 1.0 / (double)c->n, det, e[3];
    fe_int k;
    int i, j;
    if (c->n < 3)
        return sq_error_set(b->err, SQ_ERR_INPUT, m->path, c->line, 0, NULL, NULL, NULL,
                            "distributing coupling %s needs at least 3 nodes (has %lld)", c->name,
                            (long long)c->n);
    for (k = 0; k < c->n; k++)
        for (i = 0; i < 3; i++) xb[i] += w * m->x[3 * c->nodes[k] + i];
    for (k = 0; k < c->n; k++) {
        double r[3], rr;
        for (i = 0; i < 3; i++) r[i] = m->x[3 * c->nodes[k] + i] - xb[i];
        rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) J[3 * i + j] += w * ((i == j) * rr - r[i] * r[j]);
    }
    det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
          J[2] * (J[3] * J[7] - J[4] * J[6]);
    if (!(fabs(det) > 1e-30 * pow(J[0] + J[4] + J[8], 3)))
        return sq_error_set(b->err, SQ_ERR_INPUT, m->path, c->line, 0, NULL, NULL, NULL,
                            "distributing coupling %s: the coupled nodes are collinear", c->name);
    Ji[0] = (J[4] * J[8] - J[5] * J[7]) / det; Ji[1] = (J[2] * J[7] - J[1] * J[8]) / det;
    Ji[2] = (J[1] * J[5] - J[2] * J[4]) / det; Ji[3] = (J[5] * J[6] - J[3] * J[8]) / det;
    Ji[4] = (J[0] * J[8] - J[2] * J[6]) / det; Ji[5] = (J[2] * J[3] - J[0] * J[5]) / det;
    Ji[6] = (J[3] * J[7] - J[4] * J[6]) / det; Ji[7] = (J[1] * J[6] - J[0] * J[7]) / det;
    Ji[8] = (J[0] * J[4] - J[1] * J[3]) / det;
    for (i = 0; i < 3; i++) e[i] = m->x[3 * c->ref + i] - xb[i];
    {
        rel *q[6];
        int d;
        for (d = 0; d < 6; d++)
            if (!(q[d] = dep(b, 6 * c->ref + d, c->name)))
                return b->err && b->err->status ? b->err->status : NOMEM(b);
        for (k = 0; k < c->n; k++) {
            double r[3], th[3][3]; /* th[a][comp]: d theta_a / d u_comp of node k */
            int a, comp;
            for (i = 0; i < 3; i++) r[i] = m->x[3 * c->nodes[k] + i] - xb[i];
            for (comp = 0; comp < 3; comp++) {
                /* r x e_comp, then J^-1 */
                double v[3] = {0, 0, 0};
                if (comp == 0) { v[1] = r[2]; v[2] = -r[1]; }
                if (comp == 1) { v[0] = -r[2]; v[2] = r[0]; }
                if (comp == 2) { v[0] = r[1]; v[1] = -r[0]; }
                for (a = 0; a < 3; a++)
                    th[a][comp] = w * (Ji[3 * a] * v[0] + Ji[3 * a + 1] * v[1] + Ji[3 * a + 2] * v[2]);
            }
            for (comp = 0; comp < 3; comp++) {
                fe_int on = 6 * c->nodes[k] + comp;
                /* u_r = w u_i + theta x e ; (theta x e)_x = ty ez - tz ey, ... */
                double cu[3];
                cu[0] = (comp == 0 ? w : 0) + th[1][comp] * e[2] - th[2][comp] * e[1];
                cu[1] = (comp == 1 ? w : 0) + th[2][comp] * e[0] - th[0][comp] * e[2];
                cu[2] = (comp == 2 ? w : 0) + th[0][comp] * e[1] - th[1][comp] * e[0];
                for (a = 0; a < 3; a++)
                    if (term(b, q[a], on, cu[a]) || term(b, q[3 + a], on, th[a][comp])) return NOMEM(b);
            }
        }
    }
    return SQ_OK;
}

/* ---- ties: slave nodes follow the master face they project on ---------------------------- */

struct fe_tie_proj {
    fe_int n;           /* slave nodes within the tolerance */
    double tol;         /* the tolerance used, m */
    fe_int *slave;      /* [n] */
    unsigned char *nn;  /* [n] master face nodes */
    fe_int *fn;         /* [8 n] */
    double *N;          /* [8 n] shape weights at the projection */
};

void fe_tie_proj_free(fe_tie_proj **pp)
{
    if (!pp || !*pp) return;
    sq_free((*pp)->slave);
    sq_free((*pp)->nn);
    sq_free((*pp)->fn);
    sq_free((*pp)->N);
    sq_free(*pp);
    *pp = NULL;
}

/* The slave nodes of tie t (not on the master surface) within its tolerance of the master faces:
 * each one's face nodes and shape weights at its projection. */
static int tie_project(const fe_mesh *m, const fe_tie *t, fe_tie_proj **out, sq_error *err)
{
    const fe_surface *ms = &m->surf[t->master], *ss = &m->surf[t->slave];
    double hsum = 0;
    fe_int k, f;
    unsigned char *is_master = sq_calloc((size_t)(m->nn ? m->nn : 1), 1);
    fe_tie_proj *p = sq_calloc(1, sizeof *p);
    fe_int cap = ss->nn ? ss->nn : 1;
    *out = NULL;
    if (p) {
        p->slave = sq_malloc((size_t)cap * sizeof *p->slave);
        p->nn = sq_malloc((size_t)cap);
        p->fn = sq_malloc(8 * (size_t)cap * sizeof *p->fn);
        p->N = sq_malloc(8 * (size_t)cap * sizeof *p->N);
    }
    if (!is_master || !p || !p->slave || !p->nn || !p->fn || !p->N) {
        sq_free(is_master);
        fe_tie_proj_free(&p);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (k = 0; k < ms->nn; k++) is_master[ms->nodes[k]] = 1;
    for (f = 0; f < ms->n; f++) { /* typical face size: first edge */
        fe_int fn[8];
        const double *p0, *p1;
        fe_face_nodes(m, ms->faces[f].elem, ms->faces[f].face, fn);
        p0 = m->x + 3 * fn[0];
        p1 = m->x + 3 * fn[1];
        hsum += sqrt((p0[0] - p1[0]) * (p0[0] - p1[0]) + (p0[1] - p1[1]) * (p0[1] - p1[1]) +
                     (p0[2] - p1[2]) * (p0[2] - p1[2]));
    }
    /* Abaqus's default position tolerance: 5% of the typical master face size */
    p->tol = t->tol > 0 ? t->tol : 0.05 * hsum / (double)(ms->n ? ms->n : 1);
    for (k = 0; k < ss->nn; k++) {
        fe_int s = ss->nodes[k], best;
        double bestd;
        int bestnn = 0;
        if (is_master[s]) continue;
        best = fe_surface_closest(m, ms, m->x + 3 * s, &bestd, p->N + 8 * p->n, p->fn + 8 * p->n, &bestnn);
        if (best < 0 || bestd > p->tol) continue; /* outside the tolerance: not tied (as Abaqus) */
        p->slave[p->n] = s;
        p->nn[p->n++] = (unsigned char)bestnn;
    }
    sq_free(is_master);
    *out = p;
    return SQ_OK;
}

int fe_mesh_prepare_ties(fe_mesh *m, sq_error *err)
{
    int k, rc;
    for (k = 0; k < m->ntie; k++) {
        fe_tie_proj_free(&m->tie[k].proj);
        if ((rc = tie_project(m, &m->tie[k], &m->tie[k].proj, err)) != SQ_OK) return rc;
    }
    return SQ_OK;
}

static int tie(builder *b, const fe_tie *t, fe_int *n_tied)
{
    fe_tie_proj *own = NULL;
    const fe_tie_proj *p = t->proj;
    fe_int k;
    int i, a, rc = SQ_OK;
    if (!p) {
        if ((rc = tie_project(b->m, t, &own, b->err)) != SQ_OK) return rc;
        p = own;
    }
    for (k = 0; k < p->n && rc == SQ_OK; k++)
        for (i = 0; i < 3 && rc == SQ_OK; i++) {
            rel *q;
            fe_int d = 6 * p->slave[k] + i;
            if (!b->used[d]) continue;
            if (!(q = dep(b, d, t->name))) {
                rc = b->err && b->err->status ? b->err->status : NOMEM(b);
                break;
            }
            for (a = 0; a < p->nn[k] && rc == SQ_OK; a++)
                if (term(b, q, 6 * p->fn[8 * k + a] + i, p->N[8 * k + a]) != SQ_OK) rc = NOMEM(b);
        }
    *n_tied = p->n;
    if (rc == SQ_OK && p->n == 0)
        rc = sq_error_set(b->err, SQ_ERR_INPUT, b->m->path, t->line, 0, NULL, NULL, NULL,
                          "*TIE %s: no slave node of %s lies within %g of %s", t->name,
                          b->m->surf[t->slave].name, p->tol, b->m->surf[t->master].name);
    fe_tie_proj_free(&own);
    return rc;
}

/* ---- expansion of relations onto free DOFs ---------------------------------------------- */

typedef struct acc {
    fe_int n, cap;
    fe_int *col;
    double *c;
    double g;
    fe_int np, capp;      /* prescribed DOFs reached, with their coefficients */
    fe_int *pcol;
    double *pc;
} acc;

static int acc_add_p(acc *a, fe_int dof, double c)
{
    if (a->np == a->capp) {
        fe_int nc = a->capp ? 2 * a->capp : 16;
        fe_int *p = sq_realloc(a->pcol, (size_t)nc * sizeof *p);
        double *q;
        if (!p) return SQ_ERR_NOMEM;
        a->pcol = p;
        q = sq_realloc(a->pc, (size_t)nc * sizeof *q);
        if (!q) return SQ_ERR_NOMEM;
        a->pc = q;
        a->capp = nc;
    }
    a->pcol[a->np] = dof;
    a->pc[a->np++] = c;
    return SQ_OK;
}

static int acc_add(acc *a, fe_int col, double c)
{
    if (a->n == a->cap) {
        fe_int nc = a->cap ? 2 * a->cap : 16;
        fe_int *p = sq_realloc(a->col, (size_t)nc * sizeof *p);
        double *q;
        if (!p) return SQ_ERR_NOMEM;
        a->col = p;
        q = sq_realloc(a->c, (size_t)nc * sizeof *q);
        if (!q) return SQ_ERR_NOMEM;
        a->c = q;
        a->cap = nc;
    }
    a->col[a->n] = col;
    a->c[a->n++] = c;
    return SQ_OK;
}

/* Adds coef * (expansion of full DOF d) to a. */
static int expand(builder *b, const fe_int *free_of, fe_int d, double coef, acc *a, int depth)
{
    if (depth > 16)
        return sq_error_set(b->err, SQ_ERR_INPUT, b->m->path, 0, 0, NULL, NULL, NULL,
                            "constraints of node %lld DOF %s form a cycle or a chain deeper than 16",
                            (long long)b->m->nlabel[d / 6], dof_names[d % 6]);
    switch (b->kind[d]) {
    case K_FREE:
        return acc_add(a, free_of[d], coef) == SQ_OK ? SQ_OK : NOMEM(b);
    case K_FIXED:
        a->g += coef * b->val[d];
        if (depth > 0 && acc_add_p(a, d, coef) != SQ_OK) return NOMEM(b);
        return SQ_OK;
    case K_DEP: {
        const rel *r = &b->rels[b->relof[d]];
        fe_int k;
        int rc;
        a->g += coef * r->g;
        for (k = 0; k < r->n; k++)
            if ((rc = expand(b, free_of, r->on[k], coef * r->c[k], a, depth + 1)) != SQ_OK) return rc;
        return SQ_OK;
    }
    default: /* an unused DOF referenced by a constraint carries nothing */
        return SQ_OK;
    }
}

static int cmp_pair(const void *x, const void *y)
{
    const fe_int *a = x, *b = y;
    return (*a > *b) - (*a < *b);
}

void fe_dofmap_free(fe_dofmap **mp)
{
    fe_dofmap *m;
    if (!mp || !*mp) return;
    m = *mp;
    sq_free(m->ptr);
    sq_free(m->col);
    sq_free(m->coef);
    sq_free(m->g);
    sq_free(m->used);
    sq_free(m->kind);
    sq_free(m->free_of);
    sq_free(m->full_of);
    sq_free(m->pptr);
    sq_free(m->pdof);
    sq_free(m->pcoef);
    sq_free(m);
    *mp = NULL;
}

static void builder_free(builder *b)
{
    fe_int i;
    for (i = 0; i < b->nrel; i++) {
        sq_free(b->rels[i].on);
        sq_free(b->rels[i].c);
    }
    sq_free(b->rels);
    sq_free(b->kind);
    sq_free(b->used);
    sq_free(b->val);
    sq_free(b->relof);
    sq_free(b->who);
}

int fe_dofmap_build(const fe_mesh *m, const fe_bc_extra *extra, int nextra, fe_dofmap **out,
                    sq_error *err)
{
    builder b;
    fe_dofmap *map = NULL;
    fe_int e, i, nfree = 0, nnz = 0;
    int rc = SQ_OK, k;
    acc a;
    memset(&b, 0, sizeof b);
    memset(&a, 0, sizeof a);
    *out = NULL;
    b.m = m;
    b.err = err;
    b.nfull = 6 * m->nn;
    b.kind = sq_calloc((size_t)b.nfull, 1);
    b.used = sq_calloc((size_t)b.nfull, 1);
    b.val = sq_calloc((size_t)b.nfull, sizeof *b.val);
    b.relof = sq_malloc((size_t)b.nfull * sizeof *b.relof);
    b.who = sq_calloc((size_t)b.nfull, sizeof *b.who);
    if (!b.kind || !b.used || !b.val || !b.relof || !b.who) {
        rc = NOMEM(&b);
        goto done;
    }
    for (i = 0; i < b.nfull; i++) b.relof[i] = -1;
    /* DOFs carried by elements */
    for (e = 0; e < m->ne; e++) {
        int t = m->etype[e];
        fe_int q;
        for (q = m->eptr[e]; q < m->eptr[e + 1]; q++) {
            fe_int n = m->conn[q];
            if (fe_is_solid(t) || t == FE_SPRINGA || t == FE_MASS)
                for (k = 0; k < 3; k++) b.used[6 * n + k] = 1;
            else if (t == FE_CONN3D2)
                for (k = 0; k < 6; k++) b.used[6 * n + k] = 1;
            else if (t == FE_SPRING2) {
                const fe_elprop *p = &m->prop[m->esec[e]];
                b.used[6 * n + (q == m->eptr[e] ? p->dof1 : p->dof2)] = 1;
            }
        }
    }
    for (k = 0; k < m->ncoup; k++) /* reference nodes carry rotations */
        for (i = 0; i < 6; i++) b.used[6 * m->coup[k].ref + i] = 1;
    /* prescribed DOFs: the deck's, then the study's */
    for (i = 0; i < m->nbc; i++)
        if ((rc = fix(&b, 6 * m->bc[i].node + m->bc[i].dof, m->bc[i].value, "*BOUNDARY")) != SQ_OK) goto done;
    for (k = 0; k < nextra; k++) {
        const fe_bc_extra *x = &extra[k];
        const fe_set *ns = x->nset ? fe_mesh_nset(m, x->nset) : NULL;
        fe_int cnt, j;
        if (x->nset && !ns) {
            rc = sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "boundary.nset", x->nset,
                              "a node set of the mesh", NULL);
            goto done;
        }
        cnt = ns ? ns->n : 1;
        for (j = 0; j < cnt; j++) {
            fe_int node = ns ? ns->items[j] : fe_mesh_node(m, x->node_label);
            int d;
            if (node < 0) {
                char v[32];
                snprintf(v, sizeof v, "%lld", (long long)x->node_label);
                rc = sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "boundary.node", v, "a node of the mesh", NULL);
                goto done;
            }
            for (d = x->first; d <= x->last; d++)
                if ((rc = fix(&b, 6 * node + d - 1, x->value, "a boundary of the study")) != SQ_OK) goto done;
        }
    }
    for (k = 0; k < m->ncoup; k++) {
        rc = m->coup[k].distributing ? distributing(&b, &m->coup[k]) : kinematic(&b, &m->coup[k]);
        if (rc != SQ_OK) goto done;
    }
    for (k = 0; k < m->ntie; k++) {
        fe_int tied;
        if ((rc = tie(&b, &m->tie[k], &tied)) != SQ_OK) goto done;
    }
    /* number the free DOFs */
    map = sq_calloc(1, sizeof *map);
    if (!map) {
        rc = NOMEM(&b);
        goto done;
    }
    map->nfull = b.nfull;
    map->free_of = sq_malloc((size_t)b.nfull * sizeof *map->free_of);
    map->ptr = sq_malloc((size_t)(b.nfull + 1) * sizeof *map->ptr);
    map->g = sq_calloc((size_t)b.nfull, sizeof *map->g);
    if (!map->free_of || !map->ptr || !map->g) {
        rc = NOMEM(&b);
        goto done;
    }
    for (i = 0; i < b.nfull; i++) {
        if (b.used[i] && b.kind[i] == K_UNUSED) b.kind[i] = K_FREE;
        map->free_of[i] = b.kind[i] == K_FREE ? nfree++ : -1;
    }
    map->nfree = nfree;
    map->full_of = sq_malloc((size_t)(nfree ? nfree : 1) * sizeof *map->full_of);
    if (!map->full_of) {
        rc = NOMEM(&b);
        goto done;
    }
    for (i = 0; i < b.nfull; i++)
        if (map->free_of[i] >= 0) map->full_of[map->free_of[i]] = i;
    /* expansion of every full DOF */
    {
        fe_int cap = nfree + 64, pcap = 64, pnz = 0;
        map->pptr = sq_malloc((size_t)(b.nfull + 1) * sizeof *map->pptr);
        map->pdof = sq_malloc((size_t)pcap * sizeof *map->pdof);
        map->pcoef = sq_malloc((size_t)pcap * sizeof *map->pcoef);
        if (!map->pptr || !map->pdof || !map->pcoef) {
            rc = NOMEM(&b);
            goto done;
        }
        map->col = sq_malloc((size_t)cap * sizeof *map->col);
        map->coef = sq_malloc((size_t)cap * sizeof *map->coef);
        if (!map->col || !map->coef) {
            rc = NOMEM(&b);
            goto done;
        }
        for (i = 0; i < b.nfull; i++) {
            fe_int j, w = 0;
            map->ptr[i] = nnz;
            map->pptr[i] = pnz;
            a.n = 0;
            a.np = 0;
            a.g = 0;
            if ((rc = expand(&b, map->free_of, i, 1.0, &a, 0)) != SQ_OK) goto done;
            /* merge duplicate columns */
            if (a.n > 1) {
                fe_int *pairs = sq_malloc((size_t)a.n * 2 * sizeof *pairs);
                if (!pairs) {
                    rc = NOMEM(&b);
                    goto done;
                }
                for (j = 0; j < a.n; j++) {
                    pairs[2 * j] = a.col[j];
                    memcpy(&pairs[2 * j + 1], &a.c[j], sizeof(double));
                }
                qsort(pairs, (size_t)a.n, 2 * sizeof *pairs, cmp_pair);
                for (j = 0; j < a.n; j++) {
                    double c;
                    memcpy(&c, &pairs[2 * j + 1], sizeof c);
                    if (w > 0 && a.col[w - 1] == pairs[2 * j]) a.c[w - 1] += c;
                    else {
                        a.col[w] = pairs[2 * j];
                        a.c[w++] = c;
                    }
                }
                sq_free(pairs);
                a.n = w;
            }
            if (nnz + a.n > cap) {
                fe_int nc = 2 * (nnz + a.n);
                fe_int *p = sq_realloc(map->col, (size_t)nc * sizeof *p);
                double *q;
                if (!p) { rc = NOMEM(&b); goto done; }
                map->col = p;
                q = sq_realloc(map->coef, (size_t)nc * sizeof *q);
                if (!q) { rc = NOMEM(&b); goto done; }
                map->coef = q;
                cap = nc;
            }
            for (j = 0; j < a.n; j++) {
                map->col[nnz] = a.col[j];
                map->coef[nnz++] = a.c[j];
            }
            map->g[i] = a.g;
            if (pnz + a.np > pcap) {
                fe_int nc = 2 * (pnz + a.np);
                fe_int *p = sq_realloc(map->pdof, (size_t)nc * sizeof *p);
                double *q;
                if (!p) { rc = NOMEM(&b); goto done; }
                map->pdof = p;
                q = sq_realloc(map->pcoef, (size_t)nc * sizeof *q);
                if (!q) { rc = NOMEM(&b); goto done; }
                map->pcoef = q;
                pcap = nc;
            }
            for (j = 0; j < a.np; j++) {
                map->pdof[pnz] = a.pcol[j];
                map->pcoef[pnz++] = a.pc[j];
            }
        }
        map->ptr[b.nfull] = nnz;
        map->pptr[b.nfull] = pnz;
    }
    map->used = b.used;
    map->kind = b.kind;
    b.used = b.kind = NULL;
done:
    sq_free(a.col);
    sq_free(a.c);
    sq_free(a.pcol);
    sq_free(a.pc);
    builder_free(&b);
    if (rc != SQ_OK) {
        fe_dofmap_free(&map);
        return rc;
    }
    *out = map;
    return SQ_OK;
}

void fe_restrict_add(const fe_dofmap *map, const double *f, double *r)
{
    fe_int k, q;
    for (k = 0; k < map->nfull; k++) {
        if (f[k] == 0) continue;
        for (q = map->ptr[k]; q < map->ptr[k + 1]; q++) r[map->col[q]] += map->coef[q] * f[k];
    }
}

void fe_expand(const fe_dofmap *map, const double *q, double *u)
{
    fe_int i, k;
    for (i = 0; i < map->nfull; i++) {
        double s = map->g[i];
        for (k = map->ptr[i]; k < map->ptr[i + 1]; k++) s += map->coef[k] * q[map->col[k]];
        u[i] = s;
    }
}
