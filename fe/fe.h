/* fe.h: the finite-element engine -- Abaqus-style .inp input, solid and spring elements, sparse
 * assembly with constraints eliminated, CHOLMOD statics, ARPACK shift-invert modes, static
 * condensation and VTU output. */
#ifndef FE_H
#define FE_H

#include "../core/sq.h"
#include "../bridge/condensed.h" /* the format fe_condense writes */

#include <stdint.h>

typedef int64_t fe_int; /* node, element, DOF and nonzero indices (CHOLMOD "l" interface) */

typedef enum {
    FE_C3D4, FE_C3D10, FE_C3D8, FE_C3D8I, FE_C3D20, FE_C3D20R,
    FE_SPRINGA,   /* axial spring between two nodes (*SPRING, stiffness k) */
    FE_SPRING2,   /* spring between DOF i of node 1 and DOF j of node 2 */
    FE_CONN3D2,   /* two-node connector with a 6x6 stiffness (*CONNECTOR ELASTICITY) */
    FE_MASS,      /* point mass (*MASS) */
    FE_SKIN,      /* Gmsh's line/surface elements: node grouping only, no stiffness */
    FE_NTYPES
} fe_etype;

const char *fe_etype_name(fe_etype t);
int fe_etype_nodes(fe_etype t); /* nodes per element; FE_SKIN: varies (0) */

typedef struct fe_set {
    char name[80];        /* upper case (Abaqus names are case-insensitive) */
    fe_int n;
    fe_int *items;        /* [n] internal node or element indices, sorted, unique */
} fe_set;

typedef struct fe_face {
    fe_int elem;          /* internal element index */
    int face;             /* 0-based face number (S1 = 0) */
} fe_face;

typedef struct fe_surface {
    char name[80];
    int node_based;       /* TYPE=NODE: nodes only */
    fe_int n;
    fe_face *faces;       /* [n] element faces (element-based) */
    fe_int nn;
    fe_int *nodes;        /* [nn] the nodes of the surface, sorted, unique */
} fe_surface;

typedef struct fe_material {
    char name[80];
    int ortho;            /* 0 isotropic, 1 engineering constants / orthotropic */
    double E, nu;         /* isotropic, Pa */
    double D[36];         /* 6x6 elasticity in the material axes, Pa (Voigt xx yy zz xy yz zx,
                           * engineering shear strains) */
    double rho;           /* kg/m^3 */
    int has_rho;
    double eta;           /* structural loss factor (*DAMPING, STRUCTURAL=; the CEA's damping.*), - */
    int line;             /* where it was defined */
} fe_material;

typedef struct fe_orientation {
    char name[80];
    int cylindrical;      /* 0 rectangular, 1 cylindrical (1 radial, 2 tangential, 3 axial) */
    double a[3], b[3];    /* Abaqus definition points */
} fe_orientation;

typedef struct fe_section {
    char elset[80];
    int material;         /* index */
    int orientation;      /* index or -1 */
    int line;
} fe_section;

typedef struct fe_coupling {
    char name[80];        /* CONSTRAINT NAME */
    fe_int ref;           /* reference node (internal) */
    int distributing;     /* 0 kinematic, 1 distributing */
    int dof_mask;         /* bit d set: DOF d+1 constrained (kinematic); all six for distributing */
    fe_int n;
    fe_int *nodes;        /* [n] coupled nodes */
    int line;
} fe_coupling;

typedef struct fe_tie_proj fe_tie_proj; /* a tie's slave nodes on its master faces (fe_mesh_prepare_ties) */

typedef struct fe_tie {
    char name[80];
    int slave, master;    /* surface indices */
    double tol;           /* position tolerance, m (0: automatic) */
    int line;
    fe_tie_proj *proj;    /* NULL: projected by every DOF map build */
} fe_tie;

typedef struct fe_bc {
    fe_int node;          /* internal node */
    int dof;              /* 0..5 */
    double value;         /* m or rad */
} fe_bc;

typedef struct fe_elprop {  /* spring, connector and mass data per element set */
    char elset[80];
    fe_etype type;
    int dof1, dof2;       /* SPRING2: 0..5 */
    double k;             /* SPRINGA/SPRING2 stiffness N/m or N m/rad; MASS: kg */
    double K6[36];        /* CONN3D2: 6x6, N/m, N/rad, N m/rad */
    int line;
} fe_elprop;

/* The model as read. Node and element labels are the user's; everything else is internal,
 * 0-based. Coordinates are SI after fe_mesh_to_si. */
typedef struct fe_mesh {
    fe_int nn;
    fe_int *nlabel;       /* [nn] */
    double *x;            /* [3 nn] m */
    fe_int ne;
    fe_int *elabel;       /* [ne] */
    unsigned char *etype; /* [ne] fe_etype */
    fe_int *eptr;         /* [ne+1] offsets into conn */
    fe_int *conn;         /* [eptr[ne]] internal node indices */
    int *esec;            /* [ne] section (solids) or elprop (springs, masses) index, -1 none */
    int *eline;           /* [ne] input line of the element (messages) */
    int nnsets, nelsets, nsurf, nmat, nori, nsec, ncoup, ntie, nprop;
    fe_int nbc;
    fe_set *nsets, *elsets;
    fe_surface *surf;
    fe_material *mat;
    fe_orientation *ori;
    fe_section *sec;
    fe_coupling *coup;
    fe_tie *tie;
    fe_bc *bc;
    fe_elprop *prop;
    double *eta_elem;     /* [ne] a structural loss factor given to the element's set (damping.loss_factors'
                           * elset), NaN: its material's; NULL: none given */
    char path[1024];      /* the top input file */
    void *index;          /* label -> index maps (private) */
} fe_mesh;

typedef enum { FE_UNITS_SI = 0, FE_UNITS_MM_N_T_S = 1 } fe_units;

int fe_mesh_read_inp(const char *path, fe_mesh **mesh, sq_error *err);
/* The same from a deck's text in memory, named name (its messages' file; relative *INCLUDEs are
 * read beside it). */
