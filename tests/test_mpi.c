/* test_mpi.c: squeal run over the ranks of an MPI job (Open MPI's mpirun, two ranks on this
 * machine, --oversubscribe and --allow-run-as-root so it runs in a container as root) gives the
 * serial run's case files (1e-9 relative on every number: one BLAS thread on each side, so they
 * are in fact the same bytes); one rank killed (SIGKILL) during a case ends the job, and
 * `mpirun ... --resume` finishes the run to the same files. Under the sanitizers the ranks run
 * without LeakSanitizer: Open MPI's dlopen'ed components leave allocations whose stacks it
 * cannot name after they are closed; every path of ours they run is leak-checked by the serial
 * tests (test_run.c, test_study.c). */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"

#define CASES "--set 'cases=[{name: straight, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: 0}, " \
              "{name: right_240, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -240}, " \
              "{name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -480}]'"
#define CORNER "--set pipeline.corner_level=draft --set pipeline.attribution=false --set corner.cea.modes=12 " \
               "--set corner.cea.f_max_hz=600 --set corner.cea.mu=[0.4] --set corner.output.vtu_modes=0 " \
               "--set corner.cea.sensitivities=false --set corner.joints.piston.model=tie " \
               "--set corner.joints.fingers.model=tie"
#define RUN "run vehicle_configs/compact_ehps.yaml " CASES " " CORNER
#define MPIRUN "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 mpirun -n 2 --oversubscribe --allow-run-as-root"

static const char *const names[3] = {"straight", "right_240", "right_480"};
static char out[1 << 16], err[1 << 16];

/* Every number of the two files within 1e-9 relative (1e-12 absolute for round-off zeros), the
 * text between them equal. */
static void expect_same_numbers(const char *a, const char *b)
{
    char *x = th_read(a), *y = th_read(b), *p, *q;
    int numbers = 0;
    cr_assert(x && y, "missing %s or %s", a, b);
    for (p = x, q = y; *p && *q;) {
        int np = (*p >= '0' && *p <= '9') || (*p == '-' && p[1] >= '0' && p[1] <= '9');
        int nq = (*q >= '0' && *q <= '9') || (*q == '-' && q[1] >= '0' && q[1] <= '9');
        if (np && nq) {
            char *ep, *eq;
            double u = strtod(p, &ep), v = strtod(q, &eq);
            cr_assert(fabs(u - v) <= 1e-9 * fmax(fabs(u), fabs(v)) + 1e-12, "%s and %s: %.15g against %.15g at %ld", a, b,
                      u, v, (long)(p - x));
            p = ep;
            q = eq;
            numbers++;
            continue;
        }
        cr_assert_eq(*p, *q, "%s and %s differ at %ld", a, b, (long)(p - x));
        p++;
        q++;
    }
    cr_expect(*p == 0 && *q == 0, "%s and %s differ in length", a, b);
    cr_expect_gt(numbers, 50, "%s: %d numbers", a, numbers);
    free(x);
    free(y);
}

static void run_shell(const char *cmd)
{
    FILE *f = popen(cmd, "r");
    size_t n = 0;
    cr_assert_not_null(f);
    n = fread(out, 1, sizeof out - 1, f);
    out[n] = 0;
    pclose(f);
}

Test(mpi, two_ranks_give_the_serial_results_and_a_killed_rank_resumes, .timeout = 900)
{
    char a[1024], b[1024], c[1024], cmd[8192], pa[1200], pb[1200];
    const char *bin = getenv("SQUEAL_BIN");
    int i, rc;
    if (!bin || !*bin) bin = "build/squeal";
    cr_assert(th_tmpdir("mpi_serial", a) && th_tmpdir("mpi_two", b) && th_tmpdir("mpi_killed", c));
    snprintf(cmd, sizeof cmd, RUN " --quiet --out %s", a);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "serial run failed: %s", err);
    /* two ranks */
    snprintf(cmd, sizeof cmd, MPIRUN " %s " RUN " --out %s 2>%s.log; echo \"exit $?\"", bin, b, b);
    run_shell(cmd);
    snprintf(pb, sizeof pb, "%s.log", b);
    {
        char *log = th_read(pb);
        cr_assert(strstr(out, "3 cases (2 MPI ranks)") && strstr(out, "exit 0"), "%s\n%s", out, log ? log : "");
        cr_expect(log && strstr(log, "rank 0: case") && strstr(log, "rank 1: case"), "both ranks ran cases: %s", log);
        free(log);
    }
    for (i = 0; i < 3; i++) {
        snprintf(pa, sizeof pa, "%s/cases/%s/case.json", a, names[i]);
        snprintf(pb, sizeof pb, "%s/cases/%s/case.json", b, names[i]);
        expect_same_numbers(pa, pb);
    }
    snprintf(pb, sizeof pb, "%s/report.json", b);
    cr_expect(th_exists(pb), "no report from rank 0");
    /* one rank killed as soon as the first case is written: the job ends; --resume finishes it */
    snprintf(cmd, sizeof cmd,
             MPIRUN " %s " RUN " --quiet --out %s >/dev/null 2>&1 & pid=$!; n=0; "
             "while [ -z \"$(ls %s/cases/*/case.json 2>/dev/null)\" ] && [ $n -lt 3000 ]; do sleep 0.1; n=$((n+1)); done; "
             "victim=$(pgrep -P $pid | head -1); kill -9 $victim; wait $pid; echo \"mpirun exit $? after killing $victim\"",
             bin, c, c);
    run_shell(cmd);
    cr_expect(strstr(out, "mpirun exit 0") == NULL, "the job went on without its rank: %s", out);
    snprintf(pb, sizeof pb, "%s/report.json", c);
    cr_expect(!th_exists(pb), "the killed job should not have reached its report");
    snprintf(cmd, sizeof cmd, MPIRUN " %s " RUN " --resume --out %s 2>%s.log; echo \"exit $?\"", bin, c, c);
    run_shell(cmd);
    snprintf(pb, sizeof pb, "%s.log", c);
    {
        char *log = th_read(pb);
        cr_assert(strstr(out, "exit 0"), "resumed job failed: %s\n%s", out, log ? log : "");
        cr_expect(log && strstr(log, "done before, kept"), "%s", log);
        free(log);
    }
    for (i = 0; i < 3; i++) {
        snprintf(pa, sizeof pa, "%s/cases/%s/case.json", a, names[i]);
        snprintf(pb, sizeof pb, "%s/cases/%s/case.json", c, names[i]);
        expect_same_numbers(pa, pb);
    }
}
