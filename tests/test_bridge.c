/* test_bridge.c: the MBD -> FE bridge -- a pure rigid motion of the knuckle gives zero
 * knuckle-frame displacements (1e-12), the file round-trips, and bad files are rejected with the
 * line or the point named. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bridge/br.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include "mbd_helpers.h"
#include "pipeline/pl.h"

static br_case rigid_case(void)
{
    br_case c;
    const double th[3] = {0.03, -0.08, -0.456}, t[3] = {0.004, -0.002, 0.006};
    double R[9];
    mbd_config cfg;
    int side, p, k;
    memset(&c, 0, sizeof c);
    cfg = th_vehicle_load(NULL, 0);
    sq_rotvec_to_matrix(th, R);
    snprintf(c.name, sizeof c.name, "rigid");
    snprintf(c.loads_source, sizeof c.loads_source, "model");
    for (side = 0; side < 2; side++)
        for (p = 0; p < MBD_NPOINTS; p++) {
            br_point *q = &c.pts[c.np++];
            snprintf(q->name, sizeof q->name, "%s", mbd_point_names[p]);
            q->side = side;
            for (k = 0; k < 3; k++) q->x0[k] = cfg.susp.p[p][k] * (k == 1 && side ? -1 : 1);
            for (k = 0; k < 3; k++) /* x1 = R x0 + t */
                q->u[k] = R[3 * k] * q->x0[0] + R[3 * k + 1] * q->x0[1] + R[3 * k + 2] * q->x0[2] + t[k] - q->x0[k];
            memcpy(q->rot, th, sizeof th);
        }
    mbd_config_free(&cfg);
    return c;
}

Test(bridge, rigid_knuckle_motion_gives_zero_knuckle_frame_displacements)
{
    br_case c = rigid_case();
    int i, k;
    double umax = 0, scale = 0;
    cr_assert_eq(br_knuckle_frame(&c, NULL), SQ_OK);
    for (i = 0; i < c.np; i++)
        for (k = 0; k < 3; k++) {
            umax = fmax(umax, fabs(c.pts[i].uk[k]));
            scale = fmax(scale, fabs(c.pts[i].u[k]));
            cr_expect(fabs(c.pts[i].rotk[k]) < 1e-12, "%s rotation %g", c.pts[i].name, c.pts[i].rotk[k]);
        }
    cr_expect(umax < 1e-12 * scale, "knuckle-frame displacement %g m (scale %g m)", umax, scale);
}

Test(bridge, file_round_trips)
{
    char dbuf[1024], path[1200];
    br_case c = rigid_case(), *back = NULL;
    int n, i, k;
    snprintf(path, sizeof path, "%s/b.bridge", th_tmpdir("bridge", dbuf));
    cr_assert_eq(br_knuckle_frame(&c, NULL), SQ_OK);
    cr_assert_eq(br_write(path, &c, 1, NULL), SQ_OK);
    cr_assert_eq(br_read(path, &back, &n, NULL), SQ_OK);
    cr_assert_eq(n, 1);
    cr_assert_eq(back[0].np, c.np);
    for (i = 0; i < c.np; i++)
        for (k = 0; k < 3; k++) {
            cr_expect(fabs(back[0].pts[i].u[k] - c.pts[i].u[k]) < 1e-12);
            cr_expect(fabs(back[0].pts[i].rot[k] - c.pts[i].rot[k]) < 1e-11);
        }
    sq_free(back);
}

