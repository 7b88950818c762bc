/* camera_connection.c — docs/model.md §13 "Camera connections": sunlight
 * through one droplet straight into the camera, found exactly. For every
 * droplet in the view and every sample of the light's disc, every path of
 * orders −1 … K − 1 from the light through the droplet to the eye (pinhole:
 * dr_connect_external to the eye; orthographic: dr_connect_direction with
 * the reverse view direction as exit direction), both outside segments
 * checked for occluders, splatted into the pixel its exit point projects to
 * with the path's image density |du/dω_L| and the power-heuristic weight
 * against pixel sampling, which finds the same paths when a camera path
 * leaves the droplet into the disc (path_trace.c asks
 * phys_camera_pixel_weight for its share). */
#include <math.h>

#include "dropref/dr_optics.h"
#include "physical_internal.h"
#include "render_rgb.h"

static double dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static dr_vec3 along(dr_vec3 c, double r, dr_vec3 u)
{
    dr_vec3 p = {c.x + r * u.x, c.y + r * u.y, c.z + r * u.z};
    return p;
}

void phys_camera_init(phys_ctx *c)
{
    const render_plan *plan = c->plan;
    const dr_camera *cam = &c->scene->camera;
    c->ortho = cam->type == DR_CAMERA_ORTHOGRAPHIC;
    c->eye = cam->position;
    c->back.x = -plan->forward.x;
    c->back.y = -plan->forward.y;
    c->back.z = -plan->forward.z;
    c->pixel_area = (2.0 / (cam->width * plan->rays.p0)) * (2.0 / (cam->height * plan->rays.p5));
    c->camera_seed = plan->sampler.seed ^ 0x6A09E667F3BCC909ull;
}

size_t phys_camera_items(const void *ctx)
{
    const phys_ctx *c = ctx;
    return c->camera ? c->scene->droplet_count : 0;
}

/* The continuous image point of world point q and its view depth. */
static void project(const phys_ctx *c, dr_vec3 q, double *px, double *py, double *depth)
{
    const render_plan *plan = c->plan;
    const dr_camera *cam = &c->scene->camera;
    dr_vec3 v = {q.x - c->eye.x, q.y - c->eye.y, q.z - c->eye.z};
    double z = dot(v, plan->forward);
    double a = dot(v, plan->rays.side), b = dot(v, plan->rays.up);
    if (!c->ortho) {
        a /= z;
        b /= z;
    }
    *px = 0.5 * (a * plan->rays.p0 + 1.0) * (double)cam->width;
    *py = 0.5 * (1.0 - b * plan->rays.p5) * (double)cam->height;
    *depth = z;
}

int phys_camera_rows(const void *ctx, size_t item, uint32_t *first, uint32_t *last)
{
    const phys_ctx *c = ctx;
    const dr_camera *cam = &c->scene->camera;
    const dr_droplet *d = &c->scene->droplets[item];
    dr_vec3 rel = {d->center.x - c->eye.x, d->center.y - c->eye.y, d->center.z - c->eye.z};
    double z = dot(rel, c->plan->forward);
    if (z + d->radius < cam->near_plane || z - d->radius > cam->far_plane)
        return 0;
    if (!c->ortho && dot(rel, rel) <= d->radius * d->radius)
        return 0; /* the eye inside: no path leaves toward it */
    dr_screen_bound sb;
    dr_sphere_screen_bound(cam, d->center, d->radius, &sb);
    if (!sb.bounded) {
        *first = 0;
        *last = cam->height - 1;
        return 1;
    }
    /* The rectangle's corners in the tangent plane, then in pixels. */
    double a_lo = HUGE_VAL, a_hi = -HUGE_VAL, b_lo = HUGE_VAL, b_hi = -HUGE_VAL;
    for (int k = 0; k < 4; k++) {
        double rho = k & 1 ? sb.rho_max : sb.rho_min, sigma = k & 2 ? sb.tau : -sb.tau;
        double a = rho * sb.axis[0] - sigma * sb.axis[1];
        double b = rho * sb.axis[1] + sigma * sb.axis[0];
        a_lo = fmin(a_lo, a);
        a_hi = fmax(a_hi, a);
        b_lo = fmin(b_lo, b);
        b_hi = fmax(b_hi, b);
    }
    const render_plan *plan = c->plan;
    double px_lo = 0.5 * (a_lo * plan->rays.p0 + 1.0) * cam->width;
    double px_hi = 0.5 * (a_hi * plan->rays.p0 + 1.0) * cam->width;
    double py_lo = 0.5 * (1.0 - b_hi * plan->rays.p5) * cam->height;
    double py_hi = 0.5 * (1.0 - b_lo * plan->rays.p5) * cam->height;
    /* The exit points lie on the sphere, inside its projection: a margin
     * far above the rounding of the bound and the projection is enough. */
    const double margin = 1e-6;
    if (!(px_hi >= -margin && px_lo <= cam->width + margin && py_hi >= -margin &&
          py_lo <= cam->height + margin))
        return 0;
    double f = floor(py_lo - margin), l = floor(py_hi + margin);
    *first = f < 0.0 ? 0 : (uint32_t)f;
    *last = l > cam->height - 1.0 ? cam->height - 1 : (uint32_t)l;
    return *first <= *last;
}

