/* render_rgb.h — per-channel arithmetic on dr_rgb (the backends'). */
#ifndef DROPREF_RENDER_RGB_H
#define DROPREF_RENDER_RGB_H

#include <math.h>

#include "dropref/dr_optics.h"
#include "dropref/dr_types.h"

static inline dr_rgb rgb(double r, double g, double b)
{
    dr_rgb c = {r, g, b};
    return c;
}
static inline dr_rgb rgb_all(double v) { return rgb(v, v, v); }
static inline dr_rgb rgb_add(dr_rgb a, dr_rgb b) { return rgb(a.r + b.r, a.g + b.g, a.b + b.b); }
static inline dr_rgb rgb_mul(dr_rgb a, dr_rgb b) { return rgb(a.r * b.r, a.g * b.g, a.b * b.b); }
static inline dr_rgb rgb_scale(dr_rgb a, double s) { return rgb(a.r * s, a.g * s, a.b * s); }
/* Bouguer–Beer (docs/model.md §7, dr_beer) per channel. */
static inline dr_rgb rgb_beer(dr_rgb chi, double length)
{
    return rgb(dr_beer(chi.r, length), dr_beer(chi.g, length), dr_beer(chi.b, length));
}

#endif
