/* physical_internal.h — what the files of the physical backend share. */
#ifndef DROPREF_PHYSICAL_INTERNAL_H
#define DROPREF_PHYSICAL_INTERNAL_H

#include <stdint.h>

#include "cpu_shell.h"
#include "dropref/dr_physical.h"
#include "dropref/dr_trace.h"
#include "render_env.h"
#include "render_plan.h"

/* The light's disc (docs/model.md §13 "sun"). */
typedef struct phys_sun {
    int delta;            /* angular radius 0: a direction only */
    dr_vec3 to_sun;       /* −L, unit */
    dr_vec3 t1, t2;       /* a frame around to_sun */
    double radius;        /* angular radius, radians */
    double cos_radius;    /* cos of the angular radius */
    double solid_angle;   /* Ω = 2π (1 − cos radius) */
    dr_rgb irradiance;    /* E */
    dr_rgb radiance;      /* E / (π sin² radius): the disc's radiance */
} phys_sun;

typedef struct phys_ctx {
    const render_plan *plan;
    const dr_scene_data *scene;
    const dr_tracer *tracer;
    const render_env *env;      /* the scene's, the sky's own sun disc removed */
    const render_env_sampler *env_sampler;
    phys_sun sun;
    double n;                   /* the liquid's index */
    dr_rgb chi;                 /* its absorption */
    int polarized;
    int connections;            /* exact sun connections on */
    int camera;                 /* camera connections on (camera_connection.c) */
    int orders;                 /* internal-reflection orders they solve */
    int max_depth, roulette_depth;
    double max_radius;          /* the scene's largest droplet radius */
    double exit_lo[DR_PHYSICAL_MAX_ORDERS], exit_hi[DR_PHYSICAL_MAX_ORDERS]; /* per order */
    /* The camera as the camera connections see it: */
    int ortho;
    dr_vec3 eye, back;          /* the eye; −(view direction) */
    double pixel_area;          /* A: a pixel's area on the image plane at unit
                                   distance (orthographic: in world units) */
    uint64_t camera_seed;       /* the key of their samples' random streams */
} phys_ctx;

/* **Connection reach** (docs/model.md §13): an opaque point is connected to
 * the light through every droplet whose centre lies within this many of
 * its radii; refracted light from farther droplets is left to the path
 * tracer. */
#define PHYS_CONNECTION_REACH 8.0

/* Per-thread counters (the CPU shell sums them over the image): the
 * indices of its counters array. */
enum {
    PHYS_SEGMENTS = 0,
    PHYS_CONNECTIONS = 1,
    PHYS_CONNECTION_PATHS = 2,
    PHYS_CAMERA_CONNECTIONS = 3, /* (droplet, sun sample, row) solved */
    PHYS_CAMERA_PATHS = 4,       /* paths splatted */
    PHYS_COUNTERS = 5
};
typedef uint64_t phys_counters;

/* A counter-based random stream: a pure function of (seed, pixel, sample). */
typedef struct phys_rng {
    uint64_t key, counter;
} phys_rng;

phys_rng phys_rng_make(uint64_t seed, uint64_t pixel, uint64_t sample);
double phys_rng_next(phys_rng *rng); /* uniform in [0, 1) */

/* What one camera sample brings: radiance per path class. */
typedef struct phys_sample {
    dr_rgb cls[DR_PATH_CLASS_COUNT];
    int covered; /* the primary ray's first surface is a droplet */
} phys_sample;

/* Sun */
void phys_sun_init(phys_sun *sun, const dr_light *light);
/* A direction toward the disc, uniform in its cone (the direction itself
 * for a delta light). */
dr_vec3 phys_sun_sample(const phys_sun *sun, double u1, double u2);
/* 1 when the unit direction d (toward where light comes from) is inside the
 * disc (never for a delta light). */
int phys_sun_contains(const phys_sun *sun, dr_vec3 d);
/* E for a delta, L·Ω for a disc: the weight of one disc sample. */
dr_rgb phys_sun_sample_weight(const phys_sun *sun);

/* One camera sample through the continuous image point (px, py). */
void phys_trace_sample(const phys_ctx *c, double px, double py, phys_rng *rng,
                       phys_counters *counters, phys_sample *out);

/* The class of a path with `droplets` droplet visits, `opaque` opaque
 * vertices and, for one visit and no opaque vertex, its kind (0 reflected,
 * 1 + internal reflections otherwise). */
dr_path_class phys_classify(int droplets, int opaque, int first_visit_kind);

/* The exact sun connection at an opaque point (docs/model.md §13): light of
 * propagation direction light_dir through droplet `droplet` to point x
 * (facing normal `normal`); returns the irradiance-weighted sum
 * Σ W Beer J cos (per channel, the light's weight not included) over every
 * path of orders 0 … orders − 1 whose segments are unoccluded. */
dr_rgb phys_connect(const phys_ctx *c, dr_vec3 x, dr_vec3 normal, uint32_t droplet,
                    dr_vec3 light_dir, phys_counters *counters);

/* The same summed over every droplet within the connection reach of x. */
dr_rgb phys_connect_all(const phys_ctx *c, dr_vec3 x, dr_vec3 normal, dr_vec3 light_dir,
                        phys_counters *counters);

/* 1 when droplet `droplet` is within the connection reach of x. */
int phys_within_reach(const phys_ctx *c, dr_vec3 x, uint32_t droplet);

/* Camera connections (docs/model.md §13 "Camera connections",
 * camera_connection.c): the splat pass of the CPU shell over the droplets.
 * Every sample of the light's disc through droplet `item` straight into
 * the camera, orders −1 … K − 1, weighed against pixel sampling by the
 * power heuristic. */
void phys_camera_init(phys_ctx *c);
size_t phys_camera_items(const void *ctx);
int phys_camera_rows(const void *ctx, size_t item, uint32_t *first, uint32_t *last);
int phys_camera_sample(const void *ctx, size_t item, uint32_t index, uint32_t row,
                       cpu_splat *out, uint64_t *counters);

/* The weight of pixel sampling for a camera path that the connections
 * also sample: the primary ray along view_dir met droplet `droplet` first
 * at the outer normal hit_normal, went through it with `order` internal
 * reflections (−1: reflected) and left toward to_sun, inside the disc. 1
 * where the connection cannot find the path. */
double phys_camera_pixel_weight(const phys_ctx *c, uint32_t droplet, int order,
                                dr_vec3 hit_normal, dr_vec3 view_dir, dr_vec3 to_sun);

#endif
