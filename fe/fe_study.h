/* fe_study.h: the FE study config shared by `squeal modes` and `squeal condense`. */
#ifndef FE_STUDY_H
#define FE_STUDY_H
#include "fe.h"

#define FE_MAX_STUDY_BC 1000

typedef struct fe_study_bc {
    char *nset;
    double dofs[2];
    int ndofs;
    double value;
} fe_study_bc;

typedef struct fe_study {
    char *inp;               /* as configured */
    char inp_path[2048];     /* resolved against the config's directory */
    const char *deck_text;   /* not NULL: the deck read is this text, named deck_name, not the file */
    const char *deck_name;
    int units;               /* fe_units */
    fe_modes_opts modes;
    fe_study_bc *bcs;
    int nbc;
    fe_bc_extra extra[FE_MAX_STUDY_BC];
    char *couplings;         /* comma separated */
    char *condensed_file;
    int free_free;           /* condense.free_free: the part has no supports */
    int vtu, vtu_modes;
    fe_mesh *mesh;           /* read, in SI */
} fe_study;

extern const sq_schema fe_study_schema;
extern const sq_schema fe_study_bc_schema;
int fe_study_load(const char *path, const char *const *sets, int nsets, fe_study *s, sq_error *err);
void fe_study_free(fe_study *s);
/* After the schema fill: the mesh path against the config's directory, the mesh read in SI, the
 * study's boundary conditions checked against its node sets (marks from doc). */
int fe_study_resolve(fe_study *s, const char *config_path, const sq_doc *doc, sq_error *err);
/* Condenses the study's mesh onto its condense.couplings and writes the squeal.condensed/1 file
 * path (c receives the result; free with br_condensed_free). */
int fe_study_condense(const fe_study *s, const char *config_path, const char *path, br_condensed *c,
                      const sq_progress *prog, sq_error *err);

/* The state of a contact joint after the static step. */
typedef struct fe_joint_stats {
    double normal_force;     /* N */
    double contact_ratio;    /* closed / nominal area */
    double stick_ratio;      /* sticking / closed area */
    double traction[3];      /* resultant tangential force on the slave surface, N */
    double centre[3];        /* centre of the normal force, m */
} fe_joint_stats;

/* The disc-pad CEA study (squeal cea). */
#define FE_MAX_PADS 8
#define FE_MAX_CONN 16
#define FE_MAX_PRESS 8

typedef struct fe_cea_pad {  /* one pad's friction face on one disc face */
    char *name, *pad_surface, *disc_surface;
    char *backplate;         /* the backplate's *ELSET (its tilt against the ring), or NULL */
} fe_cea_pad;

typedef struct fe_cea_material { /* a deck material's constants replaced (parameter studies) */
    char *name;              /* the *MATERIAL's NAME */
    double elastic[2];       /* E Pa, nu */
    int n_elastic;
    double eng[9];           /* E1 E2 E3 Pa, nu12 nu13 nu23, G12 G13 G23 Pa */
    int n_eng;
    double density;          /* kg/m^3, 0: the deck's */
} fe_cea_material;

typedef struct fe_cea_loss { /* a structural loss factor (damping.loss_factors) of a deck material or an element set */
    char *material;          /* the *MATERIAL's NAME (or NULL) */
    char *elset;             /* an *ELSET: every element of it, springs and connectors too (or NULL) */
    double eta;              /* loss factor, - */
} fe_cea_loss;

typedef struct fe_cea_conn { /* a connection point held at a displacement (the bridge's) */
    char *coupling;          /* CONSTRAINT NAME of a kinematic coupling: its reference node */
    double u[3], rot[3];     /* m, rad (small rotation vector) */
    int nu, nrot;
    double dofs[2];          /* held DOFs first..last: [1, 3] a ball joint, [1, 6] a clamp */
    int ndofs;
    /* coupled (issue 14): held by the suspension's links instead, a spring to the ground on
     * those DOFs (fe_cea_study_couple): force on the knuckle = f - K u */
    int coupled;
    double K[36];            /* n x n, row-major, n = dofs[1] - dofs[0] + 1 */
    double f[6];             /* the links' wrench at u = 0 */
    double clipped;          /* the links' negative directions left out (their largest over the
                              * largest eigenvalue, in the diagonal's scaling) */
    double M[9];             /* the links' mass at the point (3x3, translations), kg: added to the
                              * mass matrix on the reference node */
} fe_cea_conn;

