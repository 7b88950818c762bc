/* gl_compare.h — comparing a GL-path image with the oracle's, for the GL
 * image and culling tests: coverage masks, the interior / silhouette band
 * split, per-layer errors and the silhouette deviation in pixels measured
 * against each droplet's exact projected outline (computed here from the
 * scene's spheres and the camera, independently of both renderers). */
#ifndef DROPREF_TESTS_GL_COMPARE_H
#define DROPREF_TESTS_GL_COMPARE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_camera.h"
#include "gl_options.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"

enum { GC_OUTLINE_POINTS = 720 };

static const char *const gc_terms[] = {"front_diffuse", "front_specular", "back_diffuse",
                                       "back_specular", "env_reflection", "env_refraction",
                                       "background"};
enum { GC_TERM_COUNT = 7 };

/* Regions of one comparison (per pixel): 1 interior, 2 silhouette band,
 * 3 background, 0 none of them. */
typedef struct gc_regions {
    int width, height;
    unsigned char *region;
    int mismatched; /* pixels covered by exactly one of the two images */
} gc_regions;

static inline int gc_covered(const float *alpha, const float *id, size_t p)
{
    return alpha[p] > 0.0f || id[p] >= 0.0f;
}

/* Interior: both cover, with the same first droplet, and no 8-neighbour
 * differs in coverage or first droplet in either image. Band: within one
 * pixel of such an edge. Background: neither covers, off the band. */
static inline gc_regions gc_split(const dr_image *oracle, const dr_image *gl)
{
    gc_regions g;
    g.width = dr_image_width(oracle);
    g.height = dr_image_height(oracle);
    size_t n = (size_t)g.width * (size_t)g.height;
    g.region = calloc(n, 1);
    g.mismatched = 0;
    const float *ao = dr_image_channel(oracle, "A"), *ag = dr_image_channel(gl, "A");
    const float *io = dr_image_channel(oracle, "id.id"), *ig = dr_image_channel(gl, "id.id");
    /* Deeper layers' outlines show in the layer count. */
    const float *lo = dr_image_channel(oracle, "layers.count"),
                *lg = dr_image_channel(gl, "layers.count");
    for (int j = 0; j < g.height; j++)
        for (int i = 0; i < g.width; i++) {
            size_t p = (size_t)j * (size_t)g.width + (size_t)i;
            int co = gc_covered(ao, io, p), cg = gc_covered(ag, ig, p);
            g.mismatched += co != cg;
            int edge = co != cg || io[p] != ig[p] || lo[p] != lg[p];
            for (int dj = -1; dj <= 1 && !edge; dj++)
                for (int di = -1; di <= 1 && !edge; di++) {
                    int x = i + di, y = j + dj;
                    if (x < 0 || y < 0 || x >= g.width || y >= g.height)
                        continue;
                    size_t q = (size_t)y * (size_t)g.width + (size_t)x;
                    edge = io[q] != io[p] || ig[q] != ig[p] || lo[q] != lo[p] || lg[q] != lg[p] ||
                           gc_covered(ao, io, q) != co || gc_covered(ag, ig, q) != cg;
                }
            g.region[p] = edge ? 2 : (co && cg) ? 1 : (!co && !cg) ? 3 : 2;
        }
    return g;
}

typedef struct gc_error {
    double max_abs, mean_abs, peak; /* peak: max |oracle| in the region */
    size_t pixels;
} gc_error;

