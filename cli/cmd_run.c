/* cmd_run.c: `squeal run`, `squeal study`, `squeal compare` and `squeal corner` -- the pipeline's
 * commands. The pipeline is pipeline/ (pl.h); this file parses, schedules the cases (in this
 * process, or by --jobs worker processes of this program on the same run directory) and a
 * study's points, prints progress and warnings, and says where the report is. */
#define _XOPEN_SOURCE 700
#include "cli.h"
#include "../pipeline/pl.h"

#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <spawn.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

/* gmsh from PATH, gmsh_post beside this program (the build puts it there). */
static int cli_tools(pl_tools *t, char *post, size_t n, sq_error *err)
{
    char exe[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return sq_error_set(err, SQ_ERR_IO, "/proc/self/exe", 0, 0, NULL, NULL, NULL, "cannot find this program");
    exe[len] = 0;
    *strrchr(exe, '/') = 0;
    t->gmsh = "gmsh";
    t->gmsh_post = post;
    return sq_pathf(post, n, err, "%s/gmsh_post", exe);
}

/* The vehicle config and its pipeline keys, --set split between them (squeal corner). */
static int cli_split_load(const cli_opts *o, mbd_config *cfg, pl_config *pc, sq_error *err)
{
    const char *veh[CLI_MAX_SETS], *pipe[CLI_MAX_SETS];
    int i, nv = 0, np = 0, rc;
    for (i = 0; i < o->nsets; i++) {
        if (!strncmp(o->sets[i], "pipeline.", 9)) pipe[np++] = o->sets[i];
        else veh[nv++] = o->sets[i];
    }
    if ((rc = pl_config_load(o->pos[0], pipe, np, pc, err)) != SQ_OK) return rc;
    return mbd_config_load(o->pos[0], veh, nv, cfg, err);
}

/* Progress of a run, "squeal: run: STAGE" (no percentages: a case's stages say what runs). */
static void run_progress(void *ctx, const char *stage, double fraction)
{
    const cli_opts *o = ctx;
    if (o->quiet) return;
    if (!strncmp(stage, "case ", 5) || !strncmp(stage, "corner mesh", 11) || !strncmp(stage, "condensing", 10))
        fprintf(stderr, "squeal: run: %s%s\n", stage, fraction < 1 ? " ..." : "");
    else
        cli_progress(ctx, stage, fraction);
}

/* The cases in this process, finished ones kept with --resume; each case's warnings printed. */
static int run_here(const cli_opts *o, pl_run *r, int resume, const sq_progress *prog, sq_error *err)
{
    int i, rc = SQ_OK;
    pl_case *c = sq_malloc(sizeof *c);
    int b = pl_basis_index(r), j;
    if (!c) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (j = 0; j < r->ncases; j++) { /* the sweep's basis case first: the others start from it */
        char dir[4096], pre[96];
        i = b < 0 ? j : j == 0 ? b : j <= b ? j - 1 : j;
        if ((rc = sq_pathf(dir, sizeof dir, err, "%s/cases/%s", r->out, r->names[i])) != SQ_OK) break;
        if (resume && pl_case_done(dir)) {
            if (!o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): done before, kept\n", r->names[i], i + 1, r->ncases);
            continue;
        }
        if ((rc = pl_case_run(r, i, c, prog, err)) != SQ_OK) break;
        snprintf(pre, sizeof pre, "case %s: ", r->names[i]);
        if (!o->worker) cli_warnings(&c->warn, pre); /* a worker's reach its parent by the case file */
    }
    sq_free(c);
    return j == r->ncases ? SQ_OK : rc;
}

/* The warnings of the run's cases, from their files (what workers found, too). */
static void print_case_warnings(const pl_run *r)
{
    pl_case *c = sq_malloc(sizeof *c);
    int i;
    for (i = 0; c && i < r->ncases; i++) {
        char dir[4096], pre[96];
        sq_error e;
        sq_error_clear(&e);
        if (sq_pathf(dir, sizeof dir, &e, "%s/cases/%s", r->out, r->names[i]) != SQ_OK || pl_case_read(dir, c, &e) != SQ_OK)
            continue;
        snprintf(pre, sizeof pre, "case %s: ", r->names[i]);
        cli_warnings(&c->warn, pre);
    }
    sq_free(c);
}

static int open_run(const cli_opts *o, const char *out, const char *const *only, int nonly, const char *mesh_cache,
                    pl_run *r, char *post, const sq_progress *prog, sq_error *err)
{
    pl_open_opts po;
    int rc;
    memset(&po, 0, sizeof po);
    po.config = o->pos[0];
    po.out = out;
    po.sets = o->sets;
    po.nsets = o->nsets;
    po.only = only;
    po.nonly = nonly;
    po.case_name = o->case_name;
    if (!only && o->ncases > 1) { /* several --case */
        po.only = o->cases;
        po.nonly = o->ncases;
    }
    po.prepare = 1;
    po.mesh_cache = mesh_cache;
    if ((rc = cli_tools(&po.tools, post, 4096, err)) != SQ_OK) return rc;
    return pl_open(r, &po, prog, err);
}

/* --jobs: the items by worker processes, at most `jobs` at a time, one BLAS thread each. */
static int spawn_items(const cli_opts *o, const work_item *it, int n, sq_error *err)
{
    extern char **environ;
    char exe[4096], *argv[2 * CLI_MAX_SETS + 40], **envp;
    int i, k, nenv = 0, running = 0, next = 0, failed = -1, done = 0;
    pid_t *pid;
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return sq_error_set(err, SQ_ERR_IO, "/proc/self/exe", 0, 0, NULL, NULL, NULL, "cannot find this program");
    exe[len] = 0;
    for (i = 0; i < n; i++)
        if (it[i].nsets > CLI_MAX_SETS) /* what a worker's command line takes */
            return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL,
                                "more than %d --set options for a worker (the run's, a study point's and the corner's)",
                                CLI_MAX_SETS);
    while (environ[nenv]) nenv++;
    envp = sq_malloc((size_t)(nenv + 3) * sizeof *envp);
    pid = sq_calloc((size_t)(n ? n : 1), sizeof *pid);
    if (!envp || !pid) {
        sq_free(envp);
        sq_free(pid);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (i = 0, k = 0; i < nenv; i++)
        if (strncmp(environ[i], "OPENBLAS_NUM_THREADS=", 21) && strncmp(environ[i], "OMP_NUM_THREADS=", 16)) envp[k++] = environ[i];
    envp[k++] = "OPENBLAS_NUM_THREADS=1";
    envp[k++] = "OMP_NUM_THREADS=1";
    envp[k] = NULL;
    while (done < n) {
        while (failed < 0 && running < o->jobs && next < n) {
            int a = 0;
            argv[a++] = exe;
            argv[a++] = "run";
            argv[a++] = (char *)o->pos[0];
            argv[a++] = "--worker";
            argv[a++] = "--quiet";
            argv[a++] = "--case";
            argv[a++] = (char *)it[next].name;
            argv[a++] = "--out";
            argv[a++] = (char *)it[next].out;
            for (k = 0; k < it[next].nsets; k++) {
                argv[a++] = "--set";
                argv[a++] = (char *)it[next].sets[k];
            }
            argv[a] = NULL;
            if (posix_spawn(&pid[next], exe, NULL, NULL, argv, envp) != 0) {
                failed = next;
                break;
            }
            if (!o->quiet) fprintf(stderr, "squeal: run: case %s (%d of %d): started\n", it[next].label, next + 1, n);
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
                fprintf(stderr, "squeal: run: case %s (%d of %d): done\n", it[i].label, i + 1, n);
            }
        }
        if (failed >= 0 && running == 0) break;
    }
    sq_free(envp);
    sq_free(pid);
    if (failed >= 0)
        return sq_error_set(err, SQ_ERR_NUMERIC, it[failed].out, 0, 0, it[failed].name, NULL, NULL,
                            "the worker of this case failed (its error is above); --resume carries on");
    return SQ_OK;
}

