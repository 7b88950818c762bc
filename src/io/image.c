/* image.c — dr_image: named float planes and attributes, the one image type
 * of renders, EXR files read back and comparisons (dr_image.h). */
#include "image_internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

dr_status dr_image_create(int width, int height, dr_image **out, dr_error *err)
{
    *out = NULL;
    if (width < 1 || height < 1)
        return dr_error_set(err, DR_ERR_INVALID, "image: size must be at least 1x1 (got %dx%d)",
                            width, height);
    dr_image *img = calloc(1, sizeof *img);
    if (!img)
        return dr_error_set(err, DR_ERR_NOMEM, "image: out of memory");
    img->width = width;
    img->height = height;
    *out = img;
    return DR_OK;
}

void dr_image_destroy(dr_image *image)
{
    if (!image)
        return;
    for (size_t i = 0; i < image->channel_count; i++) {
        free(image->channels[i].name);
        if (image->channels[i].own)
            free(image->channels[i].data);
    }
    for (size_t i = 0; i < image->attribute_count; i++) {
        free(image->attributes[i].name);
        free(image->attributes[i].string);
    }
    image_block_free(&image->block);
    free(image->channels);
    free(image->attributes);
    free(image);
}

static size_t pixels_of(const dr_image *image)
{
    return (size_t)image->width * (size_t)image->height;
}

int image_reserve(dr_image *image, size_t planes)
{
    size_t pixels = pixels_of(image);
    if (image->block.bytes || pixels > (SIZE_MAX / 64 - 64) / sizeof(float))
        return 0;
    image->plane_stride = (pixels * sizeof(float) + 63) / 64 * 64;
    if (planes > SIZE_MAX / image->plane_stride)
        return 0;
    image->block_bytes = image->plane_stride * planes;
    image->block_used = 0;
    return image_block_alloc(&image->block, image->block_bytes) != NULL;
}

/* A slot for one more channel; NULL when out of memory. */
static image_channel *new_channel(dr_image *image)
{
    if (image->channel_count == image->channel_capacity) {
        size_t cap = image->channel_capacity ? 2 * image->channel_capacity : 16;
        image_channel *grown = realloc(image->channels, cap * sizeof *grown);
        if (!grown)
            return NULL;
        image->channels = grown;
        image->channel_capacity = cap;
    }
    return &image->channels[image->channel_count];
}

int image_take_channel(dr_image *image, const char *name, float *data, dr_exr_pixel_type type)
{
    image_channel *ch = new_channel(image);
    char *copy = ch ? strdup(name) : NULL;
    if (!copy) {
        free(data);
        return 0;
    }
    ch->name = copy;
    ch->type = type;
    ch->data = data;
    ch->own = 1;
    image->channel_count++;
    image->bytes += pixels_of(image) * sizeof(float);
    return 1;
}

dr_status dr_image_add_channel(dr_image *image, const char *name, float **data, dr_error *err)
{
    if (data)
        *data = NULL;
    if (!name || !*name || dr_image_channel(image, name))
        return dr_error_set(err, DR_ERR_INVALID, "image: channel name '%s' is empty or taken",
                            name ? name : "");
    size_t pixels = pixels_of(image);
    image_channel *ch = new_channel(image);
    int in_block = ch && image->block.bytes && image->block_used + image->plane_stride <= image->block_bytes;
    float *plane = !ch ? NULL
                   : in_block ? (float *)(void *)((char *)image->block.bytes + image->block_used)
                              : calloc(pixels, sizeof *plane);
    char *copy = plane ? strdup(name) : NULL;
    if (!copy) {
        if (!in_block)
            free(plane);
        return dr_error_set(err, DR_ERR_NOMEM, "image: no memory for channel %s (%dx%d)", name,
                            image->width, image->height);
    }
    if (in_block)
        image->block_used += image->plane_stride;
    ch->name = copy;
    ch->type = DR_EXR_PIXEL_FLOAT;
    ch->data = plane;
    ch->own = !in_block;
    image->channel_count++;
    image->bytes += pixels * sizeof *plane;
    if (data)
        *data = plane;
    return DR_OK;
}

