/* dr_camera.h — the camera of a scene and its exact OpenGL matrices.
 *
 * The CPU oracle and the GL path must see the same pixels, so the camera is
 * defined by the very matrices GL uses: gluLookAt for the view, gluPerspective
 * or glOrtho for the projection, aspect = width / height. Matrices are
 * column-major double[16] (m[col * 4 + row]), ready for glUniformMatrix4dv or,
 * converted to float, glUniformMatrix4fv with transpose = GL_FALSE.
 *
 * Pixel coordinates (px, py) are continuous: pixel (i, j) covers
 * [i, i + 1) x [j, j + 1) and its centre is (i + 0.5, j + 0.5). j = 0 is the
 * TOP row (the order of EXR scanlines). GL's window y grows upward, so the GL
 * row of image row j is height - 1 - j (glReadPixels output must be flipped).
 * NDC of a pixel point: x_ndc = 2 px / width - 1, y_ndc = 1 - 2 py / height.
 */
#ifndef DROPREF_DR_CAMERA_H
#define DROPREF_DR_CAMERA_H

#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_camera_type {
    DR_CAMERA_PERSPECTIVE = 0,
    DR_CAMERA_ORTHOGRAPHIC = 1
} dr_camera_type;

typedef struct dr_camera {
    dr_camera_type type;
    dr_vec3 position;     /* the eye, world space */
    dr_vec3 look_at;      /* a point on the view axis, != position */
    dr_vec3 up;           /* not parallel to look_at - position */
    double fov_y_degrees; /* perspective: full vertical field of view, (0, 180) */
    double ortho_height;  /* orthographic: vertical extent of the view, world units, > 0 */
    double near_plane;    /* > 0 (glOrtho would allow <= 0; the oracle does not) */
    double far_plane;     /* > near_plane */
    uint32_t width;       /* image size in pixels, > 0 */
    uint32_t height;
} dr_camera;

/* Checks the fields above (finite, in domain, non-degenerate basis). */
dr_status dr_camera_validate(const dr_camera *cam, dr_error *err);

/* gluLookAt(position, look_at, up), column-major. */
void dr_camera_view_matrix(const dr_camera *cam, double view[16]);

/* gluPerspective(fov_y, width / height, near, far) or
 * glOrtho(-w/2, w/2, -h/2, h/2, near, far) with h = ortho_height and
 * w = h * width / height. Column-major. */
void dr_camera_projection_matrix(const dr_camera *cam, double proj[16]);

/* The primary ray through continuous pixel point (px, py). It passes exactly
 * through the world point that projection * view maps to that pixel point.
 * Perspective: origin = position, dir = unit vector toward the unprojected
 * point. Orthographic: origin = that point on the near plane, dir = the unit
 * view direction. (World points on the ray at distance t beyond origin are
 * origin + t dir.) */
void dr_camera_ray(const dr_camera *cam, double px, double py, dr_vec3 *origin,
                   dr_vec3 *dir);

/* What dr_camera_ray derives from the camera (the view basis and the
 * projection's diagonal), computed once for a loop over many rays. */
typedef struct dr_camera_rays {
    dr_camera camera;
    dr_vec3 side, up, forward; /* view +x, +y and -z in world space */
    double p0, p5;             /* projection matrix [0][0] and [1][1] */
} dr_camera_rays;

void dr_camera_rays_init(const dr_camera *cam, dr_camera_rays *rays);

/* dr_camera_ray with the set-up done once: the same bits. */
void dr_camera_rays_ray(const dr_camera_rays *rays, double px, double py, dr_vec3 *origin,
                        dr_vec3 *dir);

/* The inverse: world point -> continuous pixel point and view depth (the
 * distance along the view axis in front of the eye, -z_view). Returns 0 when
 * the point is not in front of the eye (view depth <= 0 for perspective; the
 * pixel coordinates are then left undefined), 1 otherwise. Points outside the
 * image or the near/far range still project (returns 1). Any output may be
 * NULL. */
int dr_camera_project(const dr_camera *cam, dr_vec3 world, double *px, double *py,
                      double *view_depth);

/* The unit view direction (look_at - position, normalised). */
dr_vec3 dr_camera_forward(const dr_camera *cam);

/* **Droplet LOD level** (docs/model.md §2, §12): the LOD sector formula
 * (dr_lod_compute) for droplet d seen by cam — R its radius, d the distance
 * from the eye to its outline, the tangent length sqrt(|E − C|² − R²) (1 for
 * an orthographic camera), sx, sy the projection's diagonal, the image's
 * width and height — with the allowed error dp pixels and the level cap (0:
 * none). What the GL path's tessellation control shader emits for the
 * droplet (GLSL: dr_droplet_lod). Fails like dr_lod_compute, and when the
 * eye is inside or on the droplet (it has no outline then). */
dr_status dr_droplet_lod(const dr_camera *cam, const dr_droplet *d, double dp, int cap,
                         dr_lod *out, dr_error *err);

/* **Sphere screen bound** (docs/model.md §12): the smallest rectangle, in
 * the camera's tangent plane, that holds the projection of a sphere — the
 * GL impostor's quad before its padding (GLSL: dr_sphere_screen_bound in
 * pipeline.glsl). Tangent-plane coordinates (a, b) of a point with view
 * coordinates (x, y, depth z) along the camera's side and up axes: (x/z,
 * y/z) in perspective (the image plane at unit depth: x_ndc = P[0][0] a),
 * (x, y) orthographic. The rectangle is {ρ axis + σ axis⊥ : ρ_min ≤ ρ ≤
 * ρ_max, |σ| ≤ tau}, axis the unit direction of the centre's (x, y)
 * ((1, 0) on the view axis), axis⊥ = (−axis_y, axis_x): in perspective the
 * projection is an ellipse symmetric about that axis, and with
 * g = (z − R)(z + R), h = |(x, y)|, m = sqrt(h² + g):
 *     ρ_max = (h z + R m)/g,  ρ_min = (h − R)(h + R)/(h z + R m),  tau = R/sqrt(g)
 * (the tangent planes through the eye; ρ_min from ρ_min ρ_max = (h² − R²)/g,
 * free of cancellation). Orthographic: ρ in [h − R, h + R], tau = R.
 * bounded = 0 when the sphere reaches the eye plane (perspective z ≤ R):
 * its projection is unbounded (a parabola or hyperbola, or all of the
 * image); the rectangle is then not set. */
typedef struct dr_screen_bound {
    int bounded;
    double axis[2];
    double rho_min, rho_max, tau;
} dr_screen_bound;

void dr_sphere_screen_bound(const dr_camera *cam, dr_vec3 centre, double radius,
                            dr_screen_bound *out);

#ifdef __cplusplus
}
#endif
#endif
