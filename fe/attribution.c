/* attribution.c: what each input of a load case does to the pads, against a reference case
 * (straight braking): every input that differs is put alone on top of the reference's inputs and
 * the static step is solved again, warm-started from the reference's contact state. The parts'
 * changes are added and set beside the whole change: the contact is nonlinear (points open and
 * close, joints stick and slip), so the two agree only while the contact state holds. */
#include "fe.h"
#include "fe_study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void fe_cea_inputs_get(const fe_cea_study *s, fe_cea_inputs *in)
{
    int i, d;
    memset(in, 0, sizeof *in);
    in->nconn = s->nconn;
    for (i = 0; i < s->nconn; i++)
        for (d = 0; d < 3; d++) {
            in->u[i][d] = s->conn[i].u[d];
            in->rot[i][d] = s->conn[i].rot[d];
        }
    for (d = 0; d < 3; d++) {
        in->wheel_F[d] = s->wheel_F[d];
        in->wheel_M[d] = s->wheel_M[d];
    }
    in->pressure_MPa = s->pressure_MPa;
}

void fe_cea_inputs_set(fe_cea_study *s, const fe_cea_inputs *in)
{
    int i, d;
    for (i = 0; i < s->nconn && i < in->nconn; i++)
        for (d = 0; d < 3; d++) {
            s->conn[i].u[d] = in->u[i][d];
            s->conn[i].rot[d] = in->rot[i][d];
        }
    for (d = 0; d < 3; d++) {
        s->wheel_F[d] = in->wheel_F[d];
        s->wheel_M[d] = in->wheel_M[d];
    }
    s->pressure_MPa = in->pressure_MPa;
    fe_cea_study_update_connections(s);
}

/* The pads' numbers of a static step; the contact-state counts against ref (NULL: none). */
static void summarise(const fe_cea_study *s, const fe_cea_run *r, const fe_cea_run *ref, fe_static_summary *o)
{
    int p, k;
    memset(o, 0, sizeof *o);
    for (p = 0; p < r->npads && p < FE_MAX_PADS; p++) {
        const fe_pressure_stats *st = &r->pad_stats[p];
        o->sq[p] = st->sq;
        o->cr[p] = st->contact_ratio;
        fe_cea_pad_plane(s, r, p, st->centre, &o->ct[p], &o->crad[p]);
        o->tilt[p][0] = r->pad_has_tilt[p] ? r->pad_tilt[p][0] : NAN;
        o->tilt[p][1] = r->pad_has_tilt[p] ? r->pad_tilt[p][1] : NAN;
    }
    if (!ref || ref->contact.np != r->contact.np) return;
    for (k = 0; k < r->contact.np; k++) {
        o->active_changed += r->contact.active[k] != ref->contact.active[k];
        o->stick_changed += r->contact.stick[k] != ref->contact.stick[k];
    }
}

/* o = a - b on the numbers (the counts are a's) */
static void difference(int npads, const fe_static_summary *a, const fe_static_summary *b, fe_static_summary *o)
{
    int p, c;
    fe_static_summary t = *a;
    for (p = 0; p < npads; p++) {
        t.sq[p] = a->sq[p] - b->sq[p];
        t.cr[p] = a->cr[p] - b->cr[p];
        t.ct[p] = a->ct[p] - b->ct[p];
        t.crad[p] = a->crad[p] - b->crad[p];
        for (c = 0; c < 2; c++) t.tilt[p][c] = a->tilt[p][c] - b->tilt[p][c];
    }
    *o = t;
}

static void accumulate(int npads, const fe_static_summary *d, fe_static_summary *sum)
{
    int p, c;
    for (p = 0; p < npads; p++) {
        sum->sq[p] += d->sq[p];
        sum->cr[p] += d->cr[p];
        sum->ct[p] += d->ct[p];
        sum->crad[p] += d->crad[p];
        for (c = 0; c < 2; c++) sum->tilt[p][c] += d->tilt[p][c];
    }
    sum->active_changed += d->active_changed;
    sum->stick_changed += d->stick_changed;
}

/* One part: the input `name` of cur alone (set by the caller in `in`), its static step from the
 * reference's state, the change it makes. */
static int part(fe_cea_study *s, const fe_cea_inputs *in, const fe_cea_run *r0, fe_contact_reuse *reuse,
                fe_attribution *a, const char *name, const char *unit, const double *delta, int ndelta,
                const sq_progress *prog, sq_error *err)
{
    fe_cea_run rp;
    fe_attr_part *pt;
    fe_static_summary abs;
    int rc, k;
    if (a->nparts == FE_MAX_PARTS)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, name, NULL, NULL, "more than %d inputs to attribute",
                            FE_MAX_PARTS);
    pt = &a->part[a->nparts];
    memset(pt, 0, sizeof *pt);
    snprintf(pt->name, sizeof pt->name, "%s", name);
    snprintf(pt->unit, sizeof pt->unit, "%s", unit);
    for (k = 0; k < ndelta && k < 3; k++) pt->delta[k] = delta[k];
    pt->ndelta = ndelta;
    fe_cea_inputs_set(s, in);
    if ((rc = fe_cea_study_static(s, &rp, &r0->contact, 0, reuse, NULL, err)) != SQ_OK) {
        char what[320], ent[160];
        snprintf(what, sizeof what, "%s", err ? err->what : "");
        snprintf(ent, sizeof ent, "%s", err ? err->entity : "");
        sq_error_clear(err);
        return sq_error_set(err, rc, NULL, 0, 0, name, NULL, NULL,
                            "the static step with this input alone (attribution) failed: %s%s%s", ent,
                            ent[0] ? ": " : "", what);
    }
    a->solves++;
    summarise(s, &rp, r0, &abs);
    difference(a->npads, &abs, &a->ref, &pt->d);
    accumulate(a->npads, &pt->d, &a->sum);
    a->nparts++;
    fe_cea_run_free(&rp);
    sq_progress_report(prog, "attribution", (double)a->nparts / (6 + 2 * s->nconn));
    return SQ_OK;
}

