/* vehicle_config.c: the schema of a vehicle config (vehicle, tyres, roll, steering, brakes, load
 * cases, transient), loading with --set overrides and the checks across keys. */
#include "mbd.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

const char *const mbd_wheel_names[MBD_NWHEELS] = {"front_left", "front_right", "rear_left",
                                                  "rear_right"};
const char *const mbd_point_names[MBD_NPOINTS] = {
    "lca_front", "lca_rear", "lca_outer", "strut_spring", "strut_damping", "strut_knuckle",
    "strut_top", "tierod_inner", "tierod_outer", "wheel_centre", "caliper_mount_upper",
    "caliper_mount_lower"};

#define INF HUGE_VAL
#define V(f) offsetof(mbd_config, veh.f)
#define C(f) offsetof(mbd_case, f)
#define T(f) offsetof(mbd_config, tr.f)
#define POS (SQ_REQ | SQ_LO_OPEN)
#define U(f) offsetof(mbd_config, susp.f)
#define HP(name, idx)                                                                          \
    {"suspension.hardpoints." name "_m", SQ_T_VEC, "m", -5, 5, SQ_REQ, U(p[idx]), U(np[idx]), 3, 3, \
     NULL, NULL, NULL, "left-side point [x, y, z]"}
#define BUSH(name, f, kdef, krdef)                                                             \
    {"suspension." name ".stiffness_N_per_m", SQ_T_VEC, "N/m", 0, 1e10, SQ_LO_OPEN, U(f.k),      \
     U(f.nk), 3, 3, kdef, NULL, NULL, "[kx, ky, kz] along vehicle axes"},                       \
    {"suspension." name ".rotational_Nm_per_rad", SQ_T_VEC, "N m/rad", 0, 1e10, 0, U(f.kr),     \
     U(f.nkr), 3, 3, krdef, NULL, NULL, "[krx, kry, krz]"},                                      \
    {"suspension." name ".damping_Ns_per_m", SQ_T_NUM, "N s/m", 0, 1e7, 0, U(f.c), 0, 0, 0, "500",\
     NULL, NULL, "translational damping (dynamics only)"},                                       \
    {"suspension." name ".table_x_mm_N", SQ_T_VEC, "mm, N", -1e7, 1e7, 0, U(f.table[0]),         \
     U(f.ntable[0]), 4, 16, NULL, NULL, NULL, "nonlinear x rate: deflection, force pairs"},      \
    {"suspension." name ".table_y_mm_N", SQ_T_VEC, "mm, N", -1e7, 1e7, 0, U(f.table[1]),         \
     U(f.ntable[1]), 4, 16, NULL, NULL, NULL, "nonlinear y rate: deflection, force pairs"},      \
    {"suspension." name ".table_z_mm_N", SQ_T_VEC, "mm, N", -1e7, 1e7, 0, U(f.table[2]),         \
     U(f.ntable[2]), 4, 16, NULL, NULL, NULL, "nonlinear z rate: deflection, force pairs"}
#define BEAM(name, f, E, G, A, I, J)                                                           \
    {"suspension.flexible." name ".E_GPa", SQ_T_NUM, "GPa", 0, 1000, SQ_LO_OPEN, U(f.E_GPa), 0, 0, 0, E, \
     NULL, NULL, "Young's modulus"},                                                           \
    {"suspension.flexible." name ".G_GPa", SQ_T_NUM, "GPa", 0, 1000, SQ_LO_OPEN, U(f.G_GPa), 0, 0, 0, G, \
     NULL, NULL, "shear modulus"},                                                             \
    {"suspension.flexible." name ".area_mm2", SQ_T_NUM, "mm^2", 0, 1e6, SQ_LO_OPEN, U(f.area_mm2), 0, 0, 0, \
     A, NULL, NULL, "cross-section area"},                                                     \
    {"suspension.flexible." name ".inertia_mm4", SQ_T_NUM, "mm^4", 0, 1e9, SQ_LO_OPEN, U(f.I_mm4), 0, 0, 0, \
     I, NULL, NULL, "bending second moment (both axes)"},                                      \
    {"suspension.flexible." name ".torsion_mm4", SQ_T_NUM, "mm^4", 0, 1e9, SQ_LO_OPEN, U(f.J_mm4), 0, 0, 0, \
     J, NULL, NULL, "torsion constant"}
