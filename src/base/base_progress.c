/* base_progress.c — the calls of dr_progress.h for one step. */
#include "base_progress.h"

#include <stdarg.h>
#include <stdio.h>

#include "base_clock.h"

/* Often enough for a bar to move smoothly, rare enough to cost nothing. */
static const double PROGRESS_INTERVAL_SECONDS = 0.1;

static void report(base_progress *p, double now, int last)
{
    dr_progress_event e;
    e.stage = p->stage;
    e.what = p->what;
    e.fraction = p->fraction;
    e.seconds = now - p->start;
    e.last = last;
    p->last_call = now;
    p->fn(p->user, &e);
}

void base_progress_begin(base_progress *p, dr_progress_fn fn, void *user,
                         dr_progress_stage stage, const char *what, ...)
{
    p->fn = fn;
    p->user = user;
    p->stage = stage;
    p->fraction = 0.0;
    p->running = fn != NULL;
    if (!fn)
        return;
    va_list ap;
    va_start(ap, what);
    vsnprintf(p->what, sizeof p->what, what, ap);
    va_end(ap);
    p->start = base_clock_seconds();
    report(p, p->start, 0);
}

void base_progress_update(base_progress *p, double fraction)
{
    if (!p->running)
        return;
    if (fraction > 1.0)
        fraction = 1.0;
    if (fraction > p->fraction) /* also drops NaN */
        p->fraction = fraction;
    double now = base_clock_seconds();
    if (now - p->last_call >= PROGRESS_INTERVAL_SECONDS)
        report(p, now, 0);
}

void base_progress_end(base_progress *p, int ok)
{
    if (!p->running)
        return;
    p->running = 0;
    if (ok)
        p->fraction = 1.0;
    report(p, base_clock_seconds(), 1);
}
