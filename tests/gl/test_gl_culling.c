/* test_gl_culling.c — the culling pass against exact visibility.
 *
 * Reference: a droplet is visible when some pixel centre's ray, clipped to
 * the near/far planes and to the nearest opaque hit, meets it among its K
 * front layers (the tracer's depth-peeling query with the hemisphere
 * silhouette — the oracle's visibility, independent of GL).
 *
 * Checked: every visible droplet the first culling pass drops is either
 * below LOD tolerance or crosses an opaque surface (the paper's known
 * artefact: only the nearest point's pixel is tested) — those are counted
 * and printed, any other miss fails; the images with culling on and off
 * differ only at pixels those droplets cover; cascade culling on and off
 * give the same image bit for bit — for both geometries (the tessellated
 * cap lies inside the sphere, the impostor's fragments on it). SKIP (77)
 * when the probe at the start finds no GL 4 context for the pipeline
 * (gl_test_util.h); a render that fails after it fails the test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_render_util.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_trace.h"
#include "gl_test_util.h"
#include "harness.h"

enum { MAX_K = 8, DROPLETS = 160 };

static char *scene_text(void)
{
    size_t cap = 65536, len = 0;
    char *s = malloc(cap);
    len += (size_t)snprintf(
        s + len, cap - len,
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"perspective\", \"position\": [0.2, 1.1, 3.6], \"look_at\": [0, 0.3, 0],"
        "  \"up\": [0, 1, 0], \"fov_y_degrees\": 45, \"near\": 0.1, \"far\": 40, \"width\": 64, \"height\": 48},"
        " \"liquid\": {\"n\": 1.33, \"absorption\": [0.6, 0.2, 0.08], \"diffuse\": [0.1, 0.12, 0.15],"
        "  \"roughness\": 0.25, \"specular_weight\": 0.9},"
        " \"light\": {\"direction\": [-0.3, -0.8, -0.5], \"intensity\": [2.5, 2.4, 2.2]},"
        " \"environment\": {\"type\": \"constant\", \"color\": [0.4, 0.5, 0.7]},"
        " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 10, \"albedo\": [0.35, 0.33, 0.3]},"
        "  {\"type\": \"box\", \"center\": [0, 0.3, -0.2], \"size\": [0.9, 0.6, 0.3], \"albedo\": [0.7, 0.2, 0.1]}],"
        " \"effects\": {\"env_refraction\": false},"
        " \"render\": {\"spp\": 1, \"layers\": 3, \"lod_dp\": 0.5},"
        " \"droplets\": [");
    th_rng rng = th_rng_seeded(11);
    for (int k = 0; k < DROPLETS; k++) {
        double x = -2.2 + 4.4 * th_uniform(&rng), y = -0.15 + 1.2 * th_uniform(&rng);
        double z = -1.6 + 2.6 * th_uniform(&rng), r = 0.04 + 0.12 * th_uniform(&rng);
        if (k % 10 == 0)
            r = 0.004; /* below LOD tolerance at this distance */
        len += (size_t)snprintf(s + len, cap - len, "%s[%.4f, %.4f, %.4f, %.4f]", k ? ", " : "", x, y, z, r);
    }
    snprintf(s + len, cap - len, "]}");
    return s;
}

/* Does droplet d cross an opaque surface (the ground y = 0 or the box)? */
static int crosses_surface(const dr_scene_data *s, const dr_droplet *d)
{
    if (fabs(d->center.y) < d->radius)
        return 1;
    /* The box: the sphere meets its surface when the distance from the
     * centre to the box is below the radius and the centre is not deep
     * inside (both are enough for "crosses" here). */
    (void)s;
    double lo[3] = {-0.45, 0.0, -0.35}, hi[3] = {0.45, 0.6, -0.05};
    double c[3] = {d->center.x, d->center.y, d->center.z}, out = 0.0, in = INFINITY;
    int inside = 1;
    for (int a = 0; a < 3; a++) {
        double e = c[a] < lo[a] ? lo[a] - c[a] : (c[a] > hi[a] ? c[a] - hi[a] : 0.0);
        out += e * e;
        if (e > 0.0)
            inside = 0;
        double m = fmin(c[a] - lo[a], hi[a] - c[a]);
        if (m < in)
            in = m;
    }
    return inside ? in < d->radius : sqrt(out) < d->radius;
}

