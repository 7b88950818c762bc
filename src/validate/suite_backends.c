/* suite_backends.c — the backends a suite names, each a render call with
 * its options fixed (dr_suite.h lists them). The one place that knows how
 * a backend name becomes a render. */
#include <string.h>

#include "dropref/dr_gl.h"
#include "suite_internal.h"

static dr_status render_model(const dr_scene *scene, uint32_t spp,
                              dr_render_silhouette silhouette, dr_render_result **out,
                              dr_error *err)
{
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.spp = spp;
    desc.silhouette = silhouette;
    return dr_render(&desc, out, err);
}

static dr_status render_model_hemisphere(const dr_scene *scene, uint32_t spp,
                                         dr_render_result **out, dr_error *err)
{
    return render_model(scene, spp, DR_RENDER_SILHOUETTE_HEMISPHERE, out, err);
}

static dr_status render_model_exact(const dr_scene *scene, uint32_t spp,
                                    dr_render_result **out, dr_error *err)
{
    return render_model(scene, spp, DR_RENDER_SILHOUETTE_EXACT, out, err);
}

static dr_status render_gl_with(const dr_scene *scene, uint32_t spp, int exact_normal,
                                dr_render_result **out, dr_error *err)
{
    dr_gl_render_desc desc = {0};
    desc.scene = scene;
    desc.spp = spp;
    desc.silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
    desc.exact_normal = exact_normal;
    return dr_gl_render(&desc, out, err);
}

static dr_status render_gl(const dr_scene *scene, uint32_t spp, dr_render_result **out,
                           dr_error *err)
{
    return render_gl_with(scene, spp, 0, out, err);
}

/* The GL path with the per-fragment sphere normal (docs/model.md §12): what
 * is left of the difference is the outline and float arithmetic. */
static dr_status render_gl_exact_normal(const dr_scene *scene, uint32_t spp,
                                        dr_render_result **out, dr_error *err)
{
    return render_gl_with(scene, spp, 1, out, err);
}

static const suite_backend backends[] = {
    {"gl", render_gl},
    {"gl-exact-normal", render_gl_exact_normal},
    {"model", render_model_hemisphere},
    {"model-exact", render_model_exact},
};
enum { BACKEND_COUNT = sizeof backends / sizeof backends[0] };

size_t dr_suite_backend_count(void) { return BACKEND_COUNT; }

const char *dr_suite_backend_name(size_t index)
{
    return index < BACKEND_COUNT ? backends[index].name : NULL;
}

const suite_backend *suite_backend_find(const char *name)
{
    for (size_t i = 0; name && i < BACKEND_COUNT; i++)
        if (strcmp(backends[i].name, name) == 0)
            return &backends[i];
    return NULL;
}
