/* test_gl_environment.c — the GL path and the oracle sample the cubemap and
 * lat-long environments of docs/model.md §10 identically. Small EXR images
 * (six 8×8 cube faces, R = s and G = t as texel-centre gradients, B = face
 * index / 5; a 32×16 lat-long, R in u, G in v) and scenes are written into a
 * temporary directory (gl_environment_scenes.h); a 100° perspective camera
 * looks along ±x, ±y and ±z (rolled about the view axis, so no pixel centre
 * lies on a face diagonal), no objects, two droplets off the image centre so
 * the centre (the lat-long seam along +z, the poles along ±y) stays
 * background.
 *
 * Measured per pixel:
 *   - background (no droplet): the oracle against a closed-form reference
 *     written here from §10 and the OpenGL 4.5 table 8.19 (bilinear over a
 *     texel-centre gradient is the gradient of the clamped coordinate), so a
 *     disagreement names the wrong side; then GL against the oracle;
 *   - droplet interior, exact normal: the env_reflection and env_refraction
 *     layers, GL against the oracle.
 * It also checks that the background pixels see every cube face, the
 * lat-long seam and both polar rows. SKIP (77) when the probe at the start
 * finds no GL 4 context for the pipeline (gl_test_util.h); a render that
 * fails after it fails the test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_image.h"
/* Only the region split of gl_compare.h is used here. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "gl_compare.h"
#pragma GCC diagnostic pop
#include "gl_environment_scenes.h"
#include "gl_test_util.h"
#include "harness.h"

/* The oracle against the reference: both double, the oracle's output
 * rounded to float (values ≤ 1, so a few ulps of float). */
static const double reference_limit = 1e-6;
/* GL against the oracle on the background: the same lookup in float (the
 * view direction, the face's s/t or the two atans in float, the filter). */
static const double background_limit = 1e-5;
/* At the lat-long seam the image jumps from ll_r(W − 1) to ll_r(0) inside
 * one texel: R's slope in u is (W − 1)× that elsewhere, so the same float
 * rounding of u shows (W − 1)× larger. */
static const double seam_limit = (LL_WIDTH - 1) * 1e-5;
/* Interior env layers with the exact normal: the reflected and the exit
 * direction carry the float rounding of the whole §4 chord and the Fresnel
 * weights. */
static const double interior_limit = 5e-5;
/* A background pixel whose two largest |D| components are this close
 * (relative) is on a face edge: float may pick either face there. */
static const double face_tie = 1e-5;

/* ---------------------------------------------------------- reference */

/* OpenGL 4.5 §8.13 table 8.19, one row per face (px nx py ny pz nz): the
 * major axis and the directions whose components are s_c and t_c. */
typedef struct face_row {
    int axis;
    double sign;
    dr_vec3 sc, tc;
} face_row;

static const face_row face_table[DR_CUBE_FACE_COUNT] = {
    {0, +1.0, {0, 0, -1}, {0, -1, 0}}, /* +rx: sc = −rz, tc = −ry */
    {0, -1.0, {0, 0, +1}, {0, -1, 0}}, /* −rx: sc = +rz, tc = −ry */
    {1, +1.0, {1, 0, 0}, {0, 0, +1}},  /* +ry: sc = +rx, tc = +rz */
    {1, -1.0, {1, 0, 0}, {0, 0, -1}},  /* −ry: sc = +rx, tc = −rz */
    {2, +1.0, {1, 0, 0}, {0, -1, 0}},  /* +rz: sc = +rx, tc = −ry */
    {2, -1.0, {-1, 0, 0}, {0, -1, 0}}, /* −rz: sc = −rx, tc = −ry */
};

