/* exr_image.h — the layout of dr_exr_image, shared by the reader that fills
 * it (exr_read.c) and the accessors (exr_image.c). Private to src/io. */
#ifndef DROPREF_SRC_IO_EXR_IMAGE_H
#define DROPREF_SRC_IO_EXR_IMAGE_H

#include "dropref/dr_image.h"

typedef struct exr_read_channel {
    char *name;
    dr_exr_pixel_type type;
    float *data;
} exr_read_channel;

typedef struct exr_read_attribute {
    char *name;
    char *string; /* NULL for numbers */
    double number;
} exr_read_attribute;

struct dr_exr_image {
    int width, height;
    size_t channel_count;
    exr_read_channel *channels;
    size_t attribute_count;
    exr_read_attribute *attributes;
};

#endif
