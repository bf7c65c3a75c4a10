/* cea_study.c: a CEA study's run (`squeal cea`, the pipeline's corner): the pressed static state
 * (penalty contact with the joints), the real modes of the pressed system, the complex
 * eigenvalues over mu with damping, tracking, energies and sensitivities, the stability map, the
 * checks of the result. The configuration is cea_config.c. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <complex.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Sliding speed of pair q at vehicle speed v (km/h): omega r with omega = v / rolling radius. */
static double slide_speed(const fe_cea_study *s, const fe_mesh *m, const fe_contact_pair *p, double v_kmh)
{
    double r[3], a[3], omega = v_kmh / 3.6 / s->rolling_radius;
    sq_v3_sub(m->x + 3 * p->slave, s->axis_point, r);
    sq_v3_cross(s->axis_dir, r, a);
    return omega * sq_v3_norm(a);
}

/* The active pairs with the friction state of (pressure, speed): N0 scales with the pressure
 * (linear contact, same active set), mu(v) and its slope at each point's sliding speed; returns
 * the count. */
static int operating_pairs(const fe_cea_study *s, const fe_cea_run *r, double p_MPa, double v_kmh,
                           fe_contact_pair *act)
{
    int na = 0, q;
    for (q = 0; q < r->cs.np; q++) {
        fe_contact_pair *a;
        double vs, e;
        if (!r->contact.active[q]) continue;
        a = &act[na++];
        *a = r->cs.pairs[q];
        a->kn = r->contact.kn[q]; /* the interface's tangent at the point's pressure */
        a->N0 = r->contact.force[q] * p_MPa / s->pressure_MPa;
        vs = slide_speed(s, s->base.mesh, a, v_kmh);
        e = s->dmu_static > 0 ? exp(-vs / s->v_stribeck) : 0;
        a->dmu_dv = -s->dmu_static / s->v_stribeck * e;
    }
    return na;
}

/* mu at the operating point: the configured (kinetic) mu plus the static excess at the mean speed */
static double mu_at(const fe_cea_study *s, const fe_cea_run *r, double mu, double v_kmh)
{
    double sum = 0;
    int q, n = 0;
    if (s->dmu_static <= 0) return mu;
    for (q = 0; q < r->cs.np; q++)
        if (r->contact.active[q]) {
            sum += exp(-slide_speed(s, s->base.mesh, &r->cs.pairs[q], v_kmh) / s->v_stribeck);
            n++;
        }
    return mu + s->dmu_static * (n ? sum / n : 0);
}

/* The nearest pad (by its friction face's centroid) of point x. */
static int nearest_pad(const double (*cen)[3], int npads, const double *x)
{
    int p, bp = 0;
    double best = HUGE_VAL;
    for (p = 0; p < npads; p++) {
        double dx[3], dd;
        sq_v3_sub(x, cen[p], dx);
        if ((dd = sq_v3_norm(dx)) < best) best = dd, bp = p;
    }
    return bp;
}

/* The run's own checks, as warnings: a modal basis that stops below cea.f_max_hz (modes missing
 * from the complex problem), and each pad's axial force balance. A pad's contact force on the
 * disc is what its piston or fingers press it with plus the axial friction of its ears on their
 * abutments (the ears sticking carry some: 160 N of 2437 N on the coarse corner's inner pad);
 * the two sides must agree to 1 % of the clamp force (the contact solve settles to 1e-12). A pad
 * whose piston or fingers are tied (no contact forces) is not checked. */