static double component(dr_vec3 v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Bilinear over texel centres (i + ½)/n of a gradient value(i) = (i + ½)/n,
 * clamped to the edge: the gradient at the clamped continuous index. */
static double clamped_gradient(double coord, int n)
{
    return (clampd(coord * n - 0.5, 0.0, n - 1.0) + 0.5) / n;
}

/* The face D selects; *gap = how far (relative) it is from a face edge. */
static int reference_face(dr_vec3 d, double *gap)
{
    double a[3] = {fabs(d.x), fabs(d.y), fabs(d.z)};
    int axis = a[0] >= a[1] && a[0] >= a[2] ? 0 : (a[1] >= a[2] ? 1 : 2);
    double second = 0.0;
    for (int k = 0; k < 3; k++)
        if (k != axis && a[k] > second)
            second = a[k];
    *gap = (a[axis] - second) / a[axis];
    for (int f = 0; f < DR_CUBE_FACE_COUNT; f++)
        if (face_table[f].axis == axis && face_table[f].sign * component(d, axis) >= 0.0)
            return f;
    return -1;
}

static dr_rgb reference_cubemap(dr_vec3 d, int *face_out, double *gap)
{
    int f = reference_face(d, gap);
    const face_row *row = &face_table[f];
    double ma = fabs(component(d, row->axis));
    double s = 0.5 * (dot3(d, row->sc) / ma + 1.0), t = 0.5 * (dot3(d, row->tc) / ma + 1.0);
    dr_rgb c = {clamped_gradient(s, FACE_SIZE), clamped_gradient(t, FACE_SIZE), face_b(f)};
    *face_out = f;
    return c;
}

/* u wraps: between the last and the first column the filter blends
 * ll_r(W − 1) into ll_r(0). */
static dr_rgb reference_latlong(dr_vec3 d, double *u_out, double *v_out)
{
    double len = sqrt(dot3(d, d));
    double u = 0.5 + atan2(d.x / len, -d.z / len) / (2.0 * 3.14159265358979323846);
    double v = acos(clampd(d.y / len, -1.0, 1.0)) / 3.14159265358979323846;
    double x = u * LL_WIDTH - 0.5;
    double r;
    if (x >= 0.0 && x <= LL_WIDTH - 1.0) {
        r = (x + 0.5) / LL_WIDTH;
    } else {
        double a = x - floor(x); /* weight of column 0 */
        r = (1.0 - a) * ll_r(LL_WIDTH - 1) + a * ll_r(0);
    }
    dr_rgb c = {r, clamped_gradient(v, LL_HEIGHT), ll_b};
    *u_out = u;
    *v_out = v;
    return c;
}

/* ---------------------------------------------------------- rendering */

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

static dr_image *render_gl(const dr_scene *scene)
{
    dr_render_desc d = {0};
    d.backend = "gl";
    d.options = "exact_normal";
    d.scene = scene;
    d.spp = 1;
    dr_image *r = NULL;
    dr_error err = {0};
    dr_status st = dr_render(&d, &r, &err);
    th_check(st == DR_OK, "dr_render (GL, %s): %s: %s", dr_scene_get(scene)->name,
             dr_status_name(st), err.message);
    return r;
}

/* ---------------------------------------------------------- comparing */

typedef struct coverage {
    size_t face_pixels[DR_CUBE_FACE_COUNT];
    size_t seam_pixels, top_row_pixels, bottom_row_pixels, ties;
} coverage;

typedef struct maxima {
    double reference, background, seam, reflection, refraction;
    double reflection_peak, refraction_peak;
    size_t background_pixels, interior_pixels;
} maxima;

static double rgb_error(const float *const a[3], const float *const b[3], size_t p)
{
    double e = 0.0;
    for (int c = 0; c < 3; c++) {
        double d = fabs((double)a[c][p] - (double)b[c][p]);
        if (!(d <= e))
            e = d; /* NaN propagates */
    }
    return e;
}

static void channels(const dr_image *r, const char *layer, const float *out[3])
{
    static const char *const rgb[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; c++) {
        char name[64];
        snprintf(name, sizeof name, "%s.%s", layer, rgb[c]);
        out[c] = dr_image_channel(r, name);
    }
}

static void compare_view(const dr_scene *scene, int cubemap, const dr_image *oracle,
                         const dr_image *gl, coverage *cov, maxima *m)
{
    const dr_scene_data *s = dr_scene_get(scene);
    gc_regions g = gc_split(oracle, gl);
    const float *ob[3], *gb[3], *orl[3], *grl[3], *orr[3], *grr[3];
    channels(oracle, "background", ob);
    channels(gl, "background", gb);
    channels(oracle, "env_reflection", orl);
    channels(gl, "env_reflection", grl);
    channels(oracle, "env_refraction", orr);
    channels(gl, "env_refraction", grr);
    for (int j = 0; j < g.height; j++)
        for (int i = 0; i < g.width; i++) {
            size_t p = (size_t)j * (size_t)g.width + (size_t)i;
            if (g.region[p] == 1) {
                m->interior_pixels++;
                double e = rgb_error(orl, grl, p), f = rgb_error(orr, grr, p);
                if (!(e <= m->reflection))
                    m->reflection = e;
                if (!(f <= m->refraction))
                    m->refraction = f;
                for (int c = 0; c < 3; c++) {
                    if (fabs((double)orl[c][p]) > m->reflection_peak)
                        m->reflection_peak = fabs((double)orl[c][p]);
                    if (fabs((double)orr[c][p]) > m->refraction_peak)
                        m->refraction_peak = fabs((double)orr[c][p]);
                }
                continue;
            }
            if (g.region[p] != 3)
                continue;
            dr_vec3 origin, dir;
            dr_camera_ray(&s->camera, i + 0.5, j + 0.5, &origin, &dir);
            dr_rgb ref;
            int tie = 0, seam = 0;
            if (cubemap) {
                int face;
                double gap;
                ref = reference_cubemap(dir, &face, &gap);
                cov->face_pixels[face]++;
                tie = gap < face_tie;
            } else {
                double u, v;
                ref = reference_latlong(dir, &u, &v);
                /* Within half a texel of u = 0 / 1: the wrapping blend. */
                seam = u < 0.5 / LL_WIDTH || u > 1.0 - 0.5 / LL_WIDTH;
                cov->seam_pixels += (size_t)seam;
                cov->top_row_pixels += v < 1.0 / LL_HEIGHT;
                cov->bottom_row_pixels += v > 1.0 - 1.0 / LL_HEIGHT;
            }
            double rv[3] = {ref.r, ref.g, ref.b}, er = 0.0;
            for (int c = 0; c < 3; c++) {
                double d = fabs((double)ob[c][p] - rv[c]);
                if (!(d <= er))
                    er = d;
            }
            if (!(er <= m->reference))
                m->reference = er;
            if (tie) {
                cov->ties++;
                continue;
            }
            m->background_pixels++;
            double eb = rgb_error(ob, gb, p);
            double *worst = seam ? &m->seam : &m->background;
            if (!(eb <= *worst))
                *worst = eb;
        }
    free(g.region);
}

static void run_environment(temp_dir *d, int cubemap)
{
    char environment[1024];
    if (cubemap)
        snprintf(environment, sizeof environment,
                 "{\"type\": \"cubemap\", \"faces\": {\"px\": \"face_px.exr\", \"nx\": \"face_nx.exr\","
                 " \"py\": \"face_py.exr\", \"ny\": \"face_ny.exr\", \"pz\": \"face_pz.exr\","
                 " \"nz\": \"face_nz.exr\"}}");
    else
        snprintf(environment, sizeof environment, "{\"type\": \"latlong\", \"path\": \"latlong.exr\"}");
    const char *label = cubemap ? "cubemap" : "lat-long";
    coverage cov;
    memset(&cov, 0, sizeof cov);
    maxima all;
    memset(&all, 0, sizeof all);
    printf("%s, %dx%d, 100° field of view:\n", label, IMAGE_SIZE, IMAGE_SIZE);
    printf("  %-4s %10s %10s %10s %10s %10s %10s %10s\n", "view", "bg pixels", "oracle-ref",
           "bg GL-orc", "seam", "interior", "env_refl", "env_refr");
    for (int k = 0; k < VIEW_COUNT; k++) {
        char name[64], path[1024];
        snprintf(name, sizeof name, "scene_%s_%d.json", cubemap ? "cube" : "latlong", k);
        if (!write_scene(d, name, environment, &views[k]))
            return;
        temp_dir_path(d, name, path, sizeof path);
        dr_scene *scene = NULL;
        dr_error err = {0};
        if (!th_check(dr_scene_load(path, NULL, &scene, &err) == DR_OK, "%s: %s", path, err.message))
            return;
        dr_image *oracle = render_oracle(scene);
        dr_image *gl = oracle ? render_gl(scene) : NULL;
        if (gl) {
            maxima m;
            memset(&m, 0, sizeof m);
            compare_view(scene, cubemap, oracle, gl, &cov, &m);
            printf("  %-4s %10zu %10.3e %10.3e %10.3e %10zu %10.3e %10.3e\n", views[k].name,
                   m.background_pixels, m.reference, m.background, m.seam, m.interior_pixels,
                   m.reflection, m.refraction);
            all.background_pixels += m.background_pixels;
            all.interior_pixels += m.interior_pixels;
            if (!(m.reference <= all.reference))
                all.reference = m.reference;
            if (!(m.background <= all.background))
                all.background = m.background;
            if (!(m.seam <= all.seam))
                all.seam = m.seam;
            if (!(m.reflection <= all.reflection))
                all.reflection = m.reflection;
            if (!(m.refraction <= all.refraction))
                all.refraction = m.refraction;
            if (m.reflection_peak > all.reflection_peak)
                all.reflection_peak = m.reflection_peak;
            if (m.refraction_peak > all.refraction_peak)
                all.refraction_peak = m.refraction_peak;
        }
        dr_image_destroy(gl);
        dr_image_destroy(oracle);
        dr_scene_destroy(scene);
    }
    char name[160];
    if (cubemap) {
        printf("  background pixels per face (px nx py ny pz nz):");
        for (int f = 0; f < DR_CUBE_FACE_COUNT; f++)
            printf(" %zu", cov.face_pixels[f]);
        printf("; %zu on a face edge (GL vs oracle not compared there)\n", cov.ties);
        size_t fewest = cov.face_pixels[0];
        for (int f = 1; f < DR_CUBE_FACE_COUNT; f++)
            if (cov.face_pixels[f] < fewest)
                fewest = cov.face_pixels[f];
        th_check(fewest >= 500, "cubemap: a face is seen by only %zu background pixels", fewest);
    } else {
        printf("  background pixels within half a texel of the seam %zu, within the top row %zu, "
               "the bottom row %zu\n",
               cov.seam_pixels, cov.top_row_pixels, cov.bottom_row_pixels);
        th_check(cov.seam_pixels >= 10 && cov.top_row_pixels >= 10 && cov.bottom_row_pixels >= 10,
                 "lat-long: the seam or a pole is barely seen");
    }
    printf("  interior peaks: env_reflection %.3e, env_refraction %.3e (%zu interior pixels)\n",
           all.reflection_peak, all.refraction_peak, all.interior_pixels);
    th_check(all.interior_pixels >= 1500, "%s: only %zu interior pixels", label, all.interior_pixels);
    snprintf(name, sizeof name, "%s background: oracle vs §10 reference, max abs", label);
    th_measure_le(name, all.reference, reference_limit);
    snprintf(name, sizeof name, "%s background: GL vs oracle, max abs", label);
    th_measure_le(name, all.background, background_limit);
    if (!cubemap) {
        snprintf(name, sizeof name, "%s background at the seam: GL vs oracle, max abs", label);
        th_measure_le(name, all.seam, seam_limit);
    }
    snprintf(name, sizeof name, "%s interior env_reflection: GL vs oracle, max abs", label);
    th_measure_le(name, all.reflection, interior_limit);
    snprintf(name, sizeof name, "%s interior env_refraction: GL vs oracle, max abs", label);
    th_measure_le(name, all.refraction, interior_limit);
}

int main(void)
{
    gtu_probe_pipeline_or_skip("test_gl_environment");
    temp_dir dir;
    if (!th_check(temp_dir_create(&dir), "cannot create a temporary directory"))
        return th_finish("test_gl_environment");
    if (write_images(&dir)) {
        run_environment(&dir, 1);
        run_environment(&dir, 0);
    }
    temp_dir_remove(&dir);
    return th_finish("test_gl_environment");
}
