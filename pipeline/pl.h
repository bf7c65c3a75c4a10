/* pl.h: the squeal pipeline as a library (prefix pl_) -- vehicle model -> McPherson axle (MBD) ->
 * bridge file -> FE corner (coupled connection points, contact, Sq, CEA over mu) per load case,
 * each case's result as a struct that carries its numbers and its warnings, the case file and
 * the run's report written from those structs. The command line (cli/) parses, schedules and
 * prints; any other driver (a study, an MPI launcher, a test) calls the same functions.
 *
 * A run: pl_open (configuration, cases, the knuckle's condensation, the corner's mesh and
 * study), pl_case_run for every case (any order, any process: a case depends on the run only),
 * pl_report; pl_close. Nothing here prints: progress goes to the sq_progress callback, warnings
 * into the results. */
#ifndef PL_H
#define PL_H

#include "../core/sq.h"
#include "../mbd/mbd.h"
#include "../bridge/br.h"
#include "../fe/fe.h"
#include "../fe/fe_study.h"

#define PL_CASE_FORMAT "squeal.case/1"
#define PL_MAX_PADS 4
/* a case's stages timed (timing.csv): the vehicle model and MBD, the static contact, the real
 * modes, the complex modes (with energies), the sensitivities and complex shapes, the
 * attribution, the files */
#define PL_NSTAGES 7
extern const char *const pl_stage_names[PL_NSTAGES];
#define PL_MAX_MU 16
#define PL_MAX_UNSTABLE 64
#define PL_MAX_PARTS 40
#define PL_MAX_JOINTS 8
#define PL_MAX_TRACKED 32
#define PL_MAX_ENERGY 4

/* ---- configuration: the vehicle config's pipeline.* keys ------------------------------------ */
typedef struct pl_config {
    char *corner_config;      /* the FE corner study (squeal cea config), relative to the config */
    char *knuckle_condense;   /* condensation study of the knuckle for the MBD ("": beams) */
    char *bridge_file;        /* squeal.bridge/1 cases instead of the MBD ("": run the MBD) */
    int side;                 /* 0 left, 1 right: the corner the FE model is (mirrored for right) */
    int suspension;           /* 0 held at the bridge's displacements, 1 coupled: the links (issue 14) */
    double squeal_band_hz[2]; /* the measured squeal band the report compares with */
    int n_band;
    int corner_mesh;          /* 0 generate (Gmsh from brake.front), 1 the corner config's mesh.inp */
    int corner_level;         /* 0 coarse, 1 medium, 2 fine, 3 draft (generated corner) */
    char *corner_geo;         /* the corner recipe (Gmsh .geo) */
    int attribution;          /* each input of a case alone on its reference's state */
    char *reference_case;     /* the straight case the others are set against ("": automatic) */
    int reuse;                /* every case starts from the basis case's solution (basis.c) */
    char *three_js_dir;       /* three.js for the report's 3-D viewer (Debian libjs-three) */
} pl_config;

extern const sq_schema pl_schema; /* keys "pipeline.*" of the vehicle config */
/* The pipeline.* keys of the vehicle config at path (--set assignments "pipeline.KEY=V"). */
int pl_config_load(const char *path, const char *const *sets, int nsets, pl_config *pc, sq_error *err);
void pl_config_free(pl_config *pc);

/* ---- external programs ---------------------------------------------------------------------- */
typedef struct pl_tools {
    const char *gmsh;         /* Gmsh (a PATH search when no slash) */
    const char *gmsh_post;    /* squeal's gmsh_post (build/gmsh_post) */
} pl_tools;

/* The brake corner FE model of the vehicle config's brake.front dimensions (Gmsh on
 * pc->corner_geo at pc->corner_level, then gmsh_post) in dir: its path (dir/corner.inp) into
 * inp. An unchanged mesh (dir/corner.params) is kept. */
