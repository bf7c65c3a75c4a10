/* test_knuckle.c: one knuckle in both models -- the FE knuckle mesh condensed onto its
 * connection points is the MBD's flexible knuckle; imposing the MBD's knuckle-frame elastic
 * displacements on the FE knuckle alone (wheel centre held) gives reactions equal to the MBD's
 * joint wrenches on the knuckle (seed 001 conclusion 1). */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge/br.h"
#include "fe/fe.h"
#include "helpers.h"
#include "mbd_helpers.h"

#define KNUCKLE "data/meshes/knuckle.inp"

static const char *const pts[6] = {"wheel_centre", "lca_outer", "tierod_outer", "strut_knuckle",
                                   "caliper_mount_upper", "caliper_mount_lower"};

/* The vehicle config with the condensed knuckle of file, and the axle input of its case name at
 * steering-wheel angle swa (deg). */
static mbd_config knuckle_vehicle(const char *file, const char *name, double swa, mbd_axle_input *in)
{
    char set[1400];
    const char *sets[1] = {set};
    mbd_config cfg;
    mbd_state st;
    int k;
    snprintf(set, sizeof set, "suspension.flexible.knuckle.condensed_file=%s", file);
    cfg = th_vehicle_load(sets, 1);
    k = mbd_case_find(&cfg, name);
    cr_assert(k >= 0, "no case %s", name);
    cr_assert_eq(mbd_vehicle_steady(&cfg, &cfg.cases[k], &st, NULL), SQ_OK);
    mbd_axle_input_of(&st, swa, in);
    return cfg;
}

