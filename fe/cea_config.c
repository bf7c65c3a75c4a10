/* cea_config.c: the CEA study's configuration (`squeal cea` and the pipeline's corner): its schema
 * (pads, pressure surfaces, connections, wheel load, joints, bearing, materials, damping, modes,
 * the mu list, the stability map, outputs), loading it with --set overrides and the mesh, the
 * deck materials' constants and loss factors replaced, the connections' prescribed motions. The
 * run is cea_study.c. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <complex.h>
#include <limits.h>
#include <stdlib.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define C(f) offsetof(fe_cea_study, f)
#define P(f) offsetof(fe_cea_pad, f)
#define N(f) offsetof(fe_cea_conn, f)
#define MT(f) offsetof(fe_cea_material, f)

static const sq_key pad_keys[] = {
    {"name", SQ_T_STR, "", 0, 0, SQ_REQ, P(name), 0, 0, 0, NULL, NULL, NULL, "the pad's name in the reports"},
    {"pad_surface", SQ_T_STR, "", 0, 0, SQ_REQ, P(pad_surface), 0, 0, 0, NULL, NULL, NULL, "slave: the lining's friction face"},
    {"disc_surface", SQ_T_STR, "", 0, 0, SQ_REQ, P(disc_surface), 0, 0, 0, NULL, NULL, NULL, "master: the disc face it rubs on"},
    {"backplate_elset", SQ_T_STR, "", 0, 0, 0, P(backplate), 0, 0, 0, NULL, NULL, NULL, "the backplate's elements: its tilt against the friction ring under the pad is reported"},
};
static const sq_schema pad_schema = {"pad", pad_keys, sizeof pad_keys / sizeof pad_keys[0], sizeof(fe_cea_pad), NULL};

static const sq_key conn_keys[] = {
    {"coupling", SQ_T_STR, "", 0, 0, SQ_REQ, N(coupling), 0, 0, 0, NULL, NULL, NULL, "CONSTRAINT NAME of a kinematic coupling"},
    {"displacement_m", SQ_T_VEC, "m", -1, 1, 0, N(u), N(nu), 3, 3, "[0, 0, 0]", NULL, NULL, "its reference node's displacement"},
    {"rotation_rad", SQ_T_VEC, "rad", -1, 1, 0, N(rot), N(nrot), 3, 3, "[0, 0, 0]", NULL, NULL, "and small rotation vector"},
    {"dofs", SQ_T_VEC, "-", 1, 6, 0, N(dofs), N(ndofs), 2, 2, "[1, 6]", NULL, NULL, "held DOFs [first, last]: [1, 3] a ball joint, [1, 6] a clamp"},
};
static const sq_schema conn_schema = {"connection", conn_keys, sizeof conn_keys / sizeof conn_keys[0], sizeof(fe_cea_conn), NULL};

static const sq_key mat_keys[] = {
    {"name", SQ_T_STR, "", 0, 0, SQ_REQ, MT(name), 0, 0, 0, NULL, NULL, NULL, "a *MATERIAL of the mesh"},
    {"elastic", SQ_T_VEC, "Pa, -", -1, 1e13, 0, MT(elastic), MT(n_elastic), 0, 2, "[]", NULL, NULL, "isotropic: E, nu"},
    {"engineering_constants", SQ_T_VEC, "Pa, -, Pa", -1, 1e13, 0, MT(eng), MT(n_eng), 0, 9, "[]", NULL, NULL,
     "E1 E2 E3 nu12 nu13 nu23 G12 G13 G23 in the material's axes (as *ELASTIC, TYPE=ENGINEERING CONSTANTS)"},
    {"density_kg_per_m3", SQ_T_NUM, "kg/m^3", 0, 1e6, 0, MT(density), 0, 0, 0, "0", NULL, NULL, "0: the deck's"},
};
static const sq_schema mat_schema = {"material", mat_keys, sizeof mat_keys / sizeof mat_keys[0], sizeof(fe_cea_material), NULL};

#define LS(f) offsetof(fe_cea_loss, f)
static const sq_key loss_keys[] = {
    {"material", SQ_T_STR, "", 0, 0, 0, LS(material), 0, 0, 0, NULL, NULL, NULL, "a *MATERIAL of the mesh (or elset)"},
    {"elset", SQ_T_STR, "", 0, 0, 0, LS(elset), 0, 0, 0, NULL, NULL, NULL,
     "an *ELSET of the mesh: its elements, springs and connectors too (an elastomer bush), over their material's"},
    {"eta", SQ_T_NUM, "-", 0, 1, SQ_REQ, LS(eta), 0, 0, 0, NULL, NULL, NULL,
     "its structural loss factor (the energy dissipated per cycle / 2 pi the strain energy)"},
};
static const sq_schema loss_schema = {"loss factor", loss_keys, sizeof loss_keys / sizeof loss_keys[0], sizeof(fe_cea_loss), NULL};

static const sq_key keys[] = {
    {"mesh.inp", SQ_T_STR, "", 0, 0, SQ_REQ, C(base.inp), 0, 0, 0, NULL, NULL, NULL, ".inp file, relative to the config"},
    {"mesh.units", SQ_T_ENUM, "", 0, 0, 0, C(base.units), 0, 0, 0, "SI", (const char *const[]){"SI", "mm-N-t-s", NULL}, NULL, "deck units"},
    {"boundary", SQ_T_LIST, "", 0, 0, 0, C(base.bcs), C(base.nbc), 0, 1000, NULL, NULL, &fe_study_bc_schema, "boundary conditions"},
    {"sets.disc_contact_surface", SQ_T_STR, "", 0, 0, 0, C(master), 0, 0, 0, "SDISC", NULL, NULL, "master: the disc's rubbing face"},
    {"sets.pad_contact_surface", SQ_T_STR, "", 0, 0, 0, C(slave), 0, 0, 0, "SPAD", NULL, NULL, "slave: the lining's friction face"},
    {"sets.pressure_surface", SQ_T_STR, "", 0, 0, 0, C(press), 0, 0, 0, "SPADTOP", NULL, NULL, "where the brake pressure acts (comma-separated: piston face, bore bottom)"},
    {"pads", SQ_T_LIST, "", 0, 0, 0, C(pads), C(npads), 0, FE_MAX_PADS, NULL, NULL, &pad_schema, "pads (instead of sets.pad/disc_contact_surface)"},
    {"connections", SQ_T_LIST, "", 0, 0, 0, C(conn), C(nconn), 0, FE_MAX_CONN, NULL, NULL, &conn_schema, "connection points held at prescribed displacements"},
    {"materials", SQ_T_LIST, "", 0, 0, 0, C(mats), C(nmats), 0, 64, NULL, NULL, &mat_schema, "deck materials whose constants are replaced (SI units)"},
    {"sets.disc_elements", SQ_T_STR, "", 0, 0, 0, C(disc_elset), 0, 0, 0, "EDISC", NULL, NULL, "the disc's elements (they spin: gyroscopic term)"},
    {"brake.pressure_MPa", SQ_T_NUM, "MPa", 0, 100, SQ_LO_OPEN, C(pressure_MPa), 0, 0, 0, "1.0", NULL, NULL, "pressure on the pressure surface"},
    {"contact.penalty_Pa_per_m", SQ_T_NUM, "Pa/m", 0, 1e20, SQ_LO_OPEN, C(penalty), 0, 0, 0, "1e13", NULL, NULL, "normal contact stiffness per area"},
    {"contact.lateral_stiffness_Pa_per_m", SQ_T_NUM, "Pa/m", 0, 1e20, 0, C(tpenalty), 0, 0, 0, "0", NULL, NULL, "stiffness per area across the sliding direction at every closed point, in the linearisation only (0: a sliding point resists no tangential motion; CalculiX's return-mapped Coulomb law keeps mu_pert/mu x its stick slope there)"},
    {"contact.friction_coefficient", SQ_T_NUM, "-", 0, 2, 0, C(static_mu), 0, 0, 0, "0", NULL, NULL, "sliding friction of the static contact step (0: frictionless; the CEA's mu list is separate)"},
    {"contact.law", SQ_T_ENUM, "", 0, 0, 0, C(law_curve), 0, 0, 0, "linear", (const char *const[]){"linear", "curve", NULL}, NULL, "pad-disc normal law: linear (penalty_Pa_per_m) or curve (the lining's measured compressibility, contact.curve.*; the CEA takes each point's tangent)"},
    {"contact.curve.pressure_MPa", SQ_T_VEC, "MPa", 0, 1000, 0, C(curve_p), C(n_curve_p), 0, 31, "[]", NULL, NULL, "compressibility test (ISO 6310 / SAE J2468): pressures, increasing"},
    {"contact.curve.strain", SQ_T_VEC, "-", 0, 0.5, 0, C(curve_eps), C(n_curve_eps), 0, 31, "[]", NULL, NULL, "the lining's through-thickness strain at each pressure"},
    {"contact.curve.lining_thickness_m", SQ_T_NUM, "m", 0, 0.1, SQ_LO_OPEN, C(curve_h), 0, 0, 0, "0.010", NULL, NULL, "the FE lining's thickness"},
    {"contact.curve.lining_modulus_Pa", SQ_T_NUM, "Pa", 0, 1e12, SQ_LO_OPEN, C(curve_E), 0, 0, 0, "2.5e9", NULL, NULL, "the FE lining's through-thickness modulus (the interface takes the strain beyond p / E)"},
#define JOINT_KEYS(J, NAME, TIE, MODEL)                                                                              \
    {"joints." NAME ".model", SQ_T_ENUM, "", 0, 0, 0, C(joints[J].model), 0, 0, 0, MODEL,                           \
     (const char *const[]){"tie", "contact", NULL}, NULL, "tie: bonded (the deck's *TIE); contact: unilateral, Coulomb friction"}, \
    {"joints." NAME ".tie", SQ_T_STR, "", 0, 0, 0, C(joints[J].tie), 0, 0, 0, TIE, NULL, NULL, "the *TIE of the deck it replaces"}, \
    {"joints." NAME ".friction_coefficient", SQ_T_NUM, "-", 0, 2, 0, C(joints[J].mu), 0, 0, 0, "0.3", NULL, NULL, \
     "steel on steel with anti-squeal paste: between greasy (about 0.1) and dry (0.5-0.8)"},                        \
    {"joints." NAME ".penalty_Pa_per_m", SQ_T_NUM, "Pa/m", 0, 1e20, SQ_LO_OPEN, C(joints[J].penalty), 0, 0, 0, "2e12", NULL, NULL, \
     "normal stiffness per area: rough faces have p ~ exp(-u / u0), so k = p / u0 (Persson, PRL 99 125502, 2007; u0 of the order of the rms roughness): machined steel, u0 = 0.5 um, at about 1 MPa"},                   \
    {"joints." NAME ".stick_ratio", SQ_T_NUM, "-", 0, 10, 0, C(joints[J].stick_ratio), 0, 0, 0, "0.82", NULL, NULL, \
     "tangential stick stiffness / normal: Mindlin's 2(1 - nu)/(2 - nu) for steel"}
    JOINT_KEYS(0, "piston", "piston_pad", "tie"),
    JOINT_KEYS(1, "fingers", "fingers_pad", "tie"),
#undef JOINT_KEYS
    {"joints.ears.model", SQ_T_ENUM, "", 0, 0, 0, C(ears.model), 0, 0, 0, "bushing", (const char *const[]){"bushing", "contact", NULL}, NULL,
     "bushing: the deck's ear-abutment connectors; contact: each ear pressed on its abutment's end face (unilateral, along the pad's tangential direction) with Coulomb friction across it"},
    {"joints.ears.element_set", SQ_T_STR, "", 0, 0, 0, C(ears.elset), 0, 0, 0, "E_EARS", NULL, NULL, "the *ELSET of the ear-abutment CONN3D2 connectors (ear reference node first)"},
    {"joints.ears.friction_coefficient", SQ_T_NUM, "-", 0, 2, 0, C(ears.mu), 0, 0, 0, "0.3", NULL, NULL, "steel ear on the stainless abutment clip, greased"},
    {"joints.ears.stick_ratio", SQ_T_NUM, "-", 0, 10, 0, C(ears.stick_ratio), 0, 0, 0, "0.82", NULL, NULL, "tangential stick stiffness / normal (Mindlin, steel)"},
    {"joints.ears.clearance_m", SQ_T_NUM, "m", 0, 0.01, 0, C(ears.clearance), 0, 0, 0, "0", NULL, NULL, "gap between each ear's end face and its abutment in the unloaded corner"},
    {"joints.ears.clip_stiffness_N_per_m", SQ_T_NUM, "N/m", 0, 1e12, 0, C(ears.clip), 0, 0, 0, "0", NULL, NULL, "a spring along the pad's tangential direction kept in the connector beside the contact (an anti-rattle clip's; 0: none)"},
    {"joints.pins.model", SQ_T_ENUM, "", 0, 0, 0, C(pins.model), 0, 0, 0, "bushing", (const char *const[]){"bushing", "contact", NULL}, NULL,
     "bushing: the deck's guide-pin connectors (the caliper floats freely); contact: each pin pressed in its bush along the pad's tangential direction (either way) with Coulomb friction along it: the bush's drag"},
    {"joints.pins.element_set", SQ_T_STR, "", 0, 0, 0, C(pins.elset), 0, 0, 0, "E_PINS", NULL, NULL, "the *ELSET of the caliper-bracket guide-pin CONN3D2 connectors (caliper reference node first)"},
    {"joints.pins.friction_coefficient", SQ_T_NUM, "-", 0, 2, 0, C(pins.mu), 0, 0, 0, "0.15", NULL, NULL, "a greased steel pin in its sleeve"},
    {"joints.pins.stick_ratio", SQ_T_NUM, "-", 0, 10, 0, C(pins.stick_ratio), 0, 0, 0, "0.82", NULL, NULL, "tangential stick stiffness / normal (Mindlin, steel)"},
    {"joints.pins.stiffness_N_per_m", SQ_T_NUM, "N/m", 0, 1e12, 0, C(pins.stiffness), 0, 0, 0, "0", NULL, NULL, "the pin's stiffness in its bush (0: the connector's along the pad's tangential direction)"},
    {"joints.ears.stiffness_N_per_m", SQ_T_NUM, "N/m", 0, 1e12, 0, C(ears.stiffness), 0, 0, 0, "0", NULL, NULL, "normal stiffness of an ear on its abutment (0: the deck connector's stiffness along the pad's tangential direction)"},
    {"bearing.model", SQ_T_ENUM, "", 0, 0, 0, C(bearing_model), 0, 0, 0, "deck", (const char *const[]){"deck", "hertz", NULL}, NULL,
     "deck: the hub unit's connector as the mesh gives it; hertz: its radial, axial and tilting stiffness from the bearing's size and preload (Hertz at each ball)"},
    {"bearing.element_set", SQ_T_STR, "", 0, 0, 0, C(bearing_elset), 0, 0, 0, "E_BEARING", NULL, NULL, "the *ELSET of the hub unit's CONN3D2 connector"},
    {"bearing.balls_per_row", SQ_T_INT, "-", 3, 100, 0, C(bearing_balls), 0, 0, 0, "13", NULL, NULL, "balls in each of the two rows"},
    {"bearing.ball_diameter_mm", SQ_T_NUM, "mm", 0, 100, SQ_LO_OPEN, C(bearing_D_mm), 0, 0, 0, "11.112", NULL, NULL, "ball diameter (7/16 in)"},
    {"bearing.pitch_diameter_mm", SQ_T_NUM, "mm", 0, 1000, SQ_LO_OPEN, C(bearing_dm_mm), 0, 0, 0, "52", NULL, NULL, "diameter of the ball centres"},
    {"bearing.contact_angle_deg", SQ_T_NUM, "deg", 0, 90, SQ_LO_OPEN | SQ_HI_OPEN, C(bearing_alpha_deg), 0, 0, 0, "35", NULL, NULL, "contact angle at the preload"},
    {"bearing.row_spacing_mm", SQ_T_NUM, "mm", 0, 1000, 0, C(bearing_spacing_mm), 0, 0, 0, "36", NULL, NULL, "axial distance between the two rows' ball centres"},
    {"bearing.preload_N", SQ_T_NUM, "N", 0, 1e6, SQ_LO_OPEN, C(bearing_preload_N), 0, 0, 0, "2500", NULL, NULL, "axial preload of the rows against each other"},
    {"bearing.groove_conformity_inner", SQ_T_NUM, "-", 0.5, 1, SQ_LO_OPEN | SQ_HI_OPEN, C(bearing_fi), 0, 0, 0, "0.52", NULL, NULL, "inner groove radius / ball diameter"},
    {"bearing.groove_conformity_outer", SQ_T_NUM, "-", 0.5, 1, SQ_LO_OPEN | SQ_HI_OPEN, C(bearing_fo), 0, 0, 0, "0.53", NULL, NULL, "outer groove radius / ball diameter"},
    {"bearing.modulus_Pa", SQ_T_NUM, "Pa", 0, 1e13, SQ_LO_OPEN, C(bearing_E), 0, 0, 0, "2.08e11", NULL, NULL, "Young's modulus of balls and races (bearing steel)"},
    {"bearing.at_operating_load", SQ_T_BOOL, "", 0, 0, 0, C(bearing_at_load), 0, 0, 0, "false", NULL, NULL,
     "hertz: the hub unit linearised at the load it carries in the static state (ball by ball, balls lifting off), not at the preload"},
    {"bearing.tilting_factor", SQ_T_NUM, "-", 0.01, 100, 0, C(bearing_tilt_factor), 0, 0, 0, "1", NULL, NULL, "multiplies the Hertz tilting stiffness (a study's uncertainty band)"},
    {"bearing.poisson_ratio", SQ_T_NUM, "-", 0, 0.5, SQ_HI_OPEN, C(bearing_nu), 0, 0, 0, "0.3", NULL, NULL, "their Poisson ratio"},
    {"contact.search_m", SQ_T_NUM, "m", 0, 1, SQ_LO_OPEN, C(search), 0, 0, 0, "0.001", NULL, NULL, "pairing distance"},
    {"disc.axis_point_m", SQ_T_VEC, "m", -10, 10, 0, C(axis_point), C(n_axis_point), 3, 3, "[0, 0, 0]", NULL, NULL, "a point on the disc axis"},
    {"disc.axis_direction", SQ_T_VEC, "-", -1, 1, 0, C(axis_dir), C(n_axis_dir), 3, 3, "[0, 0, 1]", NULL, NULL, "rotation axis (right-hand rule gives the sliding direction)"},
    {"cea.mu", SQ_T_VEC, "-", 0, 2, 0, C(mu), C(n_mu), 1, 64, "[0.2, 0.3, 0.4, 0.5]", NULL, NULL, "friction coefficients"},
    {"cea.modes", SQ_T_INT, "-", 2, 2000, 0, C(modes.count), 0, 0, 0, "40", NULL, NULL, "real modes in the basis (upper bound)"},
    {"cea.f_max_hz", SQ_T_NUM, "Hz", 0, 1e6, 0, C(modes.f_max_hz), 0, 0, 0, "16000", NULL, NULL, "real modes up to"},
    {"cea.max_memory_gb", SQ_T_NUM, "GB", 0, 1e6, 0, C(modes.max_memory_gb), 0, 0, 0, "0", NULL, NULL,
     "the Lanczos vectors' budget: more is an error before they are allocated (0: half of this machine's memory)"},
    {"cea.max_minutes", SQ_T_NUM, "min", 0, 1e7, 0, C(max_minutes), 0, 0, 0, "120", NULL, NULL,
     "the complex step's budget: its dense eigenproblems (one per mu, one per map point) estimated on this machine "
     "to take longer is an error before they start (0: no limit)"},
    {"cea.count_check", SQ_T_BOOL, "", 0, 0, 0, C(modes.count_check), 0, 0, 0, "false", NULL, NULL,
     "prove the real basis complete by a Sturm count (an extra LDL' factorisation of the pressed corner)"},
    {"cea.ritz_tol", SQ_T_NUM, "-", 0, 1, 0, C(ritz_tol), 0, 0, 0, "0", NULL, NULL,
     "a sweep's case that starts from its basis case (pipeline.reuse) takes the real modes by subspace iteration "
     "from the basis' modes when every mode's relative residual ||K x - w^2 M x|| / ||K x|| is at most this (else "
     "Lanczos afresh; 0, the default: always Lanczos, faster with the block eigensolver; 1e-3 holds the accuracy "
     "rule)"},
    {"cea.modes_method", SQ_T_ENUM, "", 0, 0, 0, C(modes.method), 0, 0, 0, "block", (const char *const[]){"block", "arpack", NULL}, NULL,
     "the real modes' eigensolver: block (block shift-invert Lanczos with thick restarts, cea.modes_block columns "
     "solved together) or arpack (ARPACK's single-vector shift-invert Lanczos)"},
    {"cea.modes_block", SQ_T_INT, "-", 0, 64, 0, C(modes.block), 0, 0, 0, "0", NULL, NULL,
     "block Lanczos: the columns solved through the factor together (0: a twelfth of the modes, 4 to 16)"},
    {"cea.arpack_max_restarts", SQ_T_INT, "-", 1, 100000, 0, C(modes.max_restarts), 0, 0, 0, "1000", NULL, NULL,
     "the eigensolver's restarts at most (ARPACK's implicit, block Lanczos' thick; fewer modes converged: a warning in the results)"},
    {"damping.rayleigh_alpha_per_s", SQ_T_NUM, "1/s", 0, 1e6, 0, C(cea.rayleigh_alpha), 0, 0, 0, "0", NULL, NULL, "C = alpha M + beta K"},
    {"damping.rayleigh_beta_s", SQ_T_NUM, "s", 0, 1, 0, C(cea.rayleigh_beta), 0, 0, 0, "0", NULL, NULL, ""},
    {"damping.modal_ratio", SQ_T_NUM, "-", 0, 1, 0, C(cea.modal_zeta), 0, 0, 0, "0", NULL, NULL, "added modal damping ratio"},
    {"damping.material", SQ_T_BOOL, "", 0, 0, 0, C(material_damping), 0, 0, 0, "true", NULL, NULL,
     "the materials' structural loss factors (the deck's *DAMPING, STRUCTURAL= and damping.loss_factors) in the CEA; "
     "false: none (to compare with codes that have no damping)"},
    {"damping.loss_factors", SQ_T_LIST, "", 0, 0, 0, C(losses), C(nlosses), 0, 64, NULL, NULL, &loss_schema,
     "loss factors per deck material, replacing the deck's"},
    {"friction.static_excess", SQ_T_NUM, "-", 0, 2, 0, C(dmu_static), 0, 0, 0, "0", NULL, NULL, "mu(v) = mu + excess exp(-v / v_s)"},
    {"friction.stribeck_velocity_m_per_s", SQ_T_NUM, "m/s", 0, 100, SQ_LO_OPEN, C(v_stribeck), 0, 0, 0, "0.01", NULL, NULL, "v_s"},
    {"disc.speed_kmh", SQ_T_NUM, "km/h", 0, 300, 0, C(speed_kmh), 0, 0, 0, "10", NULL, NULL, "vehicle speed (sliding speed omega r)"},
    {"disc.gyroscopic", SQ_T_BOOL, "", 0, 0, 0, C(gyroscopic), 0, 0, 0, "false", NULL, NULL, "add the spinning disc's gyroscopic (Coriolis) matrix"},
    {"disc.rolling_radius_m", SQ_T_NUM, "m", 0, 2, SQ_LO_OPEN, C(rolling_radius), 0, 0, 0, "0.3", NULL, NULL, "omega = speed / rolling radius"},
    {"wheel_load.coupling", SQ_T_STR, "", 0, 0, 0, C(wheel_coupling), 0, 0, 0, NULL, NULL, NULL, "kinematic coupling of the hub that takes the wheel-centre load (absent: none)"},
    {"wheel_load.point_m", SQ_T_VEC, "m", -10, 10, 0, C(wheel_point), C(n_wheel_point), 3, 3, "[0, 0, 0]", NULL, NULL, "where the load is given (the wheel centre)"},
    {"wheel_load.force_N", SQ_T_VEC, "N", -1e6, 1e6, 0, C(wheel_F), C(n_wheel_F), 3, 3, "[0, 0, 0]", NULL, NULL, "force of the road on the wheel"},
    {"wheel_load.moment_Nm", SQ_T_VEC, "N m", -1e6, 1e6, 0, C(wheel_M), C(n_wheel_M), 3, 3, "[0, 0, 0]", NULL, NULL, "moment about the point (My, the brake torque, goes through the pads' friction: leave it 0)"},
    {"wheel.rim", SQ_T_STR, "", 0, 0, 0, C(rim), 0, 0, 0, NULL, NULL, NULL,
     "the road wheel's rim: a deck of data/meshes/rim.geo's mesh with its material (data/meshes/rim_a_coarse.inp), "
     "relative to this file; absent: no wheel (the deck's hub connector holds the spin)"},
    {"wheel.tyre", SQ_T_STR, "", 0, 0, 0, C(tyre_file), 0, 0, 0, "../data/tyres/205_60R15.tir", NULL, NULL,
     "the tyre's property file (MF-Tyre .tir, SI; fe/README.md), relative to this file (the default: the bundled tyre from vehicle_configs/)"},
    {"wheel.hat_surface", SQ_T_STR, "", 0, 0, 0, C(rim_hat), 0, 0, 0, "HAT_WHEEL", NULL, NULL,
     "the corner's *SURFACE the rim's mounting face (RIM_MOUNT) is tied on (the disc hat's outboard face)"},
    {"wheel.tyre_load_N", SQ_T_NUM, "N", 0, 1e5, 0, C(tyre_load), 0, 0, 0, "0", NULL, NULL,
     "the tyre's vertical load (its loaded radius); 0: the file's FNOMIN"},
    {"output.vtu_modes", SQ_T_INT, "-", 0, 16, 0, C(vtu_modes), 0, 0, 0, "6", NULL, NULL, "unstable complex modes per mu to VTU"},
    {"output.viewer", SQ_T_BOOL, "", 0, 0, 0, C(viewer), 0, 0, 0, "true", NULL, NULL,
     "every unstable complex mode's shape on the solids' outer surface and the contact pressure, for the report's 3-D viewer (viewer_data.js)"},
    {"energy.element_sets", SQ_T_STR, "", 0, 0, 0, C(energy_sets), 0, 0, 0, NULL, NULL, NULL,
     "element sets (comma-separated) whose shares of each unstable mode's kinetic and strain energy are reported"},
    {"cea.track_modes", SQ_T_BOOL, "", 0, 0, 0, C(track_modes), 0, 0, 0, "true", NULL, NULL,
     "each complex mode's identity along the mu list and its shape at the tracking points (false: eigenvalues alone)"},
    {"cea.sensitivities", SQ_T_BOOL, "", 0, 0, 0, C(sensitivities), 0, 0, 0, "true", NULL, NULL,
     "each unstable mode's first-order eigenvalue change with mu, the pressure, each joint's stiffness and each energy.element_sets part's modulus and density (false: none)"},
    {"cea.sensitivity_modes", SQ_T_INT, "-", 1, 16, 0, C(sens_modes), 0, 0, 0, "4", NULL, NULL,
     "the sensitivities of this many unstable modes: the fastest-growing identities, each at its strongest mu"},
    {"output.mode_shape_nodes", SQ_T_INT, "-", 0, 100000, 0, C(shape_nodes), 0, 0, 0, "1000", NULL, NULL,
     "nodes at which every complex mode's shape is kept for MAC (modes_shapes.bin; 0: none)"},
    {"map.enabled", SQ_T_BOOL, "", 0, 0, 0, C(map), 0, 0, 0, "false", NULL, NULL, "compute the stability map"},
    {"map.max_points", SQ_T_INT, "-", 1, 2000000000, 0, C(map_max), 0, 0, 0, "100000", NULL, NULL,
     "the map's budget: more points (mu x pressures x speeds, one complex eigenproblem each) is an error"},
    {"map.pressure_MPa", SQ_T_VEC, "MPa", 0, 100, 0, C(map_p), C(n_map_p), 1, 64, "[0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6]", NULL, NULL, "seed 002 Table 1: 4-16 bar step 2"},
    {"map.band_hz", SQ_T_VEC, "Hz", 0, 1e6, 0, C(map_band), C(n_map_band), 2, 2, "[200, 1000]", NULL, NULL,
     "the band whose every mode the map keeps, stable or not, and reports apart (the moan band of seed 002: 200-1000 Hz)"},
    {"map.speed_kmh", SQ_T_VEC, "km/h", 0, 300, 0, C(map_v), C(n_map_v), 1, 256, "[0.04, 0.076, 0.112, 0.148, 0.184, 0.22, 0.256, 0.292, 0.328, 0.364, 0.4]", NULL, NULL, "seed 002 Table 1 range, coarser step"},
};

const sq_schema fe_cea_schema = {"cea study", keys, sizeof keys / sizeof keys[0], sizeof(fe_cea_study), NULL};

void fe_cea_study_free(fe_cea_study *s)
{
    if (s->pads_owned) { /* the one pad made from sets.*: its strings are the study's */
        sq_free(s->pads);
        s->pads = NULL;
        s->npads = 0;
    }
    sq_schema_free(&fe_cea_schema, s);
    fe_mesh_free(&s->base.mesh);
    fe_chol_free(&s->contact_plan);
    fe_csc_free(&s->asm_sys.K); /* asm_sys.M is asm_rest's or asm_Mlinks */
    fe_csc_free(&s->asm_Mlinks);
    fe_system_free(&s->asm_rest);
}

