/* run.c: the minimal-model study -- static modes, the (mu, d) sweep, the critical mu and the
 * transient -- and its JSON result. */
#include "lm.h"

#include <math.h>
#include <string.h>

void lm_result_free(lm_result *res)
{
    if (!res) return;
    sq_free(res->points);
    sq_free(res->tr.t);
    sq_free(res->tr.q);
    sq_free(res->tr.psd_f);
    sq_free(res->tr.psd);
    memset(res, 0, sizeof *res);
}

int lm_run(const lm_config *cfg, lm_result *res, const sq_progress *prog, sq_error *err)
{
    int rc, i, j, nmu, k = 0;
    lm_point p0;
    double d0 = cfg->model == LM_DRUM_SHOE ? cfg->drum.d : 0.0;
    memset(res, 0, sizeof *res);
    if ((rc = lm_point_solve(cfg, 0.0, d0, &p0, err)) != SQ_OK) goto fail;
    for (i = 0; i < p0.n_modes && i < LM_NDOF; i++) res->static_hz[i] = p0.modes[i].freq_hz;
    res->n_static = i;
    nmu = (int)floor((cfg->mu_to - cfg->mu_from) / cfg->mu_step + 1e-9) + 1;
    res->points = sq_calloc((size_t)nmu * (size_t)cfg->n_d, sizeof *res->points);
    if (!res->points) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto fail;
    }
    for (j = 0; j < cfg->n_d; j++)
        for (i = 0; i < nmu; i++) {
            double mu = cfg->mu_from + i * cfg->mu_step;
            if ((rc = lm_point_solve(cfg, mu, cfg->d_list[j], &res->points[k++], err)) != SQ_OK)
                goto fail;
        }
    res->n_points = k;
    sq_progress_report(prog, "CEA sweep", 1.0);
    rc = lm_critical_mu(cfg, d0, cfg->mu_crit_max, 1e-6, &res->critical_mu, &res->critical_hz,
                        err);
    if (rc != SQ_OK) goto fail;
    if (cfg->transient) {
        sq_progress_report(prog, "transient (Dormand-Prince 5(4))", 0.0);
        if ((rc = lm_transient_run(cfg, &res->tr, err)) != SQ_OK) goto fail;
        sq_progress_report(prog, "transient (Dormand-Prince 5(4))", 1.0);
    }
    return SQ_OK;
fail:
    lm_result_free(res);
    return rc;
}

static void modes_json(sq_json *j, const char *key, const lm_mode *m, int n)
{
    int i;
    sq_json_array_begin(j, key);
    for (i = 0; i < n; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_num(j, "freq_hz", m[i].freq_hz);
        sq_json_num(j, "real_per_s", m[i].real_per_s);
        sq_json_num(j, "damping_ratio", m[i].damping_ratio);
        sq_json_bool(j, "unstable", m[i].unstable);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

void lm_result_json(const lm_config *cfg, const lm_result *res, sq_json *j)
{
    int i, drum = cfg->model == LM_DRUM_SHOE;
    sq_json_object_begin(j, NULL);
    sq_json_header(j, "squeal.minimal/1");
    sq_json_str(j, "model", lm_model_names[cfg->model]);
    sq_json_str(j, "damping_ratio_definition", "zeta = -Re(lambda)/|lambda|");
    sq_json_nums(j, "static_modes_hz", res->static_hz, (size_t)res->n_static);
    sq_json_num(j, "critical_mu", res->critical_mu);
    sq_json_num(j, "unstable_mode_hz", res->critical_hz);
    if (drum) sq_json_num(j, "critical_mu_pressure_centre_m", cfg->drum.d);
    sq_json_array_begin(j, "sweep");
    for (i = 0; i < res->n_points; i++) {
        const lm_point *p = &res->points[i];
        sq_json_object_begin(j, NULL);
        sq_json_num(j, "mu", p->mu);
        if (drum) sq_json_num(j, "pressure_centre_m", p->d);
        modes_json(j, "modes", p->modes, p->n_modes);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    if (res->tr.ran) {
        const lm_transient *t = &res->tr;
        sq_json_object_begin(j, "transient");
        sq_json_num(j, "mu", cfg->mu);
        if (drum) sq_json_num(j, "pressure_centre_m", cfg->drum.d);
        sq_json_str(j, "unit", drum ? "rad" : "m");
        sq_json_num(j, "limit_cycle_rad", drum ? t->limit_cycle : NAN);
        if (!drum) sq_json_num(j, "limit_cycle_m", t->limit_cycle);
        sq_json_num(j, "growth_rate_per_s", t->growth_rate);
        sq_json_nums(j, "psd_peaks_hz", t->peaks_hz, (size_t)t->n_peaks);
        sq_json_num(j, "duration_s", t->t[t->n - 1]);
        sq_json_int(j, "samples", (long)t->n);
        sq_json_num(j, "max_contact_velocity_m_per_s", t->max_contact_velocity);
        sq_json_bool(j, "sliding_reversed", t->sliding_reversed);
        sq_json_object_end(j);
    } else {
        sq_json_null(j, "transient");
    }
    sq_json_config(j, "config", lm_config_schema(cfg), cfg);
    sq_json_object_end(j);
}
