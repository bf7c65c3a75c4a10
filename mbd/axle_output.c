/* axle_output.c: JSON ("squeal.mbd/1", "squeal.kc/1") and CSV/PNG outputs of the axle stage,
 * with seed 001 Table 2 beside ours. */
#include "mbd.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* seed 001 Table 2: left corner at 480 deg right turn, 10 r/min: X Y Z (mm), Rx Ry Rz (rad) for
 * lca_front, lca_outer, lca_rear, strut_spring, strut_damping, strut_knuckle */
static const int t2_points[6] = {MBD_P_LCA_FRONT, MBD_P_LCA_OUTER, MBD_P_LCA_REAR,
                                 MBD_P_STRUT_SPRING, MBD_P_STRUT_DAMPING, MBD_P_STRUT_KNUCKLE};
static const double t2[6][6] = {
    {-2.3982, -0.7266, 0.061, -0.01756, -0.00011, -0.01337},
    {-6.7473, -0.6561, 6.1145, -0.01817, -0.00371, -0.01574},
    {-2.2725, -3.4505, -0.3311, -0.01832, 0.000306, -0.01043},
    {13.0352, -3.5987, 4.8305, -0.0429, -0.09563, -0.4563},
    {26.2526, -7.7315, 4.447, -0.0429, -0.09563, -0.4563},
    {2.8734, -2.1511, 5.4883, -0.0429, -0.09563, -0.4563}};

void mbd_point_total(const mbd_corner_result *o, int p, double *u, double *rot)
{
    int k;
    for (k = 0; k < 3; k++) {
        u[k] = o->u_rigid[p][k] + o->u_el[p][k];
        rot[k] = o->rot_rigid[p][k] + o->rot_el[p][k];
    }
}

