/* flex.c: the flexible parts -- elastic displacements of the lower control arm, tie rod, strut
 * and knuckle from their joint wrenches, by beam theory on each part's frame of arms (or the
 * knuckle's condensed stiffness file); hardpoint checks. */
#include "mbd.h"
#include "../bridge/condensed.h"

#include <math.h>
#include <stdio.h>
#include <string.h>


int mbd_check_hardpoints(const mbd_config *cfg, sq_error *err)
{
    const mbd_susp *s = &cfg->susp;
    int i, j;
    char ent[96];
    for (i = 0; i < MBD_NPOINTS; i++)
        for (j = 0; j < i; j++) {
            double d[3];
            sq_v3_sub(s->p[i], s->p[j], d);
            if (sq_v3_norm(d) < 1e-3) {
                snprintf(ent, sizeof ent, "suspension.hardpoints.%s_m", mbd_point_names[i]);
                return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, ent, NULL, NULL,
                                    "coincides with %s (closer than 1 mm)", mbd_point_names[j]);
            }
        }
    for (i = 0; i < MBD_NPOINTS; i++)
        if (s->p[i][1] <= 0) {
            snprintf(ent, sizeof ent, "suspension.hardpoints.%s_m", mbd_point_names[i]);
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, ent, NULL, "y > 0 (left side)",
                                "hardpoints are given for the left corner");
        }
    { /* strut points on one axis, in order clamp < seat < guide < top */
        const double *a = s->p[MBD_P_STRUT_KNUCKLE], *b = s->p[MBD_P_STRUT_TOP];
        double ax[3], L;
        int q[2] = {MBD_P_STRUT_SPRING, MBD_P_STRUT_DAMPING};
        sq_v3_sub(b, a, ax);
        L = sq_v3_norm(ax);
        for (i = 0; i < 2; i++) {
            double d[3], t, off[3];
            sq_v3_sub(s->p[q[i]], a, d);
            t = sq_v3_dot(d, ax) / (L * L);
            for (j = 0; j < 3; j++) off[j] = d[j] - t * ax[j];
            snprintf(ent, sizeof ent, "suspension.hardpoints.%s_m", mbd_point_names[q[i]]);
            if (sq_v3_norm(off) > 0.01 * L)
                return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, ent, NULL, NULL,
                                    "lies %.1f mm off the strut axis strut_knuckle -> strut_top",
                                    1e3 * sq_v3_norm(off));
            if (t <= 0 || t >= 1)
                return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, ent, NULL, NULL,
                                    "is not between strut_knuckle and strut_top on the strut axis");
        }
        {
            double d[3];
            sq_v3_sub(s->p[MBD_P_STRUT_TOP], s->p[MBD_P_STRUT_DAMPING], d);
            if (s->bump_clearance_mm * 1e-3 >= sq_v3_norm(d))
                return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "suspension.strut.travel_mm", NULL, NULL,
                                    "the strut travel (%g mm) exceeds the rod length above the guide "
                                    "(%.0f mm): the strut is longer than its travel allows",
                                    s->bump_clearance_mm, 1e3 * sq_v3_norm(d));
        }
    }
    { /* the tie rod must reach: its inner end must lie inboard of the outer */
        if (s->p[MBD_P_TIEROD_INNER][1] >= s->p[MBD_P_TIEROD_OUTER][1])
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "suspension.hardpoints.tierod_inner_m",
                                NULL, NULL, "lies outboard of tierod_outer: the tie rod cannot reach the knuckle");
    }
    { /* steering lever: the tie rod must not point through the kingpin axis (singular steering) */
        double k[3], r[3], c[3], tr[3], lever;
        sq_v3_sub(s->p[MBD_P_STRUT_TOP], s->p[MBD_P_LCA_OUTER], k);
        sq_v3_sub(s->p[MBD_P_TIEROD_OUTER], s->p[MBD_P_LCA_OUTER], r);
        sq_v3_sub(s->p[MBD_P_TIEROD_OUTER], s->p[MBD_P_TIEROD_INNER], tr);
        sq_v3_cross(k, r, c);
        lever = fabs(sq_v3_dot(c, tr)) / (sq_v3_norm(k) * sq_v3_norm(tr));
        if (lever < 0.02)
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "suspension.hardpoints.tierod_outer_m",
                                NULL, NULL, "the steering lever about the kingpin axis is %.1f mm "
                                "(< 20 mm): the steering joint is singular", 1e3 * lever);
    }
    return SQ_OK;
}

/* Cantilever clamped at A along the straight arm A->B; loads (force f, moment m) at points P;
 * elastic displacement and rotation at point X on the arm (superposition of point loads on a
 * cantilever: Roark's formulas, shear neglected). */
typedef struct arm {
    double A[3], e[3], n1[3], n2[3], L;
    const mbd_beam *b;
} arm;