/* A joint of the corner that the deck models as a *TIE (piston on the inner backplate, fingers on
 * the outer one): model "tie" keeps it bonded; "contact" drops the tie and puts unilateral
 * penalty contact with Coulomb friction between its two surfaces. */
#define FE_MAX_JOINTS 4
/* a pad face pairs with the disc over at least this fraction of its area, or the run warns */
#define FE_PAD_PAIRED_MIN 0.999
typedef struct fe_cea_joint {
    const char *name;        /* the key under joints. */
    int model;               /* 0 tie, 1 contact */
    char *tie;               /* the *TIE's NAME in the deck */
    double mu;               /* Coulomb friction coefficient, - */
    double penalty;          /* normal contact stiffness per area, Pa/m */
    double stick_ratio;      /* tangential stick stiffness / normal, - */
    int slave, master;       /* the tie's surfaces (model contact), resolved */
} fe_cea_joint;

/* Point joints of connector pairs (joints.ears, joints.pins): model 0 the deck's bushings; 1 each
 * connector (reference node of the moving part first, of the bracket second) a point contact
 * along the nearest pad's tangential direction t with Coulomb friction across it (axially and
 * radially), replacing the connector's stiffness along t and the axis. The pads' ears bear on
 * one end face each (the ear beyond the pad's centroid along t resists motion along +t, the
 * other along -t); a guide pin in its bush bears either way (two contacts, +t and -t). */
#define FE_MAX_EARS 16
typedef struct fe_cea_points {
    int model;
    char *elset;             /* the CONN3D2 connectors (moving part's node first) */
    double mu, stick_ratio, clearance, stiffness, clip;
    int both;                /* a contact on either side (pins) */
    int n;
    fe_int ear[FE_MAX_EARS], abut[FE_MAX_EARS]; /* internal nodes: the moving part's, the bracket's */
    double normal[FE_MAX_EARS][3];              /* the bracket's face normal, towards the part */
    double kn[FE_MAX_EARS];                     /* N/m */
} fe_cea_points;

