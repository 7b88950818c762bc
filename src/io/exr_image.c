/* exr_image.c — destroy and read-only accessors of a dr_exr_image. */
#include "exr_image.h"

#include <stdlib.h>
#include <string.h>

void dr_exr_image_destroy(dr_exr_image *image)
{
    if (!image)
        return;
    for (size_t i = 0; i < image->channel_count; i++) {
        free(image->channels[i].name);
        free(image->channels[i].data);
    }
    for (size_t i = 0; i < image->attribute_count; i++) {
        free(image->attributes[i].name);
        free(image->attributes[i].string);
    }
    free(image->channels);
    free(image->attributes);
    free(image);
}

int dr_exr_image_width(const dr_exr_image *image)
{
    return image ? image->width : 0;
}

int dr_exr_image_height(const dr_exr_image *image)
{
    return image ? image->height : 0;
}

size_t dr_exr_image_channel_count(const dr_exr_image *image)
{
    return image ? image->channel_count : 0;
}

const char *dr_exr_image_channel_name(const dr_exr_image *image, size_t index)
{
    return image && index < image->channel_count ? image->channels[index].name
                                                 : NULL;
}

dr_exr_pixel_type dr_exr_image_channel_type(const dr_exr_image *image,
                                            size_t index)
{
    return image && index < image->channel_count ? image->channels[index].type
                                                 : DR_EXR_PIXEL_FLOAT;
}

const float *dr_exr_image_channel(const dr_exr_image *image, const char *name)
{
    if (!image || !name)
        return NULL;
    for (size_t i = 0; i < image->channel_count; i++)
        if (strcmp(image->channels[i].name, name) == 0)
            return image->channels[i].data;
    return NULL;
}

int dr_exr_image_is_half(const dr_exr_image *image)
{
    if (!image || image->channel_count == 0)
        return 0;
    for (size_t i = 0; i < image->channel_count; i++)
        if (image->channels[i].type != DR_EXR_PIXEL_HALF)
            return 0;
    return 1;
}

static const exr_read_attribute *find_attribute(const dr_exr_image *image,
                                                const char *name)
{
    if (!image || !name)
        return NULL;
    for (size_t i = 0; i < image->attribute_count; i++)
        if (strcmp(image->attributes[i].name, name) == 0)
            return &image->attributes[i];
    return NULL;
}

const char *dr_exr_image_attribute(const dr_exr_image *image, const char *name)
{
    const exr_read_attribute *a = find_attribute(image, name);
    return a ? a->string : NULL;
}

int dr_exr_image_attribute_number(const dr_exr_image *image, const char *name,
                                  double *value)
{
    const exr_read_attribute *a = find_attribute(image, name);
    if (!a || a->string)
        return 0;
    if (value)
        *value = a->number;
    return 1;
}

size_t dr_exr_image_attribute_count(const dr_exr_image *image)
{
    return image ? image->attribute_count : 0;
}

const char *dr_exr_image_attribute_name(const dr_exr_image *image,
                                        size_t index)
{
    return image && index < image->attribute_count
               ? image->attributes[index].name
               : NULL;
}
