/* test_cli.c: the squeal binary -- help, JSON output, --out files, and bad configs / bad --set:
 * one error line naming file:line:col or the key path, exit 1, no output written. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bridge/br.h"
#include "helpers.h"

static char out[1 << 20], err[1 << 16];

/* A valid drum-shoe config with one line replaced (or appended) by the test. */
static const char *base =
    "model: drum_shoe\n"
    "shoe:\n"
    "  inertia_kgm2: [2.00e-4, 3.13e-4]\n"
    "  torsion_stiffness_Nm_per_rad: [2.5e4, 5.5e4]\n"
    "  torsion_damping_Nms_per_rad: [0.24, 0.39]\n"
    "  axis_angle_deg: 45\n"
    "contact:\n"
    "  stiffness_N_per_m: 2.0e8\n"
    "  normal_force_N: 500\n"
    "  sliding_velocity_m_per_s: 1.0\n"
    "  pressure_centre_m: 0.010\n"
    "  friction_coefficient: 0.5\n"
    "sweep:\n"
    "  friction_coefficient: {from: 0.0, to: 0.5, step: 0.05}\n"
    "transient:\n"
    "  enabled: false\n";

/* base with the line starting with `from` replaced by `to` ("" deletes it). */
static char *variant(const char *from, const char *to)
{
    static char buf[4096];
    const char *p = strstr(base, from);
    const char *eol;
    cr_assert_not_null(p, "no line '%s' in the base config", from);
    eol = strchr(p, '\n') + 1;
    snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - base), base, to, eol);
    return buf;
}

struct bad_case {
    const char *from, *to;  /* edit of the base config */
    const char *set;        /* --set argument, or NULL */
    const char *expect;     /* the error line must contain this */
};

static const struct bad_case cases[] = {
    {"  axis_angle_deg", "  axis_angle_deg: [45\n", NULL, "c.yaml:7:8: YAML syntax error: did not find expected ',' or ']' while parsing a flow sequence (started at 6:19)"},
    {"  axis_angle_deg", "  axis_angle_deg: 45\n  axis_angle_deg: 40\n", NULL,
     "c.yaml:7:3: shoe.axis_angle_deg: duplicate key (first given at 6:3)"},
    {"  axis_angle_deg", "  axis_angel_deg: 45\n", NULL, "c.yaml:6:3: shoe.axis_angel_deg: unknown key"},
    {"  inertia_kgm2", "  inertia_kgm2: [2.00e-4, -3.13e-4]\n", NULL,
     "c.yaml:3:27: shoe.inertia_kgm2[1] = -3.13e-4, expected > 0"},
    {"  inertia_kgm2", "  inertia_kgm2: [2.00e-4]\n", NULL,
     "c.yaml:3:17: shoe.inertia_kgm2 = 1 values, expected a list of 2 numbers"},
    {"  normal_force_N", "  normal_force_N: .nan\n", NULL,
     "c.yaml:9:19: contact.normal_force_N = .nan, expected a number >= 0"},
    {"  normal_force_N", "  normal_force_N: five hundred\n", NULL,
     "c.yaml:9:19: contact.normal_force_N = five hundred, expected a number >= 0"},
    {"  stiffness_N_per_m", "", NULL, "contact.stiffness_N_per_m: missing required key"},
    {"  friction_coefficient: 0.5", "  friction_coefficient: 2.5\n", NULL,
     "c.yaml:12:25: contact.friction_coefficient = 2.5, expected in [0, 2]"},
    {"  axis_angle_deg", "  axis_angle_deg: 180\n", NULL,
     "c.yaml:6:19: shoe.axis_angle_deg = 180, expected in (0, 180)"},
    {"model", "model: drum_brake\n", NULL, "c.yaml:1:8: model = drum_brake, expected drum_shoe or pad_on_belt"},
    {"  friction_coefficient: {", "  friction_coefficient: {from: 0.4, to: 0.1, step: 0.05}\n", NULL,
     "sweep.friction_coefficient.to = 0.1, expected >= sweep.friction_coefficient.from"},
    {"transient:", "transient:\n  psd_segment: 1000\n", NULL,
     "transient.psd_segment = 1000, expected a power of two"},
    {"model", "model: drum_shoe\n", "shoe.inertia=[1,2]",
     "--set: shoe.inertia: unknown key path (no key shoe.inertia in the drum_shoe schema)"},
    {"model", "model: drum_shoe\n", "contact.lever_factor=-2",
     "--set contact.lever_factor: contact.lever_factor = -2, expected in (0, 100]"},
    {"model", "model: drum_shoe\n", "shoe.inertia_kgm2=[2e-4,",
     "--set shoe.inertia_kgm2: YAML syntax error"},
    {"model", "model: drum_shoe\n", "contact.friction_coefficient",
     "--set: contact.friction_coefficient, expected key.path=VALUE"},
};

