/* contact.c: the penalty active-set solution of node-to-surface contact with small sliding and
 * Coulomb friction (fixed-point iterations on one factorisation, Anderson-accelerated), and the
 * linearised pairs' products; contact_sets.c builds the sets, contact_law.c the interface law. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void fe_contact_result_free(fe_contact_result *r)
{
    if (!r) return;
    sq_free(r->u);
    sq_free(r->force);
    sq_free(r->pressure);
    sq_free(r->active);
    sq_free(r->kn);
    sq_free(r->traction);
    sq_free(r->stick);
    fe_system_free(&r->sys);
    memset(r, 0, sizeof *r);
}

/* relative displacement of pair i under u: u_s - sum w u_m */
static void rel_disp(const fe_contact_pair *p, const double *u, double *r)
{
    int d, j;
    for (d = 0; d < 3; d++) {
        double um = 0;
        for (j = 0; j < p->nm; j++) um += p->w[j] * u[6 * p->master[j] + d];
        r[d] = u[6 * p->slave + d] - um;
    }
}

/* gap of pair i under u: g0 + n . (u_s - sum w u_m) */
static double gap(const fe_contact_set *cs, int i, const double *u)
{
    double r[3];
    rel_disp(&cs->pairs[i], u, r);
    return cs->g0[i] + sq_v3_dot(cs->pairs[i].n, r);
}

/* One pair of one set, with its place in the result arrays. */
typedef struct pair_ref {
    const fe_contact_set *s;
    int i;
} pair_ref;

/* A unit vector perpendicular to n. */
static void any_tangent(const double *n, double *t)
{
    double a[3] = {1, 0, 0}, len;
    int d;
    if (fabs(n[0]) > 0.6) { a[0] = 0; a[1] = 1; }
    sq_v3_cross(n, a, t);
    len = sq_v3_norm(t);
    for (d = 0; d < 3; d++) t[d] /= len;
}

/* The iteration matrix at a slipping joint point (secant): its tangential stiffness is the traction
 * over the slip, mu N / |s| = kstick mu N / |T_trial|, at least this fraction of kstick. */
#define FE_CONTACT_SECANT_MIN 0.01

/* The state of every pair at u: forces into fc (full DOFs, added), the tangent pairs into lin
 * (kn, ks, kt, t), traction and stick flags into res; returns the number of joint pairs whose stick
 * state differs from stick_prev (NULL: not counted). With secant, a slipping joint point's kt and
 * ks are its secant stiffness (the iteration matrix's), else the stick stiffness (the system's). */
