/* fuzz_env_image.c — an environment image (FUZZ_IMAGE_EXT "exr", "hdr" or
 * "png") as the renderers load it: render_env_init on a lat-long scene
 * (the project's EXR reader, OpenImageIO for the rest), then, when the image
 * is square, on a cube map of six such faces. An accepted image's scene
 * goes on to the finite-output property. */
#include "fuzz_common.h"

#include <math.h>
#include <stdio.h>

#include "render_env.h"
#include "image_budget.h"

#ifndef FUZZ_IMAGE_EXT
#error "build with -DFUZZ_IMAGE_EXT=\"exr\", \"hdr\" or \"png\""
#endif

const char fuzz_target_name[] = "env_" FUZZ_IMAGE_EXT;
const char fuzz_target_place[] = "$.environment.";

/* Loads a wrapper scene with `environment` and its images; 1 when both
 * succeed (out then holds the scene). */
static int load_environment(const char *environment, fuzz_outcome *out)
{
    char scene[4096];
    fuzz_wrapper_scene(scene, sizeof scene, NULL, NULL, environment);
    fuzz_load_scene_text(scene, out);
    if (out->status != DR_OK)
        return 0;
    const dr_scene_data *s = dr_scene_get(out->scene);
    render_env env;
    out->status = render_env_init(&env, &s->environment, render_memory_left(s), &out->err);
    if (out->status != DR_OK) {
        dr_scene_destroy(out->scene);
        out->scene = NULL;
        return 0;
    }
    /* A few lookups over the sphere of directions, as the shaders make. */
    int square = env.type == DR_ENVIRONMENT_LATLONG && env.latlong.width == env.latlong.height;
    for (int i = 0; i < 64; i++) {
        double z = -1.0 + (i + 0.5) / 32.0, a = 2.399963 * i, r = sqrt(1.0 - z * z);
        dr_vec3 d = {r * cos(a), z, r * sin(a)};
        dr_rgb c = dr_environment_lookup(&env, d);
        if (!isfinite(c.r) || !isfinite(c.g) || !isfinite(c.b)) {
            out->status = dr_error_set(&out->err, DR_ERR_INVALID,
                                       "$.environment.: a lookup gave a non-finite radiance");
            break;
        }
    }
    render_env_release(&env);
    return out->status == DR_OK ? 1 + square : 0;
}

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("e." FUZZ_IMAGE_EXT, data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "$.environment.: cannot be written");
        return;
    }
    int loaded = load_environment("{\"type\": \"latlong\", \"path\": \"e." FUZZ_IMAGE_EXT "\"}", out);
    if (loaded == 2) { /* square: the same image as the six faces of a cube */
        dr_scene_destroy(out->scene);
        out->scene = NULL;
        load_environment("{\"type\": \"cubemap\", \"faces\": {"
                         "\"px\": \"e." FUZZ_IMAGE_EXT "\", \"nx\": \"e." FUZZ_IMAGE_EXT "\", "
                         "\"py\": \"e." FUZZ_IMAGE_EXT "\", \"ny\": \"e." FUZZ_IMAGE_EXT "\", "
                         "\"pz\": \"e." FUZZ_IMAGE_EXT "\", \"nz\": \"e." FUZZ_IMAGE_EXT "\"}}",
                         out);
    }
}
