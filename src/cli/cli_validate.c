/* cli_validate.c — `dropref validate SUITE.json`: renders each case of a
 * suite with two backends in this process, compares them (dr_compare.h)
 * and holds the result to the case's thresholds.
 *
 * Suite file (format "dropref-suite/1"):
 *   {"format": "dropref-suite/1",
 *    "description": "...",                        optional, for the reader
 *    "cases": [{"name": "...", "scene": "scenes/x.json",   relative to the suite
 *               "backends": ["gl", "model"],   test, reference (the default)
 *               "spp": 1,                      optional: overrides the scene's
 *               "thresholds": {
 *                 "<layer>": {"<mask>": {"max_abs": X, "mean_abs": X,
 *                                        "rmse": X, "mean_rel": X}},
 *                 "silhouette_px": X,          max edge deviation, pixels
 *                 "fail_abs": X, "fail_percent": P}}]}   at most P % of the
 *                                  pixels of each layer × mask named above
 *                                  may have |A − B| > X (both or neither)
 * Backends: "gl" (the GL path, hemisphere silhouette, interpolated normals
 * as the paper), "gl-exact-normal" (the GL path with the per-fragment sphere
 * normal), "gl-impostor" (the GL path drawing ray-cast sphere impostors,
 * the scene's silhouette), "model" (the oracle with the hemisphere
 * silhouette, what the GL path approximates), "model-exact" (the oracle with
 * the exact sphere outline). A case whose backend cannot run (no GL context) fails with the
 * reason; it never passes unchecked.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "cli.h"
#include "cli_args.h"
#include "dropref/dr_compare.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_gl.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

/* ---- backends ------------------------------------------------------------ */

typedef dr_status (*backend_render_fn)(const dr_scene *scene, uint32_t spp,
                                       dr_render_result **out, dr_error *err);

static dr_status render_model(const dr_scene *scene, uint32_t spp,
                              dr_render_silhouette silhouette, dr_render_result **out,
                              dr_error *err)
{
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.spp = spp;
    desc.silhouette = silhouette;
    return dr_render(&desc, out, err);
}

static dr_status render_model_hemisphere(const dr_scene *scene, uint32_t spp,
                                         dr_render_result **out, dr_error *err)
{
    return render_model(scene, spp, DR_RENDER_SILHOUETTE_HEMISPHERE, out, err);
}

static dr_status render_model_exact(const dr_scene *scene, uint32_t spp,
                                    dr_render_result **out, dr_error *err)
{
    return render_model(scene, spp, DR_RENDER_SILHOUETTE_EXACT, out, err);
}

static dr_status render_gl_with(const dr_scene *scene, uint32_t spp, int exact_normal,
                                dr_render_result **out, dr_error *err)
{
    dr_gl_options gl = {0};
    gl.exact_normal = exact_normal;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = DR_BACKEND_GL;
    desc.spp = spp;
    desc.silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
    desc.gl = &gl;
    return dr_render(&desc, out, err);
}

static dr_status render_gl(const dr_scene *scene, uint32_t spp, dr_render_result **out,
                           dr_error *err)
{
    return render_gl_with(scene, spp, 0, out, err);
}

/* The GL path with the per-fragment sphere normal (docs/model.md §12): what
 * is left of the difference is the outline and float arithmetic. */
static dr_status render_gl_exact_normal(const dr_scene *scene, uint32_t spp,
                                        dr_render_result **out, dr_error *err)
{
    return render_gl_with(scene, spp, 1, out, err);
}

/* The GL path with ray-cast sphere impostors (docs/model.md §12): the exact
 * outline and normal, float arithmetic only. */
static dr_status render_gl_impostor(const dr_scene *scene, uint32_t spp, dr_render_result **out,
                                    dr_error *err)
{
    dr_gl_options gl = {0};
    gl.geometry = DR_GL_GEOMETRY_IMPOSTOR;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = DR_BACKEND_GL;
    desc.spp = spp;
    desc.gl = &gl;
    return dr_render(&desc, out, err);
}

typedef struct backend {
    const char *name;
    backend_render_fn render;
} backend;

static const backend backends[] = {
    {"gl", render_gl},
    {"gl-exact-normal", render_gl_exact_normal},
    {"gl-impostor", render_gl_impostor},
    {"model", render_model_hemisphere},
    {"model-exact", render_model_exact},
};