typedef struct fe_cea_study {
    fe_study base;           /* mesh, units, boundary */
    char *master, *slave, *press; /* one-pad form (sets.*); press: comma-separated surfaces */
    fe_cea_pad *pads;        /* [npads]: the pads list, or the one pad of sets.* */
    int npads, pads_owned;
    fe_cea_conn *conn;
    int nconn;
    fe_cea_material *mats;   /* materials: constants that replace the deck's */
    int nmats;
    fe_cea_loss *losses;     /* damping.loss_factors: loss factors that replace the deck's */
    int nlosses;
    int material_damping;    /* damping.material: the materials' loss factors in the CEA */
    int press_surf[FE_MAX_PRESS], npress; /* resolved pressure surfaces */
    fe_int conn_ref[FE_MAX_CONN]; /* the connections' reference node labels */
    fe_int conn_node[FE_MAX_CONN]; /* and their indices */
    /* the wheel-centre load on the hub (the road on the tyre, moved to the wheel centre) */
    char *wheel_coupling;    /* kinematic coupling whose reference node takes it (NULL: none) */
    double wheel_point[3], wheel_F[3], wheel_M[3];
    int n_wheel_point, n_wheel_F, n_wheel_M;
    fe_int wheel_ref;        /* internal node, -1 none */
    /* the road wheel (wheel.*): the rim's deck tied on the hat, its tyre a rigid ring to the road */
    char *rim;               /* wheel.rim (NULL: no wheel) */
    char *tyre_file;         /* wheel.tyre */
    char *rim_hat;           /* wheel.hat_surface: the corner's face the rim's mounting face is tied on */
    double tyre_load;        /* wheel.tyre_load_N (0: the tyre's FNOMIN) */
    fe_tyre tyre_data;
    fe_tyre_ring tyre;
    fe_int tyre_patch;       /* the patch's connector element (-1: no wheel): out of the static step */
    double tyre_patch_K6[36];
    int nextra;              /* base.extra in use: boundary, then 6 per connection */
    char *disc_elset;        /* the spinning elements (gyroscopic term) */
    int gyroscopic;          /* add the disc's gyroscopic matrix at the disc speed */
    double pressure_MPa, penalty, tpenalty, search;
    int law_curve;           /* contact.law: 0 linear penalty, 1 the lining's compressibility curve */
    double curve_p[31], curve_eps[31]; /* MPa, - */
    int n_curve_p, n_curve_eps;
    double curve_h, curve_E; /* lining thickness m, its FE through-thickness modulus Pa */
    fe_contact_law law;      /* resolved from the curve */
    fe_cea_joint joints[FE_MAX_JOINTS];
    int njoints;             /* piston, fingers, ears, pins (joints[2], [3]: name and model; the rest in ears, pins) */
    fe_cea_points ears, pins;
    /* the hub bearing: model 0 the deck's connector as it is, 1 from the bearing's size (Hertz) */
    int bearing_model;
    char *bearing_elset;     /* the hub unit's CONN3D2 elements */
    int bearing_balls;
    double bearing_D_mm, bearing_dm_mm, bearing_alpha_deg, bearing_spacing_mm, bearing_preload_N;
    double bearing_fi, bearing_fo, bearing_E, bearing_nu;
    double bearing_tilt_factor; /* multiplies the tilting stiffness */
    int bearing_at_load;     /* bearing.at_operating_load: the connector linearised at its load */
    fe_int bearing_elem, bearing_node[2]; /* its connector (knuckle's node, hub's node): with bearing_at_load only */
    double bearing_spin;     /* the deck's stiffness about the axis (the tyre), N m/rad */
    double bearing_K0[36];   /* the connector at the preload (every static step starts there) */
    double bearing_frame[9]; /* rows: e1, e2, the axis (the bearing frame) */
    double bearing_lin[6];   /* the hub's displacement relative to the knuckle (t, w, global) where
                              * the connector is linearised */
    double bearing_p[6];     /* the load that linearisation adds on the hub (minus on the knuckle) */
    fe_bearing_op bearing_state; /* the balls at the linearisation point (bearing frame) */
    double bearing_load[6];  /* the load the hub puts on the bearing there, N, N m (global) */
    int bearing_passes;      /* static solves the last static step took for it */
    fe_bearing_result bearing; /* model 1: what the connector was given */
    double static_mu;        /* sliding friction of the static step (0: frictionless) */
    double axis_point[3], axis_dir[3];
    int n_axis_point, n_axis_dir;
    double mu[64];
    int n_mu;
    fe_modes_opts modes;
    fe_cea_opts cea;
    /* friction against sliding speed: mu(v) = mu + dmu exp(-v / v_s) (dmu = 0: constant) */
    double dmu_static, v_stribeck;
    double speed_kmh, rolling_radius; /* vehicle speed, km/h; the wheel's rolling radius, m */
    /* stability map: pressures and speeds (the mu list is cea.mu) */
    double map_p[64], map_v[256];
    double map_band[2];      /* map.band_hz: the band whose every mode, stable or not, the map keeps (the moan band) */
    int n_map_band;
    int n_map_p, n_map_v, map;
    int map_max;             /* map.max_points: the budget */
    double max_minutes;      /* cea.max_minutes: the complex step's time budget (0: none) */
    int vtu_modes;           /* unstable complex modes per mu written to VTU (0: none) */
    int viewer;              /* every unstable mode's shape on the skin (output.viewer) */
    int shape_nodes;         /* nodes at which every complex mode's shape is kept (0: none) */
    int track_modes;         /* mode identities along mu and the shapes (cea.track_modes) */
    char *energy_sets;       /* element sets for the modes' energy shares, comma-separated ("": none) */
    int sensitivities;       /* the unstable modes' eigenvalue sensitivities (cea.sensitivities) */
    int sens_modes;          /* for this many fastest-growing modes (cea.sensitivity_modes) */
    /* a nearby solution to start from (a sweep's basis case; NULL: none, every step from scratch):
     * the static step from its contact state (start), the real modes by subspace iteration from
     * its modes (start_modes, fe_modes_ritz) accepted when every mode's residual is at most
     * ritz_tol (cea.ritz_tol), else by Lanczos afresh. The caller owns both. */
    const fe_contact_result *start;
    const fe_modes *start_modes;
    double ritz_tol;
    /* the hub unit where the start's static step linearised it (bearing.at_operating_load; NULL
     * or !have: none): the attribution's reference on the start's own state takes it as it is
     * instead of Newton from the preload (the start is the reference case in a sweep) */
    const struct fe_cea_bearing_lin *start_bearing;
    /* the contact iteration matrix's analysis (fe_chol_factor_planned): made by the first static
     * step, kept for every later one on this mesh (bearing passes, attribution); the study's */
    struct fe_chol *contact_plan;
    /* the stiffness and mass of the mesh without the hub unit's connector, assembled by the
     * first static step (static_once): a later step on the same mesh, properties and DOF map
     * (fingerprints) takes them and adds the connector as it is then (into asm_sys.K; asm_sys.M
     * is asm_rest.M's); the study's */
    fe_system asm_rest, asm_sys;
    fe_csc *asm_Mlinks;      /* asm_rest.M with the coupled links' masses (when they have any) */
    unsigned long long asm_mesh, asm_map;
} fe_cea_study;

