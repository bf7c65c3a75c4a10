/* test_axle.c: the McPherson axle on ODE -- a bushing rig against F/k, the wheel rate against
 * spring rate x motion ratio^2, a rigid steer against the geometric kingpin rotation, step-size
 * and damping independence, seed 001 Table 4 K&C and Table 2's strut rotation, bad hardpoints. */
#include <ode/ode.h> /* before complex.h (core/sq.h): ODE names a parameter I */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mbd/mbd.h"
#include "mbd_helpers.h"



/* Overrides that make the LCA bushings and the top mount practically rigid (6e8 N/m, no
 * rotational stiffness), so the geometry alone sets the kinematics. */
#define RIGID_BUSHINGS                                                                              \
    "suspension.bushings.lca_front.stiffness_N_per_m=[6e8, 6e8, 6e8]",                            \
        "suspension.bushings.lca_rear.stiffness_N_per_m=[6e8, 6e8, 6e8]",                         \
        "suspension.top_mount.stiffness_N_per_m=[6e8, 6e8, 6e8]",                                 \
        "suspension.bushings.lca_front.rotational_Nm_per_rad=[0, 0, 0]",                          \
        "suspension.bushings.lca_rear.rotational_Nm_per_rad=[0, 0, 0]",                           \
        "suspension.top_mount.rotational_Nm_per_rad=[0, 0, 0]"

