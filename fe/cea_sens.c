/* cea_sens.c: what moves an unstable mode -- the first-order change of each complex eigenvalue
 * with mu, the brake pressure, a factor on each joint's stiffness and on each part's Young's
 * modulus and density (cea.sensitivities).
 *
 * The reduced problem on the M-orthonormal real basis Phi is (lambda^2 I + lambda C + K) q = 0
 * with K = W^2 + k_f, C = diag(alpha + beta w^2 + 2 zeta w) + c_f + Omega G; y its left vector
 * (fe_cea_solve_lr). A parameter that changes the physical matrices by dM, dC, dK moves lambda by
 *   d lambda = -y^T Phi^T (lambda^2 dM + lambda dC + dK) Phi q / y^T (2 lambda I + C) q,
 * the basis held (its own change is second order where the basis spans the mode: the tests measure
 * the difference against full re-analyses). The bilinear forms are taken in physical space with
 * X = Phi q, Y = Phi y: each pad pair's gap and slip rates (b . X, a_t . X), each joint pair's
 * relative motion, each part's y^T K_p x and y^T M_p x in one element loop.
 *
 *   mu          dK = k_f / mu (sum kn (a.Y)(b.X))
 *   pressure    the static state's change: K_t du = dF/dp (the pressure load per MPa), each pad
 *               point's closure d(-g) = -b . du moves its tangent kn = A p'(d) by A p''(d) dd and
 *               its normal force by kn dd (friction damping c_f = dmu/dv N0 a a^T)
 *   pad interface, joint J   a factor on the penalty (and stick) stiffness: dK = that interface's
 *               springs (and, through the static state, the pads' tangents as above: dF = the
 *               interface's own forces, which are linear in its stiffness)
 *   bearing     a factor on the hub unit's connector: dK = its K_e
 *   E P, density P   a factor on part P's modulus (dK = K_P; statics dF = -K_P u) or density
 *               (dM = M_P)
 *
 * Rayleigh damping follows (dC = alpha dM + beta dK of the symmetric system). Not differentiated,
 * and said where the numbers are written: the active set and the joints' stick/slip states (a
 * point that opens or starts to slip is a jump, not a slope), the hub bearing's relinearisation at
 * its new load (bearing.at_operating_load), the change of the modal damping ratio's 2 zeta w with
 * w, and the gyroscopic matrix with the disc's density. The static part is exact to round-off for
 * the linear penalty, where it changes nothing in K (the pads' tangents are constant): it is
 * solved only with contact.law curve or friction.static_excess > 0. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define BATCH 8 /* modes per element loop */
#define STATIC_MAX_IT 200
#define STATIC_TOL 1e-8 /* the tangent by central differences has a round-off floor near 1e-9 */

static int statics_needed(const fe_cea_study *s)
{
    return s->law_curve || s->dmu_static > 0;
}

static void add_param(fe_cea_run *out, const char *name, const char *unit, double value, int statics)
{
    fe_cea_sparam *p = &out->sparam[out->nsparam++];
    snprintf(p->name, sizeof p->name, "%s", name);
    snprintf(p->unit, sizeof p->unit, "%s", unit);
    p->value = value;
    p->statics = statics;
}

