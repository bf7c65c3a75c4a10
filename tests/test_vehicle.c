/* test_vehicle.c: the 3-DOF vehicle model against the closed-form linear bicycle model, the
 * steady roll equation and load balance; the two LTR forms; its transient settling on the steady
 * state; measured loads; bad vehicle data. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "helpers.h"
#include "mbd/mbd.h"
#include "mbd_helpers.h"

#define G 9.80665


static mbd_state steady(const mbd_config *c, double swa_deg, double speed_kmh)
{
    mbd_case k = c->cases[0];
    mbd_state s;
    k.steering_wheel_angle_deg = swa_deg;
    k.speed_kmh = speed_kmh;
    memset(k.n_measured, 0, sizeof k.n_measured);
    cr_assert_eq(mbd_vehicle_steady(c, &k, &s, NULL), SQ_OK);
    return s;
}

Test(vehicle, straight_braking_is_symmetric_and_carries_the_weight)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_state s;
    double sum = 0;
    int w;
    cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[0], &s, NULL), SQ_OK);
    cr_expect(fabs(s.ltr) < 1e-12 && fabs(s.ltr_roll) < 1e-12, "LTR %g", s.ltr);
    for (w = 0; w < MBD_NWHEELS; w++) sum += s.wheel[w].F[2];
    cr_expect(fabs(sum - c.veh.mass_kg * G) < 1e-3 * c.veh.mass_kg * G, "sum Fz %g", sum);
    for (w = 0; w < 3; w++) {
        cr_expect(fabs(s.wheel[MBD_FL].F[w] - s.wheel[MBD_FR].F[w]) < 1e-9);
        cr_expect(fabs(s.wheel[MBD_RL].F[w] - s.wheel[MBD_RR].F[w]) < 1e-9);
    }
    /* braking moves load forward: front Fz = m g b / 2L + m |a_x| h / 2L */
    cr_expect(fabs(s.wheel[MBD_FL].F[2] - (c.veh.mass_kg * G * (2.60 - 1.02) / 5.20 +
                                             c.veh.mass_kg * (-s.ax) * 0.55 / 5.20)) < 1e-6);
    mbd_config_free(&c);
}

/* Brake torque 2 mu p A r per wheel, deceleration = sum of brake forces / m. */
Test(vehicle, brake_torque_and_deceleration_from_caliper_data)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_state s;
    double Tf = 2 * 0.42 * 1.0e6 * SQ_PI * 0.0285 * 0.0285 * 0.108;
    double Tr = 2 * 0.40 * 1.0e6 * SQ_PI * 0.017 * 0.017 * 0.095;
    cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[0], &s, NULL), SQ_OK);
    cr_expect(fabs(s.brake_torque_front - Tf) < 1e-9 * Tf);
    cr_expect(fabs(s.ax + 2 * (Tf + Tr) / 0.29 / 1300) < 1e-9);
    cr_expect(fabs(s.wheel[MBD_FL].M[1] - Tf) < 1e-9 * Tf, "My = brake torque");
    mbd_config_free(&c);
}

/* Closed-form linear bicycle model (Gillespie, Milliken): r = u delta / (L + K u^2),
 * K = m (b/C_f - a/C_r) / L = m (b C_r - a C_f) / (L C_f C_r); a_y = u r. Three speeds. */
Test(vehicle, steady_state_matches_closed_form_bicycle_model)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    const double speeds[3] = {10, 50, 90};
    const double L = 2.60, a = 1.02, b = L - a, m = 1300, Cf = 120000, Cr = 110000;
    double K = m * (b * Cr - a * Cf) / (L * Cf * Cr);
    int i;
    cr_expect(fabs(mbd_understeer_gradient(&c.veh) - K) < 1e-15);
    for (i = 0; i < 3; i++) {
        double u = speeds[i] / 3.6, delta = 0.06 * (-90 * SQ_PI / 180);
        double r = u * delta / (L + K * u * u);
        mbd_state s = steady(&c, -90, speeds[i]);
        cr_expect(fabs(s.r - r) < 0.01 * fabs(r), "%g km/h: r %g vs %g", speeds[i], s.r, r);
        cr_expect(fabs(s.ay - u * r) < 0.01 * fabs(u * r), "%g km/h: a_y %g vs %g", speeds[i],
                  s.ay, u * r);
        /* steady roll: (K_phi - m_s g h) phi = m_s h a_y */
        {
            double h = 0.58 - 0.10, Kphi = (1221.62 + 600) * 180 / SQ_PI;
            double phi = 1140 * h * u * r / (Kphi - 1140 * G * h);
            cr_expect(fabs(s.phi - phi) < 1e-3 * fabs(phi), "roll %g vs %g", s.phi, phi);
        }
    }
    mbd_config_free(&c);
}

