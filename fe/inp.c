/* inp.c: reader for the Abaqus-style .inp subset of DESIGN.md 5.5 (what Gmsh writes and CalculiX
 * reads). Anything not understood is an error with file and line; references are resolved after
 * the whole deck is read, so order does not matter. */
#include "fe.h"
#include "fe_impl.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXLINE 4096
#define MAXTOK 64
#define MAXINC 16

/* ---- growable arrays ------------------------------------------------------------------- */

#define GROW(arr, n, cap, extra, fail)                                                   \
    do {                                                                                 \
        if ((size_t)(n) + (size_t)(extra) > (size_t)(cap)) {                             \
            size_t nc_ = (cap) ? (size_t)(cap) * 2 : 64;                                 \
            void *p_;                                                                    \
            while (nc_ < (size_t)(n) + (size_t)(extra)) nc_ *= 2;                        \
            p_ = sq_realloc((arr), nc_ * sizeof *(arr));                                 \
            if (!p_) goto fail;                                                          \
            (arr) = p_;                                                                  \
            (cap) = nc_;                                                                 \
        }                                                                                \
    } while (0)

/* A set or list reference waiting to be resolved at the end. */
typedef struct rawset {
    char name[80];
    int is_elem;
    int generate;
    fe_int n, cap;
    fe_int *labels;       /* numeric labels (or generate triples) */
    char (*names)[80];    /* set names given in data lines */
    int nnames, capnames;
    const char *file;
    int line;
} rawset;

typedef struct rawsurf {
    char name[80];
    int node_based;
    int n, cap;
    char (*ref)[80];      /* elset name, or element label as text */
    int *face;            /* 0-based, -1 for node-based */
    const char *file;
    int line;
} rawsurf;

typedef struct rawref { /* a name used by a keyword, with its location */
    char name[80];
    const char *file;
    int line;
} rawref;

typedef struct rawcoup {
    char name[80];
    fe_int ref_label;
    rawref surface;
    int distributing, dof_mask;
} rawcoup;

typedef struct rawtie {
    char name[80];
    rawref slave, master;
    double tol;
} rawtie;

typedef struct rawbc {
    rawref target;        /* node set name, or "" with label */
    fe_int label;
    int first, last;
    double value;
} rawbc;

typedef struct rawsec {
    rawref elset;
    char material[80], orientation[80];
} rawsec;

typedef struct rawprop {
    rawref elset;
    fe_etype type;        /* expected element type; FE_NTYPES: from the elements */
    int dof1, dof2;
    double k, K6[36];
    int have_k;
    char behavior[80];
} rawprop;

typedef struct behavior {
    char name[80];
    double K6[36];
} behavior;

typedef struct reader {
    fe_mesh *m;
    sq_error *err;
    /* input stack */
    FILE *fp[MAXINC];
    char *fname[MAXINC];
    int lineno[MAXINC];
    int depth;
    char line[MAXLINE];
    int have_line;        /* line[] holds a pushed-back line */
    const char *cur_file;
    int cur_line;
    char *files[256];     /* every file name, owned */
    int nfiles;
    /* growing mesh arrays */
    size_t cap_nodes, cap_el, cap_conn;
    fe_int *conn_labels;  /* element connectivity as labels until resolved */
    fe_int nconn;
    rawset *sets;
    int nsets, capsets;
    rawsurf *surfs;
    int nsurfs, capsurfs;
    rawcoup *coups;
    int ncoups, capcoups;
    rawtie *ties;
    int nties, capties;
    rawbc *bcs;
    size_t nbcs, capbcs;
    rawsec *secs;
    int nsecs, capsecs;
    rawprop *props;
    int nprops, capprops;
    behavior *behs;
    int nbehs, capbehs;
    int cur_mat;          /* material being defined, -1 none */
    int capmat, capori;
} reader;

