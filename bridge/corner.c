/* corner.c: the bridge's knuckle-frame displacements as the FE corner's coupled boundary
 * conditions, and the knuckle deflection angles of the FE solution (seed 001 Figure 13). */
#include "br.h"
#include "../fe/fe_study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* The suspension joints on the knuckle: the points the FE corner model must hold. */
static const char *const knuckle_joints[] = {"lca_outer", "tierod_outer", "strut_knuckle"};

int br_apply_to_corner(const br_case *c, int side, const char *file, fe_cea_study *s, sq_error *err)
{
    int i, k, j;
    for (i = 0; i < s->nconn; i++) {
        const br_point *p = br_find(c, side, s->conn[i].coupling);
        char ent[128];
        if (!p) {
            snprintf(ent, sizeof ent, "point %s", s->conn[i].coupling);
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, ent, NULL, NULL,
                                "is missing from case %s (%s side); the FE corner holds it", c->name,
                                side ? "right" : "left");
        }
        for (k = 0; k < 3; k++) {
            s->conn[i].u[k] = p->uk[k];
            s->conn[i].rot[k] = p->rotk[k];
        }
        if (side == 1) { /* the right corner on the left model: mirror y (rotations are axial) */
            s->conn[i].u[1] = -s->conn[i].u[1];
            s->conn[i].rot[0] = -s->conn[i].rot[0];
            s->conn[i].rot[2] = -s->conn[i].rot[2];
        }
    }
    for (j = 0; j < (int)(sizeof knuckle_joints / sizeof knuckle_joints[0]); j++) {
        int held = 0;
        if (!br_find(c, side, knuckle_joints[j])) continue;
        for (i = 0; i < s->nconn; i++) held |= !strcasecmp(s->conn[i].coupling, knuckle_joints[j]);
        if (!held) {
            char ent[128];
            snprintf(ent, sizeof ent, "point %s", knuckle_joints[j]);
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, ent, NULL, NULL,
                                "of case %s has no connection in the FE corner (its connections list)", c->name);
        }
    }
    if (s->wheel_coupling && *s->wheel_coupling) { /* the case's wheel-centre load on the hub */
        const double *L = c->loads[side];
        for (k = 0; k < 3; k++) {
            s->wheel_F[k] = L[k];
            s->wheel_M[k] = L[3 + k];
        }
        s->wheel_M[1] = 0; /* the brake torque: reacted through the pads, not in the frictionless static step */
        if (side == 1) {
            s->wheel_F[1] = -s->wheel_F[1];
            s->wheel_M[0] = -s->wheel_M[0];
            s->wheel_M[2] = -s->wheel_M[2];
        }
    }
    fe_cea_study_update_connections(s);
    return SQ_OK;
}

/* K (n x n) with its negative directions removed, in the scaling by its diagonal's magnitudes:
 * S = D^-1/2 K D^-1/2 = V diag(w) V^T, w < 0 set to 0. A preloaded link's tangent has them (the
 * compressed strut pivoting on its top mount: -0.02 of its largest); the FE corner has no
 * geometric stiffness of its own to hold them, so its Cholesky factorisation would fail.
 * *clipped: the largest removed eigenvalue over the largest one. */
static int positive_part(int n, double *K, double *clipped, sq_error *err)
{
    double S[36], w[6], d[6], out[36] = {0}, dmax = 0;
    int i, j, k, rc;
    for (i = 0; i < n; i++) dmax = fmax(dmax, fabs(K[n * i + i]));
    for (i = 0; i < n; i++) d[i] = sqrt(K[n * i + i] != 0 ? fabs(K[n * i + i]) : dmax > 0 ? dmax : 1);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) S[n * i + j] = 0.5 * (K[n * i + j] + K[n * j + i]) / (d[i] * d[j]);
    if ((rc = sq_dense_sym_eig(n, S, w, 1, err)) != SQ_OK) return rc;
    *clipped = 0;
    for (k = 0; k < n; k++) {
        if (w[k] < 0) {
            *clipped = fmax(*clipped, -w[k] / fmax(w[n - 1], 1e-300));
            continue;
        }
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) out[n * i + j] += S[n * i + k] * w[k] * S[n * j + k];
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) K[n * i + j] = out[n * i + j] * d[i] * d[j];
    return SQ_OK;
}

