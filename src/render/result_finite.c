/* result_finite.c — render_result_check_finite (render_result.h). */
#include <math.h>

#include "render_result.h"

dr_status render_result_check_finite(const dr_image *r, const char *scene_name,
                                     dr_error *err)
{
    int w = dr_image_width(r), h = dr_image_height(r);
    size_t pixels = (size_t)w * (size_t)h;
    for (size_t c = 0; c < dr_image_channel_count(r); c++) {
        const char *name = dr_image_channel_name(r, c);
        const float *v = dr_image_channel(r, name);
        for (size_t p = 0; p < pixels; p++)
            if (!isfinite(v[p]))
                return dr_error_set(err, DR_ERR_NONFINITE,
                                    "%s: channel %s is %g at pixel (%zu, %zu): a value of the "
                                    "scene overflowed the backend (docs/scene.md bounds the inputs "
                                    "so that it does not; please report the scene)",
                                    scene_name, name, (double)v[p], p % (size_t)w,
                                    p / (size_t)w);
    }
    return DR_OK;
}
