/* test_physical_camera_mis.c — the camera connections together with pixel
 * sampling, weighed by the power heuristic (docs/model.md §13 "Camera
 * connections"), against pixel sampling alone, where the latter converges:
 * a 5° light disc, droplets of 2.5–5 px radius (their glints cover a good
 * part of a pixel), a dim uniform environment so every pixel has a
 * variance, a pinhole camera. Two views: the light 150° off the view
 * (reflected and internal_1: the sun and the bow's side seen in the
 * droplets) and 60° (reflected and transmitted). There the connection's
 * density dominates (t = w Ω G ≈ 10⁻², docs/model.md §13), so a third view
 * zooms on the sun's reflection in a droplet of 1 m at 5 m (a 4° view,
 * G ≈ 500 px per steradian of light, t ≈ 1): both strategies carry a fair
 * share of each glint pixel.
 *
 *  1. connections + MIS at 512 spp (2048 zoomed) against camera
 *     connections off at 16384 spp: dropref compare's z-test with both variance layers
 *     (Šidák, α = 0.01) must pass — the two estimators agree, so nothing is
 *     counted twice or missed; the glint layers' sums are printed with their
 *     standard errors;
 *  2. control: the connection image with the light twice as bright (what
 *     counting the glints twice would add) must be rejected by the same
 *     test.
 */
#include <math.h>
#include <stdio.h>

#include "dropref/dr_compare.h"
#include "physical_test_util.h"

enum { W = 16, H = 16 };
static char json[4096];

static const char *const small_drops =
    "[[-0.45, 0.3, -6, 0.5], [0.5, -0.2, -7, 0.35], [0.05, -0.55, -5, 0.22]]";
static const char *const big_drop = "[[0, 0, -5, 1]]";

/* The scene: the light at view_deg from the reverse view direction (−z);
 * zoom: the 4° view on the big droplet's glint, else the 20° view. */
static void scene_text(double view_deg, double intensity, int zoom)
{
    double v = view_deg * 3.14159265358979323846 / 180.0;
    /* The glint's normal bisects the eye's and the sun's directions. */
    double gx = -0.2, gy = -sin(v), gz = 1.0 - cos(v);
    double len = sqrt(gx * gx + gy * gy + gz * gz);
    double look[3] = {0, 0, -1};
    if (zoom) {
        look[0] = gx / len;
        look[1] = gy / len;
        look[2] = -5.0 + gz / len;
    }
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 0], \"look_at\": [%.17g, %.17g, %.17g],"
             "  \"up\": [0, 1, 0], \"fov_y_degrees\": %d, \"near\": 0.1, \"far\": 100, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.1, 0.3, 0.6]},\n"
             " \"light\": {\"direction\": [0.2, %.17g, %.17g], \"intensity\": [%.17g, %.17g, %.17g],"
             "  \"angular_radius_degrees\": 5},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0.01, 0.012, 0.015]},\n"
             " \"droplets\": %s,\n"
             " \"render\": {\"spp\": 16, \"layers\": 1}}\n",
             look[0], look[1], look[2], zoom ? 4 : 20, W, H, sin(v), cos(v), 3 * intensity,
             3 * intensity, 2.5 * intensity, zoom ? big_drop : small_drops);
}

static size_t rejections(const dr_image *a, const dr_image *b, const char *what)
{
    dr_compare_desc d = {0};
    d.test = a;
    d.test_label = "a";
    d.reference = b;
    d.reference_label = "b";
    d.alpha = 0.01;
    dr_compare_report *rep = NULL;
    dr_error err;
    if (dr_compare_run(&d, &rep, &err) != DR_OK) {
        printf("FAIL: compare: %s\n", err.message);
        return (size_t)-1;
    }
    dr_compare_summary s;
    dr_compare_report_summary(rep, &s);
    printf("%s: %zu values, %zu rejected (per-value alpha %.3g), min p %.3g at (%d, %d)\n", what,
           s.ztest_values, s.ztest_rejected, s.alpha_value, s.ztest_min_p, s.ztest_worst_x,
           s.ztest_worst_y);
    size_t rej = s.has_ztest && s.ztest_test_variance ? s.ztest_rejected : (size_t)-1;
    dr_compare_report_destroy(rep);
    return rej;
}

static double sum_channel(const dr_image *r, const char *name)
{
    const float *c = pt_channel(r, name);
    double s = 0;
    for (int p = 0; p < W * H; p++)
        s += (double)c[p];
    return s;
}

static void view(double view_deg, const char *glint_layer, int zoom)
{
    const char *off = "no_camera_connections";
    scene_text(view_deg, 1.0, zoom);
    dr_scene *scene = pt_scene(json);
    dr_stats *stats = NULL;
    dr_error err;
    if (dr_stats_create(&stats, &err) != DR_OK) {
        printf("FAIL: stats: %s\n", err.message);
        return;
    }
    uint32_t spp = zoom ? 2048 : 512;
    dr_image *a = pt_render_stats(scene, "physical", NULL, spp, 51, 2, stats);
    dr_image *b = pt_render(scene, "physical", off, 16384, 52, 2);
    double paths = dr_stats_number_or(stats, "physical.camera_paths", 0.0);
    printf("%.0f deg%s: %.0f camera paths splatted\n", view_deg, zoom ? ", zoomed" : "", paths);
    th_check(paths >= spp, "%.0f deg: too few camera paths (%g)", view_deg, paths);
    const char *layers[2] = {"reflected.G", glint_layer};
    for (int k = 0; k < 2; k++)
        printf("  %s summed: connections + MIS %.6g, pixel sampling alone %.6g\n", layers[k],
               sum_channel(a, layers[k]), sum_channel(b, layers[k]));
    printf("  beauty G summed: %.6g +- %.2g, %.6g +- %.2g\n", sum_channel(a, "G"),
           sqrt(sum_channel(a, "variance.G")), sum_channel(b, "G"),
           sqrt(sum_channel(b, "variance.G")));
    th_check(sum_channel(b, glint_layer) > 0.05 * sum_channel(b, "G"),
             "%.0f deg: the view holds too little %s", view_deg, glint_layer);
    char what[128];
    snprintf(what, sizeof what, "%.0f deg: connections + MIS vs pixel sampling, z rejections",
             view_deg);
    th_measure_le(what, (double)rejections(a, b, what), 0);
    th_measure_le("class layers vs beauty", pt_class_sum_error(a), 1e-6);

    /* Control: the glints counted twice. */
    scene_text(view_deg, 2.0, zoom);
    dr_scene *bright = pt_scene(json);
    dr_image *c = pt_render(bright, "physical", NULL, spp, 51, 2);
    size_t rej = rejections(c, b, "control: the light twice as bright");
    th_check(rej > 0 && rej != (size_t)-1, "control: the z-test cannot see doubled glints (%zu)",
             rej);
    dr_image_destroy(c);
    dr_scene_destroy(bright);
    dr_stats_destroy(stats);
    dr_image_destroy(a);
    dr_image_destroy(b);
    dr_scene_destroy(scene);
}

int main(void)
{
    view(150.0, "internal_1.G", 0);
    view(60.0, "transmitted.G", 0);
    view(150.0, "reflected.G", 1);
    return th_finish("physical_camera_mis");
}