static void run_checks(const fe_cea_study *s, fe_cea_run *r)
{
    const fe_mesh *m = s->base.mesh;
    double cen[FE_MAX_PADS][3], ax[FE_MAX_PADS], push[FE_MAX_PADS], a[3], an;
    int has_push[FE_MAX_PADS], i, p, d, first = r->cs.np;
    if (s->modes.f_max_hz > 0 && r->modes.n >= s->modes.count && r->modes.n > 0 &&
        r->modes.freq_hz[r->modes.n - 1] < s->modes.f_max_hz)
        sq_warn(&r->warn, SQ_WARN_CHECK, "real modes",
                "the basis stops at cea.modes = %d (%.0f Hz), below cea.f_max_hz = %.0f Hz: raise cea.modes",
                s->modes.count, r->modes.freq_hz[r->modes.n - 1], s->modes.f_max_hz);
    if (r->applied_force <= 0 || r->npads < 1 || r->npads > FE_MAX_PADS) return;
    an = sq_v3_norm(s->axis_dir);
    for (d = 0; d < 3; d++) a[d] = an > 0 ? s->axis_dir[d] / an : 0;
    for (p = 0; p < r->npads; p++) { /* each pad's face: the centroid of its pairs' slave nodes */
        ax[p] = push[p] = 0;
        has_push[p] = 0;
        for (d = 0; d < 3; d++) cen[p][d] = 0;
        for (i = 0; i < r->pad_np[p]; i++)
            for (d = 0; d < 3; d++) cen[p][d] += m->x[3 * r->cs.pairs[r->pad_first[p] + i].slave + d] / r->pad_np[p];
    }
    for (i = 0; i < r->njcs; i++) {
        const fe_contact_set *j = &r->jcs[i];
        const char *name = r->jcs_joint[i] >= 0 ? s->joints[r->jcs_joint[i]].name : "";
        int k;
        if (name && (!strcmp(name, "piston") || !strcmp(name, "fingers")) && j->np > 0) {
            double c[3] = {0, 0, 0};
            for (k = 0; k < j->np; k++)
                for (d = 0; d < 3; d++) c[d] += m->x[3 * j->pairs[k].slave + d] / j->np;
            p = nearest_pad((const double(*)[3])cen, r->npads, c);
            push[p] += r->joint_stats[i].normal_force;
            has_push[p] = 1;
        } else if (name && !strcmp(name, "ears")) {
            for (k = 0; k < j->np; k++)
                if (r->contact.active[first + k])
                    ax[nearest_pad((const double(*)[3])cen, r->npads, m->x + 3 * j->pairs[k].slave)] +=
                        sq_v3_dot(r->contact.traction[first + k], a);
        }
        first += j->np;
    }
    for (p = 0; p < r->npads; p++) {
        double gap = fabs(r->pad_stats[p].normal_force - push[p]);
        r->pad_ears_axial[p] = fabs(ax[p]);
        if (has_push[p] && fabs(gap - fabs(ax[p])) > 0.01 * r->applied_force)
            sq_warn(&r->warn, SQ_WARN_CHECK, s->pads[p].name,
                    "force balance: the pad carries %.6g N, its piston or fingers press it with %.6g N and its ears "
                    "carry %.6g N axially (%.3g %% of the clamp force %.6g N unexplained)",
                    r->pad_stats[p].normal_force, push[p], fabs(ax[p]),
                    100 * fabs(gap - fabs(ax[p])) / r->applied_force, r->applied_force);
    }
}

/* A mu step's unstable modes kept for the sensitivities: their cmodes indices, right and left
 * modal vectors and denominators. */
typedef struct sens_keep {
    int n, *idx;
    double complex *q;       /* [n * nm] right, then [n * nm] left, then [n] denominators */
} sens_keep;

static int keep_unstable(const fe_cea_run *out, int i, const double complex *q, const double complex *ql,
                         const double complex *den, sens_keep *k, sq_error *err)
{
    int nm = out->modes.n, c, n = 0;
    for (c = 0; c < out->ncmodes[i]; c++) n += out->cmodes[i][c].unstable && out->cmodes[i][c].freq_hz > 0;
    k->n = 0;
    if (n == 0) return SQ_OK;
    k->idx = sq_malloc((size_t)n * sizeof *k->idx);
    k->q = sq_malloc(((2 * (size_t)nm + 1) * (size_t)n) * sizeof *k->q);
    if (!k->idx || !k->q) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (c = 0; c < out->ncmodes[i]; c++) {
        const fe_cea_mode *md = &out->cmodes[i][c];
        if (!(md->unstable && md->freq_hz > 0)) continue;
        k->idx[k->n] = c;
        memcpy(k->q + (size_t)k->n * nm, q + (size_t)md->index * nm, (size_t)nm * sizeof *k->q);
        memcpy(k->q + ((size_t)n + k->n) * nm, ql + (size_t)md->index * nm, (size_t)nm * sizeof *k->q);
        k->q[2 * (size_t)n * nm + k->n] = den[md->index];
        k->n++;
    }
    return SQ_OK;
}

#define SENS_TOP 0.75 /* a mode above this share of the basis' top frequency gets a warning */

/* The sensitivities of the cea.sensitivity_modes fastest-growing tracked modes, each at the mu
 * where it grows fastest (without tracking: the fastest unstable modes, any mu). */
