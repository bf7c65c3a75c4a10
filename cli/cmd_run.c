/* cmd_run.c: `squeal run` -- the whole pipeline per load case: vehicle model -> McPherson axle
 * (MBD) -> bridge file -> FE corner (coupled connection points, contact, Sq, CEA over mu); one
 * result file per case, written last and atomically (what --resume looks for); then the report
 * (report.html, CSV, JSON) built from those files only, so a resumed run reports the same. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "cli.h"
#include "run.h"
#include "../mbd/mbd.h"
#include "../bridge/br.h"
#include "../fe/fe.h"
#include "../fe/fe_study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <limits.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int cli_run_case_done(const char *casedir)
{
    char path[4096];
    sq_doc *doc = NULL;
    sq_error e;
    const sq_node *f;
    int ok;
    sq_error_clear(&e);
    if (cli_path(path, sizeof path, &e, "%s/case.json", casedir) != SQ_OK) return 0;
    if (sq_doc_load_file(path, &doc, &e) != SQ_OK) return 0;
    f = sq_node_get(sq_doc_root(doc), "format");
    ok = f && f->text && !strcmp(f->text, RUN_CASE_FORMAT);
    sq_doc_free(&doc);
    return ok;
}

typedef struct run_ctx {
    const cli_opts *o;
    const char *veh_sets[CLI_MAX_SETS], *corner_sets[CLI_MAX_SETS];
    int nveh, ncorner;
    mbd_config cfg;
    int have_cfg;
    fe_cea_study corner;
    int have_corner;
    char corner_path[4096], condensed[4096], bridge_in[4096], out[4096];
    char corner_mesh[4096], corner_mesh_set[4200]; /* the generated corner and its corner.mesh.inp=... */
    br_case *given;          /* cases of pipeline.bridge_file */
    int ngiven;
} run_ctx;

/* The case's summary for the report: squeal.case/1. */
/* A case's attribution against its reference (pipeline.attribution). */
typedef struct case_attr {
    int have;
    char reference[64];
    fe_attribution a;
    double gravity_rad, mass_kg;
} case_attr;

