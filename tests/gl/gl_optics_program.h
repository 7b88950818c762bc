/* gl_optics_program.h — what the gl_optics tests (test_gl_optics_*.c)
 * share: every function of src/gl/shaders/optics.glsl runs in a compute
 * shader (tests/gl/optics_harness.comp, picked by its FN_ id) on dense
 * sweeps of inputs, against the C oracle (dr_optics.h).
 *
 * The inputs are rounded to float first; the oracle is evaluated in double
 * on exactly those float values, so the measured differences are the
 * float port's own. For every quantity the test prints the largest absolute
 * and relative difference and the input where it occurs, and holds it to a
 * threshold stated below. Discrete outcomes (path counts, TIR, LOD levels)
 * must agree except within a stated band around their decision boundaries,
 * where a float rounding may legitimately flip them; those cases are
 * counted and reported.
 */
#ifndef DROPREF_TEST_GL_OPTICS_PROGRAM_H
#define DROPREF_TEST_GL_OPTICS_PROGRAM_H

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "gl_context.h"
#include "gl_shader.h"
#include "gl_shader_sources.h"
#include "gl_harness.h"
#include "gl_test_util.h"
#include "harness.h"

#ifndef DROPREF_GL_TEST_DIR
#define DROPREF_GL_TEST_DIR "."
#endif

enum {
    FN_FRESNEL = 0, FN_REFRACT, FN_VIEW_CHORD, FN_ENTRY_SOLVE, FN_ENTRY_PIECES,
    FN_TABLE1, FN_LOBES, FN_HEMISPHERE, FN_LOD, FN_LEVELS
};

static const double pi = DR_PI;
static const double indices[] = {1.0001, 1.33, 1.5, 1.9, 2.0, 4.0};
enum { INDEX_COUNT = sizeof indices / sizeof indices[0] };

/* Two float ulps, relative. */
static const double two_ulp = 2.0 * 0x1.0p-24;

/* One part of a test: sweeps run on the harness program. */
typedef void (*gl_optics_part)(GLuint program);

/* The probe (a GL 4.3 context, gl_test_util.h), the harness program built
 * from tables.glsl, common.glsl, optics.glsl and optics_harness.comp, then
 * each part on it. Returns the exit status. */
static inline int gl_optics_main(const char *test_name, const gl_optics_part *parts,
                                 size_t part_count)
{
    gl_context *ctx = gtu_context_or_skip(test_name, 4, 3, 0);
    char *harness = gtu_read_text(DROPREF_GL_TEST_DIR "/optics_harness.comp");
    if (!harness) {
        gl_context_destroy(ctx);
        th_check(0, "the harness shader could not be read");
        return th_finish(test_name);
    }
    gl_stage_source stage = {0};
    stage.stage = GL_COMPUTE_SHADER;
    stage.name = "optics_harness.comp";
    stage.part_count = 4;
    stage.parts[0].name = "tables.glsl";
    stage.parts[0].text = gl_src_tables;
    stage.parts[1].name = "common.glsl";
    stage.parts[1].text = gl_src_common;
    stage.parts[2].name = "optics.glsl";
    stage.parts[2].text = gl_src_optics;
    stage.parts[3].name = "optics_harness.comp";
    stage.parts[3].text = harness;
    GLuint program = 0;
    dr_error err = {0};
    if (!th_check(gl_program_build(&stage, 1, NULL, 0, &program, &err) == DR_OK,
                  "building the harness: %s", err.message)) {
        free(harness);
        gl_context_destroy(ctx);
        return th_finish(test_name);
    }
    for (size_t i = 0; i < part_count; i++)
        parts[i](program);
    glDeleteProgram(program);
    free(harness);
    gl_context_destroy(ctx);
    return th_finish(test_name);
}

#endif
