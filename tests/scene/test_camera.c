/* test_camera.c — the camera's matrices against gluLookAt / glFrustum /
 * glOrtho written out here from their man-page definitions (a camera-to-world
 * frame inverted, not the library's construction), and primary rays against
 * an independent unprojection through a numerically inverted P*V. */
#include "dropref/dr_camera.h"
#include "harness.h"

#include <math.h>
#include <string.h>

typedef long double ld;

/* Reference view matrix: the camera frame (x, y, z = back, eye) as a rigid
 * transform camera -> world, inverted as R^T and -R^T eye. Column-major. */
static void ref_view(const dr_camera *c, ld m[16])
{
    ld zx = (ld)c->position.x - (ld)c->look_at.x, zy = (ld)c->position.y - (ld)c->look_at.y,
       zz = (ld)c->position.z - (ld)c->look_at.z;
    ld zl = sqrtl(zx * zx + zy * zy + zz * zz);
    zx /= zl, zy /= zl, zz /= zl;
    ld ux = c->up.x, uy = c->up.y, uz = c->up.z;
    /* x = up x z */
    ld xx = uy * zz - uz * zy, xy = uz * zx - ux * zz, xz = ux * zy - uy * zx;
    ld xl = sqrtl(xx * xx + xy * xy + xz * xz);
    xx /= xl, xy /= xl, xz /= xl;
    /* y = z x x */
    ld yx = zy * xz - zz * xy, yy = zz * xx - zx * xz, yz = zx * xy - zy * xx;
    const ld rows[3][3] = {{xx, xy, xz}, {yx, yy, yz}, {zx, zy, zz}};
    const ld eye[3] = {c->position.x, c->position.y, c->position.z};
    memset(m, 0, 16 * sizeof *m);
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++)
            m[k * 4 + r] = rows[r][k];
        m[12 + r] = -(rows[r][0] * eye[0] + rows[r][1] * eye[1] + rows[r][2] * eye[2]);
    }
    m[15] = 1;
}

/* Reference projection: glFrustum(l, r, b, t, n, f) with t = n tan(fov/2),
 * r = t aspect; or glOrtho(l, r, b, t, n, f). */
static void ref_proj(const dr_camera *c, ld m[16])
{
    ld n = c->near_plane, f = c->far_plane, aspect = (ld)c->width / (ld)c->height;
    memset(m, 0, 16 * sizeof *m);
    if (c->type == DR_CAMERA_PERSPECTIVE) {
        ld t = n * tanl((ld)c->fov_y_degrees * 3.14159265358979323846264338327950288L / 360.0L);
        ld b = -t, r = t * aspect, l = -r;
        m[0] = 2 * n / (r - l);
        m[5] = 2 * n / (t - b);
        m[8] = (r + l) / (r - l);
        m[9] = (t + b) / (t - b);
        m[10] = -(f + n) / (f - n);
        m[11] = -1;
        m[14] = -2 * f * n / (f - n);
    } else {
        ld t = (ld)c->ortho_height / 2, b = -t, r = t * aspect, l = -r;
        m[0] = 2 / (r - l);
        m[5] = 2 / (t - b);
        m[10] = -2 / (f - n);
        m[12] = -(r + l) / (r - l);
        m[13] = -(t + b) / (t - b);
        m[14] = -(f + n) / (f - n);
        m[15] = 1;
    }
}

static void mat_mul(const ld a[16], const ld b[16], ld out[16])
{
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            ld s = 0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + r] * b[c * 4 + k];
            out[c * 4 + r] = s;
        }
}

/* Gauss-Jordan inverse with partial pivoting (column-major in and out). */
static void mat_inverse(const ld in[16], ld out[16])
{
    ld a[4][8];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            a[r][c] = in[c * 4 + r];
            a[r][c + 4] = r == c;
        }
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int r = c + 1; r < 4; r++)
            if (fabsl(a[r][c]) > fabsl(a[p][c]))
                p = r;
        for (int k = 0; k < 8; k++) {
            ld t = a[c][k];
            a[c][k] = a[p][k];
            a[p][k] = t;
        }
        ld d = a[c][c];
        for (int k = 0; k < 8; k++)
            a[c][k] /= d;
        for (int r = 0; r < 4; r++) {
            if (r == c)
                continue;
            ld f = a[r][c];
            for (int k = 0; k < 8; k++)
                a[r][k] -= f * a[c][k];
        }
    }
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++)
            out[c * 4 + r] = a[r][c + 4];
}

/* Reference pixel of a world point: clip = P V p; pixel from NDC with y down. */
static int ref_pixel(const dr_camera *c, const ld pv[16], ld x, ld y, ld z, ld *px, ld *py)
{
    const ld p[4] = {x, y, z, 1};
    ld clip[4];
    for (int r = 0; r < 4; r++)
        clip[r] = pv[r] * p[0] + pv[4 + r] * p[1] + pv[8 + r] * p[2] + pv[12 + r] * p[3];
    if (!(clip[3] > 0))
        return 0;
    *px = (clip[0] / clip[3] + 1) / 2 * c->width;
    *py = (1 - clip[1] / clip[3]) / 2 * c->height;
    return 1;
}

