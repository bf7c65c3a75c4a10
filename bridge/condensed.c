/* condensed.c: the versioned text file of a condensed stiffness, "squeal.condensed/1": the FE
 * stage writes it (squeal condense, fe/condense.c), the MBD reads it (mbd/flex.c); both go
 * through this file only, so neither stage includes the other. Format: bridge/README.md. */
#include "condensed.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void br_condensed_free(br_condensed *c)
{
    if (!c) return;
    sq_free(c->names);
    sq_free(c->pos);
    sq_free(c->K);
    memset(c, 0, sizeof *c);
}

int br_condensed_alloc(br_condensed *c, int nref)
{
    size_t nr = (size_t)(6 * nref);
    c->nref = nref;
    c->names = sq_calloc((size_t)nref, sizeof *c->names);
    c->pos = sq_calloc(3 * (size_t)nref, sizeof *c->pos);
    c->K = sq_calloc(nr * nr, sizeof *c->K);
    return c->names && c->pos && c->K ? SQ_OK : SQ_ERR_NOMEM;
}

int br_condensed_write(const char *path, const br_condensed *c, const char *source, sq_error *err)
{
    sq_buf b;
    int i, j, n = 6 * c->nref, rc;
    sq_buf_init(&b);
    sq_buf_puts(&b, "# condensed stiffness of a flexible part on its connection points\n");
    sq_buf_puts(&b, "format squeal.condensed/1\n");
    sq_buf_printf(&b, "program squeal %s\n", SQ_VERSION);
    sq_buf_printf(&b, "source %s\n", source ? source : "unknown");
    sq_buf_puts(&b, "units SI: N/m, N/rad, N*m/rad; DOFs per node ux uy uz rx ry rz\n");
    sq_buf_printf(&b, "nodes %d\n", c->nref);
    for (i = 0; i < c->nref; i++)
        sq_buf_printf(&b, "node %s %.17g %.17g %.17g\n", c->names[i], c->pos[3 * i], c->pos[3 * i + 1],
                      c->pos[3 * i + 2]);
    sq_buf_printf(&b, "matrix %d\n", n);
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) sq_buf_printf(&b, "%s%.17g", j ? " " : "", c->K[i * n + j]);
        sq_buf_puts(&b, "\n");
    }
    sq_buf_puts(&b, "end\n");
    rc = sq_file_write_atomic(path, b.failed ? NULL : b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}

static int cerr(sq_error *err, const char *path, int line, const char *what)
{
    return sq_error_set(err, SQ_ERR_INPUT, path, line, 0, NULL, NULL, NULL, "%s", what);
}