/* The paths of `order` from light direction `light` through droplet d to
 * the camera, in sphere units. */
static dr_connection_result solve(const phys_ctx *c, const dr_droplet *d, dr_vec3 light,
                                  int order)
{
    if (c->ortho)
        return dr_connect_direction(c->n, light, c->back, order);
    dr_vec3 p = {(c->eye.x - d->center.x) / d->radius, (c->eye.y - d->center.y) / d->radius,
                 (c->eye.z - d->center.z) / d->radius};
    return dr_connect_external(c->n, light, p, order);
}

/* **Camera image density** G = |du/dω_L| (docs/model.md §13): the pixels'
 * area (u in pixels) a path's exit point sweeps per solid angle of light
 * directions. Pinhole: J / (A cos³ θ), J = dω_eye/dω_L, θ the direction's
 * angle from the view axis; orthographic: r² F / A_w. */
static double image_density(const phys_ctx *c, const dr_droplet *d, const dr_sphere_path *path,
                            double cos_theta)
{
    if (c->ortho)
        return d->radius * d->radius * path->jacobian / c->pixel_area;
    return path->jacobian / (c->pixel_area * cos_theta * cos_theta * cos_theta);
}

/* **Camera MIS weights** (docs/model.md §13): the power heuristic in the
 * measure of u. Both strategies take spp samples (a pixel's, a droplet's),
 * so the counts cancel; the pixel sample's density is the probability of
 * its Fresnel choices (the unpolarised product w: the same function on both
 * sides in either polarisation mode) and the connection's 1 / (Ω G), so
 * t = p_pixel / p_connection = w Ω G and the connection's weight is
 * 1 / (1 + t²), pixel sampling's t² / (1 + t²). */
static double mis_ratio(const phys_ctx *c, double w, double g)
{
    return w * c->sun.solid_angle * g;
}

static double connection_weight(const phys_ctx *c, double w, double g)
{
    if (c->sun.delta)
        return 1.0; /* pixel sampling never reaches a delta light */
    double t = mis_ratio(c, w, g);
    return 1.0 / (1.0 + t * t);
}

static int is_positive_finite(double v) { return v > 0.0 && v < HUGE_VAL; }

static int layer_of(int order)
{
    return order < 0 ? DR_PATH_CLASS_REFLECTED : (int)phys_classify(1, 0, 1 + order);
}

/* 1 when the orders' exit-angle range rules order k out for droplet d. */
static int order_excluded(const phys_ctx *c, const dr_droplet *d, dr_vec3 light, int k)
{
    if (k < 0)
        return 0;
    dr_vec3 w;
    double slack = 0.0;
    if (c->ortho) {
        w = c->back;
    } else {
        dr_vec3 v = {c->eye.x - d->center.x, c->eye.y - d->center.y, c->eye.z - d->center.z};
        double len = sqrt(dot(v, v));
        w.x = v.x / len;
        w.y = v.y / len;
        w.z = v.z / len;
        slack = asin(fmin(1.0, d->radius / len));
    }
    double psi = acos(fmax(-1.0, fmin(1.0, dot(w, light))));
    return psi < c->exit_lo[k] - slack || psi > c->exit_hi[k] + slack;
}

/* 1 when the segment from `origin` along unit `dir` over [tmin, tmax] meets
 * an opaque surface or a droplet other than `skip`. */
static int blocked(const phys_ctx *c, dr_vec3 origin, dr_vec3 dir, double tmin, double tmax,
                   uint32_t skip, uint64_t *counters)
{
    dr_ray ray = {origin, dir, tmin, tmax};
    counters[PHYS_SEGMENTS] += 2;
    return dr_tracer_occluded_opaque(c->tracer, &ray) ||
           dr_tracer_droplet_blocked(c->tracer, &ray, skip);
}

/* The camera leg as a primary ray meets it: from the eye (pinhole, from the
 * near plane on) or from the near plane along the view (orthographic) to the
 * exit point q at view depth z. */
