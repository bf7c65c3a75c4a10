/* test_pipeline.c: the pipeline as a library (pipeline/pl.h), called without the command line:
 * a case's result struct survives its case file (written and read back, every field); the
 * pipeline's keys are their own configuration (an unknown pipeline key is named, the vehicle's
 * loader leaves the section alone); and one case run through pl_open / pl_case_run carries the
 * numbers its case file holds and the FE stage's warnings. */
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

/* A measured operating deflection shape picks its mode: one complex mode of the disc-pad
 * benchmark sampled at 30 scattered tracking points in x, y and z, with 10 % complex noise and
 * the points given 1 mm off their nodes, is matched to those nodes (1 mm) and has MAC > 0.9 with
 * that mode and < 0.5 with every other. */
Test(pipeline, a_measured_shape_picks_its_mode_among_the_runs, .timeout = 120)
{
    fe_cea_study s;
    fe_cea_run r;
    static pl_shapes sh;
    pl_ods o;
    sq_error e;
    char dir[1024], msg[512], path[1200];
    const char *sets[] = {"cea.mu=[0.0]", "cea.modes=20", "output.vtu_modes=0"};
    const int pick = 5;
    sq_buf b;
    double *mac, other = 0;
    unsigned long long x = 12345;
    int k, q, d, n3;
    sq_error_clear(&e);
    th_tmpdir("pipeline_ods", dir);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 3, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    snprintf(path, sizeof path, "%s/modes_shapes.bin", dir);
    cr_assert_eq(pl_shapes_write(path, &s, &r, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
    cr_assert_eq(pl_shapes_read(path, &sh, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert(sh.n >= 60 && sh.nmu == 1 && sh.nmodes[0] > pick + 5, "%d points, %d modes", sh.n, sh.nmodes[0]);
    n3 = 3 * sh.n;
    sq_buf_init(&b);
    sq_buf_puts(&b, "# a synthetic ODS\npoint,x_m,y_m,z_m,direction,re,im\n");
    for (k = 0; k < 30; k++) {
        q = (int)(((long)k * 7919) % sh.n);
        for (d = 0; d < 3; d++) {
            double complex v = sh.shape[0][(size_t)pick * n3 + 3 * (size_t)q + (size_t)d], noise;
            double u[2];
            int t;
            for (t = 0; t < 2; t++) {
                x = x * 6364136223846793005ull + 1442695040888963407ull;
                u[t] = 2.0 * ((double)(x >> 11) / 9007199254740992.0) - 1.0;
            }
            noise = 0.1 * (u[0] + I * u[1]);
            v *= 1 + noise;
            sq_buf_printf(&b, "P%d,%.12g,%.12g,%.12g,%c,%.12g,%.12g\n", k + 1, sh.x[3 * q] + 1e-3, sh.x[3 * q + 1],
                          sh.x[3 * q + 2], 'x' + d, creal(v), cimag(v));
        }
    }
    th_write(dir, "ods.csv", b.data);
    sq_buf_free(&b);
    snprintf(path, sizeof path, "%s/ods.csv", dir);
    cr_assert_eq(pl_ods_read(path, &sh, NULL, &o, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(o.n, 90);
    for (k = 0; k < o.n; k++)
        cr_expect(o.row[k].at == (int)(((long)(k / 3) * 7919) % sh.n) && fabs(o.row[k].distance - 1e-3) < 1e-9,
                  "row %d at point %d, %.3g m away", k + 1, o.row[k].at, o.row[k].distance);
    mac = malloc((size_t)sh.nmodes[0] * sizeof *mac);
    cr_assert_not_null(mac);
    cr_assert_eq(pl_ods_mac(&o, &sh, 0, mac, &e), SQ_OK);
    for (k = 0; k < sh.nmodes[0]; k++) {
        if (k != pick && mac[k] > other) other = mac[k];
        if (k == pick) cr_expect(mac[k] > 0.9, "the measured mode: MAC %.3f", mac[k]);
        else cr_expect(mac[k] < 0.5, "mode %d (%.1f Hz): MAC %.3f with the ODS of mode %d", k + 1, sh.freq[0][k], mac[k],
                       pick + 1);
    }
    cr_log_info("ODS of mode %d: MAC %.4f; the largest other %.4f", pick + 1, mac[pick], other);
    { /* the same ODS measured in a frame turned by (20, -35, 110) deg with its origin at (0.1, -0.2,
       * 0.05) m: points x = R^T (x_mesh - t), each axis d reading (R e_d) . u; read with that frame,
       * the same points and the same MAC to round-off */
        const double rot[3] = {20, -35, 110}, org[3] = {0.1, -0.2, 0.05};
        pl_frame fr;
        pl_ods o2;
        double *mac2 = malloc((size_t)sh.nmodes[0] * sizeof *mac2);
        cr_assert_not_null(mac2);
        pl_frame_set(&fr, rot, org);
        sq_buf_init(&b);
        sq_buf_puts(&b, "point,x_m,y_m,z_m,direction,re,im\n");
        for (k = 0; k < 30; k++) {
            const pl_ods_row *r3 = &o.row[3 * k];
            double xm[3], dx[3];
            int a;
            for (a = 0; a < 3; a++) dx[a] = r3->x[a] - fr.t[a];
            for (a = 0; a < 3; a++) xm[a] = fr.R[a] * dx[0] + fr.R[3 + a] * dx[1] + fr.R[6 + a] * dx[2];
            for (d = 0; d < 3; d++) { /* axis d of the measurement frame: R e_d in the mesh's */
                double complex v = 0;
                for (a = 0; a < 3; a++) v += fr.R[3 * a + d] * o.row[3 * k + a].value;
                sq_buf_printf(&b, "P%d,%.15g,%.15g,%.15g,%c,%.15g,%.15g\n", k + 1, xm[0], xm[1], xm[2], 'x' + d, creal(v),
                              cimag(v));
            }
        }
        th_write(dir, "ods_frame.csv", b.data);
        sq_buf_free(&b);
        snprintf(path, sizeof path, "%s/ods_frame.csv", dir);
        cr_assert_eq(pl_ods_read(path, &sh, &fr, &o2, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(o2.n, 90);
        cr_assert_eq(pl_ods_mac(&o2, &sh, 0, mac2, &e), SQ_OK);
        for (k = 0; k < o2.n; k++)
            cr_expect(o2.row[k].at == o.row[k].at && fabs(o2.row[k].distance - o.row[k].distance) < 1e-12,
                      "row %d: point %d at %.6g m (the mesh frame's: %d at %.6g)", k + 1, o2.row[k].at, o2.row[k].distance,
                      o.row[k].at, o.row[k].distance);
        for (k = 0; k < sh.nmodes[0]; k++)
            cr_expect(fabs(mac2[k] - mac[k]) < 1e-12, "mode %d: MAC %.15f in the turned frame, %.15f in the mesh's", k + 1,
                      mac2[k], mac[k]);
        free(mac2);
        pl_ods_free(&o2);
    }
    free(mac);
    pl_ods_free(&o);
    /* a bad cell is named with its line and column */
    th_write(dir, "bad.csv", "x_m,y_m,z_m,direction,re,im\n0,0,0,x,1,0\n0,0,0,w,1,0\n");
    snprintf(path, sizeof path, "%s/bad.csv", dir);
    cr_expect_eq(pl_ods_read(path, &sh, NULL, &o, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "bad.csv:3:7") && strstr(msg, "direction"), "%s", msg);
    th_write(dir, "ctl.csv", "x_m,y_m,z_m,direction,re,im\n0,0,0,x,1\b,0\n"); /* a backspace: not text */
    snprintf(path, sizeof path, "%s/ctl.csv", dir);
    sq_error_clear(&e);
    cr_expect_eq(pl_ods_read(path, &sh, NULL, &o, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "ctl.csv:2:10: a control byte (0x08) in a text file") != NULL, "%s", msg);
    pl_shapes_free(&sh);
}

/* Issue 18 (item 2, first part): the pressure VTU held the pressure only as a 3-component
 * traction, so ParaView coloured by its x component (zero on the corner). Now CPRESS, one value
 * per node, equals the contact solution's pressure at every pad node to 1e-12 (written with 17
 * digits), is 0 off the pads, and pad_pressure.csv (10 digits) agrees to 1e-9; the file's own
 * contact_area_m2 and pad fields give each pad's mean pressure (the area-weighted mean of CPRESS)
 * and Sq of the contact solution's statistics, to 1e-12 and 1e-10. */
Test(pipeline, the_pressure_vtu_has_cpress_equal_to_the_pad_pressures, .timeout = 120)
{
    const char *sets[] = {"cea.mu=[0.4]", "cea.sensitivities=false", "cea.track_modes=false"};
    char dir[1024], path[1200], msg[1024];
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char *vtu, *p, *csv, *line;
    double *cp, worst = 0, pmax = 0;
    int q, rows = 0;
    fe_int i, nn;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 3, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    th_tmpdir("pipeline_cpress", dir);
    cr_assert_eq(pl_cea_outputs(dir, &s, &r, "{}", &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    snprintf(path, sizeof path, "%s/cea_pressure.vtu", dir);
    vtu = th_read(path);
    cr_assert_not_null(vtu);
    cr_assert_not_null(strstr(vtu, "Name=\"contact_traction_Pa\" NumberOfComponents=\"3\""));
    p = strstr(vtu, "Name=\"CPRESS\" NumberOfComponents=\"1\"");
    cr_assert_not_null(p, "no scalar CPRESS");
    p = strchr(p, '>') + 1;
    nn = s.base.mesh->nn;
    cp = malloc((size_t)nn * sizeof *cp);
    cr_assert_not_null(cp);
    for (i = 0; i < nn; i++) cp[i] = strtod(p, &p);
    { /* each pad's mean pressure and Sq from the file alone: sum A CPRESS / sum A over the nodes of
       * its "pad" index, with "contact_area_m2"; against the contact solution's (fe_contact_stats) */
        double *area = malloc((size_t)nn * sizeof *area), *pad = malloc((size_t)nn * sizeof *pad);
        const char *fa = strstr(vtu, "Name=\"contact_area_m2\" NumberOfComponents=\"1\""),
                   *fp = strstr(vtu, "Name=\"pad\" NumberOfComponents=\"1\"");
        char *at;
        int k;
        cr_assert(area && pad && fa && fp, "no contact_area_m2 or pad field");
        at = strchr(fa, '>') + 1;
        for (i = 0; i < nn; i++) area[i] = strtod(at, &at);
        at = strchr(fp, '>') + 1;
        for (i = 0; i < nn; i++) pad[i] = strtod(at, &at);
        cr_assert_eq(s.npads, 1);
        for (k = 0; k < s.npads; k++) {
            double A = 0, F = 0, s2 = 0, mean;
            int nodes = 0;
            for (i = 0; i < nn; i++)
                if (pad[i] == k + 1) {
                    A += area[i];
                    F += area[i] * cp[i];
                    nodes++;
                }
            mean = F / A;
            for (i = 0; i < nn; i++)
                if (pad[i] == k + 1) s2 += area[i] * (cp[i] - mean) * (cp[i] - mean);
            cr_expect_eq(nodes, r.pad_np[k]);
            cr_expect(fabs(A - r.pad_stats[k].nominal_area) <= 1e-12 * A, "pad area %.17g against %.17g", A,
                      r.pad_stats[k].nominal_area);
            cr_expect(fabs(mean - r.pad_stats[k].mean_pressure) <= 1e-12 * mean, "mean pressure %.17g against %.17g", mean,
                      r.pad_stats[k].mean_pressure);
            cr_expect(fabs(sqrt(s2 / A) - r.pad_stats[k].sq) <= 1e-10 * r.pad_stats[k].sq, "Sq %.17g against %.17g",
                      sqrt(s2 / A), r.pad_stats[k].sq);
        }
        for (i = 0; i < nn; i++) cr_expect(pad[i] != 0 || area[i] == 0, "node %lld off the pads has an area", (long long)i);
        free(area);
        free(pad);
    }
    for (q = 0; q < r.cs.np; q++) {
        double want = r.contact.pressure[q], got = cp[r.cs.pairs[q].slave];
        pmax = fmax(pmax, fabs(want));
        worst = fmax(worst, fabs(got - want));
        cp[r.cs.pairs[q].slave] = 0; /* seen */
    }
    cr_expect(pmax > 1e5, "the pads are pressed (%g Pa)", pmax);
    cr_expect(worst <= 1e-12 * pmax, "CPRESS off by %g Pa of %g", worst, pmax);
    for (i = 0; i < nn; i++) cr_expect(cp[i] == 0, "node %lld off the pads: CPRESS %g", (long long)i, cp[i]);
    snprintf(path, sizeof path, "%s/pad_pressure.csv", dir);
    csv = th_read(path);
    cr_assert_not_null(csv);
    for (line = strtok(csv, "\n"), line = strtok(NULL, "\n"); line; line = strtok(NULL, "\n"), rows++) {
        /* pad,node,x_m,y_m,z_m,area_m2,pressure_Pa,closed */
        char *f = line;
        long label;
        double pres;
        int col;
        fe_int at;
        f = strchr(f, ',') + 1;
        label = strtol(f, &f, 10);
        for (col = 0; col < 5; col++) f = strchr(f, ',') + 1;
        pres = strtod(f, NULL);
        at = fe_mesh_node(s.base.mesh, label);
        cr_assert(at >= 0, "csv node %ld", label);
        for (q = 0; q < r.cs.np && r.cs.pairs[q].slave != at; q++) {}
        cr_assert(q < r.cs.np, "csv node %ld is not a pad node", label);
        cr_expect(fabs(pres - r.contact.pressure[q]) <= 1e-9 * pmax, "node %ld: csv %.10g, solution %.17g", label, pres,
                  r.contact.pressure[q]);
    }
    cr_expect_eq(rows, r.cs.np);
    free(csv);
    free(cp);
    free(vtu);
    /* the first unstable mode's magnitude and phase beside its real and imaginary parts (issue 18
     * item 2): |phi| = sqrt(sum re^2 + im^2) and atan2(im, re) per component, to the 9 digits the
     * vectors are written with */
    cr_assert(r.nshape[0] > 0, "no unstable mode at mu 0.4 to write");
    snprintf(path, sizeof path, "%s/cea_modes_mu0.400.vtu", dir);
    vtu = th_read(path);
    cr_assert_not_null(vtu);
    {
        const char *suffix[4] = {"_re\"", "_im\"", "_mag\"", "_phase_deg\""};
        const int ncomp[4] = {3, 3, 1, 3};
        double *a[4];
        int f, checked = 0;
        for (f = 0; f < 4; f++) {
            char *at = vtu;
            a[f] = malloc(3 * (size_t)nn * sizeof **a);
            cr_assert_not_null(a[f]);
            while ((at = strstr(at, "Name=\"mode_")) && strncmp(strchr(at + 6, '"') - strlen(suffix[f]) + 1, suffix[f],
                                                                  strlen(suffix[f])))
                at++;
            cr_assert_not_null(at, "no field *%s", suffix[f]);
            at = strchr(at, '>') + 1;
            for (i = 0; i < ncomp[f] * nn; i++) a[f][i] = strtod(at, &at);
        }
        double top = 0;
        for (i = 0; i < nn; i++) top = fmax(top, a[2][i]);
        cr_assert(top > 0, "the mode does not move");
        for (i = 0; i < nn; i++) {
            double s2 = 0, big = 0;
            int d;
            for (d = 0; d < 3; d++) {
                double re = a[0][3 * i + d], im = a[1][3 * i + d];
                s2 += re * re + im * im;
                big = fmax(big, hypot(re, im));
            }
            if (big < 1e-3 * top) continue; /* nodes at rest: their phase is noise */
            cr_expect(fabs(a[2][i] - sqrt(s2)) <= 1e-8 * sqrt(s2), "node %lld: mag %.12g, from re and im %.12g", (long long)i,
                      a[2][i], sqrt(s2));
            for (d = 0; d < 3; d++) {
                double re = a[0][3 * i + d], im = a[1][3 * i + d], want = atan2(im, re) * 180 / SQ_PI, diff;
                if (hypot(re, im) < 1e-6 * big) continue;
                diff = fabs(a[3][3 * i + d] - want);
                if (diff > 180) diff = 360 - diff;
                cr_expect(diff < 1e-4, "node %lld dof %d: phase %.9g, from re and im %.9g", (long long)i, d, a[3][3 * i + d], want);
            }
            checked++;
        }
        cr_expect(checked > 10, "nodes checked: %d", checked);
        for (f = 0; f < 4; f++) free(a[f]);
    }
    free(vtu);
    /* open_in_paraview.py run by python3 against a stand-in of paraview.simple (ParaView itself,
     * 437 MB, is not installed here): it opens every VTU the run wrote, and every array it colours
     * by or warps with is one the file holds (the stand-in reads the files' PointData names) */
    {
        static const char stub[] =
            "import os, re\n"
            "LOG = open(os.environ['PV_LOG'], 'w')\n"
            "class _Data:\n"
            "    def __init__(self, names): self._n = names\n"
            "    def keys(self): return list(self._n)\n"
            "class _Reader:\n"
            "    def __init__(self, path):\n"
            "        text = open(path).read()\n"
            "        pd = text[text.index('<PointData'):text.index('</PointData>')]\n"
            "        self.arrays = re.findall(r'Name=\"([^\"]+)\"', pd)\n"
            "        self.PointData = _Data(self.arrays)\n"
            "        LOG.write('open %s\\n' % os.path.basename(path))\n"
            "class _Warp:\n"
            "    def __init__(self, src): self.arrays = src.arrays; self.Vectors = None; self.ScaleFactor = 1\n"
            "class _Shown:\n"
            "    def __init__(self, src): self.src = src\n"
            "    def RescaleTransferFunctionToDataRange(self, *a): pass\n"
            "    def SetScalarBarVisibility(self, *a): pass\n"
            "def XMLUnstructuredGridReader(registrationName=None, FileName=None): return _Reader(FileName[0])\n"
            "def WarpByVector(registrationName=None, Input=None): return _Warp(Input)\n"
            "def GetActiveViewOrCreate(kind): return kind\n"
            "def Show(src, view):\n"
            "    if isinstance(src, _Warp):\n"
            "        assert src.Vectors[1] in src.arrays, src.Vectors\n"
            "        LOG.write('warp %s\\n' % src.Vectors[1])\n"
            "    return _Shown(src)\n"
            "def ColorBy(shown, what):\n"
            "    assert what[0] == 'POINTS' and what[1] in shown.src.arrays, what\n"
            "    LOG.write('colour %s\\n' % what[1])\n"
            "def Hide(src, view): pass\n"
            "def ResetCamera(view): pass\n"
            "def Render(view): LOG.write('render\\n')\n";
        char stubdir[1200], cmd[4096], *log;
        snprintf(stubdir, sizeof stubdir, "%s/stub/paraview", dir);
        snprintf(cmd, sizeof cmd, "mkdir -p %s && : > %s/__init__.py", stubdir, stubdir);
        cr_assert_eq(system(cmd), 0);
        th_write(stubdir, "simple.py", stub);
        snprintf(cmd, sizeof cmd, "cd %s && PV_LOG=$PWD/pv.log PYTHONPATH=$PWD/stub python3 open_in_paraview.py", dir);
        cr_assert_eq(system(cmd), 0, "open_in_paraview.py failed against the stand-in");
        snprintf(path, sizeof path, "%s/pv.log", dir);
        log = th_read(path);
        cr_assert_not_null(log);
        cr_expect(strstr(log, "open cea_pressure.vtu\ncolour CPRESS\n") != NULL, "%s", log);
        cr_expect(strstr(log, "open cea_modes_mu0.400.vtu\nwarp mode_") != NULL, "%s", log);
        cr_expect(strstr(log, "_re\ncolour mode_") && strstr(log, "_mag\n") && strstr(log, "render\n"), "%s", log);
        free(log);
    }
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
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
