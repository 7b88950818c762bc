/* suite_backends.c — the backends a suite names, each a render call with
 * its options fixed (dr_suite.h lists them). The one place that knows how
 * a backend name becomes a render. */
#include <string.h>

#include "dropref/dr_gl.h"
#include "suite_internal.h"

/* The tessellated GL rows draw hemispheres, the model rows name their
 * outline; the plain "gl" has the paper's interpolated normals,
 * "gl-exact-normal" the per-fragment sphere normal (docs/model.md §12):
 * what is left of the difference then is the outline and float arithmetic;
 * "gl-impostor" draws ray-cast sphere impostors, the scene's outline with
 * the exact normal: float arithmetic only; "physical" is what physics says
 * (path traced exact spheres, dr_physical.h) at the case's spp, its
 * variance layer there for the z-test (docs/suite.md). */
static const suite_backend backends[] = {
    {"gl", DR_BACKEND_GL, DR_RENDER_SILHOUETTE_HEMISPHERE, 0, DR_GL_GEOMETRY_TESSELLATION},
    {"gl-exact-normal", DR_BACKEND_GL, DR_RENDER_SILHOUETTE_HEMISPHERE, 1,
     DR_GL_GEOMETRY_TESSELLATION},
    {"gl-impostor", DR_BACKEND_GL, DR_RENDER_SILHOUETTE_SCENE, 0, DR_GL_GEOMETRY_IMPOSTOR},
    {"model", DR_BACKEND_MODEL, DR_RENDER_SILHOUETTE_HEMISPHERE, 0, DR_GL_GEOMETRY_SCENE},
    {"model-exact", DR_BACKEND_MODEL, DR_RENDER_SILHOUETTE_EXACT, 0, DR_GL_GEOMETRY_SCENE},
    {"physical", DR_BACKEND_PHYSICAL, DR_RENDER_SILHOUETTE_EXACT, 0, DR_GL_GEOMETRY_SCENE},
};
enum { BACKEND_COUNT = sizeof backends / sizeof backends[0] };

dr_status suite_backend_render(const suite_backend *b, const dr_scene *scene, uint32_t spp,
                               dr_render_result **out, dr_error *err)
{
    dr_gl_options gl = {0};
    gl.exact_normal = b->gl_exact_normal;
    gl.geometry = b->gl_geometry;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = b->backend;
    desc.spp = spp;
    desc.silhouette = b->silhouette;
    if (b->backend == DR_BACKEND_GL)
        desc.gl = &gl;
    return dr_render(&desc, out, err);
}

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
