/* test_render_analytic.c — one sphere, orthographic camera, one effect at a
 * time: every pixel against a value this test computes itself from the
 * pixel's geometry (its own pixel mapping, ray–sphere hit, Snell chord by
 * angles and, for refracted light, a brute-force scan of entry points in long
 * double), never through src/optics or the integrator. Also coverage at 1 spp
 * on pixel centres against the analytic disk and cone tests, both
 * silhouettes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "render_test_util.h"

enum { W = 40, H = 40 };
static const double ortho_h = 2.4, radius = 1.0, cx = 0.0123, cy = -0.0077;
static const double pi = 3.14159265358979323846;
static const double rho = 0.6, irradiance = 2.0, n_liquid = 1.33, chi = 0.7;

typedef struct v3 {
    double x, y, z;
} v3;
static v3 mk(double x, double y, double z) { v3 r = {x, y, z}; return r; }
static double dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static v3 add(v3 a, v3 b) { return mk(a.x + b.x, a.y + b.y, a.z + b.z); }
static v3 scl(v3 a, double s) { return mk(a.x * s, a.y * s, a.z * s); }
static v3 unit(v3 a) { return scl(a, 1.0 / sqrt(dot(a, a))); }

static char scene_json[4096];

static void make_scene(const char *effects, v3 light, const char *camera)
{
    snprintf(scene_json, sizeof scene_json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": %s,\n"
             " \"liquid\": {\"n\": %.17g, \"absorption\": [%.17g, %.17g, %.17g],"
             "  \"diffuse\": [%.17g, %.17g, %.17g], \"roughness\": 0.3, \"specular_weight\": 1},\n"
             " \"light\": {\"direction\": [%.17g, %.17g, %.17g], \"intensity\": [%.17g, %.17g, %.17g]},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0, 0, 0]},\n"
             " \"droplets\": [[%.17g, %.17g, 0, %.17g]],\n"
             " \"effects\": %s,\n"
             " \"render\": {\"spp\": 1, \"layers\": 1}}\n",
             camera, n_liquid, chi, chi, chi, rho, rho, rho, light.x, light.y, light.z, irradiance,
             irradiance, irradiance, cx, cy, radius, effects);
}

static const char ortho_camera[] =
    "{\"type\": \"orthographic\", \"position\": [0, 0, 10], \"look_at\": [0, 0, 0],"
    " \"up\": [0, 1, 0], \"ortho_height\": 2.4, \"near\": 1, \"far\": 20, \"width\": 40, \"height\": 40}";

/* The pixel centre's world (x, y) under this orthographic camera. */
static void pixel_xy(int i, int j, double *x, double *y)
{
    double wv = ortho_h * W / H;
    *x = (i + 0.5) / W * wv - wv / 2;
    *y = ortho_h / 2 - (j + 0.5) / H * ortho_h;
}

/* The front normal where the view ray (0,0,−1) at (x, y) meets the sphere. */
static int front_normal(double x, double y, v3 *n)
{
    double dx = x - cx, dy = y - cy, q = radius * radius - dx * dx - dy * dy;
    if (q <= 0)
        return 0;
    *n = mk(dx / radius, dy / radius, sqrt(q) / radius);
    return 1;
}

/* The back normal and chord length of the view ray refracted at n_f,
 * built from angles: θt from Snell, rotated in the plane of incidence. */
static void back_point(v3 nf, v3 *nb, double *chord)
{
    v3 d = mk(0, 0, -1);
    double ci = -dot(d, nf);
    double si = sqrt(fmax(0.0, 1 - ci * ci));
    double st = si / n_liquid, ct = sqrt(1 - st * st);
    v3 tangent = si > 1e-300 ? unit(add(d, scl(nf, ci))) : mk(1, 0, 0);
    v3 inside = add(scl(nf, -ct), scl(tangent, st));
    *chord = 2 * radius * ct;
    *nb = unit(add(scl(nf, radius), scl(inside, *chord)));
}