static int below_tolerance(const dr_scene_data *s, const dr_droplet *d)
{
    double proj[16];
    dr_camera_projection_matrix(&s->camera, proj);
    dr_lod_desc ld = {0};
    ld.radius = d->radius;
    dr_vec3 e = {d->center.x - s->camera.position.x, d->center.y - s->camera.position.y,
                 d->center.z - s->camera.position.z};
    ld.distance = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    ld.width = (int)s->camera.width;
    ld.height = (int)s->camera.height;
    ld.sx = proj[0];
    ld.sy = proj[5];
    ld.dp = s->render.lod_dp;
    dr_lod lod;
    dr_lod_compute(&ld, &lod, NULL);
    return lod.below_tolerance;
}

/* Exact visibility: per droplet, 1 when a pixel centre sees it among its K
 * layers; per pixel, the droplets there (hits, K per pixel). */
static void exact_visibility(const dr_scene_data *s, const dr_tracer *tracer, unsigned char *visible,
                             int *layers_at)
{
    const dr_camera *cam = &s->camera;
    dr_vec3 fwd = dr_camera_forward(cam);
    dr_silhouette sil = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_EYE, cam->position, {0, 0, 0}};
    int k = (int)s->render.layers;
    for (uint32_t j = 0; j < cam->height; j++)
        for (uint32_t i = 0; i < cam->width; i++) {
            dr_ray ray;
            dr_camera_ray(cam, i + 0.5, j + 0.5, &ray.origin, &ray.dir);
            double along = ray.dir.x * fwd.x + ray.dir.y * fwd.y + ray.dir.z * fwd.z;
            ray.tmin = cam->near_plane / along;
            ray.tmax = cam->far_plane / along;
            dr_opaque_hit oh;
            if (dr_tracer_intersect_opaque(tracer, &ray, &oh))
                ray.tmax = oh.t;
            dr_droplet_hit hits[MAX_K];
            int n = dr_tracer_droplet_layers(tracer, &ray, &sil, k, hits);
            int *at = layers_at + ((size_t)j * cam->width + i) * MAX_K;
            for (int q = 0; q < MAX_K; q++)
                at[q] = q < n ? (int)hits[q].droplet : -1;
            for (int q = 0; q < n; q++)
                visible[hits[q].droplet] = 1;
        }
}

/* The one-pixel test's other blind spot: the droplet's nearest point lies
 * behind an opaque surface at its pixel while part of its outline shows
 * past that surface's edge. */
static int nearest_point_hidden(const dr_scene_data *s, const dr_tracer *tracer, const dr_droplet *d)
{
    const dr_camera *cam = &s->camera;
    dr_vec3 e = {cam->position.x - d->center.x, cam->position.y - d->center.y, cam->position.z - d->center.z};
    double len = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    dr_vec3 p = {d->center.x + e.x * d->radius / len, d->center.y + e.y * d->radius / len,
                 d->center.z + e.z * d->radius / len};
    double px, py;
    if (!dr_camera_project(cam, p, &px, &py, NULL) || px < 0 || py < 0 || px >= cam->width ||
        py >= cam->height)
        return 0;
    dr_ray ray;
    dr_camera_ray(cam, floor(px) + 0.5, floor(py) + 0.5, &ray.origin, &ray.dir);
    ray.tmin = 0.0;
    ray.tmax = INFINITY;
    dr_opaque_hit oh;
    return dr_tracer_intersect_opaque(tracer, &ray, &oh) && oh.t < len - d->radius;
}

static dr_image *gl_render(const dr_scene *scene, gl_geometry geometry, int no_cull, int no_cascade,
                                   gl_stats *st, unsigned char *mask)
{
    dr_render_desc d = {0};
    char options[128];
    d.options = gru_options(options, sizeof options, geometry, no_cull, no_cascade, 0);
    d.scene = scene;
    d.spp = 1;
    dr_error err = {0};
    dr_image *r = NULL;
    dr_status status = gru_render(&d, st, mask, &r, &err);
    th_check(status == DR_OK, "gru_render (GL, %s%s%s): %s: %s", gl_geometry_name(geometry),
             no_cull ? ", no culling" : "", no_cascade ? ", no cascade" : "",
             dr_status_name(status), err.message);
    return r;
}

