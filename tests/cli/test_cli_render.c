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
    dr_image *img;
    dr_error err;
    if (th_check(dr_image_read_exr("cli_render.exr", &img, &err) == DR_OK, "%s", err.message)) {
        th_check(dr_image_width(img) == 48 && dr_image_height(img) == 48 &&
                     dr_image_channel(img, "front_diffuse.R") != NULL &&
                     dr_image_attribute(img, "dropref:scene_hash") != NULL,
                 "the EXR lacks its size, layers or metadata");
        const char *spp = dr_image_attribute(img, "dropref:spp");
        th_check(spp && strcmp(spp, "1") == 0, "dropref:spp is %s, want 1", spp ? spp : "(none)");
        dr_image_destroy(img);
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

    /* The physical backend: its layers and metadata, a target noise, and
     * the options that belong to it alone. */
    unlink("cli_physical.exr");
    snprintf(args, sizeof args,
             "--backend physical --spp 4 --target-noise 0.5 --polarization sp '%s/golden/scenes/single_ortho.json' "
             "-o cli_physical.exr",
             root);
    expect(args, 0, NULL);
    if (th_check(dr_image_read_exr("cli_physical.exr", &img, &err) == DR_OK, "%s", err.message)) {
        th_check(dr_image_channel(img, "reflected.R") != NULL &&
                     dr_image_channel(img, "opaque_indirect.B") != NULL &&
                     dr_image_channel(img, "variance.G") != NULL &&
                     dr_image_channel(img, "front_diffuse.R") == NULL,
                 "the physical EXR lacks its path classes or variance, or has the model's terms");
        const char *b = dr_image_attribute(img, "dropref:backend");
        const char *pol = dr_image_attribute(img, "dropref:polarization");
        const char *tn = dr_image_attribute(img, "dropref:target_noise");
        th_check(b && strcmp(b, "physical") == 0 && pol && strcmp(pol, "sp") == 0 && tn,
                 "physical metadata: backend %s, polarization %s, target noise %s", b ? b : "-",
                 pol ? pol : "-", tn ? tn : "-");
        dr_image_destroy(img);
    }
    unlink("cli_physical.exr");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o x.exr --target-noise 0.1", root);
    expect(args, 2, "--target-noise applies to --backend physical, not model");
    snprintf(args, sizeof args,
             "'%s/golden/scenes/single_ortho.json' -o x.exr --backend physical --polarization circular", root);
    expect(args, 2, "--polarization");
    snprintf(args, sizeof args,
             "'%s/golden/scenes/single_ortho.json' -o x.exr --backend physical --target-noise -1", root);
    expect(args, 2, "--target-noise");
    snprintf(args, sizeof args,
             "'%s/golden/scenes/single_ortho.json' -o x.exr --backend physical --silhouette hemisphere", root);
    expect(args, 2, "does not draw the hemisphere outline");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o x.exr --backend physical --max-spp 9",
             root);
    expect(args, 2, "max_spp applies with target_noise only");
    snprintf(args, sizeof args, "'%s/golden/scenes/single_ortho.json' -o x.exr --backend raytrace", root);
    expect(args, 2, "physical");
    unlink("cli_render_stderr.txt");
    return th_finish("cli_render");
}
