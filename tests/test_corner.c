/* test_corner.c: the brake corner meshed from a vehicle config's brake.front dimensions (squeal
 * corner, and squeal run before its cases). At the default dimensions the generated mesh is the
 * one `make` builds from the same recipe; a 54 mm piston scales the piston face by (54/57)^2; an
 * unchanged config keeps the mesh; dimensions that do not fit each other are named; the pipeline
 * runs on the generated corner. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe.h"
#include "helpers.h"

#define CORNER "corner vehicle_configs/compact_ehps.yaml --set pipeline.corner_level=coarse "

static char out[1 << 18], err[1 << 14]; /* out: a cea.json on stdout (--json) */

/* the text of a file after its first n lines (the header names the source) */
static const char *after_lines(const char *s, int n)
{
    while (s && n-- > 0 && (s = strchr(s, '\n')) != NULL) s++;
    return s ? s : "";
}

/* |resultant| of a unit pressure on the named surface of the model: the face's area, m^2 */
static double face_area(const char *inp, const char *surface)
{
    fe_mesh *m = NULL;
    sq_error e;
    char msg[512];
    double *g, F[3] = {0, 0, 0};
    fe_int k;
    int d;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(inp, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert(fe_mesh_surface(m, surface) >= 0, "%s has no surface %s", inp, surface);
    g = sq_calloc(6 * (size_t)m->nn, sizeof *g);
    cr_assert(g);
    cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, surface), 1.0, g, &e), SQ_OK);
    for (k = 0; k < m->nn; k++)
        for (d = 0; d < 3; d++) F[d] += g[6 * k + d];
    sq_free(g);
    fe_mesh_free(&m);
    return sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
}

Test(corner, default_dimensions_give_the_built_mesh_and_the_piston_scales, .timeout = 300)
{
    char dbuf[1024], cmd[4096], path[1200], ref[1200];
    const char *dir = th_tmpdir("corner", dbuf);
    char *gen, *built;
    double a57, a54;
    snprintf(cmd, sizeof cmd, CORNER "--out %s/d57", dir);
    cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(out, "piston 57 mm") != NULL, "%s", out);
    snprintf(path, sizeof path, "%s/d57/corner_mesh.inp", dir);
    gen = th_read(path);
    built = th_read("build/meshes/corner_coarse.inp");
    cr_assert(gen && built);
    cr_expect(strcmp(after_lines(gen, 2), after_lines(built, 2)) == 0,
              "the default dimensions do not give build/meshes/corner_coarse.inp (%s)", path);
    sq_free(gen);
    sq_free(built);
    snprintf(path, sizeof path, "%s/d57/corner_ref.inp", dir);
    snprintf(ref, sizeof ref, "build/meshes/corner_coarse_ref.inp");
    gen = th_read(path);
    built = th_read(ref);
    cr_assert(gen && built);
    cr_expect(strcmp(gen, built) == 0, "reference nodes differ: %s %s", path, ref);
    sq_free(gen);
    sq_free(built);
    /* again: kept */
    snprintf(cmd, sizeof cmd, CORNER "--out %s/d57", dir);
    cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
    cr_expect(strstr(err, "kept") != NULL, "an unchanged config meshed again: %s", err);
    snprintf(cmd, sizeof cmd, CORNER "--set brake.front.piston_diameter_mm=54 --out %s/d54 --quiet", dir);
    cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
    snprintf(path, sizeof path, "%s/d57/corner.inp", dir);
    a57 = face_area(path, "PISTON_BOTTOM");
    snprintf(path, sizeof path, "%s/d54/corner.inp", dir);
    a54 = face_area(path, "PISTON_BOTTOM");
    /* faceted circles: each area within 6 % of pi d^2 / 4, their ratio within 1.5 % of (54/57)^2 */
    cr_expect(fabs(a57 - 3.14159265358979 * 0.057 * 0.057 / 4) < 0.06 * a57, "57 mm piston face %.6g m^2", a57);
    cr_expect(fabs(a54 / a57 - (54.0 / 57) * (54.0 / 57)) < 0.015 * (54.0 / 57) * (54.0 / 57),
              "piston faces %.6g / %.6g m^2: ratio %.5f against (54/57)^2 = %.5f", a54, a57, a54 / a57,
              (54.0 / 57) * (54.0 / 57));
}

