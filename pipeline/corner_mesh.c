/* corner_mesh.c: the brake-corner FE model from a vehicle config's brake.front dimensions. Gmsh
 * meshes the corner recipe (data/meshes/corner.geo, its DefineConstants set with -setnumber) and
 * writes the joints' reference nodes that move with the dimensions; gmsh_post (built beside this
 * program) turns the export into solids and element-face surfaces; corner.inp includes the mesh,
 * the reference nodes and the joints and materials (corner_model.inp beside the recipe). The
 * programs' paths come in pl_tools; what is happening goes to the progress callback. */
#define _XOPEN_SOURCE 700
#include "pl.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *const level_name[4] = {"coarse", "medium", "fine", "draft"};

/* Runs argv[0] (PATH search) with stdout and stderr into log; the exit status or -1. */
static int run_logged(char *const *argv, const char *log)
{
    extern char **environ;
    posix_spawn_file_actions_t fa;
    pid_t pid;
    int st = -1, rc;
    if (posix_spawn_file_actions_init(&fa) != 0) return -1;
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    if (waitpid(pid, &st, 0) < 0) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The recipe's dimensions from brake.front (m, deg). */
typedef struct corner_num {
    const char *name;
    double value;
} corner_num;

static void corner_nums(const mbd_vehicle *v, corner_num *num)
{
    const corner_num n[12] = {
        {"r_out", 0.5e-3 * v->front_disc_diameter_mm},       {"r_in", 0.5e-3 * v->front_ring_inner_diameter_mm},
        {"t_disc", 1e-3 * v->front_disc_thickness_mm},       {"pad_r_in", 1e-3 * v->front_pad_inner_radius_mm},
        {"pad_r_out", 1e-3 * v->front_pad_outer_radius_mm},  {"pad_half_deg", 0.5 * v->front_pad_arc_deg},
        {"t_lining", 1e-3 * v->front_lining_thickness_mm},   {"t_back", 1e-3 * v->front_backplate_thickness_mm},
        {"r_piston", 0.5e-3 * v->front_piston_diameter_mm},  {"vented", v->front_disc_vented},
        {"n_vanes", v->front_vanes},                         {"t_vent", 1e-3 * v->front_vent_width_mm}};
    memcpy(num, n, sizeof n);
}

/* What names a corner mesh: the recipe, the level and the dimensions, a line (into text[n]). */
static void corner_text(const char *geo, const pl_config *pc, const corner_num *num, char *text, size_t n)
{
    int a, k = snprintf(text, n, "squeal corner mesh: %s level %s", geo, level_name[pc->corner_level]);
    for (a = 0; a < 12; a++) /* geo < 4096 characters: 12 numbers fit in the rest */
        k += snprintf(text + k, n - (size_t)k, " %s=%.9g", num[a].name, num[a].value);
    snprintf(text + k, n - (size_t)k, "\n");
}

int pl_corner_mesh_shared(const char *config, const mbd_config *cfg, const pl_config *pc, const pl_tools *tools,
                          const char *base, const sq_progress *prog, char *inp, size_t ninp, sq_error *err)
{
    char geo[4096], text[4600], dir[4200];
    corner_num num[12];
    unsigned long long h = 14695981039346656037ULL; /* FNV-1a */
    const char *p;
    int rc;
    if ((rc = sq_path_beside(config, pc->corner_geo, geo, sizeof geo, err)) != SQ_OK) return rc;
    corner_nums(&cfg->veh, num);
    corner_text(geo, pc, num, text, sizeof text);
    for (p = text; *p; p++) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
    if ((rc = sq_pathf(dir, sizeof dir, err, "%s/corner-%016llx", base, h)) != SQ_OK) return rc;
    return pl_corner_mesh(config, cfg, pc, tools, dir, prog, inp, ninp, err);
}

int pl_corner_mesh(const char *config, const mbd_config *cfg, const pl_config *pc, const pl_tools *tools,
                   const char *dir, const sq_progress *prog, char *inp, size_t ninp, sq_error *err)
{
    char geo[4096], model[4300], post[4200], ref[4200], raw[4200], mesh[4200], log[4200], params[4200];
    char tmp[4300], val[12][32], lev[8], text[4600];
    char *argv[56];
    int rc, a = 0, k, st;
    FILE *f;
    corner_num num[12];
    corner_nums(&cfg->veh, num);
    /* the recipe, its joints beside it, gmsh_post beside this program */
    if ((rc = sq_path_beside(config, pc->corner_geo, geo, sizeof geo, err)) != SQ_OK) return rc;
    if (access(geo, R_OK) != 0)
        return sq_error_set(err, SQ_ERR_IO, config, 0, 0, "pipeline.corner_geo", NULL, NULL, "cannot read %s", geo);
    if ((rc = sq_path_beside(geo, "corner_model.inp", model, sizeof model, err)) != SQ_OK) return rc;
    if (!realpath(model, tmp))
        return sq_error_set(err, SQ_ERR_IO, model, 0, 0, NULL, NULL, NULL, "the corner's joints are missing beside %s", geo);
    snprintf(model, sizeof model, "%s", tmp);
    if (!tools || !tools->gmsh_post || !tools->gmsh_post[0])
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "pl_tools.gmsh_post", NULL, NULL, "the path of gmsh_post is not given");
    if ((rc = sq_pathf(post, sizeof post, err, "%s", tools->gmsh_post)) != SQ_OK) return rc;
    if (access(post, X_OK) != 0)
        return sq_error_set(err, SQ_ERR_IO, post, 0, 0, NULL, NULL, NULL, "gmsh_post not found (make builds it)");
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) return rc;
    if (!realpath(dir, tmp)) return sq_error_set(err, SQ_ERR_IO, dir, 0, 0, NULL, NULL, NULL, "cannot resolve");
    if ((rc = sq_pathf(ref, sizeof ref, err, "%s/corner_ref.inp", tmp)) != SQ_OK ||
        (rc = sq_pathf(raw, sizeof raw, err, "%s/corner_gmsh.inp", tmp)) != SQ_OK ||
        (rc = sq_pathf(mesh, sizeof mesh, err, "%s/corner_mesh.inp", tmp)) != SQ_OK ||
        (rc = sq_pathf(log, sizeof log, err, "%s/gmsh.log", tmp)) != SQ_OK ||
        (rc = sq_pathf(params, sizeof params, err, "%s/corner.params", tmp)) != SQ_OK ||
        (rc = sq_pathf(inp, ninp, err, "%s/corner.inp", tmp)) != SQ_OK) return rc;
    /* the same recipe and dimensions as last time: keep the mesh */
    corner_text(geo, pc, num, text, sizeof text);
    if ((f = fopen(params, "r")) != NULL) {
        char old[sizeof text];
        size_t n = fread(old, 1, sizeof old - 1, f);
        old[n] = 0;
        fclose(f);
        if (!strcmp(old, text) && access(inp, R_OK) == 0 && access(mesh, R_OK) == 0 && access(ref, R_OK) == 0) {
            char msg[4200];
            snprintf(msg, sizeof msg, "corner mesh %s (kept: the same dimensions)", inp);
            sq_progress_report(prog, msg, 1.0);
            return SQ_OK;
        }
    }
    remove(params);
    snprintf(lev, sizeof lev, "%d", pc->corner_level);
    a = 0;
    argv[a++] = (char *)(tools->gmsh && tools->gmsh[0] ? tools->gmsh : "gmsh");
    argv[a++] = "-3";
    argv[a++] = geo;
    argv[a++] = "-setnumber";
    argv[a++] = "level";
    argv[a++] = lev;
    for (k = 0; k < 12; k++) {
        snprintf(val[k], sizeof val[k], "%.9g", num[k].value);
        argv[a++] = "-setnumber";
        argv[a++] = (char *)num[k].name;
        argv[a++] = val[k];
    }
    argv[a++] = "-setstring";
    argv[a++] = "refout";
    argv[a++] = ref;
    argv[a++] = "-format";
    argv[a++] = "inp";
    argv[a++] = "-o";
    argv[a++] = raw;
    argv[a] = NULL;
    {
        char msg[4200];
        snprintf(msg, sizeof msg, "corner mesh: Gmsh on %s (%s)", geo, level_name[pc->corner_level]);
        sq_progress_report(prog, msg, 0.0);
    }
    st = run_logged(argv, log);
    if (st != 0 || access(raw, R_OK) != 0) {
        remove(raw);
        return sq_error_set(err, SQ_ERR_EXTERNAL, geo, 0, 0, NULL, NULL, NULL,
                            st < 0 ? "cannot run gmsh (scripts/install-deps.sh installs it); see %s"
                                   : "Gmsh failed to mesh the corner with these dimensions; see %s", log);
    }
    argv[0] = post;
    argv[1] = raw;
    argv[2] = mesh;
    argv[3] = NULL;
    st = run_logged(argv, log);
    remove(raw);
    if (st != 0)
        return sq_error_set(err, SQ_ERR_EXTERNAL, mesh, 0, 0, NULL, NULL, NULL, "gmsh_post failed (exit %d); see %s", st, log);
    /* the wrapper, then the parameters: a corner.params names a complete mesh */
    if ((rc = sq_pathf(tmp, sizeof tmp, err, "%s.tmp", inp)) != SQ_OK) return rc;
    if (!(f = fopen(tmp, "w"))) return sq_error_set(err, SQ_ERR_IO, tmp, 0, 0, NULL, NULL, NULL, "%s", strerror(errno));
    fprintf(f, "** The brake corner meshed by squeal from %s: %s", config, text);
    fprintf(f, "*INCLUDE, INPUT=corner_mesh.inp\n*INCLUDE, INPUT=corner_ref.inp\n*INCLUDE, INPUT=%s\n", model);
    if (fclose(f) != 0 || rename(tmp, inp) != 0) {
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, inp, 0, 0, NULL, NULL, NULL, "cannot write");
    }
    if (!(f = fopen(params, "w"))) return sq_error_set(err, SQ_ERR_IO, params, 0, 0, NULL, NULL, NULL, "%s", strerror(errno));
    fputs(text, f);
    if (fclose(f) != 0) return sq_error_set(err, SQ_ERR_IO, params, 0, 0, NULL, NULL, NULL, "cannot write");
    {
        char msg[4200];
        snprintf(msg, sizeof msg, "corner mesh %s", inp);
        sq_progress_report(prog, msg, 1.0);
    }
    return SQ_OK;
}