#define DENSITY(name, f)                                                                        \
    {"suspension.flexible." name ".density_kg_m3", SQ_T_NUM, "kg/m^3", 0, 1e5, 0, U(f.density), 0, 0, 0, \
     "7850", NULL, NULL, "the link's mass: area x length x density (steel), seen by the coupled corner"}

static const sq_key case_keys[] = {
    {"name", SQ_T_STR, "", 0, 0, SQ_REQ, C(name), 0, 0, 0, NULL, NULL, NULL, "case name"},
    {"speed_kmh", SQ_T_NUM, "km/h", 0, 250, POS, C(speed_kmh), 0, 0, 0, NULL, NULL, NULL,
     "forward speed"},
    {"brake_pressure_MPa", SQ_T_NUM, "MPa", 0, 25, SQ_REQ, C(brake_pressure_MPa), 0, 0, 0, NULL,
     NULL, NULL, "brake line pressure"},
    {"steering_wheel_angle_deg", SQ_T_NUM, "deg", -900, 900, SQ_REQ,
     C(steering_wheel_angle_deg), 0, 0, 0, NULL, NULL, NULL, "> 0 turns left"},
    {"measured_wheel_loads.front_left", SQ_T_VEC, "N, N m", -1e6, 1e6, 0, C(measured[0]),
     C(n_measured[0]), 6, 6, NULL, NULL, NULL, "[Fx, Fy, Fz, Mx, My, Mz]"},
    {"measured_wheel_loads.front_right", SQ_T_VEC, "N, N m", -1e6, 1e6, 0, C(measured[1]),
     C(n_measured[1]), 6, 6, NULL, NULL, NULL, "[Fx, Fy, Fz, Mx, My, Mz]"},
    {"measured_wheel_loads.rear_left", SQ_T_VEC, "N, N m", -1e6, 1e6, 0, C(measured[2]),
     C(n_measured[2]), 6, 6, NULL, NULL, NULL, "[Fx, Fy, Fz, Mx, My, Mz]"},
    {"measured_wheel_loads.rear_right", SQ_T_VEC, "N, N m", -1e6, 1e6, 0, C(measured[3]),
     C(n_measured[3]), 6, 6, NULL, NULL, NULL, "[Fx, Fy, Fz, Mx, My, Mz]"},
};
static const sq_schema case_schema = {"load case", case_keys, sizeof case_keys / sizeof case_keys[0],
                                      sizeof(mbd_case), NULL};

