/* silhouette.c — the one-time check of a dr_silhouette (the queries trust it). */
#include <math.h>

#include "dropref/dr_trace.h"

static int finite3(dr_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

dr_status dr_silhouette_validate(const dr_silhouette *sil, dr_error *err)
{
    if (sil == NULL)
        return DR_OK; /* NULL means EXACT */
    if (sil->mode != DR_SILHOUETTE_EXACT && sil->mode != DR_SILHOUETTE_HEMISPHERE)
        return dr_error_set(err, DR_ERR_INVALID, "silhouette.mode: unknown value %d",
                            (int)sil->mode);
    if (sil->mode == DR_SILHOUETTE_EXACT)
        return DR_OK;
    if (sil->pole == DR_POLE_EYE) {
        if (!finite3(sil->eye))
            return dr_error_set(err, DR_ERR_INVALID,
                                "silhouette.eye: (%g, %g, %g) is not finite",
                                sil->eye.x, sil->eye.y, sil->eye.z);
        return DR_OK;
    }
    if (sil->pole != DR_POLE_AXIS)
        return dr_error_set(err, DR_ERR_INVALID, "silhouette.pole: unknown value %d",
                            (int)sil->pole);
    double len = sqrt(sil->axis.x * sil->axis.x + sil->axis.y * sil->axis.y +
                      sil->axis.z * sil->axis.z);
    if (!finite3(sil->axis) || !(fabs(len - 1.0) <= 1e-9))
        return dr_error_set(err, DR_ERR_INVALID,
                            "silhouette.axis: (%g, %g, %g) is not a finite unit "
                            "vector (length %g)",
                            sil->axis.x, sil->axis.y, sil->axis.z, len);
    return DR_OK;
}