int pl_corner_mesh(const char *config, const mbd_config *cfg, const pl_config *pc, const pl_tools *tools,
                   const char *dir, const sq_progress *prog, char *inp, size_t ninp, sq_error *err);
/* The same in a directory of meshes shared by runs (a study's points): in base/corner-H, H a hash
 * of the recipe, level and dimensions, so each distinct corner is meshed once. */
int pl_corner_mesh_shared(const char *config, const mbd_config *cfg, const pl_config *pc, const pl_tools *tools,
                          const char *base, const sq_progress *prog, char *inp, size_t ninp, sq_error *err);

/* ---- one case's result ---------------------------------------------------------------------- */
typedef struct pl_pad {
    char name[32];
    double sq, mean_p, cr, fn;     /* Pa, Pa, -, N */
    double ears_axial;             /* N: the axial friction of the pad's ears on their abutments */
    double centre[3];              /* centre of pressure, m */
    double ct, crad;               /* centre of pressure in the pad's plane: tangential, radial, mm */
    double area;                   /* nominal, m^2 */
    double tilt[2];                /* backplate against the ring, about radial and tangential, rad
                                    * (NaN: not reported) */
} pl_pad;

typedef struct pl_joint {
    char name[16], model[12];      /* "contact", "tie", "bushing" */
    int have_stats;
    double fn, cr, stick, traction[3], centre[3]; /* N, -, -, N, m */
} pl_joint;

/* An unstable mode's energies (energy.element_sets): shares per element set, the rest (the
 * contact interface's strain; unlisted elements), each pad's friction work per cycle over the
 * mode's energy, and the growth that work gives. */
typedef struct pl_energy {
    int id;
    double mu, freq, real;
    double kin[FE_MAX_ESETS], strain[FE_MAX_ESETS], kin_rest, strain_rest;
    double work[FE_MAX_PADS];      /* each pad's friction work per cycle / the mode's energy */
    double damping_work;           /* the structural damping's, likewise (<= 0) */
    double growth;                 /* the growth the works give by the energy balance, 1/s */
} pl_energy;

/* A parameter of the sensitivities (fe_cea_sparam) and an unstable mode's first-order changes:
 * d Re(lambda) and d f per unit of each, and for the tornado the change a 10 % increase gives
 * (of mu, of the pressure, of a factor's 1). */
#define PL_MAX_SPARAM FE_MAX_SENS
typedef struct pl_sparam {
    char name[64], unit[8];
    double value;                  /* at the operating point (mu: that of the mode's step) */
    int statics;                   /* the static state's change is in */
} pl_sparam;
typedef struct pl_sens {
    int id;
    double mu, freq, real;
    double d_real[PL_MAX_SPARAM], d_freq[PL_MAX_SPARAM]; /* per unit */
    double step[PL_MAX_SPARAM];    /* the tornado's step: 10 % of the parameter's value */
} pl_sens;

