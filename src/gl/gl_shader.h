/* gl_shader.h — GLSL programs assembled from embedded source files.
 *
 * Every stage is assembled the same way (and checked the same way at build
 * time by embed_shaders.py):
 *
 *     #version <V> core                     (V: the context's GLSL version,
 *                                            400 on GL 4.0, 450 on GL 4.5)
 *     #define <permutation define> 1        (one per define)
 *     #line <L> 1    <part 1: tables.glsl, the shared tables>
 *     #line <L> 2    <part 2: common.glsl>
 *     #line <L> 3    <part 3: kernels/lang.h, the first optics kernel>
 *     ...            <the other kernels of src/optics/kernels, in order>
 *     #line <L> K    <part K: optics.glsl>
 *     ...            <the libraries the stage file names>
 *     #line <L> N    <part N, the stage file>
 *
 * Each marker sets the GLSL source string number to the part's index and
 * keeps the natural line numbering (L is the number the next line has
 * anyway). Mesa reports every location as "0:LINE(COL)" whatever the source
 * number, so a compiler message is mapped back through the parts' line
 * offsets: "0:123(5): error ..." becomes "kernels/entry.h:17:5: error ...".
 * The core parts (1 .. K) and their order are gl_core_parts of the generated
 * gl_shader_sources.h.
 */
#ifndef DROPREF_GL_SHADER_H
#define DROPREF_GL_SHADER_H

#include <epoxy/gl.h>

#include "dropref/dr_error.h"

/* One source file: its name (for messages) and its text. */
typedef struct gl_source_part {
    const char *name;
    const char *text;
} gl_source_part;

enum { GLSH_MAX_PARTS = 24, GLSH_MAX_STAGES = 6 };

typedef struct gl_stage_source {
    GLenum stage;     /* GL_VERTEX_SHADER, GL_TESS_CONTROL_SHADER, ... */
    const char *name; /* for messages; NULL: the last part's name */
    int part_count;   /* 1..GLSH_MAX_PARTS */
    gl_source_part parts[GLSH_MAX_PARTS];
} gl_stage_source;

typedef struct gl_program_desc {
    const gl_stage_source *stages;
    int stage_count; /* 1..GLSH_MAX_STAGES */
    /* Permutation defines: "NAME" becomes "#define NAME 1",
     * "NAME=VALUE" becomes "#define NAME VALUE". */
    const char *const *defines;
    int define_count;
    /* Optional transform feedback, set before linking: the captured
     * varyings and GL_INTERLEAVED_ATTRIBS or GL_SEPARATE_ATTRIBS
     * (0 means interleaved). */
    const char *const *tf_varyings;
    int tf_varying_count;
    GLenum tf_buffer_mode;
    /* The #version line's number; 0: the current context's GLSL version
     * (GL 4.0 → 400, 4.3 → 430, 4.5 → 450). The pipeline's shaders need
     * GLSL 4.00 only (embed_shaders.py checks them as #version 400 core). */
    int glsl_version;
} gl_program_desc;

/* Compiles and links the stages into *program (the current context's GLSL
 * version). On a compile error the
 * message names the stage, the FILE and LINE of the first error and quotes
 * the compiler's log with every location mapped back to "file:line:col".
 * Link errors name every stage of the program and quote the log. */
dr_status gl_program_build(const gl_stage_source *stages, int count,
                           const char *const *defines, int define_count,
                           GLuint *program, dr_error *err);

/* The same with transform-feedback varyings (see gl_program_desc). */
dr_status gl_program_build_desc(const gl_program_desc *desc, GLuint *program,
                                dr_error *err);

/* The standard assembly: the core parts (tables.glsl, common.glsl, the
 * optics kernels, optics.glsl) + [the libraries the stage file names on a
 * "// @libraries: a.glsl b.glsl" line] + `stage_file`, all looked up among
 * the embedded sources (gl_shader_sources.h), exactly as the build-time
 * check assembles them. stage == 0 takes the stage from the file's suffix
 * (.vert .tesc .tese .geom .frag .comp). Fails naming the file when it is
 * not embedded. */
dr_status gl_stage_from_file(GLenum stage, const char *stage_file,
                             gl_stage_source *out, dr_error *err);

/* The same assembly around a stage text that is not embedded (a test's
 * harness read from a file): `name` labels it in messages. `text` is
 * referenced, not copied. */
dr_status gl_stage_from_text(GLenum stage, const char *name, const char *text,
                             gl_stage_source *out, dr_error *err);

/* Adds one more part before the stage file (e.g. environment.glsl), which
 * stays last. Fails when the part is not embedded or the stage is full. */
dr_status gl_stage_insert_library(gl_stage_source *stage, const char *library_file,
                                  dr_error *err);

/* The stage for a file suffix ("x.frag" → GL_FRAGMENT_SHADER); 0 if none. */
GLenum gl_stage_for_file(const char *file_name);

/* The stage's name for messages: its name, else its last part's. */
const char *gl_stage_label(const gl_stage_source *s);

/* "vertex", "tessellation control", ...; never NULL. */
const char *gl_stage_name(GLenum stage);

/* Builds the assembled text of one stage into a malloc'ed string (what the
 * driver compiles), for debugging and tests; glsl_version as in
 * gl_program_desc. NULL on allocation failure. */
char *gl_stage_assemble(const gl_stage_source *stage, int glsl_version,
                        const char *const *defines, int define_count);

#endif
