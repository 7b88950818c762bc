/* droplet_lod.c — docs/model.md §2, §12 "droplet LOD level": the LOD
 * sector formula's inputs for one droplet seen by a camera: its radius and
 * the distance from the eye to its outline. */
#include <math.h>

#include "dropref/dr_camera.h"
#include "../optics/kernels/lod.h"

dr_status dr_droplet_lod(const dr_camera *cam, const dr_droplet *d, double dp, int cap,
                         dr_lod *out, dr_error *err)
{
    double proj[16];
    dr_camera_projection_matrix(cam, proj);
    dr_lod_desc ld = {0};
    ld.radius = d->radius;
    ld.ortho = cam->type == DR_CAMERA_ORTHOGRAPHIC;
    if (!ld.ortho) {
        /* The outline is the tangent circle, seen from the eye at the tangent
         * length sqrt(d² − R²) (docs/model.md §2). */
        double ex = d->center.x - cam->position.x, ey = d->center.y - cam->position.y,
               ez = d->center.z - cam->position.z;
        double dist = sqrt(ex * ex + ey * ey + ez * ez);
        if (!(dist > d->radius))
            return dr_error_set(err, DR_ERR_INVALID,
                                "droplet LOD: the eye is inside or on the droplet (distance %g, "
                                "radius %g): it has no outline",
                                dist, d->radius);
        ld.distance = drk_lod_outline_distance(dist, d->radius);
    }
    ld.width = (int)cam->width;
    ld.height = (int)cam->height;
    ld.sx = proj[0];
    ld.sy = proj[5];
    ld.dp = dp;
    ld.cap = cap;
    return dr_lod_compute(&ld, out, err);
}
