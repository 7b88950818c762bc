/* dr_trace.h — the ray-tracing layer: droplets and opaque meshes on Embree 3.
 *
 * A dr_tracer holds two Embree scenes built once from a dr_tracer_desc:
 *
 *  - the droplets, as ONE Embree user geometry with one primitive per
 *    droplet. Embree's BVH only culls; every ray–sphere test runs in double
 *    precision on the caller's exact double ray (Embree's rays are float).
 *  - the opaque meshes, one Embree triangle geometry per dr_mesh; Embree
 *    finds the nearest triangle in float and the hit distance is then
 *    recomputed in double against the plane of that triangle.
 *
 * Queries take a dr_ray in double precision and keep every per-ray state on
 * the caller's stack, so one tracer may be queried from any number of
 * threads at once. A tracer is immutable after dr_tracer_create but for
 * the count of refused queries (dr_tracer_check_rays).
 *
 * The droplet query is a depth-peeling query: one traversal returns the
 * nearest max_layers droplet FRONT hits along the ray, sorted, which is what
 * the method's translucent layers (docs/model.md) need.
 */
#ifndef DROPREF_DR_TRACE_H
#define DROPREF_DR_TRACE_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_progress.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_tracer dr_tracer;

/* Embree's BVH build quality (RTC_BUILD_QUALITY_*). */
typedef enum dr_build_quality {
    DR_BUILD_QUALITY_DEFAULT = 0, /* = MEDIUM */
    DR_BUILD_QUALITY_LOW = 1,
    DR_BUILD_QUALITY_MEDIUM = 2,
    DR_BUILD_QUALITY_HIGH = 3
} dr_build_quality;

typedef struct dr_tracer_desc {
    const dr_droplet *droplets; /* may be NULL when droplet_count is 0 */
    size_t droplet_count;       /* < 2^32 − 1 */
    const dr_mesh *meshes;      /* may be NULL when mesh_count is 0 */
    size_t mesh_count;          /* < 2^32 − 1 */
    dr_build_quality build_quality; /* 0 = default */
    const char *embree_config;  /* rtcNewDevice config string; NULL = "" */
    /* Memory per droplet (bench/trace measures what each costs in rays/s):
     *  compact: Embree's RTC_SCENE_FLAG_COMPACT (a smaller BVH, slower
     *    traversal);
     *  borrow_droplets: the tracer reads desc->droplets in place instead of
     *    keeping its own copy (32 bytes per droplet): the caller keeps the
     *    array alive and unchanged until dr_tracer_destroy. */
    int compact;
    int borrow_droplets;
    /* Droplets per Embree primitive, neighbours in a Morton order (a 4-byte
     * index per droplet; Embree's BVH divided by about this): 1..16, 0 =
     * DR_TRACE_DEFAULT_CLUSTER. No query result depends on it. */
    int cluster;
    /* The build's two steps (dr_progress.h): DR_PROGRESS_DROPLET_BVH (the
     * droplets checked, copied and Embree's BVH built), then
     * DR_PROGRESS_MESH_BVH. Called from the thread that called
     * dr_tracer_create; may be NULL. */
    dr_progress_fn progress;
    void *progress_user;
} dr_tracer_desc;

enum { DR_TRACE_DEFAULT_CLUSTER = 1, DR_TRACE_MAX_CLUSTER = 16 };

/* Builds both scenes. The tracer copies what it needs: desc and the arrays it
 * points to may be freed afterwards. Fails with DR_ERR_INVALID (message names
 * "droplet <i>" or "mesh <m> ..." and what is wrong) on a droplet or vertex
 * outside the rule of dr_geometry_limits.h (non-finite centre, non-finite or
 * non-positive radius, radius < DR_RADIUS_MIN, |c| + r or |vertex| >
 * DR_COORDINATE_MAX) or an out-of-range index; with
 * DR_ERR_BACKEND (Embree's message) when Embree fails; DR_ERR_NOMEM when an
 * allocation fails. *out is NULL on failure. */
dr_status dr_tracer_create(const dr_tracer_desc *desc, dr_tracer **out,
                           dr_error *err);

