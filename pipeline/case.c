/* case.c: a run of the pipeline -- its configuration and cases (pl_open), one load case from the
 * vehicle model through the MBD, the bridge file and the FE corner to its result and files
 * (pl_case_run), and the attribution of a case's change against its reference. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "pl_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A case's attribution against its reference (pipeline.attribution). */
typedef struct case_attr {
    int have;
    char reference[64];
    fe_attribution a;
    double gravity_rad, mass_kg;
} case_attr;

static int nomem(sq_error *err)
{
    return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
}

static void stage(const sq_progress *prog, const pl_run *c, int k, const char *what)
{
    char msg[256];
    snprintf(msg, sizeof msg, "case %s (%d of %d): %s", c->names[k], k + 1, c->ncases, what);
    sq_progress_report(prog, msg, 0.0);
}

/* The case the named one is set against: pipeline.reference_case, else the first straight case
 * (steering-wheel angle 0) of the same loads source, else the first straight one; -1 when none or
 * the case is its own reference. Indices into the configured (or given) cases. */
static const char *loads_source_of(const pl_run *c, int i)
{
    if (c->given) return c->given[i].loads_source;
    return c->cfg.cases[i].n_measured[0] == 6 || c->cfg.cases[i].n_measured[1] == 6 ? "measured" : "model";
}

static int reference_of(const pl_run *c, const char *name)
{
    int i, n = c->given ? c->ngiven : c->cfg.n_cases, self = -1, any = -1, same = -1;
    for (i = 0; i < n; i++)
        if (!strcmp(c->given ? c->given[i].name : c->cfg.cases[i].name, name)) self = i;
    if (self < 0) return -1;
    if (c->pc.reference_case && *c->pc.reference_case) {
        for (i = 0; i < n; i++)
            if (!strcmp(c->given ? c->given[i].name : c->cfg.cases[i].name, c->pc.reference_case))
                return i == self ? -1 : i;
        return -1;
    }
    for (i = 0; i < n; i++) {
        double swa = c->given ? c->given[i].steering_wheel_angle_deg : c->cfg.cases[i].steering_wheel_angle_deg;
        if (swa != 0) continue;
        if (any < 0) any = i;
        if (same < 0 && !strcmp(loads_source_of(c, i), loads_source_of(c, self))) same = i;
    }
    i = same >= 0 ? same : any;
    return i == self ? -1 : i;
}

/* The attribution of case cur (its FE run r) against its reference: the reference's bridge case
 * (its MBD run, written beside the case as bridge_reference.txt and read back as the case's own),
 * then fe_cea_attribution; attribution.csv in dir. */
