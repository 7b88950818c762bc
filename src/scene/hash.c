/* hash.c — FNV-1a 64, fed with explicit little-endian bytes so the scene
 * hash is the same on every machine. */
#include "scene_internal.h"

#include <stddef.h>
#include <string.h>

uint64_t sc_fnv1a(uint64_t h, const void *bytes, size_t n)
{
    const unsigned char *p = bytes;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

static uint64_t fnv_u64_le(uint64_t h, uint64_t v)
{
    unsigned char b[8];
    for (int i = 0; i < 8; i++)
        b[i] = (unsigned char)(v >> (8 * i));
    return sc_fnv1a(h, b, sizeof b);
}

uint64_t sc_fnv1a_u32(uint64_t h, uint32_t v)
{
    unsigned char b[4];
    for (int i = 0; i < 4; i++)
        b[i] = (unsigned char)(v >> (8 * i));
    return sc_fnv1a(h, b, sizeof b);
}

uint64_t sc_fnv1a_double(uint64_t h, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return fnv_u64_le(h, u);
}

/* The droplets' doubles x, y, z, r in order, each as 8 little-endian bytes:
 * on a little-endian machine those are the array's own bytes, hashed in
 * one loop (the scene's largest input, 32 bytes a droplet). */
uint64_t sc_fnv1a_droplets(uint64_t h, const dr_droplet *d, size_t n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    _Static_assert(sizeof(dr_droplet) == 4 * sizeof(double) &&
                       offsetof(dr_droplet, center) == 0 &&
                       offsetof(dr_droplet, radius) == 3 * sizeof(double),
                   "dr_droplet is x, y, z, r without padding");
    return sc_fnv1a(h, d, n * sizeof *d);
#else
    for (size_t i = 0; i < n; i++) {
        h = sc_fnv1a_double(h, d[i].center.x);
        h = sc_fnv1a_double(h, d[i].center.y);
        h = sc_fnv1a_double(h, d[i].center.z);
        h = sc_fnv1a_double(h, d[i].radius);
    }
    return h;
#endif
}

uint64_t sc_fnv1a_float(uint64_t h, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return sc_fnv1a_u32(h, u);
}
