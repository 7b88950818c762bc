/* test_camera.c — the camera's matrices against gluLookAt / glFrustum /
 * glOrtho written out here from their man-page definitions (a camera-to-world
 * frame inverted, not the library's construction), primary rays against
 * an independent unprojection through a numerically inverted P*V, and the
 * sphere screen bound against the sampled projection of the sphere (its
 * tangent circle and random surface points, projected in long double). */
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

/* ---- sphere screen bound -------------------------------------------------- */

/* Tangent-plane coordinates (x/z, y/z; orthographic x, y) of a world point
 * through the reference view matrix; 0 when not in front of the eye. */
static int ref_tangent(const dr_camera *c, const ld v[16], ld x, ld y, ld z, ld *a, ld *b)
{
    ld vx = v[0] * x + v[4] * y + v[8] * z + v[12];
    ld vy = v[1] * x + v[5] * y + v[9] * z + v[13];
    ld vz = -(v[2] * x + v[6] * y + v[10] * z + v[14]); /* depth */
    if (c->type == DR_CAMERA_ORTHOGRAPHIC) {
        *a = vx, *b = vy;
        return 1;
    }
    if (!(vz > 0))
        return 0;
    *a = vx / vz, *b = vy / vz;
    return 1;
}

typedef struct bound_stats {
    double outside, slack, axis;
    long spheres, unbounded;
} bound_stats;

typedef struct outline_frame {
    ld c[3], r, px, py, pz, qx, qy, qz, ax, ay;
} outline_frame;

/* The outline point at angle phi, in the bound's (ρ, σ) coordinates. */
static int outline_point(const dr_camera *c, const ld v[16], const outline_frame *f, ld phi, ld *rho,
                         ld *sigma)
{
    ld a, b;
    if (!ref_tangent(c, v, f->c[0] + f->r * (cosl(phi) * f->px + sinl(phi) * f->qx),
                     f->c[1] + f->r * (cosl(phi) * f->py + sinl(phi) * f->qy),
                     f->c[2] + f->r * (cosl(phi) * f->pz + sinl(phi) * f->qz), &a, &b))
        return 0;
    *rho = a * f->ax + b * f->ay;
    *sigma = -a * f->ay + b * f->ax;
    return 1;
}

/* One sphere: every sampled point of its projection inside the rectangle
 * (outside: how far past a side, relative to the rectangle's size), each
 * side reached by the outline (slack: the gap between a side and the
 * farthest sample toward it, relative). */
static void check_bound(const dr_camera *c, dr_vec3 centre, double radius, th_rng *rng, bound_stats *st)
{
    ld v[16];
    ref_view(c, v);
    dr_screen_bound b;
    memset(&b, 0, sizeof b);
    dr_sphere_screen_bound(c, centre, radius, &b);
    ld cx = v[0] * centre.x + v[4] * centre.y + v[8] * centre.z + v[12];
    ld cy = v[1] * centre.x + v[5] * centre.y + v[9] * centre.z + v[13];
    ld cz = -(v[2] * centre.x + v[6] * centre.y + v[10] * centre.z + v[14]);
    int want_bounded = c->type == DR_CAMERA_ORTHOGRAPHIC || cz > radius;
    th_check(b.bounded == want_bounded, "sphere (%g %g %g, r %g), view depth %g: bounded %d, want %d",
             centre.x, centre.y, centre.z, radius, (double)cz, b.bounded, want_bounded);
    if (!b.bounded || !want_bounded) {
        st->unbounded += !b.bounded;
        return;
    }
    st->spheres++;
    /* The axis: the direction of the centre's (x, y), conditioned like
     * |C − E| / h (rounding of x, y is relative to the whole distance). */
    ld h = sqrtl(cx * cx + cy * cy), dist = sqrtl(cx * cx + cy * cy + cz * cz);
    if (h > 0) {
        double e = fmax(fabs((double)(b.axis[0] - cx / h)), fabs((double)(b.axis[1] - cy / h)));
        e *= (double)(h / dist);
        if (e > st->axis)
            st->axis = e;
    }
    ld size = (ld)b.rho_max - (ld)b.rho_min + 2 * (ld)b.tau;
    ld ax = b.axis[0], ay = b.axis[1];
    /* The tangent circle seen from the eye (orthographic: the great circle
     * across the view axis), built here from cross products. */
    ld ex = c->position.x, ey = c->position.y, ez = c->position.z;
    ld ux, uy, uz, cc[3], rr;
    if (c->type == DR_CAMERA_ORTHOGRAPHIC) {
        ux = v[2], uy = v[6], uz = v[10]; /* toward the viewer */
        cc[0] = centre.x, cc[1] = centre.y, cc[2] = centre.z;
        rr = radius;
    } else {
        ux = ex - centre.x, uy = ey - centre.y, uz = ez - centre.z;
        ld d = sqrtl(ux * ux + uy * uy + uz * uz);
        ux /= d, uy /= d, uz /= d;
        cc[0] = centre.x + ux * radius * radius / d;
        cc[1] = centre.y + uy * radius * radius / d;
        cc[2] = centre.z + uz * radius * radius / d;
        rr = radius * sqrtl(1 - (ld)radius * radius / (d * d));
    }
    /* p ⟂ u from u × (a non-parallel axis), q = u × p */
    ld tx = fabsl(ux) < 0.6L ? 1 : 0, ty = tx ? 0 : 1, tz = 0;
    outline_frame f;
    f.px = uy * tz - uz * ty, f.py = uz * tx - ux * tz, f.pz = ux * ty - uy * tx;
    ld pl = sqrtl(f.px * f.px + f.py * f.py + f.pz * f.pz);
    f.px /= pl, f.py /= pl, f.pz /= pl;
    f.qx = uy * f.pz - uz * f.py, f.qy = uz * f.px - ux * f.pz, f.qz = ux * f.py - uy * f.px;
    f.c[0] = cc[0], f.c[1] = cc[1], f.c[2] = cc[2], f.r = rr, f.ax = ax, f.ay = ay;
    enum { OUTLINE = 1024, SURFACE = 1000, REFINE = 1024 };
    const ld two_pi = 2 * 3.14159265358979323846264338327950288L;
    ld best_phi[4] = {0, 0, 0, 0}, best[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < OUTLINE + SURFACE; k++) {
        ld rho, sigma;
        ld phi = two_pi * k / OUTLINE;
        int ok;
        if (k < OUTLINE) {
            ok = outline_point(c, v, &f, phi, &rho, &sigma);
        } else {
            ld zz = 2 * th_uniform(rng) - 1, ph = 6.283185307179586L * th_uniform(rng);
            ld sxy = sqrtl(1 - zz * zz), a, bb;
            ok = ref_tangent(c, v, centre.x + radius * sxy * cosl(ph), centre.y + radius * sxy * sinl(ph),
                             centre.z + radius * zz, &a, &bb);
            rho = a * ax + bb * ay, sigma = -a * ay + bb * ax;
        }
        if (!ok)
            continue;
        double out = (double)fmaxl(fmaxl((ld)b.rho_min - rho, rho - (ld)b.rho_max),
                                   fmaxl(-(ld)b.tau - sigma, sigma - (ld)b.tau)) / (double)size;
        if (out > st->outside)
            st->outside = out;
        const ld value[4] = {rho, -rho, sigma, -sigma};
        for (int e = 0; k < OUTLINE && e < 4; e++)
            if (value[e] > best[e])
                best[e] = value[e], best_phi[e] = phi;
    }
    /* Each extreme refined around its best sample. */
    for (int e = 0; e < 4; e++)
        for (int k = -REFINE; k <= REFINE; k++) {
            ld rho, sigma;
            if (!outline_point(c, v, &f, best_phi[e] + two_pi / OUTLINE * k / REFINE, &rho, &sigma))
                continue;
            const ld value[4] = {rho, -rho, sigma, -sigma};
            if (value[e] > best[e])
                best[e] = value[e];
        }
    ld hi_rho = best[0], lo_rho = -best[1], hi_sigma = best[2], lo_sigma = -best[3];
    double slack = (double)fmaxl(fmaxl((ld)b.rho_max - hi_rho, lo_rho - (ld)b.rho_min),
                                 fmaxl((ld)b.tau - hi_sigma, lo_sigma + (ld)b.tau)) / (double)size;
    if (slack > st->slack)
        st->slack = slack;
}

