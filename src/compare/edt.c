/* edt.c — exact squared Euclidean distance transform of a binary image
 * (Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions",
 * 2012): one 1-D lower-envelope pass per column, then per row. */
#include <math.h>
#include <stdlib.h>

#include "compare_internal.h"

/* f: n samples (HUGE_VAL = no feature); d: the transform of f. */
static void edt_1d(const double *f, int n, double *d, int *v, double *z)
{
    int k = -1;
    for (int q = 0; q < n; q++) {
        if (f[q] == HUGE_VAL)
            continue;
        for (;;) {
            if (k < 0) {
                k = 0;
                v[0] = q;
                z[0] = -HUGE_VAL;
                z[1] = HUGE_VAL;
                break;
            }
            int r = v[k];
            double s = ((f[q] + (double)q * q) - (f[r] + (double)r * r)) /
                       (2.0 * (double)(q - r));
            if (s <= z[k]) {
                k--;
                continue;
            }
            k++;
            v[k] = q;
            z[k] = s;
            z[k + 1] = HUGE_VAL;
            break;
        }
    }
    if (k < 0) {
        for (int q = 0; q < n; q++)
            d[q] = HUGE_VAL;
        return;
    }
    int j = 0;
    for (int q = 0; q < n; q++) {
        while (z[j + 1] < (double)q)
            j++;
        double dq = (double)(q - v[j]);
        d[q] = dq * dq + f[v[j]];
    }
}

int compare_edt(const unsigned char *feature, int width, int height,
                double *out)
{
    int n = width > height ? width : height;
    /* Zeroed so no sample is ever read before it is written, even for an
     * empty row. */
    double *f = calloc((size_t)n, sizeof(double));
    double *d = calloc((size_t)n, sizeof(double));
    double *z = calloc((size_t)n + 1, sizeof(double));
    int *v = calloc((size_t)n, sizeof(int));
    if (!f || !d || !z || !v) {
        free(f), free(d), free(z), free(v);
        return 0;
    }
    for (int x = 0; x < width; x++) {
        for (int y = 0; y < height; y++)
            f[y] = feature[(size_t)y * (size_t)width + (size_t)x] ? 0.0 : HUGE_VAL;
        edt_1d(f, height, d, v, z);
        for (int y = 0; y < height; y++)
            out[(size_t)y * (size_t)width + (size_t)x] = d[y];
    }
    for (int y = 0; y < height; y++) {
        double *row = out + (size_t)y * (size_t)width;
        for (int x = 0; x < width; x++)
            f[x] = row[x];
        edt_1d(f, width, d, v, z);
        for (int x = 0; x < width; x++)
            row[x] = d[x];
    }
    free(f), free(d), free(z), free(v);
    return 1;
}
