/* cea_ident.c: which part a mode lives in. The real modes in map.band_hz (the moan band) by
 * their kinetic energy: each energy.element_sets part's share of phi^T M phi (the element loop of
 * fe_part_quadratic), the point masses' (the tyre's belt and beads), the rest's and, per part, how much
 * of its motion is a rigid turn about the disc axis (a rim's or a disc's torsion): the turn
 * theta = sum w t.u / sum w |t|^2 (t = axis x r, r from the axis point; w the mass matrix's
 * diagonal at the node's translations, a lumped stand-in), its share theta^2 sum w |t|^2 /
 * sum w |u|^2 over the part's nodes. Each complex mode's dominant real mode: the largest |q_j|^2
 * of its modal coordinates (the basis is M-orthonormal: the kinetic energy's split). */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <string.h>

#define BATCH 8

/* the mass matrix's diagonal at full DOF d (0: not free) */
static double mdiag(const fe_csc *M, const fe_dofmap *map, fe_int d)
{
    fe_int f = map->free_of[d], p;
    if (f < 0) return 0;
    for (p = M->p[f]; p < M->p[f + 1]; p++)
        if (M->i[p] == f) return M->x[p];
    return 0;
}

/* The share of u over the flagged nodes that is the rigid field t: a turn about the axis through
 * point (t = axis x r) when axis is given, else a shift along dir (t = dir). */
static double rigid_share(const fe_mesh *m, const double *w, const unsigned char *in_part, const double *u,
                          const double *point, const double *axis, const double *dir)
{
    double num = 0, den = 0, tot = 0;
    fe_int n;
    int d;
    for (n = 0; n < m->nn; n++) {
        double t[3];
        if (in_part && !in_part[n]) continue;
        if (axis) {
            double r[3];
            for (d = 0; d < 3; d++) r[d] = m->x[3 * n + d] - point[d];
            t[0] = axis[1] * r[2] - axis[2] * r[1];
            t[1] = axis[2] * r[0] - axis[0] * r[2];
            t[2] = axis[0] * r[1] - axis[1] * r[0];
        } else {
            for (d = 0; d < 3; d++) t[d] = dir[d];
        }
        for (d = 0; d < 3; d++) {
            double wd = w[3 * n + d], ud = u[6 * n + d];
            num += wd * t[d] * ud;
            den += wd * t[d] * t[d];
            tot += wd * ud * ud;
        }
    }
    return den > 0 && tot > 0 ? num * num / den / tot : 0;
}

double fe_spin_share(const fe_mesh *m, const double *w, const unsigned char *in_part, const double *u,
                     const double *point, const double *axis)
{
    return rigid_share(m, w, in_part, u, point, axis, NULL);
}

double fe_shift_share(const fe_mesh *m, const double *w, const unsigned char *in_part, const double *u, const double *dir)
{
    return rigid_share(m, w, in_part, u, NULL, NULL, dir);
}

