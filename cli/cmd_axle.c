/* cmd_axle.c: `squeal mbd` (the McPherson axle under each load case) and `squeal kc` (its K&C). */
#include "cli.h"
#include "../mbd/mbd.h"
#include "../bridge/br.h"

#include <stdio.h>
#include <string.h>

int cmd_mbd(const cli_opts *o)
{
    mbd_config cfg;
    mbd_axle_result *res = NULL;
    br_case *bc = NULL;
    br_suspension *sus = NULL;
    int idx[MBD_MAX_CASES], n = 0, i, rc;
    sq_error err;
    sq_json j;
    sq_error_clear(&err);
    if ((rc = mbd_config_load(o->pos[0], o->sets, o->nsets, &cfg, &err)) != SQ_OK) return cli_fail(&err, rc);
    if ((rc = mbd_case_select(&cfg, o->case_name, idx, &n, &err)) != SQ_OK) {
        mbd_config_free(&cfg);
        return cli_fail(&err, rc);
    }
    res = sq_calloc((size_t)n, sizeof *res);
    bc = sq_calloc((size_t)n, sizeof *bc);
    sus = o->out ? sq_calloc((size_t)n, sizeof *sus) : NULL;
    if (!res || !bc || (o->out && !sus)) {
        sq_free(res);
        sq_free(bc);
        sq_free(sus);
        mbd_config_free(&cfg);
        return cli_fail(NULL, SQ_ERR_NOMEM);
    }
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, "squeal.mbd/1");
    sq_json_str(&j, "frame", "ISO 8855 vehicle axes; displacements from the design position; rotation vectors");
    sq_json_array_begin(&j, "cases");
    for (i = 0; i < n; i++) {
        const mbd_case *c = &cfg.cases[idx[i]];
        mbd_state st;
        mbd_axle_input in;
        if ((rc = mbd_vehicle_steady(&cfg, c, &st, &err)) != SQ_OK) goto done;
        mbd_axle_input_of(&st, c->steering_wheel_angle_deg, &in);
        if (!o->quiet) fprintf(stderr, "squeal: mbd: case %s (%d of %d) ...\n", c->name, i + 1, n);
        if ((rc = mbd_axle_equilibrium(&cfg, &in, &res[i], &err)) != SQ_OK) goto done;
        if ((rc = br_case_from_axle(c->name, c->steering_wheel_angle_deg, st.wheel[0].measured, &in,
                                    &res[i], &bc[i], &err)) != SQ_OK)
            goto done;
        if (sus) { /* the suspension seen from each knuckle (the links' rig: ~1.5 s a side) */
            int sd;
            snprintf(sus[i].name, sizeof sus[i].name, "%s", c->name);
            sus[i].steering_wheel_angle_deg = c->steering_wheel_angle_deg;
            for (sd = 0; sd < 2; sd++) {
                if ((rc = mbd_axle_links(&cfg, &in, sd, 1, &sus[i].side[sd], &err)) != SQ_OK) goto done;
                sus[i].have[sd] = 1;
            }
        }
        sq_json_object_begin(&j, NULL);
        sq_json_str(&j, "name", c->name);
        sq_json_num(&j, "steering_wheel_angle_deg", c->steering_wheel_angle_deg);
        sq_json_str(&j, "loads_source", st.wheel[0].measured ? "measured" : "model");
        mbd_axle_json(&res[i], &j);
        sq_json_object_end(&j);
    }
    sq_json_array_end(&j);
    sq_json_config(&j, "config", &mbd_vehicle_schema, &cfg);
    sq_json_object_end(&j);
    if (!sq_json_text(&j)) {
        rc = sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if (o->out) {
        char path[4096];
        int t2 = -1;
        if ((rc = sq_mkdir_p(o->out, &err)) != SQ_OK) goto done;
        if ((rc = sq_path_join(path, sizeof path, o->out, "mbd.json", &err)) != SQ_OK) goto done;
        if ((rc = sq_file_write_atomic(path, sq_json_text(&j), strlen(sq_json_text(&j)), &err)) != SQ_OK) goto done;
        for (i = 0; i < n; i++) /* the seed's case: 480 deg right, measured loads preferred */
            if (cfg.cases[idx[i]].steering_wheel_angle_deg == -480 &&
                (t2 < 0 || cfg.cases[idx[i]].n_measured[0] == 6))
                t2 = i;
        if ((rc = sq_path_join(path, sizeof path, o->out, "mbd.bridge", &err)) != SQ_OK) goto done;
        if ((rc = br_write(path, bc, n, &err)) != SQ_OK) goto done;
        if ((rc = sq_path_join(path, sizeof path, o->out, "mbd.suspension", &err)) != SQ_OK) goto done;
        if ((rc = br_suspension_write(path, sus, n, &err)) != SQ_OK) goto done;
        if (t2 >= 0) {
            if ((rc = sq_path_join(path, sizeof path, o->out, "mbd_table2.csv", &err)) != SQ_OK) goto done;
            if ((rc = mbd_table2_csv(path, &res[t2], &err)) != SQ_OK) goto done;
        }
    }
    if (o->json) {
        fputs(sq_json_text(&j), stdout);
    } else {
        printf("squeal mbd: %d case%s (left corner; displacement mm, rotation rad, vehicle frame)\n", n, n == 1 ? "" : "s");
        for (i = 0; i < n; i++) {
            int p;
            printf("\n  %s: road-wheel angles %.2f / %.2f deg, residual %.2g N, %.2g N m\n", cfg.cases[idx[i]].name,
                   res[i].side[0].toe / SQ_DEG, res[i].side[1].toe / SQ_DEG, res[i].residual_force, res[i].residual_moment);
            printf("  %-20s %9s %9s %9s %9s %9s %9s\n", "point", "X", "Y", "Z", "Rx", "Ry", "Rz");
            for (p = 0; p < MBD_NPOINTS; p++) {
                double u[3], r[3];
                mbd_point_total(&res[i].side[0], p, u, r);
                printf("  %-20s %9.3f %9.3f %9.3f %9.5f %9.5f %9.5f\n", mbd_point_names[p], 1e3 * u[0], 1e3 * u[1], 1e3 * u[2], r[0], r[1], r[2]);
            }
        }
    }
done:
    sq_json_free(&j);
    sq_free(res);
    sq_free(bc);
    sq_free(sus);
    mbd_config_free(&cfg);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}

