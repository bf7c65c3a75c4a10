/* mcpherson.c: the McPherson front axle on ODE (the only file that includes <ode/ode.h>): both
 * corners on a K&C rig (chassis = world), quasi-static equilibrium under six-axis wheel-centre
 * loads and a steering-wheel angle by damped dWorldStep stepping, joint and bushing wrenches. */
/* ODE first: its dMass has a member named I, which <complex.h> (through sq.h) defines as a macro */
#include <ode/ode.h>

#include "mbd.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* bodies of one corner */
enum { B_LCA, B_KNU, B_ROD, B_TIE, B_NB };

typedef struct corner {
    dBodyID b[B_NB];
    dJointID ball_lca, ball_tie_out, ball_tie_in, piston;
    dJointFeedback fb_lca, fb_tie_out, fb_tie_in, fb_piston;
    double p[MBD_NPOINTS][3];   /* design points of this side */
    double loc[MBD_NPOINTS][3]; /* the point in its owner's body frame */
    double L0;                  /* spring length at design */
    double F[B_NB][3], M[B_NB][3]; /* explicit forces / moments (about the CG) of the step */
    double load_F[3], load_M[3];   /* wheel loads in ISO wheel axes */
    double w_bush[3][6];           /* last bushing wrenches on the part: lca_front, lca_rear, top */
    double spring_force;           /* N, compression > 0 */
} corner;

struct mbd_axle {
    dWorldID world;
    dBodyID rack;
    dJointID rack_slider;
    dJointFeedback fb_rack;
    corner c[2];
    double rack_target;    /* m, along y */
    double rack_force;     /* housing spring force on the rack, N (compliant housing) */
    const mbd_config *cfg;
};

/* owner body of each point */
static const int owner[MBD_NPOINTS] = {B_LCA, B_LCA, B_LCA, B_KNU, B_KNU, B_KNU, B_ROD,
                                       B_TIE, B_TIE, B_KNU, B_KNU, B_KNU};

static int ode_started = 0;
static jmp_buf *ode_jmp;      /* the guarded call in progress (mbd_ode_call), or NULL */
static char ode_text[256];    /* ODE's last fatal message */

static void ode_message(int num, const char *msg, va_list ap)
{
    (void)num; (void)msg; (void)ap; /* ODE's messages are not ours to print */
}

/* ODE's error and internal-error handlers: ODE exits (dError) or aborts (dDebug) when they
 * return, so a guarded call is left by longjmp with the message kept for its error record. */
static void ode_fatal(int num, const char *msg, va_list ap)
{
    char text[200];
    vsnprintf(text, sizeof text, msg, ap);
    snprintf(ode_text, sizeof ode_text, "ODE error %d: %s", num, text);
    if (ode_jmp) longjmp(*ode_jmp, 1);
}

/* ODE is initialised once, with its message handlers silenced (libraries never print). */
static void ode_start(void)
{
    if (ode_started) return;
    dInitODE2(0);
    dSetErrorHandler(ode_fatal);
    dSetDebugHandler(ode_fatal);
    dSetMessageHandler(ode_message);
    ode_started = 1;
}

int mbd_ode_call(int (*fn)(void *ctx, sq_error *err), void *ctx, sq_error *err)
{
    jmp_buf jb, *prev = ode_jmp;
    int rc;
    ode_start();
    if (setjmp(jb)) {
        ode_jmp = prev;
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "the multibody solver (ODE)", NULL, NULL,
                            "%s (the suspension model could not be stepped; check the config's hard points, "
                            "masses and joint values)", ode_text);
    }
    ode_jmp = &jb;
    rc = fn(ctx, err);
    ode_jmp = prev;
    return rc;
}


/* world position of the body point of p */
static void point_world(const corner *c, int p, double *x)
{
    dVector3 r;
    dBodyGetRelPointPos(c->b[owner[p]], c->loc[p][0], c->loc[p][1], c->loc[p][2], r);
    x[0] = r[0]; x[1] = r[1]; x[2] = r[2];
}

/* rotation vector of a body relative to its start (identity) */
static void body_rotvec(dBodyID b, double *th)
{
    const dReal *q = dBodyGetQuaternion(b); /* w, x, y, z */
    double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), w = q[0], ang;
    if (w < 0) { w = -w; s = -s; }
    ang = 2 * atan2(fabs(s), w);
    if (fabs(s) < 1e-15) { th[0] = 2 * q[1]; th[1] = 2 * q[2]; th[2] = 2 * q[3]; return; }
    th[0] = ang * q[1] / s; th[1] = ang * q[2] / s; th[2] = ang * q[3] / s;
    if (q[0] < 0) { th[0] = -th[0]; th[1] = -th[1]; th[2] = -th[2]; }
}

