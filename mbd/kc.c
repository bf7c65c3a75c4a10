/* kc.c: kinematics and compliance of the front axle on the ODE rig -- wheel-centre vertical
 * rate (parallel travel), roll stiffness, steering ratio and Ackermann, toe and camber against
 * travel, lateral-force and aligning-torque compliance steer. */
#include "mbd.h"

#include <math.h>
#include <string.h>

#define G 9.80665

static int solve(mbd_axle *a, double swa, const double *FzLR, const double *Fy, const double *Mx,
                 const double *Mz, mbd_axle_result *r, sq_error *err)
{
    mbd_axle_input in;
    int s;
    memset(&in, 0, sizeof in);
    in.steering_wheel_angle_deg = swa;
    for (s = 0; s < 2; s++) {
        in.F[s][2] = FzLR[s];
        if (Fy) in.F[s][1] = Fy[s];
        if (Mx) in.M[s][0] = Mx[s];
        if (Mz) in.M[s][2] = Mz[s];
    }
    return mbd_axle_solve(a, &in, r, err);
}

int mbd_kc_run(const mbd_config *cfg, mbd_kc *kc, const sq_progress *prog, sq_error *err)
{
    const mbd_vehicle *v = &cfg->veh;
    mbd_axle *a = NULL;
    mbd_axle_result r0, r1;
    double F0 = 0.5 * v->mass_kg * G * (v->wheelbase_m - v->cg_to_front_axle_m) / v->wheelbase_m;
    double dF = 500, F[2], t = 2 * cfg->susp.p[MBD_P_WHEEL_CENTRE][1], R = v->loaded_radius_m;
    int rc, s, i;
    memset(kc, 0, sizeof *kc);
    kc->wheel_load = F0;
    if ((rc = mbd_axle_new(cfg, &a, err)) != SQ_OK) return rc;
#define RUN(...) do { if ((rc = solve(a, __VA_ARGS__, err)) != SQ_OK) goto done; } while (0)
    F[0] = F[1] = F0;
    RUN(0, F, NULL, NULL, NULL, &r0);
    /* parallel travel: rate = dF / dz at each wheel centre */
    F[0] = F[1] = F0 + dF;
    RUN(0, F, NULL, NULL, NULL, &r1);
    for (s = 0; s < 2; s++)
        kc->vertical_rate[s] = dF / (r1.side[s].u_rigid[MBD_P_WHEEL_CENTRE][2] - r0.side[s].u_rigid[MBD_P_WHEEL_CENTRE][2]);
    sq_progress_report(prog, "K&C: vertical rate", 0.2);
    /* roll: +dF left, -dF right; phi = (dz_L - dz_R) / t, M = dF t */
    F[0] = F0 + dF;
    F[1] = F0 - dF;
    RUN(0, F, NULL, NULL, NULL, &r1);
    {
        double dzl = r1.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2] - r0.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2];
        double dzr = r1.side[1].u_rigid[MBD_P_WHEEL_CENTRE][2] - r0.side[1].u_rigid[MBD_P_WHEEL_CENTRE][2];
        kc->roll_stiffness = dF * t / ((dzl - dzr) / t);
    }
    sq_progress_report(prog, "K&C: roll stiffness", 0.4);
    /* compliance steer: lateral force at the contact patch (Mx = R Fy at the centre), aligning torque */
    F[0] = F[1] = F0;
    {
        double Fy[2] = {1000, 1000}, Mx[2] = {R * 1000, R * 1000}, Mz[2] = {100, 100};
        RUN(0, F, Fy, Mx, NULL, &r1);
        kc->lat_compliance_steer = 0.5 * ((r1.side[0].toe - r0.side[0].toe) + (r1.side[1].toe - r0.side[1].toe)) / 1000;
        RUN(0, F, NULL, NULL, Mz, &r1);
        kc->at_compliance_steer = 0.5 * ((r1.side[0].toe - r0.side[0].toe) + (r1.side[1].toe - r0.side[1].toe)) / 100;
    }
    { /* the wheel centre's compliance to a force at it: fore-aft and lateral, per side */
        mbd_axle_input in;
        int d;
        mbd_axle_result rm;
        for (d = 0; d < 2; d++) { /* central: +-500 N (the lateral response is 4 % stiffer outward) */
            memset(&in, 0, sizeof in);
            for (s = 0; s < 2; s++) {
                in.F[s][2] = F0;
                in.F[s][d] = 500;
            }
            if ((rc = mbd_axle_solve(a, &in, &r1, err)) != SQ_OK) goto done;
            for (s = 0; s < 2; s++) in.F[s][d] = -500;
            if ((rc = mbd_axle_solve(a, &in, &rm, err)) != SQ_OK) goto done;
            for (s = 0; s < 2; s++)
                (d ? kc->lat_compliance : kc->long_compliance)[s] =
                    (r1.side[s].u_rigid[MBD_P_WHEEL_CENTRE][d] - rm.side[s].u_rigid[MBD_P_WHEEL_CENTRE][d]) / 1000;
        }
    }
    sq_progress_report(prog, "K&C: compliance steer", 0.5);
    /* steering ratio at small angles (+-10 deg, central difference) and Ackermann at 480 deg */
    {
        mbd_axle_result rp, rm;
        RUN(10, F, NULL, NULL, NULL, &rp);
        RUN(-10, F, NULL, NULL, NULL, &rm);
        for (s = 0; s < 2; s++) kc->steering_ratio[s] = (rp.side[s].toe - rm.side[s].toe) / (20 * SQ_DEG);
        kc->ackermann_swa_deg = 480;
        RUN(480, F, NULL, NULL, NULL, &rp);
        for (s = 0; s < 2; s++) kc->ackermann_deg[s] = rp.side[s].toe / SQ_DEG;
        RUN(0, F, NULL, NULL, NULL, &rp);
    }
    sq_progress_report(prog, "K&C: steering", 0.7);
    /* toe and camber against parallel travel, left wheel */
    kc->n_travel = 21;
    for (i = 0; i < kc->n_travel; i++) {
        double f = F0 + (i - 10) * 250.0;
        F[0] = F[1] = f;
        RUN(0, F, NULL, NULL, NULL, &r1);
        kc->travel[i] = r1.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2] - r0.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2];
        kc->toe_travel[i] = r1.side[0].toe;
        kc->camber_travel[i] = r1.side[0].camber;
    }
    sq_progress_report(prog, "K&C", 1.0);
#undef RUN
done:
    mbd_axle_free(&a);
    return rc;
}

int mbd_kc_flexible(const mbd_config *cfg, mbd_kc *kc, sq_error *err)
{
    mbd_axle_input in;
    int s, rc;
    memset(&in, 0, sizeof in);
    in.F[0][2] = in.F[1][2] = kc->wheel_load;
    for (s = 0; s < 2; s++) {
        mbd_links L;
        double C[36];
        if ((rc = mbd_axle_links(cfg, &in, s, 1, &L, err)) != SQ_OK) return rc;
        if ((rc = mbd_links_on_knuckle(cfg, &L, C, err)) != SQ_OK) return rc;
        kc->flex_long_compliance[s] = C[0];
        kc->flex_lat_compliance[s] = C[7];
        kc->flex_vertical_rate[s] = 1 / C[14];
    }
    kc->flex_condensed = cfg->susp.knuckle_condensed && *cfg->susp.knuckle_condensed;
    kc->flex_done = 1;
    return SQ_OK;
}
