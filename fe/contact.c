/* contact.c: node-to-surface contact with small sliding -- pairing slave nodes with master faces,
 * pressure loads, the penalty active-set solution and the pressure statistics (Sq). */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void fe_contact_set_free(fe_contact_set *cs)
{
    if (!cs) return;
    sq_free(cs->pairs);
    sq_free(cs->g0);
    sq_free(cs->area);
    memset(cs, 0, sizeof *cs);
}

/* tributary areas: each face's area split equally over its nodes (exact for linear faces) */
static int node_areas(const fe_mesh *m, const fe_surface *s, double *area_of_node)
{
    fe_int f;
    for (f = 0; f < s->n; f++) {
        fe_int fn[8];
        double nrm[3], a = fe_face_area_normal(m, s->faces[f].elem, s->faces[f].face, nrm);
        int nn = fe_face_nodes(m, s->faces[f].elem, s->faces[f].face, fn), k;
        for (k = 0; k < nn; k++) area_of_node[fn[k]] += a / nn;
    }
    return SQ_OK;
}

int fe_contact_build(const fe_mesh *m, int slave_surf, int master_surf, double penalty,
                     double search, const double *axis_point, const double *axis_dir,
                     fe_contact_set *cs, sq_error *err)
{
    const fe_surface *ss = &m->surf[slave_surf], *ms = &m->surf[master_surf];
    double *an = NULL;
    fe_int k;
    int rc = SQ_OK;
    memset(cs, 0, sizeof *cs);
    if (ss->node_based || ms->node_based || ms->n == 0 || ss->n == 0)
        return sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, ss->node_based ? ss->name : ms->name, NULL,
                            "an element-face surface", "contact needs element-face surfaces");
    cs->pairs = sq_calloc((size_t)ss->nn, sizeof *cs->pairs);
    cs->g0 = sq_calloc((size_t)ss->nn, sizeof *cs->g0);
    cs->area = sq_calloc((size_t)ss->nn, sizeof *cs->area);
    an = sq_calloc((size_t)m->nn, sizeof *an);
    if (!cs->pairs || !cs->g0 || !cs->area || !an) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    node_areas(m, ss, an);
    for (k = 0; k < ss->nn; k++) {
        fe_int s = ss->nodes[k], bestf, bestfn[8];
        double bestd, bestN[8], *x = m->x + 3 * s;
        int bestnn = 0;
        bestf = fe_surface_closest(m, ms, x, &bestd, bestN, bestfn, &bestnn);
        if (bestf < 0 || bestd > search) continue;
        {
            fe_contact_pair *p = &cs->pairs[cs->np];
            double nrm[3], xm[3] = {0, 0, 0};
            int a, d;
            fe_face_area_normal(m, ms->faces[bestf].elem, ms->faces[bestf].face, nrm);
            p->slave = s;
            p->nm = bestnn;
            for (a = 0; a < bestnn; a++) {
                p->master[a] = bestfn[a];
                p->w[a] = bestN[a];
                for (d = 0; d < 3; d++) xm[d] += bestN[a] * m->x[3 * bestfn[a] + d];
            }
            memcpy(p->n, nrm, sizeof nrm);
            cs->g0[cs->np] = (x[0] - xm[0]) * nrm[0] + (x[1] - xm[1]) * nrm[1] + (x[2] - xm[2]) * nrm[2];
            cs->area[cs->np] = an[s];
            p->kn = penalty * an[s];
            if (axis_dir) { /* rotation direction of the master at the contact point */
                double r[3], t[3], tn;
                for (d = 0; d < 3; d++) r[d] = xm[d] - axis_point[d];
                sq_v3_cross(axis_dir, r, t);
                tn = sq_v3_norm(t);
                for (d = 0; d < 3; d++) p->t[d] = tn > 0 ? t[d] / tn : 0;
            }
            cs->np++;
        }
    }
    if (cs->np == 0)
        rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, ss->name, NULL, NULL,
                          "no node of this contact surface lies within %g m of %s", search, ms->name);