static void arm_init(arm *a, const double *A, const double *B, const mbd_beam *b)
{
    double t[3] = {0, 0, 1}, n;
    int i;
    memcpy(a->A, A, sizeof a->A);
    sq_v3_sub(B, A, a->e);
    a->L = sq_v3_norm(a->e);
    for (i = 0; i < 3; i++) a->e[i] /= a->L;
    if (fabs(a->e[2]) > 0.9) { t[0] = 1; t[2] = 0; }
    sq_v3_cross(a->e, t, a->n1);
    n = sq_v3_norm(a->n1);
    for (i = 0; i < 3; i++) a->n1[i] /= n;
    sq_v3_cross(a->e, a->n1, a->n2);
    a->b = b;
}

/* adds to u, th the effect at distance x of a load (f, m) acting at world point P on the arm */
static void arm_load(const arm *a, const double *P, const double *f, const double *m, double x,
                     double *u, double *th)
{
    double d[3], s, off[3], mm[3], fl[3], ml[3], ul[3] = {0}, tl[3] = {0};
    double E = a->b->E_GPa * 1e9, G = a->b->G_GPa * 1e9, A = a->b->area_mm2 * 1e-6;
    double EI = a->b->E_GPa * 1e9 * a->b->I_mm4 * 1e-12, GJ = G * a->b->J_mm4 * 1e-12;
    int i, k;
    sq_v3_sub(P, a->A, d);
    s = sq_v3_dot(d, a->e);
    if (s < 0) s = 0;
    if (s > a->L) s = a->L;
    for (i = 0; i < 3; i++) off[i] = d[i] - s * a->e[i];
    sq_v3_cross(off, f, mm); /* the offset of P from the axis adds a moment */
    for (i = 0; i < 3; i++) mm[i] += m[i];
    {
        const double *ax[3] = {a->e, a->n1, a->n2};
        for (k = 0; k < 3; k++) {
            fl[k] = sq_v3_dot(f, ax[k]);
            ml[k] = sq_v3_dot(mm, ax[k]);
        }
    }
    /* axial and torsion */
    ul[0] = fl[0] * fmin(x, s) / (E * A);
    tl[0] = ml[0] * fmin(x, s) / GJ;
    /* transverse forces: v(x) = F x^2 (3s - x) / 6EI (x <= s), F s^2 (3x - s) / 6EI (x > s) */
    for (k = 1; k <= 2; k++) {
        double F = fl[k], v, sl;
        if (x <= s) {
            v = F * x * x * (3 * s - x) / (6 * EI);
            sl = F * x * (2 * s - x) / (2 * EI);
        } else {
            v = F * s * s * (3 * x - s) / (6 * EI);
            sl = F * s * s / (2 * EI);
        }
        ul[k] += v;
        /* a deflection along n1 is a rotation about n2, along n2 about -n1 */
        if (k == 1) tl[2] += sl;
        else tl[1] -= sl;
    }
    /* moments about n1, n2: v = M x^2 / 2EI (x <= s), M s (2x - s) / 2EI */
    for (k = 1; k <= 2; k++) {
        double M = ml[k], v, sl;
        if (x <= s) {
            v = M * x * x / (2 * EI);
            sl = M * x / EI;
        } else {
            v = M * s * (2 * x - s) / (2 * EI);
            sl = M * s / EI;
        }
        tl[k] += sl;
        if (k == 2) ul[1] += v;  /* about n2 moves towards n1 */
        else ul[2] -= v;         /* about n1 moves towards -n2 */
    }
    for (i = 0; i < 3; i++) {
        u[i] += ul[0] * a->e[i] + ul[1] * a->n1[i] + ul[2] * a->n2[i];
        th[i] += tl[0] * a->e[i] + tl[1] * a->n1[i] + tl[2] * a->n2[i];
    }
}

/* Tip compliance (6x6, global) of an arm at its end B: columns = responses to unit loads. */
static void arm_tip_compliance(const arm *a, double *C)
{
    double B[3];
    int j, i;
    for (i = 0; i < 3; i++) B[i] = a->A[i] + a->L * a->e[i];
    for (j = 0; j < 6; j++) {
        double f[3] = {0, 0, 0}, m[3] = {0, 0, 0}, u[3] = {0, 0, 0}, th[3] = {0, 0, 0};
        if (j < 3) f[j] = 1;
        else m[j - 3] = 1;
        arm_load(a, B, f, m, a->L, u, th);
        for (i = 0; i < 3; i++) {
            C[i * 6 + j] = u[i];
            C[(3 + i) * 6 + j] = th[i];
        }
    }
}

/* The LCA's two arms from their bushings to the ball, in parallel: K = C1^-1 + C2^-1 (6x6, global,
 * at the ball). */
static int lca_arms_stiffness(const mbd_susp *s, double (*P)[3], double *K, sq_error *err)
{
    arm a;
    double C[36], I6[36];
    int i, j, rc;
    memset(K, 0, 36 * sizeof *K);
    for (j = 0; j < 2; j++) {
        arm_init(&a, P[j ? MBD_P_LCA_REAR : MBD_P_LCA_FRONT], P[MBD_P_LCA_OUTER], &s->lca);
        arm_tip_compliance(&a, C);
        memset(I6, 0, sizeof I6);
        for (i = 0; i < 6; i++) I6[7 * i] = 1;
        if ((rc = sq_dense_solve(6, 6, C, I6, err)) != SQ_OK) return rc;
        for (i = 0; i < 36; i++) K[i] += I6[i];
    }
    return SQ_OK;
}

