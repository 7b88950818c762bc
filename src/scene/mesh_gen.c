/* mesh_gen.c — built-in opaque shapes as triangle meshes: the ground quad, an
 * axis-aligned box and the torus that stands for a tyre. Triangles are
 * counter-clockwise seen from outside. */
#include "scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sc_mesh_free(dr_mesh *mesh)
{
    free(mesh->positions);
    free(mesh->indices);
    mesh->positions = NULL;
    mesh->indices = NULL;
    mesh->vertex_count = 0;
    mesh->triangle_count = 0;
}

static dr_status mesh_alloc(sc_ctx *ctx, const sc_path *path, size_t vertices,
                            size_t triangles, dr_mesh *out)
{
    memset(out, 0, sizeof *out);
    dr_status s = sc_reserve(ctx, path, vertices, 3 * sizeof(float), "mesh vertices");
    if (!s)
        s = sc_reserve(ctx, path, triangles, 3 * sizeof(uint32_t), "mesh triangles");
    if (s)
        return s;
    out->positions = malloc(vertices * 3 * sizeof(float));
    out->indices = malloc(triangles * 3 * sizeof(uint32_t));
    if (!out->positions || !out->indices) {
        sc_mesh_free(out);
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory for a mesh of %zu vertices",
                       vertices);
    }
    out->vertex_count = vertices;
    out->triangle_count = triangles;
    return DR_OK;
}

static void put_vertex(dr_mesh *m, size_t i, double x, double y, double z)
{
    m->positions[3 * i + 0] = (float)x;
    m->positions[3 * i + 1] = (float)y;
    m->positions[3 * i + 2] = (float)z;
}

static void put_triangle(dr_mesh *m, size_t t, uint32_t a, uint32_t b, uint32_t c)
{
    m->indices[3 * t + 0] = a;
    m->indices[3 * t + 1] = b;
    m->indices[3 * t + 2] = c;
}

dr_status sc_mesh_ground(sc_ctx *ctx, const sc_path *path, double height, double cx,
                         double cz, double extent, dr_mesh *out)
{
    dr_status s = mesh_alloc(ctx, path, 4, 2, out);
    if (s)
        return s;
    /* (x, z) corners ordered so that (b - a) x (c - a) points along +y. */
    put_vertex(out, 0, cx - extent, height, cz - extent);
    put_vertex(out, 1, cx - extent, height, cz + extent);
    put_vertex(out, 2, cx + extent, height, cz + extent);
    put_vertex(out, 3, cx + extent, height, cz - extent);
    put_triangle(out, 0, 0, 1, 2);
    put_triangle(out, 1, 0, 2, 3);
    return DR_OK;
}

dr_status sc_mesh_box(sc_ctx *ctx, const sc_path *path, dr_vec3 lo, dr_vec3 hi,
                      dr_mesh *out)
{
    dr_status s = mesh_alloc(ctx, path, 8, 12, out);
    if (s)
        return s;
    /* Corner k has x from bit 0, y from bit 1, z from bit 2. */
    for (uint32_t k = 0; k < 8; k++)
        put_vertex(out, k, (k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y,
                   (k & 4) ? hi.z : lo.z);
    /* Each face: its fixed axis bit and side; the quad walks the other two
     * axes (u, v) with u x v along the outward normal. */
    static const uint32_t faces[6][4] = {
        {0, 4, 6, 2}, /* -x: z then y */
        {1, 3, 7, 5}, /* +x: y then z */
        {0, 1, 5, 4}, /* -y: x then z */
        {2, 6, 7, 3}, /* +y: z then x */
        {0, 2, 3, 1}, /* -z: y then x */
        {4, 5, 7, 6}, /* +z: x then y */
    };
    for (size_t f = 0; f < 6; f++) {
        put_triangle(out, 2 * f, faces[f][0], faces[f][1], faces[f][2]);
        put_triangle(out, 2 * f + 1, faces[f][0], faces[f][2], faces[f][3]);
    }
    return DR_OK;
}

dr_status sc_mesh_torus(sc_ctx *ctx, const sc_path *path, dr_vec3 center, dr_vec3 axis,
                        double major_radius, double minor_radius, uint32_t major_segments,
                        uint32_t minor_segments, dr_mesh *out)
{
    size_t vertices = (size_t)major_segments * minor_segments;
    dr_status s = mesh_alloc(ctx, path, vertices, 2 * vertices, out);
    if (s)
        return s;
    /* e1, e2: an orthonormal pair perpendicular to the (unit) axis, picked
     * from the coordinate axis least aligned with it. */
    dr_vec3 least_aligned = {0.0, 0.0, 0.0};
    double ax = fabs(axis.x), ay = fabs(axis.y), az = fabs(axis.z);
    if (ax <= ay && ax <= az)
        least_aligned.x = 1.0;
    else if (ay <= az)
        least_aligned.y = 1.0;
    else
        least_aligned.z = 1.0;
    double d = least_aligned.x * axis.x + least_aligned.y * axis.y + least_aligned.z * axis.z;
    dr_vec3 e1 = {least_aligned.x - d * axis.x, least_aligned.y - d * axis.y, least_aligned.z - d * axis.z};
    double len = sqrt(e1.x * e1.x + e1.y * e1.y + e1.z * e1.z);
    e1.x /= len;
    e1.y /= len;
    e1.z /= len;
    dr_vec3 e2 = {axis.y * e1.z - axis.z * e1.y, axis.z * e1.x - axis.x * e1.z,
                  axis.x * e1.y - axis.y * e1.x};
    const double two_pi = 6.28318530717958647692;
    for (uint32_t i = 0; i < major_segments; i++) {
        double theta = two_pi * (double)i / (double)major_segments;
        dr_vec3 radial = {cos(theta) * e1.x + sin(theta) * e2.x,
                          cos(theta) * e1.y + sin(theta) * e2.y,
                          cos(theta) * e1.z + sin(theta) * e2.z};
        for (uint32_t j = 0; j < minor_segments; j++) {
            double phi = two_pi * (double)j / (double)minor_segments;
            double ring = major_radius + minor_radius * cos(phi);
            double lift = minor_radius * sin(phi);
            put_vertex(out, (size_t)i * minor_segments + j,
                       center.x + ring * radial.x + lift * axis.x,
                       center.y + ring * radial.y + lift * axis.y,
                       center.z + ring * radial.z + lift * axis.z);
        }
    }
    /* Quad (i, j)-(i+1, j)-(i+1, j+1)-(i, j+1): d/dtheta x d/dphi is the
     * outward normal, so this order is counter-clockwise from outside. */
    size_t t = 0;
    for (uint32_t i = 0; i < major_segments; i++) {
        uint32_t i1 = (i + 1) % major_segments;
        for (uint32_t j = 0; j < minor_segments; j++) {
            uint32_t j1 = (j + 1) % minor_segments;
            uint32_t a = i * minor_segments + j, b = i1 * minor_segments + j,
                     c = i1 * minor_segments + j1, e = i * minor_segments + j1;
            put_triangle(out, t++, a, b, c);
            put_triangle(out, t++, a, c, e);
        }
    }
    return DR_OK;
}
