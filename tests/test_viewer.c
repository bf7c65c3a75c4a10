/* test_viewer.c: the report's 3-D viewer (issue 18, item 1). The skin it draws is each part's
 * closed, outward surface (its volume by the divergence theorem equals the part's, closed forms
 * of the structured meshes); viewer_data.js, decoded by an independent base64 reader, holds the
 * mesh's nodes, the contact solution's pressures and every unstable mode (its shape the VTU's to
 * the MAC its 8-bit quantisation allows); and the report of a run, opened in headless
 * Chromium (Debian's chromium, skipped with a message where it cannot run), loads without a
 * JavaScript error, draws the model (a screenshot with many colours in the canvas) and draws
 * another picture when another mode is chosen. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "helpers.h"
#include "meshgen.h"
#include "fe/fe.h"
#include "fe/fe_study.h"
#include "pipeline/pl.h"

static const double pi = 3.14159265358979323846;

/* Per section of the skin: the enclosed volume (1/6) sum x0 . (x1 x x2), the area, and whether
 * every directed edge appears once and its reverse once (closed, consistently oriented). */
static void skin_part_check(const fe_mesh *m, const fe_skin *sk, int sec, double *vol, double *area, int *closed)
{
    fe_int t, a, ne = 0;
    fe_int (*edge)[2] = malloc(3 * (size_t)sk->nt * sizeof *edge);
    *vol = *area = 0;
    *closed = 1;
    cr_assert_not_null(edge);
    for (t = 0; t < sk->nt; t++) {
        const double *x0, *x1, *x2;
        double u[3], v[3], c[3];
        int k;
        if (sk->part[t] != sec) continue;
        x0 = m->x + 3 * sk->tri[3 * t];
        x1 = m->x + 3 * sk->tri[3 * t + 1];
        x2 = m->x + 3 * sk->tri[3 * t + 2];
        for (k = 0; k < 3; k++) u[k] = x1[k] - x0[k], v[k] = x2[k] - x0[k];
        c[0] = u[1] * v[2] - u[2] * v[1];
        c[1] = u[2] * v[0] - u[0] * v[2];
        c[2] = u[0] * v[1] - u[1] * v[0];
        *area += 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        *vol += (x0[0] * c[0] + x0[1] * c[1] + x0[2] * c[2]) / 6;
        for (k = 0; k < 3; k++) {
            edge[ne][0] = sk->tri[3 * t + k];
            edge[ne++][1] = sk->tri[3 * t + (k + 1) % 3];
        }
    }
    for (a = 0; a < ne && *closed; a++) { /* each edge's reverse exactly once, itself once */
        fe_int b, same = 0, rev = 0;
        for (b = 0; b < ne; b++) {
            same += edge[b][0] == edge[a][0] && edge[b][1] == edge[a][1];
            rev += edge[b][0] == edge[a][1] && edge[b][1] == edge[a][0];
        }
        if (same != 1 || rev != 1) *closed = 0;
    }
    free(edge);
}

static int section_of(const fe_mesh *m, const char *elset)
{
    int i;
    for (i = 0; i < m->nsec; i++)
        if (!strcmp(m->sec[i].elset, elset)) return i;
    return -1;
}

/* The disc-pad mesh (8-node hexahedra with flat faces): the disc's skin encloses the polygonal
 * annulus nt/2 sin(2 pi/nt) (ro^2 - ri^2) h, the lining and the backplate their sectors'
 * pt/2 sin(pa/pt) (pr1^2 - pr0^2) t; each part closed on its own (the lining and the backplate
 * share the nodes of their interface, each keeps that face). A brick of C3D10 tetrahedra: the
 * volume a b c and the area 2 (ab + bc + ca), 2 x 2 (nx ny + ny nz + nz nx) triangles. To 1e-12. */