void mbd_axle_input_of(const mbd_state *st, double swa_deg, mbd_axle_input *in)
{
    int s, k;
    memset(in, 0, sizeof *in);
    in->steering_wheel_angle_deg = swa_deg;
    for (s = 0; s < 2; s++)
        for (k = 0; k < 3; k++) {
            in->F[s][k] = st->wheel[s].F[k];
            in->M[s][k] = st->wheel[s].M[k];
        }
}

int mbd_axle_equilibrium(const mbd_config *cfg, const mbd_axle_input *in, mbd_axle_result *res,
                         sq_error *err)
{
    mbd_axle *a = NULL;
    int rc = mbd_axle_new(cfg, &a, err);
    if (rc != SQ_OK) return rc;
    rc = mbd_axle_solve(a, in, res, err);
    mbd_axle_free(&a);
    if (rc == SQ_OK) rc = mbd_flex_apply(cfg, res, err);
    return rc;
}

/* The suspension point of each node of a condensed knuckle (map[i]) and the wheel-centre node
 * (*ref); a node that is no point, too many nodes or no wheel centre: SQ_ERR_INPUT naming path. */
static int condensed_points(const br_condensed *c, const char *path, int *map, int *ref, sq_error *err)
{
    int i, j;
    *ref = -1;
    if (c->nref > 16)
        return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, "nodes", NULL, "at most 16", "%d nodes", c->nref);
    for (i = 0; i < c->nref; i++) {
        map[i] = -1;
        for (j = 0; j < MBD_NPOINTS; j++)
            if (!strcmp(c->names[i], mbd_point_names[j])) map[i] = j;
        if (map[i] < 0)
            return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, c->names[i], NULL, "a connection-point name",
                                "node of the condensed knuckle is not a suspension point");
        if (map[i] == MBD_P_WHEEL_CENTRE) *ref = i;
    }
    if (*ref < 0)
        return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, "wheel_centre", NULL, NULL,
                            "the condensed knuckle needs a wheel_centre node (its reference support)");
    return SQ_OK;
}

/* Knuckle compliance from a condensed stiffness: fix the wheel_centre node, invert the rest. */
static int knuckle_from_file(const mbd_config *cfg, mbd_corner_result *o, int side,
                             const double (*W)[6], sq_error *err)
{
    br_condensed c;
    int rc, ref = -1, i, n, map[16];
    double *K = NULL, *X = NULL, Rk[9];
    if ((rc = br_condensed_read(cfg->susp.knuckle_condensed, &c, err)) != SQ_OK) return rc;
    if ((rc = condensed_points(&c, cfg->susp.knuckle_condensed, map, &ref, err)) != SQ_OK) goto done;
    n = 6 * (c.nref - 1);
    sq_rotvec_to_matrix(o->knuckle_rot, Rk); /* the file is in the knuckle's design frame */
    K = sq_malloc((size_t)n * n * sizeof *K);
    X = sq_calloc((size_t)n, sizeof *X);
    if (!K || !X) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    {
        int r = 0, q, a, b;
        for (i = 0; i < c.nref; i++) {
            if (i == ref) continue;
            for (a = 0; a < 6; a++) {
                int cc = 0;
                for (q = 0; q < c.nref; q++) {
                    if (q == ref) continue;
                    for (b = 0; b < 6; b++) K[(r + a) * n + cc + b] = c.K[(6 * i + a) * 6 * c.nref + 6 * q + b];
                    cc += 6;
                }
                /* into the knuckle frame (R^T), then mirrored on the right: the file is the left
                 * knuckle; y flips for forces, x and z for moments */
                {
                    int blk = a < 3 ? 0 : 3, c3 = a % 3;
                    double wl = Rk[c3] * W[map[i]][blk] + Rk[3 + c3] * W[map[i]][blk + 1] + Rk[6 + c3] * W[map[i]][blk + 2];
                    X[r + a] = wl * ((side && (a == 1 || a == 3 || a == 5)) ? -1 : 1);
                }
            }
            r += 6;
        }
        if ((rc = sq_dense_solve(n, 1, K, X, err)) != SQ_OK) goto done;
        r = 0;
        for (i = 0; i < c.nref; i++) {
            if (i == ref) continue;
            {
                double ul[3], tl[3];
                for (a = 0; a < 3; a++) {
                    double sg = (side && a == 1) ? -1 : 1, sr = (side && a != 1) ? -1 : 1;
                    ul[a] = sg * X[r + a];
                    tl[a] = sr * X[r + 3 + a];
                }
                for (a = 0; a < 3; a++) { /* back to the vehicle frame */
                    o->u_el[map[i]][a] = Rk[3 * a] * ul[0] + Rk[3 * a + 1] * ul[1] + Rk[3 * a + 2] * ul[2];
                    o->rot_el[map[i]][a] = Rk[3 * a] * tl[0] + Rk[3 * a + 1] * tl[1] + Rk[3 * a + 2] * tl[2];
                }
            }
            r += 6;
        }
    }
done:
    sq_free(K);
    sq_free(X);
    br_condensed_free(&c);
    return rc;
}

