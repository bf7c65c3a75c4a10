/* shapes.c: a CEA run's complex mode shapes at its tracking points, as the run directory's
 * modes_shapes.bin ("squeal.shapes/1"), and the MAC between the modes of two such files (the
 * load cases of one pipeline run share the mesh, so their points are the same nodes).
 *
 * Layout (native byte order, little-endian on the machines squeal builds for):
 *   "squeal.shapes/1\n"                 16 bytes
 *   int32 nodes, int32 nmu
 *   per node: int64 label, 3 x float64 position (m)
 *   3 nodes x float64 weights (the mass matrix's diagonal at the DOFs; 0: not free)
 *   per mu: float64 mu, int32 modes, per mode: int32 id, float64 freq (Hz), float64 real part (1/s),
 *           then modes x 3 nodes x (float32 real, float32 imaginary): x, y, z per node */
#include "pl.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const char magic[16] = "squeal.shapes/1\n";

int pl_shapes_write(const char *path, const fe_cea_study *s, const fe_cea_run *r, sq_error *err)
{
    char tmp[4200];
    FILE *f;
    int32_t n = r->nsn, nmu = r->nmu, i, k;
    int ok;
    if (r->nsn <= 0) return SQ_OK;
    if (sq_pathf(tmp, sizeof tmp, err, "%s.tmp", path) != SQ_OK) return err->status;
    if (!(f = fopen(tmp, "wb"))) return sq_error_set(err, SQ_ERR_IO, tmp, 0, 0, NULL, NULL, NULL, "%s", strerror(errno));
    ok = fwrite(magic, 1, 16, f) == 16 && fwrite(&n, 4, 1, f) == 1 && fwrite(&nmu, 4, 1, f) == 1;
    for (i = 0; ok && i < n; i++) {
        int64_t lab = (int64_t)s->base.mesh->nlabel[r->sn_node[i]];
        ok = fwrite(&lab, 8, 1, f) == 1 && fwrite(s->base.mesh->x + 3 * r->sn_node[i], 8, 3, f) == 3;
    }
    ok = ok && fwrite(r->sn_w, 8, 3 * (size_t)n, f) == 3 * (size_t)n;
    for (i = 0; ok && i < nmu; i++) {
        int32_t nk = r->sn_count[i];
        ok = fwrite(&s->mu[i], 8, 1, f) == 1 && fwrite(&nk, 4, 1, f) == 1;
        for (k = 0; ok && k < nk; k++) {
            const fe_cea_mode *md = &r->cmodes[i][r->sn_k[i][k]];
            int32_t id = md->id;
            ok = fwrite(&id, 4, 1, f) == 1 && fwrite(&md->freq_hz, 8, 1, f) == 1 && fwrite(&md->real_per_s, 8, 1, f) == 1;
        }
        if (ok && nk) ok = fwrite(r->sn_shape[i], sizeof(float complex), (size_t)nk * 3 * (size_t)n, f) == (size_t)nk * 3 * (size_t)n;
    }
    if (fclose(f) != 0) ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot write");
    }
    return SQ_OK;
}

void pl_shapes_free(pl_shapes *sh)
{
    int i;
    if (!sh) return;
    sq_free(sh->label);
    sq_free(sh->x);
    sq_free(sh->w);
    for (i = 0; i < sh->nmu; i++) {
        sq_free(sh->id[i]);
        sq_free(sh->freq[i]);
        sq_free(sh->real[i]);
        sq_free(sh->shape[i]);
    }
    memset(sh, 0, sizeof *sh);
}

static int bad(sq_error *err, const char *path, const char *what)
{
    return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL, "not a complete squeal.shapes/1 file: %s", what);
}

