/* vehicle3dof.c: the linear 3-DOF yaw-lateral-roll vehicle model (DESIGN.md 5.2) in steady state
 * and in time, its load transfer, the two LTRs and the six-axis wheel-centre loads. */
#include "mbd.h"

#include <math.h>
#include <string.h>

#define G 9.80665 /* m/s^2 */

/* Derived quantities of a vehicle, SI. */
typedef struct veh_si {
    double m, ms, mu, h, hrc, h1, hcg, Iz, Ix, Ixz, L, a, b, tf, tr, R, Cf, Cr, tp;
    double Kf, Kr, K, Cphi; /* roll stiffness N m/rad by axle, total, damping */
} veh_si;

static veh_si si_of(const mbd_vehicle *v)
{
    veh_si s;
    s.m = v->mass_kg;
    s.ms = v->sprung_mass_kg;
    s.mu = v->mass_kg - v->sprung_mass_kg;
    s.hrc = v->roll_centre_height_m;
    s.h = v->sprung_cg_height_m - v->roll_centre_height_m; /* roll radius */
    s.h1 = v->unsprung_cg_height_m;
    s.hcg = v->cg_height_m;
    s.Iz = v->yaw_inertia_kgm2;
    s.Ix = v->roll_inertia_kgm2;
    s.Ixz = v->roll_yaw_product_kgm2;
    s.L = v->wheelbase_m;
    s.a = v->cg_to_front_axle_m;
    s.b = s.L - s.a;
    s.tf = v->track_front_m;
    s.tr = v->track_rear_m;
    s.R = v->loaded_radius_m;
    s.Cf = v->cornering_front_N_per_rad;
    s.Cr = v->cornering_rear_N_per_rad;
    s.tp = v->pneumatic_trail_m;
    s.Kf = v->roll_stiffness_front_Nm_per_deg * 180 / SQ_PI;
    s.Kr = v->roll_stiffness_rear_Nm_per_deg * 180 / SQ_PI;
    s.K = s.Kf + s.Kr;
    s.Cphi = v->roll_damping_Nms_per_rad;
    return s;
}

double mbd_understeer_gradient(const mbd_vehicle *v)
{
    veh_si s = si_of(v);
    return s.m * (s.b * s.Cr - s.a * s.Cf) / (s.L * s.Cf * s.Cr);
}

/* Brake torque per wheel: T = 2 mu_pad (p A_piston) r_friction (two pad faces, floating caliper). */
static void brake_torques(const mbd_vehicle *v, double p_MPa, double *Tf, double *Tr)
{
    double Af = SQ_PI * 0.25 * pow(v->front_piston_diameter_mm * 1e-3, 2);
    double Ar = SQ_PI * 0.25 * pow(v->rear_piston_diameter_mm * 1e-3, 2);
    *Tf = 2 * v->front_pad_mu * p_MPa * 1e6 * Af * v->front_friction_radius_m;
    *Tr = 2 * v->rear_pad_mu * p_MPa * 1e6 * Ar * v->rear_friction_radius_m;
}

/* Road-wheel angles with a share of ideal Ackermann: ideal cot(d_o) - cot(d_i) = t / L about a
 * turn centre at L / tan|delta| from the rear axle. */
static void ackermann(const mbd_vehicle *v, double delta, double *dl, double *dr)
{
    double L = v->wheelbase_m, t = v->track_front_m, ad = fabs(delta), Rc, di, dout, s;
    if (ad < 1e-12) {
        *dl = *dr = delta;
        return;
    }
    Rc = L / tan(ad);
    di = atan(L / (Rc - 0.5 * t));
    dout = atan(L / (Rc + 0.5 * t));
    di = ad + v->ackermann * (di - ad);
    dout = ad + v->ackermann * (dout - ad);
    s = delta > 0 ? 1.0 : -1.0; /* left turn: the left wheel is inner */
    *dl = s * (delta > 0 ? di : dout);
    *dr = s * (delta > 0 ? dout : di);
}

/* Axle lateral forces of the linear tyres. */
static void axle_forces(const veh_si *s, double u, double delta, double v, double r, double *Fyf,
                        double *Fyr)
{
    *Fyf = s->Cf * (delta - (v + s->a * r) / u);
    *Fyr = -s->Cr * (v - s->b * r) / u;
}