static void case_json(const run_ctx *c, const br_case *bc, const mbd_case *mc, const mbd_state *st,
                      const mbd_axle_result *ar, const fe_cea_run *r, const double defl[4], const case_attr *ca,
                      sq_json *j)
{
    const fe_cea_study *s = &c->corner;
    int i, k;
    sq_json_object_begin(j, NULL);
    sq_json_header(j, RUN_CASE_FORMAT);
    sq_json_str(j, "name", bc->name);
    sq_json_num(j, "steering_wheel_angle_deg", bc->steering_wheel_angle_deg);
    sq_json_str(j, "loads_source", bc->loads_source);
    sq_json_str(j, "side", c->cfg.pipe.side ? "right" : "left");
    sq_json_num(j, "speed_kmh", s->speed_kmh);
    sq_json_num(j, "brake_pressure_MPa", s->pressure_MPa);
    sq_json_bool(j, "from_mbd", mc != NULL);
    if (mc) {
        sq_json_object_begin(j, "vehicle");
        sq_json_num(j, "ltr", st->ltr);
        sq_json_num(j, "ltr_roll", st->ltr_roll_exact);
        sq_json_num(j, "roll_deg", st->phi / SQ_DEG);
        sq_json_num(j, "lateral_acceleration_m_per_s2", st->ay);
        sq_json_num(j, "road_wheel_left_deg", ar->side[0].toe / SQ_DEG);
        sq_json_num(j, "road_wheel_right_deg", ar->side[1].toe / SQ_DEG);
        sq_json_object_end(j);
    }
    sq_json_array_begin(j, "connections");
    for (i = 0; i < s->nconn; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "coupling", s->conn[i].coupling);
        sq_json_nums(j, "displacement_m", s->conn[i].u, 3);
        sq_json_nums(j, "rotation_rad", s->conn[i].rot, 3);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    if (s->wheel_ref >= 0) {
        sq_json_object_begin(j, "wheel_load");
        sq_json_str(j, "coupling", s->wheel_coupling);
        sq_json_nums(j, "force_N", s->wheel_F, 3);
        sq_json_nums(j, "moment_Nm", s->wheel_M, 3);
        sq_json_object_end(j);
    }
    sq_json_int(j, "dof", (long)r->dof);
    sq_json_num(j, "clamp_force_N", r->applied_force);
    sq_json_int(j, "real_modes", r->modes.n);
    sq_json_num(j, "real_modes_max_hz", r->modes.n ? r->modes.freq_hz[r->modes.n - 1] : 0);
    cli_cea_pads_json(s, r, j);
    sq_json_object_begin(j, "knuckle_deflection_rad");
    sq_json_num(j, "a_x1", defl[0]);
    sq_json_num(j, "a_z1", defl[1]);
    sq_json_num(j, "a_x2", defl[2]);
    sq_json_num(j, "a_z2", defl[3]);
    sq_json_object_end(j);
    sq_json_array_begin(j, "cea");
    for (i = 0; i < r->nmu; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_num(j, "mu", s->mu[i]);
        sq_json_array_begin(j, "unstable");
        for (k = 0; k < r->ncmodes[i]; k++) {
            const fe_cea_mode *md = &r->cmodes[i][k];
            if (!md->unstable || md->freq_hz <= 0) continue;
            sq_json_object_begin(j, NULL);
            sq_json_num(j, "freq_hz", md->freq_hz);
            sq_json_num(j, "real_per_s", md->real_per_s);
            sq_json_num(j, "damping_ratio", md->damping_ratio);
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    if (ca->have) br_attribution_json(j, "attribution", s, &ca->a, ca->reference, ca->gravity_rad, ca->mass_kg);
    sq_json_object_end(j);
}

/* The case the named one is set against: pipeline.reference_case, else the first straight case
 * (steering-wheel angle 0) of the same loads source, else the first straight one; -1 when none or
 * the case is its own reference. Indices into the configured (or given) cases. */
static const char *loads_source_of(const run_ctx *c, int i)
{
    if (c->given) return c->given[i].loads_source;
    return c->cfg.cases[i].n_measured[0] == 6 || c->cfg.cases[i].n_measured[1] == 6 ? "measured" : "model";
}

static int reference_of(const run_ctx *c, const char *name)
{
    int i, n = c->given ? c->ngiven : c->cfg.n_cases, self = -1, any = -1, same = -1;
    for (i = 0; i < n; i++)
        if (!strcmp(c->given ? c->given[i].name : c->cfg.cases[i].name, name)) self = i;
    if (self < 0) return -1;
    if (c->cfg.pipe.reference_case && *c->cfg.pipe.reference_case) {
        for (i = 0; i < n; i++)
            if (!strcmp(c->given ? c->given[i].name : c->cfg.cases[i].name, c->cfg.pipe.reference_case))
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
static int attribute(run_ctx *c, const char *dir, const br_case *cur, const fe_cea_run *r, case_attr *ca,
                     const sq_progress *prog, sq_error *err)
{
    int ref = reference_of(c, cur->name), rc, n = 0;
    char path[4096];
    br_case *bc = NULL, *rd = NULL;
    const br_case *rf;
    fe_cea_inputs ci, ri;
    double pref = c->corner.pressure_MPa;
    memset(ca, 0, sizeof *ca);
    if (!c->cfg.pipe.attribution || ref < 0) return SQ_OK;
    if (c->given) {
        rf = &c->given[ref];
        snprintf(path, sizeof path, "%s", c->bridge_in);
    } else {
        const mbd_case *mc = &c->cfg.cases[ref];
        mbd_state st;
        mbd_axle_input in;
        mbd_axle_result ar;
        if (!(bc = sq_calloc(1, sizeof *bc))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        if ((rc = mbd_vehicle_steady(&c->cfg, mc, &st, err)) != SQ_OK) goto done;
        mbd_axle_input_of(&st, mc->steering_wheel_angle_deg, &in);
        if ((rc = mbd_axle_equilibrium(&c->cfg, &in, &ar, err)) != SQ_OK) goto done;
        if ((rc = br_case_from_axle(mc->name, mc->steering_wheel_angle_deg, st.wheel[0].measured, &in, &ar, bc, err)) != SQ_OK)
            goto done;
        if ((rc = cli_path(path, sizeof path, err, "%s/bridge_reference.txt", dir)) != SQ_OK) goto done;
        if ((rc = br_write(path, bc, 1, err)) != SQ_OK) goto done;
        if ((rc = br_read(path, &rd, &n, err)) != SQ_OK) goto done;
        rf = &rd[0];
        pref = mc->brake_pressure_MPa;
    }
    fe_cea_inputs_get(&c->corner, &ci);
    if ((rc = br_corner_inputs(rf, c->cfg.pipe.side, path, pref, &c->corner, &ri, err)) != SQ_OK) goto done;
    if ((rc = fe_cea_attribution(&c->corner, &ri, &ci, r, &ca->a, prog, err)) != SQ_OK) goto done;
    snprintf(ca->reference, sizeof ca->reference, "%s", rf->name);
    ca->gravity_rad = br_gravity_change(rf, cur, c->cfg.pipe.side);
    ca->mass_kg = r->contact.sys.mass_total;
    ca->have = 1;
    if ((rc = cli_path(path, sizeof path, err, "%s/attribution.csv", dir)) != SQ_OK) goto done;
    if ((rc = br_attribution_csv(path, &c->corner, &ca->a, err)) != SQ_OK) goto done;
    if ((rc = cli_path(path, sizeof path, err, "%s/pad_pressure_change.png", dir)) != SQ_OK) goto done;
    rc = cli_pad_maps(path, &c->corner, r, ca->a.ref_pressure, ca->reference, ca->a.ref.sq, err);
done:
    sq_free(bc);
    sq_free(rd);
    return rc;
}

/* One case: MBD (unless the case came from a bridge file), the bridge file written and read
 * back, the FE corner, the case's outputs and last its case.json. */
static int run_case(run_ctx *c, int i, int n, const mbd_case *mc, const br_case *given, sq_error *err)
{
    char dir[4096], path[4096];
    mbd_state st;
    mbd_axle_result ar;
    br_case *bc = NULL, *rd = NULL;
    fe_cea_run r;
    sq_json j, cj;
    double defl[4];
    case_attr *ca = sq_calloc(1, sizeof *ca);
    int rc, nrd = 0;
    const char *name = mc ? mc->name : given->name;
    sq_progress prog = {cli_progress, (void *)c->o};
    memset(&r, 0, sizeof r);
    sq_json_init(&j);
    sq_json_init(&cj);
    if (!ca) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if ((rc = cli_path(dir, sizeof dir, err, "%s/cases/%s", c->out, name)) != SQ_OK) goto done;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) goto done;
    if (!(bc = sq_calloc(1, sizeof *bc))) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if (mc) {
        mbd_axle_input in;
        if (!c->o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): vehicle and MBD ...\n", name, i + 1, n);
        if ((rc = mbd_vehicle_steady(&c->cfg, mc, &st, err)) != SQ_OK) goto done;
        mbd_axle_input_of(&st, mc->steering_wheel_angle_deg, &in);
        if ((rc = mbd_axle_equilibrium(&c->cfg, &in, &ar, err)) != SQ_OK) goto done;
        if ((rc = br_case_from_axle(name, mc->steering_wheel_angle_deg, st.wheel[0].measured, &in, &ar, bc, err)) != SQ_OK)
            goto done;
        if ((rc = cli_path(path, sizeof path, err, "%s/table2.csv", dir)) != SQ_OK) goto done;
        if ((rc = mbd_table2_csv(path, &ar, err)) != SQ_OK) goto done;
        c->corner.pressure_MPa = mc->brake_pressure_MPa;
        c->corner.speed_kmh = mc->speed_kmh;
        c->corner.static_mu = c->cfg.veh.front_pad_mu; /* the braking friction of the static step */
    } else {
        *bc = *given;
    }
    /* the FE stage reads the bridge file, as it would one from another MBD code */
    if ((rc = cli_path(path, sizeof path, err, "%s/bridge.txt", dir)) != SQ_OK) goto done;
    if ((rc = br_write(path, bc, 1, err)) != SQ_OK) goto done;
    if ((rc = br_read(path, &rd, &nrd, err)) != SQ_OK) goto done;
    if ((rc = br_apply_to_corner(&rd[0], c->cfg.pipe.side, mc ? path : c->bridge_in, &c->corner, err)) != SQ_OK)
        goto done;
    if (!c->o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): FE corner ...\n", name, i + 1, n);
    if ((rc = fe_cea_study_run(&c->corner, &r, &prog, err)) != SQ_OK) goto done;
    if (!c->o->quiet) {
        /* the corner mesh is made with its own dimensions: its piston against the vehicle's */
        double d = 1e-3 * c->cfg.veh.front_piston_diameter_mm;
        double want = c->corner.pressure_MPa * 1e6 * 3.14159265358979 * d * d / 4;
        cli_warnings(&r.warn, NULL);
        if (mc && fabs(r.applied_force - want) > 0.06 * want)
            fprintf(stderr, "squeal: warning: the corner's clamp force %.6g N is not p x the %.4g mm piston of "
                            "brake.front.piston_diameter_mm (%.6g N): the corner mesh has another piston\n",
                    r.applied_force, 1e3 * d, want);
    }
    if ((rc = br_knuckle_deflection(c->corner.base.mesh, r.contact.u, defl, err)) != SQ_OK) goto done;
    if (!c->o->quiet && c->cfg.pipe.attribution && reference_of(c, name) >= 0)
        fprintf(stderr, "squeal: run: case %s (%d of %d): attribution against the reference ...\n", name, i + 1, n);
    if ((rc = attribute(c, dir, &rd[0], &r, ca, &prog, err)) != SQ_OK) goto done;
    cli_cea_json(&c->corner, &r, &j);
    case_json(c, &rd[0], mc, &st, &ar, &r, defl, ca, &cj);
    if (!sq_json_text(&j) || !sq_json_text(&cj)) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if ((rc = cli_cea_outputs(dir, &c->corner, &r, sq_json_text(&j), err)) != SQ_OK) goto done;
    if ((rc = cli_path(path, sizeof path, err, "%s/case.json", dir)) != SQ_OK) goto done;
    rc = sq_file_write_atomic(path, sq_json_text(&cj), strlen(sq_json_text(&cj)), err);
done:
    sq_json_free(&j);
    sq_json_free(&cj);
    fe_cea_run_free(&r);
    sq_free(bc);
    sq_free(rd);
    if (ca) fe_attribution_free(&ca->a);
    sq_free(ca);
    return rc;
}

/* The pipeline over the selected cases (only[]: these names; none: all, or --case) into out;
 * names[] receives the cases in order. */
static int pipeline(const cli_opts *o, const char *out, const char *const *only, int nonly, int resume,
                    int run_cases, const char **names, int *nout, run_ctx *c, sq_error *err)
{
    int rc = SQ_OK, i, j, n = 0, idx[MBD_MAX_CASES], ncand = 0;
    for (i = 0; i < o->nsets; i++) { /* corner.KEY=V goes to the corner study */
        if (!strncmp(o->sets[i], "corner.", 7)) c->corner_sets[c->ncorner++] = o->sets[i] + 7;
        else c->veh_sets[c->nveh++] = o->sets[i];
    }
    snprintf(c->out, sizeof c->out, "%s", out);
    if ((rc = mbd_config_load(o->pos[0], c->veh_sets, c->nveh, &c->cfg, err)) != SQ_OK) return rc;
    c->have_cfg = 1;
    if ((rc = cli_beside(o->pos[0], c->cfg.pipe.corner_config, c->corner_path, sizeof c->corner_path, err)) != SQ_OK)
        return rc;
    if (c->cfg.pipe.bridge_file && *c->cfg.pipe.bridge_file) {
        if ((rc = cli_beside(o->pos[0], c->cfg.pipe.bridge_file, c->bridge_in, sizeof c->bridge_in, err)) != SQ_OK)
            return rc;
        if ((rc = br_read(c->bridge_in, &c->given, &c->ngiven, err)) != SQ_OK) return rc;
        ncand = c->ngiven;
    } else {
        ncand = c->cfg.n_cases;
    }
    for (i = 0; i < ncand && n < MBD_MAX_CASES; i++) { /* the selection, in the file's order */
        const char *nm = c->given ? c->given[i].name : c->cfg.cases[i].name;
        int take = nonly == 0 && (!o->case_name || !strcmp(o->case_name, nm));
        for (j = 0; j < nonly; j++) take |= !strcmp(only[j], nm);
        if (take) {
            idx[n] = i;
            names[n++] = nm;
        }
    }
    for (j = 0; j < nonly || (nonly == 0 && o->case_name && j == 0); j++) {
        const char *want = nonly ? only[j] : o->case_name;
        int found = 0;
        for (i = 0; i < n; i++) found |= !strcmp(names[i], want);
        if (!found)
            return sq_error_set(err, SQ_ERR_INPUT, c->given ? c->bridge_in : o->pos[0], 0, 0, want, NULL,
                                "the name of a load case", "no such case");
    }
    if (c->cfg.pipe.reference_case && *c->cfg.pipe.reference_case) {
        int found = 0;
        for (i = 0; i < ncand; i++)
            found |= !strcmp(c->given ? c->given[i].name : c->cfg.cases[i].name, c->cfg.pipe.reference_case);
        if (!found)
            return sq_error_set(err, SQ_ERR_INPUT, c->given ? c->bridge_in : o->pos[0], 0, 0, "pipeline.reference_case",
                                c->cfg.pipe.reference_case, "the name of a load case", "no such case");
    }
    if ((rc = sq_mkdir_p(c->out, err)) != SQ_OK) return rc;
    if (!c->given && c->cfg.pipe.knuckle_condense && *c->cfg.pipe.knuckle_condense) {
        /* one knuckle in both models: the MBD takes the FE knuckle's condensed stiffness */
        char kpath[4096];
        fe_study ks;
        br_condensed kc;
        sq_progress prog = {cli_progress, (void *)o};
        if ((rc = cli_beside(o->pos[0], c->cfg.pipe.knuckle_condense, kpath, sizeof kpath, err)) != SQ_OK) return rc;
        if ((rc = cli_path(c->condensed, sizeof c->condensed, err, "%s/knuckle.condensed", c->out)) != SQ_OK) return rc;
        if (!o->quiet) fprintf(stderr, "squeal: run: condensing the knuckle (%s) ...\n", kpath);
        memset(&kc, 0, sizeof kc);
        if ((rc = fe_study_load(kpath, NULL, 0, &ks, err)) != SQ_OK) return rc;
        rc = fe_study_condense(&ks, kpath, c->condensed, &kc, &prog, err);
        br_condensed_free(&kc);
        fe_study_free(&ks);
        if (rc != SQ_OK) return rc;
        sq_free(c->cfg.susp.knuckle_condensed);
        if (!(c->cfg.susp.knuckle_condensed = sq_strdup(c->condensed)))
            return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    if (c->cfg.pipe.corner_mesh == 0) { /* generate: brake.front's corner, unless a mesh is given */
        int given = 0;
        char cdir[4200];
        for (i = 0; i < c->ncorner; i++) given |= !strncmp(c->corner_sets[i], "mesh.inp=", 9);
        if (!given) {
            if ((rc = cli_path(cdir, sizeof cdir, err, "%s/corner", c->out)) != SQ_OK) return rc;
            if ((rc = cli_corner_mesh(o->pos[0], &c->cfg, cdir, o->quiet, c->corner_mesh, sizeof c->corner_mesh, err)) != SQ_OK)
                return rc;
            if ((rc = cli_path(c->corner_mesh_set, sizeof c->corner_mesh_set, err, "mesh.inp=%s", c->corner_mesh)) != SQ_OK)
                return rc;
            if (c->ncorner >= CLI_MAX_SETS)
                return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "too many --set options");
            c->corner_sets[c->ncorner++] = c->corner_mesh_set;
        }
    }
    if ((rc = fe_cea_study_load(c->corner_path, c->corner_sets, c->ncorner, &c->corner, err)) != SQ_OK) return rc;
    c->have_corner = 1;
    *nout = n;
    for (i = 0; run_cases && i < n; i++) {
        char dir[4096];
        if ((rc = cli_path(dir, sizeof dir, err, "%s/cases/%s", c->out, names[i])) != SQ_OK) return rc;
        if (resume && cli_run_case_done(dir)) {
            if (!o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): done before, kept\n", names[i], i + 1, n);
            continue;
        }
        if (c->given) rc = run_case(c, i, n, NULL, &c->given[idx[i]], err);
        else rc = run_case(c, i, n, &c->cfg.cases[idx[i]], NULL, err);
        if (rc != SQ_OK) return rc;
    }
    return SQ_OK;
}

/* --jobs: every unfinished case by a worker process (this program with --worker --case NAME on
 * the same directory), at most `jobs` at a time, one BLAS thread each; the workers take the
 * knuckle this process condensed. */
static int spawn_workers(const cli_opts *o, const run_ctx *c, const char *const *names, int n, sq_error *err)
{
    extern char **environ;
    char exe[4096], cond[4200], cmesh[4300], *argv[CLI_MAX_SETS + 24], **envp;
    const char *sets[CLI_MAX_SETS + 4];
    int i, k, ns = 0, nenv = 0, running = 0, next = 0, failed = -1, done = 0;
    pid_t pid[MBD_MAX_CASES];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return sq_error_set(err, SQ_ERR_IO, "/proc/self/exe", 0, 0, NULL, NULL, NULL, "cannot find this program");
    exe[len] = 0;
    for (i = 0; i < o->nsets; i++) sets[ns++] = o->sets[i];
    if (c->corner_mesh[0]) { /* the corner this process meshed */
        snprintf(cmesh, sizeof cmesh, "corner.%s", c->corner_mesh_set);
        sets[ns++] = cmesh;
    }
    if (c->condensed[0]) {
        char abs[4096];
        if (!realpath(c->condensed, abs)) return sq_error_set(err, SQ_ERR_IO, c->condensed, 0, 0, NULL, NULL, NULL, "cannot resolve");
        snprintf(cond, sizeof cond, "suspension.flexible.knuckle.condensed_file=%s", abs);
        sets[ns++] = cond;
        sets[ns++] = "pipeline.knuckle_condense=\"\"";
    }
    while (environ[nenv]) nenv++;
    if (!(envp = sq_malloc((size_t)(nenv + 3) * sizeof *envp))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (i = 0, k = 0; i < nenv; i++)
        if (strncmp(environ[i], "OPENBLAS_NUM_THREADS=", 21) && strncmp(environ[i], "OMP_NUM_THREADS=", 16)) envp[k++] = environ[i];
    envp[k++] = "OPENBLAS_NUM_THREADS=1";
    envp[k++] = "OMP_NUM_THREADS=1";
    envp[k] = NULL;
    for (i = 0; i < n; i++) pid[i] = 0;
    while (done < n) {
        while (failed < 0 && running < o->jobs && next < n) {
            int a = 0;
            argv[a++] = exe;
            argv[a++] = "run";
            argv[a++] = (char *)o->pos[0];
            argv[a++] = "--worker";
            argv[a++] = "--quiet";
            argv[a++] = "--case";
            argv[a++] = (char *)names[next];
            argv[a++] = "--out";
            argv[a++] = (char *)c->out;
            for (k = 0; k < ns; k++) {
                argv[a++] = "--set";
                argv[a++] = (char *)sets[k];
            }
            argv[a] = NULL;
            if (posix_spawn(&pid[next], exe, NULL, NULL, argv, envp) != 0) {
                failed = next;
                break;
            }
            if (!o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): started\n", names[next], next + 1, n);
            running++;
            next++;
        }
        if (running == 0) break;
        {
            int st;
            pid_t w = wait(&st);
            if (w < 0) break;
            for (i = 0; i < next; i++)
                if (pid[i] == w) break;
            running--;
            done++;
            if (i < next && (!WIFEXITED(st) || WEXITSTATUS(st) != 0)) {
                if (failed < 0) failed = i;
            } else if (i < next && !o->quiet) {
                fprintf(stderr, "squeal: run: case %s (%d of %d): done\n", names[i], i + 1, n);
            }
        }
        if (failed >= 0 && running == 0) break;
    }
    sq_free(envp);
    if (failed >= 0)
        return sq_error_set(err, SQ_ERR_NUMERIC, c->out, 0, 0, names[failed], NULL, NULL,
                            "the worker of this case failed (its error is above); --resume carries on");
    return SQ_OK;
}

static void ctx_free(run_ctx *c)
{
    if (c->have_corner) fe_cea_study_free(&c->corner);
    if (c->have_cfg) mbd_config_free(&c->cfg);
    sq_free(c->given);
}

static void ctx_init(run_ctx *c, const cli_opts *o, sq_error *err)
{
    memset(c, 0, sizeof *c);
    sq_error_clear(err);
    c->o = o;
}

int cmd_run(const cli_opts *o)
{
    run_ctx c;
    sq_error err;
    int rc, n = 0;
    const char *names[MBD_MAX_CASES];
    const char *out = o->out ? o->out : "squeal_run";
    ctx_init(&c, o, &err);
    rc = pipeline(o, out, NULL, 0, o->resume, o->jobs <= 1 || o->worker, names, &n, &c, &err);
    if (rc == SQ_OK && o->jobs > 1 && !o->worker) {
        const char *pending[MBD_MAX_CASES];
        int i, nt = 0;
        for (i = 0; i < n; i++) {
            char dir[4096];
            if ((rc = cli_path(dir, sizeof dir, &err, "%s/cases/%s", out, names[i])) != SQ_OK) break;
            if (o->resume && cli_run_case_done(dir)) {
                if (!o->quiet) fprintf(stderr, "squeal: run: case %s: done before, kept\n", names[i]);
                continue;
            }
            pending[nt++] = names[i];
        }
        if (rc == SQ_OK) rc = spawn_workers(o, &c, pending, nt, &err);
    }
    if (rc == SQ_OK && o->worker) {
        ctx_free(&c);
        return 0;
    }
    if (rc == SQ_OK) {
        if (!o->quiet) fprintf(stderr, "squeal: run: report ...\n");
        rc = cli_run_report(out, o->pos[0], names, n, &c.cfg.pipe, &err);
    }
    if (rc == SQ_OK) {
        if (o->json) {
            char path[4096];
            FILE *f;
            int ch;
            snprintf(path, sizeof path, "%s/report.json", out);
            if ((f = fopen(path, "r")) != NULL) {
                while ((ch = fgetc(f)) != EOF) putchar(ch);
                fclose(f);
            }
        } else {
            printf("squeal run: %d case%s; report: %s/report.html\n", n, n == 1 ? "" : "s", out);
        }
    }
    ctx_free(&c);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}

int cmd_compare(const cli_opts *o)
{
    run_ctx c;
    sq_error err;
    int rc, n = 0;
    const char *names[MBD_MAX_CASES];
    const char *out = o->out ? o->out : "squeal_compare";
    ctx_init(&c, o, &err);
    if (o->npos != 3) {
        fprintf(stderr, "squeal: compare needs CONFIG CASE_A CASE_B\n");
        return 1;
    }
    /* the cases already in out are reused: compare after run on the same directory is free */
    rc = pipeline(o, out, o->pos + 1, 2, 1, 1, names, &n, &c, &err);
    if (rc == SQ_OK) rc = cli_run_compare(out, o->pos[1], o->pos[2], &err);
    if (rc == SQ_OK) printf("squeal compare: %s against %s; report: %s/compare.html\n", o->pos[1], o->pos[2], out);
    ctx_free(&c);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}
