/* csv.c: CSV tables built in memory and written atomically. */
#include "sq.h"

#include <math.h>
#include <string.h>

void sq_csv_init(sq_csv *c, const char *header)
{
    sq_buf_init(&c->buf);
    c->col = 0;
    sq_buf_puts(&c->buf, header);
    sq_buf_puts(&c->buf, "\n");
}

static void sep(sq_csv *c)
{
    if (c->col++) sq_buf_puts(&c->buf, ",");
}

void sq_csv_num(sq_csv *c, double v)
{
    sep(c);
    if (isfinite(v)) sq_buf_printf(&c->buf, "%.10g", v);
}

void sq_csv_str(sq_csv *c, const char *s)
{
    sep(c);
    if (s && strpbrk(s, ",\"\n")) {
        sq_buf_puts(&c->buf, "\"");
        for (; *s; s++) {
            if (*s == '"') sq_buf_puts(&c->buf, "\"");
            sq_buf_append(&c->buf, s, 1);
        }
        sq_buf_puts(&c->buf, "\"");
    } else if (s) {
        sq_buf_puts(&c->buf, s);
    }
}

void sq_csv_endrow(sq_csv *c)
{
    sq_buf_puts(&c->buf, "\n");
    c->col = 0;
}

void sq_csv_free(sq_csv *c) { sq_buf_free(&c->buf); }

int sq_csv_write(sq_csv *c, const char *path, sq_error *err)
{
    return sq_file_write_atomic(path, c->buf.failed ? NULL : c->buf.data, c->buf.len, err);
}
