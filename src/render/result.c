/* result.c — dr_render_result: channels, metadata, EXR and PNG output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_image.h"
#include "dropref/dr_optics.h"
#include "image_budget.h"
#include "image_memory.h"
#include "render_result.h"

enum { RESULT_MAX_CHANNELS = 48, RESULT_MAX_ATTRS = 16 };

struct dr_render_result {
    int width, height;
    size_t channel_count;
    char *names[RESULT_MAX_CHANNELS];
    float *data[RESULT_MAX_CHANNELS]; /* slices of `block`, or planes of their own */
    unsigned char own_plane[RESULT_MAX_CHANNELS]; /* data[i] allocated apart (a backend's layer) */
    image_block block;
    size_t block_used, block_bytes, plane_stride; /* planes 64-byte aligned */
    size_t attr_count;
    char *attr_names[RESULT_MAX_ATTRS];
    char *attr_values[RESULT_MAX_ATTRS];
    size_t image_bytes; /* the float channels held */
};

const char *const render_term_layers[DR_TERM_COUNT] = {
#define TERM_NAME(NAME, layer) #layer,
    DR_TERM_TABLE(TERM_NAME)
#undef TERM_NAME
};

const char *dr_term_name(int term)
{
    return term >= 0 && term < DR_TERM_COUNT ? render_term_layers[term] : NULL;
}

/* Adds a zeroed channel: the next slice of the result's block while it has
 * room (the common channels, add_planes), otherwise a plane of its own (a
 * backend's layers, render_result_add_layer). Returns its data or NULL when
 * the channel table is full or out of memory. */
static float *add_channel(dr_render_result *r, const char *name)
{
    if (r->channel_count == RESULT_MAX_CHANNELS)
        return NULL; /* defensive: the renderer adds a fixed set */
    size_t pixels = (size_t)r->width * (size_t)r->height;
    int in_block = r->block.bytes && r->block_used + r->plane_stride <= r->block_bytes;
    float *data = in_block ? (float *)(void *)((char *)r->block.bytes + r->block_used)
                           : calloc(pixels, sizeof *data);
    char *copy = data ? strdup(name) : NULL;
    if (!copy) {
        if (!in_block)
            free(data);
        return NULL;
    }
    if (in_block)
        r->block_used += r->plane_stride;
    r->own_plane[r->channel_count] = (unsigned char)!in_block;
    r->names[r->channel_count] = copy;
    r->data[r->channel_count] = data;
    r->channel_count++;
    r->image_bytes += pixels * sizeof *data;
    return data;
}

static int add_attr(dr_render_result *r, const char *name, const char *value)
{
    if (r->attr_count == RESULT_MAX_ATTRS)
        return 0;
    char *n = strdup(name), *v = strdup(value);
    if (!n || !v) {
        free(n);
        free(v);
        return 0;
    }
    r->attr_names[r->attr_count] = n;
    r->attr_values[r->attr_count] = v;
    r->attr_count++;
    return 1;
}

/* beauty RGBA, variance RGB, the radiance layers' RGB, depth, normal XYZ,
 * id, count */
static size_t plane_count(uint32_t spp, size_t layers)
{
    return 4 + (spp > 1 ? 3 : 0) + 3 * layers + 1 + 3 + 1 + 1;
}

size_t render_result_plane_count(const render_plan *plan)
{
    return plane_count(plan->sampler.spp, plan->backend->info.layer_count);
}

static dr_status add_planes(dr_render_result *r, uint32_t spp, const dr_backend_info *b,
                            result_planes *pl)
{
    static const char *const rgba[4] = {"R", "G", "B", "A"};
    static const char *const xyz[3] = {"X", "Y", "Z"};
    char name[64];
    memset(pl, 0, sizeof *pl);
    /* every plane in one zeroed block (image_memory.c says why) */
    size_t pixels = (size_t)r->width * (size_t)r->height;
    size_t count = plane_count(spp, b->layer_count);
    if (b->layer_count > RENDER_MAX_LAYERS)
        return DR_ERR_NOMEM; /* defensive: the registry's backends stay within */
    if (pixels > (SIZE_MAX / RESULT_MAX_CHANNELS - 64) / sizeof(float))
        return DR_ERR_NOMEM;
    r->plane_stride = (pixels * sizeof(float) + 63) / 64 * 64;
    r->block_bytes = r->plane_stride * count;
    if (!image_block_alloc(&r->block, r->block_bytes))
        return DR_ERR_NOMEM;
    for (int k = 0; k < 4; k++)
        if (!(pl->beauty[k] = add_channel(r, rgba[k])))
            return DR_ERR_NOMEM;
    if (spp > 1)
        for (int k = 0; k < 3; k++) {
            snprintf(name, sizeof name, "variance.%s", rgba[k]);
            if (!(pl->variance[k] = add_channel(r, name)))
                return DR_ERR_NOMEM;
        }
    for (size_t t = 0; t < b->layer_count; t++)
        for (int k = 0; k < 3; k++) {
            snprintf(name, sizeof name, "%s.%s", b->layers[t], rgba[k]);
            if (!(pl->layer[t][k] = add_channel(r, name)))
                return DR_ERR_NOMEM;
        }
    if (!(pl->depth = add_channel(r, "depth.Z")))
        return DR_ERR_NOMEM;
    for (int k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "normal.%s", xyz[k]);
        if (!(pl->normal[k] = add_channel(r, name)))
            return DR_ERR_NOMEM;
    }
    if (!(pl->id = add_channel(r, "id.id")) ||
        !(pl->layer_count = add_channel(r, "layers.count")))
        return DR_ERR_NOMEM;
    return DR_OK;
}