/* Brute force in long double: all entry points in the plane of L and m whose
 * refracted chord ends at m; returns Σ cos β over the paths found. */
static double brute_refracted_cos_sum(v3 light, v3 m, int *paths)
{
    v3 x = add(m, scl(light, -dot(light, m)));
    double xl = sqrt(dot(x, x));
    x = xl > 1e-12 ? scl(x, 1 / xl) : mk(1, 0, 0);
    long double lm = dot(light, m), xm = dot(x, m);
    /* Entry normal a(θ) = cos θ L + sin θ X; lit from outside when cos θ < 0. */
    /* A uniform scan plus geometric steps toward both grazing ends, where a
     * root can sit closer to the end than any uniform step. */
    enum { STEPS = 20000, GRAZE = 40 };
    static long double thetas[STEPS + 1 + 2 * GRAZE];
    int count = 0;
    long double lo_end = (long double)pi / 2, hi_end = 3 * (long double)pi / 2;
    for (int g = GRAZE; g >= 1; g--)
        thetas[count++] = lo_end + powl(10.0L, -(long double)g / 3) * ((long double)pi / STEPS);
    for (int k = 1; k < STEPS; k++)
        thetas[count++] = lo_end + (long double)pi * k / STEPS;
    for (int g = 1; g <= GRAZE; g++)
        thetas[count++] = hi_end - powl(10.0L, -(long double)g / 3) * ((long double)pi / STEPS);
    long double prev_miss = 0, prev_th = 0;
    int have_prev = 0;
    double sum = 0;
    *paths = 0;
    for (int k = 0; k < count; k++) {
        long double th = thetas[k];
        long double miss, cb;
        long double ca = cosl(th), sa = sinl(th);
        if (!(ca < 0)) {
            have_prev = 0;
            continue;
        }
        /* Refract L at a: in the (L, X) plane, L = (1, 0), a = (ca, sa). */
        long double cphi = -ca, sphi = sqrtl(fmaxl(0, 1 - cphi * cphi));
        long double sb = sphi / n_liquid;
        cb = sqrtl(1 - sb * sb);
        long double eta = 1 / (long double)n_liquid, kk = eta * cphi - cb;
        long double tx = eta * 1 + kk * ca, ty = kk * sa;
        long double ex = ca + 2 * cb * tx, ey = sa + 2 * cb * ty; /* exit point */
        miss = atan2l(ex * xm - ey * lm, ex * lm + ey * xm);
        if (have_prev && ((miss < 0) != (prev_miss < 0)) && fabsl(miss - prev_miss) < 1) {
            long double lo = prev_th, hi = th, mlo = prev_miss;
            for (int it = 0; it < 80; it++) {
                long double mid = 0.5L * (lo + hi);
                long double c2 = cosl(mid), s2 = sinl(mid);
                long double cp = -c2, sp = sqrtl(fmaxl(0, 1 - cp * cp)), sbb = sp / n_liquid;
                long double cbb = sqrtl(1 - sbb * sbb), k2 = eta * cp - cbb;
                long double ux = eta + k2 * c2, uy = k2 * s2;
                long double qx = c2 + 2 * cbb * ux, qy = s2 + 2 * cbb * uy;
                long double mm = atan2l(qx * xm - qy * lm, qx * lm + qy * xm);
                if ((mm < 0) == (mlo < 0)) {
                    lo = mid;
                    mlo = mm;
                } else {
                    hi = mid;
                }
            }
            long double c2 = cosl(0.5L * (lo + hi));
            long double sp = sqrtl(fmaxl(0, 1 - c2 * c2)), sbb = sp / n_liquid;
            sum += (double)sqrtl(1 - sbb * sbb);
            (*paths)++;
        }
        prev_miss = miss;
        prev_th = th;
        have_prev = 1;
    }
    return sum;
}