int pl_shapes_read(const char *path, pl_shapes *sh, sq_error *err)
{
    FILE *f = fopen(path, "rb");
    char head[16];
    int32_t n, nmu, i, k;
    int rc = SQ_OK;
    memset(sh, 0, sizeof *sh);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", strerror(errno));
    if (fread(head, 1, 16, f) != 16 || memcmp(head, magic, 16)) { rc = bad(err, path, "no squeal.shapes/1 header"); goto out; }
    if (fread(&n, 4, 1, f) != 1 || fread(&nmu, 4, 1, f) != 1 || n < 1 || n > 10000000 || nmu < 0 || nmu > PL_MAX_MU) {
        rc = bad(err, path, "the point or mu count");
        goto out;
    }
    sh->n = n;
    sh->label = sq_malloc((size_t)n * sizeof *sh->label);
    sh->x = sq_malloc(3 * (size_t)n * sizeof *sh->x);
    sh->w = sq_malloc(3 * (size_t)n * sizeof *sh->w);
    if (!sh->label || !sh->x || !sh->w) { rc = sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL, NULL); goto out; }
    for (i = 0; i < n; i++) {
        int64_t lab;
        if (fread(&lab, 8, 1, f) != 1 || fread(sh->x + 3 * i, 8, 3, f) != 3) { rc = bad(err, path, "the points"); goto out; }
        sh->label[i] = (long)lab;
    }
    if (fread(sh->w, 8, 3 * (size_t)n, f) != 3 * (size_t)n) { rc = bad(err, path, "the weights"); goto out; }
    for (i = 0; i < nmu; i++) {
        int32_t nk;
        if (fread(&sh->mu[i], 8, 1, f) != 1 || fread(&nk, 4, 1, f) != 1 || nk < 0 || nk > 100000) {
            rc = bad(err, path, "a mu step");
            goto out;
        }
        sh->nmu = i + 1;
        sh->nmodes[i] = nk;
        sh->id[i] = sq_malloc((size_t)(nk ? nk : 1) * sizeof *sh->id[i]);
        sh->freq[i] = sq_malloc((size_t)(nk ? nk : 1) * sizeof *sh->freq[i]);
        sh->real[i] = sq_malloc((size_t)(nk ? nk : 1) * sizeof *sh->real[i]);
        sh->shape[i] = sq_malloc((size_t)(nk ? nk : 1) * 3 * (size_t)n * sizeof *sh->shape[i]);
        if (!sh->id[i] || !sh->freq[i] || !sh->real[i] || !sh->shape[i]) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL, NULL);
            goto out;
        }
        for (k = 0; k < nk; k++) {
            int32_t id;
            if (fread(&id, 4, 1, f) != 1 || fread(&sh->freq[i][k], 8, 1, f) != 1 || fread(&sh->real[i][k], 8, 1, f) != 1) {
                rc = bad(err, path, "a mode");
                goto out;
            }
            sh->id[i][k] = id;
        }
        if (nk && fread(sh->shape[i], sizeof(float complex), (size_t)nk * 3 * (size_t)n, f) != (size_t)nk * 3 * (size_t)n) {
            rc = bad(err, path, "the shapes");
            goto out;
        }
    }
    if (fgetc(f) != EOF) rc = bad(err, path, "bytes after the last mu");
out:
    fclose(f);
    if (rc != SQ_OK) pl_shapes_free(sh);
    return rc;
}

/* The MAC of every pair as two real products: with x = xr + i xi weighted by sqrt(w), x^H y =
 * [xr; xi]^T [yr; yi] + i [xr; xi]^T [yi; -yr]. */
int pl_shapes_mac(const pl_shapes *a, int ia, const pl_shapes *b, int ib, double *mac, sq_error *err)
{
    size_t n3 = 3 * (size_t)a->n, t, n2 = 2 * n3;
    int na = a->nmodes[ia], nb = b->nmodes[ib], j, k;
    double *X, *Y, *Z, *re, *im, *xx, *yy;
    if (a->n != b->n) return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, NULL, NULL, NULL,
                                          "the two runs' shapes are at %d and %d points: another mesh", a->n, b->n);
    for (t = 0; t < (size_t)a->n; t++)
        if (a->label[t] != b->label[t])
            return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, NULL, NULL, NULL,
                                "the two runs' shapes are at other nodes (%ld against %ld): another mesh", a->label[t], b->label[t]);
    if (na == 0 || nb == 0 || n3 == 0) {
        for (j = 0; j < na * nb; j++) mac[j] = 0;
        return SQ_OK;
    }
    X = sq_malloc((n2 * ((size_t)na + 2 * (size_t)nb) + 2 * (size_t)na * nb + (size_t)na + nb) * sizeof *X);
    if (!X) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    Y = X + n2 * na;
    Z = Y + n2 * nb;
    re = Z + n2 * nb;
    im = re + (size_t)na * nb;
    xx = im + (size_t)na * nb;
    yy = xx + na;
    for (j = 0; j < na; j++) {
        double *x = X + n2 * j, s = 0;
        for (t = 0; t < n3; t++) {
            double w = a->w ? sqrt(fmax(a->w[t], 0)) : 1;
            float complex v = a->shape[ia][(size_t)j * n3 + t];
            x[t] = w * crealf(v);
            x[n3 + t] = w * cimagf(v);
            s += x[t] * x[t] + x[n3 + t] * x[n3 + t];
        }
        xx[j] = s;
    }
    for (k = 0; k < nb; k++) {
        double *y = Y + n2 * k, *z = Z + n2 * k, s = 0;
        for (t = 0; t < n3; t++) {
            double w = a->w ? sqrt(fmax(a->w[t], 0)) : 1;
            float complex v = b->shape[ib][(size_t)k * n3 + t];
            y[t] = w * crealf(v);
            y[n3 + t] = w * cimagf(v);
            z[t] = y[n3 + t];
            z[n3 + t] = -y[t];
            s += y[t] * y[t] + y[n3 + t] * y[n3 + t];
        }
        yy[k] = s;
    }
    sq_gemm(1, na, nb, (int)n2, 1.0, X, (int)n2, Y, (int)n2, 0.0, re, na);
    sq_gemm(1, na, nb, (int)n2, 1.0, X, (int)n2, Z, (int)n2, 0.0, im, na);
    for (j = 0; j < na; j++)
        for (k = 0; k < nb; k++) {
            double r = re[(size_t)k * na + j], i = im[(size_t)k * na + j];
            mac[(size_t)j * nb + k] = xx[j] > 0 && yy[k] > 0 ? (r * r + i * i) / (xx[j] * yy[k]) : 0;
        }
    sq_free(X);
    return SQ_OK;
}
