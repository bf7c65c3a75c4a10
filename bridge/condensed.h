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
/* Rejects other formats, newer versions, unknown lines and non-finite numbers, with the line. */
int br_condensed_read(const char *path, br_condensed *c, sq_error *err);

#endif
