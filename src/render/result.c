/* result.c — dr_image: channels, metadata, EXR and PNG output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_image.h"
#include "dropref/dr_optics.h"
#include "image_budget.h"
#include "image_internal.h"
#include "render_result.h"

const char *const render_term_layers[DR_TERM_COUNT] = {
#define TERM_NAME(NAME, layer) #layer,
    DR_TERM_TABLE(TERM_NAME)
#undef TERM_NAME
};

const char *dr_term_name(int term)
{
    return term >= 0 && term < DR_TERM_COUNT ? render_term_layers[term] : NULL;
}

static float *add_channel(dr_image *r, const char *name)
{
    float *data = NULL;
    return dr_image_add_channel(r, name, &data, NULL) == DR_OK ? data : NULL;
}

static int add_attr(dr_image *r, const char *name, const char *value)
{
    return dr_image_set_attribute(r, name, value, NULL) == DR_OK;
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

static dr_status add_planes(dr_image *r, uint32_t spp, const dr_backend_info *b,
                            result_planes *pl)
{
    static const char *const rgba[4] = {"R", "G", "B", "A"};
    static const char *const xyz[3] = {"X", "Y", "Z"};
    char name[64];
    memset(pl, 0, sizeof *pl);
    /* every plane in one zeroed block (image_memory.c says why) */
    size_t count = plane_count(spp, b->layer_count);
    if (b->layer_count > RENDER_MAX_LAYERS || !image_reserve(r, count))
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

/* The metadata every backend writes (dr_image_write_exr), in this order. */
static int add_common_attrs(dr_image *r, const render_plan *plan)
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
                               dr_image **out, result_planes *planes, dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    *out = NULL;
    dr_status st = render_image_budget(s, render_result_plane_count(plan) + host_planes,
                                       plan->backend->info.name, err);
    if (st != DR_OK)
        return st;
    dr_image *r = NULL;
    if (dr_image_create((int)s->camera.width, (int)s->camera.height, &r, err) != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        return err ? err->status : DR_ERR_NOMEM;
    }
    if (add_planes(r, plan->sampler.spp, &plan->backend->info, planes) != DR_OK) {
        dr_image_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a %ux%u image", s->name,
                            (unsigned)s->camera.width, (unsigned)s->camera.height);
    }
    if (!add_common_attrs(r, plan)) {
        dr_image_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the image metadata", s->name);
    }
    *out = r;
    return DR_OK;
}

float *render_result_channel_data(dr_image *r, size_t index)
{
    return image_channel_data(r, index);
}

double render_result_relative_noise(const dr_image *r)
{
    static const char *const rgb[3][2] = {{"R", "variance.R"}, {"G", "variance.G"},
                                          {"B", "variance.B"}};
    const float *beauty[3], *variance[3];
    for (int ch = 0; ch < 3; ch++) {
        beauty[ch] = dr_image_channel(r, rgb[ch][0]);
        variance[ch] = dr_image_channel(r, rgb[ch][1]);
        if (!beauty[ch] || !variance[ch])
            return 0.0;
    }
    size_t pixels = (size_t)dr_image_width(r) * (size_t)dr_image_height(r);
    double var = 0.0, mean = 0.0;
    for (size_t p = 0; p < pixels; p++)
        for (int ch = 0; ch < 3; ch++) {
            mean += (double)beauty[ch][p];
            var += (double)variance[ch][p];
        }
    return mean > 0.0 ? sqrt(var / (3.0 * pixels)) / (mean / (3.0 * pixels)) : 0.0;
}

size_t render_result_bytes(const dr_image *r) { return dr_image_bytes(r); }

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


void result_finish_pixel_splat(const result_planes *pl, size_t p, uint32_t spp, int layers,
                               const dr_rgb *layer_sum, dr_rgb beauty_sum, dr_rgb beauty_sq,
                               uint32_t covered, dr_rgb splat_sum, dr_rgb splat_var)
{
    double inv = 1.0 / spp;
    for (int t = 0; t < layers; t++) {
        pl->layer[t][0][p] = (float)(layer_sum[t].r * inv);
        pl->layer[t][1][p] = (float)(layer_sum[t].g * inv);
        pl->layer[t][2][p] = (float)(layer_sum[t].b * inv);
    }
    const double sum[3] = {beauty_sum.r, beauty_sum.g, beauty_sum.b};
    const double sq[3] = {beauty_sq.r, beauty_sq.g, beauty_sq.b};
    const double ssum[3] = {splat_sum.r, splat_sum.g, splat_sum.b};
    const double svar[3] = {splat_var.r, splat_var.g, splat_var.b};
    for (int ch = 0; ch < 3; ch++) {
        double m = sum[ch] * inv;
        pl->beauty[ch][p] = (float)((sum[ch] + ssum[ch]) * inv);
        if (pl->variance[ch]) {
            double var = spp > 1 ? (sq[ch] - spp * m * m) / (spp - 1.0) : 0.0;
            var = (var > 0.0 ? var * inv : 0.0) + svar[ch] * inv * inv;
            pl->variance[ch][p] = (float)var;
        }
    }
    pl->beauty[3][p] = (float)(covered * inv);
}
