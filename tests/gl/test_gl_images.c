/* test_gl_images.c — the GL path against the oracle (dr_render with the
 * hemisphere silhouette, spp 1, the same pixel centres): one sphere
 * (orthographic and perspective), a grid at many distances, overlapping
 * droplets peeled into K layers, a droplet crossing the ground, and ~200
 * droplets. For each scene, the tessellation with each normal mode and the
 * impostor: per-term and beauty max/mean absolute error, the interior and
 * the silhouette band apart, and the silhouette deviation in pixels — the
 * distance from each pixel centre that one image covers and the other does
 * not to the droplet's exact projected outline (computed here from the
 * spheres). The LOD formula promises ≤ Δp (× 1/cos²θ off axis in
 * perspective, docs/model.md §2) wherever the tessellation cap allows;
 * droplets past the cap are reported. The impostor's outline is the
 * sphere's: a pixel covered by one image only must be one that float
 * rounding decides (the ray grazes the rim, or the hit lies within the
 * float depth test's rounding of an opaque surface the droplet crosses).
 * SKIP (77) when the probe at the start finds no GL 4 context for the
 * pipeline (gl_test_util.h); a render that fails after it fails the test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_trace.h"
#include "gl_render_util.h"
#include "gl_compare.h"
#include "gl_test_util.h"
#include "harness.h"

/* Float-level interior error with the exact normal: relative to each
 * layer's peak in the interior. */
static const double exact_rel_limit = 2e-3;
/* With interpolated normals the shading normal is off by the chord's sag;
 * bounded loosely (mean relative to peak, beauty only). */
static const double interp_mean_rel_limit = 0.06;
static const double interp_beauty_max_rel_limit = 0.6;
/* Outline sampling (720 points) and float rounding. */
static const double outline_slack_px = 0.02;

typedef struct scene_case {
    const char *name;
    char *json;
} scene_case;

static char *scene_json(const char *camera, const char *extra, const char *droplets, const char *render)
{
    static const char fmt[] =
        "{\"format\": \"dropref-scene/1\", \"camera\": %s,"
        " \"liquid\": {\"n\": 1.33, \"absorption\": [0.9, 0.35, 0.1], \"diffuse\": [0.05, 0.07, 0.09],"
        "  \"roughness\": 0.3, \"specular_weight\": 1.0},"
        " \"light\": {\"direction\": [0.4, -0.6, -0.7], \"intensity\": [3, 3, 3]},"
        " \"environment\": {\"type\": \"sky\", \"zenith\": [0.15, 0.3, 0.8], \"horizon\": [0.8, 0.85, 0.9],"
        "  \"ground\": [0.25, 0.22, 0.2]}%s,"
        " \"droplets\": %s, \"render\": %s}";
    size_t n = strlen(fmt) + strlen(camera) + strlen(extra) + strlen(droplets) + strlen(render) + 1;
    char *s = malloc(n);
    snprintf(s, n, fmt, camera, extra, droplets, render);
    return s;
}

static char *grid_droplets(void)
{
    char *s = malloc(4096);
    size_t len = (size_t)snprintf(s, 4096, "[");
    for (int k = 0; k < 16; k++) {
        double x = -1.2 + 0.8 * (k % 4), y = -0.9 + 0.6 * (k / 4);
        double z = -1.0 - 0.9 * k; /* 1 .. 14.5 units beyond the look-at point */
        double scale = (6.0 - z) / 6.0;
        len += (size_t)snprintf(s + len, 4096 - len, "%s[%.4f, %.4f, %.4f, %.4f]", k ? ", " : "",
                                x * scale, y * scale, z, 0.18 * scale);
    }
    snprintf(s + len, 4096 - len, "]");
    return s;
}

static char *many_droplets(void)
{
    char *s = malloc(32768);
    size_t len = (size_t)snprintf(s, 32768, "[");
    th_rng rng = th_rng_seeded(7);
    for (int k = 0; k < 200; k++) {
        double x = -1.3 + 2.6 * th_uniform(&rng), y = 0.15 + 1.2 * th_uniform(&rng);
        double z = -1.5 + 2.0 * th_uniform(&rng), r = 0.06 + 0.1 * th_uniform(&rng);
        len += (size_t)snprintf(s + len, 32768 - len, "%s[%.4f, %.4f, %.4f, %.4f]", k ? ", " : "", x,
                                y, z, r);
    }
    snprintf(s + len, 32768 - len, "]");
    return s;
}

