/* test_core.c: status list, error formatting, YAML tree, schema filling, --set overrides, JSON,
 * atomic files and allocation-failure paths of the core. */
#include <criterion/criterion.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/sq.h"
#include "helpers.h"

typedef struct rec {
    double a;
    int n;
    double v[3];
    int nv;
    int flag;
    int kind;
    char *name;
    struct item { double x; char *tag; } *items;
    int nitems;
} rec;

static const char *const kinds[] = {"alpha", "beta", NULL};
static const sq_key item_keys[] = {
    {"x_m", SQ_T_NUM, "m", 0, 10, SQ_REQ, offsetof(struct item, x), 0, 0, 0, NULL, NULL, NULL, "x"},
    {"tag", SQ_T_STR, "", 0, 0, 0, offsetof(struct item, tag), 0, 0, 0, "none", NULL, NULL, "t"},
};
static const sq_schema item_schema = {"item", item_keys, 2, sizeof(struct item), NULL};
static const sq_key keys[] = {
    {"sec.a_N", SQ_T_NUM, "N", 0, HUGE_VAL, SQ_REQ | SQ_LO_OPEN, offsetof(rec, a), 0, 0, 0, NULL,
     NULL, NULL, "a force"},
    {"sec.count", SQ_T_INT, "-", 1, 10, 0, offsetof(rec, n), 0, 0, 0, "3", NULL, NULL, "n"},
    {"vec_m", SQ_T_VEC, "m", -1, 1, 0, offsetof(rec, v), offsetof(rec, nv), 2, 3, "[0, 0]", NULL,
     NULL, "v"},
    {"flag", SQ_T_BOOL, "", 0, 0, 0, offsetof(rec, flag), 0, 0, 0, "false", NULL, NULL, "f"},
    {"kind", SQ_T_ENUM, "", 0, 0, 0, offsetof(rec, kind), 0, 0, 0, "alpha", kinds, NULL, "k"},
    {"name", SQ_T_STR, "", 0, 0, 0, offsetof(rec, name), 0, 0, 0, NULL, NULL, NULL, "name"},
    {"items", SQ_T_LIST, "", 0, 0, 0, offsetof(rec, items), offsetof(rec, nitems), 0, 8, NULL,
     NULL, &item_schema, "items"},
};
static const sq_schema schema = {"test", keys, sizeof keys / sizeof keys[0], sizeof(rec), NULL};

/* Loads text, applies sets, fills r; returns the status and leaves the message in msg. */
static int fill(const char *text, const char *const *sets, int nsets, rec *r, char *msg)
{
    sq_doc *d = NULL;
    sq_error e;
    int rc, i;
    sq_error_clear(&e);
    memset(r, 0, sizeof *r);
    rc = sq_doc_load_string(text, "t.yaml", &d, &e);
    for (i = 0; rc == SQ_OK && i < nsets; i++) rc = sq_doc_override(d, &schema, sets[i], &e);
    if (rc == SQ_OK) rc = sq_schema_fill(&schema, sq_doc_root(d), "", r, &e);
    sq_error_format(&e, msg, 1024);
    sq_doc_free(&d);
    return rc;
}

Test(core, status_codes_map_to_exit_codes)
{
    cr_expect_eq(sq_status_exit_code(SQ_OK), 0);
    cr_expect_eq(sq_status_exit_code(SQ_ERR_INPUT), 1);
    cr_expect_eq(sq_status_exit_code(SQ_ERR_NUMERIC), 2);
    cr_expect_eq(sq_status_exit_code(SQ_ERR_IO), 3);
    cr_expect_str_eq(sq_status_message(SQ_ERR_NOMEM), "out of memory");
}

Test(core, error_format_names_file_line_col_value_and_expectation)
{
    sq_error e;
    char buf[512];
    sq_error_clear(&e);
    cr_expect_eq(sq_error_set(&e, SQ_ERR_INPUT, "c.yaml", 14, 7, "shoe.x", "-3", "> 0", NULL),
                 SQ_ERR_INPUT);
    sq_error_set(&e, SQ_ERR_IO, "other", 1, 1, NULL, NULL, NULL, "second error is ignored");
    cr_expect_str_eq(sq_error_format(&e, buf, sizeof buf), "c.yaml:14:7: shoe.x = -3, expected > 0");
}

