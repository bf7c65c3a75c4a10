/* exchange.c: the bridge -- knuckle-frame displacements by a rigid fit of the knuckle's points,
 * and the squeal.bridge/1 text file (writer and strict reader). */
#include "br.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the points that belong to the knuckle (with its strut tube) */
static int on_knuckle(const char *name)
{
    static const char *const k[] = {"lca_outer", "tierod_outer", "strut_knuckle", "strut_spring",
                                    "strut_damping", "wheel_centre", "caliper_mount_upper",
                                    "caliper_mount_lower"};
    size_t i;
    for (i = 0; i < sizeof k / sizeof k[0]; i++)
        if (!strcmp(name, k[i])) return 1;
    return 0;
}

const br_point *br_find(const br_case *c, int side, const char *name)
{
    int i;
    for (i = 0; i < c->np; i++)
        if (c->pts[i].side == side && !strcmp(c->pts[i].name, name)) return &c->pts[i];
    return NULL;
}

int br_knuckle_frame(br_case *c, sq_error *err)
{
    int side, i, k;
    for (side = 0; side < 2; side++) {
        double p0[3 * BR_MAX_POINTS], p1[3 * BR_MAX_POINTS];
        int n = 0, rc;
        for (i = 0; i < c->np; i++) {
            const br_point *p = &c->pts[i];
            if (p->side != side || !on_knuckle(p->name)) continue;
            for (k = 0; k < 3; k++) {
                p0[3 * n + k] = p->x0[k];
                p1[3 * n + k] = p->x0[k] + p->u[k];
            }
            n++;
        }
        if (n == 0) continue; /* this side not in the file */
        if ((rc = sq_rigid_fit(n, p0, p1, c->R[side], c->t[side], err)) != SQ_OK) return rc;
        for (i = 0; i < c->np; i++) {
            br_point *p = &c->pts[i];
            double x1[3], d[3], Rp[9], Rk[9];
            int a, b;
            if (p->side != side) continue;
            for (k = 0; k < 3; k++) x1[k] = p->x0[k] + p->u[k];
            for (k = 0; k < 3; k++) d[k] = x1[k] - c->t[side][k];
            /* u_k = R^T (x1 - t) - x0;  R_k = R^T R_point */
            for (a = 0; a < 3; a++) {
                double s = 0;
                for (b = 0; b < 3; b++) s += c->R[side][3 * b + a] * d[b];
                p->uk[a] = s - p->x0[a];
            }
            sq_rotvec_to_matrix(p->rot, Rp);
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    double s = 0;
                    for (k = 0; k < 3; k++) s += c->R[side][3 * k + a] * Rp[3 * k + b];
                    Rk[3 * a + b] = s;
                }
            sq_matrix_to_rotvec(Rk, p->rotk);
        }
    }
    return SQ_OK;
}

int br_case_from_axle(const char *name, double swa_deg, int measured, const mbd_axle_input *in,
                      const mbd_axle_result *r, br_case *c, sq_error *err)
{
    int side, p, k;
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "%s", name);
    c->steering_wheel_angle_deg = swa_deg;
    snprintf(c->loads_source, sizeof c->loads_source, "%s", measured ? "measured" : "model");
    for (side = 0; side < 2; side++) {
        for (k = 0; k < 3; k++) {
            c->loads[side][k] = in->F[side][k];
            c->loads[side][3 + k] = in->M[side][k];
        }
        for (p = 0; p < MBD_NPOINTS; p++) {
            br_point *q = &c->pts[c->np++];
            snprintf(q->name, sizeof q->name, "%s", mbd_point_names[p]);
            q->side = side;
            memcpy(q->x0, r->side[side].p0[p], sizeof q->x0);
            mbd_point_total(&r->side[side], p, q->u, q->rot);
        }
    }
    return br_knuckle_frame(c, err);
}

