/* cea_energy.c: where an unstable complex mode lives and what feeds it -- each element set's share
 * of the mode's kinetic and strain energy, and the work the friction of each pad does on it per
 * cycle (energy.element_sets).
 *
 * For u = Re(phi e^{i w t}), phi = Phi q on the M-orthonormal real basis: the kinetic energy's
 * share of part p is phi^H M_p phi / phi^H M phi (phi^H M phi = q^H q), the strain energy's
 * phi^H K_p phi / phi^H K phi (phi^H K phi = q^H W^2 q, K the pressed system's: the elements and
 * the contact interface's springs, which with every element listed is the rest). The friction
 * force on the modes is -k_f q (fe_cea_friction_modal), so pad p's friction does
 * W_p = pi Im(q^H (-k_f,p) q) per cycle; positive feeds the mode. With the mode's energy
 * E = (w^2 q^H q + q^H (W^2 + sym k_f) q) / 4, the growth the friction alone gives is
 * sigma = W w / (4 pi E) (first order in sigma / w): the energy balance of the eigenvalue's real
 * part, which the tests check it against. The materials' structural damping (the hysteretic force
 * -i H q, H = Phi^T K_eta Phi) does W_d = -pi q^H H q per cycle, in the same balance. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define BATCH 8 /* modes per element loop */

int fe_cea_parts_of(const fe_cea_study *s, int *part_of, char (*name)[32], sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    char buf[1024], *tok, *save = NULL;
    int np = 0;
    fe_int e, k;
    for (e = 0; e < m->ne; e++) part_of[e] = -1;
    snprintf(buf, sizeof buf, "%s", s->energy_sets);
    for (tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
        const fe_set *es = fe_mesh_elset(m, tok);
        if (!es) {
            sq_error_set(err, SQ_ERR_INPUT, s->base.inp_path, 0, 0, "energy.element_sets", tok,
                         "an *ELSET of the mesh", "no such element set");
            return -1;
        }
        if (np == FE_MAX_ESETS) {
            sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "energy.element_sets", tok, NULL, "more than %d element sets",
                         FE_MAX_ESETS);
            return -1;
        }
        for (k = 0; k < es->n; k++)
            if (part_of[es->items[k]] < 0) part_of[es->items[k]] = np; /* the first set listed wins */
        snprintf(name[np++], 32, "%s", tok);
    }
    return np;
}

void fe_cea_shape_full(const fe_dofmap *map, const fe_modes *md, const double complex *x, double *fr, double *fi,
                       double *ur, double *ui)
{
    fe_int f2;
    int j;
    for (f2 = 0; f2 < map->nfree; f2++) {
        double complex val = 0;
        for (j = 0; j < md->n; j++) val += x[j] * md->phi[(size_t)j * map->nfree + f2];
        fr[f2] = creal(val);
        fi[f2] = cimag(val);
    }
    fe_expand(map, fr, ur);
    fe_expand(map, fi, ui);
    for (f2 = 0; f2 < map->nfull; f2++) { /* a shape, not the prescribed offsets */
        ur[f2] -= map->g[f2];
        ui[f2] -= map->g[f2];
    }
}

/* Re(x^H A x) for a real n x n A (row-major). */
static double quad_re(const double *A, const double complex *x, int n)
{
    double s = 0;
    int j, c;
    for (j = 0; j < n; j++) {
        double complex ax = 0;
        for (c = 0; c < n; c++) ax += A[(size_t)j * n + c] * x[c];
        s += creal(conj(x[j]) * ax);
    }
    return s;
}

