/* schema.c: fills a C record from a YAML tree through a table of keys (type, unit, range,
 * required, default); unknown keys, wrong types and out-of-range values are errors with marks. */
#include "sq.h"
#include "sq_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sq_parse_double(const char *text, double *v)
{
    char *end;
    double x;
    const char *s = text;
    if (!text || !*text) return -1;
    for (; *s; s++) /* YAML numbers only: no hex floats, no words like "infinity" */
        if (!strchr("0123456789+-.eE", *s)) return -1;
    errno = 0;
    x = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(x)) return -1;
    if (errno == ERANGE && fabs(x) > 1.0) return -1;
    *v = x;
    return 0;
}

const sq_key *sq_schema_find(const sq_schema *s, const char *path)
{
    size_t i;
    for (i = 0; i < s->n; i++)
        if (strcmp(s->keys[i].path, path) == 0) return &s->keys[i];
    return NULL;
}

/* 1 if some key of s lies below the section path ("shoe" for "shoe.inertia_kgm2"). */
static int is_section(const sq_schema *s, const char *path)
{
    size_t i, n = strlen(path);
    for (i = 0; i < s->n; i++)
        if (strncmp(s->keys[i].path, path, n) == 0 && s->keys[i].path[n] == '.') return 1;
    return 0;
}

/* The names directly under section prefix ("" = top), comma separated, into out. */
static void known_keys(const sq_schema *s, const char *prefix, char *out, size_t n)
{
    size_t i, j, k = 0, nseen = 0, plen = strlen(prefix);
    const char *seen[128];
    size_t seen_len[128];
    out[0] = '\0';
    for (i = 0; i < s->n && nseen < 128; i++) {
        const char *p = s->keys[i].path, *rest, *dot;
        size_t len;
        if (plen) {
            if (strncmp(p, prefix, plen) != 0 || p[plen] != '.') continue;
            rest = p + plen + 1;
        } else {
            rest = p;
        }
        dot = strchr(rest, '.');
        len = dot ? (size_t)(dot - rest) : strlen(rest);
        for (j = 0; j < nseen; j++)
            if (seen_len[j] == len && strncmp(seen[j], rest, len) == 0) break;
        if (j < nseen) continue;
        seen[nseen] = rest;
        seen_len[nseen++] = len;
        if (k + len + 3 >= n) break;
        k += (size_t)snprintf(out + k, n - k, "%s%.*s", k ? ", " : "", (int)len, rest);
    }
}

static void range_text(const sq_key *k, char *buf, size_t n)
{
    int has_lo = k->lo > -HUGE_VAL, has_hi = k->hi < HUGE_VAL;
    if (has_lo && has_hi)
        snprintf(buf, n, "in %s%g, %g%s", (k->flags & SQ_LO_OPEN) ? "(" : "[", k->lo, k->hi,
                 (k->flags & SQ_HI_OPEN) ? ")" : "]");
    else if (has_lo)
        snprintf(buf, n, "%s %g", (k->flags & SQ_LO_OPEN) ? ">" : ">=", k->lo);
    else if (has_hi)
        snprintf(buf, n, "%s %g", (k->flags & SQ_HI_OPEN) ? "<" : "<=", k->hi);
    else
        snprintf(buf, n, "a finite number");
}

static int in_range(const sq_key *k, double v)
{
    if (k->flags & SQ_LO_OPEN ? !(v > k->lo) : !(v >= k->lo)) return 0;
    if (k->flags & SQ_HI_OPEN ? !(v < k->hi) : !(v <= k->hi)) return 0;
    return 1;
}

static int bad_type(const sq_node *n, const char *entity, const char *expected, sq_error *err)
{
    char got[96];
    if (n->kind == SQ_NODE_SCALAR)
        snprintf(got, sizeof got, "%s%.60s%s", n->plain ? "" : "\"", n->text,
                 n->plain ? "" : "\"");
    else
        snprintf(got, sizeof got, "%s", sq_node_kind_name(n));
    return sq_error_set(err, SQ_ERR_INPUT, n->file, n->line, n->col, entity, got, expected,
                        NULL);
}

static int get_number(const sq_key *k, const sq_node *n, const char *entity, double *v,
                      sq_error *err)
{
    char rt[96];
    range_text(k, rt, sizeof rt);
    if (n->kind != SQ_NODE_SCALAR || !n->plain || sq_parse_double(n->text, v) != 0) {
        char exp[128];
        snprintf(exp, sizeof exp, "a number %s", rt);
        return bad_type(n, entity, exp, err);
    }
    if (k->type == SQ_T_INT && (*v != floor(*v) || fabs(*v) > 2e9))
        return bad_type(n, entity, "an integer", err);
    if (!in_range(k, *v)) return bad_type(n, entity, rt, err);
    return SQ_OK;
}

