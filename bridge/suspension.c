/* suspension.c: the suspension seen from the knuckle (mbd_axle_links) as the versioned text file
 * "squeal.suspension/2" beside the bridge file: per case and side, each of the knuckle's
 * connection points with its position, its motion from the design position, the links' wrench on
 * the knuckle, the link's mass seen there and their tangent stiffness. A strict reader
 * (bridge/README.md); "/1" files (no masses) are read as massless links. */
#include "br.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const link_name[MBD_NLINKS] = {"lca_outer", "tierod_outer", "strut_knuckle"};
static const int link_ndof[MBD_NLINKS] = {3, 3, 6};

static void put_numbers(sq_buf *b, const char *key, const double *v, int n)
{
    int i;
    sq_buf_puts(b, key);
    for (i = 0; i < n; i++) sq_buf_printf(b, " %.17g", v[i]);
    sq_buf_puts(b, "\n");
}

int br_suspension_write(const char *path, const br_suspension *cases, int n, sq_error *err)
{
    sq_buf b;
    int c, s, q, i, rc;
    sq_buf_init(&b);
    sq_buf_puts(&b, "# the suspension seen from the knuckle at each case's equilibrium (squeal mbd, bridge/README.md)\n");
    sq_buf_puts(&b, "format " BR_SUSPENSION_FORMAT "\n");
    sq_buf_printf(&b, "program squeal %s\n", SQ_VERSION);
    sq_buf_puts(&b, "units SI: m rad N N*m; stiffness N/m N/rad N*m/m N*m/rad\n");
    sq_buf_puts(&b, "frame ISO8855-vehicle\n");
    for (c = 0; c < n; c++) {
        const br_suspension *cs = &cases[c];
        sq_buf_printf(&b, "case %s %.17g\n", cs->name, cs->steering_wheel_angle_deg);
        for (s = 0; s < 2; s++) {
            const mbd_links *l = &cs->side[s];
            if (!cs->have[s]) continue;
            sq_buf_printf(&b, "side %s %s\n", s ? "right" : "left", l->flexible ? "flexible" : "rigid");
            put_numbers(&b, "wheel_centre", l->wc, 3);
            put_numbers(&b, "wheel_load", l->load, 6);
            for (q = 0; q < MBD_NLINKS; q++) {
                const mbd_link *k = &l->link[q];
                sq_buf_printf(&b, "link %s %d\n", link_name[q], k->ndof);
                put_numbers(&b, "position", k->x, 3);
                put_numbers(&b, "motion", k->u0, k->ndof);
                put_numbers(&b, "wrench", k->f0, k->ndof);
                put_numbers(&b, "mass", k->M, 9);
                for (i = 0; i < k->ndof; i++) put_numbers(&b, "row", k->K + k->ndof * i, k->ndof);
            }
        }
        sq_buf_puts(&b, "end\n");
    }
    rc = sq_file_write_atomic(path, b.failed ? NULL : b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}

/* ---- the reader ---------------------------------------------------------------------------- */

typedef struct {
    const char *path;
    int ln;
    char *tok[40];
    int col[40], nt;
    sq_error *err;
} reader;

/* Splits line into blank-separated tokens (in place), with their 1-based columns. */
static int split(reader *r, char *line)
{
    char *p = line;
    r->nt = 0;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') *p++ = 0;
        if (!*p) break;
        if (r->nt == 40) return -1;
        r->col[r->nt] = (int)(p - line) + 1;
        r->tok[r->nt++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') p++;
    }
    return r->nt;
}

static int bad(reader *r, int t, const char *expected, const char *what)
{
    int col = t < r->nt ? r->col[t] : (r->nt ? r->col[r->nt - 1] + (int)strlen(r->tok[r->nt - 1]) : 1);
    return sq_error_set(r->err, SQ_ERR_INPUT, r->path, r->ln, col, r->nt ? r->tok[0] : NULL, NULL, expected, "%s",
                        what);
}

/* n numbers after the key, each finite and within +-lim */
static int numbers(reader *r, double *v, int n, double lim, const char *expected)
{
    int i;
    if (r->nt != 1 + n) return bad(r, r->nt < 1 + n ? r->nt : 1 + n, expected, r->nt < 1 + n ? "too few numbers" : "too many numbers");
    for (i = 0; i < n; i++) {
        char *e;
        v[i] = strtod(r->tok[1 + i], &e);
        if (e == r->tok[1 + i] || *e) return bad(r, 1 + i, expected, "not a number");
        if (!isfinite(v[i]) || fabs(v[i]) > lim) return bad(r, 1 + i, expected, "out of range");
    }
    return SQ_OK;
}

/* A link's stiffness: symmetric (to 1e-9 in the scaling by its diagonal's magnitudes). It need
 * not be definite: a preloaded link's tangent is not (the compressed strut pivoting on its top
 * mount: the knuckle's other links hold it). */
static int check_symmetric(reader *r, const char *name, const double *K, int n)
{
    double s[6], dmax = 0;
    int i, j;
    char ent[96];
    for (i = 0; i < n; i++) dmax = fmax(dmax, fabs(K[n * i + i]));
    for (i = 0; i < n; i++) s[i] = 1 / sqrt(K[n * i + i] != 0 ? fabs(K[n * i + i]) : dmax > 0 ? dmax : 1);
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++) {
            double a = K[n * i + j] * s[i] * s[j], b = K[n * j + i] * s[i] * s[j];
            if (!(fabs(a - b) <= 1e-9)) {
                snprintf(ent, sizeof ent, "%s K[%d][%d]", name, j + 1, i + 1);
                return sq_error_set(r->err, SQ_ERR_INPUT, r->path, r->ln, 0, ent, NULL, "a symmetric matrix",
                                    "%.6g against %.6g the other side (tolerance 1e-9 of the diagonals' geometric mean)",
                                    K[n * j + i], K[n * i + j]);
            }
        }
    return SQ_OK;
}

