/* cli_compare.c — `dropref compare A.exr B.exr [...]`: A against the
 * reference B, a table on the terminal, a JSON report, a heatmap, and an
 * exit status in the manner of OpenImageIO's idiff. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_args.h"
#include "dropref/dr_compare.h"
#include "dropref/dr_output_path.h"
#include "dropref/dr_image.h"
#include "dropref/dr_limits.h"
#include "dropref/dr_report.h"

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

/* ---- terminal table ----------------------------------------------------- */

static void print_table(FILE *out, const dr_compare_report *r)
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
                    m == 0 ? dr_compare_report_layer_name(r, i) : "",
                    dr_compare_mask_name((dr_compare_mask)m), st->pixels,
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
        char name[16] = "";
        if (length < sizeof name) {
            memcpy(name, p, length);
            name[length] = '\0';
        }
        int found = dr_compare_mask_find(name);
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

/* The limits of the command line (dr_limits.h): per layer checked (in the
 * report's order) × mask selected, the fail and warn percentages; NaN/Inf;
 * the z-test unless --no-ztest. limits has room for every layer × mask + 2. */
static size_t command_limits(const dr_compare_report *r, const compare_settings *cs,
                             dr_limit *limits)
{
    size_t count = 0;
    for (size_t i = 0; i < dr_compare_report_layer_count(r); i++) {
        const char *name = dr_compare_report_layer_name(r, i);
        int checked = cs->all_layers;
        for (size_t k = 0; k < cs->layer_count; k++)
            checked |= strcmp(cs->layers[k], name) == 0;
        for (int m = 0; checked && m < DR_COMPARE_MASK_COUNT; m++)
            if (cs->masks[m])
                limits[count++] = (dr_limit){.kind = DR_LIMIT_PERCENT,
                                             .layer = name,
                                             .mask = (dr_compare_mask)m,
                                             .max = cs->fail_percent,
                                             .has_warn = 1,
                                             .warn_max = cs->warn_percent};
    }
    limits[count++] = (dr_limit){.kind = DR_LIMIT_NONFINITE};
    if (cs->ztest_decides)
        limits[count++] = (dr_limit){.kind = DR_LIMIT_ZTEST};
    return count;
}

/* "FAIL beauty/all: ...", "FAIL: NaN/Inf: ...", then the outcome. */
static void print_verdict(FILE *out, const dr_verdict *v)
{
    for (size_t i = 0; i < dr_verdict_breach_count(v); i++) {
        const dr_limit_result *b = dr_verdict_breach(v, i);
        fprintf(out, "%s%s%s\n", b->level == DR_VERDICT_WARN ? "WARN" : "FAIL",
                b->layer ? " " : ": ", b->text);
    }
    static const char *const outcome[] = {"PASS\n", "WARNING\n", "FAILURE\n"};
    fputs(outcome[dr_verdict_level_of(v)], out);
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
    /* The outputs are checked before the images are read, as the render's
     * are: neither may replace an input, a link, a device or a directory. */
    const char *const inputs[2] = {path_a, path_b};
    static const char *const output_options[2][2] = {{"--json", ".json"}, {"--heatmap", ".png"}};
    for (int k = 0; k < 2; k++) {
        const char *path = cli_args_text(&args, output_options[k][0]);
        dr_output_path_desc od = {output_options[k][0], output_options[k][1], inputs, 2};
        dr_status st = path ? dr_output_path_check(path, &od, &err) : DR_OK;
        if (st == DR_ERR_INVALID)
            return usage_error(err.message);
        if (st != DR_OK) {
            fprintf(stderr, "dropref compare: %s\n", err.message);
            return CLI_EXIT_FAILURE;
        }
    }

    dr_image *a = NULL, *b = NULL;
    dr_compare_report *report = NULL;
    dr_limit *limits = NULL;
    dr_verdict *verdict = NULL;
    int code = CLI_EXIT_FAILURE;
    if (dr_image_read_exr(path_a, &a, &err) != DR_OK || dr_image_read_exr(path_b, &b, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    const char *names[16];
    desc.test = a;
    desc.test_label = path_a;
    desc.reference = b;
    desc.reference_label = path_b;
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
    print_table(stdout, report);
    limits = calloc(dr_compare_report_layer_count(report) * DR_COMPARE_MASK_COUNT + 2,
                    sizeof *limits);
    if (!limits) {
        fputs("dropref compare: out of memory\n", stderr);
        goto done;
    }
    size_t limit_count = command_limits(report, &cs, limits);
    if (dr_verdict_create(report, limits, limit_count, &verdict, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    print_verdict(stdout, verdict);
    const char *json_path = cli_args_text(&args, "--json");
    if (json_path &&
        dr_report_write_compare(json_path, report, path_a, path_b, verdict, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    const char *heatmap = cli_args_text(&args, "--heatmap");
    if (heatmap && dr_compare_write_heatmap(report, heatmap, &err) != DR_OK) {
        fprintf(stderr, "dropref compare: %s\n", err.message);
        goto done;
    }
    code = dr_verdict_level_of(verdict) == DR_VERDICT_FAIL ? CLI_EXIT_FAILURE : CLI_EXIT_OK;
done:
    fflush(stdout);
    dr_verdict_destroy(verdict);
    free(limits);
    dr_compare_report_destroy(report);
    dr_image_destroy(a);
    dr_image_destroy(b);
    return code;
}
