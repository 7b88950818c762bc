/* physical_test_util.h — rendering a JSON scene with the physical backend
 * in a test, and the checks every physical test makes. */
#ifndef DROPREF_TEST_PHYSICAL_UTIL_H
#define DROPREF_TEST_PHYSICAL_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dropref/dr_physical.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "harness.h"

static inline dr_scene *pt_scene(const char *json)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (dr_scene_from_string(json, "test-scene", NULL, NULL, &scene, &err) != DR_OK) {
        printf("FAIL: scene rejected: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return scene;
}

/* Renders with `backend` and its options (may be NULL); spp 0 = the
 * scene's; stats may be NULL. Exits the test on failure (a broken set-up is
 * not a measurement). */
static inline dr_image *pt_render_stats(const dr_scene *scene, const char *backend,
                                                const char *options, uint32_t spp, uint64_t seed,
                                                int threads, dr_stats *stats)
{
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = backend;
    desc.options = options;
    desc.stats = stats;
    desc.spp = spp;
    desc.override_seed = 1;
    desc.seed = seed;
    desc.threads = threads;
    dr_image *r = NULL;
    dr_error err;
    if (dr_render(&desc, &r, &err) != DR_OK) {
        printf("FAIL: render failed: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return r;
}

static inline dr_image *pt_render(const dr_scene *scene, const char *backend,
                                          const char *options, uint32_t spp, uint64_t seed,
                                          int threads)
{
    return pt_render_stats(scene, backend, options, spp, seed, threads, NULL);
}

static inline const float *pt_channel(const dr_image *r, const char *name)
{
    const float *c = dr_image_channel(r, name);
    if (!c) {
        printf("FAIL: no channel %s\n", name);
        exit(EXIT_FAILURE);
    }
    return c;
}

/* max over pixels and channels of |Σ classes − beauty| / (1 + |beauty|):
 * the class layers partition the paths, so they must sum to beauty (to
 * the rounding of the floats they are stored in). */
static inline double pt_class_sum_error(const dr_image *r)
{
    static const char *const ch[3] = {"R", "G", "B"};
    size_t n = (size_t)dr_image_width(r) * dr_image_height(r);
    double worst = 0;
    for (int c = 0; c < 3; c++) {
        const float *b = pt_channel(r, ch[c]);
        const float *cls[DR_PATH_CLASS_COUNT];
        char name[64];
        for (int k = 0; k < DR_PATH_CLASS_COUNT; k++) {
            snprintf(name, sizeof name, "%s.%s", dr_path_class_name(k), ch[c]);
            cls[k] = pt_channel(r, name);
        }
        for (size_t p = 0; p < n; p++) {
            double s = 0;
            for (int k = 0; k < DR_PATH_CLASS_COUNT; k++)
                s += (double)cls[k][p];
            worst = fmax(worst, fabs(s - (double)b[p]) / (1.0 + fabs((double)b[p])));
        }
    }
    return worst;
}

/* The z-scores of an image's beauty against per-pixel expected values
 * (want[3 p + c]) with the image's own variance layer: max |z| and the
 * count of values tested. Values whose variance is 0 must match exactly
 * (to `exact_tol`), else they count as |z| = inf. */
static inline double pt_max_z(const dr_image *r, const double *want, const int *mask,
                              double exact_tol, size_t *tested)
{
    static const char *const ch[3] = {"R", "G", "B"};
    static const char *const var[3] = {"variance.R", "variance.G", "variance.B"};
    size_t n = (size_t)dr_image_width(r) * dr_image_height(r);
    double worst = 0;
    *tested = 0;
    for (int c = 0; c < 3; c++) {
        const float *b = pt_channel(r, ch[c]);
        const float *v = pt_channel(r, var[c]);
        for (size_t p = 0; p < n; p++) {
            if (mask && !mask[p])
                continue;
            double d = (double)b[p] - want[3 * p + (size_t)c];
            double z = v[p] > 0.0f ? fabs(d) / sqrt((double)v[p] + 1e-14 * want[3 * p + (size_t)c] *
                                                                     want[3 * p + (size_t)c])
                                : (fabs(d) <= exact_tol ? 0 : HUGE_VAL);
            if (z > worst && getenv("PT_DEBUG"))
                printf("  worst so far: pixel %zu channel %d: got %.9g want %.9g var %.3g\n", p, c,
                       (double)b[p], want[3 * p + (size_t)c], (double)v[p]);
            worst = fmax(worst, z);
            (*tested)++;
        }
    }
    return worst;
}

/* The |z| a maximum over `count` independent standard normal values stays
 * below with probability 1 − alpha (Šidák: p = 1 − (1 − α)^(1/N)). */
static inline double pt_z_bound(size_t count, double alpha)
{
    double p = -expm1(log1p(-alpha) / (double)count); /* per-value two-sided level */
    /* Invert erfc(z/√2) = p by bisection. */
    double lo = 0, hi = 40;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (erfc(mid / sqrt(2.0)) > p)
            lo = mid;
        else
            hi = mid;
    }
    return hi;
}

#endif