/* The metadata every backend writes (dr_render_write_exr), in this order. */
static int add_common_attrs(dr_render_result *r, const render_plan *plan)
{
    const dr_scene_data *s = plan->scene;
    char buf[512];
    dr_effects_describe(s->effects, buf, sizeof buf);
    int ok = add_attr(r, "dropref:effects", buf);
    ok = ok && add_attr(r, "dropref:scene_hash", s->hash_hex);
    snprintf(buf, sizeof buf, "%u", plan->sampler.spp);
    ok = ok && add_attr(r, "dropref:spp", buf);
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)plan->sampler.seed);
    ok = ok && add_attr(r, "dropref:seed", buf);
    ok = ok && add_attr(r, "dropref:version", DROPREF_VERSION);
    ok = ok && add_attr(r, "dropref:backend", plan->backend->info.name);
    ok = ok && add_attr(r, "dropref:silhouette",
                        plan->silhouette.mode == DR_SILHOUETTE_EXACT ? "exact" : "hemisphere");
    ok = ok && add_attr(r, "dropref:hemisphere_pole",
                        plan->silhouette.pole == DR_POLE_EYE ? "eye" : "axis");
    snprintf(buf, sizeof buf, "%d", plan->layers);
    ok = ok && add_attr(r, "dropref:layers", buf);
    if (plan->entry_iterations == DR_ENTRY_EXACT)
        snprintf(buf, sizeof buf, "exact");
    else
        snprintf(buf, sizeof buf, "newton %d", plan->entry_iterations);
    ok = ok && add_attr(r, "dropref:entry_solve", buf);
    ok = ok && add_attr(r, "dropref:scene", s->name);
    if (s->has_frame) { /* a frame of a time series (docs/scene.md "Frames") */
        snprintf(buf, sizeof buf, "%lld", (long long)s->frame);
        ok = ok && add_attr(r, "dropref:frame", buf);
    }
    return ok;
}

dr_status render_result_create(const render_plan *plan, size_t host_planes,
                               dr_render_result **out, result_planes *planes, dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    *out = NULL;
    dr_status st = render_image_budget(s, render_result_plane_count(plan) + host_planes,
                                       plan->backend->info.name, err);
    if (st != DR_OK)
        return st;
    dr_render_result *r = calloc(1, sizeof *r);
    if (!r)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the render result", s->name);
    r->width = (int)s->camera.width;
    r->height = (int)s->camera.height;
    if (add_planes(r, plan->sampler.spp, &plan->backend->info, planes) != DR_OK) {
        dr_render_result_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a %ux%u image", s->name,
                            (unsigned)s->camera.width, (unsigned)s->camera.height);
    }
    if (!add_common_attrs(r, plan)) {
        dr_render_result_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the image metadata", s->name);
    }
    *out = r;
    return DR_OK;
}

dr_status render_result_add_attr(dr_render_result *r, const char *name, const char *value,
                                 dr_error *err)
{
    if (add_attr(r, name, value))
        return DR_OK;
    return dr_error_set(err, DR_ERR_NOMEM, "render result: no room or memory for attribute %s",
                        name);
}

float *render_result_channel_data(dr_render_result *r, size_t index)
{
    return index < r->channel_count ? r->data[index] : NULL;
}

dr_status render_result_set_attr(dr_render_result *r, const char *name, const char *value,
                                 dr_error *err)
{
    for (size_t i = 0; i < r->attr_count; i++)
        if (strcmp(r->attr_names[i], name) == 0) {
            char *v = strdup(value);
            if (!v)
                return dr_error_set(err, DR_ERR_NOMEM, "render result: no memory for attribute %s",
                                    name);
            free(r->attr_values[i]);
            r->attr_values[i] = v;
            return DR_OK;
        }
    return render_result_add_attr(r, name, value, err);
}

const char *render_result_attr(const dr_render_result *r, const char *name)
{
    for (size_t i = 0; i < r->attr_count; i++)
        if (strcmp(r->attr_names[i], name) == 0)
            return r->attr_values[i];
    return NULL;
}