Test(cli, bad_configs_and_overrides_give_one_error_line_and_exit_1)
{
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char dbuf[1024];
    const char *dir = th_tmpdir("bad", dbuf);
        char args[4096], outdir[1200];
        int rc;
        th_write(dir, "c.yaml", variant(cases[i].from, cases[i].to));
        snprintf(outdir, sizeof outdir, "%s/out", dir);
        snprintf(args, sizeof args, "minimal '%s/c.yaml' --out '%s'%s%s%s", dir, outdir,
                 cases[i].set ? " --set '" : "", cases[i].set ? cases[i].set : "",
                 cases[i].set ? "'" : "");
        rc = th_run(args, out, sizeof out, err, sizeof err);
        cr_expect_eq(rc, 1, "case %zu: exit %d, stderr: %s", i, rc, err);
        cr_expect_eq(th_lines(err), 1, "case %zu: stderr has %d lines:\n%s", i, th_lines(err), err);
        cr_expect(strncmp(err, "squeal: error: ", 15) == 0, "case %zu: %s", i, err);
        cr_expect(strstr(err, cases[i].expect) != NULL, "case %zu:\n  got      %s  expected %s", i,
                  err, cases[i].expect);
        cr_expect_str_eq(out, "", "case %zu: stdout not empty", i);
        cr_expect(!th_exists(outdir), "case %zu: output directory written on bad input", i);
    }
}

Test(cli, missing_config_is_an_io_error)
{
    int rc = th_run("minimal /nonexistent/c.yaml", out, sizeof out, err, sizeof err);
    cr_expect_eq(rc, 3);
    cr_expect(strstr(err, "/nonexistent/c.yaml: cannot open") != NULL, "%s", err);
}

Test(cli, usage_errors_exit_1)
{
    cr_expect_eq(th_run("minimal", out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "missing CONFIG") != NULL);
    cr_expect_eq(th_run("minimal x.yaml --frobnicate", out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "unknown option --frobnicate") != NULL);
    cr_expect_eq(th_run("nosuchcommand", out, sizeof out, err, sizeof err), 1);
}

Test(cli, help_lists_commands_and_options)
{
    cr_expect_eq(th_run("--help", out, sizeof out, err, sizeof err), 0);
    cr_expect(strstr(out, "minimal") != NULL);
    cr_expect_eq(th_run("minimal --help", out, sizeof out, err, sizeof err), 0);
    cr_expect(strstr(out, "--set key.path=VALUE") != NULL && strstr(out, "--json") != NULL &&
              strstr(out, "--out DIR") != NULL);
}

Test(cli, json_and_out_files_for_the_seed_config, .timeout = 120)
{
    char dbuf[1024];
    const char *dir = th_tmpdir("seed", dbuf);
    char args[2048], path[1300];
    const char *files[] = {"minimal.json", "minimal_sweep.csv", "minimal_transient.csv",
                           "minimal_psd.csv", "minimal_locus.png", "minimal_time.png",
                           "minimal_psd.png"};
    size_t i;
    char *js;
    snprintf(args, sizeof args, "minimal vehicle_configs/drum_shoe_2dof.yaml --json --quiet --out '%s/o'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.minimal/1\"") != NULL);
    cr_expect(strstr(out, "\"static_modes_hz\": [") != NULL);
    cr_expect(strstr(out, "\"critical_mu\": 0.445") != NULL, "critical mu not 0.445x");
    cr_expect(strstr(out, "\"limit_cycle_rad\": 0.9") != NULL);
    cr_expect(strstr(out, "\"psd_peaks_hz\": [") != NULL);
    cr_expect(strstr(out, "\"lever_factor\": 2") != NULL, "config echo missing");
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/o/%s", dir, files[i]);
        cr_expect(th_exists(path), "missing %s", files[i]);
    }
    snprintf(path, sizeof path, "%s/o/minimal.json", dir);
    js = th_read(path);
    cr_expect(js && strcmp(js, out) == 0, "minimal.json differs from --json output");
    free(js);
}

