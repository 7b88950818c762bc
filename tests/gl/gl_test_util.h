/* gl_test_util.h — what every GL test needs: a context, or a SKIP (exit 77,
 * meson's skip code) saying why there is none; and small file helpers. */
#ifndef DROPREF_GL_TEST_UTIL_H
#define DROPREF_GL_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>

#include "gl_context.h"

enum { GTU_SKIP = 77 };

/* A current context of at least min_major.min_minor, or exits 77 with the
 * reason (no EGL display, no such GL version). Prints what it got. */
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
        printf("SKIP %s: no OpenGL %d.%d context: %s\n", test_name, min_major, min_minor,
               err.message);
        exit(GTU_SKIP);
    }
    printf("%s: %s, %s, %s (GLSL %s)%s%s\n", test_name, gl_context_platform(ctx),
           gl_context_renderer(ctx), gl_context_version(ctx), gl_context_glsl_version(ctx),
           gl_context_note(ctx)[0] ? "; " : "", gl_context_note(ctx));
    return ctx;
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