static const backend *find_backend(const char *name)
{
    for (size_t i = 0; i < COUNT(backends); i++)
        if (strcmp(backends[i].name, name) == 0)
            return &backends[i];
    return NULL;
}

/* ---- the suite file ------------------------------------------------------- */

static const char *const mask_words[DR_COMPARE_MASK_COUNT] = {"all", "background", "interior",
                                                              "silhouette"};
static const char *const metric_words[] = {"max_abs", "mean_abs", "rmse", "mean_rel"};
enum { METRIC_COUNT = 4, MAX_LIMITS = 64 };

typedef struct metric_limit {
    char layer[32];
    int mask;
    int metric;
    double limit;
} metric_limit;

typedef struct suite_case {
    char name[128];
    char scene_path[4096];
    const backend *test, *reference;
    const char *test_name, *reference_name;
    uint32_t spp;
    metric_limit limits[MAX_LIMITS];
    size_t limit_count;
    int has_silhouette_px;
    double silhouette_px;
    int has_fail_percent;
    double fail_abs, fail_percent;
} suite_case;

static double metric_value(const dr_compare_stats *s, int metric)
{
    switch (metric) {
    case 0: return s->max_abs;
    case 1: return s->mean_abs;
    case 2: return s->rmse;
    default: return s->mean_rel;
    }
}

static int find_word(const char *const *words, size_t count, const char *word)
{
    for (size_t i = 0; i < count; i++)
        if (strcmp(words[i], word) == 0)
            return (int)i;
    return -1;
}

static dr_status non_negative_number(const json_t *value, const char *where, double *out,
                                     dr_error *err)
{
    if (!json_is_number(value) || !isfinite(json_number_value(value)) ||
        json_number_value(value) < 0.0)
        return dr_error_set(err, DR_ERR_PARSE, "%s: expected a number >= 0", where);
    *out = json_number_value(value);
    return DR_OK;
}

static dr_status parse_layer_limits(json_t *masks, const char *layer, const char *where,
                                    suite_case *c, dr_error *err)
{
    if (!dr_compare_layer_is_known(layer))
        return dr_error_set(err, DR_ERR_PARSE,
                            "%s: unknown key (a layer: beauty, front_diffuse, ..., depth, "
                            "normal; or silhouette_px, fail_abs, fail_percent)",
                            where);
    if (!json_is_object(masks))
        return dr_error_set(err, DR_ERR_PARSE, "%s: expected an object of masks", where);
    const char *mask_key;
    json_t *metrics;
    json_object_foreach(masks, mask_key, metrics) {
        char at[768];
        snprintf(at, sizeof at, "%s.%s", where, mask_key);
        int mask = find_word(mask_words, DR_COMPARE_MASK_COUNT, mask_key);
        if (mask < 0)
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s: unknown mask (one of all, background, interior, silhouette)",
                                at);
        if (!json_is_object(metrics))
            return dr_error_set(err, DR_ERR_PARSE, "%s: expected an object of metrics", at);
        const char *metric_key;
        json_t *value;
        json_object_foreach(metrics, metric_key, value) {
            char at_metric[1024];
            snprintf(at_metric, sizeof at_metric, "%s.%s", at, metric_key);
            int metric = find_word(metric_words, METRIC_COUNT, metric_key);
            if (metric < 0)
                return dr_error_set(err, DR_ERR_PARSE,
                                    "%s: unknown metric (one of max_abs, mean_abs, rmse, "
                                    "mean_rel)",
                                    at_metric);
            if (c->limit_count >= MAX_LIMITS)
                return dr_error_set(err, DR_ERR_PARSE, "%s: more than %d limits", at_metric,
                                    MAX_LIMITS);
            metric_limit *l = &c->limits[c->limit_count];
            if (non_negative_number(value, at_metric, &l->limit, err) != DR_OK)
                return DR_ERR_PARSE;
            snprintf(l->layer, sizeof l->layer, "%s", layer);
            l->mask = mask;
            l->metric = metric;
            c->limit_count++;
        }
    }
    return DR_OK;
}

