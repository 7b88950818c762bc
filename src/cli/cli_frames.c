/* cli_frames.c — the frames of `dropref render` and their output names. */
#include "cli_frames.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_frames.h"

/* A frame index: decimal digits only, 0..DR_FRAME_MAX. */
static int parse_frame(const char *text, size_t len, int64_t *out)
{
    if (len == 0 || len > 9)
        return 0;
    int64_t v = 0;
    for (size_t i = 0; i < len; i++) {
        if (text[i] < '0' || text[i] > '9')
            return 0;
        v = 10 * v + (text[i] - '0');
    }
    *out = v;
    return 1;
}

dr_status cli_frames_read(const cli_args *args, cli_frames *out, dr_error *err)
{
    memset(out, 0, sizeof *out);
    const char *range = cli_args_text(args, "--frames");
    const char *var = cli_args_text(args, "--frame-index-from-env");
    if (range) {
        const char *colon = strchr(range, ':');
        size_t head = colon ? (size_t)(colon - range) : strlen(range);
        if (!parse_frame(range, head, &out->first) ||
            (colon && !parse_frame(colon + 1, strlen(colon + 1), &out->last)))
            return dr_error_set(err, DR_ERR_INVALID,
                                "--frames: expected A:B or N, frame indices in [0, %lld] "
                                "(A:B is every frame from A to B, both included), got '%s'",
                                (long long)DR_FRAME_MAX, range);
        if (!colon)
            out->last = out->first;
        if (out->last < out->first)
            return dr_error_set(err, DR_ERR_INVALID,
                                "--frames: the last frame comes before the first in '%s'", range);
        out->active = 1;
    }
    if (var) {
        const char *value = getenv(var);
        int64_t frame;
        if (!value)
            return dr_error_set(err, DR_ERR_INVALID,
                                "--frame-index-from-env: the variable %s is not set", var);
        if (!parse_frame(value, strlen(value), &frame))
            return dr_error_set(err, DR_ERR_INVALID,
                                "--frame-index-from-env: %s is '%s', not a frame index in [0, %lld]",
                                var, value, (long long)DR_FRAME_MAX);
        if (range && (frame < out->first || frame > out->last))
            return dr_error_set(err, DR_ERR_INVALID,
                                "--frame-index-from-env: %s is %lld, outside --frames %s", var,
                                (long long)frame, range);
        out->first = out->last = frame;
        out->active = 1;
    }
    return DR_OK;
}

dr_status cli_frames_check_output(const char *option, const char *pattern, dr_error *err)
{
    size_t size = dr_frame_format_size(pattern);
    char *name = malloc(size);
    if (!name)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", option);
    int conversions = 0;
    dr_status st = dr_frame_format(pattern, 0, name, size, &conversions, err);
    free(name);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", option);
        return st;
    }
    if (conversions == 0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: with frames the name needs a frame pattern, so that every frame "
                            "has its own file (e.g. out.%%04d.exr), got '%s'",
                            option, pattern);
    return DR_OK;
}

dr_status cli_frames_output(const char *pattern, int64_t frame, char **out, dr_error *err)
{
    size_t size = dr_frame_format_size(pattern);
    if (!(*out = malloc(size)))
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory for an output name");
    dr_status st = dr_frame_format(pattern, frame, *out, size, NULL, err);
    if (st != DR_OK) {
        free(*out);
        *out = NULL;
    }
    return st;
}
