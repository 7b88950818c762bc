/* test_cli_frames.c — `dropref render` over a time series (docs/scene.md
 * "Frames"): --frames A:B writes one EXR per frame through the output
 * pattern, each from its own droplet file and tagged with its frame; one
 * frame picked by --frame-index-from-env (a job array's task) is the same
 * image bit for bit; a missing frame stops the run with a located error
 * after the frames before it are written; bad ranges, variables and output
 * names are usage errors naming the option. In a build without MPI, a
 * launch by mpirun (its variables) and --mpi are refused.
 * argv[1] = the dropref executable, argv[2] = "mpi" or "no-mpi". */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dropref/dr_image.h"
#include "harness.h"

static const char *dropref;
static char dir[256];

/* Runs `env dropref render args` in the test directory; stderr's lines
 * are kept in `message` (joined), the exit status returned. */
static int run(const char *env, const char *args, char *message, size_t size)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && %s '%s' render %s >stdout.txt 2>stderr.txt", dir, env,
             dropref, args);
    int st = system(cmd);
    message[0] = '\0';
    snprintf(cmd, sizeof cmd, "%s/stderr.txt", dir);
    FILE *f = fopen(cmd, "r");
    if (f) {
        size_t n = fread(message, 1, size - 1, f);
        message[n] = '\0';
        fclose(f);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect(const char *env, const char *args, int code, const char *needle)
{
    char message[4096];
    int got = run(env, args, message, sizeof message);
    th_check(got == code, "%s dropref render %s: exit %d, want %d (%s)", env, args, got, code,
             message);
    if (needle)
        th_check(strstr(message, needle) != NULL, "dropref render %s: message '%s' lacks '%s'",
                 args, message, needle);
    printf("%-64.64s exit %d: %.*s\n", args, got, (int)strcspn(message, "\n"), message);
}

static int exists(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

static dr_image *read_exr(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    dr_image *img = NULL;
    dr_error err;
    if (!th_check(dr_image_read_exr(path, &img, &err) == DR_OK, "%s", err.message))
        return NULL;
    return img;
}

/* 1 when every channel of a and b has the same bits. */
static int same_pixels(const dr_image *a, const dr_image *b)
{
    size_t n = (size_t)dr_image_width(a) * (size_t)dr_image_height(a);
    if (dr_image_channel_count(a) != dr_image_channel_count(b))
        return 0;
    for (size_t c = 0; c < dr_image_channel_count(a); c++) {
        const char *name = dr_image_channel_name(a, c);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y || memcmp(x, y, n * sizeof *x) != 0)
            return 0;
    }
    return 1;
}

static void write_file(const char *name, const void *bytes, size_t n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    th_check(f && fwrite(bytes, 1, n, f) == n && fclose(f) == 0, "cannot write %s", path);
}

#define SCENE(droplets)                                                                           \
    "{\"format\": \"dropref-scene/1\","                                                           \
    " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"  \
    " \"ortho_height\": 4, \"width\": 24, \"height\": 16},"                                       \
    " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, 0, -1], \"intensity\": [1, 1, 1]}," \
    " \"environment\": {\"type\": \"constant\", \"color\": [0.5, 0.5, 0.5]},"                    \
    " \"droplets\": " droplets ", \"render\": {\"spp\": 1}}"

int main(int argc, char **argv)
{
    if (argc < 3) {
        printf("usage: test_cli_frames DROPREF mpi|no-mpi\n");
        return EXIT_FAILURE;
    }
    static char exe[4096];
    if (!realpath(argv[1], exe)) { /* the commands run in the test's directory */
        printf("cannot resolve %s\n", argv[1]);
        return EXIT_FAILURE;
    }
    dropref = exe;
    int mpi_build = strcmp(argv[2], "mpi") == 0;
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/dropref-cli-frames-XXXXXX", base && base[0] ? base : "/tmp");
    if (!th_check(mkdtemp(dir) != NULL, "cannot create a temporary directory"))
        return th_finish("cli_frames");

    /* Frames 0..3: frame f holds one droplet at x = f - 1.5. */
    for (int f = 0; f < 4; f++) {
        float rec[4] = {(float)f - 1.5f, 0.0f, 0.0f, 0.6f};
        char name[64];
        snprintf(name, sizeof name, "drops.%04d.f32", f);
        write_file(name, rec, sizeof rec);
    }
    const char *series = SCENE("{\"file\": \"drops.%04d.f32\", \"format\": \"f32\"}");
    const char *fixed = SCENE("[[0, 0, 0, 0.5]]");
    write_file("series.json", series, strlen(series));
    write_file("fixed.json", fixed, strlen(fixed));

    expect("", "series.json --frames 1:3 -o out.%04d.exr --threads 2", 0, NULL);
    th_check(!exists("out.0000.exr") && exists("out.0001.exr") && exists("out.0002.exr") &&
                 exists("out.0003.exr") && !exists("out.0004.exr"),
             "--frames 1:3 did not write exactly out.0001..0003.exr");
    dr_image *frame[4] = {NULL, NULL, NULL, NULL};
    for (int f = 1; f <= 3; f++) {
        char name[64], want[16];
        snprintf(name, sizeof name, "out.%04d.exr", f);
        snprintf(want, sizeof want, "%d", f);
        if (!(frame[f] = read_exr(name)))
            continue;
        const char *tag = dr_image_attribute(frame[f], "dropref:frame");
        th_check(tag && strcmp(tag, want) == 0, "%s: dropref:frame is %s, want %s", name,
                 tag ? tag : "(none)", want);
        /* The droplet's column: id.id is 0 where the pixel-centre ray meets it. */
        const float *id = dr_image_channel(frame[f], "id.id");
        int lo = 99, hi = -1;
        for (int i = 0; id && i < 24; i++)
            if (id[8 * 24 + i] == 0.0f) {
                lo = i < lo ? i : lo;
                hi = i > hi ? i : hi;
            }
        double centre = 0.5 * (lo + hi + 1) / 24.0 * 6.0 - 3.0; /* width 6 world units */
        th_check(hi >= lo && centre > (f - 1.5) - 0.3 && centre < (f - 1.5) + 0.3,
                 "%s: the droplet is at x = %.2f, want %.1f (its frame's file)", name, centre,
                 f - 1.5);
    }
    th_check(frame[1] && frame[2] && !same_pixels(frame[1], frame[2]),
             "frames 1 and 2 are the same image");

    /* One frame of a job array: the same image as frame 2 of the range. */
    expect("TASK=2", "series.json --frame-index-from-env TASK -o task.%04d.exr", 0, NULL);
    dr_image *task = exists("task.0002.exr") ? read_exr("task.0002.exr") : NULL;
    th_check(task && frame[2] && same_pixels(task, frame[2]) && !exists("task.0000.exr"),
             "--frame-index-from-env TASK=2 is not frame 2 of --frames 1:3 bit for bit");
    expect("TASK=3", "series.json --frames 1:3 --frame-index-from-env TASK -o t3.%d.exr", 0, NULL);
    th_check(exists("t3.3.exr") && !exists("t3.1.exr"), "TASK=3 within --frames 1:3 was not frame 3");
    dr_image_destroy(task);
    for (int f = 0; f < 4; f++)
        dr_image_destroy(frame[f]);

    /* A missing frame: frames 2 and 3 written, then a located error. */
    expect("", "series.json --frames 2:5 -o miss.%04d.exr", 1,
           "frame 4: series.json: $.droplets.file (frame 4): cannot open");
    char message[4096];
    run("", "series.json --frames 2:5 -o miss.%04d.exr", message, sizeof message);
    th_check(strstr(message, "drops.0004.f32") && strstr(message, "stopped at frame 4"),
             "the missing frame's message lacks the file or where it stopped: %s", message);
    th_check(exists("miss.0002.exr") && exists("miss.0003.exr") && !exists("miss.0004.exr"),
             "frames before the missing one were not written, or the missing one was");

    /* Usage and input errors. */
    expect("", "series.json -o plain.exr", 1, "$.droplets.file: \"drops.%04d.f32\" is a frame pattern");
    expect("", "fixed.json --frames 0:2 -o fixed.%d.exr", 1,
           "no key of the scene depends on the frame");
    th_check(!exists("fixed.0.exr"), "a static scene over frames wrote an image");
    expect("", "series.json --frames 1:3 -o out.exr", 2, "-o: with frames the name needs a frame pattern");
    expect("", "series.json --frames 1:3 -o o.%d.exr --preview p.png", 2,
           "--preview: with frames the name needs a frame pattern");
    expect("", "series.json --frames 1:3 -o o.%4d.exr", 2, "-o: \"o.%4d.exr\": character 3");
    expect("", "series.json --frames 3:1 -o o.%d.exr", 2, "--frames: the last frame comes before");
    expect("", "series.json --frames 1-3 -o o.%d.exr", 2, "--frames: expected A:B or N");
    expect("", "series.json --frames -1:3 -o o.%d.exr", 2, "--frames");
    expect("", "series.json --frame-index-from-env NO_SUCH_VAR_HERE -o o.%d.exr", 2,
           "the variable NO_SUCH_VAR_HERE is not set");
    expect("TASK=x7", "series.json --frame-index-from-env TASK -o o.%d.exr", 2,
           "TASK is 'x7', not a frame index");
    expect("TASK=9", "series.json --frames 1:3 --frame-index-from-env TASK -o o.%d.exr", 2,
           "TASK is 9, outside --frames 1:3");
    expect("", "--demo --frames 0:1 -o o.%d.exr", 2, "the demo has none");
    expect("", "fixed.json -o o.exr --tile-rows 4", 2, "--tile-rows applies to a render over MPI");
    if (!mpi_build) {
        expect("OMPI_COMM_WORLD_SIZE=4", "fixed.json -o o.exr", 1,
               "one of 4 processes, but this dropref was built without MPI");
        expect("", "fixed.json -o o.exr --mpi", 1, "--mpi: this dropref was built without MPI");
        th_check(!exists("o.exr"), "a refused launch wrote an image");
    }

    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
    return th_finish("cli_frames");
}
