/* cli_extract.c — `dropref extract INPUT -o OUT.csv|OUT.f32 [...]`: reads a
 * VoF field (OpenFOAM case directory or VTK file), applies a droplet rule
 * (docs/vof.md), prints counts and size histograms, and writes the droplets
 * in the formats a scene's droplet file source reads (docs/scene.md), with
 * the library's writer (dr_droplet_file.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_args.h"
#include "dropref/dr_droplet_file.h"
#include "dropref/dr_vof.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

/* A threshold on α ∈ [0, 1] that leaves some cell liquid and some not. */
static const cli_interval CLI_VOLUME_FRACTION = {0.0, 1.0, 1, 1};

static const cli_option extract_options[] = {
    {"--output", CLI_OPTION_VALUE, "OUT", "droplets to write (also -o): .csv (x,y,z,r) or .f32\n"
                                          "(little-endian float32 records); required"},
    {"--format", CLI_OPTION_VALUE, "csv|f32", "output format (default: from the name)"},
    {"--field", CLI_OPTION_VALUE, "NAME", "the cell field (default alpha.water; for VTK the\n"
                                          "only cell array named alpha* when that is absent)"},
    {"--threshold", CLI_OPTION_VALUE, "A", "a cell is liquid when alpha > A; A in (0, 1)\n"
                                          "(default 0.5)"},
    {"--rule", CLI_OPTION_VALUE, "components|paper",
     "components: connected cells above A, one sphere each\n"
     "(default); paper: single cells above A whose face\n"
     "neighbours are all below"},
    {"--max-cells", CLI_OPTION_VALUE, "N", "components: larger ones are bulk liquid, left out\n"
                                           "(default 1000)"},
    {"--time", CLI_OPTION_VALUE, "T", "OpenFOAM: the time directory (default the latest one\n"
                                      "holding the field)"},
    {"--input-format", CLI_OPTION_VALUE, "openfoam|vtk-legacy|vtk-xml",
     "what INPUT is (default: a directory is an OpenFOAM\ncase, a file is told by its first bytes)"},
};

void cli_extract_print_overview(FILE *out)
{
    fputs("             dropref extract INPUT -o OUT.csv|OUT.f32 [--field NAME]\n"
          "                 [--threshold A] [--rule components|paper] [--time T]\n",
          out);
}

static void print_extract_help(FILE *out)
{
    fputs("Usage: dropref extract INPUT -o OUT.csv|OUT.f32 [options]\n"
          "\n"
          "Turns a volume-of-fluid field from CFD output into droplets\n"
          "(docs/vof.md). INPUT is an OpenFOAM case directory (polyMesh and a\n"
          "time directory; ASCII, binary or .gz files), a VTK legacy file (.vtk)\n"
          "or a VTK XML file (.vti, .vtr, .vtu, or the .vtm foamToVTK writes).\n"
          "Prints the counts, the component sizes and a droplet radius\n"
          "histogram; writes the droplets to a temporary name renamed to OUT.\n"
          "\nOptions:\n",
          out);
    cli_args_print_help(out, extract_options, COUNT(extract_options));
}

static int usage_error(const char *message)
{
    fprintf(stderr, "dropref extract: %s (see 'dropref extract --help')\n", message);
    return CLI_EXIT_USAGE;
}

static int takes_value(const char *word)
{
    for (size_t i = 0; i < COUNT(extract_options); i++)
        if (extract_options[i].kind == CLI_OPTION_VALUE &&
            strcmp(word, extract_options[i].name) == 0)
            return 1;
    return 0;
}

static void print_report(const dr_vof_field_info *info, const dr_vof_extract_stats *st,
                         const dr_droplet *d, size_t n)
{
    printf("read %s: %zu cells (%s grid, %zu interior faces), field %s%s%s\n", info->source,
           info->cell_count, info->grid_kind, info->face_pair_count, info->field_name,
           info->time[0] ? " at time " : "", info->time);
    printf("  alpha in [%.6g, %.6g], liquid volume %.6g of %.6g\n", info->alpha_min,
           info->alpha_max, info->liquid_volume, info->total_volume);
    printf("rule %s, threshold %g: %zu cells above, %zu connected components (largest %zu "
           "cells)\n", dr_vof_rule_name(st->rule), st->threshold, st->cells_above, st->components,
           st->largest_component_cells);
    printf("  droplets %zu, volume %.6g\n", st->droplets, st->droplet_volume);
    if (st->rule == DR_VOF_RULE_COMPONENTS)
        printf("  bulk liquid left out: %zu components of more than %zu cells (%zu cells, "
               "volume %.6g)\n", st->bulk_components, st->max_cells, st->bulk_cells,
               st->bulk_volume);
    else
        printf("  left out: %zu cells above with a neighbour above (in %zu components of 2 or "
               "more cells)\n", st->paper_skipped, st->components - st->droplets);
    printf("  components by cells:");
    for (int k = 0; k < DR_VOF_HISTOGRAM_BINS; k++)
        if (st->cells_histogram[k]) {
            unsigned long long lo = 1ull << k, hi = (2ull << k) - 1;
            if (lo == hi)
                printf(" [%llu] %zu", lo, st->cells_histogram[k]);
            else
                printf(" [%llu-%llu] %zu", lo, hi, st->cells_histogram[k]);
        }
    printf("%s\n", st->components ? "" : " none");
    if (n == 0)
        return;
    /* Radii in 8 log-spaced bins from the smallest to the largest. */
    double lo = HUGE_VAL, hi = 0.0;
    for (size_t i = 0; i < n; i++) {
        lo = d[i].radius < lo ? d[i].radius : lo;
        hi = d[i].radius > hi ? d[i].radius : hi;
    }
    enum { BINS = 8 };
    size_t bins[BINS] = {0};
    double span = hi > lo ? log(hi / lo) : 0.0;
    for (size_t i = 0; i < n; i++) {
        int b = span > 0 ? (int)(BINS * log(d[i].radius / lo) / span) : 0;
        bins[b >= BINS ? BINS - 1 : b]++;
    }
    printf("  droplet radius histogram (%d log bins from %.4g to %.4g):\n", span > 0 ? BINS : 1,
           lo, hi);
    for (int b = 0; b < (span > 0 ? BINS : 1); b++) {
        double a = lo * exp(span * b / BINS), z = lo * exp(span * (b + 1) / BINS);
        int bar = (int)(40.0 * (double)bins[b] / (double)n + 0.5);
        printf("    %10.4g - %-10.4g %8zu ", a, span > 0 ? z : hi, bins[b]);
        for (int k = 0; k < bar; k++)
            putchar('#');
        putchar('\n');
    }
}

