/* report.c: the report of `squeal run` (and `squeal compare`), built only from the cases'
 * case.json files: report.html (self-contained page, images beside it), the tables as CSV, all
 * results as JSON, and the plots (gnuplot PNG): LTR and roll, Sq and contact ratio per pad,
 * unstable modes and knuckle deflection angles against steering angle. */
#define _POSIX_C_SOURCE 200809L
#include "pl_impl.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the case the seed calls the squeal case: the largest steering angle, measured loads first */
static int squeal_case(const pl_case *rows, int n)
{
    int i, best = 0;
    for (i = 1; i < n; i++) {
        double a = fabs(rows[i].swa), b = fabs(rows[best].swa);
        if (a > b + 1e-9 || (fabs(a - b) <= 1e-9 && rows[i].measured && !rows[best].measured)) best = i;
    }
    return best;
}

/* the unstable mode of row nearest the band centre at mu index m (-1: none) */
static int nearest_in_band(const pl_case *r, int m, const double band[2])
{
    double c = 0.5 * (band[0] + band[1]), bd = HUGE_VAL;
    int k, best = -1;
    for (k = 0; k < r->nun[m]; k++)
        if (fabs(r->un[m][k][0] - c) < bd) {
            bd = fabs(r->un[m][k][0] - c);
            best = k;
        }
    return best;
}

/* the straight-braking case: steering angle 0 with the model's loads (else any at 0), or -1 */
static int straight_case(const pl_case *rows, int n)
{
    int i, best = -1;
    for (i = 0; i < n; i++)
        if (fabs(rows[i].swa) < 1e-9 && (best < 0 || (rows[best].measured && !rows[i].measured))) best = i;
    return best;
}

/* attribution.png: per case with an attribution, the Sq change of each pad that each input
 * makes alone, then the parts' sum and the full change (bars) */
static int attribution_plot(const char *dir, const pl_case *rows, int n, sq_error *err)
{
    char path[4096], (*title)[200] = NULL, (*lab)[PL_MAX_PADS][64] = NULL;
    const char **tics = NULL;
    double *xy = NULL;
    rp_series *sr = NULL;
    rp_panel *pl = NULL;
    rp_categories *ct = NULL;
    int i, k, p, na = 0, q = 0, rc;
    const int per = PL_MAX_PARTS + 2;
    for (i = 0; i < n; i++) na += rows[i].nattr > 0;
    if (na == 0) return SQ_OK;
    xy = sq_malloc((size_t)na * PL_MAX_PADS * 2 * per * sizeof *xy);
    tics = sq_malloc((size_t)na * per * sizeof *tics);
    sr = sq_malloc((size_t)na * PL_MAX_PADS * sizeof *sr);
    pl = sq_malloc((size_t)na * sizeof *pl);
    ct = sq_malloc((size_t)na * sizeof *ct);
    title = sq_malloc((size_t)na * sizeof *title);
    lab = sq_malloc((size_t)na * sizeof *lab);
    if (!xy || !tics || !sr || !pl || !ct || !title || !lab) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (i = 0; i < n; i++) {
        const pl_case *r = &rows[i];
        int nb = r->nattr + 2, np = r->npads;
        if (r->nattr == 0) continue;
        for (k = 0; k < nb; k++) tics[q * per + k] = k < r->nattr ? r->attr_name[k] : k == r->nattr ? "sum of parts" : "full change";
        for (p = 0; p < np; p++) {
            double *x = xy + ((size_t)q * PL_MAX_PADS + p) * 2 * per, *y = x + per;
            for (k = 0; k < nb; k++) {
                x[k] = k + (p - 0.5 * (np - 1)) * 0.8 / np;
                y[k] = r->attr_dsq[k][p];
            }
            snprintf(lab[q][p], sizeof lab[q][p], "%s pad", r->pad[p].name);
            sr[q * PL_MAX_PADS + p] = (rp_series){lab[q][p], x, y, (size_t)nb, 1,
                                                   p == 0 ? "boxes lc rgb '#3b6fb6'" : "boxes lc rgb '#d9822b'", NULL};
        }
        snprintf(title[q], sizeof title[q], "%s against %s: Sq change from each input alone", r->name, r->attr_ref);
        pl[q] = (rp_panel){title[q], "", "Sq change [% of the reference]", 0, &sr[q * PL_MAX_PADS], np, 1, 0, NULL};
        ct[q] = (rp_categories){tics + q * per, nb, 0.8 / (np ? np : 1)};
        q++;
    }
    rc = sq_path_join(path, sizeof path, dir, "attribution.png", err);
    if (rc == SQ_OK) rc = rp_plot_categories(path, pl, ct, na, 1000, 430 * na, err);
done:
    sq_free(xy);
    sq_free(tics);
    sq_free(sr);
    sq_free(pl);
    sq_free(ct);
    sq_free(title);
    sq_free(lab);
    return rc;
}

#define W 32 /* plot columns per case: angle, ltr, roll, sq[4], cr[4], defl[4], dsq[4], tilt[4][2] */

