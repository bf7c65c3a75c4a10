/* test_wheel.c: the road wheel (issue 14, item 2) — the rim recipe data/meshes/rim.geo for seed
 * 002's two designs, on a torsional spring against the closed form sqrt(k / J). */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "fe/fe.h"
#include "fe_helpers.h"
#include "helpers.h"

#define ZC 0.290     /* the wheel axis' height (rim.geo, corner.geo) */
#define Y_MOUNT 0.770 /* the mounting face */
#define RHO 2670.0   /* data/meshes/wheel_model.inp: A356-T6 */

typedef struct { const char *name; int n; double w, t; } design;
static const design RIM_A = {"a", 5, 0.055, 0.022}, RIM_B = {"b", 20, 0.012, 0.016}; /* Makefile's RIM_DESIGN_* */

/* The rim alone on the hub's reference node, its spin held by a spring k (N m/rad) to the ground:
 * the node's other five DOFs held, the mounting pad's face clamped on it (kinematic coupling). */
static fe_mesh *rim_on_spring(const design *d, double k, char *dir)
{
    char cwd[1024], text[4096], msg[1200];
    fe_mesh *m = NULL;
    sq_error e;
    cr_assert(getcwd(cwd, sizeof cwd) != NULL);
    snprintf(text, sizeof text,
             "*INCLUDE, INPUT=%s/build/meshes/rim_%s_coarse.inp\n"
             "*INCLUDE, INPUT=%s/data/meshes/wheel_model.inp\n"
             "*NODE\n800001, 0, %.17g, %.17g\n800002, 0, %.17g, %.17g\n"
             "*COUPLING, CONSTRAINT NAME=hub, REF NODE=800001, SURFACE=RIM_MOUNT\n*KINEMATIC\n"
             "*ELEMENT, TYPE=CONN3D2, ELSET=E_SPIN\n890001, 800001, 800002\n"
             "*CONNECTOR SECTION, ELSET=E_SPIN, BEHAVIOR=B_SPIN\nBUSHING\n"
             "*CONNECTOR BEHAVIOR, NAME=B_SPIN\n*CONNECTOR ELASTICITY, COMPONENT=5\n%.17g\n"
             "*BOUNDARY\n800002, ENCASTRE\n800001, 1, 4\n800001, 6, 6\n",
             cwd, d->name, cwd, Y_MOUNT, ZC, Y_MOUNT, ZC, k);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(th_write(th_tmpdir(d->name, dir), "rim.inp", text), &m, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    return m;
}

/* J = q^T M q for the rigid spin q about the wheel axis (u = y x (x - c) on every free translation,
 * 1 on the hub node's spin). */
static double spin_inertia(const fe_mesh *m, const fe_dofmap *map, const fe_system *sys)
{
    double *q = calloc((size_t)map->nfree, sizeof *q), *Mq = calloc((size_t)map->nfree, sizeof *Mq), J = 0;
    fe_int i;
    cr_assert(q && Mq);
    for (i = 0; i < map->nfree; i++) {
        fe_int d = map->full_of[i], n = d / 6;
        int c = (int)(d % 6);
        const double *x = &m->x[3 * n];
        q[i] = c == 0 ? x[2] - ZC : c == 2 ? -x[0] : c == 4 ? 1 : 0;
    }
    fe_csc_symv(sys->M, q, Mq);
    for (i = 0; i < map->nfree; i++) J += q[i] * Mq[i];
    free(q);
    free(Mq);
    return J;
}

/* The recipe's solids about the axis, from its dimensions (rim.geo's defaults): barrel, flanges and
 * pad as annuli, the spokes as boxes between the pad and the barrel bore (their ends' curvature,
 * below 0.2 % of J, left out). */
static double spin_inertia_of_the_recipe(const design *d)
{
    const double r_seat = 0.1905, width = 0.152, tb = 0.0055, hf = 0.017, tf = 0.007, r_bore = 0.030,
                 r_pad = 0.078, t_pad = 0.016, ri = r_seat - tb;
#define ANNULUS(ro, rin, t) (SQ_PI * (t) * (pow(ro, 4) - pow(rin, 4)) / 2)
    double J = ANNULUS(r_seat, ri, width) + 2 * ANNULUS(r_seat + hf, ri, tf) + ANNULUS(r_pad, r_bore, t_pad);
#undef ANNULUS
    J += d->n * d->t * (d->w * (pow(ri, 3) - pow(r_pad, 3)) / 3 + pow(d->w, 3) * (ri - r_pad) / 12);
    return RHO * J;
}

static void torsion_on_a_spring(const design *d)
{
    const double k = 2000; /* N m/rad: about 20 Hz, far below the rim's own modes */
    char dir[1024], msg[1200];
    fe_mesh *m = rim_on_spring(d, k, dir);
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts o;
    sq_error e;
    double J, Jg, f;
    sq_error_clear(&e);
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    J = spin_inertia(m, map, &sys);
    Jg = spin_inertia_of_the_recipe(d);
    fe_modes_opts_defaults(&o);
    o.count = 2;
    cr_assert_eq(fe_modes_solve(&sys, &o, &md, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    f = sqrt(k / J) / (2 * SQ_PI);
    cr_log_info("rim %s: J %.6g kg m^2 (the recipe's solids %.6g, %+.3f %%), mass %.4g kg; torsion on the spring "
                "%.6g Hz against sqrt(k/J)/2pi %.6g Hz (%+.4f %%), next mode %.5g Hz",
                d->name, J, Jg, 100 * (J / Jg - 1), sys.mass_total, md.freq_hz[0], f, 100 * (md.freq_hz[0] / f - 1),
                md.freq_hz[1]);
    { /* issue 14 item 4's measure (fe_spin_share): a rigid turn about the axis is all spin (1 to
       * 1e-12), a translation across it none (the spokes' n-fold symmetry: below 1e-3), and the spring
       * mode, the rim turning on the spring far below its own modes, nearly all (> 0.999) */
        const double pt[3] = {0, 0, ZC}, ax[3] = {0, 1, 0};
        double *w = calloc(3 * (size_t)m->nn, sizeof *w), *u = calloc((size_t)map->nfull, sizeof *u), turn, shift, spring;
        fe_int n, f2;
        int c;
        cr_assert(w && u);
        for (n = 0; n < m->nn; n++)
            for (c = 0; c < 3; c++) {
                fe_int fr = map->free_of[6 * n + c], q;
                if (fr >= 0)
                    for (q = sys.M->p[fr]; q < sys.M->p[fr + 1]; q++)
                        if (sys.M->i[q] == fr) w[3 * n + c] = sys.M->x[q];
            }
        for (n = 0; n < m->nn; n++) { /* a turn of 1 mrad about y through (0, ZC): u = theta (y x r) */
            u[6 * n] = 1e-3 * (m->x[3 * n + 2] - ZC);
            u[6 * n + 1] = 0;
            u[6 * n + 2] = -1e-3 * m->x[3 * n];
        }
        turn = fe_spin_share(m, w, NULL, u, pt, ax);
        {
            const double ex[3] = {1, 0, 0};
            double turn_as_shift = fe_shift_share(m, w, NULL, u, ex), shift_as_shift;
            for (n = 0; n < m->nn; n++) u[6 * n] = 1e-3, u[6 * n + 1] = 0, u[6 * n + 2] = 0;
            shift_as_shift = fe_shift_share(m, w, NULL, u, ex);
            cr_log_info("rim %s: shift share along x of the turn %.3g, of the shift %.15f", d->name, turn_as_shift, shift_as_shift);
            cr_expect(fabs(shift_as_shift - 1) < 1e-12 && turn_as_shift < 1e-3, "rim %s: shift shares %.15g / %.3g", d->name,
                      shift_as_shift, turn_as_shift);
        }
        shift = fe_spin_share(m, w, NULL, u, pt, ax);
        fe_expand(map, md.phi, u);
        for (f2 = 0; f2 < map->nfull; f2++) u[f2] -= map->g[f2];
        spring = fe_spin_share(m, w, NULL, u, pt, ax);
        cr_log_info("rim %s: spin share of a rigid turn %.15f, of a shift %.3g, of the spring mode %.6f", d->name, turn, shift,
                    spring);
        cr_expect(fabs(turn - 1) < 1e-12, "rim %s: a rigid turn's spin share %.15g", d->name, turn);
        cr_expect(shift < 1e-3, "rim %s: a shift's spin share %.3g", d->name, shift);
        cr_expect(spring > 0.999, "rim %s: the spring mode's spin share %.6f", d->name, spring);
        free(w);
        free(u);
    }
    /* the 1 %: the spring mode's frequency against the closed form on the FE inertia */
    cr_expect(fabs(md.freq_hz[0] / f - 1) < 0.01, "rim %s: %.6g Hz against %.6g", d->name, md.freq_hz[0], f);
    /* the mesh's inertia against the recipe's dimensions: the straight-sided tetrahedra's chords on
     * the curved faces and the spokes' ends within 1.5 % */
    cr_expect(fabs(J / Jg - 1) < 0.015, "rim %s: J %.6g against the recipe's %.6g", d->name, J, Jg);
    fe_modes_free(&md);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

Test(wheel, rim_a_on_a_torsional_spring, .timeout = 300) { torsion_on_a_spring(&RIM_A); }
Test(wheel, rim_b_on_a_torsional_spring, .timeout = 300) { torsion_on_a_spring(&RIM_B); }

/* ---- the tyre (fe/tyre.c) on the rim ---------------------------------------------------------- */
#define TYRE "data/tyres/205_60R15.tir"
#define HUB 800001

/* Rim a with its tyre, the hub's reference node on the mounting face; the rim's modulus scaled by
 * stiff (1: A356-T6) so that the tyre's rates are seen alone. */
static fe_mesh *wheel_on_tyre(const fe_tyre_ring *r, double stiff, const char *tag, char *dir)
{
    char cwd[1024], msg[1200];
    fe_mesh *m = NULL;
    fe_wheel_place p = {{0, Y_MOUNT - 0.045, ZC}, "BEAD_IN, BEAD_OUT", NULL, 0, 810001};
    fe_int beads[1024];
    sq_buf b;
    sq_error e;
    int side;
    cr_assert(getcwd(cwd, sizeof cwd) != NULL);
    sq_error_clear(&e);
    sq_buf_init(&b);
    sq_buf_printf(&b, "*INCLUDE, INPUT=%s/build/meshes/rim_a_coarse.inp\n*INCLUDE, INPUT=%s/data/meshes/wheel_model.inp\n", cwd, cwd);
    cr_assert_eq(fe_mesh_read_inp(th_write(th_tmpdir(tag, dir), "rim.inp", b.data), &m, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    sq_buf_free(&b);
    for (side = 0; side < 2; side++) { /* the bead nodes' labels, for the tyre's mass on the rim's side */
        const fe_set *ns = fe_mesh_nset(m, side ? "BEAD_OUT" : "BEAD_IN");
        fe_int k;
        cr_assert(ns && p.nbead + ns->n <= 1024);
        for (k = 0; k < ns->n; k++) beads[p.nbead++] = m->nlabel[ns->items[k]];
    }
    p.bead_nodes = beads;
    fe_mesh_free(&m);
    sq_buf_init(&b);
    sq_buf_printf(&b,
                  "*INCLUDE, INPUT=%s/build/meshes/rim_a_coarse.inp\n"
                  "*MATERIAL, NAME=RIM_METAL\n*ELASTIC\n%.17g, 0.33\n*DENSITY\n%.17g\n"
                  "*SOLID SECTION, ELSET=RIM, MATERIAL=RIM_METAL\n"
                  "*NODE\n%d, 0, %.17g, %.17g\n"
                  "*COUPLING, CONSTRAINT NAME=hub, REF NODE=%d, SURFACE=RIM_MOUNT\n*KINEMATIC\n",
                  cwd, 7.24e10 * stiff, RHO, HUB, Y_MOUNT, ZC, HUB);
    cr_assert_eq(fe_wheel_deck(r, &p, &b), SQ_OK);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp(th_write(dir, "wheel.inp", b.data), &m, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    sq_buf_free(&b);
    return m;
}

static fe_tyre_ring the_ring(fe_tyre *t)
{
    fe_tyre_ring r;
    sq_error e;
    char msg[1200];
    sq_error_clear(&e);
    cr_assert_eq(fe_tyre_read(TYRE, t, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_tyre_ring_of(t, 0, &r, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return r;
}

/* The hub's 6x6 stiffness on the tyre (Guyan condensation onto the hub's node): its diagonal is
 * each DOF's rate with the other five held. */
static void hub_stiffness(const fe_mesh *m, double *K)
{
    const char *hub[1] = {"hub"};
    br_condensed c;
    sq_error e;
    char msg[1200];
    memset(&c, 0, sizeof c);
    sq_error_clear(&e);
    cr_assert_eq(fe_condense(m, hub, 1, NULL, 0, &c, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    memcpy(K, c.K, 36 * sizeof *K);
    br_condensed_free(&c);
}

/* The done-when of issue 14, item 2: the tyre's springs give the tyre file's vertical rate and its
 * torsional rate about the spin axis with the tread on the road at the hub within 1 %. The
 * torsional rate of the rigid ring with the hub held is LONGITUDINAL_STIFFNESS R^2 (the same
 * chain as the overall longitudinal stiffness: sidewall, belt turn, patch), its roll rate
 * LATERAL_STIFFNESS R^2 likewise; the overall longitudinal, lateral and yaw rates are the file's by
 * construction of the patch's springs, and checked here through the FE chain (beads' distributing coupling, the belt's ring, both
 * connectors). A rim 1000 times stiffer than the alloy isolates the tyre; the alloy rim's own
 * compliance is reported. */
Test(wheel, the_tyre_gives_its_rates_at_the_hub, .timeout = 300)
{
    fe_tyre t;
    fe_tyre_ring r = the_ring(&t);
    char dir[1024];
    const char *what[6] = {"longitudinal", "lateral", "vertical", "roll", "torsional (spin)", "yaw"};
    const double ET = 0.045; /* the rim's offset (rim.geo): the hub node outboard of the wheel centre */
    double want[6], got[6], alloy[6], K[36], Ka[36];
    fe_mesh *m = wheel_on_tyre(&r, 1000, "stiff", dir), *ma = wheel_on_tyre(&r, 1, "alloy", dir);
    int d;
    hub_stiffness(m, K);
    hub_stiffness(ma, Ka);
    want[0] = t.k_longitudinal;
    want[1] = t.k_lateral;
    want[2] = t.k_vertical;
    /* the rotations about the hub, ET = 0.045 m outboard of the wheel centre: roll and yaw also move
     * the wheel centre vertically and fore-aft by ET per radian */
    want[3] = t.k_lateral * r.R * r.R + t.k_vertical * ET * ET;
    want[4] = t.k_longitudinal * r.R * r.R;
    want[5] = t.k_yaw + t.k_longitudinal * ET * ET;
    for (d = 0; d < 6; d++) {
        got[d] = K[7 * d];
        alloy[d] = Ka[7 * d];
        cr_log_info("tyre %s rate at the hub %.7g against %.7g (%+.4f %%); on the alloy rim %.7g (%+.3f %%)", what[d],
                    got[d], want[d], 100 * (got[d] / want[d] - 1), alloy[d], 100 * (alloy[d] / want[d] - 1));
        cr_expect(fabs(got[d] / want[d] - 1) < 0.01, "%s: %.7g against %.7g", what[d], got[d], want[d]);
    }
    cr_log_info("loaded radius %.6g m; sidewall %.6g %.6g %.6g N/m, %.6g %.6g %.6g N m/rad; patch %.6g %.6g %.6g N/m, "
                "%.6g N m/rad", r.R, r.cb[0], r.cb[1], r.cb[2], r.cb[3], r.cb[4], r.cb[5], r.cc[0], r.cc[1], r.cc[2], r.cc[3]);
    fe_mesh_free(&m);
    fe_mesh_free(&ma);
}

/* The belt's modes on a held rim (the patch's springs off): the tyre file's FREQ_LAT, FREQ_YAW
 * (twice: yaw and camber), FREQ_WINDUP and FREQ_LONG (twice: fore-aft and vertical), the ring's
 * point masses giving the file's belt inertia; on a rim 1000 times stiffer than the alloy, the
 * rim's compliance below 1e-4 of each. */
Test(wheel, the_belt_modes_on_a_held_rim, .timeout = 300)
{
    fe_tyre t;
    fe_tyre_ring r = the_ring(&t);
    char dir[1024], msg[1200];
    fe_mesh *m;
    fe_bc_extra bc = {NULL, HUB, 1, 6, 0};
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_modes md;
    fe_modes_opts o;
    sq_error e;
    double want[6];
    int k;
    memset(r.cc, 0, sizeof r.cc);
    m = wheel_on_tyre(&r, 1000, "belt", dir);
    want[0] = t.f_lat;
    want[1] = want[2] = t.f_yaw;
    want[3] = t.f_windup;
    want[4] = want[5] = t.f_long;
    sq_error_clear(&e);
    cr_assert_eq(fe_dofmap_build(m, &bc, 1, &map, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_assemble(m, map, 1, NULL, &sys, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_modes_opts_defaults(&o);
    o.count = 7;
    cr_assert_eq(fe_modes_solve(&sys, &o, &md, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < 6; k++) {
        cr_log_info("belt mode %d: %.8g Hz against the file's %.8g (%+.2e)", k, md.freq_hz[k], want[k], md.freq_hz[k] / want[k] - 1);
        cr_expect(fabs(md.freq_hz[k] / want[k] - 1) < 1e-4, "mode %d: %.8g Hz against %.8g", k, md.freq_hz[k], want[k]);
    }
    cr_expect(md.freq_hz[6] > 10 * t.f_long, "the next mode %.6g Hz: the rim's own, far above", md.freq_hz[6]);
    { /* the sidewall's dashpots (2 zeta sqrt(k m), fe_tyre_ring_of) in the complex step: each belt
       * mode decays at its file's ratio, zeta = -Re(lambda) / |lambda| (a lone mode with modal
       * damping 2 zeta w); within 1e-3 of zeta, the rim's coupling */
        const fe_set *sw = fe_mesh_elset(m, "E_TYRE_SIDEWALL");
        double D[36] = {0}, *c = calloc((size_t)md.n * md.n, sizeof *c), zeta[6];
        fe_cea_opts co;
        fe_cea_mode cm[32];
        int nc = 0, j;
        cr_assert(sw && sw->n == 1 && c);
        for (k = 0; k < 6; k++) D[7 * k] = r.db[k];
        cr_assert_eq(fe_cea_connector_damping_modal(m, map, &md, sw->items[0], D, c, &e), SQ_OK, "%s",
                     sq_error_format(&e, msg, sizeof msg));
        memset(&co, 0, sizeof co);
        co.cvisc = c;
        cr_assert_eq(fe_cea_solve(&md, map, NULL, 0, 0, &co, cm, &nc, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        zeta[0] = t.d_lat;
        zeta[1] = zeta[2] = t.d_yaw;
        zeta[3] = t.d_windup;
        zeta[4] = zeta[5] = t.d_long;
        for (k = 0; k < 6; k++) {
            int best = -1;
            for (j = 0; j < nc; j++) /* the complex mode nearest the real one, by undamped frequency */
                if (cm[j].freq_hz > 0 &&
                    (best < 0 || fabs(cm[j].freq_hz / sqrt(1 - zeta[k] * zeta[k]) - md.freq_hz[k]) <
                                     fabs(cm[best].freq_hz / sqrt(1 - zeta[k] * zeta[k]) - md.freq_hz[k])))
                    best = j;
            cr_assert(best >= 0);
            cr_log_info("belt mode %d damped: %.6g Hz, zeta %.6g against the file's %.6g", k, cm[best].freq_hz,
                        cm[best].damping_ratio, zeta[k]);
            cr_expect(fabs(cm[best].damping_ratio - zeta[k]) < 1e-3 * zeta[k] + 1e-9, "mode %d: zeta %.6g against %.6g", k,
                      cm[best].damping_ratio, zeta[k]);
        }
        free(c);
    }
    fe_modes_free(&md);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}

/* Bad tyre files: each refused with its file, line and column (or the key it lacks). */
Test(wheel, bad_tyre_files_are_refused_at_the_line_and_column)
{
    char *good = th_read(TYRE), dir[1024], msg[1200];
    struct { const char *from, *to, *expect; int line; } bad[] = {
        {"VERTICAL_STIFFNESS = 209651.5", "VERTICAL_STIFFNESS = 2o9651", "not a number", 35},
        {"VERTICAL_STIFFNESS = 209651.5", "VERTICAL_STIFFNESS = -1", "out of range", 35},
        {"FREQ_LAT = 41.47", "FREQ_LAT = 41.47\nFREQ_LAT = 40", "given twice (first on line 42)", 43},
        {"LENGTH = 'meter'", "LENGTH = 'millimeter'", "SI", 12},
        {"BELT_MASS = 7.698", "BELT_MASS = 9.5", "more than the tyre", 0},
        {"FREQ_WINDUP = 67.73", "", "FREQ_WINDUP missing", 0},
        {"FREQ_LONG = 76.63", "FREQ_LONG = 20", "stiffer than the belt's springs", 0},
        {"[STRUCTURAL]", "[STRUCTURAL", "section header", 37},
        {"MASS = 9.3", "MASS 9.3", "KEY = value", 27},
    };
    size_t k;
    cr_assert(good);
    th_tmpdir("badtyre", dir);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *at = strstr(good, bad[k].from);
        char name[32], *text;
        fe_tyre t;
        fe_tyre_ring r;
        sq_error e;
        size_t n = strlen(good) + strlen(bad[k].to) + 1;
        int rc;
        cr_assert(at, "%s not in %s", bad[k].from, TYRE);
        text = malloc(n);
        cr_assert(text);
        snprintf(text, n, "%.*s%s%s", (int)(at - good), good, bad[k].to, at + strlen(bad[k].from));
        snprintf(name, sizeof name, "bad%zu.tir", k);
        sq_error_clear(&e);
        rc = fe_tyre_read(th_write(dir, name, text), &t, &e);
        if (rc == SQ_OK) rc = fe_tyre_ring_of(&t, 0, &r, &e);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect_eq(rc, SQ_ERR_INPUT, "%s: accepted", name);
        cr_expect(strstr(msg, bad[k].expect) != NULL, "%s: '%s' lacks '%s'", name, msg, bad[k].expect);
        cr_expect(strstr(msg, name) != NULL, "%s: the message '%s' does not name the file", name, msg);
        if (bad[k].line) cr_expect_eq(e.line, bad[k].line, "%s: line %d, expected %d (%s)", name, e.line, bad[k].line, msg);
        free(text);
    }
    free(good);
}

/* ---- the corner with its wheel (squeal cea: wheel.*) ------------------------------------------ */
#include "fe/fe_study.h"

static int corner_run(const char *const *sets, int n, fe_cea_study *s, fe_cea_run *r, sq_error *e)
{
    int rc;
    sq_error_clear(e);
    if ((rc = fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, n, s, e)) != SQ_OK) return rc;
    rc = fe_cea_study_run(s, r, NULL, e);
    if (rc < 0) fe_cea_study_free(s);
    return rc;
}

/* The coarse corner with rim a and the tyre against the corner alone (the clamp's joints tied and
 * the ears on their bushings, the bearing at its preload: a lighter static step). The static steps differ by
 * the spin's hold alone (the tyre's k_x R^2 = 33.1 kN m/rad against the deck's 100 kN m/rad: the
 * disc turns three times as far under the brake torque), the wheel load being on the hub in both:
 * each pad carries the clamp's force as without the wheel (a share of the load going to the road
 * would move it; 1e-5 measured, asserted 1e-3), its Sq reported. The wheel and the belt bring at
 * least the ring's six modes in below the corner's first. */
Test(wheel, the_corner_with_its_wheel, .timeout = 900)
{
    const char *alone[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.modes=2", "cea.mu=[0.3]",
                           "cea.sensitivities=false", "energy.element_sets=RING", "bearing.at_operating_load=false",
                           "joints.piston.model=tie", "joints.fingers.model=tie", "joints.ears.model=bushing"};
    const char *with[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.modes=12", "cea.mu=[0.3]",
                          "cea.sensitivities=false", "energy.element_sets=RING, RIM", "bearing.at_operating_load=false",
                          "joints.piston.model=tie", "joints.fingers.model=tie", "joints.ears.model=bushing",
                          "wheel.rim=../data/meshes/rim_a_coarse.inp", "map.band_hz=[0, 200]"};
    fe_cea_study s0, s1;
    fe_cea_run r0, r1;
    sq_error e;
    char msg[1200];
    int p, k, below = 0;
    cr_assert_eq(corner_run(alone, 9, &s0, &r0, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(corner_run(with, 11, &s1, &r1, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (p = 0; p < 2; p++) {
        const fe_pressure_stats *a = &r0.pad_stats[p], *b = &r1.pad_stats[p];
        cr_log_info("pad %s: normal force %.6g N with the wheel, %.6g N without (%+.3f %%); Sq %.5g / %.5g Pa; contact ratio "
                    "%.4f / %.4f", s1.pads[p].name, b->normal_force, a->normal_force, 100 * (b->normal_force / a->normal_force - 1),
                    b->sq, a->sq, b->contact_ratio, a->contact_ratio);
        cr_expect(fabs(b->normal_force / a->normal_force - 1) < 1e-3, "pad %d: %g N against %g N", p, b->normal_force, a->normal_force);
    }
    for (k = 0; k < r1.modes.n; k++) below += r1.modes.freq_hz[k] < r0.modes.freq_hz[0];
    cr_log_info("the corner's first mode %.5g Hz alone; with its wheel %d of the first %d below it: %.4g %.4g %.4g %.4g %.4g %.4g %.4g Hz",
                r0.modes.freq_hz[0], below, r1.modes.n, r1.modes.freq_hz[0], r1.modes.freq_hz[1], r1.modes.freq_hz[2],
                r1.modes.freq_hz[3], r1.modes.freq_hz[4], r1.modes.freq_hz[5], r1.modes.freq_hz[6]);
    cr_expect(below >= 6, "%d modes below the corner's first", below);
    { /* issue 14 item 4: every real mode in the band (here 0-200 Hz: all twelve) named by where its
       * kinetic energy is; the shares and the rest add to 1, the wheel's turn on its tyre is the RIM
       * turning about the axle, and the tyre's belt (its point masses) carries some of the modes */
        int b, torsion = 0, belt = 0, inband = 0;
        for (k = 0; k < r1.modes.n; k++) inband += r1.modes.freq_hz[k] <= 200;
        cr_expect_eq(r1.nband, inband, "%d band modes of %d", r1.nband, inband);
        for (b = 0; b < r1.nband; b++) {
            const fe_band_mode *bm = &r1.band[b];
            char cls[128];
            double sum = bm->rest + bm->masses;
            int q;
            for (q = 0; q < r1.nparts; q++) {
                cr_expect(bm->kinetic[q] >= -1e-12 && bm->spin[q] >= 0 && bm->spin[q] <= 1 + 1e-12, "mode %d part %d", b, q);
                sum += bm->kinetic[q];
            }
            cr_expect(fabs(sum - 1) < 1e-9, "mode %d: the shares add to %.12g", b, sum);
            fe_band_mode_class(&r1, bm, cls, sizeof cls);
            cr_log_info("%.2f Hz: %s (RING %.3f, RIM %.3f spin %.3f, point masses %.3f, rest %.3f)", bm->freq_hz, cls,
                        bm->kinetic[0], bm->kinetic[1], bm->spin[1], bm->masses, bm->rest);
            torsion += !strcmp(cls, "RIM turning about the axle");
            belt += bm->part == -1;
        }
        cr_expect(torsion >= 1 && belt >= 1, "%d RIM turning and %d belt modes", torsion, belt);
        for (k = 0; k < r1.ncmodes[0]; k++) /* each complex mode's dominant real mode, a share of it */
            cr_expect(r1.cmodes[0][k].real_mode >= 0 && r1.cmodes[0][k].real_share > 0 && r1.cmodes[0][k].real_share <= 1 + 1e-12,
                      "complex mode %d: real mode %d share %g", k, r1.cmodes[0][k].real_mode, r1.cmodes[0][k].real_share);
    }
    { /* a falling friction curve on the corner with its wheel (issue 14's third bullet): the friction
       * damping c_f = dmu/dv N0 a a^T goes into the state matrix [[0, I], [-K, -C]], whose trace,
       * the sum of all 2m eigenvalues, is -tr(C): a negative slope raises the real parts' sum by
       * exactly -tr(c_f) > 0, linear in the slope (twice the slope, twice the rise; to 1e-9) */
        double sum[3];
        int na = 0;
        th_slope_sums(&s1, &r1, sum, &na);
        cr_log_info("the real parts' sum over the %d states: %.10g, %.10g, %.10g 1/s at dmu/dv 0, -0.5, -1 s/m (%d pairs)",
                    2 * r1.modes.n, sum[0], sum[1], sum[2], na);
        cr_expect(sum[1] > sum[0], "a falling friction curve does not raise the real parts' sum: %.10g against %.10g", sum[1], sum[0]);
        cr_expect(fabs((sum[2] - sum[0]) - 2 * (sum[1] - sum[0])) < 1e-9 * fabs(sum[2] - sum[0]) + 1e-9 * fabs(sum[0]),
                  "not linear in the slope: %.12g, %.12g", sum[2] - sum[0], sum[1] - sum[0]);
    }
    cr_expect(r1.dof > r0.dof, "the wheel adds DOFs (%lld against %lld)", (long long)r1.dof, (long long)r0.dof);
    fe_cea_run_free(&r0);
    fe_cea_run_free(&r1);
    fe_cea_study_free(&s0);
    fe_cea_study_free(&s1);
}

/* A wheel that does not fit the corner is refused at its key, before any solve. */
Test(wheel, a_wheel_that_does_not_fit_is_refused, .timeout = 300)
{
    struct { const char *set, *expect; } cases[] = {
        {"wheel.hat_surface=NOPE", "wheel.hat_surface = NOPE, expected a *SURFACE of the corner's mesh"},
        {"wheel.tyre=no_such.tir", "no_such.tir"},
        {"wheel.rim=../data/meshes/knuckle.inp", "expected a rim deck with the node sets BEAD_IN and BEAD_OUT"},
        {"wheel.tyre_load_N=90000", "wheel.tyre_load_N = 90000, expected a load the tyre carries: the load 90000 N deflects the tyre by"},
        {"map.band_hz=[1000, 200]", "map.band_hz"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *sets[3] = {"mesh.inp=../data/meshes/corner_coarse.inp", "wheel.rim=../data/meshes/rim_a_coarse.inp",
                               cases[i].set};
        fe_cea_study s;
        sq_error e;
        char msg[1200];
        int rc;
        sq_error_clear(&e);
        rc = fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 3, &s, &e);
        if (rc == SQ_OK) fe_cea_study_free(&s);
        cr_expect(rc == SQ_ERR_INPUT || rc == SQ_ERR_IO, "case %zu accepted (%d)", i, rc);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, cases[i].expect) != NULL, "case %zu:\n  got      %s\n  expected %s", i, msg, cases[i].expect);
    }
}
