/* study.c: parameter studies over config keys (squeal study) -- the points of a full grid or a
 * Latin hypercube over the varied keys, each point a run of the pipeline with the point's values
 * as --set assignments (DIR/points/pNNN/); the points' list, kept to resume; the table of every
 * point's cases (study.csv, study.json) and the plots of Sq, contact ratio and the strongest
 * growth against each varied key. The runs themselves are the driver's (pl_open, pl_case_run). */
#include "pl.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int nomem(sq_error *err)
{
    return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
}

/* ---- the points ----------------------------------------------------------------------------- */

/* Splits text at the commas outside brackets, braces and quotes into k->v[]. */
static int split_values(const char *arg, const char *text, pl_study_key *k, sq_error *err)
{
    const char *p = text, *start = text;
    int depth = 0, cap = 0;
    char quote = 0;
    for (;; p++) {
        if (quote) {
            if (*p == quote) quote = 0;
            else if (!*p) break;
            continue;
        }
        if (*p == '"' || *p == '\'') quote = *p;
        else if (*p == '[' || *p == '{') depth++;
        else if ((*p == ']' || *p == '}') && depth > 0) depth--;
        if ((*p == ',' && depth == 0) || !*p) {
            size_t n = (size_t)(p - start);
            while (n > 0 && (*start == ' ' || *start == '\t')) start++, n--;
            while (n > 0 && (start[n - 1] == ' ' || start[n - 1] == '\t')) n--;
            if (n == 0)
                return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, arg, NULL, "KEY=V1,V2,...", "an empty value");
            if (k->nv == cap) {
                char **v = sq_realloc(k->v, (size_t)(cap = cap ? 2 * cap : 8) * sizeof *v);
                if (!v) return nomem(err);
                k->v = v;
            }
            if (!(k->v[k->nv] = sq_malloc(n + 1))) return nomem(err);
            memcpy(k->v[k->nv], start, n);
            k->v[k->nv++][n] = 0;
            if (!*p) break;
            start = p + 1;
        }
    }
    if (quote || depth)
        return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, arg, NULL, "KEY=V1,V2,...",
                            quote ? "an unclosed quote" : "an unclosed bracket");
    return SQ_OK;
}

/* "LO..HI" of two numbers: a range (1), else 0. */
static int parse_range(const char *v, double *lo, double *hi)
{
    const char *dd = strstr(v, "..");
    char a[64];
    size_t n;
    if (!dd || (n = (size_t)(dd - v)) == 0 || n >= sizeof a) return 0;
    memcpy(a, v, n);
    a[n] = 0;
    return sq_parse_double(a, lo) == 0 && sq_parse_double(dd + 2, hi) == 0;
}

