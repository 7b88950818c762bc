/* png_write.c — dr_png_write_preview(): the 8-bit sRGB PNG preview, encoded
 * with libpng in memory and written through the atomic file (every write
 * checked, renamed only when whole).
 *
 * Previews (and the comparison heatmaps written through this function) are
 * written by libpng rather than OpenImageIO: loading OpenImageIO's ~250
 * shared libraries cost a third of a second or more per process, which was
 * most of the time of a small render with --preview. OpenImageIO is still
 * what reads images of any format (oiio_loader.c). */
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_atomic_file.h"
#include "dropref/dr_image.h"

/* The sRGB encoding (IEC 61966-2-1) of a linear value in [0, 1]. */
static double srgb_encode(double v)
{
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

/* The tone map of dr_image.h: clamp(x · scale, 0, 1), sRGB, round. */
static unsigned char tone_map_8bit(float x, double scale)
{
    double v = (double)x * scale;
    if (!(v > 0.0)) /* also NaN */
        return 0;
    if (v >= 1.0)
        return 255;
    return (unsigned char)lround(255.0 * srgb_encode(v));
}

/* The encoded file, grown as libpng writes. */
typedef struct png_memory {
    unsigned char *bytes;
    size_t size, capacity;
    int out_of_memory;
} png_memory;

static void memory_write(png_structp png, png_bytep data, png_size_t length)
{
    png_memory *m = png_get_io_ptr(png);
    if (m->out_of_memory)
        return;
    if (m->size + length > m->capacity) {
        size_t capacity = m->capacity ? m->capacity : 4096;
        while (capacity < m->size + length)
            capacity *= 2;
        unsigned char *grown = realloc(m->bytes, capacity);
        if (!grown) {
            m->out_of_memory = 1;
            return;
        }
        m->bytes = grown;
        m->capacity = capacity;
    }
    memcpy(m->bytes + m->size, data, length);
    m->size += length;
}

static void memory_flush(png_structp png) { (void)png; }

/* libpng reports errors by longjmp; the message is kept for dr_error. */
typedef struct png_failure {
    jmp_buf jump;
    char message[160];
} png_failure;

static void on_png_error(png_structp png, png_const_charp message)
{
    png_failure *f = png_get_error_ptr(png);
    strncpy(f->message, message ? message : "libpng error", sizeof f->message - 1);
    f->message[sizeof f->message - 1] = '\0';
    longjmp(f->jump, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message;
}

/* Encodes `rows` (height pointers to width·3 bytes) into *m; 0 and a
 * message in f on failure. Kept apart from the caller so that nothing the
 * longjmp could leave indeterminate lives in this frame besides png/info. */
static int encode(png_memory *m, png_failure *f, int width, int height, unsigned char **rows)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, f, on_png_error,
                                              on_png_warning);
    if (!png) {
        strcpy(f->message, "out of memory");
        return 0;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(f->jump)) {
        png_destroy_write_struct(&png, &info);
        if (!info)
            strcpy(f->message, "out of memory");
        return 0;
    }
    png_set_write_fn(png, m, memory_write, memory_flush);
    /* Previews are small and written once: zlib's fastest level keeps the
     * encode time well below the render's (files about 10% larger). */
    png_set_compression_level(png, 1);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* The sRGB chunk (with its gAMA and cHRM): readers take the values as
     * sRGB-encoded, which they are. */
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_set_rows(png, info, rows);
    png_write_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    png_destroy_write_struct(&png, &info);
    if (m->out_of_memory) {
        strcpy(f->message, "out of memory");
        return 0;
    }
    return 1;
}

dr_status dr_png_write_preview(const char *path, int width, int height, const float *rgb,
                               double exposure, dr_error *err)
{
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_png_write_preview: empty path");
    if (width <= 0 || height <= 0 || !rgb)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: preview %dx%d%s (size must be > 0, pixels given)", path, width,
                            height, rgb ? "" : " without pixels");
    /* PNG's own limit is 2^31 - 1 per side; the byte count must fit too. */
    if ((uint64_t)width * (uint64_t)height > SIZE_MAX / 3 / sizeof(float))
        return dr_error_set(err, DR_ERR_INVALID, "%s: preview %dx%d too large", path, width,
                            height);
    if (!isfinite(exposure))
        return dr_error_set(err, DR_ERR_INVALID, "%s: exposure %g is not finite", path,
                            exposure);
    size_t row_bytes = (size_t)width * 3, pixels = (size_t)width * (size_t)height;
    unsigned char *bytes = malloc(pixels * 3);
    unsigned char **rows = malloc((size_t)height * sizeof *rows);
    if (!bytes || !rows) {
        free(bytes);
        free(rows);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    double scale = exp2(exposure);
    for (size_t i = 0; i < pixels * 3; i++)
        bytes[i] = tone_map_8bit(rgb[i], scale);
    for (int y = 0; y < height; y++)
        rows[y] = bytes + (size_t)y * row_bytes;
    png_memory m = {0};
    png_failure f;
    f.message[0] = '\0';
    int encoded = encode(&m, &f, width, height, rows);
    free(rows);
    free(bytes);
    if (!encoded) {
        free(m.bytes);
        return dr_error_set(err, strcmp(f.message, "out of memory") == 0 ? DR_ERR_NOMEM
                                                                          : DR_ERR_IO,
                            "%s: encoding the PNG failed: %s", path, f.message);
    }
    dr_atomic_file file;
    dr_status st = dr_atomic_begin(path, &file, err);
    if (st == DR_OK) {
        st = dr_atomic_write_all(&file, m.bytes, m.size, err);
        if (st == DR_OK)
            st = dr_atomic_commit(&file, err);
        else
            dr_atomic_abort(&file);
    }
    free(m.bytes);
    return st;
}