int cli_extract_run(int argc, char **argv)
{
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        print_extract_help(stdout);
        return CLI_EXIT_OK;
    }
    char **rest = malloc((size_t)argc * sizeof *rest);
    if (!rest) {
        fputs("dropref extract: out of memory\n", stderr);
        return CLI_EXIT_FAILURE;
    }
    static char long_output[] = "--output";
    const char *input = NULL;
    int rest_count = 0;
    for (int i = 1; i < argc; i++) {
        char *w = strcmp(argv[i], "-o") == 0 ? long_output : argv[i];
        if (w[0] == '-' && w[1] != '\0') {
            rest[rest_count++] = w;
            if (takes_value(w) && i + 1 < argc)
                rest[rest_count++] = argv[++i];
        } else if (!input) {
            input = w;
        } else {
            rest[rest_count++] = w; /* the parser names it */
        }
    }
    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    dr_status parsed = cli_args_parse(&args, extract_options, COUNT(extract_options), rest_count,
                                      rest, &err);
    free(rest);
    if (parsed != DR_OK)
        return usage_error(err.message);
    if (!input)
        return usage_error("missing INPUT (an OpenFOAM case directory or a VTK file)");
    const char *out_path = cli_args_text(&args, "--output");
    if (!out_path)
        return usage_error("missing -o OUT.csv or OUT.f32");
    static const char *const formats[] = {"csv", "f32"};
    int f32 = -1;
    if (cli_args_given(&args, "--format")) {
        if (cli_args_choice(&args, "--format", formats, 2, 0, &f32, &err) != DR_OK)
            return usage_error(err.message);
    } else {
        const char *dot = strrchr(out_path, '.');
        if (dot && strcmp(dot, ".csv") == 0)
            f32 = 0;
        else if (dot && strcmp(dot, ".f32") == 0)
            f32 = 1;
        else
            return usage_error("cannot tell the output format: name it .csv or .f32, or give "
                               "--format csv|f32");
    }
    dr_vof_read_desc rd = {0};
    dr_vof_extract_desc xd = {0};
    rd.field = cli_args_text(&args, "--field");
    rd.time = cli_args_text(&args, "--time");
    if (rd.time) {
        double t;
        if (!cli_parse_real(rd.time, &t))
            return usage_error("--time: expected a number");
    }
    static const char *const inputs[] = {"openfoam", "vtk-legacy", "vtk-xml"};
    int input_format = 0;
    if (cli_args_given(&args, "--input-format")) {
        if (cli_args_choice(&args, "--input-format", inputs, 3, 0, &input_format, &err) != DR_OK)
            return usage_error(err.message);
        rd.format = (dr_vof_format)(input_format + 1);
    }
    if (cli_args_given(&args, "--threshold") &&
        cli_args_real(&args, "--threshold", CLI_VOLUME_FRACTION, &xd.threshold, &err) != DR_OK)
        return usage_error(err.message);
    static const char *const rules[] = {"components", "paper"};
    int rule = 0;
    if (cli_args_given(&args, "--rule") &&
        cli_args_choice(&args, "--rule", rules, 2, 0, &rule, &err) != DR_OK)
        return usage_error(err.message);
    xd.rule = rule ? DR_VOF_RULE_PAPER : DR_VOF_RULE_COMPONENTS;
    int max_cells = 0;
    if (cli_args_given(&args, "--max-cells")) {
        if (xd.rule == DR_VOF_RULE_PAPER)
            return usage_error("--max-cells applies to --rule components only");
        if (cli_args_int(&args, "--max-cells", 1, 2000000000, &max_cells, &err) != DR_OK)
            return usage_error(err.message);
        xd.max_cells = (size_t)max_cells;
    }

    dr_vof_field *field = NULL;
    if (dr_vof_read(input, &rd, &field, &err) != DR_OK) {
        fprintf(stderr, "dropref extract: %s\n", err.message);
        return CLI_EXIT_FAILURE;
    }
    dr_droplet *drops = NULL;
    size_t n = 0;
    dr_vof_extract_stats st;
    dr_status s = dr_vof_extract(field, &xd, &drops, &n, &st, &err);
    if (s == DR_OK) {
        dr_vof_field_info info;
        dr_vof_field_get_info(field, &info);
        print_report(&info, &st, drops, n);
        s = dr_droplets_write(out_path, f32 ? DR_DROPLET_FORMAT_F32 : DR_DROPLET_FORMAT_CSV,
                              drops, n, &err);
    }
    if (s == DR_OK)
        printf("wrote %s: %zu droplets (%s)%s\n", out_path, n, f32 ? "f32" : "csv",
               n ? "" : "; a scene needs at least one");
    else
        fprintf(stderr, "dropref extract: %s\n", err.message);
    free(drops);
    dr_vof_field_destroy(field);
    return s == DR_OK ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
}