int fe_cea_band_modes(const fe_cea_study *s, fe_cea_run *out, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = out->dofs;
    const fe_csc *M = out->contact.sys.M;
    int *part_of = NULL, np, j, nb = 0, b, p, rc = SQ_OK;
    int idx[FE_MAX_BAND];
    double *ur = NULL, *ui = NULL, *kq = NULL, *mq = NULL, *w = NULL, ax[3], an;
    unsigned char *in_part = NULL;
    fe_int n, e, d;
    out->nband = 0;
    if (!s->energy_sets || !s->energy_sets[0] || !map || !M || out->modes.n < 1) return SQ_OK;
    for (j = 0; j < out->modes.n && nb < FE_MAX_BAND; j++)
        if (out->modes.freq_hz[j] >= s->map_band[0] && out->modes.freq_hz[j] <= s->map_band[1]) idx[nb++] = j;
    if (nb == 0) return SQ_OK;
    an = sqrt(s->axis_dir[0] * s->axis_dir[0] + s->axis_dir[1] * s->axis_dir[1] + s->axis_dir[2] * s->axis_dir[2]);
    for (d = 0; d < 3; d++) ax[d] = s->axis_dir[d] / an;
    part_of = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *part_of);
    ur = sq_malloc((size_t)BATCH * (size_t)map->nfull * sizeof *ur);
    ui = sq_calloc((size_t)BATCH * (size_t)map->nfull, sizeof *ui);
    kq = sq_malloc((size_t)BATCH * (FE_MAX_ESETS + 1) * sizeof *kq);
    mq = sq_malloc((size_t)BATCH * (FE_MAX_ESETS + 1) * sizeof *mq);
    w = sq_malloc(3 * (size_t)m->nn * sizeof *w);
    in_part = sq_calloc((size_t)FE_MAX_ESETS * (size_t)m->nn, 1);
    out->band = sq_calloc((size_t)nb, sizeof *out->band);
    if (!part_of || !ur || !ui || !kq || !mq || !w || !in_part || !out->band) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((np = fe_cea_parts_of(s, part_of, out->energy_part, err)) < 0) { rc = err->status; goto done; }
    out->nparts = np;
    for (e = 0; e < m->ne; e++) /* the point masses as one more part */
        if (part_of[e] < 0 && m->etype[e] == FE_MASS) part_of[e] = np;
    for (e = 0; e < m->ne; e++) /* each part's nodes */
        if (part_of[e] >= 0 && part_of[e] < np) {
            fe_int q;
            for (q = m->eptr[e]; q < m->eptr[e + 1]; q++) in_part[(size_t)part_of[e] * (size_t)m->nn + m->conn[q]] = 1;
        }
    for (n = 0; n < m->nn; n++)
        for (d = 0; d < 3; d++) w[3 * n + d] = mdiag(M, map, 6 * n + d);
    for (b = 0; b < nb; b += BATCH) {
        int nv = nb - b < BATCH ? nb - b : BATCH, v;
        for (v = 0; v < nv; v++) { /* the real shapes on the full DOFs (not the prescribed offsets) */
            double *u = ur + (size_t)v * map->nfull;
            fe_int f2;
            fe_expand(map, out->modes.phi + (size_t)idx[b + v] * out->modes.nfree, u);
            for (f2 = 0; f2 < map->nfull; f2++) u[f2] -= map->g[f2];
        }
        if ((rc = fe_part_quadratic(m, map, part_of, np + 1, nv, ur, ui, kq, mq, err)) != SQ_OK) goto done;
        for (v = 0; v < nv; v++) {
            fe_band_mode *bm = &out->band[b + v];
            const double *u = ur + (size_t)v * map->nfull;
            double sum = 0, best = -1;
            bm->mode = idx[b + v];
            bm->freq_hz = out->modes.freq_hz[idx[b + v]];
            bm->part = -1;
            for (p = 0; p < np; p++) { /* phi^T M phi = 1: the shares are the parts' quadratic forms */
                bm->kinetic[p] = mq[(size_t)v * (np + 1) + p];
                sum += bm->kinetic[p];
                if (bm->kinetic[p] > best) best = bm->kinetic[p], bm->part = p;
            }
            bm->masses = mq[(size_t)v * (np + 1) + np];
            bm->rest = 1 - sum - bm->masses;
            if (bm->rest > best) bm->part = -2;
            if (bm->masses >= 0.75) bm->part = -1; /* the belt's own modes; below, the solid that moves most names it */
            for (p = 0; p < np; p++) { /* the part's turn about the disc axis, its shifts along x, y, z */
                static const double e3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                const unsigned char *inp = in_part + (size_t)p * (size_t)m->nn;
                bm->spin[p] = fe_spin_share(m, w, inp, u, s->axis_point, ax);
                for (d = 0; d < 3; d++) bm->shift[p][d] = fe_shift_share(m, w, inp, u, e3[d]);
            }
            for (d = 0; d < 3; d++) {
                const double dir[3] = {d == 0, d == 1, d == 2};
                bm->whole_shift[d] = fe_shift_share(m, w, NULL, u, dir);
            }

        }
    }
    out->nband = nb;
done:
    sq_free(part_of);
    sq_free(ur);
    sq_free(ui);
    sq_free(kq);
    sq_free(mq);
    sq_free(w);
    sq_free(in_part);
    return rc;
}

void fe_cea_dominant_mu(fe_cea_run *out, int i, const double complex *q)
{
    int k, j, nm = out->modes.n;
    for (k = 0; k < out->ncmodes[i]; k++) {
        fe_cea_mode *cm = &out->cmodes[i][k];
        const double complex *x = q + (size_t)cm->index * nm;
        double tot = 0, best = -1;
        cm->real_mode = -1;
        cm->real_share = 0;
        for (j = 0; j < nm; j++) {
            double a = creal(conj(x[j]) * x[j]);
            tot += a;
            if (a > best) best = a, cm->real_mode = j;
        }
        cm->real_share = tot > 0 ? best / tot : 0;
    }
}

void fe_band_mode_class(const fe_cea_run *r, const fe_band_mode *b, char *buf, size_t n)
{
    static const char *const along[3] = {"along x (fore-aft)", "along y (lateral)", "along z (vertical)"};
    int w = 0, d;
    for (d = 1; d < 3; d++)
        if (b->whole_shift[d] > b->whole_shift[w]) w = d;
    if (b->part == -1) snprintf(buf, n, "point masses (the tyre's belt)");
    else if (b->whole_shift[w] >= 0.5) snprintf(buf, n, "the whole corner %s", along[w]);
    else if (b->part < 0) snprintf(buf, n, "other elements (in no energy.element_sets part)");
    else if (b->spin[b->part] >= 0.5) snprintf(buf, n, "%s turning about the axle", r->energy_part[b->part]);
    else {
        int big = 0;
        for (d = 1; d < 3; d++)
            if (b->shift[b->part][d] > b->shift[b->part][big]) big = d;
        if (b->shift[b->part][big] >= 0.5) snprintf(buf, n, "%s %s", r->energy_part[b->part], along[big]);
        else snprintf(buf, n, "%s", r->energy_part[b->part]);
    }
}