Test(cli, pad_on_belt_selected_by_model_key)
{
    cr_assert_eq(th_run("minimal vehicle_configs/pad_on_belt_2dof.yaml --json --quiet "
                        "--set transient.enabled=false", out, sizeof out, err, sizeof err), 0,
                 "%s", err);
    cr_expect(strstr(out, "\"model\": \"pad_on_belt\"") != NULL);
    cr_expect(strstr(out, "\"critical_mu\": 0.2886") != NULL);
}

Test(cli, vehicle_json_has_the_documented_fields, .timeout = 120)
{
    char dbuf[1024], args[2048], path[1300];
    const char *dir = th_tmpdir("veh", dbuf);
    const char *files[] = {"vehicle.json", "vehicle_cases.csv", "vehicle_wheel_loads.csv",
                           "vehicle_transient.csv", "vehicle_ltr_roll.png", "vehicle_transient.png"};
    size_t i;
    snprintf(args, sizeof args, "vehicle vehicle_configs/compact_ehps.yaml --json --quiet --out '%s/o'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.vehicle/1\"") != NULL);
    cr_expect(strstr(out, "\"cases\": [") != NULL);
    cr_expect(strstr(out, "\"name\": \"right_480\"") != NULL);
    cr_expect(strstr(out, "\"ltr_roll\": ") != NULL && strstr(out, "\"roll_angle_deg\": ") != NULL &&
              strstr(out, "\"lateral_acceleration_mps2\": ") != NULL);
    cr_expect(strstr(out, "\"rear_right\": {") != NULL && strstr(out, "\"Mz_Nm\": ") != NULL);
    cr_expect(strstr(out, "\"source\": \"measured\"") != NULL && strstr(out, "\"source\": \"model\"") != NULL);
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/o/%s", dir, files[i]);
        cr_expect(th_exists(path), "missing %s", files[i]);
    }
    cr_expect_eq(th_run("vehicle vehicle_configs/compact_ehps.yaml --case right_090 --json", out,
                        sizeof out, err, sizeof err), 0);
    {
        char *cfgpart = strstr(out, "\"config\": {");
        cr_assert_not_null(cfgpart);
        *cfgpart = '\0'; /* the results, before the config echo */
        cr_expect(strstr(out, "right_090") != NULL && strstr(out, "\"name\": \"straight\"") == NULL);
    }
    cr_expect_eq(th_run("vehicle vehicle_configs/compact_ehps.yaml --case left_999", out,
                        sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "--case = left_999, expected the name of a load case") != NULL, "%s", err);
    cr_expect_eq(th_run("vehicle vehicle_configs/compact_ehps.yaml --set vehicle.track_rear_m=0",
                        out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "vehicle.track_rear_m = 0, expected in (0, 5]") != NULL, "%s", err);
}

