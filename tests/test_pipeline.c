/* test_pipeline.c: the pipeline as a library (pipeline/pl.h), called without the command line:
 * a case's result struct survives its case file (written and read back, every field); the
 * pipeline's keys are their own configuration (an unknown pipeline key is named, the vehicle's
 * loader leaves the section alone); one case run through pl_open / pl_case_run carries the
 * numbers its case file holds and the FE stage's warnings; the readers and set-up under
 * allocation failure; squeal compare from finished runs. The CEA's output files: test_outputs.c. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "helpers.h"
#include "fe/fe_study.h"
#include "lumped/lm.h"
#include "pipeline/pl.h"

/* equal to the 12 significant digits the JSON writer keeps (NaN written as null reads as NaN) */
static int same(double a, double b)
{
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
    return fabs(a - b) <= 1e-11 * fmax(fabs(a), fabs(b)) + 1e-300;
}

#define EXPECT_SAME(f) cr_expect(same(a->f, b->f), #f ": %.17g written, %.17g read", (double)a->f, (double)b->f)

static void expect_same_case(const pl_case *a, const pl_case *b)
{
    int i, k, d;
    cr_expect_str_eq(a->name, b->name);
    cr_expect_str_eq(a->loads_source, b->loads_source);
    EXPECT_SAME(swa);
    EXPECT_SAME(measured);
    EXPECT_SAME(from_mbd);
    EXPECT_SAME(side);
    EXPECT_SAME(speed_kmh);
    EXPECT_SAME(pressure_MPa);
    EXPECT_SAME(ltr);
    EXPECT_SAME(ltr_roll);
    EXPECT_SAME(roll_deg);
    EXPECT_SAME(ay);
    EXPECT_SAME(road_wheel_deg[0]);
    EXPECT_SAME(road_wheel_deg[1]);
    cr_assert_eq(a->nconn, b->nconn);
    for (i = 0; i < a->nconn; i++) {
        cr_expect_str_eq(a->coupling[i], b->coupling[i]);
        for (d = 0; d < 3; d++) {
            EXPECT_SAME(conn_u[i][d]);
            EXPECT_SAME(conn_rot[i][d]);
        }
    }
    EXPECT_SAME(have_wheel);
    cr_expect_str_eq(a->wheel_coupling, b->wheel_coupling);
    for (d = 0; d < 3; d++) {
        EXPECT_SAME(wheel_F[d]);
        EXPECT_SAME(wheel_M[d]);
    }
    EXPECT_SAME(dof);
    EXPECT_SAME(real_modes);
    EXPECT_SAME(clamp_force);
    EXPECT_SAME(real_modes_max_hz);
    cr_assert_eq(a->npads, b->npads);
    for (i = 0; i < a->npads; i++) {
        cr_expect_str_eq(a->pad[i].name, b->pad[i].name);
        EXPECT_SAME(pad[i].sq);
        EXPECT_SAME(pad[i].mean_p);
        EXPECT_SAME(pad[i].cr);
        EXPECT_SAME(pad[i].fn);
        EXPECT_SAME(pad[i].ears_axial);
        EXPECT_SAME(pad[i].ct);
        EXPECT_SAME(pad[i].crad);
        EXPECT_SAME(pad[i].area);
        for (d = 0; d < 3; d++) EXPECT_SAME(pad[i].centre[d]);
        for (d = 0; d < 2; d++) EXPECT_SAME(pad[i].tilt[d]);
    }
    cr_assert_eq(a->njoints, b->njoints);
    for (i = 0; i < a->njoints; i++) {
        cr_expect_str_eq(a->joint[i].name, b->joint[i].name);
        cr_expect_str_eq(a->joint[i].model, b->joint[i].model);
        EXPECT_SAME(joint[i].have_stats);
        if (!a->joint[i].have_stats) continue;
        EXPECT_SAME(joint[i].fn);
        EXPECT_SAME(joint[i].cr);
        EXPECT_SAME(joint[i].stick);
        for (d = 0; d < 3; d++) {
            EXPECT_SAME(joint[i].traction[d]);
            EXPECT_SAME(joint[i].centre[d]);
        }
    }
    for (d = 0; d < 4; d++) EXPECT_SAME(defl[d]);
    cr_assert_eq(a->nmu, b->nmu);
    for (i = 0; i < a->nmu; i++) {
        EXPECT_SAME(mu[i]);
        cr_assert_eq(a->nun[i], b->nun[i]);
        for (k = 0; k < a->nun[i]; k++) {
            for (d = 0; d < 3; d++) EXPECT_SAME(un[i][k][d]);
            EXPECT_SAME(un_id[i][k]);
        }
    }
    cr_assert_eq(a->ntracked, b->ntracked);
    for (k = 0; k < a->ntracked; k++) {
        EXPECT_SAME(tr_id[k]);
        for (i = 0; i < a->nmu; i++) {
            EXPECT_SAME(tr[k][i][0]);
            EXPECT_SAME(tr[k][i][1]);
            EXPECT_SAME(tr_coal[k][i]);
        }
    }
    cr_assert_eq(a->nenergy, b->nenergy);
    if (a->nenergy) cr_assert_eq(a->nparts, b->nparts);
    for (k = 0; k < a->nenergy; k++) {
        EXPECT_SAME(en[k].id);
        EXPECT_SAME(en[k].mu);
        EXPECT_SAME(en[k].freq);
        EXPECT_SAME(en[k].real);
        EXPECT_SAME(en[k].kin_rest);
        EXPECT_SAME(en[k].strain_rest);
        EXPECT_SAME(en[k].damping_work);
        EXPECT_SAME(en[k].growth);
        for (i = 0; i < a->nparts; i++) {
            if (k == 0) cr_expect_str_eq(a->part[i], b->part[i]);
            EXPECT_SAME(en[k].kin[i]);
            EXPECT_SAME(en[k].strain[i]);
        }
        for (i = 0; i < a->npads; i++) EXPECT_SAME(en[k].work[i]);
    }
    cr_assert_eq(a->nsparam, b->nsparam);
    for (i = 0; i < a->nsparam; i++) {
        cr_expect_str_eq(a->sp[i].name, b->sp[i].name);
        cr_expect_str_eq(a->sp[i].unit, b->sp[i].unit);
        EXPECT_SAME(sp[i].value);
        EXPECT_SAME(sp[i].statics);
    }
    cr_assert_eq(a->nsens, b->nsens);
    for (k = 0; k < a->nsens; k++) {
        EXPECT_SAME(se[k].id);
        EXPECT_SAME(se[k].mu);
        EXPECT_SAME(se[k].freq);
        EXPECT_SAME(se[k].real);
        for (i = 0; i < a->nsparam; i++) {
            EXPECT_SAME(se[k].d_real[i]);
            EXPECT_SAME(se[k].d_freq[i]);
            EXPECT_SAME(se[k].step[i]);
        }
    }
    cr_assert_eq(a->warn.n, b->warn.n);
    for (i = 0; i < a->warn.n; i++) {
        cr_expect_eq(a->warn.w[i].status, b->warn.w[i].status);
        cr_expect_str_eq(a->warn.w[i].where, b->warn.w[i].where);
        cr_expect_str_eq(a->warn.w[i].what, b->warn.w[i].what);
    }
}