typedef struct pl_case {
    char name[64];
    double swa;                    /* steering-wheel angle, deg */
    char loads_source[16];         /* "model" or "measured" */
    char damping[256];             /* the damping the CEA took (fe_cea_damping_text) */
    int measured, from_mbd, side;
    double speed_kmh, pressure_MPa;
    /* the vehicle model (from_mbd) */
    double ltr, ltr_roll, roll_deg, ay, road_wheel_deg[2];
    /* the FE corner's inputs */
    int nconn;
    char coupling[FE_MAX_CONN][32];
    double conn_u[FE_MAX_CONN][3], conn_rot[FE_MAX_CONN][3];
    int have_wheel;
    char wheel_coupling[32];
    double wheel_F[3], wheel_M[3];
    /* how the FE corner was solved: the basis case it started from ("": from scratch), the real
     * modes' method (pl_case_method), the subspace iteration's worst residual and steps, the
     * contact iterations; the stages' wall-clock seconds (timing.csv, not the case file: a
     * case's numbers are the same whichever process runs it) */
    char started_from[64];
    char modes_method[48];
    char suspension[16];      /* "held" or "coupled" */
    double ritz_residual;
    int ritz_steps, contact_iterations;
    double seconds[PL_NSTAGES];
    /* the FE corner's results */
    int dof, real_modes;
    double clamp_force, real_modes_max_hz;
    int npads;
    pl_pad pad[PL_MAX_PADS];
    int njoints;
    pl_joint joint[PL_MAX_JOINTS];
    double defl[4];                /* knuckle deflection a_x1 a_z1 a_x2 a_z2, rad */
    int nmu;
    double mu[PL_MAX_MU];
    int nun[PL_MAX_MU];
    double un[PL_MAX_MU][PL_MAX_UNSTABLE][3]; /* freq Hz, real 1/s, damping ratio */
    int un_id[PL_MAX_MU][PL_MAX_UNSTABLE];    /* its mode identity along the mu list (0: none) */
    /* the modes unstable at some mu, by identity (strongest growth first): frequency Hz and real
     * part 1/s at every mu (NaN: not found there), the identity merged with (0: none) */
    int ntracked;
    int tr_id[PL_MAX_TRACKED];
    double tr[PL_MAX_TRACKED][PL_MAX_MU][2];
    int tr_coal[PL_MAX_TRACKED][PL_MAX_MU];
    /* the attribution against the reference case (none: nattr 0): per input, then the sum of
     * the parts, the full change and the gap (full - sum), the Sq change per pad in % of the
     * reference's Sq and the contact points that changed state */
    int nattr;
    char attr_ref[64];
    char attr_name[PL_MAX_PARTS][48];
    double attr_dsq[PL_MAX_PARTS + 3][PL_MAX_PADS];
    int attr_changed[PL_MAX_PARTS + 3];
    double gravity_mrad, gravity_bound_N, corner_mass_kg;
    /* the strongest unstable modes' energies (by real part, over every mu) */
    int nparts, nenergy;
    char part[FE_MAX_ESETS][32];
    pl_energy en[PL_MAX_ENERGY];
    /* the strongest unstable modes' sensitivities (each at the mu where it grows most) */
    int nsparam, nsens;
    pl_sparam sp[PL_MAX_SPARAM];
    pl_sens se[PL_MAX_ENERGY];
    /* what the user must see: the FE run's (ARPACK, force balance, basis), the pipeline's */
    sq_warnings warn;
    /* while the case runs (pl_case_run), the attribution in full (case.json's "attribution");
     * NULL when read back from a file: the summary above is what the report needs */
    const fe_attribution *attr_full;
    const fe_cea_study *corner;
} pl_case;

/* The case's squeal.case/1 object. */
void pl_case_json(const pl_case *c, sq_json *j);
/* Reads casedir/case.json back into c (the fields above; attr_full NULL). */
int pl_case_read(const char *casedir, pl_case *c, sq_error *err);
/* 1 if casedir/case.json is a complete result (format PL_CASE_FORMAT). */
int pl_case_done(const char *casedir);

/* ---- a run ---------------------------------------------------------------------------------- */
#define PL_MAX_SETS 128

typedef struct pl_run {
    char config[4096];             /* the vehicle config */
    char out[4096];                /* the run directory */
    mbd_config cfg;
    pl_config pc;
    fe_cea_study corner;
    int have_cfg, have_pc, have_corner;
    br_case *given;                /* the cases of pipeline.bridge_file */
    int ngiven;
    char bridge_in[4096], corner_path[4096];
    char condensed[4096];          /* the knuckle this run condensed ("" none) */
    char corner_mesh[4096];        /* the corner this run meshed ("" none) */
    const char *veh_sets[PL_MAX_SETS], *pipe_sets[PL_MAX_SETS], *corner_sets[PL_MAX_SETS + 1];
    int nveh, npipe, ncorner;
    char corner_mesh_set[4200];
    int ncases;                    /* the selected cases, in the configuration's order */
    const char *names[MBD_MAX_CASES];
    int idx[MBD_MAX_CASES];
    char basis[64];                /* the sweep's basis case (pipeline.reuse; of the configured
                                    * cases, whether selected or not; "": none) */
} pl_run;