static int rd_err(reader *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static int rd_err(reader *r, const char *fmt, ...)
{
    char what[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return sq_error_set(r->err, SQ_ERR_INPUT, r->cur_file, r->cur_line, 0, NULL, NULL, NULL, "%s",
                        what);
}

static int nomem(reader *r)
{
    return sq_error_set(r->err, SQ_ERR_NOMEM, r->cur_file, r->cur_line, 0, NULL, NULL, NULL,
                        "out of memory while reading");
}

static void upcase(char *s)
{
    for (; *s; s++) *s = (char)toupper((unsigned char)*s);
}

static char *trim(char *s)
{
    char *e;
    while (isspace((unsigned char)*s)) s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* ---- input ----------------------------------------------------------------------------- */

static int push_file(reader *r, const char *path)
{
    FILE *f;
    char *name;
    if (r->depth == MAXINC) return rd_err(r, "*INCLUDE nested deeper than %d files", MAXINC);
    f = fopen(path, "r");
    if (!f)
        return sq_error_set(r->err, r->depth ? SQ_ERR_INPUT : SQ_ERR_IO, r->depth ? r->cur_file : path,
                            r->depth ? r->cur_line : 0, 0, NULL, NULL, NULL, "cannot open %s%s: %s",
                            r->depth ? "included file " : "", r->depth ? path : "", strerror(errno));
    if (r->nfiles == 256 || !(name = sq_strdup(path))) {
        fclose(f);
        return nomem(r);
    }
    r->files[r->nfiles++] = name;
    r->fp[r->depth] = f;
    r->fname[r->depth] = name;
    r->lineno[r->depth] = 0;
    r->depth++;
    return SQ_OK;
}

/* Next non-comment, non-blank line into r->line; 0 at end of input, < 0 error. */
static int next_line(reader *r)
{
    if (r->have_line) {
        r->have_line = 0;
        return 1;
    }
    while (r->depth > 0) {
        FILE *f = r->fp[r->depth - 1];
        char *s;
        size_t len;
        if (!fgets(r->line, sizeof r->line, f)) {
            fclose(f);
            r->depth--;
            continue;
        }
        r->lineno[r->depth - 1]++;
        r->cur_file = r->fname[r->depth - 1];
        r->cur_line = r->lineno[r->depth - 1];
        len = strlen(r->line);
        if (len == sizeof r->line - 1 && r->line[len - 1] != '\n')
            return rd_err(r, "line longer than %d characters", MAXLINE - 2);
        s = trim(r->line);
        if (!*s || (s[0] == '*' && s[1] == '*')) continue;
        memmove(r->line, s, strlen(s) + 1);
        return 1;
    }
    return 0;
}

static void push_back(reader *r) { r->have_line = 1; }

/* Splits a data line at commas; empty trailing fields are dropped. */
static int split(char *s, char **tok, int max)
{
    int n = 0;
    char *p = s;
    for (;;) {
        char *c = strchr(p, ',');
        if (c) *c = '\0';
        if (n < max) tok[n++] = trim(p);
        if (!c) break;
        p = c + 1;
    }
    while (n > 0 && !*tok[n - 1]) n--;
    return n;
}

static int parse_num(reader *r, const char *t, double *v, const char *what)
{
    char *end;
    errno = 0;
    *v = strtod(t, &end);
    if (end == t || *trim(end) != '\0' || !isfinite(*v))
        return rd_err(r, "%s: '%s' is not a number", what, t);
    return SQ_OK;
}

static int parse_label(reader *r, const char *t, fe_int *v, const char *what)
{
    char *end;
    long long x;
    errno = 0;
    x = strtoll(t, &end, 10);
    if (end == t || *trim(end) != '\0' || errno == ERANGE)
        return rd_err(r, "%s: '%s' is not an integer", what, t);
    *v = (fe_int)x;
    return SQ_OK;
}

/* Keyword line: name (upper case, single spaces) and NAME=value parameters. */
typedef struct kw {
    char name[64];
    int np;
    char key[16][48];
    char val[16][1024];
} kw;

static int parse_keyword(reader *r, kw *k)
{
    char *tok[17];
    int n, i;
    char buf[MAXLINE];
    strcpy(buf, r->line + 1);
    n = split(buf, tok, 17);
    memset(k, 0, sizeof *k);
    if (n < 1 || !*tok[0]) return rd_err(r, "empty keyword");
    {
        char *s = tok[0], *d = k->name;
        int space = 0;
        for (; *s && d < k->name + sizeof k->name - 1; s++) {
            if (isspace((unsigned char)*s)) {
                space = 1;
                continue;
            }
            if (space && d > k->name) *d++ = ' ';
            space = 0;
            *d++ = (char)toupper((unsigned char)*s);
        }
        *d = '\0';
    }
    for (i = 1; i < n && k->np < 16; i++) {
        char *eq = strchr(tok[i], '=');
        char *key = tok[i], *val = (char *)"";
        if (!*tok[i]) continue;
        if (eq) {
            *eq = '\0';
            val = trim(eq + 1);
            key = trim(key);
        }
        snprintf(k->key[k->np], sizeof k->key[0], "%s", key);
        upcase(k->key[k->np]);
        { /* collapse inner spaces of the key: "CONSTRAINT NAME" */
            char *s = k->key[k->np], *d = s;
            int space = 0;
            for (; *s; s++) {
                if (isspace((unsigned char)*s)) { space = 1; continue; }
                if (space && d > k->key[k->np]) *d++ = ' ';
                space = 0;
                *d++ = *s;
            }
            *d = '\0';
        }
        snprintf(k->val[k->np], sizeof k->val[0], "%s", val);
        k->np++;
    }
    return SQ_OK;
}

static const char *param(const kw *k, const char *key)
{
    int i;
    for (i = 0; i < k->np; i++)
        if (strcmp(k->key[i], key) == 0) return k->val[i];
    return NULL;
}

/* Every parameter must be one of the allowed (comma separated list). */
static int check_params(reader *r, const kw *k, const char *allowed)
{
    int i;
    for (i = 0; i < k->np; i++) {
        char pat[64];
        snprintf(pat, sizeof pat, ",%s,", k->key[i]);
        {
            char all[512];
            snprintf(all, sizeof all, ",%s,", allowed);
            if (!strstr(all, pat))
                return rd_err(r, "*%s: parameter %s is not supported (supported: %s)", k->name,
                              k->key[i], allowed[0] ? allowed : "none");
        }
    }
    return SQ_OK;
}

static int need_param(reader *r, const kw *k, const char *key, char *out, size_t n, int up)
{
    const char *v = param(k, key);
    if (!v || !*v) return rd_err(r, "*%s needs %s=", k->name, key);
    snprintf(out, n, "%s", v);
    if (up) upcase(out);
    return SQ_OK;
}

/* ---- keywords ------------------------------------------------------------------------ */

static rawset *new_set(reader *r, const char *name, int is_elem)
{
    rawset *s;
    int i;
    char up[80];
    snprintf(up, sizeof up, "%s", name);
    upcase(up);
    for (i = 0; i < r->nsets; i++) /* Abaqus appends to an existing set of the same name */
        if (r->sets[i].is_elem == is_elem && strcmp(r->sets[i].name, up) == 0) return &r->sets[i];
    GROW(r->sets, r->nsets, r->capsets, 1, fail);
    s = &r->sets[r->nsets++];
    memset(s, 0, sizeof *s);
    strcpy(s->name, up);
    s->is_elem = is_elem;
    s->file = r->cur_file;
    s->line = r->cur_line;
    return s;
fail:
    return NULL;
}

static int set_add_label(rawset *s, fe_int v)
{
    GROW(s->labels, s->n, s->cap, 1, fail);
    s->labels[s->n++] = v;
    return SQ_OK;
fail:
    return SQ_ERR_NOMEM;
}

static int kw_node(reader *r, const kw *k)
{
    fe_mesh *m = r->m;
    rawset *ns = NULL;
    int rc;
    if ((rc = check_params(r, k, "NSET,SYSTEM")) != SQ_OK) return rc;
    if (param(k, "SYSTEM") && strcmp(param(k, "SYSTEM"), "R") != 0 &&
        strcmp(param(k, "SYSTEM"), "r") != 0)
        return rd_err(r, "*NODE: SYSTEM=%s is not supported (only rectangular R)", param(k, "SYSTEM"));
    if (param(k, "NSET") && !(ns = new_set(r, param(k, "NSET"), 0))) return nomem(r);
    while ((rc = next_line(r)) > 0) {
        char *tok[MAXTOK];
        int n, j;
        fe_int label;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, MAXTOK);
        if (n < 2 || n > 4) return rd_err(r, "*NODE data: expected label, x, y[, z]; got %d values", n);
        if ((rc = parse_label(r, tok[0], &label, "node label")) != SQ_OK) return rc;
        if (r->cap_nodes < (size_t)m->nn + 1) {
            size_t nc = r->cap_nodes ? 2 * r->cap_nodes : 1024;
            fe_int *nl = sq_realloc(m->nlabel, nc * sizeof *nl);
            double *nx;
            if (!nl) return nomem(r);
            m->nlabel = nl;
            nx = sq_realloc(m->x, 3 * nc * sizeof *nx);
            if (!nx) return nomem(r);
            m->x = nx;
            r->cap_nodes = nc;
        }
        m->nlabel[m->nn] = label;
        for (j = 0; j < 3; j++) {
            double v = 0;
            if (j + 1 < n && (rc = parse_num(r, tok[j + 1], &v, "node coordinate")) != SQ_OK) return rc;
            m->x[3 * m->nn + j] = v;
        }
        m->nn++;
        if (ns && set_add_label(ns, label) != SQ_OK) return nomem(r);
    }
    return rc < 0 ? rc : SQ_OK;
}

static const struct {
    const char *name;
    fe_etype type;
    int nodes;
} etypes[] = {
    {"C3D4", FE_C3D4, 4}, {"C3D10", FE_C3D10, 10}, {"C3D8", FE_C3D8, 8}, {"C3D8I", FE_C3D8I, 8},
    {"C3D20", FE_C3D20, 20}, {"C3D20R", FE_C3D20R, 20}, {"SPRINGA", FE_SPRINGA, 2},
    {"SPRING2", FE_SPRING2, 2}, {"CONN3D2", FE_CONN3D2, 2}, {"MASS", FE_MASS, 1},
    /* Gmsh writes its physical lines and surfaces as these: node grouping only */
    {"T3D2", FE_SKIN, 2}, {"T3D3", FE_SKIN, 3}, {"CPS3", FE_SKIN, 3}, {"CPS4", FE_SKIN, 4},
    {"CPS6", FE_SKIN, 6}, {"CPS8", FE_SKIN, 8}, {"S3", FE_SKIN, 3}, {"S4", FE_SKIN, 4},
    {"S4R", FE_SKIN, 4}, {"S6", FE_SKIN, 6}, {"S8R", FE_SKIN, 8}, {"M3D3", FE_SKIN, 3},
    {"M3D4", FE_SKIN, 4},
};

const char *fe_etype_name(fe_etype t)
{
    size_t i;
    for (i = 0; i < sizeof etypes / sizeof etypes[0]; i++)
        if (etypes[i].type == t) return t == FE_SKIN ? "skin" : etypes[i].name;
    return "?";
}

int fe_etype_nodes(fe_etype t)
{
    size_t i;
    if (t == FE_SKIN) return 0;
    for (i = 0; i < sizeof etypes / sizeof etypes[0]; i++)
        if (etypes[i].type == t) return etypes[i].nodes;
    return 0;
}

static int kw_element(reader *r, const kw *k)
{
    fe_mesh *m = r->m;
    char tname[64];
    size_t ti;
    int nodes, rc;
    rawset *es = NULL;
    if ((rc = check_params(r, k, "TYPE,ELSET")) != SQ_OK) return rc;
    if ((rc = need_param(r, k, "TYPE", tname, sizeof tname, 1)) != SQ_OK) return rc;
    for (ti = 0; ti < sizeof etypes / sizeof etypes[0]; ti++)
        if (strcmp(etypes[ti].name, tname) == 0) break;
    if (ti == sizeof etypes / sizeof etypes[0])
        return rd_err(r, "*ELEMENT type=%s is not supported (supported: C3D4, C3D10, C3D8, C3D8I, "
                         "C3D20, C3D20R, SPRINGA, SPRING2, CONN3D2, MASS; Gmsh's T3D*, CPS*, S* as "
                         "node groups)", tname);
    nodes = etypes[ti].nodes;
    if (param(k, "ELSET") && !(es = new_set(r, param(k, "ELSET"), 1))) return nomem(r);
    while ((rc = next_line(r)) > 0) {
        char *tok[MAXTOK];
        fe_int vals[32], label;
        int n, got = 0, j;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, MAXTOK);
        for (j = 0; j < n && got < 32; j++)
            if ((rc = parse_label(r, tok[j], &vals[got++], "element data")) != SQ_OK) return rc;
        while (got < nodes + 1) { /* continuation lines */
            int line0 = r->cur_line;
            if ((rc = next_line(r)) <= 0 || r->line[0] == '*') {
                if (rc > 0) push_back(r);
                r->cur_line = line0;
                return rd_err(r, "element %lld: %s needs %d nodes, the data gives %d",
                              (long long)vals[0], tname, nodes, got - 1);
            }
            n = split(r->line, tok, MAXTOK);
            for (j = 0; j < n && got < 32; j++)
                if ((rc = parse_label(r, tok[j], &vals[got++], "element data")) != SQ_OK) return rc;
        }
        if (got != nodes + 1)
            return rd_err(r, "element %lld: %s needs %d nodes, the data gives %d",
                          (long long)vals[0], tname, nodes, got - 1);
        label = vals[0];
        if (r->cap_el < (size_t)m->ne + 2) {
            size_t nc = r->cap_el ? 2 * r->cap_el : 1024;
            void *p;
            if (!(p = sq_realloc(m->elabel, nc * sizeof *m->elabel))) return nomem(r);
            m->elabel = p;
            if (!(p = sq_realloc(m->etype, nc * sizeof *m->etype))) return nomem(r);
            m->etype = p;
            if (!(p = sq_realloc(m->eptr, (nc + 1) * sizeof *m->eptr))) return nomem(r);
            m->eptr = p;
            if (!(p = sq_realloc(m->eline, nc * sizeof *m->eline))) return nomem(r);
            m->eline = p;
            r->cap_el = nc;
        }
        if (m->ne == 0) m->eptr[0] = 0;
        GROW(r->conn_labels, r->nconn, r->cap_conn, (size_t)nodes, fail);
        for (j = 0; j < nodes; j++) r->conn_labels[r->nconn++] = vals[1 + j];
        m->elabel[m->ne] = label;
        m->etype[m->ne] = (unsigned char)etypes[ti].type;
        m->eline[m->ne] = r->cur_line;
        m->eptr[m->ne + 1] = r->nconn;
        m->ne++;
        if (es && set_add_label(es, label) != SQ_OK) return nomem(r);
    }
    return rc < 0 ? rc : SQ_OK;
fail:
    return nomem(r);
}

static int kw_set(reader *r, const kw *k, int is_elem)
{
    char name[80];
    rawset *s;
    int rc, gen = param(k, "GENERATE") != NULL;
    if ((rc = check_params(r, k, is_elem ? "ELSET,GENERATE" : "NSET,GENERATE,ELSET")) != SQ_OK)
        return rc;
    if ((rc = need_param(r, k, is_elem ? "ELSET" : "NSET", name, sizeof name, 1)) != SQ_OK)
        return rc;
    if (!is_elem && param(k, "ELSET"))
        return rd_err(r, "*NSET, ELSET= is not supported; list the nodes");
    if (!(s = new_set(r, name, is_elem))) return nomem(r);
    while ((rc = next_line(r)) > 0) {
        char *tok[MAXTOK];
        int n, j;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, MAXTOK);
        if (gen) {
            fe_int a, b, st = 1, v;
            if (n < 2 || n > 3) return rd_err(r, "GENERATE data: expected first, last[, step]");
            if ((rc = parse_label(r, tok[0], &a, "first")) != SQ_OK ||
                (rc = parse_label(r, tok[1], &b, "last")) != SQ_OK ||
                (n == 3 && (rc = parse_label(r, tok[2], &st, "step")) != SQ_OK))
                return rc;
            if (st <= 0 || b < a) return rd_err(r, "GENERATE: need first <= last and step > 0");
            if ((b - a) / st > 100000000) return rd_err(r, "GENERATE range too large");
            for (v = a; v <= b; v += st)
                if (set_add_label(s, v) != SQ_OK) return nomem(r);
            continue;
        }
        for (j = 0; j < n; j++) {
            fe_int v;
            if (!*tok[j]) continue;
            if (isdigit((unsigned char)tok[j][0]) || tok[j][0] == '-') {
                if ((rc = parse_label(r, tok[j], &v, "set member")) != SQ_OK) return rc;
                if (set_add_label(s, v) != SQ_OK) return nomem(r);
            } else { /* a set name */
                GROW(s->names, s->nnames, s->capnames, 1, fail);
                snprintf(s->names[s->nnames], 80, "%s", tok[j]);
                upcase(s->names[s->nnames]);
                s->nnames++;
            }
        }
    }
    return rc < 0 ? rc : SQ_OK;
fail:
    return nomem(r);
}