/* Each static parameter's dF (the residual's derivative, full DOFs) into g + j nfull. */
static int static_loads(fe_cea_study *s, fe_cea_run *out, const int *part_of, double *g, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = out->dofs;
    fe_contact_set sets[1 + FE_MAX_JOINTS];
    int j, i, rc = SQ_OK, nsets = 1 + out->njcs;
    sets[0] = out->cs;
    for (i = 0; i < out->njcs; i++) sets[1 + i] = out->jcs[i];
    for (j = 0; j < out->nsparam && rc == SQ_OK; j++) {
        const fe_cea_sparam *p = &out->sparam[j];
        double *gj = g + (size_t)j * map->nfull;
        if (!p->statics) continue;
        if (!strcmp(p->name, "pressure")) {
            for (i = 0; i < s->npress && rc == SQ_OK; i++) rc = fe_surface_pressure(m, s->press_surf[i], 1e6, gj, err);
        } else if (!strcmp(p->name, "pad interface")) {
            rc = fe_contact_set_forces(map, sets, nsets, 0, &out->contact, gj, err);
        } else if (!strncmp(p->name, "joint ", 6)) {
            for (i = 0; i < out->njcs; i++)
                if (!strcmp(p->name + 6, s->joints[out->jcs_joint[i]].name))
                    rc = fe_contact_set_forces(map, sets, nsets, 1 + i, &out->contact, gj, err);
        } else if (!strncmp(p->name, "E ", 2)) {
            int part;
            for (part = 0; part < out->nparts; part++)
                if (!strcmp(p->name + 2, out->energy_part[part])) break;
            if ((rc = fe_part_apply(m, part_of, part, out->contact.u, gj, err)) == SQ_OK) {
                fe_int k;
                for (k = 0; k < map->nfull; k++) gj[k] = -gj[k];
            }
        }
    }
    return rc;
}

/* K_t du = dF for every static parameter: on the factor of K_sys, the defect K_t - K_sys
 * (fe_contact_tangent_defect) iterated to 1e-10; the pads' tangent and force changes from du. */
static int static_state(fe_cea_study *s, fe_cea_run *out, const int *part_of, const sq_progress *prog, sq_error *err)
{
    const fe_dofmap *map = out->dofs;
    fe_contact_set sets[1 + FE_MAX_JOINTS];
    fe_int nf = map->nfree, nF = map->nfull, k;
    int j, i, it, rc, nsets = 1 + out->njcs, nst = 0;
    double *g = NULL, *rhs = NULL, *dq = NULL, *dv = NULL, *y = NULL;
    fe_chol *F = NULL;
    for (j = 0; j < out->nsparam; j++) nst += out->sparam[j].statics;
    if (nst == 0) return SQ_OK;
    sets[0] = out->cs;
    for (i = 0; i < out->njcs; i++) sets[1 + i] = out->jcs[i];
    g = sq_calloc((size_t)out->nsparam * (size_t)nF, sizeof *g);
    rhs = sq_calloc((size_t)out->nsparam * (size_t)(nf ? nf : 1), sizeof *rhs);
    dq = sq_calloc((size_t)out->nsparam * (size_t)(nf ? nf : 1), sizeof *dq);
    dv = sq_malloc((size_t)nF * sizeof *dv);
    y = sq_malloc((size_t)nF * sizeof *y);
    out->sens_dkn = sq_calloc((size_t)out->nsparam * (size_t)(out->cs.np ? out->cs.np : 1), sizeof *out->sens_dkn);
    out->sens_dN0 = sq_calloc((size_t)out->nsparam * (size_t)(out->cs.np ? out->cs.np : 1), sizeof *out->sens_dN0);
    if (!g || !rhs || !dq || !dv || !y || !out->sens_dkn || !out->sens_dN0) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((rc = static_loads(s, out, part_of, g, err)) != SQ_OK) goto done;
    for (j = 0; j < out->nsparam; j++)
        if (out->sparam[j].statics) fe_restrict_add(map, g + (size_t)j * nF, rhs + (size_t)j * nf);
    sq_progress_report(prog, "sensitivities: static state", 0.0);
    F = out->sens_F;
    for (j = 0; j < out->nsparam; j++) {
        double *x = dq + (size_t)j * nf, change = HUGE_VAL, size = 0;
        if (!out->sparam[j].statics) continue;
        memset(x, 0, (size_t)nf * sizeof *x);
        for (it = 0; it < STATIC_MAX_IT && change > STATIC_TOL * size; it++) {
            double *r = g + (size_t)j * nF; /* scratch: the reduced right-hand side */
            memcpy(r, rhs + (size_t)j * nf, (size_t)nf * sizeof *r);
            fe_expand(map, x, dv);
            for (k = 0; k < nF; k++) dv[k] -= map->g[k];
            if ((rc = fe_contact_tangent_defect(map, sets, nsets, &out->contact, dv, y, err)) != SQ_OK) goto done;
            for (k = 0; k < nF; k++) y[k] = -y[k];
            fe_restrict_add(map, y, r);
            if ((rc = fe_chol_solve(F, r, 1, err)) != SQ_OK) goto done;
            change = size = 0;
            for (k = 0; k < nf; k++) {
                change = fmax(change, fabs(r[k] - x[k]));
                size = fmax(size, fabs(r[k]));
                x[k] = r[k];
            }
        }
        if (change > STATIC_TOL * size) {
            sq_warn(&out->warn, SQ_WARN_CHECK, "sensitivities",
                    "the static state's change with %s did not settle in %d iterations (last change %.3g of %.3g): "
                    "left out of its sensitivities", out->sparam[j].name, STATIC_MAX_IT, change, size);
            out->sparam[j].statics = 0;
            continue;
        }
        fe_expand(map, x, dv); /* du: the pads' closure, tangent and force changes */
        for (k = 0; k < nF; k++) dv[k] -= map->g[k];
        for (i = 0; i < out->cs.np; i++) {
            const fe_contact_pair *p = &out->cs.pairs[i];
            double rel[3], u0[3], dd, d;
            int dd2, jm;
            if (!out->contact.active[i]) continue;
            for (dd2 = 0; dd2 < 3; dd2++) {
                double um = 0, u0m = 0;
                for (jm = 0; jm < p->nm; jm++) {
                    um += p->w[jm] * dv[6 * p->master[jm] + dd2];
                    u0m += p->w[jm] * out->contact.u[6 * p->master[jm] + dd2];
                }
                rel[dd2] = dv[6 * p->slave + dd2] - um;
                u0[dd2] = out->contact.u[6 * p->slave + dd2] - u0m;
            }
            dd = -sq_v3_dot(p->n, rel);                       /* closure per unit parameter */
            d = -(out->cs.g0[i] + sq_v3_dot(p->n, u0));       /* the closure at the static state */
            out->sens_dN0[(size_t)j * out->cs.np + i] = out->contact.kn[i] * dd;
            if (out->cs.law && out->cs.law->n > 0)
                out->sens_dkn[(size_t)j * out->cs.np + i] = out->cs.area[i] * fe_contact_law_curvature(out->cs.law, d) * dd;
        }
        sq_progress_report(prog, "sensitivities: static state", (double)(j + 1) / out->nsparam);
    }
    rc = SQ_OK;
done:
    sq_free(g);
    sq_free(rhs);
    sq_free(dq);
    sq_free(dv);
    sq_free(y);
    return rc;
}

