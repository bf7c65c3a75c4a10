/* test_suspension.c: the FE corner held by the suspension's links (issue 14 item 1, the coupled
 * corner) against the ODE axle the links come from (squeal kc's wheel-centre vertical rate and
 * fore-aft and lateral compliance), and what the corner itself adds to them. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge/br.h"
#include "fe/fe_study.h"
#include "fe_helpers.h"
#include "helpers.h"
#include "mbd_helpers.h"

/* The wheel point's displacement in the static solution r (the hub node's motion carried to it). */
static void wheel_point_motion(const fe_cea_study *s, const fe_cea_run *r, double *w)
{
    const double *u = r->contact.u + 6 * s->wheel_ref, *x = s->base.mesh->x + 3 * s->wheel_ref;
    double d[3], t[3];
    int k;
    sq_v3_sub(s->wheel_point, x, d);
    sq_v3_cross(u + 3, d, t);
    for (k = 0; k < 3; k++) w[k] = u[k] + t[k];
}

/* The energy of unit rigid motion `ax` (0-2 translations, 3-5 rotations about the wheel point)
 * in K (free DOFs of map), and of the links of s alone. */
static void rigid_energy(const fe_cea_study *s, const fe_dofmap *map, const fe_csc *K, int ax, double *E, double *El)
{
    double *q = sq_calloc((size_t)map->nfree, sizeof *q), *Kq = sq_calloc((size_t)map->nfree, sizeof *Kq);
    double th[3] = {0, 0, 0}, tr[3] = {0, 0, 0};
    fe_int f;
    int i, a, b;
    cr_assert(q && Kq);
    if (ax < 3) tr[ax] = 1;
    else th[ax - 3] = 1;
    for (f = 0; f < map->nfree; f++) {
        fe_int full = map->full_of[f];
        int d = (int)(full % 6);
        double r[3], v[3];
        sq_v3_sub(s->base.mesh->x + 3 * (full / 6), s->wheel_point, r);
        sq_v3_cross(th, r, v);
        q[f] = d < 3 ? tr[d] + v[d] : th[d - 3];
    }
    fe_csc_symv(K, q, Kq);
    *E = *El = 0;
    for (f = 0; f < map->nfree; f++) *E += q[f] * Kq[f];
    for (i = 0; i < s->nconn; i++) {
        int n = (int)(s->conn[i].dofs[1] - s->conn[i].dofs[0] + 1);
        double r[3], v[3], u[6];
        sq_v3_sub(s->base.mesh->x + 3 * s->conn_node[i], s->wheel_point, r);
        sq_v3_cross(th, r, v);
        for (a = 0; a < 6; a++) u[a] = a < 3 ? tr[a] + v[a] : th[a - 3];
        for (a = 0; a < n; a++)
            for (b = 0; b < n; b++) *El += u[a] * s->conn[i].K[n * a + b] * u[b];
    }
    sq_free(q);
    sq_free(Kq);
}

/* The corner (coarse mesh, brake pressure 1 MPa so the pads clamp the disc, the hub unit at its
 * operating load) on the left side's links at the K&C rig's design load (the links with their
 * beams in series, as squeal run couples them), from a cold static step; then +500 N at the wheel
 * centre along x, y and z in turn, each a static step on the first one's stiffness and factor.
 * The wheel point's motion per force is the corner's compliance there. The independent reference
 * is squeal kc on the same ODE axle with the same knuckle: its wheel centre on the flexible parts
 * (mbd_kc_flexible: the links' beams, the FE knuckle condensed -- knuckle_coarse.inp, the coarse
 * corner's knuckle node for node -- as the MBD's flexible knuckle).
 * - Every newton of the extra load goes through the links (their force change: -500 N to 1e-5 N).
 * - Vertical rate, fore-aft and lateral compliance equal kc's to 2 % (issue 14's done-when).
 * - Against kc's rigid knuckle the vertical rate holds too (2 %), and fore-aft and lateral the
 *   corner is far more compliant (measured 1.07 against 0.58 mm/kN, 0.55 against 0.21): the wheel
 *   load's steering moment bends the knuckle's arms toward the tie rod and the strut, which the
 *   held corner never loads (its own compliance there 0.007 mm/kN) -- what the FE knuckle is.
 * - The corner's tangent without the links stores no energy in rigid translations (1e-9 of the
 *   links') and little in rigid rotations (0.1-0.7 % of the links': contact and tie pairs whose
 *   points are apart, e.g. the ties' 1 mm position tolerance, resist a turn of the whole). */
