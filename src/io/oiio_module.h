/* oiio_module.h — the interface between oiio_loader.c and the OpenImageIO
 * module (oiio_bridge.cpp, built as dropref_oiio.so).
 *
 * OpenImageIO drags in some 250 shared libraries whose loading costs about a
 * third of a second at every process start. `dropref optics` is called from
 * scripts thousands of times and never touches an image, so the bridge is a
 * separate module, opened with dlopen the first time an image of a format
 * other than plain EXR is read (PNG previews are written by libpng,
 * png_write.c). The module's entry point has the signature of the public
 * function it implements. */
#ifndef DROPREF_IO_OIIO_MODULE_H
#define DROPREF_IO_OIIO_MODULE_H

#include "dropref/dr_image.h"

#define DR_OIIO_EXPORT __attribute__((visibility("default")))

#define DR_OIIO_READ_SYMBOL "dr_oiio_image_read_linear"

typedef dr_status (*dr_oiio_read_fn)(const char *path, size_t max_bytes, dr_float_image *out,
                                     dr_error *err);

#endif
