/* optics_harness.h — what the tests of the optics kernels in GLSL share
 * (test_gl_optics.c, test_gl_entry.c, test_gl_lod.c): the functions of
 * optics_harness.comp, the indices swept, and building the harness. */
#ifndef DROPREF_OPTICS_HARNESS_H
#define DROPREF_OPTICS_HARNESS_H

#include "gl_harness.h"
#include "gl_shader.h"
#include "gl_test_util.h"

#ifndef DROPREF_GL_TEST_DIR
#define DROPREF_GL_TEST_DIR "."
#endif

/* u_function of optics_harness.comp. */
enum {
    FN_FRESNEL = 0, FN_REFRACT, FN_VIEW_CHORD, FN_ENTRY_SOLVE, FN_ENTRY_PIECES,
    FN_TABLE1, FN_LOBES, FN_HEMISPHERE, FN_LOD, FN_LEVELS, FN_ROOT
};

static const double pi = DR_PI;
static const double indices[] = {1.0001, 1.33, 1.5, 1.9, 2.0, 4.0};
enum { INDEX_COUNT = sizeof indices / sizeof indices[0] };

/* Two float ulps, relative. */
static const double two_ulp = 2.0 * 0x1.0p-24;

/* optics_harness.comp after the core parts (the kernels, optics.glsl),
 * compiled and linked; 0 (a failed check) when it cannot be. */
static inline GLuint optics_harness_program(void)
{
    char *text = gtu_read_text(DROPREF_GL_TEST_DIR "/optics_harness.comp");
    if (!th_check(text != NULL, "the harness shader could not be read"))
        return 0;
    gl_stage_source stage;
    GLuint program = 0;
    dr_error err = {0};
    if (th_check(gl_stage_from_text(GL_COMPUTE_SHADER, "optics_harness.comp", text, &stage,
                                    &err) == DR_OK,
                 "assembling the harness: %s", err.message))
        th_check(gl_program_build(&stage, 1, NULL, 0, &program, &err) == DR_OK,
                 "building the harness: %s", err.message);
    free(text);
    return program;
}

#endif
