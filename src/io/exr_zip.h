/* exr_zip.h — the EXR writer's ZIP chunk compression (exr_zip.c). Private
 * to src/io. */
#ifndef DROPREF_SRC_IO_EXR_ZIP_H
#define DROPREF_SRC_IO_EXR_ZIP_H

#include <stddef.h>
#include <stdint.h>

#include <OpenEXR/openexr.h>

/* OpenEXR's ZIP preprocessing of a chunk's packed bytes (the file format's,
 * as the OpenEXR library does it): the bytes at even offsets, then those at
 * odd offsets, then each byte replaced by its difference to the one before
 * plus 128 (mod 256), the first kept. out and in must not overlap. */
void exr_zip_predict(uint8_t *out, const uint8_t *in, size_t n);

/* An encode pipeline's compress_fn for EXR_COMPRESSION_ZIP: predicts the
 * packed bytes into the pipeline's scratch buffer and deflates them with
 * zlib at `level` into its compressed buffer, exactly the stream OpenEXR's
 * own ZIP writes; a chunk that would not shrink is stored as packed, as the
 * format requires. The pipeline's alloc_fn/free_fn must be
 * exr_zip_alloc/exr_zip_free (the buffers it grows are the pipeline's). */
exr_result_t exr_zip_compress(exr_encode_pipeline_t *encoder, int level);

void *exr_zip_alloc(exr_transcoding_pipeline_buffer_id_t id, size_t size);
void exr_zip_free(exr_transcoding_pipeline_buffer_id_t id, void *p);

#endif
