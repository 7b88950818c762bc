/* frames.c — frame patterns (dr_frames.h) and the frame-dependent keys of a
 * scene (docs/scene.md "Frames"): a pattern in a droplet source's path, a
 * VoF time series, the splash generator's clock. */
#include "dropref/dr_frames.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

/* Part of printf formats: every percent sign doubled. */
#define CONVERSION_HELP "a frame conversion is %%d or %%0Nd with N = 1..9; write %%%% for a literal %%"

/* One conversion at pattern[i] == '%': its width (0 for "%d", N for
 * "%0Nd"), -1 for "%%", or -2 when it is not one; *length = its characters. */
static int read_conversion(const char *pattern, size_t i, size_t *length)
{
    const char *c = pattern + i + 1;
    if (c[0] == '%') {
        *length = 2;
        return -1;
    }
    if (c[0] == 'd') {
        *length = 2;
        return 0;
    }
    if (c[0] == '0' && c[1] >= '1' && c[1] <= '9' && c[2] == 'd') {
        *length = 4;
        return c[1] - '0';
    }
    return -2;
}

static dr_status bad_conversion(const char *pattern, size_t i, dr_error *err)
{
    if (pattern[i + 1] == '\0')
        return dr_error_set(err, DR_ERR_INVALID,
                            "\"%s\": character %zu: a \"%%\" at the end (" CONVERSION_HELP ")",
                            pattern, i + 1);
    /* Show the conversion as written, up to its letter or four characters. */
    size_t n = 1;
    while (n < 5 && pattern[i + n]) {
        char c = pattern[i + n++];
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))
            break;
    }
    return dr_error_set(err, DR_ERR_INVALID,
                        "\"%s\": character %zu: \"%.*s\" is not a frame conversion (" CONVERSION_HELP
                        ")",
                        pattern, i + 1, (int)n, pattern + i);
}

size_t dr_frame_format_size(const char *pattern)
{
    /* A conversion is at least two characters and becomes at most
     * DR_FRAME_DIGITS_MAX: the text grows by less than that per character. */
    size_t n = strlen(pattern);
    return n + (n / 2 + 1) * DR_FRAME_DIGITS_MAX + 1;
}

dr_status dr_frame_format(const char *pattern, int64_t frame, char *out, size_t size,
                          int *conversions, dr_error *err)
{
    if (conversions)
        *conversions = 0;
    if (!pattern || !out || size == 0)
        return dr_error_set(err, DR_ERR_INVALID, "dr_frame_format: no pattern or no room");
    int count = 0;
    for (size_t i = 0; pattern[i]; i++) {
        if (pattern[i] != '%')
            continue;
        size_t length;
        int width = read_conversion(pattern, i, &length);
        if (width == -2)
            return bad_conversion(pattern, i, err);
        if (width >= 0)
            count++;
        i += length - 1;
    }
    if (count > 0 && (frame < 0 || frame > DR_FRAME_MAX))
        return dr_error_set(err, DR_ERR_INVALID, "\"%s\": frame %" PRId64 " is outside [0, %" PRId64 "]",
                            pattern, frame, DR_FRAME_MAX);
    size_t used = 0;
    for (size_t i = 0; pattern[i]; i++) {
        char piece[DR_FRAME_DIGITS_MAX + 2];
        size_t piece_len = 1, length = 1;
        piece[0] = pattern[i];
        if (pattern[i] == '%') {
            int width = read_conversion(pattern, i, &length);
            if (width >= 0)
                piece_len = (size_t)snprintf(piece, sizeof piece, "%0*" PRId64, width, frame);
        }
        if (used + piece_len >= size)
            return dr_error_set(err, DR_ERR_INVALID,
                                "\"%s\": the name for frame %" PRId64 " is longer than %zu bytes",
                                pattern, frame, size - 1);
        memcpy(out + used, piece, piece_len);
        used += piece_len;
        i += length - 1;
    }
    out[used] = '\0';
    if (conversions)
        *conversions = count;
    return DR_OK;
}

sc_path sc_path_frame(const sc_path *path, int64_t frame)
{
    sc_path p = *path;
    size_t n = strlen(p.text);
    snprintf(p.text + n, sizeof p.text - n, " (frame %" PRId64 ")", frame);
    return p;
}

dr_status sc_frame_need(sc_ctx *ctx, const sc_path *path)
{
    if (!ctx->has_frame)
        return sc_fail(ctx, DR_ERR_INVALID, path,
                       "depends on the frame: render the scene for a frame (dropref render "
                       "--frames A:B, dr_scene_load_desc.has_frame)");
    ctx->frame_uses++;
    return DR_OK;
}

dr_status sc_frame_text(sc_ctx *ctx, const sc_path *path, const char *text, char **out,
                        int *is_pattern)
{
    *out = NULL;
    if (is_pattern)
        *is_pattern = 0;
    size_t size = dr_frame_format_size(text);
    char *name = malloc(size);
    if (!name)
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
    dr_error ferr;
    int conversions = 0;
    if (dr_frame_format(text, ctx->frame, name, size, &conversions, &ferr) != DR_OK) {
        free(name);
        return sc_fail(ctx, ferr.status, path, "%s", ferr.message);
    }
    if (conversions > 0) {
        if (!ctx->has_frame) {
            free(name);
            return sc_fail(ctx, DR_ERR_INVALID, path,
                           "\"%s\" is a frame pattern: render the scene for a frame (dropref "
                           "render --frames A:B, dr_scene_load_desc.has_frame)",
                           text);
        }
        ctx->frame_uses++;
        if (is_pattern)
            *is_pattern = 1;
    }
    *out = name;
    return DR_OK;
}
