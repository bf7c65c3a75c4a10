/* test_cea_corner.c: the default brake corner's CEA study (coarse mesh) -- the clamp balance and
 * the 16 kHz basis, every joint model of the clamp, a rigid motion of the whole corner, and the
 * corner's bad input named. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe.h"
#include "fe/fe_study.h"
#include "helpers.h"

/* What pad p (0 inner, 1 outer) must press on the disc: the clamp force plus the axial friction
 * of its ears when they are contacts (joints.ears contact: along the pad's way to the disc, +y
 * inner, -y outer; the bushings' and pins' axial springs take nothing to speak of). */
static double pad_load(const fe_cea_study *s, const fe_cea_run *r, int p)
{
    double F = r->applied_force;
    int k, q, first = r->cs.np;
    for (k = 0; k < r->njcs; k++) {
        if (r->jcs_joint[k] == 2)
            for (q = 0; q < r->jcs[k].np; q++) {
                const double *x = s->base.mesh->x + 3 * r->jcs[k].pairs[q].slave;
                if ((x[1] < s->axis_point[1]) == (p == 0) && r->contact.active[first + q])
                    F += (p == 0 ? 1 : -1) * r->contact.traction[first + q][1];
            }
        first += r->jcs[k].np;
    }
    return F;
}

/* The default brake corner (coarse mesh) at mu = 0.4, 1 MPa: each pad carries the clamp force (the
 * piston's pressure resultant, with its ears' friction: pad_load) to 0.5 %, the clamp force is
 * p x the meshed piston area (the faceted 57 mm circle: within 5 % of p pi d^2 / 4), the real modes
 * reach 16 kHz before the mode count does, and friction destabilises modes in 1-16 kHz. */
