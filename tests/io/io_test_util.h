/* io_test_util.h — scratch directories and independent reference math for
 * the io tests. Nothing here calls or copies the implementation under test:
 * the half and sRGB conversions are written from their definitions. */
#ifndef DROPREF_TESTS_IO_TEST_UTIL_H
#define DROPREF_TESTS_IO_TEST_UTIL_H

#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A fresh directory under $TMPDIR (or /tmp); exits on failure. */
static inline void tu_make_dir(char *dir, size_t size, const char *tag)
{
    const char *base = getenv("TMPDIR");
    int n = snprintf(dir, size, "%s/dropref-%s-XXXXXX",
                     base && base[0] ? base : "/tmp", tag);
    if (n < 0 || (size_t)n >= size || !mkdtemp(dir)) {
        perror("mkdtemp");
        exit(EXIT_FAILURE);
    }
}

static inline void tu_join(char *out, size_t size, const char *dir,
                           const char *name)
{
    int n = snprintf(out, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size) {
        fprintf(stderr, "path too long: %s/%s\n", dir, name);
        exit(EXIT_FAILURE);
    }
}

/* Number of entries in dir whose name contains needle ("" counts all). */
static inline int tu_count_entries(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        if (strstr(e->d_name, needle))
            n++;
    }
    closedir(d);
    return n;
}

/* Removes the files in dir (one level; subdirectories with rmdir) and dir. */
static inline void tu_remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        char path[4096];
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            tu_join(path, sizeof path, dir, e->d_name);
            if (unlink(path) != 0)
                rmdir(path);
        }
        closedir(d);
    }
    rmdir(dir);
}

static inline uint32_t tu_float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static inline float tu_bits_float(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* IEEE 754 binary32 -> binary16, round to nearest, ties to even, done on the
 * integer bit pattern: 24-bit significand shifted right with explicit
 * guard/sticky logic. Overflow -> infinity, NaN stays NaN. */
static inline uint16_t tu_float_to_half(float f)
{
    uint32_t x = tu_float_bits(f);
    uint16_t sign = (uint16_t)((x >> 16) & 0x8000u);
    uint32_t exponent = (x >> 23) & 0xFFu;
    uint32_t mantissa = x & 0x7FFFFFu;
    if (exponent == 0xFFu) /* inf or NaN */
        return (uint16_t)(sign | 0x7C00u | (mantissa ? 0x200u : 0u));
    if (exponent == 0 && mantissa == 0)
        return sign;
    /* value = significand * 2^(e2), significand an integer < 2^24 */
    uint32_t significand = exponent ? (mantissa | 0x800000u) : mantissa;
    int e2 = exponent ? (int)exponent - 150 : -149;
    /* half: value = q * 2^(hexp - 25) for normals (q in [2^10, 2^11)),
     * q * 2^-24 for subnormals. Find the shift that makes the result a
     * half significand of the right scale. */
    int shift; /* how far to shift significand right */
    /* unbiased exponent of the leading bit */
    int lead = 0;
    for (uint32_t s = significand; s > 1; s >>= 1)
        lead++;
    int unbiased = e2 + lead;
    if (unbiased >= -14)
        shift = lead - 10; /* keep 11 bits */
    else
        shift = -24 - e2;  /* subnormal: units of 2^-24 */
    uint32_t q;
    if (shift <= 0) {
        q = significand << -shift;
    } else if (shift > 31) {
        q = 0;
    } else {
        uint32_t kept = significand >> shift;
        uint32_t rest = significand & ((1u << shift) - 1u);
        uint32_t halfway = 1u << (shift - 1);
        q = kept + (rest > halfway || (rest == halfway && (kept & 1u)));
    }
    int hexp; /* biased half exponent */
    if (unbiased >= -14) {
        hexp = unbiased + 15;
        if (q == 0x800u) { /* rounding carried into the next binade */
            q = 0x400u;
            hexp++;
        }
        if (hexp >= 31)
            return (uint16_t)(sign | 0x7C00u);
        return (uint16_t)(sign | (uint32_t)hexp << 10 | (q & 0x3FFu));
    }
    /* subnormal; q == 0x400 means it rounded up to the smallest normal,
     * which the bit pattern below encodes correctly as exponent 1. */
    return (uint16_t)(sign | q);
}

/* binary16 -> its exact value as a double, from the definition. */
static inline double tu_half_value(uint16_t h)
{
    double sign = (h & 0x8000u) ? -1.0 : 1.0;
    int e = (h >> 10) & 0x1F;
    int m = h & 0x3FF;
    if (e == 31)
        return m ? (double)NAN : sign * (double)INFINITY;
    if (e == 0)
        return sign * ldexp((double)m, -24);
    return sign * ldexp((double)(m + 1024), e - 25);
}

/* Inverse BT.709 transfer function, from ITU-R BT.709. */
static inline double tu_linear_from_rec709(double v)
{
    return v < 0.081 ? v / 4.5 : pow((v + 0.099) / 1.099, 1.0 / 0.45);
}

/* sRGB transfer functions (IEC 61966-2-1), from the standard's formulas. */
static inline double tu_srgb_from_linear(double v)
{
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

static inline double tu_linear_from_srgb(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

#endif
