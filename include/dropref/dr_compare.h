/* dr_compare.h — comparing a layered image against a reference.
 *
 * The test image (A) is compared with the reference (B) layer by layer
 * (beauty R,G,B; every term layer <term>.R/G/B and every path-class layer
 * of the physical backend present in both; depth.Z; normal.X/Y/Z —
 * docs/model.md §9, §11, §13), each layer separately over four
 * pixel masks:
 *   all         every pixel;
 *   background  no droplet in either image (id.id = −1 and A = 0 in both);
 *   interior    a droplet in both, and in neither image does the pixel lie
 *               on a coverage edge;
 *   silhouette  the rest: pixels covered in one image only, and pixels on a
 *               coverage edge of either image.
 * A pixel lies on a coverage edge when one of its 4-neighbours carries a
 * different coverage label (the droplet id, or "no droplet"), or when its
 * own coverage is partial (0 < A < 1). The masks need id.id or A in both
 * images; without them only "all" is measured.
 *
 * Metrics over the values (pixel × channel) of a layer inside a mask:
 *   max_abs   max |a − b| (and where);
 *   mean_abs  mean |a − b|;
 *   rmse      sqrt(mean (a − b)²);
 *   psnr      10 log10(peak² / rmse²), peak = max |b| over the whole layer
 *             of the reference (every pixel, every channel); +inf when
 *             rmse = 0;
 *   mean_rel  mean |a − b| / max(|b|, epsilon);
 *   over      pixels where some channel is over the threshold: |a − b| >
 *             abs and (relative = 0 or |a − b| / max(|b|, epsilon) >
 *             relative), as OpenImageIO's idiff --fail / --failrelative;
 *             counted for the fail and for the warn thresholds.
 *
 * Silhouette deviation: the coverage masks A > 0.5 (id.id ≥ 0 without A)
 * of both images; for each edge pixel (covered, with an uncovered
 * 4-neighbour) of one image, the exact Euclidean distance in pixels to the
 * nearest edge pixel of the other; max and mean over both directions.
 *
 * z-test (where the reference has variance.R/G/B): per value z = (a − b) /
 * sqrt(var_a + var_b) (var_a = 0 when the test has no variance layer), the
 * two-sided p = erfc(|z| / √2); a value is rejected when p < α_value =
 * 1 − (1 − α)^(1/N) (Šidák, N = number of values tested). Where var_a +
 * var_b = 0 a value passes only when a = b. A pixel passes when its three
 * channels do.
 *
 * NaN or Inf in any channel read from either image is counted (with the
 * first place found) and makes dr_compare_report_passed() false; those
 * values are left out of the metrics.
 */
#ifndef DROPREF_DR_COMPARE_H
#define DROPREF_DR_COMPARE_H

#include <stddef.h>

#include "dropref/dr_error.h"
#include "dropref/dr_image.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_compare_mask {
    DR_COMPARE_MASK_ALL = 0,
    DR_COMPARE_MASK_BACKGROUND = 1,
    DR_COMPARE_MASK_INTERIOR = 2,
    DR_COMPARE_MASK_SILHOUETTE = 3,
    DR_COMPARE_MASK_COUNT = 4
} dr_compare_mask;

/* "all", "background", "interior", "silhouette"; "?" out of range. */
const char *dr_compare_mask_name(dr_compare_mask mask);
/* The mask named `name`, or -1. */
int dr_compare_mask_find(const char *name);

/* The layers a comparison knows, beauty first: "beauty", the term layers
 * ("front_diffuse", ..., "background"), the path classes ("environment",
 * ..., "opaque_indirect"), "depth", "normal". The names a
 * caller may pass as required_layers; NULL when out of range. */
size_t dr_compare_known_layer_count(void);
const char *dr_compare_known_layer_name(size_t index);
/* 1 when `name` is one of the known layers. */
int dr_compare_layer_is_known(const char *name);

/* Zero fields: thresholds 0 (any difference counts as over), epsilon 1e-3,
 * alpha 0.01. */
typedef struct dr_compare_desc {
    const dr_image *test;      /* A: a render (dr_render) or a file (dr_image_read_exr) */
    const dr_image *reference; /* B, of the same size */
    /* What names each image in messages (its file name); NULL: "test image",
     * "reference image". */
    const char *test_label, *reference_label;
    double fail_abs, fail_relative;
    double warn_abs, warn_relative;
    double epsilon; /* floor of the relative error's denominator */
    double alpha;   /* z-test family-wise significance, in (0, 1) */
    /* Layers that must be present in both (an error otherwise), e.g. the
     * ones the caller will hold to thresholds; may be NULL. "beauty" always
     * must be. */
    const char *const *required_layers;
    size_t required_layer_count;
} dr_compare_desc;