/* Converts one node to the field of key k in rec. */
static int fill_one(const sq_key *k, const sq_node *n, const char *entity, void *rec,
                    sq_error *err)
{
    char *base = (char *)rec;
    double v;
    size_t i;
    int rc;
    switch (k->type) {
    case SQ_T_NUM:
        if ((rc = get_number(k, n, entity, &v, err)) != SQ_OK) return rc;
        *(double *)(base + k->off) = v;
        return SQ_OK;
    case SQ_T_INT:
        if ((rc = get_number(k, n, entity, &v, err)) != SQ_OK) return rc;
        *(int *)(base + k->off) = (int)v;
        return SQ_OK;
    case SQ_T_BOOL:
        if (n->kind == SQ_NODE_SCALAR && n->plain &&
            (!strcmp(n->text, "true") || !strcmp(n->text, "True"))) {
            *(int *)(base + k->off) = 1;
            return SQ_OK;
        }
        if (n->kind == SQ_NODE_SCALAR && n->plain &&
            (!strcmp(n->text, "false") || !strcmp(n->text, "False"))) {
            *(int *)(base + k->off) = 0;
            return SQ_OK;
        }
        return bad_type(n, entity, "true or false", err);
    case SQ_T_STR: {
        char **dst = (char **)(base + k->off);
        if (n->kind != SQ_NODE_SCALAR) return bad_type(n, entity, "a text", err);
        sq_free(*dst);
        *dst = sq_strdup(n->text);
        if (!*dst) return sq_error_set(err, SQ_ERR_NOMEM, n->file, n->line, n->col, entity, NULL,
                                       NULL, NULL);
        return SQ_OK;
    }
    case SQ_T_ENUM: {
        char opts[256];
        size_t kk = 0;
        if (n->kind == SQ_NODE_SCALAR)
            for (i = 0; k->enums[i]; i++)
                if (strcmp(n->text, k->enums[i]) == 0) {
                    *(int *)(base + k->off) = (int)i;
                    return SQ_OK;
                }
        opts[0] = '\0';
        for (i = 0; k->enums[i] && kk + 2 < sizeof opts; i++)
            kk += (size_t)snprintf(opts + kk, sizeof opts - kk, "%s%s", i ? " or " : "one of ",
                                   k->enums[i]);
        return bad_type(n, entity, opts, err);
    }
    case SQ_T_VEC: {
        double *dst = (double *)(base + k->off);
        char exp[96];
        if (k->n_min == k->n_max)
            snprintf(exp, sizeof exp, "a list of %d numbers", k->n_min);
        else
            snprintf(exp, sizeof exp, "a list of %d to %d numbers", k->n_min, k->n_max);
        if (n->kind != SQ_NODE_SEQ) return bad_type(n, entity, exp, err);
        if ((int)n->n < k->n_min || (int)n->n > k->n_max) {
            char got[32];
            snprintf(got, sizeof got, "%zu values", n->n);
            return sq_error_set(err, SQ_ERR_INPUT, n->file, n->line, n->col, entity, got, exp,
                                NULL);
        }
        for (i = 0; i < n->n; i++) {
            char ent[200];
            snprintf(ent, sizeof ent, "%s[%zu]", entity, i);
            if ((rc = get_number(k, n->kids[i], ent, &dst[i], err)) != SQ_OK) return rc;
        }
        *(int *)(base + k->off_n) = (int)n->n;
        return SQ_OK;
    }
    case SQ_T_LIST: {
        char **dst = (char **)(base + k->off);
        int *cnt = (int *)(base + k->off_n);
        char exp[96];
        snprintf(exp, sizeof exp, "a list of %d to %d entries", k->n_min, k->n_max);
        if (n->kind != SQ_NODE_SEQ) return bad_type(n, entity, "a list of mappings", err);
        if ((int)n->n < k->n_min || (int)n->n > k->n_max) {
            char got[32];
            snprintf(got, sizeof got, "%zu entries", n->n);
            return sq_error_set(err, SQ_ERR_INPUT, n->file, n->line, n->col, entity, got, exp,
                                NULL);
        }
        *dst = sq_calloc(n->n ? n->n : 1, k->sub->size);
        if (!*dst) return sq_error_set(err, SQ_ERR_NOMEM, n->file, n->line, n->col, entity, NULL,
                                       NULL, NULL);
        *cnt = (int)n->n;
        for (i = 0; i < n->n; i++) {
            char pre[200];
            if (n->kids[i]->kind != SQ_NODE_MAP)
                return bad_type(n->kids[i], entity, "a mapping for each entry", err);
            snprintf(pre, sizeof pre, "%s[%zu].", entity, i);
            rc = sq_schema_fill(k->sub, n->kids[i], pre, *dst + i * k->sub->size, err);
            if (rc != SQ_OK) return rc;
        }
        return SQ_OK;
    }
    }
    return SQ_ERR_ARG;
}

/* A top-level section another schema reads from the same document. */
static int is_foreign(const sq_schema *s, const char *key)
{
    const char *const *f;
    for (f = s->foreign; f && *f; f++)
        if (!strcmp(*f, key) || (!strcmp(*f, "*") && !is_section(s, key))) return 1;
    return 0;
}

