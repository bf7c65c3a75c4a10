/* test_study.c: squeal study -- the points of a grid and of a Latin hypercube (pl_study_make:
 * the grid's order, each stratum of a range once, each listed value about N/L times, the same
 * seed the same points); a 3 x 3 study on the draft corner killed during its third point and
 * resumed (by two worker processes) gives the nine points, a table whose every number is its
 * point's case file, and the points on the grid's diagonal (every value of each key once) equal
 * separate squeal runs with those values set; bad --vary input is refused before any point runs. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/sq.h"
#include "pipeline/pl.h"
#include "helpers.h"

/* one case, the draft corner (generated: the study meshes it), a 12-mode basis, one mu; piston and
 * fingers tied (the ears in contact with friction: KEY_B), which halves the contact's iterations */
#define LOUD "vehicle_configs/compact_ehps.yaml " \
             "--set 'cases=[{name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -480}]' " \
             "--set pipeline.corner_level=draft --set pipeline.attribution=false --set corner.cea.modes=12 " \
             "--set corner.cea.f_max_hz=600 --set corner.cea.mu=[0.4] --set corner.output.vtu_modes=0 " \
             "--set corner.cea.sensitivities=false --set corner.joints.piston.model=tie " \
             "--set corner.joints.fingers.model=tie"
#define BASE LOUD " --quiet"
/* a vehicle key (it changes the corner's mesh: three meshes) and a corner-study key */
#define KEY_A "brake.front.piston_diameter_mm"
#define KEY_B "corner.joints.ears.friction_coefficient"
#define VARY "--vary " KEY_A "=51,54,57 --vary " KEY_B "=0.15,0.3,0.45"

static const char *const val_a[3] = {"51", "54", "57"}, *const val_b[3] = {"0.15", "0.3", "0.45"};

static char out[1 << 16], err[1 << 16];

Test(study, grid_and_latin_hypercube_points)
{
    pl_study s;
    sq_error e;
    const char *grid[] = {"a=1,2", "b=[0.3, 0.4],[0.5],'x,y'"};
    const char *lhs[] = {"a=0.5..1.5", "b=p,q"};
    char first[10][2][32];
    int p, k, seen[10] = {0}, nq = 0;
    sq_error_clear(&e);
    cr_assert_eq(pl_study_make(&s, grid, 2, 0, 1, &e), SQ_OK, "%s", e.what);
    cr_expect_eq(s.npoints, 6);
    cr_expect_eq(s.key[1].nv, 3, "commas inside brackets and quotes belong to the value: %d values", s.key[1].nv);
    cr_expect_str_eq(pl_study_value(&s, 0, 1), "[0.3, 0.4]");
    cr_expect_str_eq(pl_study_value(&s, 2, 1), "'x,y'");
    cr_expect_str_eq(pl_study_value(&s, 3, 0), "2", "the first key is the slowest");
    cr_expect_str_eq(pl_study_value(&s, 4, 1), "[0.5]");
    cr_expect(s.key[0].numeric && !s.key[1].numeric);
    pl_study_free(&s);
    /* a Latin hypercube of 10: each tenth of the range once, p and q five times each */
    cr_assert_eq(pl_study_make(&s, lhs, 2, 10, 7, &e), SQ_OK, "%s", e.what);
    cr_assert_eq(s.npoints, 10);
    for (p = 0; p < 10; p++) {
        double x = strtod(pl_study_value(&s, p, 0), NULL);
        int stratum = (int)floor((x - 0.5) * 10);
        cr_assert(x >= 0.5 && x <= 1.5 && stratum >= 0 && stratum < 10, "point %d at %g", p, x);
        seen[stratum]++;
        nq += !strcmp(pl_study_value(&s, p, 1), "q");
        for (k = 0; k < 2; k++) snprintf(first[p][k], sizeof first[p][k], "%s", pl_study_value(&s, p, k));
    }
    for (k = 0; k < 10; k++) cr_expect_eq(seen[k], 1, "stratum %d sampled %d times", k, seen[k]);
    cr_expect_eq(nq, 5, "q at %d of 10 points", nq);
    pl_study_free(&s);
    /* the same seed, the same points; another, others */
    cr_assert_eq(pl_study_make(&s, lhs, 2, 10, 7, &e), SQ_OK);
    for (p = 0; p < 10; p++)
        for (k = 0; k < 2; k++) cr_expect_str_eq(pl_study_value(&s, p, k), first[p][k]);
    pl_study_free(&s);
    cr_assert_eq(pl_study_make(&s, lhs, 2, 10, 8, &e), SQ_OK);
    for (p = 0, k = 0; p < 10; p++) k += strcmp(pl_study_value(&s, p, 0), first[p][0]) != 0;
    cr_expect_gt(k, 5, "seed 8 repeats %d of seed 7's values", 10 - k);
    pl_study_free(&s);
    /* a range needs a sample; a key twice; an empty value */
    cr_expect_eq(pl_study_make(&s, lhs, 1, 0, 1, &e), SQ_ERR_ARG);
    pl_study_free(&s);
    {
        const char *twice[] = {"a=1,2", "a=3"}, *empty[] = {"a=1,,2"};
        cr_expect_eq(pl_study_make(&s, twice, 2, 0, 1, &e), SQ_ERR_ARG);
        pl_study_free(&s);
        cr_expect_eq(pl_study_make(&s, empty, 1, 0, 1, &e), SQ_ERR_ARG);
        pl_study_free(&s);
    }
}

