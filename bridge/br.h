/* br.h: the MBD -> FE bridge -- connection-point displacements per load case in the vehicle frame
 * and in the knuckle frame with the knuckle's rigid motion removed (Kabsch), and the versioned
 * exchange file (squeal.bridge/1, bridge/README.md). */
#ifndef BR_H
#define BR_H

#include "../core/sq.h"
#include "../mbd/mbd.h"

#define BR_MAX_POINTS 64

typedef struct br_point {
    char name[32];
    int side;              /* 0 left, 1 right */
    double x0[3];          /* undeformed position, m, vehicle frame */
    double u[3], rot[3];   /* displacement m and rotation vector rad, vehicle frame */
    double uk[3], rotk[3]; /* the same in the knuckle frame, the knuckle's rigid motion removed */
} br_point;

typedef struct br_case {
    char name[64];
    double steering_wheel_angle_deg;
    char loads_source[16];     /* "model" or "measured" */
    double loads[2][6];        /* wheel-centre loads left, right: N, N m (ISO wheel axes) */
    int np;
    br_point pts[BR_MAX_POINTS];
    double R[2][9], t[2][3];   /* knuckle rigid motion per side: x1 = R x0 + t */
} br_case;

/* The knuckle-frame values of every point of c from its vehicle-frame ones: the rigid motion is
 * the best fit (Kabsch) of the knuckle's points on each side. */
int br_knuckle_frame(br_case *c, sq_error *err);
/* A case from the axle's equilibrium (both sides, every connection point). */
int br_case_from_axle(const char *name, double swa_deg, int measured, const mbd_axle_input *in,
                      const mbd_axle_result *r, br_case *c, sq_error *err);

int br_write(const char *path, const br_case *cases, int n, sq_error *err);
/* Reads a bridge file; rejects unknown lines, other units, newer versions, with the line. */
int br_read(const char *path, br_case **cases, int *n, sq_error *err);
/* Every name in `required` present on `side` of the case, else SQ_ERR_INPUT naming it. */
int br_check_points(const br_case *c, int side, const char *const *required, int nreq,
                    const char *file, sq_error *err);
const br_point *br_find(const br_case *c, int side, const char *name);

/* The suspension seen from the knuckle (mbd_axle_links) per case, as "squeal.suspension/2" (each link with its mass; /1 files, massless, are read too)
 * (bridge/README.md): what `squeal mbd --out` writes beside mbd.bridge. */
#define BR_SUSPENSION_FORMAT "squeal.suspension/2"
typedef struct br_suspension {
    char name[64];
    double steering_wheel_angle_deg;
    int have[2];          /* left, right present */
    mbd_links side[2];
} br_suspension;
int br_suspension_write(const char *path, const br_suspension *cases, int n, sq_error *err);
/* Strict: refuses an unknown or misplaced line, a newer format, a control byte, a non-number or
 * one out of its range, a link or side twice, a side without its three links, a link's stiffness
 * that is not symmetric, a side whose links do not hold a rigid knuckle (their stiffness about the
 * wheel centre not positive definite), at path:line(:col). */
int br_suspension_read(const char *path, br_suspension **cases, int *n, sq_error *err);
void br_suspension_free(br_suspension **cases);
const br_suspension *br_suspension_find(const br_suspension *cases, int n, const char *name);

/* The FE corner's connections (couplings named after the knuckle's joints) take the case's
 * knuckle-frame displacements of `side` (the right side mirrored onto the left model), and its
 * hub (wheel_load.coupling, when set) the case's wheel-centre load without My; a point
 * the corner holds but the case lacks, or a knuckle joint of the case the corner does not hold,
 * is an error naming it (file: the bridge file, for the message). */
struct fe_cea_study;
int br_apply_to_corner(const br_case *c, int side, const char *file, struct fe_cea_study *s, sq_error *err);
/* The corner held by the suspension's links instead of at the case's displacements (issue 14's
 * coupled corner; after br_apply_to_corner, which sets the wheel load): every connection of s
 * takes the link of its name from l (mbd_axle_links of `side` at case c's equilibrium) as a spring
 * to the ground on its DOFs, in the knuckle frame (R^T K R with c's knuckle rotation; mirrored
 * for the right side), loaded so that at the case's knuckle-frame motion it pulls with the links'
 * wrench. The knuckle then sits where the FE's own loads put it on the links. A connection
 * without a link, or whose DOFs are not the link's (1..3 a ball joint, 1..6 the clamp), is an
 * error naming it. */
int br_couple_corner(const br_case *c, const mbd_links *l, int side, const char *file, struct fe_cea_study *s,
                     sq_error *err);
/* The corner inputs (fe_cea_inputs) case c gives, at brake pressure pressure_MPa; s is left as it
 * was. */
struct fe_cea_inputs;
int br_corner_inputs(const br_case *c, int side, const char *file, double pressure_MPa, struct fe_cea_study *s,
                     struct fe_cea_inputs *in, sq_error *err);
/* The angle between the gravity directions of two cases in the knuckle frame of `side`, rad. */
double br_gravity_change(const br_case *ref, const br_case *cur, int side);
/* The attribution (fe_cea_attribution) as attribution.csv: a row per input and pad, then the sum
 * of the parts, the full change and their gap; and as the JSON object `key`. */
struct fe_attribution;
struct fe_static_summary;
int br_attribution_csv(const char *path, const struct fe_cea_study *s, const struct fe_attribution *a, sq_error *err);
void br_attribution_json(sq_json *j, const char *key, const struct fe_cea_study *s, const struct fe_attribution *a,
                         const char *reference, double gravity_rad, double corner_mass_kg);
/* full - sum of the parts */
void br_attribution_gap(const struct fe_attribution *a, struct fe_static_summary *gap);
/* Knuckle deflection angles (seed 001 Fig. 13) from the FE solution u (full DOFs): the outer
 * flange's rotation (wheel_centre coupling) against the bracket mounts' (caliper_mount_upper,
 * _lower), about x and z: a = {a_x1, a_z1, a_x2, a_z2}, rad. */
struct fe_mesh;
int br_knuckle_deflection(const struct fe_mesh *m, const double *u, double a[4], sq_error *err);

#endif
