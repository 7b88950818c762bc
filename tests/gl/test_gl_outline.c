/* test_gl_outline.c — the GL path's droplet outline against the sphere's
 * exact projected outline, from far to near (R/d = 0.01 … 0.85), on and off
 * the view axis, for both geometries (docs/model.md §2, §3, §12).
 *
 * Reference: the oracle (dr_render, exact silhouette, spp 1) for the
 * coverage of every pixel centre, and the exact outline — the tangent
 * circle seen from the eye, projected (gl_compare.h) — for distances.
 *
 *  - Tessellation: every pixel centre covered by one image only lies within
 *    Δp/cos²α of the exact outline (α: the pixel's ray from the view axis;
 *    docs/model.md §2), for every R/d — the visible cap keeps the LOD bound
 *    where the paper's hemisphere (whose rim is the great circle, inside the
 *    tangent circle) falls short by (asin(R/d) − atan(R/d)) · pixels per
 *    radian.
 *  - Impostor: a pixel covered by one image only must be one whose ray
 *    passes the sphere's rim (or the near plane) within float rounding —
 *    each is checked in double and counted, and their number is bounded by
 *    the pixel centres that lie in that rounding band at all; plus large,
 *    near, off-axis spheres (one reaching behind the eye plane, one cut by
 *    the near plane, one orthographic and half off screen) fully covered.
 *
 * Images are 160×120 (one sphere each) so the suite stays fast on
 * llvmpipe. SKIP (77) when the probe at the start finds no GL 4 context
 * for the pipeline (gl_test_util.h); a render that fails after it fails the
 * test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_compare.h"
#include "gl_render_util.h"
#include "gl_test_util.h"
#include "harness.h"

enum { WIDTH = 160, HEIGHT = 120 };
static const double lod_dp = 0.25;
/* The outline polygon's own chord sag (720 points) and float rounding of
 * the GL pixel centres, in pixels. */
static const double outline_slack_px = 0.02;

static char *scene_json(const char *camera, double cx, double cy, double cz, double r)
{
    static const char fmt[] =
        "{\"format\": \"dropref-scene/1\", \"camera\": %s,"
        " \"liquid\": {\"n\": 1.33, \"absorption\": [0.9, 0.35, 0.1], \"diffuse\": [0.05, 0.07, 0.09],"
        "  \"roughness\": 0.3, \"specular_weight\": 1.0},"
        " \"light\": {\"direction\": [0.4, -0.6, -0.7], \"intensity\": [3, 3, 3]},"
        " \"environment\": {\"type\": \"constant\", \"color\": [0.4, 0.5, 0.7]},"
        " \"droplets\": [[%.17g, %.17g, %.17g, %.17g]],"
        " \"render\": {\"spp\": 1, \"layers\": 1, \"lod_dp\": %g}}";
    size_t n = sizeof fmt + strlen(camera) + 128;
    char *s = malloc(n);
    snprintf(s, n, fmt, camera, cx, cy, cz, r, lod_dp);
    return s;
}

/* A perspective camera at the origin looking down −z with the vertical
 * field of view `fov` degrees and the near plane `near` (written into
 * buf). */
static const char *persp_cam(char *buf, size_t size, double fov, double near)
{
    snprintf(buf, size,
             "{\"type\": \"perspective\", \"position\": [0, 0, 0], \"look_at\": [0, 0, -1],"
             " \"up\": [0, 1, 0], \"fov_y_degrees\": %g, \"near\": %g, \"far\": 400,"
             " \"width\": %d, \"height\": %d}",
             fov, near, WIDTH, HEIGHT);
    return buf;
}
static const char ortho_cam[] =
    "{\"type\": \"orthographic\", \"position\": [0, 0, 0], \"look_at\": [0, 0, -1],"
    " \"up\": [0, 1, 0], \"ortho_height\": 3, \"near\": 0.05, \"far\": 40,"
    " \"width\": 160, \"height\": 120}";

static dr_image *render(const dr_scene *scene, int gl, gl_geometry geometry,
                                gl_stats *stats)
{
    dr_render_desc d = {0};
    char options[128];
    d.scene = scene;
    d.spp = 1;
    dr_image *r = NULL;
    dr_error err = {0};
    dr_status st;
    if (gl) {
        d.options = gru_options(options, sizeof options, geometry, 0, 0, 1);
        st = gru_render(&d, stats, NULL, &r, &err);
    } else {
        d.silhouette = DR_RENDER_SILHOUETTE_EXACT;
        st = dr_render(&d, &r, &err);
    }
    th_check(st == DR_OK, "render (%s, %s): %s: %s", gl ? gl_geometry_name(geometry) : "oracle",
             dr_scene_get(scene)->name, dr_status_name(st), err.message);
    return st == DR_OK ? r : NULL;
}