static dr_image *render_oracle(const dr_scene *scene)
{
    dr_render_desc d = {0};
    d.scene = scene;
    d.spp = 1;
    d.silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
    dr_image *r = NULL;
    dr_error err = {0};
    if (dr_render(&d, &r, &err) != DR_OK) {
        th_check(0, "oracle render: %s", err.message);
        return NULL;
    }
    return r;
}

/* The GL variants each scene is drawn with. */
typedef enum variant { EXACT_NORMAL, INTERPOLATED, IMPOSTOR, VARIANT_COUNT } variant;
static const char *const variant_names[VARIANT_COUNT] = {"exact normal", "interpolated normal",
                                                         "impostor"};

static dr_image *render_gl(const dr_scene *scene, variant v, gl_stats *stats)
{
    dr_render_desc d = {0};
    char options[128];
    d.options = gru_options(options, sizeof options,
                            v == IMPOSTOR ? GL_GEOMETRY_IMPOSTOR : GL_GEOMETRY_TESSELLATION, 0, 0,
                            v == EXACT_NORMAL);
    d.scene = scene;
    d.spp = 1;
    dr_image *r = NULL;
    dr_error err = {0};
    dr_status st = gru_render(&d, stats, NULL, &r, &err);
    th_check(st == DR_OK, "gru_render (GL, %s, %s): %s: %s", dr_scene_get(scene)->name,
             variant_names[v], dr_status_name(st), err.message);
    return r;
}

/* The silhouette deviation: for every pixel covered by exactly one image,
 * the distance of its centre to the nearest exact outline, held to that
 * droplet's limit unless its level was capped. */
/* The LOD of droplet i as the GL path computes it. */
static dr_lod droplet_lod(const dr_scene_data *s, size_t i, int cap)
{
    double proj[16];
    dr_camera_projection_matrix(&s->camera, proj);
    const dr_droplet *dp = &s->droplets[i];
    dr_lod_desc ld = {0};
    ld.radius = dp->radius;
    dr_vec3 e = {dp->center.x - s->camera.position.x, dp->center.y - s->camera.position.y,
                 dp->center.z - s->camera.position.z};
    ld.distance = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    ld.width = (int)s->camera.width;
    ld.height = (int)s->camera.height;
    ld.sx = proj[0];
    ld.sy = proj[5];
    ld.dp = s->render.lod_dp;
    ld.ortho = s->camera.type == DR_CAMERA_ORTHOGRAPHIC;
    ld.cap = cap;
    dr_lod lod;
    dr_lod_compute(&ld, &lod, NULL);
    return lod;
}

/* A pixel the oracle gives droplet i and GL does not, where the sphere's
 * front hit lies within the tessellation's sag of the opaque surface along
 * the ray: the polygon, inside the sphere, dips below the surface first
 * (the droplet crosses the surface). cap < 0: the impostor, where the
 * allowance is the float depth test's rounding (either image may cover). */