static int sensitivities(fe_cea_study *s, fe_cea_run *out, const sens_keep *kept, const fe_cea_opts *copt,
                         const sq_progress *prog, sq_error *err)
{
    int nm = out->modes.n, i, c, rc = SQ_OK, nbest = 0, b, cap = s->sens_modes < FE_MAX_ENERGY ? s->sens_modes : FE_MAX_ENERGY;
    int best_i[FE_MAX_ENERGY], best_c[FE_MAX_ENERGY], best_id[FE_MAX_ENERGY];
    fe_contact_pair *act = NULL;
    double complex *q = NULL;
    int *sel = NULL;
    if (nm < 1) return SQ_OK;
    for (i = 0; i < s->n_mu; i++) /* each identity's strongest step */
        for (c = 0; c < kept[i].n; c++) {
            const fe_cea_mode *md = &out->cmodes[i][kept[i].idx[c]];
            int id = s->track_modes ? md->id : 0, slot = -1;
            if (id > 0)
                for (b = 0; b < nbest; b++)
                    if (best_id[b] == id) slot = b;
            if (slot >= 0) {
                if (md->real_per_s > out->cmodes[best_i[slot]][kept[best_i[slot]].idx[best_c[slot]]].real_per_s)
                    best_i[slot] = i, best_c[slot] = c;
                continue;
            }
            if (nbest == cap) { /* full: replace the slowest */
                int w = 0;
                for (b = 1; b < nbest; b++)
                    if (out->cmodes[best_i[b]][kept[best_i[b]].idx[best_c[b]]].real_per_s <
                        out->cmodes[best_i[w]][kept[best_i[w]].idx[best_c[w]]].real_per_s)
                        w = b;
                if (md->real_per_s <= out->cmodes[best_i[w]][kept[best_i[w]].idx[best_c[w]]].real_per_s) continue;
                slot = w;
            } else {
                slot = nbest++;
            }
            best_i[slot] = i, best_c[slot] = c, best_id[slot] = id > 0 ? id : -1 - slot;
        }
    if (nbest == 0) {
        fe_chol_free(&out->sens_F); /* nothing to differentiate: the kept factor goes */
        return SQ_OK;
    }
    /* the parameters, the pressed system's factor and the static state's change: only for a run
     * with a mode to differentiate */
    if ((rc = fe_cea_sens_setup(s, out, prog, err)) != SQ_OK) return rc;
    for (b = 0; b < nbest; b++) { /* a mode near the basis' top leans on the modes just beyond it */
        const fe_cea_mode *md = &out->cmodes[best_i[b]][kept[best_i[b]].idx[best_c[b]]];
        double top = out->modes.freq_hz[nm - 1];
        if (md->freq_hz > SENS_TOP * top)
            sq_warn(&out->warn, SQ_WARN_CHECK, "sensitivities",
                    "the %.0f Hz mode (mu %.3g) lies within %.0f %% of the real basis' top (%.0f Hz), where slopes "
                    "against full re-analyses were off by up to 2.5 %% (disc-pad benchmark; 0.03 %% below half the top): "
                    "raise cea.f_max_hz and cea.modes to about %.0f Hz to trust them", md->freq_hz, s->mu[best_i[b]], 100 * (1 - SENS_TOP),
                    top, md->freq_hz / SENS_TOP);
    }
    act = sq_malloc((size_t)(out->cs.np ? out->cs.np : 1) * sizeof *act);
    q = sq_malloc((2 * (size_t)nm + 1) * FE_MAX_ENERGY * sizeof *q);
    sel = sq_malloc(FE_MAX_ENERGY * sizeof *sel);
    if (!act || !q || !sel) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (i = 0; i < s->n_mu && rc == SQ_OK; i++) {
        int n = 0, na = operating_pairs(s, out, s->pressure_MPa, s->speed_kmh, act), kn = kept[i].n;
        for (b = 0; b < nbest; b++) /* this step's chosen modes, compacted */
            if (best_i[b] == i) {
                c = best_c[b];
                sel[n] = kept[i].idx[c];
                memcpy(q + (size_t)n * nm, kept[i].q + (size_t)c * nm, (size_t)nm * sizeof *q);
                memcpy(q + ((size_t)FE_MAX_ENERGY + n) * nm, kept[i].q + ((size_t)kn + c) * nm, (size_t)nm * sizeof *q);
                q[2 * (size_t)FE_MAX_ENERGY * nm + n] = kept[i].q[2 * (size_t)kn * nm + c];
                n++;
            }
        if (n > 0)
            rc = fe_cea_sens_mu(s, out, i, n, sel, q, q + (size_t)FE_MAX_ENERGY * nm, q + 2 * (size_t)FE_MAX_ENERGY * nm,
                                act, na, mu_at(s, out, s->mu[i], s->speed_kmh), copt, err);
    }
done:
    sq_free(act);
    sq_free(q);
    sq_free(sel);
    return rc;
}