/* bearing.at_operating_load: the connector's linearisation a static step ended with */
typedef struct fe_cea_bearing_lin {
    int have;
    double K6[36], lin[6], p[6], load[6];
    fe_bearing_op state;
    int passes;
} fe_cea_bearing_lin;
/* The study's current linearisation into b (have 0 without bearing.at_operating_load), and back. */
void fe_cea_bearing_get(const fe_cea_study *s, fe_cea_bearing_lin *b);
void fe_cea_bearing_set(fe_cea_study *s, const fe_cea_bearing_lin *b);

/* One unstable complex mode's energies (energy.element_sets; fe/cea_energy.c). */
#define FE_MAX_ESETS 16
#define FE_MAX_BAND 256 /* real modes identified in map.band_hz */
typedef struct fe_band_mode { /* a real mode in map.band_hz by where its kinetic energy is (fe/cea_ident.c) */
    int mode;                       /* its index in the real modes */
    double freq_hz;
    double kinetic[FE_MAX_ESETS];   /* each energy.element_sets part's share of phi^T M phi */
    double spin[FE_MAX_ESETS];      /* the share of the part's motion that is a rigid turn about the disc axis */
    double shift[FE_MAX_ESETS][3];  /* ... that is a rigid shift along x, y, z (the deck's axes: the vehicle's) */
    double whole_shift[3];          /* the whole model's (every node): the corner moving on its suspension */
    double masses;                  /* the point masses' share (the tyre's belt and beads) */
    double rest;                    /* the other elements' (solids in no part) */
    int part;                       /* what names it: -1 the point masses when they hold 3/4 or more, else the
                                     * part with the largest share, -2 the rest when it holds more */
} fe_band_mode;

#define FE_MAX_ENERGY 16         /* unstable modes per mu */
typedef struct fe_cea_energy {
    int cmode;                   /* its index in cmodes[mu] */
    double kinetic[FE_MAX_ESETS], strain[FE_MAX_ESETS]; /* shares per element set */
    double kinetic_rest, strain_rest; /* 1 - their sums: unlisted elements; the contact springs */
    double kinetic_total, strain_total; /* phi^H M phi, phi^H K phi (q normalised as it came) */
    double energy;               /* (w^2 phi^H M phi + phi^H (K + sym K_f) phi) / 4, J */
    double friction_work[FE_MAX_PADS]; /* per pad per cycle, J: > 0 feeds the mode */
    double damping_work;         /* the materials' structural damping per cycle, -pi q^H H q, J (<= 0) */
    double growth_from_work;     /* the sum of the works (the pads' and the damping's) x w / (4 pi energy), 1/s */
} fe_cea_energy;

/* First-order sensitivities of the unstable complex modes (cea.sensitivities; fe/cea_sens.c): the
 * change of each eigenvalue with mu, the brake pressure, a scale on each joint's stiffness and on
 * each part's Young's modulus and density, from the left and right eigenvectors of the reduced
 * problem on the fixed real basis. */
