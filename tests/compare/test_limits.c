/* test_limits.c — the threshold engine (dr_limits.h) on reports of tiny
 * synthetic images whose metrics are worked out by hand below: each
 * metric just under and just over its bound (and at it: a bound holds at
 * equality), fail and warn percentages, the silhouette deviation, NaN, the
 * z-test, a layer missing from one or both images, masks missing (and
 * their breach said once), the verdict's level, bad limits.
 *
 * The images (6×6, row 0 at the top): reference B = 1 in R, G, B; a droplet
 * (id 0, A = 1) over x, y ∈ [1, 4]. So: background = the 20 px without a
 * droplet, interior = x, y ∈ [2, 3] (4 px off every coverage edge),
 * silhouette = the 12 px of the droplet's rim. The test A = B but
 * R(2,2) = 1.5 (interior) and G(0,0) = 1.25 (background).
 *   beauty/interior: 12 values, max_abs 0.5, mean_abs 0.5/12, rmse
 *     sqrt(0.25/12), mean_rel 0.5/12 (|B| = 1 > epsilon);
 *   beauty/all: 108 values, max_abs 0.5, mean_abs 0.75/108;
 *   fail_abs 0.3: pixels over — interior 1 of 4 (25 %), all 1 of 36;
 *   warn_abs 0.2: interior 25 %, background 1 of 20 (5 %), all 2 of 36.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_compare.h"
#include "dropref/dr_limits.h"
#include "harness.h"

enum { W = 6, H = 6, N = W * H };

typedef struct planes {
    float r[N], g[N], b[N], a[N], id[N], var[N], depth[N];
    dr_image *image; /* the last view of these planes (view()) */
} planes;

/* B's droplet at x0..x0+3, y 1..4. */
static void fill(planes *p, int droplet_x0)
{
    dr_image_destroy(p->image);
    memset(p, 0, sizeof *p);
    for (int i = 0; i < N; i++) {
        int x = i % W, y = i / W;
        int inside = x >= droplet_x0 && x <= droplet_x0 + 3 && y >= 1 && y <= 4;
        p->r[i] = p->g[i] = p->b[i] = 1.0f;
        p->a[i] = inside ? 1.0f : 0.0f;
        p->id[i] = inside ? 0.0f : -1.0f;
        p->var[i] = 0.01f;
        p->depth[i] = 2.0f;
    }
}

enum { COVERAGE = 1, VARIANCE = 2, DEPTH = 4 };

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

