/* ods.c: a measured operating deflection shape (ODS) as CSV, matched to a run's tracking points,
 * and its MAC against every complex mode of the run (seed 001 eq. 8 and its 76 % road-test
 * correlation).
 *
 * The CSV: a header line naming the columns, then one row per measured direction:
 *   point     a name (optional)
 *   node      a node label of the mesh (instead of x_m, y_m, z_m)
 *   x_m, y_m, z_m   the point in the mesh's frame, m
 *   direction x, y, z, -x, -y or -z (the mesh's axes)
 *   re, im    the response's real and imaginary parts (any one unit for all rows)
 * Lines starting with '#' are comments. The points and directions are in the measurement's frame,
 * given to the mesh's by a rotation and an origin (pl_frame; none: the mesh's frame); a node's
 * position is the mesh's own, its direction still the measurement's. Each point is matched to the
 * nearest tracking point of the run (output.mode_shape_nodes), its distance reported; the MAC is
 * over the measured directions only, unweighted (a measurement has no mass). */
#include "pl_impl.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { C_POINT, C_NODE, C_X, C_Y, C_Z, C_DIR, C_RE, C_IM, C_N };
static const char *const col_name[C_N] = {"point", "node", "x_m", "y_m", "z_m", "direction", "re", "im"};

void pl_ods_free(pl_ods *o)
{
    if (!o) return;
    sq_free(o->row);
    memset(o, 0, sizeof *o);
}

static char *trim(char *s)
{
    char *e;
    while (isspace((unsigned char)*s)) s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = 0;
    return s;
}

static int cell_error(sq_error *err, const char *path, int line, int col, const char *what, const char *value)
{
    return sq_error_set(err, SQ_ERR_INPUT, path, line, col, NULL, value, NULL, "%s", what);
}

void pl_frame_set(pl_frame *f, const double rot_deg[3], const double origin_m[3])
{
    double ca = cos(rot_deg[0] * SQ_DEG), sa = sin(rot_deg[0] * SQ_DEG), cb = cos(rot_deg[1] * SQ_DEG);
    double sb = sin(rot_deg[1] * SQ_DEG), cc = cos(rot_deg[2] * SQ_DEG), sc = sin(rot_deg[2] * SQ_DEG);
    /* Rz(c) Ry(b) Rx(a) */
    f->R[0] = cc * cb, f->R[1] = cc * sb * sa - sc * ca, f->R[2] = cc * sb * ca + sc * sa;
    f->R[3] = sc * cb, f->R[4] = sc * sb * sa + cc * ca, f->R[5] = sc * sb * ca - cc * sa;
    f->R[6] = -sb, f->R[7] = cb * sa, f->R[8] = cb * ca;
    memcpy(f->t, origin_m, sizeof f->t);
}

