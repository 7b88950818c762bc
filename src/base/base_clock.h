/* base_clock.h — the monotonic clock every layer times its work with
 * (render statistics, BVH builds, GL passes). Internal: not installed. */
#ifndef DROPREF_BASE_CLOCK_H
#define DROPREF_BASE_CLOCK_H

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin: differences only). */
double base_clock_seconds(void);

/* The calling thread's CPU seconds (CLOCK_THREAD_CPUTIME_ID; differences
 * only): what a piece of work cost, whatever else the machine runs. */
double base_clock_thread_seconds(void);

#endif