static void test_front_diffuse(void)
{
    v3 light = unit(mk(-1, -0.5, -2));
    make_scene("{\"front_diffuse\": true, \"front_specular\": false, \"back_diffuse\": false,"
               " \"back_specular\": false, \"light_refraction\": false, \"env_reflection\": false,"
               " \"env_refraction\": false}",
               light, ortho_camera);
    dr_image *r = rt_render(scene_json, 2, DR_RENDER_SILHOUETTE_SCENE);
    const float *fd = rt_channel(r, "front_diffuse.G");
    double worst = 0;
    int lit = 0;
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double x, y;
            v3 n;
            pixel_xy(i, j, &x, &y);
            double want = 0;
            if (front_normal(x, y, &n))
                want = rho * irradiance * fmax(0.0, -dot(light, n)) / pi;
            lit += want > 0;
            double e = fabs((double)fd[j * W + i] - want) / fmax(1.0, want);
            worst = fmax(worst, e);
        }
    th_check(lit > 200, "front_diffuse: only %d lit pixels", lit);
    /* Stored as float: half an ulp of float relative error, 6e-8. */
    th_measure_le("front_diffuse vs analytic Lambert, max rel error", worst, 1.2e-7);
    dr_image_destroy(r);
}

static void test_absorption_chord(void)
{
    v3 light = unit(mk(0.3, 0.2, 1)); /* from behind the camera's view: back points lit */
    make_scene("{\"front_diffuse\": false, \"front_specular\": false, \"back_diffuse\": true,"
               " \"back_specular\": false, \"light_refraction\": false, \"fresnel\": false,"
               " \"absorption\": true, \"env_reflection\": false, \"env_refraction\": false}",
               light, ortho_camera);
    dr_image *r = rt_render(scene_json, 2, DR_RENDER_SILHOUETTE_SCENE);
    const float *bd = rt_channel(r, "back_diffuse.R");
    double worst = 0;
    int lit = 0;
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double x, y, chord;
            v3 nf, nb;
            pixel_xy(i, j, &x, &y);
            double want = 0;
            if (front_normal(x, y, &nf)) {
                back_point(nf, &nb, &chord);
                if (dot(light, nb) < 0)
                    want = exp(-chi * chord) * rho * irradiance * -dot(light, nb) / pi;
            }
            lit += want > 0;
            worst = fmax(worst, fabs((double)bd[j * W + i] - want) / fmax(1.0, want));
        }
    th_check(lit > 200, "absorption: only %d lit back points", lit);
    th_measure_le("back_diffuse with Beer along the view chord, max rel error", worst, 1e-6);
    dr_image_destroy(r);
}

static void test_refracted_back(void)
{
    v3 light = unit(mk(0.3, 0.15, -1)); /* from behind the camera: back points in shadow */
    make_scene("{\"front_diffuse\": false, \"front_specular\": false, \"back_diffuse\": true,"
               " \"back_specular\": false, \"light_refraction\": true, \"fresnel\": false,"
               " \"absorption\": false, \"env_reflection\": false, \"env_refraction\": false}",
               light, ortho_camera);
    dr_image *r = rt_render(scene_json, 2, DR_RENDER_SILHOUETTE_SCENE);
    const float *bd = rt_channel(r, "back_diffuse.B");
    double worst = 0;
    int refracted = 0, multi = 0;
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double x, y, chord;
            v3 nf, nb;
            pixel_xy(i, j, &x, &y);
            double want = 0;
            if (front_normal(x, y, &nf)) {
                back_point(nf, &nb, &chord);
                if (dot(light, nb) < 0) {
                    want = rho * irradiance * -dot(light, nb) / pi;
                } else {
                    int paths;
                    double s = brute_refracted_cos_sum(light, nb, &paths);
                    want = rho * irradiance * s / pi;
                    refracted += paths > 0;
                    multi += paths > 1;
                }
            }
            worst = fmax(worst, fabs((double)bd[j * W + i] - want) / fmax(1.0, want));
        }
    printf("refracted-light pixels: %d (with 2+ paths: %d)\n", refracted, multi);
    th_check(refracted > 20 && multi > 0, "too few refracted-light pixels to test (%d, %d)",
             refracted, multi);
    th_measure_le("back_diffuse by refracted light vs brute force, max rel error", worst, 1e-6);
    dr_image_destroy(r);
}