/* A link's mass at its point: symmetric (1e-9 of its trace) and positive semi-definite (no
 * eigenvalue below -1e-12 of the trace). */
static int check_mass(reader *r, const char *name, const double *M)
{
    double A[9], w[3], tr = M[0] + M[4] + M[8];
    int i, j;
    char ent[96];
    for (i = 0; i < 3; i++)
        for (j = 0; j < i; j++)
            if (!(fabs(M[3 * i + j] - M[3 * j + i]) <= 1e-9 * fabs(tr))) {
                snprintf(ent, sizeof ent, "%s mass[%d][%d]", name, j + 1, i + 1);
                return sq_error_set(r->err, SQ_ERR_INPUT, r->path, r->ln, 0, ent, NULL, "a symmetric matrix",
                                    "%.6g against %.6g the other side", M[3 * j + i], M[3 * i + j]);
            }
    memcpy(A, M, sizeof A);
    if (sq_dense_sym_eig(3, A, w, 0, r->err) != SQ_OK) return SQ_ERR_NUMERIC;
    if (!(w[0] >= -1e-12 * fabs(tr))) {
        snprintf(ent, sizeof ent, "%s mass", name);
        return sq_error_set(r->err, SQ_ERR_INPUT, r->path, r->ln, 0, ent, NULL, "a positive semi-definite mass",
                            "an eigenvalue %.6g kg", w[0]);
    }
    return SQ_OK;
}

/* A side's links hold the knuckle: on a rigid knuckle about the wheel centre their stiffness is
 * positive definite (in its diagonal's scaling, every eigenvalue above 1e-12 of the largest). */
static int check_side(reader *r, const mbd_links *l)
{
    double K[36], w[6], s[6];
    int i, j;
    mbd_links_rigid(l, l->wc, K);
    for (i = 0; i < 6; i++) s[i] = K[7 * i] > 0 ? 1 / sqrt(K[7 * i]) : 0;
    for (i = 0; i < 6; i++)
        for (j = 0; j < 6; j++) K[6 * i + j] *= s[i] * s[j];
    if (sq_dense_sym_eig(6, K, w, 0, r->err) != SQ_OK) return SQ_ERR_NUMERIC;
    if (!(w[0] > 1e-12 * w[5]))
        return sq_error_set(r->err, SQ_ERR_INPUT, r->path, r->ln, 0, l->side ? "right" : "left", NULL,
                            "links that hold the knuckle",
                            "the side's links do not hold a rigid knuckle: their stiffness about the wheel centre has the "
                            "scaled eigenvalue %.3g against the largest %.3g (a mechanism, or a link's sign wrong)",
                            w[0], w[5]);
    return SQ_OK;
}

