/* path_trace.c — docs/model.md §13: one camera sample of the physical
 * model. A unidirectional path tracer:
 *
 *  - droplets are smooth dielectric spheres: at each interface the path
 *    reflects or refracts with the probability of the Fresnel reflectance
 *    (of the polarisation mix the path carries), Beer's law on every chord,
 *    the chord ending at the far root of the same sphere (dr_droplet_exit);
 *  - opaque surfaces are two-sided Lambert: next-event estimation of the
 *    light's disc and of the environment (importance-sampled), each
 *    combined with the cosine-sampled continuation by the power heuristic;
 *    and the exact sun connection through every droplet within reach for
 *    the same sampled light direction;
 *  - the paths the connection covers (opaque point ← one droplet within
 *    reach, k < K internal reflections ← the light) are not counted again
 *    when the continuation finds them;
 *  - the paths the camera connections also sample (eye ← one droplet,
 *    k < K ← the light's disc, camera_connection.c) take pixel sampling's
 *    MIS weight when they escape into the disc;
 *  - Russian roulette with the survival probability min(1, max throughput)
 *    keeps the estimator unbiased.
 */
#include <math.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "physical_internal.h"
#include "render_rgb.h"

typedef struct path_state {
    dr_rgb ts, tp;       /* throughput carried as s and p (equal when unpolarised) */
    int droplets;        /* droplet visits so far */
    int opaque;          /* opaque vertices so far */
    int first_kind;      /* kind of the first visit: 0 reflected, 1 + internal */
    /* Since the last opaque vertex: */
    int after_lambert;   /* that vertex exists (its continuation led here) */
    double lambert_pdf;  /* the continuation's density (cos / π) */
    dr_vec3 lambert_point; /* spawn point there */
    int visits_since;    /* droplet visits since */
    uint32_t visit_droplet; /* the droplet of the last visit */
    int visit_refracted; /* that visit went inside */
    int visit_internal;  /* its internal reflections */
    dr_vec3 primary_dir;   /* the camera ray's direction */
    dr_vec3 first_normal;  /* the outer normal where it met the first droplet */
} path_state;

static double dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static dr_vec3 madd(dr_vec3 a, dr_vec3 b, double s)
{
    dr_vec3 r = {a.x + s * b.x, a.y + s * b.y, a.z + s * b.z};
    return r;
}

static dr_vec3 reflect(dr_vec3 d, dr_vec3 n) { return madd(d, n, -2.0 * dot(d, n)); }

static double rgb_max(dr_rgb c) { return fmax(c.r, fmax(c.g, c.b)); }
static double rgb_mean(dr_rgb c) { return (c.r + c.g + c.b) / 3.0; }

static dr_rgb throughput(const path_state *s) { return rgb_scale(rgb_add(s->ts, s->tp), 0.5); }

static void add_class(phys_sample *out, dr_path_class cls, dr_rgb v)
{
    out->cls[cls] = rgb_add(out->cls[cls], v);
}

/* The spawn point off an opaque surface: along the facing normal by a few
 * ulp of the coordinates (the hit lies on the triangle's plane to the
 * rounding of its coordinates), on the side the new ray leaves to. */
static dr_vec3 opaque_spawn(dr_vec3 x, dr_vec3 facing)
{
    double m = fmax(fmax(fabs(x.x), fabs(x.y)), fmax(fabs(x.z), 1e-300));
    return madd(x, facing, 64.0 * 2.220446049250313e-16 * m);
}

/* The interface at a droplet: reflect with the probability of the
 * reflectance of the polarisation mix, weighting s and p each by its own
 * coefficient over that probability. Returns 1 for reflection. */
