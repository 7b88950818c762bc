/* dr_backend.h — the backends dr_render can draw a scene with, what each
 * can do and the options it takes: one registry, read by the CLI, the
 * suites, the MPI layer and the report alike.
 *
 *     for (size_t i = 0; i < dr_backend_count(); i++) {
 *         const dr_backend_info *b = dr_backend_at(i);
 *         printf("%s: %s\n", b->name, b->summary);
 *         for (size_t k = 0; k < b->option_count; k++)
 *             printf("  %s (default %s)\n", b->options[k].key, b->options[k].default_value);
 *     }
 *
 * A backend is chosen by name (dr_render_desc.backend) and given its options
 * as text, "key=value" pairs separated by commas (dr_render_desc.options):
 *
 *     "geometry=impostor,no_cull"          (the gl backend)
 *     "target_noise=0.02,polarization=sp"  (the physical backend)
 *
 * A flag may be written "key" (on), "key=1"/"key=on" or "key=0"/"key=off";
 * an integer or a real must lie in [min, max]; a choice is one of the words
 * of `choices`. Keys not given take default_value. A key the backend does
 * not know, a value outside its domain or a repeated key is refused with
 * DR_ERR_INVALID naming the key, the backend and what it takes.
 */
#ifndef DROPREF_DR_BACKEND_H
#define DROPREF_DR_BACKEND_H

#include <stddef.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_option_type {
    DR_OPTION_FLAG = 0,   /* on or off */
    DR_OPTION_INT = 1,    /* an integer in [min, max] */
    DR_OPTION_REAL = 2,   /* a finite real in [min, max] */
    DR_OPTION_CHOICE = 3  /* one word of `choices` */
} dr_option_type;

/* "flag", "int", "real", "choice"; NULL out of range. */
const char *dr_option_type_name(dr_option_type type);

typedef struct dr_backend_option {
    const char *key;            /* "geometry"; the CLI's flag is "--" + key with '_' as '-' */
    dr_option_type type;
    const char *choices;        /* DR_OPTION_CHOICE: the words, '|'-separated; else NULL */
    double min, max;            /* DR_OPTION_INT, DR_OPTION_REAL: the closed domain */
    const char *default_value;  /* as text, in the domain */
    const char *help;           /* one or more lines, '\n'-separated */
} dr_backend_option;

/* What a backend can do (dr_backend_info.caps). */
enum {
    /* Renders rows on the CPU: takes threads (dr_render_desc.threads),
     * tiles (dr_tile_source, so renders spread over MPI ranks) and the
     * tracer's memory choice. */
    DR_BACKEND_CAP_ROWS = 1u << 0,
    /* Draws the exact sphere outline (docs/model.md §3) — with some options
     * only, when DR_BACKEND_CAP_OUTLINE_BY_OPTION is set. */
    DR_BACKEND_CAP_EXACT_OUTLINE = 1u << 1,
    /* Draws the hemisphere outline (docs/model.md §3), the same way. */
    DR_BACKEND_CAP_HEMISPHERE_OUTLINE = 1u << 2,
    /* Which outlines it draws depends on its options (the GL backend's
     * tessellation draws hemispheres, its impostors both). */
    DR_BACKEND_CAP_OUTLINE_BY_OPTION = 1u << 3,
    /* Honours dr_render_desc.entry_iterations (the method's entry solve). */
    DR_BACKEND_CAP_ENTRY_SOLVE = 1u << 4,
    /* Runs on a GPU through OpenGL 4 (fails with DR_ERR_UNSUPPORTED where no
     * context can be made). */
    DR_BACKEND_CAP_GL = 1u << 5
};

typedef struct dr_backend_info {
    const char *name;     /* "model", "gl", "physical" */
    const char *summary;  /* one line */
    unsigned caps;        /* DR_BACKEND_CAP_* */
    /* The radiance layers of its image (<layer>.R/G/B), which sum to the
     * beauty: the model's terms (docs/model.md §8–§9) or the path classes
     * (§13). */
    const char *const *layers;
    size_t layer_count;
    const dr_backend_option *options;
    size_t option_count;
} dr_backend_info;

/* The registered backends, the default ("model") first. */
size_t dr_backend_count(void);
/* NULL out of range. */
const dr_backend_info *dr_backend_at(size_t index);
/* The backend called `name`; NULL or "" is the default. Fails with
 * DR_ERR_INVALID naming the known backends. */
dr_status dr_backend_find(const char *name, const dr_backend_info **out, dr_error *err);
/* The option `key` of backend b; NULL when it has none. */
const dr_backend_option *dr_backend_option_find(const dr_backend_info *b, const char *key);

/* Checks one value of option o ("1", "impostor", ...; NULL for a flag given
 * bare); DR_ERR_INVALID "expected <what o takes>, got '<value>'" otherwise. */
dr_status dr_backend_option_check_value(const dr_backend_option *o, const char *value,
                                        dr_error *err);
/* What option o takes, in words ("an integer in [1, 8]", "one of scene,
 * tessellation, impostor", "on or off (1/0)"). */
void dr_backend_option_describe(const dr_backend_option *o, char *out, size_t size);

/* Checks an option text against backend b (as dr_render does); DR_OK when
 * every pair is known and in its domain. */
dr_status dr_backend_options_check(const dr_backend_info *b, const char *options,
                                   dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
