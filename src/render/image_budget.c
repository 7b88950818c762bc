/* image_budget.c — see image_budget.h. A 16384 x 16384 image with 8 layers
 * passes the scene's pixel-layer limit yet needs tens of gigabytes of float
 * planes; this refuses it with the numbers before a single plane is
 * allocated. */
#include "image_budget.h"

size_t render_memory_left(const dr_scene_data *s)
{
    return s->max_memory_bytes > s->memory_bytes ? s->max_memory_bytes - s->memory_bytes : 1;
}

dr_status render_image_budget(const dr_scene_data *s, size_t float_planes, const char *backend,
                              dr_error *err)
{
    size_t pixels = (size_t)s->camera.width * (size_t)s->camera.height;
    size_t left = s->max_memory_bytes > s->memory_bytes ? s->max_memory_bytes - s->memory_bytes
                                                        : 0;
    size_t per_plane = pixels * sizeof(float); /* width, height <= 65536: no overflow */
    if (float_planes == 0 || per_plane == 0 || float_planes <= left / per_plane)
        return DR_OK;
    return dr_error_set(err, DR_ERR_NOMEM,
                        "%s: the %s backend's image needs %zu float planes of %ux%u pixels = "
                        "%.0f bytes, more than the %zu bytes the droplets and meshes (%zu bytes) "
                        "left of the memory limit of %zu bytes "
                        "(dr_scene_load_desc.max_memory_bytes)",
                        s->name, backend, float_planes, (unsigned)s->camera.width,
                        (unsigned)s->camera.height, (double)float_planes * (double)per_plane,
                        left, s->memory_bytes, s->max_memory_bytes);
}