static int attribute(pl_run *c, const char *dir, const br_case *cur, const fe_cea_run *r, case_attr *ca,
                     const sq_progress *prog, sq_error *err)
{
    int ref = reference_of(c, cur->name), rc, n = 0;
    char path[4096];
    br_case *bc = NULL, *rd = NULL;
    const br_case *rf;
    fe_cea_inputs ci, ri;
    double pref = c->corner.pressure_MPa;
    memset(ca, 0, sizeof *ca);
    if (!c->pc.attribution || ref < 0) return SQ_OK;
    if (c->given) {
        rf = &c->given[ref];
        snprintf(path, sizeof path, "%s", c->bridge_in);
    } else {
        const mbd_case *mc = &c->cfg.cases[ref];
        mbd_state st;
        mbd_axle_input in;
        mbd_axle_result ar;
        if (!(bc = sq_calloc(1, sizeof *bc))) return nomem(err);
        if ((rc = mbd_vehicle_steady(&c->cfg, mc, &st, err)) != SQ_OK) goto done;
        mbd_axle_input_of(&st, mc->steering_wheel_angle_deg, &in);
        if ((rc = mbd_axle_equilibrium(&c->cfg, &in, &ar, err)) != SQ_OK) goto done;
        if ((rc = br_case_from_axle(mc->name, mc->steering_wheel_angle_deg, st.wheel[0].measured, &in, &ar, bc, err)) != SQ_OK)
            goto done;
        if ((rc = sq_pathf(path, sizeof path, err, "%s/bridge_reference.txt", dir)) != SQ_OK) goto done;
        if ((rc = br_write(path, bc, 1, err)) != SQ_OK) goto done;
        if ((rc = br_read(path, &rd, &n, err)) != SQ_OK) goto done;
        rf = &rd[0];
        pref = mc->brake_pressure_MPa;
    }
    fe_cea_inputs_get(&c->corner, &ci);
    if ((rc = br_corner_inputs(rf, c->pc.side, path, pref, &c->corner, &ri, err)) != SQ_OK) goto done;
    if ((rc = fe_cea_attribution(&c->corner, &ri, &ci, r, &ca->a, prog, err)) != SQ_OK) goto done;
    snprintf(ca->reference, sizeof ca->reference, "%s", rf->name);
    ca->gravity_rad = br_gravity_change(rf, cur, c->pc.side);
    ca->mass_kg = r->contact.sys.mass_total;
    ca->have = 1;
    if ((rc = sq_pathf(path, sizeof path, err, "%s/attribution.csv", dir)) != SQ_OK) goto done;
    if ((rc = br_attribution_csv(path, &c->corner, &ca->a, err)) != SQ_OK) goto done;
    if ((rc = sq_pathf(path, sizeof path, err, "%s/pad_pressure_change.png", dir)) != SQ_OK) goto done;
    rc = pl_pad_maps(path, &c->corner, r, ca->a.ref_pressure, ca->reference, ca->a.ref.sq, err);
done:
    sq_free(bc);
    sq_free(rd);
    return rc;
}


int pl_pads_of(const fe_cea_study *s, const fe_cea_run *r, pl_pad *pad, int max)
{
    int p, n = r->npads < max ? r->npads : max;
    for (p = 0; p < n; p++) {
        const fe_pressure_stats *ps = &r->pad_stats[p];
        pl_pad *q = &pad[p];
        snprintf(q->name, sizeof q->name, "%s", s->pads[p].name);
        q->sq = ps->sq;
        q->mean_p = ps->mean_pressure;
        q->cr = ps->contact_ratio;
        q->fn = ps->normal_force;
        q->ears_axial = r->pad_ears_axial[p];
        memcpy(q->centre, ps->centre, sizeof q->centre);
        fe_cea_pad_plane(s, r, p, ps->centre, &q->ct, &q->crad);
        q->area = ps->nominal_area;
        q->tilt[0] = r->pad_has_tilt[p] ? r->pad_tilt[p][0] : NAN;
        q->tilt[1] = r->pad_has_tilt[p] ? r->pad_tilt[p][1] : NAN;
    }
    return n;
}

int pl_joints_of(const fe_cea_study *s, const fe_cea_run *r, pl_joint *joint, int max)
{
    int i, k, n = s->njoints < max ? s->njoints : max;
    for (i = 0; i < n; i++) {
        pl_joint *q = &joint[i];
        memset(q, 0, sizeof *q);
        snprintf(q->name, sizeof q->name, "%s", s->joints[i].name);
        snprintf(q->model, sizeof q->model, "%s", s->joints[i].model ? "contact" : i >= 2 ? "bushing" : "tie");
        for (k = 0; k < r->njcs; k++) {
            const fe_joint_stats *js = &r->joint_stats[k];
            if (r->jcs_joint[k] != i) continue;
            q->have_stats = 1;
            q->fn = js->normal_force;
            q->cr = js->contact_ratio;
            q->stick = js->stick_ratio;
            memcpy(q->traction, js->traction, sizeof q->traction);
            memcpy(q->centre, js->centre, sizeof q->centre);
        }
    }
    return n;
}

/* The modes unstable at some mu, by identity, strongest growth first: their path over the mu
 * list (seed 001 Table 5's layout). */
