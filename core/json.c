/* json.c: a small pretty-printing JSON writer, and the config record as JSON through its schema. */
#include "sq.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void sq_json_init(sq_json *j)
{
    memset(j, 0, sizeof *j);
    sq_buf_init(&j->buf);
    j->first[0] = 1;
}

void sq_json_free(sq_json *j) { sq_buf_free(&j->buf); }

static void indent(sq_json *j)
{
    int i;
    sq_buf_puts(&j->buf, "\n");
    for (i = 0; i < j->depth; i++) sq_buf_puts(&j->buf, "  ");
}

static void put_string(sq_buf *b, const char *s)
{
    sq_buf_puts(b, "\"");
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"') sq_buf_puts(b, "\\\"");
        else if (c == '\\') sq_buf_puts(b, "\\\\");
        else if (c == '\n') sq_buf_puts(b, "\\n");
        else if (c == '\t') sq_buf_puts(b, "\\t");
        else if (c < 0x20) sq_buf_printf(b, "\\u%04x", c);
        else sq_buf_append(b, (const char *)&c, 1);
    }
    sq_buf_puts(b, "\"");
}

/* Comma, newline and key before an element. */
static void element(sq_json *j, const char *key)
{
    if (j->depth > 0) {
        if (!j->first[j->depth]) sq_buf_puts(&j->buf, ",");
        j->first[j->depth] = 0;
        indent(j);
    }
    if (key) {
        put_string(&j->buf, key);
        sq_buf_puts(&j->buf, ": ");
    }
}

static void json_open(sq_json *j, const char *key, const char *br)
{
    element(j, key);
    sq_buf_puts(&j->buf, br);
    if (j->depth < 63) j->depth++;
    j->first[j->depth] = 1;
}

static void json_close(sq_json *j, const char *br)
{
    int empty = j->first[j->depth];
    if (j->depth > 0) j->depth--;
    if (!empty) indent(j);
    sq_buf_puts(&j->buf, br);
    if (j->depth == 0) sq_buf_puts(&j->buf, "\n");
}

void sq_json_object_begin(sq_json *j, const char *key) { json_open(j, key, "{"); }
void sq_json_object_end(sq_json *j) { json_close(j, "}"); }
void sq_json_array_begin(sq_json *j, const char *key) { json_open(j, key, "["); }
void sq_json_array_end(sq_json *j) { json_close(j, "]"); }

void sq_json_num(sq_json *j, const char *key, double v)
{
    element(j, key);
    if (isfinite(v)) sq_buf_printf(&j->buf, "%.12g", v == 0.0 ? 0.0 : v);
    else sq_buf_puts(&j->buf, "null");
}

void sq_json_int(sq_json *j, const char *key, long v)
{
    element(j, key);
    sq_buf_printf(&j->buf, "%ld", v);
}

void sq_json_bool(sq_json *j, const char *key, int v)
{
    element(j, key);
    sq_buf_puts(&j->buf, v ? "true" : "false");
}

void sq_json_str(sq_json *j, const char *key, const char *s)
{
    element(j, key);
    if (s) put_string(&j->buf, s);
    else sq_buf_puts(&j->buf, "null");
}

void sq_json_null(sq_json *j, const char *key)
{
    element(j, key);
    sq_buf_puts(&j->buf, "null");
}

void sq_json_nums(sq_json *j, const char *key, const double *v, size_t n)
{
    size_t i;
    sq_json_array_begin(j, key);
    for (i = 0; i < n; i++) sq_json_num(j, NULL, v[i]);
    sq_json_array_end(j);
}

const char *sq_json_text(const sq_json *j) { return j->buf.failed ? NULL : j->buf.data; }

void sq_json_header(sq_json *j, const char *format)
{
    sq_json_str(j, "format", format);
    sq_json_str(j, "program", "squeal " SQ_VERSION);
    sq_json_str(j, "units", "SI (m, kg, s, N, Pa, rad) unless a key names its unit");
}

void sq_json_warnings(sq_json *j, const char *key, const sq_warnings *w)
{
    int i;
    sq_json_array_begin(j, key);
    for (i = 0; w && i < w->n; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "status", w->w[i].status);
        sq_json_str(j, "message", sq_status_message(w->w[i].status));
        sq_json_str(j, "where", w->w[i].where);
        sq_json_str(j, "what", w->w[i].what);
        sq_json_object_end(j);
    }
    if (w && w->dropped) {
        char t[96];
        snprintf(t, sizeof t, "%d more warnings not kept", w->dropped);
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "status", SQ_WARN_CHECK);
        sq_json_str(j, "message", "more warnings");
        sq_json_str(j, "where", "");
        sq_json_str(j, "what", t);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
}

/* Number of leading dotted components that paths a and b share. */
static int common_parts(const char *a, const char *b)
{
    int n = 0;
    size_t i = 0;
    for (;; i++) {
        if (a[i] != b[i]) return n;
        if (a[i] == '.') n++;
        if (a[i] == '\0') return n;
    }
}