Test(study, bad_vary_input_is_refused_before_any_point_runs)
{
    /* each: the command's arguments, then what its error must say (two parts) */
    static const char *const bad[][3] = {
        {"study " BASE " --vary " KEY_A "=54,abc", "--vary " KEY_A, "abc"},
        {"study " BASE " --vary " KEY_B "=0.1,9", "--vary " KEY_B, "expected in [0, 2]"},
        {"study " BASE " --vary " KEY_A "=54,57 --set " KEY_A "=60", "also given by --set", KEY_A},
        {"study " BASE " --vary " KEY_A "=50..60", "--sample", "50..60"},
        {"run " BASE " --vary " KEY_A "=54,57", "only squeal study takes", "--vary"},
        {"study " BASE " --vary " KEY_A "=50..57 --sample 0", "--sample needs a count 1..10000", "0"},
        {"study " BASE " --vary " KEY_A "=50..57 --sample 10 --seed -3", "--seed needs a whole number", "-3"},
        {"study " BASE, "a study varies at least one key", "--vary"},
    };
    char d[1024], cmd[4096], p[1200];
    size_t i;
    cr_assert(th_tmpdir("study_bad", d));
    snprintf(p, sizeof p, "%s/points", d);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd, "%s --out %s", bad[i][0], d);
        cr_expect_eq(th_run(cmd, out, sizeof out, err, sizeof err), 1, "case %zu: %s", i, err);
        cr_expect(strstr(err, bad[i][1]) && strstr(err, bad[i][2]), "case %zu: %s", i, err);
        cr_expect(!th_exists(p), "case %zu: a point ran before the values were checked", i);
    }
}

/* The numbers of one study.csv row (after the point, the keys, the case, the angle and the pad):
 * sq, mean pressure, contact ratio, normal force, unstable pairs. */
static int row_numbers(const char *line, char *point, char *a, char *b, char *pad, double *v)
{
    char f[20][64];
    int n = 0, i;
    const char *p = line;
    while (n < 20) {
        const char *q = strpbrk(p, ",\n");
        size_t len = q ? (size_t)(q - p) : strlen(p);
        snprintf(f[n], sizeof f[n], "%.*s", (int)(len < 63 ? len : 63), p);
        n++;
        if (!q || *q == '\n') break;
        p = q + 1;
    }
    if (n != 15) return 0;
    strcpy(point, f[0]);
    strcpy(a, f[1]);
    strcpy(b, f[2]);
    strcpy(pad, f[5]);
    for (i = 0; i < 5; i++) v[i] = strtod(f[6 + i], NULL);
    return 1;
}

