/* cea_joints.c: the corner study's joints that are resolved on the mesh -- the point joints of
 * connector pairs (the pads' ears on their abutments, the guide pins in their bushes) and the hub
 * bearing's stiffness from its size on its connector. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* joints.ears contact: each ear-abutment connector becomes a point contact. The abutment's face
 * normal is the pad's tangential direction t (the disc's sliding direction at the nearest pad's
 * face centroid): the ear beyond the centroid along t bears when the pad is dragged along t
 * (normal -t), the other one when it is pushed back (+t). The connectors keep their stiffness
 * across t and the axis (the radial hold of the clips), lose it along the axis (friction takes
 * over) and along t keep only the clip's spring (joints.ears.clip_stiffness_N_per_m). */
int fe_cea_resolve_points(fe_cea_study *s, fe_cea_points *J, const char *name, const sq_doc *doc, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    const fe_set *es = fe_mesh_elset(m, J->elset);
    char kset[64], kstiff[64];
    double cen[FE_MAX_PADS][3], tq[FE_MAX_EARS][3];
    fe_int elem_of[FE_MAX_EARS];
    int done_prop[FE_MAX_EARS], ndone = 0, per = J->both ? 2 : 1;
    fe_int k;
    int p, d, q, j;
    snprintf(kset, sizeof kset, "joints.%s.element_set", name);
    snprintf(kstiff, sizeof kstiff, "joints.%s.stiffness_N_per_m", name);
    if (!es || es->n == 0)
        return sq_doc_error(doc, err, kset, J->elset, "an *ELSET of the mesh (its joint model is contact)", NULL);
    for (k = 0; k < es->n; k++) /* connectors only, then how many */
        if (m->etype[es->items[k]] != FE_CONN3D2 || m->esec[es->items[k]] < 0) {
            char ent[64];
            snprintf(ent, sizeof ent, "element %lld", (long long)m->elabel[es->items[k]]);
            return sq_doc_error(doc, err, kset, J->elset, "CONN3D2 connector elements only", ent);
        }
    if (es->n * per > FE_MAX_EARS)
        return sq_doc_error(doc, err, kset, J->elset, J->both ? "at most 8 connectors" : "at most 16 connectors", NULL);
    for (p = 0; p < s->npads; p++) { /* each pad's face centroid */
        const fe_surface *sf = &m->surf[fe_mesh_surface(m, s->pads[p].pad_surface)];
        for (d = 0; d < 3; d++) cen[p][d] = 0;
        for (k = 0; k < sf->nn; k++)
            for (d = 0; d < 3; d++) cen[p][d] += m->x[3 * sf->nodes[k] + d] / (double)sf->nn;
    }
    J->n = 0;
    for (k = 0; k < es->n; k++) { /* the contacts, from the connectors as the deck gives them */
        fe_int e = es->items[k];
        const fe_int *c = m->conn + m->eptr[e];
        const fe_elprop *pr;
        double r[3], t[3], best = HUGE_VAL, tn, side, Kt[3];
        int bp = 0, a;
        char ent[64];
        snprintf(ent, sizeof ent, "element %lld", (long long)m->elabel[e]);
        for (p = 0; p < s->npads; p++) {
            double dd;
            sq_v3_sub(m->x + 3 * c[0], cen[p], r);
            dd = sq_v3_norm(r);
            if (dd < best) best = dd, bp = p;
        }
        sq_v3_sub(cen[bp], s->axis_point, r);
        sq_v3_cross(s->axis_dir, r, t);
        tn = sq_v3_norm(t);
        if (!(tn > 0))
            return sq_doc_error(doc, err, kset, J->elset, "pads off the disc axis", ent);
        for (d = 0; d < 3; d++) t[d] /= tn;
        sq_v3_sub(m->x + 3 * c[0], cen[bp], r);
        side = sq_v3_dot(r, t);
        if (!J->both && fabs(side) < 1e-6)
            return sq_doc_error(doc, err, kset, J->elset,
                                "ears at the pad's ends along its tangential direction (this one is at the centroid)", ent);
        pr = &m->prop[m->esec[e]];
        for (a = 0; a < 3; a++) Kt[a] = pr->K6[6 * a] * t[0] + pr->K6[6 * a + 1] * t[1] + pr->K6[6 * a + 2] * t[2];
        for (j = 0; j < per; j++) { /* one end face, or a pin's two sides */
            q = J->n++;
            J->ear[q] = c[0];
            J->abut[q] = c[1];
            elem_of[q] = e;
            for (d = 0; d < 3; d++) {
                J->normal[q][d] = J->both ? (j ? -t[d] : t[d]) : side > 0 ? -t[d] : t[d];
                tq[q][d] = t[d];
            }
            J->kn[q] = J->stiffness > 0 ? J->stiffness : sq_v3_dot(t, Kt);
            if (!(J->kn[q] > 0))
                return sq_doc_error(doc, err, kstiff, NULL,
                                    "> 0 (the connector has no stiffness along the pad's tangential direction)", ent);
        }
    }
    for (q = 0; q < J->n; q++) { /* each connector behaviour once: P K P, P = I - t t^T - a a^T */
        fe_int e = elem_of[q];
        fe_elprop *pr = &m->prop[m->esec[e]];
        double P[9], K[9];
        int a, b, seen = 0;
        for (j = 0; j < ndone; j++) seen |= done_prop[j] == m->esec[e];
        for (j = 0; j < q; j++) /* a shared behaviour needs one tangential direction */
            if (m->esec[elem_of[j]] == m->esec[e] && fabs(sq_v3_dot(tq[j], tq[q])) < 1 - 1e-9) {
                char ent[64];
                snprintf(ent, sizeof ent, "element %lld", (long long)m->elabel[e]);
                return sq_doc_error(doc, err, kset, J->elset,
                                    "one *CONNECTOR BEHAVIOR per pad position (these ears share one across pads at other angles)", ent);
            }
        if (seen) continue;
        done_prop[ndone++] = m->esec[e];
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                K[3 * a + b] = pr->K6[6 * a + b];
                P[3 * a + b] = (a == b) - tq[q][a] * tq[q][b] - s->axis_dir[a] * s->axis_dir[b];
            }
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                double v = 0;
                int i2, j2;
                for (i2 = 0; i2 < 3; i2++)
                    for (j2 = 0; j2 < 3; j2++) v += P[3 * a + i2] * K[3 * i2 + j2] * P[3 * j2 + b];
                pr->K6[6 * a + b] = v + J->clip * tq[q][a] * tq[q][b];
            }
    }
    return SQ_OK;
}

