/* test_physical_camera_variance.c — the variance layer with camera
 * connections (docs/model.md §13 "Camera connections", "variance"), and the
 * rounds toward a noise target with them.
 *
 * The scene: the sun's reflection (a 5° disc) in a droplet of 1 m at 5 m,
 * a 4° view on it, 12 × 12 px: the splats carry most of each glint pixel
 * and scatter over the glint from sample to sample, so their variance is
 * most of the pixel's.
 *
 *  1. honesty: 40 renders with other seeds, both in one pass of 24 spp and
 *     in three rounds of 8 (target_noise unreachable, max_spp 24): per glint
 *     pixel, the sample variance of the 40 pixel means against the mean of
 *     their variance layers; pooled over the pixels, the ratio must lie in
 *     [0.6, 1.6] (the pooled ratio of Gaussian values over ≥ 10 pixels and
 *     40 seeds has a relative standard deviation below 0.07; the bounds
 *     leave room for the glint's heavier tail). Leaving the splats'
 *     variance out, or dividing it by spp instead of spp², moves the ratio
 *     far outside;
 *  2. the rounds are the same bits for 1 and 2 threads, and reach their
 *     target with the splats counted (a reachable target).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "physical_test_util.h"

enum { W = 12, H = 12, SEEDS = 40 };
static char json[4096];

static void scene_text(void)
{
    double v = 150.0 * 3.14159265358979323846 / 180.0;
    double gx = -0.2, gy = -sin(v), gz = 1.0 - cos(v);
    double len = sqrt(gx * gx + gy * gy + gz * gz);
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 0],"
             "  \"look_at\": [%.17g, %.17g, %.17g], \"up\": [0, 1, 0], \"fov_y_degrees\": 3,"
             "  \"near\": 0.1, \"far\": 100, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.1, 0.3, 0.6]},\n"
             " \"light\": {\"direction\": [0.2, %.17g, %.17g], \"intensity\": [3, 3, 2.5],"
             "  \"angular_radius_degrees\": 5},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0.01, 0.012, 0.015]},\n"
             " \"droplets\": [[0, 0, -5, 1]],\n"
             " \"render\": {\"spp\": 8, \"layers\": 1}}\n",
             gx / len, gy / len, -5.0 + gz / len, W, H, sin(v), cos(v));
}

/* Pooled Σ s² / Σ mean(variance) over the pixels whose mean G is above a
 * tenth of the brightest; *pixels: how many. */
static double honesty(const dr_scene *scene, const char *options, uint32_t spp, int *pixels)
{
    static double sum[W * H], sq[W * H], var[W * H];
    memset(sum, 0, sizeof sum);
    memset(sq, 0, sizeof sq);
    memset(var, 0, sizeof var);
    for (int s = 0; s < SEEDS; s++) {
        dr_image *r = pt_render(scene, "physical", options, spp, 100 + (uint64_t)s, 2);
        const float *g = pt_channel(r, "G"), *v = pt_channel(r, "variance.G");
        for (int p = 0; p < W * H; p++) {
            sum[p] += (double)g[p];
            sq[p] += (double)g[p] * (double)g[p];
            var[p] += (double)v[p];
        }
        dr_image_destroy(r);
    }
    double top = 0;
    for (int p = 0; p < W * H; p++)
        top = fmax(top, sum[p] / SEEDS);
    double num = 0, den = 0;
    *pixels = 0;
    for (int p = 0; p < W * H; p++) {
        double m = sum[p] / SEEDS;
        if (m < 0.1 * top)
            continue;
        num += (sq[p] - SEEDS * m * m) / (SEEDS - 1);
        den += var[p] / SEEDS;
        (*pixels)++;
    }
    return den > 0 ? num / den : HUGE_VAL;
}

static int same_bits(const dr_image *a, const dr_image *b)
{
    size_t n = dr_image_channel_count(a), pixels = (size_t)W * H;
    if (n != dr_image_channel_count(b))
        return 0;
    for (size_t c = 0; c < n; c++) {
        const char *name = dr_image_channel_name(a, c);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y || memcmp(x, y, pixels * sizeof *x) != 0)
            return 0;
    }
    return 1;
}

int main(void)
{
    scene_text();
    dr_scene *scene = pt_scene(json);
    int pixels = 0;
    double one = honesty(scene, NULL, 24, &pixels);
    printf("one pass of 24 spp, %d glint pixels: pooled variance of the means / variance layer "
           "%.4g\n", pixels, one);
    th_check(pixels >= 10, "only %d glint pixels", pixels);
    th_check(one >= 0.6 && one <= 1.6, "one pass: variance ratio %.4g outside [0.6, 1.6]", one);
    double rounds = honesty(scene, "target_noise=1e-9,max_spp=24", 8, &pixels);
    printf("three rounds of 8 spp, %d glint pixels: pooled ratio %.4g\n", pixels, rounds);
    th_check(rounds >= 0.6 && rounds <= 1.6, "rounds: variance ratio %.4g outside [0.6, 1.6]",
             rounds);
    /* Without camera connections the same estimate holds too (the control
     * of the measure itself: pixel sampling's variance alone). */
    double off = honesty(scene, "no_camera_connections", 24, &pixels);
    printf("without camera connections, %d pixels: pooled ratio %.4g\n", pixels, off);
    th_check(off >= 0.6 && off <= 1.6, "no camera connections: ratio %.4g", off);

    /* 2. Rounds: 1 and 2 threads, the same bits; the target reached. */
    dr_image *a = pt_render(scene, "physical", "target_noise=0.25", 8, 7, 1);
    dr_image *b = pt_render(scene, "physical", "target_noise=0.25", 8, 7, 2);
    th_check(same_bits(a, b), "target_noise: 1 and 2 threads differ");
    const char *spp = dr_image_attribute(a, "dropref:spp");
    const char *noise = dr_image_attribute(a, "dropref:relative_noise");
    printf("target 0.25: %s spp, relative noise %s; 1 and 2 threads: %s\n", spp ? spp : "?",
           noise ? noise : "?", same_bits(a, b) ? "identical" : "DIFFER");
    th_measure_le("rounds: relative noise reached (target 0.25)", noise ? atof(noise) : 1.0, 0.25);
    dr_image_destroy(a);
    dr_image_destroy(b);
    dr_scene_destroy(scene);
    return th_finish("physical_camera_variance");
}