/* adds force f at world point x to body k of corner c (accumulated for the residual) */
static void add_force(corner *c, int k, const double *f, const double *x)
{
    const dReal *cg = dBodyGetPosition(c->b[k]);
    double r[3] = {x[0] - cg[0], x[1] - cg[1], x[2] - cg[2]}, m[3];
    dBodyAddForceAtPos(c->b[k], f[0], f[1], f[2], x[0], x[1], x[2]);
    sq_v3_cross(r, f, m);
    c->F[k][0] += f[0]; c->F[k][1] += f[1]; c->F[k][2] += f[2];
    c->M[k][0] += m[0]; c->M[k][1] += m[1]; c->M[k][2] += m[2];
}

static void add_torque(corner *c, int k, const double *m)
{
    dBodyAddTorque(c->b[k], m[0], m[1], m[2]);
    c->M[k][0] += m[0]; c->M[k][1] += m[1]; c->M[k][2] += m[2];
}

/* Restoring force of one bushing axis at deflection d (m): linear k d, or the table's force
 * (pairs of mm, N) interpolated, extrapolated with the end slopes. */
static double bushing_axis(const mbd_bushing *bu, int ax, double d)
{
    const double *t = bu->table[ax];
    int n = bu->ntable[ax] / 2, q;
    double x = 1e3 * d;
    if (n < 2) return bu->k[ax] * d;
    for (q = 0; q < n - 2 && x > t[2 * q + 2]; q++) {}
    return t[2 * q + 1] + (t[2 * q + 3] - t[2 * q + 1]) * (x - t[2 * q]) / (t[2 * q + 2] - t[2 * q]);
}

/* bushing between body point p of part k and the chassis (rates in chassis axes) */
static void bushing(corner *c, int k, int p, const mbd_bushing *bu, double side, double *w)
{
    double x[3], d[3], f[3], th[3], m[3];
    const dReal *v;
    dVector3 vp;
    int i;
    point_world(c, p, x);
    sq_v3_sub(x, c->p[p], d);
    dBodyGetRelPointVel(c->b[k], c->loc[p][0], c->loc[p][1], c->loc[p][2], vp);
    for (i = 0; i < 3; i++) f[i] = -bushing_axis(bu, i, d[i]) - bu->c * vp[i];
    body_rotvec(c->b[k], th);
    v = dBodyGetAngularVel(c->b[k]);
    for (i = 0; i < 3; i++) m[i] = -bu->kr[i] * th[i] - 0.01 * bu->kr[i] * v[i];
    (void)side;
    add_force(c, k, f, x);
    add_torque(c, k, m);
    for (i = 0; i < 3; i++) {
        w[i] = f[i];
        w[3 + i] = m[i];
    }
}

/* heading (toe) of the knuckle: its x axis projected on the ground */
static double knuckle_heading(const corner *c)
{
    const dReal *R = dBodyGetRotation(c->b[B_KNU]); /* row-major 3x4 */
    return atan2(R[4], R[0]);
}

