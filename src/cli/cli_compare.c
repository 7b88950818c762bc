/* cli_compare.c — `dropref compare A.exr B.exr [...]`: A against the
 * reference B, a table on the terminal, a JSON report, a heatmap, and an
 * exit status in the manner of OpenImageIO's idiff. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "cli.h"
#include "cli_args.h"
#include "dropref/dr_atomic_file.h"
#include "dropref/dr_compare.h"
#include "dropref/dr_image.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

static const cli_option compare_options[] = {
    {"--json", CLI_OPTION_VALUE, "REPORT.json", "write the whole report as JSON"},
    {"--heatmap", CLI_OPTION_VALUE, "HEAT.png",
     "write a false-colour PNG of the beauty abs error (viridis,\n"
     "log10 scale over four decades below the maximum, legend below)"},
    {"--layer", CLI_OPTION_VALUE, "NAMES",
     "the layers the thresholds hold to: comma-separated names\n"
     "(beauty, front_diffuse, ..., depth, normal) or 'all' (default\n"
     "beauty); every layer in both images is reported"},
    {"--mask", CLI_OPTION_VALUE, "NAMES",
     "the masks the thresholds hold to: comma-separated among all,\n"
     "background, interior, silhouette (default all)"},
    {"--fail", CLI_OPTION_VALUE, "X", "a value is over when |A - B| > X (default 1e-6)"},
    {"--failrelative", CLI_OPTION_VALUE, "R",
     "... and also |A - B| / max(|B|, epsilon) > R (default 0: off)"},
    {"--failpercent", CLI_OPTION_VALUE, "P",
     "fail when more than P % of a mask's pixels are over (default 0)"},
    {"--warn", CLI_OPTION_VALUE, "X", "as --fail, for a warning (default 1e-6)"},
    {"--warnrelative", CLI_OPTION_VALUE, "R", "as --failrelative, for a warning"},
    {"--warnpercent", CLI_OPTION_VALUE, "P", "as --failpercent, for a warning"},
    {"--epsilon", CLI_OPTION_VALUE, "E", "floor of the relative error's denominator (1e-3)"},
    {"--alpha", CLI_OPTION_VALUE, "A",
     "z-test significance, family-wise (Sidak), where B has\n"
     "variance.R/G/B (default 0.01)"},
    {"--no-ztest", CLI_OPTION_FLAG, NULL, "do not let the z-test decide the exit status"},
};

static const char *const mask_words[DR_COMPARE_MASK_COUNT] = {"all", "background", "interior",
                                                              "silhouette"};

void cli_compare_print_overview(FILE *out)
{
    fputs("             dropref compare A.exr B.exr [--json R.json] [--heatmap H.png]\n"
          "                 [--layer NAMES] [--mask NAMES] [--fail X] [--failrelative R]\n"
          "                 [--failpercent P] [--alpha A]   (B is the reference)\n",
          out);
}

static void print_compare_help(FILE *out)
{
    fputs("Usage: dropref compare A.exr B.exr [options]\n"
          "\n"
          "Compares the layered EXR A with the reference B: per layer (beauty\n"
          "R,G,B, each term layer in both, depth, normal) and per mask (all;\n"
          "background: no droplet in either; interior: a droplet in both, off\n"
          "every coverage edge; silhouette: the rest) the max abs, mean abs,\n"
          "RMSE, PSNR (peak: the max |B| of the layer), mean relative error\n"
          "|A-B|/max(|B|, epsilon) and the % of pixels over the fail threshold;\n"
          "the silhouette deviation in pixels (edges of A > 0.5); where B has\n"
          "variance.R/G/B, a per-value z-test with Sidak correction.\n"
          "Exit status: 0 pass (or warning only); 1 a threshold exceeded, NaN/Inf\n"
          "in either image, a z-test rejection, or an input that cannot be\n"
          "compared (unreadable, sizes or layers differ); 2 bad command line.\n"
          "\nOptions:\n",
          out);
    cli_args_print_help(out, compare_options, COUNT(compare_options));
}

static int usage_error(const char *message)
{
    fprintf(stderr, "dropref compare: %s (see 'dropref compare --help')\n", message);
    return CLI_EXIT_USAGE;
}

/* ---- JSON -------------------------------------------------------------- */