/* NULL is allowed. */
void dr_tracer_destroy(dr_tracer *tracer);

typedef struct dr_tracer_stats {
    double build_seconds;        /* wall time of Embree's BVH builds (commits) */
    long long embree_bytes;      /* bytes Embree holds now (memory monitor) */
    long long embree_peak_bytes; /* the most it held at any time */
    size_t droplet_count;
    size_t mesh_count;
    size_t triangle_count;
    unsigned long long refused_queries; /* see dr_tracer_check_rays */
} dr_tracer_stats;

void dr_tracer_get_stats(const dr_tracer *tracer, dr_tracer_stats *stats);

/* Every query below first maps its ray (or point) into Embree's float frame
 * and checks it against Embree's valid range (dr_geometry_limits.h); one
 * that falls outside (an origin far away or not finite, a direction that is
 * not unit) is not handed to Embree, whose assertion would abort the
 * process: the query answers "no hit" and the tracer counts it. Rays within
 * the geometry rule's world never are. DR_OK when no query was refused;
 * otherwise DR_ERR_INVALID saying how many were and which query, origin and
 * direction (or point and radius) the first one had. Call it once the
 * queries are done (the renderers do, after their rows). */
dr_status dr_tracer_check_rays(const dr_tracer *tracer, dr_error *err);

/* A ray in double precision: points origin + t·dir for t in [tmin, tmax].
 * dir must be unit length (normalised in double); tmin ≥ 0; tmax may be
 * INFINITY. */
typedef struct dr_ray {
    dr_vec3 origin, dir;
    double tmin, tmax;
} dr_ray;

/* ------------------------------------------------------------------------ */
/* Opaque meshes                                                           */
/* ------------------------------------------------------------------------ */

typedef struct dr_opaque_hit {
    double t;       /* refined in double: ray ∩ plane of the hit triangle */
    dr_vec3 point;  /* origin + t·dir */
    dr_vec3 normal; /* unit geometric normal of the triangle from its
                       counter-clockwise winding (NOT flipped toward the ray) */
    uint32_t mesh;  /* index into desc->meshes */
    uint32_t prim;  /* triangle index within that mesh */
} dr_opaque_hit;

/* The nearest mesh hit with t in [tmin, tmax]: returns 1 and fills *hit, or
 * returns 0 (hit untouched). */
int dr_tracer_intersect_opaque(const dr_tracer *tracer, const dr_ray *ray,
                               dr_opaque_hit *hit);

/* 1 when any mesh triangle is hit with t in [tmin, tmax] (shadow rays). */
int dr_tracer_occluded_opaque(const dr_tracer *tracer, const dr_ray *ray);

/* ------------------------------------------------------------------------ */
/* Droplets                                                                */
/* ------------------------------------------------------------------------ */

/* Which part of a droplet's surface counts as its visible surface. */
typedef enum dr_silhouette_mode {
    DR_SILHOUETTE_EXACT = 0,     /* the whole sphere (its front hit) */
    DR_SILHOUETTE_HEMISPHERE = 1 /* only the front hemisphere: a front hit P
                                    counts when (P − centre)·pole ≥ 0 */
} dr_silhouette_mode;

/* Where the hemisphere's pole points (docs/model.md §3: the paper leaves
 * open whether it is the view axis or the centre-to-eye direction). */
typedef enum dr_pole_mode {
    DR_POLE_EYE = 0, /* pole = unit vector from the centre to `eye` */
    DR_POLE_AXIS = 1 /* pole = `axis` for every droplet (unit, toward the
                        viewer: orthographic cameras, or the paper's literal
                        "view axis" reading in perspective) */
} dr_pole_mode;

typedef struct dr_silhouette {
    dr_silhouette_mode mode;
    dr_pole_mode pole; /* used by HEMISPHERE only */
    dr_vec3 eye;       /* DR_POLE_EYE */
    dr_vec3 axis;      /* DR_POLE_AXIS: unit */
} dr_silhouette;

/* Checks a silhouette once at the boundary (the queries do not): known
 * enums, finite eye, finite unit axis (| |axis| − 1 | ≤ 1e-9). The message
 * names the field. */