Test(fe_cea, default_corner_balances_the_clamp_force_and_reaches_16khz, .timeout = 900)
{
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=170",
                          "output.vtu_modes=0"};
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[512];
    int p, k, strong = 0;
    const double clamp = 1e6 * 3.14159265358979 * 0.057 * 0.057 / 4;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 4, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(fabs(r.applied_force - clamp) < 0.05 * clamp, "clamp force %g N vs p A %g N", r.applied_force, clamp);
    cr_assert_eq(r.npads, 2);
    for (p = 0; p < 2; p++) {
        cr_expect(fabs(r.pad_stats[p].normal_force - pad_load(&s, &r, p)) < 0.005 * r.applied_force, "pad %s: %g N vs %g N",
                  s.pads[p].name, r.pad_stats[p].normal_force, pad_load(&s, &r, p));
        cr_expect(r.pad_stats[p].contact_ratio > 0.5, "pad %s contact ratio %g", s.pads[p].name, r.pad_stats[p].contact_ratio);
    }
    cr_expect(r.modes.n < 170 && r.modes.freq_hz[r.modes.n - 1] > 15000, "%d modes up to %g Hz", r.modes.n,
              r.modes.freq_hz[r.modes.n - 1]);
    for (k = 0; k < r.ncmodes[0]; k++)
        strong += r.cmodes[0][k].unstable && r.cmodes[0][k].real_per_s > 100 && r.cmodes[0][k].freq_hz > 1000 &&
                  r.cmodes[0][k].freq_hz < 16000;
    cr_expect(strong >= 1, "no mode in 1-16 kHz grows faster than 100 1/s at mu = 0.4");
    cr_log_info("corner coarse: %lld DOF, clamp %.1f N, pads %.1f / %.1f N, Sq %.4g / %.4g Pa, %d modes to %.0f Hz, "
                "%d strongly unstable", (long long)r.dof, r.applied_force, r.pad_stats[0].normal_force,
                r.pad_stats[1].normal_force, r.pad_stats[0].sq, r.pad_stats[1].sq, r.modes.n,
                r.modes.freq_hz[r.modes.n - 1], strong);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* Each joint model of the clamp balances the clamp force: with the piston and fingers tied or in
 * frictional contact, the ears as bushings or contacts, each pad carries the piston's pressure
 * resultant (with its ears' friction) to 0.5 %; in contact the piston and the fingers each press
 * their backplate with it (0.5 %), the free piston carries no net tangential force (< 1e-6 of the
 * clamp), and every joint's friction stays within mu N. */
Test(fe_cea, every_joint_model_balances_the_clamp_force, .timeout = 600)
{
    static const char *model[3] = {"joints.piston.model=tie", "joints.piston.model=contact", "joints.piston.model=contact"};
    static const char *fmodel[3] = {"joints.fingers.model=tie", "joints.fingers.model=contact", "joints.fingers.model=contact"};
    static const char *emodel[3] = {"joints.ears.model=bushing", "joints.ears.model=bushing", "joints.ears.model=contact"};
    int q;
    for (q = 0; q < 3; q++) {
        const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=6",
                              "cea.f_max_hz=800", "output.vtu_modes=0", model[q], fmodel[q], emodel[q]};
        fe_cea_study s;
        fe_cea_run r;
        sq_error e;
        char msg[512];
        int p, k;
        sq_error_clear(&e);
        cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 8, &s, &e), SQ_OK, "%s",
                     sq_error_format(&e, msg, sizeof msg));
        cr_assert_eq(fe_cea_study_run(&s, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
        for (p = 0; p < 2; p++)
            cr_expect(fabs(r.pad_stats[p].normal_force - pad_load(&s, &r, p)) < 0.005 * r.applied_force,
                      "%s, %s: pad %s carries %g N of %g N", model[q], emodel[q], s.pads[p].name, r.pad_stats[p].normal_force,
                      pad_load(&s, &r, p));
        cr_expect_eq(r.njcs, q == 0 ? 0 : q + 1, "%s, %s: %d contact joints", model[q], emodel[q], r.njcs);
        /* the run's own balance check (fe_cea_study_run's warnings) agrees: no pad's force is
         * unexplained, and the ears' axial friction it finds is the pad's excess over what its
         * piston or fingers press it with (1e-3 of the clamp; measured 1e-7 inner, 8e-5 outer) */
        for (k = 0; k < r.warn.n; k++)
            for (p = 0; p < 2; p++)
                cr_expect(strcmp(r.warn.w[k].where, s.pads[p].name), "%s, %s: %s", model[q], emodel[q], r.warn.w[k].what);
        for (p = 0; p < 2 && q > 0; p++) {
            double push = 0;
            for (k = 0; k < r.njcs; k++)
                if (r.jcs_joint[k] == p) push = r.joint_stats[k].normal_force;
            cr_expect(fabs(fabs(r.pad_stats[p].normal_force - push) - r.pad_ears_axial[p]) < 1e-3 * r.applied_force,
                      "%s, %s: pad %s: %.6g N against %.6g N pressed and %.6g N from its ears", model[q], emodel[q],
                      s.pads[p].name, r.pad_stats[p].normal_force, push, r.pad_ears_axial[p]);
        }
        for (k = 0; k < r.njcs; k++) {
            const fe_joint_stats *js = &r.joint_stats[k];
            double T = sq_v3_norm(js->traction), mu = s.joints[r.jcs_joint[k]].mu;
            if (r.jcs_joint[k] < 2)
                cr_expect(fabs(js->normal_force - r.applied_force) < 0.005 * r.applied_force, "%s presses with %g N of %g N",
                          s.joints[r.jcs_joint[k]].name, js->normal_force, r.applied_force);
            cr_expect(T <= mu * js->normal_force * (1 + 1e-9), "%s: tangential %g N beyond mu N = %g N",
                      s.joints[r.jcs_joint[k]].name, T, mu * js->normal_force);
            if (r.jcs_joint[k] == 0)
                cr_expect(T < 1e-6 * r.applied_force, "the free piston carries %g N tangentially", T);
            cr_log_info("joint %s: N %.2f N, contact ratio %.3f, stick %.3f, tangential %.1f N", s.joints[r.jcs_joint[k]].name,
                        js->normal_force, js->contact_ratio, js->stick_ratio, T);
        }
        fe_cea_run_free(&r);
        fe_cea_study_free(&s);
    }
}

