/* test_suite_run.c — the suite machinery detects a difference: cases run
 * through dr_suite_run_case on the oracle only (no GL needed), against an
 * independent brute-force diff of the two renders made here.
 *
 * scenes/off_axis_view_axis.json has a large droplet far off the view axis
 * with render.hemisphere_pole = "view_axis": the view-axis hemisphere
 * (backend "model") misses a crescent of the visible cap that the exact
 * sphere (backend "model-exact") covers (docs/model.md §3), so the two
 * images differ on a few rim pixels. Checked:
 *   - the report of model-exact vs model equals the brute-force diff of
 *     dr_render's two images (max, mean over beauty R,G,B; pixels whose
 *     coverage differs), and that difference is far from zero — so a
 *     comparison that measured nothing would fail here;
 *   - thresholds tighter than the difference fail, naming each breach;
 *   - an expect "fail" case passes on it, and fails on model vs model,
 *     where its thresholds hold;
 *   - model vs model is exactly zero and passes;
 *   - a missing scene is a failed case that names the file.
 *
 * Usage: test_suite_run SOURCE_ROOT
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_suite.h"
#include "harness.h"

static char dir[256];

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) == EOF || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(EXIT_FAILURE);
    }
}

/* The brute-force diff of the beauty of two renders. */
typedef struct diff {
    double max_abs, mean_abs;
    size_t coverage_differs; /* pixels with A > 0.5 in one image only */
} diff;

