/* cli_render.c — `dropref render SCENE.json -o OUT.exr [...]` and
 * `dropref render --demo -o OUT.exr [...]`: load, render, write, summarise. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_args.h"
#include "cli_signals.h"
#include "dropref/dr_output_path.h"
#include "dropref/dr_gl.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

static const cli_option render_options[] = {
    {"--output", CLI_OPTION_VALUE, "OUT.exr", "the EXR to write (also -o); required"},
    {"--demo", CLI_OPTION_FLAG, NULL, "render the built-in demo scene instead of SCENE.json"},
    {"--spp", CLI_OPTION_VALUE, "N", "samples per pixel (default: the scene's)"},
    {"--threads", CLI_OPTION_VALUE, "N", "worker threads (default: every core); the image\n"
                                          "bits do not depend on it"},
    {"--seed", CLI_OPTION_VALUE, "S", "sampling seed, an unsigned 64-bit integer\n"
                                      "(default: the scene's)"},
    {"--silhouette", CLI_OPTION_VALUE, "exact|hemisphere",
     "droplet outline: the sphere, or the GL path's front\n"
     "hemisphere (default: the scene's); gl draws hemispheres\n"
     "only"},
    {"--entry-iterations", CLI_OPTION_VALUE, "K|exact",
     "the entry solve of refracted light: exact (default;\n"
     "Newton on the residual to convergence) or K in 1..64\n"
     "Newton steps on the paper's quartic"},
    {"--tracer-memory", CLI_OPTION_VALUE, "fast|small",
     "the droplets' BVH: fast (default; about 90-115 bytes\n"
     "per droplet) or small (about 25, rays on droplets\n"
     "at about half the speed); the image is the same"},
    {"--preview", CLI_OPTION_VALUE, "OUT.png", "also write a tone-mapped sRGB preview"},
    {"--exposure", CLI_OPTION_VALUE, "EV", "preview exposure in stops (default 0)"},
    {"--half", CLI_OPTION_FLAG, NULL, "store the EXR as 16-bit half floats"},
    {"--backend", CLI_OPTION_VALUE, "model|gl",
     "model: the double-precision oracle (default); gl: the\n"
     "paper's OpenGL 4 pipeline, headless (docs/model.md §12)"},
    {"--no-cull", CLI_OPTION_FLAG, NULL, "gl only: draw every droplet (no culling pass)"},
    {"--no-cascade", CLI_OPTION_FLAG, NULL, "gl only: no cascade culling between layers"},
    {"--exact-normal", CLI_OPTION_FLAG, NULL, "gl only: the normal from the view ray and the sphere\n"
                                             "instead of the interpolated hemisphere offset"},
    {"--droplets", CLI_OPTION_VALUE, "N", "demo only: droplet count (default 200000)"},
    {"--width", CLI_OPTION_VALUE, "W", "demo only: image width (default 1280)"},
    {"--height", CLI_OPTION_VALUE, "H", "demo only: image height (default 720)"},
};

void cli_render_print_overview(FILE *out)
{
    fputs("             dropref render SCENE.json -o OUT.exr [--spp N] [--threads N]\n"
          "                 [--seed S] [--preview OUT.png] [--silhouette exact|hemisphere]\n"
          "                 [--backend model|gl] [--no-cull] [--no-cascade] [--exact-normal]\n"
          "             dropref render --demo -o OUT.exr [...]\n",
          out);
}

static void print_render_help(FILE *out)
{
    fputs("Usage: dropref render SCENE.json -o OUT.exr [options]\n"
          "       dropref render --demo -o OUT.exr [options]\n"
          "\n"
          "Renders a dropref-scene/1 file (docs/scene.md) with the model of\n"
          "docs/model.md (in double precision with the model backend, the\n"
          "default; in float on OpenGL 4 with --backend gl) and writes a\n"
          "layered OpenEXR: beauty R,G,B,A; variance.* (spp > 1); one layer\n"
          "per term (front_diffuse, front_specular, back_diffuse,\n"
          "back_specular, env_reflection, env_refraction, background);\n"
          "depth.Z; normal.*; id.id; layers.count. Files are written to a temporary name and\n"
          "renamed, so an interrupted run leaves no half image. A progress bar\n"
          "shows on a terminal; a summary is printed at the end.\n"
          "\nOptions:\n",
          out);
    cli_args_print_help(out, render_options, COUNT(render_options));
}

static int usage_error(const char *message)
{
    fprintf(stderr, "dropref render: %s (see 'dropref render --help')\n", message);
    return CLI_EXIT_USAGE;
}

static void progress_bar(void *user, double fraction)
{
    (void)user;
    int width = 40, filled = (int)(fraction * width + 0.5);
    fprintf(stderr, "\r[");
    for (int i = 0; i < width; i++)
        fputc(i < filled ? '#' : '.', stderr);
    fprintf(stderr, "] %5.1f%%", 100.0 * fraction);
    if (fraction >= 1.0)
        fputc('\n', stderr);
    fflush(stderr);
}

static int parse_u64(const char *text, uint64_t *out)
{
    if (!text || !*text || text[0] == '-' || text[0] == '+' || text[0] == ' ')
        return 0;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (errno || *end)
        return 0;
    *out = v;
    return 1;
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Where the command's own time went, so the fixed costs of a small render
 * (scene, set-up, writing the files) can be told from the pixel loop. */