static void apply_forces(mbd_axle *a)
{
    const mbd_susp *s = &a->cfg->susp;
    double zwc[2];
    int side, k;
    for (side = 0; side < 2; side++) {
        corner *c = &a->c[side];
        double xs[3], xt[3], e[3], L, F, f[3], vrel, psi, cps, sps, Fv[3], Mv[3];
        dVector3 vs, vt;
        for (k = 0; k < B_NB; k++) memset(c->F[k], 0, sizeof c->F[k]), memset(c->M[k], 0, sizeof c->M[k]);
        bushing(c, B_LCA, MBD_P_LCA_FRONT, &s->lca_front, side ? -1 : 1, c->w_bush[0]);
        bushing(c, B_LCA, MBD_P_LCA_REAR, &s->lca_rear, side ? -1 : 1, c->w_bush[1]);
        bushing(c, B_ROD, MBD_P_STRUT_TOP, &s->top_mount, side ? -1 : 1, c->w_bush[2]);
        /* coil spring: lower seat on the tube (knuckle), upper seat at the top mount (rod) */
        point_world(c, MBD_P_STRUT_SPRING, xs);
        point_world(c, MBD_P_STRUT_TOP, xt);
        sq_v3_sub(xt, xs, e);
        L = sq_v3_norm(e);
        for (k = 0; k < 3; k++) e[k] /= L;
        dBodyGetRelPointVel(c->b[B_ROD], c->loc[MBD_P_STRUT_TOP][0], c->loc[MBD_P_STRUT_TOP][1], c->loc[MBD_P_STRUT_TOP][2], vt);
        dBodyGetRelPointVel(c->b[B_KNU], c->loc[MBD_P_STRUT_SPRING][0], c->loc[MBD_P_STRUT_SPRING][1], c->loc[MBD_P_STRUT_SPRING][2], vs);
        vrel = (vt[0] - vs[0]) * e[0] + (vt[1] - vs[1]) * e[1] + (vt[2] - vs[2]) * e[2];
        F = s->spring_preload_N + s->spring_rate_N_per_mm * 1e3 * (c->L0 - L); /* compression > 0 */
        c->spring_force = F;
        F -= s->damper_Ns_per_m * vrel;
        for (k = 0; k < 3; k++) f[k] = F * e[k];
        add_force(c, B_ROD, f, xt);
        for (k = 0; k < 3; k++) f[k] = -f[k];
        add_force(c, B_KNU, f, xs);
        /* wheel-centre loads, ISO wheel axes turned with the knuckle's heading */
        psi = knuckle_heading(c);
        cps = cos(psi);
        sps = sin(psi);
        Fv[0] = cps * c->load_F[0] - sps * c->load_F[1];
        Fv[1] = sps * c->load_F[0] + cps * c->load_F[1];
        Fv[2] = c->load_F[2];
        Mv[0] = cps * c->load_M[0] - sps * c->load_M[1];
        Mv[1] = sps * c->load_M[0] + cps * c->load_M[1];
        Mv[2] = c->load_M[2];
        point_world(c, MBD_P_WHEEL_CENTRE, xs);
        add_force(c, B_KNU, Fv, xs);
        add_torque(c, B_KNU, Mv);
        zwc[side] = xs[2] - c->p[MBD_P_WHEEL_CENTRE][2];
    }
    if (s->arb_N_per_mm > 0) { /* anti-roll bar: opposite vertical forces on the wheel centres */
        double F = s->arb_N_per_mm * 1e3 * (zwc[0] - zwc[1]);
        for (side = 0; side < 2; side++) {
            corner *c = &a->c[side];
            double x[3], f[3] = {0, 0, side ? F : -F};
            point_world(c, MBD_P_WHEEL_CENTRE, x);
            add_force(c, B_KNU, f, x);
        }
    }
}

/* Largest force and moment residual over the bodies: explicit forces plus joint reactions. */
static void residual(mbd_axle *a, double *rf, double *rm)
{
    int side, k;
    *rf = *rm = 0;
    for (side = 0; side < 2; side++) {
        corner *c = &a->c[side];
        struct { dJointID j; dJointFeedback *fb; } js[4] = {
            {c->ball_lca, &c->fb_lca}, {c->ball_tie_out, &c->fb_tie_out},
            {c->ball_tie_in, &c->fb_tie_in}, {c->piston, &c->fb_piston}};
        double F[B_NB][3], M[B_NB][3];
        memcpy(F, c->F, sizeof F);
        memcpy(M, c->M, sizeof M);
        for (k = 0; k < 4; k++) {
            int q, i;
            for (q = 0; q < 2; q++) {
                dBodyID b = dJointGetBody(js[k].j, q);
                const dReal *f = q ? js[k].fb->f2 : js[k].fb->f1, *t = q ? js[k].fb->t2 : js[k].fb->t1;
                for (i = 0; i < B_NB; i++)
                    if (b == c->b[i]) {
                        int d;
                        for (d = 0; d < 3; d++) {
                            F[i][d] += f[d];
                            M[i][d] += t[d];
                        }
                    }
            }
        }
        for (k = 0; k < B_NB; k++) {
            if (dBodyIsKinematic(c->b[k])) continue; /* held (the links' rig): its motion is given */
            *rf = fmax(*rf, sq_v3_norm(F[k]));
            *rm = fmax(*rm, sq_v3_norm(M[k]));
        }
    }
    if (a->cfg->susp.rack_housing_N_per_mm > 0) /* the rack: housing spring against both tie rods */
        *rf = fmax(*rf, fabs(a->rack_force + a->c[0].fb_tie_in.f2[1] + a->c[1].fb_tie_in.f2[1]));
}

void mbd_axle_free(mbd_axle **ap)
{
    if (!ap || !*ap) return;
    if ((*ap)->world) dWorldDestroy((*ap)->world);
    sq_free(*ap);
    *ap = NULL;
}

static dBodyID make_body(dWorldID w, const double *pos)
{
    dBodyID b = dBodyCreate(w);
    dMass m;
    /* fictitious inertia: the equilibrium does not depend on it */
    dMassSetSphereTotal(&m, 1.0, 0.1);
    dBodySetMass(b, &m);
    dBodySetPosition(b, pos[0], pos[1], pos[2]);
    return b;
}

