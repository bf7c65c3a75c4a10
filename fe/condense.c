/* condense.c: static (Guyan) condensation of a part's stiffness onto the six DOFs of named
 * coupling reference nodes, K_c = K_rr - K_ri K_ii^-1 K_ir, and its versioned text file. */
#include "fe.h"
#include "fe_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fe_condensed_free(fe_condensed *c)
{
    if (!c) return;
    sq_free(c->names);
    sq_free(c->pos);
    sq_free(c->K);
    memset(c, 0, sizeof *c);
}

static int alloc_condensed(fe_condensed *c, int nref)
{
    size_t nr = (size_t)(6 * nref);
    c->nref = nref;
    c->names = sq_calloc((size_t)nref, sizeof *c->names);
    c->pos = sq_calloc(3 * (size_t)nref, sizeof *c->pos);
    c->K = sq_calloc(nr * nr, sizeof *c->K);
    return c->names && c->pos && c->K ? SQ_OK : SQ_ERR_NOMEM;
}

int fe_condense(const fe_mesh *m, const char *const *couplings, int ncoup,
                const fe_bc_extra *extra, int nextra, fe_condensed *out,
                const sq_progress *prog, sq_error *err)
{
    fe_dofmap *map = NULL;
    fe_system sys;
    fe_chol *F = NULL;
    fe_int *role = NULL, nr = 6 * (fe_int)ncoup, ni, j, k, failed;
    fe_csc Kii = {0};
    double *X = NULL, *Krr = NULL;
    int rc, c;
    memset(out, 0, sizeof *out);
    memset(&sys, 0, sizeof sys);
    if (ncoup < 1)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "condense.couplings", NULL,
                            "at least one coupling name", NULL);
    if ((rc = fe_dofmap_build(m, extra, nextra, &map, err)) != SQ_OK) return rc;
    if ((rc = fe_assemble(m, map, 0, NULL, &sys, prog, err)) != SQ_OK) goto done;
    if (alloc_condensed(out, ncoup) != SQ_OK) goto nomem;
    role = sq_malloc((size_t)map->nfree * sizeof *role);
    if (!role) goto nomem;
    for (j = 0; j < map->nfree; j++) role[j] = -1; /* -1 interior, else retained index */
    for (c = 0; c < ncoup; c++) {
        const fe_coupling *cp = fe_mesh_coupling(m, couplings[c]);
        int d;
        if (!cp)
            { rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, "condense.couplings", couplings[c],
                                "the CONSTRAINT NAME of a *COUPLING in the mesh", NULL); goto done; }
        if (cp->distributing)
            { rc = sq_error_set(err, SQ_ERR_INPUT, m->path, cp->line, 0, couplings[c], NULL, NULL,
                                "condensation needs a kinematic coupling (its reference node carries the part)"); goto done; }
        snprintf(out->names[c], sizeof out->names[c], "%s", cp->name);
        memcpy(out->pos + 3 * c, m->x + 3 * cp->ref, 3 * sizeof(double));
        for (d = 0; d < 6; d++) {
            fe_int q = map->free_of[6 * cp->ref + d];
            if (q < 0)
                { rc = sq_error_set(err, SQ_ERR_INPUT, m->path, cp->line, 0, couplings[c], NULL, NULL,
                                    "reference node %lld DOF %d is prescribed or unused; a condensation "
                                    "node must keep all six DOFs free", (long long)m->nlabel[cp->ref], d + 1); goto done; }
            if (role[q] >= 0)
                { rc = sq_error_set(err, SQ_ERR_INPUT, m->path, cp->line, 0, couplings[c], NULL, NULL,
                                    "the coupling is listed twice"); goto done; }
            role[q] = 6 * c + d;
        }
    }
    /* interior numbering and K_ii (upper), K_ir dense (column-major ni x nr), K_rr */
    ni = 0;
    {
        fe_int *inum = sq_malloc((size_t)map->nfree * sizeof *inum), nz = 0;
        if (!inum) goto nomem;
        for (j = 0; j < map->nfree; j++) inum[j] = role[j] < 0 ? ni++ : -1;
        Kii.n = ni;
        Kii.p = sq_calloc((size_t)ni + 1, sizeof *Kii.p);
        Kii.i = sq_malloc((size_t)(sys.K->nnz ? sys.K->nnz : 1) * sizeof *Kii.i);
        Kii.x = sq_malloc((size_t)(sys.K->nnz ? sys.K->nnz : 1) * sizeof *Kii.x);
        X = sq_calloc((size_t)(ni ? ni : 1) * (size_t)nr, sizeof *X);
        Krr = sq_calloc((size_t)nr * (size_t)nr, sizeof *Krr);
        if (!Kii.p || !Kii.i || !Kii.x || !X || !Krr) {
            sq_free(inum);
            goto nomem;
        }
        for (j = 0; j < map->nfree; j++) {
            for (k = sys.K->p[j]; k < sys.K->p[j + 1]; k++) {
                fe_int i = sys.K->i[k];
                double v = sys.K->x[k];
                if (role[i] < 0 && role[j] < 0) {
                    Kii.i[nz] = inum[i];
                    Kii.x[nz++] = v;
                } else if (role[i] >= 0 && role[j] >= 0) {
                    Krr[role[i] * nr + role[j]] = v;
                    Krr[role[j] * nr + role[i]] = v;
                } else if (role[j] >= 0) {
                    X[(size_t)role[j] * (size_t)ni + (size_t)inum[i]] = v;
                } else {
                    X[(size_t)role[i] * (size_t)ni + (size_t)inum[j]] = v;
                }
            }
            if (role[j] < 0) Kii.p[inum[j] + 1] = nz;
        }
        Kii.nnz = nz;
        sq_free(inum);
    }
    if (ni > 0) {
        double *Kir;
        sq_progress_report(prog, "condensation: factorisation of K_ii", 0.0);
        if ((rc = fe_chol_factor(&Kii, NULL, 0, &F, &failed, err)) != SQ_OK) {
            if (err) {
                sq_error_clear(err);
                rc = sq_error_set(err, SQ_ERR_NUMERIC, m->path, 0, 0, NULL, NULL, NULL,
                                  "the part is not held by its reference nodes and boundary "
                                  "conditions (K_ii singular at interior DOF %lld)", (long long)failed);
            }
            goto done;
        }
        Kir = sq_malloc((size_t)ni * (size_t)nr * sizeof *Kir);
        if (!Kir) goto nomem;
        memcpy(Kir, X, (size_t)ni * (size_t)nr * sizeof *Kir);
        if ((rc = fe_chol_solve(F, X, (int)nr, err)) != SQ_OK) { /* X = K_ii^-1 K_ir */
            sq_free(Kir);
            goto done;
        }
        for (j = 0; j < nr; j++) /* K_c = K_rr - K_ir^T X */
            for (k = 0; k < nr; k++) {
                double s = 0;
                fe_int q;
                for (q = 0; q < ni; q++) s += Kir[(size_t)j * (size_t)ni + (size_t)q] * X[(size_t)k * (size_t)ni + (size_t)q];
                out->K[j * nr + k] = Krr[j * nr + k] - s;
            }
        sq_free(Kir);
    } else {
        memcpy(out->K, Krr, (size_t)nr * (size_t)nr * sizeof *Krr);
    }
    for (j = 0; j < nr; j++) /* exact symmetry */
        for (k = j + 1; k < nr; k++) {
            double s = 0.5 * (out->K[j * nr + k] + out->K[k * nr + j]);
            out->K[j * nr + k] = out->K[k * nr + j] = s;
        }
    sq_progress_report(prog, "condensation", 1.0);
    goto done;
nomem:
    rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
done:
    fe_chol_free(&F);
    sq_free(Kii.p);
    sq_free(Kii.i);
    sq_free(Kii.x);
    sq_free(X);
    sq_free(Krr);
    sq_free(role);
    fe_system_free(&sys);
    fe_dofmap_free(&map);
    if (rc != SQ_OK) fe_condensed_free(out);
    return rc;
}

int fe_condensed_write(const char *path, const fe_condensed *c, const char *source, sq_error *err)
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

int fe_condensed_read(const char *path, fe_condensed *c, sq_error *err)
{
    FILE *f = fopen(path, "r");
    char line[65536];
    int ln = 0, have_format = 0, nref = -1, nnode = 0, n = -1, row = 0, rc = SQ_OK, ended = 0;
    memset(c, 0, sizeof *c);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", strerror(errno));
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
            if (alloc_condensed(c, nref) != SQ_OK) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, ln, 0, NULL, NULL, NULL, NULL); break; }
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
    if (rc != SQ_OK) fe_condensed_free(c);
    return rc;
}
