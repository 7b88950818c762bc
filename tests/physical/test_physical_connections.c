/* test_physical_connections.c — exact sun connections (docs/model.md §13)
 * against plain path tracing, on a caustic scene: a droplet (R = 0.5,
 * n = 1.33) above a Lambert ground, the light 45° off the vertical, an
 * orthographic camera looking straight down at the droplet's shadow and
 * the caustic it focuses (the droplet itself out of the view).
 *
 *  1. a 5° light, the view on the focus: connections at 1024 spp against
 *     plain path tracing at 65536 spp (which finds the refracted light by
 *     the continuation hitting the disc), dropref compare's z-test with
 *     both variance layers (Šidák, α = 0.01): must pass — the two
 *     estimators agree; a control (a delta light, whose caustic plain
 *     tracing cannot find) must be rejected, and the connections must find
 *     the delta light's caustic;
 *  2. the real sun (0.2665°), both at 256 spp: where the connection image
 *     has refracted sunlight (opaque_indirect ≥ 0.05), the plain image finds
 *     almost none of it — the fraction of those pixels where it holds less
 *     than a tenth of the connection's value is printed and must exceed
 *     0.8 — while the connection image's noise there is small (summed
 *     relative standard error ≤ 2 %).
 */
#include <math.h>
#include <stdio.h>

#include "dropref/dr_compare.h"
#include "physical_test_util.h"

static int W = 24, H = 24;
static char json[4096];

/* The caustic scene; the view is `size` wide around (cx, 0, 0), W × H. */
static void scene_text(double radius_deg, double cx, double size)
{
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"orthographic\", \"position\": [%.17g, 5, 0], \"look_at\": [%.17g, 0, 0],"
             "  \"up\": [0, 0, -1], \"ortho_height\": %.17g, \"near\": 1, \"far\": 20, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.05, 0.1, 0.2]},\n"
             " \"light\": {\"direction\": [1, -1, 0], \"intensity\": [3, 3, 3],"
             "  \"angular_radius_degrees\": %.17g},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0.02, 0.02, 0.02]},\n"
             " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 50, \"albedo\": [0.8, 0.8, 0.8]}],\n"
             " \"droplets\": [[0, 0.8, 0, 0.5]],\n"
             " \"render\": {\"spp\": 256, \"layers\": 1}}\n",
             cx, cx, size, W, H, radius_deg);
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

int main(void)
{
    const char *conn = NULL, *plain = "no_connections";

    /* 1. 5°: the two estimators agree where plain path tracing can find the
     * refracted light often enough for its variance estimate to hold: the
     * focus under the droplet (≈ 1 % of the continuations there reach the
     * disc through the droplet: hundreds of hits per pixel at 65536 spp). */
    W = H = 8;
    scene_text(5.0, 0.85, 0.6);
    dr_scene *focus = pt_scene(json);
    dr_image *a = pt_render(focus, "physical", conn, 1024, 31, 2);
    dr_image *b = pt_render(focus, "physical", plain, 65536, 32, 2);
    double ea = sum_channel(a, "opaque_indirect.G"), eb = sum_channel(b, "opaque_indirect.G");
    printf("5 deg, focus: refracted light, summed over the image: connections %.5g, plain %.5g\n", ea,
           eb);
    th_check(ea > 10.0, "the view holds too little refracted light (%g)", ea);
    th_measure_le("5 deg light: connections (1024 spp) vs plain (65536 spp), z rejections",
                  (double)rejections(a, b, "5 deg focus: connections vs plain"), 0);
    th_measure_le("connections: class layers vs beauty", pt_class_sum_error(a), 1e-6);
    th_measure_le("plain: class layers vs beauty", pt_class_sum_error(b), 1e-6);
    /* Control: the same z-test sees a caustic that is missing — the image
     * of a delta light by plain path tracing (which never reaches it
     * through the droplet) must be rejected. */
    scene_text(0.0, 0.85, 0.6);
    dr_scene *focus_delta = pt_scene(json);
    dr_image *d0 = pt_render(focus_delta, "physical", plain, 1024, 33, 2);
    size_t rej = rejections(d0, b, "control: delta light by plain tracing vs 5 deg plain");
    th_check(rej > 0 && rej != (size_t)-1, "control: the z-test cannot see a missing caustic (%zu)",
             rej);
    printf("delta light: plain tracing finds %.5g of refracted light (5 deg connections: %.5g)\n",
           sum_channel(d0, "opaque_indirect.G"), ea);
    dr_image_destroy(d0);
    dr_image *d1 = pt_render(focus_delta, "physical", conn, 64, 34, 2);
    double ed = sum_channel(d1, "opaque_indirect.G");
    printf("delta light: connections find %.5g\n", ed);
    /* The 5° disc blurs the focus: the delta's sum over this view is
     * larger, not smaller. */
    th_check(ed > 0.8 * ea, "connections find the caustic of a delta light (%g vs %g at 5 deg)", ed, ea);
    dr_image_destroy(d1);
    dr_scene_destroy(focus_delta);
    dr_image_destroy(a);
    dr_image_destroy(b);
    dr_scene_destroy(focus);

    /* 2. The real sun over the whole shadow: plain tracing misses what the
     * connection finds. */
    W = H = 24;
    scene_text(0.2665, 1.0, 1.0);
    dr_scene *sun = pt_scene(json);
    dr_image *sc = pt_render(sun, "physical", conn, 256, 41, 2);
    dr_image *sp = pt_render(sun, "physical", plain, 256, 42, 2);
    const float *ic = pt_channel(sc, "opaque_indirect.G"), *ip = pt_channel(sp, "opaque_indirect.G");
    const float *vc = pt_channel(sc, "variance.G");
    int lit = 0, missed = 0;
    double sum = 0, var = 0, sum_plain = 0;
    for (int p = 0; p < W * H; p++) {
        if ((double)ic[p] < 0.05)
            continue;
        lit++;
        missed += (double)ip[p] < 0.1 * (double)ic[p];
        sum += (double)ic[p];
        sum_plain += (double)ip[p];
        var += (double)vc[p];
    }
    printf("real sun: %d pixels with refracted sunlight; plain path tracing holds < 10%% of it in %d;\n"
           "          summed there: connections %.5g, plain %.5g\n",
           lit, missed, sum, sum_plain);
    th_check(lit >= 20, "real sun: only %d pixels lit by refracted sunlight", lit);
    th_measure_le("real sun: fraction of those pixels plain tracing finds (>= 10 %)",
                  lit ? 1.0 - (double)missed / lit : 1.0, 0.2);
    th_measure_le("real sun: connections' relative standard error over those pixels",
                  sum > 0 ? sqrt(var) / sum : 1.0, 0.02);
    th_measure_le("real sun: class layers vs beauty", pt_class_sum_error(sc), 1e-6);
    dr_image_destroy(sc);
    dr_image_destroy(sp);
    dr_scene_destroy(sun);
    return th_finish("physical_connections");
}
