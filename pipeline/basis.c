/* basis.c: a sweep's basis (pipeline.reuse): the basis case's static contact state and real
 * modes as the run directory's basis.bin ("squeal.basis/1"), written by that case before its
 * case file, read by every other case of the run as the start of its static step and of its
 * real modes' subspace iteration (fe_cea_study.start, start_modes). A case's result depends on
 * its start only within the solvers' tolerances (the contact to 1e-10, the modes' residuals to
 * cea.ritz_tol, else Lanczos afresh); the same file for every case keeps a run's numbers the
 * same whichever process or rank runs a case.
 *
 * Layout (native byte order):
 *   "squeal.basis/1\n\0"               16 bytes
 *   char[64] the basis case's name
 *   int64 nfull, int64 np, int64 nfree, int32 modes, int32 guards
 *   fe_cea_bearing_lin (the hub unit's linearisation, this build's layout: a file for the
 *   processes of one run, not for keeping)
 *   nfull x float64 displacements, np x uint8 active, (modes + guards) x float64 omega^2,
 *   (modes + guards) x nfree x float64 shapes (M-orthonormal, column by column) */
#include "pl_impl.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const char magic[16] = "squeal.basis/1\n";

int pl_basis_write(const char *path, const char *name, const fe_cea_run *r, const fe_cea_bearing_lin *bl, sq_error *err)
{
    char tmp[4200], nm[64];
    FILE *f;
    int64_t nfull = r->dofs ? r->dofs->nfull : 0, np = r->contact.np, nfree = r->modes.nfree;
    int32_t nm_ = r->modes.n, ng = r->modes.nguard;
    size_t cols = (size_t)nm_ + (size_t)ng;
    int ok;
    memset(nm, 0, sizeof nm);
    snprintf(nm, sizeof nm, "%s", name);
    if (sq_pathf(tmp, sizeof tmp, err, "%s.tmp", path) != SQ_OK) return err->status;
    if (!(f = fopen(tmp, "wb"))) return sq_error_set(err, SQ_ERR_IO, tmp, 0, 0, NULL, NULL, NULL, "%s", strerror(errno));
    ok = fwrite(magic, 1, 16, f) == 16 && fwrite(nm, 1, 64, f) == 64 && fwrite(&nfull, 8, 1, f) == 1 &&
         fwrite(&np, 8, 1, f) == 1 && fwrite(&nfree, 8, 1, f) == 1 && fwrite(&nm_, 4, 1, f) == 1 &&
         fwrite(&ng, 4, 1, f) == 1 && fwrite(bl, sizeof *bl, 1, f) == 1;
    ok = ok && fwrite(r->contact.u, 8, (size_t)nfull, f) == (size_t)nfull;
    ok = ok && fwrite(r->contact.active, 1, (size_t)np, f) == (size_t)np;
    ok = ok && fwrite(r->modes.omega2, 8, cols, f) == cols;
    ok = ok && fwrite(r->modes.phi, 8, cols * (size_t)nfree, f) == cols * (size_t)nfree;
    if (fclose(f) != 0) ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot write the sweep's basis");
    }
    return SQ_OK;
}

void pl_basis_free(pl_basis *b)
{
    if (!b) return;
    sq_free(b->contact.u);
    sq_free(b->contact.active);
    fe_modes_free(&b->modes);
    memset(b, 0, sizeof *b);
}

static int bad(sq_error *err, const char *path, const char *what)
{
    return sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL, "not a complete squeal.basis/1 file: %s", what);
}

int pl_basis_read(const char *path, int64_t nfull_want, pl_basis *b, sq_error *err)
{
    FILE *f = fopen(path, "rb");
    char head[16];
    int64_t nfull, np, nfree;
    int32_t nm, ng;
    size_t cols, i;
    int rc = SQ_OK;
    memset(b, 0, sizeof *b);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "%s", strerror(errno));
    if (fread(head, 1, 16, f) != 16 || memcmp(head, magic, 16)) { rc = bad(err, path, "no squeal.basis/1 header"); goto done; }
    if (fread(b->name, 1, 64, f) != 64 || fread(&nfull, 8, 1, f) != 1 || fread(&np, 8, 1, f) != 1 ||
        fread(&nfree, 8, 1, f) != 1 || fread(&nm, 4, 1, f) != 1 || fread(&ng, 4, 1, f) != 1 ||
        fread(&b->bearing, sizeof b->bearing, 1, f) != 1) {
        rc = bad(err, path, "short header");
        goto done;
    }
    b->name[63] = 0;
    if (nfull != nfull_want || np < 0 || nfree <= 0 || nfree > nfull || nm < 1 || ng < 0 || nm > 100000 || ng > 100000) {
        rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL,
                          "the basis holds %lld DOFs, %lld contact points, %d modes: not of this corner (%lld DOFs)",
                          (long long)nfull, (long long)np, (int)nm, (long long)nfull_want);
        goto done;
    }
    cols = (size_t)nm + (size_t)ng;
    b->contact.np = (int)np;
    b->contact.u = sq_malloc((size_t)nfull * sizeof *b->contact.u);
    b->contact.active = sq_malloc((size_t)(np ? np : 1));
    b->modes.omega2 = sq_malloc(cols * sizeof *b->modes.omega2);
    b->modes.freq_hz = sq_malloc(cols * sizeof *b->modes.freq_hz);
    b->modes.residual = sq_calloc(cols, sizeof *b->modes.residual);
    b->modes.phi = sq_malloc(cols * (size_t)nfree * sizeof *b->modes.phi);
    if (!b->contact.u || !b->contact.active || !b->modes.omega2 || !b->modes.freq_hz || !b->modes.residual || !b->modes.phi) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if (fread(b->contact.u, 8, (size_t)nfull, f) != (size_t)nfull ||
        fread(b->contact.active, 1, (size_t)np, f) != (size_t)np || fread(b->modes.omega2, 8, cols, f) != cols ||
        fread(b->modes.phi, 8, cols * (size_t)nfree, f) != cols * (size_t)nfree || fgetc(f) != EOF) {
        rc = bad(err, path, "its arrays are not the header's sizes");
        goto done;
    }
    for (i = 0; i < cols; i++) b->modes.freq_hz[i] = b->modes.omega2[i] > 0 ? sqrt(b->modes.omega2[i]) / (2 * SQ_PI) : 0;
    b->modes.n = nm;
    b->modes.nguard = ng;
    b->modes.nfree = nfree;
done:
    fclose(f);
    if (rc != SQ_OK) pl_basis_free(b);
    return rc;
}