/* A reproducible generator of the sample (splitmix64). */
static unsigned long long next_random(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double uniform01(unsigned long long *s)
{
    return (double)(next_random(s) >> 11) * (1.0 / 9007199254740992.0);
}

/* A random permutation of 0..n-1 (Fisher-Yates). */
static void permute(int *p, int n, unsigned long long *s)
{
    int i;
    for (i = 0; i < n; i++) p[i] = i;
    for (i = n - 1; i > 0; i--) {
        int j = (int)(next_random(s) % (unsigned long long)(i + 1)), t = p[i];
        p[i] = p[j];
        p[j] = t;
    }
}

static int set_value(pl_study *s, int p, int k, const char *text, sq_error *err)
{
    if (!(s->val[(size_t)p * (size_t)s->nkeys + (size_t)k] = sq_strdup(text))) return nomem(err);
    return SQ_OK;
}

int pl_study_make(pl_study *s, const char *const *vary, int nvary, int sample, unsigned long seed, sq_error *err)
{
    int i, j, rc;
    double grid = 1;
    memset(s, 0, sizeof *s);
    s->sample = sample;
    s->seed = seed;
    if (nvary < 1) return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, NULL, NULL, NULL, "a study varies at least one key (--vary KEY=V1,V2,...)");
    if (nvary > PL_STUDY_MAX_KEYS)
        return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, NULL, NULL, NULL, "more than %d varied keys", PL_STUDY_MAX_KEYS);
    if (sample < 0 || sample > PL_STUDY_MAX_POINTS)
        return sq_error_set(err, SQ_ERR_ARG, "--sample", 0, 0, NULL, NULL, NULL, "a sample of 1 to %d points", PL_STUDY_MAX_POINTS);
    for (i = 0; i < nvary; i++) {
        pl_study_key *k = &s->key[i];
        const char *eq = strchr(vary[i], '=');
        size_t n = eq ? (size_t)(eq - vary[i]) : 0;
        s->nkeys = i + 1;
        if (!eq || n == 0 || n >= sizeof k->key || !eq[1])
            return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, vary[i], NULL, "KEY=V1,V2,... or KEY=LO..HI", NULL);
        memcpy(k->key, vary[i], n);
        k->key[n] = 0;
        for (j = 0; j < i; j++)
            if (!strcmp(s->key[j].key, k->key))
                return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, k->key, NULL, NULL, "the key is varied twice");
        if ((rc = split_values(vary[i], eq + 1, k, err)) != SQ_OK) return rc;
        if (k->nv == 1 && parse_range(k->v[0], &k->lo, &k->hi)) {
            if (!sample)
                return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, vary[i], NULL, NULL,
                                    "a range LO..HI is sampled: give --sample N (or list the grid's values)");
            if (!(k->hi > k->lo))
                return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, vary[i], NULL, "LO < HI", NULL);
            k->range = 1;
        }
        k->numeric = 1;
        for (j = 0; j < k->nv && !k->range; j++) {
            double x;
            k->numeric &= sq_parse_double(k->v[j], &x) == 0;
        }
        grid *= k->range ? 1 : k->nv;
    }
    if (!sample && grid > PL_STUDY_MAX_POINTS)
        return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, NULL, NULL, NULL,
                            "the grid has %.0f points, more than %d: sample it (--sample N)", grid, PL_STUDY_MAX_POINTS);
    s->npoints = sample ? sample : (int)grid;
    if (!(s->val = sq_calloc((size_t)s->npoints * (size_t)s->nkeys, sizeof *s->val))) return nomem(err);
    if (!sample) { /* the full grid, the first key slowest */
        int p;
        for (p = 0; p < s->npoints; p++) {
            int rest = p;
            for (j = s->nkeys - 1; j >= 0; j--) {
                if ((rc = set_value(s, p, j, s->key[j].v[rest % s->key[j].nv], err)) != SQ_OK) return rc;
                rest /= s->key[j].nv;
            }
        }
        return SQ_OK;
    }
    { /* a Latin hypercube: each key's range in N strata, each stratum once (a random point in
       * it); a listed key's values each ~N/L times, in a random order */
        unsigned long long st = (unsigned long long)seed * 0x2545f4914f6cdd1dULL + 1;
        int *perm = sq_malloc((size_t)sample * sizeof *perm), p;
        if (!perm) return nomem(err);
        for (j = 0; j < s->nkeys; j++) {
            const pl_study_key *k = &s->key[j];
            permute(perm, sample, &st);
            for (p = 0; p < sample; p++) {
                char text[64];
                if (k->range) {
                    double x = k->lo + (k->hi - k->lo) * (perm[p] + uniform01(&st)) / sample;
                    snprintf(text, sizeof text, "%.6g", x);
                    rc = set_value(s, p, j, text, err);
                } else {
                    rc = set_value(s, p, j, k->v[(long)perm[p] * k->nv / sample], err);
                }
                if (rc != SQ_OK) break;
            }
            if (rc != SQ_OK) break;
        }
        sq_free(perm);
        return rc;
    }
}

void pl_study_free(pl_study *s)
{
    int i, j;
    if (!s) return;
    for (i = 0; i < s->nkeys; i++) {
        for (j = 0; j < s->key[i].nv; j++) sq_free(s->key[i].v[j]);
        sq_free(s->key[i].v);
    }
    if (s->val)
        for (i = 0; i < s->npoints * s->nkeys; i++) sq_free(s->val[i]);
    sq_free(s->val);
    memset(s, 0, sizeof *s);
}

