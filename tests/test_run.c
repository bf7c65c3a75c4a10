/* test_run.c: the whole pipeline (squeal run, squeal compare) on the coarse corner with three
 * load cases and a few modes: a run killed after its first case and resumed (by two worker
 * processes) gives the same result files as an uninterrupted run; the straight case reproduces `squeal cea` of the corner with the
 * same connection displacements and wheel load; the report references only files that exist;
 * a bad bridge file given as the cases' source is named. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/sq.h"
#include "helpers.h"

/* three cases (straight, half a turn, the seed's 480 deg), the coarse corner, modes to 3 kHz */
#define CASES "--set 'cases=[{name: straight, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: 0}, " \
              "{name: right_240, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -240}, " \
              "{name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -480}]'"
#define CORNER "--set corner.mesh.inp=../data/meshes/corner_coarse.inp --set corner.cea.modes=24 " \
               "--set corner.cea.f_max_hz=3000 --set corner.cea.mu=[0.3,0.45] --set corner.output.vtu_modes=0"
/* the attribution (pipeline.attribution) has its own test (test_attribution.c): off here */
#define RUN "run vehicle_configs/compact_ehps.yaml " CASES " " CORNER " --set pipeline.attribution=false --quiet"

static const char *const case_names[3] = {"straight", "right_240", "right_480"};

static char out[1 << 20], err[1 << 16]; /* out: squeal cea --json, ~70 kB on the coarse corner */

/* The two files say the same: equal text, numbers equal to 1e-6 relative (1e-11 absolute for the
 * round-off zeros, e.g. the real parts of neutral modes: up to ~1e-12 1/s against |lambda| ~ 1e4
 * 1/s, 1e-16 of it). 1e-6: a Coulomb joint's state at the stick limit is not unique to round-off
 * (a point at |T| = mu N may settle sticking in one run and slipping in the other), which moves the
 * fingers' drag by up to 2.2e-7 of itself (measured); the rest agrees to 1e-9. The resumed run uses
 * worker processes with one BLAS thread each, the uninterrupted one two threads: CHOLMOD's sums
 * then round in another order (differences near 1e-12), and the contact iteration may stop one
 * step earlier or later: its iteration counts are not compared. */
static void expect_same_file(const char *a, const char *b)
{
    char *x = th_read(a), *y = th_read(b), *p, *q;
    cr_expect(x && y, "missing %s or %s", a, b);
    if (!x || !y) goto done;
    for (p = x, q = y; *p && *q;) {
        int np = (*p >= '0' && *p <= '9') || (*p == '-' && p[1] >= '0' && p[1] <= '9');
        int nq = (*q >= '0' && *q <= '9') || (*q == '-' && q[1] >= '0' && q[1] <= '9');
        if (np && nq && p - x > 26 && (!strncmp(p - 22, "\"contact_iterations\": ", 22) ||
                                       !strncmp(p - 26, "\"contact_factorisations\": ", 26))) {
            strtod(p, &p); /* counts of the contact iteration: they follow the round-off */
            strtod(q, &q);
            continue;
        }
        if (np && nq) {
            char *ep, *eq;
            double u = strtod(p, &ep), v = strtod(q, &eq);
            if (!(fabs(u - v) <= 1e-6 * fmax(fabs(u), fabs(v)) + 1e-11)) { /* 1e-11: round-off zeros */
                cr_expect(0, "%s and %s differ: %.15g vs %.15g at offset %ld", a, b, u, v, (long)(p - x));
                goto done;
            }
            p = ep;
            q = eq;
            continue;
        }
        if (*p != *q) {
            cr_expect(0, "%s and %s differ at offset %ld", a, b, (long)(p - x));
            goto done;
        }
        p++;
        q++;
    }
    cr_expect(*p == 0 && *q == 0, "%s and %s differ in length", a, b);
done:
    free(x);
    free(y);
}

/* the numbers after each occurrence of key in a JSON text, in order */
static int numbers_after(const char *text, const char *key, double *v, int max)
{
    int n = 0;
    const char *p = text;
    size_t k = strlen(key);
    while (n < max && (p = strstr(p, key)) != NULL) {
        p += k;
        v[n++] = strtod(p, NULL);
    }
    return n;
}