#define FE_MAX_SENS (3 + FE_MAX_JOINTS + 1 + 2 * FE_MAX_ESETS)
typedef struct fe_cea_sparam {
    char name[64];           /* "mu", "pressure", "pad interface", "joint piston", "bearing", "E RING", "density RING" */
    char unit[8];            /* of the parameter: "-" (mu), "MPa", "x" (a factor on the value as built) */
    double value;            /* at the operating point (mu: each mode's step; MPa; 1 for a factor) */
    int statics;             /* 1: the static state's change with it is in (contact.law curve, friction.static_excess) */
} fe_cea_sparam;
typedef struct fe_cea_sens {
    int cmode;               /* its index in cmodes[mu] */
    double d_real[FE_MAX_SENS]; /* d Re(lambda) / d parameter, 1/s per unit */
    double d_freq[FE_MAX_SENS]; /* d f / d parameter, Hz per unit */
} fe_cea_sens;

typedef struct fe_cea_run {
    fe_int dof;
    double applied_force;    /* clamp force: mean resultant of the pressure surfaces, N */
    fe_contact_set cs;       /* every pad's pairs, pad by pad */
    fe_contact_set jcs[FE_MAX_JOINTS]; /* the contact joints' pairs (their results follow the pads') */
    int njcs, jcs_joint[FE_MAX_JOINTS]; /* joint index of each */
    fe_contact_result contact;
    fe_joint_stats joint_stats[FE_MAX_JOINTS];
    int npads;
    int pad_first[FE_MAX_PADS], pad_np[FE_MAX_PADS]; /* pairs of pad p in cs */
    fe_pressure_stats pad_stats[FE_MAX_PADS];
    fe_pressure_stats stats; /* all pads together */
    /* the backplate's rigid-fit rotation minus that of the friction-ring nodes under the pad,
     * about the pad's radial and tangential axes (rad); pads with a backplate set only */
    double pad_tilt[FE_MAX_PADS][2];
    int pad_has_tilt[FE_MAX_PADS];
    double pad_ears_axial[FE_MAX_PADS]; /* |axial friction of the pad's ears on their abutments|, N:
                                         * |pad force - piston or fingers force| at balance */
    fe_modes modes;          /* real modes of K + K_n, M */
    int nmu;
    fe_cea_mode *cmodes[64]; /* per mu */
    int ncmodes[64];
    /* stability map: unstable modes over (mu, pressure, speed) */
    int nmap;
    double (*map)[6];        /* mu, pressure MPa, speed km/h, freq Hz, real 1/s, zeta */
    int nmapband;
    double (*mapband)[6];    /* every mode in map.band_hz at every map point, stable or not (as map) */
    fe_dofmap *dofs;         /* the DOF map of the study (for shapes) */
    int nshape[64];          /* unstable complex mode shapes kept per mu */
    double *shape[64];       /* [nshape * 2 * nfull]: real, imaginary parts on the full DOFs */
    double shape_freq[64][16], shape_real[64][16];
    double *gyro;            /* [modes.n^2] modal gyroscopic matrix per rad/s, or NULL */
    double *cstruct;         /* [modes.n^2] modal structural damping H = Phi^T K_eta Phi (damping.material), or
                              * NULL: none */
    struct fe_csc *keta;     /* K_eta = sum eta_e K_e on the free DOFs (with cstruct) */
    double *cvisc;           /* [modes.n^2] modal viscous damping of the tyre's dashpots (wheel.*), or NULL */
    /* bearing.at_operating_load: the hub unit where this run's static step linearised it */
    int bearing_passes;      /* static solves */
    double bearing_load[6];  /* what the hub puts on the bearing, N, N m (global) */
    fe_bearing_op bearing_state; /* the balls there (bearing frame) */
    sq_warnings warn;        /* the run's warnings: ARPACK's partial convergence, its checks */
    /* every positive-frequency complex mode's shape at the tracking points (output.mode_shape_nodes
     * nodes spread over the mesh), for MAC against other runs on the same mesh */
    int nsn;                 /* tracking points */
    fe_int *sn_node;         /* [nsn] mesh node indices */
    double *sn_w;            /* [3 nsn] the mass matrix's diagonal at their DOFs (0: not free) */
    int sn_count[64];        /* shapes kept per mu */
    int *sn_k[64];           /* [sn_count]: their index in cmodes[mu] */
    float complex *sn_shape[64]; /* [sn_count * 3 nsn]: x, y, z per point */
    /* every unstable positive-frequency complex mode's shape on the solids' outer surface
     * (output.viewer), normalised to its largest component: the 3-D viewer's */
    fe_skin skin;            /* the outer surface (triangles per section) */
    int vw_count[64];        /* shapes kept per mu */
    int *vw_k[64];           /* [vw_count]: their index in cmodes[mu] */
    float complex *vw_shape[64]; /* [vw_count * 3 skin.nn]: x, y, z per skin node */
    /* the real modes in map.band_hz identified by their parts' kinetic energy (energy.element_sets) */
    int nband;
    fe_band_mode *band;
    /* the unstable modes' energies per mu (energy.element_sets) */
    int nparts;
    char energy_part[FE_MAX_ESETS][32];
    int nenergy[64];
    fe_cea_energy *energy[64];
    /* the unstable modes' sensitivities per mu (cea.sensitivities) */
    int nsparam;
    fe_cea_sparam sparam[FE_MAX_SENS];
    int nsens[64];
    fe_cea_sens *sens[64];
    double *sens_dkn;        /* [nsparam * cs.np] the pads' tangent change by the static state, N/m per unit (NULL: none) */
    double *sens_dN0;        /* [nsparam * cs.np] their normal force's, N per unit */

    /* how the real modes were found: 0 Lanczos (no start_modes), 1 subspace iteration from
     * start_modes (accepted), 2 Lanczos after the subspace iteration was refused */
    int modes_method;
    double ritz_residual;    /* methods 1, 2: the worst relative residual of the subspace iteration's modes */
    int ritz_steps;          /* its steps */
    int contact_started;     /* the static step started from study.start */
    double seconds[4];       /* wall clock: static step, real modes, complex modes (with energies),
                              * sensitivities and complex shapes */
    struct fe_chol *sens_F;  /* the factor of contact.sys.K - sens_sigma M the sensitivities solve with
                              * (the real modes' own, kept; or one of K, sigma 0) */
    double sens_sigma;
} fe_cea_run;

