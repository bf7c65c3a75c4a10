/* run.c: a run of the pipeline -- its configuration (the vehicle config, its pipeline.* keys,
 * the corner study), the selected cases, the knuckle condensed for the MBD and the corner meshed
 * for the FE stage, once per run. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "pl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *case_name(const pl_run *r, int i)
{
    return r->given ? r->given[i].name : r->cfg.cases[i].name;
}

/* --set assignments to the three configurations: corner.K=V to the corner study, pipeline.K=V
 * to the pipeline's, the rest to the vehicle's. */
static int route_sets(pl_run *r, const pl_open_opts *o, sq_error *err)
{
    int i;
    if (o->nsets > PL_MAX_SETS)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "more than %d --set options", PL_MAX_SETS);
    for (i = 0; i < o->nsets; i++) {
        if (!strncmp(o->sets[i], "corner.", 7)) r->corner_sets[r->ncorner++] = o->sets[i] + 7;
        else if (!strncmp(o->sets[i], "pipeline.", 9)) r->pipe_sets[r->npipe++] = o->sets[i];
        else r->veh_sets[r->nveh++] = o->sets[i];
    }
    return SQ_OK;
}

/* The selection, in the file's order: only[] (nonly > 0), or case_name, or every case. */
static int select_cases(pl_run *r, const pl_open_opts *o, sq_error *err)
{
    int i, j, ncand = r->given ? r->ngiven : r->cfg.n_cases;
    const char *file = r->given ? r->bridge_in : o->config;
    r->ncases = 0;
    for (i = 0; i < ncand && r->ncases < MBD_MAX_CASES; i++) {
        const char *nm = case_name(r, i);
        int take = o->nonly == 0 && (!o->case_name || !strcmp(o->case_name, nm));
        for (j = 0; j < o->nonly; j++) take |= !strcmp(o->only[j], nm);
        if (take) {
            r->idx[r->ncases] = i;
            r->names[r->ncases++] = nm;
        }
    }
    for (j = 0; j < o->nonly || (o->nonly == 0 && o->case_name && j == 0); j++) {
        const char *want = o->nonly ? o->only[j] : o->case_name;
        int found = 0;
        for (i = 0; i < r->ncases; i++) found |= !strcmp(r->names[i], want);
        if (!found) return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, want, NULL, "the name of a load case", "no such case");
    }
    if (r->pc.reference_case && *r->pc.reference_case) {
        int found = 0;
        for (i = 0; i < ncand; i++) found |= !strcmp(case_name(r, i), r->pc.reference_case);
        if (!found)
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, "pipeline.reference_case", r->pc.reference_case,
                                "the name of a load case", "no such case");
    }
    /* the sweep's basis: the reference case, else the first straight one, else the first; of the
     * configured cases, so that a worker given one case knows it too */
    r->basis[0] = '\0';
    if (r->pc.reuse && ncand > 1) {
        int b = 0;
        if (r->pc.reference_case && *r->pc.reference_case) {
            for (i = 0; i < ncand; i++)
                if (!strcmp(case_name(r, i), r->pc.reference_case)) b = i;
        } else {
            for (i = ncand - 1; i >= 0; i--)
                if ((r->given ? r->given[i].steering_wheel_angle_deg : r->cfg.cases[i].steering_wheel_angle_deg) == 0) b = i;
        }
        snprintf(r->basis, sizeof r->basis, "%s", case_name(r, b));
    }
    return SQ_OK;
}

int pl_basis_index(const pl_run *r)
{
    int i;
    for (i = 0; r->basis[0] && i < r->ncases; i++)
        if (!strcmp(r->names[i], r->basis)) return i;
    return -1;
}

/* One knuckle in both models: the MBD takes the FE knuckle's condensed stiffness. */
static int condense_knuckle(pl_run *r, const pl_open_opts *o, const sq_progress *prog, sq_error *err)
{
    char kpath[4096], msg[4200];
    fe_study ks;
    br_condensed kc;
    int rc;
    if ((rc = sq_path_beside(o->config, r->pc.knuckle_condense, kpath, sizeof kpath, err)) != SQ_OK) return rc;
    if ((rc = sq_pathf(r->condensed, sizeof r->condensed, err, "%s/knuckle.condensed", r->out)) != SQ_OK) return rc;
    snprintf(msg, sizeof msg, "condensing the knuckle (%s)", kpath);
    sq_progress_report(prog, msg, 0.0);
    memset(&kc, 0, sizeof kc);
    if ((rc = fe_study_load(kpath, NULL, 0, &ks, err)) != SQ_OK) return rc;
    rc = fe_study_condense(&ks, kpath, r->condensed, &kc, prog, err);
    br_condensed_free(&kc);
    fe_study_free(&ks);
    if (rc != SQ_OK) return rc;
    sq_free(r->cfg.susp.knuckle_condensed);
    if (!(r->cfg.susp.knuckle_condensed = sq_strdup(r->condensed)))
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    return SQ_OK;
}

