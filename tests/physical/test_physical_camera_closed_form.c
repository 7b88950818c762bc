/* test_physical_camera_closed_form.c — the camera connections (docs/model.md
 * §13 "Camera connections") against the closed form of scattering by one
 * sphere, evaluated here in long double from Snell's law and the Fresnel
 * equations alone.
 *
 * A parallel beam of irradiance E on a sphere of radius r scatters into the
 * direction at the angle Θ from its propagation with the intensity
 *
 *     I_p(Θ) = E r² Σ_branches ε_p sin θi cos θi / (sin Θ |dD_p/dθi|)
 *
 * per order p (p = 0 reflected, D_0 = π − 2θi; p ≥ 1 chords, D_p = 2θi −
 * 2pθt + (p − 1)π, Θ ≡ ±D_p mod 2π), ε_0 = R, ε_p = (1 − R)² R^(p−1) τ^p,
 * τ = exp(−χ 2r cos θt), R the unpolarised reflectance. 225 droplets of
 * 0.2 px under the light, a black environment, nothing else: each droplet
 * brings the eye at distance d the irradiance I_p(Θ_d)/d² per order, so per
 * droplet the pixels around its image, times their solid angle A cos³ θ,
 * must hold it in the layer of its order (reflected, transmitted,
 * internal_1, internal_2plus with connection_orders = 3), and nothing may
 * land elsewhere. Pinhole and orthographic (there Σ value · A_w = I_p(Θ)),
 * a delta light at 1 spp and the sun's 0.2665° disc at 4 spp, in two views:
 * the light 55° off the view (reflection, transmission) and 162° (behind
 * the camera: reflection, the primary and secondary bows' sides).
 *
 * Tolerance per droplet and order, derived: the far field — the eye at d
 * radii, not at infinity: J d²/F − 1 = c1/d + O(d⁻²), c1 of docs/model.md
 * §13 from this test's own α', α'', and the root moves by sin φ/(d α'),
 * ε with it (3 (|c1| + |d ln ε/dφ| |sin φ/α'|) r/d, the factor 3 for the
 * remainder); the image's solid angle at the glint against at the droplet's
 * centre (3 tan θ sin(r/d), cos³ θ varies by 3 tan θ per radian); float
 * storage (10⁻⁶); for the disc, every sample is the intensity at some Θ
 * within θs of Θ_d, so the estimate lies within the spread of I_p over
 * [Θ_d − θs, Θ_d + θs] (its max − min on 17 points, × 1.5). Pixel sampling,
 * the other MIS strategy, finds these glints with a probability below 10⁻²
 * per image and then adds t²/(1 + t²) ≈ 10⁻¹⁴ of a sample: below all that.
 *
 * Control: the same check on the images without camera connections (the
 * code before them) must fail: the glints are missing entirely.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physical_test_util.h"

enum { W = 160, H = 160, GRID = 15, DROPS = GRID * GRID, ORDERS = 4 };
typedef long double ld;
static const ld PI = 3.141592653589793238462643383279502884L;
static const double n_liquid = 1.33, fov_deg = 30.0, ortho_h = 2.0;
static const double chi[3] = {4.0, 12.0, 30.0}, E[3] = {2.0, 3.0, 5.0};
static const char *const layer[ORDERS] = {"reflected", "transmitted", "internal_1",
                                          "internal_2plus"};

typedef struct drop {
    double c[3], r, px, py; /* centre, radius, image point of the centre */
} drop;
static drop drops[DROPS];
static double light[3];

/* --- the closed form ------------------------------------------------- */

static ld reflectance(ld ci)
{
    ld st = sqrtl(1 - ci * ci) / n_liquid, ct = sqrtl(1 - st * st);
    ld rs = (ci - n_liquid * ct) / (ci + n_liquid * ct);
    ld rp = (n_liquid * ci - ct) / (n_liquid * ci + ct);
    return 0.5L * (rs * rs + rp * rp);
}

static ld theta_t(ld ti) { return asinl(sinl(ti) / n_liquid); }

/* D_p(θi) and dD_p/dθi. */
static ld deviation(int p, ld ti) { return p == 0 ? PI - 2 * ti : 2 * ti - 2 * p * theta_t(ti) + (p - 1) * PI; }
static ld deviation_d(int p, ld ti)
{
    if (p == 0)
        return -2;
    ld tt = theta_t(ti);
    return 2 - 2 * p * cosl(ti) / (n_liquid * cosl(tt));
}