static mbd_axle_result solve(const mbd_config *c, double swa, double Fz)
{
    mbd_axle_input in;
    mbd_axle_result r;
    sq_error e;
    char msg[1024];
    memset(&in, 0, sizeof in);
    in.steering_wheel_angle_deg = swa;
    in.F[0][2] = in.F[1][2] = Fz;
    sq_error_clear(&e);
    cr_assert_eq(mbd_axle_equilibrium(c, &in, &r, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return r;
}

/* A single anisotropic bushing under a force and a moment deflects by F/k and M/kr per axis. */
Test(axle, single_bushing_gives_force_over_rate)
{
    mbd_bushing b = {{2.0e6, 5.0e5, 1.0e7}, {300, 1200, 40}, 200, 3, 3, {{0}}, {0}};
    double F[3] = {300, -200, 900}, M[3] = {0.6, -1.2, 0.04}, u[3], th[3];
    int i;
    cr_assert_eq(mbd_rig_bushing(&b, F, M, u, th, NULL), SQ_OK);
    for (i = 0; i < 3; i++) {
        cr_expect(fabs(u[i] - F[i] / b.k[i]) < 1e-3 * fabs(F[i] / b.k[i]), "u[%d] %g vs F/k %g", i, u[i], F[i] / b.k[i]);
        cr_expect(fabs(th[i] - M[i] / b.kr[i]) < 5e-3 * fabs(M[i] / b.kr[i]), "th[%d] %g vs M/kr %g", i, th[i], M[i] / b.kr[i]);
    }
}

/* A tabulated (nonlinear) bushing axis: the deflection is the table inverted at the force. */
Test(axle, tabulated_bushing_follows_its_table)
{
    mbd_bushing b = {{1e6, 1e6, 1e6}, {100, 100, 100}, 200, 3, 3, {{0}}, {0}};
    /* z: 0 N at 0 mm, 1000 N at 1 mm, 5000 N at 2 mm (progressive); -3000 N at -1 mm */
    const double tz[8] = {-1, -3000, 0, 0, 1, 1000, 2, 5000};
    double F[3] = {0, 0, 3000}, M[3] = {0, 0, 0}, u[3], th[3];
    memcpy(b.table[2], tz, sizeof tz);
    b.ntable[2] = 8;
    cr_assert_eq(mbd_rig_bushing(&b, F, M, u, th, NULL), SQ_OK);
    /* 3000 N lies between 1000 N (1 mm) and 5000 N (2 mm): 1.5 mm */
    cr_expect(fabs(u[2] - 1.5e-3) < 1e-3 * 1.5e-3, "z %g m", u[2]);
    F[2] = -1500;
    cr_assert_eq(mbd_rig_bushing(&b, F, M, u, th, NULL), SQ_OK);
    cr_expect(fabs(u[2] + 0.5e-3) < 1e-3 * 0.5e-3, "z %g m", u[2]);
}

/* A compliant rack housing adds to the aligning-torque compliance steer and leaves the
 * unloaded steering ratio alone. */
Test(axle, rack_housing_compliance_adds_compliance_steer, .timeout = 120)
{
    mbd_config a = th_vehicle_load(NULL, 0), b = th_vehicle_load((const char *const[]){"suspension.steering.rack_housing_N_per_mm=2000"}, 1);
    mbd_kc ka, kb;
    cr_assert_eq(mbd_kc_run(&a, &ka, NULL, NULL), SQ_OK);
    cr_assert_eq(mbd_kc_run(&b, &kb, NULL, NULL), SQ_OK);
    cr_expect(fabs(kb.at_compliance_steer) > fabs(ka.at_compliance_steer) * 1.05, "%g vs %g",
              kb.at_compliance_steer, ka.at_compliance_steer);
    cr_expect(fabs(kb.steering_ratio[0] - ka.steering_ratio[0]) < 0.02 * ka.steering_ratio[0]);
    mbd_config_free(&a);
    mbd_config_free(&b);
}

/* With near-rigid bushings and top mount (and no rotational rates) the coil spring is the only
 * compliance, so virtual work gives the wheel-centre rate from the spring alone:
 *   k_w = k_s MR^2 + F_s dMR/dz,   MR = -dL_spring/dz_wheel (same geometry, finite differences),
 * the second term being the preload's geometric stiffness. */
Test(axle, wheel_rate_is_spring_rate_times_motion_ratio_squared, .timeout = 400) /* 68 s alone under the sanitizers */
{
    const char *sets[] = {RIGID_BUSHINGS,
                          "suspension.solver.time_step_s=2e-5", "suspension.solver.max_steps=20000000"};
    mbd_config c = th_vehicle_load(sets, (int)(sizeof sets / sizeof sets[0]));
    mbd_axle_result r[3];
    double z[3], L[3], mr01, mr12, dz, dmr, rate, hand;
    int i;
    for (i = 0; i < 3; i++) {
        r[i] = solve(&c, 0, 3700 + 100 * i);
        z[i] = r[i].side[0].u_rigid[MBD_P_WHEEL_CENTRE][2];
        L[i] = r[i].side[0].spring_length;
    }
    mr01 = -(L[1] - L[0]) / (z[1] - z[0]);
    mr12 = -(L[2] - L[1]) / (z[2] - z[1]);
    dz = 0.5 * (z[2] - z[0]);
    dmr = (mr12 - mr01) / dz;
    rate = 200 / (z[2] - z[0]);
    hand = 77e3 * (0.5 * (mr01 + mr12)) * (0.5 * (mr01 + mr12)) + r[1].side[0].spring_force * dmr;
    cr_log_info("motion ratio %.4f, dMR/dz %.3f 1/m, wheel rate %.3f N/mm, k MR^2 + F dMR/dz %.3f N/mm",
                0.5 * (mr01 + mr12), dmr, rate * 1e-3, hand * 1e-3);
    cr_expect(mr01 > 0.8 && mr01 < 1.0, "motion ratio %g", mr01);
    cr_expect(fabs(rate - hand) < 0.01 * hand, "wheel rate %g vs hand %g N/m", rate, hand);
    mbd_config_free(&c);
}

/* Rigid steer: the knuckle turns about the kingpin axis (LCA ball joint -> top mount) until the
 * tie rod has its length again; solved here by bisection on the angle, independently of ODE. */
static void rotate(const double *p, const double *o, const double *k, double a, double *out)
{
    double v[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]}, kv[3], kd = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    int i;
    kv[0] = k[1] * v[2] - k[2] * v[1];
    kv[1] = k[2] * v[0] - k[0] * v[2];
    kv[2] = k[0] * v[1] - k[1] * v[0];
    for (i = 0; i < 3; i++) out[i] = o[i] + v[i] * cos(a) + kv[i] * sin(a) + k[i] * kd * (1 - cos(a));
}

Test(axle, rigid_steer_gives_the_geometric_road_wheel_angle, .timeout = 120)
{
    const char *sets[] = {RIGID_BUSHINGS,
                          "suspension.spring.preload_N=0", "suspension.solver.time_step_s=2e-5",
                          "suspension.solver.max_steps=20000000"};
    mbd_config c = th_vehicle_load(sets, (int)(sizeof sets / sizeof sets[0]));
    const double swa = 90, rack = -c.susp.rack_mm_per_rev * 1e-3 * swa / 360;
    const double *A = c.susp.p[MBD_P_LCA_OUTER], *B = c.susp.p[MBD_P_STRUT_TOP], *T = c.susp.p[MBD_P_TIEROD_OUTER];
    double k[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, n = sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
    double in[3] = {c.susp.p[MBD_P_TIEROD_INNER][0], c.susp.p[MBD_P_TIEROD_INNER][1] + rack, c.susp.p[MBD_P_TIEROD_INNER][2]};
    double L = sqrt(pow(T[0] - c.susp.p[MBD_P_TIEROD_INNER][0], 2) + pow(T[1] - c.susp.p[MBD_P_TIEROD_INNER][1], 2) +
                    pow(T[2] - c.susp.p[MBD_P_TIEROD_INNER][2], 2));
    double lo = 0, hi = 1.0, th;
    int it;
    mbd_axle_result r;
    for (it = 0; it < 3; it++) k[it] /= n;
    for (it = 0; it < 200; it++) { /* |T(a) - in| = L; the tie rod shortens as the wheel turns left */
        double mid = 0.5 * (lo + hi), p[3], d;
        rotate(T, A, k, mid, p);
        d = sqrt(pow(p[0] - in[0], 2) + pow(p[1] - in[1], 2) + pow(p[2] - in[2], 2));
        if (d > L) lo = mid;
        else hi = mid;
    }
    th = 0.5 * (lo + hi);
    r = solve(&c, swa, 0);
    {
        const double *rv = r.side[0].knuckle_rot;
        double ang = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
        double along = (rv[0] * k[0] + rv[1] * k[1] + rv[2] * k[2]);
        cr_log_info("geometric kingpin rotation %.5f rad, ODE %.5f rad (along the axis %.5f)", th, ang, along);
        cr_expect(fabs(along - th) < 0.005 * th, "rotation about the kingpin %g vs geometric %g", along, th);
    }
    mbd_config_free(&c);
}

/* The equilibrium does not depend on the step or the damping: < 0.5 % when either is halved. */
Test(axle, equilibrium_independent_of_step_and_damping, .timeout = 120)
{
    mbd_config a = th_vehicle_load(NULL, 0);
    mbd_config b = th_vehicle_load((const char *const[]){"suspension.solver.time_step_s=5e-5"}, 1);
    mbd_config d = th_vehicle_load((const char *const[]){"suspension.solver.damping=0.01"}, 1);
    mbd_axle_result ra = solve(&a, -480, 4000), rb = solve(&b, -480, 4000), rd = solve(&d, -480, 4000);
    const double za = ra.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2], rz = ra.side[0].knuckle_rot[2];
    cr_expect(ra.residual_force < a.susp.f_tol && ra.residual_moment < a.susp.m_tol);
    cr_expect(fabs(rb.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2] - za) < 0.005 * fabs(za), "half step: dz %g vs %g",
              rb.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2], za);
    cr_expect(fabs(rd.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2] - za) < 0.005 * fabs(za), "half damping: dz %g vs %g",
              rd.side[0].u_rigid[MBD_P_WHEEL_CENTRE][2], za);
    cr_expect(fabs(rb.side[0].knuckle_rot[2] - rz) < 0.005 * fabs(rz));
    cr_expect(fabs(rd.side[0].knuckle_rot[2] - rz) < 0.005 * fabs(rz));
    mbd_config_free(&a);
    mbd_config_free(&b);
    mbd_config_free(&d);
}