Test(core, schema_fills_values_defaults_lists)
{
    rec r;
    char msg[1024];
    cr_assert_eq(fill("sec: {a_N: 2.5}\nname: hello\nitems:\n  - {x_m: 1}\n  - {x_m: 2, tag: b}\n",
                      NULL, 0, &r, msg), SQ_OK, "%s", msg);
    cr_expect_eq(r.a, 2.5);
    cr_expect_eq(r.n, 3);
    cr_expect_eq(r.nv, 2);
    cr_expect_str_eq(r.name, "hello");
    cr_assert_eq(r.nitems, 2);
    cr_expect_eq(r.items[1].x, 2);
    cr_expect_str_eq(r.items[0].tag, "none");
    cr_expect_str_eq(r.items[1].tag, "b");
    sq_schema_free(&schema, &r);
    cr_expect_null(r.items);
}

struct bad { const char *text, *set, *msg; };

static const struct bad bad_cases[] = {
    {"sec: {a_N: 1}\nsec: {a_N: 2}\n", NULL, "t.yaml:2:1: sec: duplicate key (first given at 1:1)"},
    {"sec: {a_N: 1, b: 2}\n", NULL, "t.yaml:1:15: sec.b: unknown key (known under sec: a_N, count)"},
    {"sec: {a_N: -1}\n", NULL, "t.yaml:1:12: sec.a_N = -1, expected > 0"},
    {"sec: {a_N: .inf}\n", NULL, "t.yaml:1:12: sec.a_N = .inf, expected a number > 0"},
    {"sec: {a_N: nan}\n", NULL, "t.yaml:1:12: sec.a_N = nan, expected a number > 0"},
    {"sec: {a_N: \"3\"}\n", NULL, "t.yaml:1:12: sec.a_N = \"3\", expected a number > 0"},
    {"sec: {count: 2}\n", NULL, "t.yaml:1:6: sec.a_N: missing required key (a force)"},
    {"sec: {a_N: 1, count: 2.5}\n", NULL, "t.yaml:1:22: sec.count = 2.5, expected an integer"},
    {"sec: {a_N: 1}\nvec_m: [0, 5]\n", NULL, "t.yaml:2:12: vec_m[1] = 5, expected in [-1, 1]"},
    {"sec: {a_N: 1}\nvec_m: [0]\n", NULL, "t.yaml:2:8: vec_m = 1 values, expected a list of 2 to 3 numbers"},
    {"sec: {a_N: 1}\nkind: gamma\n", NULL, "t.yaml:2:7: kind = gamma, expected one of alpha or beta"},
    {"sec: {a_N: 1}\nflag: yes\n", NULL, "t.yaml:2:7: flag = yes, expected true or false"},
    {"sec: 3\n", NULL, "t.yaml:1:6: sec = 3, expected a mapping of keys"},
    {"sec: {a_N: [1\n", NULL, "t.yaml:2:1: YAML syntax error"},
    {"items:\n  - {x_m: 1, x_m: 2}\n", NULL, "t.yaml:2:14: items[0].x_m: duplicate key (first given at 2:6)"},
    {"- 1\n- 2\n", NULL, "t.yaml:1:1: expected a mapping of keys: the document is a list"},
    {"sec: {a_N: 1}\nitems: [{x_m: 11}]\n", NULL, "t.yaml:2:15: items[0].x_m = 11, expected in [0, 10]"},
    {"a: &x 1\nb: *x\n", NULL, "t.yaml:2:4: YAML aliases"},
    {"sec: {a_N: 1}\n", "sec.b=1", "--set: sec.b: unknown key path (no key sec.b in the test schema)"},
    {"sec: {a_N: 1}\n", "sec.a_N=-2", "--set sec.a_N: sec.a_N = -2, expected > 0"},
    {"sec: {a_N: 1}\n", "sec.a_N", "--set: sec.a_N, expected key.path=VALUE"},
    {"sec: {a_N: 1}\n", "sec.a_N=", "--set sec.a_N: (empty), expected a YAML value"},
    {"sec: {a_N: 1}\nitems: [{x_m: 1}]\n", "items.3.x_m=2", "--set items.3.x_m: 3: list index out of range"},
    {"sec: {a_N: 1}\n", "sec.a_N.z=2", "--set: sec.a_N.z: unknown key path: sec.a_N is a value, it has no sub-keys"},
    /* an entry of a list of numbers (issue 17: refused although the README documents it) */
    {"sec: {a_N: 1}\nvec_m: [0, 0.5]\n", "vec_m.1=5", "--set vec_m.1: vec_m[1] = 5, expected in [-1, 1]"},
    {"sec: {a_N: 1}\nvec_m: [0, 0.5]\n", "vec_m.2=0.1", "--set vec_m.2: 2: list index out of range (the list at t.yaml:2 has 2 entries)"},
    {"sec: {a_N: 1}\nvec_m: [0, 0.5]\n", "vec_m.x=0.1", "--set: vec_m.x, expected a list index after the list key"},
    {"sec: {a_N: 1}\n", "vec_m.0=0.1", "--set vec_m.0: vec_m: the config has no list vec_m to index (set the whole list: vec_m=[...])"},
    {"sec: {a_N: 1}\n", "vec_m.0.1=0.1", "--set: vec_m.0.1: unknown key path: vec_m is a value"},
};

