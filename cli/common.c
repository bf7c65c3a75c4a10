/* common.c: option parsing, error and progress printing shared by the subcommands. */
#include "cli.h"
#include "../pipeline/pl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cli_command_help(const cli_command *c)
{
    printf("usage: squeal %s %s\n\n%s\n\n%s\n", c->name, c->usage, c->summary, c->help);
}

static int usage_error(const cli_command *c, const char *what, const char *arg)
{
    fprintf(stderr, "squeal %s: %s%s%s\nusage: squeal %s %s\n", c->name, what, arg ? " " : "",
            arg ? arg : "", c->name, c->usage);
    return 1;
}

/* The positional arguments a command takes: the words of its usage before the first option. */
static int usage_npos(const char *u)
{
    int n = 0;
    while (*u) {
        while (*u == ' ') u++;
        if (!*u || *u == '[' || *u == '-') break;
        n++;
        while (*u && *u != ' ') u++;
    }
    return n;
}

int cli_parse(const cli_command *c, int argc, char **argv, cli_opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            o->help = 1;
        } else if (!strcmp(a, "--json")) {
            o->json = 1;
        } else if (!strcmp(a, "--resume")) {
            o->resume = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (!strcmp(a, "--worker")) {
            o->worker = 1;
        } else if (!strcmp(a, "--jobs") || !strncmp(a, "--jobs=", 7)) {
            const char *v = a[6] == '=' ? a + 7 : (i + 1 < argc ? argv[++i] : NULL);
            char *end;
            long n = v ? strtol(v, &end, 10) : 0;
            if (!v || *end || n < 1 || n > 64) return usage_error(c, "--jobs needs a count 1..64", v);
            o->jobs = (int)n;
        } else if (!strcmp(a, "--vary") || !strncmp(a, "--vary=", 7) || !strcmp(a, "--sample") ||
                   !strncmp(a, "--sample=", 9) || !strcmp(a, "--seed") || !strncmp(a, "--seed=", 7)) {
            int k = a[2] == 'v' ? 6 : a[3] == 'a' ? 8 : 6; /* the option's length */
            const char *v = a[k] == '=' ? a + k + 1 : (i + 1 < argc ? argv[++i] : NULL);
            char *end;
            if (strcmp(c->name, "study")) return usage_error(c, "only squeal study takes", a);
            if (a[2] == 'v') {
                if (!v || !*v) return usage_error(c, "--vary needs KEY=V1,V2,... or KEY=LO..HI", NULL);
                if (o->nvary == CLI_MAX_VARY) return usage_error(c, "too many --vary options", NULL);
                o->vary[o->nvary++] = v;
            } else if (a[3] == 'a') {
                long n = v ? strtol(v, &end, 10) : 0;
                if (!v || *end || n < 1 || n > 10000) return usage_error(c, "--sample needs a count 1..10000", v);
                o->sample = (int)n;
            } else {
                unsigned long n = v ? strtoul(v, &end, 10) : 0;
                if (!v || !*v || *end || *v == '-') return usage_error(c, "--seed needs a whole number", v);
                o->seed = n;
                o->seed_given = 1;
            }
        } else if (!strcmp(a, "--set") || !strncmp(a, "--set=", 6)) {
            const char *v = a[5] == '=' ? a + 6 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v) return usage_error(c, "--set needs key.path=VALUE", NULL);
            if (o->nsets == CLI_MAX_SETS) return usage_error(c, "too many --set options", NULL);
            o->sets[o->nsets++] = v;
        } else if (!strcmp(a, "--out") || !strncmp(a, "--out=", 6)) {
            const char *v = a[5] == '=' ? a + 6 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v || !*v) return usage_error(c, "--out needs a directory", NULL);
            o->out = v;
        } else if (!strcmp(a, "--case") || !strncmp(a, "--case=", 7)) {
            const char *v = a[6] == '=' ? a + 7 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v || !*v) return usage_error(c, "--case needs a load-case name", NULL);
            if (o->ncases == CLI_MAX_CASES) return usage_error(c, "too many --case options", NULL);
            if (o->ncases == 1 && strcmp(c->name, "run") && strcmp(c->name, "study"))
                return usage_error(c, "takes one --case (squeal run takes several)", v);
            o->cases[o->ncases++] = v;
            o->case_name = o->cases[0];
        } else if (a[0] == '-' && a[1] != '\0') {
            return usage_error(c, "unknown option", a);
        } else {
            if (o->npos == CLI_MAX_POS) return usage_error(c, "too many arguments", NULL);
            o->pos[o->npos++] = a;
        }
    }
    if (!o->help && o->npos == 0) return usage_error(c, "missing CONFIG", NULL);
    if (!o->help && o->npos > usage_npos(c->usage))
        return usage_error(c, "unexpected argument", o->pos[usage_npos(c->usage)]);
    return 0;
}

int cli_fail(const sq_error *err, int status)
{
    char msg[1400];
    if (err && err->status) sq_error_format(err, msg, sizeof msg);
    else snprintf(msg, sizeof msg, "%s", sq_status_message(status));
    fprintf(stderr, "squeal: error: %s\n", msg);
    return sq_status_exit_code(status);
}

void cli_progress(void *ctx, const char *stage, double fraction)
{
    const cli_opts *o = ctx;
    if (o && o->quiet) return;
    if (fraction >= 1.0) fprintf(stderr, "squeal: %s: done\n", stage);
    else if (fraction <= 0.0) fprintf(stderr, "squeal: %s ...\n", stage);
    else fprintf(stderr, "squeal: %s: %3.0f%%\n", stage, 100.0 * fraction);
}

void cli_warnings(const sq_warnings *w, const char *prefix)
{
    int i;
    for (i = 0; w && i < w->n; i++)
        fprintf(stderr, "squeal: warning: %s%s%s%s\n", prefix ? prefix : "", w->w[i].where,
                w->w[i].where[0] ? ": " : "", w->w[i].what);
    if (w && w->dropped) fprintf(stderr, "squeal: warning: %s%d more warnings\n", prefix ? prefix : "", w->dropped);
}

void cli_viewer_assets(const char *dir, const char *three_dir)
{
    sq_error err;
    char msg[1400];
    sq_error_clear(&err);
    if (pl_viewer_assets(dir, three_dir, &err) != SQ_OK)
        fprintf(stderr, "squeal: warning: the 3-D viewer (%s/viewer/): %s\n", dir, sq_error_format(&err, msg, sizeof msg));
}

const char *cli_shown(const cli_opts *o, const char *path, char *buf, size_t n)
{
    size_t k = o->out ? strlen(o->out) : 0;
    int w;
    if (!o->out_shown || strncmp(path, o->out, k) || (path[k] != '/' && path[k] != '\0')) return path;
    w = snprintf(buf, n, "%s%s", o->out_shown, path + k);
    return (w < 0 || (size_t)w >= n) ? path : buf;
}

void cli_cat(const char *path)
{
    FILE *f = fopen(path, "r");
    int ch;
    if (!f) return;
    while ((ch = fgetc(f)) != EOF) putchar(ch);
    fclose(f);
}
