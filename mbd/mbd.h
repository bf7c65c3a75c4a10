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

typedef struct mbd_config {
    mbd_vehicle veh;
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

#endif