static int evaluate(const pair_ref *pr, int np, const double *u, const unsigned char *active, double *fc,
                    fe_contact_pair *lin, fe_contact_result *res, unsigned char *stick_prev, double (*fp)[3],
                    int secant)
{
    int k, d, j, flips = 0;
    for (k = 0; k < np; k++) {
        const fe_contact_set *s = pr[k].s;
        const fe_contact_pair *p = &s->pairs[pr[k].i];
        fe_contact_pair *a = &lin[k];
        double r[3], g, N, kt, F[3];
        *a = *p;
        a->kt = a->ks = 0;
        res->traction[k][0] = res->traction[k][1] = res->traction[k][2] = 0;
        res->stick[k] = 0;
        if (fp) fp[k][0] = fp[k][1] = fp[k][2] = 0;
        if (!active[k]) {
            a->kn = 0;
            continue;
        }
        rel_disp(p, u, r);
        g = s->g0[pr[k].i] + sq_v3_dot(p->n, r);
        if (s->law && s->law->n > 0) {
            double A = s->area[pr[k].i];
            N = A * fe_contact_law_eval(s->law, -g, &kt);
            kt *= A;
        } else {
            N = -p->kn * g;
            kt = p->kn;
        }
        a->kn = kt;
        for (d = 0; d < 3; d++) F[d] = N * p->n[d];
        if (s->joint) { /* Coulomb: return map of the trial traction -kstick s_t */
            double st[3], T[3], Tn, kst = s->kstick * s->area[pr[k].i], sn = sq_v3_dot(p->n, r);
            for (d = 0; d < 3; d++) {
                st[d] = r[d] - sn * p->n[d];
                T[d] = -kst * st[d];
            }
            Tn = sq_v3_norm(T);
            /* the system keeps the stick stiffness at slipping points; the iteration matrix their
             * secant, floored at FE_CONTACT_SECANT_MIN kstick (a part held by friction alone is
             * never singular on the way). With the stick stiffness there (the initial-stiffness
             * method) the error along every slipping point's slip decays by k_part / (k_part +
             * kstick) an iteration: with the medium corner's fingers all slipping, its first static
             * solve took 383 iterations (Anderson-accelerated, a factor per active set); with the
             * secant and the factor policy below 65 (10 factorisations against 6). */
            any_tangent(p->n, a->t);
            a->ks = a->kt = kst;
            if (kst > 0 && Tn <= s->joint_mu * fmax(N, 0)) { /* sticks */
                res->stick[k] = 1;
            } else if (kst > 0 && Tn > 0) { /* slips along -T: |T| = mu N */
                double sc = s->joint_mu * fmax(N, 0) / Tn;
                for (d = 0; d < 3; d++) T[d] *= sc;
                if (secant) a->ks = a->kt = kst * fmax(sc, FE_CONTACT_SECANT_MIN);
            } else {
                T[0] = T[1] = T[2] = 0;
                any_tangent(p->n, a->t);
            }
            for (d = 0; d < 3; d++) {
                F[d] += T[d];
                res->traction[k][d] = T[d];
            }
            if (stick_prev && stick_prev[k] != res->stick[k]) flips++;
        } else if (s->mu > 0) { /* the pads: steady sliding, the disc drags the pad along t */
            for (d = 0; d < 3; d++) F[d] += s->mu * fmax(N, 0) * p->t[d];
        }
        for (d = 0; d < 3; d++) {
            fc[6 * p->slave + d] += F[d];
            for (j = 0; j < p->nm; j++) fc[6 * p->master[j] + d] -= p->w[j] * F[d];
            if (fp) fp[k][d] = F[d];
        }
    }
    return flips;
}

/* Anderson acceleration (type II, Walker & Ni 2011) of the fixed point q <- q + f(q), f the
 * solve's correction: with the last m differences dX, dF of iterates and corrections,
 *   gamma = argmin |f - dF gamma|,  q <- q + f - (dX + dF) gamma.
 * The columns are a ring (*k the next slot, *n how many are filled); x0, f0 keep the previous
 * iterate and correction. The small normal equations are solved with a relative ridge of 1e-12;
 * if they fail the history restarts and the plain step is taken. 16 columns: the medium corner's
 * right_480_measured takes 511 + 93 iterations for its first two static solves with 8, 360 + 62
 * with 16, more with 24 (and updating the active set before the tolerance costs more
 * factorisations than it spares iterations: 13 instead of 6). */
#define AA_M 16
/* G (AA_M x AA_M) keeps the Gram matrix dF^T dF of the filled columns from call to call: a step
 * adds one column and one row of dot products to it, not the whole matrix (16 columns: 32 dot
 * products a step instead of 152). */
static void anderson_step(fe_int n, double *q, const double *f, double *dX, double *dF, double *x0,
                          double *f0, double *G, int m, int *nh, int *kh)
{
    double A[AA_M * AA_M], b[AA_M], tr = 0;
    fe_int i;
    int a, c, h;
    if (*kh >= 0) { /* a previous step of the same iteration matrix: store the differences */
        const int slot = *kh;
        double *dx = dX + (size_t)slot * (size_t)n, *df = dF + (size_t)slot * (size_t)n;
        for (i = 0; i < n; i++) {
            dx[i] = q[i] - x0[i];
            df[i] = f[i] - f0[i];
        }
        *kh = (*kh + 1) % m;
        if (*nh < m) (*nh)++;
        for (c = 0; c < *nh; c++) { /* the new column's row of the Gram matrix */
            const double *fc = dF + (size_t)c * (size_t)n;
            double t = 0;
            for (i = 0; i < n; i++) t += df[i] * fc[i];
            G[slot * m + c] = G[c * m + slot] = t;
        }
    } else {
        *kh = 0;
        *nh = 0;
    }
    memcpy(x0, q, (size_t)n * sizeof *x0);
    memcpy(f0, f, (size_t)n * sizeof *f0);
    h = *nh;
    if (h > 0) {
        for (a = 0; a < h; a++) {
            const double *fa = dF + (size_t)a * (size_t)n;
            double sb = 0;
            for (i = 0; i < n; i++) sb += fa[i] * f[i];
            b[a] = sb;
            for (c = 0; c < h; c++) A[a * h + c] = G[a * m + c];
            tr += A[a * h + a];
        }
        for (a = 0; a < h; a++) A[a * h + a] += 1e-12 * tr;
        if (tr > 0 && sq_dense_solve(h, 1, A, b, NULL) == SQ_OK) {
            double step = 0, plain = 0;
            int ok = 1;
            for (a = 0; a < h; a++) ok = ok && isfinite(b[a]);
            for (i = 0; ok && i < n; i++) { /* the accelerated step, unless it runs off (1e6 x the plain one) */
                double sq = f[i];
                for (a = 0; a < h; a++) sq -= (dX[(size_t)a * (size_t)n + i] + dF[(size_t)a * (size_t)n + i]) * b[a];
                q[i] = x0[i] + sq;
                step = fmax(step, fabs(sq));
                plain = fmax(plain, fabs(f[i]));
            }
            if (ok && isfinite(step) && step <= 1e6 * plain) return;
        }
        *nh = 0; /* singular: restart from the plain step */
    }
    for (i = 0; i < n; i++) q[i] = x0[i] + f[i];
}

