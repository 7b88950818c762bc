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
    dr_camera_rays_ray(&c->rays, px, py, &r.origin, &r.dir);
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

void trace_ray(const render_ctx *c, const dr_ray *ray, int layers, ray_hits *h)
{
    h->hit_opaque = dr_tracer_intersect_opaque(c->tracer, ray, &h->opaque);
    dr_ray peel = *ray;
    if (h->hit_opaque)
        peel.tmax = h->opaque.t; /* peel only what lies in front */
    if (layers > RENDER_MAX_LAYERS)
        layers = RENDER_MAX_LAYERS; /* defensive: the scene layer bounds K */
    h->count = dr_tracer_droplet_layers(c->tracer, &peel, &c->silhouette, layers, h->hits);
}

int shading_layers(const render_ctx *c)
{
    return (c->scene->effects & DR_EFFECT_ENV_REFRACTION) ? 1 : c->layers;
}

void composite_ray(const render_ctx *c, const dr_ray *ray, const ray_hits *h, ray_radiance *out)
{
    memset(out, 0, sizeof *out);
    const dr_scene_data *s = c->scene;
    int count = h->count < shading_layers(c) ? h->count : shading_layers(c);
    layer_stack stack;
    layer_stack_begin(&stack, (s->effects & DR_EFFECT_ENV_REFRACTION) != 0);
    for (int i = 0; i < count; i++) {
        const dr_droplet *d = &s->droplets[h->hits[i].droplet];
        droplet_shading sh;
        droplet_model_shade(&c->model, d->radius, h->hits[i].normal, ray->dir, &sh);
        layer_stack_add(&stack, sh.term, sh.transmittance);
    }
    out->covered = count > 0;
    if (!layer_stack_opaque(&stack)) {
        dr_rgb background;
        if (h->hit_opaque)
            background = opaque_shade(&s->light, &c->env, s->objects[h->opaque.mesh].mesh.albedo,
                                      h->opaque.normal, ray->dir);
        else
            background = render_env_eval(&c->env, ray->dir);
        layer_stack_end(&stack, background);
    }
    memcpy(out->term, stack.term, sizeof out->term);
}
