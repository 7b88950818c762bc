/* test_cli_compare.c — `dropref compare` and `dropref validate` run as
 * child processes: exit codes (0 pass, 1 exceeded / failed, 2 bad command
 * line), the JSON report (parsed with jansson, values against the
 * differences written into the EXRs here), the verdict lines (fail, warn,
 * NaN), the heatmap PNG; a model-vs-model suite that must give zero error,
 * a suite with a missing scene, one that cannot be read, a typo located by
 * its JSON path, and two backends that differ: thresholds tighter than the
 * difference fail with the measured values, a negative control passes.
 *
 * Usage: test_cli_compare PATH_TO_DROPREF SOURCE_ROOT
 */
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "dropref/dr_image.h"
#include "harness.h"

static const char *dropref_path;
static char dir[256];
static char out_text[1 << 16], err_text[1 << 14];

static void slurp(const char *path, char *buffer, size_t size)
{
    FILE *f = fopen(path, "r");
    size_t n = f ? fread(buffer, 1, size - 1, f) : 0;
    buffer[n] = '\0';
    if (f)
        fclose(f);
}

/* Runs dropref with the words up to NULL; returns its exit status. */
static int run(const char *first, ...)
{
    char *argv[32];
    int argc = 0;
    argv[argc++] = (char *)(size_t)dropref_path; /* execv wants char *const[] */
    va_list ap;
    va_start(ap, first);
    for (const char *w = first; w && argc < 31; w = va_arg(ap, const char *))
        argv[argc++] = (char *)(size_t)w;
    va_end(ap);
    argv[argc] = NULL;
    char out_path[300], err_path[300];
    snprintf(out_path, sizeof out_path, "%s/stdout", dir);
    snprintf(err_path, sizeof err_path, "%s/stderr", dir);
    pid_t pid = fork();
    if (pid == 0) {
        int o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(o, 1);
        dup2(e, 2);
        execv(dropref_path, argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    slurp(out_path, out_text, sizeof out_text);
    slurp(err_path, err_text, sizeof err_text);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

enum { W = 8, H = 6 };

/* An EXR with beauty R,G,B = base (+ the differences), A and id.id. */
static void write_exr(const char *path, int width, int height, int differ, float nan_at_0)
{
    static float r[64 * 64], g[64 * 64], b[64 * 64], a[64 * 64], id[64 * 64];
    for (int i = 0; i < width * height; i++) {
        r[i] = g[i] = b[i] = 0.5f;
        a[i] = 0.0f;
        id[i] = -1.0f;
    }
    if (differ) {
        r[1 * width + 2] += 0.25f; /* max_abs 0.25 at (2,1) */
        b[4 * width + 5] -= 0.125f;
    }
    if (nan_at_0 != 0.0f)
        g[0] = nan_at_0;
    dr_exr_channel ch[5] = {{"R", r}, {"G", g}, {"B", b}, {"A", a}, {"id.id", id}};
    dr_exr_desc d = {0};
    d.width = width;
    d.height = height;
    d.channels = ch;
    d.channel_count = 5;
    dr_error err;
    if (dr_exr_write(path, &d, &err) != DR_OK) {
        fprintf(stderr, "writing %s: %s\n", path, err.message);
        exit(EXIT_FAILURE);
    }
}

static void test_compare(void)
{
    char a[300], b[300], c[300], n[300], json[300], heat[300];
    snprintf(a, sizeof a, "%s/a.exr", dir);
    snprintf(b, sizeof b, "%s/b.exr", dir);
    snprintf(c, sizeof c, "%s/c.exr", dir);
    snprintf(n, sizeof n, "%s/n.exr", dir);
    snprintf(json, sizeof json, "%s/report.json", dir);
    snprintf(heat, sizeof heat, "%s/heat.png", dir);
    write_exr(a, W, H, 1, 0.0f);
    write_exr(b, W, H, 0, 0.0f);
    write_exr(c, H, W, 0, 0.0f);
    write_exr(n, W, H, 0, NAN);

    int rc = run("compare", b, b, NULL);
    th_check(rc == 0, "identical images: exit %d (0)", rc);
    rc = run("compare", a, b, "--json", json, "--heatmap", heat, NULL);
    th_check(rc == 1, "differing images, default --fail 1e-6: exit %d (1)", rc);
    th_check(strstr(out_text, "FAILURE") != NULL, "stdout says FAILURE");
    /* The outputs are checked before the images are read: neither may
     * replace an input or a directory, and each has its format's name. */
    rc = run("compare", a, b, "--json", a, NULL);
    th_check(rc == 2 && strstr(err_text, "--json") && strstr(err_text, "must end in .json"),
             "--json onto the input image: exit %d (2), stderr: %s", rc, err_text);
    char copy[300];
    snprintf(copy, sizeof copy, "%s/a.png", dir);
    rc = run("compare", a, b, "--heatmap", dir, NULL);
    th_check(rc == 2 && strstr(err_text, "--heatmap") && strstr(err_text, "must end in .png"),
             "--heatmap onto a directory: exit %d (2), stderr: %s", rc, err_text);
    rc = run("compare", a, b, "--json", json, "--heatmap", json, NULL);
    th_check(rc == 2 && strstr(err_text, "--heatmap"),
             "--heatmap with a .json name: exit %d (2), stderr: %s", rc, err_text);
    if (mkdir(copy, 0700) == 0) {
        rc = run("compare", a, b, "--heatmap", copy, NULL);
        th_check(rc == 2 && strstr(err_text, "is a directory"),
                 "--heatmap onto a directory named .png: exit %d (2), stderr: %s", rc, err_text);
        rmdir(copy);
    }
    rc = run("compare", a, b, "--fail", "0.3", NULL);
    th_check(rc == 0, "--fail 0.3 above the max 0.25: exit %d (0)", rc);
    /* 2 of 48 pixels over 0.1: 4.17 % */
    rc = run("compare", a, b, "--fail", "0.1", "--failpercent", "5", NULL);
    th_check(rc == 0, "--failpercent 5 > 4.17 %%: exit %d (0)", rc);
    rc = run("compare", a, b, "--fail", "0.1", "--failpercent", "4", NULL);
    th_check(rc == 1 && strstr(out_text, "FAIL beauty/all: 4.167% of 48 pixels over the fail "
                                         "threshold (> 4%)\nFAILURE\n"),
             "--failpercent 4 < 4.17 %%: exit %d (1): %s", rc, out_text);
    rc = run("compare", a, b, "--fail", "0.3", "--warn", "0.1", "--warnpercent", "4", NULL);
    th_check(rc == 0 && strstr(out_text, "WARN beauty/all: 4.167% of 48 pixels over the warn "
                                         "threshold (> 4%)\nWARNING\n"),
             "--warnpercent 4 < 4.17 %%: exit %d (0), a warning: %s", rc, out_text);
    rc = run("compare", a, b, "--fail", "0.2", "--failrelative", "0.6", NULL);
    th_check(rc == 0, "--failrelative 0.6 above the 0.5 relative error: exit %d (0)", rc);
    rc = run("compare", a, b, "--fail", "abc", NULL);
    th_check(rc == 2 && strstr(err_text, "--fail"), "--fail abc: exit %d (2), stderr: %s", rc,
             err_text);
    rc = run("compare", a, NULL);
    th_check(rc == 2, "one image: exit %d (2)", rc);
    rc = run("compare", a, b, "--mask", "inside", NULL);
    th_check(rc == 2, "--mask inside: exit %d (2)", rc);
    rc = run("compare", a, b, "--bogus", NULL);
    th_check(rc == 2, "unknown option: exit %d (2)", rc);
    rc = run("compare", a, c, NULL);
    th_check(rc == 1 && strstr(err_text, a) && strstr(err_text, c) && strstr(err_text, "8x6") &&
                 strstr(err_text, "6x8"),
             "size mismatch: exit %d (1), stderr names both files and sizes: %s", rc, err_text);
    rc = run("compare", a, b, "--layer", "front_diffuse", NULL);
    th_check(rc == 1 && strstr(err_text, "front_diffuse") && strstr(err_text, a),
             "known layer absent from A: exit %d (1), stderr names the layer and %s: %s", rc, a,
             err_text);
    /* A name outside the known layers is a usage error naming --layer, found
     * before any file is read: with files that do not exist it is still 2. */
    rc = run("compare", a, b, "--layer", "frnt", NULL);
    th_check(rc == 2 && strstr(err_text, "--layer") && strstr(err_text, "'frnt'"),
             "--layer frnt: exit %d (2), stderr names --layer and frnt: %s", rc, err_text);
    rc = run("compare", "/nonexistent/a.exr", "/nonexistent/b.exr", "--layer", "beauty,frnt",
             NULL);
    th_check(rc == 2 && strstr(err_text, "--layer") && strstr(err_text, "'frnt'") &&
                 !strstr(err_text, "nonexistent"),
             "--layer beauty,frnt before reading the files: exit %d (2), stderr: %s", rc,
             err_text);
    rc = run("compare", a, b, "--layer", "beauty,", NULL);
    th_check(rc == 2 && strstr(err_text, "--layer"), "--layer 'beauty,': exit %d (2): %s", rc,
             err_text);
    rc = run("compare", b, b, "--layer", "beauty", NULL);
    th_check(rc == 0, "--layer beauty on identical images: exit %d (0): %s", rc, err_text);
    rc = run("compare", n, b, "--fail", "1e9", NULL);
    char nan_line[400];
    snprintf(nan_line, sizeof nan_line, "FAIL: NaN/Inf: 1 values, first in %s channel G at (0, 0)\n",
             n);
    th_check(rc == 1 && strstr(out_text, nan_line) && strstr(out_text, "FAILURE\n"),
             "NaN with a huge --fail: exit %d (1), '%s' in: %s", rc, nan_line, out_text);
    rc = run("compare", b, n, "--fail", "1e9", NULL);
    th_check(rc == 1, "NaN in the reference: exit %d (1)", rc);
    char missing[300];
    snprintf(missing, sizeof missing, "%s/none.exr", dir);
    rc = run("compare", missing, b, NULL);
    th_check(rc == 1 && strstr(err_text, "none.exr"), "missing file: exit %d (1): %s", rc,
             err_text);

    /* The report of the a-vs-b run. */
    json_error_t jerr;
    json_t *root = json_load_file(json, 0, &jerr);
    if (th_check(root != NULL, "report parses: %s", jerr.text)) {
        json_t *all = json_object_get(json_object_get(json_object_get(root, "layers"), "beauty"),
                                      "all");
        double max_abs = json_real_value(json_object_get(all, "max_abs"));
        double mean_abs = json_real_value(json_object_get(all, "mean_abs"));
        th_measure_le("report max_abs - 0.25", fabs(max_abs - 0.25), 0.0);
        th_measure_le("report mean_abs - 0.375/144", fabs(mean_abs - 0.375 / 144.0), 1e-17);
        th_check(json_integer_value(json_object_get(all, "pixels")) == 48, "pixels 48");
        th_check(json_is_false(json_object_get(root, "passed")), "passed: false");
        th_check(json_is_string(json_object_get(root, "format")) &&
                     json_is_object(json_object_get(root, "settings")) &&
                     json_is_object(json_object_get(root, "silhouette")) &&
                     json_is_object(json_object_get(root, "nonfinite")) &&
                     json_object_get(all, "psnr") && json_object_get(all, "rmse") &&
                     json_object_get(all, "mean_rel") && json_object_get(all, "percent_over_fail"),
                 "report has format, settings, silhouette, nonfinite, psnr, rmse, mean_rel, "
                 "percent_over_fail");
        th_check(json_is_object(json_object_get(
                     json_object_get(json_object_get(root, "layers"), "beauty"), "interior")),
                 "report has the interior mask");
        json_decref(root);
    }
    dr_float_image img = {0};
    dr_error err;
    if (th_check(dr_image_read_linear(heat, &img, &err) == DR_OK, "heatmap reads back: %s",
                 err.message)) {
        /* 8 px wide: scaled by 24 to 192, legend 28 rows below */
        th_check(img.width == 192 && img.height == 6 * 24 + 28, "heatmap %dx%d (192x172)",
                 img.width, img.height);
        dr_float_image_free(&img);
    }
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) == EOF || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(EXIT_FAILURE);
    }
}

static void test_validate(const char *source_root)
{
    char suite[300], bad[300], report[300], text[2048];
    snprintf(suite, sizeof suite, "%s/suite.json", dir);
    snprintf(bad, sizeof bad, "%s/bad.json", dir);
    snprintf(report, sizeof report, "%s/validate.json", dir);
    snprintf(text, sizeof text,
             "{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"self\", \"scene\": "
             "\"%s/golden/scenes/single_ortho.json\", \"backends\": [\"model\", \"model\"], "
             "\"spp\": 2, \"thresholds\": {\"beauty\": {\"interior\": {\"max_abs\": 0, "
             "\"mean_abs\": 0}, \"silhouette\": {\"max_abs\": 0}, \"all\": {\"rmse\": 0}}, "
             "\"silhouette_px\": 0, \"fail_abs\": 0, \"fail_percent\": 0}}]}",
             source_root);
    write_text(suite, text);
    /* The report may not replace the suite (checked before anything runs). */
    int rc = run("validate", suite, "--json", suite, NULL);
    th_check(rc == 2 && strstr(err_text, "is the input file"),
             "validate --json onto the suite: exit %d (2), stderr: %s", rc, err_text);
    rc = run("validate", suite, "--json", report, NULL);
    printf("%s", out_text);
    th_check(rc == 0 && strstr(out_text, "PASS"), "model vs model: exit %d (0), PASS; %s", rc,
             err_text);
    json_error_t jerr;
    json_t *root = json_load_file(report, 0, &jerr);
    if (th_check(root != NULL, "validate report parses: %s", jerr.text)) {
        json_t *c0 = json_array_get(json_object_get(root, "cases"), 0);
        json_t *all = json_object_get(json_object_get(json_object_get(c0, "layers"), "beauty"),
                                      "all");
        double max_abs = json_number_value(json_object_get(all, "max_abs"));
        th_measure_le("model vs model: beauty max_abs", max_abs, 0.0);
        th_check(json_is_true(json_object_get(c0, "passed")), "case passed in the report");
        json_decref(root);
    }
    /* A scene that is not there: the case fails and says which file. */
    write_text(bad, "{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"gone\", "
                    "\"scene\": \"missing_scene.json\", \"backends\": [\"model\", \"model\"]}]}");
    rc = run("validate", bad, NULL);
    th_check(rc == 1 && strstr(out_text, "missing_scene.json"),
             "missing scene: exit %d (1), output names the scene: %s", rc, out_text);
    /* A typo in the thresholds is an error naming the file and the JSON path. */
    write_text(bad, "{\"format\": \"dropref-suite/1\", \"cases\": [{\"name\": \"t\", "
                    "\"scene\": \"x.json\", \"thresholds\": {\"beauty\": {\"interior\": "
                    "{\"maxabs\": 1}}}}]}");
    rc = run("validate", bad, NULL);
    char expected[700];
    snprintf(expected, sizeof expected,
             "dropref validate: %s: $.cases[0].thresholds.beauty.interior.maxabs: unknown "
             "metric",
             bad);
    th_check(rc == 1 && strstr(err_text, expected), "unknown metric: exit %d (1), stderr: %s",
             rc, err_text);
    /* A suite that cannot be read says so and why (not "-1:-1"). */
    char missing[300];
    snprintf(missing, sizeof missing, "%s/missing.json", dir);
    rc = run("validate", missing, NULL);
    snprintf(expected, sizeof expected,
             "dropref validate: %s: cannot read: No such file or directory\n", missing);
    th_check(rc == 1 && strcmp(err_text, expected) == 0,
             "missing suite: exit %d (1), stderr: %s", rc, err_text);
    rc = run("validate", NULL);
    th_check(rc == 2, "validate without a suite: exit %d (2)", rc);

    /* Where the backends differ (docs/model.md §3: a view-axis hemisphere
     * misses a crescent of an off-axis droplet), thresholds tighter than
     * the difference fail with each breach under the case's row, and a
     * negative control ("expect": "fail") on the same pair passes. */
    snprintf(text, sizeof text,
             "{\"format\": \"dropref-suite/1\", \"cases\": [\n"
             " {\"name\": \"tight\", \"scene\": "
             "\"%s/tests/validate/scenes/off_axis_view_axis.json\",\n"
             "  \"backends\": [\"model-exact\", \"model\"], \"thresholds\": {\"beauty\": "
             "{\"all\": {\"max_abs\": 0.001}}, \"silhouette_px\": 0.5}},\n"
             " {\"name\": \"control\", \"scene\": "
             "\"%s/tests/validate/scenes/off_axis_view_axis.json\", \"expect\": \"fail\",\n"
             "  \"backends\": [\"model-exact\", \"model\"], \"thresholds\": {\"beauty\": "
             "{\"all\": {\"max_abs\": 0.001}}, \"silhouette_px\": 0.5}}]}\n",
             source_root, source_root);
    write_text(suite, text);
    rc = run("validate", suite, "--json", report, NULL);
    printf("%s", out_text);
    th_check(rc == 1 && strstr(out_text, "1 of 2 cases passed\n"), "tight fails: exit %d (1)",
             rc);
    root = json_load_file(report, 0, &jerr);
    if (th_check(root != NULL, "validate report parses: %s", jerr.text)) {
        json_t *cases = json_object_get(root, "cases");
        json_t *c0 = json_array_get(cases, 0), *c1 = json_array_get(cases, 1);
        /* The lines under the row carry the measured values of the report. */
        double max_abs = json_number_value(json_object_get(
            json_object_get(json_object_get(json_object_get(c0, "layers"), "beauty"), "all"),
            "max_abs"));
        double edge_px =
            json_number_value(json_object_get(json_object_get(c0, "silhouette"), "max_px"));
        char line[200];
        snprintf(line, sizeof line, "  tight: beauty/all max_abs = %.6g > 0.001\n", max_abs);
        th_check(max_abs > 0.001 && strstr(out_text, line), "stdout has '%s'", line);
        snprintf(line, sizeof line, "  tight: silhouette deviation %.3f px > 0.500 px\n",
                 edge_px);
        th_check(edge_px > 0.5 && strstr(out_text, line), "stdout has '%s'", line);
        th_check(json_is_false(json_object_get(json_array_get(cases, 0), "passed")) &&
                     json_is_true(json_object_get(c1, "passed")) &&
                     strcmp(json_string_value(json_object_get(c1, "expect")), "fail") == 0 &&
                     json_is_false(json_object_get(root, "passed")),
                 "report: tight failed, the control passed with \"expect\": \"fail\"");
        json_decref(root);
    }

    /* A suite that is not there: no "-1:-1" place in the message. */
    rc = run("validate", "no_such_suite.json", NULL);
    th_check(rc == 1 && strstr(err_text, "no_such_suite.json") && !strstr(err_text, "-1"),
             "missing suite: exit %d (1), stderr: %s", rc, err_text);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: test_cli_compare DROPREF SOURCE_ROOT\n");
        return EXIT_FAILURE;
    }
    dropref_path = argv[1];
    snprintf(dir, sizeof dir, "/tmp/test_cli_compare_XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    test_compare();
    test_validate(argv[2]);
    char command[400];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (system(command) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return th_finish("test_cli_compare");
}