static void track_fill(const fe_cea_run *r, pl_case *out)
{
    int ids[PL_MAX_TRACKED], n = 0, i, k, t, a;
    double grow[PL_MAX_TRACKED];
    for (i = 0; i < out->nmu; i++)
        for (k = 0; k < r->ncmodes[i]; k++) {
            const fe_cea_mode *md = &r->cmodes[i][k];
            if (!md->unstable || md->id <= 0) continue;
            for (t = 0; t < n && ids[t] != md->id; t++) ;
            if (t == n) {
                if (n == PL_MAX_TRACKED) { /* keep the strongest: replace the weakest if weaker */
                    int w = 0;
                    for (a = 1; a < n; a++) if (grow[a] < grow[w]) w = a;
                    if (grow[w] >= md->real_per_s) continue;
                    t = w;
                } else {
                    n++;
                }
                ids[t] = md->id;
                grow[t] = md->real_per_s;
            } else if (md->real_per_s > grow[t]) {
                grow[t] = md->real_per_s;
            }
        }
    for (t = 0; t < n; t++) /* strongest first */
        for (a = t + 1; a < n; a++)
            if (grow[a] > grow[t]) {
                double g = grow[a];
                int d = ids[a];
                grow[a] = grow[t], ids[a] = ids[t];
                grow[t] = g, ids[t] = d;
            }
    out->ntracked = n;
    for (t = 0; t < n; t++) {
        out->tr_id[t] = ids[t];
        for (i = 0; i < out->nmu; i++) {
            out->tr[t][i][0] = out->tr[t][i][1] = NAN;
            out->tr_coal[t][i] = 0;
            for (k = 0; k < r->ncmodes[i]; k++)
                if (r->cmodes[i][k].id == ids[t]) {
                    out->tr[t][i][0] = r->cmodes[i][k].freq_hz;
                    out->tr[t][i][1] = r->cmodes[i][k].real_per_s;
                    out->tr_coal[t][i] = r->cmodes[i][k].coalesced;
                }
        }
    }
}

void pl_energy_of(const fe_cea_run *r, int i, const fe_cea_energy *en, double mu, pl_energy *e)
{
    const fe_cea_mode *md = &r->cmodes[i][en->cmode];
    int p;
    memset(e, 0, sizeof *e);
    e->id = md->id;
    e->mu = mu;
    e->freq = md->freq_hz;
    e->real = md->real_per_s;
    for (p = 0; p < r->nparts && p < FE_MAX_ESETS; p++) {
        e->kin[p] = en->kinetic[p];
        e->strain[p] = en->strain[p];
    }
    e->kin_rest = en->kinetic_rest;
    e->strain_rest = en->strain_rest;
    for (p = 0; p < r->npads && p < FE_MAX_PADS; p++) e->work[p] = en->energy > 0 ? en->friction_work[p] / en->energy : 0;
    e->damping_work = en->energy > 0 ? en->damping_work / en->energy : 0;
    e->growth = en->growth_from_work;
}

/* The strongest unstable modes' energies: each mode (identity) once, at the mu where it grows
 * most. */
static void energy_fill(const fe_cea_run *r, pl_case *out)
{
    int i, k, p, t, n = 0;
    out->nparts = r->nparts;
    for (p = 0; p < r->nparts; p++) snprintf(out->part[p], sizeof out->part[p], "%s", r->energy_part[p]);
    for (i = 0; i < r->nmu && i < PL_MAX_MU; i++)
        for (k = 0; k < r->nenergy[i]; k++) {
            const fe_cea_energy *en = &r->energy[i][k];
            const fe_cea_mode *md = &r->cmodes[i][en->cmode];
            int d;
            for (d = 0; d < n && (md->id <= 0 || out->en[d].id != md->id); d++) ;
            if (d < n) { /* a mode once, at the mu where it grows most */
                if (out->en[d].real >= md->real_per_s) continue;
                for (; d + 1 < n; d++) out->en[d] = out->en[d + 1];
                n--;
            }
            for (t = n; t > 0 && out->en[t - 1].real < md->real_per_s; t--) /* sorted, strongest first */
                if (t < PL_MAX_ENERGY) out->en[t] = out->en[t - 1];
            if (t >= PL_MAX_ENERGY) continue;
            if (n < PL_MAX_ENERGY) n++;
            pl_energy_of(r, i, en, out->mu[i], &out->en[t]);
        }
    out->nenergy = n;
}