static int axle_new(const mbd_config *cfg, mbd_axle **out, sq_error *err)
{
    const mbd_susp *s = &cfg->susp;
    mbd_axle *a;
    int side, p, k, rc;
    *out = NULL;
    if ((rc = mbd_check_hardpoints(cfg, err)) != SQ_OK) return rc;
    ode_start();
    a = sq_calloc(1, sizeof *a);
    if (!a) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    a->cfg = cfg;
    a->world = dWorldCreate();
    dWorldSetGravity(a->world, 0, 0, 0); /* K&C rig: the loads are the wheel-centre loads */
    dWorldSetERP(a->world, 0.2);
    dWorldSetCFM(a->world, 1e-10);
    dWorldSetLinearDamping(a->world, s->damping);
    dWorldSetAngularDamping(a->world, s->damping);
    {
        double rpos[3] = {0.5 * (s->p[MBD_P_TIEROD_INNER][0] + s->p[MBD_P_TIEROD_INNER][0]), 0,
                          s->p[MBD_P_TIEROD_INNER][2]};
        a->rack = make_body(a->world, rpos);
        a->rack_slider = dJointCreateSlider(a->world, 0);
        dJointAttach(a->rack_slider, a->rack, 0);
        dJointSetSliderAxis(a->rack_slider, 0, 1, 0);
        if (s->rack_housing_N_per_mm <= 0) { /* rigid housing: the rack sits at its stops */
            dJointSetSliderParam(a->rack_slider, dParamLoStop, 0);
            dJointSetSliderParam(a->rack_slider, dParamHiStop, 0);
        }
        dJointSetFeedback(a->rack_slider, &a->fb_rack);
    }
    for (side = 0; side < 2; side++) {
        corner *c = &a->c[side];
        double cen[B_NB][3] = {{0}}, axis[3];
        int cnt[B_NB] = {0};
        for (p = 0; p < MBD_NPOINTS; p++) {
            for (k = 0; k < 3; k++) c->p[p][k] = s->p[p][k] * (k == 1 && side ? -1 : 1);
            for (k = 0; k < 3; k++) cen[owner[p]][k] += c->p[p][k];
            cnt[owner[p]]++;
        }
        for (k = 0; k < B_NB; k++) {
            int d;
            for (d = 0; d < 3; d++) cen[k][d] /= cnt[k];
            c->b[k] = make_body(a->world, cen[k]);
        }
        for (p = 0; p < MBD_NPOINTS; p++)
            for (k = 0; k < 3; k++) c->loc[p][k] = c->p[p][k] - cen[owner[p]][k];
        c->ball_lca = dJointCreateBall(a->world, 0);
        dJointAttach(c->ball_lca, c->b[B_LCA], c->b[B_KNU]);
        dJointSetBallAnchor(c->ball_lca, c->p[MBD_P_LCA_OUTER][0], c->p[MBD_P_LCA_OUTER][1], c->p[MBD_P_LCA_OUTER][2]);
        dJointSetFeedback(c->ball_lca, &c->fb_lca);
        c->ball_tie_out = dJointCreateBall(a->world, 0);
        dJointAttach(c->ball_tie_out, c->b[B_TIE], c->b[B_KNU]);
        dJointSetBallAnchor(c->ball_tie_out, c->p[MBD_P_TIEROD_OUTER][0], c->p[MBD_P_TIEROD_OUTER][1], c->p[MBD_P_TIEROD_OUTER][2]);
        dJointSetFeedback(c->ball_tie_out, &c->fb_tie_out);
        c->ball_tie_in = dJointCreateBall(a->world, 0);
        dJointAttach(c->ball_tie_in, c->b[B_TIE], a->rack);
        dJointSetBallAnchor(c->ball_tie_in, c->p[MBD_P_TIEROD_INNER][0], c->p[MBD_P_TIEROD_INNER][1], c->p[MBD_P_TIEROD_INNER][2]);
        dJointSetFeedback(c->ball_tie_in, &c->fb_tie_in);
        /* strut: the rod slides and turns in the tube along the axis clamp -> top */
        sq_v3_sub(c->p[MBD_P_STRUT_TOP], c->p[MBD_P_STRUT_KNUCKLE], axis);
        c->piston = dJointCreatePiston(a->world, 0);
        dJointAttach(c->piston, c->b[B_KNU], c->b[B_ROD]);
        dJointSetPistonAnchor(c->piston, c->p[MBD_P_STRUT_DAMPING][0], c->p[MBD_P_STRUT_DAMPING][1], c->p[MBD_P_STRUT_DAMPING][2]);
        dJointSetPistonAxis(c->piston, axis[0], axis[1], axis[2]);
        dJointSetPistonParam(c->piston, dParamLoStop, -s->bump_clearance_mm * 1e-3);
        dJointSetPistonParam(c->piston, dParamHiStop, s->bump_clearance_mm * 1e-3);
        dJointSetFeedback(c->piston, &c->fb_piston);
        {
            double d[3];
            sq_v3_sub(c->p[MBD_P_STRUT_TOP], c->p[MBD_P_STRUT_SPRING], d);
            c->L0 = sq_v3_norm(d);
        }
    }
    *out = a;
    return SQ_OK;
}

