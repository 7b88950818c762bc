/* view_ray.c — docs/model.md §9: the droplet layers a view ray meets, in
 * depth order over the opaque background. */
#include <string.h>

#include "layer_stack.h"
#include "model_internal.h"
#include "opaque_shading.h"

void composite_ray(const model_ctx *c, const dr_ray *ray, const cpu_view_hits *h,
                   ray_radiance *out)
{
    memset(out, 0, sizeof *out);
    const dr_scene_data *s = c->scene;
    int shaded = c->plan->shaded_layers;
    int count = h->count < shaded ? h->count : shaded;
    layer_stack stack;
    layer_stack_begin(&stack, c->plan->refract_env);
    for (int i = 0; i < count; i++) {
        const dr_droplet *d = &s->droplets[h->hits[i].droplet];
        droplet_shading sh;
        dr_droplet_layer(&c->model, d->radius, h->hits[i].normal, ray->dir, &sh);
        layer_stack_add(&stack, sh.term, sh.transmittance);
    }
    out->covered = count > 0;
    if (!layer_stack_opaque(&stack)) {
        dr_rgb background;
        if (h->hit_opaque)
            background = dr_opaque_shade(&s->light, c->env, s->objects[h->opaque.mesh].mesh.albedo,
                                         h->opaque.normal, ray->dir);
        else
            background = dr_environment_lookup(c->env, ray->dir);
        layer_stack_end(&stack, background);
    }
    memcpy(out->term, stack.term, sizeof out->term);
}
