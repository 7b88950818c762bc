/* base_clock.c — base_clock_seconds(). */
#include "base_clock.h"

#include <time.h>

double base_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
