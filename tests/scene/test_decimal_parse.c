/* test_decimal_parse.c — the droplet CSV's number parser and formatter
 * against the C library, bit for bit.
 *
 * decimal_parse (src/scene/decimal_parse.c) must give strtod's double and
 * strtod's end pointer for every text: checked over random doubles printed
 * every way printf can (%.Pg, %.Pe, %.Pf), random digit strings (leading
 * zeros, points, exponents), the halfway points between doubles that its
 * fast path must leave to strtod, and a list of edge cases (signed zeros,
 * subnormals, overflow, hex, inf, nan, spaces, partial exponents). The
 * fast path must also be taken, for most plain decimals: else the test
 * would hold nothing but strtod against itself.
 *
 * decimal_format_shortest must give the text of the first of %.15g,
 * %.16g, %.17g (snprintf) that strtod reads back to the same bits.
 *
 * And the fast path must switch itself off where its argument does not
 * hold: another rounding mode, x87 precision control at 53 bits. */
#include <fenv.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decimal_format.h"
#include "decimal_parse.h"
#include "harness.h"

__extension__ typedef unsigned __int128 u128;

static size_t parsed, fast_taken, mismatches;

static uint64_t bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

/* One text: decimal_parse against strtod (value bits and end). Returns
 * whether the fast path took it. */
static int check_text(const char *text, int fast)
{
    char *want_end = NULL, *got_end = NULL;
    double want = strtod(text, &want_end);
    double got = decimal_parse(text, &got_end, fast);
    parsed++;
    if (bits(got) != bits(want) || got_end != want_end) {
        if (mismatches++ < 20)
            printf("FAIL: \"%s\": strtod %a (end +%td), decimal_parse %a (end +%td)\n", text,
                   want, want_end - text, got, got_end - text);
    }
    double v;
    char *end;
    int taken = fast && decimal_parse_fast(text, &end, &v);
    fast_taken += (size_t)taken;
    return taken;
}

static double random_double(th_rng *r)
{
    for (;;) {
        r->state = th_mix64(r->state);
        double v;
        memcpy(&v, &r->state, sizeof v);
        if (isfinite(v))
            return v;
    }
}

static void printf_forms(th_rng *rng, int fast, size_t count)
{
    char text[512];
    for (size_t i = 0; i < count; i++) {
        double v;
        switch (i % 4) {
        case 0: v = random_double(rng); break;
        case 1: v = 2.0 * th_uniform(rng) - 1.0; break;
        case 2: v = 1e-3 * exp(4.0 * (th_uniform(rng) - 0.5)); break;
        default: v = ldexp(th_uniform(rng), (int)(th_uniform(rng) * 400) - 200); break;
        }
        for (int p = 1; p <= 19; p++) {
            snprintf(text, sizeof text, "%.*g", p, v);
            check_text(text, fast);
        }
        snprintf(text, sizeof text, "%.*e", (int)(i % 21), v);
        check_text(text, fast);
        if (fabs(v) < 1e30) {
            snprintf(text, sizeof text, "%.*f", (int)(i % 26), v);
            check_text(text, fast);
        }
    }
}

/* Signs, leading zeros, points and exponents in every arrangement. */
static void digit_strings(th_rng *rng, int fast, size_t count)
{
    char text[128];
    size_t plain = 0, plain_fast = 0;
    for (size_t i = 0; i < count; i++) {
        size_t n = 0;
        double u = th_uniform(rng);
        if (u < 0.3)
            text[n++] = u < 0.2 ? '-' : '+';
        int lead = (int)(th_uniform(rng) * 4), a = (int)(th_uniform(rng) * 22),
            b = (int)(th_uniform(rng) * 22);
        for (int k = 0; k < lead; k++)
            text[n++] = '0';
        for (int k = 0; k < a; k++)
            text[n++] = (char)('0' + (int)(th_uniform(rng) * 10));
        int point = th_uniform(rng) < 0.8;
        if (point) {
            text[n++] = '.';
            for (int k = 0; k < b; k++)
                text[n++] = (char)('0' + (int)(th_uniform(rng) * 10));
        }
        if (th_uniform(rng) < 0.5) {
            text[n++] = th_uniform(rng) < 0.5 ? 'e' : 'E';
            double s = th_uniform(rng);
            if (s < 0.6)
                text[n++] = s < 0.4 ? '-' : '+';
            int e = (int)(th_uniform(rng) * 45);
            if (th_uniform(rng) < 0.9)
                n += (size_t)snprintf(text + n, sizeof text - n, "%d", e);
        }
        static const char tails[] = ",x .e-";
        if (th_uniform(rng) < 0.3)
            text[n++] = tails[(int)(th_uniform(rng) * 6)];
        text[n] = '\0';
        int taken = check_text(text, fast);
        if (a + b <= 15 && a + b > 0) {
            plain++;
            plain_fast += (size_t)taken;
        }
    }
    th_measure_le("digit strings of <= 15 digits left to strtod (fraction)",
                  plain ? 1.0 - (double)plain_fast / (double)plain : 1.0, 0.2);
}

