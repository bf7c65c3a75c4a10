/* helpers.c: temporary files and subprocess runs for the tests. */
#define _POSIX_C_SOURCE 200809L
#include "helpers.h"
#include "mbd_helpers.h"
#include "fe_helpers.h"
#include "core/sq.h"

#include <criterion/criterion.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

const char *th_tmpdir(const char *name, char *dir)
{
    const char *base = getenv("SQUEAL_TMP");
    char cmd[2200];
    if (!base || !*base) base = "/tmp/squeal-tests";
    snprintf(dir, 1024, "%s/%s.%ld", base, name, (long)getpid());
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    if (system(cmd) != 0) return NULL;
    return dir;
}

const char *th_write(const char *dir, const char *name, const char *text)
{
    static char path[1200];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "w");
    if (!f) return NULL;
    fputs(text, f);
    fclose(f);
    return path;
}

char *th_read(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    char *s;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s) s[n] = '\0';
    fclose(f);
    return s;
}

static void slurp(const char *path, char *buf, size_t n)
{
    char *s = th_read(path);
    if (!n) { free(s); return; }
    snprintf(buf, n, "%s", s ? s : "");
    free(s);
}

int th_run(const char *args, char *out, size_t nout, char *errbuf, size_t nerr)
{
    const char *bin = getenv("SQUEAL_BIN");
    char cmd[8192], fo[1100], fe[1100];
    char dbuf[1024];
    const char *dir = th_tmpdir("run", dbuf);
    int st;
    if (!bin || !*bin) bin = "build/squeal";
    snprintf(fo, sizeof fo, "%s/stdout", dir);
    snprintf(fe, sizeof fe, "%s/stderr", dir);
    snprintf(cmd, sizeof cmd, "%s %s >'%s' 2>'%s' </dev/null", bin, args, fo, fe);
    st = system(cmd);
    slurp(fo, out, nout);
    slurp(fe, errbuf, nerr);
    if (st == -1 || !WIFEXITED(st)) return -1;
    return WEXITSTATUS(st);
}

int th_lines(const char *s)
{
    int n = 0;
    for (; s && *s; s++)
        if (*s == '\n') n++;
    return n;
}

int th_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

mbd_config th_vehicle_load(const char *const *sets, int n)
{
    mbd_config c;
    sq_error e;
    char msg[1024];
    sq_error_clear(&e);
    cr_assert_eq(mbd_config_load(TH_VEHICLE, sets, n, &c, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    return c;
}

long th_alloc_sweep(const char *what, int (*fn)(const void *ctx, struct sq_error *e), const void *ctx, long max)
{
    long k;
    int ok = 0;
    for (k = 0; k < max && !ok; k++) {
        sq_error e;
        char msg[1024];
        int rc;
        sq_error_clear(&e); /* an error record given: a message rewritten on the way shows */
        sq_alloc_fail_after(k);
        rc = fn(ctx, &e);
        sq_alloc_fail_after(-1);
        if (rc == SQ_OK) ok = 1;
        else cr_assert_eq(rc, SQ_ERR_NOMEM, "%s: allocation %ld failed: status %d: %s", what, k, rc,
                          sq_error_format(&e, msg, sizeof msg));
    }
    cr_expect(ok, "%s: never succeeded", what);
    cr_expect(k >= 2, "%s: no allocation failed before it succeeded", what);
    cr_log_info("%s: succeeded after %ld failure points", what, k - 1);
    return k - 1;
}

void th_slope_sums(const fe_cea_study *s, const fe_cea_run *r, double sum[3], int *npairs)
{
    fe_contact_pair *act = malloc((size_t)(r->cs.np ? r->cs.np : 1) * sizeof *act);
    fe_cea_mode *cm = malloc(2 * (size_t)(r->modes.n ? r->modes.n : 1) * sizeof *cm);
    fe_cea_opts co = s->cea;
    sq_error e;
    char msg[1024];
    int q, na = 0, v, nc = 0;
    cr_assert(act && cm);
    sq_error_clear(&e);
    co.cstruct = NULL; /* real state matrix: its roots in conjugate pairs (a complex stiffness pairs them not) */
    co.cvisc = r->cvisc;
    co.gyro = NULL;
    for (v = 0; v < 3; v++) {
        na = 0;
        for (q = 0; q < r->cs.np; q++)
            if (r->contact.active[q]) {
                act[na] = r->cs.pairs[q];
                act[na].kn = r->contact.kn[q];
                act[na].N0 = r->contact.force[q];
                act[na].dmu_dv = -0.5 * v; /* s/m: 0, -0.5, -1 */
                na++;
            }
        cr_assert_eq(fe_cea_solve(&r->modes, r->dofs, act, na, 0.3, &co, cm, &nc, &e), SQ_OK, "%s",
                     sq_error_format(&e, msg, sizeof msg));
        /* every root a lightly damped pair (fe_cea_solve keeps the positive frequency): the sum over
         * the 2m states is twice the kept roots' */
        cr_assert_eq(nc, r->modes.n, "%d pairs of %d modes", nc, r->modes.n);
        sum[v] = 0;
        for (q = 0; q < nc; q++) sum[v] += 2 * cm[q].real_per_s;
    }
    *npairs = na;
    free(act);
    free(cm);
}