Test(corner, dimensions_that_do_not_fit_are_named, .timeout = 120)
{
    static const struct { const char *set, *expect; } cases[] = {
        {"--set brake.front.pad_outer_radius_mm=141", "brake.front.pad_outer_radius_mm = 141, expected <= disc radius"},
        {"--set brake.front.pad_inner_radius_mm=70", "brake.front.pad_inner_radius_mm = 70, expected >= ring inner radius"},
        {"--set brake.front.piston_diameter_mm=60", "brake.front.piston_diameter_mm = 60, expected <= the pad's radial width"},
        {"--set brake.front.ring_inner_diameter_mm=250", "brake.front.ring_inner_diameter_mm = 250"},
        {"--set brake.front.disc_thickness_mm=45", "brake.front.disc_thickness_mm"},
        {"--set pipeline.corner_level=ultra", "pipeline.corner_level"},
    };
    char dbuf[1024], cmd[4096];
    const char *dir = th_tmpdir("corner_bad", dbuf);
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(cmd, sizeof cmd, "corner vehicle_configs/compact_ehps.yaml %s --out %s/c%zu", cases[i].set, dir, i);
        cr_expect_neq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s accepted", cases[i].set);
        cr_expect(strstr(err, cases[i].expect) != NULL, "%s:\n  got      %s\n  expected %s", cases[i].set, err,
                  cases[i].expect);
        snprintf(cmd, sizeof cmd, "%s/c%zu/corner.inp", dir, i);
        cr_expect(!th_exists(cmd), "%s: a corner.inp was written", cases[i].set);
    }
}

Test(corner, squeal_run_meshes_brake_front_before_the_cases, .timeout = 600)
{
    char dbuf[1024], cmd[4096], path[1200];
    const char *dir = th_tmpdir("corner_run", dbuf);
    char *cj;
    snprintf(cmd, sizeof cmd,
             "run vehicle_configs/compact_ehps.yaml --case straight --set pipeline.corner_level=coarse "
             "--set brake.front.piston_diameter_mm=54 --set corner.cea.modes=12 --set corner.cea.f_max_hz=1500 "
             "--set corner.cea.mu=[0.4] --set corner.output.vtu_modes=0 --set 'pipeline.knuckle_condense=\"\"' "
             "--out %s/run --quiet", dir);
    cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
    snprintf(path, sizeof path, "%s/run/corner/corner.inp", dir);
    cr_expect(th_exists(path), "no %s", path);
    snprintf(path, sizeof path, "%s/run/cases/straight/cea.json", dir);
    cr_assert((cj = th_read(path)) != NULL, "no %s", path);
    /* the clamp force of the 54 mm piston's faceted face at 1 MPa: within 6 % of p pi d^2 / 4 */
    {
        const char *a = strstr(cj, "\"applied_force_N\"");
        double F = a ? atof(strchr(a, ':') + 1) : 0, want = 1e6 * 3.14159265358979 * 0.054 * 0.054 / 4;
        cr_expect(a != NULL, "no applied_force_N in %s", path);
        cr_expect(fabs(F - want) < 0.06 * want, "clamp force %.6g N against p x the 54 mm piston %.6g N", F, want);
    }
    sq_free(cj);
}

/* volume of the straight-sided hexahedra of an element set: six tetrahedra about the 0-6 diagonal */
static double hex_volume(const fe_mesh *m, const char *elset)
{
    static const int tet[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
    const fe_set *s = NULL;
    double v = 0;
    fe_int k;
    int i;
    for (i = 0; i < m->nelsets; i++)
        if (!strcmp(m->elsets[i].name, elset)) s = &m->elsets[i];
    cr_assert(s != NULL, "no element set %s", elset);
    for (k = 0; k < s->n; k++) {
        fe_int e = s->items[k];
        const fe_int *c = m->conn + m->eptr[e];
        int t;
        cr_assert_eq(m->eptr[e + 1] - m->eptr[e], 8, "%s: element %lld is no hexahedron", elset, (long long)m->elabel[e]);
        for (t = 0; t < 6; t++) {
            const double *a = m->x + 3 * c[tet[t][0]], *b = m->x + 3 * c[tet[t][1]], *d = m->x + 3 * c[tet[t][2]],
                         *f = m->x + 3 * c[tet[t][3]];
            double u[3], w[3], z[3];
            int j;
            for (j = 0; j < 3; j++) {
                u[j] = b[j] - a[j];
                w[j] = d[j] - a[j];
                z[j] = f[j] - a[j];
            }
            v += (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) + u[2] * (w[0] * z[1] - w[1] * z[0])) / 6;
        }
    }
    return fabs(v);
}

/* The vented disc: two 6.5 mm friction plates and 36 vanes across a 9 mm vent (half the vent's
 * annulus is vane). Its friction ring is a polygonal annulus of N sides in hexahedra, so its
 * volume is (N/2) sin(2 pi/N) (r_o^2 - r_i^2) (2 t_plate + t_vent / 2) exactly (N = 72 sectors of
 * one cell on the coarse level; the solid ring: 40 sides, the full 22 mm); the vented corner
 * presses its pads and balances the clamp force as the solid one does (ears as bushings: with the
 * ears in contact their friction adds to it, test_cea_corner.c). */
