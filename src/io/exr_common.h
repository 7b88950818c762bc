/* exr_common.h — what the EXR writer and reader share (private to src/io):
 * our own file descriptor behind OpenEXR's stream callbacks, and collection
 * of OpenEXR's detailed error text for the dr_error message.
 *
 * We hand OpenEXR read/write callbacks instead of a file name so that (a) the
 * writer writes into the dr_atomic_file temp it already holds and (b) the
 * context's user data is guaranteed to be our dr_exr_stream, which the error
 * handler needs to store the message without any global state. */
#ifndef DROPREF_SRC_IO_EXR_COMMON_H
#define DROPREF_SRC_IO_EXR_COMMON_H

#include <openexr.h>

#include "dropref/dr_error.h"

typedef struct dr_exr_stream {
    int fd;
    char message[512]; /* OpenEXR's first detailed error, "" if none */
} dr_exr_stream;

/* Initialiser for a context reading (for_write = 0) or writing stream->fd. */
exr_context_initializer_t dr_exr_stream_initializer(dr_exr_stream *stream,
                                                     int for_write);

/* Sets err to "<path>: <what>: <OpenEXR detail or default message>" and
 * returns status. */
dr_status dr_exr_fail(dr_error *err, dr_status status,
                      const dr_exr_stream *stream, exr_result_t rv,
                      const char *path, const char *what);

#endif
