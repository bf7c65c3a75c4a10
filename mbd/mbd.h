/* mbd.h: the multibody stage -- the 3-DOF yaw-lateral-roll vehicle model with its load transfer
 * ratios and six-axis wheel-centre loads per load case. */
#ifndef MBD_H
#define MBD_H

#include "../core/sq.h"

#define MBD_MAX_CASES 64

enum { MBD_FL = 0, MBD_FR = 1, MBD_RL = 2, MBD_RR = 3, MBD_NWHEELS = 4 };
extern const char *const mbd_wheel_names[MBD_NWHEELS]; /* "front_left", ... */

/* One load case: a steady braking-and-steering state (or measured wheel-centre loads). */
typedef struct mbd_case {
    char *name;
    double speed_kmh;                /* forward speed u, km/h */
    double brake_pressure_MPa;       /* line pressure, MPa */
    double steering_wheel_angle_deg; /* > 0 turns left (ISO) */
    /* measured wheel-centre loads [Fx, Fy, Fz, Mx, My, Mz] (N, N m, ISO vehicle axes, load on
     * the wheel); a wheel whose count is 6 is measured and wins over the model */
    double measured[MBD_NWHEELS][6];
    int n_measured[MBD_NWHEELS];
} mbd_case;

/* Vehicle data, as configured (units in the names; the model converts). */
typedef struct mbd_vehicle {
    double mass_kg;              /* m, total */
    double sprung_mass_kg;       /* m2 (m_s) */
    double unsprung_cg_height_m; /* h1 */
    double cg_height_m;          /* whole-vehicle CG height (longitudinal transfer) */
    double sprung_cg_height_m;   /* h + h_rc */
    double roll_centre_height_m; /* h_rc, roll axis height at the sprung CG */
    double yaw_inertia_kgm2;     /* I_z */
    double roll_inertia_kgm2;    /* I_xs, sprung mass about the roll axis */
    double roll_yaw_product_kgm2; /* I_xz */
    double wheelbase_m;          /* L */
    double cg_to_front_axle_m;   /* a (b = L - a) */
    double track_front_m, track_rear_m;
    double loaded_radius_m;      /* R */
    double cornering_front_N_per_rad; /* C_f, per axle (both tyres) */
    double cornering_rear_N_per_rad;  /* C_r, per axle */
    double pneumatic_trail_m;    /* aligning torque arm */
    double roll_stiffness_front_Nm_per_deg, roll_stiffness_rear_Nm_per_deg; /* K_phi by axle */
    double roll_damping_Nms_per_rad; /* C_phi, total */
    double steering_ratio;       /* road-wheel / steering-wheel angle, - */
    double ackermann;            /* fraction of ideal Ackermann, 0..1 */
    /* brakes: clamp = p A_piston; torque = 2 mu_pad clamp r_friction per wheel */
    double front_piston_diameter_mm, front_friction_radius_m, front_pad_mu;
    double rear_piston_diameter_mm, rear_friction_radius_m, rear_pad_mu;
    /* front brake geometry: the dimensions of the corner FE model squeal run meshes */
    double front_disc_diameter_mm, front_disc_thickness_mm, front_ring_inner_diameter_mm;
    double front_pad_inner_radius_mm, front_pad_outer_radius_mm, front_pad_arc_deg;
    double front_lining_thickness_mm, front_backplate_thickness_mm;
    int front_disc_vented, front_vanes; /* 0 solid, 1 vented: vanes between two friction plates */
    double front_vent_width_mm;
} mbd_vehicle;

typedef struct mbd_transient_cfg {
    int enabled;
    int case_index;    /* which case supplies speed and pressure (default: the last) */
    char *case_name;   /* or by name */
    double steering_wheel_angle_deg; /* final angle of the steer input */
    double ramp_s;     /* 0: step */
    double duration_s;
    double sample_s;
} mbd_transient_cfg;