/* Pixels where any channel differs; when `allowed` is given, also the
 * pixels that differ outside it. */
static int differing_pixels(const dr_image *a, const dr_image *b, const unsigned char *allowed,
                            int *outside)
{
    int w = dr_image_width(a), h = dr_image_height(a), n = 0;
    *outside = 0;
    for (size_t p = 0; p < (size_t)w * (size_t)h; p++) {
        int differs = 0;
        for (size_t c = 0; c < dr_image_channel_count(a); c++) {
            const char *name = dr_image_channel_name(a, c);
            const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
            if (!y || memcmp(&x[p], &y[p], sizeof(float)) != 0)
                differs = 1;
        }
        n += differs;
        if (differs && !allowed) {
            const float *ia = dr_image_channel(a, "id.id"), *ib = dr_image_channel(b, "id.id");
            const float *la = dr_image_channel(a, "layers.count"),
                        *lb = dr_image_channel(b, "layers.count");
            const float *ra = dr_image_channel(a, "R"), *rb = dr_image_channel(b, "R");
            printf("  pixel (%zu, %zu): id %g / %g, layers %g / %g, R %.6g / %.6g\n", p % (size_t)w,
                   p / (size_t)w, (double)ia[p], (double)ib[p], (double)la[p], (double)lb[p], (double)ra[p],
                   (double)rb[p]);
        }
        if (differs && allowed && !allowed[p])
            (*outside)++;
    }
    return n;
}