const char *pl_study_value(const pl_study *s, int p, int k)
{
    return s->val[(size_t)p * (size_t)s->nkeys + (size_t)k];
}

int pl_study_point_name(int p, char *name, size_t n)
{
    return snprintf(name, n, "p%03d", p + 1) < (int)n ? SQ_OK : SQ_ERR_ARG;
}

int pl_study_point_sets(const pl_study *s, int p, char (*buf)[PL_STUDY_SET_LEN], const char **sets, sq_error *err)
{
    int k;
    for (k = 0; k < s->nkeys; k++) {
        if (snprintf(buf[k], PL_STUDY_SET_LEN, "%s=%s", s->key[k].key, pl_study_value(s, p, k)) >= PL_STUDY_SET_LEN)
            return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, s->key[k].key, NULL, NULL, "a value longer than %d characters",
                                PL_STUDY_SET_LEN - 2);
        sets[k] = buf[k];
    }
    return SQ_OK;
}

/* ---- the values, checked before any point runs -------------------------------------------- */

/* The corner study's keys of one assignment (its schema alone: the mesh is not read). */
static int corner_check(const char *path, const char *set, sq_error *err)
{
    sq_doc *doc = NULL;
    fe_cea_study *cs = sq_calloc(1, sizeof *cs);
    int rc;
    if (!cs) return nomem(err);
    if ((rc = sq_doc_load_file(path, &doc, err)) == SQ_OK && (rc = sq_doc_override(doc, &fe_cea_schema, set, err)) == SQ_OK)
        rc = sq_schema_fill(&fe_cea_schema, sq_doc_root(doc), "", cs, err);
    sq_schema_free(&fe_cea_schema, cs);
    sq_free(cs);
    sq_doc_free(&doc);
    return rc;
}

int pl_study_check(const pl_study *s, const char *config, const char *const *sets, int nsets, sq_error *err)
{
    const char **all = sq_malloc((size_t)(nsets + 1) * sizeof *all);
    char buf[PL_STUDY_SET_LEN], corner[4096] = "";
    int p, k, q, i, rc = SQ_OK;
    if (!all) return nomem(err);
    for (i = 0; i < nsets; i++) { /* a key is varied or set, not both */
        for (k = 0; k < s->nkeys; k++) {
            size_t n = strlen(s->key[k].key);
            if (!strncmp(sets[i], s->key[k].key, n) && sets[i][n] == '=') {
                sq_free(all);
                return sq_error_set(err, SQ_ERR_ARG, "--vary", 0, 0, s->key[k].key, NULL, NULL,
                                    "the key is also given by --set %s: vary it or set it", sets[i]);
            }
        }
    }
    for (k = 0; k < s->nkeys && rc == SQ_OK; k++)
        for (p = 0; p < s->npoints && rc == SQ_OK; p++) {
            const char *key = s->key[k].key, *v = pl_study_value(s, p, k);
            int n = 0;
            for (q = 0; q < p && strcmp(pl_study_value(s, q, k), v); q++) ;
            if (q < p) continue; /* this value was checked */
            snprintf(buf, sizeof buf, "%s=%s", key, v);
            if (!strncmp(key, "corner.", 7)) {
                if (!corner[0]) { /* the corner study the points' pipeline keys name */
                    pl_config pc;
                    for (i = 0; i < nsets; i++)
                        if (!strncmp(sets[i], "pipeline.", 9)) all[n++] = sets[i];
                    if ((rc = pl_config_load(config, all, n, &pc, err)) == SQ_OK)
                        rc = sq_path_beside(config, pc.corner_config, corner, sizeof corner, err);
                    pl_config_free(&pc);
                    if (rc != SQ_OK) break;
                }
                rc = corner_check(corner, buf + 7, err);
            } else {
                int pipe = !strncmp(key, "pipeline.", 9);
                for (i = 0; i < nsets; i++)
                    if (strncmp(sets[i], "corner.", 7) && (strncmp(sets[i], "pipeline.", 9) == 0) == pipe) all[n++] = sets[i];
                all[n++] = buf;
                if (pipe) {
                    pl_config pc;
                    rc = pl_config_load(config, all, n, &pc, err);
                    pl_config_free(&pc);
                } else {
                    mbd_config *cfg = sq_calloc(1, sizeof *cfg);
                    if (!cfg) {
                        rc = nomem(err);
                        break;
                    }
                    rc = mbd_config_load(config, all, n, cfg, err);
                    mbd_config_free(cfg);
                    sq_free(cfg);
                }
            }
            if (rc != SQ_OK && err && !strncmp(err->file, "--set", 5)) { /* the user gave it as --vary KEY */
                char f[sizeof err->file];
                int corner_key = !strncmp(key, "corner.", 7) && err->file[5] == ' ';
                snprintf(f, sizeof f, "--vary%s%s", corner_key ? " corner." : "", err->file + 5 + corner_key);
                memcpy(err->file, f, sizeof f);
            }
        }
    sq_free(all);
    return rc;
}

