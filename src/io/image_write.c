/* image_write.c — a dr_image into an OpenEXR file (every channel and
 * string attribute) or a tone-mapped PNG preview of its beauty. */
#include <stdlib.h>
#include <string.h>

#include "image_internal.h"

/* The attributes every EXR header has, written by dr_exr_write itself: an
 * image read from a file carries them, and writing it again keeps the
 * file's own. */
static int is_required_attribute(const char *name)
{
    static const char *const required[] = {"channels", "compression", "dataWindow",
                                           "displayWindow", "lineOrder", "pixelAspectRatio",
                                           "screenWindowCenter", "screenWindowWidth"};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        if (strcmp(name, required[i]) == 0)
            return 1;
    return 0;
}

dr_status dr_image_write_exr(const dr_image *img, const char *path, int half, dr_error *err)
{
    size_t strings = 0;
    for (size_t i = 0; i < img->attribute_count; i++)
        strings += img->attributes[i].string != NULL;
    size_t numbers = img->attribute_count - strings;
    dr_exr_channel *channels = malloc((img->channel_count + 1) * sizeof *channels);
    dr_exr_string_attr *s = malloc((strings + 1) * sizeof *s);
    dr_exr_double_attr *d = malloc((numbers + 1) * sizeof *d);
    if (!channels || !s || !d) {
        free(channels);
        free(s);
        free(d);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    for (size_t i = 0; i < img->channel_count; i++) {
        channels[i].name = img->channels[i].name;
        channels[i].data = img->channels[i].data;
    }
    size_t ns = 0, nd = 0;
    for (size_t i = 0; i < img->attribute_count; i++) {
        const image_attribute *a = &img->attributes[i];
        if (is_required_attribute(a->name))
            continue;
        if (a->string) {
            s[ns].name = a->name;
            s[ns++].value = a->string;
        } else {
            d[nd].name = a->name;
            d[nd++].value = a->number;
        }
    }
    dr_exr_desc desc = {0};
    desc.width = img->width;
    desc.height = img->height;
    desc.half = half;
    desc.channels = channels;
    desc.channel_count = img->channel_count;
    desc.strings = s;
    desc.string_count = ns;
    desc.doubles = d;
    desc.double_count = nd;
    dr_status st = dr_exr_write(path, &desc, err);
    free(channels);
    free(s);
    free(d);
    return st;
}

dr_status dr_image_write_preview(const dr_image *img, const char *path, double exposure,
                                 dr_error *err)
{
    const float *c[3] = {dr_image_channel(img, "R"), dr_image_channel(img, "G"),
                         dr_image_channel(img, "B")};
    if (!c[0] || !c[1] || !c[2])
        return dr_error_set(err, DR_ERR_INVALID, "%s: the image has no beauty R, G, B to preview",
                            path);
    size_t pixels = (size_t)img->width * (size_t)img->height;
    float *rgb = malloc(pixels * 3 * sizeof *rgb);
    if (!rgb)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the preview", path);
    for (size_t p = 0; p < pixels; p++)
        for (int k = 0; k < 3; k++)
            rgb[3 * p + k] = c[k][p];
    dr_status st = dr_png_write_preview(path, img->width, img->height, rgb, exposure, err);
    free(rgb);
    return st;
}