int cmd_kc(const cli_opts *o)
{
    mbd_config cfg;
    mbd_kc kc;
    sq_error err;
    sq_json j;
    sq_progress prog = {cli_progress, (void *)o};
    int rc;
    sq_error_clear(&err);
    if ((rc = mbd_config_load(o->pos[0], o->sets, o->nsets, &cfg, &err)) != SQ_OK) return cli_fail(&err, rc);
    if ((rc = mbd_kc_run(&cfg, &kc, &prog, &err)) != SQ_OK || (rc = mbd_kc_flexible(&cfg, &kc, &err)) != SQ_OK) {
        mbd_config_free(&cfg);
        return cli_fail(&err, rc);
    }
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, "squeal.kc/1");
    mbd_kc_json(&kc, &j);
    sq_json_config(&j, "config", &mbd_vehicle_schema, &cfg);
    sq_json_object_end(&j);
    if (!sq_json_text(&j)) rc = sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK && o->out) rc = mbd_kc_outputs(o->out, &kc, sq_json_text(&j), &err);
    if (rc == SQ_OK) {
        if (o->json) fputs(sq_json_text(&j), stdout);
        else {
            printf("squeal kc: front axle on the K&C rig (design wheel load %.0f N)\n\n", kc.wheel_load);
            printf("  %-44s %10s %10s %12s\n", "", "left", "right", "seed test");
            printf("  %-44s %10.2f %10.2f %12s\n", "wheel-centre vertical rate [N/mm]", kc.vertical_rate[0] * 1e-3, kc.vertical_rate[1] * 1e-3, "77.2 / 72.5");
            printf("  %-44s %10.2f %10s %12s\n", "roll stiffness [N m/deg]", kc.roll_stiffness * SQ_DEG, "", "1221.62");
            printf("  %-44s %10.4f %10.4f %12s\n", "steering ratio (road wheel / steering wheel)", kc.steering_ratio[0], kc.steering_ratio[1], "0.06");
            printf("  %-44s %10.2f %10.2f\n", "road-wheel angles at 480 deg [deg]", kc.ackermann_deg[0], kc.ackermann_deg[1]);
            printf("  %-44s %10.4f %10.4f\n", "wheel-centre fore-aft compliance [mm/kN]", kc.long_compliance[0] * 1e6, kc.long_compliance[1] * 1e6);
            printf("  %-44s %10.4f %10.4f\n", "wheel-centre lateral compliance [mm/kN]", kc.lat_compliance[0] * 1e6, kc.lat_compliance[1] * 1e6);
            printf("  %-44s %10.4f\n", "lateral-force compliance steer [deg/kN]", kc.lat_compliance_steer / SQ_DEG * 1e3);
            printf("  %-44s %10.4f\n", "aligning-torque compliance steer [deg/100 N m]", kc.at_compliance_steer / SQ_DEG * 100);
            printf("\n  with the flexible parts (the links' beams; the knuckle's %s):\n",
                   kc.flex_condensed ? "condensed stiffness file" : "beam frame");
            printf("  %-44s %10.2f %10.2f\n", "wheel-centre vertical rate [N/mm]", kc.flex_vertical_rate[0] * 1e-3, kc.flex_vertical_rate[1] * 1e-3);
            printf("  %-44s %10.4f %10.4f\n", "wheel-centre fore-aft compliance [mm/kN]", kc.flex_long_compliance[0] * 1e6, kc.flex_long_compliance[1] * 1e6);
            printf("  %-44s %10.4f %10.4f\n", "wheel-centre lateral compliance [mm/kN]", kc.flex_lat_compliance[0] * 1e6, kc.flex_lat_compliance[1] * 1e6);
        }
    }
    sq_json_free(&j);
    mbd_config_free(&cfg);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}