static void check_bounds(const char *label, const dr_camera *c, th_rng *rng)
{
    bound_stats st;
    memset(&st, 0, sizeof st);
    ld v[16];
    ref_view(c, v);
    /* Spheres in every direction up to 70° off the view axis, R/d from 1e-4
     * to 0.98, the centre exactly on the axis, and some reaching the eye
     * plane. */
    for (int i = 0; i < 200; i++) {
        ld th = (i == 0 ? 0.0 : 70.0 * th_uniform(rng)) * 3.14159265358979323846L / 180;
        ld ph = 6.283185307179586L * th_uniform(rng);
        ld d = c->type == DR_CAMERA_ORTHOGRAPHIC ? 5 : powl(10, -1 + 3 * th_uniform(rng));
        ld q = i % 5 == 0 ? 0.98L * th_uniform(rng) : powl(10, -4 + 4 * th_uniform(rng)) * 0.98L;
        if (i % 37 == 0)
            th = (80.0 + 9.0 * th_uniform(rng)) * 3.14159265358979323846L / 180, q = 0.6; /* reaches the eye plane */
        ld dir_view[3] = {sinl(th) * cosl(ph), sinl(th) * sinl(ph), -cosl(th)};
        /* view → world: the rows of the view matrix are the basis */
        dr_vec3 centre;
        ld w[3];
        for (int r = 0; r < 3; r++)
            w[r] = v[r * 4 + 0] * dir_view[0] + v[r * 4 + 1] * dir_view[1] + v[r * 4 + 2] * dir_view[2];
        centre.x = (double)(c->position.x + d * w[0]);
        centre.y = (double)(c->position.y + d * w[1]);
        centre.z = (double)(c->position.z + d * w[2]);
        check_bound(c, centre, (double)(q * d), rng, &st);
    }
    char name[160];
    printf("%s: sphere screen bound, %ld spheres (%ld reaching the eye plane: unbounded)\n", label,
           st.spheres, st.unbounded);
    snprintf(name, sizeof name, "%s: bound axis vs the centre's direction × h/|C − E|", label);
    th_measure_le(name, st.axis, 64 * 2.220446049250313e-16);
    snprintf(name, sizeof name, "%s: projection outside the bound / its size", label);
    th_measure_le(name, st.outside, 1e-12);
    /* 1024 outline samples, each extreme refined 1024-fold around its best
     * one: the bound is the tightest rectangle, to the sampling. */
    snprintf(name, sizeof name, "%s: bound side past the farthest outline sample / its size", label);
    th_measure_le(name, st.slack, 1e-9);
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
    check_bounds("perspective 1280x720", &persp, &rng);
    check_bounds("perspective tilted 333x517", &tilted, &rng);
    check_bounds("orthographic 640x480", &ortho, &rng);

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