/* The cases of run r still to run (with --resume, those without a complete case.json) into
 * pending[*n]; the kept ones said. */
static int pending_cases(const cli_opts *o, const pl_run *r, const char **pending, int *n, sq_error *err)
{
    int i, rc;
    *n = 0;
    for (i = 0; i < r->ncases; i++) {
        char dir[4096];
        if ((rc = sq_pathf(dir, sizeof dir, err, "%s/cases/%s", r->out, r->names[i])) != SQ_OK) return rc;
        if (o->resume && pl_case_done(dir)) {
            if (!o->quiet) fprintf(stderr, "squeal: run: case %s: done before, kept\n", r->names[i]);
            continue;
        }
        pending[(*n)++] = r->names[i];
    }
    return SQ_OK;
}

/* Wave by wave, the largest first in a wave (a stable order among equals): the run ends sooner
 * on N workers. */
static void sort_items(work_item *it, int n)
{
    int i, j;
    for (i = 1; i < n; i++) {
        work_item w = it[i];
        for (j = i; j > 0 && (it[j - 1].wave > w.wave || (it[j - 1].wave == w.wave && it[j - 1].cost < w.cost)); j--)
            it[j] = it[j - 1];
        it[j] = w;
    }
}

/* The run's cases as items for workers: the sets that make a worker's run this one (the knuckle
 * this process condensed, the corner it meshed) into sets[] with their texts in bufs. */
