/* fuzz_scene_json.c — a scene file, loaded with dr_scene_load as `dropref
 * render SCENE.json` loads it. Its directory holds small valid droplet,
 * mesh and image files (fuzz_common.c) that the scene may name. */
#include "fuzz_common.h"

#include <stdio.h>
#include <string.h>

const char fuzz_target_name[] = "scene_json";
const char fuzz_target_place[] = "scene.json";

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("scene.json", data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "scene.json: cannot be written");
        return;
    }
    dr_scene_load_desc limits = fuzz_scene_limits();
    out->status = dr_scene_load(path, &limits, &out->scene, &out->err);
}