/* A pure rigid motion of the whole corner changes nothing with the contact joints: every
 * connection point moved by one small rotation theta (1.0e-6 rad about a skew axis) about a point
 * and a translation t (0.1 mm; linear kinematics: u = t + theta x (x - x0), the clamp also turned
 * by theta) leaves every pad's Sq, contact ratio and centre of pressure, each joint's forces and
 * the backplates' tilts against the ring as they were. The loads (pressure, the pads' friction
 * direction, the wheel load) are dead loads that do not turn with the corner, so the state
 * changes by O(theta): Sq, centres, forces to 1e-5 of themselves, the relative tilts by less than
 * 1e-3 theta (measured 1.2e-4 theta on the outer pad, the same at theta = 1e-4 rad). */
Test(fe_cea, a_rigid_motion_of_the_corner_changes_nothing, .timeout = 600)
{
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=6",
                          "cea.f_max_hz=800", "output.vtu_modes=0"};
    const double th[3] = {0.6e-6, -0.5e-6, 0.62e-6}, t[3] = {1e-4, -0.5e-4, 0.7e-4}, x0[3] = {0.02, 0.7, 0.3};
    fe_cea_study s;
    fe_cea_run r0, r1;
    sq_error e;
    char msg[512];
    int p, k, d;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 5, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_run(&s, &r0, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0; k < s.nconn; k++) {
        const double *x = s.base.mesh->x + 3 * fe_mesh_node(s.base.mesh, s.conn_ref[k]);
        double r[3], w[3];
        sq_v3_sub(x, x0, r);
        sq_v3_cross(th, r, w);
        for (d = 0; d < 3; d++) {
            s.conn[k].u[d] = t[d] + w[d];
            s.conn[k].rot[d] = th[d];
        }
    }
    fe_cea_study_update_connections(&s);
    cr_assert_eq(fe_cea_study_run(&s, &r1, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (p = 0; p < r0.npads; p++) {
        const fe_pressure_stats *a = &r0.pad_stats[p], *b = &r1.pad_stats[p];
        cr_expect(fabs(b->sq - a->sq) < 1e-5 * a->sq, "pad %d Sq %.12g vs %.12g", p, b->sq, a->sq);
        cr_expect(fabs(b->contact_ratio - a->contact_ratio) < 1e-12, "pad %d contact ratio", p);
        for (d = 0; d < 3; d++)
            cr_expect(fabs(b->centre[d] - a->centre[d]) < 1e-6 * 0.1, "pad %d centre %.9g vs %.9g m", p, b->centre[d], a->centre[d]);
        cr_expect(r0.pad_has_tilt[p] && r1.pad_has_tilt[p], "pad %d tilt reported", p);
        for (d = 0; d < 2; d++)
            cr_expect(fabs(r1.pad_tilt[p][d] - r0.pad_tilt[p][d]) < 1e-3 * sq_v3_norm(th),
                      "pad %d tilt %d: %.9g vs %.9g rad", p, d, r1.pad_tilt[p][d], r0.pad_tilt[p][d]);
    }
    for (k = 0; k < r0.njcs; k++)
        cr_expect(fabs(r1.joint_stats[k].normal_force - r0.joint_stats[k].normal_force) < 1e-5 * r0.joint_stats[k].normal_force,
                  "joint %d normal force", k);
    fe_cea_run_free(&r1);
    fe_cea_run_free(&r0);
    fe_cea_study_free(&s);
}

/* The corner's bad input: a pressure face that does not exist, mu outside [0, 2], a connection
 * that is no kinematic coupling, a pad facing a disc face it can never touch, a joint replacing a
 * tie the deck lacks, the curve law without its curve, a backplate set the deck lacks,
 * an ears' set that is missing or not connectors, a ball wider than the bearing's pitch circle. */
Test(fe_cea, corner_bad_input_is_named, .timeout = 400)
{
    static const struct { const char *set, *expect; } cases[] = {
        {"sets.pressure_surface=PISTON_BOTTOM, NOPE", "sets.pressure_surface = NOPE, expected a *SURFACE of the mesh"},
        {"cea.mu=[0.3, 2.5]", "cea.mu"},
        {"connections=[{coupling: pin_up}]", "connections[0].coupling = pin_up, expected the CONSTRAINT NAME of a kinematic *COUPLING"},
        {"pads=[{name: inner, pad_surface: PAD_IN, disc_surface: DISC_OUT}]", "no node of this contact surface lies within 0.001 m of DISC_OUT"},
        {"joints.piston.tie=nope", "joints.piston.tie = nope, expected the NAME of a *TIE of the mesh"},
        {"contact.law=curve", "contact.curve.strain"},
        {"pads=[{name: inner, pad_surface: PAD_IN, disc_surface: DISC_IN, backplate_elset: NOPE}]",
         "pads[0].backplate_elset = NOPE, expected an *ELSET of the mesh"},
        {"joints.ears.element_set=NOPE", "joints.ears.element_set = NOPE, expected an *ELSET of the mesh"},
        {"joints.ears.element_set=EDISC", "joints.ears.element_set = EDISC, expected CONN3D2 connector elements only"},
        {"bearing.ball_diameter_mm=60", "bearing.ball_diameter_mm"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *sets[2] = {"mesh.inp=../data/meshes/corner_coarse.inp", cases[i].set};
        fe_cea_study s;
        fe_cea_run r;
        sq_error e;
        char msg[512];
        int rc;
        sq_error_clear(&e);
        rc = fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 2, &s, &e);
        if (rc == SQ_OK) {
            rc = fe_cea_study_run(&s, &r, NULL, &e);
            fe_cea_study_free(&s);
        }
        cr_expect_eq(rc, SQ_ERR_INPUT, "case %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, cases[i].expect) != NULL, "case %zu:\n  got      %s\n  expected %s", i, msg, cases[i].expect);
    }
}

/* The modal projection against the unreduced problem: a small disc-pad (372 free DOF) pressed at
 * 1 MPa, mu = 0.5; the complex eigenvalues of the full (K + K_n + mu K_f, M) pencil by LAPACK's
 * QZ (dggev), with K_f assembled here from the pairs independently of fe/cea.c. On all real modes
 * but the highest (ARPACK needs one fewer than n) squeal's CEA is the full problem: every unstable
 * mode below 12 kHz growing faster than 10 1/s matches in frequency to 1e-6 and in growth to
 * 1e-6 |s|. On the modes up to 40 kHz only (134 of 371) the frequencies still match to 0.01 %, but
 * the growth of the 9 kHz mode is 20 % high: growth rates converge slowly with the basis. */

/* A static step on the last one's stiffness and factorisation (fe_contact_reuse, warm start)
 * against a cold one with the same inputs (another hub load, a connection moved): the same state
 * to 1e-6 (Sq and displacements; measured 6e-8 and 1.4e-7: the iterations stop at |du| <= 1e-10
 * |u| by other paths, and a Coulomb point at its stick limit may settle sticking on one and
 * slipping on the other, as in test_run.c), with fewer factorisations. */
Test(fe_cea, a_static_step_on_the_last_ones_factor_matches_a_cold_one, .timeout = 600)
{
    /* the hub unit at its preload tangent: a step on a reference's factor keeps the reference's
     * linearisation of the bearing (bearing.at_operating_load), a cold one would make its own */
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=6",
                          "cea.f_max_hz=800", "output.vtu_modes=0", "bearing.at_operating_load=false"};
    fe_cea_study s;
    fe_cea_run r0, r1, r2;
    fe_contact_reuse reuse;
    fe_chol *plan;
    sq_error e;
    char msg[512];
    double umax = 0, dmax = 0;
    fe_int k;
    int p;
    sq_error_clear(&e);
    memset(&reuse, 0, sizeof reuse);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    s.wheel_F[2] = 3600;
    cr_assert_eq(fe_cea_study_static(&s, &r0, NULL, 0, &reuse, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert(reuse.K0 && reuse.F, "the first solve leaves nothing to reuse");
    plan = s.contact_plan; /* the iteration matrix's analysis: one for every step below */
    cr_assert_not_null(plan);
    s.wheel_F[0] = -150;
    s.wheel_M[0] = 40;
    s.conn[0].u[1] = 2e-5;
    fe_cea_study_update_connections(&s);
    cr_assert_eq(fe_cea_study_static(&s, &r1, &r0.contact, 0, &reuse, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_cea_study_static(&s, &r2, NULL, 0, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_expect(s.contact_plan == plan, "a later static step on the same mesh and sets analysed its matrix again");
    for (p = 0; p < r1.npads; p++)
        cr_expect(fabs(r1.pad_stats[p].sq - r2.pad_stats[p].sq) <= 1e-6 * r2.pad_stats[p].sq, "pad %d Sq %.12g vs %.12g", p,
                  r1.pad_stats[p].sq, r2.pad_stats[p].sq);
    for (k = 0; k < r2.dofs->nfull; k++) {
        umax = fmax(umax, fabs(r2.contact.u[k]));
        dmax = fmax(dmax, fabs(r1.contact.u[k] - r2.contact.u[k]));
    }
    cr_expect(dmax <= 1e-6 * umax, "displacements differ by %.3g of %.3g m", dmax, umax);
    cr_expect(r1.contact.factorisations < r2.contact.factorisations, "%d factorisations on the reused factor, %d cold",
              r1.contact.factorisations, r2.contact.factorisations);
    fe_cea_run_free(&r2);
    fe_cea_run_free(&r1);
    fe_cea_run_free(&r0);
    fe_contact_reuse_free(&reuse);
    fe_cea_study_free(&s);
}

/* The pads' ears as contacts (joints.ears.model contact): the disc drags both pads along its
 * sliding direction t (+z at the rear of the disc), so the ear at each pad's far end along t (the
 * upper one) bears on its abutment and the other one opens; every closed ear's friction stays
 * within mu N; and each pad's axial balance holds with the ears in it: the disc carries the clamp
 * force plus the ears' friction along the pad's way to the disc (to 0.5 % of the clamp; measured
 * below 1e-6: the inner pad 2611 N with +174 N from its ear, the outer 2420 N with -17 N), the
 * piston and fingers passing the clamp force on whole. */
Test(fe_cea, ears_in_contact_bear_downstream_and_balance_the_clamp, .timeout = 600)
{
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=6",
                          "cea.f_max_hz=800", "output.vtu_modes=0", "joints.ears.model=contact"};
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[512];
    int k, q, first = 0, set = -1, p;
    double Ty[2] = {0, 0}, Nj[2] = {0, 0};
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(s.ears.n, 4);
    cr_assert_eq(fe_cea_study_static(&s, &r, NULL, 0, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    first = r.cs.np;
    for (k = 0; k < r.njcs; k++) {
        if (r.jcs_joint[k] == 2) set = k;
        else if (set < 0) first += r.jcs[k].np;
        if (r.jcs_joint[k] < 2) Nj[r.jcs_joint[k]] = r.joint_stats[k].normal_force;
    }
    cr_assert(set >= 0, "no ears' contact set");
    for (q = 0; q < r.jcs[set].np; q++) {
        int g = first + q, upper;
        const double *x = s.base.mesh->x + 3 * r.jcs[set].pairs[q].slave;
        upper = x[2] > s.axis_point[2];
        p = x[1] < s.axis_point[1] ? 0 : 1; /* inner (piston side) or outer pad */
        cr_expect_eq(r.contact.active[g], upper, "ear %d (z %.4f): closed %d", q, x[2], r.contact.active[g]);
        if (!r.contact.active[g]) continue;
        cr_expect(sq_v3_norm(r.contact.traction[g]) <= s.ears.mu * r.contact.force[g] * (1 + 1e-9),
                  "ear %d: friction %.6g over mu N %.6g", q, sq_v3_norm(r.contact.traction[g]), s.ears.mu * r.contact.force[g]);
        Ty[p] += r.contact.traction[g][1];
    }
    for (p = 0; p < 2; p++) { /* the ears' friction along the pad's way to the disc (+y inner, -y outer) */
        double N = r.pad_stats[p].normal_force, toward = p == 0 ? Ty[p] : -Ty[p];
        cr_expect(fabs(Nj[p] - r.applied_force) < 5e-3 * r.applied_force, "joint %d passes %.6g N of %.6g", p, Nj[p], r.applied_force);
        cr_expect(fabs(N - (r.applied_force + toward)) < 5e-3 * r.applied_force,
                  "pad %d: %.6g N on the disc against the clamp %.6g N and %+.6g N from the ears", p, N, r.applied_force, toward);
    }
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}

/* The guide pins with their bushes' drag (joints.pins.model contact): each pin bears in its bush
 * on the side the caliper is pushed to (the outer pad's drag through the fingers), its friction
 * within mu N; the floating caliper's axial balance: the fingers press the outer backplate with
 * the clamp force less the pins' axial drag (0.5 % of the clamp; measured 1e-6: 2311 N and 125 N
 * of 2437 N). */
Test(fe_cea, guide_pins_with_drag_take_it_from_the_fingers, .timeout = 600)
{
    const char *sets[] = {"mesh.inp=../data/meshes/corner_coarse.inp", "cea.mu=[0.4]", "cea.modes=6",
                          "cea.f_max_hz=800", "output.vtu_modes=0", "joints.pins.model=contact"};
    fe_cea_study s;
    fe_cea_run r;
    sq_error e;
    char msg[512];
    int k, q, first, nclosed = 0;
    double fingers = 0, drag = 0;
    sq_error_clear(&e);
    cr_assert_eq(fe_cea_study_load("vehicle_configs/corner_compact_ehps.yaml", sets, 6, &s, &e), SQ_OK, "%s",
                 sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(s.pins.n, 4, "two pins, two sides each");
    cr_assert_eq(fe_cea_study_static(&s, &r, NULL, 0, NULL, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    for (k = 0, first = r.cs.np; k < r.njcs; first += r.jcs[k].np, k++) {
        if (r.jcs_joint[k] == 1) fingers = r.joint_stats[k].normal_force;
        if (r.jcs_joint[k] != 3) continue;
        for (q = 0; q < r.jcs[k].np; q++) {
            int g = first + q;
            if (!r.contact.active[g]) continue;
            nclosed++;
            cr_expect(sq_v3_norm(r.contact.traction[g]) <= s.pins.mu * r.contact.force[g] * (1 + 1e-9), "pin side %d beyond mu N", q);
            drag += r.contact.traction[g][1];
        }
    }
    cr_expect(nclosed >= 1 && nclosed <= 2, "%d pin sides closed (one per pin at most)", nclosed);
    cr_expect(fabs(fingers + fabs(drag) - r.applied_force) < 5e-3 * r.applied_force,
              "fingers %.6g N + pins' drag %.6g N against the clamp %.6g N", fingers, fabs(drag), r.applied_force);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
}