/* Seed 001 Table 4 (test values): roll stiffness 1221.62 N m/deg, vertical rate 77.2 / 72.5
 * N/mm, steering ratio 0.06: within 10 %. */
Test(axle, kc_matches_seed_table4_within_ten_percent, .timeout = 120)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_kc k;
    sq_error e;
    char msg[1024];
    sq_error_clear(&e);
    cr_assert_eq(mbd_kc_run(&c, &k, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(fabs(k.roll_stiffness * SQ_DEG - 1221.62) < 0.10 * 1221.62, "roll %g", k.roll_stiffness * SQ_DEG);
    cr_expect(fabs(k.vertical_rate[0] * 1e-3 - 77.2) < 0.10 * 77.2, "left rate %g", k.vertical_rate[0] * 1e-3);
    cr_expect(fabs(k.vertical_rate[1] * 1e-3 - 72.5) < 0.10 * 72.5, "right rate %g", k.vertical_rate[1] * 1e-3);
    cr_expect(fabs(k.steering_ratio[0] - 0.06) < 0.006 && fabs(k.steering_ratio[1] - 0.06) < 0.006);
    cr_expect(fabs(k.vertical_rate[0] - k.vertical_rate[1]) < 1e-3 * k.vertical_rate[0], "the right mirrors the left");
    /* Ackermann: in a left turn the left (inner) wheel steers more */
    cr_expect(k.ackermann_deg[0] > k.ackermann_deg[1]);
    mbd_config_free(&c);
}

/* Seed 001 Table 2: the left strut turns by Rz = -0.456 rad at 480 deg right with the Table 1
 * loads; within +-0.03 rad. */
Test(axle, seed_480_case_strut_rotation, .timeout = 120)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    int k = mbd_case_find(&c, "right_480_measured");
    mbd_state st;
    mbd_axle_input in;
    mbd_axle_result r;
    double u[3], rot[3];
    cr_assert(k >= 0);
    cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[k], &st, NULL), SQ_OK);
    mbd_axle_input_of(&st, c.cases[k].steering_wheel_angle_deg, &in);
    cr_assert_eq(mbd_axle_equilibrium(&c, &in, &r, NULL), SQ_OK);
    mbd_point_total(&r.side[0], MBD_P_STRUT_KNUCKLE, u, rot);
    cr_expect(fabs(rot[2] - (-0.456)) <= 0.03, "left strut Rz %g rad", rot[2]);
    /* the knuckle is flexible: its points move relative to the wheel centre */
    cr_expect(fabs(r.side[0].u_el[MBD_P_LCA_OUTER][2]) > 1e-7 && fabs(r.side[0].u_el[MBD_P_CALIPER_UPPER][0]) > 1e-8,
              "no elastic knuckle displacement");
    mbd_config_free(&c);
}

