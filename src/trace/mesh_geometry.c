/* mesh_geometry.c — the opaque meshes as Embree triangle geometries, and the
 * opaque queries.
 *
 * Embree finds the nearest triangle with its float ray; the distance is then
 * recomputed in double from the caller's exact ray and the plane of that
 * triangle (its float vertices read as doubles), which removes the float
 * ray's rounding from t, the point and the normal. Embree's copy of the
 * vertices is shifted into the frame of frame.h, so the tracer keeps its own
 * copy of the original ones for that refinement.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_geometry_limits.h"
#include "embree_status.h"
#include "frame.h"
#include "tracer_internal.h"

static dr_status check_mesh(const dr_mesh *mesh, size_t m, dr_box *box,
                            dr_error *err)
{
    if (mesh->triangle_count == 0)
        return DR_OK;
    if (mesh->positions == NULL || mesh->indices == NULL)
        return dr_error_set(err, DR_ERR_INVALID,
                            "mesh %zu: %s is NULL with triangle_count %zu", m,
                            mesh->positions == NULL ? "positions" : "indices",
                            mesh->triangle_count);
    if (mesh->vertex_count >= (size_t)RTC_INVALID_GEOMETRY_ID ||
        mesh->triangle_count >= (size_t)RTC_INVALID_GEOMETRY_ID)
        return dr_error_set(err, DR_ERR_INVALID,
                            "mesh %zu: %zu vertices / %zu triangles exceed "
                            "Embree's 32-bit counts", m, mesh->vertex_count,
                            mesh->triangle_count);
    for (size_t v = 0; v < mesh->vertex_count; v++) {
        const float *p = &mesh->positions[3 * v];
        dr_status status = dr_vertex_check(p, err);
        if (status != DR_OK) {
            dr_error_prefix(err, "mesh %zu: vertex %zu", m, v);
            return status;
        }
        dr_vec3 q = {p[0], p[1], p[2]};
        dr_box_add(box, q, q);
    }
    for (size_t t = 0; t < mesh->triangle_count; t++)
        for (int k = 0; k < 3; k++)
            if (mesh->indices[3 * t + (size_t)k] >= mesh->vertex_count)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "mesh %zu: triangle %zu index %d is %u, "
                                    "vertex_count is %zu",
                                    m, t, k, mesh->indices[3 * t + (size_t)k],
                                    mesh->vertex_count);
    return DR_OK;
}

static dr_status copy_mesh(const dr_mesh *mesh, size_t m, dr_mesh_copy *copy,
                           dr_error *err)
{
    copy->positions = malloc(3 * mesh->vertex_count * sizeof(float));
    copy->indices = malloc(3 * mesh->triangle_count * sizeof(uint32_t));
    if (copy->positions == NULL || copy->indices == NULL)
        return dr_error_set(err, DR_ERR_NOMEM, "mesh %zu: cannot allocate a copy", m);
    memcpy(copy->positions, mesh->positions, 3 * mesh->vertex_count * sizeof(float));
    memcpy(copy->indices, mesh->indices, 3 * mesh->triangle_count * sizeof(uint32_t));
    copy->triangle_count = mesh->triangle_count;
    return DR_OK;
}

static dr_status attach_mesh(dr_tracer *tracer, const dr_mesh *mesh, size_t m,
                             enum RTCBuildQuality quality, dr_error *err)
{
    RTCGeometry geometry = rtcNewGeometry(tracer->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geometry == NULL)
        return dr_trace_check_embree(tracer, "mesh: rtcNewGeometry", err);
    float *vertices = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                              RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                              mesh->vertex_count);
    unsigned *indices = rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                mesh->triangle_count);
    if (vertices == NULL || indices == NULL) {
        rtcReleaseGeometry(geometry);
        return dr_trace_check_embree(tracer, "mesh: rtcSetNewGeometryBuffer", err);
    }
    for (size_t v = 0; v < mesh->vertex_count; v++) {
        const float *p = &mesh->positions[3 * v];
        dr_vec3 q = {p[0], p[1], p[2]};
        dr_frame_point(&tracer->meshes.frame, q, &vertices[3 * v]);
    }
    memcpy(indices, mesh->indices, 3 * mesh->triangle_count * sizeof(unsigned));
    rtcSetGeometryBuildQuality(geometry, quality);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(tracer->mesh_scene, geometry, (unsigned)m);
    rtcReleaseGeometry(geometry);
    dr_status status = dr_trace_check_embree(tracer, "mesh geometry", err);
    if (status != DR_OK)
        dr_error_prefix(err, "mesh %zu", m);
    return status;
}

dr_status dr_trace_add_meshes(dr_tracer *tracer, const dr_tracer_desc *desc,
                              dr_error *err)
{
    dr_mesh_set *set = &tracer->meshes;
    size_t count = desc->mesh_count;
    set->frame.empty = 1;
    if (count == 0)
        return DR_OK;
    if (desc->meshes == NULL)
        return dr_error_set(err, DR_ERR_INVALID, "meshes: NULL with mesh_count %zu",
                            count);
    if (count >= (size_t)RTC_INVALID_GEOMETRY_ID)
        return dr_error_set(err, DR_ERR_INVALID, "mesh_count %zu is too large", count);
    dr_box box = dr_box_empty();
    for (size_t m = 0; m < count; m++) {
        dr_status status = check_mesh(&desc->meshes[m], m, &box, err);
        if (status != DR_OK)
            return status;
    }
    set->items = calloc(count, sizeof *set->items);
    if (set->items == NULL)
        return dr_error_set(err, DR_ERR_NOMEM, "meshes: cannot allocate %zu", count);
    set->count = count;
    set->frame = dr_frame_from_box(box);
    enum RTCBuildQuality quality = dr_trace_build_quality(desc->build_quality);
    for (size_t m = 0; m < count; m++) {
        const dr_mesh *mesh = &desc->meshes[m];
        if (mesh->triangle_count == 0)
            continue;
        dr_status status = copy_mesh(mesh, m, &set->items[m], err);
        if (status == DR_OK)
            status = attach_mesh(tracer, mesh, m, quality, err);
        if (status != DR_OK)
            return status;
        set->triangle_count += mesh->triangle_count;
    }
    return DR_OK;
}

void dr_trace_free_meshes(dr_mesh_set *set)
{
    for (size_t m = 0; m < set->count; m++) {
        free(set->items[m].positions);
        free(set->items[m].indices);
    }
    free(set->items);
    set->items = NULL;
    set->count = 0;
}

static dr_vec3 vertex(const dr_mesh_copy *mesh, uint32_t index)
{
    const float *p = &mesh->positions[3 * (size_t)index];
    dr_vec3 v = {p[0], p[1], p[2]};
    return v;
}

/* t of the exact ray on the plane of triangle `prim`, and its unit normal;
 * falls back to `float_t` for a ray in the plane (Embree saw an edge-on hit). */
