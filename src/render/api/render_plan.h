/* render_plan.h — the one render set-up every backend goes through.
 *
 * dr_render (src/backends/backends.c) fills the zero fields of a dr_render_desc with
 * their defaults and works out, once, what every backend must agree on: the
 * samples per pixel and seed (with the sampler's strata), the GL geometry,
 * the silhouette and hemisphere pole, the K layers and how many of them are shaded, the worker
 * threads, the camera's ray set-up. A backend renders from the plan and
 * builds its result from it (render_result.h), so the channels and the
 * metadata are the same decision for all of them.
 */
#ifndef DROPREF_RENDER_PLAN_H
#define DROPREF_RENDER_PLAN_H

#include "dropref/dr_camera.h"
#include "dropref/dr_gl.h"
#include "dropref/dr_render.h"
#include "dropref/dr_trace.h"
#include "render_sampler.h"

enum { RENDER_MAX_THREADS = 256, RENDER_MAX_ENTRY_ITERATIONS = 64 };

typedef struct render_plan {
    const dr_scene_data *scene;
    dr_backend backend;
    dr_gl_geometry gl_geometry; /* GL: what the draw pass rasterises (never _SCENE) */
    render_sampler sampler;    /* spp, seed, strata (docs/model.md §11) */
    dr_silhouette silhouette;  /* mode; pole toward the eye or −view axis (§3) */
    int layers;                /* K */
    int shaded_layers;         /* 1 with env_refraction on (τ' = 0, §9), else K */
    int refract_env;           /* env_refraction is on */
    int term_layers;           /* the image has the model's term layers */
    int threads;               /* CPU backends: worker threads, 1..RENDER_MAX_THREADS */
    int entry_iterations;      /* DR_ENTRY_EXACT, or K Newton steps on the quartic */
    dr_tracer_memory tracer_memory;
    dr_vec3 forward;           /* the camera's unit view direction */
    dr_camera_rays rays;       /* the camera's ray set-up, done once */
    void (*progress)(void *user, double fraction);
    void *progress_user;
    dr_progress_fn build_progress; /* dr_render_desc.build_progress */
    void *build_progress_user;
    /* NULL: every row; else render_rows_run renders the tiles it hands out
     * (dr_tile_source, render_tiles.c). */
    const dr_tile_source *tiles;
} render_plan;

/* The plan of one render. Fails (DR_ERR_INVALID, DR_ERR_UNSUPPORTED) on a
 * desc the backend cannot honour, naming the field and the scene. */
dr_status render_plan_make(const dr_render_desc *desc, render_plan *out, dr_error *err);

/* The primary ray through continuous image point (px, py) (pixel (i, j)
 * covers [i, i+1] × [j, j+1], row 0 at the top), clipped to the near and far
 * planes as GL clips: the camera ray of docs/scene.md. */
dr_ray render_primary_ray(const render_plan *plan, double px, double py);

/* View depth −z_view (docs/model.md §11 depth.Z) of the point at parameter
 * t along a primary ray `ray` (the far plane when t is not finite). */
double render_view_depth(const render_plan *plan, const dr_ray *ray, double t);

#endif
