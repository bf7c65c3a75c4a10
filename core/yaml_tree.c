/* yaml_tree.c: reads a YAML document with libyaml into a tree of nodes with file:line:col marks;
 * duplicate keys, aliases, non-scalar keys and multiple documents are errors. The only file that
 * includes <yaml.h>. */
#include "sq.h"
#include "sq_impl.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

struct sq_doc {
    sq_node *root;
    char **files; /* [nfiles] names owned by the document */
    size_t nfiles;
};

static sq_node *node_new(sq_node_kind kind, const char *file, int line, int col)
{
    sq_node *n = sq_calloc(1, sizeof *n);
    if (!n) return NULL;
    n->kind = kind;
    n->file = file;
    n->line = line;
    n->col = col;
    return n;
}

void sq_node_free(sq_node *n)
{
    size_t i;
    if (!n) return;
    for (i = 0; i < n->n; i++) {
        sq_node_free(n->kids[i]);
        if (n->keys) sq_free(n->keys[i]);
    }
    sq_free(n->kids);
    sq_free(n->keys);
    sq_free(n->key_line);
    sq_free(n->key_col);
    if (n->text != (char *)(n + 1)) sq_free(n->text); /* a scalar's text lives in its node */
    sq_free(n);
}

/* Appends kid (and key for maps); takes ownership of kid and key even on failure. Room grows
 * by doubling: a list of n items costs O(n), not n reallocations. */
int sq_node_add(sq_node *parent, char *key, int kline, int kcol, sq_node *kid)
{
    if (parent->n == parent->cap) {
        size_t m = parent->cap ? 2 * parent->cap : 4;
        sq_node **kids = sq_realloc(parent->kids, m * sizeof *kids);
        if (!kids) goto fail;
        parent->kids = kids;
        if (parent->kind == SQ_NODE_MAP) {
            char **keys = sq_realloc(parent->keys, m * sizeof *keys);
            int *kl, *kc;
            if (!keys) goto fail;
            parent->keys = keys;
            kl = sq_realloc(parent->key_line, m * sizeof *kl);
            if (!kl) goto fail;
            parent->key_line = kl;
            kc = sq_realloc(parent->key_col, m * sizeof *kc);
            if (!kc) goto fail;
            parent->key_col = kc;
        }
        parent->cap = m;
    }
    if (parent->kind == SQ_NODE_MAP) {
        parent->keys[parent->n] = key;
        parent->key_line[parent->n] = kline;
        parent->key_col[parent->n] = kcol;
    } else {
        sq_free(key);
    }
    parent->kids[parent->n++] = kid;
    return SQ_OK;
fail:
    sq_free(key);
    sq_node_free(kid);
    return SQ_ERR_NOMEM;
}

const char *sq_doc_add_file(sq_doc *d, const char *name)
{
    char **f = sq_realloc(d->files, (d->nfiles + 1) * sizeof *f);
    if (!f) return NULL;
    d->files = f;
    f[d->nfiles] = sq_strdup(name);
    if (!f[d->nfiles]) return NULL;
    return f[d->nfiles++];
}

sq_node *sq_doc_root(const sq_doc *doc) { return doc ? doc->root : NULL; }
const char *sq_doc_path(const sq_doc *doc) { return doc && doc->nfiles ? doc->files[0] : ""; }

void sq_doc_free(sq_doc **doc)
{
    size_t i;
    if (!doc || !*doc) return;
    sq_node_free((*doc)->root);
    for (i = 0; i < (*doc)->nfiles; i++) sq_free((*doc)->files[i]);
    sq_free((*doc)->files);
    sq_free(*doc);
    *doc = NULL;
}

sq_node *sq_node_get(const sq_node *map, const char *key)
{
    size_t i;
    if (!map || map->kind != SQ_NODE_MAP) return NULL;
    for (i = 0; i < map->n; i++)
        if (strcmp(map->keys[i], key) == 0) return map->kids[i];
    return NULL;
}

const sq_node *sq_node_find(const sq_node *root, const char *path)
{
    char part[128];
    const char *p = path;
    const sq_node *cur = root;
    while (cur && p && *p) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        if (len >= sizeof part) return NULL;
        memcpy(part, p, len);
        part[len] = '\0';
        if (cur->kind == SQ_NODE_SEQ) {
            char *end;
            long i = strtol(part, &end, 10);
            cur = (*end == '\0' && i >= 0 && (size_t)i < cur->n) ? cur->kids[i] : NULL;
        } else {
            cur = sq_node_get(cur, part);
        }
        p = dot ? dot + 1 : NULL;
    }
    return cur;
}