done:
    sq_free(an);
    if (rc != SQ_OK) fe_contact_set_free(cs);
    return rc;
}

int fe_contact_append(fe_contact_set *dst, const fe_contact_set *src, sq_error *err)
{
    size_t n = (size_t)dst->np + (size_t)src->np;
    fe_contact_pair *p = sq_realloc(dst->pairs, (n ? n : 1) * sizeof *p);
    double *g, *a;
    if (p) dst->pairs = p;
    g = p ? sq_realloc(dst->g0, (n ? n : 1) * sizeof *g) : NULL;
    if (g) dst->g0 = g;
    a = g ? sq_realloc(dst->area, (n ? n : 1) * sizeof *a) : NULL;
    if (!a) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    dst->area = a;
    memcpy(dst->pairs + dst->np, src->pairs, (size_t)src->np * sizeof *p);
    memcpy(dst->g0 + dst->np, src->g0, (size_t)src->np * sizeof *g);
    memcpy(dst->area + dst->np, src->area, (size_t)src->np * sizeof *a);
    dst->np = (int)n;
    return SQ_OK;
}

int fe_surface_pressure(const fe_mesh *m, int surf, double p, double *f, sq_error *err)
{
    const fe_surface *s = &m->surf[surf];
    fe_int k;
    if (s->node_based || s->n == 0)
        return sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, s->name, NULL, "an element-face surface",
                            "a pressure needs element faces");
    for (k = 0; k < s->n; k++) {
        fe_int fn[8];
        double nrm[3], a = fe_face_area_normal(m, s->faces[k].elem, s->faces[k].face, nrm);
        int nn = fe_face_nodes(m, s->faces[k].elem, s->faces[k].face, fn), q, d;
        for (q = 0; q < nn; q++) /* p pushes against the outward normal */
            for (d = 0; d < 3; d++) f[6 * fn[q] + d] -= p * a / nn * nrm[d];
    }
    return SQ_OK;
}

void fe_contact_result_free(fe_contact_result *r)
{
    if (!r) return;
    sq_free(r->u);
    sq_free(r->force);
    sq_free(r->pressure);
    sq_free(r->active);
    fe_system_free(&r->sys);
    memset(r, 0, sizeof *r);
}

static fe_csc *csc_clone(const fe_csc *a)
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

/* gap of pair i under u: g0 + n . (u_s - sum w u_m) */
static double gap(const fe_contact_set *cs, int i, const double *u)
{
    const fe_contact_pair *p = &cs->pairs[i];
    double g = cs->g0[i];
    int d, j;
    for (d = 0; d < 3; d++) {
        double um = 0;
        for (j = 0; j < p->nm; j++) um += p->w[j] * u[6 * p->master[j] + d];
        g += p->n[d] * (u[6 * p->slave + d] - um);
    }
    return g;
}