int mbd_flex_apply(const mbd_config *cfg, mbd_axle_result *res, sq_error *err)
{
    const mbd_susp *s = &cfg->susp;
    int side, i, k;
    for (side = 0; side < 2; side++) {
        mbd_corner_result *o = &res->side[side];
        double P[MBD_NPOINTS][3], zero[3] = {0, 0, 0};
        double W[MBD_NPOINTS][6];
        memset(o->u_el, 0, sizeof o->u_el);
        memset(o->rot_el, 0, sizeof o->rot_el);
        memset(W, 0, sizeof W);
        for (i = 0; i < MBD_NPOINTS; i++)
            for (k = 0; k < 3; k++) P[i][k] = o->p0[i][k] + o->u_rigid[i][k];
        /* tie rod: axial stretch of the outer end relative to the rack end */
        {
            arm a;
            arm_init(&a, P[MBD_P_TIEROD_INNER], P[MBD_P_TIEROD_OUTER], &s->tierod);
            arm_load(&a, P[MBD_P_TIEROD_OUTER], o->tierod_force, zero, a.L, o->u_el[MBD_P_TIEROD_OUTER],
                     o->rot_el[MBD_P_TIEROD_OUTER]);
        }
        /* LCA: two arms from the bushings, meeting at the ball joint (no moment there) */
        {
            double K[36], x[6];
            if (lca_arms_stiffness(s, P, K, err) != SQ_OK) return SQ_ERR_NUMERIC;
            for (i = 0; i < 3; i++) {
                x[i] = o->lca_ball_on_lca[i];
                x[3 + i] = 0;
            }
            if (sq_dense_solve(6, 1, K, x, err) != SQ_OK) return SQ_ERR_NUMERIC;
            for (i = 0; i < 3; i++) {
                o->u_el[MBD_P_LCA_OUTER][i] = x[i];
                o->rot_el[MBD_P_LCA_OUTER][i] = x[3 + i];
            }
        }
        /* knuckle: arms from the wheel centre (the hub, its reference support) to each point,
         * loaded by the joint wrenches on the knuckle and the caliper's brake reaction */
        for (k = 0; k < 3; k++) {
            W[MBD_P_LCA_OUTER][k] = o->wrench[MBD_P_LCA_OUTER][k];
            W[MBD_P_TIEROD_OUTER][k] = o->wrench[MBD_P_TIEROD_OUTER][k];
        }
        { /* the strut tube's load on the knuckle, moved to the clamp: piston reaction + spring */
            double r[3], m[3], e[3], fs[3];
            sq_v3_sub(P[MBD_P_STRUT_TOP], P[MBD_P_STRUT_SPRING], e);
            for (k = 0; k < 3; k++) fs[k] = -o->spring_force * e[k] / sq_v3_norm(e);
            for (k = 0; k < 3; k++) W[MBD_P_STRUT_KNUCKLE][k] = o->wrench[MBD_P_STRUT_DAMPING][k] + fs[k];
            sq_v3_sub(P[MBD_P_STRUT_DAMPING], P[MBD_P_STRUT_KNUCKLE], r);
            sq_v3_cross(r, o->wrench[MBD_P_STRUT_DAMPING], m);
            for (k = 0; k < 3; k++) W[MBD_P_STRUT_KNUCKLE][3 + k] = m[k] + o->wrench[MBD_P_STRUT_DAMPING][3 + k];
            sq_v3_sub(P[MBD_P_STRUT_SPRING], P[MBD_P_STRUT_KNUCKLE], r);
            sq_v3_cross(r, fs, m);
            for (k = 0; k < 3; k++) W[MBD_P_STRUT_KNUCKLE][3 + k] += m[k];
        }
        { /* brake torque about the spindle: a force pair on the caliper bolts, My / |r| along y x r */
            double cm[3], r[3], y[3], t[3], n, My = res->brake_My[side];
            for (k = 0; k < 3; k++) cm[k] = 0.5 * (P[MBD_P_CALIPER_UPPER][k] + P[MBD_P_CALIPER_LOWER][k]);
            sq_v3_sub(cm, P[MBD_P_WHEEL_CENTRE], r);
            /* spindle axis: +y turned by the knuckle rotation (small-angle form is enough here) */
            y[0] = -o->knuckle_rot[2];
            y[1] = 1;
            y[2] = o->knuckle_rot[0];
            sq_v3_cross(y, r, t);
            n = sq_v3_norm(r);
            for (k = 0; k < 3; k++) {
                double f = n > 0 ? 0.5 * My / (n * n) * t[k] : 0;
                W[MBD_P_CALIPER_UPPER][k] = f;
                W[MBD_P_CALIPER_LOWER][k] = f;
            }
        }
        memcpy(o->flex_load, W, sizeof W);
        if (s->knuckle_condensed && *s->knuckle_condensed) {
            int rc = knuckle_from_file(cfg, o, side, (const double (*)[6])W, err);
            if (rc != SQ_OK) return rc;
        } else {
            const int pts[5] = {MBD_P_LCA_OUTER, MBD_P_TIEROD_OUTER, MBD_P_STRUT_KNUCKLE,
                                MBD_P_CALIPER_UPPER, MBD_P_CALIPER_LOWER};
            int q;
            for (q = 0; q < 5; q++) {
                arm a;
                arm_init(&a, P[MBD_P_WHEEL_CENTRE], P[pts[q]], &s->knuckle);
                arm_load(&a, P[pts[q]], W[pts[q]], W[pts[q]] + 3, a.L, o->u_el[pts[q]], o->rot_el[pts[q]]);
            }
        }
        /* strut: the tube follows the clamp (rigidly), then bends as a cantilever under the top
         * mount's wrench and the spring */
        {
            arm a;
            double ftop[3], mtop[3];
            int q, pts[3] = {MBD_P_STRUT_SPRING, MBD_P_STRUT_DAMPING, MBD_P_STRUT_TOP};
            for (k = 0; k < 3; k++) {
                ftop[k] = o->wrench[MBD_P_STRUT_TOP][k];
                mtop[k] = o->wrench[MBD_P_STRUT_TOP][3 + k];
            }
            arm_init(&a, P[MBD_P_STRUT_KNUCKLE], P[MBD_P_STRUT_TOP], &s->strut);
            for (q = 0; q < 3; q++) {
                double d[3], x, w[3];
                int p = pts[q];
                sq_v3_sub(P[p], P[MBD_P_STRUT_KNUCKLE], d);
                x = sq_v3_dot(d, a.e);
                sq_v3_cross(o->rot_el[MBD_P_STRUT_KNUCKLE], d, w);
                for (k = 0; k < 3; k++) {
                    o->u_el[p][k] += o->u_el[MBD_P_STRUT_KNUCKLE][k] + w[k];
                    o->rot_el[p][k] += o->rot_el[MBD_P_STRUT_KNUCKLE][k];
                }
                arm_load(&a, P[MBD_P_STRUT_TOP], ftop, mtop, x, o->u_el[p], o->rot_el[p]);
            }
        }
    }
    return SQ_OK;
}

