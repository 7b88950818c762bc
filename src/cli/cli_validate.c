/* cli_validate.c — `dropref validate SUITE.json`: runs every case of a
 * dropref-suite/1 file (docs/suite.md, dr_suite.h) and prints one table
 * row per case, each followed by the lines that say why it failed. */
#include <stdio.h>

#include "cli.h"
#include "cli_args.h"
#include "dropref/dr_compare.h"
#include "dropref/dr_output_path.h"
#include "dropref/dr_report.h"
#include "dropref/dr_suite.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

static void print_row(const dr_suite *suite, size_t index, const dr_suite_result *result)
{
    char backends_text[64];
    snprintf(backends_text, sizeof backends_text, "%s/%s",
             dr_suite_case_test_backend(suite, index),
             dr_suite_case_reference_backend(suite, index));
    const char *name = dr_suite_case_name(suite, index);
    const char *verdict = dr_suite_result_passed(result) ? "PASS" : "FAIL";
    const dr_compare_report *r = dr_suite_result_report(result);
    if (!r) {
        printf("%-24s %-18s %9s %s\n", name, backends_text, "ERROR", verdict);
        printf("  %s\n", dr_suite_result_error(result));
        return;
    }
    dr_compare_summary s;
    dr_compare_report_summary(r, &s);
    /* Layer 0 is beauty; without masks both columns show "all". */
    dr_compare_mask inside = s.has_masks ? DR_COMPARE_MASK_INTERIOR : DR_COMPARE_MASK_ALL;
    dr_compare_mask edge = s.has_masks ? DR_COMPARE_MASK_SILHOUETTE : DR_COMPARE_MASK_ALL;
    const dr_compare_stats *interior = dr_compare_report_stats(r, 0, inside);
    const dr_compare_stats *sil = dr_compare_report_stats(r, 0, edge);
    printf("%-24s %-18s %9s %11.4g %11.4g %11.4g %11.4g %8.3f %s\n", name, backends_text, "",
           interior->max_abs, interior->mean_abs, sil->max_abs, sil->mean_abs,
           s.has_silhouette ? s.silhouette_max_px : 0.0, verdict);
    for (size_t i = 0; i < dr_suite_result_note_count(result); i++)
        printf("  %s: %s\n", name, dr_suite_result_note(result, i));
}

/* ---- the command ------------------------------------------------------------ */

static const cli_option validate_options[] = {
    {"--json", CLI_OPTION_VALUE, "REPORT.json", "write every case's comparison as JSON"},
    {"--html", CLI_OPTION_VALUE, "DIR",
     "write the suite's page: DIR/index.html with every case's\n"
     "limits, measured values and images (reference / test, a\n"
     "click flips them, and the heatmap); DIR is created"},
};

void cli_validate_print_overview(FILE *out)
{
    fputs("             dropref validate SUITE.json [--json REPORT.json] [--html DIR]\n", out);
}

static void print_validate_help(FILE *out)
{
    fputs("Usage: dropref validate SUITE.json [options]\n"
          "\n"
          "Renders every case of a dropref-suite/1 file (docs/suite.md) with\n"
          "two backends (by default the GL path against the model with the\n"
          "hemisphere silhouette), compares them as 'dropref compare' does and\n"
          "holds each to its thresholds: per layer and mask max_abs / mean_abs /\n"
          "rmse / mean_rel, silhouette_px, fail_abs + fail_percent; a case with\n"
          "\"expect\": \"fail\" must break every one (a negative control).\n"
          "Backends: gl (the GL path), gl-exact-normal (the GL path with the\n"
          "per-fragment sphere normal), gl-impostor (the GL path with ray-cast\n"
          "sphere impostors), model (the oracle, hemisphere silhouette),\n"
          "model-exact (the oracle, exact sphere outline). One\n"
          "table row per case; exit status 0 when every case passes, 1 when one\n"
          "fails (a GL case where no GL context can be made fails with the\n"
          "reason, as do a missing scene and NaN/Inf), 2 bad command line.\n"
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
    /* The report is checked before the suite runs: it may not replace the
     * suite, a link, a device or a directory. */
    const char *json_out = cli_args_text(&args, "--json");
    dr_output_path_desc od = {"--json", ".json", &suite_path, 1};
    dr_status out_st = json_out ? dr_output_path_check(json_out, &od, &err) : DR_OK;
    if (out_st != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        return out_st == DR_ERR_INVALID ? CLI_EXIT_USAGE : CLI_EXIT_FAILURE;
    }
    dr_suite *suite = NULL;
    if (dr_suite_load(suite_path, &suite, &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        return CLI_EXIT_FAILURE;
    }
    const char *json_path = json_out;
    dr_report_validate *doc = NULL;
    if (json_path && dr_report_validate_create(suite_path, &doc, &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        dr_suite_destroy(suite);
        return CLI_EXIT_FAILURE;
    }
    const char *html_dir = cli_args_text(&args, "--html");
    dr_suite_page *page = NULL;
    if (html_dir && dr_suite_page_create(suite, html_dir, &page, &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        dr_report_validate_destroy(doc);
        dr_suite_destroy(suite);
        return CLI_EXIT_FAILURE;
    }
    printf("%-24s %-18s %9s %11s %11s %11s %11s %8s %s\n", "case", "test/reference", "",
           "int_max", "int_mean", "sil_max", "sil_mean", "edge_px", "result");
    /* broken: the run itself failed (out of memory), not a case. */
    size_t count = dr_suite_case_count(suite), failed = 0;
    int broken = 0;
    for (size_t i = 0; i < count && !broken; i++) {
        dr_suite_result *result = NULL;
        broken = dr_suite_run_case(suite, i, &result, &err) != DR_OK;
        if (!broken) {
            print_row(suite, i, result);
            failed += (size_t)!dr_suite_result_passed(result);
            broken = doc && dr_suite_result_add_to_report(result, doc, &err) != DR_OK;
            broken = broken || (page && dr_suite_page_add(page, result, &err) != DR_OK);
        }
        if (broken)
            fprintf(stderr, "dropref validate: %s\n", err.message);
        dr_suite_result_destroy(result);
    }
    if (!broken)
        printf("%zu of %zu cases passed\n", count - failed, count);
    int code = broken || failed ? CLI_EXIT_FAILURE : CLI_EXIT_OK;
    if (doc && !broken && dr_report_validate_write(doc, json_path, &err) != DR_OK) {
        fprintf(stderr, "dropref validate: %s\n", err.message);
        code = CLI_EXIT_FAILURE;
    }
    if (page && !broken) {
        if (dr_suite_page_write(page, &err) != DR_OK) {
            fprintf(stderr, "dropref validate: %s\n", err.message);
            code = CLI_EXIT_FAILURE;
        } else {
            printf("wrote %s/index.html\n", html_dir);
        }
    }
    dr_suite_page_destroy(page);
    dr_report_validate_destroy(doc);
    dr_suite_destroy(suite);
    fflush(stdout);
    return code;
}
