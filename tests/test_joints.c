/* test_joints.c: the contact's sensitivity to misfit and the joint laws on block models -- a rigid
 * face tilted on an elastic layer against the closed form, the lining's compressibility curve as
 * the interface law (strain and tangent), and Coulomb friction of a joint contact (stick below mu N,
 * slip by the closed-form amount above it), for a joint face and for a pad's ear on its abutment. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include "meshgen.h"

/* Two C3D8I bricks on [0, a] x [0, b]: a base z in [-hb, 0] (held at its bottom) and a layer
 * z in [0, h] (nx x ny x nz cells each), separate nodes (base 1.., layer 100001..). Surfaces
 * SBASE (base top), SBOT (layer bottom), STOP (layer top); node sets NTOP (layer top), NBOT (base
 * bottom). extra: more deck text appended (boundary conditions, springs). */
typedef struct layer_spec {
    int nx, ny, nz;
    double a, b, h, hb;
    double E, nu, Eb;        /* layer and base moduli, Pa */
    const char *extra;
} layer_spec;

#define LAB(base, i, j, l) ((base) + ((l) * (s->ny + 1) + (j)) * (s->nx + 1) + (i) + 1)

static fe_mesh *layer_mesh(const layer_spec *s, const char *name)
{
    static char text[1 << 20];
    char dbuf[1024], msg[1024];
    size_t k = 0;
    int b, i, j, l, e = 0;
    const char *dir = th_tmpdir(name, dbuf), *path;
    fe_mesh *m = NULL;
    sq_error er;
    const int base[2] = {0, 100000};
    k += (size_t)snprintf(text + k, sizeof text - k, "*NODE\n");
    for (b = 0; b < 2; b++)
        for (l = 0; l <= s->nz; l++)
            for (j = 0; j <= s->ny; j++)
                for (i = 0; i <= s->nx; i++)
                    k += (size_t)snprintf(text + k, sizeof text - k, "%d, %.15g, %.15g, %.15g\n", LAB(base[b], i, j, l),
                                          s->a * i / s->nx, s->b * j / s->ny,
                                          b ? s->h * l / s->nz : -s->hb + s->hb * l / s->nz);
    for (b = 0; b < 2; b++) {
        k += (size_t)snprintf(text + k, sizeof text - k, "*ELEMENT, TYPE=C3D8I, ELSET=%s\n", b ? "ELAYER" : "EBASE");
        for (l = 0; l < s->nz; l++)
            for (j = 0; j < s->ny; j++)
                for (i = 0; i < s->nx; i++)
                    k += (size_t)snprintf(text + k, sizeof text - k, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n",
                                          base[b] + ++e, LAB(base[b], i, j, l), LAB(base[b], i + 1, j, l),
                                          LAB(base[b], i + 1, j + 1, l), LAB(base[b], i, j + 1, l),
                                          LAB(base[b], i, j, l + 1), LAB(base[b], i + 1, j, l + 1),
                                          LAB(base[b], i + 1, j + 1, l + 1), LAB(base[b], i, j + 1, l + 1));
    }
    /* the faces: elements of the lowest and the highest cell layer */
    {
        const char *nm[3] = {"EBASE_UP", "ELAYER_LOW", "ELAYER_UP"};
        const int bb[3] = {0, 1, 1}, ll[3] = {s->nz - 1, 0, s->nz - 1};
        int q;
        for (q = 0; q < 3; q++) {
            k += (size_t)snprintf(text + k, sizeof text - k, "*ELSET, ELSET=%s\n", nm[q]);
            for (j = 0; j < s->ny; j++)
                for (i = 0; i < s->nx; i++)
                    k += (size_t)snprintf(text + k, sizeof text - k, "%d\n",
                                          base[bb[q]] + bb[q] * s->nx * s->ny * s->nz + (ll[q] * s->ny + j) * s->nx + i + 1);
        }
    }
    k += (size_t)snprintf(text + k, sizeof text - k, "*NSET, NSET=NTOP\n");
    for (j = 0; j <= s->ny; j++)
        for (i = 0; i <= s->nx; i++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", LAB(base[1], i, j, s->nz));
    k += (size_t)snprintf(text + k, sizeof text - k, "*NSET, NSET=NBOT\n");
    for (j = 0; j <= s->ny; j++)
        for (i = 0; i <= s->nx; i++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", LAB(base[0], i, j, 0));
    k += (size_t)snprintf(text + k, sizeof text - k,
                          "*SURFACE, NAME=SBASE\nEBASE_UP, S2\n*SURFACE, NAME=SBOT\nELAYER_LOW, S1\n"
                          "*SURFACE, NAME=STOP\nELAYER_UP, S2\n"
                          "*MATERIAL, NAME=LAYER\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n2500\n"
                          "*MATERIAL, NAME=BASE\n*ELASTIC\n%.17g, 0.3\n*DENSITY\n7800\n"
                          "*SOLID SECTION, ELSET=ELAYER, MATERIAL=LAYER\n*SOLID SECTION, ELSET=EBASE, MATERIAL=BASE\n"
                          "*BOUNDARY\nNBOT, 1, 3\n%s",
                          s->E, s->nu, s->Eb, s->extra ? s->extra : "");
    path = th_write(dir, "layer.inp", text);
    sq_error_clear(&er);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &er), SQ_OK, "%s", sq_error_format(&er, msg, sizeof msg));
    return m;
}