dr_status dr_silhouette_validate(const dr_silhouette *sil, dr_error *err);

typedef struct dr_droplet_hit {
    double t;         /* ray parameter of the front (entering) intersection */
    dr_vec3 point;    /* re-projected onto the sphere: centre + r·normal */
    dr_vec3 normal;   /* outer unit normal (point − centre)/r */
    uint32_t droplet; /* index into desc->droplets */
} dr_droplet_hit;

/* The depth-peeling query. Writes up to max_layers droplet hits with t in
 * [tmin, tmax] into hits[0 .. n−1], sorted by t ascending, ties broken by
 * droplet index, and returns n. Each droplet gives at most one hit: its
 * front (entering) intersection, kept only if the silhouette accepts it; a
 * ray whose origin is inside (or on) a sphere gets nothing from that sphere.
 * sil NULL means DR_SILHOUETTE_EXACT. One BVH traversal collects the K
 * nearest (K = max_layers) and shrinks the search distance to the K-th once
 * K are held. Pass tmax = the opaque hit distance to peel only what lies in
 * front of the meshes. max_layers ≤ 0 returns 0. */
int dr_tracer_droplet_layers(const dr_tracer *tracer, const dr_ray *ray,
                             const dr_silhouette *sil, int max_layers,
                             dr_droplet_hit *hits);

/* 1 when any droplet has an accepted front hit with t in [tmin, tmax]. */
int dr_tracer_droplet_occluded(const dr_tracer *tracer, const dr_ray *ray,
                               const dr_silhouette *sil);

/* ------------------------------------------------------------------------ */
/* Light paths (the physical backend, docs/model.md §13)                   */
/* ------------------------------------------------------------------------ */

/* "No droplet" for the exclusions below. */
#define DR_NO_DROPLET UINT32_MAX

/* The nearest droplet front hit with t in [tmin, tmax], every droplet but
 * `exclude` (DR_NO_DROPLET: none) taking part: returns 1 and fills *hit, or
 * 0. A path that leaves a droplet (reflected off it from outside, or out
 * through its surface) passes that droplet's index: a ray leaving a convex
 * surface outward cannot meet it again, so the exclusion only removes the
 * rounding of the spawn point (which can make a grazing ray re-enter the
 * sphere it left at t ≈ 0) and no real hit. A ray whose origin lies inside
 * another droplet does not see that droplet (docs/model.md §13, overlapping
 * droplets). */
int dr_tracer_droplet_nearest(const dr_tracer *tracer, const dr_ray *ray, uint32_t exclude,
                              dr_droplet_hit *hit);

/* 1 when a droplet other than `exclude` has a front hit with t in
 * [tmin, tmax] (shadow rays of the physical backend). */
int dr_tracer_droplet_blocked(const dr_tracer *tracer, const dr_ray *ray, uint32_t exclude);

/* The droplets whose centre lies within scale · radius of `point`
 * (|point − centre| ≤ scale·r, tested in double), every one, in ascending
 * index order: writes the first `capacity` indices to out and returns how
 * many there are (call again with a larger buffer when that is more).
 * `max_radius` is the largest droplet radius of the scene (the query's
 * reach is scale · max_radius). The physical backend's exact sun
 * connections run through these droplets (docs/model.md §13). */
size_t dr_tracer_droplets_near(const dr_tracer *tracer, dr_vec3 point, double scale,
                               double max_radius, uint32_t *out, size_t capacity);

/* **Sphere exit** (docs/model.md §13): the ray from a point of droplet `d`
 * with outer unit normal `normal` going inward along the unit `dir`
 * ((normal, dir) < 0) leaves the sphere at the far root of the same sphere,
 * t = −2R (normal, dir), at the outer normal normal − 2 (normal, dir) dir
 * (unit by construction); point = centre + R · exit normal. No epsilon and
 * no search: the chord of a sphere is known in closed form. */
typedef struct dr_sphere_exit {
    double t;
    dr_vec3 point, normal;
} dr_sphere_exit;

dr_sphere_exit dr_droplet_exit(const dr_droplet *d, dr_vec3 normal, dr_vec3 dir);

#ifdef __cplusplus
}
#endif
#endif