/* Errors of the three channels prefix.R/G/B (prefix "" = beauty R, G, B). */
static inline gc_error gc_layer_error(const dr_image *oracle, const dr_image *gl,
                               const gc_regions *g, const char *prefix, int region)
{
    gc_error e = {0.0, 0.0, 0.0, 0};
    static const char *const rgb[3] = {"R", "G", "B"};
    double sum = 0.0;
    for (int c = 0; c < 3; c++) {
        char name[64];
        snprintf(name, sizeof name, "%s%s%s", prefix, prefix[0] ? "." : "", rgb[c]);
        const float *o = dr_image_channel(oracle, name), *q = dr_image_channel(gl, name);
        if (!o || !q)
            return e;
        for (size_t p = 0; p < (size_t)g->width * (size_t)g->height; p++) {
            if (g->region[p] != region)
                continue;
            double d = fabs((double)q[p] - (double)o[p]);
            if (!(d <= e.max_abs))
                e.max_abs = d; /* NaN propagates */
            if (fabs((double)o[p]) > e.peak)
                e.peak = fabs((double)o[p]);
            sum += d;
            e.pixels++;
        }
    }
    e.mean_abs = e.pixels ? sum / (double)e.pixels : 0.0;
    e.pixels /= 3;
    return e;
}

/* The exact outline of every droplet as a closed polygon in continuous
 * pixel coordinates: the tangent circle seen from the eye (perspective) or
 * the great circle across the view axis (orthographic), projected. */
typedef struct gc_outlines {
    size_t count;
    double *xy;            /* count · GC_OUTLINE_POINTS · 2 */
    double *centre, *reach; /* projected centre (2 per droplet), max distance to it */
    double *magnification;  /* 1 / cos² of the off-axis angle (1 orthographic) */
} gc_outlines;

static inline gc_outlines gc_outlines_make(const dr_scene_data *s)
{
    gc_outlines o;
    o.count = s->droplet_count;
    o.xy = malloc(o.count * GC_OUTLINE_POINTS * 2 * sizeof *o.xy);
    o.centre = malloc(o.count * 2 * sizeof *o.centre);
    o.reach = malloc(o.count * sizeof *o.reach);
    o.magnification = malloc(o.count * sizeof *o.magnification);
    const dr_camera *cam = &s->camera;
    dr_vec3 fwd = dr_camera_forward(cam);
    for (size_t i = 0; i < o.count; i++) {
        dr_vec3 c = s->droplets[i].center;
        double r = s->droplets[i].radius;
        dr_vec3 u, cc;
        double rr;
        if (cam->type == DR_CAMERA_ORTHOGRAPHIC) {
            u.x = -fwd.x, u.y = -fwd.y, u.z = -fwd.z;
            cc = c;
            rr = r;
            o.magnification[i] = 1.0;
        } else {
            dr_vec3 e = {cam->position.x - c.x, cam->position.y - c.y, cam->position.z - c.z};
            double d = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
            u.x = e.x / d, u.y = e.y / d, u.z = e.z / d;
            cc.x = c.x + u.x * r * r / d;
            cc.y = c.y + u.y * r * r / d;
            cc.z = c.z + u.z * r * r / d;
            rr = r * sqrt((1.0 - r / d) * (1.0 + r / d));
            double cos_theta = -(u.x * fwd.x + u.y * fwd.y + u.z * fwd.z);
            o.magnification[i] = 1.0 / (cos_theta * cos_theta);
        }
        dr_vec3 a, b;
        dr_hemisphere_frame(u, &a, &b);
        double px, py, reach = 0.0;
        dr_camera_project(cam, c, &px, &py, NULL);
        o.centre[2 * i] = px;
        o.centre[2 * i + 1] = py;
        for (int k = 0; k < GC_OUTLINE_POINTS; k++) {
            double phi = 6.283185307179586 * k / GC_OUTLINE_POINTS;
            dr_vec3 p = {cc.x + rr * (cos(phi) * a.x + sin(phi) * b.x),
                         cc.y + rr * (cos(phi) * a.y + sin(phi) * b.y),
                         cc.z + rr * (cos(phi) * a.z + sin(phi) * b.z)};
            double qx = 0.0, qy = 0.0;
            dr_camera_project(cam, p, &qx, &qy, NULL);
            o.xy[(i * GC_OUTLINE_POINTS + (size_t)k) * 2] = qx;
            o.xy[(i * GC_OUTLINE_POINTS + (size_t)k) * 2 + 1] = qy;
            double dd = hypot(qx - px, qy - py);
            if (dd > reach)
                reach = dd;
        }
        o.reach[i] = reach;
    }
    return o;
}

