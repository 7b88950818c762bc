/* test_embree_range.c — Embree's valid float range (dr_geometry_limits.h:
 * |coordinate| <= FLT_LARGE = 1.844e18 for every ray origin, direction,
 * point query and primitive bound) against the tracer and the renderers:
 *
 *  1. the frame (src/trace/frame.c) of any box within the geometry rule
 *     hands Embree float rays and bounds within the derived bound
 *     DR_COORDINATE_MAX (1 + 2^-16) < FLT_LARGE, for rays from anywhere
 *     within the rule (the eye on a corner included);
 *  2. a tracer whose droplets and mesh touch ±DR_COORDINATE_MAX: no query
 *     is refused and every query agrees with a brute-force double
 *     reference (no primitive was left out of Embree's BVH);
 *  3. queries outside the range (a NaN origin, a direction that is not
 *     unit, an origin 1e300 away, a NaN point) are refused instead of being
 *     handed to Embree, whose assertion would abort: "no hit", counted, and
 *     reported by dr_tracer_check_rays with the query and its ray;
 *  4. the rule's boundary: |c| + r = 1e18 passes, the next double fails;
 *  5. end to end: the scene that aborted the process (two concentric
 *     droplets at 1.61e19) is refused at load with its JSON path, and a
 *     scene at the rule's edge renders in the model and physical backends
 *     with the droplet in view. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dropref/dr_geometry_limits.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_trace.h"
#include "frame.h"
#include "harness.h"

#define L DR_COORDINATE_MAX

static dr_vec3 random_point(th_rng *rng, double half)
{
    dr_vec3 p = {half * (2.0 * th_uniform(rng) - 1.0), half * (2.0 * th_uniform(rng) - 1.0),
                 half * (2.0 * th_uniform(rng) - 1.0)};
    return p;
}

static dr_vec3 unit(dr_vec3 v)
{
    double n = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 u = {v.x / n, v.y / n, v.z / n};
    return u;
}

static dr_vec3 random_unit(th_rng *rng)
{
    for (;;) {
        dr_vec3 v = random_point(rng, 1.0);
        double n2 = v.x * v.x + v.y * v.y + v.z * v.z;
        if (n2 > 1e-4 && n2 <= 1.0)
            return unit(v);
    }
}

static double max_abs3(double a, double b, double c)
{
    return fmax(fabs(a), fmax(fabs(b), fabs(c)));
}

/* 1: boxes within the rule, rays from within it. */
static void check_frame(void)
{
    th_rng rng = th_rng_seeded(11);
    const double bound = L * (1.0 + ldexp(1.0, -16));
    double worst_org = 0.0, worst_bounds = 0.0;
    int out_of_range = 0, ready = 0;
    for (int b = 0; b < 200; b++) {
        /* The whole cube, then random boxes inside it (any of them is the box
         * of some scene within the rule). */
        dr_vec3 p = random_point(&rng, L), q = random_point(&rng, L);
        dr_box box = dr_box_empty();
        if (b == 0) {
            dr_vec3 lo = {-L, -L, -L}, hi = {L, L, L};
            dr_box_add(&box, lo, hi);
        } else {
            dr_vec3 lo = {fmin(p.x, q.x), fmin(p.y, q.y), fmin(p.z, q.z)};
            dr_vec3 hi = {fmax(p.x, q.x), fmax(p.y, q.y), fmax(p.z, q.z)};
            dr_box_add(&box, lo, hi);
        }
        dr_frame frame = dr_frame_from_box(box);
        struct RTCBounds rb = dr_frame_bounds(&frame, box.lo, box.hi);
        worst_bounds = fmax(worst_bounds, max_abs3(rb.lower_x, rb.lower_y, rb.lower_z));
        worst_bounds = fmax(worst_bounds, max_abs3(rb.upper_x, rb.upper_y, rb.upper_z));
        for (int r = 0; r < 500; r++) {
            dr_ray ray;
            /* Origins anywhere in the rule's cube, the corners (where an eye
             * may sit) a tenth of the time; directions toward the box. */
            ray.origin = random_point(&rng, L);
            if (r % 10 == 0) {
                ray.origin.x = (r & 32) ? L : -L;
                ray.origin.y = (r & 64) ? L : -L;
                ray.origin.z = (r & 128) ? L : -L;
            }
            dr_vec3 target = {box.lo.x + th_uniform(&rng) * (box.hi.x - box.lo.x),
                              box.lo.y + th_uniform(&rng) * (box.hi.y - box.lo.y),
                              box.lo.z + th_uniform(&rng) * (box.hi.z - box.lo.z)};
            dr_vec3 to = {target.x - ray.origin.x, target.y - ray.origin.y,
                          target.z - ray.origin.z};
            ray.dir = r % 7 == 0 ? random_unit(&rng) : unit(to);
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
            struct RTCRay fr;
            double shift;
            dr_frame_ray_result res = dr_frame_ray(&frame, &ray, &fr, &shift);
            if (res == DR_FRAME_RAY_OUT_OF_RANGE)
                out_of_range++;
            if (res != DR_FRAME_RAY_READY)
                continue;
            ready++;
            worst_org = fmax(worst_org, max_abs3(fr.org_x, fr.org_y, fr.org_z));
        }
    }
    printf("frame: %d rays set up, largest |org| = %.9g, largest |bound| = %.9g "
           "(derived bound %.6g, Embree's FLT_LARGE %.6g)\n",
           ready, worst_org, worst_bounds, bound, (double)(float)DR_EMBREE_FLT_LARGE);
    th_check(ready > 50000, "frame: only %d of 100000 rays met their box", ready);
    th_measure_le("frame: rays refused within the rule", out_of_range, 0);
    th_measure_le("frame: largest |float ray origin| / DR_COORDINATE_MAX", worst_org / L,
                  1.0 + ldexp(1.0, -16));
    th_measure_le("frame: largest |float primitive bound| / DR_COORDINATE_MAX",
                  worst_bounds / L, 1.0 + ldexp(1.0, -16));
    th_check(bound < (double)(float)DR_EMBREE_FLT_LARGE,
             "derived bound %.6g is not below FLT_LARGE", bound);
}

