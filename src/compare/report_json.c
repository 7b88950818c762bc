/* report_json.c — the dropref-compare/1 and dropref-validate/1 documents
 * (dr_report.h), built with jansson. */
#include "dropref/dr_report.h"

#include <math.h>
#include <stdlib.h>

#include <jansson.h>

#include "json_file.h"

/* Numbers that may be infinite (PSNR of identical images, the silhouette
 * deviation with outlines in one image only) are written as null. */
static json_t *number(double value)
{
    return isfinite(value) ? json_real(value) : json_null();
}

/* Takes `value` (NULL: out of memory); 1 when it is in the object. */
static int set(json_t *object, const char *key, json_t *value)
{
    return value && json_object_set_new(object, key, value) == 0;
}

static json_t *stats_json(const dr_compare_stats *s)
{
    json_t *o = json_object();
    int ok = o != NULL;
    ok = ok && set(o, "pixels", json_integer((json_int_t)s->pixels));
    ok = ok && set(o, "values", json_integer((json_int_t)s->values));
    ok = ok && set(o, "max_abs", number(s->max_abs));
    ok = ok && set(o, "max_at", json_pack("[ii]", s->max_x, s->max_y));
    ok = ok && set(o, "max_channel", json_string(s->max_channel));
    ok = ok && set(o, "mean_abs", number(s->mean_abs));
    ok = ok && set(o, "rmse", number(s->rmse));
    ok = ok && set(o, "psnr", number(s->psnr));
    ok = ok && set(o, "peak", number(s->peak));
    ok = ok && set(o, "mean_rel", number(s->mean_rel));
    ok = ok && set(o, "over_fail", json_integer((json_int_t)s->over_fail));
    ok = ok && set(o, "percent_over_fail", number(s->percent_over_fail));
    ok = ok && set(o, "over_warn", json_integer((json_int_t)s->over_warn));
    ok = ok && set(o, "percent_over_warn", number(s->percent_over_warn));
    if (!ok) {
        json_decref(o);
        return NULL;
    }
    return o;
}

static json_t *layers_json(const dr_compare_report *r, int has_masks)
{
    json_t *layers = json_object();
    int ok = layers != NULL;
    for (size_t i = 0; ok && i < dr_compare_report_layer_count(r); i++) {
        json_t *masks = json_object();
        ok = set(layers, dr_compare_report_layer_name(r, i), masks);
        for (int m = 0; ok && m < DR_COMPARE_MASK_COUNT; m++)
            if (m == DR_COMPARE_MASK_ALL || has_masks)
                ok = set(masks, dr_compare_mask_name((dr_compare_mask)m),
                         stats_json(dr_compare_report_stats(r, i, (dr_compare_mask)m)));
    }
    if (!ok) {
        json_decref(layers);
        return NULL;
    }
    return layers;
}

static json_t *missing_json(const dr_compare_report *r)
{
    json_t *missing = json_array();
    int ok = missing != NULL;
    for (size_t i = 0; ok && i < dr_compare_report_missing_count(r); i++) {
        const char *in = NULL;
        const char *name = dr_compare_report_missing_layer(r, i, &in);
        ok = json_array_append_new(missing, json_pack("{s:s,s:s}", "layer", name, "present_in",
                                                      in)) == 0;
    }
    if (!ok) {
        json_decref(missing);
        return NULL;
    }
    return missing;
}

/* The dropref-compare/1 object, without a verdict; NULL: out of memory. */
static json_t *compare_json(const dr_compare_report *r, const char *test_label,
                            const char *reference_label)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    json_t *root = json_object();
    int ok = root != NULL;
    ok = ok && set(root, "format", json_string("dropref-compare/1"));
    ok = ok && set(root, "test", json_string(test_label));
    ok = ok && set(root, "reference", json_string(reference_label));
    ok = ok && set(root, "width", json_integer(s.width));
    ok = ok && set(root, "height", json_integer(s.height));
    ok = ok && set(root, "settings",
                   json_pack("{s:f,s:f,s:f,s:f,s:f,s:f,s:s,s:s}", "fail_abs", s.fail_abs,
                             "fail_relative", s.fail_relative, "warn_abs", s.warn_abs,
                             "warn_relative", s.warn_relative, "epsilon", s.epsilon, "alpha",
                             s.alpha, "psnr_peak", "max |reference| of the layer, all pixels",
                             "relative_error", "|a - b| / max(|b|, epsilon)"));
    ok = ok && set(root, "has_masks", json_boolean(s.has_masks));
    ok = ok && set(root, "layers", layers_json(r, s.has_masks));
    ok = ok && set(root, "missing_layers", missing_json(r));
    json_t *first = s.nonfinite
                        ? json_pack("{s:s,s:s,s:i,s:i}", "image", s.nonfinite_image,
                                    "channel", s.nonfinite_channel, "x", s.nonfinite_x, "y",
                                    s.nonfinite_y)
                        : json_null();
    ok = ok && set(root, "nonfinite",
                   json_pack("{s:I,s:o}", "count", (json_int_t)s.nonfinite, "first", first));
    json_t *sil = s.has_silhouette
                      ? json_pack("{s:I,s:I,s:o,s:o,s:s}", "edge_pixels_test",
                                  (json_int_t)s.edge_pixels_test, "edge_pixels_reference",
                                  (json_int_t)s.edge_pixels_reference, "max_px",
                                  number(s.silhouette_max_px), "mean_px",
                                  number(s.silhouette_mean_px), "coverage", "A > 0.5")
                      : json_null();
    ok = ok && set(root, "silhouette", sil);
    json_t *z = s.has_ztest
                    ? json_pack("{s:f,s:f,s:b,s:I,s:I,s:I,s:f,s:f,s:[ii]}", "alpha", s.alpha,
                                "alpha_value", s.alpha_value, "test_variance",
                                s.ztest_test_variance, "values", (json_int_t)s.ztest_values,
                                "rejected", (json_int_t)s.ztest_rejected, "pixels_passing",
                                (json_int_t)s.ztest_pixels_passing, "fraction_passing",
                                s.ztest_fraction_passing, "min_p", s.ztest_min_p, "worst_at",
                                s.ztest_worst_x, s.ztest_worst_y)
                    : json_null();
    ok = ok && set(root, "ztest", z);
    if (!ok) {
        json_decref(root);
        return NULL;
    }
    return root;
}