int pl_ods_read(const char *path, const pl_shapes *sh, const pl_frame *fr, pl_ods *o, sq_error *err)
{
    const char *why = NULL;
    FILE *f = sq_input_open(path, "r", &why);
    char *line = NULL;
    size_t lcap = 0, llen = 0, bad = 0;
    int ln = 0, at[C_N], have_header = 0, rc = SQ_OK, cap = 0, i, got;
    memset(o, 0, sizeof *o);
    for (i = 0; i < C_N; i++) at[i] = -1;
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    while ((got = sq_read_line(f, &line, &lcap, &llen, &bad)) == 1) {
        char *cell[16], *p = line, *s;
        int nc = 0, c, colpos[16];
        ln++;
        if (bad) {
            rc = sq_control_byte_error(err, path, ln, line, bad);
            goto out;
        }
        s = trim(line);
        if (!*s || *s == '#') continue;
        for (p = s; nc < 16;) { /* split at commas, remembering each cell's column */
            char *comma = strchr(p, ',');
            colpos[nc] = (int)(p - line) + 1;
            if (comma) *comma = 0;
            cell[nc++] = trim(p);
            if (!comma) break;
            p = comma + 1;
        }
        if (!have_header) {
            for (c = 0; c < nc; c++) {
                for (i = 0; i < C_N && strcmp(cell[c], col_name[i]); i++) ;
                if (i == C_N) { rc = cell_error(err, path, ln, colpos[c], "unknown column (point, node, x_m, y_m, z_m, direction, re, im)", cell[c]); goto out; }
                at[i] = c;
            }
            if (at[C_DIR] < 0 || at[C_RE] < 0 || at[C_IM] < 0 || (at[C_NODE] < 0 && (at[C_X] < 0 || at[C_Y] < 0 || at[C_Z] < 0))) {
                rc = cell_error(err, path, ln, 1, "the header needs direction, re, im and node or x_m, y_m, z_m", NULL);
                goto out;
            }
            have_header = 1;
            continue;
        }
        if (o->n == cap) {
            void *np = sq_realloc(o->row, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *o->row);
            if (!np) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL); goto out; }
            o->row = np;
        }
        {
            pl_ods_row *r = &o->row[o->n];
            const char *d;
            char *end;
            double best = HUGE_VAL;
            int q, k;
            memset(r, 0, sizeof *r);
            for (i = 0; i < C_N; i++)
                if (at[i] >= nc) { rc = cell_error(err, path, ln, colpos[nc - 1], "fewer cells than the header", NULL); goto out; }
            snprintf(r->point, sizeof r->point, "%s", at[C_POINT] >= 0 ? cell[at[C_POINT]] : "");
            d = cell[at[C_DIR]];
            r->sign = d[0] == '-' ? -1 : 1;
            if (d[0] == '-' || d[0] == '+') d++;
            if (strlen(d) != 1 || d[0] < 'x' || d[0] > 'z') {
                rc = cell_error(err, path, ln, colpos[at[C_DIR]], "direction: x, y, z, -x, -y or -z", cell[at[C_DIR]]);
                goto out;
            }
            r->dir = d[0] - 'x';
            for (k = 0; k < 3; k++) /* R e_dir: the measured axis in the mesh frame */
                r->u[k] = r->sign * (fr ? fr->R[3 * k + r->dir] : (k == r->dir));
            for (k = 0; k < 2; k++) {
                int cc = at[k ? C_IM : C_RE];
                double v = strtod(cell[cc], &end);
                if (end == cell[cc] || *end || !isfinite(v)) { rc = cell_error(err, path, ln, colpos[cc], "expected a number", cell[cc]); goto out; }
                if (k) r->value = creal(r->value) + I * v;
                else r->value = v;
            }
            if (at[C_NODE] >= 0 && cell[at[C_NODE]][0]) { /* by node label: a tracking point */
                long lab = strtol(cell[at[C_NODE]], &end, 10);
                if (end == cell[at[C_NODE]] || *end) { rc = cell_error(err, path, ln, colpos[at[C_NODE]], "a node label", cell[at[C_NODE]]); goto out; }
                for (q = 0; q < sh->n && sh->label[q] != lab; q++) ;
                if (q == sh->n) {
                    rc = cell_error(err, path, ln, colpos[at[C_NODE]], "not a tracking point of the run (raise output.mode_shape_nodes, or give x_m, y_m, z_m)", cell[at[C_NODE]]);
                    goto out;
                }
                r->at = q;
                r->distance = 0;
                for (k = 0; k < 3; k++) r->x[k] = sh->x[3 * q + k];
            } else {
                double xm[3];
                for (k = 0; k < 3; k++) {
                    int cc = at[C_X + k];
                    xm[k] = strtod(cell[cc], &end);
                    if (end == cell[cc] || *end || !isfinite(xm[k])) { rc = cell_error(err, path, ln, colpos[cc], "expected a coordinate in m", cell[cc]); goto out; }
                }
                for (k = 0; k < 3; k++) /* into the mesh frame */
                    r->x[k] = fr ? fr->R[3 * k] * xm[0] + fr->R[3 * k + 1] * xm[1] + fr->R[3 * k + 2] * xm[2] + fr->t[k] : xm[k];
                for (q = 0; q < sh->n; q++) { /* the nearest tracking point */
                    double dx = sh->x[3 * q] - r->x[0], dy = sh->x[3 * q + 1] - r->x[1], dz = sh->x[3 * q + 2] - r->x[2];
                    double dd = sqrt(dx * dx + dy * dy + dz * dz);
                    if (dd < best) best = dd, r->at = q;
                }
                r->distance = best;
            }
            o->n++;
        }
    }
    if (got == SQ_ERR_NOMEM) rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL);
    else if (ferror(f)) rc = sq_error_set(err, SQ_ERR_IO, path, ln, 0, NULL, NULL, NULL, "read error");
    else if (!have_header) rc = cell_error(err, path, ln, 0, "no header line", NULL);
    else if (o->n == 0) rc = cell_error(err, path, ln, 0, "no measured direction", NULL);
out:
    fclose(f);
    sq_free(line);
    if (rc != SQ_OK) pl_ods_free(o);
    return rc;
}

int pl_ods_mac(const pl_ods *o, const pl_shapes *sh, int i, double *mac, sq_error *err)
{
    double complex *a = sq_malloc(2 * (size_t)o->n * sizeof *a), *b;
    int k, r;
    if (!a) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    b = a + o->n;
    for (r = 0; r < o->n; r++) a[r] = o->row[r].value;
    for (k = 0; k < sh->nmodes[i]; k++) {
        for (r = 0; r < o->n; r++) { /* the mode's motion along the measured direction */
            const float complex *v = sh->shape[i] + (size_t)k * 3 * sh->n + 3 * (size_t)o->row[r].at;
            b[r] = o->row[r].u[0] * (double complex)v[0] + o->row[r].u[1] * (double complex)v[1] +
                   o->row[r].u[2] * (double complex)v[2];
        }
        mac[k] = fe_mac(a, b, (size_t)o->n, NULL);
    }
    sq_free(a);
    return SQ_OK;
}