static int count_parts(const char *p)
{
    int n = 0;
    for (; *p; p++)
        if (*p == '.') n++;
    return n; /* number of sections above the leaf */
}

static void leaf_value(sq_json *j, const char *name, const sq_key *k, const char *base);

/* The index of the first key whose path begins with the first `parts` parts of path (a key with
 * fewer parts: its own index). */
static size_t first_with_prefix(const sq_schema *s, const char *path, int parts, size_t self)
{
    const char *p = path;
    size_t len, i;
    int d;
    for (d = 0; d < parts; d++) {
        p = strchr(p, '.');
        if (!p) return self;
        p++;
    }
    len = (size_t)(p - path); /* the prefix with its trailing dot */
    for (i = 0; i < s->n; i++)
        if (!strncmp(s->keys[i].path, path, len)) return i;
    return self;
}

/* Key order for writing: every section's keys together, sections in the order they first appear
 * (a schema may list a section's keys apart: JSON must not repeat a member name). */
static void grouped_order(const sq_schema *s, size_t *ord)
{
    size_t i, a, b;
    for (i = 0; i < s->n; i++) ord[i] = i;
    for (a = 1; a < s->n; a++) { /* insertion sort on the prefix ranks, stable */
        size_t v = ord[a];
        for (b = a; b > 0; b--) {
            size_t u = ord[b - 1];
            int d, before = 0;
            for (d = 1; d <= 8; d++) {
                size_t ru = first_with_prefix(s, s->keys[u].path, d, u), rv = first_with_prefix(s, s->keys[v].path, d, v);
                if (ru != rv) {
                    before = rv < ru;
                    break;
                }
                if (ru == u || rv == v) break;
            }
            if (!before) break;
            ord[b] = u;
        }
        ord[b] = v;
    }
}

static void record(sq_json *j, const sq_schema *s, const char *base)
{
    size_t i, ord_fixed[256], *ord = s->n <= 256 ? ord_fixed : NULL;
    const char *prev = "";
    int open_sections = 0;
    if (ord) grouped_order(s, ord);
    for (i = 0; i < s->n; i++) {
        const sq_key *k = &s->keys[ord ? ord[i] : i];
        int keep = i ? common_parts(prev, k->path) : 0, depth = count_parts(k->path), d;
        const char *p = k->path;
        if (keep > open_sections) keep = open_sections;
        if (keep > depth) keep = depth;
        while (open_sections > keep) {
            sq_json_object_end(j);
            open_sections--;
        }
        for (d = 0; d < keep; d++) p = strchr(p, '.') + 1;
        while (open_sections < depth) {
            const char *dot = strchr(p, '.');
            char name[96];
            snprintf(name, sizeof name, "%.*s", (int)(dot - p), p);
            sq_json_object_begin(j, name);
            open_sections++;
            p = dot + 1;
        }
        leaf_value(j, p, k, base);
        prev = k->path;
    }
    while (open_sections-- > 0) sq_json_object_end(j);
}

static void leaf_value(sq_json *j, const char *name, const sq_key *k, const char *base)
{
    switch (k->type) {
    case SQ_T_NUM: sq_json_num(j, name, *(const double *)(base + k->off)); break;
    case SQ_T_INT: sq_json_int(j, name, *(const int *)(base + k->off)); break;
    case SQ_T_BOOL: sq_json_bool(j, name, *(const int *)(base + k->off)); break;
    case SQ_T_STR: sq_json_str(j, name, *(char *const *)(base + k->off)); break;
    case SQ_T_ENUM: sq_json_str(j, name, k->enums[*(const int *)(base + k->off)]); break;
    case SQ_T_VEC:
        sq_json_nums(j, name, (const double *)(base + k->off),
                     (size_t)*(const int *)(base + k->off_n));
        break;
    case SQ_T_LIST: {
        const char *arr = *(char *const *)(base + k->off);
        int i, n = *(const int *)(base + k->off_n);
        sq_json_array_begin(j, name);
        for (i = 0; i < n; i++) {
            sq_json_object_begin(j, NULL);
            record(j, k->sub, arr + (size_t)i * k->sub->size);
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        break;
    }
    }
}

static void units(sq_json *j, const sq_schema *s, const char *prefix)
{
    size_t i;
    for (i = 0; i < s->n; i++) {
        char name[300];
        snprintf(name, sizeof name, "%s%s", prefix, s->keys[i].path);
        if (s->keys[i].type == SQ_T_LIST) {
            char pre[310];
            snprintf(pre, sizeof pre, "%s[].", name);
            units(j, s->keys[i].sub, pre);
        } else if (s->keys[i].unit && s->keys[i].unit[0]) {
            sq_json_str(j, name, s->keys[i].unit);
        }
    }
}

void sq_json_config(sq_json *j, const char *key, const sq_schema *s, const void *rec)
{
    sq_json_object_begin(j, key);
    record(j, s, rec);
    sq_json_object_end(j);
    sq_json_object_begin(j, "config_units");
    units(j, s, "");
    sq_json_object_end(j);
}