/* "about 3 s", "about 12 min", "about 2.5 h" */
static void say_duration(double sec, char *buf, size_t n)
{
    if (sec < 90) snprintf(buf, n, "about %.2g s", sec);
    else if (sec < 5400) snprintf(buf, n, "about %.2g min", sec / 60);
    else snprintf(buf, n, "about %.2g h", sec / 3600);
}

/* The complex step's size and its time on this machine (sq_dense_eig_seconds: one dense
 * eigenproblem of order 2 x modes per mu (complex with structural damping), with left and right vectors where modes are tracked or
 * differentiated, and eigenvalues alone per map point) into stage; beyond cea.max_minutes an
 * error, before any of them runs. */
static int complex_budget(const fe_cea_study *s, const fe_cea_run *out, char *stage, size_t nstage, sq_error *err)
{
    int order = 2 * out->modes.n, vectors = s->track_modes || s->sensitivities;
    long npts = s->map ? (long)s->n_mu * s->n_map_p * s->n_map_v : 0;
    int cplx = out->cstruct != NULL; /* structural damping: a complex stiffness */
    double t_mu = sq_dense_eig_seconds(order, vectors, cplx), t_pt = npts ? sq_dense_eig_seconds(order, 0, cplx) : 0, total;
    char when[32];
    if (t_mu < 0 || t_pt < 0) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    total = s->n_mu * t_mu + (double)npts * t_pt;
    say_duration(total, when, sizeof when);
    snprintf(stage, nstage, "complex eigenvalues (%d states, %d mu%s; %s)", order, s->n_mu,
             npts ? " + the map" : "", when);
    if (s->max_minutes > 0 && total > 60 * s->max_minutes)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "cea.max_minutes", NULL, NULL,
                            "the complex step would take %s on this machine (%d mu values%s, %ld map points: dense "
                            "eigenproblems of order %d, %.3g s each): more than cea.max_minutes = %g; raise it (0: no "
                            "limit), or ask for fewer modes (cea.modes, cea.f_max_hz) or map points",
                            when, s->n_mu, vectors ? " with eigenvectors" : "", npts, order, t_mu, s->max_minutes);
    return SQ_OK;
}

/* Appends a map row to *rows (n of cap, doubled as needed). */
static int map_push(double (**rows)[6], int *n, int *cap, const double *row, sq_error *err)
{
    if (*n == *cap) {
        void *p = sq_realloc(*rows, (size_t)(2 * *cap) * sizeof **rows);
        if (!p) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        *rows = p;
        *cap *= 2;
    }
    memcpy((*rows)[*n], row, 6 * sizeof *row);
    (*n)++;
    return SQ_OK;
}

