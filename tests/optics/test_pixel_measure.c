/* test_pixel_measure.c — the pinhole camera's pixel solid angle
 * (docs/model.md §13 "Camera-space measure") against references of its own:
 *
 *  1. random rectangles of the image plane at unit distance (sizes 10⁻⁶ …
 *     1, anywhere up to 3 focal lengths off axis) against a long-double
 *     Gauss–Legendre integral of cos³ θ = (1 + a² + b²)^(−3/2);
 *  2. closed forms: a cube face seen from the cube's centre is 4π/6, and
 *     the square [−X, X]² tends to the hemisphere 2π as 4 atan(X² /
 *     sqrt(1 + 2X²));
 *  3. additivity: the pixels of an OpenGL image (gluPerspective's P[0][0],
 *     P[1][1]) sum to the solid angle of the whole image;
 *  4. the small-pixel form cos³ θ · area, to second order: the difference
 *     is (Δa² f_aa + Δb² f_bb) / 24 · area (the midpoint rule's term), f =
 *     cos³ θ, to fourth order.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"

typedef long double ld;
static const double pi = 3.14159265358979323846;

enum { GL = 20 };
static ld gl_x[GL], gl_w[GL];

static void gl_init(void)
{
    const ld pl = 3.1415926535897932384626433832795029L;
    for (int i = 0; i < GL; i++) {
        ld x = cosl(pl * (i + 0.75L) / (GL + 0.5L)), dp = 1;
        for (int it = 0; it < 100; it++) {
            ld p0 = 1, p1 = x;
            for (int j = 2; j <= GL; j++) {
                ld p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = GL * (x * p1 - p0) / (x * x - 1);
            ld dx = p1 / dp;
            x -= dx;
            if (fabsl(dx) < 1e-19L)
                break;
        }
        gl_x[i] = (1 - x) / 2;
        gl_w[i] = 1 / ((1 - x * x) * dp * dp);
    }
}

static ld f_ld(ld a, ld b)
{
    ld rho = 1 + a * a + b * b;
    return 1 / (rho * sqrtl(rho));
}

/* ∫∫ cos³ θ over the rectangle, panels × panels Gauss–Legendre panels. */
static ld reference(double a0, double b0, double a1, double b1, int panels)
{
    ld sum = 0, da = ((ld)a1 - a0) / panels, db = ((ld)b1 - b0) / panels;
    for (int pa = 0; pa < panels; pa++)
        for (int pb = 0; pb < panels; pb++)
            for (int i = 0; i < GL; i++)
                for (int j = 0; j < GL; j++) {
                    ld a = a0 + da * (pa + gl_x[i]), b = b0 + db * (pb + gl_x[j]);
                    sum += gl_w[i] * gl_w[j] * f_ld(a, b);
                }
    return sum * da * db;
}

static void test_random(void)
{
    double worst = 0, worst_density = 0;
    for (int i = 0; i < 400; i++) {
        th_rng rng = th_rng_seeded(0x91C5E100ull + (unsigned long long)i);
        double a0 = -3 + 6 * th_uniform(&rng), b0 = -3 + 6 * th_uniform(&rng);
        double wa = pow(10.0, -6 * th_uniform(&rng)), wb = wa * (0.5 + th_uniform(&rng));
        double got = dr_pinhole_pixel_solid_angle(a0, b0, a0 + wa, b0 + wb);
        ld want = reference(a0, b0, a0 + wa, b0 + wb, wa > 0.1 ? 8 : 1);
        double rel = (double)fabsl((got - want) / want);
        if (!th_check(rel <= 64 * DBL_EPSILON, "rectangle %d (seed %llu): %.17g vs %.17Lg (rel %.3g)",
                      i, 0x91C5E100ull + (unsigned long long)i, got, want, rel))
            continue;
        worst = fmax(worst, rel);
        double dens = dr_pinhole_solid_angle_per_area(a0, b0);
        worst_density = fmax(worst_density, (double)fabsl((dens - f_ld(a0, b0)) / f_ld(a0, b0)));
    }
    th_measure_le("pixel solid angle vs long-double quadrature (relative, 400 rectangles)", worst,
                  64 * DBL_EPSILON);
    th_measure_le("cos^3 theta per area vs long double (relative)", worst_density, 8 * DBL_EPSILON);
}