Test(core, bad_input_messages_are_exact)
{
    size_t i;
    for (i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        rec r;
        char msg[1024];
        const char *sets[1] = {bad_cases[i].set};
        int rc = fill(bad_cases[i].text, sets, bad_cases[i].set ? 1 : 0, &r, msg);
        cr_expect_eq(rc, SQ_ERR_INPUT, "case %zu: rc %d (%s)", i, rc, msg);
        cr_expect(strncmp(msg, bad_cases[i].msg, strlen(bad_cases[i].msg)) == 0,
                  "case %zu:\n  got      %s\n  expected %s", i, msg, bad_cases[i].msg);
        sq_schema_free(&schema, &r);
    }
}

Test(core, override_sets_lists_new_keys_and_list_entries)
{
    rec r;
    char msg[1024];
    const char *sets[] = {"vec_m=[0.1, 0.2, 0.3]", "sec.count=7", "items.0.x_m=4",
                          "name=via --set", "flag=true", "vec_m.1=-0.25"};
    cr_assert_eq(fill("sec: {a_N: 1}\nitems: [{x_m: 1}]\n", sets, 6, &r, msg), SQ_OK, "%s", msg);
    cr_expect_eq(r.nv, 3);
    cr_expect_eq(r.v[1], -0.25);
    cr_expect_eq(r.v[2], 0.3);
    cr_expect_eq(r.n, 7);
    cr_expect_eq(r.items[0].x, 4);
    cr_expect_str_eq(r.name, "via --set");
    cr_expect_eq(r.flag, 1);
    sq_schema_free(&schema, &r);
}

Test(core, json_writer_escapes_and_nests)
{
    sq_json j;
    rec r;
    char msg[1024];
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_str(&j, "s", "a\"b\\c\n");
    sq_json_num(&j, "nan", NAN);
    sq_json_array_begin(&j, "empty");
    sq_json_array_end(&j);
    cr_assert_eq(fill("sec: {a_N: 1}\n", NULL, 0, &r, msg), SQ_OK);
    sq_json_config(&j, "config", &schema, &r);
    sq_json_object_end(&j);
    cr_assert_not_null(sq_json_text(&j));
    cr_expect(strstr(sq_json_text(&j), "\"s\": \"a\\\"b\\\\c\\n\"") != NULL);
    cr_expect(strstr(sq_json_text(&j), "\"nan\": null") != NULL);
    cr_expect(strstr(sq_json_text(&j), "\"empty\": []") != NULL);
    cr_expect(strstr(sq_json_text(&j), "\"sec\": {\n      \"a_N\": 1,\n      \"count\": 3\n    }") != NULL,
              "%s", sq_json_text(&j));
    cr_expect(strstr(sq_json_text(&j), "\"sec.a_N\": \"N\"") != NULL);
    sq_json_free(&j);
    sq_schema_free(&schema, &r);
}

Test(core, atomic_write_leaves_no_temporary_and_reports_bad_directory)
{
    char dbuf[1024];
    const char *dir = th_tmpdir("atomic", dbuf);
    char path[1200], *back;
    sq_error e;
    snprintf(path, sizeof path, "%s/out.txt", dir);
    cr_assert_eq(sq_file_write_atomic(path, "hello\n", 6, NULL), SQ_OK);
    back = th_read(path);
    cr_expect_str_eq(back, "hello\n");
    free(back);
    sq_error_clear(&e);
    snprintf(path, sizeof path, "%s/missing/out.txt", dir);
    cr_expect_eq(sq_file_write_atomic(path, "x", 1, &e), SQ_ERR_IO);
    cr_expect(strstr(e.what, "cannot create") != NULL);
}

/* Every allocation of loading, overriding and filling can fail: each failure gives
 * SQ_ERR_NOMEM (or the error record's status) and no leak (LeakSanitizer checks). */