/* materials: each named deck material gets the config's constants (SI, after the deck's units
 * are converted), so a study varies a lining's modulus without editing the deck. */
static int apply_materials(fe_cea_study *s, const sq_doc *doc, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    int i, k;
    for (i = 0; i < s->nmats; i++) {
        const fe_cea_material *c = &s->mats[i];
        char key[64], why[160];
        fe_material *mt = NULL;
        for (k = 0; k < m->nmat; k++)
            if (!strcasecmp(m->mat[k].name, c->name)) mt = &m->mat[k];
        snprintf(key, sizeof key, "materials.%d.name", i);
        if (!mt) return sq_doc_error(doc, err, key, c->name, "a *MATERIAL of the mesh", NULL);
        if (c->n_elastic && c->n_eng) {
            snprintf(key, sizeof key, "materials.%d.engineering_constants", i);
            return sq_doc_error(doc, err, key, NULL, "elastic or engineering_constants, not both", c->name);
        }
        if (c->n_elastic || c->n_eng) {
            int eng = c->n_eng > 0;
            int st;
            snprintf(key, sizeof key, "materials.%d.%s", i, eng ? "engineering_constants" : "elastic");
            st = fe_material_elastic(mt, eng, eng ? c->eng : c->elastic, eng ? c->n_eng : c->n_elastic, why, sizeof why);
            if (st == SQ_ERR_NOMEM) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            if (st != 0) {
                char ent[260];
                snprintf(ent, sizeof ent, "%s, %s", c->name, why);
                return sq_doc_error(doc, err, key, NULL, "the constants of a stable elastic solid", ent);
            }
        }
        if (c->density > 0) {
            mt->rho = c->density;
            mt->has_rho = 1;
        }
    }
    for (i = 0; i < s->nlosses; i++) { /* damping.loss_factors: the materials' first, the sets' over them */
        char key[64];
        fe_material *mt = NULL;
        const fe_cea_loss *ls = &s->losses[i];
        snprintf(key, sizeof key, "damping.loss_factors.%d", i);
        if ((ls->material != NULL) == (ls->elset != NULL))
            return sq_doc_error(doc, err, key, NULL, "one of material or elset",
                                ls->material ? "both given" : "neither given");
        if (!ls->material) continue;
        for (k = 0; k < m->nmat; k++)
            if (!strcasecmp(m->mat[k].name, ls->material)) mt = &m->mat[k];
        snprintf(key, sizeof key, "damping.loss_factors.%d.material", i);
        if (!mt) return sq_doc_error(doc, err, key, ls->material, "a *MATERIAL of the mesh", NULL);
        mt->eta = ls->eta;
    }
    for (i = 0; i < s->nlosses; i++) {
        char key[64];
        int st;
        if (!s->losses[i].elset) continue;
        snprintf(key, sizeof key, "damping.loss_factors.%d.elset", i);
        if ((st = fe_mesh_set_eta(m, s->losses[i].elset, s->losses[i].eta, err)) < 0 && st != SQ_ERR_NOMEM)
            return sq_doc_error(doc, err, key, s->losses[i].elset, "an *ELSET of the mesh", NULL);
        if (st != SQ_OK) return st;
    }
    return SQ_OK;
}

