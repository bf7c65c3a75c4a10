/* psd.c: Welch power spectral density with FFTW, and its peaks. The only file that includes
 * FFTW. */
#include "lm.h"

#include <fftw3.h>
#include <math.h>
#include <string.h>

int lm_psd_welch(const double *x, size_t n, double fs, int seg, double **f_out, double **p_out,
                 size_t *n_out, sq_error *err)
{
    size_t L = (size_t)seg, hop = L / 2, nb = L / 2 + 1, nseg = 0, s, k;
    double *w = NULL, *buf = NULL, *f = NULL, *p = NULL, wss = 0;
    fftw_complex *X = NULL;
    fftw_plan plan = NULL;
    int rc = SQ_OK;
    *f_out = *p_out = NULL;
    *n_out = 0;
    if (seg < 16 || (size_t)seg > n || fs <= 0)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "psd", NULL, NULL,
                            "segment of %d samples does not fit a record of %zu", seg, n);
    w = sq_malloc(L * sizeof *w);
    buf = fftw_malloc(L * sizeof *buf);
    X = fftw_malloc(nb * sizeof *X);
    f = sq_malloc(nb * sizeof *f);
    p = sq_calloc(nb, sizeof *p);
    if (!w || !buf || !X || !f || !p) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    plan = fftw_plan_dft_r2c_1d((int)L, buf, X, FFTW_ESTIMATE);
    if (!plan) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "FFTW", NULL, NULL, "no plan");
        goto done;
    }
    for (k = 0; k < L; k++) { /* periodic Hann window */
        w[k] = 0.5 - 0.5 * cos(2 * SQ_PI * (double)k / (double)L);
        wss += w[k] * w[k];
    }
    for (s = 0; s + L <= n; s += hop) {
        double mean = 0;
        for (k = 0; k < L; k++) mean += x[s + k];
        mean /= (double)L;
        for (k = 0; k < L; k++) buf[k] = (x[s + k] - mean) * w[k];
        fftw_execute(plan);
        for (k = 0; k < nb; k++) p[k] += creal(X[k]) * creal(X[k]) + cimag(X[k]) * cimag(X[k]);
        nseg++;
    }
    for (k = 0; k < nb; k++) {
        /* P(f) = 2 |X|^2 / (fs sum w^2), one-sided (no doubling at DC and Nyquist) */
        double scale = (k == 0 || k == nb - 1) ? 1.0 : 2.0;
        p[k] *= scale / (fs * wss * (double)nseg);
        f[k] = (double)k * fs / (double)L;
    }
    *f_out = f;
    *p_out = p;
    *n_out = nb;
    f = p = NULL;
done:
    if (plan) fftw_destroy_plan(plan);
    fftw_free(buf);
    fftw_free(X);
    sq_free(w);
    sq_free(f);
    sq_free(p);
    return rc;
}

int lm_psd_peaks(const double *f, const double *p, size_t n, double *peaks, int max)
{
    const size_t half = 8;
    double pmax = 0, pk[64], fk[64];
    size_t i, j;
    int cnt = 0, a, b;
    for (i = 0; i < n; i++)
        if (p[i] > pmax) pmax = p[i];
    if (pmax <= 0) return 0;
    for (i = 1; i + 1 < n && cnt < 64; i++) {
        int is_max = p[i] > pmax * 1e-6;
        size_t lo = i > half ? i - half : 0, hi = i + half < n ? i + half : n - 1;
        for (j = lo; j <= hi && is_max; j++)
            if (j != i && (p[j] > p[i] || (p[j] == p[i] && j < i))) is_max = 0;
        if (!is_max) continue;
        { /* parabola through log p at i-1, i, i+1 */
            double y0 = log(p[i - 1] > 0 ? p[i - 1] : 1e-300), y1 = log(p[i]),
                   y2 = log(p[i + 1] > 0 ? p[i + 1] : 1e-300), den = y0 - 2 * y1 + y2, dx = 0;
            if (den < 0) dx = 0.5 * (y0 - y2) / den;
            if (dx > 0.5) dx = 0.5;
            if (dx < -0.5) dx = -0.5;
            fk[cnt] = f[i] + dx * (f[1] - f[0]);
            pk[cnt] = p[i];
            cnt++;
        }
    }
    for (a = 1; a < cnt; a++) /* strongest first */
        for (b = a; b > 0 && pk[b] > pk[b - 1]; b--) {
            double t = pk[b]; pk[b] = pk[b - 1]; pk[b - 1] = t;
            t = fk[b]; fk[b] = fk[b - 1]; fk[b - 1] = t;
        }
    if (cnt > max) cnt = max;
    memcpy(peaks, fk, (size_t)cnt * sizeof *peaks);
    return cnt;
}
