/* gl_context.h — a headless OpenGL core context through EGL (no window).
 *
 * The context is created on the Mesa surfaceless platform when it exists
 * (llvmpipe or a Mesa GPU driver), else on an EGL device (the NVIDIA driver on
 * GPU machines), and made current on the calling thread with no surface:
 * everything is drawn into framebuffer objects. All GL and EGL entry points
 * go through libepoxy.
 */
#ifndef DROPREF_GL_CONTEXT_H
#define DROPREF_GL_CONTEXT_H

#include <epoxy/gl.h>

#include "dropref/dr_error.h"

typedef struct gl_context gl_context;

typedef struct gl_context_desc {
    /* The lowest acceptable GL version; 0.0 means 4.0. Versions are tried
     * from 4.5 down (4.5, 4.3, 4.0) and the first one at or above this
     * minimum that the driver gives is kept. */
    int min_major, min_minor;
    /* Nonzero: a debug context; KHR_debug messages are collected into the
     * context's own log (gl_context_debug_log). */
    int debug;
} gl_context_desc;

/* The implementation limits the pipeline sizes itself against. */
typedef struct gl_limits {
    GLint max_tess_gen_level;   /* GL_MAX_TESS_GEN_LEVEL (0 below GL 4.0) */
    GLint max_draw_buffers;     /* GL_MAX_DRAW_BUFFERS */
    GLint max_color_attachments;/* GL_MAX_COLOR_ATTACHMENTS */
    GLint max_texture_size;     /* GL_MAX_TEXTURE_SIZE */
    GLint max_renderbuffer_size;/* GL_MAX_RENDERBUFFER_SIZE */
    GLint max_viewport_dims[2]; /* GL_MAX_VIEWPORT_DIMS */
    GLint max_array_texture_layers; /* GL_MAX_ARRAY_TEXTURE_LAYERS */
} gl_limits;

/* Creates the context and makes it current on the calling thread. Fails
 * with DR_ERR_UNSUPPORTED and a message naming what is missing (EGL display,
 * extension, GL version) when no acceptable context can be made. */
dr_status gl_context_create(const gl_context_desc *desc, gl_context **out,
                            dr_error *err);

/* Releases the context (current or not). NULL is a no-op. */
void gl_context_destroy(gl_context *ctx);

/* Makes ctx current on the calling thread (a context is current on one
 * thread at a time). */
dr_status gl_context_make_current(gl_context *ctx, dr_error *err);

/* Strings queried at creation; never NULL. */
const char *gl_context_vendor(const gl_context *ctx);
const char *gl_context_renderer(const gl_context *ctx);
const char *gl_context_version(const gl_context *ctx);
const char *gl_context_glsl_version(const gl_context *ctx);
/* The EGL platform that gave the display: "surfaceless Mesa" or "EGL device". */
const char *gl_context_platform(const gl_context *ctx);
/* Empty, or a note that a lower version than 4.5 was accepted and why. */
const char *gl_context_note(const gl_context *ctx);
/* The version obtained, e.g. 45 for 4.5. */
int gl_context_version_number(const gl_context *ctx);
const gl_limits *gl_context_limits(const gl_context *ctx);

/* The collected KHR_debug messages (one per line), "" when none or when the
 * context was not created with desc.debug. Messages beyond the log's size
 * are counted, not stored. */
const char *gl_context_debug_log(const gl_context *ctx);
int gl_context_debug_dropped(const gl_context *ctx);
void gl_context_debug_clear(gl_context *ctx);

/* Drains glGetError. DR_OK when there was none; otherwise DR_ERR_BACKEND
 * with "GL error at <where>: GL_INVALID_OPERATION (0x0502)" (every pending
 * error is named). */
dr_status gl_check(const char *where, dr_error *err);

/* The name of a GL error code ("GL_INVALID_ENUM", ...); never NULL. */
const char *gl_error_name(GLenum error);

#endif