typedef struct render_times {
    double start, scene, render, write;
} render_times;

static void print_times(const render_times *t, double pixel_seconds)
{
    printf("  seconds: scene %.3f, render call %.3f (pixels %.3f), write %.3f, command %.3f\n",
           t->scene, t->render, pixel_seconds, t->write, now_seconds() - t->start);
}

static void print_summary(const dr_render_result *r, const char *out_path)
{
    dr_render_stats st;
    dr_render_result_stats(r, &st);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("wrote %s: %dx%d, %u spp, %d threads\n", out_path, dr_render_result_width(r),
           dr_render_result_height(r), st.spp, st.threads);
    printf("  droplets %zu, triangles %zu, BVH build %.3f s, Embree peak memory %.1f MiB\n",
           st.droplets, st.triangles, st.build_seconds, (double)st.embree_peak_bytes / (1 << 20));
    printf("  render %.3f s, %.3g rays/s, image %.1f MiB, peak memory %.1f MiB\n", st.seconds,
           st.seconds > 0 ? (double)st.rays / st.seconds : 0.0,
           (double)st.image_bytes / (1 << 20), (double)ru.ru_maxrss / 1024.0);
}

static void print_gl_summary(const dr_gl_stats *g, unsigned max_layers)
{
    printf("  GL: %s, %s\n", g->renderer, g->version);
    printf("  passes %u, peels drawn %d of %u (%d shaded), droplets %zu, kept after culling %zu",
           g->passes, g->layers, max_layers, g->shaded_layers, g->droplets, g->kept_after_cull);
    for (int k = 1; k < g->layers; k++)
        printf(k == 1 ? ", per layer %zu" : " %zu", g->kept_after_cascade[k]);
    printf("\n  tessellation levels %d..%d (cap %d), bound broken at the cap for %zu droplets\n",
           g->level_min, g->level_max, g->level_cap, g->bound_broken);
    printf("  ms: setup %.1f, opaque %.1f, cull %.1f, cascade %.1f, draw %.1f (", g->setup_ms,
           g->opaque_ms, g->cull_ms, g->cascade_ms, g->draw_total_ms);
    for (int k = 0; k < g->layers; k++)
        printf("%s%.1f", k ? " " : "", g->draw_ms[k]);
    printf("), readback %.1f, composite %.1f, total %.1f\n", g->readback_ms, g->composite_ms,
           g->total_ms);
}

/* Whether `word` is a value option written without "=VALUE" (so the next
 * word is its value). */
static int takes_value(const char *word)
{
    for (size_t i = 0; i < COUNT(render_options); i++)
        if (render_options[i].kind == CLI_OPTION_VALUE && strcmp(word, render_options[i].name) == 0)
            return 1;
    return 0;
}

/* Turns "-o X" into "--output X" so the option table can stay uniform. */
static void rewrite_short_output(int argc, char **argv)
{
    static char long_name[] = "--output";
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], "-o") == 0)
            argv[i] = long_name;
}

