/* pixel_measure.c — model.md §13 "Camera-space measure": the solid angle
 * a pinhole camera's pixel covers, for splatting connections to the eye.
 *
 * A point (a, b) of the image plane at unit distance (view coordinates
 * (a, b, −1): a = x_ndc / P[0][0], b = y_ndc / P[1][1]) is seen in the
 * direction of (a, b, −1), at cos θ = 1 / sqrt(1 + a² + b²) from the axis
 * and at distance 1 / cos θ; an area dA there subtends dω = cos³ θ dA.
 * The exact solid angle of a rectangle is that of its two triangles, each
 * from the Van Oosterom–Strackee formula
 *
 *     tan(Ω / 2) = r1 · (r2 × r3) / (|r1||r2||r3| + (r1·r2)|r3| + (r1·r3)|r2| + (r2·r3)|r1|),
 *
 * whose numerator is exactly ±Δa Δb for corners (a, b, 1) of an axis-aligned
 * rectangle: no cancellation however small the pixel (the corner form
 * Σ ± atan(a b / sqrt(1 + a² + b²)) loses the pixel's relative size). Its
 * denominator cancels instead as a triangle approaches a hemisphere, so
 * rectangles of more than about 0.1 sr (never a pixel) take the corner form,
 * whose four terms (each at most π/2) are then within a factor 2π/0.1 of
 * the result.
 */
#include <math.h>

#include "dropref/dr_optics.h"

double dr_pinhole_solid_angle_per_area(double a, double b)
{
    double rho = 1.0 + a * a + b * b;
    return 1.0 / (rho * sqrt(rho));
}

/* 2 atan2(|Δa Δb|, D) for the triangle of the three corners. */
static double triangle(double area2, double a1, double b1, double a2, double b2, double a3,
                       double b3)
{
    double l1 = sqrt(1.0 + a1 * a1 + b1 * b1), l2 = sqrt(1.0 + a2 * a2 + b2 * b2),
           l3 = sqrt(1.0 + a3 * a3 + b3 * b3);
    double d12 = 1.0 + a1 * a2 + b1 * b2, d13 = 1.0 + a1 * a3 + b1 * b3,
           d23 = 1.0 + a2 * a3 + b2 * b3;
    double den = l1 * l2 * l3 + d12 * l3 + d13 * l2 + d23 * l1;
    return 2.0 * atan2(area2, den);
}

/* The signed solid angle of [0, a] × [0, b]. */
static double corner(double a, double b) { return atan(a * b / sqrt(1.0 + a * a + b * b)); }

double dr_pinhole_pixel_solid_angle(double a0, double b0, double a1, double b1)
{
    double area = fabs((a1 - a0) * (b1 - b0));
    if (area * dr_pinhole_solid_angle_per_area(0.5 * (a0 + a1), 0.5 * (b0 + b1)) > 0.1)
        return fabs(corner(a1, b1) - corner(a0, b1) - corner(a1, b0) + corner(a0, b0));
    return triangle(area, a0, b0, a1, b0, a1, b1) + triangle(area, a0, b0, a1, b1, a0, b1);
}
