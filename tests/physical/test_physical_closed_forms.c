/* test_physical_closed_forms.c — the physical backend against closed forms
 * this test evaluates itself (docs/model.md §13):
 *
 *  1. n = 1: a droplet is invisible except for its absorption; a ray at
 *     distance b from the centre carries L · exp(−2χ √(R² − b²)), at the
 *     pixel centre (spp 1) to float rounding;
 *  2. a lossless sphere in a uniform environment L: every sample is L
 *     (the unpolarised estimator's weights are exactly 1), so every pixel
 *     is L to float rounding;
 *  3. with absorption, per polarisation, L · [R + (1 − R)² τ / (1 − R τ)],
 *     τ = exp(−χ 2R cos θt): the s/p mode against the mean of the s and p
 *     forms, the unpolarised mode against the form with (Rs + Rp)/2,
 *     averaged here over each pixel's footprint (32 × 32 points), z-tested
 *     with the image's own variance layer (Šidák, α = 10⁻³);
 *  4. an opaque Lambert ground under the sky and the light's disc:
 *     ρ [horizon + 0.8 (zenith − horizon)] + ρ E cos θ / π everywhere, the
 *     environment's and the light's next-event estimates with MIS, z-tested;
 *  5. the path-class layers sum to beauty in every image.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "physical_test_util.h"

enum { W = 24, H = 24 };
static const double pi = 3.14159265358979323846;
static const double ortho_h = 2.4, radius = 1.0, cx = 0.0173, cy = -0.011;

static char json[4096];

static void sphere_scene(double n, double chi, int spp)
{
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 10], \"look_at\": [0, 0, 0],"
             "  \"ortho_height\": %.17g, \"near\": 1, \"far\": 20, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": %.17g, \"absorption\": [%.17g, %.17g, %.17g]},\n"
             " \"light\": {\"direction\": [0, 0, -1], \"intensity\": [0, 0, 0]},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0.7, 1.1, 1.9]},\n"
             " \"droplets\": [[%.17g, %.17g, 0, %.17g]],\n"
             " \"render\": {\"spp\": %d, \"layers\": 1}}\n",
             ortho_h, W, H, n, chi, 0.5 * chi, 2 * chi, cx, cy, radius, spp);
}

static const double env_rgb[3] = {0.7, 1.1, 1.9};

static void pixel_xy(double px, double py, double *x, double *y)
{
    double wv = ortho_h * W / H;
    *x = px / W * wv - wv / 2;
    *y = ortho_h / 2 - py / H * ortho_h;
}

static void test_n1_absorption(void)
{
    double chi = 0.9;
    sphere_scene(1.0, chi, 1);
    dr_scene *scene = pt_scene(json);
    dr_image *r = pt_render(scene, "physical", NULL, 1, 7, 2);
    static const char *const ch[3] = {"R", "G", "B"};
    const double chis[3] = {chi, 0.5 * chi, 2 * chi};
    double worst = 0;
    int inside = 0;
    for (int c = 0; c < 3; c++) {
        const float *b = pt_channel(r, ch[c]);
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++) {
                double x, y;
                pixel_xy(i + 0.5, j + 0.5, &x, &y);
                double b2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
                double want = env_rgb[c];
                if (b2 < radius * radius) {
                    want *= exp(-2 * chis[c] * sqrt(radius * radius - b2));
                    inside += c == 0;
                }
                worst = fmax(worst, fabs((double)b[j * W + i] - want) / want);
            }
    }
    th_check(inside > 200, "n = 1: only %d pixels on the droplet", inside);
    /* Stored as float (6e-8), the chord and exp in double: 2e-7. */
    th_measure_le("n = 1: |pixel - L exp(-2 chi sqrt(R^2 - b^2))| / value", worst, 2e-7);
    th_measure_le("n = 1: class layers vs beauty", pt_class_sum_error(r), 1e-6);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