static int at_surface_crossing(const dr_scene_data *s, const dr_tracer *tracer, int i, int j,
                               size_t droplet, int cap)
{
    dr_ray ray;
    dr_camera_ray(&s->camera, i + 0.5, j + 0.5, &ray.origin, &ray.dir);
    ray.tmin = 0.0;
    ray.tmax = INFINITY;
    dr_opaque_hit hit;
    if (!dr_tracer_intersect_opaque(tracer, &ray, &hit))
        return 0;
    const dr_droplet *d = &s->droplets[droplet];
    dr_vec3 f = {ray.origin.x - d->center.x, ray.origin.y - d->center.y, ray.origin.z - d->center.z};
    double b = -(f.x * ray.dir.x + f.y * ray.dir.y + f.z * ray.dir.z);
    dr_vec3 q = {f.x + b * ray.dir.x, f.y + b * ray.dir.y, f.z + b * ray.dir.z};
    double h = d->radius * d->radius - (q.x * q.x + q.y * q.y + q.z * q.z);
    if (h < 0.0)
        return 0;
    double t = b - sqrt(h);
    dr_vec3 n = {(f.x + t * ray.dir.x) / d->radius, (f.y + t * ray.dir.y) / d->radius,
                 (f.z + t * ray.dir.z) / d->radius};
    double c = fabs(n.x * ray.dir.x + n.y * ray.dir.y + n.z * ray.dir.z);
    if (cap < 0) {
        /* The impostor's hit is the sphere's, and it meets the opaque depth
         * in a 32-bit float depth test: window depth ulps (2^-24 near 1)
         * over its slope f n / ((f − n) z²) at view depth z, a few of them. */
        const dr_camera *cam = &s->camera;
        dr_vec3 fwd = dr_camera_forward(cam);
        double z = hit.t * (ray.dir.x * fwd.x + ray.dir.y * fwd.y + ray.dir.z * fwd.z);
        double n_ = cam->near_plane, f_ = cam->far_plane;
        double slope = cam->type == DR_CAMERA_ORTHOGRAPHIC ? 1.0 / (f_ - n_) : f_ * n_ / ((f_ - n_) * z * z);
        return fabs(hit.t - t) <= 16.0 * 0x1.0p-24 / slope;
    }
    dr_lod lod = droplet_lod(s, droplet, cap);
    /* The widest angle a facet spans: around the rim (the ring sector) or
     * across the outermost band of rings, from asin(1 − 2/L) to π/2. */
    double band = 1.5707963267948966 - asin(lod.level > 2 ? 1.0 - 2.0 / lod.level : 0.0);
    double span = dr_lod_ring_max_sector(lod.level);
    if (band > span)
        span = band;
    double sag = d->radius * (1.0 - cos(0.5 * span));
    return hit.t - t <= sag / (c > 0.05 ? c : 0.05) + 1e-9;
}

/* The impostor: every pixel covered by one image only must be decided by
 * float rounding (gc_rim_rounding, or the depth test at a crossing); they
 * are counted and bounded by the pixel centres in those bands. */
static void check_impostor_silhouette(const char *label, const dr_scene_data *s, const gc_regions *g,
                                      const dr_image *oracle, const dr_image *gl,
                                      const dr_tracer *tracer)
{
    gc_outlines o = gc_outlines_make(s);
    const float *ao = dr_image_channel(oracle, "A"), *ag = dr_image_channel(gl, "A");
    const float *io = dr_image_channel(oracle, "id.id"), *ig = dr_image_channel(gl, "id.id");
    int rim = 0, crossing = 0, unexplained = 0;
    double worst = 0.0;
    for (int j = 0; j < g->height; j++)
        for (int i = 0; i < g->width; i++) {
            size_t p = (size_t)j * (size_t)g->width + (size_t)i;
            int co = gc_covered(ao, io, p), cg = gc_covered(ag, ig, p);
            if (co == cg)
                continue;
            size_t which = (size_t)(co ? io[p] : ig[p]), nearest;
            double d = gc_outline_distance(&o, i + 0.5, j + 0.5, &nearest);
            if (d > worst)
                worst = d;
            int near_plane;
            if (gc_rim_rounding(s, i, j, which, &near_plane) || near_plane)
                rim++;
            else if (at_surface_crossing(s, tracer, i, j, which, -1))
                crossing++;
            else {
                unexplained++;
                if (unexplained <= 5)
                    printf("  %s: pixel (%d, %d) covered by %s only (droplet %zu), %.3g px from its outline\n",
                           label, i, j, co ? "the oracle" : "GL", which, d);
            }
        }
    printf("  %s: %d mismatched coverage pixels: %d where the ray grazes the rim (or the near plane) "
           "within float rounding, %d at a crossing within the depth test's rounding, %d otherwise; max "
           "%.3g px from the exact outline\n",
           label, g->mismatched, rim, crossing, unexplained, worst);
    char name[300];
    snprintf(name, sizeof name, "%s coverage mismatches not decided by float rounding", label);
    th_measure_le(name, (double)unexplained, 0.0);
    /* A rounding band is far below a pixel wide: a handful of pixel centres
     * per image land in it at most. */
    snprintf(name, sizeof name, "%s coverage mismatches decided by float rounding / outline pixels", label);
    size_t band = 0;
    for (size_t p = 0; p < (size_t)g->width * (size_t)g->height; p++)
        band += g->region[p] == 2;
    th_measure_le(name, band ? (double)(rim + crossing) / (double)band : 0.0, 0.01);
    gc_outlines_free(&o);
}

