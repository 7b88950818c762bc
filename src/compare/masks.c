/* masks.c — background / interior / silhouette pixel classes.
 *
 * Each image gets a coverage label per pixel: the droplet id where id.id ≥
 * 0, "some droplet" (−2) where the id is −1 but part of the pixel is covered
 * (A > 0: an anti-aliased edge pixel whose centre misses), "none" (−1)
 * otherwise. A pixel is on an edge when a 4-neighbour's label differs or its
 * own coverage is partial. Neighbours outside the image do not count: the
 * image border is no silhouette.
 */
#include <math.h>
#include <stdlib.h>

#include "compare_internal.h"

enum { LABEL_NONE = -1, LABEL_SOME = -2 };

static long coverage_label(const float *id, const float *alpha, size_t p)
{
    if (id && id[p] >= 0.0f)
        return (long)id[p];
    if (alpha && alpha[p] > 0.0f)
        return LABEL_SOME;
    return LABEL_NONE;
}

static int on_edge(const float *id, const float *alpha, int w, int h, int x,
                   int y)
{
    size_t p = (size_t)y * (size_t)w + (size_t)x;
    if (alpha && alpha[p] > 0.0f && alpha[p] < 1.0f)
        return 1;
    long here = coverage_label(id, alpha, p);
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; k++) {
        int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h)
            continue;
        if (coverage_label(id, alpha, (size_t)ny * (size_t)w + (size_t)nx) != here)
            return 1;
    }
    return 0;
}

int compare_build_masks(const compare_image *test,
                        const compare_image *reference,
                        unsigned char *classes)
{
    const float *id_t = compare_channel(test, "id.id");
    const float *a_t = compare_channel(test, "A");
    const float *id_r = compare_channel(reference, "id.id");
    const float *a_r = compare_channel(reference, "A");
    if ((!id_t && !a_t) || (!id_r && !a_r))
        return 0;
    int w = reference->width, h = reference->height;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * (size_t)w + (size_t)x;
            int in_t = coverage_label(id_t, a_t, p) != LABEL_NONE;
            int in_r = coverage_label(id_r, a_r, p) != LABEL_NONE;
            compare_pixel_class c;
            if (!in_t && !in_r)
                c = COMPARE_CLASS_BACKGROUND;
            else if (in_t && in_r && !on_edge(id_t, a_t, w, h, x, y) &&
                     !on_edge(id_r, a_r, w, h, x, y))
                c = COMPARE_CLASS_INTERIOR;
            else
                c = COMPARE_CLASS_SILHOUETTE;
            classes[p] = (unsigned char)c;
        }
    return 1;
}