int pl_sparams_of(const fe_cea_run *r, pl_sparam *sp)
{
    int j, n = r->nsparam < PL_MAX_SPARAM ? r->nsparam : PL_MAX_SPARAM;
    for (j = 0; j < n; j++) {
        snprintf(sp[j].name, sizeof sp[j].name, "%s", r->sparam[j].name);
        snprintf(sp[j].unit, sizeof sp[j].unit, "%s", r->sparam[j].unit);
        sp[j].value = r->sparam[j].value;
        sp[j].statics = r->sparam[j].statics;
    }
    return n;
}

void pl_sens_of(const fe_cea_run *r, int i, const fe_cea_sens *sv, double mu, pl_sens *e)
{
    const fe_cea_mode *md = &r->cmodes[i][sv->cmode];
    int j;
    memset(e, 0, sizeof *e);
    e->id = md->id;
    e->mu = mu;
    e->freq = md->freq_hz;
    e->real = md->real_per_s;
    for (j = 0; j < r->nsparam && j < PL_MAX_SPARAM; j++) {
        e->d_real[j] = sv->d_real[j];
        e->d_freq[j] = sv->d_freq[j];
        e->step[j] = 0.1 * (strcmp(r->sparam[j].name, "mu") ? r->sparam[j].value : mu);
    }
}

/* The strongest unstable modes' sensitivities, strongest first (each mode once: fe_cea_study_run
 * keeps an identity's at the mu where it grows most). */
static void sens_fill(const fe_cea_run *r, pl_case *out)
{
    int i, k, t, n = 0;
    out->nsparam = pl_sparams_of(r, out->sp);
    for (i = 0; i < r->nmu && i < PL_MAX_MU; i++)
        for (k = 0; k < r->nsens[i]; k++) {
            const fe_cea_mode *md = &r->cmodes[i][r->sens[i][k].cmode];
            for (t = n; t > 0 && out->se[t - 1].real < md->real_per_s; t--)
                if (t < PL_MAX_ENERGY) out->se[t] = out->se[t - 1];
            if (t >= PL_MAX_ENERGY) continue;
            if (n < PL_MAX_ENERGY) n++;
            pl_sens_of(r, i, &r->sens[i][k], out->mu[i], &out->se[t]);
        }
    out->nsens = n;
}

