/* backend.h — what a backend is to the render set-up (not installed).
 *
 * A backend is one `backend_ops` value: its public description (name,
 * capabilities, the option table of dr_backend.h), how its options resolve
 * against a scene, and its render. Adding a backend:
 *   1. a folder src/NAME/ with the backend and a meson.build that appends
 *      its dependency to `backend_deps` (see src/model/meson.build);
 *   2. one line BACKEND(NAME_backend) in src/backends/registry.def;
 *   3. one line subdir('NAME') in src/meson.build.
 * The CLI flags, the suites' backend specs, the MPI agreement, `dropref
 * backends --json` and the conformance test (tests/backends) follow from the
 * registry. A CPU backend renders through the CPU shell (cpu_shell.h) and
 * writes only its per-sample function.
 */
#ifndef DROPREF_RENDER_BACKEND_H
#define DROPREF_RENDER_BACKEND_H

#include "dropref/dr_backend.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_stats.h"

enum { BACKEND_MAX_OPTIONS = 16, BACKEND_OPTIONS_TEXT_SIZE = 1024 };

/* A backend's option values, in the order of its table (info.options[i]):
 * a flag 0 or 1, an integer, a real, a choice's index into its words. */
typedef struct backend_values {
    double v[BACKEND_MAX_OPTIONS];
} backend_values;

/* What a backend draws once its options and the scene are known. */
typedef struct backend_outlines {
    int exact, hemisphere;
} backend_outlines;

typedef struct render_plan render_plan;

typedef struct backend_ops {
    dr_backend_info info;
    /* Settles what depends on the scene (a "scene" choice becomes the
     * scene's value), refuses combinations no single option can judge, and
     * says which outlines the backend draws with these values. NULL: the
     * values stand as parsed, the outlines are info.caps'. The message names
     * the scene and the options. */
    dr_status (*resolve)(const dr_scene_data *scene, backend_values *values,
                         backend_outlines *outlines, dr_error *err);
    /* Renders the plan (plan->options holds the resolved values). Fills
     * *out (render_result_create) and, when stats is not NULL, the
     * backend's own entries; the render set-up adds the common ones and
     * checks that every value is finite. */
    dr_status (*render)(const render_plan *plan, dr_image **out, dr_stats *stats,
                        dr_error *err);
} backend_ops;

/* The registry (src/backends/registry.c): the backends in order, the
 * default first. */
size_t backend_registry_count(void);
const backend_ops *backend_registry_at(size_t index);
/* The backend of `info` (one of the registry's); NULL otherwise. */
const backend_ops *backend_registry_ops(const dr_backend_info *info);

/* Parses an option text ("key=value,key", dr_backend.h) for backend b into
 * values, defaults first. DR_ERR_INVALID naming the key and what it takes. */
dr_status backend_values_parse(const dr_backend_info *b, const char *text, backend_values *out,
                               dr_error *err);
/* The canonical text of values: every option of b, in table order,
 * "key=value" joined by commas (a flag as 0/1, a real with 17 significant
 * digits, a choice as its word). */
void backend_values_format(const dr_backend_info *b, const backend_values *values, char *out,
                           size_t size);
/* The word of choice option `index` with value `value` (out of range: "?"),
 * copied into buf. */
const char *backend_choice_word(const dr_backend_option *o, int value, char *buf, size_t size);

#endif
