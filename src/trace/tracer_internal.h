/* tracer_internal.h — the dr_tracer object, shared by the files of
 * src/trace (never installed). */
#ifndef DROPREF_TRACE_TRACER_INTERNAL_H
#define DROPREF_TRACE_TRACER_INTERNAL_H

#include <stdatomic.h>

#include <embree3/rtcore.h>

#include "dropref/dr_trace.h"
#include "frame.h"

/* What the droplet user geometry's callbacks read (its geometry user data). */
typedef struct dr_droplet_set {
    const dr_droplet *items; /* a copy of desc->droplets, or desc->droplets itself */
    dr_droplet *owned;       /* the copy (NULL when borrowed) */
    /* Embree primitive p holds the droplets order[p·cluster + k], k <
     * cluster (the last one fewer); order is NULL when cluster is 1
     * (primitive p is droplet p). */
    uint32_t *order;
    unsigned cluster;
    size_t primitives;
    size_t count;
    dr_frame frame;
} dr_droplet_set;

/* A copy of one mesh's triangles, for the double-precision refinement. */
typedef struct dr_mesh_copy {
    float *positions;  /* 3 per vertex */
    uint32_t *indices; /* 3 per triangle */
    size_t triangle_count;
} dr_mesh_copy;

typedef struct dr_mesh_set {
    dr_mesh_copy *items;
    size_t count;
    size_t triangle_count;
    dr_frame frame;
} dr_mesh_set;

/* Embree's memory monitor and error callbacks write here; Embree may call
 * them from its build threads, hence the atomics. */
typedef struct dr_embree_log {
    atomic_llong bytes;
    atomic_llong peak_bytes;
    atomic_flag error_claimed;
    int error_code;
    char error_message[256];
} dr_embree_log;

/* The queries refused because their float ray or point query would leave
 * Embree's valid range (dr_geometry_limits.h), for dr_tracer_check_rays.
 * Queries run concurrently on a const tracer, hence the atomics: the first
 * refusal claims the record, fills it and then sets `recorded`. */
typedef struct dr_refusal_log {
    atomic_ullong count;
    atomic_flag claimed;
    atomic_int recorded;
    const char *query; /* "droplet layers", "point query", ... */
    dr_vec3 origin;    /* the exact ray's origin, or the query point */
    dr_vec3 dir;       /* the exact ray's direction (rays only) */
    double radius;     /* the query radius (point queries only) */
} dr_refusal_log;

struct dr_tracer {
    RTCDevice device;
    RTCScene droplet_scene;
    RTCScene mesh_scene;
    dr_droplet_set droplets;
    dr_mesh_set meshes;
    dr_embree_log log;
    dr_refusal_log refusals;
    double build_seconds;
};

/* Counts a query refused before Embree saw it (see dr_refusal_log); the
 * first one is kept for the message. */
void dr_trace_refuse_ray(const dr_tracer *tracer, const char *query, const dr_ray *ray);
void dr_trace_refuse_point(const dr_tracer *tracer, dr_vec3 point, double radius);

/* Checks and copies the droplets, builds their frame and attaches the user
 * geometry (geomID 0) to tracer->droplet_scene (not yet committed). */
dr_status dr_trace_add_droplets(dr_tracer *tracer, const dr_tracer_desc *desc,
                                dr_error *err);
void dr_trace_free_droplets(dr_droplet_set *set);

/* Checks and copies the meshes and attaches one triangle geometry per mesh
 * (geomID = mesh index) to tracer->mesh_scene (not yet committed). */
dr_status dr_trace_add_meshes(dr_tracer *tracer, const dr_tracer_desc *desc,
                              dr_error *err);
void dr_trace_free_meshes(dr_mesh_set *set);

#endif