static const sq_key keys[] = {
    {"vehicle.mass_kg", SQ_T_NUM, "kg", 0, 1e5, POS, V(mass_kg), 0, 0, 0, NULL, NULL, NULL,
     "total mass m"},
    {"vehicle.sprung_mass_kg", SQ_T_NUM, "kg", 0, 1e5, POS, V(sprung_mass_kg), 0, 0, 0, NULL, NULL,
     NULL, "sprung mass m2"},
    {"vehicle.cg_height_m", SQ_T_NUM, "m", 0, 3, POS, V(cg_height_m), 0, 0, 0, NULL, NULL, NULL,
     "whole-vehicle CG height"},
    {"vehicle.sprung_cg_height_m", SQ_T_NUM, "m", 0, 3, POS, V(sprung_cg_height_m), 0, 0, 0, NULL,
     NULL, NULL, "sprung-mass CG height h + h_rc"},
    {"vehicle.unsprung_cg_height_m", SQ_T_NUM, "m", 0, 3, POS, V(unsprung_cg_height_m), 0, 0, 0,
     NULL, NULL, NULL, "unsprung-mass CG height h1"},
    {"vehicle.roll_centre_height_m", SQ_T_NUM, "m", -1, 3, SQ_REQ, V(roll_centre_height_m), 0, 0,
     0, NULL, NULL, NULL, "roll-axis height below the sprung CG, h_rc"},
    {"vehicle.yaw_inertia_kgm2", SQ_T_NUM, "kg m^2", 0, 1e6, POS, V(yaw_inertia_kgm2), 0, 0, 0,
     NULL, NULL, NULL, "I_z"},
    {"vehicle.roll_inertia_kgm2", SQ_T_NUM, "kg m^2", 0, 1e6, POS, V(roll_inertia_kgm2), 0, 0, 0,
     NULL, NULL, NULL, "I_xs, sprung mass about the roll axis"},
    {"vehicle.roll_yaw_product_kgm2", SQ_T_NUM, "kg m^2", -1e5, 1e5, 0, V(roll_yaw_product_kgm2),
     0, 0, 0, "0", NULL, NULL, "I_xz of the sprung mass"},
    {"vehicle.wheelbase_m", SQ_T_NUM, "m", 0, 20, POS, V(wheelbase_m), 0, 0, 0, NULL, NULL, NULL,
     "L"},
    {"vehicle.cg_to_front_axle_m", SQ_T_NUM, "m", 0, 20, POS, V(cg_to_front_axle_m), 0, 0, 0, NULL,
     NULL, NULL, "a (b = L - a)"},
    {"vehicle.track_front_m", SQ_T_NUM, "m", 0, 5, POS, V(track_front_m), 0, 0, 0, NULL, NULL,
     NULL, "front track"},
    {"vehicle.track_rear_m", SQ_T_NUM, "m", 0, 5, POS, V(track_rear_m), 0, 0, 0, NULL, NULL, NULL,
     "rear track"},
    {"tyres.loaded_radius_m", SQ_T_NUM, "m", 0, 2, POS, V(loaded_radius_m), 0, 0, 0, NULL, NULL,
     NULL, "loaded tyre radius R"},
    {"tyres.cornering_stiffness_front_N_per_rad", SQ_T_NUM, "N/rad", 0, 1e7, POS,
     V(cornering_front_N_per_rad), 0, 0, 0, NULL, NULL, NULL, "C_f, both front tyres"},
    {"tyres.cornering_stiffness_rear_N_per_rad", SQ_T_NUM, "N/rad", 0, 1e7, POS,
     V(cornering_rear_N_per_rad), 0, 0, 0, NULL, NULL, NULL, "C_r, both rear tyres"},
    {"tyres.pneumatic_trail_m", SQ_T_NUM, "m", 0, 0.2, 0, V(pneumatic_trail_m), 0, 0, 0, "0.03",
     NULL, NULL, "aligning-torque arm"},
    {"roll.stiffness_front_Nm_per_deg", SQ_T_NUM, "N m/deg", 0, 1e6, POS,
     V(roll_stiffness_front_Nm_per_deg), 0, 0, 0, NULL, NULL, NULL, "front axle roll stiffness"},
    {"roll.stiffness_rear_Nm_per_deg", SQ_T_NUM, "N m/deg", 0, 1e6, SQ_REQ,
     V(roll_stiffness_rear_Nm_per_deg), 0, 0, 0, NULL, NULL, NULL, "rear axle roll stiffness"},
    {"roll.damping_Nms_per_rad", SQ_T_NUM, "N m s/rad", 0, 1e7, SQ_REQ,
     V(roll_damping_Nms_per_rad), 0, 0, 0, NULL, NULL, NULL, "C_phi, total"},
    {"steering.ratio", SQ_T_NUM, "-", 0, 1, POS, V(steering_ratio), 0, 0, 0, NULL, NULL, NULL,
     "road-wheel / steering-wheel angle"},
    {"steering.ackermann_fraction", SQ_T_NUM, "-", 0, 1.5, 0, V(ackermann), 0, 0, 0, "1", NULL,
     NULL, "share of ideal Ackermann"},
    {"brake.front.piston_diameter_mm", SQ_T_NUM, "mm", 0, 200, POS, V(front_piston_diameter_mm),
     0, 0, 0, NULL, NULL, NULL, "caliper piston diameter"},
    {"brake.front.friction_radius_m", SQ_T_NUM, "m", 0, 1, POS, V(front_friction_radius_m), 0, 0,
     0, NULL, NULL, NULL, "effective pad friction radius"},
    {"brake.front.pad_friction_coefficient", SQ_T_NUM, "-", 0, 2, SQ_REQ, V(front_pad_mu), 0, 0, 0,
     NULL, NULL, NULL, "pad mu"},
    {"brake.front.disc_diameter_mm", SQ_T_NUM, "mm", 240, 330, 0, V(front_disc_diameter_mm), 0, 0, 0, "280",
     NULL, NULL, "disc outer diameter (solid disc; the generated corner)"},
    {"brake.front.disc_type", SQ_T_ENUM, "", 0, 0, 0, V(front_disc_vented), 0, 0, 0, "solid",
     (const char *const[]){"solid", "vented", NULL}, NULL, "solid disc, or two friction plates joined by radial vanes"},
    {"brake.front.vane_count", SQ_T_INT, "-", 8, 90, 0, V(front_vanes), 0, 0, 0, "36", NULL, NULL,
     "vented disc: radial vanes"},
    {"brake.front.vent_width_mm", SQ_T_NUM, "mm", 4, 16, 0, V(front_vent_width_mm), 0, 0, 0, "9", NULL, NULL,
     "vented disc: the gap between the friction plates (the vanes' height)"},
    {"brake.front.disc_thickness_mm", SQ_T_NUM, "mm", 10, 30, 0, V(front_disc_thickness_mm), 0, 0, 0, "22", NULL,
     NULL, "disc thickness between the rubbing faces"},
    {"brake.front.ring_inner_diameter_mm", SQ_T_NUM, "mm", 154, 300, 0, V(front_ring_inner_diameter_mm), 0, 0, 0,
     "156", NULL, NULL, "inner diameter of the friction ring, where the hat joins it (>= 154: the hub flange is 136 mm)"},
    {"brake.front.pad_inner_radius_mm", SQ_T_NUM, "mm", 60, 160, 0, V(front_pad_inner_radius_mm), 0, 0, 0, "81",
     NULL, NULL, "pad friction face, inner radius"},
    {"brake.front.pad_outer_radius_mm", SQ_T_NUM, "mm", 70, 165, 0, V(front_pad_outer_radius_mm), 0, 0, 0, "139",
     NULL, NULL, "pad friction face, outer radius"},
    {"brake.front.pad_arc_deg", SQ_T_NUM, "deg", 30, 80, 0, V(front_pad_arc_deg), 0, 0, 0, "56", NULL, NULL,
     "angle the pad spans on the disc"},
    {"brake.front.lining_thickness_mm", SQ_T_NUM, "mm", 4, 16, 0, V(front_lining_thickness_mm), 0, 0, 0, "10", NULL,
     NULL, "friction material thickness"},
    {"brake.front.backplate_thickness_mm", SQ_T_NUM, "mm", 3, 10, 0, V(front_backplate_thickness_mm), 0, 0, 0, "5",
     NULL, NULL, "steel backplate thickness"},
    {"brake.rear.piston_diameter_mm", SQ_T_NUM, "mm", 0, 200, SQ_REQ, V(rear_piston_diameter_mm),
     0, 0, 0, NULL, NULL, NULL, "caliper (or wheel-cylinder) piston diameter"},
    {"brake.rear.friction_radius_m", SQ_T_NUM, "m", 0, 1, SQ_REQ, V(rear_friction_radius_m), 0, 0,
     0, NULL, NULL, NULL, "effective friction radius"},
    {"brake.rear.pad_friction_coefficient", SQ_T_NUM, "-", 0, 2, SQ_REQ, V(rear_pad_mu), 0, 0, 0,
     NULL, NULL, NULL, "lining mu"},
    HP("lca_front", MBD_P_LCA_FRONT), HP("lca_rear", MBD_P_LCA_REAR),
    HP("lca_outer", MBD_P_LCA_OUTER), HP("strut_spring", MBD_P_STRUT_SPRING),
    HP("strut_damping", MBD_P_STRUT_DAMPING), HP("strut_knuckle", MBD_P_STRUT_KNUCKLE),
    HP("strut_top", MBD_P_STRUT_TOP), HP("tierod_inner", MBD_P_TIEROD_INNER),
    HP("tierod_outer", MBD_P_TIEROD_OUTER), HP("wheel_centre", MBD_P_WHEEL_CENTRE),
    HP("caliper_mount_upper", MBD_P_CALIPER_UPPER), HP("caliper_mount_lower", MBD_P_CALIPER_LOWER),
    BUSH("bushings.lca_front", lca_front, "[4.0e6, 4.0e6, 4.0e6]", "[300, 300, 300]"),
    BUSH("bushings.lca_rear", lca_rear, "[1.5e6, 1.5e6, 1.5e6]", "[300, 300, 300]"),
    BUSH("top_mount", top_mount, "[2.0e6, 2.0e6, 2.0e6]", "[50, 50, 5]"),
    {"suspension.spring.rate_N_per_mm", SQ_T_NUM, "N/mm", 0, 1000, POS, U(spring_rate_N_per_mm), 0,
     0, 0, NULL, NULL, NULL, "coil spring rate"},
    {"suspension.spring.preload_N", SQ_T_NUM, "N", 0, 1e5, 0, U(spring_preload_N), 0, 0, 0, "0",
     NULL, NULL, "spring force at the design position"},
    {"suspension.damper.coefficient_Ns_per_m", SQ_T_NUM, "N s/m", 0, 1e6, 0, U(damper_Ns_per_m), 0,
     0, 0, "3000", NULL, NULL, "strut damper (dynamics only)"},
    {"suspension.strut.travel_mm", SQ_T_NUM, "mm", 0, 500, 0, U(bump_clearance_mm), 0, 0, 0, "80",
     NULL, NULL, "usable strut travel each way from the design position"},
    {"suspension.steering.rack_travel_mm_per_rev", SQ_T_NUM, "mm/rev", 0, 500, POS,
     U(rack_mm_per_rev), 0, 0, 0, NULL, NULL, NULL, "rack c-factor"},
    {"suspension.steering.rack_housing_N_per_mm", SQ_T_NUM, "N/mm", 0, 1e6, 0,
     U(rack_housing_N_per_mm), 0, 0, 0, "0", NULL, NULL, "rack housing mount rate along y (0: rigid)"},
    {"suspension.anti_roll_bar.rate_N_per_mm", SQ_T_NUM, "N/mm", 0, 1000, 0, U(arb_N_per_mm), 0, 0,
     0, "0", NULL, NULL, "force per mm of left-right wheel-centre travel difference"},
    BEAM("lower_control_arm", lca, "210", "80", "600", "6.0e4", "1.0e5"),
    BEAM("tie_rod", tierod, "210", "80", "250", "5.0e3", "1.0e4"),
    BEAM("strut", strut, "210", "80", "900", "4.0e5", "8.0e5"),
    BEAM("knuckle", knuckle, "170", "65", "1200", "2.0e5", "3.0e5"),
    DENSITY("lower_control_arm", lca), DENSITY("tie_rod", tierod), DENSITY("strut", strut),
    {"suspension.flexible.knuckle.condensed_file", SQ_T_STR, "", 0, 0, 0, U(knuckle_condensed), 0, 0,
     0, NULL, NULL, NULL, "squeal.condensed/1 stiffness of the knuckle (instead of the beam frame)"},
    {"suspension.solver.time_step_s", SQ_T_NUM, "s", 1e-7, 1e-2, 0, U(dt), 0, 0, 0, "1e-4", NULL,
     NULL, "ODE step of the damped quasi-static stepping"},
    {"suspension.solver.damping", SQ_T_NUM, "-", 0, 0.9, SQ_LO_OPEN, U(damping), 0, 0, 0, "0.02",
     NULL, NULL, "velocity removed per step"},
    {"suspension.solver.force_tolerance_N", SQ_T_NUM, "N", 1e-9, 1e3, 0, U(f_tol), 0, 0, 0, "0.01",
     NULL, NULL, "equilibrium: force residual on every body"},
    {"suspension.solver.moment_tolerance_Nm", SQ_T_NUM, "N m", 1e-9, 1e3, 0, U(m_tol), 0, 0, 0,
     "0.001", NULL, NULL, "equilibrium: moment residual on every body"},
    {"suspension.solver.max_steps", SQ_T_INT, "-", 100, 100000000, 0, U(max_steps), 0, 0, 0,
     "2000000", NULL, NULL, "give up after this many steps"},
    {"cases", SQ_T_LIST, "", 0, 0, SQ_REQ, offsetof(mbd_config, cases), offsetof(mbd_config, n_cases),
     1, MBD_MAX_CASES, NULL, NULL, &case_schema, "load cases"},
    {"transient.enabled", SQ_T_BOOL, "", 0, 0, 0, T(enabled), 0, 0, 0, "true", NULL, NULL,
     "compute the steer response"},
    {"transient.case", SQ_T_STR, "", 0, 0, 0, T(case_name), 0, 0, 0, NULL, NULL, NULL,
     "case giving speed and pressure (default: the last)"},
    {"transient.steering_wheel_angle_deg", SQ_T_NUM, "deg", -900, 900, 0,
     T(steering_wheel_angle_deg), 0, 0, 0, "-90", NULL, NULL, "final steering-wheel angle"},
    {"transient.ramp_s", SQ_T_NUM, "s", 0, 100, 0, T(ramp_s), 0, 0, 0, "0.5", NULL, NULL,
     "ramp time of the steer input (0: step)"},
    {"transient.duration_s", SQ_T_NUM, "s", 0, 600, SQ_LO_OPEN, T(duration_s), 0, 0, 0, "8", NULL,
     NULL, "length of the run"},
    {"transient.sample_s", SQ_T_NUM, "s", 1e-5, 1, 0, T(sample_s), 0, 0, 0, "0.01", NULL, NULL,
     "output interval"},
};