int fe_cea_sens_setup(fe_cea_study *s, fe_cea_run *out, const sq_progress *prog, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    int st = statics_needed(s), i, np = 0, rc;
    int *part_of = NULL;
    char buf[64];
    out->nsparam = 0;
    add_param(out, "mu", "-", s->n_mu > 0 ? s->mu[0] : 0, 0);
    add_param(out, "pressure", "MPa", s->pressure_MPa, st);
    if (!s->law_curve) add_param(out, "pad interface", "x", 1, st);
    for (i = 0; i < out->njcs; i++) {
        snprintf(buf, sizeof buf, "joint %s", s->joints[out->jcs_joint[i]].name);
        add_param(out, buf, "x", 1, st);
    }
    if (s->bearing_elset && fe_mesh_elset(m, s->bearing_elset)) add_param(out, "bearing", "x", 1, 0);
    if (s->energy_sets && s->energy_sets[0]) {
        if (!(part_of = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *part_of)))
            return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        if ((np = fe_cea_parts_of(s, part_of, out->energy_part, err)) < 0) {
            sq_free(part_of);
            return err->status;
        }
        out->nparts = np;
        for (i = 0; i < np; i++) {
            snprintf(buf, sizeof buf, "E %s", out->energy_part[i]);
            add_param(out, buf, "x", 1, st);
        }
        for (i = 0; i < np; i++) {
            snprintf(buf, sizeof buf, "density %s", out->energy_part[i]);
            add_param(out, buf, "x", 1, 0);
        }
    }
    /* the factor of the pressed system: the static state's change and the basis' */
    if ((rc = fe_chol_factor(out->contact.sys.K, NULL, 0, &out->sens_F, NULL, err)) == SQ_OK)
        rc = static_state(s, out, part_of, prog, err);
    sq_free(part_of);
    return rc;
}

