/* render_plan.c — the one render set-up: a dr_render_desc's defaults filled
 * in one place, then every decision the backends share made once. */
/* sched_getaffinity and CPU_COUNT are GNU extensions. */
#define _GNU_SOURCE
#include "render_plan.h"

#include <math.h>
#include <sched.h>
#include <unistd.h>

#include "dropref/dr_optics.h"

/* What each backend can draw (docs/model.md §3, §12, §13): the model both
 * outlines; the GL path's tessellation the hemisphere only, its impostor
 * (which meets every view ray with the sphere) both; physics the exact
 * sphere only. */
typedef struct outlines {
    int exact, hemisphere;
} outlines;

static const outlines silhouettes[DR_BACKEND_COUNT] = {
    [DR_BACKEND_MODEL] = {1, 1},
    [DR_BACKEND_GL] = {0, 1},
    [DR_BACKEND_PHYSICAL] = {1, 0},
};
static const outlines gl_impostor_silhouettes = {1, 1};

/* The GL geometry: the request, else the scene's render.gl_geometry. */
static dr_status resolve_gl_geometry(const dr_render_desc *desc, const dr_scene_data *s,
                                     dr_gl_geometry *out, dr_error *err)
{
    dr_gl_geometry g = desc->gl ? desc->gl->geometry : DR_GL_GEOMETRY_SCENE;
    if (g == DR_GL_GEOMETRY_SCENE)
        g = s->render.gl_geometry == DR_SCENE_GL_IMPOSTOR ? DR_GL_GEOMETRY_IMPOSTOR
                                                           : DR_GL_GEOMETRY_TESSELLATION;
    if (!dr_gl_geometry_name(g))
        return dr_error_set(err, DR_ERR_INVALID, "render: unknown GL geometry %d", (int)g);
    *out = g;
    return DR_OK;
}

/* The backends whose pixels are rendered by render_rows_run, so a tile
 * source (dr_tile_source) reaches them: the CPU backends. */
static const int renders_rows[DR_BACKEND_COUNT] = {
    [DR_BACKEND_MODEL] = 1,
    [DR_BACKEND_GL] = 0,
    [DR_BACKEND_PHYSICAL] = 1,
};

/* The cores this process may run on: fewer than the machine has under
 * taskset, a container's CPU set or mpirun's binding of one rank per core,
 * where more threads would only take turns. */
static int online_cores(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* The desc with every zero field replaced by its default (sokol-style: the
 * one place where defaults live). */
static dr_render_desc with_defaults(const dr_render_desc *desc, const dr_scene_data *s)
{
    dr_render_desc d = *desc;
    if (d.spp == 0)
        d.spp = s->render.spp;
    if (!d.override_seed) {
        d.override_seed = 1;
        d.seed = s->render.seed;
    }
    if (d.silhouette == DR_RENDER_SILHOUETTE_SCENE)
        d.silhouette = s->render.silhouette == DR_SCENE_SILHOUETTE_HEMISPHERE
                           ? DR_RENDER_SILHOUETTE_HEMISPHERE
                           : DR_RENDER_SILHOUETTE_EXACT;
    if (d.threads == 0)
        d.threads = online_cores();
    if (d.threads > RENDER_MAX_THREADS)
        d.threads = RENDER_MAX_THREADS; /* more cores than that: the rest stay idle */
    return d;
}

/* The silhouette a backend draws: the request when it can, a scene's
 * "exact" as the hemisphere where only that is drawn (with the eye pole the
 * two outlines coincide); an explicit request it cannot draw is refused. */
static dr_status resolve_silhouette(const dr_render_desc *desc, const dr_render_desc *filled,
                                    const dr_scene_data *s, dr_gl_geometry geometry,
                                    dr_silhouette_mode *mode, dr_error *err)
{
    int exact = filled->silhouette == DR_RENDER_SILHOUETTE_EXACT;
    const outlines *can = desc->backend == DR_BACKEND_GL && geometry == DR_GL_GEOMETRY_IMPOSTOR
                              ? &gl_impostor_silhouettes
                              : &silhouettes[desc->backend];
    if (exact ? can->exact : can->hemisphere) {
        *mode = exact ? DR_SILHOUETTE_EXACT : DR_SILHOUETTE_HEMISPHERE;
        return DR_OK;
    }
    if (desc->silhouette == DR_RENDER_SILHOUETTE_SCENE) {
        *mode = exact ? DR_SILHOUETTE_HEMISPHERE : DR_SILHOUETTE_EXACT;
        return DR_OK;
    }
    if (exact)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: the %s backend's tessellation draws hemispheres; silhouette "
                            "\"exact\" needs the model or physical backend or the GL impostor "
                            "(gl_geometry \"impostor\")",
                            s->name, dr_backend_name(desc->backend));
    return dr_error_set(err, DR_ERR_UNSUPPORTED,
                        "%s: the %s backend draws exact spheres; silhouette \"hemisphere\" needs "
                        "the model or GL backend",
                        s->name, dr_backend_name(desc->backend));
}