struct bad { const char *text, *expect; };
#define HEAD "format squeal.bridge/1\nunits mm rad N N*m\nframe ISO8855-vehicle\n"
#define PT " 5 725 290 0 0 1 0 0 0 0 0 1 0 0 0\n"
static const struct bad bad_files[] = {
    {"format squeal.bridge/2\n", "b.bridge:1: format squeal.bridge/2 is newer than this program reads"},
    {"format squeal.bridge/1\nunits m rad N N*m\n", "b.bridge:2: units must be 'mm rad N N*m'"},
    {HEAD "case c1 0 model\npoint left knuckle_boss" PT "end\n", "b.bridge:5: point knuckle_boss is not a connection point"},
    {HEAD "case c1 0 model\npoint left lca_outer 1 2\nend\n", "b.bridge:5: point: expected left|right, name and 15 numbers"},
    {HEAD "case c1 0 model\npoint left lca_outer" PT, "the file ends inside a case"},
    {HEAD "case c1 0 guessed\nend\n", "b.bridge:4: case: expected name"},
    {HEAD "case c1 0 model\nwrench left 1 2 3\nend\n", "b.bridge:5: unknown line 'wrench'"},
    /* issue 17's reproducers: each read as a result before (exit 0) */
    {HEAD "case c1 nan model\nend\n", "b.bridge:4: case c1: steering-wheel angle nan deg is not within +-900 deg"},
    {HEAD "case c1 0 model\npoint left lca_outer 5 725 290 0 0 1 0 0 0 0 0 5000 0 0 0\nend\n",
     "b.bridge:5: point lca_outer: its knuckle-frame displacement ku z = 5000 mm is beyond the +-1000 mm"},
    {HEAD "case c1 0 model\npoint left lca_outer 5 725 290 0 0 1 0 0 0 0 0 1 0 nan 0\nend\n",
     "b.bridge:5: point lca_outer: its knuckle-frame rotation kr is not a number"},
    {HEAD "case c1 0 model\npoint left lca_outer" PT "point left lca_outer" PT "end\n",
     "b.bridge:6: point lca_outer (left side) is twice in case c1"},
    {HEAD "case c1 0 model\nend\ncase c1 10 model\nend\n", "b.bridge:6: case c1 is in the file twice"},
    {HEAD "case ../c1 0 model\nend\n", "b.bridge:4: case name '../c1': letters, digits"},
    {"format squeal.bridge/1\nunits mm rad N N*m\nframe not-ISO8855-vehicle\n", "b.bridge:3: frame must be 'frame ISO8855-vehicle'"},
    {"format squeal.bridge/1\nunits mm rad N N*m\nframe ISO8855-vehicle rotated\n", "b.bridge:3: frame must be"},
    {HEAD "case c1 0 model\nload left nan 0 0 0 0 0\nend\n", "b.bridge:5: load left: value 1 (nan) is not a number within +-1e+06"},
    {HEAD "case c1 0 model\nload left 0 0 3000 0 0 0 7\nend\n", "b.bridge:5: load: expected left|right and six numbers"},
    {HEAD "case c1 0 model\nlo\001ad left 0 0 0 0 0 0\nend\n", "b.bridge:5:3: a control byte (0x01) in a text file"},
};