/* Halfway points between doubles with at most 19 digits: integers m·2^s +
 * 2^(s-1) above 2^53, and their neighbours, written several ways. */
static void halfway_points(th_rng *rng, int fast, size_t count)
{
    char text[128];
    for (size_t i = 0; i < count; i++) {
        int s = 1 + (int)(th_uniform(rng) * 11); /* 2^53..2^64: ulp 2..2^11 */
        rng->state = th_mix64(rng->state);
        uint64_t m = (rng->state >> (64 - 53)) | ((uint64_t)1 << 52);
        uint64_t base = m << s;
        if ((base >> s) != m)
            continue;
        uint64_t half = base + ((uint64_t)1 << (s - 1));
        for (int delta = -1; delta <= 1; delta++) {
            unsigned long long v = (unsigned long long)(half + (uint64_t)(int64_t)delta);
            snprintf(text, sizeof text, "%llu", v);
            check_text(text, fast);
            snprintf(text, sizeof text, "%llue0", v);
            check_text(text, fast);
            if (v < 10000000000000000ull) { /* 16 digits: room for three more */
                snprintf(text, sizeof text, "%llu000e-3", v);
                check_text(text, fast);
                snprintf(text, sizeof text, "%llu001e-3", v);
                check_text(text, fast);
                snprintf(text, sizeof text, "-%llu999e-3", v);
                check_text(text, fast);
            }
            size_t len = (size_t)snprintf(text, sizeof text, "%llu", v);
            /* the same digits with the point moved and the exponent making up */
            memmove(text + 2, text + 1, len);
            text[1] = '.';
            snprintf(text + len + 1, sizeof text - len - 1, "e%zu", len - 1);
            check_text(text, fast);
        }
    }
}

/* Every exponent the fast paths take and a few beyond, with 15 to 19
 * random digits: a power of ten that were not exact, or a rounding done
 * twice, shows here. */
static void exponent_sweep(th_rng *rng, int fast, size_t per_exponent)
{
    char text[64];
    for (int e = -32; e <= 32; e++)
        for (size_t i = 0; i < per_exponent; i++) {
            rng->state = th_mix64(rng->state);
            int digits = 15 + (int)(i % 5);
            unsigned long long w = rng->state % 10000000000000000000ull;
            size_t n = (size_t)snprintf(text, sizeof text, "%llu", w);
            if ((int)n > digits)
                n = (size_t)digits;
            snprintf(text + n, sizeof text - n, "e%d", e);
            check_text(text, fast);
        }
}

/* Decimal texts just below and just above a halfway point M between two
 * doubles: w = floor(M / 10^k) or its successor, written "w e k", for
 * k = -32 .. 32 (exact in 128-bit integers). These are where a rounding
 * that is not exact shows. */