/* ---- the points' list: what a resumed study must be --------------------------------------- */

static void points_csv(const pl_study *s, sq_csv *c)
{
    sq_buf h;
    int p, k;
    sq_buf_init(&h);
    sq_buf_puts(&h, "point");
    for (k = 0; k < s->nkeys; k++) sq_buf_printf(&h, ",%s", s->key[k].key);
    sq_csv_init(c, h.failed ? "point" : h.data);
    sq_buf_free(&h);
    for (p = 0; p < s->npoints; p++) {
        char name[16];
        pl_study_point_name(p, name, sizeof name);
        sq_csv_str(c, name);
        for (k = 0; k < s->nkeys; k++) sq_csv_str(c, pl_study_value(s, p, k));
        sq_csv_endrow(c);
    }
}

int pl_study_begin(const pl_study *s, const char *dir, int resume, sq_error *err)
{
    char path[4096];
    sq_csv c;
    int rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "study_points.csv", err)) != SQ_OK) return rc;
    points_csv(s, &c);
    if (c.buf.failed) {
        sq_csv_free(&c);
        return nomem(err);
    }
    if (resume) { /* the same points, or another study */
        FILE *f = fopen(path, "rb");
        if (f) {
            sq_buf old;
            char chunk[4096];
            size_t n;
            sq_buf_init(&old);
            while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) sq_buf_append(&old, chunk, n);
            fclose(f);
            rc = old.failed ? nomem(err) : SQ_OK;
            if (rc == SQ_OK && (old.len != c.buf.len || memcmp(old.data, c.buf.data, old.len)))
                rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL,
                                  "%s holds another study (other keys, values, sample or seed): resume it with "
                                  "the --vary, --sample and --seed it was started with, or use another --out", dir);
            sq_buf_free(&old);
            if (rc != SQ_OK) {
                sq_csv_free(&c);
                return rc;
            }
        }
    }
    rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    return rc;
}

/* ---- the table ------------------------------------------------------------------------------ */

/* The strongest growth of a case over its mu list: real part, frequency, mu (NaN when none grows). */
static void strongest(const pl_case *c, double *real, double *freq, double *mu, int *pairs)
{
    int i, k;
    *real = *freq = *mu = NAN;
    *pairs = 0;
    for (i = 0; i < c->nmu; i++)
        for (k = 0; k < c->nun[i]; k++) {
            (*pairs)++;
            if (!(c->un[i][k][1] <= *real)) {
                *real = c->un[i][k][1];
                *freq = c->un[i][k][0];
                *mu = c->mu[i];
            }
        }
}

/* One row of the plots' data: the point, the key values as numbers (or level indices), and per
 * pad Sq, contact ratio, and the case's strongest growth. */
#define ROW_W (PL_STUDY_MAX_KEYS + 3)