static const dr_image *view(planes *p, int with)
{
    dr_image_destroy(p->image);
    p->image = NULL;
    dr_error err;
    if (dr_image_create(W, H, &p->image, &err) != DR_OK) {
        printf("FAIL: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    size_t pixels = N;
    add_plane(p->image, "R", p->r, pixels);
    add_plane(p->image, "G", p->g, pixels);
    add_plane(p->image, "B", p->b, pixels);
    if (with & COVERAGE) {
        add_plane(p->image, "A", p->a, pixels);
        add_plane(p->image, "id.id", p->id, pixels);
    }
    if (with & VARIANCE) {
        add_plane(p->image, "variance.R", p->var, pixels);
        add_plane(p->image, "variance.G", p->var, pixels);
        add_plane(p->image, "variance.B", p->var, pixels);
    }
    if (with & DEPTH)
        add_plane(p->image, "depth.Z", p->depth, pixels);
    return p->image;
}

static planes A, B;

static dr_compare_report *compare(int with_a, int with_b)
{
    dr_compare_desc d = {0};
    d.test_label = "a";
    d.test = view(&A, with_a);
    d.reference_label = "b";
    d.reference = view(&B, with_b);
    d.fail_abs = 0.3;
    d.warn_abs = 0.2;
    dr_compare_report *r = NULL;
    dr_error err;
    if (dr_compare_run(&d, &r, &err) != DR_OK) {
        printf("dr_compare_run: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return r;
}

/* The standard pair: A differs from B at R(2,2) and G(0,0). */
static dr_compare_report *standard_report(int with)
{
    fill(&A, 1);
    fill(&B, 1);
    A.r[2 * W + 2] = 1.5f;
    A.g[0] = 1.25f;
    return compare(with, with);
}

static dr_verdict *judge(const dr_compare_report *r, const dr_limit *limits, size_t count)
{
    dr_verdict *v = NULL;
    dr_error err;
    if (dr_verdict_create(r, limits, count, &v, &err) != DR_OK) {
        printf("dr_verdict_create: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return v;
}

/* The text of breach / result i, or "(none)": a missing one fails a check
 * instead of crashing the test. */
static const char *breach_text(const dr_verdict *v, size_t i)
{
    const dr_limit_result *b = dr_verdict_breach(v, i);
    return b ? b->text : "(none)";
}

static const char *result_text(const dr_verdict *v, size_t i)
{
    const dr_limit_result *b = dr_verdict_result(v, i);
    return b ? b->text : "(none)";
}

static dr_limit metric(const char *layer, dr_compare_mask mask, dr_limit_metric m, double max)
{
    return (dr_limit){.kind = DR_LIMIT_METRIC, .layer = layer, .mask = mask, .metric = m,
                      .max = max};
}

/* One limit alone: its result's level, value and bound. */
static void check_one(const dr_compare_report *r, dr_limit l, dr_verdict_level level,
                      double value, const char *what)
{
    dr_verdict *v = judge(r, &l, 1);
    const dr_limit_result *res = dr_verdict_result(v, 0);
    if (!th_check(res != NULL, "%s: a result", what)) {
        dr_verdict_destroy(v);
        return;
    }
    th_check(res->level == level && dr_verdict_level_of(v) == level,
             "%s: level %d (%d), text '%s'", what, (int)res->level, (int)level, res->text);
    printf("%-56s measured %.17g (derived %.17g) bound %g\n", what, res->value, value, res->bound);
    th_check(fabs(res->value - value) <= 1e-15 * fabs(value), "%s: value %.17g (%.17g)", what,
             res->value, value);
    th_check(dr_verdict_breach_count(v) == (level != DR_VERDICT_PASS), "%s: %zu breaches", what,
             dr_verdict_breach_count(v));
    dr_verdict_destroy(v);
}

static void test_metrics(void)
{
    dr_compare_report *r = standard_report(COVERAGE);
    const struct {
        dr_compare_mask mask;
        dr_limit_metric metric;
        double value;
    } cases[] = {
        {DR_COMPARE_MASK_INTERIOR, DR_METRIC_MAX_ABS, 0.5},
        {DR_COMPARE_MASK_INTERIOR, DR_METRIC_MEAN_ABS, 0.5 / 12.0},
        {DR_COMPARE_MASK_INTERIOR, DR_METRIC_RMSE, sqrt(0.25 / 12.0)},
        {DR_COMPARE_MASK_INTERIOR, DR_METRIC_MEAN_REL, 0.5 / 12.0},
        {DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 0.5},
        {DR_COMPARE_MASK_ALL, DR_METRIC_MEAN_ABS, 0.75 / 108.0},
        {DR_COMPARE_MASK_BACKGROUND, DR_METRIC_MAX_ABS, 0.25},
        {DR_COMPARE_MASK_SILHOUETTE, DR_METRIC_MAX_ABS, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char what[128];
        double v = cases[i].value;
        snprintf(what, sizeof what, "beauty/%s %s", dr_compare_mask_name(cases[i].mask),
                 dr_limit_metric_name(cases[i].metric));
        char label[160];
        snprintf(label, sizeof label, "%s under its bound", what);
        check_one(r, metric("beauty", cases[i].mask, cases[i].metric, v * 1.001 + 1e-12),
                  DR_VERDICT_PASS, v, label);
        snprintf(label, sizeof label, "%s at its bound (holds)", what);
        check_one(r, metric("beauty", cases[i].mask, cases[i].metric, v), DR_VERDICT_PASS, v,
                  label);
        if (v > 0.0) {
            snprintf(label, sizeof label, "%s over its bound", what);
            check_one(r, metric("beauty", cases[i].mask, cases[i].metric, v * 0.999),
                      DR_VERDICT_FAIL, v, label);
        }
    }
    /* The text of a breach, and of a limit that held. */
    dr_limit l = metric("beauty", DR_COMPARE_MASK_INTERIOR, DR_METRIC_MAX_ABS, 0.4);
    dr_verdict *v = judge(r, &l, 1);
    th_check(strcmp(breach_text(v, 0), "beauty/interior max_abs = 0.5 > 0.4") == 0,
             "breach text '%s'", breach_text(v, 0));
    th_check(dr_verdict_breach(v, 0) && dr_verdict_breach(v, 0)->layer &&
                 strcmp(dr_verdict_breach(v, 0)->layer, "beauty") == 0,
             "breach names its layer");
    dr_verdict_destroy(v);
    l.max = 0.5;
    v = judge(r, &l, 1);
    th_check(strcmp(result_text(v, 0), "beauty/interior max_abs = 0.5 <= 0.5") == 0,
             "held text '%s'", result_text(v, 0));
    dr_verdict_destroy(v);
    /* A warning bound: over warn_max, under max. */
    l.max = 1.0;
    l.has_warn = 1;
    l.warn_max = 0.4;
    check_one(r, l, DR_VERDICT_WARN, 0.5, "beauty/interior max_abs over warn_max only");
    l.warn_max = 0.5;
    check_one(r, l, DR_VERDICT_PASS, 0.5, "beauty/interior max_abs at warn_max");
    dr_compare_report_destroy(r);
}

static dr_limit percent(dr_compare_mask mask, double max, int has_warn, double warn_max)
{
    return (dr_limit){.kind = DR_LIMIT_PERCENT, .layer = "beauty", .mask = mask, .max = max,
                      .has_warn = has_warn, .warn_max = warn_max};
}

static void test_percent(void)
{
    dr_compare_report *r = standard_report(COVERAGE);
    check_one(r, percent(DR_COMPARE_MASK_INTERIOR, 25.0, 0, 0.0), DR_VERDICT_PASS, 25.0,
              "interior: 25 % over fail, bound 25 %");
    check_one(r, percent(DR_COMPARE_MASK_INTERIOR, 24.9, 0, 0.0), DR_VERDICT_FAIL, 25.0,
              "interior: 25 % over fail, bound 24.9 %");
    check_one(r, percent(DR_COMPARE_MASK_ALL, 2.7, 0, 0.0), DR_VERDICT_FAIL, 100.0 / 36.0,
              "all: 1 of 36 over fail, bound 2.7 %");
    /* background: nothing over fail (0.25 < 0.3), 1 of 20 over warn (> 0.2). */
    check_one(r, percent(DR_COMPARE_MASK_BACKGROUND, 0.0, 1, 4.0), DR_VERDICT_WARN, 5.0,
              "background: 5 % over warn, warn bound 4 %");
    check_one(r, percent(DR_COMPARE_MASK_BACKGROUND, 0.0, 1, 5.0), DR_VERDICT_PASS, 0.0,
              "background: warn bound 5 % holds (value: % over fail)");
    check_one(r, percent(DR_COMPARE_MASK_BACKGROUND, 0.0, 0, 0.0), DR_VERDICT_PASS, 0.0,
              "background: no warning bound, 0 % over fail");
    /* Fail outranks warn: interior is 25 % over both. */
    check_one(r, percent(DR_COMPARE_MASK_INTERIOR, 10.0, 1, 5.0), DR_VERDICT_FAIL, 25.0,
              "interior: over fail and warn: a failure");
    dr_limit l = percent(DR_COMPARE_MASK_ALL, 2.0, 1, 1.0);
    dr_verdict *v = judge(r, &l, 1);
    const char *text = breach_text(v, 0);
    th_check(strcmp(text, "beauty/all: 2.778% of 36 pixels over the fail threshold (> 2%)") == 0,
             "percent text '%s'", text);
    dr_verdict_destroy(v);
    l = percent(DR_COMPARE_MASK_BACKGROUND, 50.0, 1, 4.0);
    v = judge(r, &l, 1);
    text = breach_text(v, 0);
    th_check(strcmp(text, "beauty/background: 5% of 20 pixels over the warn threshold (> 4%)") ==
                 0,
             "warn text '%s'", text);
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);
}

static void test_silhouette(void)
{
    /* The test's droplet one pixel to the right: every edge pixel of one
     * image is 0 or 1 px from an edge pixel of the other, so max 1 px. */
    fill(&A, 2);
    fill(&B, 1);
    dr_compare_report *r = compare(COVERAGE, COVERAGE);
    dr_limit l = {.kind = DR_LIMIT_SILHOUETTE, .max = 1.0};
    check_one(r, l, DR_VERDICT_PASS, 1.0, "silhouette 1 px, bound 1 px");
    l.max = 0.99;
    check_one(r, l, DR_VERDICT_FAIL, 1.0, "silhouette 1 px, bound 0.99 px");
    l.max = 2.0;
    l.has_warn = 1;
    l.warn_max = 0.5;
    check_one(r, l, DR_VERDICT_WARN, 1.0, "silhouette 1 px, warn bound 0.5 px");
    l = (dr_limit){.kind = DR_LIMIT_SILHOUETTE, .max = 0.5};
    dr_verdict *v = judge(r, &l, 1);
    th_check(strcmp(breach_text(v, 0), "silhouette deviation 1.000 px > 0.500 px") ==
                 0,
             "silhouette text '%s'", breach_text(v, 0));
    th_check(dr_verdict_breach(v, 0) && dr_verdict_breach(v, 0)->layer == NULL,
             "a silhouette breach names no layer");
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);
}

static void test_nonfinite_and_ztest(void)
{
    dr_limit nonfinite = {.kind = DR_LIMIT_NONFINITE};
    dr_limit ztest = {.kind = DR_LIMIT_ZTEST};
    dr_compare_report *r = standard_report(COVERAGE);
    check_one(r, nonfinite, DR_VERDICT_PASS, 0.0, "no NaN: NONFINITE holds");
    check_one(r, ztest, DR_VERDICT_PASS, 0.0, "no variance: ZTEST holds (not measured)");
    dr_verdict *v = judge(r, &ztest, 1);
    th_check(strcmp(result_text(v, 0), "no z-test (the reference has no variance)") == 0,
             "ztest text '%s'", result_text(v, 0));
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);

    /* NaN in the test at G(5,5). */
    fill(&A, 1);
    fill(&B, 1);
    A.g[5 * W + 5] = NAN;
    r = compare(COVERAGE, COVERAGE);
    check_one(r, nonfinite, DR_VERDICT_FAIL, 1.0, "one NaN: NONFINITE fails");
    v = judge(r, &nonfinite, 1);
    th_check(strcmp(breach_text(v, 0),
                    "NaN/Inf: 1 values, first in a channel G at (5, 5)") == 0,
             "NaN text '%s'", breach_text(v, 0));
    dr_verdict_destroy(v);
    /* ... and the metrics leave it out: beauty/all max_abs 0. */
    check_one(r, metric("beauty", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 0.0), DR_VERDICT_PASS,
              0.0, "NaN left out of max_abs");
    dr_compare_report_destroy(r);

    /* Variance 0.01 in both (sd of the difference sqrt(0.02) = 0.1414):
     * R(2,2) differs by 0.5, z = 3.54, p = 4.1e-4 — over the Šidák level
     * 1 − 0.99^(1/108) = 9.3e-5: not rejected; by 1.0, z = 7.07,
     * p = 1.5e-12: rejected. G(0,0) by 0.25: z = 1.77, not rejected. */
    fill(&A, 1);
    fill(&B, 1);
    A.r[2 * W + 2] = 2.0f;
    A.g[0] = 1.25f;
    r = compare(COVERAGE | VARIANCE, COVERAGE | VARIANCE);
    check_one(r, ztest, DR_VERDICT_FAIL, 1.0, "z-test rejects the 1.0 difference only");
    v = judge(r, &ztest, 1);
    th_check(strcmp(breach_text(v, 0), "the z-test rejects 1 values") == 0,
             "z-test text '%s'", breach_text(v, 0));
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);
    A.r[2 * W + 2] = 1.5f;
    r = compare(COVERAGE | VARIANCE, COVERAGE | VARIANCE);
    check_one(r, ztest, DR_VERDICT_PASS, 0.0, "z-test rejects nothing at 0.5");
    dr_compare_report_destroy(r);
}

static void test_unmeasurable(void)
{
    /* A layer in neither image, then in the test only. */
    dr_compare_report *r = standard_report(COVERAGE);
    dr_limit l = metric("depth", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 1.0);
    dr_verdict *v = judge(r, &l, 1);
    const dr_limit_result *b = dr_verdict_breach(v, 0);
    th_check(b && b->level == DR_VERDICT_FAIL && b->reason == DR_LIMIT_NO_LAYER &&
                 strcmp(b->text, "layer 'depth' is in neither image") == 0,
             "depth in neither image: '%s'", b ? b->text : "(no breach)");
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);
    r = compare(COVERAGE | DEPTH, COVERAGE);
    v = judge(r, &l, 1);
    b = dr_verdict_breach(v, 0);
    th_check(b && b->reason == DR_LIMIT_NO_LAYER &&
                 strcmp(b->text, "layer 'depth' is only in a") == 0,
             "depth only in the test: '%s'", b ? b->text : "(no breach)");
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);

    /* No coverage layers: masks other than all and the silhouette cannot
     * be measured; each reason is said once, "all" still is measured. */
    r = standard_report(0);
    dr_limit limits[] = {
        metric("beauty", DR_COMPARE_MASK_INTERIOR, DR_METRIC_MAX_ABS, 1.0),
        metric("beauty", DR_COMPARE_MASK_INTERIOR, DR_METRIC_MEAN_ABS, 1.0),
        percent(DR_COMPARE_MASK_INTERIOR, 100.0, 0, 0.0),
        metric("beauty", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 1.0),
        metric("beauty", DR_COMPARE_MASK_SILHOUETTE, DR_METRIC_MAX_ABS, 1.0),
        {.kind = DR_LIMIT_SILHOUETTE, .max = 100.0},
        {.kind = DR_LIMIT_SILHOUETTE, .max = 100.0},
        metric("depth", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 1.0),
        metric("depth", DR_COMPARE_MASK_INTERIOR, DR_METRIC_MAX_ABS, 1.0),
    };
    size_t count = sizeof limits / sizeof limits[0];
    v = judge(r, limits, count);
    th_check(dr_verdict_result_count(v) == count, "one result per limit: %zu",
             dr_verdict_result_count(v));
    th_check(dr_verdict_level_of(v) == DR_VERDICT_FAIL, "unmeasurable limits fail");
    th_check(dr_verdict_result(v, 3) && dr_verdict_result(v, 3)->level == DR_VERDICT_PASS,
             "beauty/all is measured without masks");
    static const char *const expected[] = {
        "no coverage layers, so no 'interior' mask",
        "no coverage layers, so no 'silhouette' mask",
        "no coverage layers, so no silhouette deviation",
        "layer 'depth' is in neither image",
    };
    static const size_t expected_limit[] = {0, 4, 5, 7};
    th_check(dr_verdict_breach_count(v) == 4, "4 breaches (each reason once), got %zu",
             dr_verdict_breach_count(v));
    for (size_t i = 0; i < 4 && i < dr_verdict_breach_count(v); i++) {
        b = dr_verdict_breach(v, i);
        th_check(strcmp(b->text, expected[i]) == 0 && b->limit == expected_limit[i],
                 "breach %zu: '%s' of limit %zu ('%s' of %zu)", i, b->text, b->limit,
                 expected[i], expected_limit[i]);
    }
    for (size_t i = 0; i < count; i++) {
        const dr_limit_result *res = dr_verdict_result(v, i);
        th_check(i == 3 || (res && res->level == DR_VERDICT_FAIL &&
                            res->reason != DR_LIMIT_MEASURED),
                 "limit %zu cannot be measured: '%s'", i, result_text(v, i));
    }
    dr_verdict_destroy(v);
    dr_compare_report_destroy(r);
}

static void test_verdict(void)
{
    dr_compare_report *r = standard_report(COVERAGE);
    dr_verdict *v = judge(r, NULL, 0);
    th_check(dr_verdict_level_of(v) == DR_VERDICT_PASS && dr_verdict_breach_count(v) == 0 &&
                 dr_verdict_result(v, 0) == NULL && dr_verdict_breach(v, 0) == NULL,
             "no limits: PASS, nothing listed");
    dr_verdict_destroy(v);
    /* Worst level wins, breaches keep the limits' order. */
    dr_limit limits[] = {
        percent(DR_COMPARE_MASK_BACKGROUND, 50.0, 1, 4.0),                  /* warn */
        metric("beauty", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, 1.0),      /* holds */
        metric("beauty", DR_COMPARE_MASK_INTERIOR, DR_METRIC_RMSE, 0.1),    /* fails */
        {.kind = DR_LIMIT_NONFINITE},                                      /* holds */
    };
    v = judge(r, limits, 2);
    th_check(dr_verdict_level_of(v) == DR_VERDICT_WARN, "warn + hold: WARN");
    dr_verdict_destroy(v);
    v = judge(r, limits, 4);
    th_check(dr_verdict_level_of(v) == DR_VERDICT_FAIL && dr_verdict_breach_count(v) == 2 &&
                 dr_verdict_breach(v, 0)->limit == 0 && dr_verdict_breach(v, 1)->limit == 2 &&
                 dr_verdict_breach(v, 0)->level == DR_VERDICT_WARN,
             "warn + fail: FAIL, breaches of limits 0 and 2");
    dr_verdict_destroy(v);

    /* Bad limits are refused, naming the index. */
    const dr_limit bad[] = {
        {.kind = DR_LIMIT_METRIC, .layer = NULL},
        metric("beauty", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, -1.0),
        metric("beauty", DR_COMPARE_MASK_ALL, DR_METRIC_MAX_ABS, NAN),
        metric("beauty", (dr_compare_mask)7, DR_METRIC_MAX_ABS, 1.0),
        metric("beauty", DR_COMPARE_MASK_ALL, (dr_limit_metric)9, 1.0),
        {.kind = (dr_limit_kind)42},
        {.kind = DR_LIMIT_SILHOUETTE, .max = 1.0, .has_warn = 1, .warn_max = -2.0},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        dr_limit pair[2] = {{.kind = DR_LIMIT_NONFINITE}, bad[i]};
        dr_error err;
        v = NULL;
        dr_status st = dr_verdict_create(r, pair, 2, &v, &err);
        th_check(st == DR_ERR_INVALID && v == NULL && strstr(err.message, "limits[1]"),
                 "bad limit %zu refused: %s", i, err.message);
    }
    dr_compare_report_destroy(r);

    th_check(dr_limit_metric_find("rmse") == DR_METRIC_RMSE && dr_limit_metric_find("psnr") == -1 &&
                 strcmp(dr_limit_metric_name(DR_METRIC_MEAN_REL), "mean_rel") == 0 &&
                 strcmp(dr_limit_metric_name((dr_limit_metric)9), "?") == 0,
             "metric names");
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
        th_check(dr_compare_mask_find(dr_compare_mask_name((dr_compare_mask)m)) == m,
                 "mask %d round trip", m);
    th_check(dr_compare_mask_find("inside") == -1 && dr_compare_mask_find(NULL) == -1,
             "unknown mask");
}

int main(void)
{
    test_metrics();
    test_percent();
    test_silhouette();
    test_nonfinite_and_ztest();
    test_unmeasurable();
    test_verdict();
    dr_image_destroy(A.image);
    dr_image_destroy(B.image);
    return th_finish("test_limits");
}