/* Seed 001: the LTR from tyre loads (eq. 3) and from the roll states (eqs. 4, 5) agree in steady
 * state; a right turn moves load to the left wheels (Table 1: left Fz 4.04 kN > right 3.96). */
Test(vehicle, ltr_forms_agree_and_right_turn_loads_the_left)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    int i;
    for (i = 1; i < c.n_cases; i++) {
        mbd_state s;
        cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[i], &s, NULL), SQ_OK);
        cr_expect(fabs(s.ltr_roll - s.ltr) < 0.02 * fabs(s.ltr), "%s: %g vs %g", c.cases[i].name,
                  s.ltr_roll, s.ltr);
        cr_expect(fabs(s.ltr_roll_exact - s.ltr) < 0.02 * fabs(s.ltr), "%s: exact %g vs %g",
                  c.cases[i].name, s.ltr_roll_exact, s.ltr);
        cr_expect(s.ltr < 0, "%s: right turn must give LTR < 0", c.cases[i].name);
        if (!s.wheel[MBD_FL].measured)
            cr_expect(s.wheel[MBD_FL].F[2] > s.wheel[MBD_FR].F[2]);
        cr_expect(s.wheel[MBD_FL].F[1] < 0 && s.wheel[MBD_FR].F[1] < 0,
                  "tyre forces push towards the turn centre");
        cr_expect(s.delta_right < s.delta_left, "the right (inner) wheel steers more");
    }
    mbd_config_free(&c);
}

/* Ideal Ackermann: cot(delta_outer) - cot(delta_inner) = t / L. */
Test(vehicle, full_ackermann_geometry)
{
    mbd_config c = th_vehicle_load((const char *const[]){"steering.ackermann_fraction=1"}, 1);
    mbd_state s = steady(&c, 360, 10);
    double t = 1.45, L = 2.60;
    cr_expect(fabs(1 / tan(s.delta_right) - 1 / tan(s.delta_left) - t / L) < 1e-12,
              "left turn: right wheel is outer");
    mbd_config_free(&c);
}

Test(vehicle, measured_loads_win_and_are_marked)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    int k = mbd_case_find(&c, "right_480_measured");
    mbd_state s;
    cr_assert(k >= 0);
    cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[k], &s, NULL), SQ_OK);
    cr_expect(s.wheel[MBD_FL].measured && s.wheel[MBD_FR].measured);
    cr_expect(!s.wheel[MBD_RL].measured && !s.wheel[MBD_RR].measured);
    cr_expect_eq(s.wheel[MBD_FL].F[2], 4040);
    cr_expect_eq(s.wheel[MBD_FR].M[0], 810);
    mbd_config_free(&c);
}

/* The ramp-steer response settles on the steady state of the same case. */
Test(vehicle, transient_settles_on_the_steady_state, .timeout = 120)
{
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_history h;
    mbd_state s;
    size_t e;
    cr_assert_eq(mbd_vehicle_transient(&c, &h, NULL), SQ_OK);
    cr_assert_eq(mbd_vehicle_steady(&c, &c.cases[c.tr.case_index], &s, NULL), SQ_OK);
    e = h.n - 1;
    cr_expect(fabs(h.y[4 * e + 1] - s.r) < 0.005 * fabs(s.r), "r %g vs %g", h.y[4 * e + 1], s.r);
    cr_expect(fabs(h.y[4 * e + 2] - s.phi) < 0.005 * fabs(s.phi), "phi %g vs %g", h.y[4 * e + 2], s.phi);
    cr_expect(fabs(h.ay[e] - s.ay) < 0.005 * fabs(s.ay));
    cr_expect(fabs(h.ltr[e] - s.ltr) < 0.005 * fabs(s.ltr));
    mbd_history_free(&h);
    mbd_config_free(&c);
}

