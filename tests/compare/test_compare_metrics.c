/* test_compare_metrics.c — dr_compare_run on tiny synthetic images whose
 * metrics are worked out by hand below (no code shared with the library):
 * metrics, masks on a square and a disk, the silhouette deviation of two
 * disks, NaN/Inf, size and layer errors, the z-test, the heatmap, the
 * known layer names. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_compare.h"
#include "dropref/dr_image.h"
#include "harness.h"

enum { MAX_W = 64, MAX_H = 64 };

/* An image of named planes owned by the test. */
typedef struct planes {
    int w, h;
    float r[MAX_W * MAX_H], g[MAX_W * MAX_H], b[MAX_W * MAX_H];
    float a[MAX_W * MAX_H], id[MAX_W * MAX_H];
    float vr[MAX_W * MAX_H], vg[MAX_W * MAX_H], vb[MAX_W * MAX_H];
    dr_image *image; /* the last view of these planes (view()) */
    int with_coverage, with_variance; /* what that view holds */
} planes;

/* Copies a test-owned plane into the image as channel `name`. */
static void add_plane(dr_image *image, const char *name, const float *data, size_t pixels)
{
    float *plane = NULL;
    dr_error err;
    if (dr_image_add_channel(image, name, &plane, &err) != DR_OK) {
        printf("FAIL: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    memcpy(plane, data, pixels * sizeof *plane);
}

static const dr_image *view(planes *p, int with_coverage, int with_variance)
{
    p->with_coverage = with_coverage;
    p->with_variance = with_variance;
    dr_image_destroy(p->image);
    p->image = NULL;
    dr_error err;
    if (dr_image_create(p->w, p->h, &p->image, &err) != DR_OK) {
        printf("FAIL: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    size_t pixels = (size_t)p->w * (size_t)p->h;
    add_plane(p->image, "R", p->r, pixels);
    add_plane(p->image, "G", p->g, pixels);
    add_plane(p->image, "B", p->b, pixels);
    if (with_coverage) {
        add_plane(p->image, "A", p->a, pixels);
        add_plane(p->image, "id.id", p->id, pixels);
    }
    if (with_variance) {
        add_plane(p->image, "variance.R", p->vr, pixels);
        add_plane(p->image, "variance.G", p->vg, pixels);
        add_plane(p->image, "variance.B", p->vb, pixels);
    }
    return p->image;
}

static planes A, B;

/* dr_compare_run on the planes as they are now: a view is a copy, so the
 * images of A and B are made again from their planes first (a test changes
 * a plane between two runs). */
static dr_status run(dr_compare_desc *d, dr_compare_report **r, dr_error *err)
{
    if (d->test && d->test == A.image)
        d->test = view(&A, A.with_coverage, A.with_variance);
    if (d->reference && d->reference == B.image)
        d->reference = view(&B, B.with_coverage, B.with_variance);
    return dr_compare_run(d, r, err);
}

static void fill(planes *p, int w, int h, float value)
{
    dr_image_destroy(p->image);
    memset(p, 0, sizeof *p);
    p->w = w;
    p->h = h;
    for (int i = 0; i < w * h; i++) {
        p->r[i] = p->g[i] = p->b[i] = value;
        p->id[i] = -1.0f;
    }
}


static void test_metrics(void)
{
    /* 4×3, reference 1 everywhere but R(0,0) = 2 (the peak), the test equal
     * but for three values: R(1,0) + 0.5, G(2,1) − 0.25, B(3,2) + 1. */
    fill(&A, 4, 3, 1.0f);
    fill(&B, 4, 3, 1.0f);
    A.r[0] = B.r[0] = 2.0f;
    A.r[1] += 0.5f;
    A.g[1 * 4 + 2] -= 0.25f;
    A.b[2 * 4 + 3] += 1.0f;
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, 0, 0);
    d.reference_label = "b";
    d.reference = view(&B, 0, 0);
    d.fail_abs = 0.3;
    d.warn_abs = 0.2;
    dr_compare_report *r = NULL;
    dr_error err;
    if (!th_check(run(&d, &r, &err) == DR_OK, "run: %s", err.message))
        return;
    const dr_compare_stats *s = dr_compare_report_stats(r, 0, DR_COMPARE_MASK_ALL);
    double values = 36.0;
    double mean = (0.5 + 0.25 + 1.0) / values;
    double rmse = sqrt((0.25 + 0.0625 + 1.0) / values);
    /* relative: |b| = 1 at the three values (R(0,0) has no difference) */
    th_check(s->pixels == 12 && s->values == 36, "pixels %zu values %zu", s->pixels, s->values);
    th_measure_le("max_abs - 1", fabs(s->max_abs - 1.0), 0.0);
    th_check(s->max_x == 3 && s->max_y == 2 && strcmp(s->max_channel, "B") == 0,
             "max at (%d,%d) %s, expected (3,2) B", s->max_x, s->max_y, s->max_channel);
    th_measure_le("|mean_abs - 1.75/36|", fabs(s->mean_abs - mean), 1e-16);
    th_measure_le("|rmse - sqrt(1.3125/36)|", fabs(s->rmse - rmse), 1e-16);
    th_measure_le("|peak - 2|", fabs(s->peak - 2.0), 0.0);
    th_measure_le("|psnr - 20 log10(2/rmse)|", fabs(s->psnr - 20.0 * log10(2.0 / rmse)), 1e-12);
    th_measure_le("|mean_rel - 1.75/36|", fabs(s->mean_rel - mean), 1e-16);
    th_check(s->over_fail == 2 && s->over_warn == 3, "over fail %zu (2) warn %zu (3)",
             s->over_fail, s->over_warn);
    th_measure_le("|percent over fail - 200/12|", fabs(s->percent_over_fail - 200.0 / 12.0), 1e-12);
    dr_compare_summary sum;
    dr_compare_report_summary(r, &sum);
    th_check(!sum.has_masks && !sum.has_silhouette && !sum.has_ztest,
             "no coverage / variance: masks %d silhouette %d ztest %d", sum.has_masks,
             sum.has_silhouette, sum.has_ztest);
    th_check(dr_compare_report_passed(r), "finite images without z-test pass");
    dr_compare_report_destroy(r);

    /* relative thresholds: R(1,0) has rel 0.5, G(2,1) 0.25, B(3,2) 1 */
    d.fail_abs = 0.0;
    d.fail_relative = 0.6;
    run(&d, &r, &err);
    s = dr_compare_report_stats(r, 0, DR_COMPARE_MASK_ALL);
    th_check(s->over_fail == 1, "over fail with --failrelative 0.6: %zu (1)", s->over_fail);
    dr_compare_report_destroy(r);
}

/* Square 3×3 at (2..4, 2..4) in 7×7, A = 1 and id = 0 inside, in both:
 * interior 1 (the centre), silhouette 8, background 40. */
static void test_square_masks(void)
{
    fill(&A, 7, 7, 0.5f);
    fill(&B, 7, 7, 0.5f);
    for (int y = 2; y <= 4; y++)
        for (int x = 2; x <= 4; x++) {
            A.a[y * 7 + x] = B.a[y * 7 + x] = 1.0f;
            A.id[y * 7 + x] = B.id[y * 7 + x] = 0.0f;
        }
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, 1, 0);
    d.reference_label = "b";
    d.reference = view(&B, 1, 0);
    dr_compare_report *r = NULL;
    run(&d, &r, NULL);
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    th_check(s.has_masks && s.mask_pixels[DR_COMPARE_MASK_INTERIOR] == 1 &&
                 s.mask_pixels[DR_COMPARE_MASK_SILHOUETTE] == 8 &&
                 s.mask_pixels[DR_COMPARE_MASK_BACKGROUND] == 40,
             "square masks: interior %zu (1) silhouette %zu (8) background %zu (40)",
             s.mask_pixels[2], s.mask_pixels[3], s.mask_pixels[1]);
    dr_compare_report_destroy(r);
    /* A partial-coverage pixel outside the square (A = 0.3, id −1) is
     * silhouette, not background. Two ids meeting make an edge too. */
    B.a[0] = 0.3f;
    A.id[3 * 7 + 3] = 1.0f; /* the centre belongs to another droplet in A */
    run(&d, &r, NULL);
    dr_compare_report_summary(r, &s);
    th_check(s.mask_pixels[2] == 0 && s.mask_pixels[3] == 10 && s.mask_pixels[1] == 39,
             "partial + id edge: interior %zu (0) silhouette %zu (10) background %zu (39)",
             s.mask_pixels[2], s.mask_pixels[3], s.mask_pixels[1]);
    dr_compare_report_destroy(r);
}

static int inside_disk(int x, int y, double cx, double cy, double radius)
{
    double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
    return dx * dx + dy * dy < radius * radius;
}

static void disk(planes *p, double cx, double cy, double radius)
{
    for (int y = 0; y < p->h; y++)
        for (int x = 0; x < p->w; x++) {
            int in = inside_disk(x, y, cx, cy, radius);
            p->a[y * p->w + x] = in ? 1.0f : 0.0f;
            p->id[y * p->w + x] = in ? 0.0f : -1.0f;
        }
}

static void test_disks(void)
{
    /* Same disk in both: the class counts follow from the disk itself. */
    int w = 48, h = 48;
    fill(&A, w, h, 0.25f);
    fill(&B, w, h, 0.25f);
    disk(&A, 24, 24, 12);
    disk(&B, 24, 24, 12);
    size_t inside = 0, interior = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (inside_disk(x, y, 24, 24, 12)) {
                inside++;
                interior += inside_disk(x + 1, y, 24, 24, 12) && inside_disk(x - 1, y, 24, 24, 12) &&
                            inside_disk(x, y + 1, 24, 24, 12) && inside_disk(x, y - 1, 24, 24, 12);
            }
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, 1, 0);
    d.reference_label = "b";
    d.reference = view(&B, 1, 0);
    dr_compare_report *r = NULL;
    run(&d, &r, NULL);
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    printf("disk r=12: %zu inside, %zu interior\n", inside, interior);
    th_check(s.mask_pixels[2] == interior && s.mask_pixels[3] == inside - interior &&
                 s.mask_pixels[1] == (size_t)(w * h) - inside,
             "disk masks: interior %zu (%zu) silhouette %zu (%zu) background %zu (%zu)",
             s.mask_pixels[2], interior, s.mask_pixels[3], inside - interior, s.mask_pixels[1],
             (size_t)(w * h) - inside);
    th_measure_le("same disk: silhouette max px", s.silhouette_max_px, 0.0);
    dr_compare_report_destroy(r);

    /* Radii 10 and 12: the outlines are 2 px apart. */
    disk(&A, 24, 24, 10);
    run(&d, &r, NULL);
    dr_compare_report_summary(r, &s);
    th_measure_le("radii 10 vs 12: |mean deviation - 2| px", fabs(s.silhouette_mean_px - 2.0), 0.5);
    th_measure_le("radii 10 vs 12: |max deviation - 2| px", fabs(s.silhouette_max_px - 2.0), 0.5);
    dr_compare_report_destroy(r);
    /* A shift by 3 px along x: the farthest edge pixel is 3 px off. */
    disk(&A, 27, 24, 12);
    run(&d, &r, NULL);
    dr_compare_report_summary(r, &s);
    th_measure_le("shift 3 px: |max deviation - 3| px", fabs(s.silhouette_max_px - 3.0), 0.5);
    dr_compare_report_destroy(r);
}

static void test_nonfinite_and_errors(void)
{
    fill(&A, 4, 3, 1.0f);
    fill(&B, 4, 3, 1.0f);
    A.r[1 * 4 + 2] = NAN;
    B.g[2 * 4 + 3] = INFINITY;
    dr_compare_desc d = {0};
    d.test_label = "a.exr";
    d.test = view(&A, 0, 0);
    d.reference_label = "b.exr";
    d.reference = view(&B, 0, 0);
    d.fail_abs = 1e30;
    dr_compare_report *r = NULL;
    dr_error err;
    th_check(run(&d, &r, &err) == DR_OK, "NaN is reported, not an error");
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    th_check(s.nonfinite == 2 && s.nonfinite_x == 2 && s.nonfinite_y == 1 &&
                 strcmp(s.nonfinite_channel, "R") == 0 && strcmp(s.nonfinite_image, "a.exr") == 0,
             "NaN/Inf: count %zu (2), first at (%d,%d) %s in %s", s.nonfinite, s.nonfinite_x,
             s.nonfinite_y, s.nonfinite_channel, s.nonfinite_image);
    th_check(!dr_compare_report_passed(r), "NaN/Inf fails the report");
    th_check(isnan(dr_compare_report_beauty_error(r)[1 * 4 + 2]), "NaN in the error map");
    dr_compare_report_destroy(r);

    fill(&B, 3, 4, 1.0f);
    d.reference_label = "b.exr";
    d.reference = view(&B, 0, 0);
    th_check(run(&d, &r, &err) == DR_ERR_INVALID && !r, "size mismatch is an error");
    printf("size mismatch: %s\n", err.message);
    th_check(strstr(err.message, "a.exr") && strstr(err.message, "b.exr") &&
                 strstr(err.message, "4x3") && strstr(err.message, "3x4"),
             "size message names both files and sizes: %s", err.message);

    fill(&B, 4, 3, 1.0f);
    d.reference_label = "b.exr";
    d.reference = view(&B, 0, 0);
    const char *need[1] = {"front_diffuse"};
    d.required_layers = need;
    d.required_layer_count = 1;
    th_check(run(&d, &r, &err) == DR_ERR_INVALID, "missing layer is an error");
    printf("missing layer: %s\n", err.message);
    th_check(strstr(err.message, "front_diffuse") && strstr(err.message, "a.exr") &&
                 strstr(err.message, "b.exr"),
             "missing-layer message names the layer and files: %s", err.message);
}

static double gaussian(th_rng *rng)
{
    double u1 = th_uniform(rng), u2 = th_uniform(rng);
    return sqrt(-2.0 * log(1.0 - u1)) * cos(6.283185307179586 * u2);
}

static void test_ztest(void)
{
    int w = 64, h = 64;
    double sigma2 = 0.01; /* variance of each pixel mean */
    fill(&A, w, h, 0.0f);
    fill(&B, w, h, 0.0f);
    th_rng rng = th_rng_seeded(7);
    float *ca[3] = {A.r, A.g, A.b}, *cb[3] = {B.r, B.g, B.b};
    float *va[3] = {A.vr, A.vg, A.vb}, *vb[3] = {B.vr, B.vg, B.vb};
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < w * h; i++) {
            ca[c][i] = (float)(0.5 + sqrt(sigma2) * gaussian(&rng));
            cb[c][i] = (float)(0.5 + sqrt(sigma2) * gaussian(&rng));
            va[c][i] = vb[c][i] = (float)sigma2;
        }
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, 0, 1);
    d.reference_label = "b";
    d.reference = view(&B, 0, 1);
    dr_compare_report *r = NULL;
    run(&d, &r, NULL);
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    double alpha_value = 1.0 - pow(1.0 - 0.01, 1.0 / (3.0 * w * h));
    th_check(s.has_ztest && s.ztest_test_variance, "z-test runs with both variances");
    th_measure_le("Sidak alpha per value, relative error",
                  fabs(s.alpha_value - alpha_value) / alpha_value, 1e-9);
    th_measure_le("equal means: rejected values", (double)s.ztest_rejected, 0.0);
    th_check(s.ztest_fraction_passing == 1.0 && dr_compare_report_passed(r),
             "equal means: all pixels pass (%.6f)", s.ztest_fraction_passing);
    dr_compare_report_destroy(r);
    /* One pixel shifted by 10 standard deviations of a − b fails it. */
    A.g[5 * w + 9] += (float)(10.0 * sqrt(2.0 * sigma2));
    run(&d, &r, NULL);
    dr_compare_report_summary(r, &s);
    th_check(s.ztest_rejected >= 1 && !dr_compare_report_passed(r) && s.ztest_worst_x == 9 &&
                 s.ztest_worst_y == 5,
             "shifted pixel: rejected %zu, worst (%d,%d) expected (9,5)", s.ztest_rejected,
             s.ztest_worst_x, s.ztest_worst_y);
    th_measure_le("shifted pixel: fraction passing <= 1 - 1/N", s.ztest_fraction_passing,
                  1.0 - 1.0 / (w * h) + 1e-12);
    dr_compare_report_destroy(r);
    /* The whole image shifted by 0.2 (2 σ of a pixel): most pixels reject. */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < w * h; i++)
            ca[c][i] = cb[c][i] + 0.8f;
    run(&d, &r, NULL);
    dr_compare_report_summary(r, &s);
    th_measure_le("shifted image: fraction passing", s.ztest_fraction_passing, 0.0);
    dr_compare_report_destroy(r);
}