dr_status cli_write_json_file(const json_t *root, const char *path, dr_error *err)
{
    char *text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory formatting the JSON", path);
    dr_atomic_file f;
    if (dr_atomic_begin(path, &f, err) != DR_OK) {
        free(text);
        return err ? err->status : DR_ERR_IO;
    }
    const char *pieces[2] = {text, "\n"};
    for (int i = 0; i < 2; i++) {
        size_t length = strlen(pieces[i]), done = 0;
        while (done < length) {
            ssize_t n = write(f.fd, pieces[i] + done, length - done);
            if (n > 0) {
                done += (size_t)n;
                continue;
            }
            if (n < 0 && errno == EINTR)
                continue;
            int saved = n < 0 ? errno : EIO;
            free(text);
            dr_atomic_abort(&f);
            return dr_error_set(err, DR_ERR_IO, "%s: write failed: %s", path, strerror(saved));
        }
    }
    free(text);
    return dr_atomic_commit(&f, err);
}

/* Numbers that may be infinite (PSNR of identical images, the silhouette
 * deviation with outlines in one image only) are written as null. */
static json_t *number(double value)
{
    return isfinite(value) ? json_real(value) : json_null();
}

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

json_t *cli_compare_report_json(const dr_compare_report *r, const char *test_label,
                                const char *reference_label)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    json_t *root = json_object(), *layers = json_object(), *missing = json_array();
    int ok = root && layers && missing;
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
    for (size_t i = 0; ok && i < dr_compare_report_layer_count(r); i++) {
        json_t *masks = json_object();
        ok = set(layers, dr_compare_report_layer_name(r, i), masks);
        for (int m = 0; ok && m < DR_COMPARE_MASK_COUNT; m++)
            if (m == DR_COMPARE_MASK_ALL || s.has_masks)
                ok = set(masks, mask_words[m],
                         stats_json(dr_compare_report_stats(r, i, (dr_compare_mask)m)));
    }
    ok = ok && set(root, "layers", json_incref(layers));
    for (size_t i = 0; ok && i < dr_compare_report_missing_count(r); i++) {
        const char *in = NULL;
        const char *name = dr_compare_report_missing_layer(r, i, &in);
        ok = json_array_append_new(missing, json_pack("{s:s,s:s}", "layer", name,
                                                      "present_in", in)) == 0;
    }
    ok = ok && set(root, "missing_layers", json_incref(missing));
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
    json_decref(layers);
    json_decref(missing);
    if (!ok) {
        json_decref(root);
        return NULL;
    }
    return root;
}

/* ---- terminal table ----------------------------------------------------- */

