/* gl_test_util.h — what every GL test needs: one probe at its start (a
 * context with what the test uses, or a SKIP, exit 77, meson's skip code,
 * saying why there is none); and a text file reader.
 *
 * The probe is the only place a GL test may skip. Once it has passed, GL is
 * there, so any later DR_ERR_UNSUPPORTED is a failure of the call that
 * returned it, never a skip. With DROPREF_REQUIRE_GL set (to anything but
 * "" or "0"; .ci/run sets it, since CI installs Mesa's llvmpipe) a failed
 * probe is itself a failure (exit 1 with the reason): a machine that should
 * have GL cannot pass the GL tests by skipping them. */
#ifndef DROPREF_GL_TEST_UTIL_H
#define DROPREF_GL_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_tables.h"
#include "gl_context.h"

enum { GTU_SKIP = 77 };

/* 1 when DROPREF_REQUIRE_GL asks for GL to be there. */
static inline int gtu_gl_required(void)
{
    const char *v = getenv("DROPREF_REQUIRE_GL");
    return v && v[0] && strcmp(v, "0") != 0;
}

/* The probe failed: exits 77 (SKIP) with the reason, or 1 (FAIL) when
 * DROPREF_REQUIRE_GL is set. */
static inline void gtu_no_gl(const char *test_name, const char *what, const char *why)
{
    if (gtu_gl_required()) {
        printf("FAIL %s: DROPREF_REQUIRE_GL is set, but %s: %s\n", test_name, what, why);
        exit(EXIT_FAILURE);
    }
    printf("SKIP %s: %s: %s\n", test_name, what, why);
    exit(GTU_SKIP);
}

/* The probe of a test that runs its own shaders: a current context of at
 * least min_major.min_minor, kept for the test; or the exit of gtu_no_gl.
 * Prints what it got. */
static inline gl_context *gtu_context_or_skip(const char *test_name, int min_major,
                                              int min_minor, int debug)
{
    gl_context_desc desc = {0};
    desc.min_major = min_major;
    desc.min_minor = min_minor;
    desc.debug = debug;
    dr_error err = {0};
    gl_context *ctx = NULL;
    if (gl_context_create(&desc, &ctx, &err) != DR_OK) {
        char what[64];
        snprintf(what, sizeof what, "no OpenGL %d.%d context", min_major, min_minor);
        gtu_no_gl(test_name, what, err.message);
    }
    printf("%s: %s, %s, %s (GLSL %s)%s%s\n", test_name, gl_context_platform(ctx),
           gl_context_renderer(ctx), gl_context_version(ctx), gl_context_glsl_version(ctx),
           gl_context_note(ctx)[0] ? "; " : "", gl_context_note(ctx));
    return ctx;
}

/* The probe of a test that renders with the gl backend: can a GL 4.0
 * context be made with what the pipeline asks of every context
 * (src/gl/pipeline_render.c, check_context): tessellation and a colour
 * attachment and draw buffer for each target of a droplet layer
 * (DR_GL_TARGET_TABLE)? The context is destroyed again (dr_render makes its
 * own). Returns 1 with *lim filled for the test's own bounds, or 0 with the
 * reason in why[size]. */
static inline int gtu_probe_pipeline(gl_limits *lim, char *why, size_t size)
{
    gl_context_desc desc = {0};
    desc.min_major = 4;
    dr_error err = {0};
    gl_context *ctx = NULL;
    if (gl_context_create(&desc, &ctx, &err) != DR_OK) {
        snprintf(why, size, "no OpenGL 4.0 context: %s", err.message);
        return 0;
    }
    *lim = *gl_context_limits(ctx);
    printf("GL pipeline probe: %s, %s, %s%s%s\n", gl_context_platform(ctx),
           gl_context_renderer(ctx), gl_context_version(ctx), gl_context_note(ctx)[0] ? "; " : "",
           gl_context_note(ctx));
    char renderer[256];
    snprintf(renderer, sizeof renderer, "%s", gl_context_renderer(ctx));
    gl_context_destroy(ctx);
#define GTU_TARGET_ROW(NAME, index, ALPHA) +1
    const int targets = 0 DR_GL_TARGET_TABLE(GTU_TARGET_ROW);
#undef GTU_TARGET_ROW
    if (lim->max_tess_gen_level < 1) {
        snprintf(why, size, "%s has no tessellation (GL_MAX_TESS_GEN_LEVEL %d)", renderer,
                 (int)lim->max_tess_gen_level);
        return 0;
    }
    if (lim->max_color_attachments < targets || lim->max_draw_buffers < targets) {
        snprintf(why, size, "%s has %d colour attachments and %d draw buffers; a droplet layer "
                 "needs %d", renderer, (int)lim->max_color_attachments,
                 (int)lim->max_draw_buffers, targets);
        return 0;
    }
    return 1;
}

/* gtu_probe_pipeline at the start of a render test, or the exit of
 * gtu_no_gl. A render that fails after it, with DR_ERR_UNSUPPORTED too, is
 * the test's failure. */
static inline gl_limits gtu_probe_pipeline_or_skip(const char *test_name)
{
    gl_limits lim;
    char why[1280];
    if (!gtu_probe_pipeline(&lim, why, sizeof why))
        gtu_no_gl(test_name, "the GL pipeline cannot run", why);
    return lim;
}

/* Reads a whole text file into a malloc'ed NUL-terminated string, or NULL
 * (with the reason printed). */
static inline char *gtu_read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        printf("cannot open %s\n", path);
        return NULL;
    }
    char *text = NULL;
    long size = -1;
    if (fseek(f, 0, SEEK_END) == 0)
        size = ftell(f);
    if (size >= 0 && fseek(f, 0, SEEK_SET) == 0)
        text = malloc((size_t)size + 1);
    if (text && fread(text, 1, (size_t)size, f) == (size_t)size) {
        text[size] = '\0';
    } else {
        printf("cannot read %s\n", path);
        free(text);
        text = NULL;
    }
    fclose(f);
    return text;
}

#endif