static double srgb_to_linear(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static void test_heatmap(void)
{
    fill(&A, 20, 10, 1.0f);
    fill(&B, 20, 10, 1.0f);
    A.r[3 * 20 + 7] += 0.5f; /* the max error: the top colour of viridis */
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, 0, 0);
    d.reference_label = "b";
    d.reference = view(&B, 0, 0);
    dr_compare_report *r = NULL;
    run(&d, &r, NULL);
    char folder[] = "/tmp/test_compare_heatmap_XXXXXX", path[64];
    if (!th_check(mkdtemp(folder) != NULL, "mkdtemp"))
        return;
    snprintf(path, sizeof path, "%s/heat.png", folder);
    dr_error err;
    th_check(dr_compare_write_heatmap(r, path, &err) == DR_OK, "heatmap: %s", err.message);
    dr_float_image img = {0};
    int scale, ow, oh;
    dr_compare_heatmap_size(20, 10, &scale, &ow, &oh);
    if (th_check(dr_image_read_linear(path, &img, &err) == DR_OK, "read heatmap: %s", err.message)) {
        th_check(img.width == ow && img.height == oh && ow == 200 && oh == 10 * 10 + 28,
                 "heatmap size %dx%d, expected %dx%d (200x128)", img.width, img.height, ow, oh);
        /* max-error pixel (7,3) scaled by 10, centre of its block */
        const float *hot = img.rgb + 3 * ((size_t)(3 * 10 + 5) * (size_t)ow + (7 * 10 + 5));
        const float *cold = img.rgb + 3 * ((size_t)5 * (size_t)ow + 5);
        double dhot = fabs((double)hot[0] - srgb_to_linear(253 / 255.0)) +
                      fabs((double)hot[1] - srgb_to_linear(231 / 255.0)) +
                      fabs((double)hot[2] - srgb_to_linear(37 / 255.0));
        double dcold = fabs((double)cold[0] - srgb_to_linear(68 / 255.0)) +
                       fabs((double)cold[1] - srgb_to_linear(1 / 255.0)) +
                       fabs((double)cold[2] - srgb_to_linear(84 / 255.0));
        th_measure_le("heatmap max pixel vs viridis(1) (linear L1)", dhot, 0.01);
        th_measure_le("heatmap zero pixel vs viridis(0) (linear L1)", dcold, 0.01);
        /* Every pixel of the image area takes its source pixel's colour:
         * the 10 x 10 block of (7,3) the hot one, all others the cold one. */
        double block_dev = 0.0;
        for (int y = 0; y < 10 * 10; y++)
            for (int x = 0; x < ow; x++) {
                const float *want = x / 10 == 7 && y / 10 == 3 ? hot : cold;
                const float *px = img.rgb + 3 * ((size_t)y * (size_t)ow + (size_t)x);
                for (int c = 0; c < 3; c++)
                    block_dev = fmax(block_dev, fabs((double)px[c] - (double)want[c]));
            }
        th_measure_le("heatmap: max deviation of a pixel from its block's colour", block_dev,
                      0.0);
        /* legend: the bar's right end is viridis(1) too */
        const float *bar = img.rgb + 3 * ((size_t)(100 + 8) * (size_t)ow + (size_t)(ow - 5));
        double dbar = fabs((double)bar[0] - srgb_to_linear(253 / 255.0)) +
                      fabs((double)bar[2] - srgb_to_linear(37 / 255.0));
        th_measure_le("legend bar right end vs viridis(1)", dbar, 0.01);
        dr_float_image_free(&img);
    }
    unlink(path);
    rmdir(folder);
    dr_compare_report_destroy(r);
}