static dr_status out_of_memory(const char *what, dr_error *err)
{
    return dr_error_set(err, DR_ERR_NOMEM, "out of memory building the JSON of %s", what);
}

dr_status dr_report_write_compare(const char *path, const dr_compare_report *report,
                                  const char *test_label, const char *reference_label,
                                  const dr_verdict *verdict, dr_error *err)
{
    json_t *root = compare_json(report, test_label, reference_label);
    int ok = root != NULL;
    if (ok && verdict) {
        dr_verdict_level level = dr_verdict_level_of(verdict);
        ok = set(root, "passed", json_boolean(level < DR_VERDICT_FAIL)) &&
             set(root, "warned", json_boolean(level == DR_VERDICT_WARN));
    }
    dr_status st = ok ? compare_json_write_file(root, path, err) : out_of_memory(path, err);
    json_decref(root);
    return st;
}

/* ---- dropref-validate/1 ------------------------------------------------------ */

struct dr_report_validate {
    json_t *root;
    json_t *cases; /* borrowed from root */
    int all_passed;
};

dr_status dr_report_validate_create(const char *suite_label, dr_report_validate **out,
                                    dr_error *err)
{
    *out = NULL;
    dr_report_validate *doc = calloc(1, sizeof *doc);
    if (doc) {
        doc->all_passed = 1;
        doc->cases = json_array();
        doc->root = json_pack("{s:s,s:s,s:O}", "format", "dropref-validate/1", "suite",
                              suite_label, "cases", doc->cases);
        json_decref(doc->cases); /* the root holds it */
    }
    if (!doc || !doc->root) {
        free(doc);
        return out_of_memory(suite_label, err);
    }
    *out = doc;
    return DR_OK;
}

void dr_report_validate_destroy(dr_report_validate *doc)
{
    if (!doc)
        return;
    json_decref(doc->root);
    free(doc);
}

/* Appends `item` (NULL: out of memory) and counts its outcome. */
static dr_status append_case(dr_report_validate *doc, json_t *item, int passed,
                             const char *name, dr_error *err)
{
    if (!item || json_array_append_new(doc->cases, item) != 0)
        return out_of_memory(name, err);
    doc->all_passed &= passed != 0;
    return DR_OK;
}

dr_status dr_report_validate_add_case(dr_report_validate *doc, const char *name,
                                      const dr_compare_report *report,
                                      const char *test_label, const char *reference_label,
                                      int expect_fail, int passed, dr_error *err)
{
    json_t *item = compare_json(report, test_label, reference_label);
    int ok = item && set(item, "case", json_string(name)) &&
             (!expect_fail || set(item, "expect", json_string("fail"))) &&
             set(item, "passed", json_boolean(passed));
    if (!ok) {
        json_decref(item);
        item = NULL;
    }
    return append_case(doc, item, passed, name, err);
}

dr_status dr_report_validate_add_error(dr_report_validate *doc, const char *name,
                                       const char *message, dr_error *err)
{
    json_t *item = json_pack("{s:s,s:s,s:b}", "case", name, "error", message, "passed", 0);
    return append_case(doc, item, 0, name, err);
}

dr_status dr_report_validate_write(dr_report_validate *doc, const char *path,
                                   dr_error *err)
{
    if (json_object_set_new(doc->root, "passed", json_boolean(doc->all_passed)) != 0)
        return out_of_memory(path, err);
    return compare_json_write_file(doc->root, path, err);
}