/* Unknown-key walk: every key of the tree must be a schema key or a section of one. */
static int check_unknown(const sq_schema *s, const sq_node *map, const char *section,
                         const char *prefix, sq_error *err)
{
    size_t i;
    for (i = 0; i < map->n; i++) {
        char full[256], ent[320];
        const sq_key *k;
        int w = section[0] ? snprintf(full, sizeof full, "%s.%s", section, map->keys[i])
                           : snprintf(full, sizeof full, "%s", map->keys[i]);
        if (w < 0 || (size_t)w >= sizeof full) full[sizeof full - 1] = '\0';
        snprintf(ent, sizeof ent, "%s%s", prefix, full);
        k = sq_schema_find(s, full);
        if (k) continue; /* leaves and lists are checked when they are filled */
        if (!section[0] && is_foreign(s, full)) continue;
        if (is_section(s, full)) {
            const sq_node *kid = map->kids[i];
            int rc;
            if (kid->kind != SQ_NODE_MAP)
                return bad_type(kid, ent, "a mapping of keys", err);
            if ((rc = check_unknown(s, kid, full, prefix, err)) != SQ_OK) return rc;
            continue;
        }
        {
            char known[1024];
            known_keys(s, section, known, sizeof known);
            return sq_error_set(err, SQ_ERR_INPUT, map->file, map->key_line[i], map->key_col[i],
                                ent, NULL, NULL, "unknown key (known%s%s: %s)",
                                section[0] ? " under " : " at the top", section, known);
        }
    }
    return SQ_OK;
}

/* Looks a dotted path up in the tree; *parent gets the deepest map reached. */
static const sq_node *lookup(const sq_node *map, const char *path, const sq_node **parent,
                             const char *prefix, sq_error *err, int *rc)
{
    char part[128];
    const char *p = path;
    const sq_node *cur = map;
    *rc = SQ_OK;
    for (;;) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        const sq_node *kid;
        if (len >= sizeof part) len = sizeof part - 1;
        memcpy(part, p, len);
        part[len] = '\0';
        *parent = cur;
        kid = sq_node_get(cur, part);
        if (!kid) return NULL;
        if (!dot) return kid;
        if (kid->kind != SQ_NODE_MAP) {
            char ent[300];
            snprintf(ent, sizeof ent, "%s%.*s", prefix, (int)(dot - path), path);
            *rc = bad_type(kid, ent, "a mapping of keys", err);
            return NULL;
        }
        cur = kid;
        p = dot + 1;
    }
}

int sq_schema_fill(const sq_schema *s, const sq_node *map, const char *prefix, void *out,
                   sq_error *err)
{
    size_t i;
    int rc;
    if (!s || !map || !out) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                                                "sq_schema_fill: NULL argument");
    if (!prefix) prefix = "";
    if ((rc = check_unknown(s, map, "", prefix, err)) != SQ_OK) return rc;
    for (i = 0; i < s->n; i++) {
        const sq_key *k = &s->keys[i];
        const sq_node *parent = map, *n;
        char ent[300];
        snprintf(ent, sizeof ent, "%s%s", prefix, k->path);
        n = lookup(map, k->path, &parent, prefix, err, &rc);
        if (rc != SQ_OK) return rc;
        if (!n && k->def) {
            sq_doc *d = NULL;
            sq_node *dn = NULL;
            char nm[340];
            snprintf(nm, sizeof nm, "default of %s", ent);
            rc = sq_doc_load_string("{}", nm, &d, err);
            if (rc == SQ_OK) rc = sq_yaml_parse_value(d, k->def, sq_doc_path(d), &dn, err);
            if (rc == SQ_OK) rc = fill_one(k, dn, ent, out, err);
            sq_node_free(dn);
            sq_doc_free(&d);
            if (rc != SQ_OK) return rc;
            continue;
        }
        if (!n) {
            if (k->flags & SQ_REQ) {
                char exp[160];
                snprintf(exp, sizeof exp, "%s%s%s", k->unit && k->unit[0] ? "a value in " : "a value",
                         k->unit && k->unit[0] ? k->unit : "", "");
                return sq_error_set(err, SQ_ERR_INPUT, parent->file, parent->line, parent->col,
                                    ent, NULL, NULL, "missing required key (%s)", k->doc ? k->doc : exp);
            }
            continue;
        }
        if ((rc = fill_one(k, n, ent, out, err)) != SQ_OK) return rc;
    }
    return SQ_OK;
}

void sq_schema_free(const sq_schema *s, void *rec)
{
    size_t i;
    char *base = rec;
    if (!s || !rec) return;
    for (i = 0; i < s->n; i++) {
        const sq_key *k = &s->keys[i];
        if (k->type == SQ_T_STR) {
            char **p = (char **)(base + k->off);
            sq_free(*p);
            *p = NULL;
        } else if (k->type == SQ_T_LIST) {
            char **p = (char **)(base + k->off);
            int j, *cnt = (int *)(base + k->off_n);
            for (j = 0; *p && j < *cnt; j++) sq_schema_free(k->sub, *p + (size_t)j * k->sub->size);
            sq_free(*p);
            *p = NULL;
            *cnt = 0;
        }
    }
}