static void test_closed_forms(void)
{
    double face = dr_pinhole_pixel_solid_angle(-1, -1, 1, 1);
    th_measure_le("cube face [-1,1]^2: |omega - 4 pi / 6| / (4 pi / 6)",
                  fabs(face - 4 * pi / 6) / (4 * pi / 6), 8 * DBL_EPSILON);
    double worst = 0;
    for (double x = 10; x <= 1e8; x *= 10) {
        double got = dr_pinhole_pixel_solid_angle(-x, -x, x, x);
        double want = 4 * atan(x * x / sqrt(1 + 2 * x * x));
        worst = fmax(worst, fabs(got - want) / want);
    }
    th_measure_le("square [-X,X]^2, X = 10 ... 1e8: vs 4 atan(X^2 / sqrt(1 + 2X^2))", worst,
                  8 * DBL_EPSILON);
}

static void test_additivity(void)
{
    /* gluPerspective(60°, 4:3): P[1][1] = cot(30°), P[0][0] = P[1][1] / aspect. */
    const int width = 64, height = 48;
    double p11 = 1 / tan(pi / 6), p00 = p11 * height / width;
    ld sum = 0;
    for (int j = 0; j < height; j++)
        for (int i = 0; i < width; i++) {
            double a0 = (2.0 * i / width - 1) / p00, a1 = (2.0 * (i + 1) / width - 1) / p00;
            double b0 = (1 - 2.0 * (j + 1) / height) / p11, b1 = (1 - 2.0 * j / height) / p11;
            sum += dr_pinhole_pixel_solid_angle(a0, b0, a1, b1);
        }
    double whole = dr_pinhole_pixel_solid_angle(-1 / p00, -1 / p11, 1 / p00, 1 / p11);
    th_measure_le("64x48 pixels of a 60 deg image: |sum - whole| / whole",
                  (double)fabsl((sum - whole) / whole), 1e-13);
}

static void test_small_pixel(void)
{
    double worst = 0;
    for (int i = 0; i < 200; i++) {
        th_rng rng = th_rng_seeded(0x5A11F00Dull + (unsigned long long)i);
        double a = -2 + 4 * th_uniform(&rng), b = -2 + 4 * th_uniform(&rng);
        double h = pow(10.0, -1 - 2 * th_uniform(&rng)), g = h * (0.5 + th_uniform(&rng));
        double omega = dr_pinhole_pixel_solid_angle(a - h / 2, b - g / 2, a + h / 2, b + g / 2);
        double f = dr_pinhole_solid_angle_per_area(a, b), rho = 1 + a * a + b * b;
        double faa = f * (15 * a * a - 3 * rho) / (rho * rho);
        double fbb = f * (15 * b * b - 3 * rho) / (rho * rho);
        double second = f * h * g + (h * h * faa + g * g * fbb) / 24 * h * g;
        /* The next term is Δ⁴ f'''' / 1920 (and the mixed Δa²Δb² f_aabb /
         * 576); |f''''| ≤ 105 f on this range, so ≤ Δ⁴ f h g / 4. */
        double rest = fabs(omega - second) / (f * h * g);
        double d4 = fmax(h, g) * fmax(h, g);
        worst = fmax(worst, rest / (d4 * d4 / 4 + 64 * DBL_EPSILON));
    }
    th_measure_le("pixel solid angle - cos^3 area (1 + 2nd order): remainder / Delta^4 bound",
                  worst, 1);
}

int main(void)
{
    gl_init();
    test_random();
    test_closed_forms();
    test_additivity();
    test_small_pixel();
    return th_finish("optics_pixel_measure");
}
