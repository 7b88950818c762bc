/* cli_render_frame.c — one image of `dropref render` (a frame of a time
 * series, or the scene): load, resolve, check the outputs, render, write,
 * summarise; and the loop over the frames. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "cli.h"
#include "cli_frames.h"
#include "cli_progress.h"
#include "cli_render_report.h"
#include "cli_render_run.h"
#include "cli_signals.h"
#include "dropref/dr_output_path.h"

static int usage_error(const char *message)
{
    fprintf(stderr, "dropref render: %s (see 'dropref render --help')\n", message);
    return CLI_EXIT_USAGE;
}

/* frame >= 0: the scene's frame of a time series (docs/scene.md "Frames"). */
static dr_status load_scene(const render_run *run, int64_t frame, cli_progress *steps,
                            dr_scene **scene, int *usage, dr_error *err)
{
    const cli_args *args = run->args;
    *usage = 0;
    if (!run->demo) {
        dr_scene_load_desc load = {0};
        load.has_frame = frame >= 0;
        load.frame = frame >= 0 ? frame : 0;
        load.require_frame_key = frame >= 0;
        load.max_memory_bytes = run->max_memory;
        load.progress = steps ? cli_progress_step : NULL;
        load.progress_user = steps;
        return dr_scene_load(run->scene_path, &load, scene, err);
    }
    dr_scene_demo_desc demo = {0};
    int value;
    *usage = 1; /* the demo's own options are the command line's */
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
    *usage = 0;
    return dr_scene_demo(&demo, scene, err);
}

/* The outputs of one image, named for its frame and checked before the
 * render (dr_output_path.h). */
typedef struct outputs {
    char *exr, *preview, *stats;
} outputs;

static void outputs_free(outputs *o)
{
    free(o->exr);
    free(o->preview);
    free(o->stats);
}

static dr_status name_one(const render_run *run, const char *pattern, int64_t frame, char **out,
                          dr_error *err)
{
    *out = NULL;
    if (!pattern)
        return DR_OK;
    if (run->frames)
        return cli_frames_output(pattern, frame, out, err);
    if (!(*out = strdup(pattern)))
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory");
    return DR_OK;
}

static dr_status name_outputs(const render_run *run, const dr_scene *scene, int64_t frame,
                              outputs *o, int *usage, dr_error *err)
{
    memset(o, 0, sizeof *o);
    dr_status st = name_one(run, run->out_pattern, frame, &o->exr, err);
    if (st == DR_OK)
        st = name_one(run, run->preview_pattern, frame, &o->preview, err);
    if (st == DR_OK)
        st = name_one(run, run->stats_pattern, frame, &o->stats, err);
    const dr_scene_data *data = dr_scene_get(scene);
    const struct {
        const char *path, *option, *extension;
    } checks[] = {{o->exr, "-o", ".exr"}, {o->preview, "--preview", ".png"},
                  {o->stats, "--stats", ".json"}};
    for (size_t i = 0; st == DR_OK && i < sizeof checks / sizeof checks[0]; i++) {
        if (!checks[i].path)
            continue;
        dr_output_path_desc od = {checks[i].option, checks[i].extension, data->inputs,
                                  data->input_count};
        st = dr_output_path_check(checks[i].path, &od, err);
    }
    *usage = st == DR_ERR_INVALID;
    return st;
}

/* The image and its preview; a signal during the writes waits until the
 * files are whole or gone. */
static dr_status write_image(const render_run *run, const dr_image *result,
                             const outputs *o, dr_error *err)
{
    cli_output_begin();
    dr_status st = dr_image_write_exr(result, o->exr, run->half, err);
    if (st == DR_OK && o->preview)
        st = dr_image_write_preview(result, o->preview, run->exposure, err);
    cli_output_end();
    return st;
}

static dr_status add_command_stats(dr_stats *stats, const double times[4], dr_error *err)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    dr_status st = dr_stats_set_number(stats, "command.scene_seconds", times[0], err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "command.render_seconds", times[1], err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "command.write_seconds", times[2], err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "command.seconds", times[3], err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "command.peak_rss_bytes", (double)ru.ru_maxrss * 1024.0, err);
    return st;
}