enum { EDGE_RANDOM = 120, EDGE_COUNT = 8 + 2 + EDGE_RANDOM };

/* Front hit of the exact ray on droplet d, origin outside: 1 and *t. */
static int brute_front(const dr_ray *ray, const dr_droplet *d, double *t)
{
    dr_vec3 oc = {d->center.x - ray->origin.x, d->center.y - ray->origin.y,
                  d->center.z - ray->origin.z};
    double b = oc.x * ray->dir.x + oc.y * ray->dir.y + oc.z * ray->dir.z;
    dr_vec3 perp = {oc.x - b * ray->dir.x, oc.y - b * ray->dir.y, oc.z - b * ray->dir.z};
    double h2 = d->radius * d->radius - (perp.x * perp.x + perp.y * perp.y + perp.z * perp.z);
    double c2 = oc.x * oc.x + oc.y * oc.y + oc.z * oc.z - d->radius * d->radius;
    if (h2 < 0.0 || c2 <= 0.0 || b <= 0.0)
        return 0;
    *t = b - sqrt(h2);
    return *t >= ray->tmin && *t <= ray->tmax;
}

/* 2: a tracer at the rule's edge. */
static void check_edge_tracer(void)
{
    static dr_droplet d[EDGE_COUNT];
    const double r = L / 4.0; /* (L − r) + r = L exactly */
    for (int k = 0; k < 8; k++) {
        d[k].center.x = (k & 1) ? L - r : -(L - r);
        d[k].center.y = (k & 2) ? L - r : -(L - r);
        d[k].center.z = (k & 4) ? L - r : -(L - r);
        d[k].radius = r;
    }
    d[8] = (dr_droplet){{0.0, 0.0, 0.0}, 1.0};
    d[9] = (dr_droplet){{1e3, 2e3, -5e2}, 10.0};
    th_rng rng = th_rng_seeded(12);
    for (int k = 10; k < EDGE_COUNT; k++) {
        d[k].radius = L * 0.02 * th_uniform(&rng);
        d[k].center = random_point(&rng, L - d[k].radius);
    }
    for (int k = 0; k < EDGE_COUNT; k++) {
        dr_error err;
        th_check(dr_droplet_check(&d[k], NULL, &err) == DR_OK, "edge droplet %d: %s", k,
                 err.message);
    }
    /* A floor square at z = −L spanning the whole cube. */
    const float f = (float)L; /* 999999984306749440 <= L */
    float pos[12] = {-f, -f, -f, f, -f, -f, f, f, -f, -f, f, -f};
    uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    dr_mesh mesh = {4, pos, 2, idx, {0.5, 0.5, 0.5}};
    dr_tracer_desc desc = {0};
    desc.droplets = d;
    desc.droplet_count = EDGE_COUNT;
    desc.meshes = &mesh;
    desc.mesh_count = 1;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (!th_check(dr_tracer_create(&desc, &tracer, &err) == DR_OK, "edge tracer: %s",
                  err.message))
        return;
    int layer_mismatch = 0, near_missing = 0, floor_mismatch = 0, occlusion_mismatch = 0;
    double worst_t = 0.0, worst_floor = 0.0;
    int aimed = 0;
    for (int n = 0; n < 4000; n++) {
        int target = n % EDGE_COUNT;
        dr_ray ray;
        ray.origin = random_point(&rng, L);
        if (n % 5 == 0) { /* an eye on a corner of the rule's cube */
            ray.origin.x = (n & 8) ? L : -L;
            ray.origin.y = (n & 16) ? L : -L;
            ray.origin.z = (n & 32) ? L : -L;
        }
        dr_vec3 to = {d[target].center.x - ray.origin.x, d[target].center.y - ray.origin.y,
                      d[target].center.z - ray.origin.z};
        double dist2 = to.x * to.x + to.y * to.y + to.z * to.z;
        if (dist2 <= d[target].radius * d[target].radius * 1.0001)
            continue; /* inside the droplet it aims at */
        ray.dir = unit(to);
        ray.tmin = 0.0;
        ray.tmax = INFINITY;
        aimed++;
        /* Brute force: the nearest front hits in order. */
        enum { K = 8 };
        double want_t[K];
        uint32_t want_id[K];
        int want = 0;
        for (uint32_t k = 0; k < EDGE_COUNT; k++) {
            double t;
            if (!brute_front(&ray, &d[k], &t))
                continue;
            int j = want < K ? want++ : K;
            if (j == K && !(t < want_t[K - 1]))
                continue;
            if (j == K)
                j = K - 1;
            while (j > 0 && want_t[j - 1] > t) {
                want_t[j] = want_t[j - 1];
                want_id[j] = want_id[j - 1];
                j--;
            }
            want_t[j] = t;
            want_id[j] = k;
        }
        dr_droplet_hit hits[K];
        int got = dr_tracer_droplet_layers(tracer, &ray, NULL, K, hits);
        /* Ties and grazing hits aside (none at these sizes), the same
         * droplets in the same order, at the same distances. */
        int same = got == want;
        for (int k = 0; same && k < got; k++) {
            double rel = fabs(hits[k].t - want_t[k]) / want_t[k];
            worst_t = fmax(worst_t, rel);
            same = hits[k].droplet == want_id[k] && rel <= 1e-9;
        }
        layer_mismatch += !same;
        occlusion_mismatch += dr_tracer_droplet_occluded(tracer, &ray, NULL) != (want > 0);
        dr_droplet_hit nearest;
        int nh = dr_tracer_droplet_nearest(tracer, &ray, DR_NO_DROPLET, &nearest);
        occlusion_mismatch += nh != (want > 0) || (nh && nearest.droplet != want_id[0]);
        occlusion_mismatch +=
            dr_tracer_droplet_blocked(tracer, &ray, DR_NO_DROPLET) != (want > 0);
        /* The point query at the target's centre finds it. */
        uint32_t found[EDGE_COUNT];
        size_t nf = dr_tracer_droplets_near(tracer, d[target].center, 1.0, L * 0.25, found,
                                            EDGE_COUNT);
        int has = 0;
        for (size_t k = 0; k < nf && k < EDGE_COUNT; k++)
            has |= found[k] == (uint32_t)target;
        near_missing += !has;
        /* The floor, for rays going down: t = (o.z + f) / −dir.z. */
        if (ray.dir.z < -0.1) {
            double want_floor = (ray.origin.z + (double)f) / -ray.dir.z;
            dr_vec3 at = {ray.origin.x + want_floor * ray.dir.x,
                          ray.origin.y + want_floor * ray.dir.y, 0.0};
            int inside = fabs(at.x) < 0.999 * (double)f && fabs(at.y) < 0.999 * (double)f;
            dr_opaque_hit oh;
            int hit = dr_tracer_intersect_opaque(tracer, &ray, &oh);
            if (inside && want_floor > 1e-3 * L) {
                double rel = hit ? fabs(oh.t - want_floor) / want_floor : 1.0;
                worst_floor = fmax(worst_floor, rel);
                floor_mismatch += !hit || rel > 1e-9;
            }
        }
    }
    dr_tracer_stats st;
    dr_tracer_get_stats(tracer, &st);
    printf("edge tracer: %d rays aimed at %d droplets touching +-%g, worst relative |t - "
           "t_ref| %.3g (droplets), %.3g (floor); %llu queries refused\n",
           aimed, EDGE_COUNT, L, worst_t, worst_floor, st.refused_queries);
    th_measure_le("edge: layer lists differing from brute force", layer_mismatch, 0);
    th_measure_le("edge: occlusion / nearest / shadow answers differing", occlusion_mismatch,
                  0);
    th_measure_le("edge: point queries missing their droplet", near_missing, 0);
    th_measure_le("edge: floor hits differing from the plane", floor_mismatch, 0);
    th_measure_le("edge: queries refused", (double)st.refused_queries, 0);
    dr_error_clear(&err);
    th_check(dr_tracer_check_rays(tracer, &err) == DR_OK, "edge: check_rays: %s",
             err.message);
    dr_tracer_destroy(tracer);
}

