/* test_mesh.c — opaque mesh hits against a brute-force Möller–Trumbore
 * ray–triangle test in long double over every triangle of every mesh: a
 * closed cube, a soup of random triangles, a ground quad, an empty mesh (its
 * index must stay reserved) and a lone triangle. */
#include "harness.h"

#include "trace_ref.h"

#include <stdio.h>
#include <string.h>

enum { SOUP = 400, RAYS = 10000 };

typedef long double ld;

static double uniform(th_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * th_uniform(rng);
}

typedef struct ref_tri_hit {
    ld t;
    ld margin; /* min barycentric: < 0 outside, small = near an edge */
    ld cosine; /* |dir · unit normal| */
    ld n[3];   /* unit normal from the winding */
    int hit;
} ref_tri_hit;

static void ref_triangle(const dr_ray *ray, const float *a, const float *b, const float *c,
                         ref_tri_hit *out)
{
    ld e1[3] = {(ld)b[0] - a[0], (ld)b[1] - a[1], (ld)b[2] - a[2]};
    ld e2[3] = {(ld)c[0] - a[0], (ld)c[1] - a[1], (ld)c[2] - a[2]};
    ld d[3] = {ray->dir.x, ray->dir.y, ray->dir.z};
    ld p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
               d[0] * e2[1] - d[1] * e2[0]};
    ld det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    ld n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
               e1[0] * e2[1] - e1[1] * e2[0]};
    ld nl = sqrtl(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    out->hit = 0;
    if (nl == 0 || det == 0)
        return;
    ld s[3] = {(ld)ray->origin.x - a[0], (ld)ray->origin.y - a[1], (ld)ray->origin.z - a[2]};
    ld u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    ld q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
               s[0] * e1[1] - s[1] * e1[0]};
    ld v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    ld t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    out->t = t;
    out->margin = fminl(fminl(u, v), 1 - u - v);
    for (int k = 0; k < 3; k++)
        out->n[k] = n[k] / nl;
    out->cosine = fabsl(d[0] * out->n[0] + d[1] * out->n[1] + d[2] * out->n[2]);
    out->hit = 1;
}

static void add_triangle(dr_mesh *m, const float v[9])
{
    size_t base = m->vertex_count;
    memcpy(&m->positions[3 * base], v, 9 * sizeof(float));
    m->indices[3 * m->triangle_count + 0] = (uint32_t)base;
    m->indices[3 * m->triangle_count + 1] = (uint32_t)base + 1;
    m->indices[3 * m->triangle_count + 2] = (uint32_t)base + 2;
    m->vertex_count += 3;
    m->triangle_count++;
}

static dr_mesh alloc_mesh(size_t triangles)
{
    dr_mesh m = {0};
    m.positions = malloc(9 * (triangles ? triangles : 1) * sizeof(float));
    m.indices = malloc(3 * (triangles ? triangles : 1) * sizeof(uint32_t));
    return m;
}

/* The cube [−1, 1]³ with shared vertices, triangles counter-clockwise seen
 * from outside. */
static dr_mesh cube_mesh(void)
{
    static const float corners[24] = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                      -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1};
    static const uint32_t faces[36] = {0, 2, 1, 0, 3, 2, /* z = −1 */
                                       4, 5, 6, 4, 6, 7, /* z = +1 */
                                       0, 1, 5, 0, 5, 4, /* y = −1 */
                                       3, 7, 6, 3, 6, 2, /* y = +1 */
                                       0, 4, 7, 0, 7, 3, /* x = −1 */
                                       1, 2, 6, 1, 6, 5}; /* x = +1 */
    dr_mesh m = alloc_mesh(12);
    memcpy(m.positions, corners, sizeof corners);
    memcpy(m.indices, faces, sizeof faces);
    m.vertex_count = 8;
    m.triangle_count = 12;
    return m;
}