int br_write(const char *path, const br_case *cases, int n, sq_error *err)
{
    sq_buf b;
    int i, k, q, rc;
    static const char *const sides[2] = {"left", "right"};
    sq_buf_init(&b);
    sq_buf_puts(&b, "# squeal bridge: connection-point displacements per load case (bridge/README.md)\n");
    sq_buf_puts(&b, "format squeal.bridge/1\n");
    sq_buf_printf(&b, "program squeal %s\n", SQ_VERSION);
    sq_buf_puts(&b, "units mm rad N N*m\n");
    sq_buf_puts(&b, "frame ISO8855-vehicle\n");
    for (i = 0; i < n; i++) {
        const br_case *c = &cases[i];
        sq_buf_printf(&b, "case %s %.10g %s\n", c->name, c->steering_wheel_angle_deg, c->loads_source);
        for (k = 0; k < 2; k++)
            sq_buf_printf(&b, "load %s %.10g %.10g %.10g %.10g %.10g %.10g\n", sides[k], c->loads[k][0],
                          c->loads[k][1], c->loads[k][2], c->loads[k][3], c->loads[k][4], c->loads[k][5]);
        for (q = 0; q < c->np; q++) {
            const br_point *p = &c->pts[q];
            sq_buf_printf(&b, "point %s %s", sides[p->side], p->name);
            for (k = 0; k < 3; k++) sq_buf_printf(&b, " %.12g", 1e3 * p->x0[k]);
            for (k = 0; k < 3; k++) sq_buf_printf(&b, " %.12g", 1e3 * p->u[k]);
            for (k = 0; k < 3; k++) sq_buf_printf(&b, " %.12g", p->rot[k]);
            for (k = 0; k < 3; k++) sq_buf_printf(&b, " %.12g", 1e3 * p->uk[k]);
            for (k = 0; k < 3; k++) sq_buf_printf(&b, " %.12g", p->rotk[k]);
            sq_buf_puts(&b, "\n");
        }
        sq_buf_puts(&b, "end\n");
    }
    rc = sq_file_write_atomic(path, b.failed ? NULL : b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}

static int rerr(sq_error *err, const char *path, int line, const char *fmt, const char *arg)
{
    return sq_error_set(err, SQ_ERR_INPUT, path, line, 0, NULL, NULL, NULL, fmt, arg);
}

/* The bounds of the values a bridge file may hold (bridge/README.md): those of the vehicle
 * config's cases and of the corner's connections. */
#define BR_MAX_SWA_DEG 900.0  /* cases[].steering_wheel_angle_deg */
#define BR_MAX_LOAD 1e6       /* N, N m: cases[].measured_wheel_loads */
#define BR_MAX_X0_MM 1e4      /* a point within 10 m of the origin */
#define BR_MAX_U_MM 1e3       /* connections[].displacement_m: 1 m */
#define BR_MAX_ROT 3.14159265358979 /* rad: a rotation vector's length is at most pi (kr too: the
                               * body's points turn with the steer against the knuckle) */

static int br_point_check(const double *v, const char *name, const char *path, int ln, sq_error *err)
{
    static const char *const what[5] = {"position x0", "displacement u", "rotation r",
                                        "knuckle-frame displacement ku", "knuckle-frame rotation kr"};
    static const char *const unit[5] = {"mm", "mm", "rad", "mm", "rad"};
    static const double lim[5] = {BR_MAX_X0_MM, BR_MAX_U_MM, BR_MAX_ROT, BR_MAX_U_MM, BR_MAX_ROT};
    int g, k;
    for (g = 0; g < 5; g++)
        for (k = 0; k < 3; k++) {
            double x = v[3 * g + k];
            if (!isfinite(x))
                return sq_error_set(err, SQ_ERR_INPUT, path, ln, 0, NULL, NULL, NULL,
                                    "point %s: its %s is not a number", name, what[g]);
            if (fabs(x) > lim[g])
                return sq_error_set(err, SQ_ERR_INPUT, path, ln, 0, NULL, NULL, NULL,
                                    "point %s: its %s %c = %g %s is beyond the +-%g %s a bridge holds",
                                    name, what[g], "xyz"[k], x, unit[g], lim[g], unit[g]);
        }
    return SQ_OK;
}

int br_read(const char *path, br_case **out, int *nout, sq_error *err)
{
    const char *why = NULL;
    FILE *f = sq_input_open(path, "r", &why);
    char *line = NULL;
    size_t lcap = 0, llen = 0, bad = 0;
    int ln = 0, have_format = 0, have_units = 0, rc = SQ_OK, n = 0, cap = 0, got;
    br_case *cases = NULL, *cur = NULL;
    *out = NULL;
    *nout = 0;
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    while ((got = sq_read_line(f, &line, &lcap, &llen, &bad)) == 1) {
        char key[32];
        ln++;
        if (bad) {
            rc = sq_control_byte_error(err, path, ln, line, bad);
            break;
        }
        if (llen > 4096) { rc = rerr(err, path, ln, "%s", "a line longer than 4096 characters"); break; }
        if (line[0] == '#' || line[0] == '\n') continue;
        if (sscanf(line, "%31s", key) != 1) continue;
        if (!strcmp(key, "format")) {
            char v[64] = "";
            sscanf(line, "format %63s", v);
            if (strncmp(v, "squeal.bridge/", 14)) { rc = rerr(err, path, ln, "not a squeal.bridge file (%s)", v); break; }
            if (strcmp(v, "squeal.bridge/1")) { rc = rerr(err, path, ln, "format %s is newer than this program reads (squeal.bridge/1)", v); break; }
            have_format = 1;
            continue;
        }
        if (!have_format) { rc = rerr(err, path, ln, "%s", "the first line must be 'format squeal.bridge/1'"); break; }
        if (!strcmp(key, "program")) continue;
        if (!strcmp(key, "units")) {
            if (strcmp(line, "units mm rad N N*m\n") && strcmp(line, "units mm rad N N*m\r\n")) {
                rc = rerr(err, path, ln, "%s", "units must be 'mm rad N N*m' (lengths in mm, rotations in rad)");
                break;
            }
            have_units = 1;
            continue;
        }
        if (!strcmp(key, "frame")) {
            char v[64] = "", extra[2];
            if (sscanf(line, "frame %63s %1s", v, extra) != 1 || strcmp(v, "ISO8855-vehicle")) {
                rc = rerr(err, path, ln, "%s", "frame must be 'frame ISO8855-vehicle'"); break;
            }
            continue;
        }
        if (!have_units) { rc = rerr(err, path, ln, "%s", "the units line must come before the data"); break; }
        if (!strcmp(key, "case")) {
            if (cur) { rc = rerr(err, path, ln, "%s", "'case' before the previous case's 'end'"); break; }
            if (n == cap) {
                int nc = cap ? 2 * cap : 8;
                br_case *p = sq_realloc(cases, (size_t)nc * sizeof *p);
                if (!p) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL); break; }
                cases = p;
                cap = nc;
            }
            cur = &cases[n++];
            memset(cur, 0, sizeof *cur);
            {
                char extra[2];
                int q;
                if (sscanf(line, "case %63s %lf %15s %1s", cur->name, &cur->steering_wheel_angle_deg, cur->loads_source,
                           extra) != 3 ||
                    (strcmp(cur->loads_source, "model") && strcmp(cur->loads_source, "measured"))) {
                    rc = rerr(err, path, ln, "%s", "case: expected name, steering-wheel angle (deg), model|measured");
                    break;
                }
                if (!sq_name_ok(cur->name)) {
                    rc = rerr(err, path, ln, "case name '%s': letters, digits, '_', '-', '.' and '+' only, "
                              "not starting with '.' or '-' (it names the case's directory)", cur->name);
                    break;
                }
                if (!(fabs(cur->steering_wheel_angle_deg) <= BR_MAX_SWA_DEG)) {
                    rc = sq_error_set(err, SQ_ERR_INPUT, path, ln, 0, NULL, NULL, NULL,
                                      "case %s: steering-wheel angle %g deg is not within +-%g deg", cur->name,
                                      cur->steering_wheel_angle_deg, BR_MAX_SWA_DEG);
                    break;
                }
                for (q = 0; q < n - 1; q++)
                    if (!strcmp(cases[q].name, cur->name)) break;
                if (q < n - 1) { rc = rerr(err, path, ln, "case %s is in the file twice (names are unique)", cur->name); break; }
            }
            continue;
        }
        if (!cur) { rc = rerr(err, path, ln, "'%s' outside a case", key); break; }
        if (!strcmp(key, "load")) {
            char side[16];
            double v[6];
            int s;
            char extra[2];
            if (sscanf(line, "load %15s %lf %lf %lf %lf %lf %lf %1s", side, v, v + 1, v + 2, v + 3, v + 4, v + 5,
                       extra) != 7 ||
                (strcmp(side, "left") && strcmp(side, "right"))) {
                rc = rerr(err, path, ln, "%s", "load: expected left|right and six numbers");
                break;
            }
            for (s = 0; s < 6; s++)
                if (!(fabs(v[s]) <= BR_MAX_LOAD)) break;
            if (s < 6) {
                rc = sq_error_set(err, SQ_ERR_INPUT, path, ln, 0, NULL, NULL, NULL,
                                  "load %s: value %d (%g) is not a number within +-%g N or N m", side, s + 1, v[s],
                                  BR_MAX_LOAD);
                break;
            }
            s = strcmp(side, "right") == 0;
            memcpy(cur->loads[s], v, sizeof v);
            continue;
        }
        if (!strcmp(key, "point")) {
            char side[16], name[32];
            double v[15];
            br_point *p;
            int k, known = 0;
            if (cur->np == BR_MAX_POINTS) { rc = rerr(err, path, ln, "%s", "too many points in one case"); break; }
            char extra[2];
            if (sscanf(line, "point %15s %31s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %1s", side, name,
                       v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7, v + 8, v + 9, v + 10, v + 11, v + 12, v + 13,
                       v + 14, extra) != 17 || (strcmp(side, "left") && strcmp(side, "right"))) {
                rc = rerr(err, path, ln, "%s", "point: expected left|right, name and 15 numbers");
                break;
            }
            for (k = 0; k < MBD_NPOINTS; k++)
                if (!strcmp(name, mbd_point_names[k])) known = 1;
            if (!known) { rc = rerr(err, path, ln, "point %s is not a connection point of squeal (see bridge/README.md)", name); break; }
            if ((rc = br_point_check(v, name, path, ln, err)) != SQ_OK) break;
            if (br_find(cur, strcmp(side, "right") == 0, name)) {
                rc = sq_error_set(err, SQ_ERR_INPUT, path, ln, 0, NULL, NULL, NULL,
                                  "point %s (%s side) is twice in case %s", name, side, cur->name);
                break;
            }
            p = &cur->pts[cur->np++];
            snprintf(p->name, sizeof p->name, "%s", name);
            p->side = strcmp(side, "right") == 0;
            for (k = 0; k < 3; k++) {
                p->x0[k] = 1e-3 * v[k];
                p->u[k] = 1e-3 * v[3 + k];
                p->rot[k] = v[6 + k];
                p->uk[k] = 1e-3 * v[9 + k];
                p->rotk[k] = v[12 + k];
            }
            continue;
        }
        if (!strcmp(key, "end")) {
            cur = NULL;
            continue;
        }
        rc = rerr(err, path, ln, "unknown line '%s'", key);
        break;
    }
    if (got == SQ_ERR_NOMEM && rc == SQ_OK) rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL);
    else if (rc == SQ_OK && ferror(f)) rc = sq_error_set(err, SQ_ERR_IO, path, ln, 0, NULL, NULL, NULL, "read error");
    fclose(f);
    sq_free(line);
    if (rc == SQ_OK && cur) rc = rerr(err, path, ln, "%s", "the file ends inside a case (no 'end')");
    if (rc == SQ_OK && n == 0) rc = rerr(err, path, ln, "%s", "no case in the file");
    if (rc != SQ_OK) {
        sq_free(cases);
        return rc;
    }
    *out = cases;
    *nout = n;
    return SQ_OK;
}

int br_check_points(const br_case *c, int side, const char *const *required, int nreq,
                    const char *file, sq_error *err)
{
    int i;
    for (i = 0; i < nreq; i++)
        if (!br_find(c, side, required[i])) {
            char ent[128];
            snprintf(ent, sizeof ent, "point %s", required[i]);
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, ent, NULL, NULL,
                                "is missing from case %s (%s side)", c->name, side ? "right" : "left");
        }
    return SQ_OK;
}