static double key_x(const pl_study *s, int k, const char *v)
{
    double x;
    int j;
    if (s->key[k].range || s->key[k].numeric) return sq_parse_double(v, &x) == 0 ? x : NAN;
    for (j = 0; j < s->key[k].nv; j++)
        if (!strcmp(s->key[k].v[j], v)) return j;
    return NAN;
}

void pl_study_plot_name(const pl_study *s, int k, char *name, size_t n)
{
    size_t i, m = (size_t)snprintf(name, n, "study_%s.png", s->key[k].key);
    for (i = 6; i < m && i + 4 < n && i + 4 < m; i++) /* the key as a file name: no '/', no spaces */
        if (!((name[i] >= 'a' && name[i] <= 'z') || (name[i] >= 'A' && name[i] <= 'Z') ||
              (name[i] >= '0' && name[i] <= '9') || name[i] == '.' || name[i] == '_' || name[i] == '-'))
            name[i] = '_';
}

/* study_KEY.png: Sq, contact ratio and the strongest growth against key k, a series per case and
 * pad (the other keys' values spread the points at one value of this one). */
static int key_plot(const char *dir, const pl_study *s, int k, const double *rows, int nrows, int ncases,
                    const char *const *names, int npads, char (*pad_names)[32], sq_error *err)
{
    enum { MAXS = 2 * PL_MAX_PADS * 8 };
    rp_series sr[3][MAXS];
    rp_panel pl[3];
    rp_categories ct[3];
    char lab[MAXS][112], path[4096], file[160], xl[200], title[3][240];
    int c, p, ns = 0, ng = 0, i, rc;
    double *x = sq_malloc((size_t)(nrows ? nrows : 1) * ROW_W * sizeof *x);
    if (!x) return nomem(err);
    memcpy(x, rows, (size_t)nrows * ROW_W * sizeof *x);
    for (c = 0; c < ncases && c < 8; c++) {
        for (p = 0; p < npads && ns < MAXS; p++, ns++) {
            /* rows are (point, case, pad): this series' rows start at c * npads + p, stride ncases * npads */
            int first = c * npads + p, stride = ncases * npads, n = nrows > first ? (nrows - first + stride - 1) / stride : 0;
            snprintf(lab[ns], sizeof lab[ns], "%s, %s pad", names[c], pad_names[p]);
            sr[0][ns] = (rp_series){lab[ns], x + (size_t)first * ROW_W + k, x + (size_t)first * ROW_W + PL_STUDY_MAX_KEYS,
                                    (size_t)n, (size_t)stride * ROW_W, "points pt 7 ps 1.2", NULL};
            sr[1][ns] = sr[0][ns];
            sr[1][ns].y = x + (size_t)first * ROW_W + PL_STUDY_MAX_KEYS + 1;
        }
        if (ng < MAXS) { /* the growth: one series per case (the first pad's rows) */
            int first = c * npads, stride = ncases * npads, n = nrows > first ? (nrows - first + stride - 1) / stride : 0;
            sr[2][ng] = (rp_series){names[c], x + (size_t)first * ROW_W + k, x + (size_t)first * ROW_W + PL_STUDY_MAX_KEYS + 2,
                                    (size_t)n, (size_t)stride * ROW_W, "points pt 5 ps 1.2", NULL};
            ng++;
        }
    }
    snprintf(xl, sizeof xl, "%s", s->key[k].key);
    snprintf(title[0], sizeof title[0], "Pad pressure unevenness Sq against %s", s->key[k].key);
    snprintf(title[1], sizeof title[1], "Contact ratio against %s", s->key[k].key);
    snprintf(title[2], sizeof title[2], "Strongest growth (largest real part over the mu list; none unstable: no point)");
    pl[0] = (rp_panel){title[0], xl, "Sq [MPa]", 0, sr[0], ns, 0, 0, NULL};
    pl[1] = (rp_panel){title[1], xl, "closed / nominal area [-]", 0, sr[1], ns, 0, 0, NULL};
    pl[2] = (rp_panel){title[2], xl, "real part [1/s]", 0, sr[2], ng, 1, 0, NULL};
    for (i = 0; i < nrows; i++) x[(size_t)i * ROW_W + PL_STUDY_MAX_KEYS] *= 1e-6; /* Sq in MPa */
    pl_study_plot_name(s, k, file, sizeof file);
    if ((rc = sq_path_join(path, sizeof path, dir, file, err)) == SQ_OK) {
        if (s->key[k].range || s->key[k].numeric) {
            rc = rp_plot(path, pl, 3, 1000, 1100, err);
        } else {
            for (i = 0; i < 3; i++) ct[i] = (rp_categories){(const char *const *)s->key[k].v, s->key[k].nv, 0};
            rc = rp_plot_categories(path, pl, ct, 3, 1000, 1100, err);
        }
    }
    sq_free(x);
    return rc;
}