/* The angle between the ray through pixel centre (i, j) and the view axis
 * (0 orthographic). */
static double off_axis_cos(const dr_camera *cam, int i, int j)
{
    if (cam->type == DR_CAMERA_ORTHOGRAPHIC)
        return 1.0;
    dr_vec3 o, d, f = dr_camera_forward(cam);
    dr_camera_ray(cam, i + 0.5, j + 0.5, &o, &d);
    return d.x * f.x + d.y * f.y + d.z * f.z;
}

typedef struct outline_result {
    int mismatched, gl_only, oracle_covered;
    double worst_px, worst_ratio; /* distance to the exact outline; / (Δp/cos²α) */
    int rounding, near_plane, unexplained, candidates;
} outline_result;

static outline_result measure(const dr_scene_data *s, const dr_image *oracle,
                              const dr_image *gl)
{
    outline_result m;
    memset(&m, 0, sizeof m);
    gc_outlines o = gc_outlines_make(s);
    const float *ao = dr_image_channel(oracle, "A"), *ag = dr_image_channel(gl, "A");
    const float *io = dr_image_channel(oracle, "id.id"), *ig = dr_image_channel(gl, "id.id");
    for (int j = 0; j < HEIGHT; j++)
        for (int i = 0; i < WIDTH; i++) {
            size_t p = (size_t)j * WIDTH + (size_t)i;
            int co = gc_covered(ao, io, p), cg = gc_covered(ag, ig, p);
            m.oracle_covered += co;
            int near_plane, rim = gc_rim_rounding(s, i, j, 0, &near_plane);
            m.candidates += rim || near_plane;
            if (co == cg)
                continue;
            m.mismatched++;
            m.gl_only += cg;
            size_t which;
            double dist = gc_outline_distance(&o, i + 0.5, j + 0.5, &which);
            double c = off_axis_cos(&s->camera, i, j);
            double ratio = dist / (lod_dp / (c * c) + outline_slack_px);
            if (dist > m.worst_px)
                m.worst_px = dist;
            if (ratio > m.worst_ratio)
                m.worst_ratio = ratio;
            if (rim)
                m.rounding++;
            else if (near_plane)
                m.near_plane++;
            else
                m.unexplained++;
        }
    gc_outlines_free(&o);
    return m;
}

typedef struct sphere_case {
    const char *label;
    const char *camera;
    double cx, cy, cz, r;
    int tessellation; /* also hold the tessellation to Δp (an outline case) */
} sphere_case;

static void run_case(const sphere_case *c)
{
    char *json = scene_json(c->camera, c->cx, c->cy, c->cz, c->r);
    dr_scene *scene = NULL;
    dr_error err = {0};
    int ok = th_check(dr_scene_from_string(json, c->label, NULL, NULL, &scene, &err) == DR_OK, "%s: %s",
                      c->label, err.message);
    free(json);
    if (!ok)
        return;
    const dr_scene_data *s = dr_scene_get(scene);
    double d = sqrt(c->cx * c->cx + c->cy * c->cy + c->cz * c->cz);
    dr_image *oracle = render(scene, 0, GL_GEOMETRY_SCENE, NULL);
    for (int g = 0; oracle && g < 2; g++) {
        gl_geometry geometry = g == 0 ? GL_GEOMETRY_TESSELLATION : GL_GEOMETRY_IMPOSTOR;
        if (geometry == GL_GEOMETRY_TESSELLATION && !c->tessellation)
            continue;
        gl_stats st;
        memset(&st, 0, sizeof st);
        dr_image *gl = render(scene, 1, geometry, &st);
        if (!gl)
            continue;
        outline_result m = measure(s, oracle, gl);
        char name[256];
        if (geometry == GL_GEOMETRY_TESSELLATION) {
            printf("%-44s R/d %.3f tessellation level %2d%s: %4d of %5d pixels differ (%d GL only), "
                   "max %.3f px from the exact outline\n",
                   c->label, c->r / d, st.level_max, st.bound_broken ? " (capped)" : "", m.mismatched,
                   m.oracle_covered, m.gl_only, m.worst_px);
            th_check(st.bound_broken == 0, "%s: the level hit the cap %d: the bound is not promised",
                     c->label, st.level_cap);
            snprintf(name, sizeof name, "%s, tessellation: outline error / (Δp/cos²α)", c->label);
            th_measure_le(name, m.worst_ratio, 1.0);
        } else {
            printf("%-44s R/d %.3f impostor: %4d of %5d pixels differ (%d GL only): %d at the rim, %d at the "
                   "near plane within float rounding (%d pixel centres lie in those bands), max %.2g px "
                   "from the exact outline\n",
                   c->label, c->r / d, m.mismatched, m.oracle_covered, m.gl_only, m.rounding, m.near_plane,
                   m.candidates, m.worst_px);
            snprintf(name, sizeof name, "%s, impostor: pixels differing off the rounding bands", c->label);
            th_measure_le(name, (double)m.unexplained, 0.0);
            snprintf(name, sizeof name, "%s, impostor: pixels differing in the rounding bands", c->label);
            th_measure_le(name, (double)(m.rounding + m.near_plane), (double)m.candidates);
        }
        dr_image_destroy(gl);
    }
    dr_image_destroy(oracle);
    dr_scene_destroy(scene);
}