static void check_silhouette(const char *label, const dr_scene_data *s, const gc_regions *g,
                             const dr_image *oracle, const dr_image *gl, int cap,
                             const dr_tracer *tracer)
{
    gc_outlines o = gc_outlines_make(s);
    const float *ao = dr_image_channel(oracle, "A"), *ag = dr_image_channel(gl, "A");
    const float *io = dr_image_channel(oracle, "id.id"), *ig = dr_image_channel(gl, "id.id");
    double worst_ratio = 0.0, worst = 0.0, worst_capped = 0.0;
    int capped_pixels = 0, outside = 0, crossing = 0;
    for (int j = 0; j < g->height; j++)
        for (int i = 0; i < g->width; i++) {
            size_t p = (size_t)j * (size_t)g->width + (size_t)i;
            int co = gc_covered(ao, io, p), cg = gc_covered(ag, ig, p);
            if (co == cg)
                continue;
            outside += cg && !co;
            size_t which;
            double d = gc_outline_distance(&o, i + 0.5, j + 0.5, &which);
            if (co && !cg && at_surface_crossing(s, tracer, i, j, (size_t)io[p], cap)) {
                crossing++;
                continue;
            }
            dr_lod lod = droplet_lod(s, which, cap);
            if (!lod.bound_holds) {
                capped_pixels++;
                if (d > worst_capped)
                    worst_capped = d;
                continue;
            }
            double limit = s->render.lod_dp * o.magnification[which] + outline_slack_px;
            if (d / limit > worst_ratio)
                worst_ratio = d / limit;
            if (d > worst)
                worst = d;
        }
    char name[300];
    printf("  %s: %d mismatched coverage pixels (%d covered by GL only), max distance to the exact "
           "outline %.3f px (Δp %.3g)\n",
           label, g->mismatched, outside, worst, s->render.lod_dp);
    if (crossing)
        printf("  %s: %d more mismatched pixels where a droplet crosses an opaque surface (within the "
               "tessellation's sag of it; not an outline)\n",
               label, crossing);
    if (capped_pixels)
        printf("  %s: %d mismatched pixels belong to droplets whose level hit the cap %d: max %.3f px "
               "(bound not promised there)\n",
               label, capped_pixels, cap, worst_capped);
    snprintf(name, sizeof name, "%s silhouette deviation / (Δp/cos²θ)", label);
    th_measure_le(name, worst_ratio, 1.0);
    gc_outlines_free(&o);
}

