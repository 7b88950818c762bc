/* decimal_format.c — the shortest of "%.15g", "%.16g", "%.17g" that reads
 * back to the same double, with one snprintf instead of three.
 *
 * snprintf("%.16e") gives the 17 significant digits of v correctly rounded.
 * The 16- and 15-digit roundings are read off those digits: the digits
 * dropped say on which side of the half the exact value lies, except when
 * they are exactly "5" or "50" (the exact value may be just below or just
 * above the half), where snprintf gives that precision itself. The first
 * candidate that parses back to v's bits (decimal_parse, which is strtod
 * bit for bit) is written in %g's style, so the text is the one
 * snprintf("%.Pg") would give for that P. tests/scene/test_decimal_parse.c
 * compares it with the three-snprintf reference. */
#include "decimal_format.h"

#include "decimal_parse.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_DIGITS = 17 };

/* Significant digits and the decimal exponent of the first one. */
typedef struct decimal {
    char digits[MAX_DIGITS];
    int count;
    int exponent;
    int negative;
} decimal;

/* v's digits at `precision` significant digits, by snprintf (%.{P-1}e). */
static void exact_digits(double v, int precision, decimal *out)
{
    char text[48];
    snprintf(text, sizeof text, "%.*e", precision - 1, v);
    const char *p = text;
    out->negative = *p == '-';
    if (*p == '-')
        p++;
    out->count = 0;
    for (; *p && *p != 'e'; p++)
        if (*p >= '0' && *p <= '9' && out->count < MAX_DIGITS)
            out->digits[out->count++] = *p;
    out->exponent = *p == 'e' ? atoi(p + 1) : 0;
}

/* The 17 digits of `full` rounded to `precision` (< 17) digits; 0 when the
 * dropped digits are exactly a half, which the digits cannot settle. */
static int round_digits(const decimal *full, int precision, decimal *out)
{
    int dropped = full->count - precision;
    const char *tail = full->digits + precision;
    if (tail[0] == '5') {
        int rest_zero = 1;
        for (int k = 1; k < dropped; k++)
            rest_zero &= tail[k] == '0';
        if (rest_zero)
            return 0;
    }
    *out = *full;
    out->count = precision;
    if (tail[0] >= '5') {
        int k = precision - 1;
        for (; k >= 0 && out->digits[k] == '9'; k--)
            out->digits[k] = '0';
        if (k >= 0) {
            out->digits[k]++;
        } else { /* 99...9 -> 100...0: one more power of ten */
            out->digits[0] = '1';
            out->exponent++;
        }
    }
    return 1;
}

/* The text snprintf("%.Pg") gives for these P = d->count digits: fixed
 * notation when -4 <= exponent < P, else d.ddde±XX; trailing zeros of the
 * fraction and a bare point removed. */
static size_t write_g(const decimal *d, char *out)
{
    int n = d->count;
    while (n > 1 && d->digits[n - 1] == '0')
        n--;
    size_t len = 0;
    if (d->negative)
        out[len++] = '-';
    int x = d->exponent;
    if (x >= -4 && x < d->count) {
        if (x < 0) {
            out[len++] = '0';
            out[len++] = '.';
            for (int k = 0; k < -x - 1; k++)
                out[len++] = '0';
            for (int k = 0; k < n; k++)
                out[len++] = d->digits[k];
        } else {
            for (int k = 0; k <= x; k++)
                out[len++] = k < n ? d->digits[k] : '0';
            if (n > x + 1) {
                out[len++] = '.';
                for (int k = x + 1; k < n; k++)
                    out[len++] = d->digits[k];
            }
        }
    } else {
        out[len++] = d->digits[0];
        if (n > 1) {
            out[len++] = '.';
            for (int k = 1; k < n; k++)
                out[len++] = d->digits[k];
        }
        out[len++] = 'e';
        out[len++] = x < 0 ? '-' : '+';
        int a = x < 0 ? -x : x;
        if (a >= 100)
            out[len++] = (char)('0' + a / 100);
        out[len++] = (char)('0' + a / 10 % 10);
        out[len++] = (char)('0' + a % 10);
    }
    out[len] = '\0';
    return len;
}

static int reads_back(const char *text, double v, int fast)
{
    char *end;
    double back = decimal_parse(text, &end, fast);
    uint64_t a, b;
    memcpy(&a, &back, sizeof a);
    memcpy(&b, &v, sizeof b);
    return a == b;
}

size_t decimal_format_shortest(double v, char out[DECIMAL_FORMAT_SIZE], int fast)
{
    decimal full, cut;
    exact_digits(v, MAX_DIGITS, &full);
    if (full.count != MAX_DIGITS) /* inf or nan: snprintf's own words */
        return (size_t)snprintf(out, DECIMAL_FORMAT_SIZE, "%.17g", v);
    for (int precision = 15; precision < MAX_DIGITS; precision++) {
        if (!round_digits(&full, precision, &cut))
            exact_digits(v, precision, &cut);
        size_t len = write_g(&cut, out);
        if (reads_back(out, v, fast))
            return len;
    }
    return write_g(&full, out);
}