static void test_lossless_uniform(void)
{
    sphere_scene(1.33, 0.0, 16);
    dr_scene *scene = pt_scene(json);
    /* grazing rays reflect thousands of times */
    dr_image *r = pt_render(scene, "physical", "max_depth=65536", 16, 3, 2);
    static const char *const ch[3] = {"R", "G", "B"};
    double worst = 0;
    for (int c = 0; c < 3; c++) {
        const float *b = pt_channel(r, ch[c]);
        for (int p = 0; p < W * H; p++)
            worst = fmax(worst, fabs((double)b[p] - env_rgb[c]) / env_rgb[c]);
    }
    th_measure_le("lossless sphere, uniform L: max |pixel - L| / L", worst, 1.2e-7);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

/* R_s, R_p at incidence cosine ci from outside, index n (textbook). */
static void fresnel_sp(double n, double ci, double *rs, double *rp, double *ct)
{
    double st2 = (1 - ci * ci) / (n * n);
    *ct = sqrt(1 - st2);
    double a = (ci - n * *ct) / (ci + n * *ct), b = (n * ci - *ct) / (n * ci + *ct);
    *rs = a * a;
    *rp = b * b;
}

static double closed_form(double rr, double tau) { return rr + (1 - rr) * (1 - rr) * tau / (1 - rr * tau); }

static void test_absorbing_uniform(int polarized, double n)
{
    double chi = 0.8;
    /* 4096 spp: the front reflection (R ≈ 3 %, radiance L against the
     * absorbed transmission's ~0.1 L) is a rare, large event; the z-score
     * with each pixel's own variance estimate is near normal only when
     * every pixel has seen many of them (~120 here). */
    sphere_scene(n, chi, 4096);
    dr_scene *scene = pt_scene(json);
    dr_image *r = pt_render(scene, "physical",
                                    polarized ? "polarization=sp" : "polarization=unpolarized",
                                    4096, 11 + polarized, 2);
    static double want[3 * W * H], other[3 * W * H];
    const double chis[3] = {chi, 0.5 * chi, 2 * chi};
    enum { SUB = 32 };
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double acc[3] = {0, 0, 0}, acc2[3] = {0, 0, 0};
            for (int a = 0; a < SUB; a++)
                for (int b = 0; b < SUB; b++) {
                    double x, y;
                    pixel_xy(i + (a + 0.5) / SUB, j + (b + 0.5) / SUB, &x, &y);
                    double b2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
                    for (int c = 0; c < 3; c++) {
                        if (b2 >= 1) {
                            acc[c] += 1;
                            acc2[c] += 1;
                            continue;
                        }
                        double ci = sqrt(1 - b2), rs, rp, ct;
                        fresnel_sp(n, ci, &rs, &rp, &ct);
                        double tau = exp(-chis[c] * 2 * radius * ct);
                        double sp = 0.5 * (closed_form(rs, tau) + closed_form(rp, tau));
                        double un = closed_form(0.5 * (rs + rp), tau);
                        acc[c] += polarized ? sp : un;
                        acc2[c] += polarized ? un : sp;
                    }
                }
            for (int c = 0; c < 3; c++) {
                want[3 * (j * W + i) + c] = env_rgb[c] * acc[c] / (SUB * SUB);
                other[3 * (j * W + i) + c] = env_rgb[c] * acc2[c] / (SUB * SUB);
            }
        }
    /* The z-test needs each pixel's variance estimate to see its rare
     * events; a pixel on the rim, where a sliver of the footprint holds
     * grazing rays that reflect with R ≈ 1, can have every sample reflect
     * (variance estimate 0). So the z-test runs on pixels wholly inside or
     * outside the disc, and the rim pixels are held to 2 % of L. */
    static int mask[W * H];
    double rim_worst = 0;
    const float *bg = pt_channel(r, "G");
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            int in = 0;
            for (int q = 0; q < 4; q++) {
                double x, y;
                pixel_xy(i + (q & 1), j + (q >> 1), &x, &y);
                in += (x - cx) * (x - cx) + (y - cy) * (y - cy) < radius * radius;
            }
            mask[j * W + i] = in == 0 || in == 4;
            if (!mask[j * W + i])
                rim_worst = fmax(rim_worst, fabs((double)bg[j * W + i] - want[3 * (j * W + i) + 1]) / env_rgb[1]);
        }
    size_t tested;
    double z = pt_max_z(r, want, mask, 1e-6, &tested);
    double bound = pt_z_bound(tested, 1e-3);
    char name[128];
    snprintf(name, sizeof name, "uniform L, absorbing, n = %g, %s: rim pixels |G - want| / L", n,
             polarized ? "s/p" : "unpolarised");
    th_measure_le(name, rim_worst, 0.02);
    snprintf(name, sizeof name, "uniform L, absorbing, n = %g, %s: max |z| over %zu values", n,
             polarized ? "s/p" : "unpolarised", tested);
    th_measure_le(name, z, bound);
    /* The two modes differ measurably (the method's averaging of s and p):
     * the image must fail the z-test against the other mode's form. */
    /* Summed over the tested pixels (the difference is a few 1e-3 of L,
     * largest off the normal): Z = Σ (got − want) / sqrt(Σ var). */
    const float *vg = pt_channel(r, "variance.G");
    double d_right = 0, d_other = 0, var = 0;
    for (int p = 0; p < W * H; p++) {
        if (!mask[p])
            continue;
        d_right += (double)bg[p] - want[3 * p + 1];
        d_other += (double)bg[p] - other[3 * p + 1];
        var += (double)vg[p];
    }
    double z_right = fabs(d_right) / sqrt(var), z_other = fabs(d_other) / sqrt(var);
    snprintf(name, sizeof name, "n = %g, %s: summed |Z| against its own form", n,
             polarized ? "s/p" : "unpolarised");
    th_measure_le(name, z_right, 4.0);
    printf("  summed |Z| against the %s form instead: %.3g\n", polarized ? "unpolarised" : "s/p",
           z_other);
    /* At n = 1.33 the two forms differ only to second order in Rs − Rp
     * (a few 1e-4 of L inside the disc); at n = 2.5 by ~1 %: there the
     * test must tell them apart. */
    if (n > 2)
        th_check(z_other > 6.0, "n = %g: the test cannot tell s/p from unpolarised (summed |Z| %g)",
                 n, z_other);
    th_measure_le("class layers vs beauty", pt_class_sum_error(r), 1e-6);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