Test(suspension, the_coupled_corner_against_the_kc_wheel_centre_rates, .timeout = 900)
{
    static const char *const sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.modes=12"};
    static const char *const pts[6] = {"wheel_centre", "lca_outer", "tierod_outer", "strut_knuckle",
                                       "caliper_mount_upper", "caliper_mount_lower"};
    char dbuf[1024], file[1200], set[1400];
    const char *vsets[1] = {set};
    mbd_config c;
    mbd_kc kc;
    mbd_links L;
    mbd_axle_input in;
    mbd_axle_result *res = sq_calloc(1, sizeof *res);
    br_case *bc = sq_calloc(1, sizeof *bc);
    fe_cea_study s;
    fe_cea_run r0;
    fe_contact_reuse reuse;
    sq_error e;
    char msg[1024];
    double w0[3], F0[3];
    int d, i;
    sq_error_clear(&e);
    { /* the coarse corner's knuckle, condensed for the MBD */
        fe_mesh *m = NULL;
        br_condensed kn;
        cr_assert_eq(fe_mesh_read_inp("data/meshes/knuckle_coarse.inp", &m, &e), SQ_OK, "%s",
                     sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_condense(m, pts, 6, NULL, 0, &kn, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        snprintf(file, sizeof file, "%s/knuckle_coarse.condensed", th_tmpdir("suspension_kc", dbuf));
        cr_assert_eq(br_condensed_write(file, &kn, "data/meshes/knuckle_coarse.inp", &e), SQ_OK);
        br_condensed_free(&kn);
        fe_mesh_free(&m);
        snprintf(set, sizeof set, "suspension.flexible.knuckle.condensed_file=%s", file);
        c = th_vehicle_load(vsets, 1);
    }
    cr_assert(res && bc);
    sq_error_clear(&e);
    cr_assert_eq(mbd_kc_run(&c, &kc, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(mbd_kc_flexible(&c, &kc, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    memset(&in, 0, sizeof in);
    in.F[0][2] = in.F[1][2] = kc.wheel_load;
    cr_assert_eq(mbd_axle_equilibrium(&c, &in, res, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_case_from_axle("design", 0, 0, &in, res, bc, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(mbd_axle_links(&c, &in, 0, 1, &L, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 2, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_apply_to_corner(bc, 0, "design", &s, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_couple_corner(bc, &L, 0, "design", &s, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect_eq(s.nextra, s.base.nbc, "a coupled connection still held");
    memset(&reuse, 0, sizeof reuse);
    cr_assert_eq(fe_cea_study_static(&s, &r0, NULL, 1, &reuse, NULL, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    { /* the links' masses on the corner: a unit rigid translation's kinetic energy (2T) is the
       * corner's plus the links' masses along it, the links' in the knuckle frame; their sum over
       * x, y, z (the trace) is frame-free: the MBD's to 1e-9 */
        double tr = 0, add = 0;
        for (i = 0; i < MBD_NLINKS; i++) tr += L.link[i].M[0] + L.link[i].M[4] + L.link[i].M[8];
        for (d = 0; d < 3; d++) {
            double Es, Er, ml = 0;
            fe_int f;
            double *q = sq_calloc((size_t)r0.dofs->nfree, sizeof *q), *Mq = sq_calloc((size_t)r0.dofs->nfree, sizeof *Mq);
            cr_assert(q && Mq && r0.contact.sys.M && r0.contact.sys.M != s.asm_rest.M, "the links' masses not in M");
            for (f = 0; f < r0.dofs->nfree; f++) q[f] = r0.dofs->full_of[f] % 6 == d;
            fe_csc_symv(r0.contact.sys.M, q, Mq);
            for (Es = 0, f = 0; f < r0.dofs->nfree; f++) Es += q[f] * Mq[f];
            fe_csc_symv(s.asm_rest.M, q, Mq);
            for (Er = 0, f = 0; f < r0.dofs->nfree; f++) Er += q[f] * Mq[f];
            for (i = 0; i < MBD_NLINKS; i++) ml += L.link[i].M[4 * d];
            cr_log_info("rigid translation %c: corner %.4f kg, with the links %.4f (links %.4f in the vehicle frame)",
                        "xyz"[d], Er, Es, ml);
            cr_expect(fabs(Es - Er - ml) < 1e-2 * ml, "%c: the links add %g kg, their masses %g", "xyz"[d], Es - Er, ml);
            add += Es - Er;
            sq_free(q);
            sq_free(Mq);
        }
        cr_expect(fabs(add - tr) < 1e-9 * tr, "the links' masses %g kg on the corner, %g in the MBD (trace)", add, tr);
        /* each a bar of its beam pivoting about its body end: m/3 (the strut along its axis: the
         * damper tube whole), from the config's sections and the hardpoints at the design load */
        cr_expect(fabs(L.link[MBD_LINK_LCA].M[0] - 1.19) < 0.02 && fabs(L.link[MBD_LINK_TIEROD].M[0] - 0.197) < 0.005,
                  "LCA %g, tie rod %g kg", L.link[MBD_LINK_LCA].M[0], L.link[MBD_LINK_TIEROD].M[0]);
    }
    for (d = 0; d < 6; d++) {
        double E, El;
        rigid_energy(&s, r0.dofs, r0.contact.sys.K, d, &E, &El);
        cr_log_info("rigid %s %c: the corner's energy %.4g, the links' %.4g", d < 3 ? "translation" : "rotation",
                    "xyzxyz"[d], E - El, El);
        cr_expect(fabs(E - El) < (d < 3 ? 1e-6 : 1e-2) * El, "rigid motion %d: the corner %g against the links %g", d,
                  E - El, El);
    }
    wheel_point_motion(&s, &r0, w0);
    memcpy(F0, s.wheel_F, sizeof F0);
    for (d = 0; d < 3; d++) {
        fe_cea_run r1;
        double w1[3], cmp, ref, rig, Fl[3] = {0, 0, 0};
        memcpy(s.wheel_F, F0, sizeof F0);
        s.wheel_F[d] += 500;
        cr_assert_eq(fe_cea_study_static(&s, &r1, &r0.contact, 0, &reuse, NULL, &e), SQ_OK, "%s",
                     sq_error_format(&e, msg, sizeof msg));
        wheel_point_motion(&s, &r1, w1);
        for (i = 0; i < s.nconn; i++) { /* the links' force change */
            int n = (int)(s.conn[i].dofs[1] - s.conn[i].dofs[0] + 1), a, b;
            const double *ua = r0.contact.u + 6 * s.conn_node[i], *ub = r1.contact.u + 6 * s.conn_node[i];
            for (a = 0; a < 3; a++)
                for (b = 0; b < n; b++) Fl[a] -= s.conn[i].K[n * a + b] * (ub[b] - ua[b]);
        }
        for (i = 0; i < 3; i++)
            cr_expect(fabs(Fl[i] + (i == d) * 500) < 1e-5, "direction %d: the links' force change %g %g %g N", d, Fl[0],
                      Fl[1], Fl[2]);
        cmp = (w1[d] - w0[d]) / 500;
        ref = d == 0 ? kc.flex_long_compliance[0] : d == 1 ? kc.flex_lat_compliance[0] : 1 / kc.flex_vertical_rate[0];
        rig = d == 0 ? kc.long_compliance[0] : d == 1 ? kc.lat_compliance[0] : 1 / kc.vertical_rate[0];
        cr_log_info("direction %d: the coupled corner's compliance %.5g mm/kN against kc's %.5g on the flexible parts "
                    "(%+.2f %%), %.5g on its rigid knuckle (%+.2f %%)", d, cmp * 1e6, ref * 1e6, 100 * (cmp / ref - 1),
                    rig * 1e6, 100 * (cmp / rig - 1));
        cr_expect(fabs(cmp / ref - 1) < 0.02, "direction %d: %g against kc's %g mm/kN", d, cmp * 1e6, ref * 1e6);
        if (d == 2) cr_expect(fabs(cmp / rig - 1) < 0.02, "vertical: %g against kc's rigid %g mm/kN", cmp * 1e6, rig * 1e6);
        else cr_expect(cmp > 1.5 * rig, "direction %d: %g not above kc's rigid %g mm/kN", d, cmp * 1e6, rig * 1e6);
        fe_cea_run_free(&r1);
    }
    fe_cea_run_free(&r0);
    fe_contact_reuse_free(&reuse);
    fe_cea_study_free(&s);
    mbd_config_free(&c);
    sq_free(res);
    sq_free(bc);
}

/* A case read back from its bridge file (as squeal run does) couples the corner as the case it
 * was written from: the knuckle's rotation is fitted again from the points (the file has none;
 * coupling with it unset left every spring zero and the corner free: caught on the draft corner).
 * On that coupled corner (issue 14's third bullet) a falling friction curve raises the real parts:
 * their sum over the 2m roots rises by exactly -tr(c_f), linear in the slope, as on the held corner
 * with its wheel (wheel/the_corner_with_its_wheel). */
Test(suspension, a_case_read_back_couples_the_corner_as_written, .timeout = 600)
{
    static const char *const sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.modes=12", "cea.mu=[0.3]",
                                       "cea.sensitivities=false", "cea.track_modes=false", "output.vtu_modes=0"};
    mbd_config c = th_vehicle_load(NULL, 0);
    mbd_links L;
    mbd_axle_input in;
    mbd_axle_result *res = sq_calloc(1, sizeof *res);
    br_case *bc = sq_calloc(1, sizeof *bc), *back = NULL;
    fe_cea_study s1, s2;
    sq_error e;
    char msg[1024], dbuf[1024], path[1200];
    int n, i, k;
    cr_assert(res && bc);
    sq_error_clear(&e);
    memset(&in, 0, sizeof in); /* a steered, braked case: the knuckle turned 0.47 rad */
    in.steering_wheel_angle_deg = -480;
    for (i = 0; i < 2; i++) {
        in.F[i][0] = -1000;
        in.F[i][2] = 4000;
        in.M[i][1] = 300;
    }
    in.F[0][1] = -850;
    cr_assert_eq(mbd_axle_equilibrium(&c, &in, res, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_case_from_axle("steered", -480, 0, &in, res, bc, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(mbd_axle_links(&c, &in, 1, 1, &L, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    snprintf(path, sizeof path, "%s/steered.bridge", th_tmpdir("coupled_back", dbuf));
    cr_assert_eq(br_write(path, bc, 1, &e), SQ_OK);
    cr_assert_eq(br_read(path, &back, &n, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, &s1, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, &s2, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_apply_to_corner(bc, 1, "steered", &s1, &e), SQ_OK);
    cr_assert_eq(br_couple_corner(bc, &L, 1, "steered", &s1, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(br_apply_to_corner(&back[0], 1, path, &s2, &e), SQ_OK);
    cr_assert_eq(br_couple_corner(&back[0], &L, 1, path, &s2, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (i = 0; i < s1.nconn; i++) {
        int nd = (int)(s1.conn[i].dofs[1] - s1.conn[i].dofs[0] + 1);
        double big = 0, fb = 0;
        cr_expect(s1.conn[i].coupled && s2.conn[i].coupled);
        for (k = 0; k < nd * nd; k++) big = fmax(big, fabs(s1.conn[i].K[k]));
        for (k = 0; k < nd; k++) fb = fmax(fb, fabs(s1.conn[i].f[k]));
        cr_expect(big > 1e4, "%s: no spring", s1.conn[i].coupling);
        for (k = 0; k < nd * nd; k++)
            cr_expect(fabs(s1.conn[i].K[k] - s2.conn[i].K[k]) <= 1e-9 * big, "%s K[%d]: %g against %g", s1.conn[i].coupling,
                      k, s2.conn[i].K[k], s1.conn[i].K[k]);
        /* the file keeps 12 digits of millimetres: the motions to ~1e-12 m, the wrench at them to 1e-6 */
        for (k = 0; k < nd; k++)
            cr_expect(fabs(s1.conn[i].f[k] - s2.conn[i].f[k]) <= 1e-6 * fb, "%s f[%d]: %g against %g",
                      s1.conn[i].coupling, k, s2.conn[i].f[k], s1.conn[i].f[k]);
        cr_expect(s1.conn[i].M[0] > 0.1, "%s: no mass", s1.conn[i].coupling); /* the links' masses (kg) */
        for (k = 0; k < 9; k++)
            cr_expect(fabs(s1.conn[i].M[k] - s2.conn[i].M[k]) <= 1e-9 * s1.conn[i].M[0], "%s M[%d]: %g against %g",
                      s1.conn[i].coupling, k, s2.conn[i].M[k], s1.conn[i].M[k]);
    }
    { /* the friction slope on the coupled corner */
        static fe_cea_run r;
        double sum[3];
        int na = 0;
        cr_assert_eq(fe_cea_study_run(&s1, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        cr_assert_gt(r.modes.n, 0);
        cr_expect(r.modes.freq_hz[0] < 30, "the coupled corner's lowest mode %.2f Hz: not on its links", r.modes.freq_hz[0]);
        th_slope_sums(&s1, &r, sum, &na);
        cr_log_info("coupled corner: the real parts' sum over the %d states %.10g, %.10g, %.10g 1/s at dmu/dv 0, -0.5, -1 s/m "
                    "(%d pairs; lowest mode %.2f Hz)", 2 * r.modes.n, sum[0], sum[1], sum[2], na, r.modes.freq_hz[0]);
        cr_expect(na > 0 && sum[1] > sum[0], "a falling friction curve does not raise the real parts' sum: %.10g against %.10g",
                  sum[1], sum[0]);
        cr_expect(fabs((sum[2] - sum[0]) - 2 * (sum[1] - sum[0])) < 1e-9 * fabs(sum[2] - sum[0]) + 1e-9 * fabs(sum[0]),
                  "not linear in the slope: %.12g, %.12g", sum[2] - sum[0], sum[1] - sum[0]);
        fe_cea_run_free(&r);
    }
    fe_cea_study_free(&s1);
    fe_cea_study_free(&s2);
    sq_free(back);
    sq_free(res);
    sq_free(bc);
    mbd_config_free(&c);
}

static char out[1 << 16], errtext[1 << 16];

/* squeal run with pipeline.suspension coupled (the draft corner, few modes): the case says so,
 * its links are in cases/NAME/suspension.txt, and the corner now has the modes of its mass on the
 * suspension's springs (the links carry no mass): the lowest real mode 10.1 Hz, where the held
 * draft corner's is 131 Hz. Against the held run (measured by hand, the draft corner with the
 * default modes): Sq straight inner 218.7 -> 221.4 kPa, outer 291.9 -> 289.1. Coupled with the
 * attribution or a bridge file: refused. */
Test(suspension, a_run_on_the_coupled_corner, .timeout = 900)
{
    char dbuf[1024], args[4096], path[1300];
    const char *dir = th_tmpdir("coupled_run", dbuf);
    br_suspension *cs = NULL;
    char *text;
    const char *p = NULL;
    int n = 0;
    sq_error e;
    snprintf(args, sizeof args,
             "run vehicle_configs/compact_ehps.yaml --quiet --out '%s' --case straight --set pipeline.corner_level=draft "
             "--set pipeline.suspension=coupled --set pipeline.attribution=false --set pipeline.reuse=false "
             "--set corner.cea.modes=12 --set corner.cea.f_max_hz=3000 --set corner.cea.mu=[0.4]", dir);
    cr_assert_eq(th_run(args, out, sizeof out, errtext, sizeof errtext), 0, "%s", errtext);
    snprintf(path, sizeof path, "%s/cases/straight/case.json", dir);
    text = th_read(path);
    cr_assert(text, "no case file");
    cr_expect(strstr(text, "\"suspension\": \"coupled\"") != NULL);
    free(text);
    snprintf(path, sizeof path, "%s/cases/straight/suspension.txt", dir);
    sq_error_clear(&e);
    cr_expect_eq(br_suspension_read(path, &cs, &n, &e), SQ_OK, "%s", e.what);
    cr_expect(n == 1 && cs[0].have[0] && !cs[0].have[1] && cs[0].side[0].flexible);
    br_suspension_free(&cs);
    snprintf(path, sizeof path, "%s/cases/straight/cea.json", dir);
    text = th_read(path);
    cr_assert(text && (p = strstr(text, "\"real_modes_hz\": [")) != NULL, "no real modes in cea.json");
    cr_expect(strtod(p + strlen("\"real_modes_hz\": ["), NULL) < 50, "the lowest mode %.20s", p);
    free(text);
    cr_expect_eq(th_run("run vehicle_configs/compact_ehps.yaml --quiet --set pipeline.suspension=coupled", out, sizeof out,
                        errtext, sizeof errtext), 1);
    cr_expect(strstr(errtext, "pipeline.suspension = coupled, expected held with pipeline.attribution") != NULL, "%s",
              errtext);
    cr_expect_eq(th_run("run vehicle_configs/compact_ehps.yaml --quiet --set pipeline.suspension=coupled --set "
                        "pipeline.attribution=false --set pipeline.bridge_file=x.bridge", out, sizeof out, errtext,
                        sizeof errtext), 1);
    cr_expect(strstr(errtext, "expected held with pipeline.bridge_file") != NULL, "%s", errtext);
}
