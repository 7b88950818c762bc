/* oiio_loader.c — the public image function of dr_image.h that needs
 * OpenImageIO (reading any image format), forwarded to the module
 * (oiio_module.h explains why); plain scanline EXRs are read without it,
 * and PNG previews are written by libpng (png_write.c).
 *
 * Each call asks the dynamic loader for the module; after the first time
 * dlopen only finds the already loaded module and counts a reference, so
 * nothing is cached here and there is no process-wide state of our own. The
 * module is never closed: unloading OpenImageIO is not worth its cost. */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "exr_header_sizes.h"
#include "oiio_module.h"

/* Where the module may be: DROPREF_OIIO_MODULE (environment) first, then the
 * build tree, then the installed location (both set by meson). */
static void *open_module(dr_error *err)
{
    const char *candidates[3] = {getenv("DROPREF_OIIO_MODULE"), DROPREF_OIIO_BUILD_PATH,
                                 DROPREF_OIIO_INSTALL_PATH};
    const char *last_error = "not found";
    for (int i = 0; i < 3; i++) {
        if (!candidates[i] || !candidates[i][0])
            continue;
        void *h = dlopen(candidates[i], RTLD_NOW | RTLD_LOCAL);
        if (h)
            return h;
        const char *e = dlerror();
        if (e)
            last_error = e;
    }
    dr_error_set(err, DR_ERR_BACKEND,
                 "cannot load the OpenImageIO module (tried $DROPREF_OIIO_MODULE, %s, %s): %s",
                 DROPREF_OIIO_BUILD_PATH, DROPREF_OIIO_INSTALL_PATH, last_error);
    return NULL;
}

static void *find_symbol(const char *name, dr_error *err)
{
    void *h = open_module(err);
    if (!h)
        return NULL;
    void *sym = dlsym(h, name);
    if (!sym)
        dr_error_set(err, DR_ERR_BACKEND, "the OpenImageIO module has no %s", name);
    return sym;
}

/* The first four bytes of every OpenEXR file (0x762f3101, little-endian). */
static int has_exr_magic(const char *path)
{
    unsigned char magic[4] = {0, 0, 0, 0};
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    size_t got = fread(magic, 1, 4, f);
    fclose(f);
    return got == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 &&
           magic[3] == 0x01;
}

/* A scanline OpenEXR with R, G, B (or Y) channels, read with the project's
 * own Core API reader: OpenEXR is linear by definition, and this avoids
 * loading OpenImageIO (and its large per-read buffers) for the common
 * environment-map format. Returns DR_ERR_UNSUPPORTED (err untouched) when
 * the file is not such an EXR, so the caller can hand it to OpenImageIO; any
 * other failure is the reader's, with its message: a damaged EXR is not
 * handed to a second decoder. */
static dr_status read_plain_exr(const char *path, size_t max_bytes, dr_float_image *out,
                                dr_error *err)
{
    size_t len = strlen(path);
    if (len < 4 || strcasecmp(path + len - 4, ".exr") != 0 || !has_exr_magic(path))
        return DR_ERR_UNSUPPORTED;
    dr_image *img = NULL;
    dr_error why;
    dr_status st = dr_image_read_exr_bounded(path, max_bytes, &img, &why);
    if (st == DR_ERR_UNSUPPORTED) {
        /* Tiled, multi-part, subsampled...: OpenImageIO decides, once the
         * header's declared sizes are known to fit (exr_header_sizes.h). */
        st = dr_exr_check_header_sizes(path, err);
        return st == DR_OK ? DR_ERR_UNSUPPORTED : st;
    }
    if (st != DR_OK) {
        if (err)
            *err = why;
        return st;
    }
    const float *c[3] = {dr_image_channel(img, "R"), dr_image_channel(img, "G"),
                         dr_image_channel(img, "B")};
    if (!c[0] || !c[1] || !c[2]) {
        const float *y = dr_image_channel(img, "Y");
        c[0] = c[1] = c[2] = y;
    }
    st = DR_ERR_UNSUPPORTED; /* no R, G, B or Y: OpenImageIO takes the first three */
    size_t pixels = (size_t)dr_image_width(img) * (size_t)dr_image_height(img);
    size_t planes = dr_image_channel_count(img) + 3; /* as read, and the RGB copy */
    if (c[0] && planes > max_bytes / sizeof(float) / pixels) {
        st = dr_error_set(err, DR_ERR_NOMEM,
                          "%s: %dx%d pixels x %zu channels and their RGB copy need %.0f "
                          "bytes as float, more than the bound of %zu bytes",
                          path, dr_image_width(img), dr_image_height(img),
                          planes - 3, (double)pixels * (double)planes * sizeof(float),
                          max_bytes);
    } else if (c[0]) {
        float *rgb = malloc(pixels * 3 * sizeof *rgb);
        if (rgb) {
            for (size_t p = 0; p < pixels; p++)
                for (int k = 0; k < 3; k++)
                    rgb[3 * p + (size_t)k] = c[k][p];
            out->width = dr_image_width(img);
            out->height = dr_image_height(img);
            out->rgb = rgb;
            st = DR_OK;
        } else {
            st = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for %zu RGB pixels", path,
                              pixels);
        }
    }
    dr_image_destroy(img);
    return st;
}

dr_status dr_image_read_linear(const char *path, dr_float_image *out, dr_error *err)
{
    return dr_image_read_linear_bounded(path, 0, out, err);
}

dr_status dr_image_read_linear_bounded(const char *path, size_t max_bytes,
                                       dr_float_image *out, dr_error *err)
{
    if (max_bytes == 0)
        max_bytes = DR_IMAGE_DEFAULT_MAX_BYTES;
    if (out) {
        out->width = out->height = 0;
        out->rgb = NULL;
    }
    if (path && out) {
        dr_status st = read_plain_exr(path, max_bytes, out, err);
        if (st != DR_ERR_UNSUPPORTED)
            return st;
    }
    dr_oiio_read_fn fn;
    void *sym = find_symbol(DR_OIIO_READ_SYMBOL, err);
    if (!sym)
        return DR_ERR_BACKEND;
    *(void **)&fn = sym;
    return fn(path, max_bytes, out, err);
}

void dr_float_image_free(dr_float_image *image)
{
    if (!image)
        return;
    free(image->rgb);
    image->rgb = NULL;
    image->width = 0;
    image->height = 0;
}
