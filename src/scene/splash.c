/* splash.c — the "splash" droplet generator: water thrown off a tyre's
 * contact patch, each droplet on a ballistic path observed at a random time.
 *
 * Counter-based: every random number is a hash of (seed, droplet index,
 * stream), so droplet i is the same whichever order, thread or chunk
 * computes it, and the output is identical for any thread count. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct splash_params {
    uint64_t seed;
    size_t count;
    dr_vec3 source, source_extent, direction, gravity;
    double spread_degrees;
    double speed, speed_jitter;
    double radius_median, radius_sigma, radius_min, radius_max;
    double time_min, time_max;
    double time_offset; /* frame · frame_time: how far the clock has run */
    int has_floor;
    double floor_y;
} splash_params;

enum {
    STREAM_SOURCE_X,
    STREAM_SOURCE_Y,
    STREAM_SOURCE_Z,
    STREAM_CONE_COS,
    STREAM_CONE_PHI,
    STREAM_SPEED,
    STREAM_RADIUS_U1,
    STREAM_RADIUS_U2,
    STREAM_TIME,
    STREAM_COUNT
};

static uint64_t mix64(uint64_t x)
{
    /* splitmix64's finaliser: a bijection with full avalanche. */
    x += UINT64_C(0x9E3779B97F4A7C15);
    x = (x ^ (x >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    x = (x ^ (x >> 27)) * UINT64_C(0x94D049BB133111EB);
    return x ^ (x >> 31);
}

/* Uniform in (0, 1): never 0, so log() is safe. */
static double uniform(uint64_t seed, uint64_t index, uint64_t stream)
{
    uint64_t h = mix64(mix64(seed) ^ mix64(index * STREAM_COUNT + stream));
    return ((double)(h >> 11) + 0.5) * 0x1.0p-53;
}

static void make_droplet(const splash_params *p, dr_vec3 u_axis, dr_vec3 v_axis,
                         uint64_t i, dr_droplet *d)
{
    const double pi = 3.14159265358979323846;
    uint64_t seed = p->seed;
    dr_vec3 start = {
        p->source.x + p->source_extent.x * (2.0 * uniform(seed, i, STREAM_SOURCE_X) - 1.0),
        p->source.y + p->source_extent.y * (2.0 * uniform(seed, i, STREAM_SOURCE_Y) - 1.0),
        p->source.z + p->source_extent.z * (2.0 * uniform(seed, i, STREAM_SOURCE_Z) - 1.0)};
    /* Uniform over the spherical cap of half-angle spread around direction. */
    double cos_max = cos(p->spread_degrees * pi / 180.0);
    double cos_t = 1.0 - uniform(seed, i, STREAM_CONE_COS) * (1.0 - cos_max);
    double sin_t = sqrt(fmax(0.0, 1.0 - cos_t * cos_t));
    double phi = 2.0 * pi * uniform(seed, i, STREAM_CONE_PHI);
    double a = sin_t * cos(phi), b = sin_t * sin(phi);
    dr_vec3 dir = {cos_t * p->direction.x + a * u_axis.x + b * v_axis.x,
                   cos_t * p->direction.y + a * u_axis.y + b * v_axis.y,
                   cos_t * p->direction.z + a * u_axis.z + b * v_axis.z};
    double speed =
        p->speed * (1.0 + p->speed_jitter * (2.0 * uniform(seed, i, STREAM_SPEED) - 1.0));
    /* Log-normal radius (Box-Muller normal), clamped to [min, max]. */
    double z = sqrt(-2.0 * log(uniform(seed, i, STREAM_RADIUS_U1))) *
               cos(2.0 * pi * uniform(seed, i, STREAM_RADIUS_U2));
    double r = p->radius_median * exp(p->radius_sigma * z);
    r = fmin(fmax(r, p->radius_min), p->radius_max);
    double t = p->time_min + (p->time_max - p->time_min) * uniform(seed, i, STREAM_TIME) +
               p->time_offset;
    d->center.x = start.x + speed * dir.x * t + 0.5 * p->gravity.x * t * t;
    d->center.y = start.y + speed * dir.y * t + 0.5 * p->gravity.y * t * t;
    d->center.z = start.z + speed * dir.z * t + 0.5 * p->gravity.z * t * t;
    d->radius = r;
    /* A droplet that would be below the floor bounces: mirrored above it. */
    if (p->has_floor && d->center.y < p->floor_y + r)
        d->center.y = 2.0 * (p->floor_y + r) - d->center.y;
}

static dr_status parse_radius(sc_ctx *ctx, const json_t *v, const sc_path *path,
                              splash_params *p)
{
    static const char *const keys[] = {"median", "sigma", "min", "max", NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (s || (s = jr_check_keys(&ctx->json, v, path, keys)))
        return s;
    p->radius_sigma = 0.5;
    int has_min = 0, has_max = 0;
    if ((s = jr_number_member(&ctx->json, v, path, "median", 1, &p->radius_median, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "sigma", 0, &p->radius_sigma, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "min", 0, &p->radius_min, &has_min)) ||
        (s = jr_number_member(&ctx->json, v, path, "max", 0, &p->radius_max, &has_max)))
        return s;
    sc_path pm = jr_key(path, "median"), ps = jr_key(path, "sigma"),
            pmin = jr_key(path, "min"), pmax = jr_key(path, "max");
    if ((s = jr_check_gt(&ctx->json, &pm, p->radius_median, 0.0)) ||
        (s = jr_check_ge(&ctx->json, &ps, p->radius_sigma, 0.0)))
        return s;
    if (!has_min)
        p->radius_min = p->radius_median / 10.0;
    if (!has_max)
        p->radius_max = p->radius_median * 10.0;
    if ((s = jr_check_gt(&ctx->json, &pmin, p->radius_min, 0.0)) ||
        (s = jr_check_ge(&ctx->json, &pmax, p->radius_max, p->radius_min)))
        return s;
    return DR_OK;
}

static dr_status parse_params(sc_ctx *ctx, const json_t *v, const sc_path *path,
                              splash_params *p)
{
    static const char *const keys[] = {"generator", "seed", "count", "source", "source_extent",
                                       "direction", "spread_degrees", "speed", "speed_jitter",
                                       "radius", "time_min", "time_max", "gravity", "floor",
                                       "frame_time", NULL};
    static const char *const generators[] = {"splash", NULL};
    int gen = 0;
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    if (s || (s = jr_enum_member(&ctx->json, v, path, "generator", 1, generators, &gen)))
        return s;
    memset(p, 0, sizeof *p);
    p->spread_degrees = 30.0;
    p->speed_jitter = 0.3;
    p->gravity.y = -9.81;
    long long count = 0;
    const json_t *radius = NULL;
    if ((s = jr_u64_member(&ctx->json, v, path, "seed", &p->seed)) ||
        (s = jr_int_member(&ctx->json, v, path, "count", 1, 1, INT64_MAX, &count, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "source", 1, &p->source, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "source_extent", 0, &p->source_extent, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "direction", 1, &p->direction, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "spread_degrees", 0, &p->spread_degrees,
                              NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "speed", 1, &p->speed, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "speed_jitter", 0, &p->speed_jitter, NULL)) ||
        (s = jr_member(&ctx->json, v, path, "radius", 1, &radius)) ||
        (s = jr_number_member(&ctx->json, v, path, "time_min", 0, &p->time_min, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "time_max", 1, &p->time_max, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "gravity", 0, &p->gravity, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "floor", 0, &p->floor_y, &p->has_floor)))
        return s;
    sc_path pr = jr_key(path, "radius");
    if ((s = parse_radius(ctx, radius, &pr, p)))
        return s;
    sc_path pe = jr_key(path, "source_extent"), pd = jr_key(path, "direction"),
            psp = jr_key(path, "spread_degrees"), pv = jr_key(path, "speed"),
            pj = jr_key(path, "speed_jitter"), pt0 = jr_key(path, "time_min"),
            pt1 = jr_key(path, "time_max");
    const double ext[3] = {p->source_extent.x, p->source_extent.y, p->source_extent.z};
    for (size_t i = 0; i < 3; i++) {
        sc_path pi = jr_index(&pe, i);
        if ((s = jr_check_ge(&ctx->json, &pi, ext[i], 0.0)))
            return s;
    }
    if ((s = sc_normalize(ctx, &pd, &p->direction)) ||
        (s = jr_check_range_open(&ctx->json, &psp, p->spread_degrees, 0.0, 180.0)) ||
        (s = jr_check_gt(&ctx->json, &pv, p->speed, 0.0)) ||
        (s = jr_check_ge(&ctx->json, &pj, p->speed_jitter, 0.0)) ||
        (s = p->speed_jitter < 1.0 ? DR_OK
                                   : sc_fail(ctx, DR_ERR_INVALID, &pj, "must be in [0, 1) (got %g)",
                                             p->speed_jitter)) ||
        (s = jr_check_ge(&ctx->json, &pt0, p->time_min, 0.0)) ||
        (s = jr_check_ge(&ctx->json, &pt1, p->time_max, p->time_min)))
        return s;
    /* "frame_time": the clock of an animation (docs/scene.md "Frames"):
     * frame f sees every droplet f·frame_time later on its path. */
    double frame_time = 0.0;
    int has_frame_time = 0;
    sc_path pft = jr_key(path, "frame_time");
    if ((s = jr_number_member(&ctx->json, v, path, "frame_time", 0, &frame_time, &has_frame_time)))
        return s;
    if (has_frame_time) {
        if ((s = jr_check_gt(&ctx->json, &pft, frame_time, 0.0)) || (s = sc_frame_need(ctx, &pft)))
            return s;
        p->time_offset = (double)ctx->frame * frame_time;
    }
    if ((unsigned long long)count > SIZE_MAX) {
        sc_path pc = jr_key(path, "count");
        return sc_fail(ctx, DR_ERR_NOMEM, &pc, "%lld droplets cannot be addressed", count);
    }
    p->count = (size_t)count;
    return DR_OK;
}

dr_status sc_droplets_splash(sc_ctx *ctx, const json_t *v, const sc_path *path,
                             dr_droplet **out, size_t *count)
{
    splash_params p;
    dr_status s = parse_params(ctx, v, path, &p);
    if (s)
        return s;
    sc_path pc = jr_key(path, "count");
    dr_droplet *d;
    if ((s = sc_alloc_droplets(ctx, &pc, p.count, &d)))
        return s;
    /* u, v: a fixed orthonormal pair around the throw direction. */
    dr_vec3 not_parallel = fabs(p.direction.y) < 0.9 ? (dr_vec3){0, 1, 0} : (dr_vec3){1, 0, 0};
    double k = not_parallel.x * p.direction.x + not_parallel.y * p.direction.y + not_parallel.z * p.direction.z;
    dr_vec3 u = {not_parallel.x - k * p.direction.x, not_parallel.y - k * p.direction.y,
                 not_parallel.z - k * p.direction.z};
    double ul = sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    u.x /= ul;
    u.y /= ul;
    u.z /= ul;
    dr_vec3 w = {p.direction.y * u.z - p.direction.z * u.y,
                 p.direction.z * u.x - p.direction.x * u.z,
                 p.direction.x * u.y - p.direction.y * u.x};
    for (size_t i = 0; i < p.count; i++) {
        make_droplet(&p, u, w, (uint64_t)i, &d[i]);
        dr_error why;
        if (dr_droplet_check(&d[i], NULL, &why) != DR_OK) {
            free(d);
            return sc_fail(ctx, DR_ERR_INVALID, path,
                           "generated droplet %zu: %s (parameters too large or too small?)", i,
                           why.message);
        }
    }
    *out = d;
    *count = p.count;
    return DR_OK;
}
