/* exr_read.c — dr_image_read_exr(): single-part scanline EXR into float planes,
 * plus the string/numeric header attributes, through the OpenEXR Core C API. */
#include "dropref/dr_image.h"
#include "exr_common.h"
#include "image_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char *copy_string(const char *s, size_t n)
{
    char *c = malloc(n + 1);
    if (c) {
        memcpy(c, s, n);
        c[n] = '\0';
    }
    return c;
}

/* Checks the file is something we can read and sets width/height. */
static dr_status check_layout(exr_const_context_t ctxt, const char *path,
                              const dr_exr_stream *stream, dr_image *img,
                              dr_error *err)
{
    int parts = 0;
    exr_storage_t storage = EXR_STORAGE_LAST_TYPE;
    exr_attr_box2i_t window;
    exr_result_t rv = exr_get_count(ctxt, &parts);
    if (rv == EXR_ERR_SUCCESS && parts != 1)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: multi-part EXR (%d parts) is not supported",
                            path, parts);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_storage(ctxt, 0, &storage);
    if (rv == EXR_ERR_SUCCESS && storage != EXR_STORAGE_SCANLINE)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: only scanline EXR is read here (this one is "
                            "%s)", path,
                            storage == EXR_STORAGE_TILED ? "tiled" : "deep");
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_data_window(ctxt, 0, &window);
    if (rv != EXR_ERR_SUCCESS)
        return dr_exr_fail(err, DR_ERR_PARSE, stream, rv, path,
                           "reading the EXR header");
    int64_t w = (int64_t)window.max.x - window.min.x + 1;
    int64_t h = (int64_t)window.max.y - window.min.y + 1;
    if (w <= 0 || h <= 0 || w > INT32_MAX / (int64_t)sizeof(float) ||
        h > INT32_MAX || (uint64_t)w * (uint64_t)h > SIZE_MAX / sizeof(float))
        return dr_error_set(err, DR_ERR_PARSE,
                            "%s: unusable data window [%d,%d]-[%d,%d]", path,
                            window.min.x, window.min.y, window.max.x,
                            window.max.y);
    img->width = (int)w;
    img->height = (int)h;
    return DR_OK;
}

static dr_status collect_channels(exr_const_context_t ctxt, const char *path,
                                  const dr_exr_stream *stream, size_t max_bytes,
                                  dr_image *img, dr_error *err)
{
    const exr_attr_chlist_t *list = NULL;
    exr_result_t rv = exr_get_channels(ctxt, 0, &list);
    if (rv != EXR_ERR_SUCCESS || !list)
        return dr_exr_fail(err, DR_ERR_PARSE, stream, rv, path,
                           "reading the EXR channel list");
    if (list->num_channels <= 0)
        return dr_error_set(err, DR_ERR_PARSE, "%s: the EXR has no channels",
                            path);
    /* The declared size, before anything is allocated for it. */
    size_t plane = (size_t)img->width * (size_t)img->height * sizeof(float);
    if ((size_t)list->num_channels > max_bytes / plane)
        return dr_error_set(err, DR_ERR_NOMEM,
                            "%s: %dx%d pixels x %d channels need %.0f bytes of float "
                            "planes, more than the bound of %zu bytes",
                            path, img->width, img->height, list->num_channels,
                            (double)plane * (double)list->num_channels, max_bytes);
    img->channels = calloc((size_t)list->num_channels, sizeof *img->channels);
    if (!img->channels)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    img->channel_capacity = (size_t)list->num_channels;
    size_t pixels = (size_t)img->width * (size_t)img->height;
    for (int i = 0; i < list->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &list->entries[i];
        image_channel *ch = &img->channels[img->channel_count++];
        ch->name = copy_string(e->name.str, (size_t)e->name.length);
        ch->type = (dr_exr_pixel_type)e->pixel_type;
        if (e->x_sampling != 1 || e->y_sampling != 1)
            return dr_error_set(err, DR_ERR_UNSUPPORTED,
                                "%s: channel \"%s\" is subsampled (%dx%d)", path,
                                ch->name ? ch->name : "?", e->x_sampling,
                                e->y_sampling);
        ch->data = malloc(pixels * sizeof(float));
        ch->own = 1;
        img->bytes += ch->data ? pixels * sizeof(float) : 0;
        if (!ch->name || !ch->data)
            return dr_error_set(err, DR_ERR_NOMEM,
                                "%s: out of memory for %zu pixels", path,
                                pixels);
    }
    return DR_OK;
}

static image_channel *find_channel(dr_image *img, const char *name)
{
    for (size_t i = 0; i < img->channel_count; i++)
        if (strcmp(img->channels[i].name, name) == 0)
            return &img->channels[i];
    return NULL;
}

/* Decodes every chunk straight into the float planes (the decoder converts
 * half and uint to float). */