static void check_camera(const char *label, const dr_camera *cam, th_rng *rng)
{
    char name[128];
    th_check(dr_camera_validate(cam, NULL) == DR_OK, "%s: valid camera rejected", label);

    /* 1. Matrices equal the reference definitions. */
    double v[16], p[16];
    ld rv[16], rp[16];
    dr_camera_view_matrix(cam, v);
    dr_camera_projection_matrix(cam, p);
    ref_view(cam, rv);
    ref_proj(cam, rp);
    double worst_v = 0, worst_p = 0;
    for (int i = 0; i < 16; i++) {
        worst_v = fmax(worst_v, (double)fabsl((ld)v[i] - rv[i]) / fmax(1.0, (double)fabsl(rv[i])));
        worst_p = fmax(worst_p, (double)fabsl((ld)p[i] - rp[i]) / fmax(1.0, (double)fabsl(rp[i])));
    }
    snprintf(name, sizeof name, "%s: view matrix vs gluLookAt (rel)", label);
    th_measure_le(name, worst_v, 1e-13);
    snprintf(name, sizeof name, "%s: projection vs glFrustum/glOrtho (rel)", label);
    th_measure_le(name, worst_p, 1e-13);

    ld pv[16], inv[16];
    mat_mul(rp, rv, pv);
    mat_inverse(pv, inv);

    /* 2. ray(p) projects back to p at several depths; it passes through the
     * reference unprojection of p; and the library's project agrees. */
    double worst_round = 0, worst_ref = 0, worst_line = 0, worst_unit = 0, worst_lib = 0;
    for (int k = 0; k < 2000; k++) {
        double px = th_uniform(rng) * cam->width, py = th_uniform(rng) * cam->height;
        if (k < 4) { /* the corners' pixel centres */
            px = (k & 1) ? cam->width - 0.5 : 0.5;
            py = (k & 2) ? cam->height - 0.5 : 0.5;
        }
        dr_vec3 o, d;
        dr_camera_ray(cam, px, py, &o, &d);
        worst_unit = fmax(worst_unit, fabs(sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - 1.0));
        const double ts[4] = {0.07, 1.0, 9.0, 80.0};
        for (int i = 0; i < 4; i++) {
            dr_vec3 w = {o.x + ts[i] * d.x, o.y + ts[i] * d.y, o.z + ts[i] * d.z};
            double qx, qy, depth;
            ld rx, ry;
            int front = dr_camera_project(cam, w, &qx, &qy, &depth);
            int rfront = ref_pixel(cam, pv, w.x, w.y, w.z, &rx, &ry);
            th_check(front && rfront, "%s: point on a primary ray is behind the eye", label);
            worst_round = fmax(worst_round, fmax(fabs(qx - px), fabs(qy - py)));
            worst_ref = fmax(worst_ref, (double)fmaxl(fabsl(rx - px), fabsl(ry - py)));
            worst_lib = fmax(worst_lib, (double)fmaxl(fabsl(rx - qx), fabsl(ry - qy)));
        }
        /* Unproject (ndc_x, ndc_y, ndc_z = 0.3) with the inverted reference
         * matrix: the world point must lie on the ray. */
        const ld ndc[4] = {2.0L * px / cam->width - 1, 1 - 2.0L * py / cam->height, 0.3L, 1};
        ld wp[4];
        for (int r = 0; r < 4; r++)
            wp[r] = inv[r] * ndc[0] + inv[4 + r] * ndc[1] + inv[8 + r] * ndc[2] + inv[12 + r] * ndc[3];
        ld wx = wp[0] / wp[3] - o.x, wy = wp[1] / wp[3] - o.y, wz = wp[2] / wp[3] - o.z;
        ld along = wx * d.x + wy * d.y + wz * d.z;
        ld ex = wx - along * d.x, ey = wy - along * d.y, ez = wz - along * d.z;
        ld dist = sqrtl(ex * ex + ey * ey + ez * ez);
        ld scale = sqrtl(wx * wx + wy * wy + wz * wz) + 1;
        worst_line = fmax(worst_line, (double)(dist / scale));
        th_check(along > 0, "%s: unprojected point lies behind the ray origin", label);
    }
    snprintf(name, sizeof name, "%s: |project(ray(p)) - p| px", label);
    th_measure_le(name, worst_round, 1e-9);
    snprintf(name, sizeof name, "%s: |reference P*V pixel of ray point - p| px", label);
    th_measure_le(name, worst_ref, 1e-9);
    snprintf(name, sizeof name, "%s: |dr_camera_project - reference| px", label);
    th_measure_le(name, worst_lib, 1e-9);
    snprintf(name, sizeof name, "%s: reference unprojection off the ray (rel)", label);
    th_measure_le(name, worst_line, 1e-12);
    snprintf(name, sizeof name, "%s: | |dir| - 1 |", label);
    th_measure_le(name, worst_unit, 1e-15);

    /* 3. Conventions: look_at is the image centre; up in the world is up in
     * the image (smaller py, row 0 at the top); depth is along the axis. */
    double cx, cy, depth;
    dr_camera_project(cam, cam->look_at, &cx, &cy, &depth);
    double dx = cam->look_at.x - cam->position.x, dy = cam->look_at.y - cam->position.y,
           dz = cam->look_at.z - cam->position.z;
    double dist = sqrt(dx * dx + dy * dy + dz * dz);
    snprintf(name, sizeof name, "%s: look_at -> image centre (px)", label);
    th_measure_le(name, fmax(fabs(cx - cam->width / 2.0), fabs(cy - cam->height / 2.0)), 1e-9);
    snprintf(name, sizeof name, "%s: view depth of look_at - distance", label);
    th_measure_le(name, fabs(depth - dist), 1e-12 * dist);
    ld ux, uy;
    ref_pixel(cam, pv, cam->look_at.x + 0.01 * cam->up.x, cam->look_at.y + 0.01 * cam->up.y,
              cam->look_at.z + 0.01 * cam->up.z, &ux, &uy);
    th_check(uy < cy, "%s: a point above look_at is not above the image centre (py %g vs %g)",
             label, (double)uy, cy);

    if (cam->type == DR_CAMERA_ORTHOGRAPHIC) {
        dr_vec3 o, d, f = dr_camera_forward(cam);
        dr_camera_ray(cam, 0.5, 0.5, &o, &d);
        double on_near = (o.x - cam->position.x) * f.x + (o.y - cam->position.y) * f.y +
                         (o.z - cam->position.z) * f.z;
        snprintf(name, sizeof name, "%s: ortho origin on the near plane", label);
        th_measure_le(name, fabs(on_near - cam->near_plane), 1e-12);
        snprintf(name, sizeof name, "%s: ortho dir = view direction", label);
        th_measure_le(name, fmax(fabs(d.x - f.x), fmax(fabs(d.y - f.y), fabs(d.z - f.z))), 1e-15);
    }
}