static void near_halfway(th_rng *rng, int fast, size_t per_exponent)
{
    char text[64];
    for (int k = -32; k <= 32; k++)
        for (size_t i = 0; i < per_exponent; i++) {
            rng->state = th_mix64(rng->state);
            u128 odd = (((u128)(rng->state >> 11)) << 1) | 1u;
            odd |= (u128)1 << 53; /* 2m + 1 with 54 bits */
            u128 w;
            if (k <= 0) { /* M = odd / 2^q, w = floor(M * 10^-k) */
                u128 p = 1;
                for (int j = 0; j < -k; j++)
                    p *= 10u;
                int q = 0;
                while ((odd * p) >> q >= ((u128)1 << 64))
                    q++;
                w = (odd * p) >> q;
            } else { /* M = odd * 2^q, w = floor(M / 10^k) */
                u128 p = 1;
                for (int j = 0; j < k; j++)
                    p *= 10u;
                int q = 0;
                while (q < 60 && ((odd << (q + 1)) / p) < ((u128)1 << 63))
                    q++;
                w = (odd << q) / p;
            }
            for (int up = 0; up <= 1; up++) {
                unsigned long long v = (unsigned long long)(w + (unsigned)up);
                snprintf(text, sizeof text, "%llue%d", v, k);
                check_text(text, fast);
            }
        }
}

static void edge_cases(int fast)
{
    static const char *const texts[] = {
        "0", "-0", "+0", "0.0", "-0.0e10", "0e999999", "-0e-999999", "00000", ".0", "0.",
        "1", "-1", "+1", "1.", ".5", "-.5e-3", "5.e2", "1e", "1e+", "1e-", "1E5", "1e+5x",
        "1.5.3", "1,5", "1 5", "1e5e3", "1e5.3", "1ee5", "1.e", "-", "+", ".", "-.", "+.",
        "", " 1", "\t1", "\v1", "\f1", "\r1", "- 1", "+-1", "-+1", "--1", "x", "e5", ".e5",
        "0x1p-3", "0X1.8P1", "-0x10", "0x", "0xg", "0x.p", "inf", "-inf", "+INF",
        "infinity", "INFINITYx", "infx", "nan", "-nan", "NAN(123)", "nan(abc", "nanx",
        "1e308", "1.7976931348623157e308", "1.7976931348623158e308",
        "1.7976931348623159e308", "1e309", "-1e309", "4.9406564584124654e-324",
        "2.4703282292062327e-324", "2.4703282292062328e-324", "1e-400", "-1e-400",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "2.2250738585072014e-308",
        "9007199254740992", "9007199254740993", "9007199254740994", "9007199254740995",
        "9007199254740993.0", "9007199254740992.5", "18014398509481985",
        "123456789012345678", "1234567890123456789", "12345678901234567890",
        "18446744073709551615", "18446744073709551616", "9223372036854775807",
        "9223372036854775808", "9223372036854776833", "9223372036854777856",
        "1e22", "1e23", "1e27", "1e28", "1e-22", "1e-23", "1e-27", "1e-28",
        "9999999999999999999e27", "9999999999999999999e-27", "1000000000000000000e27",
        "0.1", "0.2", "0.3", "0.7", "3.14159265358979323846", "2.718281828459045",
        "0.000000000000000000000000000001", "100000000000000000000000000000",
        "8.98846567431158e307", "5e-324", "1.5e-3", "-0.12345678901234567",
        "0.0012345678901234567", "1.2345678901234567e-05", "99999999999999999999",
        "0.9999999999999999999", "1.0000000000000000001", "7.2057594037927933e16",
        "1e00000000000000000000000000000000001", "1e-00000000000000000000000000000000001",
        "0.0000000000000000000000000000000000000000000000000000000000000000000000001",
    };
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++)
        check_text(texts[i], fast);
    /* very long texts: thousands of zeros before or after a digit */
    size_t n = 30000;
    char *t = malloc(n + 8);
    if (!t)
        return;
    memset(t, '0', n);
    t[0] = '0';
    t[1] = '.';
    t[n - 1] = '1';
    t[n] = '\0';
    check_text(t, fast);
    t[0] = '1';
    t[1] = '0';
    check_text(t, fast);
    memcpy(t + n, "e-29990", 8);
    check_text(t, fast);
    free(t);
}

/* The reference: snprintf %.15g, %.16g, %.17g, the first that strtod reads
 * back to v's bits. */