static int fresnel_choice(const phys_ctx *c, path_state *s, const dr_fresnel *f, double u)
{
    double ws = rgb_mean(s->ts), wp = rgb_mean(s->tp);
    double pr = ws + wp > 0.0 ? (ws * f->rs + wp * f->rp) / (ws + wp) : f->r;
    if (!c->polarized)
        pr = f->r;
    if (u < pr) {
        double ks = c->polarized ? f->rs / pr : 1.0, kp = c->polarized ? f->rp / pr : 1.0;
        s->ts = rgb_scale(s->ts, ks);
        s->tp = rgb_scale(s->tp, kp);
        return 1;
    }
    double pt = 1.0 - pr;
    double ks = c->polarized ? f->ts / pt : 1.0, kp = c->polarized ? f->tp / pt : 1.0;
    s->ts = rgb_scale(s->ts, ks);
    s->tp = rgb_scale(s->tp, kp);
    return 0;
}

/* Leaving a droplet: the polarisation is averaged (the next plane of
 * incidence is another; exact for one droplet). */
static void leave_droplet(path_state *s)
{
    dr_rgb t = throughput(s);
    s->ts = s->tp = t;
    if (s->droplets == 1 && s->opaque == 0)
        s->first_kind = s->visit_refracted ? 1 + s->visit_internal : 0;
}

/* The nearest surface along a ray: droplet (excluding `skip`) or opaque. */
typedef struct surface_hit {
    int kind; /* 0 none, 1 droplet, 2 opaque */
    dr_droplet_hit droplet;
    dr_opaque_hit opaque;
} surface_hit;

static surface_hit nearest(const phys_ctx *c, const dr_ray *ray, uint32_t skip,
                           phys_counters *counters)
{
    surface_hit h;
    h.kind = 0;
    counters[PHYS_SEGMENTS]++;
    int od = dr_tracer_intersect_opaque(c->tracer, ray, &h.opaque);
    dr_ray r = *ray;
    if (od)
        r.tmax = h.opaque.t;
    int dd = dr_tracer_droplet_nearest(c->tracer, &r, skip, &h.droplet);
    h.kind = dd ? 1 : (od ? 2 : 0);
    return h;
}

static double power_heuristic(double a, double b) { return a * a / (a * a + b * b); }

/* The class of a contribution found now, with `extra` more droplet visits
 * on its light side. */
static dr_path_class class_now(const path_state *s, int extra)
{
    return phys_classify(s->droplets + extra, s->opaque, s->first_kind);
}

/* The light reaching the path as it leaves the scene along `dir`. */
static void escape(const phys_ctx *c, const path_state *s, dr_vec3 dir, phys_sample *out)
{
    dr_rgb t = throughput(s);
    dr_rgb env = dr_environment_lookup(c->env, dir);
    double w_env = 1.0;
    if (s->after_lambert && s->visits_since == 0)
        w_env = power_heuristic(s->lambert_pdf, render_env_pdf(c->env_sampler, dir));
    dr_rgb value = rgb_scale(env, w_env);
    if (phys_sun_contains(&c->sun, dir)) {
        double w_sun = 1.0;
        if (s->after_lambert && s->visits_since == 0) {
            w_sun = power_heuristic(s->lambert_pdf, 1.0 / c->sun.solid_angle);
        } else if (s->after_lambert && s->visits_since == 1 && c->connections &&
                   (!s->visit_refracted || s->visit_internal < c->orders) &&
                   phys_within_reach(c, s->lambert_point, s->visit_droplet)) {
            /* Opaque point ← one droplet within reach (reflected off it, or
             * through it with k < K) ← the light: the connection counts
             * this path. */
            w_sun = 0.0;
        } else if (s->droplets == 1 && s->opaque == 0 && c->camera) {
            /* Eye ← one droplet ← the light's disc: the camera connections
             * sample these paths too (orders below K). */
            int order = s->visit_refracted ? s->visit_internal : -1;
            w_sun = phys_camera_pixel_weight(c, s->visit_droplet, order, s->first_normal,
                                             s->primary_dir, dir);
        }
        value = rgb_add(value, rgb_scale(c->sun.radiance, w_sun));
    }
    add_class(out, class_now(s, 0), rgb_mul(t, value));
}

/* Next-event estimation at an opaque point: the light's disc (or the
 * connection through the droplet in the way) and the environment. */
