/* view_hits.c — what a view ray meets (docs/model.md §9), and the auxiliary
 * layers every CPU backend stores from the pixel-centre ray (§11). */
#include "cpu_shell.h"
#include "cpu_shell_internal.h"

void cpu_trace_view(const dr_tracer *tracer, const render_plan *plan, const dr_ray *ray,
                    int layers, cpu_view_hits *h)
{
    h->hit_opaque = dr_tracer_intersect_opaque(tracer, ray, &h->opaque);
    dr_ray peel = *ray;
    if (h->hit_opaque)
        peel.tmax = h->opaque.t; /* peel only what lies in front */
    if (layers > DR_MAX_LAYERS)
        layers = DR_MAX_LAYERS; /* defensive: the scene layer bounds K */
    h->count = dr_tracer_droplet_layers(tracer, &peel, &plan->silhouette, layers, h->hits);
}

dr_vec3 cpu_facing_normal(dr_vec3 normal, dr_vec3 view_dir)
{
    if (normal.x * view_dir.x + normal.y * view_dir.y + normal.z * view_dir.z > 0.0) {
        normal.x = -normal.x;
        normal.y = -normal.y;
        normal.z = -normal.z;
    }
    return normal;
}

void cpu_store_aux(const render_plan *plan, const dr_ray *ray, const cpu_view_hits *h, size_t p,
                   const result_planes *pl)
{
    double t = INFINITY;
    dr_vec3 n = {0.0, 0.0, 0.0};
    if (h->count > 0) {
        t = h->hits[0].t;
        n = h->hits[0].normal;
    } else if (h->hit_opaque) {
        t = h->opaque.t;
        n = cpu_facing_normal(h->opaque.normal, ray->dir);
    }
    pl->depth[p] = (float)render_view_depth(plan, ray, t);
    pl->normal[0][p] = (float)n.x;
    pl->normal[1][p] = (float)n.y;
    pl->normal[2][p] = (float)n.z;
    pl->id[p] = h->count > 0 ? (float)h->hits[0].droplet : -1.0f;
    pl->layer_count[p] = (float)h->count;
}