/* Quasi-static equilibrium for one input: rack travel ramped in, loads applied, damped stepping
 * until the residual on every body is below tolerance. */
static int axle_solve(mbd_axle *a, const mbd_axle_input *in, mbd_axle_result *res, sq_error *err)
{
    const mbd_susp *s = &a->cfg->susp;
    double rack = -s->rack_mm_per_rev * 1e-3 * in->steering_wheel_angle_deg / 360.0;
    double rf = HUGE_VAL, rm = HUGE_VAL, start = a->rack_target;
    long step, ramp = 4000;
    int side, k;
    memset(res, 0, sizeof *res);
    for (side = 0; side < 2; side++)
        for (k = 0; k < 3; k++) {
            a->c[side].load_F[k] = in->F[side][k];
            a->c[side].load_M[k] = in->M[side][k];
        }
    for (step = 0; step < s->max_steps; step++) {
        if (step <= ramp) { /* steer in small increments: the linkage follows without shocks */
            a->rack_target = start + (rack - start) * (double)step / (double)ramp;
            if (s->rack_housing_N_per_mm <= 0) {
                dJointSetSliderParam(a->rack_slider, dParamLoStop, a->rack_target);
                dJointSetSliderParam(a->rack_slider, dParamHiStop, a->rack_target);
            }
        }
        apply_forces(a);
        if (s->rack_housing_N_per_mm > 0) { /* compliant housing: a spring to the steered position */
            const dReal *rp = dBodyGetPosition(a->rack);
            a->rack_force = -s->rack_housing_N_per_mm * 1e3 * (rp[1] - a->rack_target);
            dBodyAddForce(a->rack, 0, a->rack_force, 0);
        }
        dWorldStep(a->world, s->dt);
        if (step > ramp && step % 200 == 0) {
            residual(a, &rf, &rm);
            if (!isfinite(rf) || !isfinite(rm))
                return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "suspension", NULL, NULL,
                                    "the ODE model diverged after %ld steps (a singular joint "
                                    "layout or a time step too large for the bushing rates)", step);
            if (rf < s->f_tol && rm < s->m_tol) break;
        }
    }
    res->steps = step;
    res->residual_force = rf;
    res->residual_moment = rm;
    if (step >= s->max_steps)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "suspension", NULL, NULL,
                            "no equilibrium after %ld steps: residual %.3g N, %.3g N m (tolerance "
                            "%g N, %g N m)", step, rf, rm, s->f_tol, s->m_tol);
    /* results */
    for (side = 0; side < 2; side++) {
        corner *c = &a->c[side];
        mbd_corner_result *o = &res->side[side];
        int p;
        double th[B_NB][3];
        apply_forces(a); /* the wrenches of the final state */
        for (k = 0; k < B_NB; k++) body_rotvec(c->b[k], th[k]);
        for (p = 0; p < MBD_NPOINTS; p++) {
            double x[3];
            point_world(c, p, x);
            memcpy(o->p0[p], c->p[p], sizeof o->p0[p]);
            sq_v3_sub(x, c->p[p], o->u_rigid[p]);
            memcpy(o->rot_rigid[p], th[owner[p]], sizeof o->rot_rigid[p]);
        }
        memcpy(o->knuckle_rot, th[B_KNU], sizeof o->knuckle_rot);
        o->toe = knuckle_heading(c);
        {
            const dReal *R = dBodyGetRotation(c->b[B_KNU]);
            double ys = side ? -1 : 1; /* outboard: +y left, -y right; camber > 0: top outward */
            o->camber = -ys * asin(fmax(-1.0, fmin(1.0, R[9]))); /* R[9]: z of the body y axis */
        }
        /* wrenches on the parts at their connection points (vehicle frame) */
        for (k = 0; k < 6; k++) {
            o->wrench[MBD_P_LCA_FRONT][k] = c->w_bush[0][k];
            o->wrench[MBD_P_LCA_REAR][k] = c->w_bush[1][k];
            o->wrench[MBD_P_STRUT_TOP][k] = c->w_bush[2][k];
        }
        for (k = 0; k < 3; k++) {
            /* joint feedback f1 acts on body 1 of each joint */
            o->wrench[MBD_P_LCA_OUTER][k] = c->fb_lca.f2[k];        /* on the knuckle */
            o->wrench[MBD_P_TIEROD_OUTER][k] = c->fb_tie_out.f2[k]; /* on the knuckle */
            o->wrench[MBD_P_TIEROD_INNER][k] = c->fb_tie_in.f1[k];  /* on the tie rod */
            o->wrench[MBD_P_STRUT_DAMPING][k] = c->fb_piston.f1[k]; /* on the knuckle (tube) */
            o->wrench[MBD_P_STRUT_DAMPING][3 + k] = c->fb_piston.t1[k];
            o->tierod_force[k] = c->fb_tie_out.f1[k];               /* on the tie rod, outer */
            o->lca_ball_on_lca[k] = c->fb_lca.f1[k];
        }
        o->spring_force = c->spring_force;
        {
            double xs[3], xt[3], d[3];
            point_world(c, MBD_P_STRUT_SPRING, xs);
            point_world(c, MBD_P_STRUT_TOP, xt);
            sq_v3_sub(xt, xs, d);
            o->spring_length = sq_v3_norm(d);
        }
    }
    res->rack_travel = a->rack_target;
    res->brake_My[0] = in->M[0][1];
    res->brake_My[1] = in->M[1][1];
    res->rack_force = s->rack_housing_N_per_mm > 0 ? a->rack_force : a->fb_rack.f1[1];
    return SQ_OK;
}

