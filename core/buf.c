/* buf.c: growable text buffer used by the JSON and CSV writers. */
#include "sq.h"

#include <stdio.h>
#include <string.h>

void sq_buf_init(sq_buf *b) { memset(b, 0, sizeof *b); }

void sq_buf_free(sq_buf *b)
{
    sq_free(b->data);
    memset(b, 0, sizeof *b);
}

static int reserve(sq_buf *b, size_t extra)
{
    size_t need, cap;
    char *p;
    if (b->failed) return 0;
    need = b->len + extra + 1;
    if (need <= b->cap) return 1;
    cap = b->cap ? b->cap : 256;
    while (cap < need) cap *= 2;
    p = sq_realloc(b->data, cap);
    if (!p) { b->failed = 1; return 0; }
    b->data = p;
    b->cap = cap;
    return 1;
}

void sq_buf_append(sq_buf *b, const char *s, size_t n)
{
    if (!reserve(b, n)) return;
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

void sq_buf_puts(sq_buf *b, const char *s) { sq_buf_append(b, s, strlen(s)); }

void sq_buf_printf(sq_buf *b, const char *fmt, ...)
{
    va_list ap;
    int w;
    char small[256];
    va_start(ap, fmt);
    w = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (w < 0) { b->failed = 1; return; }
    if ((size_t)w < sizeof small) { sq_buf_append(b, small, (size_t)w); return; }
    if (!reserve(b, (size_t)w)) return;
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)w + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)w;
}
