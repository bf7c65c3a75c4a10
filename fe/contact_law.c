/* contact_law.c: the pad-disc interface law -- contact pressure against overclosure as a
 * monotone piecewise cubic through the given points (the lining's compressibility curve), its
 * slope and curvature, and the curve made from a measured pressure-strain curve of the pad less
 * the FE lining's own compliance. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int fe_contact_law_init(fe_contact_law *L, sq_error *err)
{
    double del[FE_LAW_MAX], h[FE_LAW_MAX];
    int k, n = L->n;
    if (n < 2 || n > FE_LAW_MAX || L->d[0] != 0 || L->p[0] != 0)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "contact law", NULL, "2 to 32 points from (0, 0)", NULL);
    for (k = 0; k + 1 < n; k++) {
        h[k] = L->d[k + 1] - L->d[k];
        if (!(h[k] > 0) || !(L->p[k + 1] > L->p[k]) || !isfinite(h[k]) || !isfinite(L->p[k + 1]))
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "contact law", NULL, NULL,
                                "point %d (closure %.4g m, pressure %.4g Pa) does not increase on point %d",
                                k + 2, L->d[k + 1], L->p[k + 1], k + 1);
        del[k] = (L->p[k + 1] - L->p[k]) / h[k];
    }
    if (n == 2) {
        L->s[0] = L->s[1] = del[0];
        return SQ_OK;
    }
    for (k = 1; k + 1 < n; k++) { /* Fritsch-Butland weighted harmonic mean (every secant > 0) */
        double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
        L->s[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
    }
    /* ends: the three-point one-sided slope, kept within (0, 3 x secant] (monotone, and a closed
     * point keeps a positive stiffness) */
    L->s[0] = ((2 * h[0] + h[1]) * del[0] - h[0] * del[1]) / (h[0] + h[1]);
    if (!(L->s[0] > 0)) L->s[0] = del[0];
    if (L->s[0] > 3 * del[0]) L->s[0] = 3 * del[0];
    L->s[n - 1] = ((2 * h[n - 2] + h[n - 3]) * del[n - 2] - h[n - 2] * del[n - 3]) / (h[n - 2] + h[n - 3]);
    if (!(L->s[n - 1] > 0)) L->s[n - 1] = del[n - 2];
    if (L->s[n - 1] > 3 * del[n - 2]) L->s[n - 1] = 3 * del[n - 2];
    return SQ_OK;
}

double fe_contact_law_eval(const fe_contact_law *L, double d, double *dp_dd)
{
    int k = 0, n = L->n;
    double h, t, t2, t3;
    if (d <= 0) { /* open, or closing: the first slope (an active point in a Newton step) */
        if (dp_dd) *dp_dd = L->s[0];
        return L->s[0] * d;
    }
    if (d >= L->d[n - 1]) {
        if (dp_dd) *dp_dd = L->s[n - 1];
        return L->p[n - 1] + L->s[n - 1] * (d - L->d[n - 1]);
    }
    while (k + 2 < n && d >= L->d[k + 1]) k++;
    h = L->d[k + 1] - L->d[k];
    t = (d - L->d[k]) / h;
    t2 = t * t;
    t3 = t2 * t;
    if (dp_dd)
        *dp_dd = ((6 * t2 - 6 * t) * L->p[k] + (3 * t2 - 4 * t + 1) * h * L->s[k] + (6 * t - 6 * t2) * L->p[k + 1] +
                  (3 * t2 - 2 * t) * h * L->s[k + 1]) / h;
    return (2 * t3 - 3 * t2 + 1) * L->p[k] + (t3 - 2 * t2 + t) * h * L->s[k] + (3 * t2 - 2 * t3) * L->p[k + 1] +
           (t3 - t2) * h * L->s[k + 1];
}

double fe_contact_law_curvature(const fe_contact_law *L, double d)
{
    int k = 0, n = L->n;
    double h, t;
    if (d <= 0 || d >= L->d[n - 1]) return 0; /* the linear ends */
    while (k + 2 < n && d >= L->d[k + 1]) k++;
    h = L->d[k + 1] - L->d[k];
    t = (d - L->d[k]) / h;
    return ((12 * t - 6) * L->p[k] + (6 * t - 4) * h * L->s[k] + (6 - 12 * t) * L->p[k + 1] +
            (6 * t - 2) * h * L->s[k + 1]) / (h * h);
}

int fe_contact_law_from_strain(const double *p, const double *eps, int n, double h, double E_c,
                               fe_contact_law *L, sq_error *err)
{
    int k, o;
    memset(L, 0, sizeof *L);
    if (n < 1 || !(h > 0) || !(E_c > 0))
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "compressibility curve", NULL,
                            "points, a thickness > 0 and a modulus > 0", NULL);
    o = p[0] > 0; /* the origin, unless given */
    if (n + o > FE_LAW_MAX)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "compressibility curve", NULL, "at most 31 points", NULL);
    if (!o && eps[0] != 0)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "compressibility curve", NULL, NULL,
                            "at zero pressure the strain must be 0 (it is %.4g)", eps[0]);
    L->n = n + o;
    for (k = 0; k < n; k++) {
        double prev_p = k + o > 0 ? L->p[k + o - 1] : 0, prev_d = k + o > 0 ? L->d[k + o - 1] : 0;
        double prev_e = k > 0 ? eps[k - 1] : 0;
        L->p[k + o] = p[k];
        L->d[k + o] = h * (eps[k] - p[k] / E_c);
        if (k + o == 0) continue;
        if (!(p[k] > prev_p))
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "compressibility curve", NULL, NULL,
                                "pressure %d (%.4g Pa) does not increase", k + 1, p[k]);
        if (!(L->d[k + o] > prev_d))
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "compressibility curve", NULL, NULL,
                                "between %.4g and %.4g MPa the curve is stiffer (secant %.4g GPa) than the FE "
                                "lining's through-thickness modulus %.4g GPa: the interface would need a negative "
                                "compliance (lower the lining's modulus or check the curve)",
                                prev_p * 1e-6, p[k] * 1e-6, (p[k] - prev_p) / (eps[k] - prev_e) * 1e-9,
                                E_c * 1e-9);
    }
    return fe_contact_law_init(L, err);
}