/* The case's numbers from its stages' results. */
static void case_fill(const pl_run *c, const br_case *bc, const mbd_case *mc, const mbd_state *st,
                      const mbd_axle_result *ar, const fe_cea_run *r, const double defl[4], const case_attr *ca,
                      pl_case *out)
{
    const fe_cea_study *s = &c->corner;
    int i, k, p;
    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", bc->name);
    out->swa = bc->steering_wheel_angle_deg;
    snprintf(out->loads_source, sizeof out->loads_source, "%s", bc->loads_source);
    out->measured = !strcmp(bc->loads_source, "measured");
    out->side = c->pc.side;
    out->speed_kmh = s->speed_kmh;
    out->pressure_MPa = s->pressure_MPa;
    out->from_mbd = mc != NULL;
    fe_cea_damping_text(s, r, out->damping, sizeof out->damping);
    out->ltr = out->ltr_roll = out->roll_deg = out->ay = NAN;
    out->road_wheel_deg[0] = out->road_wheel_deg[1] = NAN;
    if (mc) {
        out->ltr = st->ltr;
        out->ltr_roll = st->ltr_roll_exact;
        out->roll_deg = st->phi / SQ_DEG;
        out->ay = st->ay;
        out->road_wheel_deg[0] = ar->side[0].toe / SQ_DEG;
        out->road_wheel_deg[1] = ar->side[1].toe / SQ_DEG;
    }
    out->nconn = s->nconn < FE_MAX_CONN ? s->nconn : FE_MAX_CONN;
    for (i = 0; i < out->nconn; i++) {
        snprintf(out->coupling[i], sizeof out->coupling[i], "%s", s->conn[i].coupling);
        memcpy(out->conn_u[i], s->conn[i].u, sizeof out->conn_u[i]);
        memcpy(out->conn_rot[i], s->conn[i].rot, sizeof out->conn_rot[i]);
    }
    if ((out->have_wheel = s->wheel_ref >= 0)) {
        snprintf(out->wheel_coupling, sizeof out->wheel_coupling, "%s", s->wheel_coupling);
        memcpy(out->wheel_F, s->wheel_F, sizeof out->wheel_F);
        memcpy(out->wheel_M, s->wheel_M, sizeof out->wheel_M);
    }
    out->dof = (int)r->dof;
    out->clamp_force = r->applied_force;
    out->real_modes = r->modes.n;
    out->real_modes_max_hz = r->modes.n ? r->modes.freq_hz[r->modes.n - 1] : 0;
    out->npads = pl_pads_of(s, r, out->pad, PL_MAX_PADS);
    out->njoints = pl_joints_of(s, r, out->joint, PL_MAX_JOINTS);
    memcpy(out->defl, defl, sizeof out->defl);
    out->nmu = r->nmu < PL_MAX_MU ? r->nmu : PL_MAX_MU;
    for (i = 0; i < out->nmu; i++) {
        out->mu[i] = s->mu[i];
        for (k = 0; k < r->ncmodes[i]; k++) {
            const fe_cea_mode *md = &r->cmodes[i][k];
            double *u;
            if (!md->unstable || md->freq_hz <= 0) continue;
            if (out->nun[i] == PL_MAX_UNSTABLE) {
                sq_warn(&out->warn, SQ_WARN_CHECK, "complex modes",
                        "more than %d unstable modes at mu = %g: the case file lists the first %d (cea_modes.csv all)",
                        PL_MAX_UNSTABLE, s->mu[i], PL_MAX_UNSTABLE);
                break;
            }
            out->un_id[i][out->nun[i]] = md->id;
            u = out->un[i][out->nun[i]++];
            u[0] = md->freq_hz;
            u[1] = md->real_per_s;
            u[2] = md->damping_ratio;
        }
    }
    track_fill(r, out);
    energy_fill(r, out);
    sens_fill(r, out);
    if (ca->have) { /* the summary the report reads, and the whole for the case file */
        const fe_attribution *a = &ca->a;
        fe_static_summary gap;
        snprintf(out->attr_ref, sizeof out->attr_ref, "%s", ca->reference);
        out->nattr = a->nparts < PL_MAX_PARTS ? a->nparts : PL_MAX_PARTS;
        br_attribution_gap(a, &gap);
        for (i = 0; i < out->nattr + 3; i++) {
            const fe_static_summary *d = i < out->nattr ? &a->part[i].d : i == out->nattr ? &a->sum
                                         : i == out->nattr + 1 ? &a->full : &gap;
            if (i < out->nattr) snprintf(out->attr_name[i], sizeof out->attr_name[i], "%s", a->part[i].name);
            out->attr_changed[i] = d->active_changed;
            for (p = 0; p < PL_MAX_PADS; p++)
                out->attr_dsq[i][p] = p < a->npads && a->ref.sq[p] != 0 ? 100 * d->sq[p] / a->ref.sq[p] : NAN;
        }
        out->gravity_mrad = 1e3 * ca->gravity_rad;
        out->corner_mass_kg = ca->mass_kg;
        out->gravity_bound_N = ca->mass_kg * 9.80665 * 2 * sin(ca->gravity_rad / 2);
        out->attr_full = a;
        out->corner = s;
    }
    sq_warnings_add(&out->warn, &r->warn, "FE corner: ");
}

