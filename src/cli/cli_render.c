/* cli_render.c — `dropref render SCENE.json -o OUT.exr [...]` and
 * `dropref render --demo -o OUT.exr [...]`: the command line into a render
 * desc, then load, render, write, summarise (cli_render_frame.c). Every
 * decision is the library's: the backends, their options and what each
 * takes come from the registry (dr_backend.h), the defaults from
 * dr_render_desc_resolve. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_backend_flags.h"
#include "cli_render_run.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

static const cli_option common_options[] = {
    {"--output", CLI_OPTION_VALUE, "OUT.exr", "the EXR to write (also -o); required"},
    {"--demo", CLI_OPTION_FLAG, NULL, "render the built-in demo scene instead of SCENE.json"},
    {"--backend", CLI_OPTION_VALUE, "NAME", "the backend (below; default model)"},
    {"--spp", CLI_OPTION_VALUE, "N", "samples per pixel (default: the scene's)"},
    {"--seed", CLI_OPTION_VALUE, "S", "sampling seed, an unsigned 64-bit integer\n"
                                      "(default: the scene's)"},
    {"--silhouette", CLI_OPTION_VALUE, "exact|hemisphere",
     "droplet outline: the sphere, or the GL path's front\n"
     "hemisphere (default: the scene's, drawn as the other\n"
     "where a backend draws only that one)"},
    {"--threads", CLI_OPTION_VALUE, "N", "worker threads of a CPU backend (default: every core);\n"
                                          "the image bits do not depend on it"},
    {"--tracer-memory", CLI_OPTION_VALUE, "fast|small",
     "a CPU backend's droplet BVH: fast (default; about\n"
     "90-115 bytes per droplet) or small (about 25, rays on\n"
     "droplets at about half the speed); the image is the same"},
    {"--entry-iterations", CLI_OPTION_VALUE, "K|exact",
     "the method's entry solve of refracted light: exact\n"
     "(default; Newton on the residual to convergence) or K\n"
     "in 1..64 Newton steps on the paper's quartic"},
    {"--preview", CLI_OPTION_VALUE, "OUT.png", "also write a tone-mapped sRGB preview"},
    {"--exposure", CLI_OPTION_VALUE, "EV", "preview exposure in stops (default 0)"},
    {"--half", CLI_OPTION_FLAG, NULL, "store the EXR as 16-bit half floats"},
    {"--stats", CLI_OPTION_VALUE, "OUT.json",
     "also write what the render cost and did as JSON\n"
     "(docs/stats.md: the keys, their units)"},
    {"--max-memory", CLI_OPTION_VALUE, "BYTES",
     "the scene's memory limit: droplets, meshes and the\n"
     "image planes (default 4294967296; suffixes k, M, G)"},
    {"--droplets", CLI_OPTION_VALUE, "N", "demo only: droplet count (default 200000)"},
    {"--width", CLI_OPTION_VALUE, "W", "demo only: image width (default 1280)"},
    {"--height", CLI_OPTION_VALUE, "H", "demo only: image height (default 720)"},
    {"--frames", CLI_OPTION_VALUE, "A:B", "render frames A to B (both included) of a time series\n"
                                         "(docs/scene.md \"Frames\"); -o and --preview then\n"
                                         "need a frame pattern: out.%04d.exr"},
    {"--frame-index-from-env", CLI_OPTION_VALUE, "VAR",
     "render the one frame whose index is in the environment\n"
     "variable VAR (a job array: SLURM_ARRAY_TASK_ID); with\n"
     "--frames it must lie in A:B"},
    {"--mpi", CLI_OPTION_FLAG, NULL, "spread the render over MPI ranks even when no MPI\n"
                                     "launcher is seen (builds with -Dmpi=enabled;\n"
                                     "docs/scale.md)"},
    {"--tile-rows", CLI_OPTION_VALUE, "N", "over MPI ranks: rows per tile (default: about 16\n"
                                           "tiles per rank)"},
};

void cli_render_print_overview(FILE *out)
{
    fputs("             dropref render SCENE.json -o OUT.exr [--backend NAME] [--spp N]\n"
          "                 [--threads N] [--seed S] [--preview OUT.png] [--stats OUT.json]\n"
          "                 [--silhouette exact|hemisphere] [the backend's options]\n"
          "             dropref render --demo -o OUT.exr [...]\n"
          "             dropref render SCENE.json --frames A:B -o OUT.%04d.exr [...]\n"
          "             mpirun -np N dropref render SCENE.json -o OUT.exr [...]\n",
          out);
}

static void print_render_help(FILE *out)
{
    fputs("Usage: dropref render SCENE.json -o OUT.exr [options]\n"
          "       dropref render --demo -o OUT.exr [options]\n"
          "\n"
          "Renders a dropref-scene/1 file (docs/scene.md) with one of the backends\n"
          "below and writes a layered OpenEXR: beauty R,G,B,A; variance.* (spp > 1);\n"
          "one layer per radiance layer of the backend (the model's terms, or the\n"
          "physical path classes), which sum to beauty; depth.Z; normal.*; id.id;\n"
          "layers.count. Files are written to a temporary name and renamed, so an\n"
          "interrupted run leaves no half image; every output is checked before the\n"
          "render starts. Progress goes to stderr (a line per step when it is not a\n"
          "terminal); a summary is printed at the end.\n"
          "\n"
          "A time series (docs/scene.md \"Frames\") renders one image per frame:\n"
          "--frames A:B, or --frame-index-from-env VAR for one frame of a job\n"
          "array. Under mpirun (a build with -Dmpi=enabled) every rank loads\n"
          "the scene, renders the tiles rank 0 hands out, and rank 0 writes the\n"
          "image, bit for bit the single-process one (docs/scale.md).\n"
          "\nOptions:\n",
          out);
    cli_args_print_help(out, common_options, COUNT(common_options));
    fputs("\nBackends and their own options ('dropref backends' lists them as JSON too):\n", out);
    cli_backend_flags_print_help(out);
    fputs("\nExit status: 0 written; 1 the work failed (a scene, a backend, an output);\n"
          "2 bad command line (unknown or repeated option, a value outside its domain,\n"
          "an option the backend does not take): nothing was done.\n",
          out);
}

static int usage_error(const char *message)
{
    fprintf(stderr, "dropref render: %s (see 'dropref render --help')\n", message);
    return CLI_EXIT_USAGE;
}

/* Turns "-o X" into "--output X" so the option table can stay uniform. */
static void rewrite_short_output(int argc, char **argv)
{
    static char long_name[] = "--output";
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], "-o") == 0)
            argv[i] = long_name;
}