static double refine(const dr_mesh_copy *mesh, uint32_t prim, const dr_ray *ray,
                     double float_t, dr_vec3 *normal)
{
    const uint32_t *tri = &mesh->indices[3 * (size_t)prim];
    dr_vec3 a = vertex(mesh, tri[0]), b = vertex(mesh, tri[1]), c = vertex(mesh, tri[2]);
    dr_vec3 e1 = {b.x - a.x, b.y - a.y, b.z - a.z};
    dr_vec3 e2 = {c.x - a.x, c.y - a.y, c.z - a.z};
    dr_vec3 n = {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z,
                 e1.x * e2.y - e1.y * e2.x};
    double len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    if (len > 0.0) {
        normal->x = n.x / len;
        normal->y = n.y / len;
        normal->z = n.z / len;
    } else {
        normal->x = normal->y = normal->z = 0.0;
    }
    double denom = ray->dir.x * n.x + ray->dir.y * n.y + ray->dir.z * n.z;
    dr_vec3 ao = {a.x - ray->origin.x, a.y - ray->origin.y, a.z - ray->origin.z};
    double t = (ao.x * n.x + ao.y * n.y + ao.z * n.z) / denom;
    return isfinite(t) ? t : float_t;
}

int dr_tracer_intersect_opaque(const dr_tracer *tracer, const dr_ray *ray,
                               dr_opaque_hit *hit)
{
    struct RTCRayHit rayhit;
    double shift;
    dr_frame_ray_result fr = dr_frame_ray(&tracer->meshes.frame, ray, &rayhit.ray, &shift);
    if (fr == DR_FRAME_RAY_OUT_OF_RANGE)
        dr_trace_refuse_ray(tracer, "mesh", ray);
    if (fr != DR_FRAME_RAY_READY)
        return 0;
    float far = rayhit.ray.tfar;
    /* A float hit whose refined t falls just below tmin is skipped and the
     * search resumed past it; a few rounds cover any realistic pile-up. */
    for (int round = 0; round < 4; round++) {
        struct RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rayhit.ray.tfar = far;
        rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(tracer->mesh_scene, &context, &rayhit);
        if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID)
            return 0;
        const dr_mesh_copy *mesh = &tracer->meshes.items[rayhit.hit.geomID];
        dr_vec3 normal;
        double t = refine(mesh, rayhit.hit.primID, ray,
                          shift + (double)rayhit.ray.tfar, &normal);
        if (t > ray->tmax)
            return 0; /* the nearest is beyond; everything else is farther */
        if (t >= ray->tmin) {
            hit->t = t;
            hit->point.x = ray->origin.x + t * ray->dir.x;
            hit->point.y = ray->origin.y + t * ray->dir.y;
            hit->point.z = ray->origin.z + t * ray->dir.z;
            hit->normal = normal;
            hit->mesh = rayhit.hit.geomID;
            hit->prim = rayhit.hit.primID;
            return 1;
        }
        rayhit.ray.tnear = nextafterf(rayhit.ray.tfar, INFINITY);
        if (!(rayhit.ray.tnear <= far))
            return 0;
    }
    return 0;
}

int dr_tracer_occluded_opaque(const dr_tracer *tracer, const dr_ray *ray)
{
    /* Through the refined query, so that an occluder and an intersection
     * agree on the [tmin, tmax] boundaries to double precision. */
    dr_opaque_hit hit;
    return dr_tracer_intersect_opaque(tracer, ray, &hit);
}