static int case_items(const cli_opts *o, const pl_run *c, const char *const *names, int n, work_item *it,
                      const char **sets, char bufs[2][4300], sq_error *err)
{
    int i, ns = 0, rc;
    for (i = 0; i < o->nsets; i++) sets[ns++] = o->sets[i];
    if ((rc = pl_run_sets(c, sets, &ns, CLI_MAX_SETS + 4, bufs, err)) != SQ_OK) return rc;
    for (i = 0; i < n && i < MBD_MAX_CASES; i++)
        it[i] = (work_item){c->out, names[i], names[i], sets, ns, 0, strcmp(names[i], c->basis) ? 1 : 0};
    return SQ_OK;
}

static int run_item(const cli_opts *o, const work_item *w, sq_error *err);

/* The items wave by wave (a sweep's basis cases first: the others start from their run's), over
 * the MPI ranks or by --jobs workers; n < 0: this process failed before them (the ranks stop). */
static int run_waves(const cli_opts *o, work_item *it, int n, sq_error *err)
{
    int w, rc = SQ_OK, got, mpi = cli_mpi_size() > 1;
    if (n > 0) sort_items(it, n);
    for (w = 0; w < 2 && rc == SQ_OK && n > 0; w++) {
        int a, b;
        for (a = 0; a < n && it[a].wave < w; a++) ;
        for (b = a; b < n && it[b].wave == w; b++) ;
        if (b > a) rc = mpi ? cli_mpi_items(o, it + a, b - a, run_item, &got, err) : spawn_items(o, it + a, b - a, err);
    }
    if (mpi) cli_mpi_items(o, NULL, n < 0 || rc != SQ_OK ? -1 : 0, run_item, &got, err); /* the ranks stop */
    return rc;
}

/* --jobs: every unfinished case of run c by a worker process on its directory. */
static int spawn_workers(const cli_opts *o, const pl_run *c, const char *const *names, int n, sq_error *err)
{
    char bufs[2][4300];
    const char *sets[CLI_MAX_SETS + 4];
    work_item it[MBD_MAX_CASES];
    int rc = case_items(o, c, names, n, it, sets, bufs, err);
    return rc == SQ_OK ? run_waves(o, it, n < MBD_MAX_CASES ? n : MBD_MAX_CASES, err) : rc;
}

/* An item in this process (an MPI rank's): its case on its run directory, as a --jobs worker
 * runs it (no report; warnings into the case file). */
static int run_item(const cli_opts *o, const work_item *w, sq_error *err)
{
    cli_opts po = *o;
    pl_run *r;
    char post[4096];
    int rc;
    if (w->nsets > CLI_MAX_SETS)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "more than %d --set options for a case", CLI_MAX_SETS);
    if (!(r = sq_calloc(1, sizeof *r))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    memcpy((void *)po.sets, w->sets, (size_t)w->nsets * sizeof *w->sets);
    po.nsets = w->nsets;
    po.case_name = w->name;
    po.ncases = 0;
    po.worker = 1;
    po.quiet = 1;
    po.nvary = 0;
    rc = open_run(&po, w->out, NULL, 0, NULL, r, post, NULL, err);
    if (rc == SQ_OK) rc = run_here(&po, r, 0, NULL, err);
    pl_close(r);
    sq_free(r);
    return rc;
}

/* An MPI rank other than 0: rank 0 prepares the run or the points; this rank runs cases. */
static int other_rank(const cli_opts *o)
{
    sq_error e;
    int rc, got;
    sq_error_clear(&e);
    do /* list by list (a sweep's waves) until the empty one */
        rc = cli_mpi_items(o, NULL, 0, run_item, &got, &e);
    while (rc == SQ_OK && got > 0);
    return rc == SQ_OK ? 0 : cli_fail(&e, rc);
}

/* squeal run over the ranks of an MPI job: rank 0 prepares and lists the cases, every rank runs
 * them, rank 0 reports. */
static int run_ranks(const cli_opts *o)
{
    const char *out = o->out ? o->out : "squeal_run";
    sq_error err;
    pl_run *r;
    sq_progress prog = {run_progress, (void *)o};
    char post[4096], bufs[2][4300];
    const char *sets[CLI_MAX_SETS + 4], *pending[MBD_MAX_CASES];
    work_item it[MBD_MAX_CASES];
    int rc, rc2, nt = 0;
    sq_error_clear(&err);
    if (!(r = sq_calloc(1, sizeof *r))) {
        run_waves(o, NULL, -1, &err);
        return cli_fail(&err, sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL));
    }
    rc = open_run(o, out, NULL, 0, NULL, r, post, &prog, &err);
    if (rc == SQ_OK) rc = pending_cases(o, r, pending, &nt, &err);
    if (rc == SQ_OK) rc = case_items(o, r, pending, nt, it, sets, bufs, &err);
    if (rc == SQ_OK && !o->quiet)
        fprintf(stderr, "squeal: run: %d case%s over %d MPI ranks\n", nt, nt == 1 ? "" : "s", cli_mpi_size());
    rc2 = run_waves(o, it, rc == SQ_OK ? nt : -1, &err);
    if (rc == SQ_OK) rc = rc2;
    if (rc == SQ_OK) {
        print_case_warnings(r);
        if (!o->quiet) fprintf(stderr, "squeal: run: report ...\n");
        rc = pl_report(out, o->pos[0], r->names, r->ncases, &r->pc, &err);
        if (rc == SQ_OK) cli_viewer_assets(out, r->pc.three_js_dir);
    }
    if (rc == SQ_OK) {
        if (o->json) {
            char path[4200];
            snprintf(path, sizeof path, "%s/report.json", out);
            cli_cat(path);
        } else {
            printf("squeal run: %d case%s (%d MPI ranks); report: %s/report.html\n", r->ncases, r->ncases == 1 ? "" : "s",
                   cli_mpi_size(), out);
        }
    }
    pl_close(r);
    sq_free(r);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}

