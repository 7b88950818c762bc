/* render_tracer.c — a scene's droplets and meshes into one dr_tracer. */
#include <stdlib.h>

#include "render_tracer.h"

dr_status render_tracer_build(const render_plan *plan, dr_tracer **tracer, dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    dr_mesh *meshes = NULL;
    if (s->object_count) {
        meshes = malloc(s->object_count * sizeof *meshes);
        if (!meshes)
            return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for %zu meshes", s->name,
                                s->object_count);
        for (size_t i = 0; i < s->object_count; i++)
            meshes[i] = s->objects[i].mesh;
    }
    dr_tracer_desc td = {0};
    td.droplets = s->droplets;
    td.droplet_count = s->droplet_count;
    td.meshes = meshes;
    td.mesh_count = s->object_count;
    td.borrow_droplets = 1;
    td.cluster = plan->tracer_memory == DR_TRACER_MEMORY_SMALL ? 4 : 1;
    /* The BVH builds report through the render's own callback. */
    td.progress = plan->progress;
    td.progress_user = plan->progress_user;
    dr_status st = dr_tracer_create(&td, tracer, err);
    free(meshes); /* the tracer keeps its own copy */
    if (st != DR_OK)
        dr_error_prefix(err, "%s", s->name);
    return st;
}

dr_status render_tracer_check(const render_plan *plan, const dr_tracer *tracer,
                              const char *backend, dr_error *err)
{
    dr_status st = dr_tracer_check_rays(tracer, err);
    if (st != DR_OK)
        dr_error_prefix(err, "%s: %s backend", plan->scene->name, backend);
    return st;
}