/* The factor is kept while it fits all but a few points: at most FE_CONTACT_MISFIT whose
 * active state or normal tangent (20 %) differ from the factor's, and as many whose tangential
 * stiffness differs by more than FE_CONTACT_KT_RATIO; Anderson's history absorbs so low-rank a
 * misfit in a few iterations (a factorisation of the medium corner costs 1.7 s, some 25
 * iterations). A misfit that lasts FE_CONTACT_MISFIT_ITS iterations is factored anyway. */
#define FE_CONTACT_MISFIT 4
#define FE_CONTACT_KT_RATIO 10.0
#define FE_CONTACT_MISFIT_ITS 30
/* The active set is updated once the iteration has settled to this fraction of |u| (and again
 * at 1e-10, where it must hold): a set found early spares the iterations that took each set to
 * 1e-10 (the medium corner: 6 sets at 26-113 iterations each). */
#define FE_CONTACT_LOOSE 1e-3

int fe_contact_solve(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *cs,
                     const double *f_ext, int with_mass, fe_contact_result *res,
                     const sq_progress *prog, sq_error *err)
{
    return fe_contact_solve_sets(m, map, cs, 1, f_ext, with_mass, res, prog, err);
}

int fe_contact_solve_sets(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets,
                          int nsets, const double *f_ext, int with_mass, fe_contact_result *res,
                          const sq_progress *prog, sq_error *err)
{
    return fe_contact_solve_from(m, map, sets, nsets, f_ext, with_mass, NULL, NULL, res, prog, err);
}

void fe_contact_reuse_free(fe_contact_reuse *r)
{
    if (!r) return;
    fe_csc_free(&r->K0);
    fe_chol_free(&r->F);
    sq_free(r->kfac);
    sq_free(r->active);
    memset(r, 0, sizeof *r);
}

int fe_contact_solve_from(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets,
                          int nsets, const double *f_ext, int with_mass, const fe_contact_result *start,
                          fe_contact_reuse *reuse, fe_contact_result *res, const sq_progress *prog, sq_error *err)
{
    return fe_contact_solve_planned(m, map, sets, nsets, f_ext, with_mass, start, reuse, NULL, NULL, res, prog, err);
}