void cli_compare_print_table(FILE *out, const dr_compare_report *r)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    fprintf(out, "%-15s %-10s %8s %11s %11s %11s %9s %11s %9s\n", "layer", "mask", "pixels",
            "max_abs", "mean_abs", "rmse", "psnr_dB", "mean_rel", "%>fail");
    for (size_t i = 0; i < dr_compare_report_layer_count(r); i++)
        for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++) {
            if (m != DR_COMPARE_MASK_ALL && !s.has_masks)
                continue;
            const dr_compare_stats *st = dr_compare_report_stats(r, i, (dr_compare_mask)m);
            char psnr[16];
            if (isfinite(st->psnr))
                snprintf(psnr, sizeof psnr, "%9.2f", st->psnr);
            else
                snprintf(psnr, sizeof psnr, "%9s", st->psnr > 0 ? "inf" : "-inf");
            fprintf(out, "%-15s %-10s %8zu %11.4g %11.4g %11.4g %s %11.4g %9.3f\n",
                    m == 0 ? dr_compare_report_layer_name(r, i) : "", mask_words[m], st->pixels,
                    st->max_abs, st->mean_abs, st->rmse, psnr, st->mean_rel,
                    st->percent_over_fail);
        }
    fprintf(out, "PSNR peak: max |reference| of the layer; relative error: |A-B|/max(|B|, %g)\n",
            s.epsilon);
    if (s.has_silhouette)
        fprintf(out, "silhouette deviation: max %.3f px, mean %.3f px (%zu / %zu edge pixels)\n",
                s.silhouette_max_px, s.silhouette_mean_px, s.edge_pixels_test,
                s.edge_pixels_reference);
    if (s.has_ztest)
        fprintf(out,
                "z-test: alpha %g (per value %.3g, Sidak over %zu values%s): %zu rejected, "
                "%.4f%% of pixels pass, min p %.3g at (%d, %d)\n",
                s.alpha, s.alpha_value, s.ztest_values,
                s.ztest_test_variance ? "" : ", test variance 0", s.ztest_rejected,
                100.0 * s.ztest_fraction_passing, s.ztest_min_p, s.ztest_worst_x,
                s.ztest_worst_y);
    for (size_t i = 0; i < dr_compare_report_missing_count(r); i++) {
        const char *in = NULL;
        const char *name = dr_compare_report_missing_layer(r, i, &in);
        fprintf(out, "layer %s only in %s: not compared\n", name, in);
    }
    if (s.nonfinite)
        fprintf(out, "NaN/Inf: %zu values, first in %s channel %s at (%d, %d)\n", s.nonfinite,
                s.nonfinite_image, s.nonfinite_channel, s.nonfinite_x, s.nonfinite_y);
}

/* ---- options ------------------------------------------------------------- */

typedef struct compare_settings {
    double fail_percent, warn_percent;
    int all_layers;
    char layers[16][32];
    size_t layer_count;
    int masks[DR_COMPARE_MASK_COUNT];
    int ztest_decides;
} compare_settings;

/* A name outside the known layers is a mistake on the command line, told
 * before any file is read; a known one missing from an image is the
 * comparison's error (it names the file). */
static dr_status unknown_layer(const char *name, size_t length, const char *text, dr_error *err)
{
    char known[512] = "";
    size_t used = 0;
    for (size_t i = 0; i < dr_compare_known_layer_count() && used < sizeof known; i++) {
        int n = snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "",
                         dr_compare_known_layer_name(i));
        if (n < 0)
            break;
        used += (size_t)n;
    }
    return dr_error_set(err, DR_ERR_INVALID,
                        "--layer: unknown layer '%.*s' in '%s' (expected 'all' or "
                        "comma-separated names among %s)",
                        (int)length, name, text, known);
}

static dr_status split_layers(const char *text, compare_settings *cs, dr_error *err)
{
    if (strcmp(text, "all") == 0) {
        cs->all_layers = 1;
        return DR_OK;
    }
    const char *p = text;
    while (1) {
        const char *comma = strchr(p, ',');
        size_t length = comma ? (size_t)(comma - p) : strlen(p);
        if (length == 0 || cs->layer_count >= COUNT(cs->layers))
            return dr_error_set(err, DR_ERR_INVALID,
                                "--layer: expected comma-separated layer names, got '%s'", text);
        /* Every known name fits: a longer one is unknown. */
        char *name = cs->layers[cs->layer_count];
        if (length >= sizeof cs->layers[0])
            return unknown_layer(p, length, text, err);
        memcpy(name, p, length);
        name[length] = '\0';
        if (!dr_compare_layer_is_known(name))
            return unknown_layer(p, length, text, err);
        cs->layer_count++;
        if (!comma)
            return DR_OK;
        p = comma + 1;
    }
}