#define WHEEL_TIE_LINE 5 /* the wheel deck's line naming the hat's surface */

/* The corner with its wheel as one deck (into b): the corner's deck, the rim's, the rim's mounting
 * face tied on the hat, and the tyre (fe_wheel_deck) on the rim's bead seats (BEAD_IN, BEAD_OUT)
 * at their centre. The tyre file is read and made a rigid ring at its load here. */
static int wheel_deck(fe_cea_study *s, const char *path, const sq_doc *doc, sq_buf *b, sq_error *err)
{
    char rim[4096], tyre[4096], mesh[4096];
    fe_mesh *rm = NULL;
    fe_int *beads = NULL, nb = 0, k;
    fe_wheel_place place;
    double c[3] = {0, 0, 0};
    int rc, side;
    char abs_rim[PATH_MAX], abs_mesh[PATH_MAX];
    if ((rc = sq_path_beside(path, s->rim, rim, sizeof rim, err)) != SQ_OK ||
        (rc = sq_path_beside(path, s->tyre_file, tyre, sizeof tyre, err)) != SQ_OK ||
        (rc = sq_path_beside(path, s->base.inp, mesh, sizeof mesh, err)) != SQ_OK)
        return rc;
    if (!realpath(mesh, abs_mesh)) return sq_doc_error(doc, err, "mesh.inp", s->base.inp, "a readable deck", NULL);
    if (!realpath(rim, abs_rim)) return sq_doc_error(doc, err, "wheel.rim", s->rim, "a readable deck", NULL);
    if ((rc = fe_tyre_read(tyre, &s->tyre_data, err)) != SQ_OK) return rc;
    if ((rc = fe_tyre_ring_of(&s->tyre_data, s->tyre_load, &s->tyre, err)) != SQ_OK) {
        if (s->tyre_load > 0 && rc == SQ_ERR_INPUT) { /* the load is the config's: say so at its key */
            char what[320], v[32];
            snprintf(what, sizeof what, "%s", err->what);
            snprintf(v, sizeof v, "%g", s->tyre_load);
            sq_error_clear(err);
            return sq_doc_error(doc, err, "wheel.tyre_load_N", v, "a load the tyre carries", what);
        }
        return rc;
    }
    if ((rc = fe_mesh_read_inp(abs_rim, &rm, err)) != SQ_OK) return rc;
    for (side = 0; side < 2; side++) { /* the bead seats: their nodes and centre */
        const fe_set *ns = fe_mesh_nset(rm, side ? "BEAD_OUT" : "BEAD_IN");
        if (!ns || ns->n == 0) {
            fe_mesh_free(&rm);
            sq_free(beads);
            return sq_doc_error(doc, err, "wheel.rim", s->rim, "a rim deck with the node sets BEAD_IN and BEAD_OUT (data/meshes/rim.geo)", NULL);
        }
        {
            fe_int *nbeads = sq_realloc(beads, (size_t)(nb + ns->n) * sizeof *beads);
            if (!nbeads) {
                fe_mesh_free(&rm);
                sq_free(beads);
                return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            }
            beads = nbeads;
        }
        for (k = 0; k < ns->n; k++) {
            int d;
            beads[nb++] = rm->nlabel[ns->items[k]];
            for (d = 0; d < 3; d++) c[d] += rm->x[3 * ns->items[k] + d] / (2.0 * ns->n);
        }
    }
    fe_mesh_free(&rm);
    sq_buf_printf(b, "** the corner with its road wheel (squeal cea: wheel.rim, wheel.tyre)\n*INCLUDE, INPUT=%s\n*INCLUDE, INPUT=%s\n"
                     "*TIE, NAME=rim_hat, POSITION TOLERANCE=0.001, ADJUST=NO\nRIM_MOUNT, %s\n",
                  abs_mesh, abs_rim, s->rim_hat);
    memcpy(place.centre, c, sizeof c);
    place.beads = "BEAD_IN, BEAD_OUT";
    place.bead_nodes = beads;
    place.nbead = nb;
    place.first_label = 980001;
    rc = fe_wheel_deck(&s->tyre, &place, b);
    sq_free(beads);
    if (rc != SQ_OK) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    return SQ_OK;
}

