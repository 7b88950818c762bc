/* fuzz_common.h — what the fuzz targets share: a private directory for the
 * files an input becomes, the limits a fuzzed scene is loaded with, and the
 * finite-output property of accepted scenes. */
#ifndef DROPREF_FUZZ_COMMON_H
#define DROPREF_FUZZ_COMMON_H

#include <stddef.h>

#include "fuzz_target.h"

/* A directory of this process (created on first use, removed at exit)
 * holding small valid helper files a fuzzed scene may name: d.csv, d.f32,
 * m.obj, e.exr. */
const char *fuzz_dir(void);

/* Writes size bytes to fuzz_dir()/name; returns 1 on success and the full
 * path in path. */
int fuzz_write(const char *name, const void *data, size_t size, char *path, size_t path_size);

/* The limits every fuzzed scene is loaded with: small enough that an input
 * cannot make a run slow or large by asking (10^5 droplets, 256 MiB, 2^24
 * pixel-layers), the same code paths as the defaults. */
dr_scene_load_desc fuzz_scene_limits(void);

/* Loads a scene from text (base directory fuzz_dir(), name "fuzz.json")
 * into out: status, message, scene. */
void fuzz_load_scene_text(const char *json, fuzz_outcome *out);

/* The property every accepted scene must have: rendered by the model at 1
 * sample per pixel, every channel of every pixel is finite, or the render
 * fails for a reason it names (an environment image it refuses, ...) —
 * never by overflowing (DR_ERR_NONFINITE). Scenes too large to render quickly (more than 4096
 * pixels or 10^4 droplets) are not rendered; *rendered says whether it
 * was. Returns 1 when the property holds, else 0 with the reason in err. */
int fuzz_scene_renders_finite(const dr_scene *scene, int *rendered, dr_error *err);

/* A wrapper scene of 8x8 pixels whose `droplets`, `objects` or
 * `environment` value is the given JSON text (NULL: a default). */
void fuzz_wrapper_scene(char *out, size_t size, const char *droplets, const char *objects,
                        const char *environment);

#endif