/* One image: frame >= 0 is a frame of a time series, -1 a plain scene. */
static int render_frame(render_run *run, int64_t frame)
{
    int root = cli_dist_is_root(run->dist);
    dr_error err;
    dr_error_clear(&err);
    dr_scene *scene = NULL;
    dr_stats *stats = NULL;
    dr_image *result = NULL;
    outputs out = {0};
    int usage = 0;
    double times[4] = {0}, t0 = cli_now_seconds();
    cli_progress progress;
    cli_progress_init(&progress, "dropref render");
    dr_status st = load_scene(run, frame, root ? &progress : NULL, &scene, &usage, &err);
    times[0] = cli_now_seconds() - t0;
    dr_render_desc desc = run->desc;
    desc.scene = scene;
    /* What the options come to for this scene, before anything is made: an
     * option the backend cannot honour here is the command line's fault. */
    dr_render_resolved resolved;
    if (st == DR_OK && (st = dr_render_desc_resolve(&desc, &resolved, &err)) != DR_OK)
        usage = st == DR_ERR_INVALID || st == DR_ERR_UNSUPPORTED;
    if (st == DR_OK && root)
        st = name_outputs(run, scene, frame, &out, &usage, &err);
    if (st == DR_OK)
        st = dr_stats_create(&stats, &err);
    st = cli_dist_agree(run->dist, st, &err);
    if (st == DR_OK) {
        desc.stats = stats;
        t0 = cli_now_seconds();
        st = cli_dist_render(run->dist, &desc, run->tile_rows, root ? cli_progress_step : NULL,
                             &progress, &result, &err);
        times[1] = cli_now_seconds() - t0;
        t0 = cli_now_seconds();
        if (st == DR_OK && root)
            st = write_image(run, result, &out, &err);
        times[2] = cli_now_seconds() - t0;
        times[3] = cli_now_seconds() - run->start;
        if (st == DR_OK && root)
            st = cli_dist_export_stats(run->dist, stats, &err);
        if (st == DR_OK && root)
            st = add_command_stats(stats, times, &err);
        if (st == DR_OK && root && out.stats)
            st = dr_stats_write_json(stats, out.stats, &err);
        st = cli_dist_agree(run->dist, st, &err);
    }
    if (st == DR_OK && root) {
        cli_render_print_summary(out.exr, stats, stdout);
        if (out.preview)
            printf("wrote %s: tone-mapped sRGB preview of the beauty layer, exposure %g\n",
                   out.preview, run->exposure);
        if (out.stats)
            printf("wrote %s: the render's statistics (docs/stats.md)\n", out.stats);
        cli_render_print_times(stats, stdout);
    }
    int code = st == DR_OK ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
    if (st != DR_OK && usage)
        code = usage_error(err.message);
    else if (st != DR_OK && root && frame >= 0)
        fprintf(stderr, "dropref render: frame %lld: %s\n", (long long)frame, err.message);
    else if (st != DR_OK && root)
        fprintf(stderr, "dropref render: %s\n", err.message);
    outputs_free(&out);
    dr_stats_destroy(stats);
    dr_image_destroy(result);
    dr_scene_destroy(scene);
    return code;
}

int cli_render_frames(render_run *run)
{
    dr_error err;
    if (cli_dist_start(cli_args_given(run->args, "--mpi"), &run->dist, &err) != DR_OK) {
        fprintf(stderr, "dropref render: %s\n", err.message);
        cli_dist_finish(run->dist);
        return CLI_EXIT_FAILURE;
    }
    if (run->tile_rows && !cli_dist_active(run->dist)) {
        cli_dist_finish(run->dist);
        return usage_error("--tile-rows applies to a render over MPI ranks (mpirun, or --mpi)");
    }
    int code = CLI_EXIT_OK;
    int64_t frame = run->frames ? run->first : -1;
    for (;; frame++) {
        code = render_frame(run, frame);
        if (code != CLI_EXIT_OK || !run->frames || frame == run->last)
            break;
    }
    if (run->frames && run->last > run->first && cli_dist_is_root(run->dist)) {
        if (code == CLI_EXIT_OK)
            printf("frames %lld..%lld: %lld images written\n", (long long)run->first,
                   (long long)run->last, (long long)(run->last - run->first + 1));
        else if (frame > run->first)
            fprintf(stderr, "dropref render: stopped at frame %lld; frames %lld..%lld were "
                    "written\n", (long long)frame, (long long)run->first, (long long)frame - 1);
    }
    cli_dist_finish(run->dist);
    return code;
}