struct bad { const char *set, *expect; };
static const struct bad bad_cases[] = {
    {"suspension.hardpoints.strut_spring_m=[0.005, 0.665, 0.130]", "suspension.hardpoints.strut_spring_m: coincides with lca_outer"},
    {"suspension.hardpoints.strut_damping_m=[0.0, 0.60, 0.70]", "suspension.hardpoints.strut_damping_m: lies"},
    {"suspension.strut.travel_mm=300", "suspension.strut.travel_mm: the strut travel (300 mm) exceeds the rod length"},
    {"suspension.hardpoints.tierod_inner_m=[-0.15, 0.70, 0.29]", "tierod_inner_m: lies outboard of tierod_outer: the tie rod cannot reach"},
    {"suspension.hardpoints.tierod_outer_m=[0.0, 0.64, 0.40]", "tierod_outer_m: the steering lever about the kingpin axis"},
    {"suspension.hardpoints.wheel_centre_m=[0, -0.7, 0.29]", "wheel_centre_m, expected y > 0 (left side)"},
};

Test(axle, decreasing_bushing_table_is_rejected)
{
    mbd_config c;
    sq_error e;
    char msg[1024];
    const char *sets[] = {"suspension.bushings.lca_rear.table_z_mm_N=[0, 0, 1, 1000, 2, 500]"};
    sq_error_clear(&e);
    cr_expect_eq(mbd_config_load(TH_VEHICLE, sets, 1, &c, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "suspension.bushings.lca_rear.table_z_mm_N, expected deflections and forces both increasing") != NULL, "%s", msg);
}