static void expect_close(double a, double b, double rel, const char *what)
{
    cr_expect(fabs(a - b) <= rel * fmax(fabs(a), fabs(b)) + 1e-300, "%s: %.12g against %.12g", what, a, b);
}

Test(study, a_killed_study_resumes_to_the_grid_and_its_points_are_separate_runs, .timeout = 1500)
{
    char d[1024], cmd[8192], p[1400], line[1024];
    const char *bin = getenv("SQUEAL_BIN");
    static pl_case c, sep;
    sq_error e;
    FILE *f;
    int rc, rows = 0, i, k;
    if (!bin || !*bin) bin = "build/squeal";
    cr_assert(th_tmpdir("study_grid", d));
    /* the study, killed (SIGKILL) as soon as its third point's case is written */
    snprintf(cmd, sizeof cmd,
             "%s study " BASE " " VARY " --out %s >%s.log 2>&1 & pid=$!; n=0; "
             "while [ ! -f %s/points/p003/cases/right_480/case.json ] && [ $n -lt 6000 ]; do sleep 0.1; n=$((n+1)); done; "
             "kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null; exit 0",
             bin, d, d, d);
    cr_assert_eq(system(cmd), 0);
    snprintf(p, sizeof p, "%s/points/p003/cases/right_480/case.json", d);
    if (!th_exists(p)) {
        char *log;
        snprintf(p, sizeof p, "%s.log", d);
        log = th_read(p);
        cr_assert(0, "the killed study wrote no third point: %s", log ? log : "(no log)");
    }
    snprintf(p, sizeof p, "%s/study.csv", d);
    cr_expect(!th_exists(p), "the killed study should not have reached its table");
    /* resumed with other values: another study, refused */
    snprintf(cmd, sizeof cmd, "study " BASE " --vary " KEY_A "=51,54,56 --vary " KEY_B "=0.15,0.3,0.45 --resume --out %s", d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_expect_eq(rc, 1, "%s", err);
    cr_expect(strstr(err, "holds another study"), "%s", err);
    /* resumed by two worker processes: the three points kept, the six others run */
    snprintf(cmd, sizeof cmd, "study " LOUD " " VARY " --resume --jobs 2 --out %s", d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "resumed study failed: %s", err);
    cr_expect(strstr(err, "point p001: done before, kept") && strstr(err, "point p002: done before, kept"), "%s", err);
    cr_expect(strstr(err, "point p003: done before, kept"), "%s", err);
    cr_expect(!strstr(err, "point p004: done before"), "%s", err);
    cr_expect(strstr(out, "9 points x 1 case"), "%s", out);
    /* the knuckle condensed once (for the first point, the others take it), a corner per piston */
    for (i = 0, k = 0; err[i]; i++) k += !strncmp(err + i, "condensing the knuckle", 22);
    cr_expect_eq(k, 1, "the resumed study condensed the knuckle %d times", k);
    for (i = 0, k = 0; err[i]; i++) k += !strncmp(err + i, "corner mesh: Gmsh", 17);
    cr_expect_eq(k, 2, "the resumed study meshed %d corners (the 54 and 57 mm pistons'; the 51 mm one kept)", k);
    snprintf(p, sizeof p, "%s/study_" KEY_A ".png", d);
    cr_expect(th_exists(p), "no plot %s", p);
    snprintf(p, sizeof p, "%s/study_" KEY_B ".png", d);
    cr_expect(th_exists(p), "no plot %s", p);
    /* the table: the grid in order (the first key slowest), every number its point's case file */
    snprintf(p, sizeof p, "%s/study.csv", d);
    cr_assert((f = fopen(p, "r")) != NULL);
    cr_assert(fgets(line, sizeof line, f));
    cr_expect(!strncmp(line, "point," KEY_A "," KEY_B ",case,", strlen("point," KEY_A "," KEY_B ",case,")), "%s", line);
    sq_error_clear(&e);
    while (fgets(line, sizeof line, f)) {
        char point[64], a[64], b[64], pad[64], cd[1400];
        double v[5];
        int pt, q;
        cr_assert(row_numbers(line, point, a, b, pad, v), "row %s", line);
        pt = atoi(point + 1) - 1;
        cr_assert(pt >= 0 && pt < 9 && rows / 2 == pt, "row %d is point %s", rows, point);
        cr_expect_str_eq(a, val_a[pt / 3]);
        cr_expect_str_eq(b, val_b[pt % 3]);
        snprintf(cd, sizeof cd, "%s/points/%s/cases/right_480", d, point);
        cr_assert_eq(pl_case_read(cd, &c, &e), SQ_OK, "%s", e.what);
        for (q = 0; q < c.npads && strcmp(c.pad[q].name, pad); q++) ;
        cr_assert(q < c.npads, "no pad %s in %s", pad, cd);
        expect_close(v[0], c.pad[q].sq, 1e-9, "Sq");
        expect_close(v[1], c.pad[q].mean_p, 1e-9, "mean pressure");
        expect_close(v[2], c.pad[q].cr, 1e-9, "contact ratio");
        expect_close(v[3], c.pad[q].fn, 1e-9, "normal force");
        rows++;
    }
    fclose(f);
    cr_expect_eq(rows, 18, "9 points x 2 pads: %d rows", rows);
    /* the diagonal (every value of each key once) as separate runs, side by side (two cores): the
     * same case files; the piston moves the clamp force (the table's pressures differ) */
    {
        int k2 = 0;
        for (i = 0; i < 3; i++)
            k2 += snprintf(cmd + k2, sizeof cmd - (size_t)k2,
                           "%s run " BASE " --set " KEY_A "=%s --set " KEY_B "=%s --out %s/separate_%d > %s/separate_%d.log 2>&1 & ",
                           bin, val_a[i], val_b[i], d, i, d, i);
        snprintf(cmd + k2, sizeof cmd - (size_t)k2, "wait");
        cr_assert_eq(system(cmd), 0);
    }
    for (i = 0; i < 3; i++) {
        char rd[1200], cd[1400];
        int q;
        snprintf(rd, sizeof rd, "%s/separate_%d", d, i);
        snprintf(cd, sizeof cd, "%s/cases/right_480/case.json", rd);
        if (!th_exists(cd)) {
            char *log;
            snprintf(cd, sizeof cd, "%s.log", rd);
            log = th_read(cd);
            cr_assert(0, "separate run %d failed: %s", i, log ? log : "(no log)");
        }
        snprintf(cd, sizeof cd, "%s/cases/right_480", rd);
        cr_assert_eq(pl_case_read(cd, &sep, &e), SQ_OK, "%s", e.what);
        snprintf(cd, sizeof cd, "%s/points/p%03d/cases/right_480", d, 4 * i + 1);
        cr_assert_eq(pl_case_read(cd, &c, &e), SQ_OK, "%s", e.what);
        cr_expect_eq(sep.npads, c.npads);
        for (q = 0; q < c.npads && q < sep.npads; q++) {
            expect_close(sep.pad[q].sq, c.pad[q].sq, 1e-9, "Sq");
            expect_close(sep.pad[q].cr, c.pad[q].cr, 1e-9, "contact ratio");
            expect_close(sep.pad[q].fn, c.pad[q].fn, 1e-9, "normal force");
        }
        expect_close(sep.clamp_force, c.clamp_force, 1e-9, "clamp force");
        cr_expect_eq(sep.nun[0], c.nun[0], "unstable modes: %d against %d", sep.nun[0], c.nun[0]);
        if (i > 0) {
            static pl_case prev;
            snprintf(cd, sizeof cd, "%s/points/p%03d/cases/right_480", d, 4 * (i - 1) + 1);
            cr_assert_eq(pl_case_read(cd, &prev, &e), SQ_OK);
            cr_expect(fabs(prev.clamp_force - c.clamp_force) > 0.05 * c.clamp_force,
                      "the piston diameter did not reach the corner: clamp %g and %g N", prev.clamp_force, c.clamp_force);
        }
    }
}
