/* decimal_parse.c — strtod, bit for bit, with a fast path for the plain
 * decimals a droplet CSV is made of ("-0.12345678901234567", "1.5e-3").
 *
 * The fast path takes an optional sign, at most 19 significant digits with
 * an optional point and an optional exponent: the value is x = w · 10^e,
 * w < 2^64, and strtod's answer is x rounded to the nearest double.
 *  - w <= 2^53 and |e| <= 22: w and 10^|e| are exact doubles, so one
 *    double multiplication or division rounds x once: the answer
 *    (Clinger's fast path).
 *  - |e| <= 27: w and 10^|e| are exact in long double's 64-bit significand
 *    (5^27 < 2^64), so one long double operation rounds x to p. Rounding is
 *    monotone and every halfway point between two doubles has 54 bits, so
 *    x and p lie on the same side of each halfway point p is not equal to:
 *    rounding p to double gives the answer, unless p IS a halfway point.
 * A p on a halfway point, and every other text (hex, inf, nan, leading
 * spaces, more digits, larger exponents), goes to strtod.
 *
 * That needs rounding to nearest (x87 and SSE), a 64-bit long double
 * significand (x87 precision control left at 64 bits) and '.' as strtod's
 * decimal point: decimal_fast_available() checks them where a read
 * begins, since a host program can change each. tests/scene/
 * test_decimal_parse.c holds the value and the end pointer to strtod's
 * over millions of strings. */
#include "decimal_parse.h"

#include <fenv.h>
#include <float.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

enum { MAX_DIGITS = 19, MAX_POWER = 27 };

#if LDBL_MANT_DIG >= 64
static const long double powers_of_ten[MAX_POWER + 1] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};
#endif

int decimal_fast_available(void)
{
#if LDBL_MANT_DIG >= 64
    /* x87 precision control set to 53 bits would round 1 + 2^-63 to 1. */
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    const struct lconv *lc = localeconv();
    int nearest = fegetround() == FE_TONEAREST;
#if defined(__SSE2__)
    /* The double path rounds in SSE, whose mode (MXCSR bits 13-14) a
     * program can set apart from the x87 one fegetround reads. */
    nearest = nearest && (_mm_getcsr() & 0x6000u) == 0;
#endif
    return one + tiny != one && nearest && lc && lc->decimal_point &&
           strcmp(lc->decimal_point, ".") == 0;
#else
    return 0;
#endif
}

/* Exact doubles: 2^53 and 10^0 .. 10^22 (5^22 < 2^53). */
#define SMALL_W ((uint64_t)1 << 53)
enum { SMALL_POWER = 22 };
static const double small_powers[SMALL_POWER + 1] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#if LDBL_MANT_DIG >= 64
/* x lies exactly halfway between two doubles (x is normal: the fast path's
 * values are within 1e-27 .. 2e46). */
static int on_midpoint(long double x)
{
#if LDBL_MANT_DIG == 64 && (defined(__x86_64__) || defined(__i386__))
    /* x87 extended: the first 8 bytes are the explicit 64-bit significand;
     * a double keeps its top 53 bits, so a midpoint ends in 1 and ten 0s. */
    uint64_t m;
    memcpy(&m, &x, sizeof m);
    return (m & 0x7FF) == 0x400;
#else
    double d = (double)x;
    long double back = d;
    if (back == x)
        return 0;
    double next = nextafter(d, back < x ? INFINITY : -INFINITY);
    return ((long double)d + (long double)next) * 0.5L == x;
#endif
}
#endif

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

int decimal_parse_fast(const char *p, char **end, double *out)
{
#if LDBL_MANT_DIG >= 64
    const char *s = p;
    int negative = *s == '-';
    if (*s == '-' || *s == '+')
        s++;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X'))
        return 0; /* hexadecimal: strtod's */
    uint64_t w = 0;
    int digits = 0, seen = 0;
    long exponent = 0; /* of the last digit kept */
    for (; is_digit(*s); s++, seen = 1) {
        if (w == 0 && *s == '0')
            continue;
        if (++digits > MAX_DIGITS)
            return 0;
        w = 10 * w + (uint64_t)(*s - '0');
    }
    if (*s == '.') {
        for (s++; is_digit(*s); s++, seen = 1) {
            if (exponent < -100000)
                return 0; /* a long run of zeros: strtod's */
            exponent--;
            if (w == 0 && *s == '0')
                continue;
            if (++digits > MAX_DIGITS)
                return 0;
            w = 10 * w + (uint64_t)(*s - '0');
        }
    }
    if (!seen)
        return 0; /* no digits: "inf", "nan", ".", "-" ... */
    if (*s == 'e' || *s == 'E') {
        const char *e = s + 1;
        int exponent_negative = *e == '-';
        if (*e == '-' || *e == '+')
            e++;
        if (is_digit(*e)) { /* else the 'e' is not part of the number */
            long value = 0;
            for (; is_digit(*e); e++)
                if (value < 100000)
                    value = 10 * value + (*e - '0');
            exponent += exponent_negative ? -value : value;
            s = e;
        }
    }
    double d;
    if (w == 0) {
        d = 0.0;
    } else if (w <= SMALL_W && exponent >= -SMALL_POWER && exponent <= SMALL_POWER) {
        /* w and 10^|e| exact in double: one rounding, in double (Clinger) */
        d = exponent >= 0 ? (double)w * small_powers[exponent]
                          : (double)w / small_powers[-exponent];
    } else if (exponent >= -MAX_POWER && exponent <= MAX_POWER) {
        long double x = exponent >= 0 ? (long double)w * powers_of_ten[exponent]
                                      : (long double)w / powers_of_ten[-exponent];
        if (on_midpoint(x))
            return 0; /* strtod decides */
        d = (double)x;
    } else {
        return 0;
    }
    *out = negative ? -d : d;
    *end = (char *)(uintptr_t)s;
    return 1;
#else
    (void)p;
    (void)end;
    (void)out;
    return 0;
#endif
}

double decimal_parse(const char *p, char **end, int fast)
{
    double v;
    if (fast && decimal_parse_fast(p, end, &v))
        return v;
    return strtod(p, end);
}