/* ε_p for channel ch. */
static ld epsilon(int p, ld ti, double r, int ch)
{
    ld R = reflectance(cosl(ti));
    if (p == 0)
        return R;
    ld tau = expl(-(ld)chi[ch] * 2 * r * cosl(theta_t(ti)));
    return (1 - R) * (1 - R) * powl(R, p - 1) * powl(tau, p);
}

/* The bow of order p ≥ 2: Θ where dD_p/dθi = 2 − 2p cos θi / (n cos θt)
 * vanishes (it rises from 2 − 2p/n < 0 at θi = 0 to 2 at grazing). */
static ld bow(int p)
{
    ld lo = 1e-6L, hi = PI / 2 - 1e-9L;
    for (int it = 0; it < 200; it++) {
        ld mid = 0.5L * (lo + hi);
        if (deviation_d(p, mid) < 0)
            lo = mid;
        else
            hi = mid;
    }
    return acosl(cosl(deviation(p, 0.5L * (lo + hi))));
}

/* The roots θi ∈ (0, π/2) of cos D_p(θi) = cos Θ, i.e. D_p ≡ ±Θ mod 2π:
 * D_p is monotonic on [0, π/2] (p ≤ 1) or on either side of its bow
 * (p ≥ 2), so each target ±Θ + 2πm inside a piece's range is one root,
 * found by bisection. Returns their count. */
static int roots(int p, ld theta, ld *out, int cap)
{
    ld split[3] = {1e-12L, PI / 2 - 1e-12L, 0};
    int pieces = 1;
    if (p >= 2) {
        ld lo = 1e-6L, hi = PI / 2 - 1e-9L;
        for (int it = 0; it < 200; it++) {
            ld mid = 0.5L * (lo + hi);
            if (deviation_d(p, mid) < 0)
                lo = mid;
            else
                hi = mid;
        }
        split[2] = split[1];
        split[1] = 0.5L * (lo + hi);
        pieces = 2;
    }
    int count = 0;
    for (int q = 0; q < pieces; q++) {
        ld a = split[q], b = split[q + 1], da = deviation(p, a), db = deviation(p, b);
        for (int m = -2; m <= 3; m++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                ld target = sgn * theta + 2 * PI * m;
                if (!((target - da) * (target - db) < 0) || count >= cap)
                    continue;
                ld lo = a, hi = b;
                for (int it = 0; it < 90; it++) {
                    ld mid = 0.5L * (lo + hi);
                    if ((deviation(p, mid) - target) * (da - target) > 0)
                        lo = mid;
                    else
                        hi = mid;
                }
                out[count++] = 0.5L * (lo + hi);
            }
    }
    return count;
}

/* The far-field term c1 (docs/model.md §13) at a root, α = D here. */
static ld far_c1(int p, ld phi)
{
    ld h = 1e-7L;
    ld a1 = deviation_d(p, phi), a2 = (deviation_d(p, phi + h) - deviation_d(p, phi - h)) / (2 * h);
    return -(2 * cosl(phi) - sinl(phi) * sinl(phi) / cosl(phi)) / a1 + sinl(phi) * a2 / (a1 * a1);
}

/* I_p(Θ)/E per channel for a droplet of radius r, and Σ over the roots of
 * I_root · (|c1_root| + |d ln ε/dθi| |sin θi / D'|): the far-field terms'
 * scale — the density's c1, and the root's shift δ = −sin φ / (d α') at
 * distance d (docs/model.md §13), which moves ε with it. */
static void intensity(int p, ld theta, double r, ld out[3], ld c1_weighted[3])
{
    ld t[16];
    int n = roots(p, theta, t, 16);
    for (int ch = 0; ch < 3; ch++)
        out[ch] = c1_weighted[ch] = 0;
    for (int k = 0; k < n; k++) {
        ld slope = fabsl(deviation_d(p, t[k]));
        ld c1 = fabsl(far_c1(p, t[k])), shift = fabsl(sinl(t[k]) / slope), h = 1e-7L;
        for (int ch = 0; ch < 3; ch++) {
            ld e = epsilon(p, t[k], r, ch);
            ld de = (epsilon(p, t[k] + h, r, ch) - epsilon(p, t[k] - h, r, ch)) / (2 * h);
            ld i = (ld)r * r * e * sinl(t[k]) * cosl(t[k]) / (sinl(theta) * slope);
            out[ch] += i;
            c1_weighted[ch] += i * (c1 + (e > 0 ? fabsl(de / e) * shift : 0));
        }
    }
}