int fe_contact_solve_planned(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets, int nsets,
                             const double *f_ext, int with_mass, const fe_contact_result *start,
                             fe_contact_reuse *reuse, fe_chol **plan, const fe_system *given, fe_contact_result *res,
                             const sq_progress *prog, sq_error *err)
{
    fe_chol *own_plan = NULL;
    fe_csc *P = NULL; /* K0's pattern widened by every pair: the iteration matrices' */
    fe_system base;
    pair_ref *pr = NULL;
    fe_contact_pair *lin = NULL, *act = NULL;
    fe_int (*links)[2] = NULL;
    double *fc = NULL, *r = NULL, *q = NULL, *Kq = NULL, *kfac = NULL;
    double *aa_dx = NULL, *aa_df = NULL, *aa_x0 = NULL, *aa_f0 = NULL, aa_g[AA_M * AA_M];
    int aa_n = 0, aa_k = -1;
    double (*fpair)[3] = NULL, (*fprev)[3] = NULL;
    unsigned char *stick_fac = NULL;
    fe_chol *F = NULL;
    fe_csc *KT = NULL;
    fe_int k, failed = -1;
    int rc, np = 0, i, it, changes = 0, state_changed = 1, na = 0, borrowed = 0, use = 0, tight = 0, it_fac = 0;
    const fe_csc *K0;
    unsigned char *fac_active = NULL;
    memset(res, 0, sizeof *res);
    memset(&base, 0, sizeof base);
    for (i = 0; i < nsets; i++) np += sets[i].np;
    pr = sq_malloc((size_t)(np ? np : 1) * sizeof *pr);
    links = sq_malloc((size_t)(np + FE_MAX_GROUNDED) * sizeof *links);
    if (!pr || !links) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (i = 0, k = 0; i < nsets; i++) {
        int j;
        for (j = 0; j < sets[i].np; j++, k++) {
            pr[k].s = &sets[i];
            pr[k].i = j;
            links[k][0] = sets[i].pairs[j].slave;
            links[k][1] = sets[i].pairs[j].master[0];
        }
    }
    if (reuse && with_mass) reuse = NULL; /* the modes' solve assembles M: nothing to spare */
    use = reuse && reuse->K0 && reuse->np == np && reuse->nfree == map->nfree;
    { /* the nodes the stiffness holds by springs to the ground count as supports */
        const fe_int *gr = use ? reuse->grounded : given ? given->grounded : NULL;
        int ng = use ? reuse->ngrounded : given ? given->ngrounded : 0;
        for (i = 0; i < ng; i++) {
            links[np + i][0] = gr[i];
            links[np + i][1] = -1;
        }
        if ((rc = fe_check_held_links(m, map, (const fe_int(*)[2])links, np + ng, err)) != SQ_OK) goto done;
    }
    if (use) { /* the stiffness of the last solve, this load */
        if (!(base.f = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *base.f))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        if ((rc = fe_reduced_load(m, map, f_ext, base.f, err)) != SQ_OK) goto done;
        K0 = reuse->K0;
    } else if (given && given->K && given->K->n == map->nfree && (!with_mass || given->M)) { /* assembled already */
        if (reuse) fe_contact_reuse_free(reuse);
        if (!(base.f = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *base.f))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        if ((rc = fe_reduced_load(m, map, f_ext, base.f, err)) != SQ_OK) goto done;
        if (with_mass && !(base.M = fe_csc_copy(given->M))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        base.mass_total = given->mass_total;
        K0 = given->K;
    } else {
        if (reuse) fe_contact_reuse_free(reuse);
        if ((rc = fe_assemble(m, map, with_mass, f_ext, &base, prog, err)) != SQ_OK) goto done;
        K0 = base.K;
    }
    res->np = np;
    res->u = sq_calloc((size_t)map->nfull, sizeof *res->u);
    res->force = sq_calloc((size_t)(np ? np : 1), sizeof *res->force);
    res->pressure = sq_calloc((size_t)(np ? np : 1), sizeof *res->pressure);
    res->active = sq_malloc((size_t)(np ? np : 1));
    res->kn = sq_calloc((size_t)(np ? np : 1), sizeof *res->kn);
    res->traction = sq_calloc((size_t)(np ? np : 1), sizeof *res->traction);
    res->stick = sq_calloc((size_t)(np ? np : 1), 1);
    lin = sq_malloc((size_t)(np ? np : 1) * sizeof *lin);
    act = sq_malloc((size_t)(np ? np : 1) * sizeof *act);
    kfac = sq_calloc((size_t)(np ? np : 1), 2 * sizeof *kfac);
    stick_fac = sq_calloc((size_t)(np ? np : 1), 1);
    fac_active = sq_calloc((size_t)(np ? np : 1), 1);
    fc = sq_malloc((size_t)map->nfull * sizeof *fc);
    r = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *r);
    q = sq_calloc((size_t)(map->nfree ? map->nfree : 1), sizeof *q);
    Kq = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *Kq);
    aa_dx = sq_malloc((size_t)AA_M * (size_t)(map->nfree ? map->nfree : 1) * sizeof *aa_dx);
    aa_df = sq_malloc((size_t)AA_M * (size_t)(map->nfree ? map->nfree : 1) * sizeof *aa_df);
    aa_x0 = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *aa_x0);
    aa_f0 = sq_malloc((size_t)(map->nfree ? map->nfree : 1) * sizeof *aa_f0);
    fpair = sq_calloc((size_t)(np ? np : 1), sizeof *fpair);
    fprev = sq_calloc((size_t)(np ? np : 1), sizeof *fprev);
    if (!fpair || !fprev || !aa_dx || !aa_df || !aa_x0 || !aa_f0 || !res->u || !res->force || !res->pressure || !res->active || !res->kn || !res->traction || !res->stick ||
        !lin || !act || !kfac || !stick_fac || !fac_active || !fc || !r || !q || !Kq) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if (start && start->np == np && start->u && start->active) { /* a nearby state: its set and u */
        memcpy(res->active, start->active, (size_t)np);
        for (k = 0; k < map->nfull; k++)
            if (map->free_of[k] >= 0) q[map->free_of[k]] = start->u[k];
    } else {
        for (k = 0; k < np; k++) res->active[k] = 1; /* start closed: pads pressed on the disc */
    }
    fe_expand(map, q, res->u);
    if (use && reuse->F) { /* its factor, while it fits (the mismatch count below) */
        F = reuse->F;
        borrowed = 1;
        memcpy(kfac, reuse->kfac, 2 * (size_t)np * sizeof *kfac);
        memcpy(fac_active, reuse->active, (size_t)np);
    }
    for (it = 1; it <= 2000; it++) {
        double du = 0, un = 0, tol;
        int refactor = !F, flips, hard = 0, soft = 0;
        memset(fc, 0, (size_t)map->nfull * sizeof *fc);
        flips = evaluate(pr, np, res->u, res->active, fc, lin, res, stick_fac, fpair, 1);
        memcpy(stick_fac, res->stick, (size_t)np);
        for (k = 0; k < np && !refactor; k++) { /* the points the factor no longer fits */
            double k0 = kfac[2 * k], k1 = kfac[2 * k + 1], kt = lin[k].kt + lin[k].ks;
            if (res->active[k] != fac_active[k] || fabs(lin[k].kn - k0) > 0.2 * fabs(k0) || (k1 == 0) != (kt == 0)) {
                if (++hard > FE_CONTACT_MISFIT) refactor = 1;
            } else if (k1 > 0 && fmax(kt / k1, k1 / kt) > FE_CONTACT_KT_RATIO) {
                if (++soft > FE_CONTACT_MISFIT) refactor = 1;
            }
        }
        if ((hard || soft) && it - it_fac >= FE_CONTACT_MISFIT_ITS) refactor = 1; /* the misfit stalls it */
        if (refactor) {
            if (borrowed) F = NULL; /* the reused factor is not this solve's to free */
            borrowed = 0;
            fe_chol_free(&F);
            memcpy(fac_active, res->active, (size_t)np);
            na = 0;
            for (k = 0; k < np; k++) {
                kfac[2 * k] = lin[k].kn;
                kfac[2 * k + 1] = lin[k].kt + lin[k].ks;
                if (res->active[k]) act[na++] = lin[k];
            }
            if (!P) {
                if (!(P = fe_csc_copy(K0))) {
                    rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                    goto done;
                }
                if ((rc = fe_contact_add_pattern(&P, map, lin, np, err)) != SQ_OK) goto done;
                if (!(KT = fe_csc_copy(P))) { /* the iteration matrix, refilled at each factorisation */
                    rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                    goto done;
                }
            }
            if ((rc = fe_contact_fill(KT, P, map, act, na, err)) != SQ_OK) goto done;
            if ((rc = fe_chol_factor_planned(plan ? plan : &own_plan, KT, &F, &failed, err)) != SQ_OK) {
                if (failed >= 0 && err) {
                    char where[200];
                    fe_describe_free(m, map, failed, where, sizeof where);
                    sq_error_clear(err);
                    rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, where, NULL, NULL,
                                      "singular with %d of %d contact points closed: a part is held only "
                                      "by contact that opened or slips", na, np);
                }
                goto done;
            }
            res->factorisations++;
            it_fac = it;
        }
        /* r = f - K q + T^T f_c(u) */
        fe_csc_symv(K0, q, Kq);
        for (k = 0; k < map->nfree; k++) r[k] = base.f[k] - Kq[k];
        fe_restrict_add(map, fc, r);
        if ((rc = fe_chol_solve(F, r, 1, err)) != SQ_OK) goto done;
        /* a new iteration matrix or active set: a fresh history (not at a stick-slip change: the
         * return map is continuous, only its slope jumps; a reset there cost the medium corner
         * 408 iterations against 283 without) */
        if (refactor || state_changed) aa_k = -1;
        for (k = 0; k < map->nfree; k++) du = fmax(du, fabs(r[k]));
        anderson_step(map->nfree, q, r, aa_dx, aa_df, aa_x0, aa_f0, aa_g, AA_M, &aa_n, &aa_k);
        for (k = 0; k < map->nfree; k++) {
            if (!isfinite(q[k])) {
                rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                                  "the contact iteration diverged (a non-finite displacement after %d iterations)", it);
                goto done;
            }
            un = fmax(un, fabs(q[k]));
        }
        fe_expand(map, q, res->u);
        state_changed = 0;
        { /* the contact forces' change since the last iteration, against their sum */
            double dF = 0, Fs = 0;
            int d;
            for (k = 0; k < np; k++)
                for (d = 0; d < 3; d++) {
                    dF = fmax(dF, fabs(fpair[k][d] - fprev[k][d]));
                    Fs += fabs(fpair[k][d]);
                    fprev[k][d] = fpair[k][d];
                }
            if (!flips && it > 1 && dF <= 1e-12 * Fs) du = 0; /* the forces have settled */
        }
        tol = tight ? 1e-10 : FE_CONTACT_LOOSE;
        if (du > tol * un && it < 2000) continue;
        if (du > tol * un) {
            rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                              "the contact equilibrium did not settle in 2000 iterations (last change %.3g of "
                              "%.3g m): friction may make the static state unstable, or stick and slip alternate",
                              du, un);
            goto done;
        }
        { /* converged for this active set: update it */
            int changed = 0;
            for (k = 0; k < np; k++) {
                unsigned char a = gap(pr[k].s, pr[k].i, res->u) < 0;
                if (a != res->active[k]) changed++;
                res->active[k] = a;
            }
            res->iterations = it;
            if (!changed && tight) break;
            if (!changed) { /* the set holds: on to the tolerance */
                tight = 1;
                continue;
            }
            tight = 0;
            state_changed = 1;
            if (++changes == 50) {
                rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                                  "the active set did not settle after 50 changes (last change at %d nodes)", changed);
                goto done;
            }
            sq_progress_report(prog, "contact: active set", (double)changes / 50);
        }
    }
    if (it > 2000) { /* the active set changed on the last iteration */
        rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, "contact", NULL, NULL,
                          "the contact did not settle in 2000 iterations (the active set still changing)");
        goto done;
    }
    /* the final state: forces, pressures, tangents; K + K_n (+ the CEA's lateral stiffness) */
    memset(fc, 0, (size_t)map->nfull * sizeof *fc);
    evaluate(pr, np, res->u, res->active, fc, lin, res, NULL, NULL, 0);
    res->nactive = 0;
    na = 0;
    for (k = 0; k < np; k++) {
        const fe_contact_set *s = pr[k].s;
        double g = gap(s, pr[k].i, res->u), A = s->area[pr[k].i];
        if (!res->active[k]) {
            res->kn[k] = 0;
            continue;
        }
        res->nactive++;
        res->kn[k] = lin[k].kn;
        res->force[k] = s->law && s->law->n > 0 ? A * fe_contact_law_eval(s->law, -g, NULL) : -s->pairs[pr[k].i].kn * g;
        res->pressure[k] = A > 0 ? res->force[k] / A : 0;
        act[na] = lin[k];
        if (!s->joint) act[na].kt = s->pairs[pr[k].i].kt; /* pads: the lateral stiffness of the CEA */
        na++;
    }
    if (!P) { /* no factorisation made here (a reused one held): the pattern for K */
        if (!(P = fe_csc_copy(K0))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        if ((rc = fe_contact_add_pattern(&P, map, lin, np, err)) != SQ_OK) goto done;
    }
    if (!KT && !(KT = fe_csc_copy(P))) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((rc = fe_contact_fill(KT, P, map, act, na, err)) != SQ_OK) goto done;
    res->sys.K = KT; /* K + K_n on the pattern of every pair (zeros where open) */
    KT = NULL;
    res->sys.M = base.M;
    base.M = NULL;
    res->sys.mass_total = base.mass_total;
    if (reuse && !use) { /* for the next solves: the stiffness and the last factor */
        reuse->kfac = sq_malloc(2 * (size_t)(np ? np : 1) * sizeof *reuse->kfac);
        reuse->active = sq_malloc((size_t)(np ? np : 1));
        if (!reuse->kfac || !reuse->active) {
            fe_contact_reuse_free(reuse);
        } else {
            memcpy(reuse->kfac, kfac, 2 * (size_t)np * sizeof *kfac);
            memcpy(reuse->active, fac_active, (size_t)np);
            reuse->K0 = base.K ? base.K : fe_csc_copy(K0); /* K0: the given system's */
            base.K = NULL;
            reuse->F = F;
            F = NULL;
            reuse->np = np;
            reuse->nfree = map->nfree;
            reuse->ngrounded = given ? given->ngrounded : 0;
            if (given) memcpy(reuse->grounded, given->grounded, sizeof reuse->grounded);
        }
    }
    if (res->nactive == 0) {
        double gmin = HUGE_VAL;
        for (k = 0; k < np; k++) gmin = fmin(gmin, gap(pr[k].s, pr[k].i, res->u));
        rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, "contact", NULL, NULL,
                          "the contact never closes: smallest gap %.3g m over %d slave nodes", gmin, np);
        goto done;
    }
    rc = SQ_OK;