/* The hub unit of bearing.*: tilting_factor f scales the contact lines' lever about the centre,
 * L = s cos(alpha) + (d_m / 2) sin(alpha), by sqrt(f) by moving the rows (s), so the tilting
 * stiffness is f times the bearing's and the radial and axial stiffness stay; -1 when f asks for
 * rows closer than together (f below ((d_m / 2) sin(alpha) / L)^2). */
static int bearing_of(const fe_cea_study *s, fe_bearing *b)
{
    double al = s->bearing_alpha_deg * SQ_DEG, R = 0.5e-3 * s->bearing_dm_mm, half = 0.5e-3 * s->bearing_spacing_mm;
    double L = half * cos(al) + R * sin(al), h2 = (sqrt(s->bearing_tilt_factor) * L - R * sin(al)) / cos(al);
    *b = (fe_bearing){s->bearing_balls, 1e-3 * s->bearing_D_mm, 1e-3 * s->bearing_dm_mm, 2 * h2, al, s->bearing_preload_N,
                      s->bearing_fi, s->bearing_fo, s->bearing_E, s->bearing_nu};
    return h2 >= 0 ? 0 : -1;
}

/* bearing.model hertz: the hub unit's connectors (bearing.element_set) get the bearing's radial,
 * axial and tilting stiffness about the disc axis (fe_bearing_stiffness); their stiffness about
 * the axis itself stays the deck's (the braked tyre on the road). With at_operating_load the one
 * connector is also made ready for fe_cea_bearing_linearise (its nodes, the bearing frame, the
 * linearisation at the preload). */
