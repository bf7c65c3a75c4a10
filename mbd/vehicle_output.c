/* vehicle_output.c: the vehicle stage's JSON ("squeal.vehicle/1"), CSV tables and plots (LTR and
 * roll against steering-wheel angle, the transient steer response). */
#include "mbd.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const comp[6] = {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"};

void mbd_vehicle_json(const mbd_config *cfg, const mbd_state *st, const int *idx, int n,
                      sq_json *j)
{
    int i, w, k;
    sq_json_object_begin(j, NULL);
    sq_json_header(j, "squeal.vehicle/1");
    sq_json_str(j, "wheel_load_axes",
                "ISO 8855 wheel axes (x along the wheel heading, y left, z up); load of the road "
                "on the wheel, moved to the wheel centre");
    sq_json_str(j, "roll_angle_sign", "> 0: right side down (ISO)");
    sq_json_array_begin(j, "cases");
    for (i = 0; i < n; i++) {
        const mbd_case *c = &cfg->cases[idx[i]];
        const mbd_state *s = &st[i];
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", c->name);
        sq_json_num(j, "steering_wheel_angle_deg", c->steering_wheel_angle_deg);
        sq_json_num(j, "speed_kmh", c->speed_kmh);
        sq_json_num(j, "brake_pressure_MPa", c->brake_pressure_MPa);
        sq_json_object_begin(j, "road_wheel_angle_deg");
        sq_json_num(j, "left", s->delta_left / SQ_DEG);
        sq_json_num(j, "right", s->delta_right / SQ_DEG);
        sq_json_object_end(j);
        sq_json_num(j, "lateral_acceleration_mps2", s->ay);
        sq_json_num(j, "yaw_rate_deg_per_s", s->r / SQ_DEG);
        sq_json_num(j, "roll_angle_deg", s->phi / SQ_DEG);
        sq_json_num(j, "deceleration_mps2", -s->ax);
        sq_json_num(j, "ltr", s->ltr);
        sq_json_num(j, "ltr_roll", s->ltr_roll);
        sq_json_num(j, "ltr_roll_exact", s->ltr_roll_exact);
        if (s->wheel[MBD_FL].measured && s->wheel[MBD_FR].measured)
            sq_json_num(j, "ltr_measured_front",
                        (s->wheel[MBD_FR].F[2] - s->wheel[MBD_FL].F[2]) /
                            (s->wheel[MBD_FR].F[2] + s->wheel[MBD_FL].F[2]));
        sq_json_num(j, "brake_torque_front_Nm", s->brake_torque_front);
        sq_json_num(j, "brake_torque_rear_Nm", s->brake_torque_rear);
        sq_json_object_begin(j, "wheel_loads");
        for (w = 0; w < MBD_NWHEELS; w++) {
            sq_json_object_begin(j, mbd_wheel_names[w]);
            for (k = 0; k < 3; k++) sq_json_num(j, comp[k], s->wheel[w].F[k]);
            for (k = 0; k < 3; k++) sq_json_num(j, comp[3 + k], s->wheel[w].M[k]);
            sq_json_str(j, "source", s->wheel[w].measured ? "measured" : "model");
            sq_json_object_end(j);
        }
        sq_json_object_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_config(j, "config", &mbd_vehicle_schema, cfg);
    sq_json_object_end(j);
}

static int write_csv(const char *dir, const char *name, sq_csv *c, sq_error *err)
{
    char path[4096];
    int rc = sq_path_join(path, sizeof path, dir, name, err);
    if (rc == SQ_OK) rc = sq_csv_write(c, path, err);
    sq_csv_free(c);
    return rc;
}

int mbd_vehicle_write_outputs(const char *dir, const mbd_config *cfg, const mbd_state *st,
                              const int *idx, int n, const mbd_history *h, const char *json,
                              sq_error *err)
{
    char path[4096];
    sq_csv c;
    int i, w, k, rc;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "vehicle.json", err)) != SQ_OK) return rc;
    if ((rc = sq_file_write_atomic(path, json, json ? strlen(json) : 0, err)) != SQ_OK) return rc;
    sq_csv_init(&c, "case,steering_wheel_angle_deg,road_wheel_left_deg,road_wheel_right_deg,"
                    "lateral_acceleration_mps2,yaw_rate_deg_per_s,roll_angle_deg,ltr,ltr_roll,"
                    "ltr_roll_exact");
    for (i = 0; i < n; i++) {
        const mbd_state *s = &st[i];
        sq_csv_str(&c, cfg->cases[idx[i]].name);
        sq_csv_num(&c, cfg->cases[idx[i]].steering_wheel_angle_deg);
        sq_csv_num(&c, s->delta_left / SQ_DEG);
        sq_csv_num(&c, s->delta_right / SQ_DEG);
        sq_csv_num(&c, s->ay);
        sq_csv_num(&c, s->r / SQ_DEG);
        sq_csv_num(&c, s->phi / SQ_DEG);
        sq_csv_num(&c, s->ltr);
        sq_csv_num(&c, s->ltr_roll);
        sq_csv_num(&c, s->ltr_roll_exact);
        sq_csv_endrow(&c);
    }
    if ((rc = write_csv(dir, "vehicle_cases.csv", &c, err)) != SQ_OK) return rc;
    sq_csv_init(&c, "case,wheel,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,source");
    for (i = 0; i < n; i++)
        for (w = 0; w < MBD_NWHEELS; w++) {
            sq_csv_str(&c, cfg->cases[idx[i]].name);
            sq_csv_str(&c, mbd_wheel_names[w]);
            for (k = 0; k < 3; k++) sq_csv_num(&c, st[i].wheel[w].F[k]);
            for (k = 0; k < 3; k++) sq_csv_num(&c, st[i].wheel[w].M[k]);
            sq_csv_str(&c, st[i].wheel[w].measured ? "measured" : "model");
            sq_csv_endrow(&c);
        }
    if ((rc = write_csv(dir, "vehicle_wheel_loads.csv", &c, err)) != SQ_OK) return rc;
    { /* LTR and roll against steering-wheel angle (cases without measured loads) */
        double *buf = sq_malloc(5 * (size_t)(n ? n : 1) * sizeof *buf);
        double *x = buf, *l1 = buf + n, *l2 = buf + 2 * n, *l3 = buf + 3 * n, *ro = buf + 4 * n;
        int m = 0;
        rp_series s1[3], s2[1];
        rp_panel p[2];
        if (!buf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        for (i = 0; i < n; i++) {
            if (st[i].wheel[MBD_FL].measured || st[i].wheel[MBD_FR].measured) continue;
            x[m] = cfg->cases[idx[i]].steering_wheel_angle_deg;
            l1[m] = st[i].ltr;
            l2[m] = st[i].ltr_roll;
            l3[m] = st[i].ltr_roll_exact;
            ro[m] = st[i].phi / SQ_DEG;
            m++;
        }
        s1[0] = (rp_series){"LTR from tyre loads (eq. 3)", x, l1, (size_t)m, 1, "linespoints pt 7 lw 2", NULL};
        s1[1] = (rp_series){"LTR from roll states, small angle (eq. 5)", x, l2, (size_t)m, 1, "linespoints pt 6 lw 1", NULL};
        s1[2] = (rp_series){"LTR from roll states, exact (eq. 4)", x, l3, (size_t)m, 1, "points pt 2 ps 1.5", NULL};
        s2[0] = (rp_series){"roll angle", x, ro, (size_t)m, 1, "linespoints pt 7 lw 2", NULL};
        p[0] = (rp_panel){"Load transfer ratio against steering-wheel angle (> 0: load to the right)",
                          "steering-wheel angle [deg] (> 0 left)", "LTR [-]", 0, s1, 3, 1, 0, NULL};
        p[1] = (rp_panel){"Roll angle (> 0: right side down)", "steering-wheel angle [deg] (> 0 left)",
                          "roll [deg]", 0, s2, 1, 1, 0, NULL};
        rc = sq_path_join(path, sizeof path, dir, "vehicle_ltr_roll.png", err);
        if (rc == SQ_OK && m > 0) rc = rp_plot(path, p, 2, 1000, 800, err);
        sq_free(buf);
        if (rc != SQ_OK) return rc;
    }
    if (h && h->n) {
        size_t q;
        double *buf = sq_malloc(3 * h->n * sizeof *buf);
        rp_series a[1], b[1], c3[1], d[2];
        rp_panel p[4];
        char title[160];
        if (!buf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        sq_csv_init(&c, "t_s,steering_wheel_deg,lateral_velocity_mps,yaw_rate_deg_per_s,"
                        "roll_deg,roll_rate_deg_per_s,lateral_acceleration_mps2,ltr");
        for (q = 0; q < h->n; q++) {
            buf[q] = h->y[4 * q + 1] / SQ_DEG;
            buf[h->n + q] = h->y[4 * q + 2] / SQ_DEG;
            sq_csv_num(&c, h->t[q]);
            sq_csv_num(&c, h->sw[q]);
            sq_csv_num(&c, h->y[4 * q]);
            sq_csv_num(&c, h->y[4 * q + 1] / SQ_DEG);
            sq_csv_num(&c, h->y[4 * q + 2] / SQ_DEG);
            sq_csv_num(&c, h->y[4 * q + 3] / SQ_DEG);
            sq_csv_num(&c, h->ay[q]);
            sq_csv_num(&c, h->ltr[q]);
            sq_csv_endrow(&c);
        }
        if ((rc = write_csv(dir, "vehicle_transient.csv", &c, err)) != SQ_OK) {
            sq_free(buf);
            return rc;
        }
        snprintf(title, sizeof title, "Steer input (ramp %.2g s to %.0f deg) at %s",
                 cfg->tr.ramp_s, cfg->tr.steering_wheel_angle_deg,
                 cfg->cases[cfg->tr.case_index].name);
        d[0] = (rp_series){"steering-wheel angle [deg]", h->t, h->sw, h->n, 1, "lines lw 2", NULL};
        a[0] = (rp_series){"yaw rate", h->t, buf, h->n, 1, "lines lw 2", NULL};
        b[0] = (rp_series){"lateral acceleration", h->t, h->ay, h->n, 1, "lines lw 2", NULL};
        c3[0] = (rp_series){"roll angle", h->t, buf + h->n, h->n, 1, "lines lw 2", NULL};
        d[1] = (rp_series){"LTR x 1000", h->t, buf + 2 * h->n, h->n, 1, "lines lw 2", NULL};
        for (q = 0; q < h->n; q++) buf[2 * h->n + q] = 1000 * h->ltr[q];
        p[0] = (rp_panel){title, "time [s]", "[deg], [-]", 0, d, 2, 1, 0, NULL};
        p[1] = (rp_panel){"Yaw rate", "time [s]", "yaw rate [deg/s]", 0, a, 1, 1, 0, NULL};
        p[2] = (rp_panel){"Lateral acceleration", "time [s]", "a_{y} [m/s^2]", 0, b, 1, 1, 0, NULL};
        p[3] = (rp_panel){"Roll angle", "time [s]", "roll [deg]", 0, c3, 1, 1, 0, NULL};
        rc = sq_path_join(path, sizeof path, dir, "vehicle_transient.png", err);
        if (rc == SQ_OK) rc = rp_plot(path, p, 4, 1000, 1200, err);
        sq_free(buf);
        if (rc != SQ_OK) return rc;
    }
    return SQ_OK;
}