static const char *const dof_name[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

/* Orthonormalises the columns of the n x m row-major Q in place (Gram-Schmidt twice); a column
 * that is (numerically) in the span of the earlier ones is zeroed. The number kept. */
static int orthonormalise(int n, int m, double *Q)
{
    int j, k, pass, i, kept = 0;
    for (j = 0; j < m; j++) {
        double n0 = 0, nn = 0;
        for (i = 0; i < n; i++) n0 += Q[i * m + j] * Q[i * m + j];
        for (pass = 0; pass < 2; pass++)
            for (k = 0; k < j; k++) {
                double d = 0;
                for (i = 0; i < n; i++) d += Q[i * m + k] * Q[i * m + j];
                for (i = 0; i < n; i++) Q[i * m + j] -= d * Q[i * m + k];
            }
        for (i = 0; i < n; i++) nn += Q[i * m + j] * Q[i * m + j];
        if (n0 == 0 || nn <= 1e-20 * n0) {
            for (i = 0; i < n; i++) Q[i * m + j] = 0;
            continue;
        }
        nn = sqrt(nn);
        for (i = 0; i < n; i++) Q[i * m + j] /= nn;
        kept++;
    }
    return kept;
}

int br_condensed_check(const br_condensed *c, const char *path, const double *scale, int *nzero,
                       sq_error *err)
{
    int n = 6 * c->nref, i, j, a, z = 0, rc = SQ_OK;
    double *S = NULL, *w = NULL, *s = NULL, *Q = NULL, dmax[2] = {0, 0}, top;
    char ent[120];
    if (nzero) *nzero = 0;
    for (i = 0; i < c->nref; i++) {
        if (!c->names[i][0]) return cerr(err, path, 0, "a node has no name");
        for (a = 0; a < 3; a++)
            if (!isfinite(c->pos[3 * i + a]))
                return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, c->names[i], NULL, "finite x y z, m",
                                    "the node's position is not a number");
        for (j = 0; j < i; j++)
            if (!strcmp(c->names[i], c->names[j]))
                return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, c->names[i], NULL, "unique node names",
                                    "two nodes have this name");
    }
    s = sq_malloc((size_t)n * sizeof *s);
    S = sq_malloc((size_t)n * n * sizeof *S);
    w = sq_malloc((size_t)n * sizeof *w);
    Q = sq_calloc((size_t)n * 6, sizeof *Q);
    if (!s || !S || !w || !Q) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    /* scaled by the diagonal, S = D^-1/2 K D^-1/2, so forces and moments compare in one measure
     * (a DOF of zero diagonal takes its kind's largest, translation or rotation) */
    for (i = 0; i < n; i++) {
        double d = c->K[i * n + i];
        if (scale && d < 0 && d >= -BR_CONDENSED_ZERO_TOL * scale[i]) d = 0; /* round-off */
        if (!isfinite(d) || d < 0) {
            snprintf(ent, sizeof ent, "%s %s", c->names[i / 6], dof_name[i % 6]);
            rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, ent, NULL, "a diagonal >= 0",
                              "the stiffness is not positive semi-definite: its diagonal is %g", d);
            goto done;
        }
        if (d > dmax[i % 6 >= 3]) dmax[i % 6 >= 3] = d;
    }
    if (!scale && dmax[0] == 0 && dmax[1] == 0) { rc = cerr(err, path, 0, "the stiffness matrix is zero"); goto done; }
    for (i = 0; i < n; i++) {
        double d = scale ? scale[i] : c->K[i * n + i];
        if (!(d > 0)) d = dmax[i % 6 >= 3] > 0 ? dmax[i % 6 >= 3] : dmax[i % 6 < 3];
        s[i] = 1 / sqrt(d);
    }
    top = scale ? 1 : 0;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double kij = c->K[i * n + j] * s[i] * s[j], kji = c->K[j * n + i] * s[i] * s[j];
            if (!(fabs(kij - kji) <= BR_CONDENSED_SYM_TOL)) {
                snprintf(ent, sizeof ent, "K[%s %s][%s %s]", c->names[i / 6], dof_name[i % 6],
                         c->names[j / 6], dof_name[j % 6]);
                rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, ent, NULL, NULL,
                                  "the stiffness is not symmetric: %.6g against %.6g the other side "
                                  "(tolerance %g of the diagonals' geometric mean)", c->K[i * n + j],
                                  c->K[j * n + i], BR_CONDENSED_SYM_TOL);
                goto done;
            }
            S[i * n + j] = 0.5 * (kij + kji);
        }
    if ((rc = sq_dense_sym_eig(n, S, w, 1, err)) != SQ_OK) goto done;
    if (w[n - 1] > top) top = w[n - 1];
    if (w[0] < -BR_CONDENSED_ZERO_TOL * top) {
        rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL,
                          "the stiffness is not positive semi-definite: its scaled eigenvalue %.3g "
                          "against the largest %.3g (a stiffness stores energy in every motion)",
                          w[0], w[n - 1]);
        goto done;
    }
    while (z < n && w[z] <= BR_CONDENSED_ZERO_TOL * top) z++;
    if (z > 6) {
        rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL,
                          "%d motions of the nodes cost no energy; a part has at most the six "
                          "rigid-body motions (a mechanism, or a matrix without stiffness)", z);
        goto done;
    }
    /* the motions without energy must be rigid-body motions of the nodes at their positions:
     * u = t + theta x x, rotation theta, in the scaled coordinates */
    for (i = 0; i < c->nref; i++)
        for (a = 0; a < 3; a++) {
            const double *x = c->pos + 3 * i;
            int r = 6 * i + a, rr = 6 * i + 3 + a;
            Q[r * 6 + a] = 1;
            /* (theta x x)_a = theta_(a+1) x_(a+2) - theta_(a+2) x_(a+1) */
            Q[r * 6 + 3 + (a + 1) % 3] = x[(a + 2) % 3];
            Q[r * 6 + 3 + (a + 2) % 3] = -x[(a + 1) % 3];
            Q[rr * 6 + 3 + a] = 1;
        }
    for (i = 0; i < n; i++)
        for (a = 0; a < 6; a++) Q[i * 6 + a] /= s[i];
    orthonormalise(n, 6, Q);
    for (j = 0; j < z; j++) {
        double pr[6] = {0}, res = 0;
        for (a = 0; a < 6; a++)
            for (i = 0; i < n; i++) pr[a] += Q[i * 6 + a] * S[i * n + j];
        for (i = 0; i < n; i++) {
            double v = S[i * n + j];
            for (a = 0; a < 6; a++) v -= Q[i * 6 + a] * pr[a];
            res += v * v;
        }
        if (!(sqrt(res) <= BR_CONDENSED_RIGID_TOL)) {
            rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL,
                              "a motion without stiffness is not a rigid-body motion of the nodes "
                              "(%.2g of it outside): a mechanism, or node positions that do not "
                              "belong to the matrix", sqrt(res));
            goto done;
        }
    }
    if (nzero) *nzero = z;