Test(cli, modes_json_files_and_bad_studies, .timeout = 120)
{
    char dbuf[1024], args[2048], path[1300];
    const char *dir = th_tmpdir("modes", dbuf);
    snprintf(args, sizeof args, "modes vehicle_configs/benchmarks/disc_modes.yaml --json --quiet --out '%s/o'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.modes/1\"") != NULL);
    cr_expect(strstr(out, "\"dof\": 1728") != NULL);
    cr_expect(strstr(out, "\"freq_hz\": 1525.7") != NULL, "first disc mode");
    cr_expect(strstr(out, "\"residual\": ") != NULL);
    snprintf(path, sizeof path, "%s/o/modes.vtu", dir);
    cr_expect(th_exists(path));
    snprintf(path, sizeof path, "%s/o/modes.csv", dir);
    cr_expect(th_exists(path));
    /* a node set the mesh does not have, a missing mesh, an unknown key */
    cr_expect_eq(th_run("modes vehicle_configs/benchmarks/disc_modes.yaml --set boundary.0.nset=NHUB", out,
                        sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "--set boundary.0.nset: boundary[0].nset = NHUB, expected a node set of the mesh") != NULL, "%s", err);
    cr_expect_eq(th_run("modes vehicle_configs/benchmarks/disc_modes.yaml --set mesh.inp=nope.inp", out,
                        sizeof out, err, sizeof err), 3);
    cr_expect(strstr(err, "nope.inp: cannot open") != NULL, "%s", err);
    cr_expect_eq(th_run("modes vehicle_configs/benchmarks/disc_modes.yaml --set modes.cout=5", out,
                        sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "unknown key path (no key modes.cout") != NULL, "%s", err);
}

Test(cli, condense_writes_the_versioned_file, .timeout = 120)
{
    char dbuf[1024], args[2048], path[1300];
    const char *dir = th_tmpdir("cond", dbuf);
    char *txt;
    snprintf(args, sizeof args, "condense vehicle_configs/benchmarks/link_condense.yaml --quiet --out '%s'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    snprintf(path, sizeof path, "%s/link_tip.condensed", dir);
    txt = th_read(path);
    cr_assert_not_null(txt);
    cr_expect(strncmp(txt, "# condensed", 11) == 0 && strstr(txt, "format squeal.condensed/1\n") != NULL);
    cr_expect(strstr(txt, "node TIP 1 ") != NULL && strstr(txt, "matrix 6\n") != NULL);
    free(txt);
    cr_expect_eq(th_run("condense vehicle_configs/benchmarks/link_condense.yaml --set condense.couplings=ROOT --out build/san/tmp/cond_root",
                        out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "condense.couplings = ROOT, expected the CONSTRAINT NAME of a *COUPLING") != NULL, "%s", err);
}

/* Issue 17: a condensation without supports wrote a near-zero, indefinite 6 x 6 stiffness (its
 * diagonal -2.6e-4 against 5e8 N/m held) and exit 0; without --out it wrote into the current
 * directory; an extra argument was ignored. */
Test(cli, condense_refuses_a_free_part_unless_told_and_needs_out, .timeout = 120)
{
    char dbuf[1024], args[4096], text[8192], cwd[2048], cpath[1200];
    const char *dir = th_tmpdir("cond_free", dbuf);
    cr_assert_not_null(getcwd(cwd, sizeof cwd));
    /* the clamped link of link_condense.yaml without its clamp */
    snprintf(text, sizeof text, "mesh:\n  inp: %s/data/meshes/link_c3d20.inp\ncondense:\n  couplings: TIP\n", cwd);
    snprintf(cpath, sizeof cpath, "%s", th_write(dir, "free.yaml", text));
    snprintf(args, sizeof args, "condense '%s' --quiet --out '%s/o'", cpath, dir);
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 1, "%s", err);
    cr_expect(strstr(err, "condense.free_free = false, expected true for a free part, or supports in `boundary` "
                          "or the mesh: the part has no supports") != NULL, "%s", err);
    strcat(args, " --set condense.free_free=true");
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 1, "%s", err);
    cr_expect(strstr(err, "a free part condensed onto one node has no stiffness left") != NULL, "%s", err);
    cr_expect(!th_exists(strcat(strcpy(args, dir), "/o/condensed.txt")), "a file was written");
    cr_expect_eq(th_run("condense vehicle_configs/benchmarks/link_condense.yaml --set condense.free_free=true --quiet "
                        "--out build/san/tmp/cond_free_held", out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "condense.free_free = true, expected false (the part is supported): the part is held: "
                          "0 of its six rigid-body motions cost no energy") != NULL, "%s", err);
    cr_expect_eq(th_run("condense vehicle_configs/benchmarks/link_condense.yaml --quiet", out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "--out DIR is required") != NULL, "%s", err);
    cr_expect_eq(th_run("condense vehicle_configs/benchmarks/link_condense.yaml extra.yaml --out x", out, sizeof out, err,
                        sizeof err), 1);
    cr_expect(strstr(err, "squeal condense: unexpected argument extra.yaml") != NULL, "%s", err);
    cr_expect_eq(th_run("compare a.yaml b c d", out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "squeal compare: unexpected argument d") != NULL, "%s", err);
}