Test(axle, bad_hardpoints_name_the_point)
{
    size_t i;
    for (i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        mbd_config c = th_vehicle_load((const char *const[]){bad_cases[i].set}, 1);
        mbd_axle *a = NULL;
        sq_error e;
        char msg[1024];
        sq_error_clear(&e);
        cr_expect_eq(mbd_axle_new(&c, &a, &e), SQ_ERR_INPUT, "case %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, bad_cases[i].expect) != NULL, "case %zu:\n  got      %s\n  expected %s", i, msg, bad_cases[i].expect);
        mbd_axle_free(&a);
        mbd_config_free(&c);
    }
}

Test(axle, missing_hardpoint_is_a_config_error)
{
    mbd_config c;
    sq_error e;
    char msg[1024];
    sq_doc *d = NULL;
    const char *text = "vehicle: {}\n";
    sq_error_clear(&e);
    cr_assert_eq(sq_doc_load_string(text, "v.yaml", &d, &e), SQ_OK);
    memset(&c, 0, sizeof c);
    cr_expect_eq(sq_schema_fill(&mbd_vehicle_schema, sq_doc_root(d), "", &c, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "missing required key") != NULL, "%s", msg);
    sq_schema_free(&mbd_vehicle_schema, &c);
    sq_doc_free(&d);
}

/* ---- ODE's fatal errors (issue 17) -------------------------------------------------------- */

static int ode_errs(void *ctx, sq_error *err)
{
    (void)err;
    if (*(int *)ctx) dDebug(3, "internal %s", "check");
    dError(7, "test %d", 42); /* ODE exits when its handler returns */
    return SQ_OK;
}

/* ODE's error handler was silenced and ODE then called exit(1): a numerical failure deep in the
 * MBD read as "bad input", with no message. A guarded call now returns SQ_ERR_NUMERIC with ODE's
 * text (dError's and dDebug's, which aborted), and the next call works. */
Test(axle, an_ode_fatal_error_is_a_numerical_failure_with_its_message)
{
    const double F[3] = {1000, 0, 0}, M[3] = {0, 0, 0};
    mbd_bushing bu;
    double u[3], th[3];
    char msg[1024];
    sq_error e;
    int which;
    for (which = 0; which < 2; which++) {
        sq_error_clear(&e);
        cr_expect_eq(mbd_ode_call(ode_errs, &which, &e), SQ_ERR_NUMERIC);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, which ? "ODE error 3: internal check" : "ODE error 7: test 42") != NULL, "%s", msg);
    }
    memset(&bu, 0, sizeof bu); /* the single-bushing rig of the first test */
    bu.k[0] = bu.k[1] = bu.k[2] = 1e6;
    bu.kr[0] = bu.kr[1] = bu.kr[2] = 1e3;
    bu.c = 200;
    bu.nk = bu.nkr = 3;
    sq_error_clear(&e);
    cr_assert_eq(mbd_rig_bushing(&bu, F, M, u, th, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(fabs(u[0] - 1e-3) < 1e-6, "the rig after the failures: %g m", u[0]);
}

/* Compliance of a rigid knuckle on the links about the wheel centre, direction d (m/N). */
static double links_compliance(const mbd_links *L, int d)
{
    double K6[36], x[6] = {0};
    sq_error e;
    mbd_links_rigid(L, L->wc, K6);
    x[d] = 1;
    sq_error_clear(&e);
    cr_assert_eq(sq_dense_solve(6, 1, K6, x, &e), SQ_OK);
    return x[d];
}

/* Issue 14: the suspension seen from the knuckle (the knuckle cut from its links, each motion of
 * the cut differenced on the ODE rig). Independent reference: the whole ODE axle under loads at
 * its rigid knuckle, squeal kc's wheel-centre vertical rate (a 500 N step of parallel travel) and
 * fore-aft and lateral compliance (+-500 N at the centre). The links put on a rigid knuckle give
 * them to 2 % (measured: -0.66 %, +0.39 %, -0.21 %; what is left is the knuckle's own preload
 * terms, which a linear corner has not either). The links' wrenches balance the wheel load on the
 * knuckle (to 0.15 N, 0.08 N m: the settle tolerances), and the beams in series leave the vertical
 * rate and soften the others (the strut's bending: +5.8 % fore-aft, +10 % lateral). */
Test(axle, links_on_a_rigid_knuckle_give_the_kc_wheel_centre_rates, .timeout = 300)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_kc kc;
    mbd_links L, Lf;
    mbd_axle_input in;
    sq_error e;
    char msg[1024];
    int s, q, d;
    sq_error_clear(&e);
    cr_assert_eq(mbd_kc_run(&c, &kc, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    memset(&in, 0, sizeof in);
    in.F[0][2] = in.F[1][2] = kc.wheel_load;
    for (s = 0; s < 2; s++) {
        double F[3], M[3], rate, cx, cy;
        cr_assert_eq(mbd_axle_links(&c, &in, s, 0, &L, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        for (d = 0; d < 3; d++) {
            F[d] = L.load[d];
            M[d] = L.load[3 + d];
        }
        for (q = 0; q < MBD_NLINKS; q++) {
            double r[3], m[3];
            sq_v3_sub(L.link[q].x, L.wc, r);
            sq_v3_cross(r, L.link[q].f0, m);
            for (d = 0; d < 3; d++) {
                F[d] += L.link[q].f0[d];
                M[d] += m[d] + (L.link[q].ndof == 6 ? L.link[q].f0[3 + d] : 0);
            }
        }
        cr_expect(sq_v3_norm(F) < 0.5 && sq_v3_norm(M) < 0.2, "side %d: the knuckle's balance %g N, %g N m", s,
                  sq_v3_norm(F), sq_v3_norm(M));
        rate = 1 / links_compliance(&L, 2);
        cx = links_compliance(&L, 0);
        cy = links_compliance(&L, 1);
        cr_expect(fabs(rate / kc.vertical_rate[s] - 1) < 0.02, "side %d: vertical rate %g against kc's %g N/mm", s,
                  rate * 1e-3, kc.vertical_rate[s] * 1e-3);
        cr_expect(fabs(cx / kc.long_compliance[s] - 1) < 0.02, "side %d: fore-aft %g against kc's %g mm/kN", s,
                  cx * 1e6, kc.long_compliance[s] * 1e6);
        cr_expect(fabs(cy / kc.lat_compliance[s] - 1) < 0.02, "side %d: lateral %g against kc's %g mm/kN", s,
                  cy * 1e6, kc.lat_compliance[s] * 1e6);
        cr_expect(L.asymmetry < 1e-3, "side %d: the rig's tangents %g from symmetric", s, L.asymmetry);
        cr_assert_eq(mbd_axle_links(&c, &in, s, 1, &Lf, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_expect(fabs(1 / links_compliance(&Lf, 2) / rate - 1) < 0.02, "side %d: flexible vertical rate %g N/mm", s,
                  1e-3 / links_compliance(&Lf, 2));
        cr_expect(links_compliance(&Lf, 0) > 1.02 * cx && links_compliance(&Lf, 1) > 1.02 * cy,
                  "side %d: the beams in series soften fore-aft (%g) and lateral (%g mm/kN)", s,
                  links_compliance(&Lf, 0) * 1e6, links_compliance(&Lf, 1) * 1e6);
    }
    mbd_config_free(&c);
}