/* ---- the links seen from the knuckle (issue 14) ------------------------------------------ */

/* K (n x n, row-major) with a compliance C in series: K (I + C K)^-1, as (I + K C)^-1 K (the
 * same matrix; K may be singular, a free rotation). */
static int in_series(int n, double *K, const double *C, sq_error *err)
{
    double A[36], B[36];
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double v = i == j;
            for (k = 0; k < n; k++) v += K[i * n + k] * C[k * n + j];
            A[i * n + j] = v;
        }
    memcpy(B, K, (size_t)n * n * sizeof *B);
    if (sq_dense_solve(n, n, A, B, err) != SQ_OK) return SQ_ERR_NUMERIC;
    for (i = 0; i < n; i++) /* symmetric in exact arithmetic: its mean */
        for (j = 0; j < n; j++) K[i * n + j] = 0.5 * (B[i * n + j] + B[j * n + i]);
    return SQ_OK;
}

int mbd_axle_links(const mbd_config *cfg, const mbd_axle_input *in, int side, int flexible, mbd_links *out,
                   sq_error *err)
{
    const mbd_susp *s = &cfg->susp;
    mbd_axle *a = NULL;
    mbd_axle_result *res = NULL;
    const mbd_corner_result *o;
    double P[MBD_NPOINTS][3], KA[9], KC[36], f0A[3], w0C[6];
    int rc, i, k, q;
    memset(out, 0, sizeof *out);
    if (side != 0 && side != 1)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "side", NULL, NULL, "side %d (0 left, 1 right)", side);
    if (!(res = sq_calloc(1, sizeof *res))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if ((rc = mbd_axle_new(cfg, &a, err)) != SQ_OK) goto done;
    if ((rc = mbd_axle_solve(a, in, res, err)) != SQ_OK) goto done;
    if ((rc = mbd_flex_apply(cfg, res, err)) != SQ_OK) goto done;
    if ((rc = mbd_axle_links_rig(a, side, 1e-4, 1e-3, 1e-6, 1e-7, KA, KC, f0A, w0C, &out->rig_steps, err)) != SQ_OK)
        goto done;
    out->side = side;
    out->flexible = flexible;
    { /* the differenced tangents: symmetric but for the preloads' follower terms (3.5e-4 of the
       * strut's largest entry on the default axle); their symmetric parts kept */
        double big = 0, asym = 0;
        for (i = 0; i < 6; i++)
            for (k = 0; k < 6; k++) {
                big = fmax(big, fabs(KC[6 * i + k]));
                asym = fmax(asym, fabs(KC[6 * i + k] - KC[6 * k + i]));
            }
        for (i = 0; i < 3; i++)
            for (k = 0; k < 3; k++) {
                big = fmax(big, fabs(KA[3 * i + k]));
                asym = fmax(asym, fabs(KA[3 * i + k] - KA[3 * k + i]));
            }
        out->asymmetry = big > 0 ? asym / big : 0;
        for (i = 0; i < 6; i++)
            for (k = 0; k < i; k++) KC[6 * i + k] = KC[6 * k + i] = 0.5 * (KC[6 * i + k] + KC[6 * k + i]);
        for (i = 0; i < 3; i++)
            for (k = 0; k < i; k++) KA[3 * i + k] = KA[3 * k + i] = 0.5 * (KA[3 * i + k] + KA[3 * k + i]);
    }
    o = &res->side[side];
    for (i = 0; i < MBD_NPOINTS; i++)
        for (k = 0; k < 3; k++) P[i][k] = o->p0[i][k] + o->u_rigid[i][k];
    memcpy(out->wc, P[MBD_P_WHEEL_CENTRE], sizeof out->wc);
    memcpy(out->knuckle_rot, o->knuckle_rot, sizeof out->knuckle_rot);
    { /* the load in ISO wheel axes turned with the knuckle's heading, as the axle applies it */
        double c = cos(o->toe), sn = sin(o->toe);
        const double *F = in->F[side], *M = in->M[side];
        out->load[0] = c * F[0] - sn * F[1];
        out->load[1] = sn * F[0] + c * F[1];
        out->load[2] = F[2];
        out->load[3] = c * M[0] - sn * M[1];
        out->load[4] = sn * M[0] + c * M[1];
        out->load[5] = M[2];
    }
    {
        static const int pt[MBD_NLINKS] = {MBD_P_LCA_OUTER, MBD_P_TIEROD_OUTER, MBD_P_STRUT_KNUCKLE};
        for (q = 0; q < MBD_NLINKS; q++) {
            mbd_link *l = &out->link[q];
            double u[3], th[3];
            l->point = pt[q];
            l->ndof = q == MBD_LINK_STRUT ? 6 : 3;
            memcpy(l->x, P[pt[q]], sizeof l->x);
            if (flexible) mbd_point_total(o, pt[q], u, th);
            else {
                memcpy(u, o->u_rigid[pt[q]], sizeof u);
                memcpy(th, o->rot_rigid[pt[q]], sizeof th);
            }
            memcpy(l->u0, u, sizeof u);
            if (l->ndof == 6) memcpy(l->u0 + 3, th, sizeof th);
        }
    }
    { /* the links' masses seen at their points: each a uniform bar of its beam's area and density
       * from its body end to the point, pivoting about the body end as the point moves (v(s) = s/L
       * v), so its kinetic energy is (m/3) |v|^2 / 2 in every direction -- the LCA's two arms at
       * the ball, the tie rod from the rack; the strut from the top mount across its axis, while
       * along the axis the damper tube (clamp to rod guide) slides whole with the knuckle */
        double e[3], L, Lt, d[3];
        int j;
        for (j = 0; j < 2; j++) {
            sq_v3_sub(P[MBD_P_LCA_OUTER], P[j ? MBD_P_LCA_REAR : MBD_P_LCA_FRONT], d);
            for (k = 0; k < 3; k++)
                out->link[MBD_LINK_LCA].M[4 * k] += s->lca.density * s->lca.area_mm2 * 1e-6 * sq_v3_norm(d) / 3;
        }
        sq_v3_sub(P[MBD_P_TIEROD_OUTER], P[MBD_P_TIEROD_INNER], d);
        for (k = 0; k < 3; k++)
            out->link[MBD_LINK_TIEROD].M[4 * k] = s->tierod.density * s->tierod.area_mm2 * 1e-6 * sq_v3_norm(d) / 3;
        sq_v3_sub(P[MBD_P_STRUT_TOP], P[MBD_P_STRUT_KNUCKLE], e);
        L = sq_v3_norm(e);
        for (k = 0; k < 3; k++) e[k] /= L;
        sq_v3_sub(P[MBD_P_STRUT_DAMPING], P[MBD_P_STRUT_KNUCKLE], d);
        Lt = sq_v3_norm(d);
        for (i = 0; i < 3; i++)
            for (k = 0; k < 3; k++)
                out->link[MBD_LINK_STRUT].M[3 * i + k] =
                    s->strut.density * s->strut.area_mm2 * 1e-6 * (L / 3 * ((i == k) - e[i] * e[k]) + Lt * e[i] * e[k]);
    }
    { /* the LCA: the rig's, with its two arms' compliance at the ball */
        mbd_link *l = &out->link[MBD_LINK_LCA];
        memcpy(l->K, KA, sizeof KA);
        memcpy(l->f0, f0A, sizeof f0A);
        if (flexible) {
            double Kb[36], I6[36] = {0}, C[9];
            if ((rc = lca_arms_stiffness(s, P, Kb, err)) != SQ_OK) goto done;
            memset(I6, 0, sizeof I6);
            for (i = 0; i < 6; i++) I6[7 * i] = 1;
            if ((rc = sq_dense_solve(6, 6, Kb, I6, err)) != SQ_OK) goto done; /* the arms' compliance */
            for (i = 0; i < 3; i++)
                for (k = 0; k < 3; k++) C[3 * i + k] = I6[6 * i + k]; /* at the ball: forces only */
            if ((rc = in_series(3, l->K, C, err)) != SQ_OK) goto done;
        }
    }
    { /* the tie rod: a two-force member from the rack */
        mbd_link *l = &out->link[MBD_LINK_TIEROD];
        double e[3], L, T, kax, cax;
        const mbd_beam *b = &s->tierod;
        sq_v3_sub(P[MBD_P_TIEROD_OUTER], P[MBD_P_TIEROD_INNER], e);
        L = sq_v3_norm(e);
        for (k = 0; k < 3; k++) e[k] /= L;
        T = sq_v3_dot(o->tierod_force, e); /* > 0: pulled outward, tension */
        cax = L / (b->E_GPa * 1e9 * b->area_mm2 * 1e-6);
        if (s->rack_housing_N_per_mm > 0) cax += e[1] * e[1] / (s->rack_housing_N_per_mm * 1e3);
        kax = 1 / cax;
        for (i = 0; i < 3; i++)
            for (k = 0; k < 3; k++) l->K[3 * i + k] = kax * e[i] * e[k] + T / L * ((i == k) - e[i] * e[k]);
        for (k = 0; k < 3; k++) l->f0[k] = o->wrench[MBD_P_TIEROD_OUTER][k];
    }
    { /* the strut: the rig's, with the strut's bending from the top mount to the clamp */
        mbd_link *l = &out->link[MBD_LINK_STRUT];
        memcpy(l->K, KC, sizeof KC);
        memcpy(l->f0, w0C, sizeof w0C);
        if (flexible) {
            arm as;
            double C[36];
            arm_init(&as, P[MBD_P_STRUT_TOP], P[MBD_P_STRUT_KNUCKLE], &s->strut);
            arm_tip_compliance(&as, C);
            if ((rc = in_series(6, l->K, C, err)) != SQ_OK) goto done;
        }
    }
done:
    mbd_axle_free(&a);
    sq_free(res);
    return rc;
}

