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
#include "cli_dist.h"
#include "cli_frames.h"
#include "cli_progress.h"
#include "cli_signals.h"
#include "dropref/dr_output_path.h"
#include "dropref/dr_gl.h"
#include "dropref/dr_physical.h"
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
     "hemisphere (default: the scene's); gl's tessellation\n"
     "draws hemispheres only"},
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
    {"--backend", CLI_OPTION_VALUE, "model|gl|physical",
     "model: the double-precision oracle (default); gl: the\n"
     "paper's OpenGL 4 pipeline, headless (docs/model.md §12);\n"
     "physical: path-traced physics with exact sun connections\n"
     "(docs/model.md §13)"},
    {"--target-noise", CLI_OPTION_VALUE, "E", "physical only: sample in rounds until the image's\n"
                                              "relative noise is <= E (the first round takes --spp)"},
    {"--max-spp", CLI_OPTION_VALUE, "N", "physical only: the cap of --target-noise (default 65536)"},
    {"--polarization", CLI_OPTION_VALUE, "unpolarized|sp",
     "physical only: average s and p at every interface\n"
     "(default), or carry them separately through each droplet"},
    {"--no-connections", CLI_OPTION_FLAG, NULL, "physical only: plain path tracing, no exact sun\n"
                                               "connections"},
    {"--connection-orders", CLI_OPTION_VALUE, "K",
     "physical only: connections solve internal reflections\n"
     "0 .. K-1 (default 2)"},
    {"--max-depth", CLI_OPTION_VALUE, "N", "physical only: path vertices at most (default 256)"},
    {"--no-cull", CLI_OPTION_FLAG, NULL, "gl only: draw every droplet (no culling pass)"},
    {"--no-cascade", CLI_OPTION_FLAG, NULL, "gl only: no cascade culling between layers"},
    {"--exact-normal", CLI_OPTION_FLAG, NULL, "gl only: the normal from the view ray and the sphere\n"
                                             "instead of the interpolated hemisphere offset"},
    {"--geometry", CLI_OPTION_VALUE, "tessellation|impostor",
     "gl only: what the draw pass rasterises per droplet:\n"
     "the paper's tessellated cap, or a quad ray-cast\n"
     "against the sphere (default: the scene's\n"
     "render.gl_geometry)"},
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
    fputs("             dropref render SCENE.json -o OUT.exr [--spp N] [--threads N]\n"
          "                 [--seed S] [--preview OUT.png] [--silhouette exact|hemisphere]\n"
          "                 [--backend model|gl|physical] [--no-cull] [--no-cascade]\n"
          "                 [--exact-normal] [--geometry tessellation|impostor]\n"
          "                 [--target-noise E] [--polarization unpolarized|sp] [--no-connections]\n"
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
          "Renders a dropref-scene/1 file (docs/scene.md) with the model of\n"
          "docs/model.md (in double precision with the model backend, the\n"
          "default; in float on OpenGL 4 with --backend gl) and writes a\n"
          "layered OpenEXR: beauty R,G,B,A; variance.* (spp > 1); one layer\n"
          "per term (front_diffuse, front_specular, back_diffuse,\n"
          "back_specular, env_reflection, env_refraction, background);\n"
          "depth.Z; normal.*; id.id; layers.count. With --backend physical\n"
          "the term layers are replaced by the path classes (environment,\n"
          "reflected, transmitted, internal_1, internal_2plus, multi_droplet,\n"
          "opaque_direct, opaque_indirect), which sum to beauty. Files are\n"
          "written to a temporary name and\n"
          "renamed, so an interrupted run leaves no half image. A progress bar\n"
          "shows on a terminal; a summary is printed at the end. Reading the\n"
          "droplets and building the BVH show their progress on stderr when\n"
          "they take more than a second (a bar on a terminal, else one line\n"
          "per step).\n"
          "\n"
          "A time series (docs/scene.md \"Frames\") renders one image per frame:\n"
          "--frames A:B, or --frame-index-from-env VAR for one frame of a job\n"
          "array. Under mpirun (a build with -Dmpi=enabled) every rank loads\n"
          "the scene, renders the tiles rank 0 hands out, and rank 0 writes the\n"
          "image, bit for bit the single-process one (docs/scale.md).\n"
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

/* wall >= 0: the render's wall time over MPI ranks, which replaces rank
 * 0's own (the rays are the whole image's either way). */
static void print_summary(const dr_render_result *r, const char *out_path, double wall)
{
    dr_render_stats st;
    dr_render_result_stats(r, &st);
    if (wall >= 0.0)
        st.seconds = wall;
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
    if (g->geometry == DR_GL_GEOMETRY_IMPOSTOR)
        printf("\n  geometry: impostor (one quad per droplet, ray-cast)\n");
    else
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

/* frame >= 0: the scene's frame of a time series (docs/scene.md "Frames"). */
static dr_status load_scene(const cli_args *args, const char *scene_path, int64_t frame,
                            cli_progress *steps, dr_scene **scene, dr_error *err)
{
    if (!cli_args_given(args, "--demo")) {
        dr_scene_load_desc load = {0};
        load.has_frame = frame >= 0;
        load.frame = frame >= 0 ? frame : 0;
        load.progress = steps ? cli_progress_step : NULL;
        load.progress_user = steps;
        return dr_scene_load(scene_path, &load, scene, err);
    }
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

/* What every frame of one `dropref render` shares. */
typedef struct render_run {
    const cli_args *args;
    const char *scene_path;
    const char *out_pattern, *preview_pattern; /* frame patterns when frames */
    double exposure;
    int frames;
    dr_render_desc desc; /* everything but the scene */
    dr_gl_options gl;
    dr_gl_stats gl_stats;
    dr_physical_options physical;
    dr_physical_stats physical_stats;
    cli_dist *dist;
    uint32_t tile_rows;
    render_times times; /* the current frame's, from the command's start */
} render_run;

/* The names of one render's outputs (the frame's, with frames), checked
 * before the render as every output is (dr_output_path.h); *usage: the
 * check refused a name the user must change. */
static dr_status output_names(const render_run *run, const dr_scene *scene, int64_t frame,
                              char **out_path, char **preview, int *usage, dr_error *err)
{
    dr_status st = DR_OK;
    *out_path = *preview = NULL;
    *usage = 0;
    if (run->frames) {
        st = cli_frames_output(run->out_pattern, frame, out_path, err);
        if (st == DR_OK && run->preview_pattern)
            st = cli_frames_output(run->preview_pattern, frame, preview, err);
    } else if (!(*out_path = strdup(run->out_pattern)) ||
               (run->preview_pattern && !(*preview = strdup(run->preview_pattern)))) {
        st = dr_error_set(err, DR_ERR_NOMEM, "out of memory");
    }
    if (st != DR_OK)
        return st;
    const dr_scene_data *data = dr_scene_get(scene);
    dr_output_path_desc od = {"-o", ".exr", data->inputs, data->input_count};
    st = dr_output_path_check(*out_path, &od, err);
    if (st == DR_OK && *preview) {
        od.option = "--preview";
        od.extension = ".png";
        st = dr_output_path_check(*preview, &od, err);
    }
    *usage = st == DR_ERR_INVALID;
    return st;
}

/* The outputs of one render, on rank 0 (or here); a signal during the
 * writes waits until the files are whole or gone. */
static dr_status write_outputs(const render_run *run, const dr_render_result *result,
                               const char *out_path, const char *preview, dr_error *err)
{
    cli_output_begin();
    dr_status st = dr_render_write_exr(result, out_path, cli_args_given(run->args, "--half"), err);
    if (st == DR_OK && preview)
        st = dr_render_write_preview(result, preview, run->exposure, err);
    cli_output_end();
    return st;
}

/* One image: frame >= 0 is a frame of a time series, -1 a plain scene. */
static int render_frame(render_run *run, int64_t frame)
{
    int root = cli_dist_is_root(run->dist);
    int demo = cli_args_given(run->args, "--demo");
    dr_error err;
    dr_error_clear(&err);
    dr_scene *scene = NULL;
    /* The long steps of the load and of the BVH builds, on rank 0's stderr. */
    cli_progress steps;
    cli_progress_init(&steps, "dropref render");
    double t0 = now_seconds();
    dr_status st = load_scene(run->args, run->scene_path, frame, root ? &steps : NULL, &scene,
                              &err);
    run->times.scene = now_seconds() - t0;
    if (st == DR_ERR_INVALID && demo && strncmp(err.message, "--", 2) == 0)
        return usage_error(err.message); /* the same on every rank */
    /* The GL path's tessellation draws hemispheres; its impostors (asked for,
     * or the scene's render.gl_geometry) the exact outline too. */
    if (st == DR_OK && run->desc.gl && run->desc.silhouette == DR_RENDER_SILHOUETTE_EXACT &&
        !(run->gl.geometry == DR_GL_GEOMETRY_IMPOSTOR ||
          (run->gl.geometry == DR_GL_GEOMETRY_SCENE &&
           dr_scene_get(scene)->render.gl_geometry == DR_SCENE_GL_IMPOSTOR))) {
        dr_scene_destroy(scene);
        return usage_error("--silhouette exact applies to --backend model and to --geometry "
                           "impostor (the GL path's tessellation draws hemispheres)");
    }
    if (st == DR_OK && frame >= 0 && !dr_scene_get(scene)->frame_dependent)
        st = dr_error_set(&err, DR_ERR_INVALID,
                          "%s: no key of the scene depends on the frame (docs/scene.md \"Frames\"): "
                          "every frame would be the same image",
                          run->scene_path);
    /* The outputs are checked before the render, not after it (by the rank
     * that writes them). */
    char *out_path = NULL, *preview = NULL;
    int usage = 0;
    if (st == DR_OK && root)
        st = output_names(run, scene, frame, &out_path, &preview, &usage, &err);
    st = cli_dist_agree(run->dist, st, &err);
    dr_render_result *result = NULL;
    if (st == DR_OK) {
        run->desc.scene = scene;
        run->desc.build_progress = root ? cli_progress_step : NULL;
        run->desc.build_progress_user = &steps;
        void (*progress)(void *, double) = root && isatty(STDERR_FILENO) ? progress_bar : NULL;
        t0 = now_seconds();
        st = cli_dist_render(run->dist, &run->desc, run->tile_rows, progress, &result, &err);
        run->times.render = now_seconds() - t0;
        run->desc.build_progress = NULL; /* steps lives in this frame only */
        t0 = now_seconds();
        if (st == DR_OK && root)
            st = write_outputs(run, result, out_path, preview, &err);
        run->times.write = now_seconds() - t0;
        st = cli_dist_agree(run->dist, st, &err);
    }
    if (st == DR_OK && root && run->desc.gl) {
        const char *geometry = dr_gl_geometry_name(run->gl_stats.geometry);
        printf("wrote %s: %dx%d, %u spp, backend gl (%s)\n", out_path,
               dr_render_result_width(result), dr_render_result_height(result),
               run->gl_stats.passes > 1 ? run->gl_stats.passes - 1 : 1, geometry ? geometry : "?");
        print_gl_summary(&run->gl_stats, (unsigned)dr_scene_get(scene)->render.layers);
    } else if (st == DR_OK && root) {
        print_summary(result, out_path, cli_dist_wall_seconds(run->dist));
        cli_dist_print_summary(run->dist, stdout);
        const dr_physical_stats *ps = &run->physical_stats;
        /* Over MPI these are rank 0's figures: its rows' noise, paths and
         * connections (the file's dropref:relative_noise is the image's). */
        if (run->desc.physical)
            printf("  physical%s: %u spp in %d round%s, relative noise %.4g, %llu paths, "
                   "%llu sun connections (%llu light paths)\n",
                   cli_dist_active(run->dist) ? " (rank 0's tiles)" : "", ps->spp, ps->rounds,
                   ps->rounds == 1 ? "" : "s", ps->relative_noise, (unsigned long long)ps->paths,
                   (unsigned long long)ps->connections, (unsigned long long)ps->connection_paths);
    }
    if (st == DR_OK && root && preview)
        printf("wrote %s: tone-mapped sRGB preview of the beauty layer, exposure %g\n", preview,
               run->exposure);
    if (st == DR_OK && root) {
        dr_render_stats rs;
        dr_render_result_stats(result, &rs);
        print_times(&run->times, rs.seconds);
    }
    int code = st == DR_OK ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
    if (st != DR_OK && usage) {
        code = usage_error(err.message);
    } else if (st != DR_OK && root && frame >= 0) {
        fprintf(stderr, "dropref render: frame %lld: %s\n", (long long)frame, err.message);
    } else if (st != DR_OK && root) {
        fprintf(stderr, "dropref render: %s\n", err.message);
    }
    free(out_path);
    free(preview);
    dr_render_result_destroy(result);
    dr_scene_destroy(scene);
    return code;
}

/* The physical backend's options; DR_ERR_INVALID naming the option. */
static dr_status read_physical_options(const cli_args *args, dr_physical_options *o, dr_error *err)
{
    int value;
    if (cli_args_given(args, "--target-noise")) {
        if (cli_args_real(args, "--target-noise", CLI_POSITIVE, &o->target_noise, err) != DR_OK)
            return DR_ERR_INVALID;
    }
    if (cli_args_given(args, "--max-spp")) {
        if (cli_args_int(args, "--max-spp", 1, 1 << 24, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        o->max_spp = (uint32_t)value;
    }
    static const char *const modes[] = {"unpolarized", "sp"};
    if (cli_args_given(args, "--polarization")) {
        if (cli_args_choice(args, "--polarization", modes, 2, 0, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        o->polarization = value == 0 ? DR_POLARIZATION_UNPOLARIZED : DR_POLARIZATION_SP;
    }
    o->no_connections = cli_args_given(args, "--no-connections");
    if (cli_args_given(args, "--connection-orders")) {
        if (cli_args_int(args, "--connection-orders", 1, DR_PHYSICAL_MAX_ORDERS, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        o->connection_orders = value;
    }
    if (cli_args_given(args, "--max-depth")) {
        if (cli_args_int(args, "--max-depth", 1, 1 << 16, &value, err) != DR_OK)
            return DR_ERR_INVALID;
        o->max_depth = value;
    }
    if (cli_args_given(args, "--max-spp") && !cli_args_given(args, "--target-noise"))
        return dr_error_set(err, DR_ERR_INVALID, "--max-spp applies with --target-noise only");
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
    int use_physical = backend == DR_BACKEND_PHYSICAL;
    static const char *const physical_only[] = {"--target-noise", "--max-spp", "--polarization",
                                                "--no-connections", "--connection-orders",
                                                "--max-depth"};
    for (size_t i = 0; !use_physical && i < COUNT(physical_only); i++)
        if (cli_args_given(&args, physical_only[i])) {
            char message[128];
            snprintf(message, sizeof message, "%s applies to --backend physical only",
                     physical_only[i]);
            return usage_error(message);
        }
    dr_physical_options physical = {0};
    if (use_physical && read_physical_options(&args, &physical, &err) != DR_OK)
        return usage_error(err.message);
    if (use_physical && desc.silhouette == DR_RENDER_SILHOUETTE_HEMISPHERE)
        return usage_error("--silhouette hemisphere applies to --backend model only (physics draws "
                           "exact spheres)");
    if (!use_gl && (cli_args_given(&args, "--no-cull") || cli_args_given(&args, "--no-cascade") ||
                    cli_args_given(&args, "--exact-normal") || cli_args_given(&args, "--geometry")))
        return usage_error("--no-cull, --no-cascade, --exact-normal and --geometry apply to "
                           "--backend gl only");
    if (use_gl && cli_args_given(&args, "--threads"))
        return usage_error("--threads applies to --backend model only");
    static const char *const geometries[] = {"tessellation", "impostor"};
    int geometry = -1;
    if (cli_args_given(&args, "--geometry") &&
        cli_args_choice(&args, "--geometry", geometries, 2, 0, &geometry, &err) != DR_OK)
        return usage_error(err.message);

    cli_frames frames;
    if (cli_frames_read(&args, &frames, &err) != DR_OK)
        return usage_error(err.message);
    if (frames.active && demo)
        return usage_error("--frames and --frame-index-from-env need a SCENE.json whose droplets "
                           "change with the frame (docs/scene.md \"Frames\"); the demo has none");
    if (frames.active && (cli_frames_check_output("-o", out_path, &err) != DR_OK ||
                          (preview && cli_frames_check_output("--preview", preview, &err) != DR_OK)))
        return usage_error(err.message);
    int tile_rows = 0;
    if (cli_args_given(&args, "--tile-rows") &&
        cli_args_int(&args, "--tile-rows", 1, 65536, &tile_rows, &err) != DR_OK)
        return usage_error(err.message);

    render_run run;
    memset(&run, 0, sizeof run);
    run.args = &args;
    run.scene_path = scene_path;
    run.out_pattern = out_path;
    run.preview_pattern = preview;
    run.exposure = exposure;
    run.frames = frames.active;
    run.desc = desc;
    run.desc.backend = (dr_backend)backend;
    run.gl.no_cull = cli_args_given(&args, "--no-cull");
    run.gl.no_cascade = cli_args_given(&args, "--no-cascade");
    run.gl.exact_normal = cli_args_given(&args, "--exact-normal");
    run.gl.geometry = geometry < 0    ? DR_GL_GEOMETRY_SCENE
                      : geometry == 1 ? DR_GL_GEOMETRY_IMPOSTOR
                                      : DR_GL_GEOMETRY_TESSELLATION;
    run.gl.stats = &run.gl_stats;
    if (use_gl)
        run.desc.gl = &run.gl;
    run.physical = physical;
    run.physical.stats = &run.physical_stats;
    if (use_physical)
        run.desc.physical = &run.physical;
    run.tile_rows = (uint32_t)tile_rows;
    run.times = times;
    if (cli_dist_start(cli_args_given(&args, "--mpi"), &run.dist, &err) != DR_OK) {
        fprintf(stderr, "dropref render: %s\n", err.message);
        cli_dist_finish(run.dist);
        return CLI_EXIT_FAILURE;
    }
    if (tile_rows && !cli_dist_active(run.dist)) {
        cli_dist_finish(run.dist);
        return usage_error("--tile-rows applies to a render over MPI ranks (mpirun, or --mpi)");
    }
    int code = CLI_EXIT_OK;
    int64_t frame = frames.active ? frames.first : -1;
    for (;; frame++) {
        code = render_frame(&run, frame);
        if (code != CLI_EXIT_OK || !frames.active || frame == frames.last)
            break;
    }
    if (frames.active && frames.last > frames.first && cli_dist_is_root(run.dist)) {
        if (code == CLI_EXIT_OK)
            printf("frames %lld..%lld: %lld images written\n", (long long)frames.first,
                   (long long)frames.last, (long long)(frames.last - frames.first + 1));
        else if (frame > frames.first)
            fprintf(stderr, "dropref render: stopped at frame %lld; frames %lld..%lld were "
                    "written\n", (long long)frame, (long long)frames.first, (long long)frame - 1);
    }
    cli_dist_finish(run.dist);
    return code;
}
