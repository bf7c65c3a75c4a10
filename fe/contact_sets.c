/* contact_sets.c: the contact sets -- slave nodes of a surface paired with the master faces
 * they project on (their tributary areas, initial gaps, normals), sets joined, pressure loads on a
 * surface -- and the pressure statistics of a solved set (mean, Sq, contact ratio, centre). */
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
    for (k = 0; k < ss->nn; k++) cs->area_surface += an[ss->nodes[k]];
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
