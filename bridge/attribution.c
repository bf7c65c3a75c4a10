/* attribution.c: a case's change from its reference (straight braking) taken apart input by
 * input on the FE corner (fe_cea_attribution), with the bridge's side of it: the reference case's
 * inputs on the corner, the change of the gravity direction in the knuckle frame, and the
 * attribution's CSV and JSON. */
#include "br.h"
#include "../fe/fe.h"
#include "../fe/fe_study.h"

#include <math.h>
#include <string.h>

int br_corner_inputs(const br_case *c, int side, const char *file, double pressure_MPa, fe_cea_study *s,
                     fe_cea_inputs *in, sq_error *err)
{
    fe_cea_inputs keep;
    int rc;
    fe_cea_inputs_get(s, &keep);
    rc = br_apply_to_corner(c, side, file, s, err);
    if (rc == SQ_OK) {
        fe_cea_inputs_get(s, in);
        in->pressure_MPa = pressure_MPa;
    }
    fe_cea_inputs_set(s, &keep);
    return rc;
}

double br_gravity_change(const br_case *ref, const br_case *cur, int side)
{
    /* gravity -z of the vehicle frame in the knuckle's frame: R^T (0, 0, -1), R the knuckle's
     * rigid rotation of the case (x1 = R x0 + t), fitted again to the vehicle-frame points (a
     * file read back carries the knuckle-frame values, not R); NaN when a case lacks the points */
    br_case *c = sq_malloc(2 * sizeof *c);
    double g[2][3], cs = NAN;
    int i, k;
    if (!c) return NAN;
    c[0] = *ref;
    c[1] = *cur;
    for (i = 0; i < 2; i++) {
        if (br_knuckle_frame(&c[i], NULL) != SQ_OK) goto done;
        for (k = 0; k < 3; k++) g[i][k] = -c[i].R[side][3 * 2 + k];
    }
    cs = sq_v3_dot(g[0], g[1]) / (sq_v3_norm(g[0]) * sq_v3_norm(g[1]));
    cs = acos(fmax(-1.0, fmin(1.0, cs)));
done:
    sq_free(c);
    return cs;
}

static double pct(double d, double base) { return base != 0 ? 100 * d / base : NAN; }

/* one summary per pad as CSV rows (the part's columns first) */
static void csv_rows(sq_csv *c, const fe_cea_study *s, const fe_attribution *a, const char *name, const char *unit,
                     const double *delta, int ndelta, const fe_static_summary *d)
{
    int p, k;
    for (p = 0; p < a->npads; p++) {
        sq_csv_str(c, name);
        sq_csv_str(c, unit);
        for (k = 0; k < 3; k++) sq_csv_num(c, k < ndelta ? delta[k] : NAN);
        sq_csv_str(c, s->pads[p].name);
        sq_csv_num(c, d->sq[p]);
        sq_csv_num(c, pct(d->sq[p], a->ref.sq[p]));
        sq_csv_num(c, d->cr[p]);
        sq_csv_num(c, d->ct[p]);
        sq_csv_num(c, d->crad[p]);
        sq_csv_num(c, 1e6 * d->tilt[p][0]);
        sq_csv_num(c, 1e6 * d->tilt[p][1]);
        sq_csv_num(c, d->active_changed);
        sq_csv_num(c, d->stick_changed);
        sq_csv_endrow(c);
    }
}

void br_attribution_gap(const fe_attribution *a, fe_static_summary *gap)
{
    int p, c;
    *gap = a->full;
    for (p = 0; p < a->npads; p++) {
        gap->sq[p] -= a->sum.sq[p];
        gap->cr[p] -= a->sum.cr[p];
        gap->ct[p] -= a->sum.ct[p];
        gap->crad[p] -= a->sum.crad[p];
        for (c = 0; c < 2; c++) gap->tilt[p][c] -= a->sum.tilt[p][c];
    }
    gap->active_changed = a->full.active_changed - a->sum.active_changed;
    gap->stick_changed = a->full.stick_changed - a->sum.stick_changed;
}

