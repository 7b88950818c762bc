/* render_test_util.h — rendering a JSON scene string in a test. */
#ifndef DROPREF_TEST_RENDER_UTIL_H
#define DROPREF_TEST_RENDER_UTIL_H

#include <stdio.h>
#include <stdlib.h>

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"

/* Renders `json`; exits the test on failure (a broken set-up is not a
 * measurement). */
static inline dr_image *rt_render(const char *json, int threads, dr_render_silhouette sil)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (dr_scene_from_string(json, "test-scene", NULL, NULL, &scene, &err) != DR_OK) {
        printf("FAIL: scene rejected: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = threads;
    desc.silhouette = sil;
    dr_image *r = NULL;
    if (dr_render(&desc, &r, &err) != DR_OK) {
        printf("FAIL: render failed: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    dr_scene_destroy(scene);
    return r;
}

static inline const float *rt_channel(const dr_image *r, const char *name)
{
    const float *c = dr_image_channel(r, name);
    if (!c) {
        printf("FAIL: no channel %s\n", name);
        exit(EXIT_FAILURE);
    }
    return c;
}

#endif