int cmd_run(const cli_opts *o)
{
    pl_run *r;
    sq_error err;
    sq_progress prog = {run_progress, (void *)o};
    char post[4096];
    int rc;
    const char *out = o->out ? o->out : "squeal_run";
    if (cli_mpi_size() > 1 && !o->worker) return cli_mpi_rank() > 0 ? other_rank(o) : run_ranks(o);
    r = sq_calloc(1, sizeof *r);
    sq_error_clear(&err);
    if (!r) return cli_fail(&err, sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL));
    rc = open_run(o, out, NULL, 0, NULL, r, post, &prog, &err);
    if (rc == SQ_OK && (o->jobs <= 1 || o->worker)) rc = run_here(o, r, o->resume, &prog, &err);
    if (rc == SQ_OK && o->jobs > 1 && !o->worker) {
        const char *pending[MBD_MAX_CASES];
        int nt = 0;
        rc = pending_cases(o, r, pending, &nt, &err);
        if (rc == SQ_OK) rc = spawn_workers(o, r, pending, nt, &err);
        if (rc == SQ_OK) print_case_warnings(r);
    }
    if (rc == SQ_OK && !o->worker) {
        if (!o->quiet) fprintf(stderr, "squeal: run: report ...\n");
        rc = pl_report(out, o->pos[0], r->names, r->ncases, &r->pc, &err);
        if (rc == SQ_OK) cli_viewer_assets(out, r->pc.three_js_dir);
    }
    if (rc == SQ_OK && !o->worker) {
        if (o->json) {
            char path[4096];
            snprintf(path, sizeof path, "%s/report.json", out);
            cli_cat(path);
        } else {
            printf("squeal run: %d case%s; report: %s/report.html\n", r->ncases, r->ncases == 1 ? "" : "s", out);
        }
    }
    pl_close(r);
    sq_free(r);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}

/* Progress of a study's point: "squeal: study: pNNN: STAGE". */
typedef struct study_ctx {
    const cli_opts *o;
    const char *point;
} study_ctx;

static void study_progress(void *ctx, const char *stage, double fraction)
{
    const study_ctx *c = ctx;
    char msg[600];
    if (c->o->quiet) return;
    if (!strncmp(stage, "case ", 5) || !strncmp(stage, "corner mesh", 11) || !strncmp(stage, "condensing", 10)) {
        fprintf(stderr, "squeal: study: %s: %s%s\n", c->point, stage, fraction < 1 ? " ..." : "");
    } else {
        snprintf(msg, sizeof msg, "%s: %s", c->point, stage);
        cli_progress((void *)c->o, msg, fraction);
    }
}

/* What a study carries from point to point: the cases (the first point's; a later point that
 * selects others is an error) and the knuckle the first point condensed, for the others. */
typedef struct study_state {
    const cli_opts *o;
    const pl_study *st;
    const char *out;
    char names[MBD_MAX_CASES][64];
    int ncases;
    int reuse_knuckle;             /* no varied key changes the knuckle */
    int dispatched;                /* under MPI: the ranks were given the cases (or told there are none) */
    char knuckle[2][4300];
    int nknuckle;
} study_state;

/* A point: its directory, name and --set list (the study's, the knuckle's, the point's values,
 * and once opened what a worker needs, pl_run_sets). */
typedef struct study_pt {
    char name[16], dir[4200];
    const char *sets[CLI_MAX_SETS + PL_STUDY_MAX_KEYS + 8];
    int ns;
    char vbuf[PL_STUDY_MAX_KEYS][PL_STUDY_SET_LEN];
    char rbuf[2][4300];
    double cost;                   /* the corner's nodes x the modes asked (the largest first) */
} study_pt;

/* Opens point p into r (its corner meshed in the study's shared directory, the knuckle condensed
 * by the first point only) and fills pt; progress through prog. */