static void compare_case(const scene_case *c)
{
    dr_scene *scene = NULL;
    dr_error err = {0};
    if (!th_check(dr_scene_from_string(c->json, c->name, NULL, NULL, &scene, &err) == DR_OK,
                  "%s: %s", c->name, err.message))
        return;
    const dr_scene_data *s = dr_scene_get(scene);
    dr_image *oracle = render_oracle(scene);
    dr_mesh meshes[8];
    dr_tracer_desc td = {0};
    for (size_t m = 0; m < s->object_count && m < 8; m++)
        meshes[m] = s->objects[m].mesh;
    td.meshes = meshes;
    td.mesh_count = s->object_count < 8 ? s->object_count : 8;
    dr_tracer *tracer = NULL;
    if (!th_check(dr_tracer_create(&td, &tracer, &err) == DR_OK, "%s: tracer: %s", c->name, err.message)) {
        dr_image_destroy(oracle);
        dr_scene_destroy(scene);
        return;
    }
    for (int v = 0; v < VARIANT_COUNT && oracle; v++) {
        gl_stats st;
        dr_image *gl = render_gl(scene, (variant)v, &st);
        if (!gl)
            break;
        int exact = v != INTERPOLATED; /* the impostor's normal is the sphere's */
        char label[128];
        snprintf(label, sizeof label, "%s [%s]", c->name, variant_names[v]);
        printf("%s: %zu droplets, kept %zu, levels %d..%d (cap %d, %zu capped), %dx%d, K=%d, GL %.0f ms\n",
               label, st.droplets, st.kept_after_cull, st.level_min, st.level_max, st.level_cap,
               st.bound_broken, dr_image_width(gl), dr_image_height(gl), st.layers,
               st.total_ms);
        th_check(dr_image_channel_count(gl) == dr_image_channel_count(oracle),
                 "%s: %zu channels, the oracle has %zu", label, dr_image_channel_count(gl),
                 dr_image_channel_count(oracle));
        for (size_t k = 0; k < dr_image_channel_count(oracle); k++)
            th_check(strcmp(dr_image_channel_name(gl, k), dr_image_channel_name(oracle, k)) == 0,
                     "%s: channel %zu is %s, the oracle's is %s", label, k,
                     dr_image_channel_name(gl, k), dr_image_channel_name(oracle, k));
        gc_regions g = gc_split(oracle, gl);
        size_t interior = 0, band = 0;
        for (size_t p = 0; p < (size_t)g.width * (size_t)g.height; p++) {
            interior += g.region[p] == 1;
            band += g.region[p] == 2;
        }
        printf("  %zu interior pixels, %zu in the silhouette band\n", interior, band);
        printf("  %-16s %12s %12s %10s | %12s %12s\n", "layer", "int max", "int mean", "int peak",
               "band max", "band mean");
        for (int t = -1; t < GC_TERM_COUNT; t++) {
            const char *prefix = t < 0 ? "" : gc_terms[t];
            gc_error ei = gc_layer_error(oracle, gl, &g, prefix, 1);
            gc_error eb = gc_layer_error(oracle, gl, &g, prefix, 2);
            printf("  %-16s %12.3e %12.3e %10.3e | %12.3e %12.3e\n", t < 0 ? "beauty" : prefix,
                   ei.max_abs, ei.mean_abs, ei.peak, eb.max_abs, eb.mean_abs);
            if (ei.peak < 1e-6)
                continue; /* the term is (nearly) zero here: the absolute error is printed */
            char name[200];
            if (exact) {
                snprintf(name, sizeof name, "%s %s interior max err / peak", label,
                         t < 0 ? "beauty" : prefix);
                th_measure_le(name, ei.max_abs / ei.peak, exact_rel_limit);
            } else if (t < 0) {
                snprintf(name, sizeof name, "%s beauty interior mean err / peak", label);
                th_measure_le(name, ei.mean_abs / ei.peak, interp_mean_rel_limit);
                snprintf(name, sizeof name, "%s beauty interior max err / peak", label);
                th_measure_le(name, ei.max_abs / ei.peak, interp_beauty_max_rel_limit);
            }
        }
        /* depth.Z, id and layer count in the interior. */
        const float *dzo = dr_image_channel(oracle, "depth.Z"), *dzg = dr_image_channel(gl, "depth.Z");
        const float *lco = dr_image_channel(oracle, "layers.count"),
                    *lcg = dr_image_channel(gl, "layers.count");
        double depth_err = 0.0;
        int count_diff = 0;
        for (size_t p = 0; p < (size_t)g.width * (size_t)g.height; p++) {
            if (g.region[p] != 1)
                continue;
            double d = fabs((double)dzg[p] - (double)dzo[p]) / (double)dzo[p];
            if (!(d <= depth_err))
                depth_err = d;
            count_diff += lco[p] != lcg[p];
        }
        char name[200];
        snprintf(name, sizeof name, "%s interior depth.Z relative error", label);
        /* The interpolated surface is the polygon: inside the sphere by up
         * to the sag of its widest facet (the outermost band of rings spans
         * 60° at level 4, 90° at level 2). */
        th_measure_le(name, depth_err, exact ? 1e-4 : 0.15);
        printf("  %d interior pixels differ in layers.count\n", count_diff);
        snprintf(name, sizeof name, "%s interior layers.count mismatches / interior", label);
        th_measure_le(name, interior ? (double)count_diff / (double)interior : 0.0, 0.02);
        if (v == IMPOSTOR)
            check_impostor_silhouette(label, s, &g, oracle, gl, tracer);
        else
            check_silhouette(label, s, &g, oracle, gl, st.level_cap, tracer);
        free(g.region);
        dr_image_destroy(gl);
    }
    dr_tracer_destroy(tracer);
    dr_image_destroy(oracle);
    dr_scene_destroy(scene);
}

