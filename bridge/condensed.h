/* condensed.h: a part's stiffness condensed onto the six DOFs of its connection points, and its
 * versioned text file "squeal.condensed/1" (bridge/README.md). The FE stage writes it, the MBD
 * reads it; this header depends on core only, so mbd/ and fe/ never include each other. */
#ifndef BR_CONDENSED_H
#define BR_CONDENSED_H

#include "../core/sq.h"

#define BR_CONDENSED_FORMAT "squeal.condensed/1"

typedef struct br_condensed {
    int nref;
    char (*names)[80];    /* [nref] connection (coupling) names */
    double *pos;          /* [3 nref] reference node positions, m */
    double *K;            /* [(6 nref)^2] row-major: N/m, N/rad, N m/rad */
} br_condensed;

/* c->nref = nref and zeroed arrays; SQ_ERR_NOMEM (c partly allocated: free it) on failure. */
int br_condensed_alloc(br_condensed *c, int nref);
void br_condensed_free(br_condensed *c);
/* Written atomically; source names what was condensed (a config path), or NULL. */
int br_condensed_write(const char *path, const br_condensed *c, const char *source, sq_error *err);
/* Rejects other formats, newer versions, unknown lines, control bytes and non-finite numbers,
 * with the line; then the stiffness as br_condensed_check. */
int br_condensed_read(const char *path, br_condensed *c, sq_error *err);

/* What a part's stiffness is, checked in the diagonal's scaling (S = D^-1/2 K D^-1/2, so
 * translations and rotations compare): symmetric (|S_ij - S_ji| <= BR_CONDENSED_SYM_TOL),
 * positive semi-definite (no eigenvalue below -BR_CONDENSED_ZERO_TOL of the largest), at most
 * six motions without energy (eigenvalues within that band), each a rigid-body motion of the
 * nodes at their positions (BR_CONDENSED_RIGID_TOL of it outside their span at most); node names
 * unique, positions finite. scale (may be NULL): the stiffness the entries come from (the
 * diagonal of K_rr before condensation), the scaling then, and the bands against 1 (a condensed
 * entry within BR_CONDENSED_ZERO_TOL of its uncondensed value is zero: a free part on one node);
 * NULL: K's own diagonal, the bands against the largest eigenvalue. *nzero (may be NULL): the
 * number of motions without energy (6: a free part).
 * SQ_ERR_INPUT naming path and the entry. */
#define BR_CONDENSED_SYM_TOL 1e-9
#define BR_CONDENSED_ZERO_TOL 1e-9
#define BR_CONDENSED_RIGID_TOL 1e-6
int br_condensed_check(const br_condensed *c, const char *path, const double *scale, int *nzero,
                       sq_error *err);

#endif