static int open_point(study_state *ss, int p, study_pt *pt, pl_run *r, const sq_progress *prog, sq_error *err)
{
    const cli_opts *o = ss->o;
    cli_opts po = *o;
    char cache[4200], post[4096];
    int i, rc;
    pl_study_point_name(p, pt->name, sizeof pt->name);
    pt->ns = 0;
    for (i = 0; i < o->nsets; i++) pt->sets[pt->ns++] = o->sets[i];
    for (i = 0; i < ss->nknuckle; i++) pt->sets[pt->ns++] = ss->knuckle[i];
    if ((rc = pl_study_point_sets(ss->st, p, pt->vbuf, pt->sets + pt->ns, err)) != SQ_OK) return rc;
    pt->ns += ss->st->nkeys;
    if (pt->ns > CLI_MAX_SETS)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "--set", NULL, NULL, "more than %d --set and --vary options", CLI_MAX_SETS);
    memcpy((void *)po.sets, pt->sets, (size_t)pt->ns * sizeof *pt->sets);
    po.nsets = pt->ns;
    if ((rc = sq_pathf(pt->dir, sizeof pt->dir, err, "%s/points/%s", ss->out, pt->name)) != SQ_OK ||
        (rc = sq_pathf(cache, sizeof cache, err, "%s/meshes", ss->out)) != SQ_OK)
        return rc;
    if (!o->quiet) {
        fprintf(stderr, "squeal: study: point %s (%d of %d):", pt->name, p + 1, ss->st->npoints);
        for (i = 0; i < ss->st->nkeys; i++) fprintf(stderr, " %s", pt->vbuf[i]);
        fprintf(stderr, "\n");
    }
    if ((rc = open_run(&po, pt->dir, NULL, 0, cache, r, post, prog, err)) != SQ_OK) return rc;
    if (ss->ncases == 0) {
        ss->ncases = r->ncases;
        for (i = 0; i < r->ncases; i++) snprintf(ss->names[i], 64, "%s", r->names[i]);
    } else {
        for (i = 0; i < r->ncases && i < ss->ncases && !strcmp(ss->names[i], r->names[i]); i++) ;
        if (i != r->ncases || i != ss->ncases)
            return sq_error_set(err, SQ_ERR_INPUT, "--vary", 0, 0, pt->name, NULL, NULL,
                                "the point selects other load cases than the first (%d, not %d): a study's points "
                                "share their cases (vary a case's keys, not the list)", r->ncases, ss->ncases);
    }
    if (ss->reuse_knuckle && ss->nknuckle == 0 && r->condensed[0]) { /* the next points take this knuckle */
        char abs[4096];
        if (realpath(r->condensed, abs)) {
            snprintf(ss->knuckle[0], 4300, "suspension.flexible.knuckle.condensed_file=%s", abs);
            snprintf(ss->knuckle[1], 4300, "pipeline.knuckle_condense=\"\"");
            ss->nknuckle = 2;
        }
    }
    pt->cost = (double)r->corner.base.mesh->nn * (double)r->corner.modes.count;
    return pl_run_sets(r, pt->sets, &pt->ns, (int)(sizeof pt->sets / sizeof pt->sets[0]), pt->rbuf, err);
}

/* Whether point pt's cases are all finished (with --resume) and it has its report. */
static int point_kept(const study_state *ss, const study_pt *pt, int *cases_done)
{
    char rep[4300];
    int i;
    *cases_done = ss->o->resume;
    for (i = 0; i < ss->ncases && *cases_done; i++) {
        char cd[4300];
        snprintf(cd, sizeof cd, "%s/cases/%s", pt->dir, ss->names[i]);
        *cases_done = pl_case_done(cd);
    }
    snprintf(rep, sizeof rep, "%s/report.json", pt->dir);
    return *cases_done && access(rep, R_OK) == 0;
}

/* A point's report from its case files (the point's pipeline keys), and where it is. */
static int point_report(const study_state *ss, const study_pt *pt, sq_error *err)
{
    const char *pipe[CLI_MAX_SETS + PL_STUDY_MAX_KEYS + 8], *nm[MBD_MAX_CASES];
    char shown[4400];
    pl_config pc;
    int i, np = 0, rc;
    for (i = 0; i < pt->ns; i++)
        if (!strncmp(pt->sets[i], "pipeline.", 9)) pipe[np++] = pt->sets[i];
    for (i = 0; i < ss->ncases; i++) nm[i] = ss->names[i];
    if ((rc = pl_config_load(ss->o->pos[0], pipe, np, &pc, err)) != SQ_OK) return rc;
    rc = pl_report(pt->dir, ss->o->pos[0], nm, ss->ncases, &pc, err);
    if (rc == SQ_OK) cli_viewer_assets(pt->dir, pc.three_js_dir);
    pl_config_free(&pc);
    if (rc == SQ_OK && !ss->o->quiet)
        fprintf(stderr, "squeal: study: point %s: report %s/report.html\n", pt->name, cli_shown(ss->o, pt->dir, shown, sizeof shown));
    return rc;
}