/* Vertical tyre loads from the state: static + longitudinal (a_x) + lateral transfer per axle,
 * T_i = (K_phi,i phi + C_phi,i phi' + m_s,i h_rc a_y + m_u,i h1 a_y) / t_i added to the right. */
static void vertical_loads(const veh_si *s, double ax, double ay, double phi, double phid,
                           double Fz[MBD_NWHEELS])
{
    double dlong = -s->m * ax * s->hcg / s->L; /* front axle gains when braking (ax < 0) */
    double ff = s->Kf / s->K, fr = s->Kr / s->K;
    double Tf = (s->Kf * phi + ff * s->Cphi * phid + s->ms * (s->b / s->L) * s->hrc * ay +
                 0.5 * s->mu * s->h1 * ay) / s->tf;
    double Tr = (s->Kr * phi + fr * s->Cphi * phid + s->ms * (s->a / s->L) * s->hrc * ay +
                 0.5 * s->mu * s->h1 * ay) / s->tr;
    double f0 = 0.5 * s->m * G * s->b / s->L + 0.5 * dlong;
    double r0 = 0.5 * s->m * G * s->a / s->L - 0.5 * dlong;
    Fz[MBD_FL] = f0 - Tf;
    Fz[MBD_FR] = f0 + Tf;
    Fz[MBD_RL] = r0 - Tr;
    Fz[MBD_RR] = r0 + Tr;
}

static double ltr_of(const double Fz[MBD_NWHEELS])
{
    double right = Fz[MBD_FR] + Fz[MBD_RR], left = Fz[MBD_FL] + Fz[MBD_RL];
    return (right - left) / (right + left);
}

/* Wheel-centre loads in ISO wheel axes (x along the wheel heading, z up), from the contact-patch
 * forces at (0, 0, -R) with the lateral force a pneumatic trail behind:
 *   Mx = R Fy,  My = -R Fx (the brake torque, reacted by the caliper),  Mz = -t_p Fy. */
static void wheel_loads(const veh_si *s, const mbd_case *c, double Fbf, double Fbr, double Fyf,
                        double Fyr, const double Fz[MBD_NWHEELS], mbd_wheel_load *w)
{
    int i;
    for (i = 0; i < MBD_NWHEELS; i++) {
        int front = i < 2;
        double axle = front ? Fz[MBD_FL] + Fz[MBD_FR] : Fz[MBD_RL] + Fz[MBD_RR];
        double Fy = (front ? Fyf : Fyr) * Fz[i] / axle; /* lateral force shared by load */
        double Fx = -(front ? Fbf : Fbr);
        w[i].F[0] = Fx;
        w[i].F[1] = Fy;
        w[i].F[2] = Fz[i];
        w[i].M[0] = s->R * Fy;
        w[i].M[1] = -s->R * Fx;
        w[i].M[2] = -s->tp * Fy;
        w[i].measured = 0;
        if (c->n_measured[i] == 6) {
            memcpy(w[i].F, c->measured[i], 3 * sizeof(double));
            memcpy(w[i].M, c->measured[i] + 3, 3 * sizeof(double));
            w[i].measured = 1;
        }
    }
}

