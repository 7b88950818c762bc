/* test_suite_parse.c — dr_suite_load on malformed suites: each one is
 * refused with its status and the exact message "FILE: JSON-PATH: what"
 * (or "FILE:LINE:COLUMN: ..." for JSON syntax, "FILE: cannot read: why" for
 * a file that cannot be read); a good suite loads with every field, the
 * limits in the file's order, paths resolved against the suite's
 * directory; the project's golden suite loads.
 *
 * Usage: test_suite_parse SOURCE_ROOT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dropref/dr_suite.h"
#include "harness.h"

static char dir[256];
static char suite_path[300];

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) == EOF || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(EXIT_FAILURE);
    }
}

/* A suite whose one case holds `case_body` (inside the case's braces). */
static void one_case(char *out, size_t size, const char *case_body)
{
    snprintf(out, size,
             "{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\", \"scene\": "
             "\"s.json\"%s%s}]}",
             case_body[0] ? ", " : "", case_body);
}

/* Loads text as a suite; it must fail with `status` and the message
 * "<suite><separator><expected>" exactly. */
static void refused_with(const char *text, dr_status status, const char *separator,
                         const char *expected)
{
    write_text(suite_path, text);
    dr_suite *suite = NULL;
    dr_error err;
    dr_error_clear(&err);
    dr_status st = dr_suite_load(suite_path, &suite, &err);
    char want[1400];
    snprintf(want, sizeof want, "%s%s%s", suite_path, separator, expected);
    th_check(st == status && suite == NULL && strcmp(err.message, want) == 0,
             "refused with status %d (%d):\n  got:  %s\n  want: %s", (int)st, (int)status,
             err.message, want);
    dr_suite_destroy(suite);
}

/* "FILE: $.path: what". */
static void refused(const char *text, dr_status status, const char *expected)
{
    refused_with(text, status, ": ", expected);
}

/* "FILE:LINE:COLUMN: what" (jansson's place and words). */
static void refused_syntax(const char *text, const char *expected)
{
    refused_with(text, DR_ERR_PARSE, ":", expected);
}

static void refused_case(const char *case_body, const char *expected)
{
    char text[2048];
    one_case(text, sizeof text, case_body);
    refused(text, DR_ERR_INVALID, expected);
}

