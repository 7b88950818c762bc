/* render_plan.c — the one render set-up: a dr_render_desc's defaults filled
 * in one place, then every decision the backends share made once. */
#include "render_plan.h"

#include <math.h>
#include <unistd.h>

/* What each backend can draw (docs/model.md §3, §12, §13): the model both
 * outlines; the GL path the tessellated hemisphere only; physics the
 * exact sphere only. */
static const struct {
    int exact, hemisphere;
} silhouettes[DR_BACKEND_COUNT] = {
    [DR_BACKEND_MODEL] = {1, 1},
    [DR_BACKEND_GL] = {0, 1},
    [DR_BACKEND_PHYSICAL] = {1, 0},
};

static int online_cores(void)
{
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
                                    const dr_scene_data *s, dr_silhouette_mode *mode,
                                    dr_error *err)
{
    int exact = filled->silhouette == DR_RENDER_SILHOUETTE_EXACT;
    if (exact ? silhouettes[desc->backend].exact : silhouettes[desc->backend].hemisphere) {
        *mode = exact ? DR_SILHOUETTE_EXACT : DR_SILHOUETTE_HEMISPHERE;
        return DR_OK;
    }
    if (desc->silhouette == DR_RENDER_SILHOUETTE_SCENE) {
        *mode = exact ? DR_SILHOUETTE_HEMISPHERE : DR_SILHOUETTE_EXACT;
        return DR_OK;
    }
    return dr_error_set(err, DR_ERR_UNSUPPORTED,
                        "%s: the %s backend draws %s; silhouette \"%s\" is only available with "
                        "the model backend",
                        s->name, dr_backend_name(desc->backend),
                        exact ? "tessellated hemispheres" : "exact spheres",
                        exact ? "exact" : "hemisphere");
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
    if (desc->silhouette != DR_RENDER_SILHOUETTE_SCENE &&
        desc->silhouette != DR_RENDER_SILHOUETTE_EXACT &&
        desc->silhouette != DR_RENDER_SILHOUETTE_HEMISPHERE)
        return dr_error_set(err, DR_ERR_INVALID, "render: unknown silhouette %d",
                            (int)desc->silhouette);
    const dr_scene_data *s = dr_scene_get(desc->scene);
    dr_render_desc d = with_defaults(desc, s);

    render_plan p = {0};
    p.scene = s;
    p.backend = desc->backend;
    render_sampler_init(&p.sampler, d.spp, d.seed);
    dr_status st = resolve_silhouette(desc, &d, s, &p.silhouette.mode, err);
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
    p.progress = d.progress;
    p.progress_user = d.progress_user;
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