/* --- the scenes ------------------------------------------------------ */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Droplet k at depth step `step` (pinhole: depth 8 + step/2, radius 0.2 px
 * across the line of sight; orthographic: z = −1 − step/2). */
static void set_depth(drop *d, int ortho, int step)
{
    double pix = 2.0 * tan(fov_deg * PI / 360.0) / H; /* unit image plane per pixel */
    double a = d->px - W / 2.0, b = H / 2.0 - d->py;
    if (ortho) {
        double wpix = ortho_h / H;
        d->c[0] = a * wpix;
        d->c[1] = b * wpix;
        d->c[2] = -1.0 - step / 2.0;
        d->r = 0.2 * wpix;
    } else {
        double depth = 8.0 + step / 2.0;
        d->c[0] = a * pix * depth;
        d->c[1] = b * pix * depth;
        d->c[2] = -depth;
        d->r = 0.2 * pix * sqrt(dot3(d->c, d->c));
    }
}

/* The droplet whose leg (0: toward the light, 1: toward the eye) from
 * droplet a passes within twice their radii of it; −1 if none. */
static int leg_blocker(int a, int leg, int ortho)
{
    double dir[3];
    const double *c = drops[a].c;
    if (leg == 0) {
        for (int k = 0; k < 3; k++)
            dir[k] = -light[k];
    } else if (ortho) {
        dir[0] = dir[1] = 0;
        dir[2] = 1;
    } else {
        double len = sqrt(dot3(c, c));
        for (int k = 0; k < 3; k++)
            dir[k] = -c[k] / len;
    }
    for (int b = 0; b < DROPS; b++) {
        if (b == a)
            continue;
        double v[3] = {drops[b].c[0] - c[0], drops[b].c[1] - c[1], drops[b].c[2] - c[2]};
        double t = dot3(v, dir), q = dot3(v, v) - t * t;
        double reach = 2.0 * (drops[a].r + drops[b].r);
        if (t > 0 && q < reach * reach)
            return b;
    }
    return -1;
}

/* 225 droplets on a grid over `extent` pixels around the centre, at depths
 * that leave every leg to the light and to the eye clear of the others
 * (the closed form is one droplet alone): a droplet whose leg passes another
 * steps back until none does. */
static void place(int ortho, double extent)
{
    for (int j = 0; j < GRID; j++)
        for (int i = 0; i < GRID; i++) {
            drop *d = &drops[j * GRID + i];
            d->px = W / 2.0 + extent * ((i + 0.5) / GRID - 0.5) + 0.137 * ((i * 7 + j * 3) % 5);
            d->py = H / 2.0 + extent * ((j + 0.5) / GRID - 0.5) + 0.113 * ((i * 3 + j * 5) % 7);
            set_depth(d, ortho, (i * 5 + j * 11) % 9);
        }
    for (int round = 0; round < 20; round++) {
        int moved = 0;
        for (int a = 0; a < DROPS; a++)
            for (int leg = 0; leg < 2; leg++) {
                int b = leg_blocker(a, leg, ortho);
                if (b >= 0) {
                    set_depth(&drops[b], ortho, 9 + (round * 7 + b) % 9);
                    moved++;
                }
            }
        if (!moved)
            return;
    }
    printf("FAIL: set-up: no placement leaves every leg clear\n");
    exit(EXIT_FAILURE);
}

static char *scene_json(int ortho, double radius_deg)
{
    size_t cap = 64 * DROPS + 4096, len = 0;
    char *s = malloc(cap);
    if (!s)
        exit(EXIT_FAILURE);
    if (ortho)
        len += (size_t)snprintf(s + len, cap - len,
                                "{\"format\": \"dropref-scene/1\", \"camera\": {\"type\": \"orthographic\", "
                                "\"position\": [0, 0, 0], \"look_at\": [0, 0, -1], \"up\": [0, 1, 0], "
                                "\"ortho_height\": %.17g, \"near\": 0.1, \"far\": 100, \"width\": %d, \"height\": %d},\n",
                                ortho_h, W, H);
    else
        len += (size_t)snprintf(s + len, cap - len,
                                "{\"format\": \"dropref-scene/1\", \"camera\": {\"type\": \"perspective\", "
                                "\"position\": [0, 0, 0], \"look_at\": [0, 0, -1], \"up\": [0, 1, 0], "
                                "\"fov_y_degrees\": %.17g, \"near\": 0.1, \"far\": 100, \"width\": %d, \"height\": %d},\n",
                                fov_deg, W, H);
    len += (size_t)snprintf(s + len, cap - len,
                            " \"liquid\": {\"n\": %.17g, \"absorption\": [%.17g, %.17g, %.17g]},\n"
                            " \"light\": {\"direction\": [%.17g, %.17g, %.17g], \"intensity\": [%.17g, %.17g, %.17g],"
                            " \"angular_radius_degrees\": %.17g},\n"
                            " \"environment\": {\"type\": \"constant\", \"color\": [0, 0, 0]},\n"
                            " \"render\": {\"spp\": 1, \"layers\": 1},\n \"droplets\": [",
                            n_liquid, chi[0], chi[1], chi[2], light[0], light[1], light[2], E[0], E[1],
                            E[2], radius_deg);
    for (int k = 0; k < DROPS; k++)
        len += (size_t)snprintf(s + len, cap - len, "%s[%.17g, %.17g, %.17g, %.17g]", k ? ", " : "",
                                drops[k].c[0], drops[k].c[1], drops[k].c[2], drops[k].r);
    snprintf(s + len, cap - len, "]}\n");
    return s;
}

