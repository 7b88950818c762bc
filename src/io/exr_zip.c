/* exr_zip.c — ZIP chunks for the EXR writer.
 *
 * OpenEXR 3.1's Core does the format's ZIP preprocessing (split the bytes
 * at even and odd offsets, then a running difference) in a byte loop with a
 * branch per byte; for a 31-channel float render that loop cost about as
 * much as deflating the chunk. Here it is one branch-free pass the compiler
 * vectorises, and the deflate is zlib's compress2 at the file's level, as
 * the Core calls it, so the stream is the same. (libdeflate was measured
 * too: at these levels it was no faster on this data.) */
#include "exr_zip.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* out[k] is the split stream's byte k minus byte k − 1, read straight from
 * `in` (even offsets 2j first, then odd offsets 2j + 1): no dependency
 * between iterations. */
void exr_zip_predict(uint8_t *restrict out, const uint8_t *restrict in, size_t n)
{
    if (n == 0)
        return;
    size_t evens = (n + 1) / 2, odds = n / 2;
    out[0] = in[0];
    for (size_t j = 1; j < evens; j++)
        out[j] = (uint8_t)(in[2 * j] - in[2 * j - 2] + 128);
    if (odds == 0)
        return;
    out[evens] = (uint8_t)(in[1] - in[2 * (evens - 1)] + 128);
    for (size_t j = 1; j < odds; j++)
        out[evens + j] = (uint8_t)(in[2 * j + 1] - in[2 * j - 1] + 128);
}

void *exr_zip_alloc(exr_transcoding_pipeline_buffer_id_t id, size_t size)
{
    (void)id;
    return malloc(size ? size : 1);
}

void exr_zip_free(exr_transcoding_pipeline_buffer_id_t id, void *p)
{
    (void)id;
    free(p);
}

/* Grows one of the pipeline's buffers (kept across chunks; the pipeline
 * frees it with exr_zip_free). */
static int reserve(void **buffer, size_t *capacity, size_t size)
{
    if (*buffer && *capacity >= size)
        return 1;
    void *grown = malloc(size ? size : 1);
    if (!grown)
        return 0;
    free(*buffer);
    *buffer = grown;
    *capacity = size;
    return 1;
}

exr_result_t exr_zip_compress(exr_encode_pipeline_t *e, int level)
{
    size_t n = (size_t)e->packed_bytes;
    uLong bound = compressBound((uLong)n);
    if ((size_t)bound < n || !reserve(&e->scratch_buffer_1, &e->scratch_alloc_size_1, n) ||
        !reserve(&e->compressed_buffer, &e->compressed_alloc_size, bound))
        return EXR_ERR_OUT_OF_MEMORY;
    exr_zip_predict(e->scratch_buffer_1, e->packed_buffer, n);
    uLongf size = (uLongf)e->compressed_alloc_size;
    int z = compress2(e->compressed_buffer, &size, e->scratch_buffer_1, (uLong)n, level);
    if (z == Z_MEM_ERROR)
        return EXR_ERR_OUT_OF_MEMORY;
    /* A chunk whose stored size is its unpacked size is read as
     * uncompressed: one that does not shrink is stored packed. */
    if (z != Z_OK || (size_t)size >= n) {
        memcpy(e->compressed_buffer, e->packed_buffer, n);
        size = (uLongf)n;
    }
    e->compressed_bytes = (size_t)size;
    return EXR_ERR_SUCCESS;
}