static int plots(const char *dir, const pl_case *rows, int n, sq_error *err)
{
    char path[4096];
    double *x = sq_malloc((size_t)(n ? n : 1) * W * sizeof *x), *buf = NULL;
    rp_series s[8];
    rp_panel pl[3];
    int i, p, rc = SQ_OK, np = rows[0].npads, tot = 0, q = 0, any_mbd = 0;
    char lab[PL_MAX_PADS][2][64];
    if (!x) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    int st = straight_case(rows, n);
    for (i = 0; i < n; i++) { /* columns: angle, ltr, roll, sq[4], cr[4], defl[4], dsq[4], tilt[4][2] */
        double *c = x + W * i;
        c[0] = -rows[i].swa; /* right turns are negative (ISO): plot the angle turned right */
        c[1] = rows[i].ltr;
        c[2] = rows[i].roll_deg;
        for (p = 0; p < PL_MAX_PADS; p++) {
            c[3 + p] = p < rows[i].npads ? 1e-6 * rows[i].pad[p].sq : NAN;
            c[7 + p] = p < rows[i].npads ? rows[i].pad[p].cr : NAN;
        }
        for (p = 0; p < 4; p++) c[11 + p] = 1e3 * rows[i].defl[p];
        for (p = 0; p < PL_MAX_PADS; p++) { /* Sq against straight braking, %; tilts, urad */
            c[15 + p] = st >= 0 && p < rows[i].npads && p < rows[st].npads && rows[st].pad[p].sq > 0
                            ? 100 * (rows[i].pad[p].sq / rows[st].pad[p].sq - 1) : NAN;
            c[19 + 2 * p] = p < rows[i].npads ? 1e6 * rows[i].pad[p].tilt[0] : NAN;
            c[20 + 2 * p] = p < rows[i].npads ? 1e6 * rows[i].pad[p].tilt[1] : NAN;
        }
        any_mbd |= rows[i].from_mbd;
        for (p = 0; p < rows[i].nmu; p++) tot += rows[i].nun[p];
    }
    if (any_mbd) {
        s[0] = (rp_series){"LTR (tyre loads, eq. 3)", x, x + 1, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
        s[1] = (rp_series){"roll angle [deg]", x, x + 2, (size_t)n, W, "linespoints pt 5 lw 2", NULL};
        pl[0] = (rp_panel){"Load transfer ratio against steering angle", "steering-wheel angle, right [deg]", "LTR [-]", 0, &s[0], 1, 1, 0, NULL};
        pl[1] = (rp_panel){"Roll angle (> 0: right side down)", "steering-wheel angle, right [deg]", "roll [deg]", 0, &s[1], 1, 1, 0, NULL};
        if ((rc = sq_path_join(path, sizeof path, dir, "ltr_roll.png", err)) == SQ_OK) rc = rp_plot(path, pl, 2, 900, 800, err);
        if (rc != SQ_OK) goto done;
    }
    for (p = 0; p < np && p < PL_MAX_PADS; p++) {
        snprintf(lab[p][0], sizeof lab[p][0], "Sq %s pad", rows[0].pad[p].name);
        snprintf(lab[p][1], sizeof lab[p][1], "contact ratio %s pad", rows[0].pad[p].name);
        s[p] = (rp_series){lab[p][0], x, x + 3 + p, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
        s[4 + p] = (rp_series){lab[p][1], x, x + 7 + p, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
    }
    pl[0] = (rp_panel){"Pad pressure unevenness Sq against steering angle (seed 001 Fig. 11)", "steering-wheel angle, right [deg]", "Sq [MPa]", 0, s, np, 0, 0, NULL};
    pl[1] = (rp_panel){"Contact ratio", "steering-wheel angle, right [deg]", "closed / nominal area [-]", 0, s + 4, np, 0, 0, NULL};
    if ((rc = sq_path_join(path, sizeof path, dir, "sq.png", err)) == SQ_OK) rc = rp_plot(path, pl, 2, 900, 800, err);
    if (rc != SQ_OK) goto done;
    if (st >= 0) { /* the change from straight braking, per pad */
        char dl[PL_MAX_PADS][64];
        for (p = 0; p < np && p < PL_MAX_PADS; p++) {
            snprintf(dl[p], sizeof dl[p], "%s pad", rows[0].pad[p].name);
            s[p] = (rp_series){dl[p], x, x + 15 + p, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
        }
        pl[0] = (rp_panel){"Sq change from straight braking", "steering-wheel angle, right [deg]", "Sq / Sq(straight) - 1 [%]",
                           0, s, np, 1, 0, NULL};
        if ((rc = sq_path_join(path, sizeof path, dir, "sq_change.png", err)) == SQ_OK) rc = rp_plot(path, pl, 1, 900, 450, err);
        if (rc != SQ_OK) goto done;
    }
    { /* the backplates' tilt against the friction ring under each pad */
        char tl[PL_MAX_PADS][2][64];
        int ns = 0;
        for (p = 0; p < np && p < PL_MAX_PADS && p < 4; p++) {
            snprintf(tl[p][0], sizeof tl[p][0], "%s pad, about the radial axis", rows[0].pad[p].name);
            snprintf(tl[p][1], sizeof tl[p][1], "%s pad, about the tangential axis", rows[0].pad[p].name);
            s[ns++] = (rp_series){tl[p][0], x, x + 19 + 2 * p, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
            s[ns++] = (rp_series){tl[p][1], x, x + 20 + 2 * p, (size_t)n, W, "linespoints pt 5 lw 2 dt 2", NULL};
        }
        pl[0] = (rp_panel){"Backplate tilt relative to the friction ring under the pad (rigid fits of both)",
                           "steering-wheel angle, right [deg]", "relative tilt [urad]", 0, s, ns, 1, 0, NULL};
        if ((rc = sq_path_join(path, sizeof path, dir, "tilt.png", err)) == SQ_OK) rc = rp_plot(path, pl, 1, 900, 500, err);
        if (rc != SQ_OK) goto done;
    }
    {
        static const char *const dn[4] = {"a_x1 (flange vs upper mount, about x)", "a_z1 (about z)",
                                          "a_x2 (flange vs lower mount, about x)", "a_z2 (about z)"};
        for (p = 0; p < 4; p++) s[p] = (rp_series){dn[p], x, x + 11 + p, (size_t)n, W, "linespoints pt 7 lw 2", NULL};
        pl[0] = (rp_panel){"Knuckle deflection angles: outer flange against the bracket mounts (seed 001 Fig. 13)",
                           "steering-wheel angle, right [deg]", "angle [mrad]", 0, s, 4, 1, 0, NULL};
        if ((rc = sq_path_join(path, sizeof path, dir, "deflection.png", err)) == SQ_OK) rc = rp_plot(path, pl, 1, 900, 500, err);
        if (rc != SQ_OK) goto done;
    }
    if ((rc = attribution_plot(dir, rows, n, err)) != SQ_OK) goto done;
    buf = sq_malloc(4 * (size_t)(tot ? tot : 1) * sizeof *buf);
    if (!buf) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (i = 0; i < n; i++)
        for (p = 0; p < rows[i].nmu; p++) {
            int k;
            for (k = 0; k < rows[i].nun[p]; k++, q++) {
                buf[q] = -rows[i].swa;
                buf[tot + q] = rows[i].un[p][k][0];
                buf[2 * tot + q] = rows[i].un[p][k][1];
                buf[3 * tot + q] = rows[i].mu[p];
            }
        }
    s[0] = (rp_series){"unstable modes (all mu)", buf, buf + tot, (size_t)tot, 1, "points pt 7 ps 1 palette", buf + 3 * tot};
    s[1] = (rp_series){"unstable modes (all mu)", buf, buf + 2 * tot, (size_t)tot, 1, "points pt 7 ps 1 palette", buf + 3 * tot};
    pl[0] = (rp_panel){"Unstable modes against steering angle (colour: mu)", "steering-wheel angle, right [deg]", "frequency [Hz]", 0, &s[0], 1, 0, 0, "mu"};
    pl[1] = (rp_panel){"Their real parts (growth rates)", "steering-wheel angle, right [deg]", "real part [1/s]", 0, &s[1], 1, 0, 0, "mu"};
    if ((rc = sq_path_join(path, sizeof path, dir, "unstable.png", err)) == SQ_OK) rc = rp_plot(path, pl, 2, 900, 900, err);
done:
    sq_free(x);
    sq_free(buf);
    return rc;
}

/* the HTML of a CSV file as a table (the seed's Table 2 beside ours) */
static void csv_table(sq_buf *h, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    int first = 1;
    if (!f) {
        sq_buf_printf(h, "<p>(no %s)</p>\n", path);
        return;
    }
    sq_buf_puts(h, "<table>\n");
    while (fgets(line, sizeof line, f)) {
        char *tok, *save = NULL;
        line[strcspn(line, "\r\n")] = 0;
        sq_buf_puts(h, "<tr>");
        for (tok = strtok_r(line, ",", &save); tok; tok = strtok_r(NULL, ",", &save))
            sq_buf_printf(h, first ? "<th>%s</th>" : "<td>%s</td>", tok);
        sq_buf_puts(h, "</tr>\n");
        first = 0;
    }
    sq_buf_puts(h, "</table>\n");
    fclose(f);
}

/* The case's tracked unstable modes over mu (seed 001 Table 5: one row per mode, its frequency
 * and real part at each mu); a merged (coalesced) pair marked with its partner. */
static void tracked_html(sq_buf *h, const pl_case *r)
{
    int t, m;
    sq_buf_printf(h, "<h3>Tracked unstable modes of %s over mu</h3>\n<p class=\"note\">Each row is one complex mode "
                     "followed along the mu list by MAC of its shape (mass-weighted, &ge; 0.5 with the previous mu's); "
                     "frequency [Hz] / real part [1/s], growing ones in bold; &#8904;N: merged (coalesced) with mode N. "
                     "Identities hold within a case.</p>\n",
                  r->name);
    if (r->ntracked == 0) {
        sq_buf_puts(h, "<p>No unstable mode.</p>\n");
        return;
    }
    sq_buf_puts(h, "<table><tr><th>mode</th>");
    for (m = 0; m < r->nmu; m++) sq_buf_printf(h, "<th>mu = %.3g</th>", r->mu[m]);
    sq_buf_puts(h, "</tr>\n");
    for (t = 0; t < r->ntracked; t++) {
        sq_buf_printf(h, "<tr><th>%d</th>", r->tr_id[t]);
        for (m = 0; m < r->nmu; m++) {
            double f = r->tr[t][m][0], re = r->tr[t][m][1];
            if (isnan(f)) {
                sq_buf_puts(h, "<td>-</td>");
                continue;
            }
            sq_buf_printf(h, pl_grows(f, re) ? "<td><b>%.1f / %+.1f</b>" : "<td>%.1f / %+.1f", f, re);
            if (r->tr_coal[t][m]) sq_buf_printf(h, " &#8904;%d", r->tr_coal[t][m]);
            sq_buf_puts(h, "</td>");
        }
        sq_buf_puts(h, "</tr>\n");
    }
    sq_buf_puts(h, "</table>\n");
}

/* The strongest unstable modes of case r: each element set's share of their kinetic and strain
 * energy (energy.png, a panel per mode) and their pads' friction work. */
static int energy_html(const char *dir, const pl_case *r, sq_buf *h, sq_error *err)
{
    static char tics[FE_MAX_ESETS + 1][40];
    const char *tp[FE_MAX_ESETS + 1];
    double x[PL_MAX_ENERGY][2][FE_MAX_ESETS + 1], y[PL_MAX_ENERGY][2][FE_MAX_ESETS + 1];
    char title[PL_MAX_ENERGY][160], path[4096];
    rp_series sr[PL_MAX_ENERGY][2];
    rp_panel pl[PL_MAX_ENERGY];
    rp_categories ct[PL_MAX_ENERGY];
    int np = r->nparts > 0 && r->nparts <= FE_MAX_ESETS ? r->nparts : 0, k, p, nc = np + 1, rc;
    if (r->nenergy == 0 || np == 0) return SQ_OK;
    for (p = 0; p < np; p++) snprintf(tics[p], sizeof tics[p], "%s", r->part[p]);
    snprintf(tics[np], sizeof tics[np], "rest (contact)");
    for (p = 0; p < nc; p++) tp[p] = tics[p];
    for (k = 0; k < r->nenergy && k < PL_MAX_ENERGY; k++) {
        const pl_energy *e = &r->en[k];
        for (p = 0; p < nc; p++) {
            x[k][0][p] = p - 0.2;
            x[k][1][p] = p + 0.2;
            y[k][0][p] = p < np ? e->kin[p] : e->kin_rest;
            y[k][1][p] = p < np ? e->strain[p] : e->strain_rest;
        }
        sr[k][0] = (rp_series){"kinetic", x[k][0], y[k][0], (size_t)nc, 1, "boxes lc rgb '#3b6fb6'", NULL};
        sr[k][1] = (rp_series){"strain", x[k][1], y[k][1], (size_t)nc, 1, "boxes lc rgb '#d9822b'", NULL};
        snprintf(title[k], sizeof title[k], "%s: mode %d, %.0f Hz, %+.1f 1/s at mu = %.3g", r->name, e->id, e->freq, e->real,
                 e->mu);
        pl[k] = (rp_panel){title[k], "", "share of the energy", 0, sr[k], 2, 1, 0, NULL};
        ct[k] = (rp_categories){tp, nc, 0.4};
    }
    if ((rc = sq_path_join(path, sizeof path, dir, "energy.png", err)) != SQ_OK) return rc;
    if ((rc = rp_plot_categories(path, pl, ct, r->nenergy, 1100, 360 * r->nenergy, err)) != SQ_OK) return rc;
    sq_buf_printf(h, "<h3>Where the strongest unstable modes of %s live</h3>\n<p class=\"note\">Each element set's share "
                     "of the mode's kinetic and strain energy (<code>energy.element_sets</code>; the strain the sets do not "
                     "hold is the contact interface's). The friction of each pad does work on the mode each cycle "
                     "(over the mode's energy; positive feeds it), the materials' structural damping takes some back; by the "
                     "energy balance they give the growth rate in the last column, beside the eigenvalue's real part.</p>\n<img src=\"energy.png\" alt=\"energy shares\">\n"
                     "<table><tr><th>mode</th><th>mu</th><th>frequency [Hz]</th><th>real part [1/s]</th>",
                  r->name);
    for (p = 0; p < r->npads; p++) sq_buf_printf(h, "<th>friction work, %s pad</th>", r->pad[p].name);
    sq_buf_puts(h, "<th>structural damping's work</th><th>growth from the works [1/s]</th></tr>\n");
    for (k = 0; k < r->nenergy; k++) {
        const pl_energy *e = &r->en[k];
        sq_buf_printf(h, "<tr><td>%d</td><td>%.3g</td><td>%.1f</td><td>%+.1f</td>", e->id, e->mu, e->freq, e->real);
        for (p = 0; p < r->npads; p++) sq_buf_printf(h, "<td>%+.4f</td>", e->work[p]);
        sq_buf_printf(h, "<td>%+.4f</td><td>%+.1f</td></tr>\n", e->damping_work, e->growth);
    }
    sq_buf_puts(h, "</table>\n");
    return SQ_OK;
}

/* The strongest unstable modes' sensitivities (tornado.png, a panel per mode): the change of the
 * real part a 10 % increase of each parameter gives, the largest first. */
#define TORNADO_BARS 10
static int tornado_html(const char *dir, const pl_case *r, sq_buf *h, sq_error *err)
{
    static char tics[PL_MAX_ENERGY][TORNADO_BARS][72];
    const char *tp[PL_MAX_ENERGY][TORNADO_BARS];
    double x[PL_MAX_ENERGY][2][TORNADO_BARS], y[PL_MAX_ENERGY][2][TORNADO_BARS];
    int order[PL_MAX_ENERGY][TORNADO_BARS], nb[PL_MAX_ENERGY];
    char title[PL_MAX_ENERGY][160], path[4096];
    rp_series sr[PL_MAX_ENERGY][2];
    rp_panel pl[PL_MAX_ENERGY];
    rp_categories ct[PL_MAX_ENERGY];
    int k, p, q, rc, n = r->nsens < PL_MAX_ENERGY ? r->nsens : PL_MAX_ENERGY;
    if (n == 0 || r->nsparam == 0) return SQ_OK;
    for (k = 0; k < n; k++) {
        const pl_sens *e = &r->se[k];
        int used[PL_MAX_SPARAM] = {0};
        for (nb[k] = 0; nb[k] < TORNADO_BARS && nb[k] < r->nsparam; nb[k]++) { /* the largest |change| first */
            int best = -1;
            for (p = 0; p < r->nsparam; p++)
                if (!used[p] && (best < 0 || fabs(e->d_real[p] * e->step[p]) > fabs(e->d_real[best] * e->step[best])))
                    best = p;
            used[best] = 1;
            order[k][nb[k]] = best;
        }
        for (q = 0; q < nb[k]; q++) {
            double d = e->d_real[order[k][q]] * e->step[order[k][q]];
            snprintf(tics[k][q], sizeof tics[k][q], "%s", r->sp[order[k][q]].name);
            tp[k][q] = tics[k][q];
            x[k][0][q] = x[k][1][q] = q;
            y[k][0][q] = d > 0 ? d : 0; /* grows faster: red; slower: blue */
            y[k][1][q] = d < 0 ? d : 0;
        }
        sr[k][0] = (rp_series){"+10 %: grows faster", x[k][0], y[k][0], (size_t)nb[k], 1, "boxes lc rgb '#c0392b'", NULL};
        sr[k][1] = (rp_series){"+10 %: grows slower", x[k][1], y[k][1], (size_t)nb[k], 1, "boxes lc rgb '#3b6fb6'", NULL};
        snprintf(title[k], sizeof title[k], "%s: mode %d, %.0f Hz, %+.1f 1/s at mu = %.3g", r->name, e->id, e->freq, e->real,
                 e->mu);
        pl[k] = (rp_panel){title[k], "", "change of the real part [1/s]", 0, sr[k], 2, 1, 0, NULL};
        ct[k] = (rp_categories){tp[k], nb[k], 0.6};
    }
    if ((rc = sq_path_join(path, sizeof path, dir, "tornado.png", err)) != SQ_OK) return rc;
    if ((rc = rp_plot_categories(path, pl, ct, n, 1100, 380 * n, err)) != SQ_OK) return rc;
    sq_buf_printf(h, "<h3>What moves the strongest unstable modes of %s</h3>\n<p class=\"note\">The change of each "
                     "mode's growth rate (real part) and frequency that a 10 %% increase of a parameter gives, to first "
                     "order (<code>cea.sensitivities</code>: the left and right eigenvectors of the reduced problem, the "
                     "real basis' change and, with a curved lining law, the static contact state's; a factor on a "
                     "joint's stiffness or a part's modulus or density is 1 as built). Not in the slopes: contact points "
                     "opening or starting to slip, the hub bearing's relinearisation, the modal damping ratio's change "
                     "with frequency.</p>\n<img src=\"tornado.png\" alt=\"sensitivities\">\n",
                  r->name);
    for (k = 0; k < n; k++) {
        const pl_sens *e = &r->se[k];
        sq_buf_printf(h, "<table><tr><th>mode %d, %.1f Hz, %+.1f 1/s (mu %.3g): +10 %% of</th><th>real part [1/s]</th>"
                         "<th>frequency [Hz]</th><th>static state in</th></tr>\n",
                      e->id, e->freq, e->real, e->mu);
        for (q = 0; q < nb[k]; q++) {
            int j = order[k][q];
            sq_buf_printf(h, "<tr><td>%s</td><td>%+.2f</td><td>%+.2f</td><td>%s</td></tr>\n", r->sp[j].name,
                          e->d_real[j] * e->step[j], e->d_freq[j] * e->step[j], r->sp[j].statics ? "yes" : "no");
        }
        sq_buf_puts(h, "</table>\n");
    }
    return SQ_OK;
}

/* The case the squeal case is set against: its attribution's reference, else the straight case
 * of the same loads source, else the least steered one (lo). */
static int reference_for(const pl_case *rows, int n, int sc, int lo)
{
    int i;
    for (i = 0; rows[sc].nattr && i < n; i++)
        if (!strcmp(rows[i].name, rows[sc].attr_ref)) return i;
    for (i = 0; i < n; i++)
        if (rows[i].swa == 0 && rows[i].measured == rows[sc].measured) return i;
    return lo;
}

/* text into HTML */
static void html_text(sq_buf *h, const char *t)
{
    for (; *t; t++) {
        if (*t == '<') sq_buf_puts(h, "&lt;");
        else if (*t == '>') sq_buf_puts(h, "&gt;");
        else if (*t == '&') sq_buf_puts(h, "&amp;");
        else sq_buf_append(h, t, 1);
    }
}

/* What the cases' stages warned of (ARPACK's partial convergence, a force balance, a basis that
 * stops short, a corner with another piston), case by case. */
static void warnings_html(sq_buf *h, const pl_case *rows, int n)
{
    int i, k, any = 0;
    for (i = 0; i < n; i++) any += rows[i].warn.n + rows[i].warn.dropped;
    sq_buf_printf(h, "<h2>Warnings</h2>\n<p class=\"note\">%d warning%s in %d case%s (each case's also in its "
                     "<code>case.json</code>, <code>warnings</code>).</p>\n",
                  any, any == 1 ? "" : "s", n, n == 1 ? "" : "s");
    if (!any) return;
    sq_buf_puts(h, "<table><tr><th>case</th><th>where</th><th>what</th></tr>\n");
    for (i = 0; i < n; i++) {
        for (k = 0; k < rows[i].warn.n; k++) {
            sq_buf_puts(h, "<tr><td>");
            html_text(h, rows[i].name);
            sq_buf_puts(h, "</td><td style=\"text-align:left\">");
            html_text(h, rows[i].warn.w[k].where);
            sq_buf_puts(h, "</td><td style=\"text-align:left\">");
            html_text(h, rows[i].warn.w[k].what);
            sq_buf_puts(h, "</td></tr>\n");
        }
        if (rows[i].warn.dropped) sq_buf_printf(h, "<tr><td>%s</td><td></td><td>%d more</td></tr>\n", rows[i].name, rows[i].warn.dropped);
    }
    sq_buf_puts(h, "</table>\n");
}

static const char *css =
    "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
    "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:3px 7px;"
    "text-align:right}th{background:#eee}img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}"
    "h2{border-bottom:2px solid #ccc;margin-top:2em}.note{color:#555}";

int pl_report(const char *dir, const char *config, const char *const *names, int n, const pl_config *pc,
              sq_error *err)
{
    pl_case *rows = sq_calloc((size_t)(n ? n : 1), sizeof *rows);
    sq_buf h, js;
    sq_csv c, u;
    char path[4096];
    int i, p, m, k, rc = SQ_OK, sc, lo = 0;
    if (!rows) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    sq_buf_init(&h);
    sq_buf_init(&js);
    sq_csv_init(&c, "case,steering_wheel_angle_deg,ltr,roll_deg,pad,sq_Pa,mean_pressure_Pa,contact_ratio,normal_force_N,"
                    "centre_tangential_mm,centre_radial_mm,a_x1_rad,a_z1_rad,a_x2_rad,a_z2_rad,tilt_radial_urad,"
                    "tilt_tangential_urad,unstable_pairs");
    sq_csv_init(&u, "case,steering_wheel_angle_deg,mu,freq_hz,real_per_s,damping_ratio");
    sq_buf_printf(&js, "{\"format\": \"squeal.report/1\", \"program\": \"squeal %s\", \"cases\": [\n", SQ_VERSION);
    for (i = 0; i < n; i++) {
        char cd[4096];
        FILE *f;
        if ((rc = sq_pathf(cd, sizeof cd, err, "%s/cases/%s", dir, names[i])) != SQ_OK) goto done;
        if ((rc = pl_case_read(cd, &rows[i], err)) != SQ_OK) goto done;
        if ((rc = sq_pathf(path, sizeof path, err, "%s/case.json", cd)) != SQ_OK) goto done;
        if ((f = fopen(path, "r")) != NULL) { /* all results as JSON: the case files as they are */
            char b[8192];
            size_t got;
            if (i) sq_buf_puts(&js, ",\n");
            while ((got = fread(b, 1, sizeof b, f)) > 0) sq_buf_append(&js, b, got);
            fclose(f);
        }
        for (p = 0; p < rows[i].npads; p++) {
            const pl_case *r = &rows[i];
            sq_csv_str(&c, r->name);
            sq_csv_num(&c, r->swa);
            sq_csv_num(&c, r->ltr);
            sq_csv_num(&c, r->roll_deg);
            sq_csv_str(&c, r->pad[p].name);
            sq_csv_num(&c, r->pad[p].sq);
            sq_csv_num(&c, r->pad[p].mean_p);
            sq_csv_num(&c, r->pad[p].cr);
            sq_csv_num(&c, r->pad[p].fn);
            sq_csv_num(&c, r->pad[p].ct);
            sq_csv_num(&c, r->pad[p].crad);
            for (k = 0; k < 4; k++) sq_csv_num(&c, r->defl[k]);
            for (k = 0; k < 2; k++) sq_csv_num(&c, 1e6 * r->pad[p].tilt[k]);
            for (k = m = 0; m < r->nmu; m++) k += r->nun[m];
            sq_csv_num(&c, k);
            sq_csv_endrow(&c);
        }
        for (m = 0; m < rows[i].nmu; m++)
            for (k = 0; k < rows[i].nun[m]; k++) {
                sq_csv_str(&u, rows[i].name);
                sq_csv_num(&u, rows[i].swa);
                sq_csv_num(&u, rows[i].mu[m]);
                sq_csv_num(&u, rows[i].un[m][k][0]);
                sq_csv_num(&u, rows[i].un[m][k][1]);
                sq_csv_num(&u, rows[i].un[m][k][2]);
                sq_csv_endrow(&u);
            }
        if (fabs(rows[i].swa) < fabs(rows[lo].swa)) lo = i;
    }
    sq_buf_puts(&js, "]}\n");
    if (n == 0) goto done;
    if ((rc = plots(dir, rows, n, err)) != SQ_OK) goto done;
    sc = squeal_case(rows, n);
    sq_buf_printf(&h, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>squeal report</title>\n%s%s</style></head><body>\n", css, pl_viewer_css());
    sq_buf_printf(&h, "<h1>Steering brake squeal: %s</h1>\n<p class=\"note\">squeal %s; config %s; %d load cases; "
                      "FE corner %d DOF; the %s corner; squeal case <b>%s</b>. Tables: "
                      "<a href=\"report_cases.csv\">report_cases.csv</a>, <a href=\"report_unstable.csv\">report_unstable.csv</a>; "
                      "all results: <a href=\"report.json\">report.json</a>; per case: <code>cases/NAME/</code>.</p>\n",
                  config, SQ_VERSION, config, n, rows[0].dof, "FE model's", rows[sc].name);
    sq_buf_puts(&h, "<p class=\"note\">CEA damping: ");
    html_text(&h, rows[0].damping);
    sq_buf_puts(&h, ". Growth rates (real parts) are net of it; <code>damping.material: false</code> in the corner study "
                    "gives the undamped ones.</p>\n");
    { /* what moved with steering, against seed 001's trend */
        const pl_case *a = &rows[lo], *b = &rows[sc];
        int rising = 0, nua = 0, nub = 0;
        sq_buf_puts(&h, "<h2>Summary</h2>\n<ul>\n");
        for (p = 0; p < a->npads && p < b->npads; p++) {
            rising += b->pad[p].sq > a->pad[p].sq;
            sq_buf_printf(&h, "<li>%s pad: Sq %.4g MPa (%s) &rarr; %.4g MPa (%s), %+.1f %%; contact ratio %.3f &rarr; %.3f; "
                              "centre of pressure moves %+.2f mm tangentially, %+.2f mm radially.</li>\n",
                          a->pad[p].name, 1e-6 * a->pad[p].sq, a->name, 1e-6 * b->pad[p].sq, b->name,
                          100 * (b->pad[p].sq - a->pad[p].sq) / a->pad[p].sq, a->pad[p].cr, b->pad[p].cr, b->pad[p].ct - a->pad[p].ct, b->pad[p].crad - a->pad[p].crad);
        }
        sq_buf_printf(&h, "<li>Seed 001 (Fig. 11): Sq rises with the steering angle. From %s to %s it rises on %d of %d pads.</li>\n",
                      a->name, b->name, rising, a->npads);
        { /* the sweep with the vehicle model's loads (no measured ones), if it is not the squeal case */
            int hm = -1;
            for (i = 0; i < n; i++)
                if (!rows[i].measured && i != lo && (hm < 0 || fabs(rows[i].swa) > fabs(rows[hm].swa))) hm = i;
            if (hm >= 0 && hm != sc) {
                sq_buf_printf(&h, "<li>With the vehicle model's loads (%s to %s): Sq", a->name, rows[hm].name);
                for (p = 0; p < a->npads && p < rows[hm].npads; p++)
                    sq_buf_printf(&h, "%s %s %+.2f %%", p ? "," : "", a->pad[p].name, 100 * (rows[hm].pad[p].sq - a->pad[p].sq) / a->pad[p].sq);
                sq_buf_puts(&h, ".</li>\n");
            }
        }
        for (m = 0; m < a->nmu; m++) nua += a->nun[m];
        for (m = 0; m < b->nmu; m++) nub += b->nun[m];
        sq_buf_printf(&h, "<li>Unstable modes over the %d friction coefficients: %d in %s, %d in %s.</li>\n", b->nmu, nua,
                      a->name, nub, b->name);
        {
            double bestf = NAN, bestr = 0, bestmu = 0, c0 = 0.5 * (pc->squeal_band_hz[0] + pc->squeal_band_hz[1]);
            for (m = 0; m < b->nmu; m++) {
                int q = nearest_in_band(b, m, pc->squeal_band_hz);
                if (q >= 0 && (isnan(bestf) || fabs(b->un[m][q][0] - c0) < fabs(bestf - c0))) {
                    bestf = b->un[m][q][0];
                    bestr = b->un[m][q][1];
                    bestmu = b->mu[m];
                }
            }
            if (isnan(bestf))
                sq_buf_printf(&h, "<li>No unstable mode in %s.</li>\n", b->name);
            else
                sq_buf_printf(&h, "<li>Measured squeal band (seed 001: 3289 Hz road test) %.0f&ndash;%.0f Hz: the nearest "
                                  "unstable mode of %s is %.0f Hz (%+.1f 1/s at mu = %.2f), %s the band.</li>\n",
                              pc->squeal_band_hz[0], pc->squeal_band_hz[1], b->name, bestf, bestr, bestmu,
                              bestf >= pc->squeal_band_hz[0] && bestf <= pc->squeal_band_hz[1] ? "inside" : "outside");
        }
        sq_buf_puts(&h, "</ul>\n");
    }
    warnings_html(&h, rows, n);
    sq_buf_puts(&h, "<h2>Vehicle: load transfer and roll</h2>\n");
    if (rows[0].from_mbd) sq_buf_puts(&h, "<img src=\"ltr_roll.png\" alt=\"LTR and roll against steering angle\">\n");
    else sq_buf_puts(&h, "<p>(cases from a bridge file: no vehicle model)</p>\n");
    sq_buf_puts(&h, "<table><tr><th>case</th><th>steering [deg]</th><th>LTR</th><th>LTR (roll)</th><th>roll [deg]</th>");
    for (p = 0; p < rows[0].npads; p++)
        sq_buf_printf(&h, "<th>Sq %s [MPa]</th><th>contact ratio %s</th>", rows[0].pad[p].name, rows[0].pad[p].name);
    sq_buf_puts(&h, "<th>a_x1 [mrad]</th><th>a_z1</th><th>a_x2</th><th>a_z2</th></tr>\n");
    for (i = 0; i < n; i++) {
        const pl_case *r = &rows[i];
        sq_buf_printf(&h, "<tr><td>%s</td><td>%.0f</td><td>%.4f</td><td>%.4f</td><td>%.3f</td>", r->name, r->swa, r->ltr,
                      r->ltr_roll, r->roll_deg);
        for (p = 0; p < r->npads; p++) sq_buf_printf(&h, "<td>%.4f</td><td>%.3f</td>", 1e-6 * r->pad[p].sq, r->pad[p].cr);
        for (k = 0; k < 4; k++) sq_buf_printf(&h, "<td>%.4f</td>", 1e3 * r->defl[k]);
        sq_buf_puts(&h, "</tr>\n");
    }
    sq_buf_puts(&h, "</table>\n<h2>Pad pressure unevenness</h2>\n<img src=\"sq.png\" alt=\"Sq and contact ratio against steering angle\">\n");
    if (straight_case(rows, n) >= 0)
        sq_buf_puts(&h, "<h3>Sq change from straight braking</h3>\n<img src=\"sq_change.png\" alt=\"Sq change from straight braking\">\n");
    { /* what each input does alone */
        int na = 0;
        for (i = 0; i < n; i++) na += rows[i].nattr > 0;
        if (na) {
            sq_buf_puts(&h, "<h2>Attribution: what each input does alone</h2>\n<p class=\"note\">Each input in which a case "
                            "differs from its reference (the hub load's components, each connection point's translation "
                            "and rotation in the knuckle frame, the brake pressure) is put alone on the reference's inputs "
                            "and the static step solved again (<code>cases/NAME/attribution.csv</code>: also the contact "
                            "ratio, centre of pressure and tilt changes). The contact is nonlinear: the parts add up to the "
                            "full change only while the contact state holds; the gap is printed. The FE corner carries "
                            "no body load: the knuckle's turn moves the direction of its weight, a load change bounded "
                            "as given.</p>\n<img src=\"attribution.png\" alt=\"attribution of the Sq change\">\n"
                            "<table><tr><th>case</th><th>reference</th>");
            for (p = 0; p < rows[0].npads; p++)
                sq_buf_printf(&h, "<th>%s: full [%%]</th><th>sum of parts [%%]</th><th>gap [%%]</th>", rows[0].pad[p].name);
            sq_buf_puts(&h, "<th>points changed (full / parts)</th><th>largest input</th><th>gravity turn [mrad] (load bound [N])</th></tr>\n");
            for (i = 0; i < n; i++) {
                const pl_case *r = &rows[i];
                int big = 0, a;
                double bv = -1;
                if (!r->nattr) continue;
                for (a = 0; a < r->nattr; a++) {
                    double v = 0;
                    for (p = 0; p < r->npads; p++) v += fabs(r->attr_dsq[a][p]);
                    if (v > bv) bv = v, big = a;
                }
                sq_buf_printf(&h, "<tr><td>%s</td><td>%s</td>", r->name, r->attr_ref);
                for (p = 0; p < r->npads; p++)
                    sq_buf_printf(&h, "<td>%+.3f</td><td>%+.3f</td><td>%+.3f</td>", r->attr_dsq[r->nattr + 1][p],
                                  r->attr_dsq[r->nattr][p], r->attr_dsq[r->nattr + 2][p]);
                sq_buf_printf(&h, "<td>%d / %d</td><td>%s</td><td>%.3f (%.2g)</td></tr>\n", r->attr_changed[r->nattr + 1],
                              r->attr_changed[r->nattr], r->attr_name[big], r->gravity_mrad, r->gravity_bound_N);
            }
            sq_buf_puts(&h, "</table>\n");
        }
    }
    sq_buf_puts(&h, "<h2>Pad-to-disc relative tilt</h2>\n<p class=\"note\">The backplate's rotation minus that of the friction-ring "
                    "nodes under the pad (least-squares rigid fits of the static solution), about the pad's radial axis (the "
                    "leading/trailing tilt) and its tangential axis (the inner/outer-radius tilt). A relative tilt theta over a "
                    "pad of length L is a misfit of theta L that the lining's compression (about 1.6 um at 1 MPa) must take up.</p>\n"
                    "<img src=\"tilt.png\" alt=\"backplate tilt relative to the ring\">\n<table><tr><th>case</th>");
    for (p = 0; p < rows[0].npads; p++)
        sq_buf_printf(&h, "<th>%s about radial [urad]</th><th>%s about tangential [urad]</th>", rows[0].pad[p].name, rows[0].pad[p].name);
    sq_buf_puts(&h, "</tr>\n");
    for (i = 0; i < n; i++) {
        sq_buf_printf(&h, "<tr><td>%s</td>", rows[i].name);
        for (p = 0; p < rows[i].npads; p++)
            sq_buf_printf(&h, "<td>%.2f</td><td>%.2f</td>", 1e6 * rows[i].pad[p].tilt[0], 1e6 * rows[i].pad[p].tilt[1]);
        sq_buf_puts(&h, "</tr>\n");
    }
    sq_buf_puts(&h, "</table>\n");
    sq_buf_puts(&h, "<h2>Pad pressure maps per steering angle (seed 001 Fig. 10)</h2>\n");
    for (i = 0; i < n; i++) {
        sq_buf_printf(&h, "<h3>%s (%.0f deg)</h3>\n<img src=\"cases/%s/pad_pressure.png\" alt=\"pad pressure, %s\">\n",
                      rows[i].name, rows[i].swa, rows[i].name, rows[i].name);
        if (rows[i].nattr)
            sq_buf_printf(&h, "<p class=\"note\">The change from %s (this case minus %s, node by node):</p>\n"
                              "<img src=\"cases/%s/pad_pressure_change.png\" alt=\"pad pressure change, %s\">\n",
                          rows[i].attr_ref, rows[i].attr_ref, rows[i].name, rows[i].name);
    }
    { /* the 3-D viewer: the cases whose CEA wrote its data (output.viewer) */
        const char **vn = sq_malloc((size_t)n * sizeof *vn), **vs = sq_malloc((size_t)n * sizeof *vs);
        char (*src)[300] = sq_malloc((size_t)n * sizeof *src);
        int nv = 0;
        if (!vn || !vs || !src) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        for (i = 0; rc == SQ_OK && i < n; i++) {
            char full[4400];
            snprintf(src[nv], sizeof src[nv], "cases/%s/viewer_data.js", rows[i].name);
            if (sq_pathf(full, sizeof full, err, "%s/%s", dir, src[nv]) != SQ_OK || access(full, R_OK) != 0) continue;
            vn[nv] = rows[i].name;
            vs[nv] = src[nv];
            nv++;
        }
        if (rc == SQ_OK && nv > 0) {
            sq_buf_puts(&h, "<h2>3-D view: contact pressure and the unstable complex modes</h2>\n<p class=\"note\">The solids' "
                            "outer surface; the pads' faces coloured by the static contact pressure; each unstable mode "
                            "of the case at the chosen &mu; animated as x(t) = x<sub>0</sub> + a Re(&phi; e<sup>i&omega;t</sup>), "
                            "a the slider's per cent of the model's size for the largest component (drag: turn, wheel: "
                            "zoom, right-drag: pan). Data per case: <code>cases/NAME/viewer_data.js</code>.</p>\n");
            pl_viewer_section(&h, vn, vs, nv, "viewer");
        }
        sq_free(vn);
        sq_free(vs);
        sq_free(src);
        if (rc != SQ_OK) goto done;
    }
    sq_buf_puts(&h, "<h2>Unstable modes against steering angle and mu</h2>\n<img src=\"unstable.png\" alt=\"unstable modes\">\n");
    sq_buf_printf(&h, "<h3>At the squeal case %s (seed 001 Table 5 layout): per mu, the unstable mode nearest the "
                      "band %.0f&ndash;%.0f Hz</h3>\n<table><tr><th>mu</th>", rows[sc].name, pc->squeal_band_hz[0],
                  pc->squeal_band_hz[1]);
    for (m = 0; m < rows[sc].nmu; m++) sq_buf_printf(&h, "<th>%.3g</th>", rows[sc].mu[m]);
    {
        static const char *const what[3] = {"frequency [Hz]", "real part [1/s]", "damping ratio"};
        int w;
        for (w = 0; w < 3; w++) {
            sq_buf_printf(&h, "</tr>\n<tr><th>%s</th>", what[w]);
            for (m = 0; m < rows[sc].nmu; m++) {
                int q = nearest_in_band(&rows[sc], m, pc->squeal_band_hz);
                if (q < 0) sq_buf_puts(&h, "<td>-</td>");
                else sq_buf_printf(&h, w == 2 ? "<td>%.4g</td>" : "<td>%.1f</td>", rows[sc].un[m][q][w]);
            }
        }
        sq_buf_puts(&h, "</tr></table>\n");
    }
    tracked_html(&h, &rows[sc]);
    if (lo != sc) tracked_html(&h, &rows[lo]);
    if ((rc = pl_report_modes(dir, rows, n, reference_for(rows, n, sc, lo), sc, &h, err)) != SQ_OK) goto done;
    if ((rc = energy_html(dir, &rows[sc], &h, err)) != SQ_OK) goto done;
    if ((rc = tornado_html(dir, &rows[sc], &h, err)) != SQ_OK) goto done;
    sq_buf_printf(&h, "<h3>Every unstable mode of %s</h3>\n<table><tr><th>mu</th><th>mode</th><th>frequency [Hz]</th>"
                      "<th>real part [1/s]</th><th>damping ratio</th></tr>\n", rows[sc].name);
    for (m = 0; m < rows[sc].nmu; m++)
        for (k = 0; k < rows[sc].nun[m]; k++)
            sq_buf_printf(&h, "<tr><td>%.3g</td><td>%d</td><td>%.1f</td><td>%.1f</td><td>%.4g</td></tr>\n", rows[sc].mu[m],
                          rows[sc].un_id[m][k], rows[sc].un[m][k][0], rows[sc].un[m][k][1], rows[sc].un[m][k][2]);
    sq_buf_puts(&h, "</table>\n<h2>Knuckle deflection angles (seed 001 Fig. 13)</h2>\n"
                    "<p class=\"note\">Rotation of the knuckle's outer flange (the hub bearing seat, coupling wheel_centre) "
                    "relative to the bracket mounts (caliper_mount_upper: a_x1, a_z1; caliper_mount_lower: a_x2, a_z2), "
                    "about the vehicle x and z axes, from the FE corner's static solution.</p>\n"
                    "<img src=\"deflection.png\" alt=\"knuckle deflection angles\">\n");
    sq_buf_printf(&h, "<h2>Connection points at %s (seed 001 Table 2; seed values beside ours)</h2>\n", rows[sc].name);
    if ((rc = sq_pathf(path, sizeof path, err, "%s/cases/%s/table2.csv", dir, rows[sc].name)) != SQ_OK) goto done;
    csv_table(&h, path);
    sq_buf_puts(&h, "</body></html>\n");
    if (h.failed || js.failed) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if ((rc = sq_path_join(path, sizeof path, dir, "report_cases.csv", err)) != SQ_OK || (rc = sq_csv_write(&c, path, err)) != SQ_OK)
        goto done;
    if ((rc = sq_path_join(path, sizeof path, dir, "report_unstable.csv", err)) != SQ_OK || (rc = sq_csv_write(&u, path, err)) != SQ_OK)
        goto done;
    if ((rc = sq_path_join(path, sizeof path, dir, "report.json", err)) != SQ_OK ||
        (rc = sq_file_write_atomic(path, js.data, js.len, err)) != SQ_OK)
        goto done;
    if ((rc = sq_path_join(path, sizeof path, dir, "report.html", err)) == SQ_OK) rc = sq_file_write_atomic(path, h.data, h.len, err);
done:
    sq_buf_free(&h);
    sq_buf_free(&js);
    sq_csv_free(&c);
    sq_csv_free(&u);
    sq_free(rows);
    return rc;
}

/* One row of the comparison: the table's and the CSV's. */
static void compare_row(sq_buf *h, sq_csv *c, const char *what, const char *unit, double a, double b, const char *fmt)
{
    char va[64], vb[64], vd[64], f2[16];
    snprintf(va, sizeof va, fmt, a);
    snprintf(vb, sizeof vb, fmt, b);
    snprintf(f2, sizeof f2, "%%+%s", fmt + 1);
    snprintf(vd, sizeof vd, f2, b - a);
    sq_buf_printf(h, "<tr><th>%s%s%s%s</th><td>%s</td><td>%s</td><td>%s</td></tr>\n", what, *unit ? " [" : "", unit,
                  *unit ? "]" : "", va, vb, vd);
    sq_csv_str(c, what);
    sq_csv_str(c, unit);
    sq_csv_num(c, a);
    sq_csv_num(c, b);
    sq_csv_num(c, b - a);
    sq_csv_endrow(c);
}

int pl_compare(const char *case_a, const char *case_b, const char *label_a, const char *label_b, const char *out,
               sq_error *err)
{
    pl_case *r = sq_calloc(2, sizeof *r);
    const char *cd[2] = {case_a, case_b}, *lb[2] = {label_a, label_b};
    sq_buf h;
    sq_csv c;
    char path[4096], src[4096];
    int i, p, m, k, rc = SQ_OK, png[2] = {0, 0};
    if (!r) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (i = 0; i < 2 && rc == SQ_OK; i++) rc = pl_case_read(cd[i], &r[i], err);
    for (i = 0; i < 2 && rc == SQ_OK; i++) { /* the pressure maps beside the page: it stands alone */
        char name[32];
        if ((rc = sq_path_join(src, sizeof src, cd[i], "pad_pressure.png", err)) != SQ_OK) break;
        if (access(src, R_OK) != 0) continue; /* a case without its map: the page says so */
        snprintf(name, sizeof name, "compare_%c_pad_pressure.png", i ? 'b' : 'a');
        if ((rc = sq_path_join(path, sizeof path, out, name, err)) == SQ_OK) rc = sq_file_copy(src, path, err);
        png[i] = rc == SQ_OK;
    }
    if (rc != SQ_OK) {
        sq_free(r);
        return rc;
    }
    sq_buf_init(&h);
    sq_csv_init(&c, "quantity,unit,a,b,b_minus_a");
    sq_buf_printf(&h, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>squeal compare ");
    html_text(&h, lb[0]);
    sq_buf_puts(&h, " ");
    html_text(&h, lb[1]);
    sq_buf_printf(&h, "</title>\n%s</style></head><body>\n<h1>", css);
    html_text(&h, lb[1]);
    sq_buf_puts(&h, " against ");
    html_text(&h, lb[0]);
    sq_buf_puts(&h, "</h1>\n<p class=\"note\">From the finished cases ");
    html_text(&h, cd[0]);
    sq_buf_puts(&h, " (a) and ");
    html_text(&h, cd[1]);
    sq_buf_puts(&h, " (b); the change is b &minus; a. The same rows: compare.csv. CEA damping: ");
    html_text(&h, r[0].damping);
    if (strcmp(r[0].damping, r[1].damping)) {
        sq_buf_puts(&h, " (a), ");
        html_text(&h, r[1].damping);
        sq_buf_puts(&h, " (b): <b>not the same</b>");
    }
    sq_buf_puts(&h, ".</p>\n<table><tr><th></th><th>");
    for (i = 0; i < 2; i++) {
        html_text(&h, lb[i]);
        sq_buf_printf(&h, " (%.0f deg)</th><th>", r[i].swa);
    }
    sq_buf_puts(&h, "change</th></tr>\n");
    compare_row(&h, &c, "steering-wheel angle", "deg", r[0].swa, r[1].swa, "%.1f");
    compare_row(&h, &c, "LTR", "", r[0].ltr, r[1].ltr, "%.4f");
    compare_row(&h, &c, "roll", "deg", r[0].roll_deg, r[1].roll_deg, "%.3f");
    compare_row(&h, &c, "clamp force", "N", r[0].clamp_force, r[1].clamp_force, "%.1f");
    for (p = 0; p < r[0].npads && p < r[1].npads; p++) {
        static const char *const q[6] = {"Sq", "mean pressure", "contact ratio", "normal force",
                                         "centre of pressure, tangential", "centre of pressure, radial"};
        static const char *const u[6] = {"MPa", "MPa", "", "N", "mm", "mm"};
        double v[6][2];
        for (i = 0; i < 2; i++) {
            v[0][i] = 1e-6 * r[i].pad[p].sq;
            v[1][i] = 1e-6 * r[i].pad[p].mean_p;
            v[2][i] = r[i].pad[p].cr;
            v[3][i] = r[i].pad[p].fn;
            v[4][i] = r[i].pad[p].ct;
            v[5][i] = r[i].pad[p].crad;
        }
        for (k = 0; k < 6; k++) {
            char what[128];
            snprintf(what, sizeof what, "%s pad: %s", r[0].pad[p].name, q[k]);
            compare_row(&h, &c, what, u[k], v[k][0], v[k][1], "%.4g");
        }
    }
    for (k = 0; k < 4; k++) {
        static const char *const d[4] = {"knuckle a_x1", "knuckle a_z1", "knuckle a_x2", "knuckle a_z2"};
        compare_row(&h, &c, d[k], "mrad", 1e3 * r[0].defl[k], 1e3 * r[1].defl[k], "%.4f");
    }
    for (m = 0; m < r[0].nmu && m < r[1].nmu; m++) {
        char what[64];
        snprintf(what, sizeof what, "unstable modes at mu %.3g", r[0].mu[m]);
        compare_row(&h, &c, what, "", r[0].nun[m], r[1].nun[m], "%.0f");
    }
    sq_buf_puts(&h, "</table>\n<h2>Pad pressure maps</h2>\n<table><tr>");
    for (i = 0; i < 2; i++) {
        sq_buf_puts(&h, "<td style=\"text-align:center\">");
        html_text(&h, lb[i]);
        if (png[i]) sq_buf_printf(&h, "<br><img src=\"compare_%c_pad_pressure.png\" alt=\"pressure map %c\"></td>", i ? 'b' : 'a', i ? 'b' : 'a');
        else sq_buf_puts(&h, "<br>(no pad_pressure.png in its case directory)</td>");
    }
    sq_buf_puts(&h, "</tr></table>\n<h2>Unstable modes</h2>\n<table><tr><th>mu</th>");
    for (i = 0; i < 2; i++) {
        sq_buf_puts(&h, "<th>");
        html_text(&h, lb[i]);
        sq_buf_puts(&h, ": frequency [Hz] (real part [1/s])</th>");
    }
    sq_buf_puts(&h, "</tr>\n");
    for (m = 0; m < r[0].nmu; m++) {
        sq_buf_printf(&h, "<tr><td>%.3g</td>", r[0].mu[m]);
        for (i = 0; i < 2; i++) {
            sq_buf_puts(&h, "<td style=\"text-align:left\">");
            for (k = 0; m < r[i].nmu && k < r[i].nun[m]; k++)
                sq_buf_printf(&h, "%.0f (%+.0f) ", r[i].un[m][k][0], r[i].un[m][k][1]);
            sq_buf_puts(&h, "</td>");
        }
        sq_buf_puts(&h, "</tr>\n");
    }
    sq_buf_puts(&h, "</table></body></html>\n");
    if (h.failed || c.buf.failed) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK && (rc = sq_path_join(path, sizeof path, out, "compare.csv", err)) == SQ_OK)
        rc = sq_csv_write(&c, path, err);
    if (rc == SQ_OK && (rc = sq_path_join(path, sizeof path, out, "compare.html", err)) == SQ_OK)
        rc = sq_file_write_atomic(path, h.data, h.len, err);
    sq_buf_free(&h);
    sq_csv_free(&c);
    sq_free(r);
    return rc;
}