/* The points one after another in this process: each opened, its cases run, its report. */
static int study_here(study_state *ss, sq_error *err)
{
    study_pt *pt = sq_malloc(sizeof *pt);
    pl_run *r = sq_calloc(1, sizeof *r); /* pl_close: zeroed or opened */
    study_ctx ctx = {ss->o, NULL};
    sq_progress prog = {study_progress, &ctx};
    int p, rc = SQ_OK, done;
    if (!pt || !r) {
        sq_free(pt);
        sq_free(r);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    for (p = 0; rc == SQ_OK && p < ss->st->npoints; p++) {
        cli_opts po = *ss->o;
        ctx.point = pt->name;
        rc = open_point(ss, p, pt, r, &prog, err);
        if (rc == SQ_OK && point_kept(ss, pt, &done)) {
            if (!ss->o->quiet) fprintf(stderr, "squeal: study: point %s: done before, kept\n", pt->name);
        } else if (rc == SQ_OK) { /* its cases to run, or only its report to write */
            if (done && !ss->o->quiet) fprintf(stderr, "squeal: study: point %s: done before, kept\n", pt->name);
            memcpy((void *)po.sets, pt->sets, (size_t)pt->ns * sizeof *pt->sets);
            po.nsets = pt->ns;
            if (!done) rc = run_here(&po, r, ss->o->resume, &prog, err);
            if (rc == SQ_OK) rc = point_report(ss, pt, err);
        }
        pl_close(r);
    }
    sq_free(pt);
    sq_free(r);
    return rc;
}

/* --jobs: every point opened in turn (its corner meshed, the knuckle condensed once), then every
 * unfinished (point, case) by the workers at once, then the points' reports. */
static int study_workers(study_state *ss, sq_error *err)
{
    const int np = ss->st->npoints;
    study_pt *pt = sq_calloc((size_t)np, sizeof *pt);
    pl_run *r = sq_calloc(1, sizeof *r); /* pl_close: zeroed or opened */
    work_item *it = sq_calloc((size_t)np * MBD_MAX_CASES, sizeof *it);
    char (*label)[96] = sq_calloc((size_t)np * MBD_MAX_CASES, sizeof *label);
    unsigned char *kept = sq_calloc((size_t)np, 1);
    study_ctx ctx = {ss->o, NULL};
    sq_progress prog = {study_progress, &ctx};
    int p, i, rc = SQ_OK, n = 0, done;
    if (!pt || !r || !it || !label || !kept) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (p = 0; rc == SQ_OK && p < np; p++) {
        ctx.point = pt[p].name;
        rc = open_point(ss, p, &pt[p], r, &prog, err);
        if (rc == SQ_OK) kept[p] = (unsigned char)point_kept(ss, &pt[p], &done);
        if (rc == SQ_OK && done && !ss->o->quiet) fprintf(stderr, "squeal: study: point %s: done before, kept\n", pt[p].name);
        for (i = 0; rc == SQ_OK && !kept[p] && i < ss->ncases; i++) {
            char cd[4300];
            snprintf(cd, sizeof cd, "%s/cases/%s", pt[p].dir, ss->names[i]);
            if (ss->o->resume && pl_case_done(cd)) continue;
            snprintf(label[n], sizeof label[n], "%s %s", pt[p].name, ss->names[i]);
            it[n] = (work_item){pt[p].dir, ss->names[i], label[n], pt[p].sets, pt[p].ns, pt[p].cost,
                                strcmp(ss->names[i], r->basis) ? 1 : 0};
            n++;
        }
        if (r) pl_close(r);
    }
    if (cli_mpi_size() > 1) { /* over the ranks (-1: this rank failed; the others stop) */
        int r2 = run_waves(ss->o, it, rc == SQ_OK ? n : -1, err);
        ss->dispatched = 1;
        if (rc == SQ_OK) rc = r2;
    } else if (rc == SQ_OK) {
        rc = run_waves(ss->o, it, n, err);
    }
    for (p = 0; rc == SQ_OK && p < np; p++) {
        pl_case *c = sq_malloc(sizeof *c);
        for (i = 0; c && i < ss->ncases; i++) { /* what the workers found */
            char cd[4300], pre[128];
            sq_error e;
            sq_error_clear(&e);
            snprintf(cd, sizeof cd, "%s/cases/%s", pt[p].dir, ss->names[i]);
            if (kept[p] || pl_case_read(cd, c, &e) != SQ_OK) continue;
            snprintf(pre, sizeof pre, "%s case %s: ", pt[p].name, ss->names[i]);
            cli_warnings(&c->warn, pre);
        }
        sq_free(c);
        if (!kept[p]) rc = point_report(ss, &pt[p], err);
    }
    sq_free(pt);
    sq_free(r);
    sq_free(it);
    sq_free(label);
    sq_free(kept);
    return rc;
}

int cmd_study(const cli_opts *o)
{
    pl_study st;
    sq_error err;
    study_state *ss = sq_calloc(1, sizeof *ss);
    char path[4300];
    const char *nm[MBD_MAX_CASES];
    const char *out = o->out ? o->out : "squeal_study";
    int rc, k;
    if (cli_mpi_rank() > 0) {
        sq_free(ss);
        return other_rank(o);
    }
    sq_error_clear(&err);
    memset(&st, 0, sizeof st);
    if (!ss) return cli_fail(&err, sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL));
    rc = pl_study_make(&st, o->vary, o->nvary, o->sample, o->seed_given ? o->seed : 1, &err);
    if (rc == SQ_OK) rc = pl_study_check(&st, o->pos[0], o->sets, o->nsets, &err);
    ss->o = o;
    ss->st = &st;
    ss->out = out;
    ss->reuse_knuckle = 1;
    for (k = 0; rc == SQ_OK && k < st.nkeys; k++) /* a varied knuckle is condensed per point */
        if (!strncmp(st.key[k].key, "pipeline.knuckle_condense", 25) || !strncmp(st.key[k].key, "suspension.flexible.knuckle", 27))
            ss->reuse_knuckle = 0;
    if (rc == SQ_OK) rc = sq_mkdir_p(out, &err);
    if (rc == SQ_OK) rc = pl_study_begin(&st, out, o->resume, &err);
    if (rc == SQ_OK && !o->quiet)
        fprintf(stderr, "squeal: study: %d point%s (%s) of %d key%s\n", st.npoints, st.npoints == 1 ? "" : "s",
                st.sample ? "a Latin hypercube" : "the full grid", st.nkeys, st.nkeys == 1 ? "" : "s");
    if (rc == SQ_OK) rc = o->jobs > 1 || cli_mpi_size() > 1 ? study_workers(ss, &err) : study_here(ss, &err);
    if (cli_mpi_size() > 1 && !ss->dispatched) run_waves(o, NULL, -1, &err); /* the others stop */
    for (k = 0; k < ss->ncases; k++) nm[k] = ss->names[k];
    if (rc == SQ_OK) {
        if (!o->quiet) fprintf(stderr, "squeal: study: table ...\n");
        rc = pl_study_table(&st, out, o->pos[0], nm, ss->ncases, &err);
    }
    if (rc == SQ_OK) {
        if (o->json) {
            snprintf(path, sizeof path, "%s/study.json", out);
            cli_cat(path);
        } else {
            printf("squeal study: %d point%s x %d case%s; table: %s/study.csv (study.json, study_*.png)\n", st.npoints,
                   st.npoints == 1 ? "" : "s", ss->ncases, ss->ncases == 1 ? "" : "s", out);
        }
    }
    pl_study_free(&st);
    sq_free(ss);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* The finished case NAME of run directory run, into cd; an error listing the run's finished cases
 * when it has no such case. */
static int finished_case(const char *run, const char *name, char *cd, size_t n, sq_error *err)
{
    char list[1024] = "", cases[4200];
    DIR *d;
    struct dirent *de;
    int rc;
    if ((rc = sq_pathf(cd, n, err, "%s/cases/%s", run, name)) != SQ_OK) return rc;
    if (pl_case_done(cd)) return SQ_OK;
    snprintf(cases, sizeof cases, "%s/cases", run);
    if ((d = opendir(cases))) {
        while ((de = readdir(d))) {
            char c2[4500];
            snprintf(c2, sizeof c2, "%s/%s", cases, de->d_name);
            if (de->d_name[0] != '.' && pl_case_done(c2) && strlen(list) + strlen(de->d_name) + 3 < sizeof list) {
                if (list[0]) strcat(list, ", ");
                strcat(list, de->d_name);
            }
        }
        closedir(d);
    }
    return sq_error_set(err, SQ_ERR_INPUT, cd, 0, 0, NULL, NULL, NULL,
                        "no finished case %s in the run %s (its finished cases: %s); run it with squeal run CONFIG "
                        "--case %s --out %s --resume", name, run, list[0] ? list : "none", name, run);
}

/* The last path component of a case directory, into buf (the case's name). */
static const char *case_label(const char *cd, char *buf, size_t n)
{
    size_t k = strlen(cd);
    while (k > 1 && cd[k - 1] == '/') k--;
    snprintf(buf, n, "%.*s", (int)k, cd);
    return strrchr(buf, '/') ? strrchr(buf, '/') + 1 : buf;
}

/* squeal compare: from a config (the cases missing in --out run first), a finished run
 * directory, or two case directories; the comparison itself reads only case files. */
int cmd_compare(const cli_opts *o)
{
    sq_error err;
    char ca[4200], cb[4200], la[4200], lb[4200];
    const char *out, *a, *b;
    int rc = SQ_OK, computed = 0;
    sq_error_clear(&err);
    if (o->npos != 2 && o->npos != 3) {
        fprintf(stderr, "squeal: compare needs CONFIG CASE_A CASE_B, RUN_DIR CASE_A CASE_B or CASE_DIR_A CASE_DIR_B\n");
        return 1;
    }
    if (o->npos == 2) { /* two case directories */
        out = o->out ? o->out : "squeal_compare";
        for (rc = 0; rc < 2; rc++)
            if (!pl_case_done(o->pos[rc])) {
                fprintf(stderr, "squeal: compare: %s is not a finished case directory (no complete case.json)\n", o->pos[rc]);
                return 1;
            }
        snprintf(ca, sizeof ca, "%s", o->pos[0]);
        snprintf(cb, sizeof cb, "%s", o->pos[1]);
        a = case_label(ca, la, sizeof la);
        b = case_label(cb, lb, sizeof lb);
        if (!strcmp(a, b)) { /* one case of two runs: the paths tell them apart */
            a = o->pos[0];
            b = o->pos[1];
        }
        rc = SQ_OK;
    } else if (is_dir(o->pos[0])) { /* a finished run */
        out = o->out ? o->out : o->pos[0];
        a = o->pos[1];
        b = o->pos[2];
        if ((rc = finished_case(o->pos[0], a, ca, sizeof ca, &err)) == SQ_OK)
            rc = finished_case(o->pos[0], b, cb, sizeof cb, &err);
    } else { /* a config: the cases --out lacks run first */
        out = o->out ? o->out : "squeal_compare";
        a = o->pos[1];
        b = o->pos[2];
        if ((rc = sq_pathf(ca, sizeof ca, &err, "%s/cases/%s", out, a)) == SQ_OK)
            rc = sq_pathf(cb, sizeof cb, &err, "%s/cases/%s", out, b);
        if (rc == SQ_OK && !(pl_case_done(ca) && pl_case_done(cb))) {
            pl_run *r = sq_calloc(1, sizeof *r);
            sq_progress prog = {run_progress, (void *)o};
            char post[4096];
            if (!r) return cli_fail(&err, sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL));
            rc = open_run(o, out, o->pos + 1, 2, NULL, r, post, &prog, &err);
            if (rc == SQ_OK) rc = run_here(o, r, 1, &prog, &err);
            pl_close(r);
            sq_free(r);
            computed = 1;
        }
    }
    if (rc == SQ_OK) rc = sq_mkdir_p(out, &err);
    if (rc == SQ_OK) rc = pl_compare(ca, cb, a, b, out, &err);
    if (rc != SQ_OK) return cli_fail(&err, rc);
    printf("squeal compare: %s against %s%s; report: %s/compare.html, compare.csv\n", b, a,
           computed ? "" : " from their case files (nothing computed)", out);
    return 0;
}