done:
    fe_system_free(&base);
    fe_chol_free(&own_plan);
    fe_csc_free(&P);
    if (borrowed) F = NULL;
    fe_chol_free(&F);
    sq_free(fac_active);
    fe_csc_free(&KT);
    sq_free(pr);
    sq_free(links);
    sq_free(lin);
    sq_free(act);
    sq_free(kfac);
    sq_free(stick_fac);
    sq_free(fc);
    sq_free(r);
    sq_free(q);
    sq_free(Kq);
    sq_free(aa_dx);
    sq_free(fpair);
    sq_free(fprev);
    sq_free(aa_df);
    sq_free(aa_x0);
    sq_free(aa_f0);
    if (rc != SQ_OK) fe_contact_result_free(res);
    return rc;
}

/* The pair references of sets (set by set), or NULL (no memory). */
static pair_ref *pair_refs(const fe_contact_set *sets, int nsets, int *np)
{
    pair_ref *pr;
    int i, j, k = 0;
    *np = 0;
    for (i = 0; i < nsets; i++) *np += sets[i].np;
    if (!(pr = sq_malloc((size_t)(*np ? *np : 1) * sizeof *pr))) return NULL;
    for (i = 0; i < nsets; i++)
        for (j = 0; j < sets[i].np; j++, k++) {
            pr[k].s = &sets[i];
            pr[k].i = j;
        }
    return pr;
}