static dr_status parse_thresholds(json_t *t, const char *where, suite_case *c,
                                  dr_error *err)
{
    if (!json_is_object(t))
        return dr_error_set(err, DR_ERR_PARSE, "%s: expected an object", where);
    int has_fail_abs = 0;
    const char *key;
    json_t *value;
    json_object_foreach(t, key, value) {
        char at[512];
        snprintf(at, sizeof at, "%s.%s", where, key);
        dr_status st;
        if (strcmp(key, "silhouette_px") == 0) {
            st = non_negative_number(value, at, &c->silhouette_px, err);
            c->has_silhouette_px = 1;
        } else if (strcmp(key, "fail_abs") == 0) {
            st = non_negative_number(value, at, &c->fail_abs, err);
            has_fail_abs = 1;
        } else if (strcmp(key, "fail_percent") == 0) {
            st = non_negative_number(value, at, &c->fail_percent, err);
            if (st == DR_OK && c->fail_percent > 100.0)
                st = dr_error_set(err, DR_ERR_PARSE, "%s: expected a percentage in [0, 100]", at);
            c->has_fail_percent = 1;
        } else {
            st = parse_layer_limits(value, key, at, c, err);
        }
        if (st != DR_OK)
            return st;
    }
    if (has_fail_abs != c->has_fail_percent)
        return dr_error_set(err, DR_ERR_PARSE,
                            "%s: fail_abs and fail_percent go together (give both or neither)",
                            where);
    return DR_OK;
}

/* The directory part of path, with its final '/', or "" for a bare name. */
static void directory_of(const char *path, char *out, size_t size)
{
    const char *slash = strrchr(path, '/');
    size_t length = slash ? (size_t)(slash - path + 1) : 0;
    if (length >= size)
        length = size - 1;
    memcpy(out, path, length);
    out[length] = '\0';
}

static dr_status parse_case(json_t *j, const char *suite_path, size_t index,
                            suite_case *c, dr_error *err)
{
    char where[256];
    snprintf(where, sizeof where, "%s: cases[%zu]", suite_path, index);
    memset(c, 0, sizeof *c);
    if (!json_is_object(j))
        return dr_error_set(err, DR_ERR_PARSE, "%s: expected an object", where);
    const char *key;
    json_t *value;
    json_object_foreach(j, key, value) {
        static const char *const known[] = {"name",       "scene",      "backends",
                                            "spp",        "thresholds", "description"};
        if (find_word(known, COUNT(known), key) < 0)
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s.%s: unknown key (one of name, scene, backends, spp, "
                                "thresholds, description)",
                                where, key);
    }
    const json_t *name = json_object_get(j, "name");
    if (!json_is_string(name) || json_string_length(name) == 0 ||
        json_string_length(name) >= sizeof c->name)
        return dr_error_set(err, DR_ERR_PARSE, "%s.name: expected a non-empty string", where);
    snprintf(c->name, sizeof c->name, "%s", json_string_value(name));
    const json_t *scene = json_object_get(j, "scene");
    if (!json_is_string(scene) || json_string_length(scene) == 0)
        return dr_error_set(err, DR_ERR_PARSE, "%s.scene: expected a path (a string)", where);
    const char *scene_text = json_string_value(scene);
    char dir[4096];
    directory_of(suite_path, dir, sizeof dir);
    if (scene_text[0] == '/')
        dir[0] = '\0';
    if ((size_t)snprintf(c->scene_path, sizeof c->scene_path, "%s%s", dir, scene_text) >=
        sizeof c->scene_path)
        return dr_error_set(err, DR_ERR_PARSE, "%s.scene: path too long", where);
    c->test_name = "gl";
    c->reference_name = "model";
    const json_t *list = json_object_get(j, "backends");
    if (list) {
        if (!json_is_array(list) || json_array_size(list) != 2 ||
            !json_is_string(json_array_get(list, 0)) || !json_is_string(json_array_get(list, 1)))
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s.backends: expected two names [test, reference]", where);
        c->test_name = json_string_value(json_array_get(list, 0));
        c->reference_name = json_string_value(json_array_get(list, 1));
    }
    const char *names[2] = {c->test_name, c->reference_name};
    const backend **slots[2] = {&c->test, &c->reference};
    for (int i = 0; i < 2; i++)
        if (!(*slots[i] = find_backend(names[i])))
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s.backends[%d]: unknown backend '%s' (one of gl, "
                                "gl-exact-normal, gl-impostor, model, model-exact)",
                                where, i, names[i]);
    const json_t *spp = json_object_get(j, "spp");
    if (spp) {
        if (!json_is_integer(spp) || json_integer_value(spp) < 1 ||
            json_integer_value(spp) > (1 << 20))
            return dr_error_set(err, DR_ERR_PARSE, "%s.spp: expected an integer in [1, %d]",
                                where, 1 << 20);
        c->spp = (uint32_t)json_integer_value(spp);
    }
    json_t *thresholds = json_object_get(j, "thresholds");
    if (thresholds) {
        char at[300];
        snprintf(at, sizeof at, "%s.thresholds", where);
        return parse_thresholds(thresholds, at, c, err);
    }
    return DR_OK;
}

