/* compare_internal.h — what the files of the compare layer share. */
#ifndef DROPREF_COMPARE_INTERNAL_H
#define DROPREF_COMPARE_INTERNAL_H

#include <stddef.h>

#include "dropref/dr_compare.h"

/* The layers the comparison knows (docs/model.md §9, §11), beauty first. */
typedef struct compare_layer_def {
    const char *name;
    const char *channels[3]; /* full channel names */
    int channel_count;
} compare_layer_def;

extern const compare_layer_def compare_layer_defs[];
extern const size_t compare_layer_def_count;

enum { COMPARE_MAX_LAYERS = 24, COMPARE_MAX_MISSING = 24 };

/* Pixel classes of the masks (besides "all"). */
typedef enum compare_pixel_class {
    COMPARE_CLASS_BACKGROUND = 1,
    COMPARE_CLASS_INTERIOR = 2,
    COMPARE_CLASS_SILHOUETTE = 3
} compare_pixel_class;

struct dr_compare_report {
    dr_compare_summary summary;
    size_t layer_count;
    const compare_layer_def *layers[COMPARE_MAX_LAYERS];
    dr_compare_stats stats[COMPARE_MAX_LAYERS][DR_COMPARE_MASK_COUNT];
    size_t missing_count;
    const char *missing[COMPARE_MAX_MISSING];
    const char *missing_in[COMPARE_MAX_MISSING];
    double *beauty_error; /* width*height */
};

/* An image as the comparison sees it: its label for messages and its size. */
typedef struct compare_image {
    const char *label;
    int width, height;
    const dr_image *image;
} compare_image;

/* The public desc with its defaults filled and its images viewed. */
typedef struct compare_desc {
    compare_image test, reference;
    double fail_abs, fail_relative, warn_abs, warn_relative, epsilon, alpha;
    const char *const *required_layers;
    size_t required_layer_count;
} compare_desc;

/* The view of image, labelled `label` (NULL or empty: fallback). */
compare_image compare_view(const dr_image *image, const char *label, const char *fallback);

/* The plane of `name` or NULL. */
const float *compare_channel(const compare_image *image, const char *name);

/* Fills classes[width*height] with compare_pixel_class values; returns 0
 * when neither id.id nor A exists in both images (no masks). */
int compare_build_masks(const compare_image *test,
                        const compare_image *reference,
                        unsigned char *classes);

/* Silhouette deviation into the summary; returns DR_ERR_NOMEM on lack of
 * memory, DR_OK otherwise (has_silhouette = 0 without coverage). */
dr_status compare_silhouette(const compare_image *test,
                             const compare_image *reference,
                             dr_compare_summary *summary, dr_error *err);

/* The z-test into the summary (has_ztest = 0 without reference variance). */
void compare_ztest(const compare_image *test,
                   const compare_image *reference, double alpha,
                   dr_compare_summary *summary);

/* Squared Euclidean distance transform (Felzenszwalb & Huttenlocher):
 * out[p] = min over feature pixels q of |p − q|², HUGE_VAL with no
 * feature. feature has width*height flags. Returns 0 on lack of memory. */
int compare_edt(const unsigned char *feature, int width, int height,
                double *out);

#endif
