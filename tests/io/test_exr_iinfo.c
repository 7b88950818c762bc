/* test_exr_iinfo.c — a file from dr_exr_write, read by an independent
 * program: OpenImageIO's `iinfo -v --stats` (path given as argv[1] by
 * meson). Checks size, pixel type, channel list, metadata, and per-channel
 * min/max against values computed here from the input arrays. Exits 77
 * (meson: skipped) when iinfo is not installed, saying so. */
#include "../harness.h"
#include "dropref/dr_image.h"
#include "io_test_util.h"

#include <string.h>

enum { W = 7, H = 3 };

/* Finds "key" in text and parses the 3 numbers after it. */
static int parse_three(const char *text, const char *key, double out[3])
{
    const char *p = strstr(text, key);
    if (!p)
        return 0;
    p += strlen(key);
    for (int i = 0; i < 3; i++) {
        char *end;
        out[i] = strtod(p, &end);
        if (end == p)
            return 0;
        p = end;
    }
    return 1;
}

int main(int argc, char **argv)
{
    if (argc < 2 || access(argv[1], X_OK) != 0) {
        printf("SKIPPED: iinfo (Debian package openimageio-tools) not found; "
               "no external cross-check of the EXR writer was made\n");
        return 77;
    }
    char dir[4096], path[4096];
    tu_make_dir(dir, sizeof dir, "exr-iinfo");
    tu_join(path, sizeof path, dir, "cross.exr");

    float r[W * H], z[W * H], g[W * H];
    th_rng rng = th_rng_seeded(3);
    for (int i = 0; i < W * H; i++) {
        r[i] = (float)(-4.0 + 8.0 * th_uniform(&rng));
        z[i] = (float)(1000.0 * th_uniform(&rng));
        g[i] = (float)th_uniform(&rng);
    }
    /* Given out of order on purpose; EXR lists channels sorted. */
    dr_exr_channel ch[] = {{"depth.Z", z}, {"R", r}, {"front_diffuse.G", g}};
    const float *sorted[3] = {r, z, g}; /* R, depth.Z, front_diffuse.G */
    dr_exr_string_attr s[] = {{"dropref:sceneHash", "abc123"}};
    dr_exr_int_attr ints[] = {{"dropref:spp", 64}};
    dr_exr_desc desc = {0};
    desc.width = W;
    desc.height = H;
    desc.channels = ch;
    desc.channel_count = 3;
    desc.strings = s;
    desc.string_count = 1;
    desc.ints = ints;
    desc.int_count = 1;
    dr_error err = {0};
    if (!th_check(dr_exr_write(path, &desc, &err) == DR_OK, "write: %s",
                  err.message)) {
        tu_remove_dir(dir);
        return th_finish("test_exr_iinfo");
    }

    char command[8300];
    snprintf(command, sizeof command, "'%s' -v --stats '%s' 2>&1", argv[1],
             path);
    static char text[65536];
    size_t len = 0;
    FILE *pipe = popen(command, "r");
    if (pipe) {
        len = fread(text, 1, sizeof text - 1, pipe);
        pclose(pipe);
    }
    text[len] = '\0';
    printf("--- %s\n%s---\n", command, text);

    char size_line[64];
    snprintf(size_line, sizeof size_line, "%d x", W);
    th_check(strstr(text, size_line) && strstr(text, "3, 3 channel"),
             "iinfo reports %dx%d with 3 channels", W, H);
    th_check(strstr(text, "float openexr") != NULL,
             "iinfo reports float pixels");
    th_check(strstr(text, "channel list: R, depth.Z, front_diffuse.G") != NULL,
             "iinfo lists the channels sorted");
    th_check(strstr(text, "dropref:sceneHash: \"abc123\"") != NULL,
             "iinfo shows the string attribute");
    th_check(strstr(text, "dropref:spp: 64") != NULL,
             "iinfo shows the int attribute");

    double mins[3], maxs[3];
    int have = parse_three(text, "Stats Min:", mins) &&
               parse_three(text, "Stats Max:", maxs);
    th_check(have, "iinfo printed min/max statistics");
    double worst = have ? 0.0 : (double)INFINITY;
    for (int c = 0; c < 3 && have; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < W * H; i++) {
            lo = fmin(lo, (double)sorted[c][i]);
            hi = fmax(hi, (double)sorted[c][i]);
        }
        /* iinfo prints 6 decimals: allow half a unit of the last digit
         * relative to the magnitude. */
        worst = fmax(worst, fabs(mins[c] - lo) / fmax(1.0, fabs(lo)));
        worst = fmax(worst, fabs(maxs[c] - hi) / fmax(1.0, fabs(hi)));
    }
    th_measure_le("iinfo min/max vs input (relative, 6-digit print)", worst,
                  1e-6);
    tu_remove_dir(dir);
    return th_finish("test_exr_iinfo");
}
