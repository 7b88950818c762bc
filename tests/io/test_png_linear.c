/* test_png_linear.c — dr_png_write_preview and dr_image_read_linear against
 * the sRGB formulas written out here:
 *   1. a gradient through all 256 sRGB levels comes back as exactly those
 *      levels (PNG write -> read -> re-encode), and row 0 stays on top;
 *   2. random radiance with exposure: the read-back level differs from the
 *      test's own tone map by at most one 8-bit step;
 *   3. a float EXR read through OpenImageIO equals the written values;
 *   4. a grey 8-bit PGM is replicated to RGB and linearised (OpenImageIO
 *      labels PNM "Rec709", so the BT.709 inverse transfer applies);
 *   5. a preview that does not fit (a full disk, simulated by a file size
 *      limit) fails and leaves neither the file nor a temporary behind. */
#include "../harness.h"
#include "dropref/dr_image.h"
#include "io_test_util.h"

#include <math.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* The tone map documented in dr_image.h, rewritten from the text. */
static double expected_level(float x, double exposure)
{
    double v = (double)x * pow(2.0, exposure);
    if (isnan(v) || v < 0.0)
        v = 0.0;
    if (v > 1.0)
        v = 1.0;
    return floor(255.0 * tu_srgb_from_linear(v) + 0.5);
}

static double level_of_linear(float v)
{
    return 255.0 * tu_srgb_from_linear((double)v);
}

static void check_gradient(const char *dir)
{
    enum { W = 256, H = 4 };
    static float rgb[W * H * 3];
    /* Row y, column x: R runs through every level left to right, G right to
     * left, B marks the row (row 0 darkest) to catch a vertical flip. */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            float *p = &rgb[((size_t)y * W + (size_t)x) * 3];
            p[0] = (float)tu_linear_from_srgb(x / 255.0);
            p[1] = (float)tu_linear_from_srgb((255 - x) / 255.0);
            p[2] = (float)tu_linear_from_srgb((y * 80) / 255.0);
        }
    char path[4096];
    tu_join(path, sizeof path, dir, "gradient.png");
    dr_error err = {0};
    th_check(dr_png_write_preview(path, W, H, rgb, 0.0, &err) == DR_OK,
             "gradient write: %s", err.message);
    unsigned char magic[8] = {0};
    FILE *fp = fopen(path, "rb");
    if (fp) {
        th_check(fread(magic, 1, 8, fp) == 8, "read PNG signature");
        fclose(fp);
    }
    th_check(memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0, "file is a PNG");

    dr_float_image img;
    if (!th_check(dr_image_read_linear(path, &img, &err) == DR_OK,
                  "gradient read: %s", err.message))
        return;
    th_check(img.width == W && img.height == H, "gradient size %dx%d",
             img.width, img.height);
    double worst = 0.0;
    for (int y = 0; y < H && img.width == W && img.height == H; y++)
        for (int x = 0; x < W; x++) {
            const float *p = &img.rgb[((size_t)y * W + (size_t)x) * 3];
            double want[3] = {x, 255 - x, y * 80};
            for (int c = 0; c < 3; c++) {
                double d = fabs(level_of_linear(p[c]) - want[c]);
                if (d > worst)
                    worst = d;
            }
        }
    th_measure_le("gradient: max |level read - level written| (8-bit steps)",
                  worst, 1e-3);
    dr_float_image_free(&img);
    th_check(img.rgb == NULL, "free clears the pointer");
}

static void check_random_exposure(const char *dir)
{
    enum { W = 33, H = 17 };
    static float rgb[W * H * 3];
    th_rng rng = th_rng_seeded(42);
    for (size_t i = 0; i < (size_t)W * H * 3; i++)
        rgb[i] = (float)(4.0 * th_uniform(&rng) - 0.5); /* <0 and >1 too */
    rgb[0] = NAN;
    rgb[1] = INFINITY;
    const double exposure = -1.5;
    char path[4096];
    tu_join(path, sizeof path, dir, "random.png");
    dr_error err = {0};
    th_check(dr_png_write_preview(path, W, H, rgb, exposure, &err) == DR_OK,
             "random write: %s", err.message);
    dr_float_image img;
    if (!th_check(dr_image_read_linear(path, &img, &err) == DR_OK,
                  "random read: %s", err.message))
        return;
    double worst = 0.0;
    for (size_t i = 0; i < (size_t)W * H * 3; i++) {
        double d = fabs(level_of_linear(img.rgb[i]) -
                        expected_level(rgb[i], exposure));
        if (d > worst)
            worst = d;
    }
    th_measure_le("random, exposure -1.5: max level error (8-bit steps)",
                  worst, 1.0);
    dr_float_image_free(&img);

    th_check(dr_png_write_preview(path, W, H, rgb, NAN, &err) ==
                 DR_ERR_INVALID && strstr(err.message, path),
             "NaN exposure refused: %s", err.message);
    char bad[4096];
    tu_join(bad, sizeof bad, dir, "missing_dir/p.png");
    th_check(dr_png_write_preview(bad, W, H, rgb, 0.0, &err) == DR_ERR_IO &&
                 strstr(err.message, bad),
             "PNG into missing directory: %s", err.message);
    printf("%-40s -> %s\n", "PNG into missing directory", err.message);
}

