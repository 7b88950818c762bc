/* cli_render_run.h — what the parts of `dropref render` share: the command
 * line read once (cli_render_line.c), then each frame loaded, rendered,
 * written and summarised (cli_render_frame.c). */
#ifndef DROPREF_CLI_RENDER_RUN_H
#define DROPREF_CLI_RENDER_RUN_H

#include <stdint.h>

#include "cli_args.h"
#include "cli_backend_flags.h"
#include "cli_dist.h"
#include "dropref/dr_render.h"

typedef struct render_run {
    const cli_args *args;
    const char *scene_path;                    /* NULL with --demo */
    const char *out_pattern, *preview_pattern; /* frame patterns when frames */
    const char *stats_pattern;                 /* --stats, or NULL */
    double exposure;
    int demo, half;
    int frames;          /* a time series: frames first..last */
    int64_t first, last;
    dr_render_desc desc; /* everything but the scene */
    char options[DR_RENDER_OPTIONS_SIZE];
    size_t max_memory;   /* --max-memory, 0: the default */
    cli_dist *dist;
    uint32_t tile_rows;
    double start;        /* the command's start */
} render_run;

/* Seconds on the monotonic clock. */
double cli_now_seconds(void);

/* Reads every option of the line into run (the scene path and run->args are
 * set). DR_ERR_INVALID with the message of a usage error. */
dr_status cli_render_read_line(render_run *run, const cli_backend_flags *flags, dr_error *err);

/* Renders every frame (or the one image); returns the exit code. */
int cli_render_frames(render_run *run);

#endif