int pl_open(pl_run *r, const pl_open_opts *o, const sq_progress *prog, sq_error *err)
{
    int rc, i;
    memset(r, 0, sizeof *r);
    if ((rc = sq_pathf(r->config, sizeof r->config, err, "%s", o->config)) != SQ_OK) return rc;
    if ((rc = sq_pathf(r->out, sizeof r->out, err, "%s", o->out)) != SQ_OK) return rc;
    if ((rc = route_sets(r, o, err)) != SQ_OK) return rc;
    if ((rc = pl_config_load(o->config, r->pipe_sets, r->npipe, &r->pc, err)) != SQ_OK) return rc;
    r->have_pc = 1;
    if ((rc = mbd_config_load(o->config, r->veh_sets, r->nveh, &r->cfg, err)) != SQ_OK) return rc;
    r->have_cfg = 1;
    if ((rc = sq_path_beside(o->config, r->pc.corner_config, r->corner_path, sizeof r->corner_path, err)) != SQ_OK)
        return rc;
    if (r->pc.bridge_file && *r->pc.bridge_file) {
        if ((rc = sq_path_beside(o->config, r->pc.bridge_file, r->bridge_in, sizeof r->bridge_in, err)) != SQ_OK)
            return rc;
        if ((rc = br_read(r->bridge_in, &r->given, &r->ngiven, err)) != SQ_OK) return rc;
    }
    if ((rc = select_cases(r, o, err)) != SQ_OK) return rc;
    if ((rc = sq_mkdir_p(r->out, err)) != SQ_OK) return rc;
    if (o->prepare && !r->given && r->pc.knuckle_condense && *r->pc.knuckle_condense &&
        (rc = condense_knuckle(r, o, prog, err)) != SQ_OK)
        return rc;
    if (o->prepare && r->pc.corner_mesh == 0) { /* generate: brake.front's corner, unless a mesh is given */
        int given = 0;
        char cdir[4200];
        for (i = 0; i < r->ncorner; i++) given |= !strncmp(r->corner_sets[i], "mesh.inp=", 9);
        if (!given && o->mesh_cache && *o->mesh_cache) {
            if ((rc = pl_corner_mesh_shared(o->config, &r->cfg, &r->pc, &o->tools, o->mesh_cache, prog, r->corner_mesh,
                                            sizeof r->corner_mesh, err)) != SQ_OK)
                return rc;
        } else if (!given) {
            if ((rc = sq_pathf(cdir, sizeof cdir, err, "%s/corner", r->out)) != SQ_OK) return rc;
            if ((rc = pl_corner_mesh(o->config, &r->cfg, &r->pc, &o->tools, cdir, prog, r->corner_mesh,
                                     sizeof r->corner_mesh, err)) != SQ_OK)
                return rc;
        }
        if (!given) {
            if ((rc = sq_pathf(r->corner_mesh_set, sizeof r->corner_mesh_set, err, "mesh.inp=%s", r->corner_mesh)) != SQ_OK)
                return rc;
            r->corner_sets[r->ncorner++] = r->corner_mesh_set; /* corner_sets has room for one more */
        }
    }
    if ((rc = fe_cea_study_load(r->corner_path, r->corner_sets, r->ncorner, &r->corner, err)) != SQ_OK) return rc;
    r->have_corner = 1;
    return SQ_OK;
}

int pl_run_sets(const pl_run *r, const char **sets, int *n, int max, char bufs[2][4300], sq_error *err)
{
    int rc;
    if (r->corner_mesh[0]) { /* the corner this run meshed */
        if (*n >= max) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "too many --set options");
        if ((rc = sq_pathf(bufs[0], 4300, err, "corner.%s", r->corner_mesh_set)) != SQ_OK) return rc;
        sets[(*n)++] = bufs[0];
    }
    if (r->condensed[0]) { /* the knuckle this run condensed, not condensed again */
        char abs[4096];
        if (*n + 2 > max) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "too many --set options");
        if (!realpath(r->condensed, abs)) return sq_error_set(err, SQ_ERR_IO, r->condensed, 0, 0, NULL, NULL, NULL, "cannot resolve");
        if ((rc = sq_pathf(bufs[1], 4300, err, "suspension.flexible.knuckle.condensed_file=%s", abs)) != SQ_OK) return rc;
        sets[(*n)++] = bufs[1];
        sets[(*n)++] = "pipeline.knuckle_condense=\"\"";
    }
    return SQ_OK;
}

void pl_close(pl_run *r)
{
    if (r->have_corner) fe_cea_study_free(&r->corner);
    if (r->have_cfg) mbd_config_free(&r->cfg);
    if (r->have_pc) pl_config_free(&r->pc);
    sq_free(r->given);
    memset(r, 0, sizeof *r);
}