void mbd_axle_json(const mbd_axle_result *r, sq_json *j)
{
    int s, p;
    static const char *const sides[2] = {"left", "right"};
    sq_json_num(j, "residual_force_N", r->residual_force);
    sq_json_num(j, "residual_moment_Nm", r->residual_moment);
    sq_json_int(j, "steps", r->steps);
    sq_json_num(j, "rack_travel_mm", 1e3 * r->rack_travel);
    sq_json_num(j, "rack_force_N", r->rack_force);
    for (s = 0; s < 2; s++) {
        const mbd_corner_result *o = &r->side[s];
        sq_json_object_begin(j, sides[s]);
        sq_json_num(j, "road_wheel_angle_deg", o->toe / SQ_DEG);
        sq_json_num(j, "camber_deg", o->camber / SQ_DEG);
        sq_json_num(j, "spring_force_N", o->spring_force);
        sq_json_object_begin(j, "knuckle_pose");
        {
            double wc[3];
            int k;
            for (k = 0; k < 3; k++) wc[k] = 1e3 * o->u_rigid[MBD_P_WHEEL_CENTRE][k];
            sq_json_nums(j, "wheel_centre_displacement_mm", wc, 3);
        }
        sq_json_nums(j, "rotation_rad", o->knuckle_rot, 3);
        sq_json_object_end(j);
        sq_json_array_begin(j, "points");
        for (p = 0; p < MBD_NPOINTS; p++) {
            double u[3], rot[3], mm[3], el[3];
            int k;
            mbd_point_total(o, p, u, rot);
            sq_json_object_begin(j, NULL);
            sq_json_str(j, "name", mbd_point_names[p]);
            sq_json_nums(j, "position_m", o->p0[p], 3);
            for (k = 0; k < 3; k++) mm[k] = 1e3 * u[k];
            sq_json_nums(j, "displacement_mm", mm, 3);
            sq_json_nums(j, "rotation_rad", rot, 3);
            for (k = 0; k < 3; k++) el[k] = 1e3 * o->u_el[p][k];
            sq_json_nums(j, "elastic_displacement_mm", el, 3);
            sq_json_nums(j, "elastic_rotation_rad", o->rot_el[p], 3);
            sq_json_nums(j, "force_N", o->wrench[p], 3);
            sq_json_nums(j, "moment_Nm", o->wrench[p] + 3, 3);
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        sq_json_object_end(j);
    }
}

int mbd_table2_csv(const char *path, const mbd_axle_result *r, sq_error *err)
{
    sq_csv c;
    static const char *const rows[6] = {"X_mm", "Y_mm", "Z_mm", "Rx_rad", "Ry_rad", "Rz_rad"};
    int i, q, rc;
    sq_csv_init(&c, "component,lca_front,lca_front_seed,lca_outer,lca_outer_seed,lca_rear,"
                    "lca_rear_seed,strut_spring,strut_spring_seed,strut_damping,strut_damping_seed,"
                    "strut_knuckle,strut_knuckle_seed");
    for (i = 0; i < 6; i++) {
        sq_csv_str(&c, rows[i]);
        for (q = 0; q < 6; q++) {
            double u[3], rot[3];
            mbd_point_total(&r->side[0], t2_points[q], u, rot);
            sq_csv_num(&c, i < 3 ? 1e3 * u[i] : rot[i - 3]);
            sq_csv_num(&c, t2[q][i]);
        }
        sq_csv_endrow(&c);
    }
    rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    return rc;
}

void mbd_kc_json(const mbd_kc *k, sq_json *j)
{
    sq_json_num(j, "roll_stiffness_Nm_per_deg", k->roll_stiffness * SQ_DEG);
    sq_json_object_begin(j, "vertical_rate_N_per_mm");
    sq_json_num(j, "left", k->vertical_rate[0] * 1e-3);
    sq_json_num(j, "right", k->vertical_rate[1] * 1e-3);
    sq_json_object_end(j);
    sq_json_object_begin(j, "steering_ratio");
    sq_json_num(j, "left", k->steering_ratio[0]);
    sq_json_num(j, "right", k->steering_ratio[1]);
    sq_json_object_end(j);
    sq_json_object_begin(j, "ackermann");
    sq_json_num(j, "steering_wheel_angle_deg", k->ackermann_swa_deg);
    sq_json_num(j, "left_deg", k->ackermann_deg[0]);
    sq_json_num(j, "right_deg", k->ackermann_deg[1]);
    sq_json_object_end(j);
    sq_json_num(j, "lateral_force_compliance_steer_deg_per_kN", k->lat_compliance_steer / SQ_DEG * 1e3);
    sq_json_num(j, "aligning_torque_compliance_steer_deg_per_100Nm", k->at_compliance_steer / SQ_DEG * 100);
    sq_json_object_begin(j, "wheel_centre_compliance_mm_per_kN"); /* a force at the centre, fore-aft / lateral */
    sq_json_num(j, "longitudinal_left", k->long_compliance[0] * 1e6);
    sq_json_num(j, "longitudinal_right", k->long_compliance[1] * 1e6);
    sq_json_num(j, "lateral_left", k->lat_compliance[0] * 1e6);
    sq_json_num(j, "lateral_right", k->lat_compliance[1] * 1e6);
    sq_json_object_end(j);
    if (k->flex_done) { /* mbd_kc_flexible: the same wheel centre on the flexible parts */
        sq_json_object_begin(j, "wheel_centre_flexible");
        sq_json_str(j, "knuckle", k->flex_condensed ? "condensed_file" : "beam_frame");
        sq_json_num(j, "vertical_rate_left_N_per_mm", k->flex_vertical_rate[0] * 1e-3);
        sq_json_num(j, "vertical_rate_right_N_per_mm", k->flex_vertical_rate[1] * 1e-3);
        sq_json_num(j, "longitudinal_left_mm_per_kN", k->flex_long_compliance[0] * 1e6);
        sq_json_num(j, "longitudinal_right_mm_per_kN", k->flex_long_compliance[1] * 1e6);
        sq_json_num(j, "lateral_left_mm_per_kN", k->flex_lat_compliance[0] * 1e6);
        sq_json_num(j, "lateral_right_mm_per_kN", k->flex_lat_compliance[1] * 1e6);
        sq_json_object_end(j);
    }
    sq_json_num(j, "design_wheel_load_N", k->wheel_load);
    sq_json_object_begin(j, "seed001_table4_test");
    sq_json_num(j, "roll_stiffness_Nm_per_deg", 1221.62);
    sq_json_num(j, "vertical_rate_left_N_per_mm", 77.2);
    sq_json_num(j, "vertical_rate_right_N_per_mm", 72.5);
    sq_json_num(j, "steering_ratio", 0.06);
    sq_json_object_end(j);
}

int mbd_kc_outputs(const char *dir, const mbd_kc *k, const char *json, sq_error *err)
{
    char path[4096];
    sq_csv c;
    int i, rc;
    double tr[41], toe[41], cam[41];
    rp_series s1[1], s2[1];
    rp_panel p[2];
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "kc.json", err)) != SQ_OK) return rc;
    if ((rc = sq_file_write_atomic(path, json, strlen(json), err)) != SQ_OK) return rc;
    sq_csv_init(&c, "wheel_travel_mm,toe_deg,camber_deg");
    for (i = 0; i < k->n_travel; i++) {
        tr[i] = 1e3 * k->travel[i];
        toe[i] = k->toe_travel[i] / SQ_DEG;
        cam[i] = k->camber_travel[i] / SQ_DEG;
        sq_csv_num(&c, tr[i]);
        sq_csv_num(&c, toe[i]);
        sq_csv_num(&c, cam[i]);
        sq_csv_endrow(&c);
    }
    rc = sq_path_join(path, sizeof path, dir, "kc_travel.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    if (rc != SQ_OK) return rc;
    s1[0] = (rp_series){"toe (left wheel, > 0 left)", tr, toe, (size_t)k->n_travel, 1, "linespoints pt 7 lw 2", NULL};
    s2[0] = (rp_series){"camber (left wheel, > 0 top out)", tr, cam, (size_t)k->n_travel, 1, "linespoints pt 7 lw 2", NULL};
    p[0] = (rp_panel){"Bump steer: toe against parallel wheel travel", "wheel-centre travel [mm] (> 0 up)", "toe [deg]", 0, s1, 1, 1, 0, NULL};
    p[1] = (rp_panel){"Camber against parallel wheel travel", "wheel-centre travel [mm] (> 0 up)", "camber [deg]", 0, s2, 1, 1, 0, NULL};
    rc = sq_path_join(path, sizeof path, dir, "kc_travel.png", err);
    if (rc == SQ_OK) rc = rp_plot(path, p, 2, 900, 800, err);
    return rc;
}
