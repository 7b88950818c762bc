/* silhouette.c — how far the droplet outlines of the two images are apart,
 * in pixels: the symmetric edge-to-edge distance through an exact
 * Euclidean distance transform. */
#include <math.h>
#include <stdlib.h>

#include "compare_internal.h"

/* Coverage A > 0.5, or a droplet id ≥ 0 when the image has no A. */
static int coverage_mask(const compare_image *image, unsigned char *mask)
{
    const float *alpha = compare_channel(image, "A");
    const float *id = compare_channel(image, "id.id");
    if (!alpha && !id)
        return 0;
    size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t p = 0; p < n; p++)
        mask[p] = alpha ? alpha[p] > 0.5f : id[p] >= 0.0f;
    return 1;
}

/* Edge pixels: covered, with an uncovered 4-neighbour inside the image. */
static size_t mark_edges(const unsigned char *mask, int w, int h,
                         unsigned char *edge)
{
    size_t count = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * (size_t)w + (size_t)x;
            int e = 0;
            if (mask[p])
                e = (x > 0 && !mask[p - 1]) || (x + 1 < w && !mask[p + 1]) ||
                    (y > 0 && !mask[p - (size_t)w]) ||
                    (y + 1 < h && !mask[p + (size_t)w]);
            edge[p] = (unsigned char)e;
            count += (size_t)e;
        }
    return count;
}

/* Adds the distances from each edge pixel of `from` to the nearest of
 * `to_distance` (a squared EDT). */
static void accumulate(const unsigned char *from, const double *to_distance,
                       size_t n, double *max, double *sum)
{
    for (size_t p = 0; p < n; p++)
        if (from[p]) {
            double d = sqrt(to_distance[p]);
            if (d > *max)
                *max = d;
            *sum += d;
        }
}

dr_status compare_silhouette(const compare_image *test,
                             const compare_image *reference,
                             dr_compare_summary *s, dr_error *err)
{
    int w = reference->width, h = reference->height;
    size_t n = (size_t)w * (size_t)h;
    unsigned char *mask = malloc(n), *edge_t = malloc(n), *edge_r = malloc(n);
    double *dist_t = malloc(sizeof(double) * n), *dist_r = malloc(sizeof(double) * n);
    dr_status st = DR_OK;
    if (!mask || !edge_t || !edge_r || !dist_t || !dist_r) {
        st = dr_error_set(err, DR_ERR_NOMEM, "out of memory for the silhouette masks");
        goto done;
    }
    if (!coverage_mask(test, mask))
        goto done;
    s->edge_pixels_test = mark_edges(mask, w, h, edge_t);
    if (!coverage_mask(reference, mask)) {
        s->edge_pixels_test = 0;
        goto done;
    }
    s->edge_pixels_reference = mark_edges(mask, w, h, edge_r);
    s->has_silhouette = 1;
    if (s->edge_pixels_test == 0 || s->edge_pixels_reference == 0) {
        /* Outlines in one image only are infinitely far off; none at all
         * agree. */
        double none = s->edge_pixels_test + s->edge_pixels_reference ? HUGE_VAL : 0.0;
        s->silhouette_max_px = s->silhouette_mean_px = none;
        goto done;
    }
    if (!compare_edt(edge_t, w, h, dist_t) || !compare_edt(edge_r, w, h, dist_r)) {
        st = dr_error_set(err, DR_ERR_NOMEM, "out of memory for the distance transform");
        goto done;
    }
    double max = 0.0, sum = 0.0;
    accumulate(edge_t, dist_r, n, &max, &sum);
    accumulate(edge_r, dist_t, n, &max, &sum);
    s->silhouette_max_px = max;
    s->silhouette_mean_px = sum / (double)(s->edge_pixels_test + s->edge_pixels_reference);
done:
    free(mask), free(edge_t), free(edge_r), free(dist_t), free(dist_r);
    return st;
}