int fe_cea_energy_mu(const fe_cea_study *s, fe_cea_run *out, int i, const double complex *q,
                     const fe_contact_pair *act, int na, double mu, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = out->dofs;
    int nm = out->modes.n, np, k, p, j, rc = SQ_OK, nu = 0, b;
    int *part_of = NULL, idx[FE_MAX_ENERGY];
    double *ur = NULL, *ui = NULL, *kq = NULL, *mq = NULL, *fr = NULL, *fi = NULL, xsx[FE_MAX_ENERGY], ksym[FE_MAX_ENERGY];
    double complex *xk = NULL, xkx[FE_MAX_ENERGY];
    if (!s->energy_sets || !s->energy_sets[0] || nm < 1) return SQ_OK;
    for (k = 0; k < out->ncmodes[i] && nu < FE_MAX_ENERGY; k++)
        if (out->cmodes[i][k].unstable && out->cmodes[i][k].freq_hz > 0) idx[nu++] = k;
    out->nenergy[i] = 0;
    if (nu == 0) return SQ_OK;
    part_of = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *part_of);
    xk = sq_malloc((size_t)nu * (size_t)nm * sizeof *xk);
    ur = sq_malloc((size_t)BATCH * (size_t)map->nfull * sizeof *ur);
    ui = sq_malloc((size_t)BATCH * (size_t)map->nfull * sizeof *ui);
    fr = sq_malloc((size_t)map->nfree * sizeof *fr);
    fi = sq_malloc((size_t)map->nfree * sizeof *fi);
    kq = sq_malloc((size_t)BATCH * FE_MAX_ESETS * sizeof *kq);
    mq = sq_malloc((size_t)BATCH * FE_MAX_ESETS * sizeof *mq);
    out->energy[i] = sq_calloc((size_t)nu, sizeof *out->energy[i]);
    if (!part_of || !xk || !ur || !ui || !fr || !fi || !kq || !mq || !out->energy[i]) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((np = fe_cea_parts_of(s, part_of, out->energy_part, err)) < 0) { rc = err->status; goto done; }
    out->nparts = np;
    { /* the friction's forms on the modes, a pad's run of pairs at a time (each pair's modal vectors once) */
        int first = 0;
        for (k = 0; k < nu; k++)
            memcpy(xk + (size_t)k * nm, q + (size_t)out->cmodes[i][idx[k]].index * nm, (size_t)nm * sizeof *xk);
        for (k = 0; k < nu; k++) ksym[k] = 0;
        for (p = 0; p <= out->npads && p <= FE_MAX_PADS; p++) { /* p == npads: pairs after the pads' runs */
            int cnt = 0, c2;
            if (p < out->npads && p < FE_MAX_PADS)
                for (c2 = out->pad_first[p]; c2 < out->pad_first[p] + out->pad_np[p]; c2++) cnt += out->contact.active[c2];
            else
                cnt = na - first;
            if (cnt <= 0) continue;
            if ((rc = fe_cea_friction_forms(&out->modes, map, act + first, cnt, mu, nu, xk, xkx, xsx, err)) != SQ_OK) goto done;
            for (k = 0; k < nu; k++) {
                ksym[k] += xsx[k];
                if (p < out->npads && p < FE_MAX_PADS) out->energy[i][k].friction_work[p] = SQ_PI * cimag(-xkx[k]);
            }
            first += cnt;
        }
    }
    for (k = 0; k < nu; k++) { /* totals and the pads' friction work, in modal coordinates */
        fe_cea_energy *en = &out->energy[i][k];
        const fe_cea_mode *md = &out->cmodes[i][idx[k]];
        const double complex *x = xk + (size_t)k * nm;
        double w = 2 * SQ_PI * md->freq_hz, qq = 0, qwq = 0, wsum = 0;
        en->cmode = idx[k];
        for (j = 0; j < nm; j++) {
            qq += creal(conj(x[j]) * x[j]);
            qwq += out->modes.omega2[j] * creal(conj(x[j]) * x[j]);
        }
        en->kinetic_total = qq;  /* phi^H M phi */
        en->strain_total = qwq;  /* phi^H K phi: the elements and the contact springs */
        en->energy = 0.25 * (w * w * qq + qwq + ksym[k]);
        for (p = 0; p < out->npads && p < FE_MAX_PADS; p++) wsum += en->friction_work[p];
        en->damping_work = 0;
        if (out->cstruct) { /* the hysteretic force -i H q does -pi q^H H q per cycle */
            en->damping_work = -SQ_PI * quad_re(out->cstruct, x, nm);
            wsum += en->damping_work;
        }
        if (out->cvisc) { /* the dashpots' force -C q' = -i w C q does -pi w q^H C q per cycle */
            double dw = -SQ_PI * w * quad_re(out->cvisc, x, nm);
            en->damping_work += dw;
            wsum += dw;
        }
        en->growth_from_work = en->energy > 0 ? wsum * w / (4 * SQ_PI * en->energy) : 0;
    }
    for (b = 0; b < nu; b += BATCH) { /* the parts' shares: the shapes on the full DOFs, one element loop */
        int nb = nu - b < BATCH ? nu - b : BATCH, v;
        for (v = 0; v < nb; v++)
            fe_cea_shape_full(map, &out->modes, q + (size_t)out->cmodes[i][idx[b + v]].index * nm, fr, fi,
                              ur + (size_t)v * map->nfull, ui + (size_t)v * map->nfull);
        if ((rc = fe_part_quadratic(m, map, part_of, np, nb, ur, ui, kq, mq, err)) != SQ_OK) goto done;
        for (v = 0; v < nb; v++) {
            fe_cea_energy *en = &out->energy[i][b + v];
            double ks = 0, ms = 0;
            for (p = 0; p < np; p++) {
                en->kinetic[p] = en->kinetic_total > 0 ? mq[(size_t)v * np + p] / en->kinetic_total : 0;
                en->strain[p] = en->strain_total > 0 ? kq[(size_t)v * np + p] / en->strain_total : 0;
                ks += en->strain[p];
                ms += en->kinetic[p];
            }
            en->kinetic_rest = 1 - ms;
            en->strain_rest = 1 - ks;
        }
    }
    out->nenergy[i] = nu;
done:
    sq_free(part_of);
    sq_free(xk);
    sq_free(ur);
    sq_free(ui);
    sq_free(fr);
    sq_free(fi);
    sq_free(kq);
    sq_free(mq);
    return rc;
}