/* 3: queries outside the range are refused, counted and reported. */
static void check_refusals(void)
{
    dr_droplet d[2] = {{{0.0, 0.0, 0.0}, 1.0}, {{3.0, 0.0, 0.0}, 0.5}};
    /* A wall at x = 5 across the rays' plane z = 0. */
    float pos[9] = {5, -5, -2, 5, 5, -2, 5, 0, 2};
    uint32_t idx[3] = {0, 1, 2};
    dr_mesh mesh = {3, pos, 1, idx, {0.5, 0.5, 0.5}};
    dr_tracer_desc desc = {0};
    desc.droplets = d;
    desc.droplet_count = 2;
    desc.meshes = &mesh;
    desc.mesh_count = 1;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (!th_check(dr_tracer_create(&desc, &tracer, &err) == DR_OK, "refusals: %s",
                  err.message))
        return;
    const double s = sqrt(0.5);
    struct {
        const char *what;
        dr_ray ray;
    } bad[] = {
        {"NaN origin", {{NAN, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.0, INFINITY}},
        {"direction 1e30 long", {{-10.0, 0.0, 0.0}, {1e30, 0.0, 0.0}, 0.0, INFINITY}},
        /* Its start on the box rounds by ~1e284: far outside the range. */
        {"origin 1e300 away", {{-1e300, -1e300, 0.0}, {s, s, 0.0}, 0.0, INFINITY}},
    };
    int count = (int)(sizeof bad / sizeof bad[0]), answered = 0;
    for (int i = 0; i < count; i++) {
        dr_droplet_hit h[4];
        dr_opaque_hit oh;
        int any = dr_tracer_droplet_layers(tracer, &bad[i].ray, NULL, 4, h) +
                  dr_tracer_droplet_occluded(tracer, &bad[i].ray, NULL) +
                  dr_tracer_droplet_nearest(tracer, &bad[i].ray, DR_NO_DROPLET, h) +
                  dr_tracer_droplet_blocked(tracer, &bad[i].ray, DR_NO_DROPLET) +
                  dr_tracer_intersect_opaque(tracer, &bad[i].ray, &oh);
        th_check(any == 0, "%s: a refused query answered a hit (%d)", bad[i].what, any);
        answered += 5;
        dr_tracer_stats st;
        dr_tracer_get_stats(tracer, &st);
        th_check(st.refused_queries == (unsigned long long)answered,
                 "%s: %llu queries refused, want %d", bad[i].what, st.refused_queries,
                 answered);
    }
    dr_vec3 nan_point = {0.0, NAN, 0.0};
    uint32_t found[2];
    th_check(dr_tracer_droplets_near(tracer, nan_point, 1.0, 1.0, found, 2) == 0,
             "NaN point query answered");
    answered++;
    dr_tracer_stats st;
    dr_tracer_get_stats(tracer, &st);
    th_measure_le("refusals: |refused - queries outside the range|",
                  fabs((double)st.refused_queries - answered), 0);
    dr_error_clear(&err);
    dr_status status = dr_tracer_check_rays(tracer, &err);
    printf("refusals: %s\n", err.message);
    char want[128];
    snprintf(want, sizeof want, "%d queries were not traced", answered);
    th_check(status == DR_ERR_INVALID && strstr(err.message, want) &&
                 strstr(err.message, "the first is: a droplet layers ray from (nan, 0, 0) "
                                     "along (1, 0, 0)") &&
                 strstr(err.message, "1.844e+18"),
             "refusals: %s \"%s\"", dr_status_name(status), err.message);
    dr_tracer_destroy(tracer);

    /* A tracer whose only refusal is a point query names it so. */
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK)
        return;
    dr_vec3 far_point = {1e300, 0.0, 0.0};
    dr_tracer_droplets_near(tracer, far_point, 2.0, 1.0, found, 2);
    status = dr_tracer_check_rays(tracer, &err);
    th_check(status == DR_ERR_INVALID &&
                 strstr(err.message, "1 query was not traced") &&
                 strstr(err.message, "it is: a point query at (1.0000000000000001e+300, 0, 0) "
                                     "of radius 2"),
             "point refusal: %s \"%s\"", dr_status_name(status), err.message);
    dr_tracer_destroy(tracer);
}