int sq_doc_error(const sq_doc *doc, sq_error *err, const char *path, const char *value,
                 const char *expected, const char *what)
{
    const sq_node *n = sq_node_find(sq_doc_root(doc), path);
    char ent[256];
    size_t i, k = 0;
    for (i = 0; path[i] && k + 4 < sizeof ent; i++) { /* "cases.3.name" -> "cases[3].name" */
        if (path[i] == '.' && path[i + 1] >= '0' && path[i + 1] <= '9') {
            ent[k++] = '[';
            for (i++; path[i] >= '0' && path[i] <= '9' && k + 3 < sizeof ent; i++) ent[k++] = path[i];
            ent[k++] = ']';
            i--;
            continue;
        }
        ent[k++] = path[i];
    }
    ent[k] = '\0';
    return sq_error_set(err, SQ_ERR_INPUT, n ? n->file : sq_doc_path(doc), n ? n->line : 0,
                        n ? n->col : 0, ent, value, expected, "%s", what ? what : "");
}

const char *sq_node_kind_name(const sq_node *n)
{
    if (!n) return "nothing";
    switch (n->kind) {
    case SQ_NODE_MAP: return "a mapping";
    case SQ_NODE_SEQ: return "a list";
    default: return "a scalar";
    }
}

/* Parser state: a stack of open containers, with a pending key for maps. */
typedef struct frame {
    sq_node *node;
    char *key; /* pending key of a map, NULL when a key is expected */
    int kline, kcol;
    size_t *ht, hcap; /* a map's keys hashed (index + 1; 0 empty), past HASH_FROM keys */
} frame;

#define HASH_FROM 16 /* keys a map scans linearly for a duplicate before it hashes them */

static size_t key_hash(const char *s)
{
    size_t h = 1469598103934665603u; /* FNV-1a */
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211u;
    return h;
}

/* The index of key in the map of frame f, or -1; the hash table grown (rebuilt at half load) as
 * the map grows. SQ_ERR_NOMEM through *rc. */
static long find_key(frame *f, const char *key, int *rc)
{
    sq_node *m = f->node;
    size_t i, h;
    *rc = SQ_OK;
    if (m->n < HASH_FROM) {
        for (i = 0; i < m->n; i++)
            if (strcmp(m->keys[i], key) == 0) return (long)i;
        return -1;
    }
    if (2 * m->n >= f->hcap) { /* (re)build: a power of two, at most half full */
        size_t c = 64, *t;
        while (c < 4 * m->n) c *= 2;
        if (!(t = sq_calloc(c, sizeof *t))) {
            *rc = SQ_ERR_NOMEM;
            return -1;
        }
        sq_free(f->ht);
        f->ht = t;
        f->hcap = c;
        for (i = 0; i < m->n; i++) {
            for (h = key_hash(m->keys[i]) & (c - 1); t[h]; h = (h + 1) & (c - 1)) {}
            t[h] = i + 1;
        }
    }
    for (h = key_hash(key) & (f->hcap - 1); f->ht[h]; h = (h + 1) & (f->hcap - 1))
        if (strcmp(m->keys[f->ht[h] - 1], key) == 0) return (long)(f->ht[h] - 1);
    return -1;
}

/* Records the map's newest key (index n - 1) in its hash table, if it has one. */
static void hash_newest(frame *f)
{
    sq_node *m = f->node;
    size_t h;
    if (!f->ht || 2 * m->n >= f->hcap) return; /* none yet, or the next find_key rebuilds it */
    for (h = key_hash(m->keys[m->n - 1]) & (f->hcap - 1); f->ht[h]; h = (h + 1) & (f->hcap - 1)) {}
    f->ht[h] = m->n;
}

#define MAX_DEPTH 64

static int parse_err(sq_error *err, const char *file, int line, int col, const char *fmt,
                     const char *arg)
{
    return sq_error_set(err, SQ_ERR_INPUT, file, line, col, NULL, NULL, NULL, fmt, arg);
}