int fe_mesh_read_inp_text(const char *name, const char *text, fe_mesh **mesh, sq_error *err);
void fe_mesh_free(fe_mesh **mesh);
/* Converts a mesh given in mm-N-t-s to SI (coordinates, moduli, density, springs, masses, BCs). */
void fe_mesh_to_si(fe_mesh *m, fe_units units);
fe_int fe_mesh_node(const fe_mesh *m, fe_int label);   /* internal index or -1 */
const fe_set *fe_mesh_nset(const fe_mesh *m, const char *name);
const fe_set *fe_mesh_elset(const fe_mesh *m, const char *name);
int fe_mesh_surface(const fe_mesh *m, const char *name); /* index or -1 */
const fe_coupling *fe_mesh_coupling(const fe_mesh *m, const char *name);
/* The share of a motion u (full DOFs, 6 per node) over the nodes with in_part[n] (NULL: all) that
 * is a rigid turn about the axis through point along the unit axis: theta^2 sum w |t|^2 / sum w |u|^2
 * with the fitted turn theta = sum w t.u / sum w |t|^2, t = axis x (x - point), w 3 weights per
 * node (a lumped mass: the mass matrix's diagonal). 1 for a rigid turn, 0 for no turn. */
double fe_spin_share(const fe_mesh *m, const double *w, const unsigned char *in_part, const double *u,
                     const double *point, const double *axis);
/* The same for a rigid shift along the unit direction dir: (sum w dir.u)^2 / sum w dir^2 / sum w |u|^2. */
double fe_shift_share(const fe_mesh *m, const double *w, const unsigned char *in_part, const double *u, const double *dir);
/* Element e's structural loss factor: its set's (eta_elem), else a solid's material's, else 0. */
double fe_element_eta(const fe_mesh *m, fe_int e);
/* Gives every element of the set the loss factor eta (over its material's): 0, -1 no such set,
 * or SQ_ERR_NOMEM. */
int fe_mesh_set_eta(fe_mesh *m, const char *elset, double eta, sq_error *err);

/* The outer surface of each solid section (fe/skin.c): a face no other element of its section
 * has, as triangles of its corner nodes (a quad in two) ordered counter-clockwise seen from
 * outside, sorted by section; parts that touch each keep a closed skin. For drawing. */
typedef struct fe_skin {
    fe_int nt;    /* triangles */
    fe_int *tri;  /* [3 nt] mesh node indices */
    int *part;    /* [nt] section index (m->sec[part].elset names it), ascending */
    fe_int nn;    /* nodes on the skin */
    fe_int *node; /* [nn] their mesh indices, ascending */
} fe_skin;
int fe_mesh_skin(const fe_mesh *m, fe_skin *sk, sq_error *err);
void fe_skin_free(fe_skin *sk);

/* ---------------------------------------------------------------------------------------------
 * Elements (fe/solid.c, fe/springs.c).
 * ------------------------------------------------------------------------------------------- */
/* Stiffness and consistent mass of a solid element (3 DOF per node, node-major), ke and me
 * [(3n)^2] row-major; D [36] in global axes; rho kg/m^3. me may be NULL. SQ_ERR_INPUT with the
 * element named when a Jacobian is not positive. */
int fe_solid_matrices(fe_etype t, const double *xe, const double *D, double rho, double *ke,
                      double *me, sq_error *err);
/* Isotropic elasticity (Voigt xx yy zz xy yz zx, engineering shear). */
void fe_elastic_isotropic(double E, double nu, double *D);
/* An elastic law from constants: type 0 isotropic (E, nu), 1 engineering constants (E1 E2 E3
 * nu12 nu13 nu23 G12 G13 G23), 2 orthotropic (D1111 D1122 D2222 D1133 D2233 D3333 D1212 D1313
 * D2323); n values. Returns 0, -1 and why[] (the count, a sign, singular, not positive
 * definite), or SQ_ERR_NOMEM. mt keeps its name and density. */