/* Solves the layer on the base with one contact set (slave SBOT on SBASE) and the pressure p on STOP. */
static int solve_layer(fe_mesh *m, double p, fe_contact_set *cs, const fe_contact_law *law, double penalty,
                       fe_contact_result *r, fe_pressure_stats *st, sq_error *e)
{
    fe_dofmap *map = NULL;
    double *f;
    int rc;
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    if (p != 0) cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "STOP"), p, f, NULL), SQ_OK);
    cr_assert_eq(fe_contact_build(m, fe_mesh_surface(m, "SBOT"), fe_mesh_surface(m, "SBASE"), penalty, 1e-4, NULL,
                                  NULL, cs, NULL), SQ_OK);
    cs->law = law;
    rc = fe_contact_solve(m, map, cs, f, 0, r, NULL, e);
    if (rc == SQ_OK && st) fe_contact_stats(m, cs, r, st);
    sq_free(f);
    fe_dofmap_free(&map);
    return rc;
}

/* A rigid flat backplate bonded on a layer of thickness h and pressed by delta0 at mid-face while
 * tilted by theta about the y axis (its top prescribed: u_z = -(delta0 + theta (x - a/2)), u_x = u_y
 * = 0), the layer's face in frictionless contact with a rigid base. With nu = 0 the layer's field is
 * exact (sigma_z = E eps_z, u_x = theta z^2 / 2h, every other stress zero; C3D8I carries the z^2), so
 * while in full contact p(x) = E (delta0 + theta (x - a/2)) / h: mean E delta0 / h and
 * Sq = E theta rms(x) / h, rms(x) = a / sqrt(12) over the face (DESIGN.md 5.8). The edge x = 0
 * opens at theta_c = 2 delta0 / a = p_mean h / (E x_max). Penalty 1e16 Pa/m and base E 1e14 Pa
 * add 5e-5 of the layer's compliance; the nodal (trapezoid) quadrature of rms(x) is 2/n^2 = 0.1 %
 * high on n = 40 cells: well within the 3 %. */