/* A case with every field set, the values made distinct so a field read into another cannot pass. */
static void fill_case(pl_case *a)
{
    int i, k, d;
    double v = 0.1234567891;
#define NEXT() (v = v * 1.37 + 0.731)
    memset(a, 0, sizeof *a);
    snprintf(a->name, sizeof a->name, "right_480_measured");
    snprintf(a->loads_source, sizeof a->loads_source, "measured");
    a->measured = a->from_mbd = a->side = 1;
    a->swa = -480;
    a->speed_kmh = NEXT();
    a->pressure_MPa = NEXT();
    a->ltr = NEXT();
    a->ltr_roll = NEXT();
    a->roll_deg = -NEXT();
    a->ay = NEXT();
    a->road_wheel_deg[0] = -NEXT();
    a->road_wheel_deg[1] = NEXT();
    a->nconn = 3;
    for (i = 0; i < a->nconn; i++) {
        snprintf(a->coupling[i], sizeof a->coupling[i], "conn_%d", i);
        for (d = 0; d < 3; d++) {
            a->conn_u[i][d] = 1e-6 * NEXT();
            a->conn_rot[i][d] = -1e-7 * NEXT();
        }
    }
    a->have_wheel = 1;
    snprintf(a->wheel_coupling, sizeof a->wheel_coupling, "hub_bearing");
    for (d = 0; d < 3; d++) {
        a->wheel_F[d] = 1e3 * NEXT();
        a->wheel_M[d] = -1e2 * NEXT();
    }
    a->dof = 123456;
    a->real_modes = 151;
    a->clamp_force = 1e3 * NEXT();
    a->real_modes_max_hz = 1e4 * NEXT();
    a->npads = 2;
    for (i = 0; i < 2; i++) {
        pl_pad *p = &a->pad[i];
        snprintf(p->name, sizeof p->name, i ? "outer" : "inner");
        p->sq = 1e5 * NEXT();
        p->mean_p = 1e5 * NEXT();
        p->cr = 1 / NEXT();
        p->fn = 1e3 * NEXT();
        p->ears_axial = 10 * NEXT();
        p->ct = NEXT();
        p->crad = -NEXT();
        p->area = 1e-3 * NEXT();
        for (d = 0; d < 3; d++) p->centre[d] = 0.1 * NEXT();
        p->tilt[0] = i ? NAN : 1e-5 * NEXT(); /* a pad without a backplate set: not reported */
        p->tilt[1] = i ? NAN : -1e-5 * NEXT();
    }
    a->njoints = 3;
    for (i = 0; i < 3; i++) {
        pl_joint *q = &a->joint[i];
        snprintf(q->name, sizeof q->name, "joint%c", (char)('a' + i));
        snprintf(q->model, sizeof q->model, i == 2 ? "bushing" : "contact");
        q->have_stats = i < 2;
        if (!q->have_stats) continue;
        q->fn = 1e3 * NEXT();
        q->cr = 1 / NEXT();
        q->stick = 1 / NEXT();
        for (d = 0; d < 3; d++) {
            q->traction[d] = 10 * NEXT();
            q->centre[d] = 0.1 * NEXT();
        }
    }
    for (d = 0; d < 4; d++) a->defl[d] = 1e-4 * NEXT();
    a->nmu = 3;
    for (i = 0; i < 3; i++) {
        a->mu[i] = 0.3 + 0.05 * i;
        a->nun[i] = i + 1;
        for (k = 0; k < a->nun[i]; k++) {
            a->un_id[i][k] = 7 + k;
            a->un[i][k][0] = 1e3 * NEXT();
            a->un[i][k][1] = NEXT();
            a->un[i][k][2] = -1e-3 * NEXT();
        }
    }
    a->ntracked = 2;
    for (k = 0; k < 2; k++) {
        a->tr_id[k] = 7 + k;
        for (i = 0; i < a->nmu; i++) {
            a->tr[k][i][0] = i == 0 && k == 1 ? NAN : 1e3 * NEXT(); /* not found at the first mu */
            a->tr[k][i][1] = i == 0 && k == 1 ? NAN : NEXT() - 2;
            a->tr_coal[k][i] = i == 2 ? 8 - k : 0;
        }
    }
    a->nparts = 3;
    snprintf(a->part[0], sizeof a->part[0], "RING");
    snprintf(a->part[1], sizeof a->part[1], "LINING_IN");
    snprintf(a->part[2], sizeof a->part[2], "CALIPER");
    a->nenergy = 2;
    for (k = 0; k < 2; k++) {
        pl_energy *en = &a->en[k];
        en->id = 40 + k;
        en->mu = 0.3 + 0.1 * k;
        en->freq = 1e3 * NEXT();
        en->real = NEXT();
        for (i = 0; i < 3; i++) {
            en->kin[i] = 1 / NEXT();
            en->strain[i] = 1 / NEXT();
        }
        en->kin_rest = 1e-3 / NEXT();
        en->strain_rest = 1 / NEXT();
        for (i = 0; i < 2; i++) en->work[i] = (i ? -1 : 1) / NEXT();
        en->damping_work = -1 / NEXT();
        en->growth = NEXT();
    }
    a->nsparam = 3;
    snprintf(a->sp[0].name, sizeof a->sp[0].name, "mu");
    snprintf(a->sp[0].unit, sizeof a->sp[0].unit, "-");
    snprintf(a->sp[1].name, sizeof a->sp[1].name, "pressure");
    snprintf(a->sp[1].unit, sizeof a->sp[1].unit, "MPa");
    snprintf(a->sp[2].name, sizeof a->sp[2].name, "E RING");
    snprintf(a->sp[2].unit, sizeof a->sp[2].unit, "x");
    for (i = 0; i < 3; i++) {
        a->sp[i].value = NEXT();
        a->sp[i].statics = i == 1;
    }
    a->nsens = 2;
    for (k = 0; k < 2; k++) {
        pl_sens *se = &a->se[k];
        se->id = 40 + k;
        se->mu = 0.3 + 0.1 * k;
        se->freq = 1e3 * NEXT();
        se->real = NEXT();
        for (i = 0; i < 3; i++) {
            se->d_real[i] = (i ? -1 : 1) * 1e2 * NEXT();
            se->d_freq[i] = NEXT();
            se->step[i] = 0.1 * NEXT();
        }
    }
    sq_warn(&a->warn, SQ_WARN_NOT_CONVERGED, "FE corner: real modes", "ARPACK converged %d of the %d modes asked", 68, 100);
    sq_warn(&a->warn, SQ_WARN_CHECK, "clamp force", "a text with \"quotes\", a back\\slash and 5 %% of it");
#undef NEXT
}