int mbd_vehicle_steady(const mbd_config *cfg, const mbd_case *c, mbd_state *st, sq_error *err)
{
    veh_si s = si_of(&cfg->veh);
    double u = c->speed_kmh / 3.6, A[4], rhs[2], det, Fz[MBD_NWHEELS], d_mean, am2, phi;
    memset(st, 0, sizeof *st);
    st->u = u;
    st->delta_sw = c->steering_wheel_angle_deg * SQ_DEG;
    st->delta = cfg->veh.steering_ratio * st->delta_sw;
    ackermann(&cfg->veh, st->delta, &st->delta_left, &st->delta_right);
    brake_torques(&cfg->veh, c->brake_pressure_MPa, &st->brake_torque_front,
                  &st->brake_torque_rear);
    st->ax = -2 * (st->brake_torque_front + st->brake_torque_rear) / s.R / s.m;
    /* steady state: m u r = Fyf + Fyr, 0 = a Fyf - b Fyr  ->  A [v r]^T = rhs */
    A[0] = -(s.Cf + s.Cr) / u;
    A[1] = (-s.a * s.Cf + s.b * s.Cr) / u - s.m * u;
    A[2] = (-s.a * s.Cf + s.b * s.Cr) / u;
    A[3] = -(s.a * s.a * s.Cf + s.b * s.b * s.Cr) / u;
    rhs[0] = -s.Cf * st->delta;
    rhs[1] = -s.a * s.Cf * st->delta;
    det = A[0] * A[3] - A[1] * A[2];
    if (!(fabs(det) > 0))
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, c->name, NULL, NULL,
                            "the steady-state equations are singular (at the critical speed of "
                            "an oversteering vehicle)");
    st->v = (rhs[0] * A[3] - A[1] * rhs[1]) / det;
    st->r = (A[0] * rhs[1] - A[2] * rhs[0]) / det;
    /* roll: -m_s h u r = (m_s g h - K_phi) phi */
    st->phi = s.ms * s.h * u * st->r / (s.K - s.ms * G * s.h);
    st->ay = u * st->r;
    axle_forces(&s, u, st->delta, st->v, st->r, &st->Fyf, &st->Fyr);
    vertical_loads(&s, st->ax, st->ay, st->phi, 0.0, Fz);
    st->ltr = ltr_of(Fz);
    /* LTR from the roll states, seed 001 eq. 4 (exact) and its small-angle form eq. 5 with the
     * factor 2 on m2 g h phi that eq. 4 gives (the printed eq. 5 lacks it); d = mean track;
     * a_m2 = a_y - h phi'' of the sprung mass. */
    d_mean = 0.5 * (s.tf + s.tr);
    am2 = st->ay - s.h * st->phi_ddot;
    phi = st->phi;
    st->ltr_roll_exact = 2 * (s.mu * st->ay * s.h1 + s.ms * am2 * (s.h * cos(phi) + s.hrc) +
                              s.ms * G * s.h * sin(phi)) / (s.m * G * d_mean);
    st->ltr_roll = (2 * (s.mu * s.h1 + s.ms * (s.h + s.hrc)) * am2 + 2 * s.ms * G * s.h * phi +
                    s.mu * s.h1 * s.h * st->phi_ddot) / (s.m * G * d_mean);
    wheel_loads(&s, c, st->brake_torque_front / s.R, st->brake_torque_rear / s.R, st->Fyf,
                st->Fyr, Fz, st->wheel);
    return SQ_OK;
}

/* ----- transient ------------------------------------------------------------------------ */

typedef struct tr_ctx {
    veh_si s;
    double u, delta_final, ramp, Minv[9], ax;
    mbd_history *h;
    size_t i;
    double ratio;
} tr_ctx;

static double steer_at(const tr_ctx *c, double t)
{
    if (c->ramp <= 0 || t >= c->ramp) return c->delta_final;
    return c->delta_final * t / c->ramp;
}

/* y = [v, r, phi, phi'];  M [v' r' phi'']^T = f  with
 *   M = [[m, 0, -m_s h], [0, I_z, -I_xz], [-m_s h, -I_xz, I_xs]]
 *   f = [Fyf + Fyr - m u r, a Fyf - b Fyr, (m_s g h - K_phi) phi - C_phi phi' + m_s h u r] */
static int rhs(double t, const double *y, double *yd, void *ctx)
{
    const tr_ctx *c = ctx;
    const veh_si *s = &c->s;
    double Fyf, Fyr, f[3];
    int i;
    axle_forces(s, c->u, steer_at(c, t), y[0], y[1], &Fyf, &Fyr);
    f[0] = Fyf + Fyr - s->m * c->u * y[1];
    f[1] = s->a * Fyf - s->b * Fyr;
    f[2] = (s->ms * G * s->h - s->K) * y[2] - s->Cphi * y[3] + s->ms * s->h * c->u * y[1];
    for (i = 0; i < 3; i++) {
        double acc = c->Minv[3 * i] * f[0] + c->Minv[3 * i + 1] * f[1] + c->Minv[3 * i + 2] * f[2];
        if (i == 0) yd[0] = acc;
        if (i == 1) yd[1] = acc;
        if (i == 2) yd[3] = acc;
    }
    yd[2] = y[3];
    return 0;
}

