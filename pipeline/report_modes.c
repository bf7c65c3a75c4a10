/* report_modes.c: the load cases' complex modes set against the reference case's (straight
 * braking) by MAC of their shapes at the tracking points: which straight-braking mode each
 * turning mode is, and seed 001's squeal criterion -- the modes that are stable in straight
 * braking and unstable when turning.
 *
 * Rule: at each mu of the reference (the cases of a run share the mu list), the case's modes take
 * the identities of the reference's they match one to one, by decreasing MAC >= 0.5 (fe/track.c,
 * the rule along the mu list). A growing mode left over is set against the span of two reference
 * modes (the pair, among its six best single matches, that holds most of its shape): a pair that
 * has coalesced in one case is a combination of two modes that have not in the other. */
#include "pl_impl.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int load(const char *dir, const char *name, pl_shapes *sh, sq_error *err)
{
    char path[4096];
    int rc;
    if ((rc = sq_pathf(path, sizeof path, err, "%s/cases/%s/modes_shapes.bin", dir, name)) != SQ_OK) return rc;
    return pl_shapes_read(path, sh, err);
}

/* How much of shape a lies in the span of b1 and b2 (W-weighted): a^H W B (B^H W B)^-1 B^H W a /
 * (a^H W a), 1 when a is a combination of the two -- what a coalesced pair of one case is of the
 * two modes that merged into it, seen from a case where they have not. */
static double subspace_mac(const float complex *a, const float complex *b1, const float complex *b2, const double *w,
                           size_t n3)
{
    double complex g11 = 0, g12 = 0, g22 = 0, r1 = 0, r2 = 0, det, x1, x2;
    double aa = 0;
    size_t t;
    for (t = 0; t < n3; t++) {
        double complex A = a[t], B1 = b1[t], B2 = b2[t];
        g11 += w[t] * conj(B1) * B1;
        g12 += w[t] * conj(B1) * B2;
        g22 += w[t] * conj(B2) * B2;
        r1 += w[t] * conj(B1) * A;
        r2 += w[t] * conj(B2) * A;
        aa += w[t] * creal(conj(A) * A);
    }
    det = g11 * g22 - g12 * conj(g12);
    if (!(aa > 0) || cabs(det) <= 1e-14 * creal(g11) * creal(g22)) return 0;
    x1 = (g22 * r1 - g12 * r2) / det; /* G^-1 r */
    x2 = (g11 * r2 - conj(g12) * r1) / det;
    return creal(conj(r1) * x1 + conj(r2) * x2) / aa;
}

/* For a mode k of case x at step i without a one-to-one counterpart: the pair of the reference's
 * modes (among the six of highest MAC with it) whose span holds most of its shape; *p1, *p2 and
 * that share, or -1 when the reference has fewer than two modes. */
static double best_pair(const pl_shapes *x, int i, int k, const pl_shapes *r, int j, int *p1, int *p2)
{
    size_t n3 = 3 * (size_t)r->n, t;
    const float complex *a = x->shape[i] + (size_t)k * n3;
    int top[6], nt, q, u, v, nr = r->nmodes[j];
    double best = -1, *m;
    double complex *ad = sq_malloc(2 * n3 * sizeof *ad), *bd;
    *p1 = *p2 = -1;
    m = sq_malloc((size_t)(nr ? nr : 1) * sizeof *m);
    if (!ad || !m) {
        sq_free(ad);
        sq_free(m);
        return -1;
    }
    bd = ad + n3;
    for (t = 0; t < n3; t++) ad[t] = a[t];
    for (q = 0; q < nr; q++) { /* every single match */
        for (t = 0; t < n3; t++) bd[t] = r->shape[j][(size_t)q * n3 + t];
        m[q] = fe_mac(ad, bd, n3, r->w);
    }
    for (nt = 0; nt < 6 && nt < nr; nt++) { /* the six best */
        int b = -1;
        for (q = 0; q < nr; q++)
            if (m[q] >= 0 && (b < 0 || m[q] > m[b])) b = q;
        top[nt] = b;
        m[b] = -1;
    }
    for (u = 0; u < nt; u++)
        for (v = u + 1; v < nt; v++) {
            double sm = subspace_mac(a, r->shape[j] + (size_t)top[u] * n3, r->shape[j] + (size_t)top[v] * n3, r->w, n3);
            if (sm > best) {
                best = sm;
                *p1 = top[u] < top[v] ? top[u] : top[v];
                *p2 = top[u] < top[v] ? top[v] : top[u];
            }
        }
    sq_free(ad);
    sq_free(m);
    return best;
}