static int kw_surface(reader *r, const kw *k)
{
    rawsurf *s;
    int rc;
    const char *type = param(k, "TYPE");
    if ((rc = check_params(r, k, "NAME,TYPE")) != SQ_OK) return rc;
    GROW(r->surfs, r->nsurfs, r->capsurfs, 1, fail);
    s = &r->surfs[r->nsurfs];
    memset(s, 0, sizeof *s);
    if ((rc = need_param(r, k, "NAME", s->name, sizeof s->name, 1)) != SQ_OK) return rc;
    if (type && strcasecmp(type, "ELEMENT") != 0 && strcasecmp(type, "NODE") != 0)
        return rd_err(r, "*SURFACE TYPE=%s is not supported (ELEMENT or NODE)", type);
    s->node_based = type && strcasecmp(type, "NODE") == 0;
    s->file = r->cur_file;
    s->line = r->cur_line;
    r->nsurfs++;
    while ((rc = next_line(r)) > 0) {
        char *tok[8];
        int n;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, 8);
        if (s->n + 1 > s->cap) {
            int nc = s->cap ? 2 * s->cap : 16;
            void *p1 = sq_realloc(s->ref, (size_t)nc * sizeof *s->ref), *p2;
            if (!p1) goto fail;
            s->ref = p1;
            p2 = sq_realloc(s->face, (size_t)nc * sizeof *s->face);
            if (!p2) goto fail;
            s->face = p2;
            s->cap = nc;
        }
        snprintf(s->ref[s->n], 80, "%s", tok[0]);
        upcase(s->ref[s->n]);
        if (s->node_based) {
            s->face[s->n] = -1;
        } else {
            char fs[16];
            if (n < 2) return rd_err(r, "*SURFACE data: expected element set or label, face (S1..S6)");
            snprintf(fs, sizeof fs, "%s", tok[1]);
            upcase(fs);
            if (fs[0] != 'S' || fs[1] < '1' || fs[1] > '6' || fs[2])
                return rd_err(r, "*SURFACE face '%s' is not S1..S6", tok[1]);
            s->face[s->n] = fs[1] - '1';
        }
        s->n++;
    }
    return rc < 0 ? rc : SQ_OK;
fail:
    return nomem(r);
}

/* Data values of one keyword, spread over lines, into v[max]; returns the count. */
static int read_values(reader *r, double *v, int max, int *count)
{
    int rc, n = 0;
    while ((rc = next_line(r)) > 0) {
        char *tok[MAXTOK];
        int t, j;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        t = split(r->line, tok, MAXTOK);
        for (j = 0; j < t; j++) {
            if (!*tok[j]) continue;
            if (n == max) return rd_err(r, "more than %d values", max);
            if ((rc = parse_num(r, tok[j], &v[n], "value")) != SQ_OK) return rc;
            n++;
        }
    }
    *count = n;
    return rc < 0 ? rc : SQ_OK;
}