Test(bridge, bad_files_are_rejected_with_the_line)
{
    size_t i;
    for (i = 0; i < sizeof bad_files / sizeof bad_files[0]; i++) {
        char dbuf[1024], msg[1024];
        const char *path = th_write(th_tmpdir("badbridge", dbuf), "b.bridge", bad_files[i].text);
        char p2[1200];
        br_case *cs = NULL;
        int n;
        sq_error e;
        snprintf(p2, sizeof p2, "%s", path);
        sq_error_clear(&e);
        cr_expect_eq(br_read(p2, &cs, &n, &e), SQ_ERR_INPUT, "file %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, bad_files[i].expect) != NULL, "file %zu:\n  got      %s\n  expected %s", i, msg, bad_files[i].expect);
        sq_free(cs);
    }
}

/* A side of links with every number distinct (K symmetric positive definite: diagonal dominant). */
static void some_links(mbd_links *l, int side, double v)
{
    int q, i, j;
    memset(l, 0, sizeof *l);
    l->side = side;
    l->flexible = side;
    for (i = 0; i < 3; i++) l->wc[i] = 0.1 * (i + 1) + v;
    for (i = 0; i < 6; i++) l->load[i] = 1000.0 / 3 * (i + 1) - v;
    for (q = 0; q < MBD_NLINKS; q++) {
        mbd_link *k = &l->link[q];
        k->point = q == 0 ? MBD_P_LCA_OUTER : q == 1 ? MBD_P_TIEROD_OUTER : MBD_P_STRUT_KNUCKLE;
        k->ndof = q == 2 ? 6 : 3;
        for (i = 0; i < 3; i++) k->x[i] = 0.01 * (q + 1) + i / 7.0;
        for (i = 0; i < k->ndof; i++) {
            k->u0[i] = 1e-3 / (i + 2 + q);
            k->f0[i] = -100.0 / 7 * (i + 1) + q;
            for (j = 0; j <= i; j++)
                k->K[k->ndof * i + j] = k->K[k->ndof * j + i] = i == j ? 1e7 / 3 * (i + 1) : 1e5 / (i + j + 1) + v;
        }
        for (i = 0; i < 3; i++) {
            for (j = 0; j <= i; j++) k->M[3 * i + j] = k->M[3 * j + i] = i == j ? (q + 1) / 3.0 + v : 0.01 / (i + j + 1);
        }
    }
}

#define SHEAD_V1 "format squeal.suspension/1\nunits SI\nframe ISO8855-vehicle\n"
#define SHEAD "format squeal.suspension/2\nunits SI\nframe ISO8855-vehicle\n"
#define SWHEEL "side left rigid\nwheel_centre 0 0.7 0.3\nwheel_load 0 0 4000 0 0 0\n"
#define SBALL_V1(name) "link " name " 3\nposition 0 0.6 0.1\nmotion 0 0 0.01\nwrench 1 2 3\nrow 1e6 0 0\nrow 0 1e6 0\nrow 0 0 1e6\n"
#define SCLAMP_V1                                                                                                \
    "link strut_knuckle 6\nposition 0 0.6 0.4\nmotion 0 0 0 0 0 0\nwrench 0 0 -4000 0 0 0\nrow 1 0 0 0 0 0\n"     \
    "row 0 1 0 0 0 0\nrow 0 0 1 0 0 0\nrow 0 0 0 1 0 0\nrow 0 0 0 0 1 0\nrow 0 0 0 0 0 1\n"
#define SMASS "mass 1 0 0 0 1 0 0 0 1\n"
#define SBALL(name)                                                                                              \
    "link " name " 3\nposition 0 0.6 0.1\nmotion 0 0 0.01\nwrench 1 2 3\n" SMASS "row 1e6 0 0\nrow 0 1e6 0\nrow 0 0 1e6\n"
#define SCLAMP                                                                                                   \
    "link strut_knuckle 6\nposition 0 0.6 0.4\nmotion 0 0 0 0 0 0\nwrench 0 0 -4000 0 0 0\n" SMASS "row 1 0 0 0 0 0\n" \
    "row 0 1 0 0 0 0\nrow 0 0 1 0 0 0\nrow 0 0 0 1 0 0\nrow 0 0 0 0 1 0\nrow 0 0 0 0 0 1\n"

/* squeal.suspension/2 (bridge/README.md): %.17g round trips every number exactly, the links'
 * masses too; a /1 file (no masses) reads as massless links. */
Test(bridge, suspension_file_round_trips)
{
    char dbuf[1024], path[1200];
    br_suspension c[2], *back = NULL;
    int n, s, q, i;
    memset(c, 0, sizeof c);
    snprintf(c[0].name, sizeof c[0].name, "straight");
    snprintf(c[1].name, sizeof c[1].name, "right_480");
    c[1].steering_wheel_angle_deg = -480;
    some_links(&c[0].side[0], 0, 0.5);
    c[0].have[0] = 1;
    some_links(&c[1].side[0], 0, 1.5);
    some_links(&c[1].side[1], 1, 2.5);
    c[1].have[0] = c[1].have[1] = 1;
    snprintf(path, sizeof path, "%s/a.suspension", th_tmpdir("suspension", dbuf));
    cr_assert_eq(br_suspension_write(path, c, 2, NULL), SQ_OK);
    cr_assert_eq(br_suspension_read(path, &back, &n, NULL), SQ_OK);
    cr_assert_eq(n, 2);
    cr_expect(br_suspension_find(back, n, "right_480") == &back[1] && !br_suspension_find(back, n, "left_480"));
    cr_expect_eq(back[1].steering_wheel_angle_deg, -480);
    cr_expect(back[0].have[0] && !back[0].have[1] && back[1].have[0] && back[1].have[1]);
    for (s = 0; s < 3; s++) {
        const mbd_links *a = &c[s > 0].side[s > 1], *b = &back[s > 0].side[s > 1];
        cr_expect_eq(a->flexible, b->flexible);
        cr_expect(!memcmp(a->wc, b->wc, sizeof a->wc) && !memcmp(a->load, b->load, sizeof a->load));
        for (q = 0; q < MBD_NLINKS; q++) {
            const mbd_link *x = &a->link[q], *y = &b->link[q];
            cr_expect_eq(x->point, y->point);
            cr_expect_eq(x->ndof, y->ndof);
            cr_expect(!memcmp(x->x, y->x, sizeof x->x));
            for (i = 0; i < x->ndof; i++) cr_expect(x->u0[i] == y->u0[i] && x->f0[i] == y->f0[i], "link %d value %d", q, i);
            for (i = 0; i < x->ndof * x->ndof; i++) cr_expect(x->K[i] == y->K[i], "link %d K %d", q, i);
            for (i = 0; i < 9; i++) cr_expect(x->M[i] == y->M[i] && (i % 4 || x->M[i] > 0), "link %d M %d", q, i);
        }
    }
    br_suspension_free(&back);
    { /* the first version: the same case without its mass lines */
        const char *v1 = th_write(dbuf, "v1.suspension", SHEAD_V1 "case c1 0\n" SWHEEL SBALL_V1("lca_outer") SBALL_V1("tierod_outer") SCLAMP_V1 "end\n");
        char p1[1200];
        snprintf(p1, sizeof p1, "%s", v1);
        cr_assert_eq(br_suspension_read(p1, &back, &n, NULL), SQ_OK);
        for (q = 0; q < MBD_NLINKS; q++)
            for (i = 0; i < 9; i++) cr_expect(back[0].side[0].link[q].M[i] == 0, "a /1 link %d with a mass", q);
        br_suspension_free(&back);
    }
}

static const struct bad bad_suspensions[] = {
    {"format squeal.suspension/3\n", "a.suspension:1:8: format, expected squeal.suspension/2: a newer format than this program reads"},
    {"format squeal.bridge/1\n", "a.suspension:1:1: format, expected format squeal.suspension/2: the first line must name the format"},
    {SHEAD "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nrow 1 0 0\n",
     "a.suspension:12:1: row, expected position, motion, wrench, mass: the link is not whole (position, motion, wrench, mass, then"},
    {SHEAD "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nmass 1 0.5 0 0 1 0 0 0 1\n",
     "a.suspension:12: lca_outer mass[1][2], expected a symmetric matrix: 0.5 against 0 the other side"},
    {SHEAD "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nmass 1 0 0 0 -1 0 0 0 1\n",
     "a.suspension:12: lca_outer mass, expected a positive semi-definite mass: an eigenvalue -1 kg"},
    {SHEAD "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nmass 1 0 0 0 1 0 0 0\n",
     "a.suspension:12:21: mass, expected the link's mass at its point, 3x3 row-major, kg (within 1e3): too few numbers"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nmass 1 0 0 0 1 0 0 0 1\n",
     "a.suspension:12:1: mass, expected row: the link is not whole"},
    {SHEAD_V1 "case c1 0\n" SWHEEL SBALL_V1("lca_outer") SBALL_V1("tierod_outer") "end\n",
     "a.suspension:22:1: end, expected a side with its three links: a case ends before its sides are whole"},
    {SHEAD_V1 "case c1 0\n" SWHEEL SBALL_V1("lca_outer") SBALL_V1("lca_outer"),
     "a.suspension:15:6: link, expected each link once a side: a second block of this link"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 6\n", "a.suspension:8:16: link, expected 3 (a ball joint): the link's DOF count"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link knuckle_boss 3\n", "a.suspension:8:6: link, expected link lca_outer|tierod_outer|strut_knuckle NDOF: not a link"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6\n", "a.suspension:9:15: position, expected x y z, m (within 10 m): too few numbers"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 nan 0.1\n", "a.suspension:9:12: position, expected x y z, m (within 10 m): out of range"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nwrench 1 2 3\n",
     "a.suspension:10:1: wrench, expected position, motion, wrench, rows: in this order: out of place"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nrow 1 0 0\n"
           "end\n", "a.suspension:13:1: end, expected row: the link is not whole"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nrow 1 0 0\n"
           "row 0.5 1 0\nrow 0 0 1\n", "a.suspension:14: lca_outer K[1][2], expected a symmetric matrix: 0 against 0.5 the other side"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "link lca_outer 3\nposition 0 0.6 0.1\nmotion 0 0 0\nwrench 1 2 3\nrow -2e6 0 0\n"
           "row 0 -2e6 0\nrow 0 0 -2e6\n" SBALL_V1("tierod_outer") SCLAMP_V1,
     "a.suspension:31: left, expected links that hold the knuckle: the side's links do not hold a rigid knuckle"},
    {SHEAD_V1 "case c1 0\nside left rigid\nlink lca_outer 3\n", "a.suspension:6:1: link, expected wheel_centre, wheel_load: a link before the side's wheel lines"},
    {SHEAD_V1 "case c1 0\nside up rigid\n", "a.suspension:5:6: side, expected side left|right rigid|flexible: not a side"},
    {SHEAD_V1 "case c1 0\n" SWHEEL SBALL_V1("lca_outer") SBALL_V1("tierod_outer") SCLAMP_V1 "end\ncase c1 10\n",
     "a.suspension:33:6: case, expected a name not used before: a second case of this name"},
    {SHEAD_V1 "case ../c1 0\n", "a.suspension:4:6: case, expected 1-63 letters, digits"},
    {SHEAD_V1 "case c1 1000\n", "a.suspension:4:9: case, expected a steering-wheel angle in [-900, 900] deg: not an angle"},
    {SHEAD_V1 "case c1 0\n" SWHEEL SBALL_V1("lca_outer") SBALL_V1("tierod_outer") SCLAMP_V1,
     "the file ends inside a case"},
    {SHEAD_V1 "case c1 0\nwheel_load 0 0 0 0 0 0\n", "a.suspension:5:1: wheel_load: wheel lines belong to a side"},
    {SHEAD_V1 "case c1 0\n" SWHEEL "stiffness 1\n", "a.suspension:8:1: stiffness, expected format, program, units, frame, case, side"},
    {"format squeal.suspension/1\nframe SAE\n", "a.suspension:2:7: frame, expected frame ISO8855-vehicle: another frame"},
    {SHEAD_V1 "case c1 0\nside l\001eft rigid\n", "a.suspension:5:7: a control byte (0x01) in a text file"},
    {"", "an empty file"},
};

/* The strict reader: each bad file refused at its line and column (the token). */
Test(bridge, bad_suspension_files_are_refused_at_the_line_and_column)
{
    size_t i;
    for (i = 0; i < sizeof bad_suspensions / sizeof bad_suspensions[0]; i++) {
        char dbuf[1024], msg[1024], p2[1200];
        const char *path = th_write(th_tmpdir("badsuspension", dbuf), "a.suspension", bad_suspensions[i].text);
        br_suspension *cs = NULL;
        int n;
        sq_error e;
        snprintf(p2, sizeof p2, "%s", path);
        sq_error_clear(&e);
        cr_expect_eq(br_suspension_read(p2, &cs, &n, &e), SQ_ERR_INPUT, "file %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, bad_suspensions[i].expect) != NULL, "file %zu:\n  got      %s\n  expected %s", i, msg,
                  bad_suspensions[i].expect);
        br_suspension_free(&cs);
    }
}

Test(bridge, a_missing_point_is_named)
{
    br_case c = rigid_case();
    const char *need[3] = {"lca_outer", "tierod_outer", "strut_knuckle"};
    sq_error e;
    char msg[512];
    c.np = 2; /* only lca_front and lca_rear of the left side remain */
    sq_error_clear(&e);
    cr_expect_eq(br_check_points(&c, 0, need, 3, "x.bridge", &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "point lca_outer: is missing from case rigid (left side)") != NULL, "%s", msg);
}

/* The bridge of the seed's 480 deg case: the knuckle's own frame takes out the 0.47 rad steer,
 * leaving the elastic deformation (sub-millimetre) relative to the best-fit rigid knuckle. */
Test(bridge, knuckle_frame_removes_the_steer_of_the_480_case, .timeout = 120)
{
    mbd_config cfg;
    mbd_state st;
    mbd_axle_input in;
    mbd_axle_result r;
    br_case c;
    const br_point *p;
    int k;
    cfg = th_vehicle_load(NULL, 0);
    k = mbd_case_find(&cfg, "right_480_measured");
    cr_assert_eq(mbd_vehicle_steady(&cfg, &cfg.cases[k], &st, NULL), SQ_OK);
    mbd_axle_input_of(&st, -480, &in);
    cr_assert_eq(mbd_axle_equilibrium(&cfg, &in, &r, NULL), SQ_OK);
    cr_assert_eq(br_case_from_axle("c480", -480, 1, &in, &r, &c, NULL), SQ_OK);
    p = br_find(&c, 0, "strut_knuckle");
    cr_assert_not_null(p);
    cr_expect(fabs(p->rot[2]) > 0.4, "vehicle frame: the steer %g rad", p->rot[2]);
    cr_expect(fabs(p->rotk[2]) < 0.01, "knuckle frame: %g rad", p->rotk[2]);
    cr_expect(sq_v3_norm(p->uk) < 1e-3, "knuckle frame displacement %g m", sq_v3_norm(p->uk));
    mbd_config_free(&cfg);
}

/* The coarse corner, cheap: a few modes and one mu (the plumbing, not the physics, is tested). */
static const char *const corner_sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.modes=24",
                                          "cea.f_max_hz=3000", "cea.mu=[0.4]", "output.vtu_modes=0"};
