/* output.c: the --out files of a minimal-model study: JSON, CSV tables and PNG plots (time
 * history and PSD like seed 000 Figures 6-7, and the root locus against mu). */
#include "lm.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int write_csvs(const char *dir, const lm_config *cfg, const lm_result *res, sq_error *err)
{
    char path[4096];
    sq_csv c;
    int i, k, rc;
    size_t s;
    sq_csv_init(&c, "mu,pressure_centre_m,mode,freq_hz,real_per_s,damping_ratio,unstable,d_real_d_mu_per_s,d_freq_d_mu_hz");
    for (i = 0; i < res->n_points; i++)
        for (k = 0; k < res->points[i].n_modes; k++) {
            const lm_mode *m = &res->points[i].modes[k];
            sq_csv_num(&c, res->points[i].mu);
            sq_csv_num(&c, res->points[i].d);
            sq_csv_num(&c, k + 1);
            sq_csv_num(&c, m->freq_hz);
            sq_csv_num(&c, m->real_per_s);
            sq_csv_num(&c, m->damping_ratio);
            sq_csv_num(&c, m->unstable);
            sq_csv_num(&c, m->d_real);
            sq_csv_num(&c, m->d_freq);
            sq_csv_endrow(&c);
        }
    rc = sq_path_join(path, sizeof path, dir, "minimal_sweep.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    if (rc != SQ_OK || !res->tr.ran) return rc;
    sq_csv_init(&c, cfg->model == LM_DRUM_SHOE ? "t_s,theta1_rad,theta2_rad" : "t_s,x_m,y_m");
    for (s = 0; s < res->tr.n; s++) {
        sq_csv_num(&c, res->tr.t[s]);
        sq_csv_num(&c, res->tr.q[2 * s]);
        sq_csv_num(&c, res->tr.q[2 * s + 1]);
        sq_csv_endrow(&c);
    }
    rc = sq_path_join(path, sizeof path, dir, "minimal_transient.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    if (rc != SQ_OK) return rc;
    sq_csv_init(&c, cfg->model == LM_DRUM_SHOE ? "freq_hz,psd_rad2_per_hz" : "freq_hz,psd_m2_per_hz");
    for (s = 0; s < res->tr.n_psd; s++) {
        sq_csv_num(&c, res->tr.psd_f[s]);
        sq_csv_num(&c, res->tr.psd[s]);
        sq_csv_endrow(&c);
    }
    rc = sq_path_join(path, sizeof path, dir, "minimal_psd.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    return rc;
}

/* Root locus: frequency and real part of each mode against mu, one series per (d, mode). */
static int plot_locus(const char *dir, const lm_config *cfg, const lm_result *res, sq_error *err)
{
    char path[4096], titles[2 * LM_MAX_SWEEP][64];
    int nmu = res->n_points / cfg->n_d, j, k, ns = 0, rc;
    double *buf = sq_malloc((size_t)res->n_points * 3 * LM_NDOF * sizeof *buf);
    rp_series fs[2 * LM_MAX_SWEEP], rs[2 * LM_MAX_SWEEP];
    rp_panel pn[2];
    if (!buf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (j = 0; j < cfg->n_d; j++)
        for (k = 0; k < LM_NDOF; k++) {
            double *x = buf + (size_t)ns * 3 * nmu, *f = x + nmu, *r = f + nmu;
            int i;
            for (i = 0; i < nmu; i++) {
                const lm_point *p = &res->points[j * nmu + i];
                x[i] = p->mu;
                f[i] = k < p->n_modes ? p->modes[k].freq_hz : NAN;
                r[i] = k < p->n_modes ? p->modes[k].real_per_s : NAN;
            }
            if (cfg->model == LM_DRUM_SHOE)
                snprintf(titles[ns], sizeof titles[ns], "mode %d, d = %g m", k + 1, cfg->d_list[j]);
            else
                snprintf(titles[ns], sizeof titles[ns], "mode %d", k + 1);
            fs[ns] = (rp_series){titles[ns], x, f, (size_t)nmu, 1, "linespoints pt 7 ps 0.5", NULL};
            rs[ns] = (rp_series){titles[ns], x, r, (size_t)nmu, 1, "linespoints pt 7 ps 0.5", NULL};
            ns++;
        }
    pn[0] = (rp_panel){"Root locus: frequency against friction coefficient", "friction coefficient mu",
                       "frequency [Hz]", 0, fs, ns, 0, 0, NULL};
    pn[1] = (rp_panel){"Real part (> 0: unstable, squeal)", "friction coefficient mu",
                       "real part [1/s]", 0, rs, ns, 1, 0, NULL};
    rc = sq_path_join(path, sizeof path, dir, "minimal_locus.png", err);
    if (rc == SQ_OK) rc = rp_plot(path, pn, 2, 1000, 900, err);
    sq_free(buf);
    return rc;
}

static int plot_transient(const char *dir, const lm_config *cfg, const lm_result *res,
                          sq_error *err)
{
    char path[4096], title[160];
    const lm_transient *t = &res->tr;
    int drum = cfg->model == LM_DRUM_SHOE, rc;
    rp_series s1[2] = {
        {drum ? "theta1" : "x", t->t, t->q, t->n, 0, "lines lw 1", NULL},
        {drum ? "theta2" : "y", t->t, t->q + 1, t->n, 0, "lines lw 1", NULL},
    };
    rp_series sp = {"PSD of q1 (Welch, Hann)", t->psd_f, t->psd, t->n_psd, 1, "lines lw 1.5", NULL};
    rp_panel p;
    /* x advances by 1 in t[] and by 2 in q[]: plot from copies with a common stride */
    double *q1 = sq_malloc(2 * t->n * sizeof *q1);
    size_t i;
    if (!q1) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (i = 0; i < t->n; i++) {
        q1[i] = t->q[2 * i];
        q1[t->n + i] = t->q[2 * i + 1];
    }
    s1[0].y = q1;
    s1[0].stride = 1;
    s1[1].y = q1 + t->n;
    s1[1].stride = 1;
    if (drum)
        snprintf(title, sizeof title, "Time history, mu = %g, d = %g m (limit cycle %.3g rad)",
                 cfg->mu, cfg->drum.d, t->limit_cycle);
    else
        snprintf(title, sizeof title, "Time history, mu = %g (limit cycle %.3g m)", cfg->mu,
                 t->limit_cycle);
    p = (rp_panel){title, "time [s]", drum ? "rotation [rad]" : "displacement [m]", 0, s1, 2, 0, 0, NULL};
    rc = sq_path_join(path, sizeof path, dir, "minimal_time.png", err);
    if (rc == SQ_OK) rc = rp_plot(path, &p, 1, 1000, 500, err);
    sq_free(q1);
    if (rc != SQ_OK) return rc;
    snprintf(title, sizeof title, "Power spectral density, mu = %g (peak %.0f Hz)", cfg->mu,
             t->n_peaks ? t->peaks_hz[0] : NAN);
    p = (rp_panel){title, "frequency [Hz]", drum ? "PSD [rad^2/Hz]" : "PSD [m^2/Hz]", 1, &sp, 1,
                   0, 0, NULL};
    rc = sq_path_join(path, sizeof path, dir, "minimal_psd.png", err);
    if (rc == SQ_OK) rc = rp_plot(path, &p, 1, 1000, 500, err);
    return rc;
}

int lm_write_outputs(const char *dir, const lm_config *cfg, const lm_result *res,
                     const char *json_text, sq_error *err)
{
    char path[4096];
    int rc;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "minimal.json", err)) != SQ_OK) return rc;
    if ((rc = sq_file_write_atomic(path, json_text, json_text ? strlen(json_text) : 0, err)) !=
        SQ_OK)
        return rc;
    if ((rc = write_csvs(dir, cfg, res, err)) != SQ_OK) return rc;
    if ((rc = plot_locus(dir, cfg, res, err)) != SQ_OK) return rc;
    if (res->tr.ran && (rc = plot_transient(dir, cfg, res, err)) != SQ_OK) return rc;
    return SQ_OK;
}