int fe_cea_apply_bearing(fe_cea_study *s, const sq_doc *doc, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    const fe_set *es = fe_mesh_elset(m, s->bearing_elset);
    fe_bearing b;
    sq_error e2;
    fe_int k;
    if (!es || es->n == 0) {
        return sq_doc_error(doc, err, "bearing.element_set", s->bearing_elset, "an *ELSET of the mesh (bearing.model is hertz)", NULL);
    }
    if (bearing_of(s, &b) != 0) {
        char ent[96];
        snprintf(ent, sizeof ent, "%g", s->bearing_tilt_factor);
        return sq_doc_error(doc, err, "bearing.tilting_factor", ent,
                            "a factor the rows' spacing can give (its lever cannot fall below (d_m / 2) sin(alpha))", NULL);
    }
    sq_error_clear(&e2);
    if (fe_bearing_stiffness(&b, &s->bearing, &e2) != SQ_OK) {
        return sq_doc_error(doc, err, "bearing.ball_diameter_mm", NULL, e2.expected[0] ? e2.expected : NULL, e2.what[0] ? e2.what : NULL);
    }
    for (k = 0; k < es->n; k++) { /* K = Kr (I - a a^T) + Ka a a^T; tilt alike, the spin about a kept */
        fe_int e = es->items[k];
        fe_elprop *p;
        double spin = 0;
        int a, c;
        if (m->etype[e] != FE_CONN3D2 || m->esec[e] < 0) {
            char ent[64];
            snprintf(ent, sizeof ent, "element %lld", (long long)m->elabel[e]);
            return sq_doc_error(doc, err, "bearing.element_set", s->bearing_elset,
                               "CONN3D2 connector elements only (bearing.model is hertz)", ent);
        }
        p = &m->prop[m->esec[e]];
        for (a = 0; a < 3; a++)
            for (c = 0; c < 3; c++) spin += s->axis_dir[a] * p->K6[6 * (3 + a) + 3 + c] * s->axis_dir[c];
        memset(p->K6, 0, sizeof p->K6);
        for (a = 0; a < 3; a++)
            for (c = 0; c < 3; c++) {
                double aa = s->axis_dir[a] * s->axis_dir[c], id = a == c ? 1 : 0;
                p->K6[6 * a + c] = s->bearing.radial * (id - aa) + s->bearing.axial * aa;
                p->K6[6 * (3 + a) + 3 + c] = s->bearing.tilting * (id - aa) + spin * aa;
            }
        s->bearing_spin = spin;
    }
    if (s->bearing_at_load && es->n != 1)
        return sq_doc_error(doc, err, "bearing.element_set", s->bearing_elset, "one connector (bearing.at_operating_load)", NULL);
    if (s->bearing_at_load) {
        fe_int e = es->items[0], q;
        const fe_int *c = m->conn + m->eptr[e];
        double *F = s->bearing_frame, v[3] = {0, 0, 0}, va;
        int a, n = 0;
        for (q = 0; q < m->ne; q++) n += m->etype[q] == FE_CONN3D2 && m->esec[q] == m->esec[e];
        if (n != 1) {
            char ent[64];
            snprintf(ent, sizeof ent, "element %lld", (long long)m->elabel[e]);
            return sq_doc_error(doc, err, "bearing.element_set", s->bearing_elset,
                                "a connector with a behaviour of its own (bearing.at_operating_load changes it)", ent);
        }
        s->bearing_elem = e;
        s->bearing_node[0] = c[0];
        s->bearing_node[1] = c[1];
        /* e1: the global axis least along the disc axis, made normal to it */
        a = fabs(s->axis_dir[0]) <= fabs(s->axis_dir[1]) && fabs(s->axis_dir[0]) <= fabs(s->axis_dir[2]) ? 0
            : fabs(s->axis_dir[1]) <= fabs(s->axis_dir[2]) ? 1 : 2;
        v[a] = 1;
        va = sq_v3_dot(v, s->axis_dir);
        for (a = 0; a < 3; a++) F[a] = v[a] - va * s->axis_dir[a];
        va = sq_v3_norm(F);
        for (a = 0; a < 3; a++) F[a] /= va;
        sq_v3_cross(s->axis_dir, F, F + 3);
        memcpy(F + 6, s->axis_dir, 3 * sizeof *F);
        memcpy(s->bearing_K0, m->prop[m->esec[e]].K6, sizeof s->bearing_K0);
        fe_cea_bearing_reset(s);
    }
    return SQ_OK;
}