static dr_status read_pixels(exr_const_context_t ctxt, const char *path,
                             const dr_exr_stream *stream, dr_image *img,
                             dr_error *err)
{
    exr_attr_box2i_t window;
    int32_t lines = 0;
    exr_result_t rv = exr_get_data_window(ctxt, 0, &window);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(ctxt, 0, &lines);
    if (rv == EXR_ERR_SUCCESS && lines <= 0)
        rv = EXR_ERR_CORRUPT_CHUNK;
    exr_decode_pipeline_t decoder;
    memset(&decoder, 0, sizeof decoder);
    int initialized = 0;
    for (int64_t y = window.min.y; rv == EXR_ERR_SUCCESS && y <= window.max.y;
         y += lines) {
        exr_chunk_info_t chunk;
        rv = exr_read_scanline_chunk_info(ctxt, 0, (int)y, &chunk);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = initialized ? exr_decoding_update(ctxt, 0, &chunk, &decoder)
                         : exr_decoding_initialize(ctxt, 0, &chunk, &decoder);
        if (rv != EXR_ERR_SUCCESS)
            break;
        initialized = 1;
        size_t row = (size_t)((int64_t)chunk.start_y - window.min.y);
        for (int16_t c = 0; c < decoder.channel_count; c++) {
            exr_coding_channel_info_t *info = &decoder.channels[c];
            image_channel *dst = find_channel(img, info->channel_name);
            if (!dst) {
                rv = EXR_ERR_CORRUPT_CHUNK;
                break;
            }
            info->decode_to_ptr =
                (uint8_t *)(dst->data + row * (size_t)img->width);
            info->user_pixel_stride = (int32_t)sizeof(float);
            info->user_line_stride = (int32_t)sizeof(float) * img->width;
            info->user_bytes_per_element = (int16_t)sizeof(float);
            info->user_data_type = EXR_PIXEL_FLOAT;
        }
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_decoding_choose_default_routines(ctxt, 0, &decoder);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_decoding_run(ctxt, 0, &decoder);
    }
    if (initialized)
        exr_decoding_destroy(ctxt, &decoder);
    if (rv != EXR_ERR_SUCCESS)
        return dr_exr_fail(err, DR_ERR_PARSE, stream, rv, path,
                           "decoding EXR pixels");
    return DR_OK;
}

/* Keeps string and numeric attributes (the metadata dropref writes); the
 * structural ones (channels, windows...) are exposed through accessors. */
static dr_status collect_attributes(exr_const_context_t ctxt, const char *path,
                                    const dr_exr_stream *stream,
                                    dr_image *img, dr_error *err)
{
    int32_t count = 0;
    exr_result_t rv = exr_get_attribute_count(ctxt, 0, &count);
    if (rv != EXR_ERR_SUCCESS || count < 0)
        return dr_exr_fail(err, DR_ERR_PARSE, stream, rv, path,
                           "reading EXR attributes");
    img->attributes = calloc((size_t)count + 1, sizeof *img->attributes);
    if (!img->attributes)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    img->attribute_capacity = (size_t)count + 1;
    for (int32_t i = 0; i < count; i++) {
        const exr_attribute_t *a = NULL;
        rv = exr_get_attribute_by_index(ctxt, 0, EXR_ATTR_LIST_FILE_ORDER, i,
                                        &a);
        if (rv != EXR_ERR_SUCCESS || !a)
            return dr_exr_fail(err, DR_ERR_PARSE, stream, rv, path,
                               "reading EXR attributes");
        image_attribute out = {NULL, NULL, 0.0};
        switch (a->type) {
        case EXR_ATTR_STRING:
            out.string = copy_string(a->string->str ? a->string->str : "",
                                     a->string->str
                                         ? (size_t)a->string->length
                                         : 0);
            if (!out.string)
                return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory",
                                    path);
            break;
        case EXR_ATTR_DOUBLE: out.number = a->d; break;
        case EXR_ATTR_FLOAT: out.number = (double)a->f; break;
        case EXR_ATTR_INT: out.number = (double)a->i; break;
        default: continue;
        }
        out.name = copy_string(a->name, strlen(a->name));
        img->attributes[img->attribute_count++] = out;
        if (!out.name)
            return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    return DR_OK;
}

dr_status dr_image_read_exr(const char *path, dr_image **out, dr_error *err)
{
    return dr_image_read_exr_bounded(path, 0, out, err);
}

dr_status dr_image_read_exr_bounded(const char *path, size_t max_bytes, dr_image **out,
                              dr_error *err)
{
    if (max_bytes == 0)
        max_bytes = DR_IMAGE_DEFAULT_MAX_BYTES;
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_image_read_exr: out is NULL");
    *out = NULL;
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_image_read_exr: empty path");
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        return dr_error_set(err, DR_ERR_IO, "%s: cannot open: %s", path,
                            strerror(e));
    }
    dr_exr_stream stream = {fd, ""};
    exr_context_initializer_t init = dr_exr_stream_initializer(&stream, 0);
    exr_context_t ctxt = NULL;
    dr_status status = DR_OK;
    exr_result_t rv = exr_start_read(&ctxt, path, &init);
    if (rv != EXR_ERR_SUCCESS)
        status = dr_exr_fail(err, DR_ERR_PARSE, &stream, rv, path,
                             "not a readable OpenEXR file");
    dr_image *img = NULL;
    if (status == DR_OK) {
        img = calloc(1, sizeof *img);
        if (!img)
            status = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    if (status == DR_OK)
        status = check_layout(ctxt, path, &stream, img, err);
    if (status == DR_OK)
        status = collect_channels(ctxt, path, &stream, max_bytes, img, err);
    if (status == DR_OK)
        status = read_pixels(ctxt, path, &stream, img, err);
    if (status == DR_OK)
        status = collect_attributes(ctxt, path, &stream, img, err);
    if (ctxt)
        exr_finish(&ctxt);
    close(fd);
    if (status != DR_OK) {
        dr_image_destroy(img);
        return status;
    }
    *out = img;
    return DR_OK;
}