static void test_ground(void)
{
    const double rho = 0.6, e = 2.5, zen[3] = {0.2, 0.38, 0.85}, hor[3] = {0.75, 0.82, 0.92};
    const double ly = -0.8, lx = -0.6; /* light propagation direction, unit */
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 5, 0], \"look_at\": [0, 0, 0],"
             "  \"up\": [0, 0, -1], \"ortho_height\": 2, \"near\": 1, \"far\": 20, \"width\": %d, \"height\": %d},\n"
             " \"liquid\": {\"n\": 1.33},\n"
             " \"light\": {\"direction\": [%.17g, %.17g, 0], \"intensity\": [%.17g, %.17g, %.17g],"
             "  \"angular_radius_degrees\": 3},\n"
             " \"environment\": {\"type\": \"sky\", \"zenith\": [%.17g, %.17g, %.17g],"
             "  \"horizon\": [%.17g, %.17g, %.17g], \"ground\": [5, 5, 5]},\n"
             " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 1000, \"albedo\": [%.17g, %.17g, %.17g]}],\n"
             " \"droplets\": [[0, -50, 0, 1]],\n"
             " \"render\": {\"spp\": 64, \"layers\": 1}}\n",
             W, H, lx, ly, e, e, e, zen[0], zen[1], zen[2], hor[0], hor[1], hor[2], rho, rho, rho);
    dr_scene *scene = pt_scene(json);
    dr_image *r = pt_render(scene, "physical", NULL, 64, 5, 2);
    static double want[3 * W * H];
    for (int p = 0; p < W * H; p++)
        for (int c = 0; c < 3; c++)
            want[3 * p + c] = rho * (hor[c] + 0.8 * (zen[c] - hor[c])) + rho * e * (-ly) / pi;
    size_t tested;
    double z = pt_max_z(r, want, NULL, 1e-6, &tested);
    char name[128];
    snprintf(name, sizeof name, "Lambert ground, sky + disc: max |z| over %zu values", tested);
    th_measure_le(name, z, pt_z_bound(tested, 1e-3));
    /* The mean over the image against the closed form, to its own error. */
    const float *g = pt_channel(r, "G"), *vg = pt_channel(r, "variance.G");
    double m = 0, v = 0;
    for (int p = 0; p < W * H; p++) {
        m += (double)g[p];
        v += (double)vg[p];
    }
    m /= W * H;
    double se = sqrt(v) / (W * H);
    printf("ground: image mean %.6f, closed form %.6f, standard error %.2g\n", m, want[1], se);
    th_measure_le("ground: |image mean - closed form| / standard error", fabs(m - want[1]) / se, 4.0);
    th_measure_le("ground: class layers vs beauty", pt_class_sum_error(r), 1e-6);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

int main(void)
{
    test_n1_absorption();
    test_lossless_uniform();
    test_absorbing_uniform(0, 1.33);
    test_absorbing_uniform(1, 1.33);
    test_absorbing_uniform(0, 2.5);
    test_absorbing_uniform(1, 2.5);
    test_ground();
    return th_finish("physical_closed_forms");
}