/* The known layers are those of docs/model.md §9, §11, §13, written out
 * here. */
static void test_known_layers(void)
{
    static const char *const doc[] = {"beauty",         "front_diffuse",  "front_specular",
                                      "back_diffuse",   "back_specular",  "env_reflection",
                                      "env_refraction", "background",     "environment",
                                      "reflected",      "transmitted",    "internal_1",
                                      "internal_2plus", "multi_droplet",  "opaque_direct",
                                      "opaque_indirect", "depth",         "normal"};
    size_t n = sizeof doc / sizeof doc[0];
    th_check(dr_compare_known_layer_count() == n, "known layers: %zu (%zu)",
             dr_compare_known_layer_count(), n);
    for (size_t i = 0; i < n; i++) {
        const char *name = dr_compare_known_layer_name(i);
        th_check(name && strcmp(name, doc[i]) == 0, "known layer %zu: %s (%s)", i,
                 name ? name : "NULL", doc[i]);
        th_check(dr_compare_layer_is_known(doc[i]), "%s is known", doc[i]);
    }
    th_check(dr_compare_known_layer_name(n) == NULL, "known layer %zu out of range: NULL", n);
    static const char *const not_layers[] = {"frnt", "", "Beauty", "beauty.R", "id", "A",
                                             "variance"};
    for (size_t i = 0; i < sizeof not_layers / sizeof not_layers[0]; i++)
        th_check(!dr_compare_layer_is_known(not_layers[i]), "'%s' is not a known layer",
                 not_layers[i]);
    th_check(!dr_compare_layer_is_known(NULL), "NULL is not a known layer");
}

int main(void)
{
    test_known_layers();
    test_metrics();
    test_square_masks();
    test_disks();
    test_nonfinite_and_errors();
    test_ztest();
    test_heatmap();
    dr_image_destroy(A.image);
    dr_image_destroy(B.image);
    return th_finish("test_compare_metrics");
}