Test(run, killed_and_resumed_gives_the_uninterrupted_results, .timeout = 900)
{
    char a[1024], b[1024], cmd[8192], pa[1200], pb[1200];
    const char *bin = getenv("SQUEAL_BIN");
    int i, rc;
    if (!bin || !*bin) bin = "build/squeal";
    cr_assert(th_tmpdir("run_a", a) && th_tmpdir("run_b", b));
    snprintf(cmd, sizeof cmd, RUN " --out %s", a);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "uninterrupted run failed: %s", err);
    /* the same run, killed (SIGKILL) as soon as its first case is written */
    snprintf(cmd, sizeof cmd,
             "%s " RUN " --out %s >/dev/null 2>&1 & pid=$!; n=0; "
             "while [ ! -f %s/cases/straight/case.json ] && [ $n -lt 3000 ]; do sleep 0.1; n=$((n+1)); done; "
             "kill -9 $pid; wait $pid 2>/dev/null; exit 0",
             bin, b, b);
    cr_assert_eq(system(cmd), 0);
    snprintf(pb, sizeof pb, "%s/cases/straight/case.json", b);
    cr_assert(th_exists(pb), "the killed run wrote no case");
    snprintf(pb, sizeof pb, "%s/report.json", b);
    cr_expect(!th_exists(pb), "the killed run should not have reached its report");
    /* resumed by two worker processes (--jobs): the same files as one process */
    snprintf(cmd, sizeof cmd, "run vehicle_configs/compact_ehps.yaml " CASES " " CORNER " --set pipeline.attribution=false "
                              "--resume --jobs 2 --out %s", b);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "resumed run failed: %s", err);
    cr_expect(strstr(err, "case straight: done before, kept") != NULL, "%s", err);
    cr_expect(strstr(err, "case right_480 (2 of 2): done") != NULL, "%s", err);
    for (i = 0; i < 3; i++) {
        snprintf(pa, sizeof pa, "%s/cases/%s/case.json", a, case_names[i]);
        snprintf(pb, sizeof pb, "%s/cases/%s/case.json", b, case_names[i]);
        expect_same_file(pa, pb);
        snprintf(pa, sizeof pa, "%s/cases/%s/cea.json", a, case_names[i]);
        snprintf(pb, sizeof pb, "%s/cases/%s/cea.json", b, case_names[i]);
        expect_same_file(pa, pb);
    }
    snprintf(pa, sizeof pa, "%s/report.json", a);
    snprintf(pb, sizeof pb, "%s/report.json", b);
    expect_same_file(pa, pb);
    snprintf(pa, sizeof pa, "%s/report_cases.csv", a);
    snprintf(pb, sizeof pb, "%s/report_cases.csv", b);
    expect_same_file(pa, pb);
    snprintf(pa, sizeof pa, "%s/report_modes.csv", a);
    snprintf(pb, sizeof pb, "%s/report_modes.csv", b);
    expect_same_file(pa, pb);
    { /* the cases' modes against straight braking's by MAC: straight against itself is the
       * identity (each mode its own counterpart, MAC 1 to 1e-9), and every case is listed */
        char *csv = th_read(pa), *line, *save = NULL;
        int nself = 0, nother = 0;
        cr_assert_not_null(csv);
        for (line = strtok_r(csv, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
            char cs[64], ref[64];
            double mu, f, re, un, rf, rre, mac;
            int id, rid;
            if (sscanf(line, "%63[^,]", cs) != 1 || !strcmp(cs, "case")) continue;
            if (strcmp(cs, "straight")) { /* a mode without a counterpart has empty reference fields */
                nother++;
                continue;
            }
            if (sscanf(line, "%63[^,],%lf,%d,%lf,%lf,%lf,%63[^,],%d,%lf,%lf,%lf", cs, &mu, &id, &f, &re, &un, ref, &rid, &rf,
                       &rre, &mac) == 11) {
                cr_expect_str_eq(ref, "straight");
                nself++;
                cr_expect(rid == id && fabs(mac - 1) < 1e-9, "straight mode %d at mu %g: counterpart %d, MAC %.12g", id, mu,
                          rid, mac);
            } else {
                cr_expect(0, "straight against itself without a counterpart: %s", line);
            }
        }
        cr_expect(nself >= 2 * 20 && nother == 2 * nself, "%d straight rows, %d others", nself, nother);
        free(csv);
    }

    { /* the report's images and links exist */
        char *html, *p;
        int nimg = 0;
        snprintf(pa, sizeof pa, "%s/report.html", a);
        html = th_read(pa);
        cr_assert(html);
        for (p = html; (p = strstr(p, "src=\"")) != NULL;) { /* images and the viewer's scripts */
            char rel[512], full[1600];
            size_t n;
            nimg += p - html >= 5 && !strncmp(p - 5, "<img ", 5);
            p += 5;
            n = strcspn(p, "\"");
            snprintf(rel, sizeof rel, "%.*s", (int)n, p);
            snprintf(full, sizeof full, "%s/%s", a, rel);
            cr_expect(th_exists(full), "report.html shows %s, which does not exist", rel);
        }
        /* LTR/roll, Sq, Sq change from straight, relative tilts, deflection, unstable modes + one
         * pressure map per case */
        /* ... the tracked modes' growth against steering when one grows somewhere, and the squeal
         * case's energies and sensitivities when it has unstable modes */
        cr_expect_eq(nimg, 6 + 3 + (strstr(html, "tracked_steering.png") != NULL) + (strstr(html, "energy.png") != NULL) +
                               (strstr(html, "tornado.png") != NULL),
                     "%d images", nimg);
        cr_expect(strstr(html, "squeal criterion") && strstr(html, "Tracked unstable modes"), "a mode section is missing");
        cr_expect(strstr(html, "Table 5") && strstr(html, "Table 2") && strstr(html, "Fig. 13"), "a report section is missing");
        free(html);
    }

    /* the straight case is `squeal cea` of the corner with the case's displacements and wheel load */
    {
        char *cj, *ce, *p, conn[4096] = "", set[8192];
        double u[16], r[16], F[3], M[3], a1[64], b1[64];
        int nu, nr, na, nb, k;
        snprintf(pa, sizeof pa, "%s/cases/straight/case.json", a);
        cj = th_read(pa);
        cr_assert(cj);
        nu = numbers_after(cj, "\"displacement_m\": [", u, 3);
        cr_assert_eq(nu, 3);
        /* rebuild the connections with the exact text of each value */
        p = strstr(cj, "\"connections\"");
        for (k = 0; k < 3; k++) {
            char name[64], dofs[16], dsp[256], rot[256];
            const char *q = strstr(p, "\"coupling\": \"") + 13;
            size_t n = strcspn(q, "\"");
            const char *d, *ro;
            snprintf(name, sizeof name, "%.*s", (int)n, q);
            snprintf(dofs, sizeof dofs, "%s", strcmp(name, "strut_knuckle") ? "[1, 3]" : "[1, 6]");
            d = strchr(strstr(q, "\"displacement_m\""), '[');
            snprintf(dsp, sizeof dsp, "%.*s", (int)(strchr(d, ']') - d + 1), d);
            ro = strchr(strstr(q, "\"rotation_rad\""), '[');
            snprintf(rot, sizeof rot, "%.*s", (int)(strchr(ro, ']') - ro + 1), ro);
            snprintf(conn + strlen(conn), sizeof conn - strlen(conn), "%s{coupling: %s, dofs: %s, displacement_m: %s, rotation_rad: %s}",
                     k ? ", " : "", name, dofs, dsp, rot);
            p = (char *)ro;
        }
        for (k = 0; conn[k]; k++)
            if (conn[k] == '\n') conn[k] = ' ';
        nr = numbers_after(cj, "\"force_N\": [", F, 1) + numbers_after(cj, "\"moment_Nm\": [", M, 1);
        cr_assert_eq(nr, 2);
        {
            const char *fq = strchr(strstr(cj, "\"force_N\""), '['), *mq = strchr(strstr(cj, "\"moment_Nm\""), '[');
            char fs[256], ms[256];
            snprintf(fs, sizeof fs, "%.*s", (int)(strchr(fq, ']') - fq + 1), fq);
            snprintf(ms, sizeof ms, "%.*s", (int)(strchr(mq, ']') - mq + 1), mq);
            for (k = 0; fs[k]; k++) if (fs[k] == '\n') fs[k] = ' ';
            for (k = 0; ms[k]; k++) if (ms[k] == '\n') ms[k] = ' ';
            snprintf(set, sizeof set,
                     "cea vehicle_configs/corner_compact_ehps.yaml --set mesh.inp=../data/meshes/corner_coarse.inp "
                     "--set cea.modes=24 --set cea.f_max_hz=3000 --set cea.mu=[0.3,0.45] --set output.vtu_modes=0 "
                     "--set 'connections=[%s]' --set 'wheel_load.force_N=%s' --set 'wheel_load.moment_Nm=%s' --json --quiet",
                     conn, fs, ms);
        }
        rc = th_run(set, out, sizeof out, err, sizeof err);
        cr_assert_eq(rc, 0, "squeal cea failed: %s", err);
        cr_assert(strlen(out) < sizeof out - 1, "squeal cea's JSON filled the %zu-byte buffer: truncated", sizeof out);
        snprintf(pa, sizeof pa, "%s/cases/straight/cea.json", a);
        ce = th_read(pa);
        cr_assert(ce);
        na = numbers_after(ce, "\"sq_Pa\": ", a1, 64);
        nb = numbers_after(out, "\"sq_Pa\": ", b1, 64);
        cr_expect(na == 2 && nb == 2, "%d / %d pads", na, nb);
        /* 1e-6: the connections' values come back from the case file's text (12 digits), and the
         * joints' Coulomb points at their stick limit follow such round-off (measured 6e-8) */
        for (k = 0; k < na && k < nb; k++) cr_expect(fabs(a1[k] - b1[k]) < 1e-6 * fabs(a1[k]), "Sq %.12g vs %.12g", a1[k], b1[k]);
        na = numbers_after(ce, "\"freq_hz\": ", a1, 64);
        nb = numbers_after(out, "\"freq_hz\": ", b1, 64);
        cr_expect(na == nb && na > 10, "%d vs %d complex modes", na, nb);
        for (k = 0; k < na && k < nb; k++) cr_expect(fabs(a1[k] - b1[k]) < 1e-9 * fabs(a1[k]) + 1e-9, "mode %d: %.12g vs %.12g Hz", k, a1[k], b1[k]);
        (void)r;
        free(cj);
        free(ce);
    }

    /* compare: the cases are already in the directory */
    snprintf(cmd, sizeof cmd, "compare vehicle_configs/compact_ehps.yaml straight right_480 " CASES " " CORNER
                              " --set pipeline.attribution=false --quiet --out %s", a);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "compare failed: %s", err);
    cr_expect(strstr(out, "from their case files (nothing computed)") != NULL, "%s", out);
    snprintf(pa, sizeof pa, "%s/compare_b_pad_pressure.png", a);
    cr_expect(th_exists(pa), "the pressure map beside compare.html");
    snprintf(pa, sizeof pa, "%s/compare.html", a);
    {
        char *h = th_read(pa);
        cr_assert(h);
        cr_expect(strstr(h, "right_480 against straight") && strstr(h, "compare_b_pad_pressure.png"), "compare.html");
        free(h);
    }
}

