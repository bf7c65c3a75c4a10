/* case_json.c: a case's result (pl_case) as its squeal.case/1 file and back. The writer
 * serialises the struct; the reader fills the same fields (the attribution as its summary), so
 * the report of a resumed or distributed run is built from exactly what the cases computed. */
#include "pl_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const defl_key[4] = {"a_x1", "a_z1", "a_x2", "a_z2"};

void pl_pads_json(sq_json *j, const pl_pad *pad, int n)
{
    int i;
    sq_json_array_begin(j, "pads");
    for (i = 0; i < n; i++) {
        const pl_pad *p = &pad[i];
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", p->name);
        sq_json_num(j, "sq_Pa", p->sq);
        sq_json_num(j, "mean_pressure_Pa", p->mean_p);
        sq_json_num(j, "contact_ratio", p->cr);
        sq_json_num(j, "normal_force_N", p->fn);
        sq_json_num(j, "ears_axial_force_N", p->ears_axial);
        sq_json_nums(j, "centre_of_pressure_m", p->centre, 3);
        sq_json_num(j, "centre_tangential_mm", p->ct);
        sq_json_num(j, "centre_radial_mm", p->crad);
        sq_json_num(j, "nominal_area_m2", p->area);
        if (!isnan(p->tilt[0])) { /* the backplate against the friction ring under the pad */
            sq_json_num(j, "backplate_tilt_radial_rad", p->tilt[0]);
            sq_json_num(j, "backplate_tilt_tangential_rad", p->tilt[1]);
        }
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

void pl_joints_json(sq_json *j, const pl_joint *joint, int n)
{
    int i;
    sq_json_array_begin(j, "joints");
    for (i = 0; i < n; i++) {
        const pl_joint *q = &joint[i];
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", q->name);
        sq_json_str(j, "model", q->model);
        if (q->have_stats) {
            sq_json_num(j, "normal_force_N", q->fn);
            sq_json_num(j, "contact_ratio", q->cr);
            sq_json_num(j, "stick_ratio", q->stick);
            sq_json_nums(j, "tangential_force_N", q->traction, 3);
            sq_json_nums(j, "centre_of_force_m", q->centre, 3);
        }
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

void pl_energy_json(sq_json *j, const pl_energy *e, const char (*part)[32], int np, int npads)
{
    int p;
    sq_json_array_begin(j, "parts");
    for (p = 0; p < np; p++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "element_set", part[p]);
        sq_json_num(j, "kinetic_share", e->kin[p]);
        sq_json_num(j, "strain_share", e->strain[p]);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_num(j, "kinetic_share_rest", e->kin_rest);
    sq_json_num(j, "strain_share_rest", e->strain_rest);
    sq_json_nums(j, "friction_work_per_cycle_of_mode_energy", e->work, (size_t)(npads < FE_MAX_PADS ? npads : FE_MAX_PADS));
    sq_json_num(j, "damping_work_per_cycle_of_mode_energy", e->damping_work);
    sq_json_num(j, "growth_from_work_per_s", e->growth);
}

void pl_sparams_json(sq_json *j, const pl_sparam *sp, int n)
{
    int k;
    sq_json_array_begin(j, "sensitivity_parameters");
    for (k = 0; k < n; k++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", sp[k].name);
        sq_json_str(j, "unit", sp[k].unit);
        sq_json_num(j, "value", sp[k].value);
        sq_json_bool(j, "static_state_included", sp[k].statics);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

void pl_sens_json(sq_json *j, const pl_sens *e, const pl_sparam *sp, int n)
{
    int k;
    sq_json_array_begin(j, "sensitivities");
    for (k = 0; k < n; k++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "parameter", sp[k].name);
        sq_json_str(j, "unit", sp[k].unit);
        sq_json_num(j, "d_real_per_s", e->d_real[k]);
        sq_json_num(j, "d_freq_hz", e->d_freq[k]);
        sq_json_num(j, "step", e->step[k]);
        sq_json_num(j, "real_change_per_s", e->d_real[k] * e->step[k]);
        sq_json_num(j, "freq_change_hz", e->d_freq[k] * e->step[k]);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

void pl_case_json(const pl_case *c, sq_json *j)
{
    int i, k;
    sq_json_object_begin(j, NULL);
    sq_json_header(j, PL_CASE_FORMAT);
    sq_json_str(j, "name", c->name);
    sq_json_num(j, "steering_wheel_angle_deg", c->swa);
    sq_json_str(j, "loads_source", c->loads_source);
    sq_json_str(j, "side", c->side ? "right" : "left");
    sq_json_num(j, "speed_kmh", c->speed_kmh);
    sq_json_num(j, "brake_pressure_MPa", c->pressure_MPa);
    sq_json_bool(j, "from_mbd", c->from_mbd);
    sq_json_str(j, "cea_damping", c->damping);
    sq_json_warnings(j, "warnings", &c->warn);
    if (c->from_mbd) {
        sq_json_object_begin(j, "vehicle");
        sq_json_num(j, "ltr", c->ltr);
        sq_json_num(j, "ltr_roll", c->ltr_roll);
        sq_json_num(j, "roll_deg", c->roll_deg);
        sq_json_num(j, "lateral_acceleration_m_per_s2", c->ay);
        sq_json_num(j, "road_wheel_left_deg", c->road_wheel_deg[0]);
        sq_json_num(j, "road_wheel_right_deg", c->road_wheel_deg[1]);
        sq_json_object_end(j);
    }
    sq_json_array_begin(j, "connections");
    for (i = 0; i < c->nconn; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "coupling", c->coupling[i]);
        sq_json_nums(j, "displacement_m", c->conn_u[i], 3);
        sq_json_nums(j, "rotation_rad", c->conn_rot[i], 3);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    if (c->have_wheel) {
        sq_json_object_begin(j, "wheel_load");
        sq_json_str(j, "coupling", c->wheel_coupling);
        sq_json_nums(j, "force_N", c->wheel_F, 3);
        sq_json_nums(j, "moment_Nm", c->wheel_M, 3);
        sq_json_object_end(j);
    }
    sq_json_int(j, "dof", c->dof);
    sq_json_num(j, "clamp_force_N", c->clamp_force);
    sq_json_int(j, "real_modes", c->real_modes);
    sq_json_num(j, "real_modes_max_hz", c->real_modes_max_hz);
    sq_json_object_begin(j, "solution"); /* how the corner was solved (pipeline.reuse) */
    sq_json_str(j, "started_from", c->started_from);
    sq_json_str(j, "suspension", c->suspension);
    sq_json_str(j, "real_modes_method", c->modes_method);
    if (c->ritz_steps > 0) {
        sq_json_int(j, "subspace_steps", c->ritz_steps);
        sq_json_num(j, "subspace_worst_residual", c->ritz_residual);
    }
    sq_json_int(j, "contact_iterations", c->contact_iterations);
    sq_json_object_end(j);
    pl_pads_json(j, c->pad, c->npads);
    pl_joints_json(j, c->joint, c->njoints);
    sq_json_object_begin(j, "knuckle_deflection_rad");
    for (i = 0; i < 4; i++) sq_json_num(j, defl_key[i], c->defl[i]);
    sq_json_object_end(j);
    sq_json_array_begin(j, "cea");
    for (i = 0; i < c->nmu; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_num(j, "mu", c->mu[i]);
        sq_json_array_begin(j, "unstable");
        for (k = 0; k < c->nun[i]; k++) {
            sq_json_object_begin(j, NULL);
            sq_json_num(j, "freq_hz", c->un[i][k][0]);
            sq_json_num(j, "real_per_s", c->un[i][k][1]);
            sq_json_num(j, "damping_ratio", c->un[i][k][2]);
            sq_json_int(j, "mode_id", c->un_id[i][k]);
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_array_begin(j, "tracked_modes"); /* the unstable ones over the mu list */
    for (k = 0; k < c->ntracked; k++) {
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "mode_id", c->tr_id[k]);
        sq_json_array_begin(j, "path");
        for (i = 0; i < c->nmu; i++) {
            sq_json_object_begin(j, NULL);
            sq_json_num(j, "mu", c->mu[i]);
            sq_json_num(j, "freq_hz", c->tr[k][i][0]);
            sq_json_num(j, "real_per_s", c->tr[k][i][1]);
            sq_json_int(j, "coalesced_with", c->tr_coal[k][i]);
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_array_begin(j, "mode_energies"); /* the strongest unstable modes' */
    for (k = 0; k < c->nenergy; k++) {
        const pl_energy *e = &c->en[k];
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "mode_id", e->id);
        sq_json_num(j, "mu", e->mu);
        sq_json_num(j, "freq_hz", e->freq);
        sq_json_num(j, "real_per_s", e->real);
        pl_energy_json(j, e, (const char(*)[32])c->part, c->nparts, c->npads);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    pl_sparams_json(j, c->sp, c->nsparam);
    sq_json_array_begin(j, "mode_sensitivities"); /* the strongest unstable modes' */
    for (k = 0; k < c->nsens; k++) {
        const pl_sens *e = &c->se[k];
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "mode_id", e->id);
        sq_json_num(j, "mu", e->mu);
        sq_json_num(j, "freq_hz", e->freq);
        sq_json_num(j, "real_per_s", e->real);
        pl_sens_json(j, e, c->sp, c->nsparam);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    if (c->attr_full && c->corner)
        br_attribution_json(j, "attribution", c->corner, c->attr_full, c->attr_ref, 1e-3 * c->gravity_mrad,
                            c->corner_mass_kg);
    sq_json_object_end(j);
}

static double scalar(const sq_node *n, double dflt)
{
    char *end;
    double v;
    if (!n || n->kind != SQ_NODE_SCALAR || !n->text) return dflt;
    v = strtod(n->text, &end);
    return end == n->text ? dflt : v;
}

static double num(const sq_node *root, const char *path, double dflt)
{
    return scalar(sq_node_find(root, path), dflt);
}

static void text(const sq_node *root, const char *key, char *out, size_t n, const char *dflt)
{
    const sq_node *t = sq_node_get(root, key);
    snprintf(out, n, "%s", t && t->text ? t->text : dflt);
}

static void nums(const sq_node *root, const char *key, double *v, int n)
{
    const sq_node *a = sq_node_get(root, key);
    int i;
    for (i = 0; i < n; i++) v[i] = scalar(a && a->kind == SQ_NODE_SEQ && i < (int)a->n ? a->kids[i] : NULL, NAN);
}

static int seq_len(const sq_node *n, int max)
{
    int k = n && n->kind == SQ_NODE_SEQ ? (int)n->n : 0;
    return k > max ? max : k;
}

int pl_case_read(const char *casedir, pl_case *c, sq_error *err)
{
    char path[4096], key[128];
    sq_doc *doc = NULL;
    const sq_node *root, *a, *nm;
    int rc, p, i, k;
    memset(c, 0, sizeof *c);
    if ((rc = sq_pathf(path, sizeof path, err, "%s/case.json", casedir)) != SQ_OK) return rc;
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    root = sq_doc_root(doc);
    text(root, "name", c->name, sizeof c->name, "?");
    c->swa = num(root, "steering_wheel_angle_deg", 0);
    text(root, "loads_source", c->loads_source, sizeof c->loads_source, "model");
    text(root, "cea_damping", c->damping, sizeof c->damping, "not recorded");
    c->measured = !strcmp(c->loads_source, "measured");
    nm = sq_node_get(root, "side");
    c->side = nm && nm->text && !strcmp(nm->text, "right");
    c->speed_kmh = num(root, "speed_kmh", NAN);
    c->pressure_MPa = num(root, "brake_pressure_MPa", NAN);
    nm = sq_node_get(root, "from_mbd");
    c->from_mbd = nm && nm->text && !strcmp(nm->text, "true");
    a = sq_node_get(root, "warnings");
    for (i = 0; i < seq_len(a, 1 << 20); i++) {
        char wh[64], wt[320];
        text(a->kids[i], "where", wh, sizeof wh, "");
        text(a->kids[i], "what", wt, sizeof wt, "");
        sq_warn(&c->warn, (int)num(a->kids[i], "status", SQ_WARN_CHECK), wh, "%s", wt);
    }
    c->ltr = num(root, "vehicle.ltr", NAN);
    c->ltr_roll = num(root, "vehicle.ltr_roll", NAN);
    c->roll_deg = num(root, "vehicle.roll_deg", NAN);
    c->ay = num(root, "vehicle.lateral_acceleration_m_per_s2", NAN);
    c->road_wheel_deg[0] = num(root, "vehicle.road_wheel_left_deg", NAN);
    c->road_wheel_deg[1] = num(root, "vehicle.road_wheel_right_deg", NAN);
    a = sq_node_get(root, "connections");
    c->nconn = seq_len(a, FE_MAX_CONN);
    for (i = 0; i < c->nconn; i++) {
        text(a->kids[i], "coupling", c->coupling[i], sizeof c->coupling[i], "?");
        nums(a->kids[i], "displacement_m", c->conn_u[i], 3);
        nums(a->kids[i], "rotation_rad", c->conn_rot[i], 3);
    }
    if ((a = sq_node_get(root, "wheel_load")) != NULL) {
        c->have_wheel = 1;
        text(a, "coupling", c->wheel_coupling, sizeof c->wheel_coupling, "?");
        nums(a, "force_N", c->wheel_F, 3);
        nums(a, "moment_Nm", c->wheel_M, 3);
    }
    c->dof = (int)num(root, "dof", 0);
    c->clamp_force = num(root, "clamp_force_N", NAN);
    c->real_modes = (int)num(root, "real_modes", 0);
    c->real_modes_max_hz = num(root, "real_modes_max_hz", NAN);
    if ((a = sq_node_get(root, "solution")) != NULL) {
        text(a, "started_from", c->started_from, sizeof c->started_from, "");
        text(a, "suspension", c->suspension, sizeof c->suspension, "held");
        text(a, "real_modes_method", c->modes_method, sizeof c->modes_method, "");
        c->ritz_steps = (int)num(a, "subspace_steps", 0);
        c->ritz_residual = num(a, "subspace_worst_residual", 0);
        c->contact_iterations = (int)num(a, "contact_iterations", 0);
    }
    a = sq_node_get(root, "pads");
    c->npads = seq_len(a, PL_MAX_PADS);
    for (p = 0; p < c->npads; p++) {
        const sq_node *pd = a->kids[p];
        pl_pad *q = &c->pad[p];
        text(pd, "name", q->name, sizeof q->name, "pad");
        q->sq = num(pd, "sq_Pa", NAN);
        q->mean_p = num(pd, "mean_pressure_Pa", NAN);
        q->cr = num(pd, "contact_ratio", NAN);
        q->fn = num(pd, "normal_force_N", NAN);
        q->ears_axial = num(pd, "ears_axial_force_N", NAN);
        nums(pd, "centre_of_pressure_m", q->centre, 3);
        q->ct = num(pd, "centre_tangential_mm", NAN);
        q->crad = num(pd, "centre_radial_mm", NAN);
        q->area = num(pd, "nominal_area_m2", NAN);
        q->tilt[0] = num(pd, "backplate_tilt_radial_rad", NAN);
        q->tilt[1] = num(pd, "backplate_tilt_tangential_rad", NAN);
    }
    a = sq_node_get(root, "joints");
    c->njoints = seq_len(a, PL_MAX_JOINTS);
    for (i = 0; i < c->njoints; i++) {
        pl_joint *q = &c->joint[i];
        text(a->kids[i], "name", q->name, sizeof q->name, "?");
        text(a->kids[i], "model", q->model, sizeof q->model, "?");
        q->have_stats = sq_node_get(a->kids[i], "normal_force_N") != NULL;
        q->fn = num(a->kids[i], "normal_force_N", NAN);
        q->cr = num(a->kids[i], "contact_ratio", NAN);
        q->stick = num(a->kids[i], "stick_ratio", NAN);
        nums(a->kids[i], "tangential_force_N", q->traction, 3);
        nums(a->kids[i], "centre_of_force_m", q->centre, 3);
    }
    for (i = 0; i < 4; i++) {
        snprintf(key, sizeof key, "knuckle_deflection_rad.%s", defl_key[i]);
        c->defl[i] = num(root, key, NAN);
    }
    { /* the attribution against the reference case: its summary */
        const sq_node *at = sq_node_get(root, "attribution"), *parts = at ? sq_node_get(at, "parts") : NULL;
        static const char *const tail[3] = {"sum", "full", "gap"};
        int np = parts && parts->kind == SQ_NODE_SEQ ? (int)parts->n : 0;
        if (at && np <= PL_MAX_PARTS) {
            text(at, "reference", c->attr_ref, sizeof c->attr_ref, "?");
            c->nattr = np;
            for (i = 0; i < np + 3; i++) {
                const sq_node *e = i < np ? sq_node_get(parts->kids[i], "change") : sq_node_get(at, tail[i - np]);
                const sq_node *ps = e ? sq_node_get(e, "pads") : NULL;
                if (i < np) text(parts->kids[i], "input", c->attr_name[i], sizeof c->attr_name[i], "?");
                c->attr_changed[i] = e ? (int)num(e, "points_changed", 0) : 0;
                for (p = 0; p < PL_MAX_PADS; p++)
                    c->attr_dsq[i][p] = p < seq_len(ps, PL_MAX_PADS) ? num(ps->kids[p], "dsq_percent", NAN) : NAN;
            }
            c->gravity_mrad = 1e3 * num(at, "gravity_direction_change_rad", NAN);
            c->gravity_bound_N = num(at, "gravity_load_change_bound_N", NAN);
            c->corner_mass_kg = num(at, "corner_mass_kg", NAN);
        }
    }
    a = sq_node_get(root, "cea");
    c->nmu = seq_len(a, PL_MAX_MU);
    for (i = 0; i < c->nmu; i++) {
        const sq_node *e = a->kids[i], *u = sq_node_get(e, "unstable");
        c->mu[i] = num(e, "mu", NAN);
        c->nun[i] = seq_len(u, PL_MAX_UNSTABLE);
        for (k = 0; k < c->nun[i]; k++) {
            c->un[i][k][0] = num(u->kids[k], "freq_hz", NAN);
            c->un[i][k][1] = num(u->kids[k], "real_per_s", NAN);
            c->un[i][k][2] = num(u->kids[k], "damping_ratio", NAN);
            c->un_id[i][k] = (int)num(u->kids[k], "mode_id", 0);
        }
    }
    a = sq_node_get(root, "tracked_modes");
    c->ntracked = seq_len(a, PL_MAX_TRACKED);
    for (k = 0; k < c->ntracked; k++) {
        const sq_node *pth = sq_node_get(a->kids[k], "path");
        c->tr_id[k] = (int)num(a->kids[k], "mode_id", 0);
        for (i = 0; i < c->nmu; i++) {
            const sq_node *e = i < seq_len(pth, PL_MAX_MU) ? pth->kids[i] : NULL;
            c->tr[k][i][0] = e ? num(e, "freq_hz", NAN) : NAN;
            c->tr[k][i][1] = e ? num(e, "real_per_s", NAN) : NAN;
            c->tr_coal[k][i] = e ? (int)num(e, "coalesced_with", 0) : 0;
        }
    }
    a = sq_node_get(root, "mode_energies");
    c->nenergy = seq_len(a, PL_MAX_ENERGY);
    for (k = 0; k < c->nenergy; k++) {
        const sq_node *en = a->kids[k], *parts = sq_node_get(en, "parts");
        pl_energy *e = &c->en[k];
        int np = seq_len(parts, FE_MAX_ESETS);
        e->id = (int)num(en, "mode_id", 0);
        e->mu = num(en, "mu", NAN);
        e->freq = num(en, "freq_hz", NAN);
        e->real = num(en, "real_per_s", NAN);
        if (k == 0) c->nparts = np;
        for (p = 0; p < np; p++) {
            if (k == 0) text(parts->kids[p], "element_set", c->part[p], sizeof c->part[p], "?");
            e->kin[p] = num(parts->kids[p], "kinetic_share", NAN);
            e->strain[p] = num(parts->kids[p], "strain_share", NAN);
        }
        e->kin_rest = num(en, "kinetic_share_rest", NAN);
        e->strain_rest = num(en, "strain_share_rest", NAN);
        nums(en, "friction_work_per_cycle_of_mode_energy", e->work, c->npads < PL_MAX_PADS ? c->npads : PL_MAX_PADS);
        e->damping_work = num(en, "damping_work_per_cycle_of_mode_energy", 0);
        e->growth = num(en, "growth_from_work_per_s", num(en, "growth_from_friction_work_per_s", NAN)); /* the old name */
    }
    a = sq_node_get(root, "sensitivity_parameters");
    c->nsparam = seq_len(a, PL_MAX_SPARAM);
    for (k = 0; k < c->nsparam; k++) {
        text(a->kids[k], "name", c->sp[k].name, sizeof c->sp[k].name, "?");
        text(a->kids[k], "unit", c->sp[k].unit, sizeof c->sp[k].unit, "?");
        c->sp[k].value = num(a->kids[k], "value", NAN);
        {
            const sq_node *st = sq_node_get(a->kids[k], "static_state_included");
            c->sp[k].statics = st && st->text && !strcmp(st->text, "true");
        }
    }
    a = sq_node_get(root, "mode_sensitivities");
    c->nsens = seq_len(a, PL_MAX_ENERGY);
    for (k = 0; k < c->nsens; k++) {
        const sq_node *en = a->kids[k], *ps = sq_node_get(en, "sensitivities");
        pl_sens *e = &c->se[k];
        int np = seq_len(ps, PL_MAX_SPARAM);
        e->id = (int)num(en, "mode_id", 0);
        e->mu = num(en, "mu", NAN);
        e->freq = num(en, "freq_hz", NAN);
        e->real = num(en, "real_per_s", NAN);
        for (p = 0; p < np && p < c->nsparam; p++) {
            e->d_real[p] = num(ps->kids[p], "d_real_per_s", NAN);
            e->d_freq[p] = num(ps->kids[p], "d_freq_hz", NAN);
            e->step[p] = num(ps->kids[p], "step", NAN);
        }
    }
    sq_doc_free(&doc);
    return SQ_OK;
}

int pl_case_done(const char *casedir)
{
    char path[4096];
    sq_doc *doc = NULL;
    sq_error e;
    const sq_node *f;
    int ok;
    sq_error_clear(&e);
    if (sq_pathf(path, sizeof path, &e, "%s/case.json", casedir) != SQ_OK) return 0;
    if (sq_doc_load_file(path, &doc, &e) != SQ_OK) return 0;
    f = sq_node_get(sq_doc_root(doc), "format");
    ok = f && f->text && !strcmp(f->text, PL_CASE_FORMAT);
    sq_doc_free(&doc);
    return ok;
}