static void test_malformed(void)
{
    const char *layers = "beauty, front_diffuse, front_specular, back_diffuse, back_specular, "
                         "env_reflection, env_refraction, background, environment, reflected, "
                         "transmitted, internal_1, internal_2plus, multi_droplet, opaque_direct, "
                         "opaque_indirect, depth, normal, ";
    char expected[1024];

    /* The file itself. */
    char missing[300];
    snprintf(missing, sizeof missing, "%s/missing.json", dir);
    dr_suite *suite = NULL;
    dr_error err;
    dr_status st = dr_suite_load(missing, &suite, &err);
    snprintf(expected, sizeof expected, "%s: cannot read: No such file or directory", missing);
    th_check(st == DR_ERR_IO && strcmp(err.message, expected) == 0, "missing file: %s",
             err.message);
    st = dr_suite_load(dir, &suite, &err);
    snprintf(expected, sizeof expected, "%s: cannot read: Is a directory", dir);
    th_check(st == DR_ERR_IO && strcmp(err.message, expected) == 0, "a directory: %s",
             err.message);

    /* JSON syntax, a duplicate key and an overflowing number: line:column. */
    refused_syntax("{\"format\": \"dropref-suite/1\",\n \"cases\": [}",
                   "2:12: unexpected token near '}'");
    refused_syntax("{\"format\": \"dropref-suite/1\",\n \"format\": \"x\", \"cases\": []}",
                   "2:9: duplicate object key near '\"format\"'");
    refused_syntax("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\", \"scene\": \"s\",\n"
                   "  \"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 1,\n \"max_abs\": 2}}}}]}",
                   "3:10: duplicate object key near '\"max_abs\"'");
    refused_syntax("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\", \"scene\": "
                   "\"s\", \"spp\": 1e999}]}",
                   "1:80: real number overflow near '1e999'");

    /* The top level. */
    refused("[]", DR_ERR_INVALID, "$: must be an object (got an array)");
    refused("{\"cases\": []}", DR_ERR_INVALID, "$: missing required key \"format\"");
    refused("{\"format\": 1}", DR_ERR_INVALID, "$.format: must be a string (got an integer)");
    refused("{\"format\": \"dropref-suite/2\", \"cases\": []}", DR_ERR_INVALID,
            "$.format: must be \"dropref-suite/1\" (got \"dropref-suite/2\")");
    refused("{\"format\": \"dropref-suite/1\", \"case\": []}", DR_ERR_INVALID,
            "$.case: unknown key (allowed: format, description, cases)");
    refused("{\"format\": \"dropref-suite/1\", \"description\": 3, \"cases\": []}",
            DR_ERR_INVALID, "$.description: must be a string (got an integer)");
    refused("{\"format\": \"dropref-suite/1\"}", DR_ERR_INVALID,
            "$: missing required key \"cases\"");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": []}", DR_ERR_INVALID,
            "$.cases: must be a non-empty array of cases (got an array, empty)");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": {}}", DR_ERR_INVALID,
            "$.cases: must be a non-empty array of cases (got an object)");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"a\", \"scene\": \"s\"}, "
            "\"b\"]}",
            DR_ERR_INVALID, "$.cases[1]: must be an object (got a string)");

    /* A case's keys. */
    refused_case("\"scenes\": 1",
                 "$.cases[0].scenes: unknown key (allowed: name, scene, backends, spp, expect, "
                 "thresholds, description)");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": [{\"scene\": \"s\"}]}", DR_ERR_INVALID,
            "$.cases[0]: missing required key \"name\"");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"\", \"scene\": \"s\"}]}",
            DR_ERR_INVALID, "$.cases[0].name: must not be empty");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\", \"scene\": [1]}]}",
            DR_ERR_INVALID, "$.cases[0].scene: must be a string (got an array)");
    refused("{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\"}]}", DR_ERR_INVALID,
            "$.cases[0]: missing required key \"scene\"");
    refused_case("\"description\": false",
                 "$.cases[0].description: must be a string (got a boolean)");
    refused_case("\"backends\": [\"gl\"]",
                 "$.cases[0].backends: must be an array of two backend names [test, reference] "
                 "(got an array of another length)");
    refused_case("\"backends\": \"gl\"",
                 "$.cases[0].backends: must be an array of two backend names [test, reference] "
                 "(got a string)");
    refused_case("\"backends\": [3, \"model\"]",
                 "$.cases[0].backends[0]: must be a string (got an integer)");
    refused_case("\"backends\": [\"gl\", \"oracle\"]",
                 "$.cases[0].backends[1]: \"oracle\": unknown backend 'oracle' (one of model, gl, "
                 "physical); or one of the named variants \"gl\", \"gl-exact-normal\", "
                 "\"gl-impostor\", \"model\", \"model-exact\", \"physical\"");
    refused_case("\"backends\": [\"gl:geometry=sphere\", \"model\"]",
                 "$.cases[0].backends[0]: \"gl:geometry=sphere\": backend gl: option geometry: "
                 "expected one of scene, tessellation, impostor, got 'sphere'");
    refused_case("\"backends\": [\"gl:no_culling\", \"model\"]",
                 "$.cases[0].backends[0]: \"gl:no_culling\": backend gl: unknown option "
                 "'no_culling' (did you mean 'no_cull'? it takes geometry, no_cull, no_cascade, "
                 "exact_normal, debug)");
    refused_case("\"backends\": [\"gl\", \"model:silhouette=round\"]",
                 "$.cases[0].backends[1]: \"model:silhouette=round\": silhouette must be exact or "
                 "hemisphere (got 'round')");
    refused_case("\"spp\": 0", "$.cases[0].spp: must be in [1, 1048576] (got 0)");
    refused_case("\"spp\": 1048577", "$.cases[0].spp: must be in [1, 1048576] (got 1048577)");
    refused_case("\"spp\": 2.0", "$.cases[0].spp: must be an integer (got a number)");
    refused_case("\"expect\": \"maybe\"",
                 "$.cases[0].expect: must be one of \"pass\", \"fail\" (got \"maybe\")");
    refused_case("\"expect\": true", "$.cases[0].expect: must be a string (got a boolean)");
    refused_case("\"expect\": \"fail\"",
                 "$.cases[0].expect: \"fail\" needs thresholds to break (the case has none)");
    refused_case("\"expect\": \"fail\", \"thresholds\": {}",
                 "$.cases[0].expect: \"fail\" needs thresholds to break (the case has none)");

    /* Thresholds. */
    refused_case("\"thresholds\": []", "$.cases[0].thresholds: must be an object (got an array)");
    snprintf(expected, sizeof expected,
             "$.cases[0].thresholds.beuty: unknown key (allowed: a layer: %sor silhouette_px, "
             "fail_abs, fail_percent)",
             layers);
    refused_case("\"thresholds\": {\"beuty\": {}}", expected);
    refused_case("\"thresholds\": {\"beauty\": 1}",
                 "$.cases[0].thresholds.beauty: must be an object (got an integer)");
    refused_case("\"thresholds\": {\"beauty\": {\"inside\": {}}}",
                 "$.cases[0].thresholds.beauty.inside: unknown mask (allowed: all, background, "
                 "interior, silhouette)");
    refused_case("\"thresholds\": {\"depth\": {\"interior\": 0.5}}",
                 "$.cases[0].thresholds.depth.interior: must be an object (got a number)");
    refused_case("\"thresholds\": {\"beauty\": {\"interior\": {\"maxabs\": 1}}}",
                 "$.cases[0].thresholds.beauty.interior.maxabs: unknown metric (allowed: "
                 "max_abs, mean_abs, rmse, mean_rel)");
    refused_case("\"thresholds\": {\"beauty\": {\"interior\": {\"max_abs\": -1}}}",
                 "$.cases[0].thresholds.beauty.interior.max_abs: must be >= 0 (got -1)");
    refused_case("\"thresholds\": {\"beauty\": {\"interior\": {\"rmse\": \"0.1\"}}}",
                 "$.cases[0].thresholds.beauty.interior.rmse: must be a number (got a string)");
    refused_case("\"thresholds\": {\"normal\": {\"all\": {\"mean_rel\": null}}}",
                 "$.cases[0].thresholds.normal.all.mean_rel: must be a number (got null)");
    refused_case("\"thresholds\": {\"silhouette_px\": -0.5}",
                 "$.cases[0].thresholds.silhouette_px: must be >= 0 (got -0.5)");
    refused_case("\"thresholds\": {\"silhouette_px\": true}",
                 "$.cases[0].thresholds.silhouette_px: must be a number (got a boolean)");
    refused_case("\"thresholds\": {\"fail_abs\": 0.1, \"fail_percent\": 150}",
                 "$.cases[0].thresholds.fail_percent: must be in [0, 100] (got 150)");
    refused_case("\"thresholds\": {\"fail_abs\": -0.1, \"fail_percent\": 1}",
                 "$.cases[0].thresholds.fail_abs: must be >= 0 (got -0.1)");
    refused_case("\"thresholds\": {\"fail_abs\": 0.1}",
                 "$.cases[0].thresholds: fail_abs and fail_percent go together (give both or "
                 "neither)");
    refused_case("\"thresholds\": {\"fail_percent\": 1}",
                 "$.cases[0].thresholds: fail_abs and fail_percent go together (give both or "
                 "neither)");

    /* The path of a later case, deep in its thresholds. */
    refused("{\"format\": \"dropref-suite/1\", \"cases\": ["
            "{\"name\": \"a\", \"scene\": \"s\"}, {\"name\": \"b\", \"scene\": \"s\"}, "
            "{\"name\": \"c\", \"scene\": \"s\", \"thresholds\": {\"beauty\": {\"interior\": "
            "{\"max_abs\": 0.5, \"mean_abs\": -2e-3}}}}]}",
            DR_ERR_INVALID,
            "$.cases[2].thresholds.beauty.interior.mean_abs: must be >= 0 (got -0.002)");
}