typedef struct pl_open_opts {
    const char *config;            /* the vehicle config */
    const char *out;               /* the run directory */
    const char *const *sets;       /* --set: pipeline.K=V, corner.K=V (the corner study), else the vehicle's */
    int nsets;
    const char *const *only;       /* these cases (nonly > 0), or one (case_name), or all */
    int nonly;
    const char *case_name;
    int prepare;                   /* 1: condense the knuckle and mesh the corner (else the sets name them) */
    const char *mesh_cache;        /* the generated corner in mesh_cache/corner-H (pl_corner_mesh_shared);
                                    * NULL: in out/corner */
    pl_tools tools;
} pl_open_opts;

/* Loads the configuration, selects the cases, makes the run directory and (prepare) condenses
 * the knuckle and meshes the corner; loads the corner study. r is freed by pl_close whatever
 * this returns. */
int pl_open(pl_run *r, const pl_open_opts *o, const sq_progress *prog, sq_error *err);
void pl_close(pl_run *r);
/* The --set assignments a process that runs cases of this run later needs to see it as this
 * one does (the condensed knuckle, the meshed corner): into sets[*n...], at most max in all;
 * the texts live in bufs[2][4300]. */
int pl_run_sets(const pl_run *r, const char **sets, int *n, int max, char bufs[2][4300], sq_error *err);
/* Case k of the run (0 .. ncases-1): its MBD (unless a bridge file gave it), bridge file, FE
 * corner, attribution, the case's outputs in out/cases/NAME/ and last its case.json (atomic);
 * c receives the result. */
int pl_case_run(pl_run *r, int k, pl_case *c, const sq_progress *prog, sq_error *err);
/* The index of the sweep's basis case among the selected cases (-1: not selected, or none). With
 * pipeline.reuse it runs first: it writes out/basis.bin, every other case starts from it (a case
 * whose run directory has no basis.bin solves from scratch). */
int pl_basis_index(const pl_run *r);
/* The real modes' method of a case (fe_cea_run.modes_method) in words. */
const char *pl_case_method(int method);

/* ---- outputs -------------------------------------------------------------------------------- */
/* The outputs of one CEA run into dir (cea.json with the json text given, tables, pressure
 * maps, root locus, VTU, stability map), shared by squeal cea and the pipeline. */
int pl_cea_outputs(const char *dir, const fe_cea_study *s, const fe_cea_run *r, const char *json, sq_error *err);
/* The 3-D viewer (pipeline/viewer.c): a CEA run's viewer_data.js in dir (its skin, contact
 * pressure and unstable modes' shapes; nothing without output.viewer); the page's scripts in
 * dir/viewer/ (three.js and its orbit controls copied from three_dir, NULL: PL_THREE_JS_DIR; the
 * viewer's own script); the viewer's HTML section for n cases (their data files srcs, relative
 * to the page; assets the scripts' directory, relative too) and its style rules; a page of its own
 * (dir/viewer.html, one run: dir's viewer_data.js). */
#define PL_THREE_JS_DIR "/usr/share/javascript/three"
int pl_viewer_data(const char *dir, const fe_cea_study *s, const fe_cea_run *r, sq_error *err);
int pl_viewer_assets(const char *dir, const char *three_dir, sq_error *err);
void pl_viewer_section(sq_buf *h, const char *const *names, const char *const *srcs, int n, const char *assets);
const char *pl_viewer_css(void);
int pl_viewer_page(const char *dir, const char *title, sq_error *err);
/* The squeal.cea/1 JSON of a run (an object). */
void pl_cea_json(const fe_cea_study *s, const fe_cea_run *r, sq_json *j);
/* The pads' filled pressure maps (PNG at path), or with ref_p (the reference's pressures per
 * pair, its name and its Sq per pad) the maps of the change from it. */