int main(void)
{
    th_rng rng = th_rng_seeded(20240611);
    dr_camera persp = {DR_CAMERA_PERSPECTIVE, {1.55, 0.62, 1.45}, {0.0, 0.2, 0.42},
                       {0, 1, 0}, 38.0, 0.0, 0.05, 200.0, 1280, 720};
    check_camera("perspective 1280x720", &persp, &rng);
    dr_camera tilted = {DR_CAMERA_PERSPECTIVE, {-3.0, 2.0, 5.0}, {0.5, -0.3, 0.2},
                        {0.3, 1.0, -0.2}, 75.0, 0.0, 0.01, 1000.0, 333, 517};
    check_camera("perspective tilted 333x517", &tilted, &rng);
    dr_camera ortho = {DR_CAMERA_ORTHOGRAPHIC, {2.0, 3.0, 4.0}, {0.0, 0.5, 0.0},
                       {0, 1, 0}, 0.0, 2.5, 0.1, 50.0, 640, 480};
    check_camera("orthographic 640x480", &ortho, &rng);

    /* Pixel centres: the ray through (i + 0.5, j + 0.5) of a 2x2 image hits
     * the quadrant centres; (0.5, 0.5) is top-left (x < 0, y > 0 in view). */
    dr_camera small = {DR_CAMERA_ORTHOGRAPHIC, {0, 0, 5}, {0, 0, 0}, {0, 1, 0},
                       0.0, 2.0, 1.0, 10.0, 2, 2};
    dr_vec3 o, d;
    dr_camera_ray(&small, 0.5, 0.5, &o, &d);
    th_measure_le("2x2 ortho: top-left pixel centre at (-0.5, +0.5)",
                  fmax(fabs(o.x + 0.5), fabs(o.y - 0.5)), 1e-15);

    dr_camera bad = persp;
    bad.up = (dr_vec3){0.0, 0.0, 0.0};
    th_check(dr_camera_validate(&bad, NULL) == DR_ERR_INVALID, "zero up accepted");
    bad = persp;
    bad.look_at = bad.position;
    th_check(dr_camera_validate(&bad, NULL) == DR_ERR_INVALID, "look_at == position accepted");
    bad = persp;
    bad.up = (dr_vec3){bad.look_at.x - bad.position.x, bad.look_at.y - bad.position.y,
                       bad.look_at.z - bad.position.z};
    th_check(dr_camera_validate(&bad, NULL) == DR_ERR_INVALID, "up parallel to view accepted");
    bad = persp;
    bad.far_plane = bad.near_plane;
    th_check(dr_camera_validate(&bad, NULL) == DR_ERR_INVALID, "far == near accepted");
    return th_finish("scene_camera");
}