/* Connection points of one corner (left side; the right mirrors y). */
enum {
    MBD_P_LCA_FRONT, MBD_P_LCA_REAR, MBD_P_LCA_OUTER, MBD_P_STRUT_SPRING, MBD_P_STRUT_DAMPING,
    MBD_P_STRUT_KNUCKLE, MBD_P_STRUT_TOP, MBD_P_TIEROD_INNER, MBD_P_TIEROD_OUTER,
    MBD_P_WHEEL_CENTRE, MBD_P_CALIPER_UPPER, MBD_P_CALIPER_LOWER, MBD_NPOINTS
};
extern const char *const mbd_point_names[MBD_NPOINTS];

typedef struct mbd_bushing {
    double k[3];          /* translational rates along vehicle x, y, z, N/m */
    double kr[3];         /* rotational rates about x, y, z, N m/rad */
    double c;             /* translational damping, N s/m (dynamics only) */
    int nk, nkr;
    double table[3][16];  /* optional nonlinear rate per axis: deflection mm, force N pairs */
    int ntable[3];        /* 0: linear rate k */
} mbd_bushing;

typedef struct mbd_beam {  /* section of a slender part, for its elastic compliance */
    double E_GPa, G_GPa;  /* moduli */
    double area_mm2, I_mm4, J_mm4; /* area, bending inertia (both axes), torsion constant */
    double density;       /* kg/m^3: the part's mass (area x length x density), for the links' masses */
} mbd_beam;

typedef struct mbd_susp {
    double p[MBD_NPOINTS][3]; /* left-side hardpoints, m, ISO vehicle frame */
    int np[MBD_NPOINTS];
    mbd_bushing lca_front, lca_rear, top_mount;
    double spring_rate_N_per_mm, spring_preload_N, damper_Ns_per_m, bump_clearance_mm;
    double rack_mm_per_rev;   /* c-factor: rack travel per steering-wheel revolution */
    double rack_housing_N_per_mm; /* lateral rate of the rack housing mounts (0: rigid) */
    double arb_N_per_mm;      /* anti-roll bar rate at the wheel centres, per mm of travel difference */
    mbd_beam lca, tierod, strut, knuckle; /* flexible parts */
    char *knuckle_condensed;  /* squeal.condensed/1 file for the knuckle (optional) */
    double dt, damping, f_tol, m_tol; /* quasi-static solver: step s, velocity damping per step,
                                       * force residual N, moment residual N m */
    int max_steps;
} mbd_susp;

typedef struct mbd_config {
    mbd_vehicle veh;
    mbd_susp susp;
    mbd_case *cases;   /* [n_cases] */
    int n_cases;
    mbd_transient_cfg tr;
    int n_extra;       /* schema bookkeeping */
} mbd_config;

extern const sq_schema mbd_vehicle_schema;

/* Reads the vehicle config, applies --set overrides, fills and checks cfg (free with
 * mbd_config_free). */
int mbd_config_load(const char *path, const char *const *sets, int nsets, mbd_config *cfg,
                    sq_error *err);
void mbd_config_free(mbd_config *cfg);
int mbd_case_find(const mbd_config *cfg, const char *name); /* index or -1 */
/* The case named (--case NAME) or, for NULL, all of them, into idx[MBD_MAX_CASES]. */
int mbd_case_select(const mbd_config *cfg, const char *name, int *idx, int *n, sq_error *err);

/* Six-axis load at a wheel centre: force on the wheel from the road, moved to the centre. */
typedef struct mbd_wheel_load {
    double F[3];  /* Fx, Fy, Fz, N, ISO vehicle axes */
    double M[3];  /* Mx, My, Mz, N m, about the wheel centre */
    int measured; /* 1: from the config's measured loads */
} mbd_wheel_load;

/* Steady state of one load case. */
typedef struct mbd_state {
    double u;                /* forward speed, m/s */
    double delta_sw;         /* steering-wheel angle, rad */
    double delta;            /* mean front road-wheel angle, rad */
    double delta_left, delta_right; /* road-wheel angles with Ackermann, rad */
    double v, r, phi;        /* lateral velocity m/s, yaw rate rad/s, roll rad (> 0: right down) */
    double phi_ddot;         /* roll acceleration (0 in steady state), rad/s^2 */
    double ay;               /* lateral acceleration u r, m/s^2 */
    double ax;               /* braking deceleration (< 0), m/s^2 */
    double Fyf, Fyr;         /* axle lateral forces, N */
    double ltr;              /* from the tyre loads, seed 001 eq. 3 */
    double ltr_roll;         /* from the roll states, small-angle form (seed 001 eq. 5) */
    double ltr_roll_exact;   /* from the roll states without the small-angle step (eq. 4) */
    double brake_torque_front, brake_torque_rear; /* per wheel, N m */
    mbd_wheel_load wheel[MBD_NWHEELS];
} mbd_state;