int main(void)
{
    gtu_probe_pipeline_or_skip("test_gl_culling");
    char *json = scene_text();
    dr_scene *scene = NULL;
    dr_error err = {0};
    if (dr_scene_from_string(json, "culling scene", NULL, NULL, &scene, &err) != DR_OK) {
        printf("FAIL: scene: %s\n", err.message);
        return 1;
    }
    free(json);
    const dr_scene_data *s = dr_scene_get(scene);
    dr_mesh meshes[4];
    for (size_t m = 0; m < s->object_count; m++)
        meshes[m] = s->objects[m].mesh;
    dr_tracer_desc td = {0};
    td.droplets = s->droplets;
    td.droplet_count = s->droplet_count;
    td.meshes = meshes;
    td.mesh_count = s->object_count;
    dr_tracer *tracer = NULL;
    if (dr_tracer_create(&td, &tracer, &err) != DR_OK) {
        printf("FAIL: tracer: %s\n", err.message);
        return 1;
    }
    size_t n = s->droplet_count, pixels = (size_t)s->camera.width * s->camera.height;
    unsigned char *visible = calloc(n, 1), *kept = calloc(n, 1), *missed = calloc(n, 1);
    int *layers_at = malloc(pixels * MAX_K * sizeof *layers_at);
    exact_visibility(s, tracer, visible, layers_at);

    gl_stats st_cull;
    dr_image *culled = gl_render(scene, GL_GEOMETRY_TESSELLATION, 0, 0, &st_cull, kept);
    if (!culled)
        return th_finish("test_gl_culling");

    size_t n_visible = 0, n_kept = 0, n_artefact = 0, n_tiny = 0, n_unexplained = 0, n_over = 0, n_edge = 0;
    for (size_t i = 0; i < n; i++) {
        n_visible += visible[i];
        n_kept += kept[i];
        n_over += kept[i] && !visible[i];
        if (visible[i] && !kept[i]) {
            missed[i] = 1;
            if (below_tolerance(s, &s->droplets[i])) {
                n_tiny++;
            } else if (crosses_surface(s, &s->droplets[i])) {
                n_artefact++;
                printf("  droplet %zu (centre %.3f %.3f %.3f, r %.3f) crosses a surface, is visible and "
                       "was culled: the paper's one-pixel artefact\n",
                       i, s->droplets[i].center.x, s->droplets[i].center.y, s->droplets[i].center.z,
                       s->droplets[i].radius);
            } else if (nearest_point_hidden(s, tracer, &s->droplets[i])) {
                n_edge++;
                printf("  droplet %zu (centre %.3f %.3f %.3f, r %.3f): its nearest point is hidden behind an "
                       "opaque surface, its rim shows past the surface's edge, and it was culled: the same "
                       "one-pixel artefact\n",
                       i, s->droplets[i].center.x, s->droplets[i].center.y, s->droplets[i].center.z,
                       s->droplets[i].radius);
            } else {
                n_unexplained++;
                printf("  droplet %zu (centre %.3f %.3f %.3f, r %.3f) is visible and was culled for no known reason\n", i,
                       s->droplets[i].center.x, s->droplets[i].center.y, s->droplets[i].center.z,
                       s->droplets[i].radius);
            }
        }
    }
    printf("droplets %zu: visible (exact, K = %u) %zu, kept by the culling pass %zu (stats say %zu)\n", n,
           s->render.layers, n_visible, n_kept, st_cull.kept_after_cull);
    printf("  visible but culled: %zu below LOD tolerance, %zu crossing a surface (artefact), %zu behind an "
           "opaque edge (artefact), %zu unexplained; kept but invisible (conservative): %zu\n",
           n_tiny, n_artefact, n_edge, n_unexplained, n_over);
    printf("  cascade (tessellation): kept per layer");
    for (int k = 0; k < st_cull.layers; k++)
        printf(" %zu", st_cull.kept_after_cascade[k]);
    printf(" (cascade %.1f ms)\n", st_cull.cascade_ms);
    th_check(n_kept == st_cull.kept_after_cull, "kept mask %zu vs stats %zu", n_kept, st_cull.kept_after_cull);
    th_measure_le("visible droplets culled with no known reason", (double)n_unexplained, 0.0);
    th_measure_le("invisible droplets kept / droplets (conservative test)", (double)n_over / (double)n, 0.5);

    /* Culling on vs off: only pixels where a culled-visible droplet lies. */
    unsigned char *allowed = calloc(pixels, 1);
    for (size_t p = 0; p < pixels; p++)
        for (int q = 0; q < MAX_K; q++)
            if (layers_at[p * MAX_K + (size_t)q] >= 0 && missed[layers_at[p * MAX_K + (size_t)q]])
                allowed[p] = 1;
    dr_image_destroy(culled);
    for (int g = 0; g < 2; g++) {
        gl_geometry geometry = g ? GL_GEOMETRY_IMPOSTOR : GL_GEOMETRY_TESSELLATION;
        const char *gname = gl_geometry_name(geometry);
        gl_stats st_on, st_nocull, st_nocascade;
        dr_image *on = gl_render(scene, geometry, 0, 0, &st_on, NULL);
        dr_image *unculled = gl_render(scene, geometry, 1, 0, &st_nocull, NULL);
        dr_image *no_cascade = gl_render(scene, geometry, 0, 1, &st_nocascade, NULL);
        if (on && unculled && no_cascade) {
            char name[160];
            int outside;
            int diff = differing_pixels(on, unculled, allowed, &outside);
            printf("%s: culling on vs off: %d pixels differ, all at culled visible droplets except %d\n", gname,
                   diff, outside);
            snprintf(name, sizeof name, "%s: pixels changed by culling away from the known artefact", gname);
            th_measure_le(name, (double)outside, 0.0);
            diff = differing_pixels(on, no_cascade, NULL, &outside);
            printf("%s: cascade on vs off: %d pixels differ (cascade dropped %zu droplets by layer %d; cascade "
                   "%.1f ms, draw %.1f ms)\n",
                   gname, diff, st_on.kept_after_cascade[0] - st_on.kept_after_cascade[st_on.layers - 1],
                   st_on.layers, st_on.cascade_ms, st_on.draw_total_ms);
            snprintf(name, sizeof name, "%s: pixels changed by cascade culling", gname);
            th_measure_le(name, (double)diff, 0.0);
            th_check(st_on.kept_after_cascade[st_on.layers - 1] < st_on.kept_after_cascade[0],
                     "%s: cascade culling dropped nothing (%zu → %zu): the test scene does not exercise it", gname,
                     st_on.kept_after_cascade[0], st_on.kept_after_cascade[st_on.layers - 1]);
        }
        dr_image_destroy(on);
        dr_image_destroy(unculled);
        dr_image_destroy(no_cascade);
    }

    free(allowed);
    free(visible);
    free(kept);
    free(missed);
    free(layers_at);
    dr_tracer_destroy(tracer);
    dr_scene_destroy(scene);
    return th_finish("test_gl_culling");
}