static dr_image *render(const dr_scene *scene, dr_render_silhouette silhouette)
{
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.spp = 1;
    desc.silhouette = silhouette;
    dr_image *r = NULL;
    dr_error err;
    if (dr_render(&desc, &r, &err) != DR_OK) {
        printf("dr_render: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return r;
}

static diff brute_force(const char *scene_path)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (dr_scene_load(scene_path, NULL, &scene, &err) != DR_OK) {
        printf("dr_scene_load: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    dr_image *a = render(scene, DR_RENDER_SILHOUETTE_EXACT);
    dr_image *b = render(scene, DR_RENDER_SILHOUETTE_HEMISPHERE);
    size_t n = (size_t)dr_image_width(a) * (size_t)dr_image_height(a);
    static const char *const channels[3] = {"R", "G", "B"};
    diff d = {0.0, 0.0, 0};
    double sum = 0.0;
    for (int c = 0; c < 3; c++) {
        const float *pa = dr_image_channel(a, channels[c]);
        const float *pb = dr_image_channel(b, channels[c]);
        for (size_t p = 0; p < n; p++) {
            double e = fabs((double)pa[p] - (double)pb[p]);
            d.max_abs = e > d.max_abs ? e : d.max_abs;
            sum += e;
        }
    }
    d.mean_abs = sum / (double)(3 * n);
    const float *aa = dr_image_channel(a, "A");
    const float *ab = dr_image_channel(b, "A");
    for (size_t p = 0; p < n; p++)
        d.coverage_differs += (aa[p] > 0.5f) != (ab[p] > 0.5f);
    dr_image_destroy(a);
    dr_image_destroy(b);
    dr_scene_destroy(scene);
    return d;
}

/* A lower bound, printed as th_measure_le prints an upper one. */
static int measure_ge(const char *name, double measured, double bound)
{
    int ok = measured >= bound; /* NaN fails */
    printf("%-56s measured %.6g (at least %.3g) %s\n", name, measured, bound, ok ? "ok" : "FAIL");
    return th_check(ok, "%s: %.6g < %.3g", name, measured, bound);
}

static dr_suite_result *run_case(const dr_suite *suite, size_t index)
{
    dr_suite_result *r = NULL;
    dr_error err;
    if (dr_suite_run_case(suite, index, &r, &err) != DR_OK) {
        printf("dr_suite_run_case(%zu): %s\n", index, err.message);
        exit(EXIT_FAILURE);
    }
    return r;
}

static const dr_compare_stats *beauty(const dr_suite_result *r, dr_compare_mask mask)
{
    const dr_compare_report *report = dr_suite_result_report(r);
    return report ? dr_compare_report_stats(report, 0, mask) : NULL;
}

static int has_note(const dr_suite_result *r, const char *text)
{
    for (size_t i = 0; i < dr_suite_result_note_count(r); i++)
        if (strstr(dr_suite_result_note(r, i), text))
            return 1;
    return 0;
}

static void print_notes(const dr_suite_result *r)
{
    for (size_t i = 0; i < dr_suite_result_note_count(r); i++)
        printf("  %s: %s\n", dr_suite_result_case_name(r), dr_suite_result_note(r, i));
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_suite_run SOURCE_ROOT\n");
        return EXIT_FAILURE;
    }
    /* Absolute: the suite is written elsewhere, and a relative scene path
     * would be taken relative to it. */
    char cwd[256] = "", scene[512];
    if (argv[1][0] != '/' && !getcwd(cwd, sizeof cwd)) {
        perror("getcwd");
        return EXIT_FAILURE;
    }
    if ((size_t)snprintf(scene, sizeof scene, "%s%s%s/tests/validate/scenes/off_axis_view_axis.json",
                         cwd, cwd[0] ? "/" : "", argv[1]) >= sizeof scene) {
        fprintf(stderr, "source root too long: %s\n", argv[1]);
        return EXIT_FAILURE;
    }
    snprintf(dir, sizeof dir, "/tmp/test_suite_run_XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    char suite_path[300], text[8192];
    snprintf(suite_path, sizeof suite_path, "%s/suite.json", dir);
    const char *pair = "\"backends\": [\"model-exact\", \"model\"], \"spp\": 1";
    const char *same = "\"backends\": [\"model\", \"model\"], \"spp\": 1";
    const char *tight = "\"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 0.001, "
                        "\"mean_abs\": 0}}, \"silhouette_px\": 0.5}";
    snprintf(text, sizeof text,
             "{\"format\": \"dropref-suite/1\", \"cases\": [\n"
             " {\"name\": \"differ\", \"scene\": \"%s\", %s,\n"
             "  \"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 10}}}},\n"
             " {\"name\": \"tight\", \"scene\": \"%s\", %s, %s},\n"
             " {\"name\": \"negative\", \"scene\": \"%s\", %s, \"expect\": \"fail\", %s},\n"
             " {\"name\": \"negative_same\", \"scene\": \"%s\", %s, \"expect\": \"fail\", %s},\n"
             " {\"name\": \"same\", \"scene\": \"%s\", %s,\n"
             "  \"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 0, \"mean_abs\": 0}}, "
             "\"silhouette_px\": 0}},\n"
             " {\"name\": \"gone\", \"scene\": \"no_such_scene.json\", %s}]}\n",
             scene, pair, scene, pair, tight, scene, pair, tight, scene, same, tight, scene,
             same, same);
    if (strlen(text) + 1 >= sizeof text) {
        fprintf(stderr, "suite text too long\n");
        return EXIT_FAILURE;
    }
    write_text(suite_path, text);
    dr_suite *suite = NULL;
    dr_error err;
    if (!th_check(dr_suite_load(suite_path, &suite, &err) == DR_OK, "suite loads: %s",
                  err.message))
        return th_finish("test_suite_run");

    /* The report against the brute force, and the difference is real. */
    diff ref = brute_force(scene);
    dr_suite_result *r = run_case(suite, 0);
    const dr_compare_stats *all = beauty(r, DR_COMPARE_MASK_ALL);
    const dr_compare_report *report = dr_suite_result_report(r);
    if (th_check(all && report, "differ ran: %s", dr_suite_result_error(r))) {
        dr_compare_summary s;
        dr_compare_report_summary(report, &s);
        th_measure_le("differ: |report max_abs - brute force|", fabs(all->max_abs - ref.max_abs),
                      0.0);
        th_measure_le("differ: |report mean_abs - brute force| / brute force",
                      fabs(all->mean_abs - ref.mean_abs) / ref.mean_abs, 1e-12);
        /* The crescent is covered in one image only and lit: its radiance
         * differs from the sky's by far more than float noise. */
        measure_ge("differ: brute-force max_abs (the difference is real)", ref.max_abs, 0.1);
        measure_ge("differ: pixels whose coverage differs (brute force)",
                   (double)ref.coverage_differs, 1.0);
        measure_ge("differ: report silhouette deviation px",
                   s.has_silhouette ? s.silhouette_max_px : 0.0, 1.0);
        th_check(dr_suite_result_passed(r) && dr_suite_result_note_count(r) == 0,
                 "differ passes its loose threshold");
        th_check(strcmp(dr_suite_result_test_label(r), "differ [model-exact]") == 0 &&
                     strcmp(dr_suite_result_reference_label(r), "differ [model]") == 0,
                 "labels name case and backend");
    }
    dr_suite_result_destroy(r);

    /* Thresholds tighter than the difference: the case fails, each broken
     * limit named. */
    r = run_case(suite, 1);
    print_notes(r);
    th_check(!dr_suite_result_passed(r) && dr_suite_result_verdict(r) &&
                 dr_verdict_level_of(dr_suite_result_verdict(r)) == DR_VERDICT_FAIL,
             "tight fails: %s", dr_suite_result_error(r));
    th_check(has_note(r, "beauty/all max_abs = ") && has_note(r, " > 0.001") &&
                 has_note(r, "beauty/all mean_abs = ") && has_note(r, "silhouette deviation "),
             "tight names max_abs, mean_abs and the silhouette");
    th_check(dr_suite_result_note_count(r) == 3, "tight: 3 notes (%zu)",
             dr_suite_result_note_count(r));
    dr_suite_result_destroy(r);

    /* The negative control passes where the backends differ ... */
    r = run_case(suite, 2);
    print_notes(r);
    th_check(dr_suite_result_passed(r) && dr_suite_result_note_count(r) == 0,
             "negative control passes on model-exact vs model");
    dr_suite_result_destroy(r);
    /* ... and fails where they do not, saying which limits held. */
    r = run_case(suite, 3);
    print_notes(r);
    th_check(!dr_suite_result_passed(r) && dr_suite_result_note_count(r) == 3 &&
                 has_note(r, "held, expected to break: beauty/all max_abs = 0 <= 0.001") &&
                 has_note(r, "held, expected to break: silhouette deviation 0.000 px <= 0.500 px"),
             "negative control fails on model vs model (%zu notes)",
             dr_suite_result_note_count(r));
    dr_suite_result_destroy(r);

    /* The oracle against itself: exactly zero. */
    r = run_case(suite, 4);
    all = beauty(r, DR_COMPARE_MASK_ALL);
    th_check(all && dr_suite_result_passed(r), "same passes");
    if (all)
        th_measure_le("same: beauty/all max_abs", all->max_abs, 0.0);
    dr_suite_result_destroy(r);

    /* A scene that is not there: a failed case that names it. */
    r = run_case(suite, 5);
    th_check(!dr_suite_result_passed(r) && !dr_suite_result_report(r) &&
                 !dr_suite_result_verdict(r) &&
                 strstr(dr_suite_result_error(r), "case 'gone': scene: ") &&
                 strstr(dr_suite_result_error(r), "no_such_scene.json"),
             "gone: %s", dr_suite_result_error(r));
    /* Its JSON entry says so. */
    dr_report_validate *doc = NULL;
    char json_path[320];
    snprintf(json_path, sizeof json_path, "%s/report.json", dir);
    th_check(dr_report_validate_create(suite_path, &doc, &err) == DR_OK &&
                 dr_suite_result_add_to_report(r, doc, &err) == DR_OK &&
                 dr_report_validate_write(doc, json_path, &err) == DR_OK,
             "the report of a failed case is written: %s", err.message);
    dr_report_validate_destroy(doc);
    dr_suite_result_destroy(r);
    FILE *f = fopen(json_path, "r");
    char json[4096] = "";
    size_t got = f ? fread(json, 1, sizeof json - 1, f) : 0;
    json[got] = '\0';
    if (f)
        fclose(f);
    th_check(strstr(json, "\"format\": \"dropref-validate/1\"") &&
                 strstr(json, "\"case\": \"gone\"") && strstr(json, "\"error\": \"case 'gone'") &&
                 strstr(json, "\"passed\": false"),
             "JSON of the failed case:\n%s", json);

    dr_suite_destroy(suite);
    char command[400];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (system(command) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return th_finish("test_suite_run");
}