int main(void)
{
    th_rng rng = th_rng_seeded(9001);
    dr_mesh meshes[5];
    meshes[0] = cube_mesh();
    meshes[1] = alloc_mesh(SOUP);
    for (int i = 0; i < SOUP; i++) {
        float v[9];
        double cx = uniform(&rng, -5, 5), cy = uniform(&rng, -5, 5), cz = uniform(&rng, -5, 5);
        for (int k = 0; k < 3; k++) {
            v[3 * k + 0] = (float)(cx + uniform(&rng, -1, 1));
            v[3 * k + 1] = (float)(cy + uniform(&rng, -1, 1));
            v[3 * k + 2] = (float)(cz + uniform(&rng, -1, 1));
        }
        add_triangle(&meshes[1], v);
    }
    meshes[2] = alloc_mesh(2);
    const float g0[9] = {-20, -6, -20, -20, -6, 20, 20, -6, 20};
    const float g1[9] = {-20, -6, -20, 20, -6, 20, 20, -6, -20};
    add_triangle(&meshes[2], g0);
    add_triangle(&meshes[2], g1);
    meshes[3] = alloc_mesh(0);
    meshes[4] = alloc_mesh(1);
    const float lone[9] = {6, 6, 6, 7.5f, 6, 6, 6, 7.5f, 6.25f};
    add_triangle(&meshes[4], lone);

    dr_tracer_desc desc = {0};
    desc.meshes = meshes;
    desc.mesh_count = 5;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        printf("dr_tracer_create: %s\n", err.message);
        return EXIT_FAILURE;
    }
    dr_tracer_stats stats;
    dr_tracer_get_stats(tracer, &stats);
    th_check(stats.mesh_count == 5 && stats.triangle_count == 12 + SOUP + 2 + 1,
             "stats: %zu meshes, %zu triangles", stats.mesh_count, stats.triangle_count);

    int clear = 0, wrong_prim = 0, wrong_hit = 0, hits = 0, ambiguous = 0;
    int occluded_wrong = 0, cube_backfacing = 0, per_mesh[5] = {0};
    double max_rel_t = 0.0, max_t_over_bound = 0.0, max_normal = 0.0;
    for (int i = 0; i < RAYS; i++) {
        dr_ray ray;
        ray.origin = (dr_vec3){uniform(&rng, -8, 8), uniform(&rng, -8, 8), uniform(&rng, -8, 8)};
        if (i % 3 == 0) /* aim at the cube or the lone triangle */
            ray.dir = ref_normalize((dr_vec3){uniform(&rng, -1, 1) - ray.origin.x + (i % 6 ? 0 : 6.4),
                                              uniform(&rng, -1, 1) - ray.origin.y + (i % 6 ? 0 : 6.4),
                                              uniform(&rng, -1, 1) - ray.origin.z + (i % 6 ? 0 : 6.1)});
        else
            ray.dir = ref_random_unit(&rng);
        ray.tmin = 0.0;
        ray.tmax = INFINITY;
        if (i % 4 == 1) {
            ray.tmin = uniform(&rng, 0, 3);
            ray.tmax = ray.tmin + uniform(&rng, 0, 10);
        }
        /* brute force */
        ref_tri_hit best = {0}, r;
        int best_mesh = -1, best_prim = -1, unclear = 0;
        ld second = INFINITY;
        for (int m = 0; m < 5; m++) {
            for (size_t p = 0; p < meshes[m].triangle_count; p++) {
                const uint32_t *tri = &meshes[m].indices[3 * p];
                ref_triangle(&ray, &meshes[m].positions[3 * tri[0]],
                             &meshes[m].positions[3 * tri[1]],
                             &meshes[m].positions[3 * tri[2]], &r);
                if (!r.hit || r.t < ray.tmin - 1e-4L * (1 + r.t) ||
                    r.t > ray.tmax + 1e-4L * (1 + r.t) || r.margin < -1e-5L)
                    continue;
                /* near an edge or a segment end: float Embree may decide
                 * either way; remember it to judge the nearest */
                int near = r.margin < 1e-5L || fabsl(r.t - ray.tmin) < 1e-4L * (1 + r.t) ||
                           fabsl(r.t - ray.tmax) < 1e-4L * (1 + r.t);
                if (near) {
                    unclear |= best_mesh < 0 || r.t <= best.t * (1 + 1e-5L);
                    if (r.margin < 0 || r.t < ray.tmin || r.t > ray.tmax)
                        continue;
                }
                if (best_mesh < 0 || r.t < best.t) {
                    if (best_mesh >= 0)
                        second = best.t;
                    best = r;
                    best_mesh = m;
                    best_prim = (int)p;
                } else if (r.t < second) {
                    second = r.t;
                }
            }
        }
        if (best_mesh >= 0 && (best.cosine < 1e-3L || second <= best.t * (1 + 1e-5L) + 1e-6L))
            unclear = 1;
        dr_opaque_hit hit;
        int got = dr_tracer_intersect_opaque(tracer, &ray, &hit);
        hits += got;
        occluded_wrong += dr_tracer_occluded_opaque(tracer, &ray) != got;
        if (unclear) {
            ambiguous++;
            continue;
        }
        clear++;
        if (got != (best_mesh >= 0)) {
            wrong_hit++;
            continue;
        }
        if (!got)
            continue;
        per_mesh[hit.mesh]++;
        if ((int)hit.mesh != best_mesh || (int)hit.prim != best_prim) {
            wrong_prim++;
            continue;
        }
        double tref = (double)best.t;
        double terr = fabs(hit.t - tref);
        if (tref >= 0.5 && best.cosine >= 0.05L)
            max_rel_t = fmax(max_rel_t, terr / tref);
        double reach = fabs(ray.origin.x) + fabs(ray.origin.y) + fabs(ray.origin.z) + tref + 60.0;
        double bound = 1e-12 * tref + 8.0 * DBL_EPSILON * reach / (double)best.cosine;
        max_t_over_bound = fmax(max_t_over_bound, terr / bound);
        ld dn = sqrtl((hit.normal.x - best.n[0]) * (hit.normal.x - best.n[0]) +
                      (hit.normal.y - best.n[1]) * (hit.normal.y - best.n[1]) +
                      (hit.normal.z - best.n[2]) * (hit.normal.z - best.n[2]));
        max_normal = fmax(max_normal, (double)dn);
        /* The cube is closed and faces outward: its first hit from outside
         * (a segment from tmin = 0) has a normal opposing the ray. */
        int outside = fabs(ray.origin.x) > 1 || fabs(ray.origin.y) > 1 || fabs(ray.origin.z) > 1;
        if (hit.mesh == 0 && outside && ray.tmin == 0.0 &&
            hit.normal.x * ray.dir.x + hit.normal.y * ray.dir.y + hit.normal.z * ray.dir.z >= 0)
            cube_backfacing++;
    }
    printf("%d rays: %d hits; %d clear cases (cube %d, soup %d, ground %d, lone %d), "
           "%d near an edge/end/tie skipped\n",
           RAYS, hits, clear, per_mesh[0], per_mesh[1], per_mesh[2], per_mesh[4], ambiguous);
    th_check(clear >= RAYS * 8 / 10, "only %d clear cases", clear);
    th_check(per_mesh[0] > 100 && per_mesh[1] > 100 && per_mesh[2] > 100 && per_mesh[4] > 10,
             "some mesh is barely hit");
    th_check(per_mesh[3] == 0, "the empty mesh 3 was hit");
    th_measure_le("clear cases: hit/miss different from brute force", wrong_hit, 0);
    th_measure_le("clear cases: (mesh, triangle) different", wrong_prim, 0);
    th_measure_le("occluded_opaque != intersect_opaque", occluded_wrong, 0);
    th_measure_le("max rel |t - t_ref| (t >= 0.5, |cos| >= 0.05)", max_rel_t, 1e-12);
    th_measure_le("max |t - t_ref| / conditioning bound", max_t_over_bound, 1.0);
    th_measure_le("max |normal - n_ref|", max_normal, 1e-14);
    th_measure_le("cube hits from outside with a back-facing normal", cube_backfacing, 0);

    dr_tracer_destroy(tracer);
    for (int m = 0; m < 5; m++) {
        free(meshes[m].positions);
        free(meshes[m].indices);
    }
    return th_finish("trace_mesh");
}