/* pipeline.*: the pipeline's own schema (pipeline/config.c) reads it from the same file */
static const char *const foreign[] = {"pipeline", NULL};
const sq_schema mbd_vehicle_schema = {"vehicle", keys, sizeof keys / sizeof keys[0],
                                      sizeof(mbd_config), foreign};

void mbd_config_free(mbd_config *cfg)
{
    if (cfg) sq_schema_free(&mbd_vehicle_schema, cfg);
}

int mbd_case_find(const mbd_config *cfg, const char *name)
{
    int i;
    for (i = 0; i < cfg->n_cases; i++)
        if (strcmp(cfg->cases[i].name, name) == 0) return i;
    return -1;
}

int mbd_case_select(const mbd_config *cfg, const char *name, int *idx, int *n, sq_error *err)
{
    int i;
    *n = 0;
    if (name) {
        int k = mbd_case_find(cfg, name);
        if (k < 0)
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "--case", name,
                                "the name of a load case in the config", NULL);
        idx[(*n)++] = k;
        return SQ_OK;
    }
    for (i = 0; i < cfg->n_cases; i++) idx[(*n)++] = i;
    return SQ_OK;
}

static int bad(sq_error *err, const sq_doc *doc, const char *key, double v, const char *expected,
               const char *what)
{
    char val[64];
    snprintf(val, sizeof val, "%g", v);
    return sq_doc_error(doc, err, key, val, expected, what);
}

