/* lm.h: lumped-parameter squeal models -- the seed-000 drum-shoe model and the two-DOF
 * pad-on-belt mode-coupling model: complex eigenvalue analysis, transient runs and PSDs. */
#ifndef LM_H
#define LM_H

#include "../core/sq.h"

#define LM_NDOF 2
#define LM_MAX_SWEEP 64

typedef enum { LM_DRUM_SHOE = 0, LM_PAD_ON_BELT = 1 } lm_model_kind;

/* Seed 000 drum-shoe model (DESIGN.md 5.1). Rotations theta1, theta2 about axes at angle alpha:
 *   I1 th1'' + Cr1 r' + Kr1 r                       = N d
 *   I2 th2'' - Cr1 r' - Kr1 r + Cr2 th2' + Kr2 th2  = N d c - M_f
 *   r = th1 - c th2,  M_f = mu k (lambda d)^2 s sin r,  c = cos alpha, s = sin alpha. */
typedef struct lm_drum {
    double inertia[2];    /* I1, I2, kg m^2 */
    double stiffness[2];  /* Kr1, Kr2, N m/rad */
    double damping[2];    /* Cr1, Cr2, N m s/rad */
    double alpha_deg;     /* angle between the axes, deg (as configured) */
    double k_contact;     /* contact stiffness k, N/m */
    double normal_force;  /* N, N */
    double sliding_velocity; /* V_B, m/s (friction is velocity-independent; see README) */
    double d;             /* centre of pressure from the CG, m */
    double lever;         /* lambda, - (DESIGN.md 5.1: 2 reproduces the seed) */
} lm_drum;

/* Two-DOF pad-on-belt model (Hoffmann-type): mass m on springs k1, k2 inclined at angles
 * a1, a2 to the belt direction x, pressed with N0 on a belt moving at v in +x through a
 * contact spring k3 (normal y, away from the belt):
 *   m x'' + c x' + (Ks u)_x = mu N,   m y'' + c y' + (Ks u)_y = N - N0,   N = max(0, N0 - k3 y)
 *   Ks = sum_i k_i e_i e_i^T,  e_i = (cos a_i, sin a_i). */
typedef struct lm_belt {
    double mass;          /* m, kg */
    double k_spring[2];   /* k1, k2, N/m */
    double angle_deg[2];  /* a1, a2, deg (as configured) */
    double damping;       /* c, N s/m, in x and y */
    double k_contact;     /* k3, N/m */
    double normal_force;  /* N0, N */
    double belt_velocity; /* v, m/s */
} lm_belt;

typedef struct lm_config {
    int model;            /* lm_model_kind */
    lm_drum drum;
    lm_belt belt;
    double mu;            /* friction coefficient of the transient run, - */
    double mu_from, mu_to, mu_step; /* CEA sweep over mu */
    double mu_crit_max;   /* the critical-mu search stops here */
    double d_list[LM_MAX_SWEEP]; /* drum: pressure centres of the sweep, m */
    int n_d;
    int transient;        /* run the transient (bool) */
    double duration;      /* s */
    double initial[2];    /* initial disturbance: rad (drum) or m (belt) */
    int n_initial;
    double sample_rate;   /* Hz */
    int psd_segment;      /* Welch segment length, samples (power of two) */
    double rtol;          /* integrator relative tolerance */
    /* bookkeeping for vector counts filled by the schema */
    int n_inertia, n_stiffness, n_damping, n_kspring, n_angle;
} lm_config;

/* One mode of the linearised system: lambda = real + i 2 pi f. */
typedef struct lm_mode {
    double freq_hz;       /* Im(lambda) / 2 pi, Hz */
    double real_per_s;    /* Re(lambda), 1/s (> 0: growing) */
    double damping_ratio; /* zeta = -Re(lambda) / |lambda|, - */
    int unstable;         /* Re(lambda) > LM_UNSTABLE_TOL |lambda| */
    double d_real;        /* d Re(lambda) / d mu, 1/s (lm_point_solve; first order, left and right vectors) */
    double d_freq;        /* d f / d mu, Hz */
} lm_mode;

/* A mode is unstable when Re(lambda) > 1e-9 |lambda|: an undamped, stable system comes out of
 * dgeev with real parts of order 1e-13 |lambda|, which are rounding, not growth. */
#define LM_UNSTABLE_TOL 1e-9

#define LM_MAX_MODES (2 * LM_NDOF)