static dr_status load_suite(const char *path, json_t **root, dr_error *err)
{
    json_error_t jerr;
    *root = json_load_file(path, JSON_REJECT_DUPLICATES, &jerr);
    if (!*root)
        return dr_error_set(err, DR_ERR_PARSE, "%s:%d:%d: %s", path, jerr.line, jerr.column,
                            jerr.text);
    const json_t *format = json_object_get(*root, "format");
    dr_status st = DR_OK;
    if (!json_is_object(*root))
        st = dr_error_set(err, DR_ERR_PARSE, "%s: expected a JSON object", path);
    else if (!json_is_string(format) ||
             strcmp(json_string_value(format), "dropref-suite/1") != 0)
        st = dr_error_set(err, DR_ERR_PARSE, "%s: format: expected \"dropref-suite/1\"", path);
    else if (!json_is_array(json_object_get(*root, "cases")) ||
             json_array_size(json_object_get(*root, "cases")) == 0)
        st = dr_error_set(err, DR_ERR_PARSE, "%s: cases: expected a non-empty array", path);
    const char *key;
    json_t *value;
    if (st == DR_OK)
        json_object_foreach(*root, key, value) {
            if (strcmp(key, "format") != 0 && strcmp(key, "cases") != 0 &&
                strcmp(key, "description") != 0) {
                st = dr_error_set(err, DR_ERR_PARSE,
                                  "%s: %s: unknown key (one of format, cases, description)",
                                  path, key);
                break;
            }
        }
    if (st != DR_OK) {
        json_decref(*root);
        *root = NULL;
    }
    return st;
}

/* ---- running a case ------------------------------------------------------- */

static const float *result_lookup(const void *owner, const char *name)
{
    return dr_render_result_channel((const dr_render_result *)owner, name);
}

static dr_compare_image result_view(const dr_render_result *r, const char *label)
{
    dr_compare_image view = {0};
    view.label = label;
    view.width = dr_render_result_width(r);
    view.height = dr_render_result_height(r);
    view.lookup = result_lookup;
    view.owner = r;
    return view;
}

static dr_status render_with(const backend *b, const dr_scene *scene, const suite_case *c,
                             dr_render_result **out, dr_error *err)
{
    dr_status st = b->render(scene, c->spp, out, err);
    if (st != DR_OK)
        dr_error_prefix(err, "case '%s', backend '%s'", c->name, b->name);
    return st;
}

/* Holds the report to the case's limits; prints each breach on `out`.
 * Returns 1 when every limit holds. */
static int check_limits(const suite_case *c, const dr_compare_report *r, FILE *out)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    int ok = 1;
    if (s.nonfinite) {
        fprintf(out, "  %s: NaN/Inf: %zu values, first in %s channel %s at (%d, %d)\n", c->name,
                s.nonfinite, s.nonfinite_image, s.nonfinite_channel, s.nonfinite_x,
                s.nonfinite_y);
        ok = 0;
    }
    for (size_t i = 0; i < c->limit_count; i++) {
        const metric_limit *l = &c->limits[i];
        int layer = dr_compare_report_find_layer(r, l->layer);
        if (layer < 0) {
            fprintf(out, "  %s: layer '%s' is missing from a rendered image\n", c->name,
                    l->layer);
            ok = 0;
            continue;
        }
        if (l->mask != DR_COMPARE_MASK_ALL && !s.has_masks) {
            fprintf(out, "  %s: no coverage layers, so no '%s' mask\n", c->name,
                    mask_words[l->mask]);
            ok = 0;
            continue;
        }
        const dr_compare_stats *st = dr_compare_report_stats(r, (size_t)layer, (dr_compare_mask)l->mask);
        double v = metric_value(st, l->metric);
        if (!(v <= l->limit)) {
            fprintf(out, "  %s: %s/%s %s = %.6g > %.6g\n", c->name, l->layer,
                    mask_words[l->mask], metric_words[l->metric], v, l->limit);
            ok = 0;
        }
        /* fail_percent holds once per layer × mask named in the limits. */
        int first_of_pair = 1;
        for (size_t k = 0; k < i; k++)
            first_of_pair &= !(c->limits[k].mask == l->mask &&
                               strcmp(c->limits[k].layer, l->layer) == 0);
        if (first_of_pair && c->has_fail_percent && st->percent_over_fail > c->fail_percent) {
            fprintf(out, "  %s: %s/%s: %.4g%% of pixels have |A - B| > %g (limit %g%%)\n",
                    c->name, l->layer, mask_words[l->mask], st->percent_over_fail, c->fail_abs,
                    c->fail_percent);
            ok = 0;
        }
    }
    if (c->has_silhouette_px) {
        if (!s.has_silhouette) {
            fprintf(out, "  %s: no coverage layers, so no silhouette deviation\n", c->name);
            ok = 0;
        } else if (!(s.silhouette_max_px <= c->silhouette_px)) {
            fprintf(out, "  %s: silhouette deviation %.3f px > %.3f px\n", c->name,
                    s.silhouette_max_px, c->silhouette_px);
            ok = 0;
        }
    }
    return ok;
}