/* c as dir/case.json */
static void write_case(const pl_case *c, const char *dir)
{
    sq_json j;
    sq_json_init(&j);
    pl_case_json(c, &j);
    cr_assert_not_null(sq_json_text(&j));
    cr_assert_not_null(th_write(dir, "case.json", sq_json_text(&j)));
    sq_json_free(&j);
}

/* Every field of a case, written by pl_case_json and read by pl_case_read, comes back to the
 * writer's 12 digits (values made distinct so a field read into another cannot pass). */
Test(pipeline, a_case_file_reads_back_as_the_struct_it_was_written_from)
{
    static pl_case a, b;
    char dir[1024];
    sq_error e;
    char msg[512];
    th_tmpdir("pipeline_case", dir);
    fill_case(&a);
    write_case(&a, dir);
    cr_assert(pl_case_done(dir));
    sq_error_clear(&e);
    cr_assert_eq(pl_case_read(dir, &b, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    expect_same_case(&a, &b);
}

/* The pipeline's keys are the pipeline's: an unknown one is named with its line; the vehicle's
 * loader reads the same file and leaves the section to the pipeline's (its own typos still
 * caught); --set pipeline.KEY reaches the pipeline's struct. */
Test(pipeline, its_keys_are_its_own_configuration)
{
    char dir[1024], msg[512];
    const char *path, *set[] = {"pipeline.side=right", "pipeline.squeal_band_hz=[1000, 1200]"};
    pl_config pc;
    mbd_config cfg;
    sq_error e;
    char *base = th_read("vehicle_configs/compact_ehps.yaml"), *text;
    size_t n;
    cr_assert_not_null(base);
    n = strlen(base);
    th_tmpdir("pipeline_keys", dir);
    sq_error_clear(&e);
    cr_assert_eq(pl_config_load("vehicle_configs/compact_ehps.yaml", set, 2, &pc, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_expect_eq(pc.side, 1);
    cr_expect(pc.n_band == 2 && pc.squeal_band_hz[0] == 1000 && pc.squeal_band_hz[1] == 1200);
    cr_expect_str_eq(pc.corner_config, "corner_compact_ehps.yaml");
    pl_config_free(&pc);
    /* an unknown pipeline key, appended as its own section line */
    text = malloc(n + 64);
    cr_assert_not_null(text);
    snprintf(text, n + 64, "%s\npipeline:\n  corner_levels: coarse\n", base);
    path = th_write(dir, "typo.yaml", text);
    sq_error_clear(&e);
    cr_expect_eq(pl_config_load(path, NULL, 0, &pc, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "pipeline.corner_levels") && strstr(msg, "unknown key"), "%s", msg);
    free(text);
    /* the vehicle's loader on the real file: the pipeline section is not its business */
    sq_error_clear(&e);
    cr_expect_eq(mbd_config_load("vehicle_configs/compact_ehps.yaml", NULL, 0, &cfg, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    mbd_config_free(&cfg);
    /* ... but a --set of a pipeline key is refused by the vehicle's (the pipeline routes it) */
    sq_error_clear(&e);
    cr_expect_neq(mbd_config_load("vehicle_configs/compact_ehps.yaml", set, 1, &cfg, &e), SQ_OK);
    free(base);
}

/* One case through the library alone (no command line, no worker): its result struct holds what
 * its case file says and the FE corner's warning (a 24-mode basis stopping below 3 kHz), and the
 * case's Sq is the FE run's. */
Test(pipeline, a_case_run_by_the_library_carries_its_numbers_and_warnings, .timeout = 900)
{
    static pl_run r;
    static pl_case c, back;
    const char *sets[] = {"cases=[{name: straight, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: 0}, "
                          "{name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -480}]",
                          "corner.mesh.inp=../data/meshes/corner_coarse.inp", "corner.cea.modes=24",
                          "corner.cea.f_max_hz=3000", "corner.cea.mu=[0.4]", "corner.output.vtu_modes=0",
                          "pipeline.attribution=false"};
    pl_open_opts o;
    char dir[1024], cd[1200], msg[512];
    sq_error e;
    int i, found = 0;
    th_tmpdir("pipeline_lib", dir);
    memset(&o, 0, sizeof o);
    o.config = "vehicle_configs/compact_ehps.yaml";
    o.out = dir;
    o.sets = sets;
    o.nsets = 7;
    o.case_name = "straight";
    o.prepare = 1;
    o.tools.gmsh = "gmsh";
    o.tools.gmsh_post = "build/gmsh_post";
    sq_error_clear(&e);
    cr_assert_eq(pl_open(&r, &o, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(r.ncases, 1);
    cr_assert_eq(pl_case_run(&r, 0, &c, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(c.attr_full == NULL, "the result points into freed memory");
    for (i = 0; i < c.warn.n; i++)
        found |= strstr(c.warn.w[i].where, "FE corner: real modes") && strstr(c.warn.w[i].what, "cea.modes = 24");
    cr_expect(found, "the FE corner's basis warning is not in the case's result (%d warnings)", c.warn.n);
    cr_expect_eq(c.npads, 2);
    cr_expect(c.pad[0].sq > 0 && c.pad[1].sq > 0 && c.clamp_force > 2000, "Sq %g / %g Pa, clamp %g N", c.pad[0].sq,
              c.pad[1].sq, c.clamp_force);
    snprintf(cd, sizeof cd, "%s/cases/straight", dir);
    cr_assert_eq(pl_case_read(cd, &back, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    expect_same_case(&c, &back);
    pl_close(&r);
}

/* ---- the pipeline's readers and set-up under allocation failure (issue 17) ---------------- */
typedef struct sweep_ctx {
    char dir[1024];  /* a scratch directory */
    char cwd[2048];
} sweep_ctx;

static int sw_case(const void *ctx, sq_error *e)
{
    const sweep_ctx *x = ctx;
    static pl_case c;
    char d[1200];
    snprintf(d, sizeof d, "%s/case", x->dir);
    return pl_case_read(d, &c, e);
}

static int sw_inp(const void *ctx, sq_error *e)
{
    fe_mesh *m = NULL;
    int rc = fe_mesh_read_inp("tests/fuzz/corpus/inp/c3d8_coupling.inp", &m, e);
    (void)ctx;
    fe_mesh_free(&m);
    return rc;
}

static int sw_lumped(const void *ctx, sq_error *e)
{
    lm_config c;
    (void)ctx;
    return lm_config_load("vehicle_configs/drum_shoe_2dof.yaml", NULL, 0, &c, e);
}

/* the knuckle-condensation step of pl_open on a small part: its study, the FE condensation, the
 * condensed file written and checked */
static int sw_condense(const void *ctx, sq_error *e)
{
    const sweep_ctx *x = ctx;
    fe_study s;
    br_condensed c;
    char path[1200];
    int rc;
    snprintf(path, sizeof path, "%s/link.condensed", x->dir);
    memset(&c, 0, sizeof c);
    if ((rc = fe_study_load("vehicle_configs/benchmarks/link_condense.yaml", NULL, 0, &s, e)) != SQ_OK) return rc;
    rc = fe_study_condense(&s, "vehicle_configs/benchmarks/link_condense.yaml", path, &c, NULL, e);
    br_condensed_free(&c);
    fe_study_free(&s);
    return rc;
}

/* pl_open: both configurations with --set routed to each, a bridge file given, the cases
 * selected, the run directory, the corner study */
static int sw_open(const void *ctx, sq_error *e)
{
    const sweep_ctx *x = ctx;
    static pl_run r;
    char bridge[2600], rundir[1200];
    const char *sets[4];
    pl_open_opts o;
    int rc;
    snprintf(bridge, sizeof bridge, "pipeline.bridge_file=%s/tests/fuzz/corpus/bridge/right_480_measured.bridge", x->cwd);
    snprintf(rundir, sizeof rundir, "%s/run", x->dir);
    sets[0] = bridge;
    sets[1] = "corner.mesh.inp=../data/meshes/corner_coarse.inp";
    sets[2] = "corner.cea.mu=[0.3, 0.4]";
    sets[3] = "vehicle.mass_kg=1400";
    memset(&o, 0, sizeof o);
    o.config = "vehicle_configs/compact_ehps.yaml";
    o.out = rundir;
    o.sets = sets;
    o.nsets = 4;
    o.prepare = 1;
    rc = pl_open(&r, &o, NULL, e);
    pl_close(&r);
    return rc;
}

/* Each allocation of each step made to fail in turn (core/alloc.c's fault hook; every later one
 * fails too): the step reports SQ_ERR_NOMEM, never another status or a crash, and frees what it
 * holds (LeakSanitizer fails the test otherwise), until the first count it survives. With
 * tests/test_bridge.c's sweep of the bridge, condensed-file, vehicle and corner-study readers this
 * covers every reader (the .inp deck, case.json, the lumped config here) and the pipeline's set-up
 * short of Gmsh. */
Test(pipeline, every_allocation_failure_in_readers_and_setup_is_an_error_without_a_leak, .timeout = 600)
{
    static pl_case c;
    const struct {
        const char *what;
        int (*fn)(const void *, sq_error *);
    } st[] = {
        {"case.json", sw_case},          {"the .inp deck", sw_inp}, {"the lumped config", sw_lumped},
        {"condensation", sw_condense},   {"pl_open", sw_open},
    };
    sweep_ctx x;
    size_t r;
    char d[1200];
    th_tmpdir("alloc_sweep", x.dir);
    cr_assert_not_null(getcwd(x.cwd, sizeof x.cwd));
    snprintf(d, sizeof d, "%s/case", x.dir);
    mkdir(d, 0777);
    fill_case(&c);
    write_case(&c, d);
    for (r = 0; r < sizeof st / sizeof st[0]; r++) th_alloc_sweep(st[r].what, st[r].fn, &x, 1000000);
}

/* ---- squeal compare from finished runs (issue 18) --------------------------------------------- */
static char out[1 << 16], err[1 << 16];

/* The row of compare.csv that starts with what: its a, b and b - a */
static int csv_row(const char *csv, const char *what, double v[3])
{
    const char *p = csv;
    size_t n = strlen(what);
    while ((p = strstr(p, what))) {
        if ((p == csv || p[-1] == '\n') && p[n] == ',') {
            const char *q = strchr(p + n + 1, ','); /* past the unit */
            return q && sscanf(q + 1, "%lf,%lf,%lf", &v[0], &v[1], &v[2]) == 3;
        }
        p += n;
    }
    return 0;
}

/* Two finished cases (their case.json files written from known structs) compared without a
 * config: by run directory and case names, and by two case directories; every number in
 * compare.csv is the case file's (10 digits), nothing is computed and the command says so; a case
 * the run lacks is an error naming the run's finished cases. */
Test(pipeline, compare_reads_finished_cases_and_computes_nothing, .timeout = 60)
{
    static pl_case a, b;
    char dir[1024], cd[1200], args[4096], csvp[1300], *csv;
    double v[3];
    th_tmpdir("compare_runs", dir);
    fill_case(&a);
    fill_case(&b);
    snprintf(a.name, sizeof a.name, "straight");
    snprintf(b.name, sizeof b.name, "right_480");
    b.swa = -480;
    b.pad[0].sq *= 0.87;
    b.pad[1].cr *= 0.9;
    b.defl[1] = -2e-4;
    b.nun[1] = 5;
    snprintf(cd, sizeof cd, "%s/run/cases/straight", dir);
    cr_assert_eq(sq_mkdir_p(cd, NULL), SQ_OK);
    write_case(&a, cd);
    snprintf(cd, sizeof cd, "%s/run/cases/right_480", dir);
    cr_assert_eq(sq_mkdir_p(cd, NULL), SQ_OK);
    write_case(&b, cd);
    snprintf(args, sizeof args, "compare '%s/run' straight right_480", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "squeal compare: right_480 against straight from their case files (nothing computed)") != NULL,
              "%s", out);
    snprintf(csvp, sizeof csvp, "%s/run/compare.csv", dir);
    cr_assert_not_null(csv = th_read(csvp));
    cr_assert(csv_row(csv, "inner pad: Sq", v), "%s", csv);
    cr_expect(fabs(v[0] - 1e-6 * a.pad[0].sq) <= 1e-9 * v[0] && fabs(v[1] - 1e-6 * b.pad[0].sq) <= 1e-9 * v[1] &&
                  fabs(v[2] - 1e-6 * (b.pad[0].sq - a.pad[0].sq)) <= 1e-9 * fabs(v[2]),
              "Sq %.10g %.10g %.10g against %.10g %.10g", v[0], v[1], v[2], 1e-6 * a.pad[0].sq, 1e-6 * b.pad[0].sq);
    cr_assert(csv_row(csv, "outer pad: contact ratio", v));
    cr_expect(fabs(v[1] - b.pad[1].cr) <= 1e-9 * v[1] && fabs(v[0] - a.pad[1].cr) <= 1e-9 * v[0]);
    cr_assert(csv_row(csv, "knuckle a_z1", v));
    cr_expect(fabs(v[1] + 0.2) <= 1e-9 && fabs(v[0] - 1e3 * a.defl[1]) <= 1e-9 * fabs(v[0]), "%g %g", v[0], v[1]);
    snprintf(args, sizeof args, "unstable modes at mu %.3g", a.mu[1]);
    cr_assert(csv_row(csv, args, v), "%s", csv);
    cr_expect(v[0] == a.nun[1] && v[1] == 5 && v[2] == 5 - a.nun[1]);
    cr_assert(csv_row(csv, "steering-wheel angle", v));
    cr_expect(v[0] == -480 && v[1] == -480 && v[2] == 0, "fill_case's angle is -480 for both: %g %g", v[0], v[1]);
    free(csv);
    /* a case the run lacks */
    snprintf(args, sizeof args, "compare '%s/run' straight left_480", dir);
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "no finished case left_480 in the run") != NULL && strstr(err, "right_480") != NULL &&
                  strstr(err, "straight") != NULL, "%s", err);
    /* one case of two runs: two case directories, labelled by their paths */
    snprintf(cd, sizeof cd, "%s/run2/cases/straight", dir);
    cr_assert_eq(sq_mkdir_p(cd, NULL), SQ_OK);
    b.swa = 0;
    snprintf(b.name, sizeof b.name, "straight");
    write_case(&b, cd);
    snprintf(args, sizeof args, "compare '%s/run/cases/straight' '%s' --out '%s/cmp'", dir, cd, dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "run2/cases/straight against ") != NULL, "%s", out);
    snprintf(csvp, sizeof csvp, "%s/cmp/compare.csv", dir);
    cr_assert_not_null(csv = th_read(csvp));
    cr_assert(csv_row(csv, "inner pad: Sq", v));
    cr_expect(fabs(v[2] - 1e-6 * (b.pad[0].sq - a.pad[0].sq)) <= 1e-9 * fabs(v[2]));
    free(csv);
    snprintf(csvp, sizeof csvp, "%s/cmp/compare.html", dir);
    cr_expect(th_exists(csvp));
    snprintf(args, sizeof args, "compare '%s/run/cases/straight' '%s/nothing'", dir, dir);
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "nothing is not a finished case directory") != NULL, "%s", err);
}