int fe_contact_solve(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *cs,
                     const double *f_ext, int with_mass, fe_contact_result *res,
                     const sq_progress *prog, sq_error *err)
{
    fe_system base;
    fe_contact_pair *act = NULL;
    double *f0 = NULL, *rhs = NULL, *rhs0 = NULL, *uprev = NULL;
    fe_int k;
    int rc, it, i, changed = 0, fit;
    memset(res, 0, sizeof *res);
    if ((rc = fe_check_held(m, map, err)) != SQ_OK) return rc;
    if ((rc = fe_assemble(m, map, with_mass, f_ext, &base, prog, err)) != SQ_OK) return rc;
    res->u = sq_calloc((size_t)map->nfull, sizeof *res->u);
    res->force = sq_calloc((size_t)cs->np, sizeof *res->force);
    res->pressure = sq_calloc((size_t)cs->np, sizeof *res->pressure);
    res->active = sq_malloc((size_t)cs->np);
    act = sq_malloc((size_t)cs->np * sizeof *act);
    f0 = sq_malloc((size_t)map->nfull * sizeof *f0);
    rhs = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *rhs);
    rhs0 = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *rhs0);
    uprev = sq_calloc((size_t)(map->nfree ? map->nfree : 1), sizeof *uprev);
    if (!res->u || !res->force || !res->pressure || !res->active || !act || !f0 || !rhs || !rhs0 || !uprev) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (i = 0; i < cs->np; i++) res->active[i] = 1; /* start closed: pads pressed on the disc */
    for (it = 1; it <= 50; it++) {
        fe_csc *K = csc_clone(base.K);
        fe_chol *F = NULL;
        int na = 0;
        fe_int failed;
        if (!K) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
        for (i = 0; i < cs->np; i++)
            if (res->active[i]) {
                act[na] = cs->pairs[i];
                act[na++].kt = 0; /* a sliding point has no stick stiffness in the static state */
            }
        if ((rc = fe_contact_add_normal(&K, map, act, na, err)) != SQ_OK) { fe_csc_free(&K); goto done; }
        /* rhs = T^T (f_ext - K g) - T^T (kn g0 b) for the active pairs */
        memcpy(rhs, base.f, (size_t)map->nfree * sizeof *rhs);
        memset(f0, 0, (size_t)map->nfull * sizeof *f0);
        for (i = 0; i < cs->np; i++) {
            const fe_contact_pair *p = &cs->pairs[i];
            int d, j;
            if (!res->active[i]) continue;
            for (d = 0; d < 3; d++) {
                f0[6 * p->slave + d] -= p->kn * cs->g0[i] * p->n[d];
                for (j = 0; j < p->nm; j++) f0[6 * p->master[j] + d] += p->kn * cs->g0[i] * p->w[j] * p->n[d];
            }
        }
        for (k = 0; k < map->nfull; k++) {
            fe_int q;
            if (f0[k] == 0) continue;
            for (q = map->ptr[k]; q < map->ptr[k + 1]; q++) rhs[map->col[q]] += map->coef[q] * f0[k];
        }
        rc = fe_chol_factor(K, NULL, 0, &F, &failed, err);
        if (rc == SQ_OK && cs->mu > 0) { /* steady sliding: the friction of the closed points as loads */
            memcpy(rhs0, rhs, (size_t)map->nfree * sizeof *rhs0);
            rc = fe_chol_solve(F, rhs, 1, err);
            for (fit = 0; rc == SQ_OK; fit++) {
                double du = 0, un = 0;
                fe_expand(map, rhs, res->u);
                memset(f0, 0, (size_t)map->nfull * sizeof *f0);
                for (i = 0; i < cs->np; i++) { /* mu N t on the pad, -w_j mu N t on the disc */
                    const fe_contact_pair *p = &cs->pairs[i];
                    double g, N;
                    int d, j;
                    if (!res->active[i]) continue;
                    g = gap(cs, i, res->u);
                    N = g < 0 ? -p->kn * g : 0;
                    for (d = 0; d < 3; d++) {
                        f0[6 * p->slave + d] += cs->mu * N * p->t[d];
                        for (j = 0; j < p->nm; j++) f0[6 * p->master[j] + d] -= cs->mu * N * p->w[j] * p->t[d];
                    }
                }
                memcpy(rhs, rhs0, (size_t)map->nfree * sizeof *rhs);
                for (k = 0; k < map->nfull; k++) {
                    fe_int q;
                    if (f0[k] == 0) continue;
                    for (q = map->ptr[k]; q < map->ptr[k + 1]; q++) rhs[map->col[q]] += map->coef[q] * f0[k];
                }
                if ((rc = fe_chol_solve(F, rhs, 1, err)) != SQ_OK) break;
                for (k = 0; k < map->nfree; k++) {
                    du = fmax(du, fabs(rhs[k] - uprev[k]));
                    un = fmax(un, fabs(rhs[k]));
                }
                memcpy(uprev, rhs, (size_t)map->nfree * sizeof *uprev);
                if (du <= 1e-10 * un) break;
                if (fit == 200) {
                    rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                                      "the sliding-friction equilibrium (mu = %g) did not settle in 200 iterations "
                                      "(last change %.3g of %.3g): friction may make the static state unstable",
                                      cs->mu, du, un);
                    break;
                }
            }
        } else if (rc == SQ_OK) {
            rc = fe_chol_solve(F, rhs, 1, err);
        }
        fe_chol_free(&F);
        if (rc != SQ_OK) {
            if (failed >= 0 && err) {
                char where[200];
                fe_describe_free(m, map, failed, where, sizeof where);
                sq_error_clear(err);
                rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, where, NULL, NULL,
                                  "singular with %d of %d contact points closed: a part is held only "
                                  "by contact that opened", na, cs->np);
            }
            fe_csc_free(&K);
            goto done;
        }
        fe_expand(map, rhs, res->u);
        changed = 0;
        res->nactive = 0;
        for (i = 0; i < cs->np; i++) {
            double g = gap(cs, i, res->u);
            unsigned char a = g < 0;
            if (a != res->active[i]) changed++;
            res->active[i] = a;
            res->nactive += a;
            res->force[i] = a ? -cs->pairs[i].kn * g : 0;
            res->pressure[i] = cs->area[i] > 0 ? res->force[i] / cs->area[i] : 0;
        }
        res->iterations = it;
        if (!changed) { /* the final system: K + K_n of the converged set */
            fe_csc_free(&K);
            K = csc_clone(base.K);
            na = 0;
            for (i = 0; i < cs->np; i++)
                if (res->active[i]) act[na++] = cs->pairs[i];
            if (!K || (rc = fe_contact_add_normal(&K, map, act, na, err)) != SQ_OK) {
                if (!K) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                fe_csc_free(&K);
                goto done;
            }
            res->sys.K = K;
            res->sys.M = base.M;
            base.M = NULL;
            res->sys.mass_total = base.mass_total;
            break;
        }
        fe_csc_free(&K);
        sq_progress_report(prog, "contact: active set", (double)it / 50);
    }
    if (changed) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                          "the active set did not settle after 50 iterations (last change at %d nodes)", changed);
        goto done;
    }
    if (res->nactive == 0) {
        double gmin = HUGE_VAL;
        for (i = 0; i < cs->np; i++) gmin = fmin(gmin, gap(cs, i, res->u));
        rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, "contact", NULL, NULL,
                          "the contact never closes: smallest gap %.3g m over %d slave nodes", gmin, cs->np);
        goto done;
    }
    rc = SQ_OK;