/* The reference's mu step of mu (the same value to 1e-12), or -1. */
static int mu_step(const pl_shapes *r, double mu)
{
    int i;
    for (i = 0; i < r->nmu; i++)
        if (fabs(r->mu[i] - mu) <= 1e-12 * fmax(1, fabs(mu))) return i;
    return -1;
}

/* Case c's modes at its step i against the reference's step j: match[k] the reference mode
 * index of c's mode k (-1: none), macs[k] its MAC. */
static int match(const pl_shapes *c, int i, const pl_shapes *r, int j, int *match_k, double *macs, sq_error *err)
{
    int na = r->nmodes[j], nb = c->nmodes[i], k, q, next = 1 << 30, rc;
    double *mac = sq_malloc((size_t)(na ? na : 1) * (size_t)(nb ? nb : 1) * sizeof *mac);
    int *ida = sq_malloc((size_t)(na + nb + 2) * sizeof *ida), *idb;
    if (!mac || !ida) {
        sq_free(mac);
        sq_free(ida);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    idb = ida + na + 1;
    for (q = 0; q < na; q++) ida[q] = q + 1; /* the reference's mode k as k + 1 */
    rc = pl_shapes_mac(r, j, c, i, mac, err);
    if (rc == SQ_OK) rc = fe_track_step(mac, na, nb, r->freq[j], c->freq[i], ida, FE_TRACK_MAC_MIN, idb, macs, &next, err);
    for (k = 0; rc == SQ_OK && k < nb; k++) match_k[k] = idb[k] <= na ? idb[k] - 1 : -1;
    sq_free(mac);
    sq_free(ida);
    return rc;
}

/* The reference's modes that grow in some case at the last mu, strongest first (at most 8): their
 * real part in every case against the steering-wheel angle (tracked_steering.png). grow[c * nq
 * + q]: case c's mode matched to the reference's mode q (NaN: none). */
static int steering_plot(const char *dir, const pl_case *rows, int n, int ref, const pl_shapes *rs, const double *grow,
                         const double *gfreq, int nq, sq_buf *h, sq_error *err)
{
    int pick[8], np = 0, q, c, k, rc = SQ_OK;
    double *x = sq_malloc((16 * (size_t)(n ? n : 1) + (size_t)(nq ? nq : 1)) * sizeof *x), *y, *gq;
    int *order = sq_malloc((size_t)(n ? n : 1) * sizeof *order);
    char title[8][128], path[4096];
    rp_series sr[8];
    if (!x || !order) {
        sq_free(x);
        sq_free(order);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    y = x + 8 * (size_t)n;
    gq = y + 8 * (size_t)n;
    for (q = 0; q < nq; q++) { /* each reference mode's strongest growth over the cases */
        gq[q] = -HUGE_VAL;
        for (c = 0; c < n; c++) {
            double g = grow[(size_t)c * nq + q];
            if (!isnan(g) && pl_grows(gfreq[(size_t)c * nq + q], g)) gq[q] = fmax(gq[q], g);
        }
    }
    for (np = 0; np < 8; np++) { /* the strongest eight */
        int best = -1;
        for (q = 0; q < nq; q++)
            if (gq[q] > -HUGE_VAL && (best < 0 || gq[q] > gq[best])) best = q;
        if (best < 0) break;
        pick[np] = best;
        gq[best] = -HUGE_VAL;
    }
    for (c = 0; c < n; c++) order[c] = c; /* the cases by steering to the right */
    for (c = 1; c < n; c++)
        for (k = c; k > 0 && -rows[order[k]].swa < -rows[order[k - 1]].swa; k--) {
            int t = order[k];
            order[k] = order[k - 1];
            order[k - 1] = t;
        }
    for (k = 0; k < np; k++) {
        for (c = 0; c < n; c++) {
            x[(size_t)k * n + c] = -rows[order[c]].swa;
            y[(size_t)k * n + c] = grow[(size_t)order[c] * nq + pick[k]];
        }
        snprintf(title[k], sizeof title[k], "%s mode %d (%.0f Hz)", rows[ref].name, rs->id[rs->nmu - 1][pick[k]],
                 rs->freq[rs->nmu - 1][pick[k]]);
        sr[k] = (rp_series){title[k], x + (size_t)k * n, y + (size_t)k * n, (size_t)n, 1, "linespoints lw 2 pt 7", NULL};
    }
    if (np > 0) {
        char pt[160];
        rp_panel pl;
        snprintf(pt, sizeof pt, "Modes that grow in some case, at mu = %.3g: their real part per case (matched by MAC)",
                 rs->mu[rs->nmu - 1]);
        pl = (rp_panel){pt, "steering-wheel angle, right [deg]", "real part [1/s]", 0, sr, np, 1, 0, NULL};
        if ((rc = sq_path_join(path, sizeof path, dir, "tracked_steering.png", err)) == SQ_OK)
            rc = rp_plot(path, &pl, 1, 900, 500, err);
        if (rc == SQ_OK)
            sq_buf_puts(h, "<img src=\"tracked_steering.png\" alt=\"tracked modes' growth against steering angle\">\n");
    }
    sq_free(x);
    sq_free(order);
    return rc;
}

int pl_report_modes(const char *dir, const pl_case *rows, int n, int ref, int sc, sq_buf *h, sq_error *err)
{
    pl_shapes rs, cs;
    sq_csv csv;
    char path[4096];
    int c, i, k, rc = SQ_OK, listed = 0, have_ref, nq = 0;
    double *grow = NULL, *gfreq = NULL;
    sq_error e2;
    sq_error_clear(&e2);
    memset(&rs, 0, sizeof rs);
    sq_csv_init(&csv, "case,mu,mode_id,freq_hz,real_per_s,unstable,reference_case,reference_mode_id,reference_freq_hz,"
                      "reference_real_per_s,mac");
    have_ref = load(dir, rows[ref].name, &rs, &e2) == SQ_OK;
    sq_buf_printf(h, "<h2>Stable in straight braking, unstable when turning (seed 001's squeal criterion)</h2>\n"
                     "<p class=\"note\">Each case's complex modes matched one to one to those of %s at the same mu by the "
                     "MAC of their shapes at the tracking points (mass-weighted, &ge; 0.5, decreasing MAC first); all "
                     "matches: <a href=\"report_modes.csv\">report_modes.csv</a>.</p>\n", rows[ref].name);
    if (!have_ref) {
        char msg[600];
        sq_buf_printf(h, "<p>No mode shapes of %s to match against (%s).</p>\n", rows[ref].name,
                      sq_error_format(&e2, msg, sizeof msg));
        sq_csv_free(&csv);
        return SQ_OK;
    }
    nq = rs.nmu > 0 ? rs.nmodes[rs.nmu - 1] : 0;
    grow = sq_malloc(2 * (size_t)(n ? n : 1) * (size_t)(nq ? nq : 1) * sizeof *grow);
    if (!grow) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    else gfreq = grow + (size_t)n * (size_t)(nq ? nq : 1);
    for (k = 0; grow && k < n * (nq ? nq : 1); k++) grow[k] = gfreq[k] = NAN;
    for (c = 0; c < n && rc == SQ_OK; c++) {
        int self = c == ref;
        if (!self && load(dir, rows[c].name, &cs, &e2) != SQ_OK) continue; /* a case without shapes: not listed */
        for (i = 0; i < (self ? rs.nmu : cs.nmu) && rc == SQ_OK; i++) {
            const pl_shapes *x = self ? &rs : &cs;
            int j = mu_step(&rs, x->mu[i]), *mk = NULL;
            double *macs = NULL;
            if (j < 0) continue;
            mk = sq_malloc((size_t)(x->nmodes[i] + 1) * sizeof *mk);
            macs = sq_malloc((size_t)(x->nmodes[i] + 1) * sizeof *macs);
            if (!mk || !macs) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            if (rc == SQ_OK) rc = match(x, i, &rs, j, mk, macs, err);
            for (k = 0; rc == SQ_OK && k < x->nmodes[i]; k++) {
                int q = mk[k];
                if (q >= 0 && j == rs.nmu - 1) { /* the last mu: for the plot against steering */
                    grow[(size_t)c * nq + q] = x->real[i][k];
                    gfreq[(size_t)c * nq + q] = x->freq[i][k];
                }
                sq_csv_str(&csv, rows[c].name);
                sq_csv_num(&csv, x->mu[i]);
                sq_csv_num(&csv, x->id[i][k]);
                sq_csv_num(&csv, x->freq[i][k]);
                sq_csv_num(&csv, x->real[i][k]);
                sq_csv_num(&csv, pl_grows(x->freq[i][k], x->real[i][k]));
                sq_csv_str(&csv, rows[ref].name);
                sq_csv_num(&csv, q >= 0 ? rs.id[j][q] : 0);
                sq_csv_num(&csv, q >= 0 ? rs.freq[j][q] : NAN);
                sq_csv_num(&csv, q >= 0 ? rs.real[j][q] : NAN);
                sq_csv_num(&csv, q >= 0 ? macs[k] : NAN);
                sq_csv_endrow(&csv);
                /* the criterion, for the squeal case: growing here, not in the reference */
                if (c == sc && !self && pl_grows(x->freq[i][k], x->real[i][k]) && (q < 0 || !pl_grows(rs.freq[j][q], rs.real[j][q]))) {
                    if (!listed++)
                        sq_buf_printf(h, "<table><tr><th>mu</th><th>%s mode</th><th>frequency [Hz]</th><th>real part [1/s]</th>"
                                         "<th>%s mode</th><th>frequency [Hz]</th><th>real part [1/s]</th><th>MAC</th></tr>\n",
                                      rows[sc].name, rows[ref].name);
                    if (q >= 0)
                        sq_buf_printf(h, "<tr><td>%.3g</td><td>%d</td><td>%.1f</td><td>%+.1f</td><td>%d</td><td>%.1f</td>"
                                         "<td>%+.1f</td><td>%.3f</td></tr>\n", x->mu[i], x->id[i][k], x->freq[i][k],
                                      x->real[i][k], rs.id[j][q], rs.freq[j][q], rs.real[j][q], macs[k]);
                    else {
                        int p1, p2;
                        double sm = best_pair(x, i, k, &rs, j, &p1, &p2);
                        if (sm >= FE_TRACK_MAC_MIN && (pl_grows(rs.freq[j][p1], rs.real[j][p1]) ||
                                                       pl_grows(rs.freq[j][p2], rs.real[j][p2]))) {
                            listed--; /* the merge of modes of which one grows there too: not the criterion */
                            continue;
                        }
                        if (sm >= FE_TRACK_MAC_MIN)
                            sq_buf_printf(h, "<tr><td>%.3g</td><td>%d</td><td>%.1f</td><td>%+.1f</td><td>%d + %d</td>"
                                             "<td>%.1f, %.1f</td><td>%+.1f, %+.1f</td><td>%.3f (span of the two: a merged pair)"
                                             "</td></tr>\n",
                                          x->mu[i], x->id[i][k], x->freq[i][k], x->real[i][k], rs.id[j][p1], rs.id[j][p2],
                                          rs.freq[j][p1], rs.freq[j][p2], rs.real[j][p1], rs.real[j][p2], sm);
                        else
                            sq_buf_printf(h, "<tr><td>%.3g</td><td>%d</td><td>%.1f</td><td>%+.1f</td><td colspan=\"4\">no "
                                             "counterpart (MAC &lt; 0.5 with every mode left, %.2f with the span of any "
                                             "two)</td></tr>\n", x->mu[i], x->id[i][k], x->freq[i][k], x->real[i][k], sm);
                    }
                }
            }
            sq_free(mk);
            sq_free(macs);
        }
        if (!self) pl_shapes_free(&cs);
    }
    if (rc == SQ_OK) {
        if (listed) sq_buf_puts(h, "</table>\n");
        else if (sc != ref)
            sq_buf_printf(h, "<p>None: every mode of %s that grows at some mu has a counterpart in %s that grows there "
                             "too.</p>\n", rows[sc].name, rows[ref].name);
        else sq_buf_puts(h, "<p>The squeal case is the reference: nothing to compare.</p>\n");
        if ((rc = sq_path_join(path, sizeof path, dir, "report_modes.csv", err)) == SQ_OK) rc = sq_csv_write(&csv, path, err);
    }
    if (rc == SQ_OK && n > 1) rc = steering_plot(dir, rows, n, ref, &rs, grow, gfreq, nq, h, err);
    sq_free(grow);
    sq_csv_free(&csv);
    pl_shapes_free(&rs);
    return rc;
}
