/* test_psd.c: Welch PSD against a sine of known frequency and power (Parseval), and its peaks. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#include "lumped/lm.h"

Test(psd, sine_peak_frequency_and_parseval)
{
    const double fs = 10000, f0 = 1234.5, A = 0.3;
    const size_t n = 65536;
    double *x = malloc(n * sizeof *x), *f, *p, var = 0, integral = 0, peaks[8];
    size_t i, m;
    int np;
    for (i = 0; i < n; i++) x[i] = A * sin(2 * SQ_PI * f0 * (double)i / fs) + 0.01 * sin(2 * SQ_PI * 3000.0 * (double)i / fs);
    for (i = 0; i < n; i++) var += x[i] * x[i] / (double)n;
    cr_assert_eq(lm_psd_welch(x, n, fs, 4096, &f, &p, &m, NULL), SQ_OK);
    cr_assert_eq(m, 2049);
    for (i = 0; i < m; i++) integral += p[i] * (f[1] - f[0]);
    /* Parseval: the PSD integrates to the variance (A^2/2 + 0.01^2/2) */
    cr_expect(fabs(integral - var) < 0.01 * var, "integral %g vs variance %g", integral, var);
    np = lm_psd_peaks(f, p, m, peaks, 8);
    cr_assert(np >= 2);
    cr_expect(fabs(peaks[0] - f0) < 0.5 * (f[1] - f[0]), "peak %g", peaks[0]);
    cr_expect(fabs(peaks[1] - 3000.0) < 0.5 * (f[1] - f[0]), "second peak %g", peaks[1]);
    free(x); sq_free(f); sq_free(p);
}

Test(psd, rejects_segment_longer_than_record)
{
    double x[32] = {0}, *f, *p;
    size_t m;
    sq_error e;
    sq_error_clear(&e);
    cr_expect_eq(lm_psd_welch(x, 32, 1000, 64, &f, &p, &m, &e), SQ_ERR_ARG);
    cr_expect_eq(e.status, SQ_ERR_ARG);
}
