/* test_image_declared_size.c — what a file's declared size costs when the
 * file does not hold it. An HDR of 53 bytes whose header declares 3000x3000
 * pixels (216 MB of float buffers, within the 256 MiB bound it is read
 * under) must fail with the reader's message, and the resident memory may
 * grow by only a small part of the declared size: the buffers are not
 * written before the reader fills them, so a file that ends after its header
 * touches almost none of them. (Zeroing them first made this 53-byte file
 * cost 216 MB of writes and about half a second.) A valid HDR of the same
 * reader comes back texel for texel, so the uninitialised buffers are
 * filled whole on success. */
#include "../harness.h"
#include "dropref/dr_image.h"
#include "io_test_util.h"

#include <math.h>
#include <string.h>
#include <sys/resource.h>

static long max_rss_kib(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static void write_bytes(const char *path, const void *bytes, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(bytes, 1, size, f) != size || fclose(f) != 0) {
        perror(path);
        exit(EXIT_FAILURE);
    }
}

/* A flat (uncompressed) 4x2 RGBE file: texel (x, y) has mantissas
 * (16 + 8x, 40 + 8y, 200) and exponent 128 + 1, i.e. value m / 128. */
static void check_valid_hdr(const char *dir)
{
    char path[4200];
    tu_join(path, sizeof path, dir, "flat.hdr");
    char file[256];
    int n = snprintf(file, sizeof file, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n");
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 4; x++) {
            file[n++] = (char)(16 + 8 * x);
            file[n++] = (char)(40 + 8 * y);
            file[n++] = (char)200;
            file[n++] = (char)(128 + 1);
        }
    write_bytes(path, file, (size_t)n);
    dr_float_image img;
    dr_error err;
    dr_error_clear(&err);
    dr_status st = dr_image_read_linear(path, &img, &err);
    if (!th_check(st == DR_OK && img.width == 4 && img.height == 2, "flat HDR: %s %s",
                  dr_status_name(st), err.message))
        return;
    /* RGBE decodes mantissa m with exponent e as (m + 0.5) · 2^(e − 136)
     * (Ward's rgbe.c, which OpenImageIO follows) or m · 2^(e − 136); both
     * are within half a mantissa step of m / 128. */
    double worst = 0.0;
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 4; x++) {
            const float *t = &img.rgb[3 * (size_t)(y * 4 + x)];
            const double want[3] = {(16 + 8 * x) / 128.0, (40 + 8 * y) / 128.0, 200 / 128.0};
            for (int c = 0; c < 3; c++)
                worst = fmax(worst, fabs((double)t[c] - want[c]));
        }
    th_measure_le("flat HDR: largest |texel - m/128|", worst, 0.5 / 128.0);
    dr_float_image_free(&img);
}

static void check_declared_size(const char *dir)
{
    char path[4200];
    tu_join(path, sizeof path, dir, "declared.hdr");
    static const char header[] = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 3000 +X 3000\n\x02\x02";
    write_bytes(path, header, sizeof header - 1);
    /* float RGB as read, plus the native RGB the scanline reader fills */
    const double declared_mb = 3000.0 * 3000.0 * 3.0 * 4.0 * 2.0 / 1e6;
    long before = max_rss_kib();
    dr_float_image img;
    dr_error err;
    dr_error_clear(&err);
    dr_status st = dr_image_read_linear_bounded(path, (size_t)256 << 20, &img, &err);
    long after = max_rss_kib();
    printf("declared 3000x3000 in %zu bytes: %s\n", sizeof header - 1, err.message);
    th_check(st == DR_ERR_PARSE && strstr(err.message, "declared.hdr: reading pixels failed"),
             "declared size: %s \"%s\"", dr_status_name(st), err.message);
    th_check(img.rgb == NULL && img.width == 0, "a failed read left an image");
    /* ASan, when present, writes the shadow of each buffer (1/8 of it). */
    th_measure_le("declared size: resident growth / declared buffers",
                  (double)(after - before) * 1024.0 / 1e6 / declared_mb, 0.25);
}

int main(void)
{
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "image-size");
    /* The valid file first: it also loads OpenImageIO, whose libraries
     * would otherwise count in the growth measured below. */
    check_valid_hdr(dir);
    check_declared_size(dir);
    tu_remove_dir(dir);
    return th_finish("test_image_declared_size");
}