static dr_status split_masks(const char *text, compare_settings *cs, dr_error *err)
{
    const char *p = text;
    while (1) {
        const char *comma = strchr(p, ',');
        size_t length = comma ? (size_t)(comma - p) : strlen(p);
        int found = -1;
        for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
            if (strlen(mask_words[m]) == length && strncmp(mask_words[m], p, length) == 0)
                found = m;
        if (found < 0)
            return dr_error_set(err, DR_ERR_INVALID,
                                "--mask: expected comma-separated names among all, background, "
                                "interior, silhouette, got '%s'",
                                text);
        cs->masks[found] = 1;
        if (!comma)
            return DR_OK;
        p = comma + 1;
    }
}

static const cli_interval non_negative = {0.0, HUGE_VAL, 0, 1};
static const cli_interval percent = {0.0, 100.0, 0, 0};
static const cli_interval open_unit = {0.0, 1.0, 1, 1};

static dr_status read_real_or(const cli_args *args, const char *name, cli_interval domain,
                              double fallback, double *out, dr_error *err)
{
    *out = fallback;
    if (!cli_args_given(args, name))
        return DR_OK;
    return cli_args_real(args, name, domain, out, err);
}

static dr_status read_settings(const cli_args *args, dr_compare_desc *d, compare_settings *cs,
                               dr_error *err)
{
    dr_status st = read_real_or(args, "--fail", non_negative, 1e-6, &d->fail_abs, err);
    if (st == DR_OK)
        st = read_real_or(args, "--failrelative", non_negative, 0.0, &d->fail_relative, err);
    if (st == DR_OK)
        st = read_real_or(args, "--failpercent", percent, 0.0, &cs->fail_percent, err);
    if (st == DR_OK)
        st = read_real_or(args, "--warn", non_negative, 1e-6, &d->warn_abs, err);
    if (st == DR_OK)
        st = read_real_or(args, "--warnrelative", non_negative, 0.0, &d->warn_relative, err);
    if (st == DR_OK)
        st = read_real_or(args, "--warnpercent", percent, 0.0, &cs->warn_percent, err);
    if (st == DR_OK)
        st = read_real_or(args, "--epsilon", CLI_POSITIVE, 1e-3, &d->epsilon, err);
    if (st == DR_OK)
        st = read_real_or(args, "--alpha", open_unit, 0.01, &d->alpha, err);
    if (st == DR_OK)
        st = split_layers(cli_args_given(args, "--layer") ? cli_args_text(args, "--layer")
                                                          : "beauty",
                          cs, err);
    if (st == DR_OK)
        st = split_masks(cli_args_given(args, "--mask") ? cli_args_text(args, "--mask") : "all",
                         cs, err);
    cs->ztest_decides = !cli_args_given(args, "--no-ztest");
    return st;
}

/* Holds every checked layer × mask to the percentages; prints each breach.
 * Returns 2 failed, 1 warned, 0 passed. */
static int verdict(const dr_compare_report *r, const compare_settings *cs, FILE *out)
{
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    int failed = 0, warned = 0;
    for (size_t i = 0; i < dr_compare_report_layer_count(r); i++) {
        const char *name = dr_compare_report_layer_name(r, i);
        int checked = cs->all_layers;
        for (size_t k = 0; k < cs->layer_count; k++)
            checked |= strcmp(cs->layers[k], name) == 0;
        if (!checked)
            continue;
        for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++) {
            if (!cs->masks[m])
                continue;
            const dr_compare_stats *st = dr_compare_report_stats(r, i, (dr_compare_mask)m);
            if (st->percent_over_fail > cs->fail_percent) {
                fprintf(out, "FAIL %s/%s: %.4g%% of %zu pixels over the fail threshold (> %.4g%%)\n",
                        name, mask_words[m], st->percent_over_fail, st->pixels, cs->fail_percent);
                failed = 1;
            } else if (st->percent_over_warn > cs->warn_percent) {
                fprintf(out, "WARN %s/%s: %.4g%% of %zu pixels over the warn threshold (> %.4g%%)\n",
                        name, mask_words[m], st->percent_over_warn, st->pixels, cs->warn_percent);
                warned = 1;
            }
        }
    }
    if (s.nonfinite) {
        fprintf(out, "FAIL: NaN/Inf in the images (%zu values)\n", s.nonfinite);
        failed = 1;
    }
    if (cs->ztest_decides && s.has_ztest && s.ztest_rejected) {
        fprintf(out, "FAIL: the z-test rejects %zu values\n", s.ztest_rejected);
        failed = 1;
    }
    fputs(failed ? "FAILURE\n" : warned ? "WARNING\n" : "PASS\n", out);
    return failed ? 2 : warned;
}