static int kw_material(reader *r, const kw *k)
{
    fe_mesh *m = r->m;
    fe_material *mt;
    int rc;
    if ((rc = check_params(r, k, "NAME")) != SQ_OK) return rc;
    GROW(m->mat, (size_t)m->nmat, r->capmat, 1, fail);
    mt = &m->mat[m->nmat];
    memset(mt, 0, sizeof *mt);
    if ((rc = need_param(r, k, "NAME", mt->name, sizeof mt->name, 1)) != SQ_OK) return rc;
    mt->line = r->cur_line;
    mt->E = -1;
    r->cur_mat = m->nmat++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_elastic(reader *r, const kw *k)
{
    fe_material *mt;
    double v[32];
    int n, rc, i;
    const char *type = param(k, "TYPE");
    if ((rc = check_params(r, k, "TYPE")) != SQ_OK) return rc;
    if (r->cur_mat < 0) return rd_err(r, "*ELASTIC outside a *MATERIAL");
    mt = &r->m->mat[r->cur_mat];
    if ((rc = read_values(r, v, 32, &n)) != SQ_OK) return rc;
    if (!type || !strcasecmp(type, "ISOTROPIC") || !strcasecmp(type, "ISO")) {
        if (n != 2) return rd_err(r, "*ELASTIC, TYPE=ISOTROPIC: expected E, nu (got %d values)", n);
        if (!(v[0] > 0) || !(v[1] > -1 && v[1] < 0.5))
            return rd_err(r, "*ELASTIC: E = %g, nu = %g, expected E > 0 and -1 < nu < 0.5", v[0], v[1]);
        mt->ortho = 0;
        mt->E = v[0];
        mt->nu = v[1];
        fe_elastic_isotropic(v[0], v[1], mt->D);
        return SQ_OK;
    }
    if (!strcasecmp(type, "ENGINEERING CONSTANTS")) {
        /* E1 E2 E3 nu12 nu13 nu23 G12 G13 G23 -> compliance S, D = S^-1 */
        double S[36] = {0}, I6[36] = {0};
        sq_error e2;
        if (n != 9) return rd_err(r, "*ELASTIC, TYPE=ENGINEERING CONSTANTS: expected 9 values (got %d)", n);
        for (i = 0; i < 9; i++)
            if (!(i >= 3 && i <= 5) && !(v[i] > 0))
                return rd_err(r, "*ELASTIC: engineering constant %d = %g, expected > 0", i + 1, v[i]);
        S[0] = 1 / v[0]; S[7] = 1 / v[1]; S[14] = 1 / v[2];
        S[1] = S[6] = -v[3] / v[0];
        S[2] = S[12] = -v[4] / v[0];
        S[8] = S[13] = -v[5] / v[1];
        S[21] = 1 / v[6];  /* xy */
        S[28] = 1 / v[8];  /* yz */
        S[35] = 1 / v[7];  /* zx */
        for (i = 0; i < 6; i++) I6[7 * i] = 1;
        sq_error_clear(&e2);
        if (sq_dense_solve(6, 6, S, I6, &e2) != SQ_OK)
            return rd_err(r, "*ELASTIC: the engineering constants give a singular compliance");
        memcpy(mt->D, I6, sizeof I6);
        mt->ortho = 1;
        mt->E = v[0];
    } else if (!strcasecmp(type, "ORTHOTROPIC")) {
        /* D1111 D1122 D2222 D1133 D2233 D3333 D1212 D1313 D2323 */
        if (n != 9) return rd_err(r, "*ELASTIC, TYPE=ORTHOTROPIC: expected 9 values (got %d)", n);
        memset(mt->D, 0, sizeof mt->D);
        mt->D[0] = v[0]; mt->D[1] = mt->D[6] = v[1]; mt->D[7] = v[2];
        mt->D[2] = mt->D[12] = v[3]; mt->D[8] = mt->D[13] = v[4]; mt->D[14] = v[5];
        mt->D[21] = v[6]; mt->D[35] = v[7]; mt->D[28] = v[8];
        mt->ortho = 1;
        mt->E = v[0];
    } else {
        return rd_err(r, "*ELASTIC, TYPE=%s is not supported (ISOTROPIC, ENGINEERING CONSTANTS, ORTHOTROPIC)", type);
    }
    { /* positive definite: Cholesky of a copy */
        double A[36];
        int j, kk;
        memcpy(A, mt->D, sizeof A);
        for (j = 0; j < 6; j++) {
            double d = A[7 * j];
            for (kk = 0; kk < j; kk++) d -= A[6 * j + kk] * A[6 * j + kk];
            if (!(d > 0)) return rd_err(r, "*ELASTIC: the elasticity matrix is not positive definite");
            d = sqrt(d);
            A[7 * j] = d;
            for (i = j + 1; i < 6; i++) {
                double s = A[6 * i + j];
                for (kk = 0; kk < j; kk++) s -= A[6 * i + kk] * A[6 * j + kk];
                A[6 * i + j] = s / d;
            }
        }
    }
    return SQ_OK;
}

static int kw_density(reader *r, const kw *k)
{
    double v[4];
    int n, rc;
    if ((rc = check_params(r, k, "")) != SQ_OK) return rc;
    if (r->cur_mat < 0) return rd_err(r, "*DENSITY outside a *MATERIAL");
    if ((rc = read_values(r, v, 4, &n)) != SQ_OK) return rc;
    if (n != 1 || !(v[0] > 0)) return rd_err(r, "*DENSITY: expected one value > 0");
    r->m->mat[r->cur_mat].rho = v[0];
    r->m->mat[r->cur_mat].has_rho = 1;
    return SQ_OK;
}

static int kw_solid_section(reader *r, const kw *k)
{
    rawsec *s;
    int rc;
    if ((rc = check_params(r, k, "ELSET,MATERIAL,ORIENTATION,CONTROLS")) != SQ_OK) return rc;
    GROW(r->secs, r->nsecs, r->capsecs, 1, fail);
    s = &r->secs[r->nsecs];
    memset(s, 0, sizeof *s);
    if ((rc = need_param(r, k, "ELSET", s->elset.name, sizeof s->elset.name, 1)) != SQ_OK ||
        (rc = need_param(r, k, "MATERIAL", s->material, sizeof s->material, 1)) != SQ_OK)
        return rc;
    if (param(k, "ORIENTATION")) {
        snprintf(s->orientation, sizeof s->orientation, "%s", param(k, "ORIENTATION"));
        upcase(s->orientation);
    }
    s->elset.file = r->cur_file;
    s->elset.line = r->cur_line;
    r->nsecs++;
    { /* an optional data line (thickness for solids: ignored if blank or a number) */
        double v[4];
        int n;
        if ((rc = read_values(r, v, 4, &n)) != SQ_OK) return rc;
    }
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_orientation(reader *r, const kw *k)
{
    fe_mesh *m = r->m;
    fe_orientation *o;
    double v[16];
    int n, rc;
    const char *sys = param(k, "SYSTEM");
    if ((rc = check_params(r, k, "NAME,SYSTEM,DEFINITION")) != SQ_OK) return rc;
    if (param(k, "DEFINITION") && strcasecmp(param(k, "DEFINITION"), "COORDINATES"))
        return rd_err(r, "*ORIENTATION DEFINITION=%s is not supported (COORDINATES)", param(k, "DEFINITION"));
    GROW(m->ori, (size_t)m->nori, r->capori, 1, fail);
    o = &m->ori[m->nori];
    memset(o, 0, sizeof *o);
    if ((rc = need_param(r, k, "NAME", o->name, sizeof o->name, 1)) != SQ_OK) return rc;
    if (sys && strcasecmp(sys, "RECTANGULAR") && strcasecmp(sys, "R") && strcasecmp(sys, "CYLINDRICAL") &&
        strcasecmp(sys, "C"))
        return rd_err(r, "*ORIENTATION SYSTEM=%s is not supported (RECTANGULAR, CYLINDRICAL)", sys);
    o->cylindrical = sys && (!strcasecmp(sys, "CYLINDRICAL") || !strcasecmp(sys, "C"));
    if ((rc = read_values(r, v, 16, &n)) != SQ_OK) return rc;
    /* a, b[, c origin] on the first line; an optional "axis, angle" line after */
    if (n != 6 && n != 8 && n != 9 && n != 11)
        return rd_err(r, "*ORIENTATION: expected a1, a2, a3, b1, b2, b3[, c1, c2, c3] (got %d values)", n);
    if ((n == 8 || n == 11) && v[n - 1] != 0)
        return rd_err(r, "*ORIENTATION: an additional rotation (%g deg) is not supported", v[n - 1]);
    memcpy(o->a, v, 3 * sizeof(double));
    memcpy(o->b, v + 3, 3 * sizeof(double));
    if (n >= 9) {
        int q;
        if (o->cylindrical) return rd_err(r, "*ORIENTATION, SYSTEM=CYLINDRICAL takes two axis points a, b");
        for (q = 0; q < 3; q++) { /* shift so that the origin is c */
            o->a[q] -= v[6 + q];
            o->b[q] -= v[6 + q];
        }
    }
    m->nori++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_coupling(reader *r, const kw *k)
{
    rawcoup *c;
    char ref[64];
    int rc;
    if ((rc = check_params(r, k, "CONSTRAINT NAME,REF NODE,SURFACE,ORIENTATION,INFLUENCE RADIUS")) != SQ_OK)
        return rc;
    if (param(k, "ORIENTATION") || param(k, "INFLUENCE RADIUS"))
        return rd_err(r, "*COUPLING: ORIENTATION and INFLUENCE RADIUS are not supported");
    GROW(r->coups, r->ncoups, r->capcoups, 1, fail);
    c = &r->coups[r->ncoups];
    memset(c, 0, sizeof *c);
    if ((rc = need_param(r, k, "CONSTRAINT NAME", c->name, sizeof c->name, 0)) != SQ_OK ||
        (rc = need_param(r, k, "REF NODE", ref, sizeof ref, 0)) != SQ_OK ||
        (rc = need_param(r, k, "SURFACE", c->surface.name, sizeof c->surface.name, 1)) != SQ_OK)
        return rc;
    if ((rc = parse_label(r, ref, &c->ref_label, "REF NODE")) != SQ_OK) return rc;
    c->surface.file = r->cur_file;
    c->surface.line = r->cur_line;
    c->dof_mask = -1; /* set by *KINEMATIC / *DISTRIBUTING */
    r->ncoups++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_coupling_kind(reader *r, const kw *k, int distributing)
{
    rawcoup *c;
    int rc;
    if ((rc = check_params(r, k, distributing ? "WEIGHTING METHOD" : "")) != SQ_OK) return rc;
    if (distributing && param(k, "WEIGHTING METHOD") && strcasecmp(param(k, "WEIGHTING METHOD"), "UNIFORM"))
        return rd_err(r, "*DISTRIBUTING: only WEIGHTING METHOD=UNIFORM is supported");
    if (r->ncoups == 0 || r->coups[r->ncoups - 1].dof_mask != -1)
        return rd_err(r, "*%s must follow a *COUPLING", k->name);
    c = &r->coups[r->ncoups - 1];
    c->distributing = distributing;
    c->dof_mask = 0;
    while ((rc = next_line(r)) > 0) {
        char *tok[4];
        fe_int a, b;
        int n;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, 4);
        if (n < 1 || (rc = parse_label(r, tok[0], &a, "first DOF")) != SQ_OK) return rc ? rc : rd_err(r, "empty");
        b = a;
        if (n > 1 && (rc = parse_label(r, tok[1], &b, "last DOF")) != SQ_OK) return rc;
        if (a < 1 || b > 6 || b < a) return rd_err(r, "*%s: DOFs %lld..%lld outside 1..6", k->name, (long long)a, (long long)b);
        for (; a <= b; a++) c->dof_mask |= 1 << (a - 1);
    }
    if (rc < 0) return rc;
    if (c->dof_mask == 0 || distributing) c->dof_mask = 63;
    return SQ_OK;
}

static int kw_tie(reader *r, const kw *k)
{
    rawtie *t;
    int rc;
    const char *adj = param(k, "ADJUST");
    if ((rc = check_params(r, k, "NAME,POSITION TOLERANCE,ADJUST,TYPE")) != SQ_OK) return rc;
    if (adj && strcasecmp(adj, "NO"))
        return rd_err(r, "*TIE: ADJUST=%s is not supported (ADJUST=NO: slave nodes are not moved)", adj);
    GROW(r->ties, r->nties, r->capties, 1, fail);
    t = &r->ties[r->nties];
    memset(t, 0, sizeof *t);
    if ((rc = need_param(r, k, "NAME", t->name, sizeof t->name, 0)) != SQ_OK) return rc;
    if (param(k, "POSITION TOLERANCE") &&
        (rc = parse_num(r, param(k, "POSITION TOLERANCE"), &t->tol, "POSITION TOLERANCE")) != SQ_OK)
        return rc;
    while ((rc = next_line(r)) > 0) {
        char *tok[4];
        int n;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, 4);
        if (n != 2) return rd_err(r, "*TIE data: expected slave surface, master surface");
        if (t->slave.name[0]) return rd_err(r, "*TIE: one pair of surfaces per *TIE");
        snprintf(t->slave.name, 80, "%s", tok[0]);
        snprintf(t->master.name, 80, "%s", tok[1]);
        upcase(t->slave.name);
        upcase(t->master.name);
        t->slave.file = t->master.file = r->cur_file;
        t->slave.line = t->master.line = r->cur_line;
    }
    if (rc < 0) return rc;
    if (!t->slave.name[0]) return rd_err(r, "*TIE without its data line");
    r->nties++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_boundary(reader *r, const kw *k)
{
    int rc;
    if ((rc = check_params(r, k, "OP")) != SQ_OK) return rc;
    if (param(k, "OP") && strcasecmp(param(k, "OP"), "MOD"))
        return rd_err(r, "*BOUNDARY, OP=%s is not supported", param(k, "OP"));
    while ((rc = next_line(r)) > 0) {
        char *tok[8];
        int n;
        rawbc *b;
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
        n = split(r->line, tok, 8);
        GROW(r->bcs, r->nbcs, r->capbcs, 1, fail);
        b = &r->bcs[r->nbcs];
        memset(b, 0, sizeof *b);
        b->target.file = r->cur_file;
        b->target.line = r->cur_line;
        if (isdigit((unsigned char)tok[0][0])) {
            if ((rc = parse_label(r, tok[0], &b->label, "node")) != SQ_OK) return rc;
        } else {
            snprintf(b->target.name, 80, "%s", tok[0]);
            upcase(b->target.name);
        }
        if (n < 2) return rd_err(r, "*BOUNDARY data: expected node or set, first DOF[, last DOF[, value]]");
        if (!strcasecmp(tok[1], "ENCASTRE")) {
            b->first = 1; b->last = 6;
        } else if (!strcasecmp(tok[1], "PINNED")) {
            b->first = 1; b->last = 3;
        } else {
            fe_int a, z;
            if ((rc = parse_label(r, tok[1], &a, "first DOF")) != SQ_OK) return rc;
            z = a;
            if (n > 2 && *tok[2] && (rc = parse_label(r, tok[2], &z, "last DOF")) != SQ_OK) return rc;
            if (a < 1 || z > 6 || z < a)
                return rd_err(r, "*BOUNDARY: DOFs %lld..%lld outside 1..6", (long long)a, (long long)z);
            b->first = (int)a;
            b->last = (int)z;
            if (n > 3 && (rc = parse_num(r, tok[3], &b->value, "*BOUNDARY value")) != SQ_OK) return rc;
        }
        r->nbcs++;
    }
    return rc < 0 ? rc : SQ_OK;
fail:
    return nomem(r);
}

static int kw_spring(reader *r, const kw *k)
{
    rawprop *p;
    int rc, n;
    if ((rc = check_params(r, k, "ELSET")) != SQ_OK) return rc;
    GROW(r->props, r->nprops, r->capprops, 1, fail);
    p = &r->props[r->nprops];
    memset(p, 0, sizeof *p);
    if ((rc = need_param(r, k, "ELSET", p->elset.name, sizeof p->elset.name, 1)) != SQ_OK) return rc;
    p->elset.file = r->cur_file;
    p->elset.line = r->cur_line;
    p->type = FE_NTYPES; /* SPRINGA or SPRING2, from the elements */
    p->dof1 = p->dof2 = -1;
    /* first data line: "dof1, dof2" (SPRING2) or blank (SPRINGA; the reader drops blanks, so a
     * single number line is the stiffness) */
    if ((rc = next_line(r)) <= 0 || r->line[0] == '*') return rd_err(r, "*SPRING without data");
    {
        char *tok[4];
        n = split(r->line, tok, 4);
        if (n == 2) {
            fe_int a, b;
            if ((rc = parse_label(r, tok[0], &a, "DOF")) != SQ_OK || (rc = parse_label(r, tok[1], &b, "DOF")) != SQ_OK)
                return rc;
            if (a < 1 || a > 6 || b < 1 || b > 6) return rd_err(r, "*SPRING: DOFs outside 1..6");
            p->dof1 = (int)a - 1;
            p->dof2 = (int)b - 1;
            if ((rc = next_line(r)) <= 0 || r->line[0] == '*') return rd_err(r, "*SPRING: missing the stiffness line");
            n = split(r->line, tok, 4);
        }
        if (n != 1 || (rc = parse_num(r, tok[0], &p->k, "spring stiffness")) != SQ_OK)
            return rc ? rc : rd_err(r, "*SPRING: expected the stiffness");
        if (!(p->k >= 0)) return rd_err(r, "*SPRING: stiffness %g, expected >= 0", p->k);
        p->have_k = 1;
    }
    r->nprops++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_mass(reader *r, const kw *k)
{
    rawprop *p;
    double v[4];
    int rc, n;
    if ((rc = check_params(r, k, "ELSET")) != SQ_OK) return rc;
    GROW(r->props, r->nprops, r->capprops, 1, fail);
    p = &r->props[r->nprops];
    memset(p, 0, sizeof *p);
    if ((rc = need_param(r, k, "ELSET", p->elset.name, sizeof p->elset.name, 1)) != SQ_OK) return rc;
    p->elset.file = r->cur_file;
    p->elset.line = r->cur_line;
    p->type = FE_MASS;
    if ((rc = read_values(r, v, 4, &n)) != SQ_OK) return rc;
    if (n != 1 || !(v[0] > 0)) return rd_err(r, "*MASS: expected one mass > 0");
    p->k = v[0];
    p->have_k = 1;
    r->nprops++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_connector_section(reader *r, const kw *k)
{
    rawprop *p;
    int rc;
    if ((rc = check_params(r, k, "ELSET,BEHAVIOR")) != SQ_OK) return rc;
    GROW(r->props, r->nprops, r->capprops, 1, fail);
    p = &r->props[r->nprops];
    memset(p, 0, sizeof *p);
    if ((rc = need_param(r, k, "ELSET", p->elset.name, sizeof p->elset.name, 1)) != SQ_OK ||
        (rc = need_param(r, k, "BEHAVIOR", p->behavior, sizeof p->behavior, 1)) != SQ_OK)
        return rc;
    p->elset.file = r->cur_file;
    p->elset.line = r->cur_line;
    p->type = FE_CONN3D2;
    if ((rc = next_line(r)) > 0) {
        if (r->line[0] == '*') push_back(r);
        else if (strncasecmp(r->line, "BUSHING", 7) != 0)
            return rd_err(r, "*CONNECTOR SECTION: connection type '%s' is not supported (BUSHING, "
                             "in global axes)", r->line);
    }
    if (rc < 0) return rc;
    r->nprops++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_connector_behavior(reader *r, const kw *k)
{
    behavior *b;
    int rc;
    if ((rc = check_params(r, k, "NAME")) != SQ_OK) return rc;
    GROW(r->behs, r->nbehs, r->capbehs, 1, fail);
    b = &r->behs[r->nbehs];
    memset(b, 0, sizeof *b);
    if ((rc = need_param(r, k, "NAME", b->name, sizeof b->name, 1)) != SQ_OK) return rc;
    r->nbehs++;
    return SQ_OK;
fail:
    return nomem(r);
}

static int kw_connector_elasticity(reader *r, const kw *k)
{
    behavior *b;
    double v[32];
    int rc, n;
    const char *comp = param(k, "COMPONENT");
    if ((rc = check_params(r, k, "COMPONENT")) != SQ_OK) return rc;
    if (r->nbehs == 0) return rd_err(r, "*CONNECTOR ELASTICITY outside a *CONNECTOR BEHAVIOR");
    b = &r->behs[r->nbehs - 1];
    if ((rc = read_values(r, v, 32, &n)) != SQ_OK) return rc;
    if (comp) {
        fe_int c;
        if ((rc = parse_label(r, comp, &c, "COMPONENT")) != SQ_OK) return rc;
        if (c < 1 || c > 6) return rd_err(r, "*CONNECTOR ELASTICITY: COMPONENT=%lld outside 1..6", (long long)c);
        if (n != 1 || !(v[0] >= 0)) return rd_err(r, "*CONNECTOR ELASTICITY: expected one stiffness >= 0");
        b->K6[7 * (c - 1)] = v[0];
    } else { /* the upper triangle of the 6x6, row by row: 21 values */
        int i, j, q = 0;
        if (n != 21) return rd_err(r, "*CONNECTOR ELASTICITY without COMPONENT: expected the 21 values of the upper triangle (got %d)", n);
        for (i = 0; i < 6; i++)
            for (j = i; j < 6; j++) {
                b->K6[6 * i + j] = b->K6[6 * j + i] = v[q++];
            }
    }
    return SQ_OK;
}

static int kw_include(reader *r, const kw *k)
{
    char name[1024], path[2100];
    const char *dir_end;
    int rc;
    if ((rc = check_params(r, k, "INPUT")) != SQ_OK) return rc;
    if ((rc = need_param(r, k, "INPUT", name, sizeof name, 0)) != SQ_OK) return rc;
    if (name[0] == '"') { /* quoted */
        size_t l = strlen(name);
        memmove(name, name + 1, l);
        if (l > 1 && name[l - 2] == '"') name[l - 2] = '\0';
    }
    dir_end = strrchr(r->cur_file, '/');
    if (name[0] == '/' || !dir_end)
        snprintf(path, sizeof path, "%s", name);
    else
        snprintf(path, sizeof path, "%.*s/%s", (int)(dir_end - r->cur_file), r->cur_file, name);
    return push_file(r, path);
}

static int skip_data(reader *r)
{
    int rc;
    while ((rc = next_line(r)) > 0)
        if (r->line[0] == '*') {
            push_back(r);
            break;
        }
    return rc < 0 ? rc : SQ_OK;
}

static int dispatch(reader *r)
{
    kw k;
    int rc = parse_keyword(r, &k);
    if (rc != SQ_OK) return rc;
    if (strcmp(k.name, "MATERIAL") && strcmp(k.name, "ELASTIC") && strcmp(k.name, "DENSITY"))
        r->cur_mat = -1;
    if (!strcmp(k.name, "HEADING")) return skip_data(r);
    if (!strcmp(k.name, "NODE")) return kw_node(r, &k);
    if (!strcmp(k.name, "ELEMENT")) return kw_element(r, &k);
    if (!strcmp(k.name, "NSET")) return kw_set(r, &k, 0);
    if (!strcmp(k.name, "ELSET")) return kw_set(r, &k, 1);
    if (!strcmp(k.name, "SURFACE")) return kw_surface(r, &k);
    if (!strcmp(k.name, "MATERIAL")) return kw_material(r, &k);
    if (!strcmp(k.name, "ELASTIC")) return kw_elastic(r, &k);
    if (!strcmp(k.name, "DENSITY")) return kw_density(r, &k);
    if (!strcmp(k.name, "SOLID SECTION")) return kw_solid_section(r, &k);
    if (!strcmp(k.name, "ORIENTATION")) return kw_orientation(r, &k);
    if (!strcmp(k.name, "COUPLING")) return kw_coupling(r, &k);
    if (!strcmp(k.name, "KINEMATIC")) return kw_coupling_kind(r, &k, 0);
    if (!strcmp(k.name, "DISTRIBUTING")) return kw_coupling_kind(r, &k, 1);
    if (!strcmp(k.name, "TIE")) return kw_tie(r, &k);
    if (!strcmp(k.name, "BOUNDARY")) return kw_boundary(r, &k);
    if (!strcmp(k.name, "SPRING")) return kw_spring(r, &k);
    if (!strcmp(k.name, "MASS")) return kw_mass(r, &k);
    if (!strcmp(k.name, "CONNECTOR SECTION")) return kw_connector_section(r, &k);
    if (!strcmp(k.name, "CONNECTOR BEHAVIOR")) return kw_connector_behavior(r, &k);
    if (!strcmp(k.name, "CONNECTOR ELASTICITY")) return kw_connector_elasticity(r, &k);
    if (!strcmp(k.name, "INCLUDE")) return kw_include(r, &k);
    if (!strcmp(k.name, "STEP"))
        return rd_err(r, "*STEP: analysis steps are not read; the analysis comes from the YAML "
                         "study (put the mesh in its own file or *INCLUDE it)");
    return rd_err(r, "keyword *%s is not supported (supported: *NODE, *ELEMENT, *NSET, *ELSET, "
                     "*SURFACE, *MATERIAL, *ELASTIC, *DENSITY, *SOLID SECTION, *ORIENTATION, "
                     "*COUPLING, *KINEMATIC, *DISTRIBUTING, *TIE, *BOUNDARY, *SPRING, *MASS, "
                     "*CONNECTOR SECTION/BEHAVIOR/ELASTICITY, *INCLUDE, *HEADING)", k.name);
}

/* ---- resolution ---------------------------------------------------------------------- */

static int cmp_int(const void *a, const void *b)
{
    fe_int x = *(const fe_int *)a, y = *(const fe_int *)b;
    return (x > y) - (x < y);
}

static fe_int sort_unique(fe_int *v, fe_int n)
{
    fe_int i, k = 0;
    if (n == 0) return 0;
    qsort(v, (size_t)n, sizeof *v, cmp_int);
    for (i = 1; i < n; i++)
        if (v[i] != v[k]) v[++k] = v[i];
    return k + 1;
}

static int ref_err(reader *r, const rawref *ref, const char *fmt, const char *arg)
{
    return sq_error_set(r->err, SQ_ERR_INPUT, ref->file, ref->line, 0, NULL, NULL, NULL, fmt, arg);
}

/* Resolves raw set i (recursively through named members) into the mesh set. depth guards loops. */
static int resolve_set(reader *r, int i, int depth)
{
    rawset *s = &r->sets[i];
    fe_mesh *m = r->m;
    fe_set *out = s->is_elem ? &m->elsets[i] : &m->nsets[i];
    fe_int k, n = 0, cap;
    int j;
    if (out->items || depth > 32) return depth > 32 ? SQ_ERR_INPUT : SQ_OK;
    cap = s->n;
    for (j = 0; j < s->nnames; j++) {
        int q;
        for (q = 0; q < r->nsets; q++)
            if (r->sets[q].is_elem == s->is_elem && !strcmp(r->sets[q].name, s->names[j])) break;
        if (q == r->nsets)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s: member set %s does not exist", s->name, s->names[j]);
        if (q == i) continue;
        if (resolve_set(r, q, depth + 1) != SQ_OK)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s includes itself", s->name);
        cap += s->is_elem ? m->elsets[q].n : m->nsets[q].n;
    }
    out->items = sq_malloc((size_t)(cap ? cap : 1) * sizeof *out->items);
    if (!out->items) return nomem(r);
    snprintf(out->name, sizeof out->name, "%s", s->name);
    for (k = 0; k < s->n; k++) {
        fe_int idx = s->is_elem ? fe_impl_elem(m, s->labels[k]) : fe_mesh_node(m, s->labels[k]);
        if (idx < 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "set %s: %s %lld does not exist", s->name,
                                s->is_elem ? "element" : "node", (long long)s->labels[k]);
        out->items[n++] = idx;
    }
    for (j = 0; j < s->nnames; j++) {
        int q;
        for (q = 0; q < r->nsets; q++)
            if (r->sets[q].is_elem == s->is_elem && !strcmp(r->sets[q].name, s->names[j])) break;
        if (q == i) continue;
        {
            const fe_set *src = s->is_elem ? &m->elsets[q] : &m->nsets[q];
            memcpy(out->items + n, src->items, (size_t)src->n * sizeof *out->items);
            n += src->n;
        }
    }
    out->n = sort_unique(out->items, n);
    return SQ_OK;
}

/* Abaqus face node lists (1-based corner indices). */
static const int hex_faces[6][4] = {{1, 2, 3, 4}, {5, 8, 7, 6}, {1, 5, 6, 2},
                                    {2, 6, 7, 3}, {3, 7, 8, 4}, {4, 8, 5, 1}};
static const int tet_faces[4][3] = {{1, 2, 3}, {1, 4, 2}, {2, 4, 3}, {3, 4, 1}};
/* mid-side nodes of the faces (1-based), quadratic elements */
static const int hex20_mid[6][4] = {{9, 10, 11, 12}, {16, 15, 14, 13}, {17, 13, 18, 9},
                                    {18, 14, 19, 10}, {19, 15, 20, 11}, {20, 16, 17, 12}};
static const int tet10_mid[4][3] = {{5, 6, 7}, {8, 9, 5}, {9, 10, 6}, {10, 8, 7}};

int fe_face_nodes(const fe_mesh *m, fe_int e, int face, fe_int *nodes)
{
    const fe_int *c = m->conn + m->eptr[e];
    int t = m->etype[e], j, n = 0;
    if (t == FE_C3D8 || t == FE_C3D8I || t == FE_C3D20 || t == FE_C3D20R) {
        if (face < 0 || face > 5) return -1;
        for (j = 0; j < 4; j++) nodes[n++] = c[hex_faces[face][j] - 1];
        if (t == FE_C3D20 || t == FE_C3D20R)
            for (j = 0; j < 4; j++) nodes[n++] = c[hex20_mid[face][j] - 1];
        return n;
    }
    if (t == FE_C3D4 || t == FE_C3D10) {
        if (face < 0 || face > 3) return -1;
        for (j = 0; j < 3; j++) nodes[n++] = c[tet_faces[face][j] - 1];
        if (t == FE_C3D10)
            for (j = 0; j < 3; j++) nodes[n++] = c[tet10_mid[face][j] - 1];
        return n;
    }
    return -1;
}

static int find_named(const char (*names)[80], int n, size_t stride, const char *name)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp((const char *)names + (size_t)i * stride, name)) return i;
    return -1;
}

static int resolve_surfaces(reader *r)
{
    fe_mesh *m = r->m;
    int i, j;
    m->surf = sq_calloc((size_t)(r->nsurfs ? r->nsurfs : 1), sizeof *m->surf);
    if (!m->surf) return nomem(r);
    m->nsurf = r->nsurfs;
    for (i = 0; i < r->nsurfs; i++) {
        rawsurf *s = &r->surfs[i];
        fe_surface *o = &m->surf[i];
        fe_int nf = 0, capf = 0, nn = 0, capn = 0;
        snprintf(o->name, sizeof o->name, "%s", s->name);
        o->node_based = s->node_based;
        for (j = 0; j < s->n; j++) {
            const fe_set *set = s->node_based ? fe_mesh_nset(m, s->ref[j]) : fe_mesh_elset(m, s->ref[j]);
            fe_int single = -1, k, cnt;
            if (!set) {
                fe_int lab;
                char *end;
                lab = strtoll(s->ref[j], &end, 10);
                if (*end || end == s->ref[j])
                    return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                        "surface %s: %s set %s does not exist", s->name,
                                        s->node_based ? "node" : "element", s->ref[j]);
                single = s->node_based ? fe_mesh_node(m, lab) : fe_impl_elem(m, lab);
                if (single < 0)
                    return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                        "surface %s: %s %s does not exist", s->name,
                                        s->node_based ? "node" : "element", s->ref[j]);
            }
            cnt = set ? set->n : 1;
            for (k = 0; k < cnt; k++) {
                fe_int idx = set ? set->items[k] : single;
                if (s->node_based) {
                    GROW(o->nodes, nn, capn, 1, fail);
                    o->nodes[nn++] = idx;
                } else {
                    fe_int fn[8];
                    int q, c = fe_face_nodes(m, idx, s->face[j], fn);
                    if (c < 0) {
                        if (m->etype[idx] == FE_SKIN) continue; /* Gmsh skins in the set */
                        return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                            "surface %s: element %lld (%s) has no face S%d", s->name,
                                            (long long)m->elabel[idx], fe_etype_name(m->etype[idx]),
                                            s->face[j] + 1);
                    }
                    GROW(o->faces, nf, capf, 1, fail);
                    o->faces[nf].elem = idx;
                    o->faces[nf].face = s->face[j];
                    nf++;
                    GROW(o->nodes, nn, capn, (fe_int)c, fail);
                    for (q = 0; q < c; q++) o->nodes[nn++] = fn[q];
                }
            }
        }
        o->n = nf;
        o->nn = sort_unique(o->nodes, nn);
        if (o->nn == 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, s->file, s->line, 0, NULL, NULL, NULL,
                                "surface %s is empty", s->name);
    }
    return SQ_OK;
fail:
    return nomem(r);
}

/* Nodes of a surface or node set named by ref (surfaces first, as Abaqus does). */
static int nodes_of(reader *r, const rawref *ref, const fe_int **nodes, fe_int *n)
{
    int s = fe_mesh_surface(r->m, ref->name);
    const fe_set *ns;
    if (s >= 0) {
        *nodes = r->m->surf[s].nodes;
        *n = r->m->surf[s].nn;
        return SQ_OK;
    }
    ns = fe_mesh_nset(r->m, ref->name);
    if (ns) {
        *nodes = ns->items;
        *n = ns->n;
        return SQ_OK;
    }
    return ref_err(r, ref, "surface or node set %s does not exist", ref->name);
}

static int resolve(reader *r)
{
    fe_mesh *m = r->m;
    fe_int e, k;
    int i, rc;
    if ((rc = fe_impl_index(m)) != SQ_OK) return rc == SQ_ERR_NOMEM ? nomem(r) : rc;
    { /* duplicate labels */
        fe_int dup = fe_impl_duplicate_node(m);
        if (dup >= 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, 0, 0, NULL, NULL, NULL,
                                "node %lld is defined twice", (long long)dup);
        dup = fe_impl_duplicate_elem(m);
        if (dup >= 0)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, 0, 0, NULL, NULL, NULL,
                                "element %lld is defined twice", (long long)dup);
    }
    m->conn = sq_malloc((size_t)(r->nconn ? r->nconn : 1) * sizeof *m->conn);
    m->esec = sq_malloc((size_t)(m->ne ? m->ne : 1) * sizeof *m->esec);
    if (!m->conn || !m->esec) return nomem(r);
    for (e = 0; e < m->ne; e++) {
        m->esec[e] = -1;
        for (k = m->eptr[e]; k < m->eptr[e + 1]; k++) {
            fe_int idx = fe_mesh_node(m, r->conn_labels[k]);
            if (idx < 0)
                return sq_error_set(r->err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                                    "element %lld: node %lld does not exist", (long long)m->elabel[e],
                                    (long long)r->conn_labels[k]);
            m->conn[k] = idx;
        }
    }
    /* sets: node sets and element sets share the raw list; split into the mesh arrays */
    m->nsets = sq_calloc((size_t)(r->nsets ? r->nsets : 1), sizeof *m->nsets);
    m->elsets = sq_calloc((size_t)(r->nsets ? r->nsets : 1), sizeof *m->elsets);
    if (!m->nsets || !m->elsets) return nomem(r);
    m->nnsets = m->nelsets = r->nsets; /* slots by raw index; the unused kind stays empty */
    for (i = 0; i < r->nsets; i++)
        if ((rc = resolve_set(r, i, 0)) != SQ_OK) return rc;
    if ((rc = resolve_surfaces(r)) != SQ_OK) return rc;
    /* sections */
    m->sec = sq_calloc((size_t)(r->nsecs ? r->nsecs : 1), sizeof *m->sec);
    if (!m->sec) return nomem(r);
    m->nsec = r->nsecs;
    for (i = 0; i < r->nsecs; i++) {
        rawsec *s = &r->secs[i];
        const fe_set *es = fe_mesh_elset(m, s->elset.name);
        int mi = find_named((const char (*)[80])m->mat, m->nmat, sizeof *m->mat, s->material);
        int oi = -1;
        if (!es) return ref_err(r, &s->elset, "*SOLID SECTION: element set %s does not exist", s->elset.name);
        if (mi < 0) return ref_err(r, &s->elset, "*SOLID SECTION: material %s does not exist", s->material);
        if (m->mat[mi].E < 0 && !m->mat[mi].ortho)
            return ref_err(r, &s->elset, "*SOLID SECTION: material %s has no *ELASTIC", s->material);
        if (s->orientation[0]) {
            oi = find_named((const char (*)[80])m->ori, m->nori, sizeof *m->ori, s->orientation);
            if (oi < 0) return ref_err(r, &s->elset, "*SOLID SECTION: orientation %s does not exist", s->orientation);
        }
        snprintf(m->sec[i].elset, sizeof m->sec[i].elset, "%s", s->elset.name);
        m->sec[i].material = mi;
        m->sec[i].orientation = oi;
        m->sec[i].line = s->elset.line;
        for (k = 0; k < es->n; k++) {
            fe_int el = es->items[k];
            int t = m->etype[el];
            if (t == FE_SKIN) continue;
            if (t != FE_C3D4 && t != FE_C3D10 && t != FE_C3D8 && t != FE_C3D8I && t != FE_C3D20 &&
                t != FE_C3D20R)
                return ref_err(r, &s->elset, "*SOLID SECTION on element set %s holds non-solid elements", s->elset.name);
            if (m->esec[el] >= 0) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &s->elset, "element %s has two sections", lab);
            }
            m->esec[el] = i;
        }
    }
    /* spring, connector and mass properties */
    m->prop = sq_calloc((size_t)(r->nprops ? r->nprops : 1), sizeof *m->prop);
    if (!m->prop) return nomem(r);
    m->nprop = r->nprops;
    for (i = 0; i < r->nprops; i++) {
        rawprop *p = &r->props[i];
        const fe_set *es = fe_mesh_elset(m, p->elset.name);
        fe_elprop *o = &m->prop[i];
        if (!es) return ref_err(r, &p->elset, "element set %s does not exist", p->elset.name);
        snprintf(o->elset, sizeof o->elset, "%s", p->elset.name);
        o->type = p->type;
        o->dof1 = p->dof1;
        o->dof2 = p->dof2;
        o->k = p->k;
        o->line = p->elset.line;
        if (p->type == FE_CONN3D2) {
            int b;
            for (b = 0; b < r->nbehs; b++)
                if (!strcmp(r->behs[b].name, p->behavior)) break;
            if (b == r->nbehs) return ref_err(r, &p->elset, "connector behavior %s does not exist", p->behavior);
            memcpy(o->K6, r->behs[b].K6, sizeof o->K6);
        }
        for (k = 0; k < es->n; k++) {
            fe_int el = es->items[k];
            int t = m->etype[el];
            int ok = (p->type == FE_MASS && t == FE_MASS) || (p->type == FE_CONN3D2 && t == FE_CONN3D2) ||
                     (p->type == FE_NTYPES && (t == FE_SPRINGA || t == FE_SPRING2));
            if (!ok) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &p->elset, "element %s in the set does not match its property", lab);
            }
            if (t == FE_SPRING2 && p->dof1 < 0)
                return ref_err(r, &p->elset, "*SPRING for SPRING2 elements of %s needs the DOF line", p->elset.name);
            if (m->esec[el] >= 0) {
                char lab[32];
                snprintf(lab, sizeof lab, "%lld", (long long)m->elabel[el]);
                return ref_err(r, &p->elset, "element %s has two properties", lab);
            }
            m->esec[el] = i;
            if (p->type == FE_NTYPES) o->type = (fe_etype)t;
        }
    }
    for (e = 0; e < m->ne; e++)
        if (m->esec[e] < 0 && m->etype[e] != FE_SKIN)
            return sq_error_set(r->err, SQ_ERR_INPUT, m->path, m->eline[e], 0, NULL, NULL, NULL,
                                "element %lld (%s) has no section or property", (long long)m->elabel[e],
                                fe_etype_name(m->etype[e]));
    /* couplings */
    m->coup = sq_calloc((size_t)(r->ncoups ? r->ncoups : 1), sizeof *m->coup);
    if (!m->coup) return nomem(r);
    m->ncoup = r->ncoups;
    for (i = 0; i < r->ncoups; i++) {
        rawcoup *c = &r->coups[i];
        fe_coupling *o = &m->coup[i];
        const fe_int *nodes = NULL;
        fe_int n = 0;
        if (c->dof_mask == -1) return ref_err(r, &c->surface, "*COUPLING %s has no *KINEMATIC or *DISTRIBUTING", c->name);
        snprintf(o->name, sizeof o->name, "%s", c->name);
        o->ref = fe_mesh_node(m, c->ref_label);
        if (o->ref < 0) {
            char lab[32];
            snprintf(lab, sizeof lab, "%lld", (long long)c->ref_label);
            return ref_err(r, &c->surface, "*COUPLING: reference node %s does not exist", lab);
        }
        if ((rc = nodes_of(r, &c->surface, &nodes, &n)) != SQ_OK) return rc;
        o->nodes = sq_malloc((size_t)n * sizeof *o->nodes);
        if (!o->nodes) return nomem(r);
        o->n = 0;
        for (k = 0; k < n; k++)
            if (nodes[k] != o->ref) o->nodes[o->n++] = nodes[k];
        o->distributing = c->distributing;
        o->dof_mask = c->dof_mask;
        o->line = c->surface.line;
        for (k = 0; k < i; k++)
            if (!strcmp(m->coup[k].name, o->name))
                return ref_err(r, &c->surface, "*COUPLING name %s is used twice", o->name);
    }
    /* ties */
    m->tie = sq_calloc((size_t)(r->nties ? r->nties : 1), sizeof *m->tie);
    if (!m->tie) return nomem(r);
    m->ntie = r->nties;
    for (i = 0; i < r->nties; i++) {
        rawtie *t = &r->ties[i];
        fe_tie *o = &m->tie[i];
        snprintf(o->name, sizeof o->name, "%s", t->name);
        o->slave = fe_mesh_surface(m, t->slave.name);
        o->master = fe_mesh_surface(m, t->master.name);
        o->tol = t->tol;
        o->line = t->slave.line;
        if (o->slave < 0) return ref_err(r, &t->slave, "*TIE: surface %s does not exist", t->slave.name);
        if (o->master < 0) return ref_err(r, &t->master, "*TIE: surface %s does not exist", t->master.name);
        if (m->surf[o->master].node_based)
            return ref_err(r, &t->master, "*TIE: master surface %s must be element-based", t->master.name);
    }
    /* boundary conditions */
    {
        size_t b;
        fe_int cnt = 0;
        for (b = 0; b < r->nbcs; b++) {
            const fe_set *ns = r->bcs[b].target.name[0] ? fe_mesh_nset(r->m, r->bcs[b].target.name) : NULL;
            if (r->bcs[b].target.name[0] && !ns)
                return ref_err(r, &r->bcs[b].target, "*BOUNDARY: node set %s does not exist", r->bcs[b].target.name);
            cnt += (ns ? ns->n : 1) * (r->bcs[b].last - r->bcs[b].first + 1);
        }
        m->bc = sq_malloc((size_t)(cnt ? cnt : 1) * sizeof *m->bc);
        if (!m->bc) return nomem(r);
        for (b = 0; b < r->nbcs; b++) {
            rawbc *rb = &r->bcs[b];
            const fe_set *ns = rb->target.name[0] ? fe_mesh_nset(r->m, rb->target.name) : NULL;
            fe_int n = ns ? ns->n : 1, q;
            for (q = 0; q < n; q++) {
                fe_int node = ns ? ns->items[q] : fe_mesh_node(m, rb->label);
                int d;
                if (node < 0) {
                    char lab[32];
                    snprintf(lab, sizeof lab, "%lld", (long long)rb->label);
                    return ref_err(r, &rb->target, "*BOUNDARY: node %s does not exist", lab);
                }
                for (d = rb->first; d <= rb->last; d++) {
                    m->bc[m->nbc].node = node;
                    m->bc[m->nbc].dof = d - 1;
                    m->bc[m->nbc].value = rb->value;
                    m->nbc++;
                }
            }
        }
    }
    return SQ_OK;
}

