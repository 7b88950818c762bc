/* heatmap.c — the false-colour PNG of the per-pixel beauty abs error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare_internal.h"
#include "heatmap_font.h"

enum {
    HEATMAP_MIN_WIDTH = 192,
    LEGEND_HEIGHT = 28,
    LEGEND_MARGIN = 4,
    BAR_TOP = 4,
    BAR_HEIGHT = 8,
    TICK_HEIGHT = 3,
    LABEL_TOP = 16,
    FONT_SCALE = 2
};

/* log10 range of the colour scale: four decades below the maximum. */
static const double heatmap_decades = 4.0;

/* matplotlib's viridis at 9 evenly spaced stops, sRGB 8-bit. */
static const unsigned char viridis[9][3] = {
    {68, 1, 84},    {71, 45, 123},  {59, 82, 139},  {44, 114, 142}, {33, 145, 140},
    {40, 174, 128}, {94, 201, 98},  {173, 220, 48}, {253, 231, 37},
};

/* dr_png_write_preview encodes linear values to sRGB: hand it the linear
 * value of each sRGB colour so the file holds the colour map's own. */
static float srgb_to_linear(double c)
{
    return (float)(c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4));
}

/* A colour is converted once and then written to as many pixels as show
 * it: the conversion (pow) costs far more than the store. */
static void to_linear(const double srgb[3], float out[3])
{
    for (int c = 0; c < 3; c++)
        out[c] = srgb_to_linear(srgb[c]);
}

static void put(float *rgb, int width, int x, int y, const float linear[3])
{
    memcpy(rgb + 3 * ((size_t)y * (size_t)width + (size_t)x), linear, 3 * sizeof(float));
}

/* t in [0, 1] → sRGB in [0, 1]. */
static void colour_map(double t, double out[3])
{
    t = fmin(fmax(t, 0.0), 1.0) * 8.0;
    int i = (int)floor(t);
    if (i >= 8)
        i = 7;
    double f = t - i;
    for (int c = 0; c < 3; c++)
        out[c] = ((1.0 - f) * viridis[i][c] + f * viridis[i + 1][c]) / 255.0;
}

static double scale_position(double e, double lo, double hi)
{
    if (!(hi > 0.0) || e <= lo)
        return 0.0;
    return (log10(e) - log10(lo)) / (log10(hi) - log10(lo));
}

void dr_compare_heatmap_size(int width, int height, int *scale, int *out_width,
                             int *out_height)
{
    int s = width >= HEATMAP_MIN_WIDTH ? 1 : (HEATMAP_MIN_WIDTH + width - 1) / width;
    *scale = s;
    *out_width = width * s;
    *out_height = height * s + LEGEND_HEIGHT;
}

static void draw_text(float *rgb, int width, int height, int x0, int y0, const char *text)
{
    static const float white[3] = {1.0f, 1.0f, 1.0f};
    for (const char *ch = text; *ch; ch++, x0 += (HEATMAP_GLYPH_W + 1) * FONT_SCALE) {
        const unsigned char *rows = heatmap_glyph(*ch);
        if (!rows)
            continue;
        for (int gy = 0; gy < HEATMAP_GLYPH_H; gy++)
            for (int gx = 0; gx < HEATMAP_GLYPH_W; gx++)
                if (rows[gy] & (1u << (HEATMAP_GLYPH_W - 1 - gx)))
                    for (int sy = 0; sy < FONT_SCALE; sy++)
                        for (int sx = 0; sx < FONT_SCALE; sx++) {
                            int x = x0 + gx * FONT_SCALE + sx, y = y0 + gy * FONT_SCALE + sy;
                            if (x >= 0 && y >= 0 && x < width && y < height)
                                put(rgb, width, x, y, white);
                        }
    }
}

static int text_width(const char *text)
{
    return (int)strlen(text) * (HEATMAP_GLYPH_W + 1) * FONT_SCALE - FONT_SCALE;
}

static void draw_legend(float *rgb, int width, int height, double lo, double hi)
{
    static const float white[3] = {1.0f, 1.0f, 1.0f};
    int top = height - LEGEND_HEIGHT;
    int x0 = LEGEND_MARGIN, x1 = width - 1 - LEGEND_MARGIN;
    for (int x = x0; x <= x1; x++) {
        double srgb[3];
        float col[3];
        colour_map(x1 > x0 ? (double)(x - x0) / (x1 - x0) : 0.0, srgb);
        to_linear(srgb, col);
        for (int y = 0; y < BAR_HEIGHT; y++)
            put(rgb, width, x, top + BAR_TOP + y, col);
    }
    for (int k = 0; k <= (int)heatmap_decades; k++) {
        int x = x0 + (int)lround((x1 - x0) * (k / heatmap_decades));
        for (int y = 0; y < TICK_HEIGHT; y++)
            put(rgb, width, x, top + BAR_TOP + BAR_HEIGHT + y, white);
    }
    char low[32], high[32];
    snprintf(low, sizeof low, "%.2e", lo);
    snprintf(high, sizeof high, "%.2e", hi);
    draw_text(rgb, width, height, x0, top + LABEL_TOP, low);
    draw_text(rgb, width, height, x1 + 1 - text_width(high), top + LABEL_TOP, high);
}

dr_status dr_compare_write_heatmap(const dr_compare_report *r, const char *path,
                                   dr_error *err)
{
    int w = r->summary.width, h = r->summary.height, s, ow, oh;
    dr_compare_heatmap_size(w, h, &s, &ow, &oh);
    float *rgb = calloc((size_t)ow * (size_t)oh * 3, sizeof(float));
    if (!rgb)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the heatmap", path);
    size_t n = (size_t)w * (size_t)h;
    double hi = 0.0;
    for (size_t p = 0; p < n; p++)
        if (isfinite(r->beauty_error[p]) && r->beauty_error[p] > hi)
            hi = r->beauty_error[p];
    double lo = hi * pow(10.0, -heatmap_decades);
    static const float magenta[3] = {1.0f, 0.0f, 1.0f};
    /* One colour per source pixel, copied into its s × s block. */
    for (int sy = 0; sy < h; sy++)
        for (int sx = 0; sx < w; sx++) {
            double e = r->beauty_error[(size_t)sy * (size_t)w + (size_t)sx];
            float col[3];
            if (isnan(e)) {
                memcpy(col, magenta, sizeof col);
            } else {
                double srgb[3];
                colour_map(scale_position(e, lo, hi), srgb);
                to_linear(srgb, col);
            }
            for (int y = sy * s; y < (sy + 1) * s; y++)
                for (int x = sx * s; x < (sx + 1) * s; x++)
                    put(rgb, ow, x, y, col);
        }
    draw_legend(rgb, ow, oh, lo, hi);
    dr_status st = dr_png_write_preview(path, ow, oh, rgb, 0.0, err);
    free(rgb);
    return st;
}