/* bearing.at_operating_load: the connector back at the preload tangent, no load of its own (each
 * static step starts there, so its result does not depend on the one before). */
void fe_cea_bearing_get(const fe_cea_study *s, fe_cea_bearing_lin *b)
{
    const fe_mesh *m = s->base.mesh;
    memset(b, 0, sizeof *b);
    if (!(s->bearing_model && s->bearing_at_load) || s->bearing_elem < 0) return;
    b->have = 1;
    memcpy(b->K6, m->prop[m->esec[s->bearing_elem]].K6, sizeof b->K6);
    memcpy(b->lin, s->bearing_lin, sizeof b->lin);
    memcpy(b->p, s->bearing_p, sizeof b->p);
    memcpy(b->load, s->bearing_load, sizeof b->load);
    b->state = s->bearing_state;
    b->passes = s->bearing_passes;
}

void fe_cea_bearing_set(fe_cea_study *s, const fe_cea_bearing_lin *b)
{
    fe_mesh *m = s->base.mesh;
    if (!b->have || !(s->bearing_model && s->bearing_at_load) || s->bearing_elem < 0) return;
    memcpy(m->prop[m->esec[s->bearing_elem]].K6, b->K6, sizeof b->K6);
    memcpy(s->bearing_lin, b->lin, sizeof s->bearing_lin);
    memcpy(s->bearing_p, b->p, sizeof s->bearing_p);
    memcpy(s->bearing_load, b->load, sizeof s->bearing_load);
    s->bearing_state = b->state;
    s->bearing_passes = b->passes;
}

void fe_cea_bearing_reset(fe_cea_study *s)
{
    fe_mesh *m = s->base.mesh;
    fe_bearing b;
    double z[3] = {0, 0, 0}, Fr[3], Mr[3];
    memcpy(m->prop[m->esec[s->bearing_elem]].K6, s->bearing_K0, sizeof s->bearing_K0);
    memset(s->bearing_lin, 0, sizeof s->bearing_lin);
    memset(s->bearing_p, 0, sizeof s->bearing_p);
    memset(s->bearing_load, 0, sizeof s->bearing_load);
    memset(&s->bearing_state, 0, sizeof s->bearing_state);
    bearing_of(s, &b);
    s->bearing_state.loaded = fe_bearing_reaction(&b, &s->bearing, z, z, Fr, Mr, s->bearing_state.K, &s->bearing_state.qmax);
}

/* bearing.at_operating_load: the hub's motion relative to the knuckle in u (full DOFs), the balls
 * there (fe_bearing_reaction in the bearing frame), and the connector linearised about it: its
 * stiffness the balls' tangent K (plus the deck's spin about the axis), and on the hub the load
 * p = R(delta) + K delta (minus on the knuckle), so that the connector's force -K delta + p is the
 * balls' reaction to first order. *moved: how far the motion moved from the last linearisation
 * (translations and the tilts times d_m / 2, relative to the motion); when that is tol or less the
 * linearisation stays (the balls' state and load are those at the motion). from_load: about the balls'
 * equilibrium with the load the connector carries in u instead (the first step from a linear
 * connector: the load through the hub is nearly that of statics, so Newton starts close). */
