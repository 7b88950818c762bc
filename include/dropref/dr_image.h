/* dr_image.h — image files: OpenEXR (written and read through the OpenEXR
 * Core C API) and everything else through OpenImageIO (PNG previews, and
 * reading any format OpenImageIO knows as linear float RGB).
 *
 * Conventions shared by every function here:
 *   - pixels are row-major, row 0 is the TOP row of the image;
 *   - every file is written to "<path>.tmp-XXXXXX" in the same directory and
 *     renamed over path only after a complete, successful write (see
 *     dr_atomic_file.h); on failure path is untouched and no temp remains;
 *   - errors name the file and carry the underlying library's message.
 */
#ifndef DROPREF_DR_IMAGE_H
#define DROPREF_DR_IMAGE_H

#include <stddef.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- EXR write */

typedef enum dr_exr_compression {
    DR_EXR_COMPRESSION_ZIP = 0, /* default: lossless zlib, 16 scanlines/chunk */
    DR_EXR_COMPRESSION_NONE = 1
} dr_exr_compression;

/* One image channel. name is the full EXR channel name in the multi-layer
 * convention "layer.channel" ("front_diffuse.R", "depth.Z", "id.id"), or a
 * bare name for the default layer ("R", "G", "B", "A"). data holds
 * width*height floats, row-major, row 0 = top. */
typedef struct dr_exr_channel {
    const char *name;
    const float *data;
} dr_exr_channel;

/* Header metadata (scene hash, spp, seed, version, effects...). */
typedef struct dr_exr_string_attr {
    const char *name;
    const char *value;
} dr_exr_string_attr;

typedef struct dr_exr_double_attr {
    const char *name;
    double value;
} dr_exr_double_attr;

typedef struct dr_exr_int_attr {
    const char *name;
    int value;
} dr_exr_int_attr;

/* Zero fields mean the default: half = 0 stores 32-bit float channels (1:
 * 16-bit half, rounded to nearest even), compression 0 = ZIP, no attributes.
 * width, height and at least one channel are required. Channels may come in
 * any order (the file stores them sorted by name, as EXR requires). Names
 * must be non-empty, unique, at most 255 bytes; attribute names must not be
 * one of the required EXR header attributes (channels, compression,
 * dataWindow, displayWindow, lineOrder, pixelAspectRatio, screenWindowCenter,
 * screenWindowWidth) nor repeat. */
typedef struct dr_exr_desc {
    int width, height;
    int half;
    dr_exr_compression compression;
    const dr_exr_channel *channels;
    size_t channel_count;
    const dr_exr_string_attr *strings;
    size_t string_count;
    const dr_exr_double_attr *doubles;
    size_t double_count;
    const dr_exr_int_attr *ints;
    size_t int_count;
    /* Chunks are compressed on this many threads and written in order, so
     * the file's bytes do not depend on it; 0: every online core. */
    int threads;
    /* zlib level of DR_EXR_COMPRESSION_ZIP, 1 (fastest) .. 9 (smallest);
     * 0: DR_EXR_DEFAULT_ZIP_LEVEL. */
    int zip_level;
} dr_exr_desc;

/* The zip level dropref writes with unless told otherwise: zlib's fastest,
 * for float layers of mostly smooth or empty content. On the 34 channels of
 * a one-droplet 640x480 render it deflated the predicted chunks in 0.58 of
 * the time of zlib's default 6, into a file 9 % larger. */
enum { DR_EXR_DEFAULT_ZIP_LEVEL = 1 };

/* Writes a single-part scanline EXR (data window = display window =
 * [0,width-1]x[0,height-1], increasing-Y line order). */
dr_status dr_exr_write(const char *path, const dr_exr_desc *desc,
                       dr_error *err);

/* ----------------------------------------------------------------- EXR read */

typedef enum dr_exr_pixel_type {
    DR_EXR_PIXEL_UINT = 0, /* values match exr_pixel_type_t */
    DR_EXR_PIXEL_HALF = 1,
    DR_EXR_PIXEL_FLOAT = 2
} dr_exr_pixel_type;

/* ------------------------------------------------------------- the image */

/* The one image type: named float planes (width·height floats each, row 0
 * at the top) and attributes (strings, or numbers read from a file). A
 * render returns one (dr_render), an EXR file is read into one
 * (dr_image_read_exr) and a comparison takes two (dr_compare.h): render →
 * write → read → compare without adapters. Channel names follow the EXR
 * multi-layer convention: "R", "front_diffuse.G", "depth.Z", "id.id". */
typedef struct dr_image dr_image;

/* An empty image of width × height ≥ 1 pixels. */
dr_status dr_image_create(int width, int height, dr_image **out, dr_error *err);
void dr_image_destroy(dr_image *image);

int dr_image_width(const dr_image *image);
int dr_image_height(const dr_image *image);
size_t dr_image_channel_count(const dr_image *image);
/* In the order added (a file's: sorted by name); NULL out of range. */
const char *dr_image_channel_name(const dr_image *image, size_t index);
/* width·height floats, row 0 = top; NULL if there is no such channel. */
const float *dr_image_channel(const dr_image *image, const char *name);
/* How a file stored channel `index` (a render's: FLOAT). */
dr_exr_pixel_type dr_image_channel_type(const dr_image *image, size_t index);
/* 1 if every channel was stored as half, else 0. */
int dr_image_is_half(const dr_image *image);
/* The bytes of its float channels. */
size_t dr_image_bytes(const dr_image *image);
/* Adds a zeroed channel; *data (may be NULL) gets its floats. Fails with
 * DR_ERR_INVALID for an empty or taken name, DR_ERR_NOMEM. */