static void next_event(const phys_ctx *c, const path_state *s, dr_vec3 x, dr_vec3 facing,
                       dr_rgb albedo, phys_rng *rng, phys_counters *counters, phys_sample *out)
{
    dr_rgb f = rgb_scale(rgb_mul(throughput(s), albedo), DR_INV_PI);
    /* The light. */
    dr_vec3 to_sun = phys_sun_sample(&c->sun, phys_rng_next(rng), phys_rng_next(rng));
    double cs = dot(to_sun, facing);
    dr_ray shadow = {x, to_sun, 0.0, INFINITY};
    surface_hit h = nearest(c, &shadow, DR_NO_DROPLET, counters);
    dr_rgb weight = phys_sun_sample_weight(&c->sun);
    if (h.kind == 0 && cs > 0.0) {
        double w = c->sun.delta ? 1.0 : power_heuristic(1.0 / c->sun.solid_angle, cs * DR_INV_PI);
        add_class(out, class_now(s, 0), rgb_scale(rgb_mul(f, weight), cs * w));
    }
    /* The light refracted onto x by the droplets within reach, for the
     * same light direction. */
    if (c->connections) {
        dr_vec3 light_dir = {-to_sun.x, -to_sun.y, -to_sun.z};
        dr_rgb g = phys_connect_all(c, x, facing, light_dir, counters);
        if (g.r != 0.0 || g.g != 0.0 || g.b != 0.0)
            add_class(out, class_now(s, 1), rgb_mul(rgb_mul(f, weight), g));
    }
    /* The environment. */
    double pdf;
    dr_vec3 d = render_env_sample(c->env_sampler, phys_rng_next(rng), phys_rng_next(rng),
                                  phys_rng_next(rng), &pdf);
    double ce = dot(d, facing);
    if (ce > 0.0 && pdf > 0.0) {
        dr_ray ray = {x, d, 0.0, INFINITY};
        counters[PHYS_SEGMENTS] += 2;
        if (!dr_tracer_occluded_opaque(c->tracer, &ray) &&
            !dr_tracer_droplet_blocked(c->tracer, &ray, DR_NO_DROPLET)) {
            double w = power_heuristic(pdf, ce * DR_INV_PI);
            dr_rgb env = dr_environment_lookup(c->env, d);
            add_class(out, class_now(s, 0), rgb_scale(rgb_mul(f, env), ce * w / pdf));
        }
    }
}

static dr_vec3 cosine_direction(dr_vec3 n, double u1, double u2, double *cos_out)
{
    dr_vec3 t1, t2;
    dr_hemisphere_frame(n, &t1, &t2);
    double r = sqrt(u1), a = DR_TWO_PI * u2;
    double x = r * cos(a), y = r * sin(a), z = sqrt(fmax(0.0, 1.0 - u1));
    dr_vec3 d = {x * t1.x + y * t2.x + z * n.x, x * t1.y + y * t2.y + z * n.y,
                 x * t1.z + y * t2.z + z * n.z};
    double len = sqrt(dot(d, d));
    d.x /= len;
    d.y /= len;
    d.z /= len;
    *cos_out = dot(d, n);
    return d;
}

/* Russian roulette; returns 0 when the path ends. */
static int roulette(path_state *s, int depth, int from, phys_rng *rng)
{
    if (depth < from)
        return 1;
    double q = fmin(1.0, rgb_max(throughput(s)));
    if (!(q > 0.0))
        return 0;
    if (q >= 1.0)
        return 1;
    if (phys_rng_next(rng) >= q)
        return 0;
    s->ts = rgb_scale(s->ts, 1.0 / q);
    s->tp = rgb_scale(s->tp, 1.0 / q);
    return 1;
}