typedef struct lm_point {
    double mu, d;         /* d is 0 for models without a pressure centre */
    int n_modes;
    lm_mode modes[LM_MAX_MODES];
} lm_point;

#define LM_MAX_PEAKS 8

typedef struct lm_transient {
    int ran;
    size_t n;             /* samples */
    double dt;            /* s */
    double *t;            /* [n] s */
    double *q;            /* [2n] q1, q2 interleaved (rad or m) */
    double limit_cycle;   /* half peak-to-peak of q1 over the last half, rad or m */
    double growth_rate;   /* from the peak envelope, 1/s */
    double max_contact_velocity; /* drum: lambda d s |r'| max, m/s; belt: |x'| max */
    int sliding_reversed; /* 1 if that velocity exceeded the sliding velocity */
    size_t n_psd;
    double *psd_f;        /* [n_psd] Hz */
    double *psd;          /* [n_psd] (rad^2 or m^2)/Hz, one-sided, of q1 */
    int n_peaks;
    double peaks_hz[LM_MAX_PEAKS]; /* strongest first */
} lm_transient;

typedef struct lm_result {
    double static_hz[LM_NDOF]; /* mu = 0 modes, Hz */
    int n_static;
    double critical_mu;   /* NAN if none up to mu_crit_max */
    double critical_hz;   /* frequency of the mode that goes unstable there, NAN if none */
    int n_points;
    lm_point *points;     /* [n_points] the sweep, d-major */
    lm_transient tr;
} lm_result;

extern const sq_schema lm_drum_schema;
extern const sq_schema lm_belt_schema;
extern const char *const lm_model_names[]; /* NULL-terminated */

/* Reads CONFIG (YAML), applies the --set overrides in order, fills cfg and checks it. */
int lm_config_load(const char *path, const char *const *sets, int nsets, lm_config *cfg,
                   sq_error *err);
const sq_schema *lm_config_schema(const lm_config *cfg);

/* Linearised M, C, K (row-major 2x2) of the model at friction mu and pressure centre d. */
void lm_linear_matrices(const lm_config *cfg, double mu, double d, double *M, double *C,
                        double *K);
/* Modes of M q'' + C q' + K q = 0 (n dof, dense row-major) from the 2n x 2n state-space
 * eigenproblem, sorted by frequency; returns the count through *n_modes. With dM, dC, dK (the
 * matrices' derivatives by a parameter; NULL: none) each mode's d_real, d_freq are the first-order
 * change d lambda = -y^T (lambda^2 dM + lambda dC + dK) x / y^T (2 lambda M + C) x (x, y its right
 * and left vectors), else 0. */
int lm_cea_modes(int n, const double *M, const double *C, const double *K, const double *dM, const double *dC,
                 const double *dK, lm_mode *modes, int *n_modes, sq_error *err);
/* Modes of the configured model at (mu, d). */
int lm_point_solve(const lm_config *cfg, double mu, double d, lm_point *pt, sq_error *err);
/* Smallest mu in [0, mu_max] with a growing mode, by a scan of 200 steps and bisection to tol;
 * *mu_c = NAN if none. */
int lm_critical_mu(const lm_config *cfg, double d, double mu_max, double tol, double *mu_c,
                   double *f_c, sq_error *err);

/* Nonlinear transient at cfg->mu (and contact.pressure_centre_m for the drum). */
int lm_transient_run(const lm_config *cfg, lm_transient *tr, sq_error *err);
/* One-sided Welch PSD (Hann window, 50% overlap) of x[n] sampled at fs. */
int lm_psd_welch(const double *x, size_t n, double fs, int seg, double **f, double **p,
                 size_t *n_out, sq_error *err);
/* Up to max peaks of p (strongest first), each the maximum within +-8 bins and above
 * p_max * 1e-6, refined by a parabola through log p. */
int lm_psd_peaks(const double *f, const double *p, size_t n, double *peaks, int max);

/* The whole minimal-model study: static modes, sweep, critical mu, transient with PSD. */
int lm_run(const lm_config *cfg, lm_result *res, const sq_progress *prog, sq_error *err);
void lm_result_free(lm_result *res);

/* JSON ("squeal.minimal/1"), and --out files: JSON, CSV tables and PNG plots. */
void lm_result_json(const lm_config *cfg, const lm_result *res, sq_json *j);
int lm_write_outputs(const char *dir, const lm_config *cfg, const lm_result *res,
                     const char *json_text, sq_error *err);

#endif
