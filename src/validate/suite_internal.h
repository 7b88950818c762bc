/* suite_internal.h — what the files of src/validate share (not installed). */
#ifndef DROPREF_SUITE_INTERNAL_H
#define DROPREF_SUITE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_suite.h"

/* ---- backends (suite_backends.c) ----------------------------------------- */

/* A suite's backend: a registered backend with its options and outline
 * fixed (suite_backends.c). */
typedef struct suite_backend {
    char name[128];                  /* as the suite names it */
    const dr_backend_info *backend;
    char options[256];               /* the backend's own, "key=value,..." */
    dr_render_silhouette silhouette; /* SCENE unless the spec sets it */
} suite_backend;

/* Parses a backend spec ("gl", "gl-impostor", "model:silhouette=exact",
 * "physical:target_noise=0.05"); 0 with the reason in why when it names no
 * backend, an unknown option or a value outside its domain. */
int suite_backend_parse(const char *spec, suite_backend *out, char *why, size_t why_size);

/* Renders `scene` with b at spp samples per pixel (0: the scene's). */
dr_status suite_backend_render(const suite_backend *b, const dr_scene *scene, uint32_t spp,
                               dr_image **out, dr_error *err);

/* ---- a loaded suite (suite_parse.c) ---------------------------------------- */

typedef struct suite_case {
    char *name;
    char *description; /* NULL when the file gives none */
    char *scene_path; /* resolved against the suite's directory */
    suite_backend test, reference;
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
    dr_image *test, *reference;
    char **notes;
    size_t note_count;
};

#endif
