/* image_memory.h — the one zeroed block a render result's planes live in
 * (image_memory.c). Private to src/render. */
#ifndef DROPREF_SRC_RENDER_IMAGE_MEMORY_H
#define DROPREF_SRC_RENDER_IMAGE_MEMORY_H

#include <stddef.h>

typedef struct image_block {
    void *bytes;
    size_t size;   /* what was mapped (0: from calloc) */
} image_block;

/* `bytes` zeroed bytes, 64-byte aligned; NULL when out of memory. */
void *image_block_alloc(image_block *b, size_t bytes);
/* Releases what image_block_alloc gave; safe on a zeroed block. */
void image_block_free(image_block *b);

#endif