/* T (6x6, row-major): the rigid map from (u_o, theta) to (u_p, theta), u_p = u_o + theta x r,
 * r = p - o. */
static void rigid_map(const double *r, double *T)
{
    int i;
    memset(T, 0, 36 * sizeof *T);
    for (i = 0; i < 6; i++) T[7 * i] = 1;
    T[0 * 6 + 4] = r[2];
    T[0 * 6 + 5] = -r[1];
    T[1 * 6 + 3] = -r[2];
    T[1 * 6 + 5] = r[0];
    T[2 * 6 + 3] = r[1];
    T[2 * 6 + 4] = -r[0];
}

void mbd_links_rigid(const mbd_links *l, const double *o, double *K6)
{
    int q, i, j, a, b;
    memset(K6, 0, 36 * sizeof *K6);
    for (q = 0; q < MBD_NLINKS; q++) {
        const mbd_link *k = &l->link[q];
        double T[36], r[3];
        int n = k->ndof;
        sq_v3_sub(k->x, o, r);
        rigid_map(r, T);
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) {
                double v = 0;
                for (i = 0; i < n; i++)
                    for (j = 0; j < n; j++) v += T[6 * i + a] * k->K[n * i + j] * T[6 * j + b];
                K6[6 * a + b] += v;
            }
    }
}

