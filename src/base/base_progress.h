/* base_progress.h — one step's calls to a dr_progress_fn (dr_progress.h):
 * the first, the rate-limited ones in between, the last. Internal: not
 * installed. */
#ifndef DROPREF_BASE_PROGRESS_H
#define DROPREF_BASE_PROGRESS_H

#include <stddef.h>

#include "dropref/dr_progress.h"

enum { BASE_PROGRESS_WHAT_SIZE = 512 };

typedef struct base_progress {
    dr_progress_fn fn; /* NULL: every call below does nothing */
    void *user;
    dr_progress_stage stage;
    char what[BASE_PROGRESS_WHAT_SIZE];
    double start, last_call, fraction;
    int running;
} base_progress;

/* Begins a step (fraction 0) unless fn is NULL; `what` is printf-style. */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
void base_progress_begin(base_progress *p, dr_progress_fn fn, void *user,
                         dr_progress_stage stage, const char *what, ...);

/* The fraction done (clamped to [0, 1], never below the last one); calls
 * fn only when about a tenth of a second has passed since its last call. */
void base_progress_update(base_progress *p, double fraction);

/* Ends the step: fraction 1 when ok, else the fraction reached. Does
 * nothing when the step was not begun or has ended. */
void base_progress_end(base_progress *p, int ok);

#endif