/* Every requested layer must be in both images (the library's error names
 * the files and the layer). */
static int required_layers(const compare_settings *cs, const char **names)
{
    int count = 0;
    for (size_t k = 0; k < cs->layer_count; k++)
        names[count++] = cs->layers[k];
    return count;
}

int cli_compare_run(int argc, char **argv)
{
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        print_compare_help(stdout);
        return CLI_EXIT_OK;
    }
    if (argc < 3 || argv[1][0] == '-' || argv[2][0] == '-')
        return usage_error("expected two images: A.exr B.exr");
    const char *path_a = argv[1], *path_b = argv[2];
    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    if (cli_args_parse(&args, compare_options, COUNT(compare_options), argc - 3, argv + 3,
                       &err) != DR_OK)
        return usage_error(err.message);
    dr_compare_desc desc = {0};
    compare_settings cs;
    memset(&cs, 0, sizeof cs);
    if (read_settings(&args, &desc, &cs, &err) != DR_OK)
        return usage_error(err.message);
    int any_mask = 0;
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
        any_mask |= cs.masks[m];
    if (!any_mask)
        return usage_error("--mask: no mask selected");

    dr_exr_image *a = NULL, *b = NULL;
    dr_compare_report *report = NULL;
    int code = CLI_EXIT_FAILURE;
    if (dr_exr_read(path_a, &a, &err) != DR_OK || dr_exr_read(path_b, &b, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    const char *names[16];
    desc.test = dr_compare_image_exr(a, path_a);
    desc.reference = dr_compare_image_exr(b, path_b);
    desc.required_layers = names;
    desc.required_layer_count = (size_t)required_layers(&cs, names);
    if (dr_compare_run(&desc, &report, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    dr_compare_summary s;
    dr_compare_report_summary(report, &s);
    if (!s.has_masks && (cs.masks[1] || cs.masks[2] || cs.masks[3])) {
        fprintf(stderr,
                "dropref compare: --mask: %s or %s has neither id.id nor A, so there are no "
                "background/interior/silhouette masks\n",
                path_a, path_b);
        goto done;
    }
    printf("comparing %s (test) with %s (reference): %dx%d\n", path_a, path_b, s.width, s.height);
    cli_compare_print_table(stdout, report);
    int outcome = verdict(report, &cs, stdout);
    const char *json_path = cli_args_text(&args, "--json");
    if (json_path) {
        json_t *root = cli_compare_report_json(report, path_a, path_b);
        dr_status st = root ? DR_OK : dr_error_set(&err, DR_ERR_NOMEM, "out of memory");
        if (st == DR_OK)
            st = json_object_set_new(root, "passed", json_boolean(outcome < 2)) == 0 &&
                         json_object_set_new(root, "warned", json_boolean(outcome == 1)) == 0
                     ? DR_OK
                     : dr_error_set(&err, DR_ERR_NOMEM, "out of memory");
        if (st == DR_OK)
            st = cli_write_json_file(root, json_path, &err);
        json_decref(root);
        if (st != DR_OK) {
            fprintf(stderr, "dropref compare: %s\n", err.message);
            goto done;
        }
    }
    const char *heatmap = cli_args_text(&args, "--heatmap");
    if (heatmap && dr_compare_write_heatmap(report, heatmap, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    code = outcome == 2 ? CLI_EXIT_FAILURE : CLI_EXIT_OK;
done:
    fflush(stdout);
    dr_compare_report_destroy(report);
    dr_exr_image_destroy(a);
    dr_exr_image_destroy(b);
    return code;
}