int pl_pad_maps(const char *path, const fe_cea_study *s, const fe_cea_run *r, const double *ref_p,
                const char *ref_name, const double *ref_sq, sq_error *err);

/* ---- complex mode shapes across runs ------------------------------------------------------- */
/* A run's complex modes at its tracking points (modes_shapes.bin, "squeal.shapes/1"). */
typedef struct pl_shapes {
    int n;                          /* points */
    long *label;                    /* [n] node labels */
    double *x;                      /* [3n] positions, m */
    double *w;                      /* [3n] weights (the mass matrix's diagonal) */
    int nmu;
    double mu[PL_MAX_MU];
    int nmodes[PL_MAX_MU];
    int *id[PL_MAX_MU];             /* [nmodes] identities along the mu list */
    double *freq[PL_MAX_MU], *real[PL_MAX_MU];
    float complex *shape[PL_MAX_MU]; /* [nmodes * 3n] */
} pl_shapes;

int pl_shapes_write(const char *path, const fe_cea_study *s, const fe_cea_run *r, sq_error *err);
int pl_shapes_read(const char *path, pl_shapes *sh, sq_error *err);
void pl_shapes_free(pl_shapes *sh);
/* mac[j * nb + k]: the weighted MAC of mode j of a at mu step ia and mode k of b at ib (the same
 * points, else SQ_ERR_INPUT). */
int pl_shapes_mac(const pl_shapes *a, int ia, const pl_shapes *b, int ib, double *mac, sq_error *err);

/* A measured operating deflection shape (pipeline/ods.c has the CSV format): each row one
 * measured direction at a point, matched to the nearest tracking point of a run. */
typedef struct pl_ods_row {
    char point[32];
    double x[3];                    /* m, the mesh frame */
    int dir, sign;                  /* as measured: 0 x, 1 y, 2 z of the measurement frame; +1 or -1 */
    double u[3];                    /* that direction in the mesh frame (the sign in), unit */
    double complex value;
    int at;                         /* the tracking point (index into pl_shapes) */
    double distance;                /* from it, m */
} pl_ods_row;

typedef struct pl_ods {
    int n;
    pl_ods_row *row;
} pl_ods;

/* The measurement frame in the mesh's: x_mesh = R x + t (R row-major). */
typedef struct pl_frame {
    double R[9], t[3];
} pl_frame;
/* R = Rz(c) Ry(b) Rx(a) of the rotations a, b, c (deg) about the mesh's x, y, z axes in that order;
 * t the measurement frame's origin in the mesh frame, m. */
void pl_frame_set(pl_frame *f, const double rot_deg[3], const double origin_m[3]);
/* fr NULL: the points and directions are in the mesh frame. */
int pl_ods_read(const char *path, const pl_shapes *sh, const pl_frame *fr, pl_ods *o, sq_error *err);
void pl_ods_free(pl_ods *o);
/* mac[k]: the MAC of the ODS with mode k of sh at mu step i, over the measured directions. */
int pl_ods_mac(const pl_ods *o, const pl_shapes *sh, int i, double *mac, sq_error *err);

/* squeal mac: the MAC matrices between the complex modes of two finished runs (case directories,
 * or their modes_shapes.bin) at each mu they share, into dir: mac_muMU.csv, mac_muMU.png and
 * mac.json (each mode of the first's best match in the second). min_diag: the smallest MAC of a
 * mode with itself when a and b are the same run (NaN otherwise). b a .csv file: a measured ODS
 * (pl_ods_read; its points and directions in the frame fr, NULL: the mesh's), against every mode
 * of a at each mu: mac_ods.csv, ods_points.csv, mac.json. */
int pl_mac(const char *a, const char *b, const char *dir, const pl_frame *fr, double *min_diag, sq_error *err);

