/* connection_ref.h — the dense-scan reference of the connection tests: every
 * light path from a directional light (direction (1, 0) of the plane)
 * through the unit circle to a point or a direction, found in long double
 * from the traced rays of sphere_trace_ref.h alone.
 *
 * The miss h(φ) (point x: the signed distance o × (x − E) from x to the
 * exit line; direction w: o × w, the sine of the angle from w) is sampled
 * on a grid in the incidence angle φ, dense toward grazing (φ =
 * (π/2) sin(πu/2), u uniform) and around φ = 0 (where the cusps of the
 * axial foci lie). A pair of roots can lie between two samples only around
 * an extremum of h; every local extremum of the samples is therefore
 * refined (golden section, long double) and inserted, and the sign changes
 * of the refined sequence are bisected to the precision of long double.
 * A root counts when x is ahead of the exit point (o · (x − E) > 0; o · w
 * > 0). This misses only pairs of roots closer than the grid step on both
 * sides of one sample extremum, which a cusp can make: the tests keep their
 * points off the axial foci by more than the fine grid resolves.
 */
#ifndef DROPREF_TEST_CONNECTION_REF_H
#define DROPREF_TEST_CONNECTION_REF_H

#include <stdlib.h>

#include "sphere_trace_ref.h"

enum { REF_COARSE = 6000, REF_FINE = 800, REF_MAX_ROOTS = 32 };
#define REF_FINE_HALF_WIDTH 0.02L
#define REF_HALF_PI 1.5707963267948966192313216916397514L
#define REF_PI 3.1415926535897932384626433832795029L

typedef struct ref_target {
    int direction; /* 1: the direction w = (x1, x2) (unit); 0: the point */
    ld x1, x2;
} ref_target;

typedef struct ref_root {
    ld phi;
    ld slope; /* dh/dφ at the root (central differences) */
    ld curve; /* d²h/dφ² at the root */
} ref_root;

static ld ref_miss(ld n, int k, const ref_target *t, ld phi, int *ahead)
{
    lv e, o;
    if (!ref_trace(n, k, phi, &e, &o)) {
        *ahead = 0;
        return 0; /* defensive: a sphere path always leaves */
    }
    lv w = lv_make(t->x1, t->x2);
    lv r = t->direction ? w : lv_add(w, lv_scale(e, -1));
    *ahead = lv_dot(o, r) > 0;
    return lv_cross(o, r);
}

static ld ref_h(ld n, int k, const ref_target *t, ld phi)
{
    int ahead;
    return ref_miss(n, k, t, phi, &ahead);
}

/* dh/dφ, fourth-order central differences (one-sided near grazing). */
static ld ref_slope(ld n, int k, const ref_target *t, ld phi)
{
    ld h = 1e-6L;
    if (phi + 2 * h > REF_HALF_PI)
        phi = REF_HALF_PI - 2 * h;
    if (phi - 2 * h < -REF_HALF_PI)
        phi = -REF_HALF_PI + 2 * h;
    ld a = ref_h(n, k, t, phi + h) - ref_h(n, k, t, phi - h);
    ld b = ref_h(n, k, t, phi + 2 * h) - ref_h(n, k, t, phi - 2 * h);
    return (8 * a - b) / (12 * h);
}

/* d²h/dφ² (second central difference of the slope). */
static ld ref_curve(ld n, int k, const ref_target *t, ld phi)
{
    ld h = 1e-4L;
    if (phi + h > REF_HALF_PI - 2e-6L)
        phi = REF_HALF_PI - 2e-6L - h;
    if (phi - h < -REF_HALF_PI + 2e-6L)
        phi = -REF_HALF_PI + 2e-6L + h;
    return (ref_slope(n, k, t, phi + h) - ref_slope(n, k, t, phi - h)) / (2 * h);
}

typedef struct ref_sample {
    ld phi, h;
} ref_sample;

static int ref_sample_order(const void *a, const void *b)
{
    ld x = ((const ref_sample *)a)->phi, y = ((const ref_sample *)b)->phi;
    return (x > y) - (x < y);
}