/* Relative displacement of a pair under the complex shape X (full DOFs). */
static void rel_c(const fe_contact_pair *p, const double complex *X, double complex *r)
{
    int d, j;
    for (d = 0; d < 3; d++) {
        double complex um = 0;
        for (j = 0; j < p->nm; j++) um += p->w[j] * X[6 * p->master[j] + d];
        r[d] = X[6 * p->slave + d] - um;
    }
}

static double complex dot_c(const double *a, const double complex *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* A force f along the unit v on a pair's relative motion (slave +, masters -w) into F (full). */
static void pair_force(const fe_contact_pair *p, const double *v, double complex f, double complex *F)
{
    int d, j;
    for (d = 0; d < 3; d++) {
        F[6 * p->slave + d] += f * v[d];
        for (j = 0; j < p->nm; j++) F[6 * p->master[j] + d] -= p->w[j] * f * v[d];
    }
}

/* Phi c (weights w per mode, NULL: 1) on the free DOFs into f, and on the full DOFs (a shape, no
 * prescribed offsets) into u (NULL: not). */
static void shape_c(const fe_dofmap *map, const fe_modes *md, const double complex *c, const double *w,
                    double complex *f, double complex *u)
{
    fe_int k, q;
    int j;
    for (k = 0; k < map->nfree; k++) {
        double complex v = 0;
        for (j = 0; j < md->n; j++) v += (w ? w[j] : 1) * c[j] * md->phi[(size_t)j * map->nfree + k];
        f[k] = v;
    }
    for (k = 0; u && k < map->nfull; k++) {
        double complex v = 0;
        for (q = map->ptr[k]; q < map->ptr[k + 1]; q++) v += map->coef[q] * f[map->col[q]];
        u[k] = v;
    }
}

/* F (full) onto the free DOFs, real and imaginary parts into re, im [nfree]. */
static void restrict_c(const fe_dofmap *map, const double complex *F, double *re, double *im)
{
    fe_int d, q;
    memset(re, 0, (size_t)map->nfree * sizeof *re);
    memset(im, 0, (size_t)map->nfree * sizeof *im);
    for (d = 0; d < map->nfull; d++) {
        if (F[d] == 0) continue;
        for (q = map->ptr[d]; q < map->ptr[d + 1]; q++) {
            re[map->col[q]] += map->coef[q] * creal(F[d]);
            im[map->col[q]] += map->coef[q] * cimag(F[d]);
        }
    }
}

/* A joint's springs as a bilinear form of two shapes: kn (n.U)(n.V) + kst (U.V - (n.U)(n.V)). */
static double complex joint_form(const fe_cea_run *out, int jn, int first, const double complex *U,
                                 const double complex *V)
{
    const fe_contact_set *js = &out->jcs[jn];
    double complex t = 0;
    int c;
    for (c = 0; c < js->np; c++) {
        const fe_contact_pair *p = &js->pairs[c];
        double complex rU[3], rV[3], nU, nV;
        if (!out->contact.active[first + c]) continue;
        rel_c(p, U, rU);
        rel_c(p, V, rV);
        nU = dot_c(p->n, rU);
        nV = dot_c(p->n, rV);
        t += out->contact.kn[first + c] * nU * nV +
             js->kstick * js->area[c] * (rU[0] * rV[0] + rU[1] * rV[1] + rU[2] * rV[2] - nU * nV);
    }
    return t;
}

/* The vectors of one mode (full DOFs): X_k = Phi W^2k q (X_0 = X = Phi q), Y_k likewise with y
 * (k = 0..NK), and the basis' change G_X,k = S_k A_f X, G_Y,k = S_k A_f^T Y (k = 0..NK-1) with
 * S_k = sum over the modes outside the basis of phi_j phi_j^T / w_j^(2k+2)
 *     = (K^-1 M)^k K^-1 - Phi W^-(2k+2) Phi^T.
 * The out-of-span part of the real modes' change, -sum_j phi_j phi_j^T (dK - w_i^2 dM) phi_i /
 * (w_j^2 - w_i^2), is the series sum_k w_i^2k S_k (dK - w_i^2 dM) phi_i (ratio w_i^2 / w_j^2 < 1),
 * so its effect through the friction's coupling is -sum_k (G_Y,k^T (dK X_k - dM X_k+1) +
 * G_X,k^T (dK Y_k - dM Y_k+1)): NK terms kept. */
#define NK 6
#define NVEC (4 * NK + 2)
#define XV(k) (k)                /* X_k, k = 0..NK */
#define YV(k) (NK + 1 + (k))     /* Y_k */
#define GXV(k) (2 * NK + 2 + (k)) /* G_X,k, k = 0..NK-1 */
#define GYV(k) (3 * NK + 2 + (k))
/* The bilinear forms y^T (.) x: pair 0 (X, Y) with dK and dM; then per k, (X_k, G_Y,k) and
 * (Y_k, G_X,k) with dK, (X_k+1, G_Y,k) and (Y_k+1, G_X,k) with dM. */
#define NPAIR (1 + 4 * NK)
static void pair_of(int p, int *x, int *y, int *mass)
{
    int k = (p - 1) / 4, r = (p - 1) % 4;
    if (p == 0) { /* both forms */
        *x = XV(0), *y = YV(0), *mass = 2;
        return;
    }
    *mass = r >= 2;
    *x = r == 0 ? XV(k) : r == 1 ? YV(k) : r == 2 ? XV(k + 1) : YV(k + 1);
    *y = (r == 0 || r == 2) ? GYV(k) : GXV(k);
}
#define SBATCH 2

int fe_cea_sens_mu(const fe_cea_study *s, fe_cea_run *out, int i, int nsel, const int *sel, const double complex *q,
                   const double complex *ql, const double complex *den, const fe_contact_pair *act, int na, double mu,
                   const fe_cea_opts *o, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = out->dofs;
    const fe_csc *Mf = out->contact.sys.M;
    int nm = out->modes.n, nu = 0, k, b, v, j, rc = SQ_OK, np = out->nparts, npart = 0, bearing = -1, pr;
    int *part_of = NULL, px_i[NPAIR], py_i[NPAIR], pm[NPAIR], bpx[SBATCH * NPAIR], bpy[SBATCH * NPAIR],
        bkind[SBATCH * NPAIR];
    fe_int nf = map->nfree, nF = map->nfull, f2;
    double *rhs = NULL, *w2 = NULL, *wk = NULL, *mr = NULL;
    double complex *vec = NULL, *kb = NULL, *mb = NULL, *tmp = NULL;
    const double complex *bvec[SBATCH * NVEC];
    double alpha = o ? o->rayleigh_alpha : 0, beta = o ? o->rayleigh_beta : 0;
    out->nsens[i] = 0;
    if (nm < 1 || out->nsparam < 1 || !out->sens_F || !Mf || nsel < 1) return SQ_OK;
    nu = nsel;
    for (pr = 0; pr < NPAIR; pr++) pair_of(pr, &px_i[pr], &py_i[pr], &pm[pr]);
    out->sens[i] = sq_calloc((size_t)nu, sizeof *out->sens[i]);
    part_of = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *part_of);
    vec = sq_calloc((size_t)SBATCH * NVEC * (size_t)nF, sizeof *vec);
    tmp = sq_malloc((size_t)(nf ? nf : 1) * sizeof *tmp);
    w2 = sq_malloc((size_t)nm * sizeof *w2);
    wk = sq_malloc((size_t)nm * sizeof *wk);
    mr = sq_malloc((size_t)(nf ? nf : 1) * sizeof *mr);
    rhs = sq_malloc((size_t)SBATCH * 4 * (size_t)(nf ? nf : 1) * sizeof *rhs);
    kb = sq_malloc((size_t)SBATCH * NPAIR * (FE_MAX_ESETS + 1) * sizeof *kb);
    mb = sq_malloc((size_t)SBATCH * NPAIR * (FE_MAX_ESETS + 1) * sizeof *mb);
    if (!out->sens[i] || !part_of || !vec || !tmp || !w2 || !wk || !mr || !rhs || !kb || !mb) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (j = 0; j < nm; j++) w2[j] = out->modes.omega2[j] > 0 ? out->modes.omega2[j] : 0;
    /* the parts (energy.element_sets) and the hub unit's connector, one index each */
    if (np > 0 && fe_cea_parts_of(s, part_of, out->energy_part, err) != np) { rc = err->status; goto done; }
    if (np == 0) {
        fe_int e;
        for (e = 0; e < m->ne; e++) part_of[e] = -1;
    }
    npart = np;
    for (j = 0; j < out->nsparam; j++)
        if (!strcmp(out->sparam[j].name, "bearing")) {
            const fe_set *es = fe_mesh_elset(m, s->bearing_elset);
            fe_int e;
            for (e = 0; es && e < es->n; e++) part_of[es->items[e]] = np;
            bearing = np;
            npart = np + 1;
        }
    for (b = 0; b < nu; b += SBATCH) {
        int nb = nu - b < SBATCH ? nu - b : SBATCH, kk;
        for (v = 0; v < nb; v++) { /* the shapes; the friction's forces A_f X, A_f^T Y onto the free DOFs */
            const fe_cea_mode *md = &out->cmodes[i][sel[b + v]];
            const double complex *qx = q + (size_t)(b + v) * nm, *qy = ql + (size_t)(b + v) * nm;
            double complex lam = md->real_per_s + I * 2 * SQ_PI * md->freq_hz;
            double complex *V = vec + (size_t)v * NVEC * nF;
            double complex *FX = V + (size_t)GXV(0) * nF, *FY = V + (size_t)GYV(0) * nF; /* until G replaces them */
            int a = 0, c;
            for (kk = 0; kk <= NK; kk++) {
                for (j = 0; j < nm; j++) wk[j] = pow(w2[j], kk);
                shape_c(map, &out->modes, qx, wk, tmp, V + (size_t)XV(kk) * nF);
                shape_c(map, &out->modes, qy, wk, tmp, V + (size_t)YV(kk) * nF);
            }
            memset(FX, 0, (size_t)nF * sizeof *FX);
            memset(FY, 0, (size_t)nF * sizeof *FY);
            for (c = 0; c < out->cs.np && a < na; c++) {
                const fe_contact_pair *p;
                double complex rX[3], rY[3], cq;
                if (!out->contact.active[c]) continue;
                p = &act[a++];
                rel_c(p, V + (size_t)XV(0) * nF, rX);
                rel_c(p, V + (size_t)YV(0) * nF, rY);
                cq = lam * p->dmu_dv * p->N0;
                pair_force(p, p->t, mu * p->kn * dot_c(p->n, rX) + cq * dot_c(p->t, rX), FX);
                pair_force(p, p->n, mu * p->kn * dot_c(p->t, rY), FY);
                pair_force(p, p->t, cq * dot_c(p->t, rY), FY);
            }
            for (c = 0; c < 2; c++) {
                double *re = rhs + (size_t)(4 * v + 2 * c) * nf;
                restrict_c(map, c ? FY : FX, re, re + nf);
            }
        }
        for (kk = 0; kk < NK; kk++) { /* G_k = P K^-1 M G_k-1 from G_-1 = M^-1 F: P = I - Phi Phi^T M, the
                                        * M-orthogonal projection out of the basis after every solve (the
                                        * powers of K^-1 M would otherwise drown the out-of-span part in
                                        * the low modes' by (w_n / w_1)^2k) */
            int col;
            if (kk > 0)
                for (col = 0; col < 4 * nb; col++) { /* rhs <- M rhs */
                    double *c2 = rhs + (size_t)col * nf;
                    fe_csc_symv(Mf, c2, mr);
                    memcpy(c2, mr, (size_t)nf * sizeof *c2);
                }
            if ((rc = fe_chol_solve(out->sens_F, rhs, 4 * nb, err)) != SQ_OK) goto done;
            for (col = 0; col < 4 * nb; col++) {
                double *c2 = rhs + (size_t)col * nf;
                fe_csc_symv(Mf, c2, mr);
                for (j = 0; j < nm; j++) {
                    const double *ph = out->modes.phi + (size_t)j * nf;
                    double sum = 0;
                    for (f2 = 0; f2 < nf; f2++) sum += ph[f2] * mr[f2];
                    wk[j] = sum;
                }
                for (j = 0; j < nm; j++) {
                    const double *ph = out->modes.phi + (size_t)j * nf;
                    for (f2 = 0; f2 < nf; f2++) c2[f2] -= wk[j] * ph[f2];
                }
            }
            for (v = 0; v < nb; v++) {
                double complex *V = vec + (size_t)v * NVEC * nF;
                int c;
                for (c = 0; c < 2; c++) {
                    const double *re = rhs + (size_t)(4 * v + 2 * c) * nf, *im = re + nf;
                    double complex *G = V + (size_t)(c ? GYV(kk) : GXV(kk)) * nF;
                    for (f2 = 0; f2 < nF; f2++) {
                        double complex g = 0;
                        fe_int q2;
                        for (q2 = map->ptr[f2]; q2 < map->ptr[f2 + 1]; q2++)
                            g += map->coef[q2] * (re[map->col[q2]] + I * im[map->col[q2]]);
                        G[f2] = g;
                    }
                }
            }
        }
        for (v = 0; v < nb; v++) {
            for (k = 0; k < NVEC; k++) bvec[v * NVEC + k] = vec + ((size_t)v * NVEC + k) * nF;
            for (pr = 0; pr < NPAIR; pr++) {
                bpx[v * NPAIR + pr] = v * NVEC + px_i[pr];
                bpy[v * NPAIR + pr] = v * NVEC + py_i[pr];
                bkind[v * NPAIR + pr] = pm[pr];
            }
        }
        if (npart > 0 && (rc = fe_part_bilinear(m, part_of, npart, NVEC * nb, bvec, NPAIR * nb, bpx, bpy, bkind, kb, mb,
                                                err)) != SQ_OK)
            goto done;
        for (v = 0; v < nb; v++) {
            const fe_cea_mode *md = &out->cmodes[i][sel[b + v]];
            const double complex *V = vec + (size_t)v * NVEC * nF;
            const double complex *X = V + (size_t)XV(0) * nF, *Y = V + (size_t)YV(0) * nF;
            double complex lam = md->real_per_s + I * 2 * SQ_PI * md->freq_hz, dn = den[b + v];
            double complex t_mu = 0, t_pen[NPAIR], t_penf = 0, t_stf[FE_MAX_SENS], t_c[FE_MAX_SENS];
            double complex (*t_st)[NPAIR] = sq_calloc(FE_MAX_SENS, sizeof *t_st);
            fe_cea_sens *sv = &out->sens[i][b + v];
            int a = 0, c, first, jn;
            const double complex *kv = kb + (size_t)v * NPAIR * npart, *mv = mb + (size_t)v * NPAIR * npart;
            if (!t_st) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
            for (pr = 0; pr < NPAIR; pr++) t_pen[pr] = 0;
            for (j = 0; j < out->nsparam; j++) t_stf[j] = t_c[j] = 0;
            for (c = 0; c < out->cs.np && a < na; c++) { /* the pads' pairs: act holds the active ones in order */
                const fe_contact_pair *p;
                double complex rX[3], rY[3], aX, aY, bb[NPAIR];
                if (!out->contact.active[c]) continue;
                p = &act[a++];
                rel_c(p, X, rX);
                rel_c(p, Y, rY);
                aX = dot_c(p->t, rX);
                aY = dot_c(p->t, rY);
                for (pr = 0; pr < NPAIR; pr++) { /* the normal spring's forms (the stiffness pairs) */
                    double complex rU[3], rV[3];
                    bb[pr] = 0;
                    if (pm[pr] == 1) continue;
                    rel_c(p, V + (size_t)px_i[pr] * nF, rU);
                    rel_c(p, V + (size_t)py_i[pr] * nF, rV);
                    bb[pr] = dot_c(p->n, rU) * dot_c(p->n, rV);
                    t_pen[pr] += p->kn * bb[pr];
                }
                t_mu += p->kn * aY * dot_c(p->n, rX);
                t_penf += p->kn * mu * aY * dot_c(p->n, rX);
                for (j = 0; out->sens_dkn && j < out->nsparam; j++) {
                    double dk = out->sens_dkn[(size_t)j * out->cs.np + c], dN = out->sens_dN0[(size_t)j * out->cs.np + c];
                    if (!out->sparam[j].statics) continue;
                    for (pr = 0; pr < NPAIR; pr++) t_st[j][pr] += dk * bb[pr];
                    t_stf[j] += dk * mu * aY * dot_c(p->n, rX);
                    t_c[j] += p->dmu_dv * dN * aY * aX;
                }
            }
            sv->cmode = sel[b + v];
            for (j = 0; j < out->nsparam; j++) {
                const fe_cea_sparam *p = &out->sparam[j];
                /* the symmetric system's change as forms on the pairs (dK on the stiffness pairs, dM on
                 * the mass pairs; pair 0 both), the friction's dKf, dCf on (X, Y) */
                double complex dK[NPAIR], dM[NPAIR], dKf = 0, dCf = 0, num, dl;
                int part;
                for (pr = 0; pr < NPAIR; pr++) dK[pr] = dM[pr] = 0;
                if (!strcmp(p->name, "mu")) {
                    dKf = t_mu;
                } else if (!strcmp(p->name, "pad interface")) {
                    for (pr = 0; pr < NPAIR; pr++) dK[pr] = t_pen[pr];
                    dKf = t_penf;
                } else if (!strncmp(p->name, "joint ", 6)) {
                    for (jn = 0, first = out->cs.np; jn < out->njcs; first += out->jcs[jn].np, jn++)
                        if (!strcmp(p->name + 6, s->joints[out->jcs_joint[jn]].name))
                            for (pr = 0; pr < NPAIR; pr++)
                                if (pm[pr] != 1)
                                    dK[pr] = joint_form(out, jn, first, V + (size_t)px_i[pr] * nF, V + (size_t)py_i[pr] * nF);
                } else if (!strcmp(p->name, "bearing")) {
                    for (pr = 0; pr < NPAIR; pr++) dK[pr] = kv[pr * npart + bearing];
                } else if (!strncmp(p->name, "E ", 2) || !strncmp(p->name, "density ", 8)) {
                    int is_e = p->name[0] == 'E';
                    const char *pn = p->name + (is_e ? 2 : 8);
                    for (part = 0; part < np; part++)
                        if (!strcmp(pn, out->energy_part[part])) break;
                    for (pr = 0; part < np && pr < NPAIR; pr++) {
                        if (is_e) dK[pr] = kv[pr * npart + part];
                        else dM[pr] = mv[pr * npart + part];
                    }
                }
                if (p->statics) {
                    for (pr = 0; pr < NPAIR; pr++) dK[pr] += t_st[j][pr];
                    dKf += t_stf[j];
                    dCf += t_c[j];
                }
                /* y^T dA x on the held basis, then minus the basis' change: its part outside the
                 * span met by the friction's coupling */
                num = lam * lam * dM[0] + lam * (alpha * dM[0] + beta * dK[0] + dCf) + dK[0] + dKf;
                for (pr = 1; pr < NPAIR; pr++) num -= pm[pr] == 1 ? -dM[pr] : dK[pr];
                dl = dn != 0 ? -num / dn : 0;
                sv->d_real[j] = creal(dl);
                sv->d_freq[j] = cimag(dl) / (2 * SQ_PI);
            }
            sq_free(t_st);
        }
    }
    out->nsens[i] = nu;
done:
    sq_free(part_of);
    sq_free(vec);
    sq_free(tmp);
    sq_free(w2);
    sq_free(wk);
    sq_free(mr);
    sq_free(rhs);
    sq_free(kb);
    sq_free(mb);
    return rc;
}