static int same_limit(const dr_limit *l, dr_limit_kind kind, const char *layer,
                      dr_compare_mask mask, dr_limit_metric metric, double max)
{
    return l->kind == kind && l->max == max && !l->has_warn &&
           (kind != DR_LIMIT_METRIC && kind != DR_LIMIT_PERCENT
                ? l->layer == NULL
                : l->layer && strcmp(l->layer, layer) == 0 && l->mask == mask &&
                      (kind != DR_LIMIT_METRIC || l->metric == metric));
}

static void test_good(void)
{
    write_text(suite_path,
               "{\"format\": \"dropref-suite/1\", \"description\": \"two cases\", \"cases\": [\n"
               " {\"name\": \"first\", \"scene\": \"scenes/a.json\", \"description\": \"d\",\n"
               "  \"thresholds\": {\"silhouette_px\": 1.5,\n"
               "    \"beauty\": {\"interior\": {\"max_abs\": 0.1, \"mean_abs\": 0.01},\n"
               "                 \"all\": {\"rmse\": 0.2}},\n"
               "    \"depth\": {\"silhouette\": {\"mean_rel\": 3}},\n"
               "    \"fail_abs\": 0.05, \"fail_percent\": 2.5}},\n"
               " {\"name\": \"second\", \"scene\": \"/abs/b.json\", \"backends\": [\"model-exact\", "
               "\"gl-exact-normal\"], \"spp\": 7, \"expect\": \"fail\",\n"
               "  \"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 0}}}}]}\n");
    dr_suite *suite = NULL;
    dr_error err;
    if (!th_check(dr_suite_load(suite_path, &suite, &err) == DR_OK, "good suite loads: %s",
                  err.message))
        return;
    char scene[400];
    snprintf(scene, sizeof scene, "%s/scenes/a.json", dir);
    th_check(dr_suite_case_count(suite) == 2, "2 cases");
    th_check(strcmp(dr_suite_path(suite), suite_path) == 0, "suite path");
    th_check(strcmp(dr_suite_case_name(suite, 0), "first") == 0 &&
                 strcmp(dr_suite_case_scene(suite, 0), scene) == 0,
             "case 0: name, scene resolved against the suite's directory: %s",
             dr_suite_case_scene(suite, 0));
    th_check(strcmp(dr_suite_case_test_backend(suite, 0), "gl") == 0 &&
                 strcmp(dr_suite_case_reference_backend(suite, 0), "model") == 0 &&
                 dr_suite_case_spp(suite, 0) == 0 && !dr_suite_case_expect_fail(suite, 0),
             "case 0: defaults gl/model, the scene's spp, expect pass");
    size_t count = 0;
    double fail_abs = -1.0;
    const dr_limit *l = dr_suite_case_limits(suite, 0, &count, &fail_abs);
    th_check(fail_abs == 0.05, "case 0: fail_abs 0.05 (%g)", fail_abs);
    /* NaN first; each layer × mask's first metric followed by its percent
     * rule; the silhouette last, although the file gives it first. */
    const dr_compare_mask in = DR_COMPARE_MASK_INTERIOR, all = DR_COMPARE_MASK_ALL,
                          sil = DR_COMPARE_MASK_SILHOUETTE;
    int order = count == 9 &&
                same_limit(&l[0], DR_LIMIT_NONFINITE, NULL, all, DR_METRIC_MAX_ABS, 0.0) &&
                same_limit(&l[1], DR_LIMIT_METRIC, "beauty", in, DR_METRIC_MAX_ABS, 0.1) &&
                same_limit(&l[2], DR_LIMIT_PERCENT, "beauty", in, DR_METRIC_MAX_ABS, 2.5) &&
                same_limit(&l[3], DR_LIMIT_METRIC, "beauty", in, DR_METRIC_MEAN_ABS, 0.01) &&
                same_limit(&l[4], DR_LIMIT_METRIC, "beauty", all, DR_METRIC_RMSE, 0.2) &&
                same_limit(&l[5], DR_LIMIT_PERCENT, "beauty", all, DR_METRIC_MAX_ABS, 2.5) &&
                same_limit(&l[6], DR_LIMIT_METRIC, "depth", sil, DR_METRIC_MEAN_REL, 3.0) &&
                same_limit(&l[7], DR_LIMIT_PERCENT, "depth", sil, DR_METRIC_MAX_ABS, 2.5) &&
                same_limit(&l[8], DR_LIMIT_SILHOUETTE, NULL, all, DR_METRIC_MAX_ABS, 1.5);
    th_check(order, "case 0: 9 limits in the file's order (%zu)", count);
    th_check(strcmp(dr_suite_case_scene(suite, 1), "/abs/b.json") == 0 &&
                 strcmp(dr_suite_case_test_backend(suite, 1), "model-exact") == 0 &&
                 strcmp(dr_suite_case_reference_backend(suite, 1), "gl-exact-normal") == 0 &&
                 dr_suite_case_spp(suite, 1) == 7 && dr_suite_case_expect_fail(suite, 1),
             "case 1: absolute scene kept, backends, spp 7, expect fail");
    l = dr_suite_case_limits(suite, 1, &count, &fail_abs);
    th_check(count == 2 && fail_abs == 0.0 &&
                 same_limit(&l[1], DR_LIMIT_METRIC, "beauty", all, DR_METRIC_MAX_ABS, 0.0),
             "case 1: NaN + beauty/all max_abs 0, no percent rule");
    th_check(dr_suite_case_name(suite, 2) == NULL && dr_suite_case_limits(suite, 2, &count, NULL) ==
                                                         NULL && count == 0,
             "out of range: NULL");
    dr_suite_destroy(suite);

    /* A bare file name: the scene is relative to the working directory. */
    char cwd[300];
    if (th_check(getcwd(cwd, sizeof cwd) && chdir(dir) == 0, "chdir")) {
        write_text("bare.json", "{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"c\", "
                                "\"scene\": \"s.json\"}]}");
        th_check(dr_suite_load("bare.json", &suite, &err) == DR_OK &&
                     strcmp(dr_suite_case_scene(suite, 0), "s.json") == 0,
                 "bare suite name: scene s.json");
        dr_suite_destroy(suite);
        th_check(chdir(cwd) == 0, "chdir back");
    }

    th_check(dr_suite_backend_count() == 6 && strcmp(dr_suite_backend_name(0), "gl") == 0 &&
                 strcmp(dr_suite_backend_name(2), "gl-impostor") == 0 &&
                 strcmp(dr_suite_backend_name(4), "model-exact") == 0 &&
                 strcmp(dr_suite_backend_name(5), "physical") == 0 &&
                 dr_suite_backend_name(6) == NULL,
             "six backends");
}

static void test_golden(const char *source_root)
{
    char path[400];
    snprintf(path, sizeof path, "%s/golden/suite.json", source_root);
    dr_suite *suite = NULL;
    dr_error err;
    th_check(dr_suite_load(path, &suite, &err) == DR_OK && dr_suite_case_count(suite) >= 7,
             "golden/suite.json loads: %s", err.message);
    /* It holds a negative control: a case that must break its limits. */
    int negative = 0;
    for (size_t i = 0; suite && i < dr_suite_case_count(suite); i++)
        negative += dr_suite_case_expect_fail(suite, i);
    th_check(negative >= 1, "golden/suite.json has an expect \"fail\" case (%d)", negative);
    dr_suite_destroy(suite);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_suite_parse SOURCE_ROOT\n");
        return EXIT_FAILURE;
    }
    snprintf(dir, sizeof dir, "/tmp/test_suite_parse_XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    snprintf(suite_path, sizeof suite_path, "%s/suite.json", dir);
    test_malformed();
    test_good();
    test_golden(argv[1]);
    char command[400];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (system(command) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return th_finish("test_suite_parse");
}
