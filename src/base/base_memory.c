/* base_memory.c — base_malloc_filled_later (base_memory.h). */
#define _DEFAULT_SOURCE /* madvise, MADV_HUGEPAGE, MADV_POPULATE_WRITE */
#include "base_memory.h"

#include <stdint.h>
#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

/* Below this the faults cost little next to the work of filling it. */
static const size_t BIG_BLOCK = (size_t)4 << 20;

void *base_malloc_filled_later(size_t bytes)
{
    void *p = malloc(bytes);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (p && bytes >= BIG_BLOCK) {
        const uintptr_t huge = (uintptr_t)2 << 20, page = 4096;
        uintptr_t lo = ((uintptr_t)p + huge - 1) & ~(huge - 1);
        uintptr_t hi = ((uintptr_t)p + bytes) & ~(huge - 1);
        if (hi > lo)
            (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#if defined(MADV_POPULATE_WRITE)
        uintptr_t first = ((uintptr_t)p + page - 1) & ~(page - 1);
        uintptr_t last = ((uintptr_t)p + bytes) & ~(page - 1);
        if (last > first)
            (void)madvise((void *)first, last - first, MADV_POPULATE_WRITE);
#endif
    }
#endif
    return p;
}