static int takes_value(const cli_option *table, size_t count, const char *word)
{
    for (size_t i = 0; i < count; i++)
        if (table[i].kind == CLI_OPTION_VALUE && strcmp(word, table[i].name) == 0)
            return 1;
    return 0;
}

/* The scene path is the first word that is neither an option nor the value
 * of one, wherever it stands; the rest goes to the option parser. */
static dr_status split_line(int argc, char **argv, const cli_option *table, size_t count,
                            const char **scene_path, cli_args *args, dr_error *err)
{
    char **rest = malloc((size_t)argc * sizeof *rest);
    if (!rest)
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory");
    int rest_count = 0;
    *scene_path = NULL;
    for (int i = 0; i < argc; i++) {
        if (argv[i][0] == '-') {
            rest[rest_count++] = argv[i];
            if (takes_value(table, count, argv[i]) && i + 1 < argc)
                rest[rest_count++] = argv[++i];
        } else if (!*scene_path) {
            *scene_path = argv[i];
        } else {
            rest[rest_count++] = argv[i]; /* the parser names it */
        }
    }
    dr_status st = cli_args_parse(args, table, count, rest_count, rest, err);
    free(rest);
    return st;
}

int cli_render_run(int argc, char **argv)
{
    double start = cli_now_seconds();
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        print_render_help(stdout);
        return CLI_EXIT_OK;
    }
    rewrite_short_output(argc - 1, argv + 1);
    static cli_backend_flags flags;
    cli_backend_flags_init(&flags);
    cli_option table[CLI_MAX_OPTIONS];
    size_t count = COUNT(common_options);
    memcpy(table, common_options, sizeof common_options);
    for (size_t i = 0; i < flags.count && count < CLI_MAX_OPTIONS; i++)
        table[count++] = flags.options[i];

    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    render_run run;
    memset(&run, 0, sizeof run);
    if (split_line(argc - 1, argv + 1, table, count, &run.scene_path, &args, &err) != DR_OK)
        return usage_error(err.message);
    run.args = &args;
    run.start = start;
    if (cli_render_read_line(&run, &flags, &err) != DR_OK)
        return usage_error(err.message);
    return cli_render_frames(&run);
}