extern const sq_schema fe_cea_schema;
int fe_cea_study_load(const char *path, const char *const *sets, int nsets, fe_cea_study *s, sq_error *err);
void fe_cea_study_free(fe_cea_study *s);
int fe_cea_study_run(fe_cea_study *s, fe_cea_run *out, const sq_progress *prog, sq_error *err);
/* The static step of the run alone: loads, contact (from `start`, a result of the same study, or
 * cold with NULL; reuse: fe_contact_solve_from's), pad statistics, joint states and tilts;
 * out->contact.sys gets M with_mass. */
int fe_cea_study_static(fe_cea_study *s, fe_cea_run *out, const fe_contact_result *start, int with_mass,
                        fe_contact_reuse *reuse, const sq_progress *prog, sq_error *err);
/* The same with the hub unit's connector as it stands (no Newton on bearing.at_operating_load). */
int fe_cea_study_static_as_is(fe_cea_study *s, fe_cea_run *out, const fe_contact_result *start, int with_mass,
                              fe_contact_reuse *reuse, const sq_progress *prog, sq_error *err);
/* Point x in pad p's plane: tangential (sliding) and radial coordinates about the disc axis, in
 * the frame through the pad face's area centroid, mm. */
void fe_cea_pad_plane(const fe_cea_study *s, const fe_cea_run *r, int p, const double *x, double *t, double *rad);

/* The friction face of pad p as patches for a filled map: each face of its surface split at its
 * mid-side nodes (a 6-node triangle into 4 triangles, an 8-node quadrilateral into 4 triangles
 * and a quadrilateral), each patch four indices into r->cs's pairs (a triangle repeats its last
 * corner). *quads is allocated (free with sq_free); returns the count, or -1 (no memory). */
int fe_cea_pad_patches(const fe_cea_study *s, const fe_cea_run *r, int p, int (**quads)[4]);

/* The inputs a load case gives the corner: the connections' displacements, the wheel-centre load
 * and the brake pressure. */