dr_status render_plan_make(const dr_render_desc *desc, render_plan *out, dr_error *err)
{
    if (!desc || !desc->scene)
        return dr_error_set(err, DR_ERR_INVALID, "render: no scene given");
    if ((unsigned)desc->backend >= DR_BACKEND_COUNT)
        return dr_error_set(err, DR_ERR_INVALID, "render: unknown backend %d", (int)desc->backend);
    if (desc->threads < 0 || desc->threads > RENDER_MAX_THREADS)
        return dr_error_set(err, DR_ERR_INVALID, "render: threads must be in [0, %d] (got %d)",
                            RENDER_MAX_THREADS, desc->threads);
    if (desc->entry_iterations < 0 || desc->entry_iterations > RENDER_MAX_ENTRY_ITERATIONS)
        return dr_error_set(err, DR_ERR_INVALID,
                            "render: entry_iterations must be 0 (exact) or 1..%d (got %d)",
                            RENDER_MAX_ENTRY_ITERATIONS, desc->entry_iterations);
    if (desc->tracer_memory != DR_TRACER_MEMORY_FAST && desc->tracer_memory != DR_TRACER_MEMORY_SMALL)
        return dr_error_set(err, DR_ERR_INVALID, "render: unknown tracer_memory %d",
                            (int)desc->tracer_memory);
    if (desc->silhouette != DR_RENDER_SILHOUETTE_SCENE &&
        desc->silhouette != DR_RENDER_SILHOUETTE_EXACT &&
        desc->silhouette != DR_RENDER_SILHOUETTE_HEMISPHERE)
        return dr_error_set(err, DR_ERR_INVALID, "render: unknown silhouette %d",
                            (int)desc->silhouette);
    const dr_scene_data *s = dr_scene_get(desc->scene);
    if (desc->tiles && !renders_rows[desc->backend])
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: the %s backend renders the whole image at once; tiles spread over "
                            "processes are for the CPU backends",
                            s->name, dr_backend_name(desc->backend));
    if (desc->tiles && !desc->tiles->next)
        return dr_error_set(err, DR_ERR_INVALID, "render: the tile source has no next()");
    dr_render_desc d = with_defaults(desc, s);

    render_plan p = {0};
    p.scene = s;
    p.backend = desc->backend;
    render_sampler_init(&p.sampler, d.spp, d.seed);
    dr_status st = resolve_gl_geometry(desc, s, &p.gl_geometry, err);
    if (st == DR_OK)
        st = resolve_silhouette(desc, &d, s, p.gl_geometry, &p.silhouette.mode, err);
    if (st != DR_OK)
        return st;
    p.forward = dr_camera_forward(&s->camera);
    dr_camera_rays_init(&s->camera, &p.rays);
    /* The pole (docs/model.md §3): toward the eye in perspective, toward the
     * viewer along the view axis in orthographic or on request. */
    int axis = s->camera.type == DR_CAMERA_ORTHOGRAPHIC ||
               s->render.hemisphere_pole == DR_SCENE_POLE_VIEW_AXIS;
    p.silhouette.pole = axis ? DR_POLE_AXIS : DR_POLE_EYE;
    p.silhouette.eye = s->camera.position;
    p.silhouette.axis.x = -p.forward.x;
    p.silhouette.axis.y = -p.forward.y;
    p.silhouette.axis.z = -p.forward.z;
    p.layers = (int)s->render.layers;
    /* env_refraction on: τ' = 0, nothing behind the first droplet is seen
     * (docs/model.md §9), so only the first layer is shaded. */
    p.refract_env = (s->effects & DR_EFFECT_ENV_REFRACTION) != 0;
    p.shaded_layers = p.refract_env ? 1 : p.layers;
    /* The model's term layers (§8) are the model's and the GL path's; the
     * physical backend has its path classes instead (§13). */
    p.term_layers = desc->backend != DR_BACKEND_PHYSICAL;
    p.threads = d.threads;
    p.entry_iterations = d.entry_iterations ? d.entry_iterations : DR_ENTRY_EXACT;
    p.tracer_memory = d.tracer_memory;
    p.progress = d.progress;
    p.progress_user = d.progress_user;
    p.build_progress = d.build_progress;
    p.build_progress_user = d.build_progress_user;
    p.tiles = d.tiles;
    *out = p;
    return DR_OK;
}

dr_ray render_primary_ray(const render_plan *plan, double px, double py)
{
    const dr_camera *cam = &plan->scene->camera;
    dr_ray r;
    dr_camera_rays_ray(&plan->rays, px, py, &r.origin, &r.dir);
    if (cam->type == DR_CAMERA_ORTHOGRAPHIC) {
        r.tmin = 0.0; /* the origin is on the near plane */
        r.tmax = cam->far_plane - cam->near_plane;
    } else {
        dr_vec3 f = plan->forward;
        double along = r.dir.x * f.x + r.dir.y * f.y + r.dir.z * f.z;
        r.tmin = cam->near_plane / along;
        r.tmax = cam->far_plane / along;
    }
    return r;
}

double render_view_depth(const render_plan *plan, const dr_ray *ray, double t)
{
    const dr_camera *cam = &plan->scene->camera;
    if (!isfinite(t))
        return cam->far_plane;
    if (cam->type == DR_CAMERA_ORTHOGRAPHIC)
        return cam->near_plane + t;
    dr_vec3 f = plan->forward;
    double along = ray->dir.x * f.x + ray->dir.y * f.y + ray->dir.z * f.z;
    return t * along;
}