static int differs3(const double *a, const double *b) { return a[0] != b[0] || a[1] != b[1] || a[2] != b[2]; }

int fe_cea_attribution(fe_cea_study *s, const fe_cea_inputs *ref, const fe_cea_inputs *cur, const fe_cea_run *full,
                       fe_attribution *a, const sq_progress *prog, sq_error *err)
{
    static const char *const fname[3] = {"hub Fx", "hub Fy", "hub Fz"}, *const mname[3] = {"hub Mx", "hub My", "hub Mz"};
    fe_cea_run r0;
    fe_cea_inputs in;
    fe_static_summary abs;
    fe_contact_reuse reuse; /* the reference's stiffness and factor serve every part */
    int rc, i, d;
    memset(a, 0, sizeof *a);
    memset(&reuse, 0, sizeof reuse);
    a->npads = s->npads < FE_MAX_PADS ? s->npads : FE_MAX_PADS;
    if (ref->nconn != s->nconn || cur->nconn != s->nconn)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "connections", NULL, NULL,
                            "the attribution's inputs hold %d and %d connections, the corner %d", ref->nconn,
                            cur->nconn, s->nconn);
    sq_progress_report(prog, "attribution", 0.0);
    fe_cea_inputs_set(s, ref);
    if (s->start && s->start_bearing && s->start_bearing->have) { /* a sweep's basis, the reference itself: its
                                                                      * state and hub-unit linearisation */
        fe_cea_bearing_set(s, s->start_bearing);
        rc = fe_cea_study_static_as_is(s, &r0, s->start, 0, &reuse, NULL, err);
    } else { /* from a sweep's basis, else the case's own state */
        rc = fe_cea_study_static(s, &r0, s->start ? s->start : full ? &full->contact : NULL, 0, &reuse, NULL, err);
    }
    if (rc != SQ_OK) {
        fe_contact_reuse_free(&reuse);
        fe_cea_inputs_set(s, cur);
        return rc;
    }
    a->solves++;
    summarise(s, &r0, NULL, &a->ref);
    if (!(a->ref_pressure = sq_malloc((size_t)(r0.contact.np ? r0.contact.np : 1) * sizeof *a->ref_pressure))) {
        fe_cea_run_free(&r0);
        fe_contact_reuse_free(&reuse);
        fe_cea_inputs_set(s, cur);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    a->np = r0.contact.np;
    memcpy(a->ref_pressure, r0.contact.pressure, (size_t)a->np * sizeof *a->ref_pressure);
    if (full) {
        summarise(s, full, &r0, &abs);
        difference(a->npads, &abs, &a->ref, &a->full);
    }
    for (d = 0; d < 3 && rc == SQ_OK; d++) { /* the hub load, component by component */
        double v;
        if (cur->wheel_F[d] == ref->wheel_F[d]) continue;
        in = *ref;
        in.wheel_F[d] = cur->wheel_F[d];
        v = cur->wheel_F[d] - ref->wheel_F[d];
        rc = part(s, &in, &r0, &reuse, a, fname[d], "N", &v, 1, prog, err);
    }
    for (d = 0; d < 3 && rc == SQ_OK; d++) {
        double v;
        if (cur->wheel_M[d] == ref->wheel_M[d]) continue;
        in = *ref;
        in.wheel_M[d] = cur->wheel_M[d];
        v = cur->wheel_M[d] - ref->wheel_M[d];
        rc = part(s, &in, &r0, &reuse, a, mname[d], "N m", &v, 1, prog, err);
    }
    for (i = 0; i < s->nconn && rc == SQ_OK; i++) { /* each connection: translation, rotation where held */
        char nm[48];
        double v[3];
        if (differs3(cur->u[i], ref->u[i])) {
            in = *ref;
            for (d = 0; d < 3; d++) {
                in.u[i][d] = cur->u[i][d];
                v[d] = 1e3 * (cur->u[i][d] - ref->u[i][d]);
            }
            snprintf(nm, sizeof nm, "%s translation", s->conn[i].coupling);
            rc = part(s, &in, &r0, &reuse, a, nm, "mm", v, 3, prog, err);
        }
        if (rc == SQ_OK && s->conn[i].dofs[1] > 3 && differs3(cur->rot[i], ref->rot[i])) {
            in = *ref;
            for (d = 0; d < 3; d++) {
                in.rot[i][d] = cur->rot[i][d];
                v[d] = 1e3 * (cur->rot[i][d] - ref->rot[i][d]);
            }
            snprintf(nm, sizeof nm, "%s rotation", s->conn[i].coupling);
            rc = part(s, &in, &r0, &reuse, a, nm, "mrad", v, 3, prog, err);
        }
    }
    if (rc == SQ_OK && cur->pressure_MPa != ref->pressure_MPa) {
        double v = cur->pressure_MPa - ref->pressure_MPa;
        in = *ref;
        in.pressure_MPa = cur->pressure_MPa;
        rc = part(s, &in, &r0, &reuse, a, "brake pressure", "MPa", &v, 1, prog, err);
    }
    fe_cea_run_free(&r0);
    fe_contact_reuse_free(&reuse);
    fe_cea_inputs_set(s, cur);
    if (rc == SQ_OK) sq_progress_report(prog, "attribution", 1.0);
    else fe_attribution_free(a);
    return rc;
}

void fe_attribution_free(fe_attribution *a)
{
    if (!a) return;
    sq_free(a->ref_pressure);
    a->ref_pressure = NULL;
    a->np = 0;
}