void br_suspension_free(br_suspension **cases)
{
    if (!cases) return;
    sq_free(*cases);
    *cases = NULL;
}

const br_suspension *br_suspension_find(const br_suspension *cases, int n, const char *name)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp(cases[i].name, name)) return &cases[i];
    return NULL;
}

int br_suspension_read(const char *path, br_suspension **cases_out, int *n_out, sq_error *err)
{
    const char *why = NULL;
    FILE *f = sq_input_open(path, "r", &why);
    char *line = NULL;
    size_t cap = 0, len = 0, badc = 0;
    br_suspension *cs = NULL, *cur = NULL;
    mbd_links *side = NULL;
    mbd_link *lk = NULL;
    int n = 0, ncap = 0, rc = SQ_OK, got, have_format = 0, version = 2, have_frame = 0, rows = 0, seen = 0, lmask = 0, stage = 0;
    reader r;
    *cases_out = NULL;
    *n_out = 0;
    memset(&r, 0, sizeof r);
    r.path = path;
    r.err = err;
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    /* stage: 0 between cases, 1 in a case before a side, 2 a side's wheel lines, 3 in a link */
    while ((got = sq_read_line(f, &line, &cap, &len, &badc)) == 1) {
        const char *key;
        r.ln++;
        if (badc) { rc = sq_control_byte_error(err, path, r.ln, line, badc); break; }
        if (line[0] == '#') continue;
        if (split(&r, line) < 0) { rc = bad(&r, 39, NULL, "more than 39 numbers on a line"); break; }
        if (r.nt == 0) continue;
        key = r.tok[0];
        if (!have_format) {
            if (strcmp(key, "format") || r.nt != 2 || strncmp(r.tok[1], "squeal.suspension/", 18)) {
                rc = bad(&r, 0, "format " BR_SUSPENSION_FORMAT, "the first line must name the format");
                break;
            }
            if (!strcmp(r.tok[1], "squeal.suspension/1")) version = 1; /* no masses: the links massless */
            else if (strcmp(r.tok[1], BR_SUSPENSION_FORMAT)) {
                rc = bad(&r, 1, BR_SUSPENSION_FORMAT, "a newer format than this program reads");
                break;
            }
            have_format = 1;
            continue;
        }
        if (stage == 3 && rows < lk->ndof) { /* a link: its position, motion, wrench and rows first */
            int ok = rows < 0 ? !strcmp(key, "position") || !strcmp(key, "motion") || !strcmp(key, "wrench") ||
                                    (version > 1 && !strcmp(key, "mass"))
                              : !strcmp(key, "row");
            if (!ok) {
                rc = bad(&r, 0, rows < 0 ? (version > 1 ? "position, motion, wrench, mass" : "position, motion, wrench") : "row",
                         version > 1 ? "the link is not whole (position, motion, wrench, mass, then a stiffness row per DOF)"
                                     : "the link is not whole (position, motion, wrench, then a stiffness row per DOF)");
                break;
            }
        }
        if (!strcmp(key, "program") || !strcmp(key, "units")) {
            if (stage) { rc = bad(&r, 0, NULL, "a header line inside a case"); break; }
        } else if (!strcmp(key, "frame")) {
            if (r.nt != 2 || strcmp(r.tok[1], "ISO8855-vehicle")) { rc = bad(&r, 1, "frame ISO8855-vehicle", "another frame"); break; }
            have_frame = 1;
        } else if (!strcmp(key, "case")) {
            char *e;
            if (stage) { rc = bad(&r, 0, "end", "a case before the last one's 'end'"); break; }
            if (!have_frame) { rc = bad(&r, 0, "frame ISO8855-vehicle", "a case before the frame line"); break; }
            if (r.nt != 3) { rc = bad(&r, r.nt < 3 ? r.nt : 3, "case NAME STEERING_WHEEL_ANGLE_DEG", "expected a name and an angle"); break; }
            if (strlen(r.tok[1]) > 63 || !(isalnum((unsigned char)r.tok[1][0]) || r.tok[1][0] == '_') ||
                strspn(r.tok[1], "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.+") != strlen(r.tok[1])) {
                rc = bad(&r, 1, "1-63 letters, digits, _ - . + (not starting with . or -)", "not a case name");
                break;
            }
            if (br_suspension_find(cs, n, r.tok[1])) { rc = bad(&r, 1, "a name not used before", "a second case of this name"); break; }
            if (n == ncap) {
                int nc = ncap ? 2 * ncap : 8;
                br_suspension *nb = sq_realloc(cs, (size_t)nc * sizeof *nb);
                if (!nb) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, r.ln, 0, NULL, NULL, NULL, NULL); break; }
                cs = nb;
                ncap = nc;
            }
            cur = &cs[n++];
            memset(cur, 0, sizeof *cur);
            snprintf(cur->name, sizeof cur->name, "%s", r.tok[1]);
            cur->steering_wheel_angle_deg = strtod(r.tok[2], &e);
            if (e == r.tok[2] || *e || !(fabs(cur->steering_wheel_angle_deg) <= 900)) {
                rc = bad(&r, 2, "a steering-wheel angle in [-900, 900] deg", "not an angle");
                break;
            }
            stage = 1;
        } else if (!strcmp(key, "side")) {
            int s;
            if (!stage) { rc = bad(&r, 0, "case", "a side outside a case"); break; }
            if (stage > 1 && lmask != 7) { rc = bad(&r, 0, "link", "a side before the last one's three links"); break; }
            if (r.nt != 3 || (strcmp(r.tok[1], "left") && strcmp(r.tok[1], "right"))) {
                rc = bad(&r, 1, "side left|right rigid|flexible", "not a side");
                break;
            }
            s = !strcmp(r.tok[1], "right");
            if (cur->have[s]) { rc = bad(&r, 1, "each side once in a case", "a second block of this side"); break; }
            if (strcmp(r.tok[2], "rigid") && strcmp(r.tok[2], "flexible")) { rc = bad(&r, 2, "rigid or flexible", "not a link model"); break; }
            cur->have[s] = 1;
            side = &cur->side[s];
            memset(side, 0, sizeof *side);
            side->side = s;
            side->flexible = !strcmp(r.tok[2], "flexible");
            stage = 2;
            seen = lmask = 0;
        } else if (!strcmp(key, "wheel_centre") || !strcmp(key, "wheel_load")) {
            int c = !strcmp(key, "wheel_load");
            if (stage != 2 || lmask) { rc = bad(&r, 0, NULL, "wheel lines belong to a side, before its links"); break; }
            if ((rc = c ? numbers(&r, side->load, 6, 1e6, "Fx Fy Fz Mx My Mz, N and N m (within 1e6)")
                        : numbers(&r, side->wc, 3, 10, "x y z, m (within 10 m)")) != SQ_OK) break;
            seen |= 1 << c;
        } else if (!strcmp(key, "link")) {
            int q;
            if (stage < 2) { rc = bad(&r, 0, "side", "a link outside a side"); break; }
            if (seen != 3) { rc = bad(&r, 0, "wheel_centre, wheel_load", "a link before the side's wheel lines"); break; }
            for (q = 0; q < MBD_NLINKS; q++)
                if (r.nt >= 2 && !strcmp(r.tok[1], link_name[q])) break;
            if (r.nt != 3 || q == MBD_NLINKS) { rc = bad(&r, 1, "link lca_outer|tierod_outer|strut_knuckle NDOF", "not a link"); break; }
            if (lmask & (1 << q)) { rc = bad(&r, 1, "each link once a side", "a second block of this link"); break; }
            if (atoi(r.tok[2]) != link_ndof[q] || strspn(r.tok[2], "0123456789") != strlen(r.tok[2])) {
                rc = bad(&r, 2, link_ndof[q] == 3 ? "3 (a ball joint)" : "6 (the strut clamp)", "the link's DOF count");
                break;
            }
            lmask |= 1 << q;
            lk = &side->link[q];
            memset(lk, 0, sizeof *lk);
            lk->point = q == MBD_LINK_LCA ? MBD_P_LCA_OUTER : q == MBD_LINK_TIEROD ? MBD_P_TIEROD_OUTER : MBD_P_STRUT_KNUCKLE;
            lk->ndof = link_ndof[q];
            stage = 3;
            rows = version > 1 ? -4 : -3; /* position, motion, wrench, (mass), then the rows */
        } else if (!strcmp(key, "position") || !strcmp(key, "motion") || !strcmp(key, "wrench") ||
                   (version > 1 && !strcmp(key, "mass"))) {
            int nh = version > 1 ? 4 : 3;
            int want = !strcmp(key, "position") ? -nh : !strcmp(key, "motion") ? 1 - nh : !strcmp(key, "wrench") ? 2 - nh : -1;
            if (stage != 3 || rows != want) {
                rc = bad(&r, 0, version > 1 ? "position, motion, wrench, mass, rows: in this order"
                                            : "position, motion, wrench, rows: in this order", "out of place");
                break;
            }
            if (want == -nh) rc = numbers(&r, lk->x, 3, 10, "x y z, m (within 10 m)");
            else if (!strcmp(key, "mass")) {
                if ((rc = numbers(&r, lk->M, 9, 1e3, "the link's mass at its point, 3x3 row-major, kg (within 1e3)")) == SQ_OK)
                    rc = check_mass(&r, link_name[lk - side->link], lk->M);
            } else if (want == 1 - nh) {
                double v[6];
                int i;
                if ((rc = numbers(&r, v, lk->ndof, 1, "the motion from the design position: m, rad (within 1)")) == SQ_OK)
                    for (i = 0; i < lk->ndof; i++) lk->u0[i] = v[i];
            } else rc = numbers(&r, lk->f0, lk->ndof, 1e6, "the wrench on the knuckle: N, N m (within 1e6)");
            if (rc != SQ_OK) break;
            rows++;
        } else if (!strcmp(key, "row")) {
            if (stage != 3 || rows < 0 || rows >= lk->ndof) { rc = bad(&r, 0, NULL, "a stiffness row out of place"); break; }
            if ((rc = numbers(&r, lk->K + lk->ndof * rows, lk->ndof, 1e15, "the links' stiffness, N/m .. N m/rad (within 1e15)")) != SQ_OK)
                break;
            if (++rows == lk->ndof) {
                if ((rc = check_symmetric(&r, link_name[lk - side->link], lk->K, lk->ndof)) != SQ_OK) break;
                if (lmask == 7 && (rc = check_side(&r, side)) != SQ_OK) break; /* the side whole */
            }
        } else if (!strcmp(key, "end")) {
            if (!stage || r.nt != 1) { rc = bad(&r, 0, NULL, "'end' outside a case"); break; }
            if (stage == 1 || lmask != 7 || rows != lk->ndof) {
                rc = bad(&r, 0, "a side with its three links", "a case ends before its sides are whole");
                break;
            }
            stage = 0;
        } else {
            rc = bad(&r, 0, "format, program, units, frame, case, side, wheel_centre, wheel_load, link, position, "
                            "motion, wrench, row, end", "an unknown line");
            break;
        }
    }
    if (got == SQ_ERR_NOMEM && rc == SQ_OK) rc = sq_error_set(err, SQ_ERR_NOMEM, path, r.ln, 0, NULL, NULL, NULL, NULL);
    else if (rc == SQ_OK && ferror(f)) rc = sq_error_set(err, SQ_ERR_IO, path, r.ln, 0, NULL, NULL, NULL, "read error");
    fclose(f);
    sq_free(line);
    if (rc == SQ_OK && !have_format)
        rc = sq_error_set(err, SQ_ERR_INPUT, path, r.ln, 0, NULL, NULL, "format " BR_SUSPENSION_FORMAT, "an empty file");
    if (rc == SQ_OK && stage)
        rc = sq_error_set(err, SQ_ERR_INPUT, path, r.ln, 0, cur ? cur->name : NULL, NULL, "end", "the file ends inside a case");
    if (rc != SQ_OK) {
        sq_free(cs);
        return rc;
    }
    *cases_out = cs;
    *n_out = n;
    return SQ_OK;
}