static int sample(double t, const double *y, void *ctx)
{
    tr_ctx *c = ctx;
    mbd_history *h = c->h;
    double yd[4], Fz[MBD_NWHEELS];
    if (c->i >= h->n) return 0;
    rhs(t, y, yd, ctx);
    h->t[c->i] = t;
    memcpy(h->y + 4 * c->i, y, 4 * sizeof *y);
    h->ay[c->i] = yd[0] + c->u * y[1];
    vertical_loads(&c->s, c->ax, h->ay[c->i], y[2], y[3], Fz);
    h->ltr[c->i] = ltr_of(Fz);
    h->sw[c->i] = steer_at(c, t) / c->ratio / SQ_DEG;
    c->i++;
    return 0;
}

void mbd_history_free(mbd_history *h)
{
    if (!h) return;
    sq_free(h->t);
    sq_free(h->y);
    sq_free(h->ay);
    sq_free(h->ltr);
    sq_free(h->sw);
    memset(h, 0, sizeof *h);
}

int mbd_vehicle_transient(const mbd_config *cfg, mbd_history *h, sq_error *err)
{
    const mbd_case *c = &cfg->cases[cfg->tr.case_index];
    tr_ctx ctx;
    sq_ode_problem pb;
    double y0[4] = {0, 0, 0, 0}, Tf, Tr, I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, M[9];
    size_t n;
    int rc;
    memset(h, 0, sizeof *h);
    memset(&ctx, 0, sizeof ctx);
    ctx.s = si_of(&cfg->veh);
    ctx.u = c->speed_kmh / 3.6;
    ctx.ratio = cfg->veh.steering_ratio;
    ctx.delta_final = cfg->veh.steering_ratio * cfg->tr.steering_wheel_angle_deg * SQ_DEG;
    ctx.ramp = cfg->tr.ramp_s;
    brake_torques(&cfg->veh, c->brake_pressure_MPa, &Tf, &Tr);
    ctx.ax = -2 * (Tf + Tr) / ctx.s.R / ctx.s.m;
    M[0] = ctx.s.m; M[1] = 0; M[2] = -ctx.s.ms * ctx.s.h;
    M[3] = 0; M[4] = ctx.s.Iz; M[5] = -ctx.s.Ixz;
    M[6] = -ctx.s.ms * ctx.s.h; M[7] = -ctx.s.Ixz; M[8] = ctx.s.Ix;
    if ((rc = sq_dense_solve(3, 3, M, I3, err)) != SQ_OK) return rc;
    memcpy(ctx.Minv, I3, sizeof I3);
    n = (size_t)floor(cfg->tr.duration_s / cfg->tr.sample_s + 1e-9) + 1;
    h->n = n;
    h->t = sq_malloc(n * sizeof *h->t);
    h->y = sq_malloc(4 * n * sizeof *h->y);
    h->ay = sq_malloc(n * sizeof *h->ay);
    h->ltr = sq_malloc(n * sizeof *h->ltr);
    h->sw = sq_malloc(n * sizeof *h->sw);
    if (!h->t || !h->y || !h->ay || !h->ltr || !h->sw) {
        mbd_history_free(h);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    ctx.h = h;
    memset(&pb, 0, sizeof pb);
    pb.n = 4;
    pb.f = rhs;
    pb.ctx = &ctx;
    pb.y0 = y0;
    pb.t_end = (double)(n - 1) * cfg->tr.sample_s;
    pb.dt_out = cfg->tr.sample_s;
    pb.rtol = 1e-9;
    pb.atol = 1e-12;
    pb.y_limit = 1e6;
    pb.sample = sample;
    pb.sample_ctx = &ctx;
    if ((rc = sq_ode_dopri(&pb, err)) != SQ_OK) {
        mbd_history_free(h);
        return rc;
    }
    h->n = ctx.i;
    return SQ_OK;
}