/* 4: the boundary of the rule (|c| + r is rounded in double: the centre's
 * next double, 128 above, takes the sum to L's next double). */
static void check_rule_boundary(void)
{
    dr_error err;
    dr_error_clear(&err);
    dr_droplet at = {{0.0, 0.0, L - L / 4.0}, L / 4.0};
    th_check(dr_droplet_check(&at, NULL, &err) == DR_OK, "|c| + r = L refused: %s",
             err.message);
    dr_droplet past = at;
    past.center.z = nextafter(at.center.z, INFINITY);
    dr_droplet_part part = DR_DROPLET_X;
    th_check(dr_droplet_check(&past, &part, &err) == DR_ERR_INVALID &&
                 part == DR_DROPLET_Z &&
                 strstr(err.message, "|centre| + radius = 1.0000000000000001e+18 exceeds 1e+18 "
                                     "(Embree's float range"),
             "|c| + r just above L: \"%s\"", err.message);
    printf("rule: %s\n", err.message);
    float v[3] = {0.0f, (float)L, 0.0f};
    th_check(dr_vertex_check(v, &err) == DR_OK, "vertex at (float)L refused: %s", err.message);
    v[1] = nextafterf((float)L, INFINITY);
    th_check(dr_vertex_check(v, &err) == DR_ERR_INVALID && strstr(err.message, "|x| <= 1e+18"),
             "vertex above L: \"%s\"", err.message);
}