/* Steady state of the linear 3-DOF model for a case (speed, pressure, steering angle). */
int mbd_vehicle_steady(const mbd_config *cfg, const mbd_case *c, mbd_state *st, sq_error *err);

/* Closed-form linear bicycle model: steady yaw rate r = u delta / (L + K u^2),
 * K = m (b C_r - a C_f) / (L C_f C_r) (understeer gradient, rad s^2/m). */
double mbd_understeer_gradient(const mbd_vehicle *v);

/* Time response to a steer input (step or ramp to the transient's angle) at a case's speed and
 * pressure. */
typedef struct mbd_history {
    size_t n;
    double *t;       /* [n] s */
    double *y;       /* [n*4] v, r, phi, phi_dot */
    double *ay;      /* [n] lateral acceleration of the CG, m/s^2 */
    double *ltr;     /* [n] from the tyre loads */
    double *sw;      /* [n] steering-wheel angle, deg */
} mbd_history;

int mbd_vehicle_transient(const mbd_config *cfg, mbd_history *h, sq_error *err);
void mbd_history_free(mbd_history *h);

/* JSON ("squeal.vehicle/1") of the cases (only case `only` if >= 0) and the --out files. */
void mbd_vehicle_json(const mbd_config *cfg, const mbd_state *st, const int *idx, int n,
                      sq_json *j);
