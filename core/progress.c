/* progress.c: progress reports go through the caller's callback; the library never prints. */
#include "sq.h"

void sq_progress_report(const sq_progress *p, const char *stage, double fraction)
{
    if (p && p->fn) p->fn(p->ctx, stage, fraction);
}