int dr_image_width(const dr_image *image) { return image ? image->width : 0; }
int dr_image_height(const dr_image *image) { return image ? image->height : 0; }
size_t dr_image_channel_count(const dr_image *image) { return image ? image->channel_count : 0; }
size_t dr_image_bytes(const dr_image *image) { return image ? image->bytes : 0; }

const char *dr_image_channel_name(const dr_image *image, size_t index)
{
    return image && index < image->channel_count ? image->channels[index].name : NULL;
}

dr_exr_pixel_type dr_image_channel_type(const dr_image *image, size_t index)
{
    return image && index < image->channel_count ? image->channels[index].type
                                                 : DR_EXR_PIXEL_FLOAT;
}

const float *dr_image_channel(const dr_image *image, const char *name)
{
    if (!image || !name)
        return NULL;
    for (size_t i = 0; i < image->channel_count; i++)
        if (strcmp(image->channels[i].name, name) == 0)
            return image->channels[i].data;
    return NULL;
}

float *image_channel_data(dr_image *image, size_t index)
{
    return image && index < image->channel_count ? image->channels[index].data : NULL;
}

int dr_image_is_half(const dr_image *image)
{
    if (!image || image->channel_count == 0)
        return 0;
    for (size_t i = 0; i < image->channel_count; i++)
        if (image->channels[i].type != DR_EXR_PIXEL_HALF)
            return 0;
    return 1;
}

static image_attribute *find_attribute(const dr_image *image, const char *name)
{
    if (!image || !name)
        return NULL;
    for (size_t i = 0; i < image->attribute_count; i++)
        if (strcmp(image->attributes[i].name, name) == 0)
            return &image->attributes[i];
    return NULL;
}

const char *dr_image_attribute(const dr_image *image, const char *name)
{
    const image_attribute *a = find_attribute(image, name);
    return a ? a->string : NULL;
}

int dr_image_attribute_number(const dr_image *image, const char *name, double *value)
{
    const image_attribute *a = find_attribute(image, name);
    if (!a || a->string)
        return 0;
    if (value)
        *value = a->number;
    return 1;
}

size_t dr_image_attribute_count(const dr_image *image)
{
    return image ? image->attribute_count : 0;
}

const char *dr_image_attribute_name(const dr_image *image, size_t index)
{
    return image && index < image->attribute_count ? image->attributes[index].name : NULL;
}

/* The attribute `name`, existing (its value freed) or new at the end. */
static image_attribute *attribute_slot(dr_image *image, const char *name)
{
    image_attribute *a = find_attribute(image, name);
    if (a) {
        free(a->string);
        a->string = NULL;
        return a;
    }
    if (image->attribute_count == image->attribute_capacity) {
        size_t cap = image->attribute_capacity ? 2 * image->attribute_capacity : 16;
        image_attribute *grown = realloc(image->attributes, cap * sizeof *grown);
        if (!grown)
            return NULL;
        image->attributes = grown;
        image->attribute_capacity = cap;
    }
    char *copy = strdup(name);
    if (!copy)
        return NULL;
    a = &image->attributes[image->attribute_count++];
    a->name = copy;
    a->string = NULL;
    a->number = 0.0;
    return a;
}

dr_status dr_image_set_attribute(dr_image *image, const char *name, const char *value,
                                 dr_error *err)
{
    char *copy = value ? strdup(value) : NULL;
    image_attribute *a = copy ? attribute_slot(image, name) : NULL;
    if (!a) {
        free(copy);
        return dr_error_set(err, DR_ERR_NOMEM, "image: no memory for attribute %s", name);
    }
    a->string = copy;
    return DR_OK;
}

int image_set_number(dr_image *image, const char *name, double value)
{
    image_attribute *a = attribute_slot(image, name);
    if (a)
        a->number = value;
    return a != NULL;
}
