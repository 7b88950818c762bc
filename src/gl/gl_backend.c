/* gl_backend.c — the GL backend's entry in the registry: its options, what
 * it draws with them, its render and its statistics. */
#include <stdio.h>

#include "backend.h"
#include "pipeline_internal.h"

/* The rows of the option table below, in order. */
enum { OPT_GEOMETRY, OPT_NO_CULL, OPT_NO_CASCADE, OPT_EXACT_NORMAL, OPT_DEBUG, OPT_COUNT };

/* The choice words of OPT_GEOMETRY, in the order of gl_geometry. */
static const dr_backend_option options[OPT_COUNT] = {
    [OPT_GEOMETRY] = {"geometry", DR_OPTION_CHOICE, "scene|tessellation|impostor", 0, 0, "scene",
                      "what the draw pass rasterises per droplet: the paper's\n"
                      "tessellated cap, or a quad ray-cast against the sphere;\n"
                      "scene: the scene's render.gl_geometry"},
    [OPT_NO_CULL] = {"no_cull", DR_OPTION_FLAG, NULL, 0, 1, "0",
                     "draw every droplet (no culling pass)"},
    [OPT_NO_CASCADE] = {"no_cascade", DR_OPTION_FLAG, NULL, 0, 1, "0",
                        "no cascade culling between layers"},
    [OPT_EXACT_NORMAL] = {"exact_normal", DR_OPTION_FLAG, NULL, 0, 1, "0",
                          "the normal from the view ray and the sphere instead of\n"
                          "the interpolated hemisphere offset"},
    [OPT_DEBUG] = {"debug", DR_OPTION_FLAG, NULL, 0, 1, "0", "a KHR_debug context"},
};

const char *gl_geometry_name(gl_geometry geometry)
{
    switch (geometry) {
    case GL_GEOMETRY_TESSELLATION: return "tessellation";
    case GL_GEOMETRY_IMPOSTOR: return "impostor";
    case GL_GEOMETRY_SCENE: break;
    }
    return NULL;
}

static dr_status gl_resolve(const dr_scene_data *s, backend_values *v, backend_outlines *outlines,
                            dr_error *err)
{
    (void)err;
    if ((int)v->v[OPT_GEOMETRY] == GL_GEOMETRY_SCENE)
        v->v[OPT_GEOMETRY] = s->render.gl_geometry == DR_SCENE_GL_IMPOSTOR
                                 ? GL_GEOMETRY_IMPOSTOR
                                 : GL_GEOMETRY_TESSELLATION;
    /* The tessellation draws hemispheres; the impostor meets every view
     * ray with the sphere, so it draws either outline (docs/model.md §12). */
    outlines->hemisphere = 1;
    outlines->exact = (int)v->v[OPT_GEOMETRY] == GL_GEOMETRY_IMPOSTOR;
    return DR_OK;
}

gl_options gl_plan_options(const render_plan *plan)
{
    const backend_values *v = &plan->options;
    gl_options o;
    o.geometry = (gl_geometry)(int)v->v[OPT_GEOMETRY];
    o.no_cull = v->v[OPT_NO_CULL] != 0.0;
    o.no_cascade = v->v[OPT_NO_CASCADE] != 0.0;
    o.exact_normal = v->v[OPT_EXACT_NORMAL] != 0.0;
    o.debug = v->v[OPT_DEBUG] != 0.0;
    return o;
}

static dr_status gl_render(const render_plan *plan, dr_image **out, dr_stats *stats,
                           dr_error *err)
{
    gl_options o = gl_plan_options(plan);
    gl_stats g;
    dr_status st = pl_render(plan, &o, NULL, out, &g, err);
    if (st == DR_OK && stats && (st = gl_stats_export(&g, stats, err)) != DR_OK) {
        dr_image_destroy(*out);
        *out = NULL;
    }
    return st;
}

const backend_ops gl_backend = {
    .info = {
        .name = "gl",
        .summary = "the paper's OpenGL 4 pipeline, headless (docs/model.md §12), in float",
        .caps = DR_BACKEND_CAP_EXACT_OUTLINE | DR_BACKEND_CAP_HEMISPHERE_OUTLINE |
                DR_BACKEND_CAP_OUTLINE_BY_OPTION | DR_BACKEND_CAP_ENTRY_SOLVE |
                DR_BACKEND_CAP_GL,
        .layers = render_term_layers,
        .layer_count = DR_TERM_COUNT,
        .options = options,
        .option_count = OPT_COUNT,
    },
    .resolve = gl_resolve,
    .render = gl_render,
};