/* Checks that need more than one key. */
static int check(mbd_config *c, const sq_doc *doc, sq_error *err)
{
    const mbd_vehicle *v = &c->veh;
    double h = v->sprung_cg_height_m - v->roll_centre_height_m, kphi;
    int i, j;
    if (v->sprung_mass_kg >= v->mass_kg)
        return bad(err, doc, "vehicle.sprung_mass_kg", v->sprung_mass_kg, "< vehicle.mass_kg",
                   "the unsprung mass must be positive");
    if (v->cg_to_front_axle_m >= v->wheelbase_m)
        return bad(err, doc, "vehicle.cg_to_front_axle_m", v->cg_to_front_axle_m,
                   "< vehicle.wheelbase_m", NULL);
    if (v->cg_height_m > 0.5 * (v->track_front_m + v->track_rear_m))
        return bad(err, doc, "vehicle.cg_height_m", v->cg_height_m, "<= the mean track",
                   "a CG this high tips the vehicle over at less than 1 g");
    if (v->loaded_radius_m > v->cg_height_m * 2.5)
        return bad(err, doc, "tyres.loaded_radius_m", v->loaded_radius_m,
                   "<= 2.5 x vehicle.cg_height_m", NULL);
    if (h <= 0)
        return bad(err, doc, "vehicle.roll_centre_height_m", v->roll_centre_height_m,
                   "< vehicle.sprung_cg_height_m", "the roll axis must lie below the sprung CG");
    kphi = (v->roll_stiffness_front_Nm_per_deg + v->roll_stiffness_rear_Nm_per_deg) * 180 / SQ_PI;
    if (kphi <= v->sprung_mass_kg * 9.80665 * h)
        return bad(err, doc, "roll.stiffness_front_Nm_per_deg", v->roll_stiffness_front_Nm_per_deg,
                   "front + rear > m2 g h", "the sprung mass would roll over under gravity");
    {
        const mbd_bushing *bs[3] = {&c->susp.lca_front, &c->susp.lca_rear, &c->susp.top_mount};
        const char *names[3] = {"bushings.lca_front", "bushings.lca_rear", "top_mount"};
        int b, ax, q;
        for (b = 0; b < 3; b++)
            for (ax = 0; ax < 3; ax++) {
                const double *t = bs[b]->table[ax];
                int n = bs[b]->ntable[ax];
                char path[96];
                snprintf(path, sizeof path, "suspension.%s.table_%c_mm_N", names[b], "xyz"[ax]);
                if (n == 0) continue;
                if (n % 2)
                    return sq_doc_error(doc, err, path, NULL, "deflection, force pairs (an even count)", NULL);
                for (q = 2; q < n; q += 2)
                    if (!(t[q] > t[q - 2]) || !(t[q + 1] > t[q - 1]))
                        return sq_doc_error(doc, err, path, NULL,
                                            "deflections and forces both increasing (a positive rate)", NULL);
            }
    }
    { /* the front brake's dimensions against each other (the generated corner) */
        const double ro = 0.5 * v->front_disc_diameter_mm, ri = 0.5 * v->front_ring_inner_diameter_mm;
        const double pi = v->front_pad_inner_radius_mm, po = v->front_pad_outer_radius_mm;
        if (ri > ro - 20)
            return bad(err, doc, "brake.front.ring_inner_diameter_mm", v->front_ring_inner_diameter_mm,
                       "<= brake.front.disc_diameter_mm - 40", "a friction ring at least 20 mm wide");
        if (po > ro - 0.5)
            return bad(err, doc, "brake.front.pad_outer_radius_mm", po, "<= disc radius - 0.5 mm",
                       "the pad must stay on the disc");
        if (pi < ri + 2)
            return bad(err, doc, "brake.front.pad_inner_radius_mm", pi, ">= ring inner radius + 2 mm",
                       "the pad must stay on the friction ring");
        if (v->front_disc_vented && v->front_disc_thickness_mm - v->front_vent_width_mm < 6)
            return bad(err, doc, "brake.front.vent_width_mm", v->front_vent_width_mm,
                       "<= brake.front.disc_thickness_mm - 6", "friction plates of at least 3 mm");
        if (po - pi < v->front_piston_diameter_mm)
            return bad(err, doc, "brake.front.piston_diameter_mm", v->front_piston_diameter_mm,
                       "<= the pad's radial width (outer - inner radius)", "the piston must bear on the backplate");
    }
    for (i = 0; i < c->n_cases; i++)
        if (!sq_name_ok(c->cases[i].name)) {
            char path[64];
            snprintf(path, sizeof path, "cases.%d.name", i);
            return sq_doc_error(doc, err, path, c->cases[i].name,
                                "1-63 letters, digits, '_', '-', '.', '+', not starting with '.' or '-'",
                                "it names the case's directory");
        }
    for (i = 0; i < c->n_cases; i++)
        for (j = 0; j < i; j++)
            if (strcmp(c->cases[i].name, c->cases[j].name) == 0) {
                char path[64], what[64];
                snprintf(path, sizeof path, "cases.%d.name", i);
                snprintf(what, sizeof what, "case %d has the same name", j);
                return sq_doc_error(doc, err, path, c->cases[i].name, "a unique name", what);
            }
    if (c->tr.case_name) {
        c->tr.case_index = mbd_case_find(c, c->tr.case_name);
        if (c->tr.case_index < 0)
            return sq_doc_error(doc, err, "transient.case", c->tr.case_name,
                                "the name of a load case", NULL);
    } else {
        c->tr.case_index = c->n_cases - 1;
    }
    return SQ_OK;
}

int mbd_config_load(const char *path, const char *const *sets, int nsets, mbd_config *cfg,
                    sq_error *err)
{
    sq_doc *doc = NULL;
    int rc, i;
    memset(cfg, 0, sizeof *cfg);
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    for (i = 0; i < nsets; i++)
        if ((rc = sq_doc_override(doc, &mbd_vehicle_schema, sets[i], err)) != SQ_OK) goto done;
    if ((rc = sq_schema_fill(&mbd_vehicle_schema, sq_doc_root(doc), "", cfg, err)) != SQ_OK)
        goto done;
    rc = check(cfg, doc, err);
done:
    sq_doc_free(&doc);
    if (rc != SQ_OK) mbd_config_free(cfg);
    return rc;
}
