/* cli_render_line.c — `dropref render`'s command line into a render desc.
 * Every option is checked here, before anything is loaded; what an option
 * may be combined with comes from the registry's capabilities. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_frames.h"
#include "cli_render_run.h"

double cli_now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

/* "4294967296", "512M", "4G": a byte count, at least 1 MiB. */
static int parse_bytes(const char *text, size_t *out)
{
    uint64_t v;
    char digits[32];
    size_t n = text ? strlen(text) : 0;
    if (n == 0 || n >= sizeof digits)
        return 0;
    memcpy(digits, text, n + 1);
    uint64_t scale = 1;
    switch (digits[n - 1]) {
    case 'k': case 'K': scale = 1ull << 10; break;
    case 'm': case 'M': scale = 1ull << 20; break;
    case 'g': case 'G': scale = 1ull << 30; break;
    default: break;
    }
    if (scale > 1)
        digits[n - 1] = '\0';
    if (!parse_u64(digits, &v) || v > UINT64_MAX / scale || v * scale < (1u << 20) ||
        v * scale > (uint64_t)SIZE_MAX)
        return 0;
    *out = (size_t)(v * scale);
    return 1;
}

/* The options every backend shares, into the desc. */
static dr_status read_common(const cli_args *args, dr_render_desc *desc, dr_error *err)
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

/* A common option that only backends with `caps` take. */
static dr_status check_cap(const cli_args *args, const char *option, const dr_backend_info *b,
                           unsigned caps, dr_error *err)
{
    if (!cli_args_given(args, option) || (b->caps & caps) == caps)
        return DR_OK;
    char which[256];
    cli_backends_with(caps, which, sizeof which);
    return dr_error_set(err, DR_ERR_INVALID, "%s applies to --backend %s, not %s", option, which,
                        b->name);
}

static dr_status read_outputs(render_run *run, dr_error *err)
{
    const cli_args *args = run->args;
    run->out_pattern = cli_args_text(args, "--output");
    if (!run->out_pattern)
        return dr_error_set(err, DR_ERR_INVALID, "missing -o OUT.exr");
    run->preview_pattern = cli_args_text(args, "--preview");
    run->stats_pattern = cli_args_text(args, "--stats");
    run->half = cli_args_given(args, "--half");
    if (cli_args_given(args, "--exposure") &&
        cli_args_real(args, "--exposure", CLI_ANY_REAL, &run->exposure, err) != DR_OK)
        return DR_ERR_INVALID;
    if (cli_args_given(args, "--max-memory") &&
        !parse_bytes(cli_args_text(args, "--max-memory"), &run->max_memory))
        return dr_error_set(err, DR_ERR_INVALID,
                            "--max-memory: expected a byte count of at least 1M (suffixes k, M, "
                            "G), got '%s'",
                            cli_args_text(args, "--max-memory"));
    return DR_OK;
}

static dr_status read_frames(render_run *run, dr_error *err)
{
    const cli_args *args = run->args;
    cli_frames frames;
    if (cli_frames_read(args, &frames, err) != DR_OK)
        return DR_ERR_INVALID;
    run->frames = frames.active;
    run->first = frames.first;
    run->last = frames.last;
    if (frames.active && run->demo)
        return dr_error_set(err, DR_ERR_INVALID,
                            "--frames and --frame-index-from-env need a SCENE.json whose droplets "
                            "change with the frame (docs/scene.md \"Frames\"); the demo has none");
    if (frames.active &&
        (cli_frames_check_output("-o", run->out_pattern, err) != DR_OK ||
         (run->preview_pattern &&
          cli_frames_check_output("--preview", run->preview_pattern, err) != DR_OK) ||
         (run->stats_pattern && cli_frames_check_output("--stats", run->stats_pattern, err) != DR_OK)))
        return DR_ERR_INVALID;
    int tile_rows = 0;
    if (cli_args_given(args, "--tile-rows") &&
        cli_args_int(args, "--tile-rows", 1, 65536, &tile_rows, err) != DR_OK)
        return DR_ERR_INVALID;
    run->tile_rows = (uint32_t)tile_rows;
    return DR_OK;
}

dr_status cli_render_read_line(render_run *run, const cli_backend_flags *flags, dr_error *err)
{
    const cli_args *args = run->args;
    run->demo = cli_args_given(args, "--demo");
    if (run->demo && run->scene_path)
        return dr_error_set(err, DR_ERR_INVALID, "give either SCENE.json or --demo, not both");
    if (!run->demo && !run->scene_path)
        return dr_error_set(err, DR_ERR_INVALID, "missing SCENE.json (or --demo)");
    if (!run->demo && (cli_args_given(args, "--droplets") || cli_args_given(args, "--width") ||
                       cli_args_given(args, "--height")))
        return dr_error_set(err, DR_ERR_INVALID,
                            "--droplets, --width and --height apply to --demo only");
    dr_status st = read_outputs(run, err);
    if (st == DR_OK)
        st = read_common(args, &run->desc, err);
    const dr_backend_info *b = NULL;
    if (st == DR_OK)
        st = dr_backend_find(cli_args_text(args, "--backend"), &b, err);
    if (st == DR_OK)
        st = check_cap(args, "--threads", b, DR_BACKEND_CAP_ROWS, err);
    if (st == DR_OK)
        st = check_cap(args, "--tracer-memory", b, DR_BACKEND_CAP_ROWS, err);
    if (st == DR_OK)
        st = check_cap(args, "--entry-iterations", b, DR_BACKEND_CAP_ENTRY_SOLVE, err);
    if (st == DR_OK)
        st = check_cap(args, "--tile-rows", b, DR_BACKEND_CAP_ROWS, err);
    if (st == DR_OK)
        st = cli_backend_flags_text(flags, args, b, run->options, sizeof run->options, err);
    if (st == DR_OK)
        st = read_frames(run, err);
    if (st != DR_OK)
        return DR_ERR_INVALID;
    run->desc.backend = b->name;
    run->desc.options = run->options;
    return DR_OK;
}
