/* droplet_clusters.c — droplets grouped into Embree primitives.
 *
 * Embree's BVH costs some 75–110 bytes per primitive. Grouping C
 * neighbouring droplets into one user primitive (consecutive in a Morton
 * order of their centres) divides that by about C, for a 4-byte index per
 * droplet; a callback then tests the C spheres of the primitive in double,
 * as it tested one. The queries return exact front hits per sphere, so the
 * grouping changes no result, only memory and speed (bench/trace measures
 * both).
 */
#include "droplet_clusters.h"

#include <stdlib.h>

/* Spreads the low 10 bits of x to every third bit. */
static uint32_t spread3(uint32_t x)
{
    x &= 0x3FFu;
    x = (x | (x << 16)) & 0x030000FFu;
    x = (x | (x << 8)) & 0x0300F00Fu;
    x = (x | (x << 4)) & 0x030C30C3u;
    x = (x | (x << 2)) & 0x09249249u;
    return x;
}

/* 10 bits per axis of c within [lo, hi]. */
static uint32_t morton(dr_vec3 c, dr_vec3 lo, dr_vec3 hi)
{
    double u[3] = {c.x, c.y, c.z}, a[3] = {lo.x, lo.y, lo.z}, b[3] = {hi.x, hi.y, hi.z};
    uint32_t q[3];
    for (int k = 0; k < 3; k++) {
        double extent = b[k] - a[k];
        double t = extent > 0.0 ? (u[k] - a[k]) / extent : 0.0;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        q[k] = (uint32_t)(t * 1023.0);
    }
    return spread3(q[0]) | spread3(q[1]) << 1 | spread3(q[2]) << 2;
}

static int compare_keys(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

uint32_t *dr_droplet_cluster_order(const dr_droplet *drops, size_t count, dr_vec3 lo, dr_vec3 hi)
{
    uint64_t *keys = malloc(count * sizeof *keys);
    uint32_t *order = malloc(count * sizeof *order);
    if (!keys || !order) {
        free(keys);
        free(order);
        return NULL;
    }
    /* The key holds the index too, so equal codes sort by index: the order
     * is a pure function of the droplets. */
    for (size_t i = 0; i < count; i++)
        keys[i] = (uint64_t)morton(drops[i].center, lo, hi) << 32 | (uint64_t)i;
    qsort(keys, count, sizeof *keys, compare_keys);
    for (size_t i = 0; i < count; i++)
        order[i] = (uint32_t)(keys[i] & 0xFFFFFFFFu);
    free(keys);
    return order;
}
