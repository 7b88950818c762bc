/* base_memory.h — large arrays the caller is about to write whole (the
 * droplets of a scene). Internal: not installed. */
#ifndef DROPREF_BASE_MEMORY_H
#define DROPREF_BASE_MEMORY_H

#include <stddef.h>

/* malloc(bytes), then, for a large block on Linux, the pages asked for as
 * huge pages and made present in one call (madvise MADV_HUGEPAGE and
 * MADV_POPULATE_WRITE), instead of one fault per 4 KiB page as the writes
 * first touch them. Faults are costly under virtualisation: on the
 * development machine (a VM) 320 MiB took 2.7 s to fault in page by page
 * and 0.07 s this way. The advice may be refused; the block is the same.
 * Free it with free(). */
void *base_malloc_filled_later(size_t bytes);

#endif
