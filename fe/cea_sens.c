/* cea_sens.c: what moves an unstable mode -- the first-order change of each complex eigenvalue
 * with mu, the brake pressure, a factor on each joint's stiffness and on each part's Young's
 * modulus and density (cea.sensitivities).
 *
 * The reduced problem on the M-orthonormal real basis Phi is (lambda^2 I + lambda C + K) q = 0
 * with K = W^2 + k_f, C = diag(alpha + beta w^2 + 2 zeta w) + c_f + Omega G; y its left vector
 * (fe_cea_solve_lr). A parameter that changes the physical matrices by dM, dC, dK moves lambda by
 *   d lambda = -y^T Phi^T (lambda^2 dM + lambda dC + dK) Phi q / y^T (2 lambda I + C) q,
 * the basis held, plus the basis' own change where it leaves the span (below: the part of each
 * real mode's change outside the basis, through the friction's coupling; inside the span the
 * reduced eigenvalue does not depend on the basis' rotation). The bilinear forms are taken in physical space with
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

/* K_t du = dF for every static parameter: on the factor of K_sys - sigma M, the defect
 * K_t - K_sys + sigma M (fe_contact_tangent_defect) iterated to STATIC_TOL; the pads' tangent and
 * force changes from du. */
static int static_state(fe_cea_study *s, fe_cea_run *out, const int *part_of, const sq_progress *prog, sq_error *err)
{
    const fe_dofmap *map = out->dofs;
    fe_contact_set sets[1 + FE_MAX_JOINTS];
    fe_int nf = map->nfree, nF = map->nfull, k;
    int j, i, it, rc, nsets = 1 + out->njcs, nst = 0;
    double *g = NULL, *rhs = NULL, *dq = NULL, *dv = NULL, *y = NULL, *mx = NULL;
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
    mx = sq_malloc((size_t)(nf ? nf : 1) * sizeof *mx);
    out->sens_dkn = sq_calloc((size_t)out->nsparam * (size_t)(out->cs.np ? out->cs.np : 1), sizeof *out->sens_dkn);
    out->sens_dN0 = sq_calloc((size_t)out->nsparam * (size_t)(out->cs.np ? out->cs.np : 1), sizeof *out->sens_dN0);
    if (!g || !rhs || !dq || !dv || !y || !mx || !out->sens_dkn || !out->sens_dN0) {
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
            if (out->sens_sigma != 0) { /* the factor is of K_sys - sigma M: its sigma M x too */
                fe_csc_symv(out->contact.sys.M, x, mx);
                for (k = 0; k < nf; k++) r[k] -= out->sens_sigma * mx[k];
            }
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
    sq_free(mx);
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
    rc = SQ_OK;
    if (!out->sens_F) { /* the real modes took the dense path: a factor of K itself */
        out->sens_sigma = 0;
        rc = fe_chol_factor(out->contact.sys.K, NULL, 0, &out->sens_F, NULL, err);
    }
    if (rc == SQ_OK) rc = static_state(s, out, part_of, prog, err);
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

/* A complex vector on the free DOFs onto the full DOFs (a shape: no prescribed offsets). */
static void expand_c(const fe_dofmap *map, const double complex *f, double complex *u)
{
    fe_int k, q;
    for (k = 0; k < map->nfull; k++) {
        double complex v = 0;
        for (q = map->ptr[k]; q < map->ptr[k + 1]; q++) v += map->coef[q] * f[map->col[q]];
        u[k] = v;
    }
}

/* n complex shapes Phi c_v (full DOFs, no prescribed offsets) into u[v], in one product with the
 * basis: coef holds the coefficients column-major, nm x 2n (real and imaginary parts of c_v in
 * columns 2v, 2v + 1); r (nfree x 2n) and f (nfree) are scratch. */
static void shapes_c(const fe_dofmap *map, const fe_modes *md, int n, const double *coef, double *r,
                     double complex *f, double complex *const *u)
{
    fe_int nf = map->nfree, k;
    int v;
    sq_gemm(0, (int)nf, 2 * n, md->n, 1, md->phi, (int)nf, coef, md->n, 0, r, (int)nf);
    for (v = 0; v < n; v++) {
        const double *re = r + (size_t)(2 * v) * nf, *im = re + nf;
        for (k = 0; k < nf; k++) f[k] = re[k] + I * im[k];
        expand_c(map, f, u[v]);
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

/* The basis' change. The real modes' change has a part outside the basis' span,
 *   d phi_i = -G(w_i^2) (dK - w_i^2 dM) phi_i,   G(s) = P (K - s M)^-1 P^T,  P = I - Phi Phi^T M,
 * met through the friction's coupling (the symmetric system's residual lies in the span): with
 * F_X = A_f X, F_Y = A_f^T Y its effect on the eigenvalue is
 *   -sum_i ( y_i [G(w_i^2) F_X]^T + x_i [G(w_i^2) F_Y]^T ) (dK - w_i^2 dM) phi_i.
 * G(s) F = (I - (s - sigma) T)^-1 g0 with T = P (K - sigma M)^-1 M (M-self-adjoint on the
 * complement, its eigenvalues 1 / (w_j^2 - sigma) of the modes outside the basis; sigma the real
 * modes' shift, below every mode, whose factor is kept for this) and g0 = P (K - sigma M)^-1 F:
 * one Krylov space of T from g0 serves every shift. Lanczos in the M-inner product (complex vectors, Hermitian; full
 * re-orthogonalisation, and the projection P after every solve, without which K^-1 drifts back
 * into the basis' low modes) gives T ~ V H V^H M and its Ritz pairs (theta_l, u_l = V z_l):
 *   G(s) F ~ sum_l u_l c_l(s),   c_l(s) = beta0 z_l[0] / (1 - (s - sigma) theta_l).
 * So the effect is -sum_l (u_l^T dK X_l - u_l^T dM X'_l) per side, X_l = sum_i w_i c_l(w_i^2)
 * phi_i, X'_l = sum_i w_i w_i^2 c_l(w_i^2) phi_i (w = y with F_X, x with F_Y). The power series
 * sum_k s^k T^k g0 converges as (w_i / w_N+1)^2k, not at all for the basis' top modes; Lanczos
 * resolves the lowest modes outside the basis (the poles that matter) in its first steps. A side
 * stops when the shifted systems' residuals, (sigma_i - sigma) beta_m |c_m(sigma_i)|, weighted by
 * |w_i| w_i^2, fall below LTOL of the solutions' size (1e-3 left one disc-pad slope 0.094 % off):
 * 10 to 22 steps on the benchmarks. */
#define LM_MAX 30
#define LTOL 1e-4
#define NSIDE 2
#define SBATCH 2
#define NPAIR_MAX (1 + 2 * NSIDE * LM_MAX)

/* x^H y of two complex vectors held as real and imaginary parts (re, re + n). */
static double complex herm_dot(fe_int n, const double *x, const double *y)
{
    double a = 0, b = 0;
    fe_int k;
    for (k = 0; k < n; k++) {
        a += x[k] * y[k] + x[n + k] * y[n + k];
        b += x[k] * y[n + k] - x[n + k] * y[k];
    }
    return a + I * b;
}

/* w (ncol real columns) out of the span of the real basis, w -= Phi Phi^T M w, and mw = M w of
 * the result: two passes over M for all the columns (fe_csc_symm); c (nm x ncol) scratch. */
static int project_out(const fe_csc *Mf, const fe_modes *md, fe_int nf, double *w, int ncol, double *mw, double *c,
                       sq_error *err)
{
    int rc;
    if ((rc = fe_csc_symm(Mf, ncol, w, mw, err)) != SQ_OK) return rc;
    sq_gemm(1, md->n, ncol, (int)nf, 1, md->phi, (int)nf, mw, (int)nf, 0, c, md->n);
    sq_gemm(0, (int)nf, ncol, md->n, -1, md->phi, (int)nf, c, md->n, 1, w, (int)nf);
    return fe_csc_symm(Mf, ncol, w, mw, err);
}

/* w against the nv vectors v (two passes of classical Gram-Schmidt in the M-inner product), the
 * coefficients' real parts added to h[0..nv-1] (T is M-self-adjoint). mw = M w on entry is kept
 * M w through the same combinations of the vectors' own M v (mv): no product with M here. ||w||_M
 * returned. */
static double lanczos_orth(fe_int nf, const double *v, const double *mv, int nv, double *w, double *mw, double *h)
{
    int pass, k;
    fe_int d;
    for (pass = 0; pass < 2 && nv > 0; pass++) {
        for (k = 0; k < nv; k++) {
            const double *vk = v + (size_t)k * 2 * nf, *mk = mv + (size_t)k * 2 * nf;
            double complex c = herm_dot(nf, vk, mw);
            double cr = creal(c), ci = cimag(c);
            for (d = 0; d < nf; d++) {
                w[d] -= cr * vk[d] - ci * vk[nf + d];
                w[nf + d] -= cr * vk[nf + d] + ci * vk[d];
                mw[d] -= cr * mk[d] - ci * mk[nf + d];
                mw[nf + d] -= cr * mk[nf + d] + ci * mk[d];
            }
            h[k] += cr;
        }
    }
    return sqrt(fmax(creal(herm_dot(nf, w, mw)), 0));
}

/* The Ritz pairs of the leading m x m block of h (row-major, stride LM_MAX): z (m x m, row-major,
 * the pairs in columns, orthonormal), theta. */
static int ritz_pairs(int m, const double *h, double *z, double *theta, sq_error *err)
{
    double id[LM_MAX * LM_MAX];
    int r, c;
    for (r = 0; r < m; r++)
        for (c = 0; c < m; c++) {
            z[r * m + c] = 0.5 * (h[r * LM_MAX + c] + h[c * LM_MAX + r]);
            id[r * m + c] = r == c;
        }
    return sq_dense_sym_geneig(m, z, id, theta, err);
}

/* Whether m Lanczos steps (the next vector's norm beta) give every shift sigma_i = w_i^2 of the
 * basis its solution (I - sigma_i T)^-1 g0 to LTOL, weighted by |wt_i| sigma_i; *res the ratio. */
static int lanczos_converged(int m, const double *h, double beta, int nm, const double *w2, double sigma,
                             const double complex *wt, double *res, sq_error *err)
{
    double z[LM_MAX * LM_MAX], th[LM_MAX], num = 0, size = 0;
    int j, l;
    if (ritz_pairs(m, h, z, th, err) != SQ_OK) return -1;
    for (j = 0; j < nm; j++) {
        double cm = 0, c2 = 0, g = cabs(wt[j]) * w2[j];
        for (l = 0; l < m; l++) {
            double d = 1 - (w2[j] - sigma) * th[l], cl = z[l] / (d > 1e-12 ? d : 1e-12);
            cm += z[(m - 1) * m + l] * cl;
            c2 += cl * cl;
        }
        num += g * (w2[j] - sigma) * beta * fabs(cm);
        size += g * sqrt(c2);
    }
    *res = size > 0 ? num / size : 0;
    return *res <= LTOL;
}

/* One batch's Krylov spaces: side sd = NSIDE v + c of mode v (c = 0: F_X, 1: F_Y) starts from its
 * force in rhs (columns 2 sd, 2 sd + 1: real and imaginary parts, free DOFs); its M-orthonormal
 * vectors go to lv + sd LM_MAX 2 nf (their M v to lmv, the same layout), H to hm + sd LM_MAX^2,
 * the steps to msz[sd], ||g0||_M to beta0[sd]; *worst the largest residual ratio of a side that
 * used every step. */
static int lanczos_batch(const fe_cea_run *out, int ns, const double complex *const *wt, double *rhs, double *lv,
                         double *lmv, double *hm, double *mws, int *msz, double *beta0, double *w2, double *pc,
                         double *worst, sq_error *err)
{
    const fe_csc *Mf = out->contact.sys.M;
    fe_int nf = out->dofs->nfree, d;
    int st, sd, live, rc, nm = out->modes.n;
    memset(hm, 0, (size_t)ns * LM_MAX * LM_MAX * sizeof *hm);
    for (sd = 0; sd < ns; sd++) msz[sd] = -1; /* -1: running */
    for (st = 0; st <= LM_MAX; st++) {
        if ((rc = fe_chol_solve(out->sens_F, rhs, 2 * ns, err)) != SQ_OK) return rc;
        if ((rc = project_out(Mf, &out->modes, nf, rhs, 2 * ns, mws, pc, err)) != SQ_OK) return rc;
        for (sd = 0, live = 0; sd < ns; sd++) {
            double *w = rhs + (size_t)(2 * sd) * nf, *mw = mws + (size_t)sd * 2 * nf, hc[LM_MAX], nrm, res = 0;
            double *vb = lv + (size_t)sd * LM_MAX * 2 * nf, *mvb = lmv + (size_t)sd * LM_MAX * 2 * nf;
            double *h = hm + (size_t)sd * LM_MAX * LM_MAX;
            int r, done;
            if (msz[sd] >= 0) { /* ended: its columns stay zero */
                memset(w, 0, 2 * (size_t)nf * sizeof *w);
                continue;
            }
            for (r = 0; r < LM_MAX; r++) hc[r] = 0;
            nrm = lanczos_orth(nf, vb, mvb, st, w, mw, hc); /* w = T v_(st-1): column st-1 of H */
            for (r = 0; r < st; r++) h[r * LM_MAX + st - 1] = hc[r];
            if (st == 0) {
                beta0[sd] = nrm;
                done = nrm == 0; /* no force: nothing to add */
            } else if (nrm <= 1e-12 * fabs(h[(st - 1) * LM_MAX + st - 1])) {
                done = 1; /* the Krylov space is exhausted: exact */
            } else {
                done = lanczos_converged(st, h, nrm, nm, w2, out->sens_sigma, wt[sd], &res, err);
                if (done < 0) return err->status;
                if (!done && st == LM_MAX) {
                    *worst = fmax(*worst, res);
                    done = 1;
                }
            }
            if (done) {
                msz[sd] = st;
                memset(w, 0, 2 * (size_t)nf * sizeof *w);
                continue;
            }
            if (st > 0) h[st * LM_MAX + st - 1] = nrm;
            {
                double *vj = vb + (size_t)st * 2 * nf, *mj = mvb + (size_t)st * 2 * nf;
                for (d = 0; d < 2 * nf; d++) {
                    vj[d] = w[d] / nrm;
                    mj[d] = mw[d] / nrm;
                    w[d] = mj[d]; /* the next right-hand side: M v_st */
                }
            }
            live++;
        }
        if (!live) break;
    }
    return SQ_OK;
}

/* The loss factor of part p's elements (energy.element_sets), -1 if they differ. */
static double part_eta(const fe_mesh *m, const int *part_of, int p)
{
    double eta = -2;
    fe_int e;
    for (e = 0; e < m->ne; e++) {
        double ee;
        if (part_of[e] != p || !fe_is_solid(m->etype[e]) || m->esec[e] < 0) continue;
        ee = fe_element_eta(m, e);
        if (eta == -2) eta = ee;
        else if (ee != eta) return -1;
    }
    return eta == -2 ? 0 : eta;
}

int fe_cea_sens_mu(const fe_cea_study *s, fe_cea_run *out, int i, int nsel, const int *sel, const double complex *q,
                   const double complex *ql, const double complex *den, const fe_contact_pair *act, int na, double mu,
                   const fe_cea_opts *o, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_dofmap *map = out->dofs;
    const fe_csc *Mf = out->contact.sys.M;
    int nm = out->modes.n, nu = 0, b, v, j, rc = SQ_OK, np = out->nparts, npart = 0, bearing = -1, pr, nvmax = 0;
    int *part_of = NULL, bpx[SBATCH * NPAIR_MAX], bpy[SBATCH * NPAIR_MAX], bkind[SBATCH * NPAIR_MAX],
        pstart[SBATCH + 1], msz[SBATCH * NSIDE];
    fe_int nf = map->nfree, nF = map->nfull;
    double *rhs = NULL, *w2 = NULL, *lmv = NULL, *pc = NULL, *lv = NULL, *mws = NULL, *hm = NULL;
    double beta0[SBATCH * NSIDE], worst = 0;
    double complex *xy = NULL, *ritz = NULL, *kb = NULL, *mb = NULL, *tmp = NULL, *uv[2 * LM_MAX];
    double *cf = NULL, *rr = NULL; /* coefficient blocks (nm x 4 LM_MAX), their shapes (nfree x 4 LM_MAX) */
    const double complex *bvec[SBATCH * (2 + 3 * NSIDE * LM_MAX)], *wt[SBATCH * NSIDE];
    double complex (*t_st)[NPAIR_MAX] = NULL;
    double alpha = o ? o->rayleigh_alpha : 0, beta = o ? o->rayleigh_beta : 0;
    const double *cs = o ? o->cstruct : NULL; /* structural damping: the stiffness K + i K_eta */
    double *kx = NULL;
    double eta_p[FE_MAX_ESETS + 1];
    out->nsens[i] = 0;
    if (nm < 1 || out->nsparam < 1 || !out->sens_F || !Mf || nsel < 1) return SQ_OK;
    nu = nsel;
    out->sens[i] = sq_calloc((size_t)nu, sizeof *out->sens[i]);
    part_of = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *part_of);
    xy = sq_calloc((size_t)(2 * SBATCH + 2) * (size_t)nF, sizeof *xy); /* X, Y of each mode; F_X, F_Y */
    tmp = sq_malloc((size_t)(nf ? nf : 1) * sizeof *tmp);
    w2 = sq_malloc((size_t)nm * sizeof *w2);
    rhs = sq_malloc((size_t)SBATCH * NSIDE * 2 * (size_t)(nf ? nf : 1) * sizeof *rhs);
    pc = sq_malloc((size_t)nm * 2 * SBATCH * NSIDE * sizeof *pc);
    lv = sq_malloc((size_t)SBATCH * NSIDE * LM_MAX * 2 * (size_t)(nf ? nf : 1) * sizeof *lv);
    lmv = sq_malloc((size_t)SBATCH * NSIDE * LM_MAX * 2 * (size_t)(nf ? nf : 1) * sizeof *lmv);
    mws = sq_malloc((size_t)SBATCH * NSIDE * 2 * (size_t)(nf ? nf : 1) * sizeof *mws);
    hm = sq_malloc((size_t)SBATCH * NSIDE * LM_MAX * LM_MAX * sizeof *hm);
    kb = sq_malloc((size_t)SBATCH * NPAIR_MAX * (FE_MAX_ESETS + 1) * sizeof *kb);
    mb = sq_malloc((size_t)SBATCH * NPAIR_MAX * (FE_MAX_ESETS + 1) * sizeof *mb);
    t_st = sq_malloc(FE_MAX_SENS * sizeof *t_st);
    cf = sq_malloc((size_t)nm * 4 * LM_MAX * sizeof *cf);
    rr = sq_malloc((size_t)(nf ? nf : 1) * 4 * LM_MAX * sizeof *rr);
    if (!out->sens[i] || !part_of || !xy || !tmp || !w2 || !lmv || !rhs || !kb || !mb || !pc || !lv || !mws ||
        !hm || !t_st || !cf || !rr) {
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
    if (cs) { /* each part's loss factor (a modulus factor moves K_P (1 + i eta_P)); K_eta for the basis' change */
        if (!out->keta) { rc = sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "sensitivities: no K_eta"); goto done; }
        if (!(kx = sq_malloc((size_t)(nf ? nf : 1) * sizeof *kx))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (j = 0; j < np; j++) {
            eta_p[j] = part_eta(m, part_of, j);
            if (eta_p[j] < 0)
                sq_warn(&out->warn, SQ_WARN_CHECK, "sensitivities",
                        "part %s has materials of different loss factors: its modulus' slope leaves out the damping's "
                        "own change", out->energy_part[j]);
        }
    }
    for (b = 0; b < nu; b += SBATCH) {
        int nb = nu - b < SBATCH ? nu - b : SBATCH, ns = NSIDE * nb, sd, l, nvec, npair;
        double complex *FX = xy + (size_t)(2 * SBATCH) * nF, *FY = FX + nF;
        for (v = 0; v < nb; v++) { /* the shapes; the friction's forces A_f X, A_f^T Y onto the free DOFs */
            const fe_cea_mode *md = &out->cmodes[i][sel[b + v]];
            const double complex *qx = q + (size_t)(b + v) * nm, *qy = ql + (size_t)(b + v) * nm;
            double complex lam = md->real_per_s + I * 2 * SQ_PI * md->freq_hz;
            double complex *X = xy + (size_t)(2 * v) * nF, *Y = X + nF;
            int a = 0, c;
            double complex *xyv[2];
            xyv[0] = X, xyv[1] = Y;
            for (j = 0; j < nm; j++) {
                cf[j] = creal(qx[j]), cf[nm + j] = cimag(qx[j]);
                cf[2 * nm + j] = creal(qy[j]), cf[3 * nm + j] = cimag(qy[j]);
            }
            shapes_c(map, &out->modes, 2, cf, rr, tmp, xyv);
            memset(FX, 0, 2 * (size_t)nF * sizeof *FX);
            for (c = 0; c < out->cs.np && a < na; c++) {
                const fe_contact_pair *p;
                double complex rX[3], rY[3], cq;
                if (!out->contact.active[c]) continue;
                p = &act[a++];
                rel_c(p, X, rX);
                rel_c(p, Y, rY);
                cq = lam * p->dmu_dv * p->N0;
                pair_force(p, p->t, mu * p->kn * dot_c(p->n, rX) + cq * dot_c(p->t, rX), FX);
                pair_force(p, p->n, mu * p->kn * dot_c(p->t, rY), FY);
                pair_force(p, p->t, cq * dot_c(p->t, rY), FY);
            }
            for (c = 0; c < NSIDE; c++) {
                double *re = rhs + (size_t)(2 * (NSIDE * v + c)) * nf;
                restrict_c(map, c ? FY : FX, re, re + nf);
                if (cs) { /* + i K_eta X (i K_eta Y): rr holds X's and Y's real and imaginary parts (free DOFs) */
                    const double *sr = rr + (size_t)(2 * c) * nf, *si = sr + nf;
                    fe_int d2;
                    fe_csc_symv(out->keta, si, kx);
                    for (d2 = 0; d2 < nf; d2++) re[d2] -= kx[d2];
                    fe_csc_symv(out->keta, sr, kx);
                    for (d2 = 0; d2 < nf; d2++) re[nf + d2] += kx[d2];
                }
                wt[NSIDE * v + c] = c ? qx : qy; /* F_X's shifted solutions weigh with y, F_Y's with x */
            }
        }
        rc = lanczos_batch(out, ns, wt, rhs, lv, lmv, hm, mws, msz, beta0, w2, pc, &worst, err);
        if (rc != SQ_OK) goto done;
        /* the vectors: X, Y of each mode, then per side and Ritz pair u_l, X_l, X'_l (full DOFs) */
        for (nvec = 2 * nb, sd = 0; sd < ns; sd++) nvec += 3 * msz[sd];
        if (nvec - 2 * nb > nvmax) {
            double complex *r2 = sq_realloc(ritz, (size_t)(nvec - 2 * nb) * (size_t)nF * sizeof *r2);
            if (!r2) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
            ritz = r2;
            nvmax = nvec - 2 * nb;
        }
        for (v = 0; v < 2 * nb; v++) bvec[v] = xy + (size_t)v * nF;
        for (nvec = 2 * nb, npair = 0, v = 0; v < nb; v++) {
            pstart[v] = npair;
            bpx[npair] = 2 * v, bpy[npair] = 2 * v + 1, bkind[npair++] = 2; /* (X, Y): both forms */
            for (sd = NSIDE * v; sd < NSIDE * (v + 1); sd++) {
                double z[LM_MAX * LM_MAX], zt[LM_MAX * LM_MAX], th[LM_MAX];
                const double *vb = lv + (size_t)sd * LM_MAX * 2 * nf;
                int ms = msz[sd], r;
                if (ms == 0) continue;
                if ((rc = ritz_pairs(ms, hm + (size_t)sd * LM_MAX * LM_MAX, z, th, err)) != SQ_OK) goto done;
                /* u_l = V z_l (real and imaginary parts: V's columns at stride 2 nf; z row-major) */
                for (r = 0; r < ms; r++)
                    for (l = 0; l < ms; l++) zt[l * ms + r] = z[r * ms + l];
                sq_gemm(0, (int)nf, ms, ms, 1, vb, 2 * (int)nf, zt, ms, 0, rr, (int)nf);
                sq_gemm(0, (int)nf, ms, ms, 1, vb + nf, 2 * (int)nf, zt, ms, 0, rr + (size_t)ms * nf, (int)nf);
                for (l = 0; l < ms; l++) {
                    double complex *U = ritz + (size_t)(nvec - 2 * nb + 3 * l) * nF;
                    const double *ur = rr + (size_t)l * nf, *ui = rr + (size_t)(ms + l) * nf;
                    fe_int d;
                    for (d = 0; d < nf; d++) tmp[d] = ur[d] + I * ui[d];
                    expand_c(map, tmp, U);
                }
                /* X_l, X'_l: the weights w_i c_l(w_i^2) and w_i w_i^2 c_l(w_i^2), one product */
                for (l = 0; l < ms; l++) {
                    double *c0 = cf + (size_t)(4 * l) * nm;
                    for (j = 0; j < nm; j++) {
                        double dd = 1 - (w2[j] - out->sens_sigma) * th[l];
                        double cl = beta0[sd] * z[l] / (dd > 1e-12 ? dd : 1e-12);
                        c0[j] = cl * creal(wt[sd][j]), c0[nm + j] = cl * cimag(wt[sd][j]);
                        c0[2 * nm + j] = w2[j] * c0[j], c0[3 * nm + j] = w2[j] * c0[nm + j];
                    }
                    uv[2 * l] = ritz + (size_t)(nvec - 2 * nb + 3 * l + 1) * nF;
                    uv[2 * l + 1] = uv[2 * l] + nF;
                }
                shapes_c(map, &out->modes, 2 * ms, cf, rr, tmp, uv);
                for (l = 0; l < ms; l++, nvec += 3) {
                    for (r = 0; r < 3; r++) bvec[nvec + r] = ritz + (size_t)(nvec - 2 * nb + r) * nF;
                    bpx[npair] = nvec + 1, bpy[npair] = nvec, bkind[npair++] = 0; /* (X_l, u_l): dK */
                    bpx[npair] = nvec + 2, bpy[npair] = nvec, bkind[npair++] = 1; /* (X'_l, u_l): dM */
                }
            }
        }
        pstart[nb] = npair;
        if (npart > 0 &&
            (rc = fe_part_bilinear(m, part_of, npart, nvec, bvec, npair, bpx, bpy, bkind, kb, mb, err)) != SQ_OK)
            goto done;
        for (v = 0; v < nb; v++) {
            const fe_cea_mode *md = &out->cmodes[i][sel[b + v]];
            const double complex *X = bvec[2 * v], *Y = bvec[2 * v + 1];
            double complex lam = md->real_per_s + I * 2 * SQ_PI * md->freq_hz, dn = den[b + v];
            double complex t_mu = 0, t_pen[NPAIR_MAX], t_penf = 0, t_stf[FE_MAX_SENS], t_c[FE_MAX_SENS];
            fe_cea_sens *sv = &out->sens[i][b + v];
            int a = 0, c, first, jn, p0 = pstart[v], n_p = pstart[v + 1] - p0;
            const int *px = bpx + p0, *py = bpy + p0, *pm = bkind + p0;
            const double complex *kv = kb + (size_t)p0 * npart, *mv = mb + (size_t)p0 * npart;
            memset(t_st, 0, FE_MAX_SENS * sizeof *t_st);
            for (pr = 0; pr < n_p; pr++) t_pen[pr] = 0;
            for (j = 0; j < out->nsparam; j++) t_stf[j] = t_c[j] = 0;
            for (c = 0; c < out->cs.np && a < na; c++) { /* the pads' pairs: act holds the active ones in order */
                const fe_contact_pair *p;
                double complex rX[3], rY[3], aX, aY, bb[NPAIR_MAX];
                if (!out->contact.active[c]) continue;
                p = &act[a++];
                rel_c(p, X, rX);
                rel_c(p, Y, rY);
                aX = dot_c(p->t, rX);
                aY = dot_c(p->t, rY);
                for (pr = 0; pr < n_p; pr++) { /* the normal spring's forms (the stiffness pairs) */
                    double complex rU[3], rV[3];
                    bb[pr] = 0;
                    if (pm[pr] == 1) continue;
                    rel_c(p, bvec[px[pr]], rU);
                    rel_c(p, bvec[py[pr]], rV);
                    bb[pr] = dot_c(p->n, rU) * dot_c(p->n, rV);
                    t_pen[pr] += p->kn * bb[pr];
                }
                t_mu += p->kn * aY * dot_c(p->n, rX);
                t_penf += p->kn * mu * aY * dot_c(p->n, rX);
                for (j = 0; out->sens_dkn && j < out->nsparam; j++) {
                    double dk = out->sens_dkn[(size_t)j * out->cs.np + c], dN = out->sens_dN0[(size_t)j * out->cs.np + c];
                    if (!out->sparam[j].statics) continue;
                    for (pr = 0; pr < n_p; pr++) t_st[j][pr] += dk * bb[pr];
                    t_stf[j] += dk * mu * aY * dot_c(p->n, rX);
                    t_c[j] += p->dmu_dv * dN * aY * aX;
                }
            }
            sv->cmode = sel[b + v];
            for (j = 0; j < out->nsparam; j++) {
                const fe_cea_sparam *p = &out->sparam[j];
                /* the symmetric system's change as forms on the pairs (dK on the stiffness pairs, dM on
                 * the mass pairs; pair 0 both), the friction's dKf, dCf on (X, Y) */
                double complex dK[NPAIR_MAX], dM[NPAIR_MAX], dKf = 0, dCf = 0, dKs = 0, num, dl;
                int part, epart = -1;
                for (pr = 0; pr < n_p; pr++) dK[pr] = dM[pr] = 0;
                if (!strcmp(p->name, "mu")) {
                    dKf = t_mu;
                } else if (!strcmp(p->name, "pad interface")) {
                    for (pr = 0; pr < n_p; pr++) dK[pr] = t_pen[pr];
                    dKf = t_penf;
                } else if (!strncmp(p->name, "joint ", 6)) {
                    for (jn = 0, first = out->cs.np; jn < out->njcs; first += out->jcs[jn].np, jn++)
                        if (!strcmp(p->name + 6, s->joints[out->jcs_joint[jn]].name))
                            for (pr = 0; pr < n_p; pr++)
                                if (pm[pr] != 1) dK[pr] = joint_form(out, jn, first, bvec[px[pr]], bvec[py[pr]]);
                } else if (!strcmp(p->name, "bearing")) {
                    for (pr = 0; pr < n_p; pr++) dK[pr] = kv[pr * npart + bearing];
                } else if (!strncmp(p->name, "E ", 2) || !strncmp(p->name, "density ", 8)) {
                    int is_e = p->name[0] == 'E';
                    const char *pn = p->name + (is_e ? 2 : 8);
                    for (part = 0; part < np; part++)
                        if (!strcmp(pn, out->energy_part[part])) break;
                    for (pr = 0; part < np && pr < n_p; pr++) {
                        if (is_e) dK[pr] = kv[pr * npart + part];
                        else dM[pr] = mv[pr * npart + part];
                    }
                    if (is_e && part < np) epart = part;
                }
                if (p->statics) {
                    for (pr = 0; pr < n_p; pr++) dK[pr] += t_st[j][pr];
                    dKf += t_stf[j];
                    dCf += t_c[j];
                }
                /* y^T dA x on the held basis, then minus the basis' change: its part outside the
                 * span met by the friction's coupling */
                if (cs && epart >= 0 && eta_p[epart] > 0) dKs = I * eta_p[epart] * dK[0]; /* i eta_P K_P */
                num = lam * lam * dM[0] + lam * (alpha * dM[0] + beta * dK[0] + dCf) + dK[0] + dKs + dKf;
                for (pr = 1; pr < n_p; pr++) num -= pm[pr] == 1 ? -dM[pr] : dK[pr];
                dl = dn != 0 ? -num / dn : 0;
                sv->d_real[j] = creal(dl);
                sv->d_freq[j] = cimag(dl) / (2 * SQ_PI);
            }
        }
    }
    if (worst > 0)
        sq_warn(&out->warn, SQ_WARN_CHECK, "sensitivities",
                "mu %g: the basis' change took all %d Lanczos steps and stopped at a residual %.2g of its size "
                "(the aim: %.0e); the slopes of the stiffness and mass parameters may be off by about that share",
                mu, LM_MAX, worst, LTOL);
    out->nsens[i] = nu;
done:
    sq_free(part_of);
    sq_free(xy);
    sq_free(ritz);
    sq_free(tmp);
    sq_free(w2);
    sq_free(lmv);
    sq_free(rhs);
    sq_free(pc);
    sq_free(lv);
    sq_free(mws);
    sq_free(hm);
    sq_free(kb);
    sq_free(mb);
    sq_free(t_st);
    sq_free(cf);
    sq_free(rr);
    sq_free(kx);
    return rc;
}
