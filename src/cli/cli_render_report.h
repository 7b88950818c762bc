/* cli_render_report.h — `dropref render`'s summary, printed from dr_stats. */
#ifndef DROPREF_CLI_RENDER_REPORT_H
#define DROPREF_CLI_RENDER_REPORT_H

#include <stdio.h>

#include "dropref/dr_stats.h"

/* The lines after a render: size, samples, backend, the costs, the
 * backend's own figures, from the render's statistics. */
void cli_render_print_summary(const char *out_path, const dr_stats *stats, FILE *out);

/* Where the command's own time went (command.* statistics). */
void cli_render_print_times(const dr_stats *stats, FILE *out);

#endif