dr_status dr_image_add_channel(dr_image *image, const char *name, float **data,
                               dr_error *err);

/* The value of a string attribute; NULL if absent or not a string. */
const char *dr_image_attribute(const dr_image *image, const char *name);
/* A numeric (double, float or int) attribute of a file as a double: 1 and
 * *value set when present, 0 when absent or a string. */
int dr_image_attribute_number(const dr_image *image, const char *name, double *value);
/* Every attribute (strings and numbers), in order, for listing metadata;
 * NULL when index is out of range. */
size_t dr_image_attribute_count(const dr_image *image);
const char *dr_image_attribute_name(const dr_image *image, size_t index);
/* Sets a string attribute (copied), replacing one of that name in place,
 * else after the others. */
dr_status dr_image_set_attribute(dr_image *image, const char *name, const char *value,
                                 dr_error *err);

/* A header may declare any size, and the file need not hold it (a chunk
 * table may point every chunk at one small chunk): every reader checks the
 * decoded size, width * height * channels * 4 bytes of float, against a
 * bound before it allocates, and fails with DR_ERR_NOMEM naming the numbers.
 * The functions without a bound use this one. */
#define DR_IMAGE_DEFAULT_MAX_BYTES ((size_t)4 << 30)

/* Reads a single-part scanline EXR with any compression OpenEXR supports.
 * Every channel is converted to float (half exactly, uint by value); the
 * string and numeric attributes are kept. Tiled, deep, multi-part and
 * subsampled files are refused (DR_ERR_UNSUPPORTED); dr_image_read_linear()
 * reads those as RGB. */
dr_status dr_image_read_exr(const char *path, dr_image **out, dr_error *err);
/* The same, with the decoded float planes held to max_bytes (0: the
 * default bound). */
dr_status dr_image_read_exr_bounded(const char *path, size_t max_bytes, dr_image **out,
                                    dr_error *err);

/* Writes every channel and attribute (the required EXR header attributes of
 * an image read from a file excepted: the writer makes its own) to a
 * single-part scanline EXR, ZIP-compressed, through a temporary file
 * renamed on success. half: store 16-bit half floats. */
dr_status dr_image_write_exr(const dr_image *image, const char *path, int half, dr_error *err);

/* A tone-mapped sRGB PNG of the beauty channels R, G, B (2^exposure scale,
 * dr_png_write_preview). */
dr_status dr_image_write_preview(const dr_image *image, const char *path, double exposure,
                                 dr_error *err);

/* ------------------------------------------------------- OpenImageIO bridge */

/* Writes an 8-bit sRGB PNG preview of linear radiance. rgb holds 3 floats per
 * pixel, row 0 top. The tone map, per channel: v = clamp(x * 2^exposure,
 * 0, 1), then the sRGB encoding (12.92 v below 0.0031308, else
 * 1.055 v^(1/2.4) - 0.055), then round(255 * value). NaN maps to 0. No
 * highlight compression: values >= 2^-exposure clip to white. The file is PNG
 * whatever path's extension is. */
dr_status dr_png_write_preview(const char *path, int width, int height,
                               const float *rgb, double exposure,
                               dr_error *err);

/* A float RGB image: 3 floats per pixel, row-major, row 0 top. */
typedef struct dr_float_image {
    int width, height;
    float *rgb;
} dr_float_image;

/* Reads the first subimage (full-resolution level) of any file OpenImageIO
 * supports (EXR, HDR, PNG, JPEG, TIFF...) as linear float RGB: one channel is
 * replicated to three; of two channels (grey + alpha) the first is
 * replicated; of three or more the first three are kept (alpha and the rest
 * are dropped, alpha is not multiplied in).
 * Linearisation follows the file's "oiio:ColorSpace" attribute:
 *   "sRGB" (any case)                  -> inverse sRGB transfer function;
 *   "Rec709" (any case)                -> inverse BT.709 transfer function
 *                                         (v < 0.081 ? v/4.5 :
 *                                         ((v+0.099)/1.099)^(1/0.45));
 *   "GammaCorrectedG" / "oiio:Gamma" g -> v^g;
 *   "linear", "scene_linear", "lin_*"  -> unchanged (no gamut conversion);
 *   absent or empty                    -> integer pixel formats (8/16-bit) are
 *                                         taken as sRGB, float/half as linear;
 *   anything else                      -> DR_ERR_UNSUPPORTED naming it.
 * A single-part scanline ".exr" with R, G, B (or Y) channels is read with
 * dr_image_read_exr instead, without loading OpenImageIO: the same values (EXR is
 * linear), R, G, B taken by name. Reads are bounded by
 * DR_IMAGE_DEFAULT_MAX_BYTES (dr_image_read_linear_bounded takes a bound).
 * On success *out owns rgb; free it with dr_float_image_free(). On failure
 * *out is zeroed. */
dr_status dr_image_read_linear(const char *path, dr_float_image *out,
                               dr_error *err);
/* The same, with the decoded image (all its channels as float, and the RGB
 * result) held to max_bytes (0: the default bound). A file that starts
 * with the OpenEXR magic number and that dr_image_read_exr finds damaged is
 * reported with that reader's message; only a layout it does not read
 * (tiled, deep, multi-part, no R/G/B/Y channels) goes to OpenImageIO. */
dr_status dr_image_read_linear_bounded(const char *path, size_t max_bytes,
                                       dr_float_image *out, dr_error *err);
void dr_float_image_free(dr_float_image *image);

#ifdef __cplusplus
}
#endif
#endif