static int eye_leg_blocked(const phys_ctx *c, dr_vec3 q, double z, uint32_t droplet,
                           uint64_t *counters, double *cos_theta)
{
    const dr_camera *cam = &c->scene->camera;
    if (c->ortho) {
        double t = z - cam->near_plane;
        dr_vec3 o = along(q, -t, c->plan->forward);
        *cos_theta = 1.0;
        return blocked(c, o, c->plan->forward, 0.0, t, droplet, counters);
    }
    dr_vec3 v = {q.x - c->eye.x, q.y - c->eye.y, q.z - c->eye.z};
    double dist = sqrt(dot(v, v));
    dr_vec3 dir = {v.x / dist, v.y / dist, v.z / dist};
    *cos_theta = z / dist;
    return blocked(c, c->eye, dir, cam->near_plane / *cos_theta, dist, droplet, counters);
}

int phys_camera_sample(const void *ctx, size_t item, uint32_t index, uint32_t row,
                       cpu_splat *out, uint64_t *counters)
{
    const phys_ctx *c = ctx;
    const dr_camera *cam = &c->scene->camera;
    const dr_droplet *d = &c->scene->droplets[item];
    uint32_t id = (uint32_t)item;
    phys_rng rng = phys_rng_make(c->camera_seed, item, index);
    double u1 = phys_rng_next(&rng), u2 = phys_rng_next(&rng);
    dr_vec3 to_sun = phys_sun_sample(&c->sun, u1, u2);
    dr_vec3 light = {-to_sun.x, -to_sun.y, -to_sun.z};
    dr_rgb weight = phys_sun_sample_weight(&c->sun);
    counters[PHYS_CAMERA_CONNECTIONS]++;
    int count = 0;
    for (int k = -1; k < c->orders; k++) {
        if (order_excluded(c, d, light, k))
            continue;
        dr_connection_result res = solve(c, d, light, k);
        for (int i = 0; i < res.count && count < CPU_MAX_SPLATS; i++) {
            const dr_sphere_path *path = &res.paths[i];
            double w = c->polarized ? 0.5 * (path->ws + path->wp) : path->w;
            if (!is_positive_finite(path->jacobian) || !(w > 0.0))
                continue;
            dr_vec3 q = along(d->center, d->radius, path->exit_point);
            double px, py, z;
            project(c, q, &px, &py, &z);
            /* Only what lands in this row, inside the image and the primary
             * rays' depth range, is worth its two occlusion rays. */
            if (!(py >= (double)row && py < (double)row + 1.0) ||
                !(px >= 0.0 && px < (double)cam->width) ||
                !(z >= cam->near_plane && z <= cam->far_plane))
                continue;
            double cos_theta;
            if (eye_leg_blocked(c, q, z, id, counters, &cos_theta))
                continue;
            double g = image_density(c, d, path, cos_theta);
            if (!is_positive_finite(g))
                continue;
            dr_vec3 a = along(d->center, d->radius, path->entry_point);
            if (blocked(c, a, to_sun, 0.0, INFINITY, id, counters))
                continue;
            dr_rgb beer = rgb_beer(c->chi, d->radius * path->length);
            double s = w * g * connection_weight(c, path->w, g);
            cpu_splat *o = &out[count++];
            o->px = px;
            o->py = py;
            o->layer = layer_of(k);
            o->value = rgb_scale(rgb_mul(weight, beer), s);
            counters[PHYS_CAMERA_PATHS]++;
        }
    }
    return count;
}

double phys_camera_pixel_weight(const phys_ctx *c, uint32_t droplet, int order,
                                dr_vec3 hit_normal, dr_vec3 view_dir, dr_vec3 to_sun)
{
    if (!c->camera || c->sun.delta || order >= c->orders)
        return 1.0;
    const dr_droplet *d = &c->scene->droplets[droplet];
    dr_vec3 light = {-to_sun.x, -to_sun.y, -to_sun.z};
    dr_connection_result res = solve(c, d, light, order);
    /* The connection's path is the one leaving where the camera path
     * entered (to the conditioning of the roots). */
    int best = -1;
    double best_d2 = 1e-8; /* (10⁻⁴ of the radius)² */
    for (int i = 0; i < res.count; i++) {
        dr_vec3 e = res.paths[i].exit_point;
        dr_vec3 diff = {e.x - hit_normal.x, e.y - hit_normal.y, e.z - hit_normal.z};
        double d2 = dot(diff, diff);
        if (d2 < best_d2) {
            best_d2 = d2;
            best = i;
        }
    }
    if (best < 0)
        return 1.0;
    const dr_sphere_path *path = &res.paths[best];
    double w = c->polarized ? 0.5 * (path->ws + path->wp) : path->w;
    if (!is_positive_finite(path->jacobian) || !(w > 0.0))
        return 1.0;
    double g = image_density(c, d, path, c->ortho ? 1.0 : dot(view_dir, c->plan->forward));
    if (!is_positive_finite(g))
        return 1.0;
    double t = mis_ratio(c, path->w, g);
    double t2 = t * t;
    return t2 < HUGE_VAL ? t2 / (1.0 + t2) : 1.0;
}
