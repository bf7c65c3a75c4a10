/* alloc.c: the one allocation wrapper, with fault injection for tests. */
#include "sq.h"

#include <stdlib.h>
#include <string.h>

static long fail_after = -1; /* < 0: never fail; k: the (k+1)-th allocation from now fails */
static long n_alloc = 0;

void sq_alloc_fail_after(long k) { fail_after = k; }
long sq_alloc_count(void) { return n_alloc; }

static int should_fail(void)
{
    n_alloc++;
    if (fail_after < 0) return 0;
    if (fail_after == 0) return 1;
    fail_after--;
    return 0;
}

void *sq_malloc(size_t n)
{
    if (should_fail()) return NULL;
    return malloc(n ? n : 1);
}

void *sq_calloc(size_t count, size_t size)
{
    if (should_fail()) return NULL;
    if (!count || !size) count = size = 1;
    return calloc(count, size);
}

void *sq_realloc(void *p, size_t n)
{
    if (should_fail()) return NULL;
    return realloc(p, n ? n : 1);
}

void sq_free(void *p) { free(p); }

char *sq_strdup(const char *s)
{
    size_t n;
    char *d;
    if (!s) return NULL;
    n = strlen(s) + 1;
    d = sq_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}