/* The extremum of h on [a, c] (sigma = +1: a maximum, −1: a minimum). */
static ref_sample ref_extremum(ld n, int k, const ref_target *t, ld a, ld c, int sigma)
{
    const ld g = 0.6180339887498948482L;
    ld x1 = c - g * (c - a), x2 = a + g * (c - a);
    ld f1 = sigma * ref_h(n, k, t, x1), f2 = sigma * ref_h(n, k, t, x2);
    for (int it = 0; it < 90; it++) {
        if (f1 > f2) {
            c = x2, x2 = x1, f2 = f1;
            x1 = c - g * (c - a);
            f1 = sigma * ref_h(n, k, t, x1);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + g * (c - a);
            f2 = sigma * ref_h(n, k, t, x2);
        }
    }
    ref_sample s = {f1 > f2 ? x1 : x2, sigma * (f1 > f2 ? f1 : f2)};
    return s;
}

/* The grid (sorted), built once. */
static int ref_grid(ld *phi)
{
    int count = 0;
    for (int i = 0; i <= REF_COARSE; i++) {
        ld u = -1 + 2 * (ld)i / REF_COARSE;
        phi[count++] = REF_HALF_PI * sinl(REF_HALF_PI * u);
    }
    for (int i = 0; i <= REF_FINE; i++)
        phi[count++] = -REF_FINE_HALF_WIDTH + 2 * REF_FINE_HALF_WIDTH * i / REF_FINE;
    phi[0] = -REF_HALF_PI, phi[REF_COARSE] = REF_HALF_PI;
    ref_sample *s = malloc((size_t)count * sizeof *s);
    for (int i = 0; i < count; i++)
        s[i].phi = phi[i], s[i].h = 0;
    qsort(s, (size_t)count, sizeof *s, ref_sample_order);
    for (int i = 0; i < count; i++)
        phi[i] = s[i].phi;
    free(s);
    return count;
}

/* Every root, ascending; returns the count (at most max). */
static int ref_roots(ld n, int k, const ref_target *t, ref_root *out, int max)
{
    enum { GRID = REF_COARSE + REF_FINE + 2 };
    static ld grid[GRID];
    static int grid_count;
    static ref_sample seq[2 * GRID];
    if (!grid_count)
        grid_count = ref_grid(grid);
    int count = 0;
    for (int i = 0; i < grid_count; i++) {
        seq[count].phi = grid[i];
        seq[count].h = ref_h(n, k, t, grid[i]);
        count++;
    }
    int samples = count;
    for (int i = 1; i + 1 < samples; i++) {
        ld l = seq[i].h - seq[i - 1].h, r = seq[i + 1].h - seq[i].h;
        if ((l > 0 && r < 0) || (l < 0 && r > 0))
            seq[count++] = ref_extremum(n, k, t, seq[i - 1].phi, seq[i + 1].phi, l > 0 ? 1 : -1);
    }
    qsort(seq, (size_t)count, sizeof *seq, ref_sample_order);
    int roots = 0;
    for (int i = 0; i + 1 < count && roots < max; i++) {
        ld a = seq[i].phi, b = seq[i + 1].phi, ha = seq[i].h, hb = seq[i + 1].h;
        ld root;
        if (ha == 0)
            root = a;
        else if ((ha < 0) != (hb < 0) && hb != 0) {
            for (int it = 0; it < 100; it++) {
                ld m = 0.5L * (a + b), hm = ref_h(n, k, t, m);
                if ((hm < 0) == (ha < 0))
                    a = m, ha = hm;
                else
                    b = m;
            }
            root = 0.5L * (a + b);
        } else
            continue;
        int ahead;
        (void)ref_miss(n, k, t, root, &ahead);
        if (!ahead)
            continue;
        if (roots > 0 && fabsl(root - out[roots - 1].phi) < 1e-17L)
            continue;
        out[roots].phi = root;
        out[roots].slope = ref_slope(n, k, t, root);
        out[roots].curve = ref_curve(n, k, t, root);
        roots++;
    }
    if (count > 0 && seq[count - 1].h == 0 && roots < max) {
        int ahead;
        (void)ref_miss(n, k, t, seq[count - 1].phi, &ahead);
        if (ahead) {
            out[roots].phi = seq[count - 1].phi;
            out[roots].slope = ref_slope(n, k, t, seq[count - 1].phi);
            out[roots].curve = ref_curve(n, k, t, seq[count - 1].phi);
            roots++;
        }
    }
    return roots;
}

#endif