int fe_cea_study_run(fe_cea_study *s, fe_cea_run *out, const sq_progress *prog, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    const fe_dofmap *map;
    fe_cea_opts copt;
    int rc, i;
    double t0 = sq_seconds();
    if ((rc = fe_cea_study_static(s, out, s->start, 1, NULL, prog, err)) != SQ_OK) return rc;
    out->contact_started = s->start != NULL;
    out->seconds[0] = sq_seconds() - t0;
    t0 = sq_seconds();
    map = out->dofs;
    if (s->rim && s->rim[0] && s->tyre_patch >= 0) { /* the road holds the tyre's whole patch for the vibration: what the static
                                 * step's spin hold leaves of it added to the pressed system */
        fe_elprop *pp = &m->prop[m->esec[s->tyre_patch]];
        double keep[36];
        memcpy(keep, pp->K6, sizeof keep);
        for (i = 0; i < 36; i++) pp->K6[i] = s->tyre_patch_K6[i] - keep[i];
        rc = fe_assemble_element_add(out->contact.sys.K, m, map, s->tyre_patch, 1, err);
        memcpy(pp->K6, keep, sizeof keep);
        if (rc != SQ_OK) return rc;
    }
    rc = SQ_WARN_NOT_CONVERGED; /* not yet solved */
    if (s->start_modes && s->start_modes->n > 0 && s->start_modes->nfree == map->nfree && s->ritz_tol > 0) {
        int accepted = 0;
        /* the factor of K - sigma M is the sensitivities' too (their basis' change and static state) */
        if ((rc = fe_modes_ritz(&out->contact.sys, &s->modes, s->start_modes, s->ritz_tol, &out->modes, &accepted,
                                s->sensitivities ? &out->sens_F : NULL, &out->sens_sigma, prog, err)) != SQ_OK)
            goto done;
        out->ritz_residual = 0;
        for (i = 0; i < out->modes.n; i++) out->ritz_residual = fmax(out->ritz_residual, out->modes.residual[i]);
        out->ritz_steps = out->modes.ritz_steps;
        out->modes_method = accepted ? 1 : 2;
        if (!accepted) { /* solve afresh */
            fe_modes_free(&out->modes);
            if (out->sens_F) fe_chol_free(&out->sens_F);
            rc = SQ_WARN_NOT_CONVERGED;
        }
    }
    if (out->modes_method != 1) {
        sq_progress_report(prog, s->modes.method == FE_MODES_METHOD_ARPACK ? "real modes of the pressed system (ARPACK)"
                                                                            : "real modes of the pressed system (block Lanczos)",
                           0.0);
        rc = s->sensitivities ? fe_modes_solve_keep(&out->contact.sys, &s->modes, &out->modes, &out->sens_F,
                                                    &out->sens_sigma, prog, err)
                              : fe_modes_solve(&out->contact.sys, &s->modes, &out->modes, prog, err);
        if (rc < 0) goto done;
    }
    if (rc == SQ_WARN_NOT_CONVERGED)
        sq_warn(&out->warn, rc, "real modes",
                "%s converged %d of the %d modes asked within cea.arpack_max_restarts = %d: the basis "
                "may miss modes (raise cea.arpack_max_restarts or lower cea.modes)",
                s->modes.method == FE_MODES_METHOD_ARPACK ? "ARPACK" : "block Lanczos", out->modes.converged,
                out->modes.requested, s->modes.max_restarts);
    if (out->modes.count_hz > 0 && out->modes.count_inertia != out->modes.count_found)
        sq_warn(&out->warn, SQ_WARN_CHECK, "real modes",
                "the Sturm count of K - w^2 M finds %ld modes below %.1f Hz, the basis holds %ld: %s", out->modes.count_inertia,
                out->modes.count_hz, out->modes.count_found,
                out->modes.count_inertia > out->modes.count_found ? "modes are missing (raise cea.arpack_max_restarts, "
                                                                     "or cea.modes if a repeated mode is cut at the top)"
                                                                   : "a mode is held twice");
    rc = SQ_OK; /* the modes that converged stand; the warning says what is missing */
    out->seconds[1] = sq_seconds() - t0;
    t0 = sq_seconds();
    copt = s->cea; /* the study's damping plus this run's gyroscopic matrix */
    copt.gyro = NULL;
    copt.omega = s->speed_kmh / 3.6 / s->rolling_radius;
    if (s->gyroscopic && out->modes.n > 0) {
        out->gyro = sq_malloc((size_t)out->modes.n * (size_t)out->modes.n * sizeof *out->gyro);
        if (!out->gyro) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
        if ((rc = fe_gyro_modal(m, map, &out->modes, fe_mesh_elset(m, s->disc_elset), s->axis_dir, out->gyro,
                                err)) != SQ_OK) goto done;
        copt.gyro = out->gyro;
    }
    copt.cstruct = NULL;
    if (s->material_damping) { /* the parts' loss factors (fe_cea_structural_modal) */
        if ((rc = fe_cea_structural_modal(m, map, &out->modes, &out->cstruct, &out->keta, err)) != SQ_OK) goto done;
        copt.cstruct = out->cstruct;
    }
    copt.cvisc = NULL;
    if (s->rim && s->rim[0] && s->tyre_patch >= 0 && out->modes.n > 0) { /* the tyre's dashpots */
        const fe_set *sw = fe_mesh_elset(m, "E_TYRE_SIDEWALL");
        double D[36] = {0};
        size_t nn = (size_t)out->modes.n * (size_t)out->modes.n;
        if (!sw || sw->n != 1) { rc = sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "the tyre's sidewall is missing"); goto done; }
        if (!(out->cvisc = sq_calloc(nn, sizeof *out->cvisc))) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
        for (i = 0; i < 6; i++) D[7 * i] = s->tyre.db[i];
        if ((rc = fe_cea_connector_damping_modal(m, map, &out->modes, sw->items[0], D, out->cvisc, err)) != SQ_OK) goto done;
        memset(D, 0, sizeof D);
        D[2 * 6 + 2] = s->tyre.dc_vertical; /* the patch's vertical damping, at the belt's centre (no lever) */
        if ((rc = fe_cea_connector_damping_modal(m, map, &out->modes, s->tyre_patch, D, out->cvisc, err)) != SQ_OK) goto done;
        copt.cvisc = out->cvisc;
    }
    if ((rc = fe_cea_band_modes(s, out, err)) != SQ_OK) goto done;
    out->nmu = s->n_mu;
    {
        size_t nq = 4 * (size_t)(out->modes.n ? out->modes.n : 1) * (size_t)(out->modes.n ? out->modes.n : 1);
        double complex *q = sq_malloc(nq * sizeof *q), *qprev = sq_malloc(nq * sizeof *qprev);
        double complex *ql = s->sensitivities ? sq_malloc(nq * sizeof *ql) : NULL;
        double complex *den = s->sensitivities ? sq_malloc(2 * (size_t)(out->modes.n ? out->modes.n : 1) * sizeof *den) : NULL;
        int next_id = 1;
        sens_keep kept[64];
        sq_meter meter;
        char stage[128];
        memset(kept, 0, sizeof kept);
        if (rc == SQ_OK) rc = complex_budget(s, out, stage, sizeof stage, err);
        if (rc == SQ_OK) sq_meter_start(&meter, prog, stage, s->n_mu, "mu values");
        if (rc == SQ_OK && (!q || !qprev || (s->sensitivities && (!ql || !den))))
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        if (rc == SQ_OK && s->track_modes) rc = fe_cea_track_points(s, out, err);
        for (i = 0; rc == SQ_OK && i < s->n_mu; i++) {
            fe_contact_pair *act = sq_malloc((size_t)out->cs.np * sizeof *act);
            int na;
            double mu_i;
            /* zeroed: without cea.track_modes a mode keeps id 0 (the JSON's mode_id and
             * mac_previous_mu were uninitialised memory then) */
            out->cmodes[i] = sq_calloc(2 * (size_t)(out->modes.n ? out->modes.n : 1), sizeof **out->cmodes);
            if (!act || !out->cmodes[i]) {
                sq_free(act);
                rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                break;
            }
            na = operating_pairs(s, out, s->pressure_MPa, s->speed_kmh, act);
            mu_i = mu_at(s, out, s->mu[i], s->speed_kmh);
            if (s->track_modes || s->sensitivities || s->viewer)
                rc = fe_cea_solve_lr(&out->modes, map, act, na, mu_i, &copt, out->cmodes[i], &out->ncmodes[i], q, ql,
                                     den, err);
            else /* eigenvalues alone: no identities, no shapes */
                rc = fe_cea_solve(&out->modes, map, act, na, mu_i, &copt, out->cmodes[i], &out->ncmodes[i], err);
            if (rc == SQ_OK && s->track_modes) rc = fe_cea_track_mu(s, out, i, q, qprev, &next_id, err);
            if (rc == SQ_OK && s->track_modes) rc = fe_cea_energy_mu(s, out, i, q, act, na, mu_i, err);
            if (rc == SQ_OK) rc = fe_cea_view_mu(s, out, i, q, err);
            if (rc == SQ_OK && (s->track_modes || s->sensitivities || s->viewer)) fe_cea_dominant_mu(out, i, q);
            else if (rc == SQ_OK) {
                int k2;
                for (k2 = 0; k2 < out->ncmodes[i]; k2++) out->cmodes[i][k2].real_mode = -1;
            }
            if (rc == SQ_OK && s->sensitivities) rc = keep_unstable(out, i, q, ql, den, &kept[i], err);
            sq_free(act);
            if (rc == SQ_OK) {
                double complex *t = q;
                q = qprev;
                qprev = t;
            }
            sq_meter_step(&meter, i + 1);
        }
        if (rc == SQ_OK) sq_progress_report(prog, "complex eigenvalues", 1.0);
        out->seconds[2] = sq_seconds() - t0;
        t0 = sq_seconds();
        if (rc == SQ_OK && s->sensitivities) rc = sensitivities(s, out, kept, &copt, prog, err);
        for (i = 0; i < 64; i++) {
            sq_free(kept[i].q);
            sq_free(kept[i].idx);
        }
        sq_free(q);
        sq_free(qprev);
        sq_free(ql);
        sq_free(den);
        if (rc != SQ_OK) goto done;
    }
    if (s->vtu_modes > 0) { /* complex shapes of the unstable modes: Phi q, real and imaginary */
        int nm = out->modes.n;
        fe_contact_pair *act = sq_malloc((size_t)out->cs.np * sizeof *act);
        fe_cea_mode *cm = sq_malloc(2 * (size_t)(nm ? nm : 1) * sizeof *cm);
        double complex *q = sq_malloc(4 * (size_t)nm * (size_t)nm * sizeof *q);
        double *re = sq_malloc((size_t)map->nfree * sizeof *re), *im = sq_malloc((size_t)map->nfree * sizeof *im);
        int a, k, ncm;
        if (!act || !cm || !q || !re || !im) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        }
        for (a = 0; rc == SQ_OK && a < s->n_mu; a++) {
            int na = operating_pairs(s, out, s->pressure_MPa, s->speed_kmh, act), kept = 0;
            rc = fe_cea_solve_vectors(&out->modes, map, act, na, mu_at(s, out, s->mu[a], s->speed_kmh), &copt,
                                      cm, &ncm, q, err);
            if (rc != SQ_OK) break;
            out->shape[a] = sq_calloc((size_t)s->vtu_modes * 2 * (size_t)map->nfull, sizeof **out->shape);
            if (!out->shape[a]) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); break; }
            for (k = 0; k < ncm && kept < s->vtu_modes; k++) {
                fe_int f2, i2;
                double *ur, *ui, nrm = 0;
                if (!cm[k].unstable || cm[k].freq_hz <= 0) continue;
                for (f2 = 0; f2 < map->nfree; f2++) {
                    double complex v = 0;
                    for (i2 = 0; i2 < nm; i2++) v += q[(size_t)cm[k].index * nm + i2] * out->modes.phi[(size_t)i2 * map->nfree + f2];
                    re[f2] = creal(v);
                    im[f2] = cimag(v);
                    nrm = fmax(nrm, cabs(v));
                }
                for (f2 = 0; nrm > 0 && f2 < map->nfree; f2++) {
                    re[f2] /= nrm;
                    im[f2] /= nrm;
                }
                ur = out->shape[a] + (size_t)kept * 2 * map->nfull;
                ui = ur + map->nfull;
                fe_expand(map, re, ur);
                fe_expand(map, im, ui);
                for (f2 = 0; f2 < map->nfull; f2++) { /* shapes, not the prescribed offsets */
                    ur[f2] -= map->g[f2];
                    ui[f2] -= map->g[f2];
                }
                out->shape_freq[a][kept] = cm[k].freq_hz;
                out->shape_real[a][kept] = cm[k].real_per_s;
                kept++;
            }
            out->nshape[a] = kept;
        }
        sq_free(act);
        sq_free(cm);
        sq_free(q);
        sq_free(re);
        sq_free(im);
        if (rc != SQ_OK) goto done;
    }
    if (s->map) { /* the stability map: every unstable mode over (mu, p, v), and every mode in the band */
        fe_contact_pair *act = sq_malloc((size_t)out->cs.np * sizeof *act);
        fe_cea_mode *cm = sq_malloc(2 * (size_t)(out->modes.n ? out->modes.n : 1) * sizeof *cm);
        int a, b, c, k, ncm, cap = 1024, capb = 1024;
        sq_meter meter;
        long done_pts = 0;
        out->map = sq_malloc((size_t)cap * sizeof *out->map);
        out->mapband = sq_malloc((size_t)capb * sizeof *out->mapband);
        if (!act || !cm || !out->map || !out->mapband) {
            sq_free(act);
            sq_free(cm);
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        sq_meter_start(&meter, prog, "stability map", (long)s->n_mu * s->n_map_p * s->n_map_v, "points");
        for (a = 0; a < s->n_mu && rc == SQ_OK; a++)
            for (b = 0; b < s->n_map_p && rc == SQ_OK; b++)
                for (c = 0; c < s->n_map_v && rc == SQ_OK; c++) {
                    int na = operating_pairs(s, out, s->map_p[b], s->map_v[c], act);
                    fe_cea_opts o = copt;
                    sq_meter_step(&meter, done_pts++);
                    o.omega = s->map_v[c] / 3.6 / s->rolling_radius;
                    rc = fe_cea_solve(&out->modes, map, act, na, mu_at(s, out, s->mu[a], s->map_v[c]), &o, cm, &ncm, err);
                    for (k = 0; rc == SQ_OK && k < ncm; k++) {
                        const double row[6] = {s->mu[a], s->map_p[b], s->map_v[c], cm[k].freq_hz, cm[k].real_per_s,
                                               cm[k].damping_ratio};
                        if (cm[k].unstable) rc = map_push(&out->map, &out->nmap, &cap, row, err);
                        if (rc == SQ_OK && cm[k].freq_hz >= s->map_band[0] && cm[k].freq_hz <= s->map_band[1])
                            rc = map_push(&out->mapband, &out->nmapband, &capb, row, err);
                    }
                }
        sq_free(act);
        sq_free(cm);
        if (rc != SQ_OK) goto done;
        sq_progress_report(prog, "stability map", 1.0);
    }
    run_checks(s, out);
    out->seconds[3] = sq_seconds() - t0;
    rc = SQ_OK;
done:
    if (rc != SQ_OK) fe_cea_run_free(out);
    return rc;
}