/* Issue 17: a directory as the config was "YAML syntax error: input error", exit 1; as the mesh,
 * "no *NODE data", exit 1. Both are I/O errors (exit 3) that say what the path is. */
Test(cli, a_directory_for_a_file_is_an_io_error)
{
    cr_expect_eq(th_run("minimal vehicle_configs", out, sizeof out, err, sizeof err), 3);
    cr_expect(strstr(err, "squeal: error: vehicle_configs: cannot open: it is a directory") != NULL, "%s", err);
    cr_expect_eq(th_run("modes vehicle_configs/benchmarks/disc_modes.yaml --set mesh.inp=.", out, sizeof out, err,
                        sizeof err), 3);
    cr_expect(strstr(err, "cannot open: it is a directory") != NULL, "%s", err);
}

/* Issue 17: `squeal cea` computed everything before finding that --out could not be written.
 * An --out under a file (or a file itself) is now an I/O error before any work: no progress
 * line, exit 3. */
Test(cli, an_unwritable_out_is_an_error_before_any_work)
{
    char dbuf[1024], args[2048];
    const char *dir = th_tmpdir("outfile", dbuf);
    const char *file = th_write(dir, "plain.txt", "not a directory\n");
    char fpath[1200];
    snprintf(fpath, sizeof fpath, "%s", file);
    snprintf(args, sizeof args, "cea vehicle_configs/benchmarks/disc_pad.yaml --out '%s/sub/dir'", fpath);
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 3);
    cr_expect(strstr(err, "plain.txt: cannot write") != NULL && strstr(err, "plain.txt is not a directory") != NULL,
              "%s", err);
    cr_expect(strstr(err, "contact") == NULL, "work started: %s", err);
    snprintf(args, sizeof args, "minimal vehicle_configs/drum_shoe_2dof.yaml --out '%s'", fpath);
    cr_expect_eq(th_run(args, out, sizeof out, err, sizeof err), 3);
    cr_expect(strstr(err, "is not a directory") != NULL, "%s", err);
}

/* Issue 17: SIGKILL while plotting left NAME.png.tmp.PID.{gp,log,png} beside the outputs, and a
 * failed or killed command left --out half old, half new. The script now goes to gnuplot's stdin
 * and the picture comes back on its stdout, and a command writes its set into a stage put in
 * place only on success (core/outset.c): killed while a (stand-in) gnuplot runs, the run leaves
 * --out as it was (the old minimal.json, nothing of gnuplot's), its stage hidden in --out; the
 * next command on --out removes that stage and writes the whole new set. */
static int count_entries(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    struct dirent *de;
    int n = 0;
    if (!d) return -1;
    while ((de = readdir(d)))
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, "..") && (!part || strstr(de->d_name, part))) n++;
    closedir(d);
    return n;
}

/* dir/name into buf */
static const char *path_of(const char *dir, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}