void phys_trace_sample(const phys_ctx *c, double px, double py, phys_rng *rng,
                       phys_counters *counters, phys_sample *out)
{
    memset(out, 0, sizeof *out);
    path_state s;
    memset(&s, 0, sizeof s);
    s.ts = s.tp = rgb_all(1.0);
    s.first_kind = -1;
    s.visit_droplet = DR_NO_DROPLET;
    dr_ray ray = render_primary_ray(c->plan, px, py);
    uint32_t skip = DR_NO_DROPLET;
    for (int depth = 0; depth < c->max_depth; depth++) {
        surface_hit h = nearest(c, &ray, skip, counters);
        if (depth == 0)
            out->covered = h.kind == 1;
        if (h.kind == 0) {
            escape(c, &s, ray.dir, out);
            return;
        }
        if (h.kind == 2) {
            /* Opaque Lambert. */
            const dr_object *obj = &c->scene->objects[h.opaque.mesh];
            dr_vec3 n = h.opaque.normal;
            if (dot(n, ray.dir) > 0.0)
                n = madd((dr_vec3){0, 0, 0}, n, -1.0);
            s.opaque++;
            dr_vec3 x = opaque_spawn(h.opaque.point, n);
            next_event(c, &s, x, n, obj->mesh.albedo, rng, counters, out);
            if (!roulette(&s, depth, c->roulette_depth, rng))
                return;
            double cosd;
            dr_vec3 d = cosine_direction(n, phys_rng_next(rng), phys_rng_next(rng), &cosd);
            if (!(cosd > 0.0))
                return;
            s.ts = rgb_mul(s.ts, obj->mesh.albedo);
            s.tp = rgb_mul(s.tp, obj->mesh.albedo);
            s.after_lambert = 1;
            s.lambert_pdf = cosd * DR_INV_PI;
            s.lambert_point = x;
            s.visits_since = 0;
            ray.origin = x;
            ray.dir = d;
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
            skip = DR_NO_DROPLET;
            continue;
        }
        /* A droplet, from outside: a new visit. */
        uint32_t id = h.droplet.droplet;
        const dr_droplet *drop = &c->scene->droplets[id];
        s.droplets++;
        s.visits_since++;
        if (s.droplets == 1) {
            s.primary_dir = ray.dir;
            s.first_normal = h.droplet.normal;
        }
        s.visit_droplet = id;
        s.visit_refracted = 0;
        s.visit_internal = 0;
        dr_vec3 nrm = h.droplet.normal;
        double cos_i = -dot(ray.dir, nrm);
        cos_i = cos_i < 0.0 ? 0.0 : (cos_i > 1.0 ? 1.0 : cos_i);
        dr_fresnel f = dr_fresnel_sp(c->n, cos_i, DR_FROM_OUTSIDE);
        if (fresnel_choice(c, &s, &f, phys_rng_next(rng))) {
            ray.origin = h.droplet.point;
            ray.dir = reflect(ray.dir, nrm);
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
            skip = id;
            leave_droplet(&s);
            if (!roulette(&s, depth, c->roulette_depth, rng))
                return;
            continue;
        }
        /* Inside: chord after chord until the path leaves. */
        s.visit_refracted = 1;
        dr_vec3 dir;
        if (!dr_refract(ray.dir, nrm, 1.0 / c->n, &dir))
            return; /* defensive: no TIR entering the denser medium */
        dr_vec3 point_n = nrm;
        int left = 0;
        while (++depth < c->max_depth) {
            dr_sphere_exit e = dr_droplet_exit(drop, point_n, dir);
            dr_rgb beer = rgb_beer(c->chi, e.t);
            s.ts = rgb_mul(s.ts, beer);
            s.tp = rgb_mul(s.tp, beer);
            double ci = dot(dir, e.normal);
            ci = ci < 0.0 ? 0.0 : (ci > 1.0 ? 1.0 : ci);
            dr_fresnel g = dr_fresnel_sp(c->n, ci, DR_FROM_INSIDE);
            if (!roulette(&s, depth, c->roulette_depth, rng))
                return;
            if (fresnel_choice(c, &s, &g, phys_rng_next(rng))) {
                dir = reflect(dir, e.normal);
                point_n = e.normal;
                s.visit_internal++;
                continue;
            }
            dr_vec3 inward = {-e.normal.x, -e.normal.y, -e.normal.z};
            dr_vec3 out_dir;
            if (!dr_refract(dir, inward, c->n, &out_dir))
                return; /* defensive: TIR is R = 1, never chosen to transmit */
            ray.origin = e.point;
            ray.dir = out_dir;
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
            skip = id;
            left = 1;
            break;
        }
        if (!left)
            return;
        leave_droplet(&s);
    }
}