/* report.html, report_cases.csv, report_unstable.csv, report.json and the plots in dir from the
 * case.json of the named cases. */
int pl_report(const char *dir, const char *config, const char *const *names, int n, const pl_config *pc,
              sq_error *err);
/* Two finished cases side by side, from their case directories (case.json, pad_pressure.png)
 * alone, labelled label_a and label_b: out/compare.html (the pressure maps copied beside it as
 * compare_a/b_pad_pressure.png, so the page stands alone) and out/compare.csv (quantity, unit,
 * a, b, b - a). Nothing is computed. */
int pl_compare(const char *case_a, const char *case_b, const char *label_a, const char *label_b, const char *out,
               sq_error *err);

/* ---- parameter studies (squeal study) ------------------------------------------------------ */
/* A study varies config keys (any a --set takes: the vehicle's, pipeline.*, corner.*): the full
 * grid of their listed values, or a Latin hypercube of --sample points (a range LO..HI in N
 * strata, each once at a random place in it; a listed key's values each about N/L times, in a
 * random order; reproducible from the seed). Point p is a run of the pipeline with the point's
 * values as --set assignments, in DIR/points/pNNN (pl_study_point_name). */
#define PL_STUDY_FORMAT "squeal.study/1"
#define PL_STUDY_MAX_KEYS 8
#define PL_STUDY_MAX_POINTS 10000
#define PL_STUDY_SET_LEN 512

typedef struct pl_study_key {
    char key[128];
    int nv;                         /* listed values */
    char **v;
    int range;                      /* LO..HI (sampled) */
    double lo, hi;
    int numeric;                    /* every listed value a number (plots against the value; else by level) */
} pl_study_key;

typedef struct pl_study {
    int nkeys;
    pl_study_key key[PL_STUDY_MAX_KEYS];
    int sample;                     /* 0: the full grid, the first key slowest */
    unsigned long seed;
    int npoints;
    char **val;                     /* [npoints * nkeys]: the points' values as --set takes them */
} pl_study;

/* The points of vary[] ("KEY=V1,V2,..." -- commas inside brackets, braces or quotes belong to the
 * value -- or "KEY=LO..HI" with a sample); s is freed by pl_study_free whatever this returns. */
int pl_study_make(pl_study *s, const char *const *vary, int nvary, int sample, unsigned long seed, sq_error *err);
void pl_study_free(pl_study *s);
const char *pl_study_value(const pl_study *s, int p, int k);
int pl_study_point_name(int p, char *name, size_t n);
/* Point p's assignments "KEY=VALUE" into sets[0 .. nkeys-1] (texts in buf). */
int pl_study_point_sets(const pl_study *s, int p, char (*buf)[PL_STUDY_SET_LEN], const char **sets, sq_error *err);
/* Every point's value against its config's schema (the vehicle's, pipeline.*, the corner study's;
 * sets: the study's fixed --set list), before any point runs; a key both varied and set is an
 * error. */
int pl_study_check(const pl_study *s, const char *config, const char *const *sets, int nsets, sq_error *err);
/* dir/study_points.csv (point, each key's value); with resume, an existing list must be the same
 * (else SQ_ERR_INPUT: another study). */
int pl_study_begin(const pl_study *s, const char *dir, int resume, sq_error *err);
/* dir/study.csv (a row per point, case and pad: the values, Sq, mean pressure, contact ratio,
 * normal force, unstable (mode, mu) pairs, the strongest growth, its frequency and mu, the case's
 * warnings), dir/study.json (squeal.study/1) and a plot per varied key (pl_study_plot_name), from
 * the points' case files (the named cases of each). */
/* "study_KEY.png" of varied key k (characters other than letters, digits, '.', '_', '-' as '_'). */
void pl_study_plot_name(const pl_study *s, int k, char *name, size_t n);
int pl_study_table(const pl_study *s, const char *dir, const char *config, const char *const *names, int ncases,
                   sq_error *err);

#endif