static void check_exr_through_oiio(const char *dir)
{
    enum { W = 5, H = 3 };
    float planes[3][W * H];
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < W * H; i++)
            planes[c][i] = (float)(c * 100 + i) * 0.37f - 2.0f;
    dr_exr_channel ch[] = {{"R", planes[0]}, {"G", planes[1]}, {"B", planes[2]}};
    dr_exr_desc d = {0};
    d.width = W;
    d.height = H;
    d.channels = ch;
    d.channel_count = 3;
    char path[4096];
    tu_join(path, sizeof path, dir, "rgb.exr");
    dr_error err = {0};
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "EXR write: %s",
             err.message);
    dr_float_image img;
    if (!th_check(dr_image_read_linear(path, &img, &err) == DR_OK,
                  "EXR read through OpenImageIO: %s", err.message))
        return;
    size_t bad = 0;
    for (int i = 0; i < W * H && img.width == W && img.height == H; i++)
        for (int c = 0; c < 3; c++)
            bad += img.rgb[(size_t)i * 3 + (size_t)c] != planes[c][i];
    th_check(img.width == W && img.height == H, "size %dx%d", img.width,
             img.height);
    th_measure_le("float EXR via OpenImageIO: values not bit-equal",
                  (double)bad, 0.0);
    dr_float_image_free(&img);
}

static void check_grey_pgm(const char *dir)
{
    enum { W = 4, H = 2 };
    const unsigned char grey[W * H] = {0, 10, 100, 255, 128, 64, 32, 200};
    char path[4096];
    tu_join(path, sizeof path, dir, "grey.pgm");
    FILE *fp = fopen(path, "wb");
    fprintf(fp, "P5\n%d %d\n255\n", W, H);
    fwrite(grey, 1, sizeof grey, fp);
    fclose(fp);
    dr_float_image img;
    dr_error err = {0};
    if (!th_check(dr_image_read_linear(path, &img, &err) == DR_OK,
                  "grey read: %s", err.message))
        return;
    double worst = 0.0;
    for (int i = 0; i < W * H && img.width == W && img.height == H; i++)
        for (int c = 0; c < 3; c++) {
            double d = fabs((double)img.rgb[i * 3 + c] -
                            tu_linear_from_rec709(grey[i] / 255.0));
            if (d > worst)
                worst = d;
        }
    th_check(img.width == W && img.height == H, "grey size %dx%d", img.width,
             img.height);
    th_measure_le("grey PGM replicated + Rec709 decoded: max abs err", worst,
                  1e-6);
    dr_float_image_free(&img);
}

/* In a child limited to 200-byte files (writes past it fail with EFBIG,
 * SIGXFSZ ignored, as on a full disk they fail with ENOSPC), a noisy 64x64
 * preview must fail; once it kept a truncated PNG and returned success. */
static void check_full_disk(const char *dir)
{
    enum { W = 64, H = 64 };
    char path[4200];
    tu_join(path, sizeof path, dir, "full.png");
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        static float rgb[W * H * 3];
        unsigned long long x = 12345;
        for (size_t i = 0; i < sizeof rgb / sizeof rgb[0]; i++) {
            x = th_mix64(x);
            rgb[i] = (float)(x >> 40) / (float)(1 << 24);
        }
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit lim = {200, 200};
        setrlimit(RLIMIT_FSIZE, &lim);
        dr_error err;
        dr_error_clear(&err);
        dr_status st = dr_png_write_preview(path, W, H, rgb, 0.0, &err);
        printf("preview on a full disk: %s: %s\n", dr_status_name(st), err.message);
        fflush(stdout);
        _exit(st == DR_ERR_IO && strstr(err.message, "full.png") ? 0 : 1);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    struct stat st;
    th_check(WIFEXITED(status) && WEXITSTATUS(status) == 0,
             "a preview that does not fit did not fail with DR_ERR_IO");
    th_check(stat(path, &st) != 0, "a truncated preview was kept at %s", path);
}

int main(void)
{
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "png-linear");
    check_gradient(dir);
    check_random_exposure(dir);
    check_exr_through_oiio(dir);
    check_grey_pgm(dir);
    check_full_disk(dir);
    th_measure_le("temporary files left", (double)tu_count_entries(dir, ".tmp-"),
                  0.0);
    tu_remove_dir(dir);
    return th_finish("test_png_linear");
}
