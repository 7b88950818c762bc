/* cli_progress.h — the library's long steps (dr_progress.h: droplet files,
 * the scene's hash, BVH builds) on stderr, for a person waiting: a bar on a
 * terminal, one line per step in a log or a pipe. Steps that end within
 * about a second show nothing. */
#ifndef DROPREF_CLI_PROGRESS_H
#define DROPREF_CLI_PROGRESS_H

#include "dropref/dr_progress.h"

typedef struct cli_progress {
    const char *command; /* "dropref render": a log line's prefix */
    int terminal;        /* stderr is a terminal: a bar, redrawn in place */
    int shown;           /* the current step has shown */
} cli_progress;

void cli_progress_init(cli_progress *p, const char *command);

/* A dr_progress_fn; user is the cli_progress. */
void cli_progress_step(void *user, const dr_progress_event *event);

#endif
