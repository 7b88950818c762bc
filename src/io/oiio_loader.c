/* oiio_loader.c — the public image functions of dr_image.h that need
 * OpenImageIO, forwarded to the module (oiio_module.h explains why).
 *
 * Each call asks the dynamic loader for the module; after the first time
 * dlopen only finds the already loaded module and counts a reference, so
 * nothing is cached here and there is no process-wide state of our own. The
 * module is never closed: unloading OpenImageIO is not worth its cost. */
#include <dlfcn.h>
#include <stdlib.h>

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

dr_status dr_png_write_preview(const char *path, int width, int height, const float *rgb,
                               double exposure, dr_error *err)
{
    dr_oiio_png_fn fn;
    void *sym = find_symbol(DR_OIIO_PNG_SYMBOL, err);
    if (!sym)
        return DR_ERR_BACKEND;
    *(void **)&fn = sym; /* POSIX: a data pointer holds a function address */
    return fn(path, width, height, rgb, exposure, err);
}

dr_status dr_image_read_linear(const char *path, dr_float_image *out, dr_error *err)
{
    if (out) {
        out->width = out->height = 0;
        out->rgb = NULL;
    }
    dr_oiio_read_fn fn;
    void *sym = find_symbol(DR_OIIO_READ_SYMBOL, err);
    if (!sym)
        return DR_ERR_BACKEND;
    *(void **)&fn = sym;
    return fn(path, out, err);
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
