/* sphere_bound.c — docs/model.md §12 "sphere screen bound": the rectangle
 * of the camera's tangent plane that holds a sphere's projection, the GL
 * impostor's quad: the sphere's view coordinates, and the kernel of
 * src/optics/kernels/sphere.h (which the GL path runs in float). */
#include <math.h>

#include "dropref/dr_camera.h"
#include "../optics/kernels/sphere.h"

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
    drk_screen_bound b = drk_sphere_screen_bound(x, y, z, radius,
                                                 cam->type == DR_CAMERA_ORTHOGRAPHIC);
    out->bounded = b.bounded;
    out->axis[0] = b.axis_x;
    out->axis[1] = b.axis_y;
    out->rho_min = b.rho_min;
    out->rho_max = b.rho_max;
    out->tau = b.tau;
}