/* On the read deck: the hub unit's spin about the axis goes (the tyre holds it now); the patch's
 * connector is found, and in the static step holds the spin only (the brake torque's way to the
 * road): the wheel load is the MBD's tyre force, put on the hub; the road holds the whole patch for
 * the vibration (fe_cea_study_run). The rim's axis is y (data/meshes/rim.geo). */
static int wheel_resolve(fe_cea_study *s, const sq_doc *doc, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    const fe_set *pe = fe_mesh_elset(m, "E_TYRE_CONTACT"), *be = fe_mesh_elset(m, s->bearing_elset);
    fe_int k;
    double ax[3], n = sq_v3_norm(s->axis_dir);
    if (!(n > 0)) return sq_doc_error(doc, err, "disc.axis_direction", NULL, "a non-zero vector", NULL);
    for (k = 0; k < 3; k++) ax[k] = s->axis_dir[k] / n;
    if (fe_mesh_surface(m, s->rim_hat) < 0)
        return sq_doc_error(doc, err, "wheel.hat_surface", s->rim_hat, "a *SURFACE of the corner's mesh", NULL);
    if (!pe || pe->n != 1) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "the tyre's patch connector is missing");
    s->tyre_patch = pe->items[0];
    { /* the static step keeps the patch's hold on the spin alone: a rotational spring about the axis
       * that, in series with the sidewall's wind-up, gives the tyre's spin rate k_x R^2 at the hub */
        double *K = m->prop[m->esec[s->tyre_patch]].K6, kspin = s->tyre_data.k_longitudinal * s->tyre.R * s->tyre.R;
        memcpy(s->tyre_patch_K6, K, sizeof s->tyre_patch_K6);
        memset(K, 0, sizeof s->tyre_patch_K6);
        K[6 * 4 + 4] = 1 / (1 / kspin - 1 / s->tyre.cb[4]);
    }
    for (k = 0; be && k < be->n; k++) {
        fe_int e = be->items[k];
        double *K = m->prop[m->esec[e]].K6, spin = 0;
        int a, c;
        if (m->etype[e] != FE_CONN3D2 || m->esec[e] < 0) continue;
        for (a = 0; a < 3; a++)
            for (c = 0; c < 3; c++) spin += ax[a] * K[6 * (3 + a) + 3 + c] * ax[c];
        for (a = 0; a < 3; a++)
            for (c = 0; c < 3; c++) K[6 * (3 + a) + 3 + c] -= spin * ax[a] * ax[c];
    }
    return SQ_OK;
}