typedef struct fe_cea_inputs {
    int nconn;
    double u[FE_MAX_CONN][3], rot[FE_MAX_CONN][3]; /* m, rad */
    double wheel_F[3], wheel_M[3];                 /* N, N m */
    double pressure_MPa;
} fe_cea_inputs;

void fe_cea_inputs_get(const fe_cea_study *s, fe_cea_inputs *in);
/* Puts in into s (the prescribed DOFs again). */
void fe_cea_inputs_set(fe_cea_study *s, const fe_cea_inputs *in);

/* Attribution of a case's change from a reference (straight braking): each input alone on top of
 * the reference state, its static step, the changes it makes. */
#define FE_MAX_PARTS (6 + 2 * FE_MAX_CONN)
typedef struct fe_static_summary {
    double sq[FE_MAX_PADS], cr[FE_MAX_PADS];     /* Pa, - */
    double ct[FE_MAX_PADS], crad[FE_MAX_PADS];   /* centre of pressure, mm (fe_cea_pad_plane) */
    double tilt[FE_MAX_PADS][2];                 /* rad (NaN: the pad has no backplate set) */
    int active_changed, stick_changed;           /* contact points opened/closed, joint points
                                                  * between stick and slip, against the reference */
} fe_static_summary;

typedef struct fe_attr_part {
    char name[48];           /* "hub Fx", "lca_outer translation", "brake pressure", ... */
    char unit[8];            /* of the increment: N, N m, mm, mrad, MPa */
    double delta[3];         /* the input's increment (components, in unit) */
    int ndelta;
    fe_static_summary d;     /* changes from the reference (tilts, sq: differences; counts as is) */
} fe_attr_part;

typedef struct fe_attribution {
    int npads;
    fe_static_summary ref;   /* the reference itself */
    fe_attr_part part[FE_MAX_PARTS];
    int nparts;
    fe_static_summary sum;   /* the parts' changes added */
    fe_static_summary full;  /* the whole case against the reference */
    int solves;              /* static steps done */
    double *ref_pressure;    /* [np] the reference's contact pressures, Pa, pairs as in the run */
    int np;
} fe_attribution;

/* The attribution of `full` (a run of s with the inputs cur) against the inputs ref: the
 * reference's static step, then one per input that differs (the hub's Fx, Fy, Fz, Mx, Mz; each
 * connection's translation and rotation; the brake pressure), every other input at ref. s is left
 * with cur. */
int fe_cea_attribution(fe_cea_study *s, const fe_cea_inputs *ref, const fe_cea_inputs *cur, const fe_cea_run *full,
                       fe_attribution *a, const sq_progress *prog, sq_error *err);
void fe_attribution_free(fe_attribution *a);
/* After changing conn[i].u / .rot (the pipeline's bridge values): the prescribed DOFs again. */
void fe_cea_study_update_connections(fe_cea_study *s);
void fe_cea_run_free(fe_cea_run *r);
/* The damping the run's CEA took, as text into buf[n]: "structural: GREY_IRON 0.003, LINING 0.1
 * (damping.material)", Rayleigh and modal terms, or "none (undamped)". */
/* The real modes in map.band_hz by their parts' kinetic energy and each part's turn about the
 * disc axis (out->band; none without energy.element_sets); each complex mode's dominant real mode
 * at mu step i from its modal coordinates q; a band mode's class in words: the tyre's belt when the
 * point masses hold 3/4 of it or more, else the part with the largest share ("RIM", or the other
 * elements), "the whole corner along x (fore-aft)" when half or more of every node's motion is one
 * shift (the corner on its suspension), "RIM turning about the axle" (a rim's torsion, a caliper's rotation on its pins)
 * when half its motion or more turns about the disc axis, else "KNUCKLE along x (fore-aft)" (y
 * lateral, z vertical) when half or more is a shift along that axis (fe/cea_ident.c). */
int fe_cea_band_modes(const fe_cea_study *s, fe_cea_run *out, sq_error *err);
void fe_cea_dominant_mu(fe_cea_run *out, int i, const double complex *q);
void fe_band_mode_class(const fe_cea_run *r, const fe_band_mode *b, char *buf, size_t n);
void fe_cea_damping_text(const fe_cea_study *s, const fe_cea_run *r, char *buf, size_t n);
#endif