/* Cases from a bridge file: a version from the future is refused with the file and line. */
Test(run, a_bridge_file_from_the_future_is_refused)
{
    char d[1024], cmd[4096];
    const char *p;
    cr_assert(th_tmpdir("run_bridge", d));
    char cwd[2048];
    p = th_write(d, "cases.bridge", "format squeal.bridge/2\nunits mm rad N N*m\n");
    cr_assert(getcwd(cwd, sizeof cwd));
    snprintf(cmd, sizeof cmd, "run vehicle_configs/compact_ehps.yaml --set pipeline.bridge_file=%s%s%s --out %s/o --quiet",
             p[0] == '/' ? "" : cwd, p[0] == '/' ? "" : "/", p, d);
    cr_expect_eq(th_run(cmd, out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "cases.bridge:1") != NULL, "%s", err);
    cr_expect_eq(th_lines(err), 1, "%s", err);
}

/* A worker's warning reaches its case file, the report and the terminal: the eigensolver (block
 * Lanczos, the default, in blocks of 8) held to one restart (cea.arpack_max_restarts) converges
 * only part of a 100-mode basis on the coarse corner (93 of 100 measured, 87 below 9 kHz among
 * them, the band not yet complete; ARPACK with two restarts 68), in a worker process (--jobs 2)
 * that runs --quiet; the parent prints it from the case file, even under --quiet. (With the band
 * at 8 kHz its 80 modes and their guards converge within the restart: the solver stops there,
 * complete, and rightly warns of nothing.) */
