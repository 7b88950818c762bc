/* fuzz_droplet_file.c — a droplet file (FUZZ_DROPLET_FORMAT "csv" or "f32"),
 * named by a scene's {"file": ...} as dropref reads it. */
#include "fuzz_common.h"

#include <stdio.h>

#ifndef FUZZ_DROPLET_FORMAT
#error "build with -DFUZZ_DROPLET_FORMAT=\"csv\" or \"f32\""
#endif

const char fuzz_target_name[] = "droplets_" FUZZ_DROPLET_FORMAT;
const char fuzz_target_place[] = "$.droplets";

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024], droplets[256], scene[4096];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("d." FUZZ_DROPLET_FORMAT, data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "$.droplets: cannot be written");
        return;
    }
    snprintf(droplets, sizeof droplets,
             "{\"file\": \"d.%s\", \"format\": \"%s\"}", FUZZ_DROPLET_FORMAT, FUZZ_DROPLET_FORMAT);
    fuzz_wrapper_scene(scene, sizeof scene, droplets, NULL, NULL);
    fuzz_load_scene_text(scene, out);
}
