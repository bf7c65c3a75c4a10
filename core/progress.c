/* progress.c: progress reports go through the caller's callback; the library never prints. */
#include "sq.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

void sq_progress_report(const sq_progress *p, const char *stage, double fraction)
{
    if (p && p->fn) p->fn(p->ctx, stage, fraction);
}

double sq_seconds(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void sq_meter_start(sq_meter *m, const sq_progress *prog, const char *stage, long total, const char *units)
{
    memset(m, 0, sizeof *m);
    m->prog = prog;
    snprintf(m->stage, sizeof m->stage, "%s", stage);
    snprintf(m->units, sizeof m->units, "%s", units);
    m->total = total;
    m->t0 = m->tlast = sq_seconds();
    if (!prog || !prog->fn) return;
    if (total > 0) snprintf(m->text, sizeof m->text, "%s: %ld %s", m->stage, total, m->units);
    else snprintf(m->text, sizeof m->text, "%s", m->stage);
    sq_progress_report(prog, m->text, 0.0);
}

static void duration(char *out, size_t n, double s)
{
    if (s < 120) snprintf(out, n, "%.0f s", s);
    else if (s < 7200) snprintf(out, n, "%.0f min", s / 60);
    else snprintf(out, n, "%.1f h", s / 3600);
}

void sq_meter_step(sq_meter *m, long done)
{
    double t, rate;
    char eta[32];
    if (!m->prog || !m->prog->fn) return;
    t = sq_seconds();
    if (t - m->tlast < SQ_METER_INTERVAL_S || done <= 0) return;
    m->tlast = t;
    rate = done / (t - m->t0 > 0 ? t - m->t0 : 1e-9);
    if (m->total > done) {
        duration(eta, sizeof eta, (double)(m->total - done) / rate);
        snprintf(m->text, sizeof m->text, "%s: %ld of %ld %s, %.3g/s, about %s left", m->stage, done, m->total,
                 m->units, rate, eta);
        sq_progress_report(m->prog, m->text, (double)done / (double)m->total);
    } else {
        snprintf(m->text, sizeof m->text, "%s: %ld %s, %.3g/s", m->stage, done, m->units, rate);
        sq_progress_report(m->prog, m->text, 0.0);
    }
}
