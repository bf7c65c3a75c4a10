/* fe_impl.h: internal to fe/ -- label indices, face nodes, element kernels shared by files. */
#ifndef FE_IMPL_H
#define FE_IMPL_H
#include "fe.h"

int fe_impl_index(fe_mesh *m);                 /* builds the label -> index maps */
fe_int fe_impl_elem(const fe_mesh *m, fe_int label);
fe_int fe_impl_duplicate_node(const fe_mesh *m); /* a label defined twice, or -1 */
fe_int fe_impl_duplicate_elem(const fe_mesh *m);
/* Nodes of face (0-based) of element e: corners first, then mid-side nodes; count or -1. */
int fe_face_nodes(const fe_mesh *m, fe_int e, int face, fe_int *nodes);
int fe_is_solid(int etype);

/* Shape functions of a solid at natural point xi: N[n], dN[3n] (d/dxi, d/deta, d/dzeta). */
void fe_shape(fe_etype t, const double *xi, double *N, double *dN);
/* Scalar consistent mass m_ab = int rho N_a N_b dV of a solid (n x n; C3D8I: its C3D8 field). */
int fe_solid_scalar_mass(fe_etype t, const double *xe, double rho, double *ms);
/* Every part must be reached by a prescribed DOF (static runs); SQ_ERR_INPUT names the part. */
int fe_check_held(const fe_mesh *m, const fe_dofmap *map, sq_error *err);
/* The same with node pairs that also join parts (closed contact points: slave, master node); a
 * pair (n, -1) holds node n (a spring to the ground). */
int fe_check_held_links(const fe_mesh *m, const fe_dofmap *map, const fe_int (*links)[2], fe_int nlinks,
                        sq_error *err);
/* "node 12 DOF 3 of part DISC" for a free DOF index. */
void fe_describe_free(const fe_mesh *m, const fe_dofmap *map, fe_int col, char *buf, size_t n);
/* Face shape functions on (r, s) for 3, 4, 6 or 8 nodes; closest point of p on a face (xf the
 * face nodes) with the shape weights N there, returns the distance. */
void fe_face_shape(int nn, double r, double s, double *N, double *dr, double *ds);
double fe_face_project(const double *xf, int nn, const double *p, double *N);
/* The face of surface ms closest to x: its index (or -1), the distance, the shape weights N[8]
 * at the projection, the face nodes fn[8] and their count. */
fe_int fe_surface_closest(const fe_mesh *m, const fe_surface *ms, const double *x, double *dist,
                          double *N, fe_int *fn, int *nn);
void fe_tie_proj_free(fe_tie_proj **p);
/* Area of face `face` of element e, and its outward unit normal. */
double fe_face_area_normal(const fe_mesh *m, fe_int e, int face, double *n);
/* The corner study's joints resolved on its mesh (fe/cea_joints.c), errors at the config's marks. */
struct fe_cea_study;
struct fe_cea_points;
int fe_cea_resolve_points(struct fe_cea_study *s, struct fe_cea_points *J, const char *name, const sq_doc *doc,
                          sq_error *err);
int fe_cea_apply_bearing(struct fe_cea_study *s, const sq_doc *doc, sq_error *err);
/* bearing.at_operating_load: the hub unit's connector linearised at the motion in u (cea_joints.c) */
int fe_cea_bearing_linearise(struct fe_cea_study *s, const double *u, int from_load, double tol, double *moved,
                             sq_error *err);
void fe_cea_bearing_reset(struct fe_cea_study *s);
/* The CEA run's tracking points, and one mu step's identities and shapes (fe/cea_track.c). */
struct fe_cea_run;
int fe_cea_track_points(const struct fe_cea_study *s, struct fe_cea_run *r, sq_error *err);
int fe_cea_track_mu(const struct fe_cea_study *s, struct fe_cea_run *out, int i, const double complex *q,
                    const double complex *qprev, int *next_id, sq_error *err);
/* Step i's unstable modes' shapes on the solids' skin for the 3-D viewer (output.viewer; the skin
 * itself at step 0). */
int fe_cea_view_mu(const struct fe_cea_study *s, struct fe_cea_run *r, int i, const double complex *q, sq_error *err);
/* The unstable modes' energy shares and friction work at mu step i (fe/cea_energy.c): act, na the
 * operating pairs (the pads' in order), mu the friction coefficient of the step. */
int fe_cea_energy_mu(const struct fe_cea_study *s, struct fe_cea_run *out, int i, const double complex *q,
                     const struct fe_contact_pair *act, int na, double mu, sq_error *err);
/* The study's energy.element_sets resolved to a part index per element (the first set listed wins;
 * -1: none), their names into name; the count, < 0 on error (fe/cea_energy.c). */
int fe_cea_parts_of(const struct fe_cea_study *s, int *part_of, char (*name)[32], sq_error *err);
/* Phi x on the full DOFs without the prescribed offsets (a shape), real and imaginary parts into
 * ur, ui [nfull]; fr, fi [nfree] scratch. */
struct fe_modes;
void fe_cea_shape_full(const fe_dofmap *map, const struct fe_modes *md, const double complex *x, double *fr,
                       double *fi, double *ur, double *ui);
/* The sensitivities' parameters and the static state's change with each (once per run), and those
 * of the nsel complex modes sel (indices into cmodes[i]) at mu step i (fe/cea_sens.c): q, ql their
 * right and left modal vectors (nm each, in the order of sel), den their denominators
 * (fe_cea_solve_lr), act, na, mu as for the energies. */
struct fe_cea_opts;
int fe_cea_sens_setup(struct fe_cea_study *s, struct fe_cea_run *out, const sq_progress *prog, sq_error *err);
int fe_cea_sens_mu(const struct fe_cea_study *s, struct fe_cea_run *out, int i, int nsel, const int *sel,
                   const double complex *q, const double complex *ql, const double complex *den,
                   const struct fe_contact_pair *act, int na, double mu, const struct fe_cea_opts *o, sq_error *err);

/* ||k - lam m|| / ||k|| (||k - lam m|| where k = 0): a mode's residual from its K x and M x over n
 * entries (fe/modes.c; the solvers' and the subspace iteration's). */
double fe_modes_residual(fe_int n, const double *kx, const double *mx, double lam);

/* Block Lanczos with thick restarts (fe/modes_block.c) on F = K - sigma M: the nev largest
 * eigenvalues theta of OP = F^-1 M converged to |OP x - theta x|_M <= tol theta (at most
 * max_restarts restarts) into theta[nev] and their M-orthonormal vectors into X (n x nev), *nconv
 * of them; blocks of b columns (1..64), a basis of m >= nev + 2 b vectors. *stalled 1 (and
 * *nconv 0) where the estimates stopped falling short of tol, 2 where modes lie at the shift (theta > 0.1
 * / -sigma, sigma < 0) and the first Ritz values spread over more than FE_MODES_BLOCK_SPREAD: solve otherwise. */
/* With theta_min > 0 (a band: theta = 1 / (w_max^2 - sigma)) it stops early, *band 1, once every
 * Ritz value that could reach theta_min (theta + its residual) has converged and a block's worth
 * of converged ones lies beyond it (the band's guards): fewer than nev then, and complete. */
int fe_modes_block_lanczos(const fe_csc *M, fe_chol *F, double sigma, int nev, int b, int m, double tol, int max_restarts,
                           double theta_min, double *theta, double *X, int *nconv, int *restarts, int *stalled,
                           int *band, const sq_progress *prog, sq_error *err);

#endif