Test(core, every_allocation_failure_is_reported)
{
    const char *text = "sec: {a_N: 1}\nname: n\nitems: [{x_m: 1, tag: q}, {x_m: 2}]\n";
    const char *sets[] = {"vec_m=[0.5, 0.5]", "items.1.tag=z"};
    long k;
    int ok_seen = 0;
    for (k = 0; k < 400 && !ok_seen; k++) {
        rec r;
        char msg[1024];
        int rc;
        sq_alloc_fail_after(k);
        rc = fill(text, sets, 2, &r, msg);
        sq_alloc_fail_after(-1);
        if (rc == SQ_OK) ok_seen = 1;
        else cr_expect_eq(rc, SQ_ERR_NOMEM, "failure at allocation %ld gave %d (%s)", k, rc, msg);
        sq_schema_free(&schema, &r);
    }
    cr_expect(ok_seen, "never succeeded within 400 allocations");
}

/* A map of many keys: each found once (its hash table rebuilt as the map grows past 16, 64, ...
 * keys), a duplicate among thousands named with the first one's place; a list of thousands kept
 * in order (room grows by doubling). Issue 17: 80k keys took 18 s in the linear scan. */
Test(core, large_maps_and_lists_load_and_find_a_late_duplicate)
{
    size_t n = 5000, i, k = 0, cap = n * 24 + 64;
    char *t = malloc(cap), msg[512];
    sq_doc *d = NULL;
    sq_error e;
    const sq_node *root, *lst;
    cr_assert_not_null(t);
    for (i = 0; i < n; i++) k += (size_t)snprintf(t + k, cap - k, "key_%zu: %zu\n", i, i);
    k += (size_t)snprintf(t + k, cap - k, "list: [");
    for (i = 0; i < n; i++) k += (size_t)snprintf(t + k, cap - k, "%s%zu", i ? ", " : "", i);
    snprintf(t + k, cap - k, "]\n");
    sq_error_clear(&e);
    cr_assert_eq(sq_doc_load_string(t, "big.yaml", &d, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    root = sq_doc_root(d);
    cr_expect_eq(root->n, n + 1);
    cr_expect_str_eq(sq_node_get(root, "key_4321")->text, "4321");
    lst = sq_node_get(root, "list");
    cr_assert_not_null(lst);
    cr_expect_eq(lst->n, n);
    cr_expect_str_eq(lst->kids[n - 1]->text, "4999");
    sq_doc_free(&d);
    k = 0;
    for (i = 0; i < n; i++) k += (size_t)snprintf(t + k, cap - k, "key_%zu: %zu\n", i, i);
    snprintf(t + k, cap - k, "key_1234: again\n");
    sq_error_clear(&e);
    cr_expect_eq(sq_doc_load_string(t, "big.yaml", &d, &e), SQ_ERR_INPUT);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "big.yaml:5001:1: key_1234: duplicate key (first given at 1235:1)") != NULL, "%s", msg);
    sq_doc_free(&d);
    free(t);
}

/* sq_realloc moves a block that grows past 2 MiB to a new block (advised for huge pages) before
 * copying (core/alloc.c): the contents survive every step from 1 KiB to 24 MiB and back, whichever
 * path a step takes (glibc's realloc below 2 MiB, the copy above, the same block when it fits). */
Test(core, a_growing_block_keeps_its_contents_across_the_huge_page_copy)
{
    size_t n = 128, k, sizes[] = {128, 300000, 400000, 3000000, 3000001, 1000000, 250};
    double *p = sq_malloc(n * sizeof *p);
    int s;
    cr_assert_not_null(p);
    for (k = 0; k < n; k++) p[k] = (double)k + 0.5;
    for (s = 1; s < (int)(sizeof sizes / sizeof *sizes); s++) {
        size_t m = sizes[s], keep = m < n ? m : n;
        double *q = sq_realloc(p, m * sizeof *q);
        cr_assert_not_null(q);
        for (k = 0; k < keep; k++)
            if (q[k] != (double)k + 0.5) cr_assert_fail("step %d (%zu -> %zu doubles): entry %zu is %g", s, n, m, k, q[k]);
        for (k = keep; k < m; k++) q[k] = (double)k + 0.5;
        p = q;
        n = m;
    }
    sq_free(p);
    p = sq_calloc((size_t)3 << 20, sizeof *p); /* 24 MiB, zeroed */
    cr_assert_not_null(p);
    for (k = 0; k < ((size_t)3 << 20); k += 4099) cr_assert_eq(p[k], 0.0);
    sq_free(p);
}