int fe_cea_study_load(const char *path, const char *const *sets, int nsets, fe_cea_study *s,
                      sq_error *err)
{
    sq_doc *doc = NULL;
    sq_buf wheel_text;
    char wheel_name[256];
    int rc, i;
    memset(s, 0, sizeof *s);
    sq_buf_init(&wheel_text);
    fe_modes_opts_defaults(&s->modes);
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    for (i = 0; i < nsets; i++)
        if ((rc = sq_doc_override(doc, &fe_cea_schema, sets[i], err)) != SQ_OK) goto done;
    if ((rc = sq_schema_fill(&fe_cea_schema, sq_doc_root(doc), "", s, err)) != SQ_OK) goto done;
    if (!(s->map_band[0] < s->map_band[1])) {
        rc = sq_doc_error(doc, err, "map.band_hz", NULL, "[low, high] with low < high", NULL);
        goto done;
    }
    if (s->map && (double)s->n_mu * s->n_map_p * s->n_map_v > s->map_max) { /* before the mesh is read */
        char v[64], what[320];
        snprintf(v, sizeof v, "%.0f", (double)s->n_mu * s->n_map_p * s->n_map_v);
        snprintf(what, sizeof what, "the map has %d mu x %d pressures x %d speeds = %s points, one complex "
                 "eigenproblem each; raise map.max_points to run it", s->n_mu, s->n_map_p, s->n_map_v, v);
        rc = sq_doc_error(doc, err, "map.speed_kmh", v, "at most map.max_points points", what);
        goto done;
    }
    s->tyre_patch = -1;
    if (s->rim && *s->rim) { /* the deck read is the corner with its wheel */
        if ((rc = wheel_deck(s, path, doc, &wheel_text, err)) != SQ_OK) goto done;
        snprintf(wheel_name, sizeof wheel_name, "%s (the corner with its wheel)", path);
        s->base.deck_text = wheel_text.data;
        s->base.deck_name = wheel_name;
    }
    rc = fe_study_resolve(&s->base, path, doc, err);
    s->base.deck_text = NULL;
    if (rc != SQ_OK && s->rim && *s->rim && err && err->line == WHEEL_TIE_LINE &&
        !strncmp(err->file, wheel_name, sizeof err->file - 1)) {
        char what[320];
        snprintf(what, sizeof what, "%s", err->what);
        sq_error_clear(err);
        rc = sq_doc_error(doc, err, "wheel.hat_surface", s->rim_hat, "a *SURFACE of the corner's mesh", what);
    }
    if (rc != SQ_OK) goto done;
    if (s->rim && *s->rim && (rc = wheel_resolve(s, doc, err)) != SQ_OK) goto done;
    if ((rc = apply_materials(s, doc, err)) != SQ_OK) goto done;
    if (s->npads == 0) { /* the one-pad form */
        s->pads = sq_calloc(1, sizeof *s->pads);
        if (!s->pads) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
        s->pads_owned = 1;
        s->npads = 1;
        s->pads[0].name = s->slave;
        s->pads[0].pad_surface = s->slave;
        s->pads[0].disc_surface = s->master;
    }
    for (i = 0; i < s->npads; i++) {
        char p[64];
        const char *nm[2] = {s->pads[i].pad_surface, s->pads[i].disc_surface};
        int k;
        for (k = 0; k < 2; k++) {
            if (fe_mesh_surface(s->base.mesh, nm[k]) >= 0) continue;
            if (s->pads_owned) snprintf(p, sizeof p, "%s", k ? "sets.disc_contact_surface" : "sets.pad_contact_surface");
            else snprintf(p, sizeof p, "pads.%d.%s", i, k ? "disc_surface" : "pad_surface");
            rc = sq_doc_error(doc, err, p, nm[k], "a *SURFACE of the mesh", NULL);
            goto done;
        }
        if (s->pads[i].backplate && !fe_mesh_elset(s->base.mesh, s->pads[i].backplate)) {
            snprintf(p, sizeof p, "pads.%d.backplate_elset", i);
            rc = sq_doc_error(doc, err, p, s->pads[i].backplate, "an *ELSET of the mesh", NULL);
            goto done;
        }
    }
    if (s->energy_sets && s->energy_sets[0]) { /* every listed set exists, at most FE_MAX_ESETS */
        char buf[1024], *tok, *save = NULL;
        int n = 0;
        snprintf(buf, sizeof buf, "%s", s->energy_sets);
        for (tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save), n++)
            if (!fe_mesh_elset(s->base.mesh, tok) || n == FE_MAX_ESETS) {
                rc = sq_doc_error(doc, err, "energy.element_sets", tok,
                                  n == FE_MAX_ESETS ? "at most 16 element sets" : "an *ELSET of the mesh", NULL);
                goto done;
            }
    }
    { /* pressure surfaces: a comma-separated list */
        const char *q = s->press;
        s->npress = 0;
        while (*q) {
            char name[80];
            size_t n = strcspn(q, ",");
            int sid;
            const char *a = q, *b = q + n;
            while (a < b && *a == ' ') a++;
            while (b > a && b[-1] == ' ') b--;
            snprintf(name, sizeof name, "%.*s", (int)(b - a), a);
            q += n + (q[n] == ',');
            if (!name[0]) continue;
            if ((sid = fe_mesh_surface(s->base.mesh, name)) < 0 || s->npress == FE_MAX_PRESS) {
                rc = sq_doc_error(doc, err, "sets.pressure_surface", name,
                                  sid < 0 ? "a *SURFACE of the mesh" : "at most 8 surfaces", NULL);
                goto done;
            }
            s->press_surf[s->npress++] = sid;
        }
        if (s->npress == 0) {
            rc = sq_doc_error(doc, err, "sets.pressure_surface", s->press, "one or more *SURFACE names", NULL);
            goto done;
        }
    }
    for (i = 0; i < s->nconn; i++) { /* connection points: 6 prescribed DOFs on the reference node */
        const fe_mesh *m = s->base.mesh;
        int c;
        for (c = 0; c < m->ncoup; c++)
            if (!strcasecmp(m->coup[c].name, s->conn[i].coupling)) break;
        if (c == m->ncoup || m->coup[c].distributing) {
            char p[64];
            snprintf(p, sizeof p, "connections.%d.coupling", i);
            rc = sq_doc_error(doc, err, p, s->conn[i].coupling, "the CONSTRAINT NAME of a kinematic *COUPLING of the mesh", NULL);
            goto done;
        }
        if (s->conn[i].dofs[0] != floor(s->conn[i].dofs[0]) || s->conn[i].dofs[1] != floor(s->conn[i].dofs[1]) ||
            s->conn[i].dofs[1] < s->conn[i].dofs[0]) {
            char p[64];
            snprintf(p, sizeof p, "connections.%d.dofs", i);
            rc = sq_doc_error(doc, err, p, NULL, "[first, last] integers in 1..6 with first <= last", NULL);
            goto done;
        }
        if (s->base.nbc + 6 * (i + 1) > FE_MAX_STUDY_BC) {
            rc = sq_doc_error(doc, err, "connections", NULL, "fewer boundary conditions and connections", NULL);
            goto done;
        }
        s->conn_ref[i] = m->nlabel[m->coup[c].ref];
        s->conn_node[i] = m->coup[c].ref;
    }
    fe_cea_study_update_connections(s);
    s->wheel_ref = -1;
    if (s->wheel_coupling && *s->wheel_coupling) {
        const fe_mesh *m = s->base.mesh;
        int c;
        for (c = 0; c < m->ncoup; c++)
            if (!strcasecmp(m->coup[c].name, s->wheel_coupling)) break;
        if (c == m->ncoup || m->coup[c].distributing) {
            rc = sq_doc_error(doc, err, "wheel_load.coupling", s->wheel_coupling,
                              "the CONSTRAINT NAME of a kinematic *COUPLING of the mesh", NULL);
            goto done;
        }
        s->wheel_ref = m->coup[c].ref;
    }

    if (s->gyroscopic && !fe_mesh_elset(s->base.mesh, s->disc_elset)) {
        rc = sq_doc_error(doc, err, "sets.disc_elements", s->disc_elset, "an *ELSET of the mesh (disc.gyroscopic is on)", NULL);
        goto done;
    }
    {
        double n = sq_v3_norm(s->axis_dir);
        if (!(n > 0)) {
            rc = sq_doc_error(doc, err, "disc.axis_direction", NULL, "a non-zero vector", NULL);
            goto done;
        }
        for (i = 0; i < 3; i++) s->axis_dir[i] /= n;
    }
    if (s->law_curve) { /* the lining's compressibility as the pad-disc interface law */
        if (s->n_curve_p < 1 || s->n_curve_p != s->n_curve_eps) {
            rc = sq_doc_error(doc, err, "contact.curve.strain", NULL,
                              "as many strains as contact.curve.pressure_MPa values (contact.law is curve)", NULL);
            goto done;
        }
        {
            double pp[31];
            for (i = 0; i < s->n_curve_p; i++) pp[i] = s->curve_p[i] * 1e6;
            sq_error e2; /* the curve's own message, at the config's mark */
            sq_error_clear(&e2);
            if (fe_contact_law_from_strain(pp, s->curve_eps, s->n_curve_p, s->curve_h, s->curve_E, &s->law, &e2) != SQ_OK) {
                rc = sq_doc_error(doc, err, "contact.curve.strain", NULL, e2.expected[0] ? e2.expected : NULL,
                                  e2.what[0] ? e2.what : NULL);
                goto done;
            }
        }
    }
    s->njoints = 2;
    s->joints[0].name = "piston";
    s->joints[1].name = "fingers";
    for (i = 0; i < s->njoints; i++) { /* contact joints: the tie leaves the deck, its surfaces meet */
        fe_mesh *m = s->base.mesh;
        fe_cea_joint *jt = &s->joints[i];
        int t;
        if (!jt->model) continue;
        for (t = 0; t < m->ntie; t++)
            if (!strcasecmp(m->tie[t].name, jt->tie)) break;
        if (t == m->ntie) {
            char p[64];
            snprintf(p, sizeof p, "joints.%s.tie", jt->name);
            rc = sq_doc_error(doc, err, p, jt->tie, "the NAME of a *TIE of the mesh (joints model contact)", NULL);
            goto done;
        }
        jt->slave = m->tie[t].slave;
        jt->master = m->tie[t].master;
        fe_tie_proj_free(&m->tie[t].proj);
        memmove(&m->tie[t], &m->tie[t + 1], (size_t)(m->ntie - t - 1) * sizeof *m->tie);
        m->ntie--;
    }
    s->njoints = 4;
    s->joints[2].name = "ears";
    s->joints[3].name = "pins";
    s->pins.both = 1;
    for (i = 2; i < 4; i++) {
        fe_cea_points *J = i == 2 ? &s->ears : &s->pins;
        s->joints[i].model = J->model;
        s->joints[i].mu = J->mu;
        s->joints[i].stick_ratio = J->stick_ratio;
        if (J->model && (rc = fe_cea_resolve_points(s, J, s->joints[i].name, doc, err)) != SQ_OK) goto done;
    }
    if (s->bearing_model && (rc = fe_cea_apply_bearing(s, doc, err)) != SQ_OK) goto done;
    /* the mesh is final: its ties projected once for the static steps of every case */
    if ((rc = fe_mesh_prepare_ties(s->base.mesh, err)) != SQ_OK) goto done;
    s->modes.shift_hz = 1.0;
done:
    sq_buf_free(&wheel_text);
    sq_doc_free(&doc);
    if (rc != SQ_OK) fe_cea_study_free(s);
    return rc;
}

void fe_cea_study_update_connections(fe_cea_study *s)
{
    int i, d;
    int q = s->base.nbc;
    for (i = 0; i < s->nconn; i++)
        for (d = (int)s->conn[i].dofs[0] - 1; !s->conn[i].coupled && d < (int)s->conn[i].dofs[1]; d++) {
            fe_bc_extra *x = &s->base.extra[q++];
            x->nset = NULL;
            x->node_label = s->conn_ref[i];
            x->first = x->last = d + 1;
            x->value = d < 3 ? s->conn[i].u[d] : s->conn[i].rot[d - 3];
        }
    s->nextra = q;
}