/* One body held to the ground by one bushing at the origin, loaded by (F, M): the bushing rig.
 * Returns the equilibrium displacement and rotation (same bushing code as the axle). */
static int rig_bushing(const mbd_bushing *bu, const double *F, const double *M, double *u,
                       double *th, sq_error *err)
{
    corner c;
    dWorldID w;
    double zero[3] = {0, 0, 0}, wr[6];
    long step;
    int k;
    ode_start();
    memset(&c, 0, sizeof c);
    w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, 0);
    dWorldSetLinearDamping(w, 0.02);
    dWorldSetAngularDamping(w, 0.02);
    c.b[B_LCA] = make_body(w, zero);
    for (step = 0; step < 2000000; step++) {
        double rf = 0, rm = 0;
        memset(c.F, 0, sizeof c.F);
        memset(c.M, 0, sizeof c.M);
        bushing(&c, B_LCA, MBD_P_LCA_FRONT, bu, 1, wr);
        point_world(&c, MBD_P_LCA_FRONT, u); /* the load acts at the bushing centre */
        add_force(&c, B_LCA, F, u);
        add_torque(&c, B_LCA, M);
        for (k = 0; k < 3; k++) {
            rf += c.F[B_LCA][k] * c.F[B_LCA][k];
            rm += c.M[B_LCA][k] * c.M[B_LCA][k];
        }
        if (step > 100 && sqrt(rf) < 1e-6 * (sq_v3_norm(F) + 1) && sqrt(rm) < 1e-6 * (sq_v3_norm(M) + 1)) break;
        dWorldStep(w, 1e-4);
    }
    point_world(&c, MBD_P_LCA_FRONT, u);
    body_rotvec(c.b[B_LCA], th);
    dWorldDestroy(w);
    if (step >= 2000000)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "bushing rig", NULL, NULL, "no equilibrium");
    return SQ_OK;
}

/* ---- the links' rig: the suspension seen from the knuckle ---------------------------------- */

/* Damped stepping of the axle until the residual of its free bodies is below (ftol, mtol). */
static int rig_settle(mbd_axle *a, double ftol, double mtol, long *steps, sq_error *err)
{
    const mbd_susp *s = &a->cfg->susp;
    double rf = HUGE_VAL, rm = HUGE_VAL;
    long step;
    for (step = 1; step <= s->max_steps; step++) {
        apply_forces(a);
        if (s->rack_housing_N_per_mm > 0) {
            const dReal *rp = dBodyGetPosition(a->rack);
            a->rack_force = -s->rack_housing_N_per_mm * 1e3 * (rp[1] - a->rack_target);
            dBodyAddForce(a->rack, 0, a->rack_force, 0);
        }
        dWorldStep(a->world, s->dt);
        if (step >= 100 && step % 50 == 0) {
            residual(a, &rf, &rm);
            if (!isfinite(rf) || !isfinite(rm))
                return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "suspension", NULL, NULL,
                                    "the links' rig diverged after %ld steps", step);
            if (rf < ftol && rm < mtol) break;
        }
    }
    *steps += step;
    if (step > s->max_steps)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "suspension", NULL, NULL,
                            "the links' rig did not settle in suspension.solver.max_steps = %d steps: residual "
                            "%.3g N, %.3g N m (rig tolerance %g N, %g N m)", s->max_steps, rf, rm, ftol, mtol);
    return SQ_OK;
}

/* The links' wrenches on the knuckle's side of the cut: at the LCA ball (on KA) and on the strut
 * tube (the piston's reaction and the spring's lower seat), the tube's about the clamp point. */