const char *const pl_stage_names[PL_NSTAGES] = {"vehicle and MBD", "static contact", "real modes", "complex modes",
                                                 "sensitivities and shapes", "attribution", "files"};

/* The sweep's basis for case k (pipeline.reuse): NULL for the basis case itself, for a run
 * without one, or where the run directory has none yet; a basis.bin that cannot be used is a
 * warning (the case solves from scratch). */
static pl_basis *basis_for(const pl_run *c, int k, sq_warnings *warn, sq_error *err)
{
    char path[4200];
    pl_basis *b;
    sq_error e;
    FILE *f;
    if (!c->basis[0] || !strcmp(c->names[k], c->basis)) return NULL;
    snprintf(path, sizeof path, "%s/basis.bin", c->out);
    if (!(f = fopen(path, "rb"))) return NULL;
    fclose(f);
    if (!(b = sq_calloc(1, sizeof *b))) {
        nomem(err);
        return NULL;
    }
    sq_error_clear(&e);
    if (pl_basis_read(path, 6 * (int64_t)c->corner.base.mesh->nn, b, &e) != SQ_OK) {
        char msg[1024];
        sq_warn(warn, SQ_WARN_CHECK, "sweep basis", "%s: solved from scratch", sq_error_format(&e, msg, sizeof msg));
        sq_free(b);
        return NULL;
    }
    return b;
}

/* The stages' wall-clock seconds as cases/NAME/timing.csv (how the corner was solved: the case
 * file's "solution"). */
static int timing_csv(const char *dir, const pl_case *c, sq_error *err)
{
    char path[4200];
    sq_buf b;
    double total = 0;
    int i, rc;
    if ((rc = sq_pathf(path, sizeof path, err, "%s/timing.csv", dir)) != SQ_OK) return rc;
    sq_buf_init(&b);
    sq_buf_printf(&b, "stage,seconds\n");
    for (i = 0; i < PL_NSTAGES; i++) {
        sq_buf_printf(&b, "%s,%.3f\n", pl_stage_names[i], c->seconds[i]);
        total += c->seconds[i];
    }
    sq_buf_printf(&b, "total,%.3f\n", total);
    rc = !b.failed ? sq_file_write_atomic(path, b.data, b.len, err) : nomem(err);
    sq_buf_free(&b);
    return rc;
}

const char *pl_case_method(int method)
{
    return method == 1 ? "subspace iteration from the basis" : method == 2 ? "Lanczos (the basis' subspace iteration refused)"
                                                                           : "Lanczos";
}