Test(viewer, the_skin_of_each_part_is_closed_and_encloses_its_volume)
{
    mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 60, 0.010, 0.005, 2, 24, 2, 2, 4, 1, 1, NULL};
    mg_spec b = {"C3D10", {3, 2, 2}, 0, 0.3, 0.2, 0.1, 2e11, 0.3, 7850, 0.2};
    const char *parts[3] = {"EDISC", "ELINING", "EBACK"};
    double want[3];
    char dbuf[1024], path[1200], msg[512];
    const char *dir = th_tmpdir("viewer_skin", dbuf);
    fe_mesh *m = NULL;
    fe_skin sk;
    sq_error e;
    FILE *f;
    int p, closed;
    double vol, area;
    want[0] = d.nt / 2.0 * sin(2 * pi / d.nt) * (d.ro * d.ro - d.ri * d.ri) * d.h;
    want[1] = d.pt / 2.0 * sin(d.pa * pi / 180 / d.pt) * (d.pr1 * d.pr1 - d.pr0 * d.pr0) * d.tl;
    want[2] = want[1] / d.tl * d.tb;
    snprintf(path, sizeof path, "%s/dp.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write_disc_pad(f, &d) > 0);
    fclose(f);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_mesh_skin(m, &sk, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    /* disc: top and bottom nr nt quads, inner and outer nt nz; pad parts: 2 pr pt + 2 pt t + 2 pr t */
    cr_expect_eq(sk.nt, 2 * (2 * d.nr * d.nt + 2 * d.nt * d.nz) + 2 * 2 * (2 * d.pr * d.pt + 2 * d.pt * 1 + 2 * d.pr * 1));
    for (p = 0; p < 3; p++) {
        int sec = section_of(m, parts[p]);
        cr_assert(sec >= 0, "%s", parts[p]);
        skin_part_check(m, &sk, sec, &vol, &area, &closed);
        cr_expect(closed, "%s: the skin is not closed and consistently oriented", parts[p]);
        cr_expect(fabs(vol - want[p]) <= 1e-12 * want[p], "%s: volume %.15g, closed form %.15g", parts[p], vol, want[p]);
    }
    for (p = 1; p < sk.nt; p++) cr_expect(sk.part[p] >= sk.part[p - 1], "triangles not sorted by section");
    for (p = 1; p < sk.nn; p++) cr_expect(sk.node[p] > sk.node[p - 1], "skin nodes not ascending");
    fe_skin_free(&sk);
    fe_mesh_free(&m);

    snprintf(path, sizeof path, "%s/brick.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write(f, &b) > 0);
    fclose(f);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_mesh_skin(m, &sk, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect_eq(sk.nt, 4 * (b.n[0] * b.n[1] + b.n[1] * b.n[2] + b.n[2] * b.n[0]));
    skin_part_check(m, &sk, 0, &vol, &area, &closed);
    cr_expect(closed, "brick: the skin is not closed and consistently oriented");
    cr_expect(fabs(vol - b.a * b.b * b.c) <= 1e-12 * b.a * b.b * b.c, "brick volume %.15g", vol);
    cr_expect(fabs(area - 2 * (b.a * b.b + b.b * b.c + b.c * b.a)) <= 1e-12 * area, "brick area %.15g", area);
    fe_skin_free(&sk);
    fe_mesh_free(&m);
}

/* ---- an independent reader of viewer_data.js ------------------------------------------------ */
static unsigned char *b64_decode(const char *s, size_t *n)
{
    size_t len = strcspn(s, "\""), i, o = 0;
    unsigned char *out = malloc(len / 4 * 3 + 3);
    unsigned v = 0;
    int bits = 0;
    cr_assert_not_null(out);
    for (i = 0; i < len; i++) {
        const char c = s[i];
        int d = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26 : c >= '0' && c <= '9' ? c - '0' + 52 :
                c == '+' ? 62 : c == '/' ? 63 : -1;
        if (c == '=') break;
        cr_assert(d >= 0, "base64: byte %d at %zu", c, i);
        v = (v << 6) | (unsigned)d;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[o++] = (unsigned char)(v >> bits);
            v &= (1u << bits) - 1;
        }
    }
    *n = o;
    return out;
}

/* the number after "key": at or after p (the next occurrence), p moved past it */
static double num_after(const char **p, const char *key)
{
    char k[64];
    const char *at;
    snprintf(k, sizeof k, "\"%s\":", key);
    at = strstr(*p, k);
    cr_assert_not_null(at, "no %s", key);
    at += strlen(k);
    while (*at == ' ' || *at == '\n' || *at == '[') at++;
    *p = at;
    return strtod(at, NULL);
}

/* the n numbers of the array "key" after p */
static void nums_after(const char **p, const char *key, double *v, int n)
{
    char *end;
    int i;
    v[0] = num_after(p, key);
    end = (char *)*p;
    for (i = 0; i < n; i++) {
        v[i] = strtod(end, &end);
        while (*end == ',' || *end == ' ' || *end == '\n') end++;
    }
    *p = end;
}

/* The disc-pad benchmark's viewer_data.js against its run: every vertex is a mesh node (to float
 * precision, 1e-7 m) with the contact solution's pressure there (float, 1e-7 relative); the
 * triangles index their part's vertices; the modes are the unstable positive-frequency modes of
 * every mu (frequency and real part to 1e-9), each shape, dequantised, the VTU's complex shape of
 * that mode at those nodes to the MAC its 8 bits allow (a component's rounding <= 1/254 of its
 * part's largest: the bound below, 1e-4 to 1e-3 here). */
Test(viewer, the_viewer_data_holds_the_mesh_pressures_and_unstable_modes, .timeout = 180)
{
    const char *sets[] = {"cea.mu=[0.3, 0.5]", "cea.sensitivities=false", "output.vtu_modes=16"};
    char dir[1024], path[1200], msg[1024];
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char *js;
    const char *p, *data;
    unsigned char *bin;
    size_t nbin;
    double ctr[3], off[16], scale[16];
    double *press;
    int np, part, i, k, nmodes = 0, want = 0, checked = 0;
    struct { int nv, nt; double pos, cp, idx; fe_int *node; } pt[16];
    fe_int n;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/benchmarks/disc_pad.yaml", sets, 3, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    th_tmpdir("viewer_data", dir);
    cr_assert_eq(pl_cea_outputs(dir, &s, &r, "{}", &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    snprintf(path, sizeof path, "%s/viewer_data.js", dir);
    js = th_read(path);
    cr_assert_not_null(js);
    cr_assert_not_null(strstr(js, "window.squealViewerData = {"));
    cr_assert_not_null(strstr(js, "\"format\": \"squeal.viewer/1\""));
    data = strstr(js, "window.squealViewerData.data = \"");
    cr_assert_not_null(data);
    bin = b64_decode(data + strlen("window.squealViewerData.data = \""), &nbin);
    p = js;
    nums_after(&p, "centre_m", ctr, 3);
    press = calloc((size_t)s.base.mesh->nn, sizeof *press);
    cr_assert_not_null(press);
    for (i = 0; i < r.cs.np; i++) press[r.cs.pairs[i].slave] = r.contact.pressure[i];
    p = strstr(js, "\"parts\"");
    cr_assert_not_null(p);
    for (np = 0; np < 16; np++) { /* the parts, up to "modes" */
        const char *nx = strstr(p, "\"name\""), *mo = strstr(p, "\"modes\"");
        if (!nx || (mo && nx > mo)) break;
        p = nx;
        pt[np].nv = (int)num_after(&p, "nv");
        pt[np].nt = (int)num_after(&p, "nt");
        pt[np].pos = num_after(&p, "pos");
        pt[np].cp = num_after(&p, "cp");
        pt[np].idx = num_after(&p, "idx");
    }
    cr_assert_eq(np, 3, "the disc-pad mesh has three solid sections");
    for (part = 0; part < np; part++) { /* vertices are nodes, pressures the solution's */
        const float *x = (const float *)(const void *)(bin + (size_t)pt[part].pos), *cp = (const float *)(const void *)(bin + (size_t)pt[part].cp);
        const uint32_t *ix = (const uint32_t *)(const void *)(bin + (size_t)pt[part].idx);
        cr_assert((size_t)pt[part].idx + 12 * (size_t)pt[part].nt <= nbin);
        pt[part].node = malloc((size_t)pt[part].nv * sizeof *pt[part].node);
        cr_assert_not_null(pt[part].node);
        for (i = 0; i < pt[part].nv; i++) {
            fe_int best = -1;
            double bd = HUGE_VAL;
            for (n = 0; n < s.base.mesh->nn; n++) {
                const double *xn = s.base.mesh->x + 3 * n;
                double dd = fabs(xn[0] - ctr[0] - x[3 * i]) + fabs(xn[1] - ctr[1] - x[3 * i + 1]) + fabs(xn[2] - ctr[2] - x[3 * i + 2]);
                if (dd < bd) bd = dd, best = n;
            }
            cr_assert(bd < 1e-7, "part %d vertex %d is no node (%g m off)", part, i, bd);
            pt[part].node[i] = best;
            cr_expect(fabs(cp[i] - press[best]) <= 1e-7 * fmax(1, fabs(press[best])), "node %lld: pressure %g, solution %g",
                      (long long)s.base.mesh->nlabel[best], cp[i], press[best]);
        }
        for (i = 0; i < 3 * pt[part].nt; i++) cr_assert(ix[i] < (uint32_t)pt[part].nv, "triangle index %u", ix[i]);
    }
    for (i = 0; i < r.nmu; i++)
        for (k = 0; k < r.ncmodes[i]; k++) want += r.cmodes[i][k].unstable && r.cmodes[i][k].freq_hz > 0;
    cr_assert(want >= 4, "the benchmark has unstable modes (%d)", want);
    p = strstr(js, "\"modes\"");
    while ((p = strstr(p, "\"mu_index\"")) != NULL) { /* each mode against its VTU shape */
        int mi = (int)num_after(&p, "mu_index"), q, found = -1;
        double f = num_after(&p, "freq_hz"), re = num_after(&p, "real_per_s");
        double complex ab = 0;
        double aa = 0, bb = 0, mac;
        nums_after(&p, "off", off, np);
        nums_after(&p, "scale", scale, np);
        nmodes++;
        cr_assert(mi >= 0 && mi < r.nmu);
        for (q = 0; q < r.nshape[mi]; q++)
            if (fabs(r.shape_freq[mi][q] - f) <= 1e-9 * f) found = q;
        cr_assert(found >= 0, "mode %.6f Hz at mu %g: no VTU shape", f, s.mu[mi]);
        cr_expect(fabs(r.shape_real[mi][found] - re) <= 1e-9 * fmax(1, fabs(re)), "real part %g against %g", re,
                  r.shape_real[mi][found]);
        for (part = 0; part < np; part++) {
            const signed char *qv = (const signed char *)(bin + (size_t)off[part]);
            const double *ur = r.shape[mi] + (size_t)found * 2 * r.dofs->nfull, *ui = ur + r.dofs->nfull;
            cr_assert((size_t)off[part] + 6 * (size_t)pt[part].nv <= nbin);
            for (i = 0; i < pt[part].nv; i++) {
                int d2;
                for (d2 = 0; d2 < 3; d2++) {
                    size_t dof = 6 * (size_t)pt[part].node[i] + (size_t)d2;
                    double complex a = qv[6 * i + d2] * scale[part] / 127 + I * (qv[6 * i + 3 + d2] * scale[part] / 127);
                    double complex b = ur[dof] + I * ui[dof];
                    ab += conj(a) * b;
                    aa += creal(conj(a) * a);
                    bb += creal(conj(b) * b);
                }
            }
        }
        mac = creal(ab * conj(ab)) / (aa * bb);
        { /* rounding to 1/127 of a part's largest: |e|^2 <= sum 6 nv (scale / 254)^2, and the angle
           * between a = b + e and b has sin^2 <= |e|^2 / |b|^2 <= E^2 / (|a| - E)^2 */
            double e2 = 0, tol;
            for (part = 0; part < np; part++) e2 += 6.0 * pt[part].nv * (scale[part] / 254) * (scale[part] / 254);
            tol = e2 / ((sqrt(aa) - sqrt(e2)) * (sqrt(aa) - sqrt(e2)));
            cr_expect(1 - mac <= tol && tol < 1e-2, "mode %.1f Hz at mu %g: MAC with its VTU shape %.8f, the 8 bits allow %.3g",
                      f, s.mu[mi], mac, tol);
            cr_log_info("mode %.1f Hz at mu %g: 1 - MAC %.3g (bound %.3g)", f, s.mu[mi], 1 - mac, tol);
        }
        checked++;
    }
    cr_expect_eq(nmodes, want, "%d modes in the file, %d unstable in the run", nmodes, want);
    cr_expect(checked == want);
    for (part = 0; part < np; part++) free(pt[part].node);
    free(press);
    free(bin);
    free(js);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* ---- the report in headless Chromium ---------------------------------------------------------- */
#define VIEW_W 900
#define VIEW_H 640
/* two cases on the draft corner, one mu, 80 modes to 8 kHz: several unstable modes per case */
#define VRUN "run vehicle_configs/compact_ehps.yaml --set 'cases=[{name: straight, speed_kmh: 10, brake_pressure_MPa: 1.0, " \
             "steering_wheel_angle_deg: 0}, {name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, " \
             "steering_wheel_angle_deg: -480}]' --set pipeline.corner_level=draft --set pipeline.attribution=false " \
             "--set corner.cea.modes=80 --set corner.cea.f_max_hz=8000 --set corner.cea.mu=[0.5] " \
             "--set corner.output.vtu_modes=0 --set corner.cea.sensitivities=false --quiet"

/* Chromium headless on page#hash: a screenshot into png, the console (stderr) into log; 0 on success */
static int chromium(const char *page, const char *hash, const char *png, const char *log)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "timeout 120 chromium --headless --no-sandbox --disable-dev-shm-usage --use-angle=swiftshader "
             "--enable-unsafe-swiftshader --enable-logging=stderr --v=0 --hide-scrollbars --window-size=%d,%d "
             "--virtual-time-budget=8000 --user-data-dir='%s.profile' --screenshot='%s' 'file://%s%s' >'%s' 2>&1",
             VIEW_W, VIEW_H, png, png, page, hash, log);
    return system(cmd);
}

/* the console's lines of the log (Chromium's "CONSOLE" lines), and whether any says an error */
static int console_errors(const char *log, char *lines, size_t n)
{
    char *text = th_read(log), *line, *save = NULL;
    int bad = 0;
    size_t k = 0;
    lines[0] = '\0';
    if (!text) return 1;
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (!strstr(line, "CONSOLE")) continue;
        if (strstr(line, "Uncaught") || strstr(line, "Error") || strstr(line, "error") || strstr(line, ":ERROR:")) bad = 1;
        k += (size_t)snprintf(lines + (k < n ? k : n), k < n ? n - k : 0, "%s\n", line);
    }
    free(text);
    return bad;
}

/* png_stats.py on the canvas' box: colours, foreground and (with b) changed */
static void png_stats(const char *a, const char *b, int box[4], double *colours, double *fg, double *changed)
{
    char cmd[4096], out[512];
    FILE *f;
    size_t got;
    snprintf(cmd, sizeof cmd, "python3 tests/png_stats.py '%s' %s%s%s %d %d %d %d 2>&1", a, b ? "'" : "", b ? b : "", b ? "'" : "",
             box[0], box[1], box[2], box[3]);
    f = popen(cmd, "r");
    cr_assert_not_null(f);
    got = fread(out, 1, sizeof out - 1, f);
    out[got] = '\0';
    pclose(f);
    cr_assert(sscanf(out, "colours %lf\nforeground %lf", colours, fg) == 2, "png_stats: %s", out);
    if (b) {
        const char *c = strstr(out, "changed ");
        cr_assert_not_null(c, "png_stats: %s", out);
        *changed = strtod(c + 8, NULL);
    }
}

Test(viewer, the_report_opens_in_headless_chromium_and_shows_the_modes, .timeout = 900)
{
    static char out[1 << 16], err[1 << 16], cons[1 << 14];
    char d[1024], cmd[4096], page[2200], png[3][1200], log[3][1200], full[1300];
    /* the canvas in the full-window view: below the two control bars, above the info bar */
    int box[4] = {0, 110, VIEW_W, VIEW_H - 40}, i, rc;
    double colours, fg, changed;
    const char *hash[3] = {"#viewer&case=right_480&mu=0&mode=0&phase=0.25&still&full&colour=motion&amp=8",
                           "#viewer&case=right_480&mu=0&mode=1&phase=0.25&still&full&colour=motion&amp=8",
                           "#viewer&case=straight&mu=0&mode=0&phase=0&still&full"};
    if (system("chromium --version >/dev/null 2>&1") != 0) {
        cr_skip_test("chromium is not installed (Debian chromium; make check installs it): the viewer is not tested");
        return;
    }
    cr_assert(th_tmpdir("viewer_report", d));
    snprintf(cmd, sizeof cmd, VRUN " --out %s", d);
    rc = th_run(cmd, out, sizeof out, err, sizeof err);
    cr_assert_eq(rc, 0, "the run failed: %s", err);
    cr_expect(strstr(err, "3-D viewer") == NULL, "a viewer warning: %s", err);
    snprintf(full, sizeof full, "%s/viewer/three.min.js", d);
    cr_assert(th_exists(full), "three.js was not copied beside the report");
    snprintf(full, sizeof full, "%s/viewer/squeal_viewer.js", d);
    cr_assert(th_exists(full));
    if (d[0] == '/') snprintf(page, sizeof page, "%s/report.html", d);
    else {
        char cwd[1024];
        cr_assert_not_null(getcwd(cwd, sizeof cwd));
        snprintf(page, sizeof page, "%s/%s/report.html", cwd, d);
    }
    {
        char *html = th_read(page);
        cr_assert_not_null(html);
        cr_expect(strstr(html, "cases/straight/viewer_data.js") && strstr(html, "cases/right_480/viewer_data.js"),
                  "the report's viewer does not list both cases");
        free(html);
    }
    for (i = 0; i < 3; i++) {
        snprintf(png[i], sizeof png[i], "%s/shot%d.png", d, i);
        snprintf(log[i], sizeof log[i], "%s/chromium%d.log", d, i);
        rc = chromium(page, hash[i], png[i], log[i]);
        if (i == 0 && (rc != 0 || !th_exists(png[i]))) { /* a machine where headless Chromium cannot start */
            char *l = th_read(log[i]);
            cr_log_warn("chromium could not take a screenshot here (exit %d): %.2000s", rc, l ? l : "");
            free(l);
            cr_skip_test("headless chromium cannot run on this machine: the viewer is not tested");
            return;
        }
        cr_assert_eq(rc, 0, "chromium %s", hash[i]);
        cr_expect(!console_errors(log[i], cons, sizeof cons), "JavaScript errors at %s:\n%s", hash[i], cons);
        cr_expect(strstr(cons, "squeal-viewer: ready") != NULL, "the viewer did not get ready at %s:\n%s", hash[i], cons);
    }
    cr_expect(strstr(cons, "case=straight") != NULL, "the third view is not the straight case:\n%s", cons);
    png_stats(png[0], png[1], box, &colours, &fg, &changed);
    cr_log_info("mode 0: %.0f colours, %.3f of the canvas drawn; mode 1 changes %.4f of it", colours, fg, changed);
    cr_expect(colours > 100, "the canvas shows %.0f colours: blank", colours);
    cr_expect(fg > 0.05, "the model covers %.4f of the canvas", fg);
    cr_expect(changed > 0.01, "another mode changed only %.4f of the canvas", changed);
    png_stats(png[2], NULL, box, &colours, &fg, &changed);
    cr_expect(colours > 100 && fg > 0.05, "the straight case's pressure view: %.0f colours, %.4f drawn", colours, fg);
}

/* Without three.js where pipeline.three_js_dir points (Debian libjs-three not installed) the
 * viewer's assets are refused naming the missing file and the key (the CLI prints it as a warning
 * and the run goes on), the viewer's own script is still written, no three.js file is, and that
 * script tells the reader of the page what is missing and how to get it. */
Test(viewer, a_missing_three_js_is_named_and_the_page_says_so)
{
    char dbuf[1024], path[1300], msg[1024];
    const char *dir = th_tmpdir("viewer_nothree", dbuf);
    char *js;
    sq_error e;
    sq_error_clear(&e);
    cr_expect_eq(pl_viewer_assets(dir, "/nonexistent/three", &e), SQ_ERR_IO);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "/nonexistent/three/three.min.js: pipeline.three_js_dir, expected three.js (Debian libjs-three)") !=
                  NULL, "%s", msg);
    snprintf(path, sizeof path, "%s/viewer/three.min.js", dir);
    cr_expect(!th_exists(path), "a three.js file written");
    snprintf(path, sizeof path, "%s/viewer/squeal_viewer.js", dir);
    js = th_read(path);
    cr_assert(js, "no squeal_viewer.js");
    cr_expect(strstr(js, "three.js was not found beside the page") != NULL && strstr(js, "libjs-three") != NULL);
    free(js);
}