static const char *scene_json(char *out, size_t size, const char *camera, const char *droplets)
{
    snprintf(out, size,
             "{\"format\": \"dropref-scene/1\", \"camera\": %s,"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.2, 0.1, 0.05]},"
             " \"light\": {\"direction\": [-0.3, -1, -0.2], \"intensity\": [2, 2, 2]},"
             " \"environment\": {\"type\": \"constant\", \"color\": [0.3, 0.4, 0.5]},"
             " \"droplets\": %s, \"render\": {\"spp\": 2, \"layers\": 2}}",
             camera, droplets);
    return out;
}

/* 5: through the loader and the backends. */
static void check_end_to_end(void)
{
    char json[2048];
    dr_scene *scene = NULL;
    dr_error err;
    scene_json(json, sizeof json,
               "{\"type\": \"perspective\", \"position\": [0, 0.5, 4], \"look_at\": [0, 0, 0],"
               " \"fov_y_degrees\": 40, \"width\": 8, \"height\": 8}",
               "[[1.61e19, 1.61e19, 1.61e19, 1.61e19], [1.61e19, 1.61e19, 1.61e19, 2]]");
    dr_status st = dr_scene_from_string(json, "concentric.json", NULL, NULL, &scene, &err);
    printf("concentric droplets at 1.61e19: %s\n", err.message);
    th_check(st == DR_ERR_INVALID &&
                 strstr(err.message, "concentric.json: $.droplets[0][3]: |centre| + radius = "
                                     "3.22e+19 exceeds 1e+18"),
             "concentric droplets: %s \"%s\"", dr_status_name(st), err.message);
    dr_scene_destroy(scene);
    scene = NULL;

    /* The eye on the cube's corner, a droplet touching it on three faces
     * in view, the other at the opposite corner. */
    scene_json(json, sizeof json,
               "{\"type\": \"perspective\", \"position\": [1e18, 1e18, 1e18],"
               " \"look_at\": [7.5e17, 7.5e17, 7.5e17], \"fov_y_degrees\": 60,"
               " \"width\": 8, \"height\": 8, \"near\": 1, \"far\": 1e18}",
               "[[7.5e17, 7.5e17, 7.5e17, 2.5e17], [-7.5e17, -7.5e17, -7.5e17, 2.5e17]]");
    if (!th_check(dr_scene_from_string(json, "edge.json", NULL, NULL, &scene, &err) == DR_OK,
                  "edge scene refused: %s", err.message))
        return;
    /* Every backend that traces on the CPU. */
    const char *backends[16];
    int count = 0;
    for (size_t i = 0; i < dr_backend_count() && count < 16; i++)
        if (dr_backend_at(i)->caps & DR_BACKEND_CAP_ROWS)
            backends[count++] = dr_backend_at(i)->name;
    for (int b = 0; b < count; b++) {
        dr_render_desc desc = {0};
        desc.scene = scene;
        desc.backend = backends[b];
        desc.threads = 1;
        dr_image *r = NULL;
        st = dr_render(&desc, &r, &err);
        if (!th_check(st == DR_OK, "edge scene, %s: %s", backends[b],
                      err.message))
            continue;
        const float *alpha = dr_image_channel(r, "A");
        const float *red = dr_image_channel(r, "R");
        double covered = 0.0;
        int finite = 1;
        for (int p = 0; p < 64; p++) {
            covered += alpha ? (double)alpha[p] : 0.0;
            finite &= red && isfinite(red[p]) && alpha && isfinite(alpha[p]);
        }
        printf("edge scene, %s backend: coverage %.3g of 64 pixels\n",
               backends[b], covered);
        th_check(finite, "edge scene, %s: non-finite pixels", backends[b]);
        th_check(covered > 16.0, "edge scene, %s: the droplet in view covers %.3g pixels",
                 backends[b], covered);
        dr_image_destroy(r);
    }
    dr_scene_destroy(scene);
}

int main(void)
{
    check_frame();
    check_edge_tracer();
    check_refusals();
    check_rule_boundary();
    check_end_to_end();
    return th_finish("trace_embree_range");
}