/* --- the check ------------------------------------------------------- */

/* What each droplet must bring per order and channel (the eye's irradiance,
 * or the intensity for the orthographic camera) and its tolerance. */
static double expect[ORDERS][DROPS][3], tolerance[ORDERS][DROPS][3], cos3[DROPS];

static void expectations(int ortho, double radius_deg, int orders)
{
    double ts = radius_deg * PI / 180.0;
    /* E for the delta; L Ω of the disc (every sample's weight). */
    double scale = ts > 0 ? 2.0 * PI * (1.0 - cos(ts)) / (PI * sin(ts) * sin(ts)) : 1.0;
    ld bows[2] = {bow(2), bow(3)};
    for (int k = 0; k < DROPS; k++) {
        const drop *d = &drops[k];
        double w[3] = {-d->c[0], -d->c[1], -d->c[2]}, dist = sqrt(dot3(w, w));
        for (int q = 0; q < 3; q++)
            w[q] = ortho ? (q == 2) : w[q] / dist;
        double cos_t = ortho ? 1.0 : w[2];
        cos3[k] = cos_t * cos_t * cos_t;
        ld theta = acosl(fmaxl(-1, fminl(1, (ld)dot3(light, w))));
        for (int b = 0; b < 2; b++)
            if (fabsl(theta - bows[b]) < 3 * PI / 180) {
                printf("FAIL: set-up: droplet %d at %.3Lf deg, within 3 deg of a bow (%.3Lf)\n", k,
                       theta * 180 / PI, bows[b] * 180 / PI);
                exit(EXIT_FAILURE);
            }
        double per = ortho ? 1.0 : 1.0 / (dist * dist);
        double pos = ortho ? 0.0 : 3.0 * sqrt(1 - cos_t * cos_t) / cos_t * d->r / dist;
        for (int o = 0; o < orders; o++) {
            ld want[3], c1w[3], lo[3], hi[3], tmp[3], c1s[3];
            intensity(o, theta, d->r, want, c1w);
            for (int c = 0; c < 3; c++) {
                lo[c] = hi[c] = want[c];
            }
            for (int s = 0; s <= 16 && ts > 0; s++) {
                intensity(o, theta - ts + 2 * ts * s / 16.0L, d->r, tmp, c1s);
                for (int c = 0; c < 3; c++) {
                    lo[c] = fminl(lo[c], tmp[c]);
                    hi[c] = fmaxl(hi[c], tmp[c]);
                    c1w[c] = fmaxl(c1w[c], c1s[c]);
                }
            }
            for (int c = 0; c < 3; c++) {
                double e = (double)want[c] * E[c] * scale * per;
                double t = (1e-6 + pos) * e;
                if (!ortho)
                    t += 3.0 * (double)c1w[c] * E[c] * scale * per * d->r / dist;
                t += 1.5 * (double)(hi[c] - lo[c]) * E[c] * scale * per;
                expect[o][k][c] = e;
                tolerance[o][k][c] = t;
            }
        }
    }
}

/* The worst |measured − expected| / tolerance over droplets, orders and
 * channels (> 1 fails; a value outside every droplet's pixels is +inf),
 * and the sums of G per order, measured and expected. */
