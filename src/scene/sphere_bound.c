/* sphere_bound.c — docs/model.md §12 "sphere screen bound": the rectangle
 * of the camera's tangent plane that holds a sphere's projection, the GL
 * impostor's quad (the same algebra as dr_sphere_screen_bound in
 * src/gl/shaders/pipeline.glsl). */
#include <math.h>

#include "dropref/dr_camera.h"

void dr_sphere_screen_bound(const dr_camera *cam, dr_vec3 centre, double radius,
                            dr_screen_bound *out)
{
    double view[16];
    dr_camera_view_matrix(cam, view);
    dr_vec3 fwd = dr_camera_forward(cam);
    dr_vec3 rel = {centre.x - cam->position.x, centre.y - cam->position.y,
                   centre.z - cam->position.z};
    /* The view basis of gluLookAt: side and up are the view matrix's rows. */
    double x = view[0] * rel.x + view[4] * rel.y + view[8] * rel.z;
    double y = view[1] * rel.x + view[5] * rel.y + view[9] * rel.z;
    double z = fwd.x * rel.x + fwd.y * rel.y + fwd.z * rel.z;
    double h = hypot(x, y);
    out->axis[0] = h > 0.0 ? x / h : 1.0;
    out->axis[1] = h > 0.0 ? y / h : 0.0;
    if (cam->type == DR_CAMERA_ORTHOGRAPHIC) {
        out->bounded = 1;
        out->rho_min = h - radius;
        out->rho_max = h + radius;
        out->tau = radius;
        return;
    }
    double g = (z - radius) * (z + radius);
    if (!(z > radius) || !(g > 0.0)) {
        out->bounded = 0;
        return;
    }
    double m = sqrt(h * h + g);
    double big = h * z + radius * m; /* > 0: a sum of non-negative terms */
    out->bounded = 1;
    out->rho_max = big / g;
    out->rho_min = (h - radius) * (h + radius) / big;
    out->tau = radius / sqrt(g);
}
