/* test_physical_convergence.c — the physical estimator's error and its
 * determinism (docs/model.md §13):
 *
 *  1. error ∝ 1/√spp: a Lambert ground under the sky and the light's disc,
 *     whose every pixel has the closed form ρ [horizon + 0.8 (zenith −
 *     horizon)] + ρ E cos θ / π, rendered at 4, 16, 64 and 256 spp (other
 *     seeds each); the RMS error over the image against the closed form
 *     must fall with the slope −½ on a log-log fit (−0.5 ± 0.08), and at
 *     each spp it must match the RMS of the image's own standard errors
 *     (the variance layer, ratio within 0.8 … 1.25);
 *  2. the same bits for 1 and 2 threads: a scene with droplets (reflected,
 *     refracted, internal reflections), a ground in their shadows with
 *     connections, and the sky, at fixed spp and with a target noise;
 *  3. target noise (0.12): the image stops at or below the requested relative
 *     noise (within a round's 5 % margin), and the spp it used is in the
 *     metadata.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "physical_test_util.h"

static char json[4096];
static const double pi = 3.14159265358979323846;

static void test_rate(void)
{
    enum { W = 20, H = 20 };
    const double rho = 0.5, e = 2.0, zen[3] = {0.2, 0.38, 0.85}, hor[3] = {0.75, 0.82, 0.92};
    const double lx = -0.6, ly = -0.8;
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 5, 0], \"look_at\": [0, 0, 0],"
             "  \"up\": [0, 0, -1], \"ortho_height\": 2, \"near\": 1, \"far\": 20, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": 1.33},\n"
             " \"light\": {\"direction\": [%.17g, %.17g, 0], \"intensity\": [%.17g, %.17g, %.17g],"
             "  \"angular_radius_degrees\": 8},\n"
             " \"environment\": {\"type\": \"sky\", \"zenith\": [%.17g, %.17g, %.17g],"
             "  \"horizon\": [%.17g, %.17g, %.17g], \"ground\": [1, 1, 1]},\n"
             " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 1000, \"albedo\": [%.17g, %.17g, %.17g]}],\n"
             " \"droplets\": [[0, -50, 0, 1]]}\n",
             W, H, lx, ly, e, e, e, zen[0], zen[1], zen[2], hor[0], hor[1], hor[2], rho, rho, rho);
    dr_scene *scene = pt_scene(json);
    double want[3];
    for (int c = 0; c < 3; c++)
        want[c] = rho * (hor[c] + 0.8 * (zen[c] - hor[c])) + rho * e * (-ly) / pi;
    static const uint32_t spps[4] = {4, 16, 64, 256};
    static const char *const ch[3] = {"R", "G", "B"};
    static const char *const var[3] = {"variance.R", "variance.G", "variance.B"};
    double lx_sum = 0, ly_sum = 0, lxx = 0, lxy = 0;
    for (int i = 0; i < 4; i++) {
        dr_image *r = pt_render(scene, "physical", NULL, spps[i], 100 + i, 2);
        double se = 0, predicted = 0;
        for (int c = 0; c < 3; c++) {
            const float *b = pt_channel(r, ch[c]), *v = pt_channel(r, var[c]);
            for (int p = 0; p < W * H; p++) {
                double d = (double)b[p] - want[c];
                se += d * d;
                predicted += (double)v[p];
            }
        }
        double rmse = sqrt(se / (3 * W * H)), rms_sd = sqrt(predicted / (3 * W * H));
        printf("spp %4u: RMS error %.5g, RMS standard error from the variance layer %.5g\n", spps[i],
               rmse, rms_sd);
        char name[96];
        snprintf(name, sizeof name, "spp %u: |RMS error / RMS standard error - 1|", spps[i]);
        th_measure_le(name, fabs(rmse / rms_sd - 1.0), 0.25);
        double x = log((double)spps[i]), y = log(rmse);
        lx_sum += x;
        ly_sum += y;
        lxx += x * x;
        lxy += x * y;
        dr_image_destroy(r);
    }
    double slope = (4 * lxy - lx_sum * ly_sum) / (4 * lxx - lx_sum * lx_sum);
    printf("log-log slope of the RMS error: %.4f (1/sqrt(spp): -0.5)\n", slope);
    th_measure_le("|slope + 0.5|", fabs(slope + 0.5), 0.08);
    dr_scene_destroy(scene);
}

static const char droplet_scene[] =
    "{\"format\": \"dropref-scene/1\",\n"
    " \"camera\": {\"type\": \"perspective\", \"position\": [0.2, 1.1, 3.0], \"look_at\": [0.3, 0.35, 0],"
    "  \"fov_y_degrees\": 40, \"width\": 36, \"height\": 28},\n"
    " \"liquid\": {\"n\": 1.33, \"absorption\": [0.3, 0.05, 0.02]},\n"
    " \"light\": {\"direction\": [0.4, -1, -0.3], \"intensity\": [3, 3, 3], \"angular_radius_degrees\": 2},\n"
    " \"environment\": {\"type\": \"sky\", \"zenith\": [0.2, 0.38, 0.85], \"horizon\": [0.75, 0.82, 0.92],"
    "  \"ground\": [0.12, 0.11, 0.1]},\n"
    " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 20, \"albedo\": [0.5, 0.5, 0.5]},"
    "  {\"type\": \"box\", \"min\": [-1.5, 0, -1.2], \"max\": [-1.0, 0.6, -0.6], \"albedo\": [0.7, 0.3, 0.2]}],\n"
    " \"droplets\": [[0, 0.5, 0, 0.35], [0.7, 0.25, 0.2, 0.2], [0.45, 0.8, -0.3, 0.12], [-0.4, 0.15, 0.5, 0.1]],\n"
    " \"render\": {\"spp\": 8}}\n";

static int same_bits(const dr_image *a, const dr_image *b)
{
    size_t n = dr_image_channel_count(a);
    if (n != dr_image_channel_count(b))
        return 0;
    size_t pixels = (size_t)dr_image_width(a) * dr_image_height(a);
    for (size_t i = 0; i < n; i++) {
        const char *name = dr_image_channel_name(a, i);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y || memcmp(x, y, pixels * sizeof *x) != 0) {
            printf("  channel %s differs\n", name);
            return 0;
        }
    }
    return 1;
}

static void test_threads(void)
{
    dr_scene *scene = pt_scene(droplet_scene);
    dr_image *a = pt_render(scene, "physical", "polarization=sp", 8, 9, 1);
    dr_image *b = pt_render(scene, "physical", "polarization=sp", 8, 9, 2);
    th_check(same_bits(a, b), "fixed spp: 1 and 2 threads give different bits");
    th_measure_le("droplet scene: class layers vs beauty", pt_class_sum_error(a), 1e-6);
    /* The scene exercises what it should. */
    double cls[DR_PATH_CLASS_COUNT] = {0};
    size_t pixels = 36 * 28;
    for (int k = 0; k < DR_PATH_CLASS_COUNT; k++) {
        char name[64];
        snprintf(name, sizeof name, "%s.G", dr_path_class_name(k));
        const float *c = pt_channel(a, name);
        for (size_t p = 0; p < pixels; p++)
            cls[k] += (double)c[p];
        printf("  class %-16s summed %.4g\n", dr_path_class_name(k), cls[k]);
        th_check(cls[k] > 0, "class %s is empty in the droplet scene", dr_path_class_name(k));
    }
    dr_image_destroy(a);
    dr_image_destroy(b);

    dr_stats *s1 = NULL, *s2 = NULL;
    dr_error err;
    if (dr_stats_create(&s1, &err) != DR_OK || dr_stats_create(&s2, &err) != DR_OK) {
        printf("FAIL: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    a = pt_render_stats(scene, "physical", "target_noise=0.12", 8, 9, 1, s1);
    b = pt_render_stats(scene, "physical", "target_noise=0.12", 8, 9, 2, s2);
    double spp1 = dr_stats_number_or(s1, "render.spp", -1), spp2 = dr_stats_number_or(s2, "render.spp", -2);
    double rounds = dr_stats_number_or(s1, "render.rounds", -1);
    double noise = dr_stats_number_or(s1, "render.relative_noise", HUGE_VAL);
    printf("target noise 0.12: %.0f spp in %.0f rounds, relative noise %.4g\n", spp1, rounds, noise);
    th_check(same_bits(a, b), "target noise: 1 and 2 threads give different bits");
    th_check(spp1 == spp2 && rounds > 1, "target noise: %.0f/%.0f spp, %.0f rounds", spp1, spp2,
             rounds);
    th_measure_le("target noise: relative noise reached / target", noise / 0.12, 1.0);
    /* The image's metadata says what the statistics say. */
    const char *attr = dr_image_attribute(a, "dropref:spp");
    th_check(attr && strtod(attr, NULL) == spp1, "dropref:spp %s against %.0f spp in the stats",
             attr ? attr : "(none)", spp1);
    dr_stats_destroy(s1);
    dr_stats_destroy(s2);
    dr_image_destroy(a);
    dr_image_destroy(b);
    dr_scene_destroy(scene);
}

/* The silhouette policy of the render plan: physics draws exact spheres;
 * a scene's "hemisphere" is drawn exact, an explicit request is refused. */
static void test_silhouette_policy(void)
{
    dr_scene *scene = pt_scene(droplet_scene);
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = "physical";
    desc.spp = 1;
    desc.silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
    dr_image *r = NULL;
    dr_error err;
    dr_status st = dr_render(&desc, &r, &err);
    th_check(st == DR_ERR_UNSUPPORTED && r == NULL && strstr(err.message, "hemisphere outline") != NULL,
             "an explicit hemisphere silhouette: status %d, '%s'", (int)st,
             st != DR_OK ? err.message : "");
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

int main(void)
{
    test_rate();
    test_threads();
    test_silhouette_policy();
    return th_finish("physical_convergence");
}