int pl_study_table(const pl_study *s, const char *dir, const char *config, const char *const *names, int ncases,
                   sq_error *err)
{
    sq_csv csv;
    sq_json j;
    sq_buf h;
    pl_case *c = sq_malloc(sizeof *c);
    double *rows = NULL;
    char pad_names[PL_MAX_PADS][32];
    int p, i, k, q, rc = SQ_OK, nrows = 0, npads = -1;
    char path[4096];
    if (!c) return nomem(err);
    sq_buf_init(&h);
    sq_buf_puts(&h, "point");
    for (k = 0; k < s->nkeys; k++) sq_buf_printf(&h, ",%s", s->key[k].key);
    sq_buf_puts(&h, ",case,steering_wheel_angle_deg,pad,sq_Pa,mean_pressure_Pa,contact_ratio,normal_force_N,"
                    "unstable_pairs,strongest_real_per_s,strongest_freq_hz,strongest_mu,warnings");
    sq_csv_init(&csv, h.failed ? "point" : h.data);
    sq_buf_free(&h);
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, PL_STUDY_FORMAT);
    sq_json_str(&j, "config", config);
    sq_json_str(&j, "design", s->sample ? "latin hypercube" : "full grid");
    if (s->sample) {
        sq_json_int(&j, "sample", s->sample);
        sq_json_int(&j, "seed", (long)s->seed);
    }
    sq_json_array_begin(&j, "keys");
    for (k = 0; k < s->nkeys; k++) {
        sq_json_object_begin(&j, NULL);
        sq_json_str(&j, "key", s->key[k].key);
        if (s->key[k].range) {
            double r[2] = {s->key[k].lo, s->key[k].hi};
            sq_json_nums(&j, "range", r, 2);
        } else {
            sq_json_array_begin(&j, "values");
            for (i = 0; i < s->key[k].nv; i++) sq_json_str(&j, NULL, s->key[k].v[i]);
            sq_json_array_end(&j);
        }
        sq_json_object_end(&j);
    }
    sq_json_array_end(&j);
    if (!(rows = sq_malloc((size_t)s->npoints * (size_t)(ncases ? ncases : 1) * PL_MAX_PADS * ROW_W * sizeof *rows))) {
        rc = nomem(err);
        goto done;
    }
    sq_json_array_begin(&j, "points");
    for (p = 0; p < s->npoints && rc == SQ_OK; p++) {
        char name[16];
        pl_study_point_name(p, name, sizeof name);
        sq_json_object_begin(&j, NULL);
        sq_json_str(&j, "point", name);
        sq_json_object_begin(&j, "values");
        for (k = 0; k < s->nkeys; k++) sq_json_str(&j, s->key[k].key, pl_study_value(s, p, k));
        sq_json_object_end(&j);
        sq_json_array_begin(&j, "cases");
        for (i = 0; i < ncases; i++) {
            char cd[4300];
            double real, freq, mu;
            int pairs;
            if ((rc = sq_pathf(cd, sizeof cd, err, "%s/points/%s/cases/%s", dir, name, names[i])) != SQ_OK) break;
            if ((rc = pl_case_read(cd, c, err)) != SQ_OK) break;
            if (npads < 0) {
                npads = c->npads;
                for (q = 0; q < npads; q++) snprintf(pad_names[q], sizeof pad_names[q], "%s", c->pad[q].name);
            } else if (c->npads != npads) {
                rc = sq_error_set(err, SQ_ERR_INPUT, cd, 0, 0, NULL, NULL, NULL,
                                  "the case has %d pads, the study's first %d: a study's points share the corner's pads",
                                  c->npads, npads);
                break;
            }
            strongest(c, &real, &freq, &mu, &pairs);
            sq_json_object_begin(&j, NULL);
            sq_json_str(&j, "case", names[i]);
            sq_json_num(&j, "steering_wheel_angle_deg", c->swa);
            sq_json_array_begin(&j, "pads");
            for (q = 0; q < c->npads; q++) {
                double *row = rows + (size_t)nrows++ * ROW_W;
                sq_csv_str(&csv, name);
                for (k = 0; k < s->nkeys; k++) sq_csv_str(&csv, pl_study_value(s, p, k));
                sq_csv_str(&csv, names[i]);
                sq_csv_num(&csv, c->swa);
                sq_csv_str(&csv, c->pad[q].name);
                sq_csv_num(&csv, c->pad[q].sq);
                sq_csv_num(&csv, c->pad[q].mean_p);
                sq_csv_num(&csv, c->pad[q].cr);
                sq_csv_num(&csv, c->pad[q].fn);
                sq_csv_num(&csv, pairs);
                sq_csv_num(&csv, real);
                sq_csv_num(&csv, freq);
                sq_csv_num(&csv, mu);
                sq_csv_num(&csv, c->warn.n);
                sq_csv_endrow(&csv);
                sq_json_object_begin(&j, NULL);
                sq_json_str(&j, "pad", c->pad[q].name);
                sq_json_num(&j, "sq_Pa", c->pad[q].sq);
                sq_json_num(&j, "mean_pressure_Pa", c->pad[q].mean_p);
                sq_json_num(&j, "contact_ratio", c->pad[q].cr);
                sq_json_num(&j, "normal_force_N", c->pad[q].fn);
                sq_json_object_end(&j);
                for (k = 0; k < PL_STUDY_MAX_KEYS; k++) row[k] = k < s->nkeys ? key_x(s, k, pl_study_value(s, p, k)) : NAN;
                row[PL_STUDY_MAX_KEYS] = c->pad[q].sq;
                row[PL_STUDY_MAX_KEYS + 1] = c->pad[q].cr;
                row[PL_STUDY_MAX_KEYS + 2] = real;
            }
            sq_json_array_end(&j);
            sq_json_int(&j, "unstable_pairs", pairs);
            sq_json_object_begin(&j, "strongest");
            sq_json_num(&j, "real_per_s", real);
            sq_json_num(&j, "freq_hz", freq);
            sq_json_num(&j, "mu", mu);
            sq_json_object_end(&j);
            sq_json_warnings(&j, "warnings", &c->warn);
            sq_json_object_end(&j);
        }
        sq_json_array_end(&j);
        sq_json_object_end(&j);
    }
    sq_json_array_end(&j);
    sq_json_object_end(&j);
    if (rc != SQ_OK) goto done;
    if (csv.buf.failed || !sq_json_text(&j)) {
        rc = nomem(err);
        goto done;
    }
    if ((rc = sq_path_join(path, sizeof path, dir, "study.csv", err)) != SQ_OK || (rc = sq_csv_write(&csv, path, err)) != SQ_OK)
        goto done;
    if ((rc = sq_path_join(path, sizeof path, dir, "study.json", err)) != SQ_OK ||
        (rc = sq_file_write_atomic(path, sq_json_text(&j), strlen(sq_json_text(&j)), err)) != SQ_OK)
        goto done;
    for (k = 0; k < s->nkeys && rc == SQ_OK && npads > 0; k++)
        rc = key_plot(dir, s, k, rows, nrows, ncases, names, npads, pad_names, err);
done:
    sq_free(rows);
    sq_free(c);
    sq_csv_free(&csv);
    sq_json_free(&j);
    return rc;
}