typedef struct dr_compare_stats {
    size_t pixels; /* in the mask */
    size_t values; /* finite value pairs measured */
    double max_abs;
    int max_x, max_y;       /* where max_abs is (first found); −1 if none */
    const char *max_channel; /* its channel name; "" if none */
    double mean_abs, rmse, psnr, peak, mean_rel;
    size_t over_fail, over_warn;               /* pixels */
    double percent_over_fail, percent_over_warn; /* of `pixels`; 0 if none */
} dr_compare_stats;

typedef struct dr_compare_summary {
    int width, height;
    double fail_abs, fail_relative, warn_abs, warn_relative, epsilon, alpha;
    int has_masks;
    size_t mask_pixels[DR_COMPARE_MASK_COUNT];
    /* NaN / Inf */
    size_t nonfinite;
    int nonfinite_x, nonfinite_y;  /* first found; −1 if none */
    const char *nonfinite_channel; /* "" if none */
    const char *nonfinite_image;   /* the label of the image; "" if none */
    /* silhouette deviation (has_silhouette: coverage known in both) */
    int has_silhouette;
    size_t edge_pixels_test, edge_pixels_reference;
    double silhouette_max_px, silhouette_mean_px; /* +inf: edges in one only */
    /* z-test (has_ztest: the reference has variance.R/G/B) */
    int has_ztest, ztest_test_variance;
    double alpha_value;      /* the Šidák-corrected per-value level */
    size_t ztest_values, ztest_rejected, ztest_pixels_passing;
    double ztest_fraction_passing; /* of all pixels */
    double ztest_min_p;
    int ztest_worst_x, ztest_worst_y;
} dr_compare_summary;

typedef struct dr_compare_report dr_compare_report;

/* Measures everything above. Fails (DR_ERR_INVALID) when the sizes differ
 * or a required layer is missing from either image, naming both labels and
 * the sizes / the layer. NaN / Inf is not an error here: it is reported and
 * fails the report. */
dr_status dr_compare_run(const dr_compare_desc *desc, dr_compare_report **out,
                         dr_error *err);
void dr_compare_report_destroy(dr_compare_report *report);

void dr_compare_report_summary(const dr_compare_report *report,
                               dr_compare_summary *out);
/* The layers measured, beauty first; NULL / −1 when absent. */
size_t dr_compare_report_layer_count(const dr_compare_report *report);
const char *dr_compare_report_layer_name(const dr_compare_report *report,
                                         size_t index);
int dr_compare_report_find_layer(const dr_compare_report *report,
                                 const char *name);
/* NULL when out of range. With no masks only DR_COMPARE_MASK_ALL is filled
 * (the others have pixels = 0). */
const dr_compare_stats *dr_compare_report_stats(
    const dr_compare_report *report, size_t layer, dr_compare_mask mask);
/* Known layers present in one image only ("front_diffuse"), with the label
 * of the image that has it. */
size_t dr_compare_report_missing_count(const dr_compare_report *report);
const char *dr_compare_report_missing_layer(const dr_compare_report *report,
                                            size_t index,
                                            const char **present_in);
/* No NaN/Inf and, where measured, no z-test rejection. Thresholds on the
 * metrics are the caller's to apply. */
int dr_compare_report_passed(const dr_compare_report *report);

/* Per-pixel beauty abs error: max over R,G,B of |a − b| (NaN where a value
 * is not finite); width*height values, row 0 top. */
const double *dr_compare_report_beauty_error(const dr_compare_report *report);

/* Writes a false-colour PNG of the beauty abs error: viridis (9 stops,
 * interpolated in sRGB) on a log10 scale over [max·1e-4, max] (values below
 * the low end take the first colour; NaN is drawn magenta), the image scaled
 * up by an integer factor to at least 192 px wide, with a legend strip below:
 * the colour bar, tick marks at each decade and the low and high ends
 * written as numbers. The output is (width·s) × (height·s + 28). Written
 * through dr_png_write_preview (temporary file + rename). */
dr_status dr_compare_write_heatmap(const dr_compare_report *report,
                                   const char *path, dr_error *err);
/* The integer up-scaling and size dr_compare_write_heatmap uses. */
void dr_compare_heatmap_size(int width, int height, int *scale,
                             int *out_width, int *out_height);

#ifdef __cplusplus
}
#endif
#endif