static fe_mesh *tilted(double delta0, double theta, fe_contact_result *r, fe_contact_set *cs, fe_pressure_stats *st)
{
    static char extra[1 << 16];
    layer_spec s = {40, 4, 2, 0.060, 0.015, 0.010, 0.010, 2.5e9, 0.0, 1e14, NULL};
    size_t k = 0;
    int i, j;
    fe_mesh *m;
    sq_error e;
    char msg[512];
    k += (size_t)snprintf(extra + k, sizeof extra - k, "*BOUNDARY\n");
    for (j = 0; j <= s.ny; j++)
        for (i = 0; i <= s.nx; i++) {
            int lab = 100000 + (s.nz * (s.ny + 1) + j) * (s.nx + 1) + i + 1;
            double x = s.a * i / s.nx;
            k += (size_t)snprintf(extra + k, sizeof extra - k, "%d, 1, 2, 0\n%d, 3, 3, %.17g\n", lab, lab,
                                  -(delta0 + theta * (x - 0.5 * s.a)));
        }
    s.extra = extra;
    m = layer_mesh(&s, "tilted_layer");
    sq_error_clear(&e);
    cr_assert_eq(solve_layer(m, 0, cs, NULL, 1e16, r, st, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return m;
}

Test(joints, tilted_rigid_face_on_an_elastic_layer_matches_the_closed_form)
{
    const double E = 2.5e9, h = 0.010, a = 0.060, delta0 = 1.6e-6, theta_c = 2 * delta0 / a;
    const double theta = 0.5 * theta_c, pbar = E * delta0 / h, sq = E * theta * a / sqrt(12.0) / h;
    fe_contact_result r;
    fe_contact_set cs;
    fe_pressure_stats st;
    fe_mesh *m = tilted(delta0, theta, &r, &cs, &st);
    int i, interior = 0;
    double worst = 0;
    cr_expect_eq(r.nactive, cs.np, "full contact at theta_c / 2: %d of %d closed", r.nactive, cs.np);
    cr_expect(fabs(st.mean_pressure - pbar) < 1e-3 * pbar, "mean pressure %.6g Pa, closed form %.6g", st.mean_pressure,
              pbar);
    cr_expect(fabs(st.sq - sq) < 0.03 * sq, "Sq %.6g Pa, closed form E theta rms(x) / h = %.6g", st.sq, sq);
    for (i = 0; i < cs.np; i++) { /* away from the edges (lumped end forces): the linear field itself */
        const double *x = m->x + 3 * cs.pairs[i].slave;
        double pc = E * (delta0 + theta * (x[0] - 0.5 * a)) / h;
        if (x[0] < 1e-9 || x[0] > a - 1e-9 || x[1] < 1e-9 || x[1] > 0.015 - 1e-9) continue;
        worst = fmax(worst, fabs(r.pressure[i] - pc) / pbar);
        interior++;
    }
    cr_expect(interior > 20 && worst < 1e-3, "interior pressures off the linear field by %.3g of the mean (%d nodes)",
              worst, interior);
    cr_log_info("tilted layer: Sq %.6g Pa vs closed form %.6g (%.3f %%)", st.sq, sq, 100 * (st.sq / sq - 1));
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
    fe_mesh_free(&m);
}

/* Separation starts at the closed-form tilt theta_c = p_mean h / (E x_max) (here 2 delta0 / a):
 * at 0.97 theta_c every point is closed, at 1.03 theta_c the edge x = 0 has opened. (The edge
 * node carries the consistent force dx (2 p_0 + p_1) / 6 of the linear stress, so the mesh opens it
 * at theta_c / (1 - 2 dx / 3a) = 1.017 theta_c on 40 cells.) */
Test(joints, an_edge_opens_at_the_closed_form_tilt)
{
    const double delta0 = 1.6e-6, theta_c = 2 * delta0 / 0.060;
    const double f[2] = {0.97, 1.03};
    int q;
    for (q = 0; q < 2; q++) {
        fe_contact_result r;
        fe_contact_set cs;
        fe_pressure_stats st;
        fe_mesh *m = tilted(delta0, f[q] * theta_c, &r, &cs, &st);
        int i, open_edge = 0, open_other = 0;
        for (i = 0; i < cs.np; i++) {
            const double *x = m->x + 3 * cs.pairs[i].slave;
            if (r.active[i]) continue;
            if (x[0] < 1e-9) open_edge++;
            else open_other++;
        }
        if (q == 0) cr_expect(open_edge + open_other == 0, "at 0.97 theta_c %d points open", open_edge + open_other);
        else cr_expect(open_edge == 5 && open_other == 0, "at 1.03 theta_c: %d edge and %d other points open", open_edge,
                       open_other);
        fe_contact_result_free(&r);
        fe_contact_set_free(&cs);
        fe_mesh_free(&m);
    }
}

/* The compressibility curve as the interface law: a lining block (h = 10 mm, E = 2.5 GPa, nu =
 * 0.25, laterally free: uniaxial, eps = p / E in the FE) pressed by p on a rigid base through the
 * interface d(p) = h (eps(p) - p / E) must compress by h eps(p): the measured strain, at each
 * measured pressure (to 1e-6: the solver's tolerance) and between them (the interpolant's strain,
 * eps = p/E + d/h with d the law's inverse). The curve: a sub-linear compressibility of the kind
 * ISO 6310 tests report (its numbers here are the test's, not a material's). */
Test(joints, a_pressed_block_follows_the_compressibility_curve)
{
    static const double pm[4] = {0.5e6, 1e6, 2e6, 4e6}, eps[4] = {4.0e-4, 6.6e-4, 1.12e-3, 1.98e-3};
    const double E = 2.5e9, h = 0.010;
    static char extra[256];
    layer_spec s = {4, 4, 2, 0.02, 0.02, 0.010, 0.005, 2.5e9, 0.25, 1e14, NULL};
    fe_contact_law law;
    sq_error e;
    char msg[512];
    int q;
    sq_error_clear(&e);
    cr_assert_eq(fe_contact_law_from_strain(pm, eps, 4, h, E, &law, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(law.n, 5, "the origin prepended");
    /* rigid-body holds only: one top corner in x and y, another in y */
    snprintf(extra, sizeof extra, "*BOUNDARY\n%d, 1, 2\n%d, 2, 2\n", 100000 + (2 * 25) + 1, 100000 + (2 * 25) + 5);
    s.extra = extra;
    for (q = 0; q < 5; q++) {
        double p = q < 4 ? pm[q] : 3e6, want, comp, d_law;
        fe_mesh *m = layer_mesh(&s, "curve_block");
        fe_contact_result r;
        fe_contact_set cs;
        fe_pressure_stats st;
        int i, nt;
        sq_error_clear(&e);
        cr_assert_eq(solve_layer(m, p, &cs, &law, 1e13, &r, &st, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        /* the mean descent of the top face over the base's top: h eps */
        {
            double top = 0, bot = 0;
            int nb = 0;
            nt = 0;
            for (i = 0; i < m->nn; i++) {
                if (fabs(m->x[3 * i + 2] - h) < 1e-12 && m->nlabel[i] > 100000) { top += r.u[6 * i + 2]; nt++; }
                if (fabs(m->x[3 * i + 2]) < 1e-12 && m->nlabel[i] < 100000) { bot += r.u[6 * i + 2]; nb++; }
            }
            comp = bot / nb - top / nt;
        }
        if (q < 4) want = h * eps[q];
        else { /* between the points: invert the law by bisection */
            double lo = 0, hi = 1e-4;
            int it;
            for (it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi);
                if (fe_contact_law_eval(&law, mid, NULL) < p) lo = mid;
                else hi = mid;
            }
            d_law = 0.5 * (lo + hi);
            want = p * h / E + d_law;
        }
        cr_expect(fabs(comp - want) < 1e-6 * want, "p %.3g MPa: compression %.9g m, curve %.9g m (%.2e)", p * 1e-6, comp,
                  want, comp / want - 1);
        cr_expect(fabs(st.mean_pressure - p) < 1e-6 * p, "mean contact pressure %.9g Pa at %.9g", st.mean_pressure, p);
        fe_contact_result_free(&r);
        fe_contact_set_free(&cs);
        fe_mesh_free(&m);
    }
}

/* The CEA's interface stiffness is the curve's tangent at each point's pressure: on a block
 * pressed unevenly (a pressure on half its top), the stiffness each closed pair passes to the CEA
 * (r.kn) equals dF/dd of the static solutions at the pressure scaled by 1 -/+ 1e-4 (central
 * difference of force and closure per point; its error ~1e-8), to 1e-6. */
Test(joints, the_cea_takes_the_curve_tangent_at_the_local_pressure)
{
    static const double pm[4] = {0.5e6, 1e6, 2e6, 4e6}, eps[4] = {4.0e-4, 6.6e-4, 1.12e-3, 1.98e-3};
    static char extra[256];
    layer_spec s = {4, 4, 2, 0.02, 0.02, 0.010, 0.005, 2.5e9, 0.25, 1e14, NULL};
    fe_contact_law law;
    fe_contact_result r[3];
    fe_contact_set cs[3];
    const double p0 = 1.5e6, sc[3] = {1, 1 - 1e-4, 1 + 1e-4};
    int q, i, checked = 0;
    double worst = 0, kmin = HUGE_VAL, kmax = 0;
    cr_assert_eq(fe_contact_law_from_strain(pm, eps, 4, 0.010, 2.5e9, &law, NULL), SQ_OK);
    snprintf(extra, sizeof extra, "*BOUNDARY\n%d, 1, 2\n%d, 2, 2\n", 100000 + (2 * 25) + 1, 100000 + (2 * 25) + 5);
    s.extra = extra;
    for (q = 0; q < 3; q++) {
        fe_mesh *m = layer_mesh(&s, "curve_tangent");
        fe_dofmap *map = NULL;
        double *f;
        fe_int k;
        cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
        f = sq_calloc((size_t)map->nfull, sizeof *f);
        cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "STOP"), sc[q] * p0, f, NULL), SQ_OK);
        for (k = 0; k < m->nn; k++) /* and a line load along one top edge: an uneven face pressure */
            if (fabs(m->x[3 * k + 2] - 0.010) < 1e-12 && m->nlabel[k] > 100000 && m->x[3 * k] < 1e-12)
                f[6 * k + 2] -= sc[q] * 40.0;
        cr_assert_eq(fe_contact_build(m, fe_mesh_surface(m, "SBOT"), fe_mesh_surface(m, "SBASE"), 1e13, 1e-4, NULL,
                                      NULL, &cs[q], NULL), SQ_OK);
        cs[q].law = &law;
        cr_assert_eq(fe_contact_solve(m, map, &cs[q], f, 0, &r[q], NULL, NULL), SQ_OK);
        sq_free(f);
        fe_dofmap_free(&map);
        fe_mesh_free(&m);
    }
    for (i = 0; i < cs[0].np; i++) {
        double dF, dd, g[3];
        if (!r[0].active[i]) continue;
        for (q = 1; q < 3; q++) {
            const fe_contact_pair *p = &cs[q].pairs[i];
            int d, jm;
            g[q] = cs[q].g0[i];
            for (d = 0; d < 3; d++) {
                double um = 0;
                for (jm = 0; jm < p->nm; jm++) um += p->w[jm] * r[q].u[6 * p->master[jm] + d];
                g[q] += p->n[d] * (r[q].u[6 * p->slave + d] - um);
            }
        }
        dF = r[2].force[i] - r[1].force[i];
        dd = -(g[2] - g[1]);
        worst = fmax(worst, fabs(dF / dd - r[0].kn[i]) / r[0].kn[i]);
        kmin = fmin(kmin, r[0].kn[i] / cs[0].area[i]);
        kmax = fmax(kmax, r[0].kn[i] / cs[0].area[i]);
        checked++;
    }
    cr_expect(checked == cs[0].np, "%d of %d points closed", checked, cs[0].np);
    cr_expect(worst < 1e-6, "CEA stiffness against the finite difference: worst %.3g", worst);
    cr_expect(kmax > 1.05 * kmin, "the tangent varies over the face (%.4g to %.4g Pa/m)", kmin, kmax);
    for (q = 0; q < 3; q++) {
        fe_contact_result_free(&r[q]);
        fe_contact_set_free(&cs[q]);
    }
}

/* A curve stiffer than the FE lining cannot be an interface: the error names the pressures. */
Test(joints, a_curve_stiffer_than_the_lining_is_refused)
{
    static const double pm[3] = {1e6, 2e6, 3e6}, eps[3] = {5e-4, 1.0e-3, 1.3e-3}; /* last secant 3.3 GPa */
    fe_contact_law law;
    sq_error e;
    char msg[512];
    sq_error_clear(&e);
    cr_expect_eq(fe_contact_law_from_strain(pm, eps, 3, 0.010, 2.5e9, &law, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "between 2 and 3 MPa the curve is stiffer (secant 3.333 GPa) than the FE lining") != NULL, "%s",
              msg);
}

/* Coulomb friction of a joint contact (the piston or the fingers on a backplate), as a hand
 * calculation: a steel block (the layer, 20 x 20 x 10 mm) pressed by N = p A on a held base is pulled
 * along x through a spring k_s = 1e6 N/m from a point moved by U. Below the limit (k_s U = 0.5 mu N)
 * every point sticks and the state is the one with the interface glued by its stick springs
 * (mu = 2: nothing can slip) to 1e-9; above it (k_s U = 3 mu N) every point slips, the friction
 * is mu N, so the pulled node sits at U - mu N / k_s, to 1e-6. */
static void pulled_layer(layer_spec s, double mu, double U, fe_contact_result *r, fe_contact_set *cs, double *u_pull,
                         double *spring_F)
{
    static char extra[1024];
    const int pulled_node = 100000 + ((s.nz / 2) * (s.ny + 1) + s.ny / 2) * (s.nx + 1) + 0 + 1; /* x = 0, y = b/2, z = h/2 */
    fe_mesh *m;
    fe_dofmap *map = NULL;
    double *f;
    sq_error e;
    char msg[512];
    fe_int k, ip = -1;
    snprintf(extra, sizeof extra,
             "*NODE\n900001, -0.05, 0.01, 0.005\n*ELEMENT, TYPE=SPRINGA, ELSET=EPULL\n900001, 900001, %d\n"
             "*SPRING, ELSET=EPULL\n\n1.0e6\n*BOUNDARY\n900001, 1, 1, %.17g\n900001, 2, 3\n",
             pulled_node, U);
    s.extra = extra;
    m = layer_mesh(&s, "pulled_block");
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "STOP"), 1e6, f, NULL), SQ_OK);
    cr_assert_eq(fe_contact_build(m, fe_mesh_surface(m, "SBOT"), fe_mesh_surface(m, "SBASE"), 2e12, 1e-4, NULL, NULL,
                                  cs, NULL), SQ_OK);
    cs->joint = 1;
    cs->joint_mu = mu;
    cs->kstick = 0.82 * 2e12;
    sq_error_clear(&e);
    cr_assert_eq(fe_contact_solve(m, map, cs, f, 0, r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < m->nn; k++)
        if (m->nlabel[k] == pulled_node) ip = k;
    cr_assert(ip >= 0);
    *u_pull = r->u[6 * ip];
    *spring_F = 1e6 * (U - *u_pull);
    sq_free(f);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

static void pulled(double mu, double U, fe_contact_result *r, fe_contact_set *cs, double *u_pull, double *spring_F)
{
    layer_spec s = {2, 2, 2, 0.02, 0.02, 0.010, 0.005, 2.1e11, 0.3, 2.1e11, NULL};
    pulled_layer(s, mu, U, r, cs, u_pull, spring_F);
}

/* The same pull on a soft layer (E = 2.1 GPa, 8 x 8 x 2 elements, 81 contact points) at k_s U = 3 mu N:
 * every closed point slips (78 of 81 closed: the pulled edge lifts), each along its own direction (the
 * layer deforms about the pulled node), so
 * the spring carries the friction mu N less the spread of those directions (measured 1.7e-5 of it).
 * The iteration matrix with each slipping point's secant stiffness converges in 23 iterations (4
 * factorisations); with the stick stiffness there (the initial-stiffness method, the solver until
 * 2026-12) it took 75, as every point's error along its slip decayed by k_layer / (k_layer + k_stick)
 * an iteration. The bound 30 guards the secant iteration. */
Test(joints, a_soft_layer_slipping_everywhere_converges_in_few_iterations_on_the_secant_matrix)
{
    const double mu = 0.3, N = 1e6 * 0.02 * 0.02, ks = 1e6;
    layer_spec s = {8, 8, 2, 0.02, 0.02, 0.010, 0.005, 2.1e9, 0.3, 2.1e11, NULL};
    fe_contact_result r;
    fe_contact_set cs;
    double u, F;
    int i, stuck = 0, closed = 0;
    pulled_layer(s, mu, 3 * mu * N / ks, &r, &cs, &u, &F);
    for (i = 0; i < cs.np; i++) {
        closed += r.active[i];
        stuck += r.active[i] && r.stick[i];
    }
    cr_expect(closed >= 0.9 * cs.np && stuck == 0, "%d of %d points closed, %d stick", closed, cs.np, stuck);
    cr_expect(F <= mu * N * (1 + 1e-9) && F > mu * N * (1 - 1e-4), "slipping: friction %.9g N, mu N = %.9g N", F, mu * N);
    cr_expect(r.iterations <= 30, "%d iterations, %d factorisations", r.iterations, r.factorisations);
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
}

Test(joints, a_joint_sticks_below_mu_n_and_slips_by_the_closed_form_amount_above)
{
    const double mu = 0.3, N = 1e6 * 0.02 * 0.02, ks = 1e6;
    fe_contact_result r, rg;
    fe_contact_set cs, csg;
    double u, F, ug, Fg;
    int i, stuck = 0, closed = 0;
    /* below: k_s U = 0.5 mu N */
    pulled(mu, 0.5 * mu * N / ks, &r, &cs, &u, &F);
    pulled(2.0, 0.5 * mu * N / ks, &rg, &csg, &ug, &Fg);
    for (i = 0; i < cs.np; i++) {
        closed += r.active[i];
        stuck += r.active[i] && r.stick[i];
    }
    cr_expect(closed == cs.np && stuck == closed, "below the limit: %d of %d closed points stick", stuck, closed);
    cr_expect(fabs(u - ug) < 1e-9 * fabs(ug) + 1e-18, "stuck: pulled node at %.12g m, glued %.12g m", u, ug);
    cr_expect(fabs(F - 0.5 * mu * N) < 0.01 * mu * N, "stuck: spring force %.6g N (the interface barely gives)", F);
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
    fe_contact_result_free(&rg);
    fe_contact_set_free(&csg);
    /* above: k_s U = 3 mu N */
    pulled(mu, 3 * mu * N / ks, &r, &cs, &u, &F);
    stuck = 0;
    for (i = 0; i < cs.np; i++) stuck += r.active[i] && r.stick[i];
    cr_expect(stuck == 0, "above the limit %d points still stick", stuck);
    cr_expect(fabs(F - mu * N) < 1e-6 * mu * N, "slipping: friction %.9g N, mu N = %.9g N", F, mu * N);
    cr_expect(fabs(u - (3 * mu * N / ks - mu * N / ks)) < 1e-6 * (2 * mu * N / ks), "slipping: pulled node at %.9g m, "
              "closed form U - mu N / k_s = %.9g m", u, 2 * mu * N / ks);
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
}

/* Coulomb friction of a pad's ear on its abutment (joints.ears.model contact), as a hand
 * calculation. The disc-pad block (pad centred on +x; the disc turns about +z, so the pad's
 * tangential direction t is +y) has an ear at each end of its backplate (a distributing coupling
 * of the end face, paired by a connector with a held abutment node; the connector keeps k_x = 1e6
 * N/m radially, along t the ear contact has k_n = 3e7 N/m), the pad contact is frictionless and
 * pressed by 1 kPa only (so the ears' axial friction is negligible: < 1e-6 of mu N). A spring
 * k_t = 1e5 N/m pushes the +y ear into its abutment (N = k_t (U_t - u_y), about 1 kN; the other
 * ear opens), a spring k_p = 1e6 N/m pulls the same ear radially from a point moved by U_x, along
 * the abutment's face. Nothing else holds the pad in its plane, so with a rigid pad the far ear
 * carries nothing radially (moment balance about it) and the pulled ear moves by
 *   sticking (k_p U_x < mu N):  u = k_p U_x / (k_p + k_x + k_s),  friction k_s u < mu N,
 *   slipping (k_p U_x > mu N):  u = (k_p U_x - mu N) / (k_p + k_x), friction mu N,
 * k_s = 0.82 k_n the stick stiffness. Tolerances: the stuck state equals the one with the ear
 * glued by its stick spring (mu = 2) to 1e-9; the friction is mu N to 1e-6 when it slips; the
 * displacements match the rigid-pad closed forms within 1e-4 (the pad's own in-plane compliance,
 * about 1e-9 m/N against the springs' 1e-6, bounds the error by 1e-3; the loads meet at the ear
 * node, so the pad carries almost none of them: measured 3e-9 stuck, 6e-9 slipping). */
static void ear_case(double mu, double Ux, double *u, double *Fx, double *N, int *stuck, int *others_closed)
{
    mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 50, 0.010, 0.005, 2, 24, 1, 2, 3, 1, 1, "C3D8I"};
    const double half = 25 * SQ_DEG, rc = 0.115, zb = 0.012 + 0.010 + 0.0025, Ut = 0.01;
    char dbuf[1024], cfg[2048], path[1200], msg[512], mus[64], *sets[4];
    const char *dir = th_tmpdir(mu > 1 ? "ear_glued" : "ear_pull", dbuf);
    FILE *f;
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    int end, i, k, q, set = -1, first;
    fe_int e1 = -1;
    snprintf(path, sizeof path, "%s/ears.inp", dir);
    cr_assert((f = fopen(path, "w")) != NULL);
    cr_assert(mg_write_disc_pad(f, &d) > 0);
    for (end = 0; end < 2; end++) { /* the backplate's end faces (j = 0 at -25 deg, j = pt at +25 deg) */
        fprintf(f, "*NSET, NSET=NEND%d\n", end);
        for (k = d.pl; k <= d.pl + d.pb; k++)
            for (i = 0; i <= d.pr; i++) fprintf(f, "%ld\n", mg_disc_pad_node(&d, i, end ? d.pt : 0, k));
        fprintf(f, "*SURFACE, TYPE=NODE, NAME=SEND%d\nNEND%d\n", end, end);
    }
    fprintf(f, "*NODE\n"
               "900000, %.15g, %.15g, %.15g\n900001, %.15g, %.15g, %.15g\n"   /* ears */
               "900010, %.15g, %.15g, %.15g\n900011, %.15g, %.15g, %.15g\n"   /* abutments */
               "900020, %.15g, %.15g, %.15g\n900021, %.15g, %.15g, %.15g\n",  /* push and pull drivers */
            rc * cos(half), -rc * sin(half), zb, rc * cos(half), rc * sin(half), zb,
            rc * cos(half), -rc * sin(half), zb, rc * cos(half), rc * sin(half), zb,
            rc * cos(half), rc * sin(half) - 0.05, zb, rc * cos(half) + 0.05, rc * sin(half), zb);
    fprintf(f, "*COUPLING, CONSTRAINT NAME=ear0, REF NODE=900000, SURFACE=SEND0\n*DISTRIBUTING\n"
               "*COUPLING, CONSTRAINT NAME=ear1, REF NODE=900001, SURFACE=SEND1\n*DISTRIBUTING\n"
               "*ELEMENT, TYPE=CONN3D2, ELSET=E_EARS\n990000, 900000, 900010\n990001, 900001, 900011\n"
               "*CONNECTOR SECTION, ELSET=E_EARS, BEHAVIOR=B_EAR\nBUSHING\n*CONNECTOR BEHAVIOR, NAME=B_EAR\n"
               "*CONNECTOR ELASTICITY, COMPONENT=1\n1.0e6\n*CONNECTOR ELASTICITY, COMPONENT=2\n3.0e7\n"
               "*CONNECTOR ELASTICITY, COMPONENT=3\n3.0e7\n"
               "*ELEMENT, TYPE=SPRINGA, ELSET=EPUSH\n990010, 900020, 900001\n*SPRING, ELSET=EPUSH\n\n1.0e5\n"
               "*ELEMENT, TYPE=SPRINGA, ELSET=EPULL\n990011, 900021, 900001\n*SPRING, ELSET=EPULL\n\n1.0e6\n"
               "*NSET, NSET=NABUT\n900010, 900011\n"
               "*BOUNDARY\n900020, 1, 1\n900020, 2, 2, %.17g\n900020, 3, 6\n"
               "900021, 1, 1, %.17g\n900021, 2, 6\n", Ut, Ux);
    fclose(f);
    snprintf(cfg, sizeof cfg,
             "mesh: {inp: ears.inp}\nboundary:\n  - {nset: NHUB, dofs: [1, 3]}\n  - {nset: NABUT, dofs: [1, 6]}\n"
             "sets: {disc_contact_surface: SDISC, pad_contact_surface: SPAD, pressure_surface: SPADTOP}\n"
             "brake: {pressure_MPa: 0.001}\ncontact: {penalty_Pa_per_m: 1.0e13, search_m: 0.001}\n"
             "disc: {axis_point_m: [0, 0, 0], axis_direction: [0, 0, 1]}\n"
             "joints: {ears: {model: contact}}\ncea: {mu: [0.3], modes: 4, f_max_hz: 100}\n");
    snprintf(mus, sizeof mus, "joints.ears.friction_coefficient=%.17g", mu);
    sets[0] = mus;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load(th_write(dir, "ears.yaml", cfg), (const char *const *)sets, 1, &s, &e), SQ_OK,
                 "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(s.ears.n, 2);
    cr_assert_eq(fe_cea_study_static(&s, &r, NULL, 0, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    first = r.cs.np;
    for (k = 0; k < r.njcs; k++) {
        if (r.jcs_joint[k] == 2) set = k;
        else if (set < 0) first += r.jcs[k].np;
    }
    cr_assert(set >= 0 && r.jcs[set].np == 2, "the ears' contact set");
    *others_closed = 0;
    *N = *Fx = 0;
    *stuck = 0;
    for (q = 0; q < 2; q++) {
        int g = first + q;
        const double *x = s.base.mesh->x + 3 * r.jcs[set].pairs[q].slave;
        if (x[1] < 0) { *others_closed += r.contact.active[g]; continue; }
        cr_assert(r.contact.active[g], "the pushed ear is open");
        *N = r.contact.force[g];
        *Fx = -r.contact.traction[g][0]; /* the abutment's friction on the ear, against the pull */
        *stuck = r.contact.stick[g];
        e1 = r.jcs[set].pairs[q].slave;
    }
    cr_assert(e1 >= 0);
    *u = r.contact.u[6 * e1];
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

Test(joints, an_ear_sticks_on_its_abutment_below_mu_n_and_slips_by_the_closed_form_amount_above, .timeout = 120)
{
    const double mu = 0.3, kp = 1e6, kx = 1e6, ks = 0.82 * 3e7, N0 = 1e5 * 0.01;
    double u, F, N, ug, Fg, Ng, Ux, closed_form;
    int stuck, stuckg, other, otherg;
    /* below the limit: k_p U_x = 0.5 mu N */
    Ux = 0.5 * mu * N0 / kp;
    ear_case(mu, Ux, &u, &F, &N, &stuck, &other);
    ear_case(2.0, Ux, &ug, &Fg, &Ng, &stuckg, &otherg);
    cr_expect(fabs(N - N0) < 0.01 * N0, "the pushed ear bears %.6g N (spring %.6g N)", N, N0);
    cr_expect(other == 0 && otherg == 0, "the far ear stays open");
    cr_expect(stuck && stuckg, "below mu N the ear sticks (%d, glued %d)", stuck, stuckg);
    cr_expect(fabs(u - ug) < 1e-9 * fabs(ug), "stuck: the ear at %.12g m, glued %.12g m", u, ug);
    closed_form = kp * Ux / (kp + kx + ks);
    cr_expect(fabs(u - closed_form) < 1e-4 * closed_form, "stuck: the ear moves %.6g m, elastic k_p U / (k_p + k_x + k_s) = %.6g m",
              u, closed_form);
    cr_expect(F < mu * N && fabs(F - ks * u) < 0.01 * F, "stuck: friction %.6g N = k_s u %.6g N, below mu N %.6g N", F, ks * u, mu * N);
    /* above it: k_p U_x = 3 mu N */
    Ux = 3 * mu * N0 / kp;
    ear_case(mu, Ux, &u, &F, &N, &stuck, &other);
    cr_expect(!stuck, "above mu N the ear still sticks");
    cr_expect(fabs(F - mu * N) < 1e-6 * mu * N, "slipping: friction %.9g N, mu N = %.9g N", F, mu * N);
    closed_form = (kp * Ux - mu * N) / (kp + kx);
    cr_expect(fabs(u - closed_form) < 1e-4 * closed_form, "slipping: the ear moves %.6g m, closed form (k_p U - mu N) / (k_p + k_x) = %.6g m",
              u, closed_form);
}