void fe_cea_damping_text(const fe_cea_study *s, const fe_cea_run *r, char *buf, size_t n)
{
    const fe_mesh *m = s->base.mesh;
    size_t k = 0;
    int i, any = 0;
#define PUT(...) (k += (size_t)snprintf(buf + (k < n ? k : n), k < n ? n - k : 0, __VA_ARGS__))
    buf[0] = '\0';
    if (r->cstruct && m) {
        PUT("structural loss factors");
        for (i = 0; i < m->nmat; i++)
            if (m->mat[i].eta > 0) PUT("%s %s %.3g", any++ ? "," : "", m->mat[i].name, m->mat[i].eta);
        for (i = 0; i < s->nlosses; i++) /* the element sets' (elastomer bushes) */
            if (s->losses[i].elset && s->losses[i].eta > 0)
                PUT("%s set %s %.3g", any++ ? "," : "", s->losses[i].elset, s->losses[i].eta);
    }
    if (s->cea.rayleigh_alpha > 0 || s->cea.rayleigh_beta > 0)
        PUT("%sRayleigh alpha %.3g 1/s, beta %.3g s", k ? "; " : "", s->cea.rayleigh_alpha, s->cea.rayleigh_beta);
    if (s->cea.modal_zeta > 0) PUT("%smodal ratio %.3g", k ? "; " : "", s->cea.modal_zeta);
    if (!k) PUT("none (undamped%s)", s->material_damping ? ": no material has a loss factor" : ": damping.material false");
#undef PUT
}

void fe_cea_run_free(fe_cea_run *r)
{
    int i;
    if (!r) return;
    fe_contact_set_free(&r->cs);
    for (i = 0; i < r->njcs; i++) fe_contact_set_free(&r->jcs[i]);
    fe_contact_result_free(&r->contact);
    fe_modes_free(&r->modes);
    for (i = 0; i < 64; i++) {
        sq_free(r->cmodes[i]);
        sq_free(r->shape[i]);
        sq_free(r->sn_k[i]);
        sq_free(r->sn_shape[i]);
        sq_free(r->vw_k[i]);
        sq_free(r->vw_shape[i]);
        sq_free(r->energy[i]);
        sq_free(r->sens[i]);
    }
    sq_free(r->sens_dkn);
    sq_free(r->sens_dN0);
    fe_chol_free(&r->sens_F);
    fe_skin_free(&r->skin);
    sq_free(r->sn_node);
    sq_free(r->sn_w);
    sq_free(r->map);
    sq_free(r->gyro);
    sq_free(r->cstruct);
    sq_free(r->cvisc);
    sq_free(r->mapband);
    sq_free(r->band);
    fe_csc_free(&r->keta);
    fe_dofmap_free(&r->dofs);
    memset(r, 0, sizeof *r);
}