static void reader_free(reader *r)
{
    int i;
    while (r->depth > 0) fclose(r->fp[--r->depth]);
    for (i = 0; i < r->nsets; i++) {
        sq_free(r->sets[i].labels);
        sq_free(r->sets[i].names);
    }
    sq_free(r->sets);
    for (i = 0; i < r->nsurfs; i++) {
        sq_free(r->surfs[i].ref);
        sq_free(r->surfs[i].face);
    }
    sq_free(r->surfs);
    sq_free(r->coups);
    sq_free(r->ties);
    sq_free(r->bcs);
    sq_free(r->secs);
    sq_free(r->props);
    sq_free(r->behs);
    sq_free(r->conn_labels);
    for (i = 0; i < r->nfiles; i++) sq_free(r->files[i]);
}

int fe_mesh_read_inp(const char *path, fe_mesh **out, sq_error *err)
{
    reader r;
    int rc = SQ_OK, got;
    fe_mesh *m;
    if (!path || !out) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "fe_mesh_read_inp: NULL");
    *out = NULL;
    memset(&r, 0, sizeof r);
    m = sq_calloc(1, sizeof *m);
    if (!m) return sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL, NULL);
    snprintf(m->path, sizeof m->path, "%s", path);
    r.m = m;
    r.err = err;
    r.cur_mat = -1;
    r.cur_file = path;
    if ((rc = push_file(&r, path)) != SQ_OK) goto done;
    while ((got = next_line(&r)) > 0) {
        if (r.line[0] != '*') {
            rc = rd_err(&r, "data line outside a keyword: '%.40s'", r.line);
            goto done;
        }
        if ((rc = dispatch(&r)) != SQ_OK) goto done;
    }
    if (got < 0) {
        rc = got;
        goto done;
    }
    if (m->nn == 0) {
        rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL, "the deck has no *NODE data");
        goto done;
    }
    if (m->ne == 0) {
        rc = sq_error_set(err, SQ_ERR_INPUT, path, 0, 0, NULL, NULL, NULL, "the deck has no *ELEMENT data");
        goto done;
    }
    rc = resolve(&r);
done:
    reader_free(&r);
    if (rc != SQ_OK) {
        fe_mesh_free(&m);
        return rc;
    }
    *out = m;
    return SQ_OK;
}
