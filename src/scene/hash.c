/* hash.c — FNV-1a 64, fed with explicit little-endian bytes so the scene
 * hash is the same on every machine. */
#include "scene_internal.h"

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

uint64_t sc_fnv1a_float(uint64_t h, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return sc_fnv1a_u32(h, u);
}