static void rig_wrenches(corner *c, double *fA, double *wC)
{
    double xs[3], xt[3], xc[3], e[3], L, fs[3], r[3], m[3];
    const dReal *cg = dBodyGetPosition(c->b[B_KNU]);
    int k;
    for (k = 0; k < 3; k++) fA[k] = c->fb_lca.f2[k];
    point_world(c, MBD_P_STRUT_SPRING, xs);
    point_world(c, MBD_P_STRUT_TOP, xt);
    point_world(c, MBD_P_STRUT_KNUCKLE, xc);
    sq_v3_sub(xt, xs, e);
    L = sq_v3_norm(e);
    for (k = 0; k < 3; k++) fs[k] = -c->spring_force * e[k] / L;
    for (k = 0; k < 3; k++) wC[k] = c->fb_piston.f1[k] + fs[k];
    for (k = 0; k < 3; k++) r[k] = cg[k] - xc[k];
    sq_v3_cross(r, c->fb_piston.f1, m);
    for (k = 0; k < 3; k++) wC[3 + k] = c->fb_piston.t1[k] + m[k];
    sq_v3_sub(xs, xc, r);
    sq_v3_cross(r, fs, m);
    for (k = 0; k < 3; k++) wC[3 + k] += m[k];
}

typedef struct { dVector3 pos; dQuaternion q; } pose;

static void pose_get(dBodyID b, pose *p)
{
    const dReal *x = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    int k;
    for (k = 0; k < 3; k++) p->pos[k] = x[k];
    for (k = 0; k < 4; k++) p->q[k] = q[k];
}

static void pose_set(dBodyID b, const pose *p)
{
    dBodySetPosition(b, p->pos[0], p->pos[1], p->pos[2]);
    dBodySetQuaternion(b, p->q);
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
}

/* With the axle at an equilibrium, the knuckle of `side` is cut from its links: the LCA's ball
 * joint moved to a held body KA at the ball, the tie rod's outer ball to a held body KB (the tie
 * rod, a two-force member, is linearised by the caller), the knuckle itself held (it keeps the
 * strut tube: the piston joint and the spring's lower seat). Each of the nine motions of the cut
 * (KA's three translations, the tube's three translations and three rotations about the clamp
 * point) is made +-du / +-dth about the settled cut state, the links settled again, and the
 * change of their wrench on the knuckle differenced: KA (3x3) and KC (6x6, about the clamp),
 * forces on the knuckle = -K motion. f0A, w0C: the wrenches at the cut state. */
typedef struct {
    mbd_axle *a;
    int side;
    double du, dth, ftol, mtol;
    double KA[9], KC[36], f0A[3], w0C[6];
    long steps;
} links_args;

