/* environment_check.c — the rule of environment_check.h, applied once when
 * the images are read (render_env_init), for both backends. */
#include "environment_check.h"

#include <math.h>
#include <stdio.h>

#include "dropref/dr_scene.h"

dr_status render_env_check_image(const char *path, const dr_float_image *img,
                                 const dr_float_image *first_face, dr_error *err)
{
    if (first_face) {
        if (img->width != img->height)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: cube face is %dx%d: cube faces must be square (as GL "
                                "cube-map faces are)",
                                path, img->width, img->height);
        if (img->width != first_face->width)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: cube face is %dx%d, the first face (px) is %dx%d: all "
                                "faces must match",
                                path, img->width, img->height, first_face->width,
                                first_face->height);
    }
    static const char channel[3] = {'R', 'G', 'B'};
    size_t pixels = (size_t)img->width * (size_t)img->height;
    for (size_t p = 0; p < pixels; p++)
        for (size_t c = 0; c < 3; c++) {
            double v = (double)img->rgb[3 * p + c];
            if (!(fabs(v) <= DR_RADIANCE_MAX))
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s: texel (%zu, %zu) channel %c is %g: environment "
                                    "radiance must be finite with |value| <= %g",
                                    path, p % (size_t)img->width, p / (size_t)img->width,
                                    channel[c], v, DR_RADIANCE_MAX);
        }
    return DR_OK;
}