static void print_row(const suite_case *c, const dr_compare_report *r, int passed)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    const dr_compare_stats *interior =
        dr_compare_report_stats(r, 0, s.has_masks ? DR_COMPARE_MASK_INTERIOR : DR_COMPARE_MASK_ALL);
    const dr_compare_stats *sil =
        dr_compare_report_stats(r, 0, s.has_masks ? DR_COMPARE_MASK_SILHOUETTE : DR_COMPARE_MASK_ALL);
    char backends_text[64];
    snprintf(backends_text, sizeof backends_text, "%s/%s", c->test_name, c->reference_name);
    printf("%-24s %-18s %9s %11.4g %11.4g %11.4g %11.4g %8.3f %s\n", c->name, backends_text, "",
           interior->max_abs, interior->mean_abs, sil->max_abs, sil->mean_abs,
           s.has_silhouette ? s.silhouette_max_px : 0.0, passed ? "PASS" : "FAIL");
}

/* Renders and compares one case. Returns 1 passed, 0 failed; *report_out
 * gets the JSON of the comparison (or of the error). */
static int run_case(const suite_case *c, json_t **report_out)
{
    dr_error err;
    dr_error_clear(&err);
    dr_scene *scene = NULL;
    dr_render_result *test = NULL, *reference = NULL;
    dr_compare_report *report = NULL;
    int passed = 0;
    *report_out = NULL;
    dr_status st = dr_scene_load(c->scene_path, NULL, &scene, &err);
    if (st != DR_OK)
        dr_error_prefix(&err, "case '%s': scene", c->name);
    if (st == DR_OK)
        st = render_with(c->test, scene, c, &test, &err);
    if (st == DR_OK)
        st = render_with(c->reference, scene, c, &reference, &err);
    char label_t[160], label_r[160];
    snprintf(label_t, sizeof label_t, "%s [%s]", c->name, c->test_name);
    snprintf(label_r, sizeof label_r, "%s [%s]", c->name, c->reference_name);
    if (st == DR_OK) {
        dr_compare_desc desc = {0};
        desc.test = result_view(test, label_t);
        desc.reference = result_view(reference, label_r);
        if (c->has_fail_percent)
            desc.fail_abs = desc.warn_abs = c->fail_abs;
        st = dr_compare_run(&desc, &report, &err);
    }
    if (st != DR_OK) {
        char backends_text[64];
        snprintf(backends_text, sizeof backends_text, "%s/%s", c->test_name, c->reference_name);
        printf("%-24s %-18s %9s %s\n", c->name, backends_text, "ERROR", "FAIL");
        printf("  %s\n", err.message);
        *report_out = json_pack("{s:s,s:s,s:b}", "case", c->name, "error", err.message,
                                "passed", 0);
    } else {
        FILE *notes = tmpfile();
        passed = check_limits(c, report, notes ? notes : stdout);
        print_row(c, report, passed);
        if (notes) {
            rewind(notes);
            int ch;
            while ((ch = fgetc(notes)) != EOF)
                putchar(ch);
            fclose(notes);
        }
        *report_out = cli_compare_report_json(report, label_t, label_r);
        if (*report_out) {
            json_object_set_new(*report_out, "case", json_string(c->name));
            json_object_set_new(*report_out, "passed", json_boolean(passed));
        }
    }
    dr_compare_report_destroy(report);
    dr_render_result_destroy(test);
    dr_render_result_destroy(reference);
    dr_scene_destroy(scene);
    return passed;
}

