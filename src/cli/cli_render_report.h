/* cli_render_report.h — `dropref render`'s progress lines and summary,
 * printed from dr_progress and dr_stats. */
#ifndef DROPREF_CLI_RENDER_REPORT_H
#define DROPREF_CLI_RENDER_REPORT_H

#include <stdio.h>

#include "dropref/dr_progress.h"
#include "dropref/dr_stats.h"

/* What the progress printer remembers between calls (zero it first). */
typedef struct cli_progress {
    int last_step, last_round, done_printed;
} cli_progress;

/* A dr_progress_fn (user: a cli_progress): on a terminal one line
 * rewritten in place; otherwise one plain line per tenth of the work or per
 * round, and the last. On stderr. */
void cli_progress_print(void *user, const dr_progress *progress);

/* The lines after a render: size, samples, backend, the costs, the
 * backend's own figures, from the render's statistics. */
void cli_render_print_summary(const char *out_path, const dr_stats *stats, FILE *out);

/* Where the command's own time went (command.* statistics). */
void cli_render_print_times(const dr_stats *stats, FILE *out);

#endif