static int links_rig(links_args *L, sq_error *err)
{
    mbd_axle *a = L->a;
    corner *c = &a->c[L->side];
    dBodyID KA, KB;
    double xa[3], xb[3], xc[3], fA[3], wC[6], fp[9], fm[9];
    pose free0[B_NB], knu0;
    int rc, j, k, sgn;
    point_world(c, MBD_P_LCA_OUTER, xa);
    point_world(c, MBD_P_TIEROD_OUTER, xb);
    point_world(c, MBD_P_STRUT_KNUCKLE, xc);
    KA = dBodyCreate(a->world);
    dBodySetPosition(KA, xa[0], xa[1], xa[2]);
    dBodySetKinematic(KA);
    KB = dBodyCreate(a->world);
    dBodySetPosition(KB, xb[0], xb[1], xb[2]);
    dBodySetKinematic(KB);
    dJointAttach(c->ball_lca, c->b[B_LCA], KA);
    dJointSetBallAnchor(c->ball_lca, xa[0], xa[1], xa[2]);
    dJointAttach(c->ball_tie_out, c->b[B_TIE], KB);
    dJointSetBallAnchor(c->ball_tie_out, xb[0], xb[1], xb[2]);
    dBodySetKinematic(c->b[B_KNU]);
    dBodySetLinearVel(c->b[B_KNU], 0, 0, 0);
    dBodySetAngularVel(c->b[B_KNU], 0, 0, 0);
    L->steps = 0;
    if ((rc = rig_settle(a, L->ftol, L->mtol, &L->steps, err)) != SQ_OK) return rc;
    rig_wrenches(c, L->f0A, L->w0C);
    for (k = 0; k < B_NB; k++) pose_get(c->b[k], &free0[k]);
    knu0 = free0[B_KNU];
    for (j = 0; j < 9; j++) {
        for (sgn = 0; sgn < 2; sgn++) {
            double h = sgn ? -1 : 1, *f = sgn ? fm : fp;
            for (k = 0; k < B_NB; k++) pose_set(c->b[k], &free0[k]); /* from the cut state */
            dBodySetPosition(KA, xa[0], xa[1], xa[2]);
            if (j < 3) { /* KA moved */
                double x[3] = {xa[0], xa[1], xa[2]};
                x[j] += h * L->du;
                dBodySetPosition(KA, x[0], x[1], x[2]);
            } else if (j < 6) { /* the tube moved */
                double x[3] = {knu0.pos[0], knu0.pos[1], knu0.pos[2]};
                x[j - 3] += h * L->du;
                dBodySetPosition(c->b[B_KNU], x[0], x[1], x[2]);
            } else { /* the tube turned about the clamp point */
                dQuaternion qr, qn;
                double ax[3] = {0, 0, 0}, r[3], rr[3], R[9];
                ax[j - 6] = 1;
                dQFromAxisAndAngle(qr, ax[0], ax[1], ax[2], h * L->dth);
                dQMultiply0(qn, qr, knu0.q);
                dBodySetQuaternion(c->b[B_KNU], qn);
                { /* R of qr, row-major */
                    dMatrix3 m;
                    dRfromQ(m, qr);
                    for (k = 0; k < 3; k++) {
                        R[3 * k] = m[4 * k];
                        R[3 * k + 1] = m[4 * k + 1];
                        R[3 * k + 2] = m[4 * k + 2];
                    }
                }
                for (k = 0; k < 3; k++) r[k] = knu0.pos[k] - xc[k];
                for (k = 0; k < 3; k++) rr[k] = R[3 * k] * r[0] + R[3 * k + 1] * r[1] + R[3 * k + 2] * r[2];
                dBodySetPosition(c->b[B_KNU], xc[0] + rr[0], xc[1] + rr[1], xc[2] + rr[2]);
            }
            dBodySetLinearVel(c->b[B_KNU], 0, 0, 0);
            dBodySetAngularVel(c->b[B_KNU], 0, 0, 0);
            if ((rc = rig_settle(a, L->ftol, L->mtol, &L->steps, err)) != SQ_OK) return rc;
            rig_wrenches(c, fA, wC);
            for (k = 0; k < 3; k++) f[k] = fA[k];
            for (k = 0; k < 6; k++) f[3 + k] = wC[k];
        }
        {
            double d = j < 6 ? L->du : L->dth;
            if (j < 3)
                for (k = 0; k < 3; k++) L->KA[3 * k + j] = -(fp[k] - fm[k]) / (2 * d);
            else
                for (k = 0; k < 6; k++) L->KC[6 * k + (j - 3)] = -(fp[3 + k] - fm[3 + k]) / (2 * d);
        }
    }
    return SQ_OK;
}

static int links_call(void *c, sq_error *err) { return links_rig(c, err); }

int mbd_axle_links_rig(mbd_axle *a, int side, double du, double dth, double ftol, double mtol, double *KA,
                       double *KC, double *f0A, double *w0C, long *steps, sq_error *err)
{
    links_args L;
    int rc;
    memset(&L, 0, sizeof L);
    L.a = a;
    L.side = side;
    L.du = du;
    L.dth = dth;
    L.ftol = ftol;
    L.mtol = mtol;
    rc = mbd_ode_call(links_call, &L, err);
    memcpy(KA, L.KA, sizeof L.KA);
    memcpy(KC, L.KC, sizeof L.KC);
    memcpy(f0A, L.f0A, sizeof L.f0A);
    memcpy(w0C, L.w0C, sizeof L.w0C);
    *steps = L.steps;
    return rc;
}

/* ---- the public entries, each an ODE-guarded call ------------------------------------------ */
typedef struct { const mbd_config *cfg; mbd_axle **out; } new_args;
static int new_call(void *c, sq_error *err) { new_args *a = c; return axle_new(a->cfg, a->out, err); }

int mbd_axle_new(const mbd_config *cfg, mbd_axle **out, sq_error *err)
{
    new_args a = {cfg, out};
    *out = NULL;
    return mbd_ode_call(new_call, &a, err);
}

typedef struct { mbd_axle *a; const mbd_axle_input *in; mbd_axle_result *res; } solve_args;
static int solve_call(void *c, sq_error *err) { solve_args *a = c; return axle_solve(a->a, a->in, a->res, err); }

int mbd_axle_solve(mbd_axle *a, const mbd_axle_input *in, mbd_axle_result *res, sq_error *err)
{
    solve_args s = {a, in, res};
    return mbd_ode_call(solve_call, &s, err);
}

typedef struct { const mbd_bushing *bu; const double *F, *M; double *u, *th; } rig_args;
static int rig_call(void *c, sq_error *err) { rig_args *a = c; return rig_bushing(a->bu, a->F, a->M, a->u, a->th, err); }

int mbd_rig_bushing(const mbd_bushing *bu, const double *F, const double *M, double *u,
                    double *th, sq_error *err)
{
    rig_args r = {bu, F, M, u, th};
    return mbd_ode_call(rig_call, &r, err);
}
