/* composite.c — docs/model.md §9: droplet layers in depth order over the
 * opaque background. */
#include <math.h>
#include <string.h>

#include "layer_composite.h"
#include "opaque.h"
#include "render_internal.h"

dr_ray render_primary_ray(const render_ctx *c, double px, double py)
{
    const dr_camera *cam = &c->scene->camera;
    dr_ray r;
    dr_camera_ray(cam, px, py, &r.origin, &r.dir);
    if (cam->type == DR_CAMERA_ORTHOGRAPHIC) {
        r.tmin = 0.0; /* the origin is on the near plane */
        r.tmax = cam->far_plane - cam->near_plane;
    } else {
        double along = r.dir.x * c->forward.x + r.dir.y * c->forward.y + r.dir.z * c->forward.z;
        r.tmin = cam->near_plane / along;
        r.tmax = cam->far_plane / along;
    }
    return r;
}

void composite_ray(const render_ctx *c, const dr_ray *ray, ray_radiance *out)
{
    memset(out, 0, sizeof *out);
    const dr_scene_data *s = c->scene;
    dr_opaque_hit opaque;
    int hit_opaque = dr_tracer_intersect_opaque(c->tracer, ray, &opaque);
    dr_ray peel = *ray;
    if (hit_opaque)
        peel.tmax = opaque.t;

    /* With env_refraction on, nothing behind the first droplet is seen
     * (τ' = 0): peeling one layer is all the model requires. */
    int refract_env = (s->effects & DR_EFFECT_ENV_REFRACTION) != 0;
    int k_max = refract_env ? 1 : c->layers;
    dr_droplet_hit hits[RENDER_MAX_LAYERS];
    if (k_max > RENDER_MAX_LAYERS)
        k_max = RENDER_MAX_LAYERS; /* defensive: the scene layer bounds K */
    int count = dr_tracer_droplet_layers(c->tracer, &peel, &c->silhouette, k_max, hits);

    layer_stack stack;
    layer_stack_begin(&stack, refract_env);
    for (int i = 0; i < count; i++) {
        const dr_droplet *d = &s->droplets[hits[i].droplet];
        droplet_shading sh;
        droplet_model_shade(&c->model, d->radius, hits[i].normal, ray->dir, &sh);
        layer_stack_add(&stack, sh.term, sh.transmittance);
    }
    out->covered = count > 0;
    if (!layer_stack_opaque(&stack)) {
        dr_rgb background;
        if (hit_opaque)
            background = opaque_shade(&s->light, &c->env, s->objects[opaque.mesh].mesh.albedo,
                                      opaque.normal, ray->dir);
        else
            background = render_env_eval(&c->env, ray->dir);
        layer_stack_end(&stack, background);
    }
    memcpy(out->term, stack.term, sizeof out->term);
}
