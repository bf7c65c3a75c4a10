/* status.c: the status code list, its messages and exit codes, and the error record. */
#include "sq.h"

#include <stdio.h>
#include <string.h>

const char *sq_status_message(int status)
{
    switch (status) {
#define SQ_X_MSG(name, value, msg, exitcode) case value: return msg;
        SQ_STATUS_LIST(SQ_X_MSG)
#undef SQ_X_MSG
    default:
        return "unknown status";
    }
}

int sq_status_exit_code(int status)
{
    switch (status) {
#define SQ_X_EXIT(name, value, msg, exitcode) case value: return exitcode;
        SQ_STATUS_LIST(SQ_X_EXIT)
#undef SQ_X_EXIT
    default:
        return status < 0 ? 2 : 0;
    }
}

void sq_error_clear(sq_error *e)
{
    if (e) memset(e, 0, sizeof *e);
}

static void copy_field(char *dst, size_t n, const char *src)
{
    if (!src) { dst[0] = '\0'; return; }
    snprintf(dst, n, "%s", src);
}

int sq_error_set(sq_error *e, int status, const char *file, int line, int col, const char *entity,
                 const char *value, const char *expected, const char *what_fmt, ...)
{
    if (!e || e->status != 0) return status; /* the first error wins */
    e->status = status;
    copy_field(e->file, sizeof e->file, file);
    e->line = line;
    e->col = col;
    copy_field(e->entity, sizeof e->entity, entity);
    copy_field(e->value, sizeof e->value, value);
    copy_field(e->expected, sizeof e->expected, expected);
    e->what[0] = '\0';
    if (what_fmt) {
        va_list ap;
        va_start(ap, what_fmt);
        vsnprintf(e->what, sizeof e->what, what_fmt, ap);
        va_end(ap);
    }
    return status;
}

/* Appends to buf[n] at *k, never past the end. */
static void put(char *buf, size_t n, size_t *k, const char *fmt, ...)
{
    va_list ap;
    int w;
    if (*k + 1 >= n) return;
    va_start(ap, fmt);
    w = vsnprintf(buf + *k, n - *k, fmt, ap);
    va_end(ap);
    if (w > 0) *k += (size_t)w;
    if (*k >= n) *k = n - 1;
}

char *sq_error_format(const sq_error *e, char *buf, size_t n)
{
    size_t k = 0;
    if (!n) return buf;
    buf[0] = '\0';
    if (!e) return buf;
    if (e->file[0]) {
        put(buf, n, &k, "%s", e->file);
        if (e->line > 0) put(buf, n, &k, ":%d", e->line);
        if (e->line > 0 && e->col > 0) put(buf, n, &k, ":%d", e->col);
        put(buf, n, &k, ": ");
    }
    if (e->entity[0]) put(buf, n, &k, "%s", e->entity);
    if (e->value[0]) put(buf, n, &k, "%s%s", e->entity[0] ? " = " : "", e->value);
    if (e->expected[0])
        put(buf, n, &k, "%sexpected %s", (e->entity[0] || e->value[0]) ? ", " : "", e->expected);
    if (e->what[0])
        put(buf, n, &k, "%s%s", (e->entity[0] || e->value[0] || e->expected[0]) ? ": " : "",
            e->what);
    if (!e->entity[0] && !e->what[0] && !e->value[0])
        put(buf, n, &k, "%s", sq_status_message(e->status));
    return buf;
}

void sq_warn(sq_warnings *w, int status, const char *where, const char *what_fmt, ...)
{
    sq_warning x;
    va_list ap;
    int i;
    if (!w) return;
    memset(&x, 0, sizeof x);
    x.status = status;
    copy_field(x.where, sizeof x.where, where);
    va_start(ap, what_fmt);
    vsnprintf(x.what, sizeof x.what, what_fmt, ap);
    va_end(ap);
    for (i = 0; i < w->n; i++) /* the same warning again (a step repeated) is said once */
        if (w->w[i].status == x.status && !strcmp(w->w[i].where, x.where) && !strcmp(w->w[i].what, x.what)) return;
    if (w->n >= SQ_MAX_WARNINGS) {
        w->dropped++;
        return;
    }
    w->w[w->n++] = x;
}

void sq_warnings_add(sq_warnings *dst, const sq_warnings *src, const char *prefix)
{
    int i;
    if (!dst || !src) return;
    for (i = 0; i < src->n; i++) {
        char wh[sizeof src->w[0].where];
        snprintf(wh, sizeof wh, "%s%s", prefix ? prefix : "", src->w[i].where);
        sq_warn(dst, src->w[i].status, wh, "%s", src->w[i].what);
    }
    dst->dropped += src->dropped;
}
