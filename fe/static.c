/* static.c: linear static solution with CHOLMOD -- unheld parts named before factorising,
 * displacements on every DOF and reactions at the prescribed ones. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static fe_int uf_find(fe_int *p, fe_int a)
{
    while (p[a] != a) {
        p[a] = p[p[a]];
        a = p[a];
    }
    return a;
}

static void uf_join(fe_int *p, fe_int a, fe_int b)
{
    a = uf_find(p, a);
    b = uf_find(p, b);
    if (a != b) p[a] = b;
}

/* The element set that names the part of element e (its section's or property's set). */
static const char *part_of(const fe_mesh *m, fe_int e)
{
    if (m->esec[e] < 0) return "(no section)";
    if (fe_is_solid(m->etype[e])) return m->sec[m->esec[e]].elset;
    return m->prop[m->esec[e]].elset;
}

int fe_check_held(const fe_mesh *m, const fe_dofmap *map, sq_error *err)
{
    return fe_check_held_links(m, map, NULL, 0, err);
}

int fe_check_held_links(const fe_mesh *m, const fe_dofmap *map, const fe_int (*links)[2], fe_int nlinks,
                        sq_error *err)
{
    fe_int *p = sq_malloc((size_t)m->nn * sizeof *p), i, e, k;
    unsigned char *held = sq_calloc((size_t)m->nn, 1);
    int rc = SQ_OK;
    if (!p || !held) {
        sq_free(p);
        sq_free(held);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (i = 0; i < m->nn; i++) p[i] = i;
    for (e = 0; e < m->ne; e++) {
        if (m->etype[e] == FE_SKIN || m->etype[e] == FE_MASS) continue;
        for (k = m->eptr[e] + 1; k < m->eptr[e + 1]; k++) uf_join(p, m->conn[m->eptr[e]], m->conn[k]);
    }
    for (k = 0; k < nlinks; k++) {
        if (links[k][1] < 0) held[links[k][0]] = 1;
        else uf_join(p, links[k][0], links[k][1]);
    }
    for (i = 0; i < map->nfull; i++) {
        if (map->kind[i] == 2) held[i / 6] = 1;
        if (map->kind[i] == 3) {
            if (map->ptr[i] == map->ptr[i + 1]) held[i / 6] = 1; /* fully determined */
            for (k = map->ptr[i]; k < map->ptr[i + 1]; k++)
                uf_join(p, i / 6, map->full_of[map->col[k]] / 6);
        }
    }
    for (i = 0; i < m->nn; i++)
        if (held[i]) held[uf_find(p, i)] = 1;
    for (e = 0; e < m->ne && rc == SQ_OK; e++) {
        if (m->etype[e] == FE_SKIN) continue;
        if (!held[uf_find(p, m->conn[m->eptr[e]])])
            rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, part_of(m, e), NULL, NULL,
                              "this part is not held: no boundary condition, coupling or tie "
                              "reaches it (element %lld); a static run needs every part held",
                              (long long)m->elabel[e]);
    }
    sq_free(p);
    sq_free(held);
    return rc;
}

void fe_static_result_free(fe_static_result *r)
{
    if (!r) return;
    sq_free(r->u);
    sq_free(r->reaction);
    memset(r, 0, sizeof *r);
}

/* Names the node and DOF of a free index, and a part it belongs to. */
void fe_describe_free(const fe_mesh *m, const fe_dofmap *map, fe_int col, char *buf, size_t n)
{
    fe_int full = col >= 0 && col < map->nfree ? map->full_of[col] : -1, e, k;
    const char *part = "?";
    if (full < 0) {
        snprintf(buf, n, "free DOF %lld", (long long)col);
        return;
    }
    for (e = 0; e < m->ne; e++) {
        for (k = m->eptr[e]; k < m->eptr[e + 1]; k++)
            if (m->conn[k] == full / 6) break;
        if (k < m->eptr[e + 1] && m->etype[e] != FE_SKIN) {
            part = part_of(m, e);
            break;
        }
    }
    snprintf(buf, n, "node %lld DOF %d of part %s", (long long)m->nlabel[full / 6],
             (int)(full % 6) + 1, part);
}

int fe_static_solve(const fe_mesh *m, const fe_dofmap *map, const double *f_ext,
                    fe_static_result *res, const sq_progress *prog, sq_error *err)
{
    fe_system sys;
    fe_chol *F = NULL;
    fe_int failed, i;
    int rc;
    memset(res, 0, sizeof *res);
    if ((rc = fe_check_held(m, map, err)) != SQ_OK) return rc;
    if ((rc = fe_assemble(m, map, 0, f_ext, &sys, prog, err)) != SQ_OK) return rc;
    sq_progress_report(prog, "factorisation (CHOLMOD)", 0.0);
    rc = fe_chol_factor(sys.K, NULL, 0, &F, &failed, err);
    if (rc != SQ_OK) {
        if (failed >= 0 && err) {
            char where[200];
            fe_describe_free(m, map, failed, where, sizeof where);
            sq_error_clear(err); /* replace the bare CHOLMOD message */
            rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, where, NULL, NULL,
                              "the stiffness is singular here: a mechanism or a part held in "
                              "too few directions");
        }
        fe_system_free(&sys);
        return rc;
    }
    if ((rc = fe_chol_solve(F, sys.f, 1, err)) != SQ_OK) goto done;
    res->u = sq_malloc((size_t)map->nfull * sizeof *res->u);
    res->reaction = sq_malloc((size_t)map->nfull * sizeof *res->reaction);
    if (!res->u || !res->reaction) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    fe_expand(map, sys.f, res->u);
    if ((rc = fe_internal_force(m, map, res->u, res->reaction, err)) != SQ_OK) goto done;
    { /* forces on dependent DOFs that hang on prescribed ones (couplings to a prescribed
       * reference node) are carried by those: r_i += c_di (K u - f)_d */
        fe_int q;
        for (i = 0; i < map->nfull; i++) {
            double rd;
            if (map->pptr[i] == map->pptr[i + 1]) continue;
            rd = res->reaction[i] - (f_ext ? f_ext[i] : 0);
            for (q = map->pptr[i]; q < map->pptr[i + 1]; q++) res->reaction[map->pdof[q]] += map->pcoef[q] * rd;
        }
    }
    for (i = 0; i < map->nfull; i++)
        res->reaction[i] = map->kind[i] == 2 ? res->reaction[i] - (f_ext ? f_ext[i] : 0) : 0;
    sq_progress_report(prog, "static solution", 1.0);
done:
    fe_chol_free(&F);
    fe_system_free(&sys);
    if (rc != SQ_OK) fe_static_result_free(res);
    return rc;
}