/* A += B^T K B over the DOFs of nodes na, nb (6 each) of an n-DOF system: K (12x12) of a two-node
 * part whose relative motion is the tip's d = u_b - T u_a (B = [-T, I]) with stiffness Kt (6x6). */
static void add_arm(double *A, int n, int na, int nb, const double *T, const double *Kt)
{
    double Bm[6 * 12];
    int i, j, c[12];
    for (i = 0; i < 6; i++)
        for (j = 0; j < 6; j++) {
            Bm[12 * i + j] = -T[6 * i + j];
            Bm[12 * i + 6 + j] = i == j;
        }
    for (i = 0; i < 6; i++) {
        c[i] = 6 * na + i;
        c[6 + i] = 6 * nb + i;
    }
    for (i = 0; i < 12; i++)
        for (j = 0; j < 12; j++) {
            double v = 0;
            int a, b;
            for (a = 0; a < 6; a++)
                for (b = 0; b < 6; b++) v += Bm[12 * a + i] * Kt[6 * a + b] * Bm[12 * b + j];
            A[(size_t)c[i] * n + c[j]] += v;
        }
}

int mbd_links_on_knuckle(const mbd_config *cfg, const mbd_links *l, double *C6, sq_error *err)
{
    const mbd_susp *s = &cfg->susp;
    br_condensed c;
    int node[16], nn = 0, wc = -1, lk[MBD_NLINKS], q, i, j, a, b, n, rc = SQ_OK;
    double *A = NULL, *X = NULL, X0[16][3];
    memset(&c, 0, sizeof c);
    if (s->knuckle_condensed && *s->knuckle_condensed) {
        if ((rc = br_condensed_read(s->knuckle_condensed, &c, err)) != SQ_OK) return rc;
        if ((rc = condensed_points(&c, s->knuckle_condensed, node, &wc, err)) != SQ_OK) goto done;
        nn = c.nref;
    } else { /* the beam frame: the wheel centre and the link points */
        node[nn++] = MBD_P_WHEEL_CENTRE;
        for (q = 0; q < MBD_NLINKS; q++) node[nn++] = l->link[q].point;
    }
    if (!c.nref) wc = 0;
    for (q = 0; q < MBD_NLINKS; q++) {
        lk[q] = -1;
        for (i = 0; i < nn; i++)
            if (node[i] == l->link[q].point) lk[q] = i;
    }
    for (q = 0; q < MBD_NLINKS; q++)
        if (lk[q] < 0) {
            rc = sq_error_set(err, SQ_ERR_INPUT, s->knuckle_condensed, 0, 0, mbd_point_names[l->link[q].point], NULL,
                              "a node of this name", "the condensed knuckle has no node for this link's point");
            goto done;
        }
    n = 6 * nn;
    A = sq_calloc((size_t)n * n, sizeof *A);
    X = sq_calloc((size_t)n * 6, sizeof *X);
    if (!A || !X) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if (c.nref) { /* K_v = G^T K_l G per block, G = diag(M_t R^T, M_r R^T): the file's frame is the
                   * left knuckle's design frame; a node's position is the wheel centre's plus its
                   * offset from the design wheel centre, turned (R M_t) */
        double R[9], G[36] = {0};
        double mt[3] = {1, l->side ? -1 : 1, 1}, mr[3] = {l->side ? -1 : 1, 1, l->side ? -1 : 1};
        sq_rotvec_to_matrix(l->knuckle_rot, R);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                G[6 * i + j] = mt[i] * R[3 * j + i];
                G[6 * (3 + i) + 3 + j] = mr[i] * R[3 * j + i];
            }
        for (i = 0; i < nn; i++) {
            double d[3];
            sq_v3_sub(c.pos + 3 * i, s->p[MBD_P_WHEEL_CENTRE], d);
            for (a = 0; a < 3; a++)
                X0[i][a] = l->wc[a] + R[3 * a] * mt[0] * d[0] + R[3 * a + 1] * mt[1] * d[1] + R[3 * a + 2] * mt[2] * d[2];
        }
        for (i = 0; i < nn; i++)
            for (j = 0; j < nn; j++)
                for (a = 0; a < 6; a++)
                    for (b = 0; b < 6; b++) {
                        double v = 0;
                        int p, r;
                        for (p = 0; p < 6; p++)
                            for (r = 0; r < 6; r++)
                                v += G[6 * p + a] * c.K[(size_t)(6 * i + p) * 6 * c.nref + 6 * j + r] * G[6 * r + b];
                        A[(size_t)(6 * i + a) * n + 6 * j + b] = v;
                    }
    } else {
        memcpy(X0[wc], l->wc, sizeof X0[wc]);
        for (q = 0; q < MBD_NLINKS; q++) memcpy(X0[lk[q]], l->link[q].x, sizeof X0[lk[q]]);
        for (q = 0; q < MBD_NLINKS; q++) {
            arm ar;
            double C[36], Kt[36] = {0}, T[36], r[3];
            arm_init(&ar, l->wc, l->link[q].x, &s->knuckle);
            arm_tip_compliance(&ar, C);
            for (i = 0; i < 6; i++) Kt[7 * i] = 1;
            if ((rc = sq_dense_solve(6, 6, C, Kt, err)) != SQ_OK) goto done;
            sq_v3_sub(l->link[q].x, l->wc, r);
            rigid_map(r, T);
            add_arm(A, n, wc, lk[q], T, Kt);
        }
    }
    for (q = 0; q < MBD_NLINKS; q++) { /* the links, springs to the ground at their points (moved
                                        * rigidly onto a node that lies elsewhere) */
        const mbd_link *k = &l->link[q];
        double T[36], r[3];
        sq_v3_sub(k->x, X0[lk[q]], r);
        rigid_map(r, T);
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) {
                double v = 0;
                int p, t;
                for (p = 0; p < k->ndof; p++)
                    for (t = 0; t < k->ndof; t++) v += T[6 * p + a] * k->K[k->ndof * p + t] * T[6 * t + b];
                A[(size_t)(6 * lk[q] + a) * n + 6 * lk[q] + b] += v;
            }
    }
    { /* unit loads at the wheel centre, carried to its node: f_node = T^T f, u_wc = T u_node */
        double T[36], r[3], Cn[36];
        sq_v3_sub(l->wc, X0[wc], r);
        rigid_map(r, T);
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) X[(size_t)(6 * wc + a) * 6 + b] = T[6 * b + a];
        if ((rc = sq_dense_solve(n, 6, A, X, err)) != SQ_OK) goto done;
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) Cn[6 * a + b] = X[(size_t)(6 * wc + a) * 6 + b];
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++) {
                double v = 0;
                int p;
                for (p = 0; p < 6; p++) v += T[6 * a + p] * Cn[6 * p + b];
                C6[6 * a + b] = v;
            }
    }
done:
    sq_free(A);
    sq_free(X);
    br_condensed_free(&c);
    return rc;
}
