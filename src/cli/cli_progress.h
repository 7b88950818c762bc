/* cli_progress.h — the library's long steps (dr_progress.h: droplet files,
 * the scene's hash, BVH builds, the pixels, the rounds toward a noise
 * target) on stderr, for a person waiting: a bar on a terminal (with the
 * time left for the pixels; for rounds what is known: the round, the
 * samples so far, the noise against the target), and in a log or a pipe one
 * line per load or build step, per tenth of the pixels, per round. Steps that
 * end within about a second show nothing. */
#ifndef DROPREF_CLI_PROGRESS_H
#define DROPREF_CLI_PROGRESS_H

#include "dropref/dr_progress.h"

typedef struct cli_progress {
    const char *command; /* "dropref render": a log line's prefix */
    int terminal;        /* stderr is a terminal: a bar, redrawn in place */
    int shown;           /* the current step has shown */
    int tenths;          /* a log: the tenths of the pixels shown */
    int round;           /* a log: the last round shown */
} cli_progress;

void cli_progress_init(cli_progress *p, const char *command);

/* A dr_progress_fn; user is the cli_progress. */
void cli_progress_step(void *user, const dr_progress_event *event);

#endif