int br_couple_corner(const br_case *c, const mbd_links *l, int side, const char *file, fe_cea_study *s, sq_error *err)
{
    static const double mirror[6] = {1, -1, 1, -1, 1, -1}; /* y flipped; rotations are axial */
    br_case *kf = sq_malloc(sizeof *kf); /* the knuckle's rotation (a case read back has its points only) */
    const double *R;
    int i, q, a, b, k, j, rc;
    if (!kf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    *kf = *c;
    if ((rc = br_knuckle_frame(kf, err)) != SQ_OK) {
        sq_free(kf);
        return rc;
    }
    R = kf->R[side];
    for (i = 0; i < s->nconn && rc == SQ_OK; i++) {
        fe_cea_conn *cn = &s->conn[i];
        const mbd_link *lk = NULL;
        const br_point *p = br_find(c, side, cn->coupling);
        double Q[36] = {0}, Kk[36], fk[6], uk[6];
        int first = (int)cn->dofs[0], n = (int)cn->dofs[1] - first + 1;
        char ent[128];
        for (q = 0; q < MBD_NLINKS; q++)
            if (!strcasecmp(mbd_point_names[l->link[q].point], cn->coupling)) lk = &l->link[q];
        snprintf(ent, sizeof ent, "point %s", cn->coupling);
        if (!lk || !p) {
            rc = sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, ent, NULL, NULL,
                              "the FE corner holds it, but case %s (%s side) has no %s for it", c->name,
                              side ? "right" : "left", !p ? "point" : "link in the suspension");
            break;
        }
        if (first != 1 || n != lk->ndof) {
            rc = sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, ent, NULL, NULL,
                              "the corner holds DOFs %d..%d of it, its link has %d (a ball joint 1..3, the clamp 1..6)",
                              first, (int)cn->dofs[1], lk->ndof);
            break;
        }
        for (b = 0; b < n; b += 3) /* Q = R^T per block: the knuckle frame's components */
            for (a = 0; a < 3; a++)
                for (k = 0; k < 3; k++) Q[n * (b + a) + b + k] = R[3 * k + a];
        for (a = 0; a < n; a++) {
            for (b = 0; b < n; b++) {
                double v = 0;
                for (k = 0; k < n; k++)
                    for (j = 0; j < n; j++) v += Q[n * a + k] * lk->K[n * k + j] * Q[n * b + j];
                Kk[n * a + b] = v;
            }
            fk[a] = 0;
            for (k = 0; k < n; k++) fk[a] += Q[n * a + k] * lk->f0[k];
            uk[a] = a < 3 ? p->uk[a] : p->rotk[a - 3];
        }
        if (side == 1)
            for (a = 0; a < n; a++) {
                fk[a] *= mirror[a];
                uk[a] *= mirror[a];
                for (b = 0; b < n; b++) Kk[n * a + b] *= mirror[a] * mirror[b];
            }
        if ((rc = positive_part(n, Kk, &cn->clipped, err)) != SQ_OK) break;
        for (a = 0; a < n; a++) { /* at the case's motion the links pull with their wrench */
            cn->f[a] = fk[a];
            for (b = 0; b < n; b++) cn->f[a] += Kk[n * a + b] * uk[b];
        }
        memcpy(cn->K, Kk, (size_t)n * n * sizeof *Kk);
        for (a = 0; a < 3; a++) /* the link's mass at the point, in the knuckle frame (Q's first block) */
            for (b = 0; b < 3; b++) {
                double v = 0;
                for (k = 0; k < 3; k++)
                    for (j = 0; j < 3; j++) v += Q[n * a + k] * lk->M[3 * k + j] * Q[n * b + j];
                cn->M[3 * a + b] = v * (side == 1 ? mirror[a] * mirror[b] : 1);
            }
        cn->coupled = 1;
    }
    sq_free(kf);
    if (rc != SQ_OK) return rc;
    fe_cea_study_update_connections(s);
    return SQ_OK;
}

/* Rotation vector of the reference node of coupling `name` in the solution u (full DOFs). */
static int coupling_rotation(const fe_mesh *m, const double *u, const char *name, double rot[3], sq_error *err)
{
    int c, k;
    for (c = 0; c < m->ncoup; c++)
        if (!strcasecmp(m->coup[c].name, name)) break;
    if (c == m->ncoup)
        return sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, name, NULL, "a *COUPLING of the corner mesh",
                            "the knuckle deflection angles need this coupling");
    for (k = 0; k < 3; k++) rot[k] = u[6 * m->coup[c].ref + 3 + k];
    return SQ_OK;
}

int br_knuckle_deflection(const fe_mesh *m, const double *u, double a[4], sq_error *err)
{
    double fl[3], up[3], lo[3];
    int rc;
    if ((rc = coupling_rotation(m, u, "wheel_centre", fl, err)) != SQ_OK) return rc;
    if ((rc = coupling_rotation(m, u, "caliper_mount_upper", up, err)) != SQ_OK) return rc;
    if ((rc = coupling_rotation(m, u, "caliper_mount_lower", lo, err)) != SQ_OK) return rc;
    a[0] = fl[0] - up[0]; /* a_x1, a_z1: the flange axis against the upper bracket mount */
    a[1] = fl[2] - up[2];
    a[2] = fl[0] - lo[0]; /* a_x2, a_z2: against the lower mount */
    a[3] = fl[2] - lo[2];
    return SQ_OK;
}
