/* cli_frames.h — which frames `dropref render` renders (--frames A:B,
 * --frame-index-from-env VAR) and the names of their outputs
 * (-o OUT.%04d.exr); docs/scene.md "Frames", README "Frames and job
 * arrays". */
#ifndef DROPREF_CLI_FRAMES_H
#define DROPREF_CLI_FRAMES_H

#include <stdint.h>

#include "cli_args.h"
#include "dropref/dr_error.h"

typedef struct cli_frames {
    int active;          /* 0: one render of a scene that is not a time series */
    int64_t first, last; /* inclusive */
} cli_frames;

/* Reads --frames A:B (or a single N) and --frame-index-from-env VAR (the
 * frame is VAR's value, which must lie in A:B when both are given). Fails
 * with DR_ERR_INVALID and a message naming the option, or the variable and
 * its value. */
dr_status cli_frames_read(const cli_args *args, cli_frames *out, dr_error *err);

/* Checks that an output name given with frames is a frame pattern, so that
 * every frame has its own file; `option` names it in the message. */
dr_status cli_frames_check_output(const char *option, const char *pattern, dr_error *err);

/* The output name of `frame` (malloc'ed; free with free()). */
dr_status cli_frames_output(const char *pattern, int64_t frame, char **out, dr_error *err);

#endif