int main(void)
{
    gtu_probe_pipeline_or_skip("test_gl_images");
    char *grid = grid_droplets(), *many = many_droplets();
    const char *ortho_cam = "{\"type\": \"orthographic\", \"position\": [0, 0, 10], \"look_at\": [0, 0, 0],"
                            " \"up\": [0, 1, 0], \"ortho_height\": 2.6, \"near\": 1, \"far\": 20,"
                            " \"width\": 48, \"height\": 48}";
    const char *persp_cam = "{\"type\": \"perspective\", \"position\": [0.4, 0.3, 4], \"look_at\": [0, 0, 0],"
                            " \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 40,"
                            " \"width\": 48, \"height\": 40}";
    const char *grid_cam = "{\"type\": \"perspective\", \"position\": [0, 0, 6], \"look_at\": [0, 0, 0],"
                           " \"up\": [0, 1, 0], \"fov_y_degrees\": 45, \"near\": 0.1, \"far\": 60,"
                           " \"width\": 64, \"height\": 48}";
    const char *ground_cam = "{\"type\": \"perspective\", \"position\": [0.3, 1.2, 3.2], \"look_at\": [0, 0.1, 0],"
                             " \"up\": [0, 1, 0], \"fov_y_degrees\": 36, \"near\": 0.1, \"far\": 40,"
                             " \"width\": 56, \"height\": 40}";
    const char *many_cam = "{\"type\": \"perspective\", \"position\": [0, 1.0, 4.0], \"look_at\": [0, 0.6, 0],"
                           " \"up\": [0, 1, 0], \"fov_y_degrees\": 50, \"near\": 0.1, \"far\": 40,"
                           " \"width\": 64, \"height\": 48}";
    const char *ground = ", \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 10,"
                         " \"albedo\": [0.35, 0.33, 0.3]}]";
    scene_case cases[] = {
        {"one sphere, orthographic",
         scene_json(ortho_cam, "", "[[0.01, -0.02, 0, 1.0]]", "{\"layers\": 1, \"lod_dp\": 0.5}")},
        {"one sphere, perspective",
         scene_json(persp_cam, "", "[[0.2, -0.1, 0, 0.8]]", "{\"layers\": 1, \"lod_dp\": 0.5}")},
        {"grid at 16 distances", scene_json(grid_cam, "", grid, "{\"layers\": 1, \"lod_dp\": 0.5}")},
        {"overlapping, K=4 layers",
         scene_json(persp_cam, ", \"effects\": {\"env_refraction\": false}",
                    "[[0, 0, 0, 0.7], [0.35, 0.2, -0.9, 0.7], [-0.3, -0.15, -1.8, 0.8], [0.1, 0.05, 0.9, 0.35]]",
                    "{\"layers\": 4, \"lod_dp\": 0.5}")},
        {"droplet crossing the ground",
         scene_json(ground_cam, ground, "[[0, 0.15, 0, 0.35], [-0.6, 0.05, -0.4, 0.2]]",
                    "{\"layers\": 2, \"lod_dp\": 0.5}")},
        {"one sphere, Δp 0.002 (level past the cap)",
         scene_json(ortho_cam, "", "[[0.01, -0.02, 0, 1.0]]", "{\"layers\": 1, \"lod_dp\": 0.002}")},
        {"200 droplets over the ground", scene_json(many_cam, ground, many, "{\"layers\": 2, \"lod_dp\": 0.5}")},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        compare_case(&cases[k]);
        free(cases[k].json);
    }
    free(grid);
    free(many);
    return th_finish("test_gl_images");
}
