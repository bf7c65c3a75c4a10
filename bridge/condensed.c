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

int br_condensed_read(const char *path, br_condensed *c, sq_error *err)
{
    const char *why = NULL;
    FILE *f = sq_input_open(path, "r", &why);
    char line[65536];
    int ln = 0, have_format = 0, nref = -1, nnode = 0, n = -1, row = 0, rc = SQ_OK, ended = 0;
    memset(c, 0, sizeof *c);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    while (fgets(line, sizeof line, f)) {
        char key[32];
        ln++;
        if (line[0] == '#' || line[0] == '\n') continue;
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
            if (sscanf(line, "nodes %d", &nref) != 1 || nref < 1 || nref > 1000) { rc = cerr(err, path, ln, "nodes: expected a count 1..1000"); break; }
            if (br_condensed_alloc(c, nref) != SQ_OK) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL); break; }
        } else if (!strcmp(key, "node")) {
            if (nref < 0 || nnode >= nref) { rc = cerr(err, path, ln, "more node lines than 'nodes'"); break; }
            if (sscanf(line, "node %79s %lf %lf %lf", c->names[nnode], &c->pos[3 * nnode], &c->pos[3 * nnode + 1], &c->pos[3 * nnode + 2]) != 4) {
                rc = cerr(err, path, ln, "node: expected name x y z"); break;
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
    fclose(f);
    if (rc == SQ_OK && !ended) rc = cerr(err, path, ln, "the file ends before 'end'");
    if (rc != SQ_OK) br_condensed_free(c);
    return rc;
}