/* Attaches a finished node to the top frame; handles keys of maps. */
static int attach(frame *st, int depth, sq_node *n, const char *file, sq_error *err)
{
    frame *top = &st[depth - 1];
    if (top->node->kind == SQ_NODE_SEQ) {
        if (sq_node_add(top->node, NULL, 0, 0, n) != SQ_OK)
            return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
        return SQ_OK;
    }
    if (!top->key) { /* n is a key */
        if (n->kind != SQ_NODE_SCALAR) {
            int l = n->line, c = n->col;
            sq_node_free(n);
            return parse_err(err, file, l, c, "%s", "a mapping key must be a plain scalar");
        }
        {
            int hrc;
            long at = find_key(top, n->text, &hrc);
            if (hrc != SQ_OK) {
                sq_node_free(n);
                return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
            }
            if (at >= 0) {
                char first[64], path[512];
                size_t i = (size_t)at;
                int l = n->line, c = n->col, d;
                size_t k = 0;
                path[0] = '\0';
                for (d = 0; d + 1 < depth && k + 1 < sizeof path; d++) { /* ancestors' keys */
                    if (st[d].node->kind == SQ_NODE_SEQ)
                        k += (size_t)snprintf(path + k, sizeof path - k, "[%zu]", st[d].node->n);
                    else if (st[d].key)
                        k += (size_t)snprintf(path + k, sizeof path - k, "%s%s", k ? "." : "",
                                              st[d].key);
                }
                if (k + 1 < sizeof path)
                    snprintf(path + k, sizeof path - k, "%s%s", k ? "." : "", n->text);
                snprintf(first, sizeof first, "%d:%d", top->node->key_line[i],
                         top->node->key_col[i]);
                sq_error_set(err, SQ_ERR_INPUT, file, l, c, path, NULL, NULL,
                             "duplicate key (first given at %s)", first);
                sq_node_free(n);
                return SQ_ERR_INPUT;
            }
        }
        top->key = sq_strdup(n->text);
        top->kline = n->line;
        top->kcol = n->col;
        sq_node_free(n);
        if (!top->key) return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
        return SQ_OK;
    }
    if (sq_node_add(top->node, top->key, top->kline, top->kcol, n) != SQ_OK) {
        top->key = NULL;
        return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
    }
    top->key = NULL;
    hash_newest(top);
    return SQ_OK;
}

/* Parses the whole input of parser into a tree rooted at *root. */
static int build(yaml_parser_t *p, const char *file, sq_node **root, sq_error *err)
{
    frame st[MAX_DEPTH];
    int depth = 0, ndocs = 0, rc = SQ_OK, done = 0;
    sq_node *result = NULL;
    memset(st, 0, sizeof st);
    while (!done) {
        yaml_event_t ev;
        int line, col;
        if (!yaml_parser_parse(p, &ev)) {
            char ctx[64] = "";
            if (p->context)
                snprintf(ctx, sizeof ctx, " (started at %d:%d)", (int)p->context_mark.line + 1,
                         (int)p->context_mark.column + 1);
            rc = sq_error_set(err, SQ_ERR_INPUT, file, (int)p->problem_mark.line + 1,
                              (int)p->problem_mark.column + 1, NULL, NULL, NULL,
                              "YAML syntax error: %s%s%s%s", p->problem ? p->problem : "unknown",
                              p->context ? " " : "", p->context ? p->context : "", ctx);
            break;
        }
        line = (int)ev.start_mark.line + 1;
        col = (int)ev.start_mark.column + 1;
        switch (ev.type) {
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        case YAML_DOCUMENT_START_EVENT:
            if (++ndocs > 1)
                rc = parse_err(err, file, line, col, "%s",
                               "more than one YAML document (only one is read)");
            break;
        case YAML_ALIAS_EVENT:
            rc = parse_err(err, file, line, col, "%s",
                           "YAML aliases (*name) are not supported; write the value out");
            break;
        case YAML_SCALAR_EVENT: {
            /* one allocation: the node and its text after it (a million-item list is a
             * million scalars; the allocator was most of its time) */
            sq_node *n = sq_malloc(sizeof *n + ev.data.scalar.length + 1);
            if (!n) {
                rc = sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
                break;
            }
            memset(n, 0, sizeof *n);
            n->kind = SQ_NODE_SCALAR;
            n->file = file;
            n->line = line;
            n->col = col;
            n->text = (char *)(n + 1);
            memcpy(n->text, ev.data.scalar.value, ev.data.scalar.length);
            n->text[ev.data.scalar.length] = '\0';
            if (strlen(n->text) != ev.data.scalar.length) {
                sq_node_free(n);
                rc = parse_err(err, file, line, col, "%s", "NUL character inside a scalar");
                break;
            }
            n->plain = ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
            if (depth == 0) {
                if (result) sq_node_free(result);
                result = n; /* a document that is only a scalar: rejected below */
            } else {
                rc = attach(st, depth, n, file, err);
            }
            break;
        }
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT: {
            sq_node *n;
            if (depth >= MAX_DEPTH) {
                rc = parse_err(err, file, line, col, "%s", "nesting deeper than 64 levels");
                break;
            }
            n = node_new(ev.type == YAML_MAPPING_START_EVENT ? SQ_NODE_MAP : SQ_NODE_SEQ, file,
                         line, col);
            if (!n) {
                rc = sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
                break;
            }
            st[depth].node = n;
            st[depth].key = NULL;
            depth++;
            break;
        }
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT: {
            sq_node *n = st[--depth].node;
            st[depth].node = NULL;
            sq_free(st[depth].ht);
            st[depth].ht = NULL;
            st[depth].hcap = 0;
            if (depth == 0) {
                if (result) sq_node_free(result);
                result = n;
            } else {
                rc = attach(st, depth, n, file, err);
            }
            break;
        }
        default:
            break;
        }
        yaml_event_delete(&ev);
        if (rc != SQ_OK) break;
    }
    while (depth > 0) {
        depth--;
        sq_free(st[depth].key);
        sq_free(st[depth].ht);
        sq_node_free(st[depth].node);
    }
    if (rc != SQ_OK) {
        sq_node_free(result);
        return rc;
    }
    if (!result) {
        result = node_new(SQ_NODE_MAP, file, 1, 1);
        if (!result) return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
    }
    *root = result;
    return SQ_OK;
}

