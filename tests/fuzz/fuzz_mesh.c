/* fuzz_mesh.c — a mesh file (FUZZ_MESH_EXT "obj", "ply" or "stl") named by
 * a scene object {"type": "mesh", "path": ...}: the header checks and
 * assimp, exactly as dropref calls them. */
#include "fuzz_common.h"

#include <stdio.h>

#ifndef FUZZ_MESH_EXT
#error "build with -DFUZZ_MESH_EXT=\"obj\", \"ply\" or \"stl\""
#endif

const char fuzz_target_name[] = "mesh_" FUZZ_MESH_EXT;
const char fuzz_target_place[] = "$.objects[0]";

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024], objects[256], scene[4096];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("m." FUZZ_MESH_EXT, data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "$.objects[0]: cannot be written");
        return;
    }
    snprintf(objects, sizeof objects,
             "[{\"type\": \"mesh\", \"path\": \"m.%s\", \"albedo\": [0.5, 0.5, 0.5]}]",
             FUZZ_MESH_EXT);
    fuzz_wrapper_scene(scene, sizeof scene, NULL, objects, NULL);
    fuzz_load_scene_text(scene, out);
}