int fe_material_elastic(fe_material *mt, int type, const double *v, int n, char *why, size_t nwhy);
/* 6x6 elasticity of a material, rotated to global axes by the section orientation at point p. */
int fe_material_global_D(const fe_mesh *m, int section, const double *p, double *D, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Constraints and assembly (fe/dofs.c, fe/assemble.c). Constraints are eliminated exactly:
 * every full DOF u_i = sum_k T_ik q_k + g_i, with q the free DOFs, so K stays symmetric
 * positive definite for CHOLMOD and the eigenproblem stays K q = w^2 M q.
 * ------------------------------------------------------------------------------------------- */
typedef struct fe_dofmap {
    fe_int nfull;         /* 6 per node slot: 3 translations everywhere, rotations where used */
    fe_int nfree;
    fe_int *ptr;          /* [nfull+1] into col/coef: the free DOFs a full DOF depends on */
    fe_int *col;
    double *coef;
    double *g;            /* [nfull] prescribed part, m or rad */
    unsigned char *used;  /* [nfull] DOF carries stiffness or a constraint */
    unsigned char *kind;  /* [nfull] 0 unused, 1 free, 2 prescribed, 3 dependent (coupling/tie) */
    fe_int *free_of;      /* [nfull] free index of an independent full DOF, -1 otherwise */
    fe_int *pptr;         /* [nfull+1] into pdof/pcoef: the prescribed DOFs a dependent DOF */
    fe_int *pdof;         /*   depends on (coupling to a prescribed reference node), for reactions */
    double *pcoef;
    fe_int *full_of;      /* [nfree] full DOF of a free index */
} fe_dofmap;

typedef struct fe_bc_extra { /* boundary conditions added by the study config */
    const char *nset;     /* node set name, or NULL with node >= 0 */
    fe_int node_label;
    int first, last;      /* 1..6 */
    double value;         /* SI */
} fe_bc_extra;

/* Builds the DOF map: BCs of the .inp plus extra, couplings and ties. extra may be NULL. */
/* Projects every tie's slave nodes on its master surface once, so that later DOF map builds of
 * this mesh (a static step per load case and per attributed input) reuse it; call it when the
 * mesh's nodes, surfaces and ties are final (they must not change after). The map is the same
 * with or without it. */
int fe_mesh_prepare_ties(fe_mesh *m, sq_error *err);
int fe_dofmap_build(const fe_mesh *m, const fe_bc_extra *extra, int nextra, fe_dofmap **map,
                    sq_error *err);
void fe_dofmap_free(fe_dofmap **map);

/* Compressed sparse column, 0-based, 64-bit indices; symmetric matrices keep the upper
 * triangle (row <= col). */
typedef struct fe_csc {
    fe_int n, nnz;
    fe_int *p;            /* [n+1] */
    fe_int *i;            /* [nnz] */
    double *x;            /* [nnz] */
} fe_csc;

/* A copy of a (NULL: no memory). */
fe_csc *fe_csc_copy(const fe_csc *a);
/* A copy of a (the upper triangle of a symmetric matrix on map's free DOFs) whose pattern also
 * holds each of the nodes' 3x3 translation blocks (explicit zeros where a has none): room for a
 * node mass with off-diagonal terms, which a solid's consistent mass never has. NULL: no memory. */
fe_csc *fe_csc_with_node_blocks(const fe_csc *a, const fe_dofmap *map, const fe_int *nodes, int n);
/* The index in a->i / a->x of entry (row, col), or -1 when the pattern lacks it (the rows of a
 * column sorted). */
fe_int fe_csc_entry(const fe_csc *a, fe_int row, fe_int col);
void fe_csc_free(fe_csc **a);
/* y = A x for a symmetric upper-stored A. */
void fe_csc_symv(const fe_csc *a, const double *x, double *y);
/* Y = A X for nc columns (column-major, n rows each): the matrix streamed once per 64 columns,
 * where nc symv calls stream it nc times. */
int fe_csc_symm(const fe_csc *a, int nc, const double *X, double *Y, sq_error *err);

/* Reduced stiffness K and mass M on the free DOFs, and the load vector f = T^T (f_ext - K g).
 * M may be NULL (static run); a modal run needs every solid to have a density (else an error
 * naming the material). */
#define FE_MAX_GROUNDED 16 /* as many as a study has connections (FE_MAX_CONN) */
typedef struct fe_system {
    fe_csc *K, *M;
    double *f;            /* [nfree] */
    double mass_total;    /* kg, of the full model */
    fe_int grounded[FE_MAX_GROUNDED]; /* nodes K holds by springs to the ground (a coupled corner's */
    int ngrounded;                    /* connections): they count as held parts' supports */
} fe_system;

int fe_assemble(const fe_mesh *m, const fe_dofmap *map, int with_mass, const double *f_ext,
                fe_system *sys, const sq_progress *prog, sq_error *err);
/* K += scale x element e's stiffness (its properties as they are now), into entries K already
 * has (fe_assemble keeps a stiffness' zeros, so an element's whole block is there): the update
 * of an assembled K when one element changes (the hub unit's linearisation). SQ_ERR_ARG for an
 * entry outside K's pattern. */
int fe_assemble_element_add(fe_csc *K, const fe_mesh *m, const fe_dofmap *map, fe_int e, double scale, sq_error *err);
/* K += a dense n x n block (row-major) on DOFs first..first+n-1 (0-based: 0 ux .. 5 rz) of node
 * (an index), through the DOF map, into entries K already has (SQ_ERR_ARG, naming `what`, for
 * one outside): a spring from the node to the ground (the suspension's links on a connection). */
int fe_assemble_node_block_add(fe_csc *K, const fe_mesh *m, const fe_dofmap *map, fe_int node, int first, int n,
                               const double *kb, const char *what, sq_error *err);
/* Element sets' shares of nv complex vectors' quadratic forms: for the elements e with
 * part_of[e] = p (0..np-1; -1: none), kq[v * np + p] = sum u_e^H K_e u_e and mq likewise with M_e,
 * u = ur + i ui on the full DOFs (vector v at ur + v * nfull). */
int fe_part_quadratic(const fe_mesh *m, const fe_dofmap *map, const int *part_of, int np, int nv, const double *ur,
                      const double *ui, double *kq, double *mq, sq_error *err);
/* Bilinear forms (no conjugate) of vector pairs per element set: for pair r, y = vec[py[r]] and
 * x = vec[px[r]] (complex, full DOFs), kb[r * np + p] = sum y_e^T K_e x_e and mb likewise with M_e
 * over the elements with part_of[e] = p; kind[r] 0 forms K only, 1 M only, 2 both (each x goes
 * through an element's matrices once, whatever the number of pairs it is in). */
int fe_part_bilinear(const fe_mesh *m, const int *part_of, int np, int nvec, const double complex *const *vec,
                     int npair, const int *px, const int *py, const int *kind, double complex *kb, double complex *mb,
                     sq_error *err);
/* y += K_p u over the elements with part_of[e] = part (full DOFs). */
int fe_part_apply(const fe_mesh *m, const int *part_of, int part, const double *u, double *y, sq_error *err);
void fe_system_free(fe_system *sys);
/* The reduced load of fe_assemble alone, T^T (f_ext - K g) into f [nfree], visiting only the
 * elements on a DOF with a prescribed value (K assembled once serves other loads and values). */
int fe_reduced_load(const fe_mesh *m, const fe_dofmap *map, const double *f_ext, double *f, sq_error *err);
/* K_eta = sum over the elements of eta K_e on the free DOFs (eta fe_element_eta: the element
 * set's loss factor, else a solid's material's), the structural damping's stiffness; *Keta NULL
 * when no element has eta > 0. */
int fe_assemble_loss(const fe_mesh *m, const fe_dofmap *map, fe_csc **Keta, sq_error *err);
/* Full-DOF internal force K_full u_full (element by element), for reactions. */
int fe_internal_force(const fe_mesh *m, const fe_dofmap *map, const double *u_full, double *r,
                      sq_error *err);
/* u_full = T q + g. */
void fe_expand(const fe_dofmap *map, const double *q, double *u_full);
/* r += T^T f: a load on the full DOFs onto the free ones (r [nfree]). */
void fe_restrict_add(const fe_dofmap *map, const double *f, double *r);

/* ---------------------------------------------------------------------------------------------
 * Hub bearing stiffness (fe/bearing.c): a preloaded double-row angular-contact ball bearing, rows
 * back to back, from Hertz's point contact at each ball. */
typedef struct fe_bearing {
    int balls_per_row;
    double ball_diameter, pitch_diameter, row_spacing; /* m; row spacing: the rows' ball centres */
    double contact_angle;                              /* rad */
    double preload;                                    /* axial preload of the pair, N */
    double conformity_inner, conformity_outer;         /* groove radius / ball diameter */
    double modulus, poisson;                           /* of the balls and races (steel) */
} fe_bearing;

typedef struct fe_bearing_result {
    double ball_load;        /* N, each ball at the preload */
    double delta[2];         /* the inner and outer contacts' approach, m */
    double kappa[2];         /* their contact ellipses' aspect a/b */
    double ball_stiffness;   /* dQ/d(delta_i + delta_o), N/m */
    double radial, axial;    /* N/m */
    double tilting;          /* N m/rad */
} fe_bearing_result;

/* Approach delta (m) of two bodies pressed by Q (N) at a point with curvature sum S (1/m) and
 * curvature difference F (Hertz; eta = sum of (1 - nu^2)/E, 1/Pa); kappa the ellipse's aspect. */
int fe_hertz_point(double Q, double S, double F, double eta, double *delta, double *kappa);
int fe_bearing_stiffness(const fe_bearing *b, fe_bearing_result *r, sq_error *err);
/* The pair of rows, ball by ball (bearing frame: axis z, rows at z = +-s): the balls' reaction
 * F, M on the inner ring displaced by t and the small rotation w, each ball Q = (delta/c)^(3/2)
 * from the preload state, lifting off at delta <= 0 (rigid rings, the contact angle fixed);
 * K (6 x 6 row-major, or NULL) its tangent -d(F, M)/d(t, w). Returns the loaded balls. */
int fe_bearing_reaction(const fe_bearing *b, const fe_bearing_result *r, const double t[3], const double w[3],
                        double F[3], double M[3], double *K, double *qmax);
typedef struct fe_bearing_op {
    double t[3], w[3];       /* the inner ring's displacement (m) and tilt (rad), bearing frame */
    double K[36];            /* tangent there (translations N/m, tilts N m/rad) */
    double qmax;             /* the largest ball load, N */
    int loaded, iterations;  /* balls that carry load; Newton steps */
} fe_bearing_op;
/* The inner ring in equilibrium with the load FL, ML (N, N m about the bearing centre, bearing
 * frame) it takes from the hub: SQ_ERR_NUMERIC when no equilibrium is found. */
int fe_bearing_operating(const fe_bearing *b, const fe_bearing_result *r, const double FL[3], const double ML[3],
                         fe_bearing_op *op, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Sparse Cholesky (fe/cholmod.c, the one file that includes CHOLMOD).
 * ------------------------------------------------------------------------------------------- */
typedef struct fe_chol fe_chol;
/* Factorises A - sigma B (both symmetric upper CSC, B may be NULL). SQ_ERR_NUMERIC when it is
 * not positive definite, with the free DOF where it broke down in *failed (may be NULL). */
int fe_chol_factor(const fe_csc *A, const fe_csc *B, double sigma, fe_chol **F, fe_int *failed,
                   sq_error *err);
/* Factorises A (no shift) with the analysis (fill-reducing ordering, supernodes) kept in *plan:
 * a plan of another pattern, or none, is replaced by A's own analysis, so the matrices of one
 * pattern (a contact iteration's, whatever closes) are ordered once. plan NULL: fe_chol_factor.
 * The plan is an fe_chol without numbers (fe_chol_free; never solved with). */
int fe_chol_factor_planned(fe_chol **plan, const fe_csc *A, fe_chol **F, fe_int *failed, sq_error *err);
/* X = A^-1 B for nrhs columns (column-major n x nrhs), in place. */
int fe_chol_solve(fe_chol *F, double *x, int nrhs, sq_error *err);
void fe_chol_free(fe_chol **F);
/* Sylvester's inertia: the number of eigenvalues of A x = lambda B x below sigma, as the negative
 * pivots of the LDL' of A - sigma B (CHOLMOD simplicial, no pivoting), into *nneg. */
int fe_chol_inertia(const fe_csc *A, const fe_csc *B, double sigma, fe_int *nneg, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Statics, modes, condensation.
 * ------------------------------------------------------------------------------------------- */
typedef struct fe_static_result {
    double *u;            /* [nfull] displacements, m / rad */
    double *reaction;     /* [nfull] K u - f_ext at constrained DOFs, 0 elsewhere, N / N m */
} fe_static_result;

int fe_static_solve(const fe_mesh *m, const fe_dofmap *map, const double *f_ext,
                    fe_static_result *res, const sq_progress *prog, sq_error *err);
void fe_static_result_free(fe_static_result *r);

#define FE_MODES_DENSE_MAX 4000 /* DOFs: a full spectrum asked of a model this small is dense */
typedef struct fe_modes_opts {
    int count;            /* number of modes wanted (upper bound) */
    double f_min_hz, f_max_hz; /* keep modes in [f_min, f_max]; f_max <= 0: no limit */
    double shift_hz;      /* sigma = -(2 pi shift)^2 when < 0 given as negative Hz; 0: automatic */
    double tol;           /* ARPACK tolerance (0: machine precision) */
    int max_restarts;     /* ARPACK's implicit restarts at most (0: 1000) */
    double max_memory_gb; /* the Lanczos arrays' budget (0: half of this machine's memory) */
    int count_check;      /* prove the band complete by a Sturm count (fe_chol_inertia) */
    int method;           /* FE_MODES_METHOD_BLOCK (block Lanczos, fe/modes_block.c) or _ARPACK */
    int block;            /* block Lanczos: columns solved together (0: a twelfth of the modes, 4..FE_MODES_BLOCK) */
} fe_modes_opts;
enum { FE_MODES_METHOD_BLOCK = 0, FE_MODES_METHOD_ARPACK = 1 };
#define FE_MODES_BLOCK 16      /* block Lanczos: the largest automatic block */
#define FE_MODES_BLOCK_SPREAD 1e4 /* block Lanczos: ARPACK instead where the first Ritz values of OP spread wider */
#define FE_MODES_BLOCK_TOL 1e-12 /* block Lanczos: a Ritz pair converged at |OP x - theta x|_M <= tol theta */

void fe_modes_opts_defaults(fe_modes_opts *o);

typedef struct fe_modes {
    int n;                /* modes found */
    fe_int nfree;
    double *freq_hz;      /* [n] */
    double *omega2;       /* [n] (rad/s)^2 */
    double *phi;          /* [n * nfree] mass-normalised shapes on the free DOFs, column-major */
    double *residual;     /* [n] ||K phi - w^2 M phi|| / ||K phi|| */
    int requested, converged; /* modes asked, modes converged (fewer: SQ_WARN_NOT_CONVERGED, unless the block
                               * solver stopped at a complete band, f_max_hz) */
    /* the Sturm count (count_check): eigenvalues below count_hz by the inertia of K - w^2 M, and
     * the solver's modes below it; count_hz 0: not counted */
    double count_hz;
    long count_inertia, count_found;
    int ritz_steps;       /* fe_modes_ritz: the subspace-iteration steps taken (0: Lanczos) */
    int restarts;         /* block Lanczos: the thick restarts taken */
    int fallback;         /* block Lanczos stalled, ARPACK solved instead (fe_modes_solve) */
    int nguard;           /* vectors above the band kept after the n modes (phi, omega2, freq_hz
                           * [n .. n + nguard)): a nearby model's subspace iteration starts from them too */
} fe_modes;

int fe_modes_solve(const fe_system *sys, const fe_modes_opts *o, fe_modes *out,
                   const sq_progress *prog, sq_error *err);
/* The same, handing the factor of K - sigma M it solved with to *factor (and sigma, below every
 * mode, to *sigma) for the caller to reuse and free; *factor NULL where it took none (a small
 * model's dense path, or an error). */
int fe_modes_solve_keep(const fe_system *sys, const fe_modes_opts *o, fe_modes *out, struct fe_chol **factor,
                        double *sigma, const sq_progress *prog, sq_error *err);
void fe_modes_free(fe_modes *md);
/* The modes of sys from an earlier solution prev of a nearby model on the same DOFs (fe/modes_ritz.c:
 * subspace iteration from prev's modes and its guards above the band, Rayleigh-Ritz on
 * [X, (K - sigma M)^-1 M X], at most 8 steps): *accepted 1 when every mode's residual is at most
 * tol and, with o->count_check, the Sturm count at the band's top equals the modes found (out then
 * stands for fe_modes_solve's, with its own guards); 0 otherwise (out holds the Ritz pairs for the
 * record; solve afresh). The factor of K - sigma M as fe_modes_solve_keep. */
int fe_modes_ritz(const fe_system *sys, const fe_modes_opts *o, const fe_modes *prev, double tol, fe_modes *out,
                  int *accepted, struct fe_chol **factor, double *sigma, const sq_progress *prog, sq_error *err);

/* Static (Guyan) condensation of the stiffness onto the 6 DOFs of each reference node:
 * K_c = K_rr - K_ri K_ii^-1 K_ir (6 nr x 6 nr, row-major). The reference nodes are those of
 * the named kinematic couplings (so they carry rotations). */
int fe_condense(const fe_mesh *m, const char *const *couplings, int ncoup,
                const fe_bc_extra *extra, int nextra, br_condensed *out, double *krr_diag,
                const sq_progress *prog, sq_error *err);

/* VTU (ParaView) of the mesh's solid elements with point fields (3 components per node). */
typedef struct fe_vtu_field {
    const char *name;
    const double *u_full; /* [nfull] from fe_expand; translations taken per node (a vector) */
    const double *scalar; /* or [nn] one value per node, written to full precision (u_full NULL) */
} fe_vtu_field;

int fe_vtu_write(const char *path, const fe_mesh *m, const fe_dofmap *map,
                 const fe_vtu_field *fields, int nfields, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Friction linearisation and complex eigenvalue analysis (fe/cea.c).
 * ------------------------------------------------------------------------------------------- */
#define FE_MAX_MASTER 8

/* A closed contact point, linearised: gap g = n . (u_s - sum_j w_j u_j) (n: the master's outward
 * normal, towards the slave); normal force on the slave -kn g n; friction on the slave along the
 * master's sliding direction t (relative to the slave): -mu kn g t. Hence
 *   K_n = kn a_n b^T (symmetric),  K_f = mu kn a_t b^T (unsymmetric),
 * with b = [n; -w_j n] the gap gradient and a_t = [t; -w_j t]. */
typedef struct fe_contact_pair {
    fe_int slave;                   /* internal node */
    int nm;                         /* master nodes */
    fe_int master[FE_MAX_MASTER];
    double w[FE_MAX_MASTER];        /* master shape weights at the slave's projection */
    double n[3], t[3];              /* unit normal and sliding direction */
    double kn;                      /* normal contact stiffness, N/m */
    double kt;                      /* stiffness across the sliding direction (n x t), N/m; in the
                                     * final system only, not while the static state is solved (0:
                                     * free sliding; CalculiX's slipping point keeps mu_pert/mu x its
                                     * stick slope there) */
    double ks;                      /* stiffness along t, N/m (a sticking joint's tangential
                                     * stiffness; 0 for the sliding pad faces) */
    double N0;                      /* normal force at the operating point, N (friction damping) */
    double dmu_dv;                  /* friction slope at the sliding speed, s/m: C_f = dmu/dv N0 a_t a_t^T */
} fe_contact_pair;

/* Adds the contact normal stiffness K_n of the pairs to K (through the DOF map): K <- K + K_n,
 * with kt > 0 the stiffness kt b b^T across the sliding direction (b = n x t) and with ks > 0
 * ks t t^T along it, on the same relative motion. */
int fe_contact_add_normal(fe_csc **K, const fe_dofmap *map, const fe_contact_pair *p, int np,
                          sq_error *err);
/* K's pattern widened by every pair's DOF block (explicit zeros; values unchanged): a matrix that
 * fe_contact_add_normal then fills with any subset of the pairs keeps this pattern. */
int fe_contact_add_pattern(fe_csc **K, const fe_dofmap *map, const fe_contact_pair *p, int np, sq_error *err);
/* K = P + the pairs' stiffness (fe_contact_add_normal's), K of P's pattern (P from
 * fe_contact_add_pattern with these pairs among its own; K a copy of it, reused: no allocation). */
int fe_contact_fill(fe_csc *K, const fe_csc *P, const fe_dofmap *map, const fe_contact_pair *p, int np, sq_error *err);

typedef struct fe_cea_opts {
    double rayleigh_alpha;          /* C = alpha M + beta K (modal: alpha + beta w^2), 1/s */
    double rayleigh_beta;           /* s */
    double modal_zeta;              /* added modal damping ratio 2 zeta w, - */
    const double *gyro;             /* modal gyroscopic matrix per unit spin (fe_gyro_modal), or NULL */
    double omega;                   /* disc spin rate for gyro, rad/s */
    const double *cstruct;          /* modal structural damping H: the stiffness W^2 + k_f + i H (fe_cea_structural_modal,
                                     * m x m), or NULL */
    const double *cvisc;            /* modal viscous damping Phi^T C Phi of dashpots (fe_cea_connector_damping_modal,
                                     * m x m, added to the modal damping), or NULL */
} fe_cea_opts;

/* Adds to c (m x m, row-major) the modal damping of a dashpot on connector element e: D (6x6,
 * global axes, N s/m, N m s/rad) on the relative velocity of its second node against its first,
 * c_ij += (d phi_i)^T D (d phi_j). */
int fe_cea_connector_damping_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, fe_int e,
                                   const double *D, double *c, sq_error *err);

/* The materials' structural damping on the real basis md: *h = Phi^T K_eta Phi (m x m,
 * symmetric, allocated), K_eta = sum eta_e K_e over the solids, the complex stiffness i K_eta the
 * CEA adds (fe/cea.c); *h NULL when no material has a loss factor. keta (NULL: not wanted)
 * receives K_eta on the free DOFs. */
int fe_cea_structural_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, double **h, fe_csc **keta,
                            sq_error *err);
/* Modal gyroscopic matrix g = Phi^T G Phi (m x m, row-major, skew) per unit spin rate of the
 * elements in es (NULL: all) about the unit axis: G = 2 int rho N^T [axis x] N dV. The CEA adds
 * omega g to the modal damping (M u'' + (C + omega G) u' + K u = 0; the centrifugal stiffening,
 * O(omega^2), is left out, as usual at braking speeds). */
int fe_gyro_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, const fe_set *es,
                  const double axis[3], double *g, sq_error *err);

typedef struct fe_cea_mode {
    double freq_hz;                 /* Im(lambda) / 2 pi */
    double real_per_s;              /* Re(lambda), > 0 growing */
    double damping_ratio;           /* zeta = -Re(lambda) / |lambda| */
    int unstable;                   /* Re(lambda) > 1e-9 |lambda| */
    int index;                      /* its column in the state-space eigenvectors */
    /* its identity along the mu list (fe/track.c; fe_cea_study_run): 0 for the negative-frequency
     * conjugates and real (overdamped) roots; coalesced: the identity of a mode it has merged
     * with (the same frequency to 1e-6, real parts split), else 0 */
    int id, coalesced;
    double mac_prev;                /* MAC with the mode of this identity at the previous mu (0: new) */
    /* the real mode with the largest share |q_j|^2 / |q|^2 of its modal coordinates (fe/cea_ident.c;
     * -1: not computed) and that share */
    int real_mode;
    double real_share;
} fe_cea_mode;

/* MAC of two complex shapes (seed 001 eq. 8), |a^H W b|^2 / ((a^H W a)(b^H W b)) with W the
 * weights w (n, or NULL: the identity); 0 when a shape is zero. */
double fe_mac(const double complex *a, const double complex *b, size_t n, const double *w);
/* The same weighted by a symmetric matrix (the mass matrix: M-orthogonal shapes give 0). */
int fe_mac_m(const fe_csc *M, const double complex *a, const double complex *b, double *mac, sq_error *err);
/* One tracking step: the modes b (frequencies fb) take the identities ida of the modes a (fa)
 * they match, by MAC (mac[a * nb + b]) >= mac_min in order of decreasing MAC (ties: the smaller
 * relative frequency change); a mode b left over gets *next_id (then incremented). macb: the
 * MAC with its predecessor (0 for a new identity). */
int fe_track_step(const double *mac, int na, int nb, const double *fa, const double *fb, const int *ida,
                  double mac_min, int *idb, double *macb, int *next_id, sq_error *err);
#define FE_TRACK_MAC_MIN 0.5 /* a mode keeps its identity from one mu to the next at MAC >= this */

/* Complex modes at friction mu on the real-mode basis md (of K + K_n, M): the modal friction
 * stiffness k_f = Phi^T K_f Phi and damping, then the 2m x 2m state-space eigenproblem
 *   [[0, I], [-(W^2 + k_f), -c]]; out[] receives up to 2m modes sorted by frequency. */
int fe_cea_solve(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np,
                 double mu, const fe_cea_opts *o, fe_cea_mode *out, int *nout, sq_error *err);
/* The modal friction stiffness of the pairs p alone, k_f = mu sum kn (a_t . phi_i)(b . phi_j), into
 * kf (m x m, row-major, overwritten): the friction force on the modes is -k_f q. */
int fe_cea_friction_modal(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu,
                          double *kf, sq_error *err);
/* Its forms on nx modal vectors x (m each, contiguous) without k_f itself: xkx[v] = x^H k_f x and
 * xsx[v] = x^H (k_f + k_f^T)/2 x (real), O(np m) a vector instead of the matrix' O(np m^2). */
int fe_cea_friction_forms(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu, int nx,
                          const double complex *x, double complex *xkx, double *xsx, sq_error *err);
/* The same, also returning the complex modal coordinates q (m per mode, the first half of each
 * state-space eigenvector, indexed by fe_cea_mode.index): q[(size_t)index * m + i]. */
int fe_cea_solve_vectors(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p,
                         int np, double mu, const fe_cea_opts *o, fe_cea_mode *out, int *nout,
                         double complex *q, sq_error *err);
/* The same with the left eigenvectors of the reduced quadratic problem: ql like q, the y with
 * y^T (lambda^2 I + lambda C + K) = 0, and den[index] = y^T (2 lambda I + C) q, the denominator of
 * the first-order change d lambda = -y^T (lambda^2 dM + lambda dC + dK) q / den (fe/cea_sens.c). */
int fe_cea_solve_lr(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu,
                    const fe_cea_opts *o, fe_cea_mode *out, int *nout, double complex *q, double complex *ql,
                    double complex *den, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Contact: node-to-surface, small sliding, penalty, active set (fe/contact.c).
 * ------------------------------------------------------------------------------------------- */
/* The normal law of an interface: pressure p (Pa) against closure d = -gap (m) through the points
 * (d_i, p_i), d_0 = p_0 = 0, both increasing, by monotone cubic Hermite interpolation (Fritsch-
 * Carlson slopes: p(d) is C1 and increasing, so every closed point has a positive tangent); past
 * the last point the last slope continues. n = 0: no law (the linear penalty kn of each pair). */
#define FE_LAW_MAX 32
typedef struct fe_contact_law {
    int n;
    double d[FE_LAW_MAX];    /* closure, m */
    double p[FE_LAW_MAX];    /* pressure, Pa */
    double s[FE_LAW_MAX];    /* dp/dd at the points, Pa/m (fe_contact_law_init) */
} fe_contact_law;

/* The interface law of a lining whose compressibility was measured (ISO 6310 / SAE J2468:
 * through-thickness strain eps_i of the lining at pressures p_i, Pa) when the FE lining of
 * thickness h (m) already carries p / E_c (E_c its through-thickness modulus in the test's
 * state, Pa): the interface takes the rest, d_i = h (eps_i - p_i / E_c), so a uniformly pressed
 * lining block compresses by h eps(p). p_0 = 0 is prepended when the data start above 0. Errors
 * (SQ_ERR_INPUT naming the point) when the points do not increase or the curve is anywhere stiffer
 * than E_c (the interface would need a negative compliance). */
int fe_contact_law_from_strain(const double *p, const double *eps, int n, double h, double E_c,
                               fe_contact_law *law, sq_error *err);
/* Slopes for a law whose d[], p[] are set (called by fe_contact_law_from_strain). */
int fe_contact_law_init(fe_contact_law *law, sq_error *err);
/* p(d) and its tangent dp/dd (Pa/m) at closure d (m); 0 and the first slope for d <= 0. */
double fe_contact_law_eval(const fe_contact_law *law, double d, double *dp_dd);

typedef struct fe_contact_set {
    int np;
    fe_contact_pair *pairs;  /* [np] one per slave node that projects on the master surface */
    double *g0;              /* [np] initial gap along n, m (< 0: overclosed) */
    double *area;            /* [np] tributary area of the slave node, m^2 */
    double area_surface;     /* the whole slave surface's area, m^2 (paired or not) */
    double mu;               /* sliding friction of the static step (0: frictionless): every closed
                              * point carries mu N t, the disc dragging the pad along t */
    const fe_contact_law *law; /* normal law (NULL or n = 0: the linear penalty kn) */
    /* a joint (piston on backplate, fingers on backplate): Coulomb friction of free direction,
     * stick stiffness kstick (Pa/m x tributary area per pair) while |T| <= joint_mu N, else
     * slipping with |T| = joint_mu N; joint_mu = 0 with kstick = 0: frictionless */
    int joint;
    double joint_mu;
    double kstick;           /* Pa/m */
} fe_contact_set;

/* Pairs every node of the slave surface with its closest master face within `search` (m);
 * kn = penalty (Pa/m) x tributary area; t = the master's sliding direction, the rotation
 * direction axis_dir x (x - axis_point) of a rotating master (NULL axis: t = 0). */
int fe_contact_build(const fe_mesh *m, int slave_surf, int master_surf, double penalty,
                     double search, const double *axis_point, const double *axis_dir,
                     fe_contact_set *cs, sq_error *err);
void fe_contact_set_free(fe_contact_set *cs);
/* Appends src's pairs to dst (several pads in one set). */
int fe_contact_append(fe_contact_set *dst, const fe_contact_set *src, sq_error *err);

/* Adds the nodal forces of a uniform pressure p (Pa, > 0 pushes into the faces) on a surface. */
int fe_surface_pressure(const fe_mesh *m, int surf, double p, double *f_full, sq_error *err);

typedef struct fe_contact_result {
    double *u;               /* [nfull] displacements */
    double *force;           /* [np] normal force, N (>= 0) */
    double *pressure;        /* [np] Pa */
    unsigned char *active;   /* [np] */
    double *kn;              /* [np] tangent normal stiffness at the solution, N/m (the law's slope
                              * x area; the penalty kn for a linear interface; 0 where open) */
    double (*traction)[3];   /* [np] joint pairs: the tangential force on the slave, N; else 0 */
    unsigned char *stick;    /* [np] joint pairs: 1 sticking, 0 slipping or open */
    int np;                  /* pairs of all sets, set by set */
    int nactive, iterations, factorisations;
    fe_system sys;           /* K + K_n (+ the joints' tangential stiffness) of the final state,
                              * M if requested */
} fe_contact_result;

/* Linear elastic bodies in penalty contact: solve, update the active set (gap < 0), repeat until
 * it does not change (at most 50 times). With cs->mu > 0 each solve is the steady-sliding
 * equilibrium: the friction mu N t of the closed points as loads, iterated on one factorisation
 * to a fixed point (1e-10). With with_mass, res->sys also gets M, for
 * the modes of the pressed system. The one-set form of fe_contact_solve_sets. */
int fe_contact_solve(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *cs,
                     const double *f_ext, int with_mass, fe_contact_result *res,
                     const sq_progress *prog, sq_error *err);
/* Several interfaces at once (pads on the disc, joints): fixed-point iterations (quasi-Newton,
 * Anderson-accelerated) on the residual
 *   r = f_ext - K u - sum f_c(u),
 * f_c the normal force law(-g) A n (or -kn g n), the pads' sliding friction mu N t and a joint's
 * Coulomb traction (return map of kstick s onto |T| <= joint_mu N, s the tangential relative
 * displacement: one proportional load step, no history). The iteration matrix has the tangent of
 * the normal laws, the joints' stick stiffness where they stick and their secant where they slip;
 * its factor is kept while it misfits at most 4 points (active state, normal tangent by 20 %) and
 * 4 more (tangential stiffness by 10x) for fewer than 30 iterations, the rest left to Anderson
 * acceleration. The active set is updated when |du| <= 1e-3 |u|; converged when it then holds at
 * |du| <= 1e-10 |u|; at most 2000 iterations and 50 changes of the active set. The system
 * (res->sys.K) keeps the stick stiffness at every closed joint point. Result arrays run over the
 * sets' pairs in order. */
int fe_contact_solve_sets(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets,
                          int nsets, const double *f_ext, int with_mass, fe_contact_result *res,
                          const sq_progress *prog, sq_error *err);
/* What a contact solve leaves for the next ones on the same sets and DOF structure (other loads,
 * other prescribed values): the stiffness before contact and the last factorisation with the
 * contact state it was made for. */
typedef struct fe_contact_reuse {
    fe_csc *K0;
    fe_chol *F;
    double *kfac;            /* [2 np] the normal and tangential tangents F was made with */
    unsigned char *active;   /* [np] the active set F was made with */
    int np;
    fe_int nfree;
    fe_int grounded[FE_MAX_GROUNDED]; /* as the given system's (fe_system.grounded) */
    int ngrounded;
} fe_contact_reuse;
void fe_contact_reuse_free(fe_contact_reuse *r);

/* The same from a nearby state (another load on the same sets: its active set and free DOFs as
 * the first iterate; NULL or another size: the cold start, every point closed). With reuse (and
 * not with_mass): an empty one is filled by this solve; a filled one spares the assembly (only the
 * load is formed, fe_reduced_load) and, while the state it was factored for holds, the first
 * factorisation. */
int fe_contact_solve_from(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets,
                          int nsets, const double *f_ext, int with_mass, const fe_contact_result *start,
                          fe_contact_reuse *reuse, fe_contact_result *res, const sq_progress *prog, sq_error *err);
/* The same with the iteration matrix's analysis kept in *plan (fe_chol_factor_planned: its
 * pattern is K's widened by every pair, whatever the active set, so one analysis serves every
 * factorisation of solves on the same sets; NULL: one analysis for this solve) and, with given
 * (NULL: none), the stiffness (and with_mass the mass) assembled already on map: only the load
 * is formed (fe_reduced_load; f_ext - K g from the elements on prescribed DOFs). */
int fe_contact_solve_planned(const fe_mesh *m, const fe_dofmap *map, const fe_contact_set *sets, int nsets,
                             const double *f_ext, int with_mass, const fe_contact_result *start,
                             fe_contact_reuse *reuse, fe_chol **plan, const fe_system *given, fe_contact_result *res,
                             const sq_progress *prog, sq_error *err);
void fe_contact_result_free(fe_contact_result *r);

typedef struct fe_pressure_stats {
    double normal_force;     /* N */
    double mean_pressure;    /* over the nominal (slave) area, Pa */
    double sq;               /* sqrt(sum A (p - pbar)^2 / sum A), Pa (seed 001 eq. 9) */
    double contact_ratio;    /* closed area / nominal area */
    double centre[3];        /* centre of pressure, m */
    double nominal_area;     /* m^2 */
} fe_pressure_stats;

/* The static step's tangent against the final system at res (active set and stick states frozen):
 * y = (K_t - K_sys) v on the full DOFs (v full, its prescribed part 0). K_t has the pads' sliding
 * friction mu N t, the slipping joints' mu N along their traction and the laws' tangents; K_sys
 * (res->sys.K) the stick stiffness at every closed joint point and the pads' CEA lateral stiffness
 * instead. K_t dv = g is then K_sys dv = g - T^T y(dv), iterated (fe/cea_sens.c). */
int fe_contact_tangent_defect(const fe_dofmap *map, const fe_contact_set *sets, int nsets,
                              const fe_contact_result *res, const double *v, double *y, sq_error *err);
/* The contact forces of sets[set] alone at res (on the slave and master nodes, full DOFs, f
 * overwritten): with a linear law, the derivative of the residual by a scale on that set's stiffness. */
int fe_contact_set_forces(const fe_dofmap *map, const fe_contact_set *sets, int nsets, int set,
                          const fe_contact_result *res, double *f, sq_error *err);
/* d^2 p / d d^2 of the law at closure d, Pa/m^2 (0 beyond its ends, where it is linear). */
double fe_contact_law_curvature(const fe_contact_law *L, double d);
void fe_contact_stats(const fe_mesh *m, const fe_contact_set *cs, const fe_contact_result *r,
                      fe_pressure_stats *st);
/* The same over the pairs first .. first + n - 1 (one pad of several). */
void fe_contact_stats_range(const fe_mesh *m, const fe_contact_set *cs, const fe_contact_result *r,
                            int first, int n, fe_pressure_stats *st);

/* ---------------------------------------------------------------------------------------------
 * The tyre on the road wheel (fe/tyre.c): a tyre property file's structural data (the MF-Tyre /
 * MF-Swift ".tir" format, SI) made a rigid-ring tyre, written as deck text for the wheel.
 * ------------------------------------------------------------------------------------------- */
typedef struct fe_tyre {
    char path[1024];
    double unloaded_radius;                    /* [DIMENSION] UNLOADED_RADIUS, m */
    double mass, ixx, iyy;                     /* [INERTIA] MASS kg, IXX, IYY kg m^2 (y: the spin axis) */
    double belt_mass, belt_ixx, belt_iyy;      /* BELT_MASS, BELT_IXX, BELT_IYY */
    double fz_nominal, k_vertical, c_vertical; /* [VERTICAL] FNOMIN N, VERTICAL_STIFFNESS N/m, VERTICAL_DAMPING N s/m */
    double k_longitudinal, k_lateral, k_yaw;   /* [STRUCTURAL] overall stiffnesses, N/m, N/m, N m/rad */
    double f_long, f_lat, f_yaw, f_windup;     /* the belt's modes on the held rim, Hz */
    double d_long, d_lat, d_yaw, d_windup;     /* and their damping ratios */
} fe_tyre;

/* Reads the keys above (sections and keys case-insensitive, the Magic Formula's other keys
 * ignored); [UNITS] must be SI. A missing key, a key twice, a non-number or an out-of-range value
 * is SQ_ERR_INPUT at the file, line and column. */
int fe_tyre_read(const char *path, fe_tyre *t, sq_error *err);

/* The rigid ring at a vertical load: the belt (mass mb, inertia Ib about x, y, z) on the
 * sidewall's springs cb (x, y, z N/m; about x, y, z N m/rad: each the belt's mode on the held rim,
 * m w^2 or I w^2) from the rim; the contact patch's springs cc (x, y, z N/m, yaw N m/rad) from
 * the belt's lowest point, R below its centre, to the road: what the overall stiffness leaves
 * after the sidewall and the belt's turn at R (1/k = 1/cb + R^2/cb_rot + 1/cc). The rest of the
 * tyre's mass (mr; Ir the file's IYY - BELT_IYY, IXX - BELT_IXX) goes on the rim's side. db: each mode's ratio as a dashpot on its spring
 * (2 zeta sqrt(k m)); dc_vertical the patch's vertical damping. */
typedef struct fe_tyre_ring {
    double fz, R;                 /* N; the loaded radius R0 - fz / k_vertical, m */
    double mb, Ib[3], mr, Ir[3];  /* kg, kg m^2 */
    double cb[6], cc[4];
    double db[6], dc_vertical;    /* N s/m, N m s/rad */
} fe_tyre_ring;

/* fz <= 0: the tyre's FNOMIN. SQ_ERR_INPUT naming the key when an overall stiffness is stiffer
 * than its belt springs allow (the data do not fit a rigid ring). */
int fe_tyre_ring_of(const fe_tyre *t, double fz, fe_tyre_ring *r, sq_error *err);
/* The patch's springs moved to the belt's centre (6x6 row-major, global axes: x fore, y the spin
 * axis, z up). */
void fe_tyre_contact_K6(const fe_tyre_ring *r, double *K);

/* Where the wheel's tyre goes in a deck: the wheel centre (m; the spin axis along y), the node
 * set(s) of the rim's bead seats (a data line of *NSET: "BEAD_IN, BEAD_OUT") and their node labels
 * (the part of the tyre that moves with the rim, mass - belt mass, is spread on them), and the
 * first of the labels it takes (nodes and elements first_label .. first_label + 99 + nbead). */
typedef struct fe_wheel_place {
    double centre[3];
    const char *beads;
    const fe_int *bead_nodes;
    fe_int nbead;
    fe_int first_label;
} fe_wheel_place;

/* Appends the tyre's deck text to b: the rim-side node (a distributing coupling on the beads), the
 * belt node (its mass as 16 point masses in two rings on a kinematic coupling: the file's belt
 * mass, BELT_IYY and BELT_IXX), the rest of the tyre's mass on the bead nodes (its inertia that of
 * the bead radius, not the file's IYY - BELT_IYY), the sidewall (CONN3D2 rim side - belt, cb) and
 * the patch (CONN3D2 belt - road node held, fe_tyre_contact_K6). SQ_ERR_NOMEM when b failed,
 * SQ_ERR_ARG without bead nodes. */
int fe_wheel_deck(const fe_tyre_ring *r, const fe_wheel_place *p, sq_buf *b);

#endif