static inline void gc_outlines_free(gc_outlines *o)
{
    free(o->xy);
    free(o->centre);
    free(o->reach);
    free(o->magnification);
}

static inline double gc_segment_distance(double x, double y, const double *a, const double *b)
{
    double dx = b[0] - a[0], dy = b[1] - a[1];
    double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((x - a[0]) * dx + (y - a[1]) * dy) / len2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(x - (a[0] + t * dx), y - (a[1] + t * dy));
}

/* Distance from (x, y) to the nearest outline; *which = that droplet. */
static inline double gc_outline_distance(const gc_outlines *o, double x, double y, size_t *which)
{
    double best = INFINITY;
    *which = 0;
    for (size_t i = 0; i < o->count; i++) {
        double dc = hypot(x - o->centre[2 * i], y - o->centre[2 * i + 1]);
        if (dc - o->reach[i] > best)
            continue;
        const double *pts = o->xy + i * GC_OUTLINE_POINTS * 2;
        for (int k = 0; k < GC_OUTLINE_POINTS; k++) {
            double d = gc_segment_distance(x, y, pts + 2 * k, pts + 2 * ((k + 1) % GC_OUTLINE_POINTS));
            if (d < best) {
                best = d;
                *which = i;
            }
        }
    }
    return best;
}

/* Whether float rounding may decide the coverage of pixel centre (i, j) by
 * droplet `which` (for the impostor, whose fragment shader meets each ray
 * with the sphere in float): the ray passes the sphere's rim within the
 * rounding of the float ray–sphere test — the closest approach |v| carries
 * a few ulps of |f| (f = origin − centre), the float centre a few of |C|,
 * the float ray's direction a few of |f|, the discriminant R² − |v|² a few
 * of R²: relative to R, ε (1 + (|f| + |C| + |E|)/R) times a small count —
 * or its front hit lies within rounding of the near plane. */
static inline int gc_rim_rounding(const dr_scene_data *s, int i, int j, size_t which, int *near_plane)
{
    const double feps = 1.1920928955078125e-7;
    const dr_camera *cam = &s->camera;
    const dr_droplet *dp = &s->droplets[which];
    dr_vec3 o, d;
    dr_camera_ray(cam, i + 0.5, j + 0.5, &o, &d);
    dr_vec3 f = {o.x - dp->center.x, o.y - dp->center.y, o.z - dp->center.z};
    double fb = f.x * d.x + f.y * d.y + f.z * d.z;
    dr_vec3 v = {f.x - fb * d.x, f.y - fb * d.y, f.z - fb * d.z};
    double miss = fabs(sqrt(v.x * v.x + v.y * v.y + v.z * v.z) / dp->radius - 1.0);
    double flen = sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
    double clen = sqrt(dp->center.x * dp->center.x + dp->center.y * dp->center.y +
                       dp->center.z * dp->center.z);
    double scale = 1.0 + (flen + clen + fabs(cam->position.x) + fabs(cam->position.y) +
                          fabs(cam->position.z)) / dp->radius;
    *near_plane = 0;
    double h = dp->radius * dp->radius - (v.x * v.x + v.y * v.y + v.z * v.z);
    if (h >= 0.0) {
        double t = -fb - sqrt(h);
        dr_vec3 fwd = dr_camera_forward(cam);
        double depth = cam->type == DR_CAMERA_ORTHOGRAPHIC
                           ? cam->near_plane + t
                           : t * (d.x * fwd.x + d.y * fwd.y + d.z * fwd.z);
        *near_plane = fabs(depth - cam->near_plane) <= 64.0 * feps * (cam->near_plane + flen);
    }
    return miss <= 64.0 * feps * scale;
}

#endif
