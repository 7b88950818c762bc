/* camera.c — gluLookAt / gluPerspective / glOrtho in double, and primary rays
 * that invert exactly those matrices (see dr_camera.h for the conventions). */
#include "dropref/dr_camera.h"

#include <math.h>

typedef struct basis {
    dr_vec3 side, up, forward; /* view +x, +y and -z in world space */
} basis;

static dr_vec3 sub(dr_vec3 a, dr_vec3 b)
{
    dr_vec3 r = {a.x - b.x, a.y - b.y, a.z - b.z};
    return r;
}

static double dot(dr_vec3 a, dr_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static dr_vec3 cross(dr_vec3 a, dr_vec3 b)
{
    dr_vec3 r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return r;
}

static dr_vec3 scaled(dr_vec3 a, double s)
{
    dr_vec3 r = {a.x * s, a.y * s, a.z * s};
    return r;
}

static dr_vec3 normalized(dr_vec3 a)
{
    double len = sqrt(dot(a, a));
    return scaled(a, 1.0 / len);
}

/* The same construction as Mesa's gluLookAt. */
static basis view_basis(const dr_camera *cam)
{
    basis b;
    b.forward = normalized(sub(cam->look_at, cam->position));
    b.side = normalized(cross(b.forward, cam->up));
    b.up = cross(b.side, b.forward);
    return b;
}

dr_vec3 dr_camera_forward(const dr_camera *cam)
{
    return normalized(sub(cam->look_at, cam->position));
}

static int finite3(dr_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

dr_status dr_camera_validate(const dr_camera *cam, dr_error *err)
{
    if (!cam)
        return dr_error_set(err, DR_ERR_INVALID, "camera: NULL");
    const struct {
        const char *name;
        dr_vec3 v;
    } vectors[3] = {{"position", cam->position}, {"look_at", cam->look_at}, {"up", cam->up}};
    for (int i = 0; i < 3; i++)
        if (!finite3(vectors[i].v))
            return dr_error_set(err, DR_ERR_INVALID, "camera: %s must be finite (got %g, %g, %g)",
                                vectors[i].name, vectors[i].v.x, vectors[i].v.y, vectors[i].v.z);
    if (cam->type != DR_CAMERA_PERSPECTIVE && cam->type != DR_CAMERA_ORTHOGRAPHIC)
        return dr_error_set(err, DR_ERR_INVALID, "camera: unknown type %d", (int)cam->type);
    if (cam->width == 0 || cam->height == 0)
        return dr_error_set(err, DR_ERR_INVALID, "camera: width and height must be > 0");
    dr_vec3 f = sub(cam->look_at, cam->position);
    double flen = sqrt(dot(f, f));
    double ulen = sqrt(dot(cam->up, cam->up));
    if (!(flen > 0.0) || !isfinite(flen))
        return dr_error_set(err, DR_ERR_INVALID, "camera: look_at must differ from position");
    if (!(ulen > 0.0) || !isfinite(ulen))
        return dr_error_set(err, DR_ERR_INVALID, "camera: up must be non-zero");
    /* sin of the angle between up and the view direction: a basis from
     * nearly parallel vectors would be dominated by rounding. */
    dr_vec3 c = cross(scaled(f, 1.0 / flen), scaled(cam->up, 1.0 / ulen));
    if (!(sqrt(dot(c, c)) > 1e-9))
        return dr_error_set(err, DR_ERR_INVALID,
                            "camera: up must not be parallel to the view direction");
    if (cam->type == DR_CAMERA_PERSPECTIVE) {
        if (!(cam->fov_y_degrees > 0.0 && cam->fov_y_degrees < 180.0))
            return dr_error_set(err, DR_ERR_INVALID, "camera: fov_y_degrees must be in (0, 180)");
    } else if (!(cam->ortho_height > 0.0) || !isfinite(cam->ortho_height)) {
        return dr_error_set(err, DR_ERR_INVALID, "camera: ortho_height must be > 0");
    }
    if (!(cam->near_plane > 0.0) || !isfinite(cam->near_plane))
        return dr_error_set(err, DR_ERR_INVALID, "camera: near must be > 0");
    if (!(cam->far_plane > cam->near_plane) || !isfinite(cam->far_plane))
        return dr_error_set(err, DR_ERR_INVALID, "camera: far must be > near");
    return DR_OK;
}

void dr_camera_view_matrix(const dr_camera *cam, double m[16])
{
    basis b = view_basis(cam);
    for (int i = 0; i < 16; i++)
        m[i] = 0.0;
    m[0] = b.side.x;
    m[4] = b.side.y;
    m[8] = b.side.z;
    m[1] = b.up.x;
    m[5] = b.up.y;
    m[9] = b.up.z;
    m[2] = -b.forward.x;
    m[6] = -b.forward.y;
    m[10] = -b.forward.z;
    m[12] = -dot(b.side, cam->position);
    m[13] = -dot(b.up, cam->position);
    m[14] = dot(b.forward, cam->position);
    m[15] = 1.0;
}

static double aspect_of(const dr_camera *cam)
{
    return (double)cam->width / (double)cam->height;
}

void dr_camera_projection_matrix(const dr_camera *cam, double m[16])
{
    const double n = cam->near_plane, f = cam->far_plane;
    for (int i = 0; i < 16; i++)
        m[i] = 0.0;
    if (cam->type == DR_CAMERA_PERSPECTIVE) {
        const double pi = 3.14159265358979323846;
        double cot = 1.0 / tan(cam->fov_y_degrees * pi / 360.0);
        m[0] = cot / aspect_of(cam);
        m[5] = cot;
        m[10] = (f + n) / (n - f);
        m[11] = -1.0;
        m[14] = 2.0 * f * n / (n - f);
    } else {
        /* glOrtho(l, r, b, t) with l = -r and b = -t: the offsets vanish. */
        double half_h = 0.5 * cam->ortho_height;
        double half_w = half_h * aspect_of(cam);
        m[0] = 1.0 / half_w;
        m[5] = 1.0 / half_h;
        m[10] = -2.0 / (f - n);
        m[14] = -(f + n) / (f - n);
        m[15] = 1.0;
    }
}

void dr_camera_rays_init(const dr_camera *cam, dr_camera_rays *rays)
{
    double proj[16];
    dr_camera_projection_matrix(cam, proj);
    basis b = view_basis(cam);
    rays->camera = *cam;
    rays->side = b.side;
    rays->up = b.up;
    rays->forward = b.forward;
    rays->p0 = proj[0];
    rays->p5 = proj[5];
}

void dr_camera_ray(const dr_camera *cam, double px, double py, dr_vec3 *origin,
                   dr_vec3 *dir)
{
    dr_camera_rays rays;
    dr_camera_rays_init(cam, &rays);
    dr_camera_rays_ray(&rays, px, py, origin, dir);
}

void dr_camera_rays_ray(const dr_camera_rays *rays, double px, double py, dr_vec3 *origin,
                        dr_vec3 *dir)
{
    const dr_camera *cam = &rays->camera;
    basis b = {rays->side, rays->up, rays->forward};
    double ndc_x = 2.0 * px / (double)cam->width - 1.0;
    double ndc_y = 1.0 - 2.0 * py / (double)cam->height;
    /* Invert the projection's diagonal: x_ndc = m0 x_v / w_clip with w_clip = 1
     * (ortho) or -z_v = 1 (perspective, on the plane z_v = -1). */
    double xv = ndc_x / rays->p0;
    double yv = ndc_y / rays->p5;
    dr_vec3 lateral = {b.side.x * xv + b.up.x * yv, b.side.y * xv + b.up.y * yv,
                       b.side.z * xv + b.up.z * yv};
    if (cam->type == DR_CAMERA_PERSPECTIVE) {
        *origin = cam->position;
        dr_vec3 d = {lateral.x + b.forward.x, lateral.y + b.forward.y,
                     lateral.z + b.forward.z};
        *dir = normalized(d);
    } else {
        dr_vec3 o = {cam->position.x + lateral.x + b.forward.x * cam->near_plane,
                     cam->position.y + lateral.y + b.forward.y * cam->near_plane,
                     cam->position.z + lateral.z + b.forward.z * cam->near_plane};
        *origin = o;
        *dir = b.forward;
    }
}

int dr_camera_project(const dr_camera *cam, dr_vec3 world, double *px, double *py,
                      double *view_depth)
{
    double view[16], proj[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    const double p[4] = {world.x, world.y, world.z, 1.0};
    double v[4], c[4];
    for (int r = 0; r < 4; r++)
        v[r] = view[r] * p[0] + view[4 + r] * p[1] + view[8 + r] * p[2] + view[12 + r] * p[3];
    for (int r = 0; r < 4; r++)
        c[r] = proj[r] * v[0] + proj[4 + r] * v[1] + proj[8 + r] * v[2] + proj[12 + r] * v[3];
    if (view_depth)
        *view_depth = -v[2];
    if (!(c[3] > 0.0))
        return 0;
    double ndc_x = c[0] / c[3];
    double ndc_y = c[1] / c[3];
    if (px)
        *px = 0.5 * (ndc_x + 1.0) * (double)cam->width;
    if (py)
        *py = 0.5 * (1.0 - ndc_y) * (double)cam->height;
    return 1;
}