done:
    sq_free(s);
    sq_free(S);
    sq_free(w);
    sq_free(Q);
    return rc;
}

int br_condensed_read(const char *path, br_condensed *c, sq_error *err)
{
    const char *why = NULL;
    FILE *f = sq_input_open(path, "r", &why);
    char *line = NULL;
    size_t cap = 0, len = 0, bad = 0;
    int ln = 0, have_format = 0, nref = -1, nnode = 0, n = -1, row = 0, rc = SQ_OK, ended = 0, got;
    memset(c, 0, sizeof *c);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    while ((got = sq_read_line(f, &line, &cap, &len, &bad)) == 1) {
        char key[32];
        ln++;
        if (bad) {
            rc = sq_control_byte_error(err, path, ln, line, bad);
            break;
        }
        if (line[0] == '#' || line[0] == '\n' || (line[0] == '\r' && line[1] == '\n')) continue;
        if (ended) { rc = cerr(err, path, ln, "text after 'end'"); break; }
        if (row > 0 && row <= n) { /* matrix rows */
            char *p = line, *e;
            int j;
            for (j = 0; j < n; j++) {
                double v = strtod(p, &e);
                if (e == p || !isfinite(v)) { rc = cerr(err, path, ln, "matrix row: expected numbers"); goto out; }
                c->K[(row - 1) * n + j] = v;
                p = e;
            }
            while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
            if (*p) { rc = cerr(err, path, ln, "matrix row: more numbers than the size"); break; }
            row++;
            continue;
        }
        if (sscanf(line, "%31s", key) != 1) continue;
        if (!strcmp(key, "format")) {
            char v[64];
            if (sscanf(line, "format %63s", v) != 1 || strncmp(v, "squeal.condensed/", 17)) {
                rc = cerr(err, path, ln, "not a squeal.condensed file"); break;
            }
            if (strcmp(v, "squeal.condensed/1")) {
                char msg[128];
                snprintf(msg, sizeof msg, "format %s is newer than this program reads (squeal.condensed/1)", v);
                rc = cerr(err, path, ln, msg); break;
            }
            have_format = 1;
        } else if (!have_format) {
            rc = cerr(err, path, ln, "the first line must be 'format squeal.condensed/1'"); break;
        } else if (!strcmp(key, "program") || !strcmp(key, "source") || !strcmp(key, "units")) {
            continue;
        } else if (!strcmp(key, "nodes")) {
            if (nref >= 0) { rc = cerr(err, path, ln, "a second 'nodes' line"); break; }
            if (sscanf(line, "nodes %d", &nref) != 1 || nref < 1 || nref > 1000) { rc = cerr(err, path, ln, "nodes: expected a count 1..1000"); break; }
            if (br_condensed_alloc(c, nref) != SQ_OK) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL); break; }
        } else if (!strcmp(key, "node")) {
            char tail[2];
            if (nref < 0 || nnode >= nref) { rc = cerr(err, path, ln, "more node lines than 'nodes'"); break; }
            if (sscanf(line, "node %79s %lf %lf %lf %1s", c->names[nnode], &c->pos[3 * nnode], &c->pos[3 * nnode + 1],
                       &c->pos[3 * nnode + 2], tail) != 4) {
                rc = cerr(err, path, ln, "node: expected name x y z"); break;
            }
            if (!isfinite(c->pos[3 * nnode]) || !isfinite(c->pos[3 * nnode + 1]) || !isfinite(c->pos[3 * nnode + 2])) {
                rc = cerr(err, path, ln, "node: x y z must be finite numbers, m"); break;
            }
            nnode++;
        } else if (!strcmp(key, "matrix")) {
            if (sscanf(line, "matrix %d", &n) != 1 || nref < 0 || n != 6 * nref || nnode != nref) {
                rc = cerr(err, path, ln, "matrix: size must be 6 x nodes, after every node line"); break;
            }
            row = 1;
        } else if (!strcmp(key, "end")) {
            if (row != n + 1 || n < 0) { rc = cerr(err, path, ln, "'end' before the whole matrix"); break; }
            ended = 1;
        } else {
            char msg[96];
            snprintf(msg, sizeof msg, "unknown line '%.40s'", key);
            rc = cerr(err, path, ln, msg);
            break;
        }
    }
out:
    if (got == SQ_ERR_NOMEM && rc == SQ_OK) rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL);
    else if (rc == SQ_OK && ferror(f)) rc = sq_error_set(err, SQ_ERR_IO, path, ln, 0, NULL, NULL, NULL, "read error");
    fclose(f);
    sq_free(line);
    if (rc == SQ_OK && !ended) rc = cerr(err, path, ln, "the file ends before 'end'");
    if (rc == SQ_OK) rc = br_condensed_check(c, path, NULL, NULL, err);
    if (rc != SQ_OK) br_condensed_free(c);
    return rc;
}