int pl_case_run(pl_run *c, int k, pl_case *out, const sq_progress *prog, sq_error *err)
{
    char dir[4096], path[4096];
    pl_basis *bs = NULL;
    fe_cea_bearing_lin bl;
    double t0 = sq_seconds(), seconds[PL_NSTAGES] = {0};
    sq_warnings bwarn;
    mbd_state st;
    mbd_axle_result ar;
    br_case *bc = NULL, *rd = NULL;
    fe_cea_run r;
    sq_json j, cj;
    double defl[4];
    case_attr *ca = NULL;
    const mbd_case *mc = NULL;
    const br_case *given = NULL;
    mbd_axle_input in;
    br_suspension *sus = NULL; /* the links, pipeline.suspension coupled */
    int rc, nrd = 0;
    const char *name;
    memset(&r, 0, sizeof r);
    memset(out, 0, sizeof *out);
    sq_json_init(&j);
    sq_json_init(&cj);
    if (k < 0 || k >= c->ncases) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "case", NULL, NULL, "no case %d", k);
    if (c->given) given = &c->given[c->idx[k]];
    else mc = &c->cfg.cases[c->idx[k]];
    name = c->names[k];
    if (!(ca = sq_calloc(1, sizeof *ca))) { rc = nomem(err); goto done; }
    if ((rc = sq_pathf(dir, sizeof dir, err, "%s/cases/%s", c->out, name)) != SQ_OK) goto done;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) goto done;
    if (!(bc = sq_calloc(1, sizeof *bc))) { rc = nomem(err); goto done; }
    if (mc) {
        stage(prog, c, k, "vehicle and MBD");
        if ((rc = mbd_vehicle_steady(&c->cfg, mc, &st, err)) != SQ_OK) goto done;
        mbd_axle_input_of(&st, mc->steering_wheel_angle_deg, &in);
        if ((rc = mbd_axle_equilibrium(&c->cfg, &in, &ar, err)) != SQ_OK) goto done;
        if ((rc = br_case_from_axle(name, mc->steering_wheel_angle_deg, st.wheel[0].measured, &in, &ar, bc, err)) != SQ_OK)
            goto done;
        if ((rc = sq_pathf(path, sizeof path, err, "%s/table2.csv", dir)) != SQ_OK) goto done;
        if ((rc = mbd_table2_csv(path, &ar, err)) != SQ_OK) goto done;
        c->corner.pressure_MPa = mc->brake_pressure_MPa;
        c->corner.speed_kmh = mc->speed_kmh;
        c->corner.static_mu = c->cfg.veh.front_pad_mu; /* the braking friction of the static step */
    } else {
        *bc = *given;
    }
    /* the FE stage reads the bridge file, as it would one from another MBD code */
    if ((rc = sq_pathf(path, sizeof path, err, "%s/bridge.txt", dir)) != SQ_OK) goto done;
    if ((rc = br_write(path, bc, 1, err)) != SQ_OK) goto done;
    if ((rc = br_read(path, &rd, &nrd, err)) != SQ_OK) goto done;
    if ((rc = br_apply_to_corner(&rd[0], c->pc.side, mc ? path : c->bridge_in, &c->corner, err)) != SQ_OK) goto done;
    if (mc && c->pc.suspension == 1) { /* the corner on the suspension's links at this equilibrium */
        int sd = c->pc.side;
        if (!(sus = sq_calloc(1, sizeof *sus))) { rc = nomem(err); goto done; }
        snprintf(sus->name, sizeof sus->name, "%s", name);
        sus->steering_wheel_angle_deg = mc->steering_wheel_angle_deg;
        if ((rc = mbd_axle_links(&c->cfg, &in, sd, 1, &sus->side[sd], err)) != SQ_OK) goto done;
        sus->have[sd] = 1;
        if ((rc = sq_pathf(path, sizeof path, err, "%s/suspension.txt", dir)) != SQ_OK) goto done;
        if ((rc = br_suspension_write(path, sus, 1, err)) != SQ_OK) goto done;
        if ((rc = br_couple_corner(&rd[0], &sus->side[sd], sd, path, &c->corner, err)) != SQ_OK) goto done;
    }
    memset(&bwarn, 0, sizeof bwarn); /* the basis' warning, if any, for the case */
    bs = basis_for(c, k, &bwarn, err);
    if (!bs && err && err->status == SQ_ERR_NOMEM) { rc = SQ_ERR_NOMEM; goto done; }
    if (bs) {
        int ref = reference_of(c, name);
        c->corner.start = &bs->contact;
        c->corner.start_modes = &bs->modes;
        /* the attribution's reference is the basis case: its hub unit as that case left it */
        if (ref >= 0 && !strcmp(c->given ? c->given[ref].name : c->cfg.cases[ref].name, bs->name))
            c->corner.start_bearing = &bs->bearing;
    }
    seconds[0] = sq_seconds() - t0;
    stage(prog, c, k, bs ? "FE corner (from the basis case)" : "FE corner");
    if ((rc = fe_cea_study_run(&c->corner, &r, prog, err)) != SQ_OK) goto done;
    fe_cea_bearing_get(&c->corner, &bl); /* as the static step left it (the attribution moves it) */
    if ((rc = br_knuckle_deflection(c->corner.base.mesh, r.contact.u, defl, err)) != SQ_OK) goto done;
    if (c->pc.attribution && reference_of(c, name) >= 0) stage(prog, c, k, "attribution against the reference");
    t0 = sq_seconds();
    if ((rc = attribute(c, dir, &rd[0], &r, ca, prog, err)) != SQ_OK) goto done;
    seconds[5] = sq_seconds() - t0;
    t0 = sq_seconds();
    c->corner.start = NULL;
    c->corner.start_modes = NULL;
    c->corner.start_bearing = NULL;
    case_fill(c, &rd[0], mc, &st, &ar, &r, defl, ca, out);
    sq_warnings_add(&out->warn, &bwarn, "");
    if (bs) snprintf(out->started_from, sizeof out->started_from, "%s", bs->name);
    snprintf(out->suspension, sizeof out->suspension, "%s", c->pc.suspension ? "coupled" : "held");
    snprintf(out->modes_method, sizeof out->modes_method, "%s", pl_case_method(r.modes_method));
    out->ritz_residual = r.ritz_residual;
    out->ritz_steps = r.ritz_steps;
    out->contact_iterations = r.contact.iterations;
    if (c->basis[0] && !strcmp(name, c->basis)) { /* the sweep's basis, before the case file says it is done */
        if ((rc = sq_pathf(path, sizeof path, err, "%s/basis.bin", c->out)) != SQ_OK) goto done;
        if ((rc = pl_basis_write(path, name, &r, &bl, err)) != SQ_OK) goto done;
    }
    if (mc) { /* the corner mesh is made with its own dimensions: its piston against the vehicle's */
        double d = 1e-3 * c->cfg.veh.front_piston_diameter_mm;
        double want = c->corner.pressure_MPa * 1e6 * SQ_PI * d * d / 4;
        if (fabs(r.applied_force - want) > 0.06 * want)
            sq_warn(&out->warn, SQ_WARN_CHECK, "clamp force",
                    "the corner's clamp force %.6g N is not p x the %.4g mm piston of brake.front.piston_diameter_mm "
                    "(%.6g N): the corner mesh has another piston", r.applied_force, 1e3 * d, want);
    }
    pl_cea_json(&c->corner, &r, &j);
    pl_case_json(out, &cj);
    if (!sq_json_text(&j) || !sq_json_text(&cj)) { rc = nomem(err); goto done; }
    if ((rc = pl_cea_outputs(dir, &c->corner, &r, sq_json_text(&j), err)) != SQ_OK) goto done;
    seconds[6] = sq_seconds() - t0;
    memcpy(out->seconds, seconds, sizeof seconds);
    memcpy(out->seconds + 1, r.seconds, sizeof r.seconds);
    if ((rc = timing_csv(dir, out, err)) != SQ_OK) goto done;
    if ((rc = sq_pathf(path, sizeof path, err, "%s/case.json", dir)) != SQ_OK) goto done;
    rc = sq_file_write_atomic(path, sq_json_text(&cj), strlen(sq_json_text(&cj)), err);
done:
    c->corner.start = NULL;
    c->corner.start_modes = NULL;
    c->corner.start_bearing = NULL;
    if (bs) pl_basis_free(bs);
    sq_free(bs);
    out->attr_full = NULL; /* freed below */
    out->corner = NULL;
    sq_json_free(&j);
    sq_json_free(&cj);
    fe_cea_run_free(&r);
    sq_free(bc);
    sq_free(rd);
    sq_free(sus);
    if (ca) fe_attribution_free(&ca->a);
    sq_free(ca);
    return rc;
}
