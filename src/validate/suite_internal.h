/* suite_internal.h — what the files of src/validate share (not installed). */
#ifndef DROPREF_SUITE_INTERNAL_H
#define DROPREF_SUITE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_gl.h"
#include "dropref/dr_suite.h"

/* ---- backends (suite_backends.c) ----------------------------------------- */

/* A suite's backend: a render backend with its options fixed. */
typedef struct suite_backend {
    const char *name;
    dr_backend backend;
    dr_render_silhouette silhouette;
    int gl_exact_normal; /* DR_BACKEND_GL: the per-fragment sphere normal */
    dr_gl_geometry gl_geometry; /* DR_BACKEND_GL: what the draw pass rasterises */
} suite_backend;

/* The backend named `name`, or NULL. */
const suite_backend *suite_backend_find(const char *name);

/* Renders `scene` with b at spp samples per pixel (0: the scene's). */
dr_status suite_backend_render(const suite_backend *b, const dr_scene *scene, uint32_t spp,
                               dr_render_result **out, dr_error *err);

/* ---- a loaded suite (suite_parse.c) ---------------------------------------- */

typedef struct suite_case {
    char *name;
    char *description; /* NULL when the file gives none */
    char *scene_path; /* resolved against the suite's directory */
    const suite_backend *test, *reference;
    uint32_t spp; /* 0: the scene's */
    int expect_fail;
    dr_limit *limits; /* layer names point to dr_compare_known_layer_name() */
    size_t limit_count;
    double fail_abs; /* the comparison's fail (and warn) threshold */
} suite_case;

struct dr_suite {
    char *path;
    char *description; /* NULL when the file gives none */
    suite_case *cases;
    size_t case_count;
};

/* Parses the text of the suite file `path` into *suite (zeroed by the
 * caller; on failure what was filled is for dr_suite_destroy). */
dr_status suite_parse(const char *path, const char *text, size_t length, dr_suite *suite,
                      dr_error *err);

/* ---- a case's result (suite_run.c; the page reads it, suite_page.c) ------- */

struct dr_suite_result {
    size_t index; /* the case */
    char *name;
    char *test_label, *reference_label; /* the report points to them */
    int ran, expect_fail, passed;
    dr_error error; /* why it did not run */
    dr_compare_report *report;
    dr_verdict *verdict;
    /* the two images, kept until the result is destroyed (the page writes
     * them); NULL when the case did not run */
    dr_render_result *test, *reference;
    char **notes;
    size_t note_count;
};

#endif