int br_attribution_csv(const char *path, const fe_cea_study *s, const fe_attribution *a, sq_error *err)
{
    sq_csv c;
    fe_static_summary gap;
    int i, rc;
    sq_csv_init(&c, "part,unit,delta_1,delta_2,delta_3,pad,dsq_Pa,dsq_percent,dcontact_ratio,dcop_tangential_mm,"
                    "dcop_radial_mm,dtilt_radial_urad,dtilt_tangential_urad,points_changed,stick_changed");
    for (i = 0; i < a->nparts; i++)
        csv_rows(&c, s, a, a->part[i].name, a->part[i].unit, a->part[i].delta, a->part[i].ndelta, &a->part[i].d);
    csv_rows(&c, s, a, "sum of parts", "", NULL, 0, &a->sum);
    csv_rows(&c, s, a, "full change", "", NULL, 0, &a->full);
    br_attribution_gap(a, &gap);
    csv_rows(&c, s, a, "gap (full - sum)", "", NULL, 0, &gap);
    rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    return rc;
}

static void json_summary(sq_json *j, const char *key, const fe_cea_study *s, const fe_attribution *a,
                         const fe_static_summary *d)
{
    int p;
    sq_json_object_begin(j, key);
    sq_json_int(j, "points_changed", d->active_changed);
    sq_json_int(j, "stick_changed", d->stick_changed);
    sq_json_array_begin(j, "pads");
    for (p = 0; p < a->npads; p++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", s->pads[p].name);
        sq_json_num(j, "dsq_Pa", d->sq[p]);
        sq_json_num(j, "dsq_percent", pct(d->sq[p], a->ref.sq[p]));
        sq_json_num(j, "dcontact_ratio", d->cr[p]);
        sq_json_num(j, "dcop_tangential_mm", d->ct[p]);
        sq_json_num(j, "dcop_radial_mm", d->crad[p]);
        sq_json_num(j, "dtilt_radial_rad", d->tilt[p][0]);
        sq_json_num(j, "dtilt_tangential_rad", d->tilt[p][1]);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_object_end(j);
}

void br_attribution_json(sq_json *j, const char *key, const fe_cea_study *s, const fe_attribution *a,
                         const char *reference, double gravity_rad, double corner_mass_kg)
{
    fe_static_summary gap;
    int i, p;
    sq_json_object_begin(j, key);
    sq_json_str(j, "reference", reference);
    sq_json_int(j, "static_solves", a->solves);
    sq_json_array_begin(j, "reference_pads");
    for (p = 0; p < a->npads; p++) {
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "name", s->pads[p].name);
        sq_json_num(j, "sq_Pa", a->ref.sq[p]);
        sq_json_num(j, "contact_ratio", a->ref.cr[p]);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_array_begin(j, "parts");
    for (i = 0; i < a->nparts; i++) {
        const fe_attr_part *pt = &a->part[i];
        sq_json_object_begin(j, NULL);
        sq_json_str(j, "input", pt->name);
        sq_json_str(j, "unit", pt->unit);
        sq_json_nums(j, "delta", pt->delta, (size_t)pt->ndelta);
        json_summary(j, "change", s, a, &pt->d);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    json_summary(j, "sum", s, a, &a->sum);
    json_summary(j, "full", s, a, &a->full);
    br_attribution_gap(a, &gap);
    json_summary(j, "gap", s, a, &gap);
    /* the FE corner carries no body load: the knuckle's turn with camber and caster moves its
     * weight's direction by this angle, a load change of at most m g angle */
    sq_json_num(j, "gravity_direction_change_rad", gravity_rad);
    sq_json_num(j, "corner_mass_kg", corner_mass_kg);
    sq_json_num(j, "gravity_load_change_bound_N", corner_mass_kg * 9.80665 * 2 * sin(gravity_rad / 2));
    sq_json_object_end(j);
}