#define NCORNER_SETS (int)(sizeof corner_sets / sizeof corner_sets[0])

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* A pure rigid motion of the knuckle (every connection point moved by one R, t) gives zero
 * knuckle-frame displacements, so the FE corner with them is the unloaded corner: the same pad
 * pressure, real modes and complex modes. Pad statistics to 1e-6: the knuckle-frame values are
 * zero to round-off (1e-14 m), and a Coulomb point of the joints at its stick limit may settle
 * sticking in one run and slipping in the other (measured 3e-7, as in test_run.c); modes to 1e-7
 * (the hub unit's Newton stops when its motion moves < 1e-4, so its tangent carries ~1e-8 of
 * round-off-driven difference: measured 1.2e-9 on a 603 Hz mode). */
Test(bridge, rigid_knuckle_motion_leaves_the_fe_corner_unloaded, .timeout = 300)
{
    br_case c = rigid_case();
    fe_cea_study s;
    fe_cea_run r0, r1;
    sq_error e;
    char msg[512];
    int i, k, p;
    sq_error_clear(&e);
    cr_assert_eq(br_knuckle_frame(&c, &e), SQ_OK);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", corner_sets, NCORNER_SETS, &s, &e), SQ_OK,
                 "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r0, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (i = 0; i < 2; i++) { /* both sides: the right one mirrored onto the left model */
        cr_assert_eq(br_apply_to_corner(&c, i, "rigid.bridge", &s, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        for (k = 0; k < s.nconn; k++)
            for (p = 0; p < 3; p++) {
                cr_expect(fabs(s.conn[k].u[p]) < 1e-14, "%s u %g", s.conn[k].coupling, s.conn[k].u[p]);
                cr_expect(fabs(s.conn[k].rot[p]) < 1e-12, "%s rot %g", s.conn[k].coupling, s.conn[k].rot[p]);
            }
        cr_assert_eq(fe_cea_study_run(&s, &r1, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(r1.modes.n, r0.modes.n);
        for (p = 0; p < r0.npads; p++) {
            cr_expect(rel(r1.pad_stats[p].sq, r0.pad_stats[p].sq) < 1e-6, "pad %d Sq %.12g vs %.12g", p,
                      r1.pad_stats[p].sq, r0.pad_stats[p].sq);
            cr_expect(rel(r1.pad_stats[p].normal_force, r0.pad_stats[p].normal_force) < 1e-6, "pad %d normal force %.12g vs %.12g",
                      p, r1.pad_stats[p].normal_force, r0.pad_stats[p].normal_force);
        }
        for (k = 0; k < r0.modes.n; k++)
            cr_expect(rel(r1.modes.freq_hz[k], r0.modes.freq_hz[k]) < 1e-7, "mode %d: %.12g Hz vs %.12g", k, r1.modes.freq_hz[k],
                      r0.modes.freq_hz[k]);
        cr_assert_eq(r1.ncmodes[0], r0.ncmodes[0]);
        for (k = 0; k < r0.ncmodes[0]; k++) {
            cr_expect(rel(r1.cmodes[0][k].freq_hz, r0.cmodes[0][k].freq_hz) < 1e-7, "complex mode %d: %.12g Hz vs %.12g", k,
                      r1.cmodes[0][k].freq_hz, r0.cmodes[0][k].freq_hz);
            cr_expect(fabs(r1.cmodes[0][k].real_per_s - r0.cmodes[0][k].real_per_s) < 1e-6 * fabs(r0.cmodes[0][k].freq_hz));
        }
        fe_cea_run_free(&r1);
    }
    fe_cea_run_free(&r0);
    fe_cea_study_free(&s);
}

/* A point the corner holds but the case lacks, and a knuckle joint of the case the corner does not
 * hold, are errors naming the point. */
Test(bridge, points_the_fe_corner_and_the_case_do_not_share_are_named, .timeout = 120)
{
    br_case c = rigid_case(), d;
    fe_cea_study s;
    sq_error e;
    char msg[512];
    int i, n = 0;
    cr_assert_eq(br_knuckle_frame(&c, NULL), SQ_OK);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", corner_sets, NCORNER_SETS, &s, NULL), SQ_OK);
    d = c; /* drop tierod_outer from the case */
    for (i = 0; i < c.np; i++)
        if (strcmp(c.pts[i].name, "tierod_outer")) d.pts[n++] = c.pts[i];
    d.np = n;
    sq_error_clear(&e);
    cr_expect_eq(br_apply_to_corner(&d, 0, "x.bridge", &s, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "x.bridge: point tierod_outer: is missing from case rigid (left side)") != NULL, "%s", msg);
    s.nconn = 2; /* the corner no longer holds strut_knuckle, which the case has */
    sq_error_clear(&e);
    cr_expect_eq(br_apply_to_corner(&c, 0, "x.bridge", &s, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "point strut_knuckle: of case rigid has no connection in the FE corner") != NULL, "%s", msg);
    s.nconn = 3;
    fe_cea_study_free(&s);
}

/* ---- the condensed-stiffness file: what it holds must be a part's stiffness (issue 17) ------- */
static const char *condensed_text(char *buf, size_t nb, int nref, const char *const *names, const double *pos,
                                  const double *K, const char *extra)
{
    int n = 6 * nref, i, j;
    size_t o = 0;
    o += (size_t)snprintf(buf + o, nb - o, "format squeal.condensed/1\n%snodes %d\n", extra ? extra : "", nref);
    for (i = 0; i < nref; i++)
        o += (size_t)snprintf(buf + o, nb - o, "node %s %.17g %.17g %.17g\n", names[i], pos[3 * i], pos[3 * i + 1],
                              pos[3 * i + 2]);
    o += (size_t)snprintf(buf + o, nb - o, "matrix %d\n", n);
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) o += (size_t)snprintf(buf + o, nb - o, "%s%.17g", j ? " " : "", K[i * n + j]);
        o += (size_t)snprintf(buf + o, nb - o, "\n");
    }
    snprintf(buf + o, nb - o, "end\n");
    return buf;
}

static int condensed_read_bytes(const char *text, size_t len, char *msg, size_t nmsg, int *nzero)
{
    char dbuf[1024];
    const char *path = th_write(th_tmpdir("condensed", dbuf), "k.condensed", "");
    FILE *f = fopen(path, "wb");
    br_condensed c;
    sq_error e;
    int rc;
    cr_assert_not_null(f);
    cr_assert_eq(fwrite(text, 1, len, f), len);
    fclose(f);
    sq_error_clear(&e);
    rc = br_condensed_read(path, &c, &e);
    msg[0] = 0;
    if (rc != SQ_OK) sq_error_format(&e, msg, nmsg);
    else {
        rc = br_condensed_check(&c, path, NULL, nzero, &e);
        br_condensed_free(&c);
    }
    return rc;
}

static int condensed_read_text(const char *text, char *msg, size_t nmsg, int *nzero)
{
    return condensed_read_bytes(text, strlen(text), msg, nmsg, nzero);
}

/* Two nodes joined by a spring on every DOF, K = [k -k; -k k]: a free part whose six motions
 * without energy are u1 = u2, r1 = r2. Those are rigid-body motions only if the nodes coincide
 * (the closed form: a rotation r about x moves a node at x by r x x); 1 m apart the matrix is
 * a mechanism for its positions. */
Test(bridge, condensed_files_that_are_not_a_part_stiffness_are_refused)
{
    static char text[16384];
    const char *one[1] = {"tip"}, *two[2] = {"a", "b"}, *dup[2] = {"a", "a"};
    double K1[36] = {0}, K2[144] = {0}, p1[3] = {0.1, 0.2, 0.3}, same[6] = {0.1, 0.2, 0.3, 0.1, 0.2, 0.3},
           apart[6] = {0, 0, 0, 1, 0, 0};
    char msg[1024];
    int i, nzero = -1;
    for (i = 0; i < 6; i++) K1[i * 6 + i] = i < 3 ? 1e8 : 1e5;
    for (i = 0; i < 12; i++) {
        double k = i % 6 < 3 ? 1e8 : 1e5;
        K2[i * 12 + i] = k;
        K2[i * 12 + (i + 6) % 12] = -k;
    }
    /* accepted: a held part (no motion without energy), a free one (six) */
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 1, one, p1, K1, NULL), msg, sizeof msg, &nzero), SQ_OK, "%s", msg);
    cr_expect_eq(nzero, 0);
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 2, two, same, K2, NULL), msg, sizeof msg, &nzero), SQ_OK, "%s", msg);
    cr_expect_eq(nzero, 6);
    /* refused */
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 2, two, apart, K2, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed: a motion without stiffness is not a rigid-body motion of the nodes") != NULL, "%s", msg);
    for (i = 0; i < 36; i++) K1[i] = -K1[i];
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 1, one, p1, K1, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed: tip ux, expected a diagonal >= 0: the stiffness is not positive semi-definite") != NULL, "%s", msg);
    for (i = 0; i < 36; i++) K1[i] = -K1[i];
    K1[1] = 2e8; K1[6] = 2e8; /* |k01| > sqrt(k00 k11): an indefinite 2 x 2 minor */
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 1, one, p1, K1, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "the stiffness is not positive semi-definite: its scaled eigenvalue -1") != NULL, "%s", msg);
    K1[6] = 0;
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 1, one, p1, K1, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "K[tip ux][tip uy]: the stiffness is not symmetric: 2e+08 against 0") != NULL, "%s", msg);
    K1[1] = 0;
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 2, dup, same, K2, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed: a, expected unique node names: two nodes have this name") != NULL, "%s", msg);
    cr_expect_eq(condensed_read_text("format squeal.condensed/1\nnodes 1\nnode tip nan 0 0\nmatrix 6\n", msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed:3: node: x y z must be finite numbers, m") != NULL, "%s", msg);
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 1, one, p1, K1, "nodes 3\n"), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed:3: a second 'nodes' line") != NULL, "%s", msg);
    cr_expect_eq(condensed_read_bytes("format squeal.condensed/1\nno\0des 1\n", sizeof "format squeal.condensed/1\nno\0des 1\n" - 1, msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed:2:3: a control byte (0x00) in a text file") != NULL, "%s", msg);
    for (i = 0; i < 144; i++) K2[i] = 0;
    cr_expect_eq(condensed_read_text(condensed_text(text, sizeof text, 2, two, same, K2, NULL), msg, sizeof msg, NULL), SQ_ERR_INPUT);
    cr_expect(strstr(msg, "k.condensed: the stiffness matrix is zero") != NULL, "%s", msg);
}

/* ---- every reader under allocation failure (issue 17) ------------------------------------ */
typedef struct reader_in { /* a reader's input: a file and its --set assignments */
    const char *path;
    const char *const *sets;
    int nsets;
} reader_in;

static int rd_bridge(const void *ctx, sq_error *e)
{
    const reader_in *in = ctx;
    br_case *cs = NULL;
    int n = 0, rc;
    rc = br_read(in->path, &cs, &n, e);
    sq_free(cs);
    return rc;
}

static int rd_condensed(const void *ctx, sq_error *e)
{
    const reader_in *in = ctx;
    br_condensed c;
    int rc;
    rc = br_condensed_read(in->path, &c, e);
    if (rc == SQ_OK) br_condensed_free(&c);
    return rc;
}

static int rd_vehicle(const void *ctx, sq_error *e)
{
    const reader_in *in = ctx;
    mbd_config c;
    pl_config p;
    int rc = mbd_config_load(in->path, in->sets, in->nsets, &c, e);
    if (rc != SQ_OK) return rc;
    mbd_config_free(&c);
    rc = pl_config_load(in->path, NULL, 0, &p, e);
    if (rc == SQ_OK) pl_config_free(&p);
    return rc;
}

static int rd_corner(const void *ctx, sq_error *e)
{
    const reader_in *in = ctx;
    fe_cea_study s;
    int rc = fe_cea_study_load(in->path, in->sets, in->nsets, &s, e);
    if (rc == SQ_OK) fe_cea_study_free(&s);
    return rc;
}

/* Each allocation of each reader made to fail in turn (core/alloc.c's fault hook; every later
 * one fails too): the reader reports SQ_ERR_NOMEM, never another status or a crash, and frees
 * what it holds (LeakSanitizer fails the test otherwise), until the first count it survives. */
static int rd_suspension(const void *ctx, sq_error *e)
{
    const reader_in *in = ctx;
    br_suspension *cs = NULL;
    int n, rc = br_suspension_read(in->path, &cs, &n, e);
    br_suspension_free(&cs);
    return rc;
}

Test(readers, every_allocation_failure_is_an_error_without_a_leak, .timeout = 300)
{
    static const char *const veh_sets[] = {"cases.1.steering_wheel_angle_deg=-90", "vehicle.mass_kg=1400"};
    static const char *const cea_sets[] = {"cea.mu=[0.3, 0.5]"};
    const struct {
        reader_in in;
        int (*fn)(const void *, sq_error *);
    } rd[] = {
        {{"tests/fuzz/corpus/bridge/right_480_measured.bridge", NULL, 0}, rd_bridge},
        {{"tests/fuzz/corpus/condensed/two_free.condensed", NULL, 0}, rd_condensed},
        {{"tests/fuzz/corpus/suspension/right_480_measured.suspension", NULL, 0}, rd_suspension},
        {{"vehicle_configs/compact_ehps.yaml", veh_sets, 2}, rd_vehicle},
        {{"vehicle_configs/benchmarks/disc_pad.yaml", cea_sets, 1}, rd_corner},
    };
    size_t r;
    for (r = 0; r < sizeof rd / sizeof rd[0]; r++) th_alloc_sweep(rd[r].in.path, rd[r].fn, &rd[r].in, 100000);
}
