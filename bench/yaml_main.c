/* yaml_main.c: the config reader's speed on large documents against libyaml's own parse of the
 * same text (the peer: the events alone, no tree), in one run: a map of 100,000 keys and a flow
 * list of 1,000,000 numbers (issue 17: quadratic before, 18 s at 80k keys). CPU time, s. */
#include "../core/sq.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <yaml.h>

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double events_only(const char *text)
{
    yaml_parser_t p;
    yaml_event_t ev;
    double t0 = cpu();
    int type;
    yaml_parser_initialize(&p);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, strlen(text));
    do {
        if (!yaml_parser_parse(&p, &ev)) {
            fprintf(stderr, "bench_yaml: libyaml failed\n");
            exit(1);
        }
        type = ev.type;
        yaml_event_delete(&ev);
    } while (type != YAML_STREAM_END_EVENT);
    yaml_parser_delete(&p);
    return cpu() - t0;
}

static double tree(const char *text)
{
    sq_doc *d = NULL;
    sq_error e;
    double t0 = cpu(), t;
    sq_error_clear(&e);
    if (sq_doc_load_string(text, "bench.yaml", &d, &e) != SQ_OK) {
        fprintf(stderr, "bench_yaml: %s\n", e.what);
        exit(1);
    }
    t = cpu() - t0;
    sq_doc_free(&d);
    return t;
}

int main(void)
{
    size_t n, i, k, cap = 16u << 20;
    char *t = malloc(cap);
    int rep;
    if (!t) return 1;
    for (rep = 0; rep < 2; rep++) {
        const char *what = rep ? "list of 1,000,000 numbers" : "map of 100,000 keys";
        double a = 1e9, b = 1e9;
        int r;
        k = 0;
        n = rep ? 1000000 : 100000;
        if (rep) k += (size_t)snprintf(t + k, cap - k, "x: [");
        for (i = 0; i < n; i++)
            k += (size_t)(rep ? snprintf(t + k, cap - k, "%s%zu", i ? ", " : "", i)
                              : snprintf(t + k, cap - k, "key_%zu: %zu\n", i, i));
        if (rep) snprintf(t + k, cap - k, "]\n");
        for (r = 0; r < 3; r++) { /* the best of three of each */
            double x = events_only(t), y = tree(t);
            if (x < a) a = x;
            if (y < b) b = y;
        }
        printf("%-26s squeal %.3f s, libyaml's events alone %.3f s: ratio %.2f\n", what, b, a, b / a);
    }
    free(t);
    return 0;
}