int mbd_vehicle_write_outputs(const char *dir, const mbd_config *cfg, const mbd_state *st,
                              const int *idx, int n, const mbd_history *h, const char *json,
                              sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * McPherson front axle on ODE (mbd/mcpherson.c), flexible parts (mbd/flex.c), K&C (mbd/kc.c).
 * ------------------------------------------------------------------------------------------- */
typedef struct mbd_axle mbd_axle; /* opaque: the ODE world of both corners */

typedef struct mbd_axle_input {
    double steering_wheel_angle_deg; /* > 0 left */
    double F[2][3], M[2][3];          /* left, right wheel-centre loads, ISO wheel axes, N, N m */
} mbd_axle_input;

typedef struct mbd_corner_result {
    double p0[MBD_NPOINTS][3];        /* design position, m */
    double u_rigid[MBD_NPOINTS][3];   /* displacement of the owning body's point, m */
    double rot_rigid[MBD_NPOINTS][3]; /* rotation vector of the owning body, rad */
    double u_el[MBD_NPOINTS][3];      /* elastic displacement of the flexible part, m */
    double rot_el[MBD_NPOINTS][3];    /* elastic rotation, rad */
    double wrench[MBD_NPOINTS][6];    /* force N and moment N m on the part at the point (vehicle) */
    double knuckle_rot[3];            /* knuckle rotation vector, rad */
    double toe;                       /* road-wheel angle (heading of the knuckle), rad, > 0 left */
    double camber;                    /* rad, > 0 top outward */
    double spring_force, spring_length; /* N (compression > 0), m */
    double tierod_force[3];           /* on the tie rod at its outer ball, N */
    double flex_load[MBD_NPOINTS][6]; /* the loads on the knuckle's points its elastic solve used */
    double lca_ball_on_lca[3];        /* on the LCA at the ball joint, N */
} mbd_corner_result;

typedef struct mbd_axle_result {
    mbd_corner_result side[2];        /* left, right */
    long steps;
    double residual_force, residual_moment; /* largest on any body, N, N m */
    double rack_travel, rack_force;   /* m, N */
    double brake_My[2];               /* brake torque reacted by each caliper, N m */
} mbd_axle_result;

/* Names the point or part when the hardpoints cannot make a working axle. */
int mbd_check_hardpoints(const mbd_config *cfg, sq_error *err);
/* Runs fn (which calls ODE) with ODE's fatal errors (dError, dDebug: ODE exits or aborts when
 * their handler returns) turned into SQ_ERR_NUMERIC with ODE's message: the call is left by
 * longjmp, so what fn allocated is lost (a failing case, not a leak worth keeping the run for).
 * The axle and the bushing rig go through it. */
int mbd_ode_call(int (*fn)(void *ctx, sq_error *err), void *ctx, sq_error *err);
int mbd_axle_new(const mbd_config *cfg, mbd_axle **a, sq_error *err);
/* Equilibrium for one input, starting from the axle's last state (continuation). */
int mbd_axle_solve(mbd_axle *a, const mbd_axle_input *in, mbd_axle_result *res, sq_error *err);
void mbd_axle_free(mbd_axle **a);
/* One body on one bushing at the origin under (F, M): the bushing rig (u m, th rad). */
int mbd_rig_bushing(const mbd_bushing *b, const double *F, const double *M, double *u, double *th,
                    sq_error *err);
/* New axle, one solve, freed: the equilibrium from the design position. */
int mbd_axle_equilibrium(const mbd_config *cfg, const mbd_axle_input *in, mbd_axle_result *res,
                         sq_error *err);

/* Elastic displacements of the LCA, tie rod, strut and knuckle from their joint wrenches
 * (condensed compliances: beam theory, or the knuckle's squeal.condensed/1 file). */
int mbd_flex_apply(const mbd_config *cfg, mbd_axle_result *res, sq_error *err);

/* The suspension seen from the knuckle at an equilibrium: each of the knuckle's connection points
 * with the links' tangent stiffness there (the knuckle cut from its links: issue 14's coupled
 * corner). Forces on the knuckle = f0 - K (motion from the equilibrium); rotations are rotation
 * vectors; the strut clamp's moment is about the clamp point. */
enum { MBD_LINK_LCA, MBD_LINK_TIEROD, MBD_LINK_STRUT, MBD_NLINKS };
typedef struct mbd_link {
    int point;        /* MBD_P_LCA_OUTER, MBD_P_TIEROD_OUTER, MBD_P_STRUT_KNUCKLE */
    int ndof;         /* 3 (a ball joint: forces only) or 6 (the strut clamp) */
    double x[3];      /* position at the equilibrium, m */
    double u0[6];     /* motion from the design position (rigid ODE solve + the parts' elastic
                       * deflection when flexible), m, rad */
    double K[36];     /* ndof x ndof, row-major: N/m, N/rad, N m/m, N m/rad */
    double f0[6];     /* the links' wrench on the knuckle at the equilibrium, N, N m */
    double M[9];      /* the link's mass seen at the point (3x3, its translations, vehicle axes), kg:
                       * the kinetic energy of the link moving with the point (mbd_axle_links) */
} mbd_link;
typedef struct mbd_links {
    mbd_link link[MBD_NLINKS];
    double wc[3];     /* the wheel centre at the equilibrium, m */
    double load[6];   /* the wheel-centre load on the knuckle there (vehicle axes), N, N m */
    double knuckle_rot[3]; /* the knuckle's rotation vector there (the axle's), rad */
    int side;         /* 0 left, 1 right */
    int flexible;     /* 1: the LCA's, tie rod's and strut's beam compliance in series */
    long rig_steps;   /* ODE steps of the rig's settles */
    double asymmetry; /* largest |K - K^T| of the rig's tangents over their largest entry (K: the
                       * symmetric part) */
} mbd_links;

/* The axle at `in` (a new axle, freed), then the links of `side`: the LCA and the strut by the
 * ODE rig (mbd_axle_links_rig: central differences of +-1e-4 m, +-1e-3 rad, each settled to
 * 1e-6 N, 1e-7 N m), the tie rod as a two-force member (axial E A / L in series with the rack
 * housing, and T / L across it from its tension T); flexible: the beam compliances of
 * suspension.flexible in series (the LCA's two arms at the ball, the strut as a beam from the top
 * mount to the clamp). */
int mbd_axle_links(const mbd_config *cfg, const mbd_axle_input *in, int side, int flexible, mbd_links *out,
                   sq_error *err);
/* The rig itself, on an axle at its equilibrium (the axle is left cut: free it after): KA 3x3
 * at the LCA ball, KC 6x6 of the strut tube about the clamp, their wrenches at the cut state. */
int mbd_axle_links_rig(mbd_axle *a, int side, double du, double dth, double ftol, double mtol, double *KA,
                       double *KC, double *f0A, double *w0C, long *steps, sq_error *err);
/* The links' stiffness on a rigid knuckle about point o (6x6, row-major; motion of o and the
 * knuckle's rotation): sum of T^T K T over the links, T the rigid map from (u_o, theta). */
void mbd_links_rigid(const mbd_links *l, const double *o, double *K6);
/* The wheel centre's compliance C6 (6x6, row-major: its motion and rotation per unit force and
 * moment there, m/N, rad/(N m), ...) of the links l on the flexible knuckle of cfg: the condensed
 * stiffness of suspension.flexible.knuckle.condensed_file when given (its nodes named after the
 * points, wheel_centre and the three link points among them; the file is the left knuckle in its
 * design frame: turned by l's knuckle rotation, mirrored for the right side; its other nodes, the
 * caliper bolts, free), else the beam frame of suspension.flexible.knuckle (an arm from the wheel
 * centre to each link point). The knuckle's own static condensation with the links as springs:
 * what a linear corner on the same links and the same knuckle must give at its wheel centre.
 * SQ_ERR_INPUT naming the file and node for a file without a needed point. */
int mbd_links_on_knuckle(const mbd_config *cfg, const mbd_links *l, double *C6, sq_error *err);

/* Loads of a case's front wheels for the axle (measured or from the vehicle model). */
void mbd_axle_input_of(const mbd_state *st, double swa_deg, mbd_axle_input *in);

typedef struct mbd_kc {
    double vertical_rate[2];    /* N/m per side, parallel travel */
    double roll_stiffness;      /* N m/rad, front axle */
    double steering_ratio[2];   /* road-wheel / steering-wheel angle, per side, small angles */
    double ackermann_deg[2];    /* left, right road-wheel angle at the largest steering angle */
    double ackermann_swa_deg;
    double lat_compliance_steer; /* rad/N: toe per lateral force at the contact patch */
    double at_compliance_steer;  /* rad/(N m): toe per aligning torque */
    double long_compliance[2];   /* m/N: wheel-centre fore-aft motion per fore-aft force there, per side */
    double lat_compliance[2];    /* m/N: wheel-centre lateral motion per lateral force there */
    int n_travel;
    double travel[41], toe_travel[41], camber_travel[41]; /* m, rad, rad (left wheel) */
    double wheel_load;          /* N, the design wheel-centre load the K&C starts from */
    /* mbd_kc_flexible: the wheel centre on the flexible parts (per side, at the design load) */
    int flex_done;               /* 1 when filled */
    int flex_condensed;          /* the knuckle: 1 the condensed file, 0 the beam frame */
    double flex_vertical_rate[2]; /* N/m */
    double flex_long_compliance[2], flex_lat_compliance[2]; /* m/N */
} mbd_kc;

int mbd_kc_run(const mbd_config *cfg, mbd_kc *kc, const sq_progress *prog, sq_error *err);
/* The wheel centre's vertical rate and fore-aft and lateral compliance with the flexible parts:
 * per side, the links at kc's design load with their beams in series (mbd_axle_links, flexible)
 * on the flexible knuckle of cfg (mbd_links_on_knuckle: the condensed file or the beam frame).
 * The rigid-knuckle values of mbd_kc_run stay; these are what an FE corner with that knuckle on
 * the same links gives (about 3 s: two cuts of the axle). kc->wheel_load must be set (by
 * mbd_kc_run). */
int mbd_kc_flexible(const mbd_config *cfg, mbd_kc *kc, sq_error *err);

/* total (rigid + elastic) displacement and rotation of a point */
void mbd_point_total(const mbd_corner_result *o, int p, double *u, double *rot);
void mbd_axle_json(const mbd_axle_result *r, sq_json *j);       /* members of an open object */
int mbd_table2_csv(const char *path, const mbd_axle_result *r, sq_error *err);
void mbd_kc_json(const mbd_kc *k, sq_json *j);                  /* members of an open object */
int mbd_kc_outputs(const char *dir, const mbd_kc *k, const char *json, sq_error *err);

#endif