Test(corner, vented_disc_has_the_closed_form_ring_volume_and_balances_the_clamp, .timeout = 600)
{
    char dbuf[1024], cmd[4096], path[1200], msg[512];
    const char *dir = th_tmpdir("corner_vented", dbuf);
    const double pi = 3.14159265358979323846, ro = 0.140, ri = 0.078;
    const char *kinds[2] = {"solid", "vented"};
    const double N[2] = {40, 72}, t[2] = {0.022, 2 * 0.0065 + 0.5 * 0.009};
    int k;
    for (k = 0; k < 2; k++) {
        fe_mesh *m = NULL;
        sq_error e;
        double v, want = 0.5 * N[k] * sin(2 * pi / N[k]) * (ro * ro - ri * ri) * t[k];
        snprintf(cmd, sizeof cmd, CORNER "--set brake.front.disc_type=%s --out %s/%s --quiet", kinds[k], dir, kinds[k]);
        cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
        snprintf(path, sizeof path, "%s/%s/corner.inp", dir, kinds[k]);
        sq_error_clear(&e);
        cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        v = hex_volume(m, "RING");
        cr_expect(fabs(v - want) < 1e-9 * want, "%s ring volume %.9g m^3 against %.9g", kinds[k], v, want);
        fe_mesh_free(&m);
    }
    cr_assert(realpath(dir, path) != NULL); /* mesh.inp: relative to the corner config, so absolute */
    snprintf(cmd, sizeof cmd,
             "cea vehicle_configs/corner_compact_ehps.yaml --set mesh.inp=%s/vented/corner.inp --set cea.modes=12 "
             "--set cea.f_max_hz=1500 --set cea.mu=[0.4] --set output.vtu_modes=0 --set joints.ears.model=bushing --json --quiet",
             path);
    cr_assert_eq(th_run(cmd, out, sizeof out, err, sizeof err), 0, "%s", err);
    { /* the JSON read as YAML (a subset): the clamp force and each pad's normal force */
        sq_doc *d = NULL;
        const sq_node *a, *pads;
        double F;
        size_t i;
        cr_assert_eq(sq_doc_load_string(out, "cea.json", &d, NULL), SQ_OK);
        a = sq_node_find(sq_doc_root(d), "applied_force_N");
        pads = sq_node_find(sq_doc_root(d), "pads");
        cr_assert(a && a->text && pads && pads->kind == SQ_NODE_SEQ, "%s", out);
        F = atof(a->text);
        cr_assert(F > 2000, "clamp force %g N", F);
        cr_expect_eq(pads->n, 2, "%s", out);
        for (i = 0; i < pads->n; i++) {
            const sq_node *fn = sq_node_get(pads->kids[i], "normal_force_N");
            double v = fn && fn->text ? atof(fn->text) : 0;
            cr_expect(fabs(v - F) < 0.005 * F, "vented corner: pad %zu carries %.6g N of the %.6g N clamp", i, v, F);
        }
        sq_doc_free(&d);
    }
}

/* Each joint surface of the corner lies where its name says (a For loop in corner.geo once gave
 * every ear surface its neighbour's faces: EAR_IN_UP held the outer backplate's back and the outer
 * lower ear was in none, so the ear bushings held the wrong parts): the four ears on their own
 * backplate's thickness, at its upper or lower end, each a few faces. */
Test(corner, the_ear_surfaces_are_the_backplates_ends, .timeout = 120)
{
    static const char *const ear[4] = {"EAR_IN_UP", "EAR_IN_LO", "EAR_OUT_UP", "EAR_OUT_LO"};
    static const char *const back[2] = {"BACK_IN", "BACK_OUT"}, *const pad[2] = {"PAD_IN", "PAD_OUT"};
    fe_mesh *m = NULL;
    sq_error e;
    char msg[512];
    int k;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp("data/meshes/corner_coarse.inp", &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < 4; k++) {
        int side = k / 2, up = k % 2 == 0, j, d;
        const fe_surface *se = &m->surf[fe_mesh_surface(m, ear[k])];
        const fe_surface *sb = &m->surf[fe_mesh_surface(m, back[side])], *sp = &m->surf[fe_mesh_surface(m, pad[side])];
        double c[3] = {0, 0, 0}, yb = m->x[3 * sb->nodes[0] + 1], yp = m->x[3 * sp->nodes[0] + 1], zc = 0;
        cr_assert(fe_mesh_surface(m, ear[k]) >= 0, "%s missing", ear[k]);
        for (j = 0; j < sp->nn; j++) zc += m->x[3 * sp->nodes[j] + 2] / (double)sp->nn;
        for (j = 0; j < se->nn; j++)
            for (d = 0; d < 3; d++) c[d] += m->x[3 * se->nodes[j] + d] / (double)se->nn;
        cr_expect(se->nn < sp->nn / 2, "%s has %lld nodes (the pad face %lld)", ear[k], (long long)se->nn, (long long)sp->nn);
        cr_expect(c[1] > fmin(yb, yp) - 1e-9 && c[1] < fmax(yb, yp) + 1e-9, "%s at y %.4f, off its backplate [%.4f, %.4f]", ear[k], c[1],
                  fmin(yb, yp), fmax(yb, yp));
        cr_expect(up ? c[2] > zc + 0.03 : c[2] < zc - 0.03, "%s at z %.4f, the pad's centre %.4f", ear[k], c[2], zc);
    }
    fe_mesh_free(&m);
}
