/* test_cli_render.c — `dropref render` as a user calls it: the scene path
 * anywhere among the options (a regression: it once had to come first), the
 * EXR it writes, and the exit codes and messages of bad command lines.
 * argv[1] = the dropref executable, argv[2] = the source root. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dropref/dr_image.h"
#include "harness.h"

static const char *dropref, *root;

/* Runs dropref with `args` (shell words we control), stderr to a file;
 * returns the exit status and leaves stderr's first line in `message`. */
static int run(const char *args, char *message, size_t size)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' render %s >/dev/null 2>cli_render_stderr.txt", dropref, args);
    int st = system(cmd);
    message[0] = '\0';
    FILE *f = fopen("cli_render_stderr.txt", "r");
    if (f) {
        if (!fgets(message, (int)size, f))
            message[0] = '\0';
        fclose(f);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect(const char *args, int code, const char *needle)
{
    char message[2048];
    int got = run(args, message, sizeof message);
    th_check(got == code, "dropref render %s: exit %d, want %d (%s)", args, got, code, message);
    if (needle)
        th_check(strstr(message, needle) != NULL, "dropref render %s: message '%s' lacks '%s'", args,
                 message, needle);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        printf("usage: test_cli_render DROPREF SOURCE_ROOT\n");
        return EXIT_FAILURE;
    }
    dropref = argv[1];
    root = argv[2];
    char args[2048];
    unlink("cli_render.exr");
    snprintf(args, sizeof args, "--spp 1 --threads 2 '%s/golden/scenes/single_ortho.json' -o cli_render.exr",
             root);
    expect(args, 0, NULL);
    dr_exr_image *img;
    dr_error err;
    if (th_check(dr_exr_read("cli_render.exr", &img, &err) == DR_OK, "%s", err.message)) {
        th_check(dr_exr_image_width(img) == 48 && dr_exr_image_height(img) == 48 &&
                     dr_exr_image_channel(img, "front_diffuse.R") != NULL &&
                     dr_exr_image_attribute(img, "dropref:scene_hash") != NULL,
                 "the EXR lacks its size, layers or metadata");
        const char *spp = dr_exr_image_attribute(img, "dropref:spp");
        th_check(spp && strcmp(spp, "1") == 0, "dropref:spp is %s, want 1", spp ? spp : "(none)");
        dr_exr_image_destroy(img);
    }
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json'", root);
    expect(args, 2, "-o");
    snprintf(args, sizeof args, "--demo '%s/golden/scenes/single_ortho.json' -o x.exr", root);
    expect(args, 2, "--demo");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o x.exr --silhouette round", root);
    expect(args, 2, "--silhouette");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o x.exr --spp 0", root);
    expect(args, 2, "--spp");
    expect("no_such_scene.json -o x.exr", 1, "no_such_scene.json");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o no_such_dir/x.exr", root);
    expect(args, 1, "no_such_dir/x.exr");
    th_check(access("x.exr", F_OK) != 0, "a failed render left x.exr behind");
    unlink("cli_render_stderr.txt");
    return th_finish("cli_render");
}