struct bad { const char *set, *expect; };
static const struct bad bad_cases[] = {
    {"vehicle.mass_kg=-1300", "--set vehicle.mass_kg: vehicle.mass_kg = -1300, expected in (0, 100000]"},
    {"vehicle.track_front_m=0", "vehicle.track_front_m = 0, expected in (0, 5]"},
    {"vehicle.cg_height_m=12", "vehicle.cg_height_m = 12, expected in (0, 3]"},
    {"vehicle.cg_height_m=2.5", "--set vehicle.cg_height_m: vehicle.cg_height_m = 2.5, expected <= the mean track"},
    {"vehicle.sprung_mass_kg=1400", "--set vehicle.sprung_mass_kg: vehicle.sprung_mass_kg = 1400, expected < vehicle.mass_kg"},
    {"vehicle.cg_to_front_axle_m=3", "vehicle.cg_to_front_axle_m = 3, expected < vehicle.wheelbase_m"},
    {"transient.case=nosuch", "--set transient.case: transient.case = nosuch, expected the name of a load case"},
    {"cases.1.name=straight", "cases[1].name = straight, expected a unique name"},
    {"vehicle.wheelbase=2.6", "unknown key path (no key vehicle.wheelbase in the vehicle schema)"},
    {"cases.0.measured_wheel_loads.front_left=[1,2,3]", "cases[0].measured_wheel_loads.front_left = 3 values, expected a list of 6 numbers"},
    {"roll.stiffness_front_Nm_per_deg=10", "expected front + rear > m2 g h"},
};

Test(vehicle, bad_vehicle_data_is_rejected_with_its_location)
{
    size_t i;
    for (i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        mbd_config c;
        sq_error e;
        char msg[1024];
        const char *sets[2] = {bad_cases[i].set, "roll.stiffness_rear_Nm_per_deg=0"};
        int n = strstr(bad_cases[i].set, "roll.") ? 2 : 1;
        sq_error_clear(&e);
        cr_expect_eq(mbd_config_load(TH_VEHICLE, sets, n, &c, &e), SQ_ERR_INPUT, "case %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, bad_cases[i].expect) != NULL, "case %zu:\n  got      %s\n  expected %s",
                  i, msg, bad_cases[i].expect);
    }
}

Test(vehicle, missing_key_is_named_with_its_section)
{
    char *buf = th_read(TH_VEHICLE), *p, out[16384];
    mbd_config c;
    sq_error e;
    sq_doc *d = NULL;
    char msg[1024];
    cr_assert_not_null(buf);
    p = strstr(buf, "  wheelbase_m:");
    cr_assert_not_null(p);
    snprintf(out, sizeof out, "%.*s%s", (int)(p - buf), buf, strchr(p, '\n') + 1);
    sq_error_clear(&e);
    cr_assert_eq(sq_doc_load_string(out, "v.yaml", &d, &e), SQ_OK);
    memset(&c, 0, sizeof c);
    cr_expect_eq(sq_schema_fill(&mbd_vehicle_schema, sq_doc_root(d), "", &c, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "v.yaml:8:3: vehicle.wheelbase_m: missing required key") != NULL, "%s", msg);
    sq_schema_free(&mbd_vehicle_schema, &c);
    sq_doc_free(&d);
    free(buf);
}

/* A check across keys points at the key in the file. */
Test(vehicle, cross_key_check_points_at_the_file_line)
{
    char *buf = th_read(TH_VEHICLE), *p, out[16384], path[64], msg[1024];
    mbd_config c;
    sq_error e;
    FILE *f;
    cr_assert_not_null(buf);
    p = strstr(buf, "sprung_mass_kg: 1140");
    cr_assert_not_null(p);
    snprintf(out, sizeof out, "%.*ssprung_mass_kg: 1400%s", (int)(p - buf), buf, p + 20);
    snprintf(path, sizeof path, "/tmp/squeal_veh_%d.yaml", (int)getpid());
    f = fopen(path, "w");
    fputs(out, f);
    fclose(f);
    sq_error_clear(&e);
    cr_expect_eq(mbd_config_load(path, NULL, 0, &c, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, ".yaml:9:19: vehicle.sprung_mass_kg = 1400, expected < vehicle.mass_kg") != NULL, "%s", msg);
    remove(path);
    free(buf);
}
