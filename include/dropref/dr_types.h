/* dr_types.h — plain data shared by every layer of dropref. */
#ifndef DROPREF_DR_TYPES_H
#define DROPREF_DR_TYPES_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A 3-vector in double precision (world, view or sphere-local space: the
 * function that takes it says which). */
typedef struct dr_vec3 {
    double x, y, z;
} dr_vec3;

/* One droplet: a sphere, world space. radius > 0. */
typedef struct dr_droplet {
    dr_vec3 center;
    double radius;
} dr_droplet;

/* A linear RGB triple (radiance, albedo, absorption coefficients...). */
typedef struct dr_rgb {
    double r, g, b;
} dr_rgb;

/* An indexed triangle mesh, world space, single precision (Embree's native
 * format for triangles). Counter-clockwise triangles face outward. */
typedef struct dr_mesh {
    size_t vertex_count;
    float *positions; /* 3 floats per vertex */
    size_t triangle_count;
    uint32_t *indices; /* 3 per triangle */
    dr_rgb albedo;     /* Lambert reflectance in [0, 1] */
} dr_mesh;

#ifdef __cplusplus
}
#endif
#endif
