/* test_outputs.c: the CEA's output files read back by independent readers -- a measured
 * operating deflection shape matched to the modes of modes_shapes.bin (the MAC), the pressure VTU
 * parsed as text (CPRESS, the traction, each pad node's area and pad: the pads' mean pressure and
 * Sq from the file alone), the complex modes' magnitude and phase, and open_in_paraview.py run
 * against a stand-in of paraview.simple. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "fe/fe_study.h"
#include "pipeline/pl.h"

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
        static const char stand_in[] =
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
        char pvdir[1200], cmd[4096], *log;
        snprintf(pvdir, sizeof pvdir, "%s/stand_in/paraview", dir);
        snprintf(cmd, sizeof cmd, "mkdir -p %s && : > %s/__init__.py", pvdir, pvdir);
        cr_assert_eq(system(cmd), 0);
        th_write(pvdir, "simple.py", stand_in);
        snprintf(cmd, sizeof cmd, "cd %s && PV_LOG=$PWD/pv.log PYTHONPATH=$PWD/stand_in python3 open_in_paraview.py", dir);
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