static dr_status load_scene(const cli_args *args, const char *scene_path, dr_scene **scene,
                            dr_error *err)
{
    if (!cli_args_given(args, "--demo"))
        return dr_scene_load(scene_path, NULL, scene, err);
    dr_scene_demo_desc demo = {0};
    int value;
    if (cli_args_given(args, "--droplets")) {
        if (cli_args_int(args, "--droplets", 1, 100000000, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        demo.droplet_count = (size_t)value;
    }
    if (cli_args_given(args, "--width")) {
        if (cli_args_int(args, "--width", 1, 65536, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        demo.width = (uint32_t)value;
    }
    if (cli_args_given(args, "--height")) {
        if (cli_args_int(args, "--height", 1, 65536, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        demo.height = (uint32_t)value;
    }
    return dr_scene_demo(&demo, scene, err);
}

/* Reads the options that shape the render; returns DR_ERR_INVALID with a
 * message naming the option. */
static dr_status read_render_desc(const cli_args *args, dr_render_desc *desc, dr_error *err)
{
    int value;
    if (cli_args_given(args, "--spp")) {
        if (cli_args_int(args, "--spp", 1, 1 << 20, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        desc->spp = (uint32_t)value;
    }
    if (cli_args_given(args, "--threads")) {
        if (cli_args_int(args, "--threads", 1, 256, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        desc->threads = value;
    }
    if (cli_args_given(args, "--seed")) {
        const char *text = cli_args_text(args, "--seed");
        if (!parse_u64(text, &desc->seed))
            return dr_error_set(err, DR_ERR_INVALID,
                                "--seed: expected an unsigned 64-bit integer, got '%s'", text);
        desc->override_seed = 1;
    }
    if (cli_args_given(args, "--entry-iterations")) {
        const char *text = cli_args_text(args, "--entry-iterations");
        if (strcmp(text, "exact") != 0) {
            if (cli_args_int(args, "--entry-iterations", 1, 64, &value, err) != DR_OK)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "--entry-iterations: expected 'exact' or an integer in "
                                    "[1, 64], got '%s'",
                                    text);
            desc->entry_iterations = value;
        }
    }
    static const char *const memories[] = {"fast", "small"};
    if (cli_args_given(args, "--tracer-memory")) {
        if (cli_args_choice(args, "--tracer-memory", memories, 2, 0, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        desc->tracer_memory = (dr_tracer_memory)value;
    }
    static const char *const silhouettes[] = {"exact", "hemisphere"};
    if (cli_args_given(args, "--silhouette")) {
        if (cli_args_choice(args, "--silhouette", silhouettes, 2, 0, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        desc->silhouette = value == 0 ? DR_RENDER_SILHOUETTE_EXACT : DR_RENDER_SILHOUETTE_HEMISPHERE;
    }
    return DR_OK;
}

int cli_render_run(int argc, char **argv)
{
    render_times times = {now_seconds(), 0.0, 0.0, 0.0};
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        print_render_help(stdout);
        return CLI_EXIT_OK;
    }
    rewrite_short_output(argc - 1, argv + 1);
    /* The scene path is the first word that is neither an option nor the
     * value of one, wherever it stands; the rest goes to the option parser. */
    char **rest = malloc((size_t)argc * sizeof *rest);
    if (!rest) {
        fputs("dropref render: out of memory\n", stderr);
        return CLI_EXIT_FAILURE;
    }
    const char *scene_path = NULL;
    int rest_count = 0;
    for (int i = 1; i < argc; i++) {
        if (argv[i][0] == '-') {
            rest[rest_count++] = argv[i];
            if (takes_value(argv[i]) && i + 1 < argc)
                rest[rest_count++] = argv[++i];
        } else if (!scene_path) {
            scene_path = argv[i];
        } else {
            rest[rest_count++] = argv[i]; /* the parser names it */
        }
    }
    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    dr_status parsed = cli_args_parse(&args, render_options, COUNT(render_options), rest_count,
                                      rest, &err);
    free(rest);
    if (parsed != DR_OK)
        return usage_error(err.message);
    int demo = cli_args_given(&args, "--demo");
    if (demo && scene_path)
        return usage_error("give either SCENE.json or --demo, not both");
    if (!demo && !scene_path)
        return usage_error("missing SCENE.json (or --demo)");
    if (!demo && (cli_args_given(&args, "--droplets") || cli_args_given(&args, "--width") ||
                  cli_args_given(&args, "--height")))
        return usage_error("--droplets, --width and --height apply to --demo only");
    const char *out_path = cli_args_text(&args, "--output");
    if (!out_path)
        return usage_error("missing -o OUT.exr");
    const char *preview = cli_args_text(&args, "--preview");
    double exposure = 0.0;
    if (cli_args_given(&args, "--exposure") &&
        cli_args_real(&args, "--exposure", CLI_ANY_REAL, &exposure, &err) != DR_OK)
        return usage_error(err.message);

    dr_render_desc desc = {0};
    if (read_render_desc(&args, &desc, &err) != DR_OK)
        return usage_error(err.message);
    const char *backends[DR_BACKEND_COUNT];
    for (int b = 0; b < DR_BACKEND_COUNT; b++)
        backends[b] = dr_backend_name((dr_backend)b);
    int backend = DR_BACKEND_MODEL;
    if (cli_args_given(&args, "--backend") &&
        cli_args_choice(&args, "--backend", backends, DR_BACKEND_COUNT, 0, &backend, &err) !=
            DR_OK)
        return usage_error(err.message);
    int use_gl = backend == DR_BACKEND_GL;
    if (!use_gl && (cli_args_given(&args, "--no-cull") || cli_args_given(&args, "--no-cascade") ||
                    cli_args_given(&args, "--exact-normal")))
        return usage_error("--no-cull, --no-cascade and --exact-normal apply to --backend gl only");
    if (use_gl && cli_args_given(&args, "--threads"))
        return usage_error("--threads applies to --backend model only");
    if (use_gl && desc.silhouette == DR_RENDER_SILHOUETTE_EXACT)
        return usage_error("--silhouette exact applies to --backend model only (the GL path draws "
                           "tessellated hemispheres)");

    dr_scene *scene = NULL;
    double t0 = now_seconds();
    dr_status st = load_scene(&args, scene_path, &scene, &err);
    times.scene = now_seconds() - t0;
    if (st != DR_OK) {
        if (st == DR_ERR_INVALID && demo && strncmp(err.message, "--", 2) == 0)
            return usage_error(err.message);
        fprintf(stderr, "dropref render: %s\n", err.message);
        return CLI_EXIT_FAILURE;
    }
    /* The outputs are checked before the render, not after it. */
    const dr_scene_data *data = dr_scene_get(scene);
    dr_output_path_desc od = {"-o", ".exr", data->inputs, data->input_count};
    st = dr_output_path_check(out_path, &od, &err);
    if (st == DR_OK && preview) {
        od.option = "--preview";
        od.extension = ".png";
        st = dr_output_path_check(preview, &od, &err);
    }
    if (st != DR_OK) {
        dr_scene_destroy(scene);
        if (st == DR_ERR_INVALID)
            return usage_error(err.message);
        fprintf(stderr, "dropref render: %s\n", err.message);
        return CLI_EXIT_FAILURE;
    }
    desc.scene = scene;
    desc.backend = (dr_backend)backend;
    if (isatty(STDERR_FILENO))
        desc.progress = progress_bar;
    dr_render_result *result = NULL;
    dr_gl_stats gl_stats;
    dr_gl_options gl = {0};
    gl.no_cull = cli_args_given(&args, "--no-cull");
    gl.no_cascade = cli_args_given(&args, "--no-cascade");
    gl.exact_normal = cli_args_given(&args, "--exact-normal");
    gl.stats = &gl_stats;
    if (use_gl)
        desc.gl = &gl;
    t0 = now_seconds();
    st = dr_render(&desc, &result, &err);
    times.render = now_seconds() - t0;
    cli_output_begin(); /* a signal now waits until the files are whole or gone */
    t0 = now_seconds();
    if (st == DR_OK)
        st = dr_render_write_exr(result, out_path, cli_args_given(&args, "--half"), &err);
    if (st == DR_OK && preview)
        st = dr_render_write_preview(result, preview, exposure, &err);
    times.write = now_seconds() - t0;
    cli_output_end();
    if (st == DR_OK && use_gl) {
        printf("wrote %s: %dx%d, %u spp, backend gl\n", out_path, dr_render_result_width(result),
               dr_render_result_height(result), gl_stats.passes > 1 ? gl_stats.passes - 1 : 1);
        print_gl_summary(&gl_stats, (unsigned)dr_scene_get(scene)->render.layers);
    } else if (st == DR_OK) {
        print_summary(result, out_path);
    }
    else
        fprintf(stderr, "dropref render: %s\n", err.message);
    if (st == DR_OK && preview)
        printf("wrote %s: tone-mapped sRGB preview of the beauty layer, exposure %g\n", preview,
               exposure);
    if (st == DR_OK) {
        dr_render_stats rs;
        dr_render_result_stats(result, &rs);
        print_times(&times, rs.seconds);
    }
    dr_render_result_destroy(result);
    dr_scene_destroy(scene);
    return st == DR_OK ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
}
