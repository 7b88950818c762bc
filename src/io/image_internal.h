/* image_internal.h — the layout of dr_image (image.c), shared with the EXR
 * reader that fills it and the render set-up that builds a render's image
 * in one block (src/render/result.c). Not installed. */
#ifndef DROPREF_SRC_IO_IMAGE_INTERNAL_H
#define DROPREF_SRC_IO_IMAGE_INTERNAL_H

#include "dropref/dr_image.h"
#include "image_memory.h"

typedef struct image_channel {
    char *name;
    dr_exr_pixel_type type; /* how a file stored it; FLOAT for a render's */
    float *data;            /* width·height floats */
    int own;                /* data malloc'ed apart (else a slice of the block) */
} image_channel;

typedef struct image_attribute {
    char *name;
    char *string; /* NULL for a number */
    double number;
} image_attribute;

struct dr_image {
    int width, height;
    size_t channel_count, channel_capacity;
    image_channel *channels;
    size_t attribute_count, attribute_capacity;
    image_attribute *attributes;
    /* Planes handed out from one zeroed block (image_reserve): a render
     * writes every plane of its image once (image_memory.c says why). */
    image_block block;
    size_t block_used, block_bytes, plane_stride;
    size_t bytes; /* of the float channels held */
};

/* Reserves one zeroed block for the next `planes` channels
 * dr_image_add_channel adds (later ones get planes of their own). 0 when
 * out of memory. */
int image_reserve(dr_image *image, size_t planes);

/* Adds a channel whose data (width·height floats, malloc'ed) the image
 * takes over; 0 when out of memory (data is then freed). */
int image_take_channel(dr_image *image, const char *name, float *data, dr_exr_pixel_type type);

/* Sets a numeric attribute; 0 when out of memory. */
int image_set_number(dr_image *image, const char *name, double value);

/* Channel `index`'s floats, writable; NULL out of range. */
float *image_channel_data(dr_image *image, size_t index);

#endif