/* 1 spp on pixel centres: A = 1 exactly where the analytic test says. */
static void test_coverage(void)
{
    v3 light = unit(mk(-1, -1, -1));
    static const char *const effects = "{\"front_diffuse\": true}";
    /* Orthographic: the disk. */
    make_scene(effects, light, ortho_camera);
    for (int s = 0; s < 2; s++) {
        dr_image *r = rt_render(scene_json, 1, s ? DR_RENDER_SILHOUETTE_HEMISPHERE
                                                           : DR_RENDER_SILHOUETTE_EXACT);
        const float *a = rt_channel(r, "A");
        int wrong = 0;
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++) {
                double x, y;
                pixel_xy(i, j, &x, &y);
                int in = (x - cx) * (x - cx) + (y - cy) * (y - cy) < radius * radius;
                wrong += (a[j * W + i] == 1.0f) != in;
            }
        printf("ortho coverage (%s): %d pixels differ from the disk\n", s ? "hemisphere" : "exact",
               wrong);
        th_check(wrong == 0, "ortho coverage differs in %d pixels", wrong);
        dr_image_destroy(r);
    }
    /* Perspective, sphere off axis: the cone of the tangent circle. */
    static const char persp[] =
        "{\"type\": \"perspective\", \"position\": [1.5, 0.8, 6], \"look_at\": [2.2, 1.1, 0],"
        " \"up\": [0, 1, 0], \"fov_y_degrees\": 50, \"near\": 0.5, \"far\": 30,"
        " \"width\": 40, \"height\": 40}";
    make_scene(effects, light, persp);
    v3 eye = mk(1.5, 0.8, 6), f = unit(mk(0.7, 0.3, -6));
    v3 s_ax = unit(mk(-f.z, 0, f.x)); /* f × up, up = y */
    v3 u_ax = mk(s_ax.y * f.z - s_ax.z * f.y, s_ax.z * f.x - s_ax.x * f.z, s_ax.x * f.y - s_ax.y * f.x);
    double th = tan(50.0 * pi / 360.0);
    v3 c = mk(cx, cy, 0);
    for (int s = 0; s < 2; s++) {
        dr_image *r = rt_render(scene_json, 1, s ? DR_RENDER_SILHOUETTE_HEMISPHERE
                                                           : DR_RENDER_SILHOUETTE_EXACT);
        const float *a = rt_channel(r, "A");
        int wrong = 0, inside = 0;
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++) {
                double xn = 2 * (i + 0.5) / W - 1, yn = 1 - 2 * (j + 0.5) / H;
                v3 d = unit(add(add(scl(s_ax, xn * th), scl(u_ax, yn * th)), f));
                v3 oc = add(c, scl(eye, -1));
                double along = dot(oc, d);
                int in = along > 0 && dot(oc, oc) - along * along < radius * radius;
                inside += in;
                wrong += (a[j * W + i] == 1.0f) != in;
            }
        printf("perspective coverage (%s): %d of %d covered pixels, %d differ from the cone\n",
               s ? "hemisphere" : "exact", inside, W * H, wrong);
        th_check(inside > 50 && wrong == 0, "perspective coverage differs in %d pixels", wrong);
        dr_image_destroy(r);
    }
}

int main(void)
{
    test_front_diffuse();
    test_absorption_chord();
    test_refracted_back();
    test_coverage();
    return th_finish("render_analytic");
}