double render_result_relative_noise(const dr_render_result *r)
{
    static const char *const rgb[3][2] = {{"R", "variance.R"}, {"G", "variance.G"},
                                          {"B", "variance.B"}};
    const float *beauty[3], *variance[3];
    for (int ch = 0; ch < 3; ch++) {
        beauty[ch] = dr_render_result_channel(r, rgb[ch][0]);
        variance[ch] = dr_render_result_channel(r, rgb[ch][1]);
        if (!beauty[ch] || !variance[ch])
            return 0.0;
    }
    size_t pixels = (size_t)r->width * (size_t)r->height;
    double var = 0.0, mean = 0.0;
    for (size_t p = 0; p < pixels; p++)
        for (int ch = 0; ch < 3; ch++) {
            mean += (double)beauty[ch][p];
            var += (double)variance[ch][p];
        }
    return mean > 0.0 ? sqrt(var / (3.0 * pixels)) / (mean / (3.0 * pixels)) : 0.0;
}

dr_status render_result_add_layer(dr_render_result *r, const char *layer, int channels,
                                  const char *const *suffixes, float **planes, dr_error *err)
{
    char name[96];
    for (int k = 0; k < channels; k++) {
        snprintf(name, sizeof name, "%s.%s", layer, suffixes[k]);
        if (!(planes[k] = add_channel(r, name)))
            return dr_error_set(err, DR_ERR_NOMEM,
                                "render result: no room or memory for channel %s (%dx%d)", name,
                                r->width, r->height);
    }
    return DR_OK;
}

size_t render_result_bytes(const dr_render_result *r) { return r->image_bytes; }

void result_finish_pixel(const result_planes *pl, size_t p, uint32_t spp, int layers,
                         const dr_rgb *layer_sum, dr_rgb beauty_sum, dr_rgb beauty_sq,
                         uint32_t covered)
{
    double inv = 1.0 / spp;
    for (int t = 0; t < layers; t++) {
        pl->layer[t][0][p] = (float)(layer_sum[t].r * inv);
        pl->layer[t][1][p] = (float)(layer_sum[t].g * inv);
        pl->layer[t][2][p] = (float)(layer_sum[t].b * inv);
    }
    double mean[3] = {beauty_sum.r * inv, beauty_sum.g * inv, beauty_sum.b * inv};
    double sq[3] = {beauty_sq.r, beauty_sq.g, beauty_sq.b};
    for (int ch = 0; ch < 3; ch++) {
        pl->beauty[ch][p] = (float)mean[ch];
        if (pl->variance[ch]) {
            double var = spp > 1 ? (sq[ch] - spp * mean[ch] * mean[ch]) / (spp - 1.0) : 0.0;
            pl->variance[ch][p] = (float)(var > 0.0 ? var / spp : 0.0);
        }
    }
    pl->beauty[3][p] = (float)(covered * inv);
}

void dr_render_result_destroy(dr_render_result *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < r->channel_count; i++) {
        free(r->names[i]);
        if (r->own_plane[i])
            free(r->data[i]);
    }
    image_block_free(&r->block);
    for (size_t i = 0; i < r->attr_count; i++) {
        free(r->attr_names[i]);
        free(r->attr_values[i]);
    }
    free(r);
}

int dr_render_result_width(const dr_render_result *r) { return r->width; }
int dr_render_result_height(const dr_render_result *r) { return r->height; }
size_t dr_render_result_channel_count(const dr_render_result *r) { return r->channel_count; }

const char *dr_render_result_channel_name(const dr_render_result *r, size_t index)
{
    return index < r->channel_count ? r->names[index] : NULL;
}

const float *dr_render_result_channel(const dr_render_result *r, const char *name)
{
    for (size_t i = 0; i < r->channel_count; i++)
        if (strcmp(r->names[i], name) == 0)
            return r->data[i];
    return NULL;
}


dr_status dr_render_write_exr(const dr_render_result *r, const char *path, int half, dr_error *err)
{
    dr_exr_channel channels[RESULT_MAX_CHANNELS];
    dr_exr_string_attr attrs[RESULT_MAX_ATTRS];
    for (size_t i = 0; i < r->channel_count; i++) {
        channels[i].name = r->names[i];
        channels[i].data = r->data[i];
    }
    for (size_t i = 0; i < r->attr_count; i++) {
        attrs[i].name = r->attr_names[i];
        attrs[i].value = r->attr_values[i];
    }
    dr_exr_desc desc = {0};
    desc.width = r->width;
    desc.height = r->height;
    desc.half = half;
    desc.channels = channels;
    desc.channel_count = r->channel_count;
    desc.strings = attrs;
    desc.string_count = r->attr_count;
    return dr_exr_write(path, &desc, err);
}

dr_status dr_render_write_preview(const dr_render_result *r, const char *path, double exposure,
                                  dr_error *err)
{
    const float *c[3] = {dr_render_result_channel(r, "R"), dr_render_result_channel(r, "G"),
                         dr_render_result_channel(r, "B")};
    size_t pixels = (size_t)r->width * (size_t)r->height;
    float *rgb = malloc(pixels * 3 * sizeof *rgb);
    if (!rgb)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the preview", path);
    for (size_t p = 0; p < pixels; p++)
        for (int k = 0; k < 3; k++)
            rgb[3 * p + k] = c[k][p];
    dr_status st = dr_png_write_preview(path, r->width, r->height, rgb, exposure, err);
    free(rgb);
    return st;
}
