/* alloc.c: the one allocation wrapper, with fault injection for tests, and large blocks on
 * transparent huge pages. */
#define _DEFAULT_SOURCE /* madvise, MADV_HUGEPAGE (Linux) */
#include "sq.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h> /* malloc_usable_size */
#endif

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

/* A block of SQ_HUGE_MIN bytes or more asks the kernel for transparent huge pages over the 2 MiB
 * extents it covers (madvise; a no-op where THP is off or always on). The solver's large arrays
 * (triplets, factors, Krylov bases) are written once soon after they are allocated; on 4 KiB pages
 * each first touch is a page fault, which on a virtual machine costs a VM exit: the medium
 * corner's case (`squeal cea`) took 3.1 million faults and 82 s; with this advice (and the
 * assembly without triplets) 0.1 million and 55 s. Nothing else changes: the block is malloc's,
 * freed by free. */
#define SQ_HUGE_MIN ((size_t)2 << 20)
#define SQ_HUGE_PAGE ((uintptr_t)2 << 20)

static void *advise(void *p, size_t n)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (p && n >= SQ_HUGE_MIN) {
        uintptr_t a = ((uintptr_t)p + SQ_HUGE_PAGE - 1) & ~(SQ_HUGE_PAGE - 1);
        uintptr_t b = ((uintptr_t)p + n) & ~(SQ_HUGE_PAGE - 1);
        if (b > a) (void)madvise((void *)a, (size_t)(b - a), MADV_HUGEPAGE);
    }
#else
    (void)n;
#endif
    return p;
}

void *sq_sys_malloc(size_t n) { return advise(malloc(n ? n : 1), n); }

void *sq_sys_calloc(size_t count, size_t size)
{
    if (!count || !size) count = size = 1;
    if (size && count > SIZE_MAX / size) return NULL;
    return advise(calloc(count, size), count * size);
}

/* A block growing to SQ_HUGE_MIN or more moves to a new, advised block before its contents are
 * copied: realloc would copy into small pages first (a growing triplet or entry list faulted in
 * this way took 85 % of the medium corner's remaining page faults), and glibc's mremap of a large
 * block leaves its new part on small pages (559k faults against 105k). */
void *sq_sys_realloc(void *p, size_t n)
{
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_HUGEPAGE)
    if (p && n >= SQ_HUGE_MIN) {
        size_t old = malloc_usable_size(p);
        void *q;
        if (old >= n) return p;
        if (!(q = advise(malloc(n), n))) return NULL;
        memcpy(q, p, old);
        free(p);
        return q;
    }
#endif
    return advise(realloc(p, n ? n : 1), n);
}

void *sq_malloc(size_t n)
{
    if (should_fail()) return NULL;
    return sq_sys_malloc(n);
}

void *sq_calloc(size_t count, size_t size)
{
    if (should_fail()) return NULL;
    return sq_sys_calloc(count, size);
}

void *sq_realloc(void *p, size_t n)
{
    if (should_fail()) return NULL;
    return sq_sys_realloc(p, n);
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
