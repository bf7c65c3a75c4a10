/* test_sweep.c: a sweep's case started from its basis case (pipeline.reuse: the static step from
 * the basis' contact state, the real modes by subspace iteration from its modes) against the same
 * case solved from scratch, on the default brake corner (coarse mesh; the band to 10 kHz for the
 * check's time). */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "fe/fe.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include "pipeline/pl_impl.h"

static void load(fe_cea_study *s, const char *pressure)
{
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.3, 0.45]", "cea.modes=120",
                          "cea.f_max_hz=10000", "output.vtu_modes=0", pressure};
    sq_error e;
    char msg[512];
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
}

static void run(fe_cea_study *s, fe_cea_run *r)
{
    sq_error e;
    char msg[512];
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_run(s, r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
}

/* The accuracy rule of a reused case (vehicle_configs/README.md, pipeline.reuse): the basis is the
 * corner at 1.0 MPa, the case the corner at 1.6 MPa (more of each pad closes, the interface's
 * stiffness moves with the pressure). From the basis the case's static state equals the one from
 * scratch to the contact solver's tolerance (Sq, normal force to 1e-6), its real modes are
 * accepted by the subspace iteration (cea.ritz_tol), and every unstable mode of the solve
 * from scratch is there: frequency within 0.1 %, real part within 1 % or 1 1/s (the issue's
 * rule); the unstable sets have the same size at every mu, the strongest mode's sensitivity to mu
 * agrees to 1 %, and the warm static step takes fewer iterations. */
Test(sweep, a_case_from_its_basis_gives_the_unstable_modes_of_its_solve_from_scratch, .timeout = 1500)
{
    fe_cea_study sa, sb;
    fe_cea_run ra, rb0, rb1;
    int i, k, p, matched = 0;
    double wf = 0, wr = 0;
    load(&sa, "brake.pressure_MPa=1.0");
    run(&sa, &ra);
    cr_assert(ra.modes.nguard > 0, "the basis keeps the converged modes above the band as guards");
    load(&sb, "brake.pressure_MPa=1.6");
    sb.ritz_tol = 1e-3; /* the subspace iteration (cea.ritz_tol, 0 by default) at the rule's tolerance */
    run(&sb, &rb0);
    cr_assert_eq(rb0.modes_method, 0);
    sb.start = &ra.contact;
    sb.start_modes = &ra.modes;
    run(&sb, &rb1);
    cr_assert_eq(rb1.modes_method, 1, "the subspace iteration was refused: worst residual %g after %d steps",
                 rb1.ritz_residual, rb1.ritz_steps);
    cr_expect(rb1.contact_started);
    cr_expect(rb1.ritz_residual <= sb.ritz_tol, "worst residual %g above cea.ritz_tol %g", rb1.ritz_residual, sb.ritz_tol);
    cr_expect_eq(rb1.modes.n, rb0.modes.n, "%d modes in the band from the basis, %d from scratch", rb1.modes.n, rb0.modes.n);
    /* no more than from scratch (measured 29 vs 31 with 8 Anderson steps, 26 vs 26 with 16: the
     * basis' state spares nothing here once the scratch solve converges as fast) */
    cr_expect(rb1.contact.iterations <= rb0.contact.iterations, "static iterations from the basis %d, from scratch %d",
              rb1.contact.iterations, rb0.contact.iterations);
    for (p = 0; p < rb0.npads; p++) {
        cr_expect(fabs(rb1.pad_stats[p].sq - rb0.pad_stats[p].sq) <= 1e-6 * rb0.pad_stats[p].sq, "pad %d Sq %.9g vs %.9g", p,
                  rb1.pad_stats[p].sq, rb0.pad_stats[p].sq);
        cr_expect(fabs(rb1.pad_stats[p].normal_force - rb0.pad_stats[p].normal_force) <= 1e-6 * rb0.pad_stats[p].normal_force);
    }
    for (i = 0; i < rb0.nmu; i++) {
        int n0 = 0, n1 = 0;
        for (k = 0; k < rb1.ncmodes[i]; k++) n1 += rb1.cmodes[i][k].unstable && rb1.cmodes[i][k].freq_hz > 0;
        for (k = 0; k < rb0.ncmodes[i]; k++) {
            const fe_cea_mode *m0 = &rb0.cmodes[i][k];
            const fe_cea_mode *best = NULL;
            int j;
            double df, dr;
            if (!m0->unstable || m0->freq_hz <= 0) continue;
            n0++;
            for (j = 0; j < rb1.ncmodes[i]; j++)
                if (rb1.cmodes[i][j].freq_hz > 0 &&
                    (!best || fabs(rb1.cmodes[i][j].freq_hz - m0->freq_hz) < fabs(best->freq_hz - m0->freq_hz)))
                    best = &rb1.cmodes[i][j];
            cr_assert(best);
            df = fabs(best->freq_hz - m0->freq_hz) / m0->freq_hz;
            dr = fabs(best->real_per_s - m0->real_per_s);
            cr_expect(df <= 1e-3, "mu %g: %.2f Hz from the basis, %.2f Hz from scratch", sb.mu[i], best->freq_hz, m0->freq_hz);
            cr_expect(dr <= 1 || dr <= 0.01 * fabs(m0->real_per_s), "mu %g, %.1f Hz: real part %.4g 1/s, from scratch %.4g",
                      sb.mu[i], m0->freq_hz, best->real_per_s, m0->real_per_s);
            wf = fmax(wf, df);
            wr = fmax(wr, dr);
            matched++;
        }
        cr_expect_eq(n1, n0, "mu %g: %d unstable modes from the basis, %d from scratch", sb.mu[i], n1, n0);
    }
    cr_expect(matched >= 2, "%d unstable modes to compare", matched);
    if (rb0.nsens[1] > 0 && rb1.nsens[1] > 0) { /* the strongest mode's d Re / d mu at mu 0.45 */
        const fe_cea_mode *m0 = &rb0.cmodes[1][rb0.sens[1][0].cmode];
        for (k = 0; k < rb1.nsens[1]; k++) {
            const fe_cea_mode *m1 = &rb1.cmodes[1][rb1.sens[1][k].cmode];
            if (fabs(m1->freq_hz - m0->freq_hz) > 1e-3 * m0->freq_hz) continue;
            cr_expect(fabs(rb1.sens[1][k].d_real[0] - rb0.sens[1][0].d_real[0]) <= 0.01 * fabs(rb0.sens[1][0].d_real[0]),
                      "%.1f Hz: d Re / d mu %.6g from the basis, %.6g from scratch", m0->freq_hz, rb1.sens[1][k].d_real[0],
                      rb0.sens[1][0].d_real[0]);
        }
    }
    cr_log_info("sweep on the coarse corner: %d unstable modes, worst frequency %.2g relative, worst real part %.3g 1/s; "
                "static iterations %d from the basis, %d from scratch; %d subspace steps, residual %.3g",
                matched, wf, wr, rb1.contact.iterations, rb0.contact.iterations, rb1.ritz_steps, rb1.ritz_residual);
    sb.start = NULL;
    sb.start_modes = NULL;
    fe_cea_run_free(&ra);
    fe_cea_run_free(&rb0);
    fe_cea_run_free(&rb1);
    fe_cea_study_free(&sa);
    fe_cea_study_free(&sb);
}

/* basis.bin (squeal.basis/1) reads back what was written, bit for bit; a file cut short, one of
 * another corner (other DOF count) or not a basis at all is an error naming the file. */
Test(sweep, the_basis_file_reads_back_and_a_broken_one_is_refused)
{
    fe_cea_run r;
    fe_dofmap map;
    fe_cea_bearing_lin bl;
    pl_basis b;
    sq_error e;
    char d[4096], path[4200], msg[1024];
    double u[12], om[3] = {1e4, 4e4, 9e6}, phi[3 * 5];
    unsigned char act[2] = {1, 0};
    FILE *f;
    long len;
    int i;
    memset(&r, 0, sizeof r);
    memset(&map, 0, sizeof map);
    memset(&bl, 0, sizeof bl);
    for (i = 0; i < 12; i++) u[i] = 1e-6 * (i + 1) / 3.0;
    for (i = 0; i < 15; i++) phi[i] = sin(i + 0.5);
    map.nfull = 12;
    r.dofs = &map;
    r.contact.u = u;
    r.contact.active = act;
    r.contact.np = 2;
    r.modes.n = 2;
    r.modes.nguard = 1;
    r.modes.nfree = 5;
    r.modes.omega2 = om;
    r.modes.phi = phi;
    bl.have = 1;
    bl.K6[7] = 3.25e8;
    cr_assert(th_tmpdir("basis", d));
    snprintf(path, sizeof path, "%s/basis.bin", d);
    sq_error_clear(&e);
    cr_assert_eq(pl_basis_write(path, "straight", &r, &bl, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(pl_basis_read(path, 12, &b, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect_str_eq(b.name, "straight");
    cr_expect_eq(b.contact.np, 2);
    cr_expect(!memcmp(b.contact.u, u, sizeof u) && !memcmp(b.contact.active, act, 2));
    cr_expect_eq(b.modes.n, 2);
    cr_expect_eq(b.modes.nguard, 1);
    cr_expect(!memcmp(b.modes.omega2, om, sizeof om) && !memcmp(b.modes.phi, phi, sizeof phi));
    cr_expect(fabs(b.modes.freq_hz[1] - 200 / (2 * 3.14159265358979)) < 1e-12);
    cr_expect(b.bearing.have && b.bearing.K6[7] == 3.25e8);
    pl_basis_free(&b);
    /* another corner */
    cr_expect_neq(pl_basis_read(path, 18, &b, &e), SQ_OK);
    cr_expect(strstr(e.file, "basis.bin") && strstr(e.what, "not of this corner"), "%s", sq_error_format(&e, msg, sizeof msg));
    /* cut short */
    f = fopen(path, "rb+");
    cr_assert(f);
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fclose(f);
    cr_assert_eq(truncate(path, len - 8), 0);
    sq_error_clear(&e);
    cr_expect_neq(pl_basis_read(path, 12, &b, &e), SQ_OK);
    cr_expect(strstr(e.what, "not a complete squeal.basis/1 file"), "%s", sq_error_format(&e, msg, sizeof msg));
    /* not a basis */
    th_write(d, "basis.bin", "format squeal.case/1\n");
    sq_error_clear(&e);
    cr_expect_neq(pl_basis_read(path, 12, &b, &e), SQ_OK);
    cr_expect(strstr(e.what, "header"), "%s", sq_error_format(&e, msg, sizeof msg));
}
