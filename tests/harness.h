/* harness.h — the few helpers every dropref test program uses.
 *
 * A test prints what it measured next to the threshold it is held to, and
 * exits non-zero when any check failed. Each test executable includes this
 * once; the counters are file-static to that program (no library state).
 */
#ifndef DROPREF_TEST_HARNESS_H
#define DROPREF_TEST_HARNESS_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

static int th_checks;
static int th_failures;

/* Records one check; prints the message only when it fails. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline int th_check(int ok, const char *fmt, ...)
{
    th_checks++;
    if (!ok) {
        va_list ap;
        va_start(ap, fmt);
        th_failures++;
        fputs("FAIL: ", stdout);
        vprintf(fmt, ap);
        fputc('\n', stdout);
        va_end(ap);
    }
    return ok;
}

/* Prints a measured quantity against its threshold and checks it:
 * "name: measured 1.2e-15 (limit 1e-13) ok". */
static inline int th_measure_le(const char *name, double measured, double limit)
{
    int ok = measured <= limit; /* NaN fails */
    printf("%-56s measured %.6g (limit %.3g) %s\n", name, measured, limit,
           ok ? "ok" : "FAIL");
    th_checks++;
    if (!ok)
        th_failures++;
    return ok;
}

/* Prints the summary line and returns the process exit status. */
static inline int th_finish(const char *test_name)
{
    printf("%s: %d checks, %d failed\n", test_name, th_checks, th_failures);
    return th_failures ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* A small counter-based generator (splitmix64): one seed per iteration, so a
 * failing case can be replayed alone. */
static inline unsigned long long th_mix64(unsigned long long x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

typedef struct th_rng {
    unsigned long long state;
} th_rng;

static inline th_rng th_rng_seeded(unsigned long long seed)
{
    th_rng r = {th_mix64(seed)};
    return r;
}

/* Uniform in [0, 1). */
static inline double th_uniform(th_rng *r)
{
    r->state = th_mix64(r->state);
    return (double)(r->state >> 11) * 0x1.0p-53;
}

#endif
