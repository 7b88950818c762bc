/* dr_frames.h — frame patterns: how a scene's droplet sources and a
 * render's outputs name the files of a time series (docs/scene.md
 * "Frames").
 *
 * A frame pattern is a text holding one or more conversions "%d" or "%0Nd"
 * (N = 1..9: zero-padded to at least N digits), each replaced by the frame
 * index; "%%" stands for one "%". Any other "%" is an error, so a text is
 * either a pattern or a literal, never a pattern by accident:
 * "drops.%04d.f32" at frame 12 is "drops.0012.f32".
 */
#ifndef DROPREF_DR_FRAMES_H
#define DROPREF_DR_FRAMES_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frame indices are 0..DR_FRAME_MAX (nine digits: what %09d holds). */
#define DR_FRAME_MAX INT64_C(999999999)

/* The longest text a conversion can become (DR_FRAME_MAX has nine digits,
 * and N is at most 9). */
enum { DR_FRAME_DIGITS_MAX = 9 };

/* Writes `pattern` with every conversion replaced by `frame` into out (size
 * bytes, NUL-terminated). *conversions (may be NULL) is how many the
 * pattern held: 0 for a literal, whose "%%" still become "%" and whose
 * frame is not looked at. Fails with DR_ERR_INVALID for a bad conversion
 * (the message names its 1-based character position and what is allowed),
 * for a frame outside [0, DR_FRAME_MAX] when the pattern has conversions,
 * or when the result needs more than size - 1 bytes. The message does not
 * name a file: the caller knows where the pattern came from. */
dr_status dr_frame_format(const char *pattern, int64_t frame, char *out, size_t size,
                          int *conversions, dr_error *err);

/* The bytes dr_frame_format needs for `pattern` at any frame, NUL included
 * (an upper bound when the pattern is valid). */
size_t dr_frame_format_size(const char *pattern);

#ifdef __cplusplus
}
#endif
#endif
