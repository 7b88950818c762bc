/* ztest.c — per-value z-test against the reference's variance of the pixel
 * mean, Šidák-corrected for the number of values (as Mitsuba 3's render
 * tests). */
#include <math.h>
#include <stdlib.h>

#include "compare_internal.h"

void compare_ztest(const compare_image *test,
                   const compare_image *reference, double alpha,
                   dr_compare_summary *s)
{
    static const char *const value_names[3] = {"R", "G", "B"};
    static const char *const var_names[3] = {"variance.R", "variance.G", "variance.B"};
    const float *a[3], *b[3], *va[3], *vb[3];
    int test_has_variance = 1;
    for (int c = 0; c < 3; c++) {
        a[c] = compare_channel(test, value_names[c]);
        b[c] = compare_channel(reference, value_names[c]);
        vb[c] = compare_channel(reference, var_names[c]);
        va[c] = compare_channel(test, var_names[c]);
        if (!a[c] || !b[c] || !vb[c])
            return;
        if (!va[c])
            test_has_variance = 0;
    }
    size_t n = (size_t)reference->width * (size_t)reference->height;
    s->has_ztest = 1;
    s->ztest_test_variance = test_has_variance;
    s->ztest_values = 3 * n;
    /* 1 − (1 − α)^(1/N) without cancellation. */
    s->alpha_value = -expm1(log1p(-alpha) / (double)s->ztest_values);
    s->ztest_min_p = 1.0;
    s->ztest_worst_x = s->ztest_worst_y = -1;
    for (size_t p = 0; p < n; p++) {
        int pixel_ok = 1;
        for (int c = 0; c < 3; c++) {
            double diff = (double)a[c][p] - (double)b[c][p];
            double var = (double)vb[c][p] + (test_has_variance ? (double)va[c][p] : 0.0);
            double pvalue;
            if (!isfinite(diff) || !isfinite(var))
                pvalue = 0.0;
            else if (var > 0.0)
                pvalue = erfc(fabs(diff) / sqrt(2.0 * var));
            else
                pvalue = diff == 0.0 ? 1.0 : 0.0;
            if (pvalue < s->ztest_min_p || s->ztest_worst_x < 0) {
                if (pvalue < s->ztest_min_p)
                    s->ztest_min_p = pvalue;
                s->ztest_worst_x = (int)(p % (size_t)reference->width);
                s->ztest_worst_y = (int)(p / (size_t)reference->width);
            }
            if (pvalue < s->alpha_value) {
                s->ztest_rejected++;
                pixel_ok = 0;
            }
        }
        s->ztest_pixels_passing += (size_t)pixel_ok;
    }
    s->ztest_fraction_passing = n ? (double)s->ztest_pixels_passing / (double)n : 1.0;
}