static int load(yaml_parser_t *p, const char *name, sq_doc **out, sq_error *err)
{
    sq_doc *d = sq_calloc(1, sizeof *d);
    const char *file;
    int rc;
    if (!d) return sq_error_set(err, SQ_ERR_NOMEM, name, 0, 0, NULL, NULL, NULL, NULL);
    file = sq_doc_add_file(d, name);
    if (!file) {
        sq_doc_free(&d);
        return sq_error_set(err, SQ_ERR_NOMEM, name, 0, 0, NULL, NULL, NULL, NULL);
    }
    rc = build(p, file, &d->root, err);
    if (rc == SQ_OK && d->root->kind != SQ_NODE_MAP)
        rc = sq_error_set(err, SQ_ERR_INPUT, file, d->root->line, d->root->col, NULL, NULL,
                          "a mapping of keys", "the document is %s",
                          sq_node_kind_name(d->root));
    if (rc != SQ_OK) {
        sq_doc_free(&d);
        return rc;
    }
    *out = d;
    return SQ_OK;
}

int sq_doc_load_file(const char *path, sq_doc **doc, sq_error *err)
{
    yaml_parser_t p;
    FILE *f;
    const char *why = NULL;
    int rc;
    if (!path || !doc) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                                           "sq_doc_load_file: NULL argument");
    *doc = NULL;
    f = sq_input_open(path, "rb", &why);
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "cannot open: %s", why);
    if (!yaml_parser_initialize(&p)) {
        fclose(f);
        return sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL, NULL);
    }
    yaml_parser_set_input_file(&p, f);
    rc = load(&p, path, doc, err);
    yaml_parser_delete(&p);
    fclose(f);
    return rc;
}

int sq_doc_load_string(const char *text, const char *name, sq_doc **doc, sq_error *err)
{
    yaml_parser_t p;
    int rc;
    if (!text || !doc) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                                           "sq_doc_load_string: NULL argument");
    *doc = NULL;
    if (!yaml_parser_initialize(&p))
        return sq_error_set(err, SQ_ERR_NOMEM, name, 0, 0, NULL, NULL, NULL, NULL);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, strlen(text));
    rc = load(&p, name ? name : "<string>", doc, err);
    yaml_parser_delete(&p);
    return rc;
}

/* Parses VALUE text of an override into a node (any kind) with marks in file. */
int sq_yaml_parse_value(sq_doc *d, const char *text, const char *file, sq_node **out,
                        sq_error *err)
{
    yaml_parser_t p;
    sq_node *root = NULL;
    int rc;
    *out = NULL;
    if (!yaml_parser_initialize(&p))
        return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, strlen(text));
    rc = build(&p, file, &root, err);
    yaml_parser_delete(&p);
    (void)d;
    if (rc != SQ_OK) return rc;
    *out = root;
    return SQ_OK;
}