done:
    fe_system_free(&base);
    sq_free(act);
    sq_free(f0);
    sq_free(rhs);
    sq_free(rhs0);
    sq_free(uprev);
    if (rc != SQ_OK) fe_contact_result_free(res);
    return rc;
}

void fe_contact_stats(const fe_mesh *m, const fe_contact_set *cs, const fe_contact_result *r,
                      fe_pressure_stats *st)
{
    fe_contact_stats_range(m, cs, r, 0, cs->np, st);
}

void fe_contact_stats_range(const fe_mesh *m, const fe_contact_set *cs, const fe_contact_result *r,
                            int first, int n, fe_pressure_stats *st)
{
    double A = 0, Ac = 0, F = 0, pbar, s2 = 0, c[3] = {0, 0, 0};
    int i, d;
    memset(st, 0, sizeof *st);
    for (i = first; i < first + n; i++) {
        A += cs->area[i];
        F += r->force[i];
        if (r->active[i]) Ac += cs->area[i];
        for (d = 0; d < 3; d++) c[d] += r->force[i] * m->x[3 * cs->pairs[i].slave + d];
    }
    if (A <= 0) return;
    pbar = F / A; /* sum A p / sum A */
    for (i = first; i < first + n; i++) s2 += cs->area[i] * (r->pressure[i] - pbar) * (r->pressure[i] - pbar);
    st->normal_force = F;
    st->mean_pressure = pbar;
    st->sq = sqrt(s2 / A);
    st->contact_ratio = Ac / A;
    st->nominal_area = A;
    for (d = 0; d < 3; d++) st->centre[d] = F > 0 ? c[d] / F : 0;
}