Test(run, a_workers_eigensolver_warning_reaches_its_case_file_and_the_report, .timeout = 900)
{
    char d[1024], cmd[8192], path[1200];
    char *text;
    int rc;
    cr_assert(th_tmpdir("run_warn", d));
    snprintf(cmd, sizeof cmd,
             "run vehicle_configs/compact_ehps.yaml " CASES " --case straight --set corner.mesh.inp=../data/meshes/corner_coarse.inp "
             "--set corner.cea.modes=100 --set corner.cea.f_max_hz=9000 --set corner.cea.arpack_max_restarts=1 "
             "--set corner.cea.mu=[0.4] --set corner.output.vtu_modes=0 --set pipeline.attribution=false "
             "--jobs 2 --quiet --out %s",
             d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "%s", err);
    cr_expect(strstr(err, "warning: case straight: FE corner: real modes: block Lanczos converged 93 of the 100") != NULL, "%s",
              err);
    snprintf(path, sizeof path, "%s/cases/straight/case.json", d);
    text = th_read(path);
    cr_assert_not_null(text);
    cr_expect(strstr(text, "\"where\": \"FE corner: real modes\"") && strstr(text, "block Lanczos converged") &&
                  strstr(text, "\"status\": 1"),
              "no eigensolver warning in the case file");
    free(text);
    snprintf(path, sizeof path, "%s/report.html", d);
    text = th_read(path);
    cr_assert_not_null(text);
    cr_expect(strstr(text, "<h2>Warnings</h2>") && strstr(text, "block Lanczos converged"), "no eigensolver warning in the report");
    free(text);
    /* the modes that did converge stand: the case has its complex modes, unstable ones among them */
    snprintf(path, sizeof path, "%s/cases/straight/case.json", d);
    text = th_read(path);
    cr_assert_not_null(text);
    cr_expect(strstr(text, "\"real_modes\": 87,") && strstr(strstr(text, "\"cea\""), "\"freq_hz\""),
              "the partly converged basis lost its complex modes");
    /* the strongest unstable modes' sensitivities, and the report's tornado chart of them */
    cr_expect(strstr(text, "\"mode_sensitivities\": [\n    {") && strstr(text, "\"parameter\": \"E RING\"") &&
                  strstr(text, "\"real_change_per_s\""),
              "no sensitivities in the case file");
    free(text);
    snprintf(path, sizeof path, "%s/report.html", d);
    text = th_read(path);
    cr_assert_not_null(text);
    cr_expect(strstr(text, "What moves the strongest unstable modes") && strstr(text, "tornado.png"), "no tornado chart");
    free(text);
    snprintf(path, sizeof path, "%s/tornado.png", d);
    cr_expect(th_exists(path), "no %s", path);
    /* squeal mac of the case against itself: the identity on the diagonal (MAC of a shape with
     * itself, 1 to round-off) */
    snprintf(cmd, sizeof cmd, "mac %s/cases/straight %s/cases/straight --out %s/mac", d, d, d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "%s", err);
    {
        const char *p = strstr(out, "smallest diagonal MAC ");
        cr_assert_not_null(p, "%s", out);
        cr_expect(fabs(strtod(p + 22, NULL) - 1) < 1e-12, "%s", out);
    }
    snprintf(path, sizeof path, "%s/mac/mac_mu0.4.csv", d);
    cr_expect(th_exists(path), "no %s", path);
    /* the measurement frame's keys are checked: a wrong key or value is named */
    snprintf(cmd, sizeof cmd, "mac %s/cases/straight %s/cases/straight --set ods.rotation=[1,2,3] --out %s/mac2", d, d, d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_expect(rc == 1 && strstr(err, "ods.rotation=[1,2,3]") && strstr(err, "ods.rotation_deg"), "rc %d: %s", rc, err);
    snprintf(cmd, sizeof cmd, "mac %s/cases/straight %s/cases/straight --set ods.origin_m=[1,2] --out %s/mac2", d, d, d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_expect(rc == 1 && strstr(err, "expected three numbers"), "rc %d: %s", rc, err);
    /* a run without shapes is named */
    snprintf(cmd, sizeof cmd, "mac %s/cases %s/cases/straight", d, d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_expect_eq(rc, 3, "%s", err);
    cr_expect(strstr(err, "modes_shapes.bin") != NULL, "%s", err);
}
