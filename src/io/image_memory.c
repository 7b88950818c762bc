/* image_memory.c — a render result's planes in one zeroed block, on huge
 * pages where the kernel offers them.
 *
 * A render writes every plane of its result once (31 float planes at 4
 * spp): with one calloc per plane each 4 KiB page is a page fault on first
 * write, about ten thousand for a 640×480 image, which on a virtual machine
 * cost a fifth of a small render's time (measured with perf: task-clock
 * about 780 ms against 600 ms with the planes on 2 MiB pages). So a large
 * block is mapped anonymously (zero-filled) and, on Linux, marked
 * MADV_HUGEPAGE: the kernel backs it with transparent huge pages when its
 * policy is "always" or "madvise", else it stays a plain mapping. Small
 * blocks come from calloc. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS, MADV_HUGEPAGE */
#include "image_memory.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

/* Below this a mapping is not worth it (and a huge page would be mostly
 * unused). */
enum { MAP_AT_LEAST = 4 << 20, HUGE_PAGE = 2 << 20 };

void *image_block_alloc(image_block *b, size_t bytes)
{
    b->bytes = NULL;
    b->size = 0;
    if (bytes < MAP_AT_LEAST) {
        void *p = NULL;
        if (posix_memalign(&p, 64, bytes ? bytes : 1) != 0)
            return NULL;
        b->bytes = memset(p, 0, bytes);
        return b->bytes;
    }
    if (bytes > SIZE_MAX - HUGE_PAGE)
        return NULL;
    size_t size = (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
    void *p = mmap(NULL, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        return NULL;
#ifdef MADV_HUGEPAGE
    (void)madvise(p, size, MADV_HUGEPAGE); /* advice: without it, plain pages */
#endif
    b->bytes = p;
    b->size = size;
    return p;
}

void image_block_free(image_block *b)
{
    if (!b->bytes)
        return;
    if (b->size)
        munmap(b->bytes, b->size);
    else
        free(b->bytes);
    b->bytes = NULL;
    b->size = 0;
}