/* squeal corner CONFIG: the corner FE model of the vehicle config's brake.front, in --out DIR
 * (default squeal_corner), and a line on what it is. */
int cmd_corner(const cli_opts *o)
{
    mbd_config cfg;
    pl_config pc;
    pl_tools tools;
    sq_error err;
    sq_progress prog = {cli_progress, (void *)o};
    char inp[4096], post[4096], shown[4400];
    fe_mesh *m = NULL;
    int rc;
    sq_error_clear(&err);
    memset(&cfg, 0, sizeof cfg);
    memset(&pc, 0, sizeof pc);
    if ((rc = cli_split_load(o, &cfg, &pc, &err)) != SQ_OK) return cli_fail(&err, rc);
    if ((rc = cli_tools(&tools, post, sizeof post, &err)) == SQ_OK)
        rc = pl_corner_mesh(o->pos[0], &cfg, &pc, &tools, o->out ? o->out : "squeal_corner", &prog, inp, sizeof inp, &err);
    if (rc == SQ_OK) rc = fe_mesh_read_inp(inp, &m, &err);
    if (rc == SQ_OK) {
        printf("squeal corner: %s: %lld nodes, %lld elements; %s disc %.6g x %.6g mm, pads %.6g-%.6g mm over %.6g deg, "
               "piston %.6g mm\n", cli_shown(o, inp, shown, sizeof shown), (long long)m->nn, (long long)m->ne, cfg.veh.front_disc_vented ? "vented" : "solid",
               cfg.veh.front_disc_diameter_mm, cfg.veh.front_disc_thickness_mm, cfg.veh.front_pad_inner_radius_mm, cfg.veh.front_pad_outer_radius_mm,
               cfg.veh.front_pad_arc_deg, cfg.veh.front_piston_diameter_mm);
    }
    fe_mesh_free(&m);
    mbd_config_free(&cfg);
    pl_config_free(&pc);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}
