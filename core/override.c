/* override.c: --set key.path=VALUE, with VALUE parsed as YAML and the path checked against the
 * schema before the tree is changed. */
#include "sq.h"
#include "sq_impl.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_PARTS 16

static int is_index(const char *s)
{
    if (!*s) return 0;
    for (; *s; s++)
        if (!isdigit((unsigned char)*s)) return 0;
    return 1;
}

/* Checks the path parts against the schema (list indices descend into a LIST's sub-schema). */
static int check_path(const sq_schema *s, char **parts, int np, const char *path, const char *file,
                      sq_error *err)
{
    char rel[1100] = "";
    int i;
    for (i = 0; i < np; i++) {
        char cand[2200];
        const sq_key *k;
        snprintf(cand, sizeof cand, "%s%s%s", rel, rel[0] ? "." : "", parts[i]);
        k = sq_schema_find(s, cand);
        if (k) {
            if (k->type == SQ_T_LIST && i + 1 < np) {
                if (!is_index(parts[i + 1]))
                    return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, path, NULL,
                                        "a list index after the list key",
                                        "%s is a list; give an entry number", cand);
                s = k->sub;
                rel[0] = '\0';
                i++;
                continue;
            }
            if (k->type == SQ_T_VEC && i + 2 == np) { /* one element of a list of numbers */
                if (!is_index(parts[i + 1]))
                    return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, path, NULL,
                                        "a list index after the list key",
                                        "%s is a list of numbers; give an entry number", cand);
                return SQ_OK;
            }
            if (i + 1 < np)
                return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, path, NULL, NULL,
                                    "unknown key path: %s is a value, it has no sub-keys", cand);
            return SQ_OK;
        }
        {
            size_t j, n = strlen(cand);
            int section = 0;
            for (j = 0; j < s->n; j++)
                if (strncmp(s->keys[j].path, cand, n) == 0 && s->keys[j].path[n] == '.')
                    section = 1;
            if (!section)
                return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, path, NULL, NULL,
                                    "unknown key path (no key %s in the %s schema)", cand,
                                    s->name);
        }
        if (strlen(cand) >= sizeof rel)
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, path, NULL, NULL, "path too long");
        memcpy(rel, cand, strlen(cand) + 1);
    }
    return SQ_OK; /* a whole section */
}

static void unmark(sq_node *n)
{
    size_t i;
    n->line = 0;
    n->col = 0;
    for (i = 0; i < n->n; i++) {
        if (n->key_line) n->key_line[i] = 0;
        if (n->key_col) n->key_col[i] = 0;
        unmark(n->kids[i]);
    }
}

int sq_doc_override(sq_doc *doc, const sq_schema *s, const char *assignment, sq_error *err)
{
    char buf[1024], fname[1100];
    char *parts[MAX_PARTS], *eq, *p;
    int np = 0, rc, i;
    const char *file;
    sq_node *val = NULL, *cur;
    if (!doc || !s || !assignment)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "sq_doc_override: NULL argument");
    if (strlen(assignment) >= sizeof buf)
        return sq_error_set(err, SQ_ERR_INPUT, "--set", 0, 0, NULL, NULL, NULL,
                            "override longer than %zu characters", sizeof buf - 1);
    strcpy(buf, assignment);
    eq = strchr(buf, '=');
    if (!eq || eq == buf)
        return sq_error_set(err, SQ_ERR_INPUT, "--set", 0, 0, assignment, NULL, "key.path=VALUE",
                            NULL);
    *eq = '\0';
    snprintf(fname, sizeof fname, "--set %s", buf);
    file = sq_doc_add_file(doc, fname);
    if (!file) return sq_error_set(err, SQ_ERR_NOMEM, "--set", 0, 0, NULL, NULL, NULL, NULL);
    for (p = buf; np < MAX_PARTS;) {
        char *dot = strchr(p, '.');
        if (dot) *dot = '\0';
        if (!*p)
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, NULL, NULL, NULL,
                                "empty component in the key path");
        parts[np++] = p;
        if (!dot) break;
        p = dot + 1;
    }
    if (np == MAX_PARTS)
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, NULL, NULL, NULL, "key path too deep");
    {
        char path[1024];
        size_t k = 0;
        for (i = 0; i < np; i++)
            k += (size_t)snprintf(path + k, sizeof path - k, "%s%s", i ? "." : "", parts[i]);
        if ((rc = check_path(s, parts, np, path, "--set", err)) != SQ_OK) return rc;
    }
    if (!eq[1])
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, NULL, "(empty)", "a YAML value", NULL);
    if ((rc = sq_yaml_parse_value(doc, eq + 1, file, &val, err)) != SQ_OK) {
        if (err) err->line = err->col = 0; /* marks inside VALUE would read as file lines */
        return rc;
    }
    unmark(val);
    /* Walk the tree, creating maps where the path does not exist yet. */
    cur = sq_doc_root(doc);
    for (i = 0; i < np; i++) {
        int last = i == np - 1;
        if (cur->kind == SQ_NODE_SEQ) {
            long idx = strtol(parts[i], NULL, 10);
            if (idx < 0 || (size_t)idx >= cur->n) {
                sq_node_free(val);
                return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, parts[i], NULL, NULL,
                                    "list index out of range (the list at %s:%d has %zu entries)",
                                    cur->file, cur->line, cur->n);
            }
            if (last) {
                sq_node_free(cur->kids[idx]);
                cur->kids[idx] = val;
                return SQ_OK;
            }
            cur = cur->kids[idx];
            continue;
        }
        if (cur->kind != SQ_NODE_MAP) {
            sq_node_free(val);
            return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, parts[i - 1], NULL,
                                "a mapping of keys", "it is %s at %s:%d",
                                sq_node_kind_name(cur), cur->file, cur->line);
        }
        {
            size_t j;
            for (j = 0; j < cur->n; j++)
                if (strcmp(cur->keys[j], parts[i]) == 0) break;
            if (j < cur->n) {
                if (last) {
                    sq_node_free(cur->kids[j]);
                    cur->kids[j] = val;
                    return SQ_OK;
                }
                cur = cur->kids[j];
                continue;
            }
            if (!last && is_index(parts[i + 1])) { /* an entry of a list the document lacks */
                sq_node_free(val);
                return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, parts[i], NULL, NULL,
                                    "the config has no list %s to index (set the whole list: %s=[...])",
                                    parts[i], parts[i]);
            }
            {
                char *key = sq_strdup(parts[i]);
                sq_node *kid = val;
                if (!last) {
                    kid = sq_calloc(1, sizeof *kid);
                    if (kid) { kid->kind = SQ_NODE_MAP; kid->file = file; }
                }
                if (!key || !kid) {
                    sq_free(key);
                    if (kid != val) sq_free(kid);
                    sq_node_free(val);
                    return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
                }
                if (sq_node_add(cur, key, 0, 0, kid) != SQ_OK) {
                    if (kid != val) sq_node_free(val);
                    return sq_error_set(err, SQ_ERR_NOMEM, file, 0, 0, NULL, NULL, NULL, NULL);
                }
                if (last) return SQ_OK;
                cur = kid;
            }
        }
    }
    sq_node_free(val);
    return SQ_OK;
}