/* y += K_p v for one linearised pair (kn along n, kt across t, ks along t: fe_contact_add_normal's). */
static void pair_apply(const fe_contact_pair *p, const double *v, double *y)
{
    double r[3], F[3], b[3], len;
    int d, j;
    rel_disp(p, v, r);
    for (d = 0; d < 3; d++) F[d] = p->kn * sq_v3_dot(p->n, r) * p->n[d];
    if (p->kt > 0) {
        sq_v3_cross(p->n, p->t, b);
        if ((len = sq_v3_norm(b)) > 0)
            for (d = 0; d < 3; d++) F[d] += p->kt * sq_v3_dot(b, r) / (len * len) * b[d];
    }
    if (p->ks > 0 && sq_v3_norm(p->t) > 0)
        for (d = 0; d < 3; d++) F[d] += p->ks * sq_v3_dot(p->t, r) * p->t[d];
    for (d = 0; d < 3; d++) {
        y[6 * p->slave + d] += F[d];
        for (j = 0; j < p->nm; j++) y[6 * p->master[j] + d] -= p->w[j] * F[d];
    }
}

int fe_contact_tangent_defect(const fe_dofmap *map, const fe_contact_set *sets, int nsets,
                              const fe_contact_result *res, const double *v, double *y, sq_error *err)
{
    fe_contact_result scratch;
    fe_contact_pair *lin = NULL;
    double *up = NULL, *fp = NULL, *fm = NULL, un = 0, vn = 0, eps;
    pair_ref *pr;
    int np, k, rc = SQ_OK;
    fe_int i;
    memset(&scratch, 0, sizeof scratch);
    if (!(pr = pair_refs(sets, nsets, &np)) || np != res->np) {
        sq_free(pr);
        return pr ? sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "contact sets and result differ")
                  : sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    lin = sq_malloc((size_t)(np ? np : 1) * sizeof *lin);
    up = sq_malloc((size_t)map->nfull * sizeof *up);
    fp = sq_calloc((size_t)map->nfull, sizeof *fp);
    fm = sq_calloc((size_t)map->nfull, sizeof *fm);
    scratch.traction = sq_calloc((size_t)(np ? np : 1), sizeof *scratch.traction);
    scratch.stick = sq_calloc((size_t)(np ? np : 1), 1);
    if (!lin || !up || !fp || !fm || !scratch.traction || !scratch.stick) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (i = 0; i < map->nfull; i++) {
        un = fmax(un, fabs(res->u[i]));
        vn = fmax(vn, fabs(v[i]));
    }
    memset(y, 0, (size_t)map->nfull * sizeof *y);
    if (vn == 0) goto done;
    /* the forces' derivative along v by central differences, the state frozen: exact for the linear
     * laws and the return map away from its stick limit, O(eps^2) on a curved law */
    eps = 1e-7 * fmax(un, 1e-9) / vn;
    for (i = 0; i < map->nfull; i++) up[i] = res->u[i] + eps * v[i];
    evaluate(pr, np, up, res->active, fp, lin, &scratch, NULL, NULL, 0);
    for (i = 0; i < map->nfull; i++) up[i] = res->u[i] - eps * v[i];
    evaluate(pr, np, up, res->active, fm, lin, &scratch, NULL, NULL, 0);
    for (i = 0; i < map->nfull; i++) y[i] = -(fp[i] - fm[i]) / (2 * eps);
    /* minus the final system's pairs (K_sys = K0 + theirs; the pads with the CEA's lateral stiffness) */
    evaluate(pr, np, res->u, res->active, fp, lin, &scratch, NULL, NULL, 0);
    memset(fm, 0, (size_t)map->nfull * sizeof *fm);
    for (k = 0; k < np; k++) {
        if (!res->active[k]) continue;
        if (!pr[k].s->joint) lin[k].kt = pr[k].s->pairs[pr[k].i].kt;
        pair_apply(&lin[k], v, fm);
    }
    for (i = 0; i < map->nfull; i++) y[i] -= fm[i];
done:
    sq_free(pr);
    sq_free(lin);
    sq_free(up);
    sq_free(fp);
    sq_free(fm);
    sq_free(scratch.traction);
    sq_free(scratch.stick);
    return rc;
}
int fe_contact_set_forces(const fe_dofmap *map, const fe_contact_set *sets, int nsets, int set,
                          const fe_contact_result *res, double *f, sq_error *err)
{
    fe_contact_result scratch;
    fe_contact_pair *lin = NULL;
    unsigned char *act = NULL;
    pair_ref *pr;
    int np, k, first = 0, rc = SQ_OK;
    memset(&scratch, 0, sizeof scratch);
    if (!(pr = pair_refs(sets, nsets, &np)) || np != res->np || set < 0 || set >= nsets) {
        sq_free(pr);
        return pr ? sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "contact sets and result differ")
                  : sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    lin = sq_malloc((size_t)(np ? np : 1) * sizeof *lin);
    act = sq_malloc((size_t)(np ? np : 1));
    scratch.traction = sq_calloc((size_t)(np ? np : 1), sizeof *scratch.traction);
    scratch.stick = sq_calloc((size_t)(np ? np : 1), 1);
    if (!lin || !act || !scratch.traction || !scratch.stick) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (k = 0; k < set; k++) first += sets[k].np;
    for (k = 0; k < np; k++) act[k] = res->active[k] && k >= first && k < first + sets[set].np;
    memset(f, 0, (size_t)map->nfull * sizeof *f);
    evaluate(pr, np, res->u, act, f, lin, &scratch, NULL, NULL, 0);
done:
    sq_free(pr);
    sq_free(lin);
    sq_free(act);
    sq_free(scratch.traction);
    sq_free(scratch.stick);
    return rc;
}