int fe_cea_bearing_linearise(fe_cea_study *s, const double *u, int from_load, double tol, double *moved, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    const double *Fm = s->bearing_frame, Rb = 0.5e-3 * s->bearing_dm_mm;
    double dg[6], t[3], w[3], Fr[3], Mr[3], K[36], Kg[36], num = 0, den = 0, Rg[6];
    fe_bearing b;
    fe_elprop *pr = &m->prop[m->esec[s->bearing_elem]];
    int a, c, i, j, loaded;
    for (a = 0; a < 6; a++) {
        dg[a] = u[6 * s->bearing_node[1] + a] - u[6 * s->bearing_node[0] + a];
        num += (a < 3 ? 1 : Rb * Rb) * (dg[a] - s->bearing_lin[a]) * (dg[a] - s->bearing_lin[a]);
        den += (a < 3 ? 1 : Rb * Rb) * dg[a] * dg[a];
    }
    *moved = num > 0 ? sqrt(num / (den > 0 ? den : num)) : 0;
    for (a = 0; a < 3; a++) { /* to the bearing frame */
        t[a] = Fm[3 * a] * dg[0] + Fm[3 * a + 1] * dg[1] + Fm[3 * a + 2] * dg[2];
        w[a] = Fm[3 * a] * dg[3] + Fm[3 * a + 1] * dg[4] + Fm[3 * a + 2] * dg[5];
    }
    bearing_of(s, &b);
    if (from_load) { /* the balls in equilibrium with the load the connector carries, K delta - p */
        double L[6], FL[3], ML[3];
        fe_bearing_op op;
        sq_error e2;
        for (a = 0; a < 6; a++) {
            L[a] = -s->bearing_p[a];
            for (c = 0; c < 6; c++) L[a] += pr->K6[6 * a + c] * dg[c];
        }
        for (a = 0; a < 3; a++) {
            FL[a] = Fm[3 * a] * L[0] + Fm[3 * a + 1] * L[1] + Fm[3 * a + 2] * L[2];
            ML[a] = Fm[3 * a] * L[3] + Fm[3 * a + 1] * L[4] + Fm[3 * a + 2] * L[5];
        }
        ML[2] = 0; /* the spin goes to the tyre */
        sq_error_clear(&e2);
        if (fe_bearing_operating(&b, &s->bearing, FL, ML, &op, &e2) == SQ_OK) {
            memcpy(t, op.t, sizeof t);
            w[0] = op.w[0], w[1] = op.w[1]; /* w[2], the spin, stays the solution's */
            for (a = 0; a < 3; a++) {
                dg[a] = Fm[a] * t[0] + Fm[3 + a] * t[1] + Fm[6 + a] * t[2];
                dg[3 + a] = Fm[a] * w[0] + Fm[3 + a] * w[1] + Fm[6 + a] * w[2];
            }
        }
    }
    loaded = fe_bearing_reaction(&b, &s->bearing, t, w, Fr, Mr, K, &s->bearing_state.qmax);
    if (loaded == 0)
        return sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, s->bearing_elset, NULL, NULL,
                            "the hub unit cannot hold its load: every ball has lifted off (bearing.at_operating_load)");
    s->bearing_state.loaded = loaded;
    memcpy(s->bearing_state.t, t, sizeof t);
    memcpy(s->bearing_state.w, w, sizeof w);
    memcpy(s->bearing_state.K, K, sizeof K);
    for (i = 0; i < 2; i++) /* K to global, block by block: Fm^T K_ij Fm */
        for (j = 0; j < 2; j++)
            for (a = 0; a < 3; a++)
                for (c = 0; c < 3; c++) {
                    double v = 0;
                    int k, l;
                    for (k = 0; k < 3; k++)
                        for (l = 0; l < 3; l++) v += Fm[3 * k + a] * K[6 * (3 * i + k) + 3 * j + l] * Fm[3 * l + c];
                    Kg[6 * (3 * i + a) + 3 * j + c] = v;
                }
    for (a = 0; a < 3; a++) { /* the balls' reaction on the hub, global */
        Rg[a] = Fm[a] * Fr[0] + Fm[3 + a] * Fr[1] + Fm[6 + a] * Fr[2];
        Rg[3 + a] = Fm[a] * Mr[0] + Fm[3 + a] * Mr[1] + Fm[6 + a] * Mr[2];
    }
    for (a = 0; a < 6; a++) s->bearing_load[a] = -Rg[a];
    if (!from_load && *moved <= tol) return SQ_OK; /* converged: the solve's linearisation stays */
    for (a = 0; a < 6; a++) {
        double kd = 0;
        for (c = 0; c < 6; c++) kd += Kg[6 * a + c] * dg[c];
        s->bearing_p[a] = Rg[a] + kd;
    }
    for (a = 0; a < 3; a++) /* and the tyre's spin stiffness about the axis, linear (not in p) */
        for (c = 0; c < 3; c++) Kg[6 * (3 + a) + 3 + c] += s->bearing_spin * s->axis_dir[a] * s->axis_dir[c];
    memcpy(pr->K6, Kg, sizeof Kg);
    memcpy(s->bearing_lin, dg, sizeof dg);
    return SQ_OK;
}