static double check_image(const dr_image *img, int ortho, int orders, double sums[ORDERS][2])
{
    static const char *const ch[3] = {"R", "G", "B"};
    double pix = 2.0 * tan(fov_deg * PI / 360.0) / H;
    double area = ortho ? (ortho_h / H) * (ortho_h / H) : pix * pix;
    double worst = 0;
    memset(sums, 0, sizeof(double) * ORDERS * 2);
    static unsigned char owned[W * H];
    memset(owned, 0, sizeof owned);
    for (int k = 0; k < DROPS; k++) {
        int ci = (int)drops[k].px, cj = (int)drops[k].py;
        for (int dj = -1; dj <= 1; dj++)
            for (int di = -1; di <= 1; di++)
                owned[(cj + dj) * W + ci + di] = 1;
    }
    for (int o = 0; o < orders; o++)
        for (int c = 0; c < 3; c++) {
            char name[64];
            snprintf(name, sizeof name, "%s.%s", layer[o], ch[c]);
            const float *v = pt_channel(img, name);
            for (int p = 0; p < W * H; p++)
                if (!owned[p] && v[p] != 0.0f) {
                    printf("  %s: %g at pixel %d, outside every droplet's pixels\n", name, (double)v[p], p);
                    worst = HUGE_VAL;
                }
            for (int k = 0; k < DROPS; k++) {
                double measured = 0;
                int ci = (int)drops[k].px, cj = (int)drops[k].py;
                for (int dj = -1; dj <= 1; dj++)
                    for (int di = -1; di <= 1; di++)
                        measured += (double)v[(cj + dj) * W + ci + di];
                measured *= area * cos3[k];
                double e = expect[o][k][c], ratio = fabs(measured - e) / tolerance[o][k][c];
                if (e == 0 && measured == 0)
                    ratio = 0;
                if (ratio > worst && getenv("PT_DEBUG"))
                    printf("  worst: %s droplet %d: measured %.9g want %.9g tol %.3g\n", name, k,
                           measured, e, tolerance[o][k][c]);
                worst = fmax(worst, ratio);
                if (c == 1) {
                    sums[o][0] += measured;
                    sums[o][1] += e;
                }
            }
        }
    return worst;
}

static void run_case(const char *label, int ortho, double view_deg, double extent)
{
    double v = view_deg * PI / 180.0;
    /* The light's propagation at view_deg from the reverse view direction. */
    light[0] = 0;
    light[1] = sin(v);
    light[2] = cos(v);
    place(ortho, extent);
    for (int disc = 0; disc < 2; disc++) {
        double radius = disc ? 0.2665 : 0.0;
        int orders = disc ? 3 : 4; /* internal_2plus holds orders ≥ 3 by chance with a disc */
        expectations(ortho, radius, orders);
        char *json = scene_json(ortho, radius);
        dr_scene *scene = pt_scene(json);
        free(json);
        dr_image *img = pt_render(scene, "physical", "connection_orders=3", disc ? 4 : 1, 5, 2);
        double sums[ORDERS][2];
        double worst = check_image(img, ortho, orders, sums);
        printf("%s, %s: G channel summed over the droplets (measured / closed form):", label,
               disc ? "sun disc, 4 spp" : "delta light, 1 spp");
        for (int o = 0; o < orders; o++)
            printf(" %s %.6g / %.6g;", layer[o], sums[o][0], sums[o][1]);
        printf("\n");
        char what[160];
        snprintf(what, sizeof what, "%s %s: worst |error| / tolerance", label, disc ? "disc" : "delta");
        th_measure_le(what, worst, 1.0);
        th_measure_le("class layers vs beauty", pt_class_sum_error(img), 1e-6);
        /* Control: without camera connections the glints are missing. */
        if (!ortho) {
            dr_image *off = pt_render(scene, "physical", "connection_orders=3,no_camera_connections",
                                      disc ? 4 : 1, 5, 2);
            double w_off = check_image(off, ortho, orders, sums);
            printf("control, without camera connections: worst |error| / tolerance %.3g, "
                   "reflected %.3g of %.3g\n", w_off, sums[0][0], sums[0][1]);
            th_check(w_off > 1.0, "control: the check cannot see missing glints (%g)", w_off);
            dr_image_destroy(off);
        }
        dr_image_destroy(img);
        dr_scene_destroy(scene);
    }
}

int main(void)
{
    run_case("pinhole, light 55 deg off the view", 0, 55.0, 120.0);
    run_case("pinhole, light 162 deg off the view", 0, 162.0, 100.0);
    run_case("orthographic, 55 deg", 1, 55.0, 120.0);
    run_case("orthographic, 162 deg", 1, 162.0, 120.0);
    return th_finish("physical_camera_closed_form");
}