int main(void)
{
    gtu_probe_pipeline_or_skip("test_gl_outline");
    /* On the view axis, far to near; R = 1 at distance d = R / q. The field
     * of view is 40° (the outline's angular radius asin q fits up to
     * q ≈ 0.3), widened for the near ones so that the whole outline stays
     * in the image (then a pixel spans more of it). */
    static const struct {
        double q, fov;
    } on_axis[] = {{0.01, 40}, {0.03, 40}, {0.1, 40}, {0.2, 40}, {0.3, 40},
                   {0.35, 60}, {0.5, 90}, {0.7, 120}, {0.85, 145}};
    char label[64], cam[512];
    for (size_t k = 0; k < sizeof on_axis / sizeof on_axis[0]; k++) {
        snprintf(label, sizeof label, "on axis, R/d %.2f, fov %g°", on_axis[k].q, on_axis[k].fov);
        sphere_case c = {label, persp_cam(cam, sizeof cam, on_axis[k].fov, 0.05), 0.0, 0.0,
                         -1.0 / on_axis[k].q, 1.0, 1};
        run_case(&c);
    }
    /* Off axis: the centre 14° right and 9° up of the view axis. */
    static const struct {
        double q, fov;
    } off_axis[] = {{0.05, 40}, {0.2, 40}, {0.5, 110}};
    for (size_t k = 0; k < sizeof off_axis / sizeof off_axis[0]; k++) {
        double d = 1.0 / off_axis[k].q;
        double x = tan(14.0 * DR_PI / 180.0), y = tan(9.0 * DR_PI / 180.0), n = sqrt(x * x + y * y + 1.0);
        snprintf(label, sizeof label, "off axis (14°, 9°), R/d %.2f, fov %g°", off_axis[k].q,
                 off_axis[k].fov);
        sphere_case c = {label, persp_cam(cam, sizeof cam, off_axis[k].fov, 0.05), d * x / n, d * y / n,
                         -d / n, 1.0, 1};
        run_case(&c);
    }
    /* Large, near and off axis: R/d 0.8, 24° right and 15° up, well past
     * the image's edges. */
    {
        double x = tan(24.0 * DR_PI / 180.0), y = tan(15.0 * DR_PI / 180.0), n = sqrt(x * x + y * y + 1.0);
        double d = 1.25;
        sphere_case c = {"large near off-axis, R/d 0.80", persp_cam(cam, sizeof cam, 40, 0.05), d * x / n,
                         d * y / n, -d / n, 1.0, 1};
        run_case(&c);
    }
    /* Reaching behind the eye plane (centre at view depth 0.5 < R = 0.85):
     * the projection is unbounded; the eye is outside (distance 0.91), the
     * view axis meets the sphere. */
    {
        sphere_case c = {"behind the eye plane", persp_cam(cam, sizeof cam, 40, 0.05), 0.75, 0.1, -0.5,
                         0.85, 0};
        run_case(&c);
    }
    /* Cut by the near plane (0.5): the nearest point at view depth 0.48;
     * the hits before the plane — a disk about 16° across around the view
     * axis — are clipped, the sphere covers the rest of the image. */
    {
        sphere_case c = {"cut by the near plane", persp_cam(cam, sizeof cam, 40, 0.5), 0.0, 0.0, -1.0, 0.52,
                         0};
        run_case(&c);
    }
    /* Orthographic, half off the image's right edge. */
    {
        sphere_case c = {"orthographic, half off screen", ortho_cam, 1.9, 0.3, -5.0, 0.9, 1};
        run_case(&c);
    }
    return th_finish("test_gl_outline");
}