static void reference_shortest(double v, char out[32])
{
    for (int p = 15; p <= 17; p++) {
        snprintf(out, 32, "%.*g", p, v);
        if (bits(strtod(out, NULL)) == bits(v))
            return;
    }
}

static void check_format(double v, int fast, size_t *bad)
{
    char want[32], got[DECIMAL_FORMAT_SIZE];
    reference_shortest(v, want);
    size_t len = decimal_format_shortest(v, got, fast);
    if (strcmp(want, got) != 0 || len != strlen(got)) {
        if ((*bad)++ < 20)
            printf("FAIL: %a: snprintf gives \"%s\", decimal_format_shortest \"%s\"\n", v, want,
                   got);
    }
}

static void formats(th_rng *rng, int fast, size_t count)
{
    size_t bad = 0, checked = 0;
    static const double edges[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e-3, DBL_MAX, -DBL_MAX,
                                   DBL_MIN, 4.9406564584124654e-324, 2.2250738585072009e-308,
                                   9007199254740992.0, 9007199254740994.0, 1e15, 1e16, 1e17,
                                   1e21, 1e22, 1e23, 123456789012345678.0, 0.3, 2.0 / 3.0,
                                   1e-4, 9.9999999999999995e-5, 1e-5, 99999.5, 999999999999999.9};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++, checked++)
        check_format(edges[i], fast, &bad);
    for (int k = -323; k <= 308; k++, checked += 3) {
        double p = pow(10.0, k);
        check_format(p, fast, &bad);
        check_format(nextafter(p, 0.0), fast, &bad);
        check_format(nextafter(p, INFINITY), fast, &bad);
    }
    for (size_t i = 0; i < count; i++, checked += 3) {
        check_format(random_double(rng), fast, &bad);
        check_format(2.0 * th_uniform(rng) - 1.0, fast, &bad);
        check_format(ldexp(th_uniform(rng), (int)(th_uniform(rng) * 2100) - 1075), fast, &bad);
    }
    printf("decimal_format_shortest: %zu doubles against snprintf\n", checked);
    th_measure_le("texts differing from the %.15g/%.16g/%.17g reference", (double)bad, 0.0);
}

#if defined(__x86_64__) && defined(__GNUC__)
static void set_x87_precision(unsigned bits_code)
{
    unsigned short cw;
    __asm__ volatile("fnstcw %0" : "=m"(cw));
    cw = (unsigned short)((cw & ~0x300u) | (bits_code << 8));
    __asm__ volatile("fldcw %0" : : "m"(cw));
}
#endif

static void environment_checks(void)
{
    th_check(decimal_fast_available(), "the fast path is off in the default environment");
    int modes[3] = {FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO};
    for (int m = 0; m < 3; m++) {
        if (fesetround(modes[m]) != 0)
            continue;
        int on = decimal_fast_available();
        fesetround(FE_TONEAREST);
        th_check(!on, "the fast path stays on under rounding mode %d", modes[m]);
    }
#if defined(__x86_64__) && defined(__GNUC__)
    set_x87_precision(2); /* 53-bit significands */
    int on = decimal_fast_available();
    set_x87_precision(3); /* 64 bits, the default */
    th_check(!on, "the fast path stays on with x87 precision control at 53 bits");
    printf("fast path off under other rounding modes and at 53-bit x87 precision\n");
#endif
}

int main(void)
{
    int fast = decimal_fast_available();
    environment_checks();
    th_rng rng = th_rng_seeded(20240601);
    printf_forms(&rng, fast, 40000);
    digit_strings(&rng, fast, 400000);
    halfway_points(&rng, fast, 40000);
    exponent_sweep(&rng, fast, 4000);
    near_halfway(&rng, fast, 4000);
    edge_cases(fast);
    printf("decimal_parse: %zu texts against strtod, %zu by the fast path\n", parsed, fast_taken);
    th_measure_le("texts whose value or end differ from strtod's", (double)mismatches, 0.0);
    th_measure_le("texts left to strtod (fraction; the fast path must be used)",
                  1.0 - (double)fast_taken / (double)parsed, 0.5);
    formats(&rng, fast, 100000);
    return th_finish("test_decimal_parse");
}