/* ---- the command ------------------------------------------------------------ */

static const cli_option validate_options[] = {
    {"--json", CLI_OPTION_VALUE, "REPORT.json", "write every case's comparison as JSON"},
};

void cli_validate_print_overview(FILE *out)
{
    fputs("             dropref validate SUITE.json [--json REPORT.json]\n", out);
}

static void print_validate_help(FILE *out)
{
    fputs("Usage: dropref validate SUITE.json [options]\n"
          "\n"
          "Renders every case of a dropref-suite/1 file with two backends (by\n"
          "default the GL path against the model with the hemisphere\n"
          "silhouette), compares them as 'dropref compare' does and holds each\n"
          "to its thresholds: per layer and mask max_abs / mean_abs / rmse /\n"
          "mean_rel, silhouette_px, fail_abs + fail_percent. Backends: gl (the\n"
          "GL path), gl-exact-normal (the GL path with the per-fragment sphere\n"
          "normal), gl-impostor (the GL path with ray-cast sphere impostors),\n"
          "model (the oracle, hemisphere silhouette), model-exact (the oracle,\n"
          "exact sphere outline). One table row per case; exit status 0\n"
          "when every case passes, 1 when one fails (a GL case where no GL\n"
          "context can be made fails with the reason, as do a missing scene and\n"
          "NaN/Inf), 2 bad command line.\n"
          "\nOptions:\n",
          out);
    cli_args_print_help(out, validate_options, COUNT(validate_options));
}

int cli_validate_run(int argc, char **argv)
{
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        print_validate_help(stdout);
        return CLI_EXIT_OK;
    }
    if (argc < 2 || argv[1][0] == '-') {
        fputs("dropref validate: missing SUITE.json (see 'dropref validate --help')\n", stderr);
        return CLI_EXIT_USAGE;
    }
    const char *suite_path = argv[1];
    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    if (cli_args_parse(&args, validate_options, COUNT(validate_options), argc - 2, argv + 2,
                       &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s (see 'dropref validate --help')\n", err.message);
        return CLI_EXIT_USAGE;
    }
    json_t *root = NULL;
    if (load_suite(suite_path, &root, &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        return CLI_EXIT_FAILURE;
    }
    const json_t *cases = json_object_get(root, "cases");
    size_t count = json_array_size(cases);
    suite_case *parsed = calloc(count, sizeof *parsed);
    if (!parsed) {
        json_decref(root);
        fputs("dropref validate: out of memory\n", stderr);
        return CLI_EXIT_FAILURE;
    }
    /* Every case is checked before anything renders: a typo fails fast. */
    for (size_t i = 0; i < count; i++)
        if (parse_case(json_array_get(cases, i), suite_path, i, &parsed[i], &err) != DR_OK) {
            fprintf(stderr, "dropref validate: %s\n", err.message);
            free(parsed);
            json_decref(root);
            return CLI_EXIT_FAILURE;
        }
    printf("%-24s %-18s %9s %11s %11s %11s %11s %8s %s\n", "case", "test/reference", "",
           "int_max", "int_mean", "sil_max", "sil_mean", "edge_px", "result");
    json_t *reports = json_array();
    size_t failed = 0;
    for (size_t i = 0; i < count; i++) {
        json_t *report = NULL;
        failed += (size_t)!run_case(&parsed[i], &report);
        if (reports && report)
            json_array_append_new(reports, report);
        else
            json_decref(report);
    }
    printf("%zu of %zu cases passed\n", count - failed, count);
    int code = failed ? CLI_EXIT_FAILURE : CLI_EXIT_OK;
    const char *json_path = cli_args_text(&args, "--json");
    if (json_path) {
        json_t *out = json_pack("{s:s,s:s,s:O,s:b}", "format", "dropref-validate/1", "suite",
                                suite_path, "cases", reports, "passed", failed == 0);
        if (!out || cli_write_json_file(out, json_path, &err) != DR_OK) {
            fprintf(stderr, "dropref validate: %s\n", out ? err.message : "out of memory");
            code = CLI_EXIT_FAILURE;
        }
        json_decref(out);
    }
    json_decref(reports);
    free(parsed);
    json_decref(root);
    fflush(stdout);
    return code;
}