Test(cli, a_run_killed_while_plotting_leaves_its_out_as_it_was, .timeout = 240)
{
    char dbuf[1024], fake[1300], marker[1300], outdir[1300], path[4096], args[2048];
    const char *dir = th_tmpdir("killplot", dbuf);
    const char *bin = getenv("SQUEAL_BIN") ? getenv("SQUEAL_BIN") : "build/squeal";
    char *old;
    pid_t pid;
    int waited = 0, status;
    snprintf(marker, sizeof marker, "%s/gnuplot_started", dir);
    snprintf(outdir, sizeof outdir, "%s/out", dir);
    mkdir(outdir, 0777);
    cr_assert_not_null(th_write(outdir, "minimal.json", "old\n"));
    snprintf(fake, sizeof fake, "%s/bin", dir);
    mkdir(fake, 0777);
    snprintf(path, sizeof path, "#!/bin/sh\ntouch '%s'\nexec sleep 60\n", marker);
    snprintf(fake + strlen(fake), sizeof fake - strlen(fake), "/gnuplot");
    cr_assert_not_null(th_write(dbuf, "bin/gnuplot", path));
    cr_assert_eq(chmod(fake, 0755), 0);
    fake[strlen(fake) - strlen("/gnuplot")] = '\0';
    pid = fork();
    cr_assert(pid >= 0);
    if (pid == 0) { /* the run, in its own process group with the stand-in first on PATH */
        char p2[8192];
        setpgid(0, 0);
        snprintf(p2, sizeof p2, "%s:%s", fake, getenv("PATH") ? getenv("PATH") : "/usr/bin:/bin");
        setenv("PATH", p2, 1);
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        execl(bin, bin, "minimal", "vehicle_configs/drum_shoe_2dof.yaml", "--out", outdir, "--quiet", (char *)NULL);
        _exit(127);
    }
    setpgid(pid, pid);
    while (!th_exists(marker) && waited < 1000) { /* up to 100 s for the first plot */
        const struct timespec tenth = {0, 100000000};
        nanosleep(&tenth, NULL);
        waited++;
    }
    cr_expect(th_exists(marker), "the stand-in gnuplot never started");
    kill(-pid, SIGKILL);
    waitpid(pid, &status, 0);
    old = th_read(path_of(outdir, "minimal.json", path, sizeof path));
    cr_expect(old && !strcmp(old, "old\n"), "the killed run replaced minimal.json: %.40s", old ? old : "(none)");
    free(old);
    cr_expect_eq(count_entries(outdir, NULL), 2, "--out holds the old file and the stage only");
    cr_expect_eq(count_entries(outdir, ".squeal-stage."), 1, "no stage left to clean");
    cr_expect_eq(count_entries(outdir, ".tmp"), 0);
    snprintf(args, sizeof args, "minimal vehicle_configs/drum_shoe_2dof.yaml --out '%s' --quiet", outdir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect_eq(count_entries(outdir, ".squeal-stage."), 0, "the dead run's stage was kept");
    cr_expect_eq(count_entries(outdir, ".tmp"), 0);
    cr_expect(th_exists(path_of(outdir, "minimal_locus.png", path, sizeof path)));
    old = th_read(path_of(outdir, "minimal.json", path, sizeof path));
    cr_expect(old && strstr(old, "squeal.minimal/1"), "minimal.json not replaced");
    free(old);
}

/* A command that fails late leaves --out as it was: minimal.json and the CSVs are made, then the
 * first plot fails (a stand-in gnuplot that exits 1). Into a new directory, the directory never
 * appears; into one that exists, its old file stays, no new file and no stage is left. */
Test(cli, a_command_failing_late_leaves_out_as_it_was, .timeout = 240)
{
    char dbuf[1024], args[2048], outdir[1300], path[4096], fake[1300];
    const char *dir = th_tmpdir("failset", dbuf);
    char *old;
    snprintf(fake, sizeof fake, "%s/bin", dir);
    mkdir(fake, 0777);
    cr_assert_not_null(th_write(fake, "gnuplot", "#!/bin/sh\necho 'stand-in: no plots' >&2\nexit 1\n"));
    cr_assert_eq(chmod(path_of(fake, "gnuplot", path, sizeof path), 0755), 0);
    snprintf(path, sizeof path, "%s:%s", fake, getenv("PATH") ? getenv("PATH") : "/usr/bin:/bin");
    setenv("PATH", path, 1);
    snprintf(outdir, sizeof outdir, "%s/new", dir);
    snprintf(args, sizeof args, "minimal vehicle_configs/drum_shoe_2dof.yaml --out '%s'", outdir);
    cr_expect_neq(th_run(args, out, sizeof out, err, sizeof err), 0, "the plot did not fail");
    cr_expect(strstr(err, "gnuplot") != NULL, "%s", err);
    cr_expect(!th_exists(outdir), "a failed command made its --out");
    cr_expect_eq(count_entries(dir, NULL), 1, "left in %s (the stand-in's bin/ only)", dir);
    mkdir(outdir, 0777);
    cr_assert_not_null(th_write(outdir, "minimal.json", "old\n"));
    cr_expect_neq(th_run(args, out, sizeof out, err, sizeof err), 0);
    cr_expect_eq(count_entries(outdir, NULL), 1, "new files or a stage left in --out");
    old = th_read(path_of(outdir, "minimal.json", path, sizeof path));
    cr_expect(old && !strcmp(old, "old\n"), "the failed run replaced minimal.json");
    free(old);
}

Test(cli, mbd_and_kc_json_formats, .timeout = 120)
{
    char dbuf[1024], args[2048], path[1300];
    const char *dir = th_tmpdir("mbd", dbuf);
    snprintf(args, sizeof args, "mbd vehicle_configs/compact_ehps.yaml --case right_480_measured --json --quiet --out '%s'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.mbd/1\"") != NULL);
    cr_expect(strstr(out, "\"name\": \"strut_knuckle\"") != NULL && strstr(out, "\"elastic_displacement_mm\"") != NULL);
    cr_expect(strstr(out, "\"loads_source\": \"measured\"") != NULL);
    snprintf(path, sizeof path, "%s/mbd_table2.csv", dir);
    cr_expect(th_exists(path), "Table 2 CSV");
    { /* the suspension seen from each knuckle, read back by the strict reader */
        br_suspension *cs = NULL;
        int n = 0;
        sq_error e;
        sq_error_clear(&e);
        snprintf(path, sizeof path, "%s/mbd.suspension", dir);
        cr_expect_eq(br_suspension_read(path, &cs, &n, &e), SQ_OK, "%s", e.what);
        cr_expect(n == 1 && !strcmp(cs[0].name, "right_480_measured") && cs[0].have[0] && cs[0].have[1] &&
                  cs[0].side[0].flexible && cs[0].steering_wheel_angle_deg == -480);
        br_suspension_free(&cs);
    }
    snprintf(args, sizeof args, "kc vehicle_configs/compact_ehps.yaml --json --quiet --out '%s/kc'", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.kc/1\"") != NULL);
    cr_expect(strstr(out, "\"roll_stiffness_Nm_per_deg\": ") != NULL && strstr(out, "\"vertical_rate_N_per_mm\": {") != NULL &&
              strstr(out, "\"steering_ratio\": {") != NULL && strstr(out, "\"wheel_centre_compliance_mm_per_kN\": {") != NULL &&
              strstr(out, "\"wheel_centre_flexible\": {\n    \"knuckle\": \"beam_frame\"") != NULL);
    snprintf(path, sizeof path, "%s/kc/kc_travel.png", dir);
    cr_expect(th_exists(path));
    cr_expect_eq(th_run("kc vehicle_configs/compact_ehps.yaml --set suspension.hardpoints.strut_top_m=[-0.03,0.57]",
                        out, sizeof out, err, sizeof err), 1);
    cr_expect(strstr(err, "suspension.hardpoints.strut_top_m = 2 values, expected a list of 3 numbers") != NULL, "%s", err);
}

Test(cli, cea_json_format, .timeout = 120)
{
    char dbuf[1024], args[2048], path[1300];
    const char *dir = th_tmpdir("cea", dbuf);
    snprintf(args, sizeof args, "cea vehicle_configs/benchmarks/disc_pad.yaml --json --quiet --out '%s' --set cea.mu=[0.4]", dir);
    cr_assert_eq(th_run(args, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "\"format\": \"squeal.cea/1\"") != NULL && strstr(out, "\"dof\": ") != NULL);
    cr_expect(strstr(out, "\"sq_Pa\": ") != NULL && strstr(out, "\"contact_ratio\": ") != NULL &&
              strstr(out, "\"normal_force_N\": ") != NULL && strstr(out, "\"mean_pressure_Pa\": ") != NULL);
    cr_expect(strstr(out, "\"cea\": [") != NULL && strstr(out, "\"unstable\": ") != NULL);
    snprintf(path, sizeof path, "%s/pad_pressure.csv", dir);
    cr_expect(th_exists(path));
}