Test(knuckle, fe_reactions_match_the_mbd_wrenches, .timeout = 180)
{
    char dbuf[1024], file[1200], msg[1024];
    fe_mesh *m = NULL;
    br_condensed c;
    mbd_config cfg;
    mbd_axle_input in;
    mbd_axle_result r;
    sq_error e;
    int i, mp[6];
    double Rk[9];
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(KNUCKLE, &m, &e), SQ_OK, "%s (run make first: the mesh is built)", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_condense(m, pts, 6, NULL, 0, &c, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    snprintf(file, sizeof file, "%s/knuckle.condensed", th_tmpdir("knuckle", dbuf));
    cr_assert_eq(br_condensed_write(file, &c, KNUCKLE, NULL), SQ_OK);
    br_condensed_free(&c);
    /* the MBD with this knuckle: the seed's 480 deg case */
    cfg = knuckle_vehicle(file, "right_480_measured", -480, &in);
    cr_assert_eq(mbd_axle_equilibrium(&cfg, &in, &r, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    sq_rotvec_to_matrix(r.side[0].knuckle_rot, Rk);
    for (i = 0; i < 6; i++) {
        int q;
        mp[i] = -1;
        for (q = 0; q < MBD_NPOINTS; q++)
            if (!strcmp(mbd_point_names[q], pts[i])) mp[i] = q;
        cr_assert(mp[i] >= 0);
    }
    { /* FE: hold the wheel centre, impose the knuckle-frame elastic motion of the other five */
        fe_bc_extra bc[36];
        fe_dofmap *map = NULL;
        fe_static_result sr;
        int nb = 0;
        for (i = 0; i < 6; i++) {
            const fe_coupling *cp = fe_mesh_coupling(m, pts[i]);
            double ul[3], tl[3];
            int a, d;
            cr_assert_not_null(cp);
            for (a = 0; a < 3; a++) { /* R^T: vehicle -> knuckle design frame */
                ul[a] = Rk[a] * r.side[0].u_el[mp[i]][0] + Rk[3 + a] * r.side[0].u_el[mp[i]][1] + Rk[6 + a] * r.side[0].u_el[mp[i]][2];
                tl[a] = Rk[a] * r.side[0].rot_el[mp[i]][0] + Rk[3 + a] * r.side[0].rot_el[mp[i]][1] + Rk[6 + a] * r.side[0].rot_el[mp[i]][2];
            }
            for (d = 0; d < 6; d++) {
                bc[nb].nset = NULL;
                bc[nb].node_label = m->nlabel[cp->ref];
                bc[nb].first = bc[nb].last = d + 1;
                bc[nb].value = i == 0 ? 0 : (d < 3 ? ul[d] : tl[d - 3]);
                nb++;
            }
        }
        cr_assert_eq(fe_dofmap_build(m, bc, nb, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_static_solve(m, map, NULL, &sr, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        for (i = 1; i < 6; i++) { /* reaction at the point vs the MBD's wrench on the knuckle (knuckle frame) */
            const fe_coupling *cp = fe_mesh_coupling(m, pts[i]);
            const double *rf = sr.reaction + 6 * cp->ref;
            double W[3], nw, nd = 0;
            int a;
            for (a = 0; a < 3; a++) W[a] = 0;
            {
                /* the wrench the flexible-knuckle solve used (joint loads, strut clamp, brake pair) */
                double Wv[3];
                int q = mp[i];
                memcpy(Wv, r.side[0].flex_load[q], sizeof Wv);
                for (a = 0; a < 3; a++) W[a] = Rk[a] * Wv[0] + Rk[3 + a] * Wv[1] + Rk[6 + a] * Wv[2];
            }
            nw = sq_v3_norm(W);
            for (a = 0; a < 3; a++) nd += (rf[a] - W[a]) * (rf[a] - W[a]);
            cr_log_info("%s: FE reaction |%.1f| N, MBD wrench |%.1f| N", pts[i], sq_v3_norm(rf), nw);
            cr_expect(sqrt(nd) < 0.05 * nw + 1e-6, "%s: FE reaction (%g, %g, %g) vs MBD (%g, %g, %g) N", pts[i],
                      rf[0], rf[1], rf[2], W[0], W[1], W[2]);
        }
        fe_static_result_free(&sr);
        fe_dofmap_free(&map);
    }
    mbd_config_free(&cfg);
    fe_mesh_free(&m);
}

/* The sorted node coordinates of an element set's nodes. */
static int cmp3(const void *a, const void *b)
{
    const double *x = a, *y = b;
    int k;
    for (k = 0; k < 3; k++)
        if (fabs(x[k] - y[k]) > 1e-9) return x[k] < y[k] ? -1 : 1;
    return 0;
}

static double *set_nodes(const fe_mesh *m, const char *elset, fe_int *n)
{
    const fe_set *s = fe_mesh_elset(m, elset);
    unsigned char *mark = sq_calloc((size_t)m->nn, 1);
    double *x;
    fe_int i, k, q = 0;
    cr_assert(s && mark);
    for (i = 0; i < s->n; i++)
        for (k = m->eptr[s->items[i]]; k < m->eptr[s->items[i] + 1]; k++) mark[m->conn[k]] = 1;
    for (i = 0; i < m->nn; i++) q += mark[i];
    x = sq_malloc((size_t)(3 * q) * sizeof *x);
    for (i = 0, q = 0; i < m->nn; i++)
        if (mark[i]) memcpy(x + 3 * q++, m->x + 3 * i, 3 * sizeof *x);
    qsort(x, (size_t)q, 3 * sizeof *x, cmp3);
    sq_free(mark);
    *n = q;
    return x;
}

/* One knuckle in both models: the knuckle the MBD condenses (knuckle.inp) and the default (medium)
 * corner's knuckle are one Gmsh mesh of knuckle_body.geo -- the same nodes to 1e-9 m; and the
 * knuckle at the coarse corner's size (knuckle_coarse.inp, for the coupled coarse corner's check)
 * is the coarse corner's knuckle. */
Test(knuckle, the_condensed_knuckle_is_the_corners_knuckle, .timeout = 120)
{
    static const char *const pair[2][2] = {{KNUCKLE, "data/meshes/corner_medium.inp"},
                                           {"data/meshes/knuckle_coarse.inp", "data/meshes/corner_coarse.inp"}};
    int p;
    for (p = 0; p < 2; p++) {
        fe_mesh *a = NULL, *b = NULL;
        fe_int na, nb, i;
        double *xa, *xb, worst = 0;
        sq_error e;
        char msg[512];
        sq_error_clear(&e);
        cr_assert_eq(fe_mesh_read_inp(pair[p][0], &a, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_mesh_read_inp(pair[p][1], &b, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        xa = set_nodes(a, "KNUCKLE", &na);
        xb = set_nodes(b, "KNUCKLE", &nb);
        cr_assert_eq(na, nb, "%s: %lld vs %lld knuckle nodes", pair[p][0], (long long)na, (long long)nb);
        for (i = 0; i < 3 * na; i++) worst = fmax(worst, fabs(xa[i] - xb[i]));
        cr_expect(worst < 1e-9, "%s: knuckle nodes differ by %g m", pair[p][0], worst);
        sq_free(xa);
        sq_free(xb);
        fe_mesh_free(&a);
        fe_mesh_free(&b);
    }
}

/* A two-node free part (wheel_centre and `other`, joined by springs of 1e8 N/m, 1e5 N m/rad)
 * written as a condensed file at path. */
static void two_node_file(const char *path, const char *other)
{
    br_condensed c;
    int i;
    cr_assert_eq(br_condensed_alloc(&c, 2), SQ_OK);
    snprintf(c.names[0], sizeof c.names[0], "wheel_centre");
    snprintf(c.names[1], sizeof c.names[1], "%s", other);
    for (i = 0; i < 12; i++) {
        double kk = i % 6 < 3 ? 1e8 : 1e5;
        c.K[i * 12 + i] = kk;
        c.K[i * 12 + (i + 6) % 12] = -kk;
    }
    cr_assert_eq(br_condensed_write(path, &c, NULL, NULL), SQ_OK);
    br_condensed_free(&c);
}

/* C (6x6) = K^-1 */
static void invert6(const double *K, double *C)
{
    double A[36];
    sq_error e;
    int i;
    memcpy(A, K, sizeof A);
    memset(C, 0, 36 * sizeof *C);
    for (i = 0; i < 6; i++) C[7 * i] = 1;
    sq_error_clear(&e);
    cr_assert_eq(sq_dense_solve(6, 6, A, C, &e), SQ_OK);
}

/* Issue 14: the links on a flexible knuckle (mbd_links_on_knuckle), the wheel-centre compliance an
 * FE corner on the same links with the same knuckle must give. Independent references:
 * - the FE knuckle 1e4 times stiffer gives the links on a rigid knuckle (mbd_links_rigid: the sum
 *   of the links' T^T K T about the wheel centre) to 1e-3 in every diagonal entry on both sides --
 *   the file's turn into the vehicle frame, its mirror for the right side and the load carried
 *   from the MBD's wheel centre to the file's node (20 mm outboard) change nothing a rigid body
 *   would not;
 * - the axle is mirror-symmetric: left and right agree (1e-3) with the real knuckle and the beam frame;
 * - each flexible knuckle is more compliant than the rigid one, the FE knuckle (arms of 22-32 mm
 *   diameter) more than the beam frame (I = 2e5 mm^4); measured (the links without their beams):
 *   fore-aft 0.587 (rigid), 0.719 (beam), 1.039 mm/kN (FE), lateral 0.214, 0.305, 0.515;
 * - a file without a link's point is refused naming it. */
Test(knuckle, the_links_on_the_flexible_knuckle, .timeout = 300)
{
    char dbuf[1024], file[1200], stiff[1200], part[1200], msg[1024], set[1400];
    const char *sets[1] = {set};
    fe_mesh *m = NULL;
    br_condensed c;
    mbd_config cfg;
    mbd_kc kc;
    mbd_axle_input in;
    sq_error e;
    double C[3][2][36];
    int i, s, k, d;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(KNUCKLE, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_condense(m, pts, 6, NULL, 0, &c, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    th_tmpdir("knuckle_links", dbuf);
    snprintf(file, sizeof file, "%s/knuckle.condensed", dbuf);
    snprintf(stiff, sizeof stiff, "%s/stiff.condensed", dbuf);
    snprintf(part, sizeof part, "%s/part.condensed", dbuf);
    cr_assert_eq(br_condensed_write(file, &c, KNUCKLE, NULL), SQ_OK);
    for (i = 0; i < 36 * c.nref * c.nref; i++) c.K[i] *= 1e4;
    cr_assert_eq(br_condensed_write(stiff, &c, KNUCKLE, NULL), SQ_OK);
    br_condensed_free(&c);
    fe_mesh_free(&m);
    cfg = th_vehicle_load(NULL, 0);
    cr_assert_eq(mbd_kc_run(&cfg, &kc, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    memset(&in, 0, sizeof in);
    in.F[0][2] = in.F[1][2] = kc.wheel_load;
    for (s = 0; s < 2; s++) {
        mbd_links L;
        double K6[36], Cr[36];
        cr_assert_eq(mbd_axle_links(&cfg, &in, s, 0, &L, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        mbd_links_rigid(&L, L.wc, K6);
        invert6(K6, Cr);
        for (k = 0; k < 3; k++) { /* the beam frame, the FE knuckle, the stiff FE knuckle */
            sq_free(cfg.susp.knuckle_condensed);
            cfg.susp.knuckle_condensed = k ? sq_strdup(k == 1 ? file : stiff) : NULL;
            cr_assert_eq(mbd_links_on_knuckle(&cfg, &L, C[k][s], &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        }
        for (d = 0; d < 6; d++) {
            double a = C[2][s][7 * d], b = Cr[7 * d];
            cr_expect(fabs(a / b - 1) < 1e-3, "side %d, entry %d: the stiff knuckle %g against the rigid %g", s, d, a, b);
            cr_expect(C[0][s][7 * d] > b && C[1][s][7 * d] > C[0][s][7 * d] * (d == 2 ? 0.999 : 1),
                      "side %d, entry %d: rigid %g, beam %g, FE %g", s, d, b, C[0][s][7 * d], C[1][s][7 * d]);
        }
        cr_log_info("side %d: fore-aft rigid %.4f, beam %.4f, FE %.4f mm/kN; lateral %.4f, %.4f, %.4f; vertical rate "
                    "%.2f, %.2f, %.2f N/mm", s, Cr[0] * 1e6, C[0][s][0] * 1e6, C[1][s][0] * 1e6, Cr[7] * 1e6,
                    C[0][s][7] * 1e6, C[1][s][7] * 1e6, 1e-3 / Cr[14], 1e-3 / C[0][s][14], 1e-3 / C[1][s][14]);
        if (s == 1) { /* a file without the tie rod's point */
            two_node_file(part, "lca_outer");
            sq_free(cfg.susp.knuckle_condensed);
            cfg.susp.knuckle_condensed = sq_strdup(part);
            sq_error_clear(&e);
            cr_expect_eq(mbd_links_on_knuckle(&cfg, &L, Cr, &e), SQ_ERR_INPUT);
            sq_error_format(&e, msg, sizeof msg);
            cr_expect(strstr(msg, "part.condensed: tierod_outer, expected a node of this name: the condensed knuckle "
                                  "has no node for this link's point") != NULL, "%s", msg);
        }
    }
    for (k = 0; k < 2; k++)
        for (d = 0; d < 6; d++)
            cr_expect(fabs(C[k][1][7 * d] / C[k][0][7 * d] - 1) < 1e-3, "%s, entry %d: left %g, right %g",
                      k ? "FE" : "beam", d, C[k][0][7 * d], C[k][1][7 * d]);
    { /* squeal kc's report of it (mbd_kc_flexible) */
        snprintf(set, sizeof set, "suspension.flexible.knuckle.condensed_file=%s", file);
        mbd_config_free(&cfg);
        cfg = th_vehicle_load(sets, 1);
        cr_assert_eq(mbd_kc_flexible(&cfg, &kc, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_expect(kc.flex_done && kc.flex_condensed);
        cr_expect(kc.flex_long_compliance[0] > C[1][0][0], "the links' beams in series: %g against %g",
                  kc.flex_long_compliance[0], C[1][0][0]);
        cr_log_info("kc, flexible parts: vertical rate %.2f N/mm, fore-aft %.4f, lateral %.4f mm/kN",
                    kc.flex_vertical_rate[0] * 1e-3, kc.flex_long_compliance[0] * 1e6, kc.flex_lat_compliance[0] * 1e6);
    }
    mbd_config_free(&cfg);
}

/* Issue 17: a condensed knuckle whose nodes are not the suspension's points is refused, naming
 * the node (the two-node free part of test_bridge's condensed checks, one node misnamed). */
Test(knuckle, a_condensed_knuckle_with_a_foreign_node_is_refused, .timeout = 120)
{
    char dbuf[1024], file[1200], msg[1024];
    mbd_config cfg;
    mbd_axle_input in;
    mbd_axle_result r;
    sq_error e;
    snprintf(file, sizeof file, "%s/foreign.condensed", th_tmpdir("knuckle_foreign", dbuf));
    two_node_file(file, "knuckle_boss");
    cfg = knuckle_vehicle(file, "straight", 0, &in);
    sq_error_clear(&e);
    cr_expect_eq(mbd_axle_equilibrium(&cfg, &in, &r, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "foreign.condensed: knuckle_boss, expected a connection-point name: node of the condensed "
                          "knuckle is not a suspension point") != NULL, "%s", msg);
    mbd_config_free(&cfg);
}
