/* exr_common.c — stream callbacks and error capture for OpenEXR contexts. */
#include "exr_common.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* OpenEXR delivers errors through a callback rather than a return string;
 * keep the first one (the root cause — later ones are consequences). */
static void on_exr_error(exr_const_context_t ctxt, exr_result_t code,
                         const char *msg)
{
    void *user = NULL;
    if (exr_get_user_data(ctxt, &user) != EXR_ERR_SUCCESS || !user)
        return;
    dr_exr_stream *stream = user;
    if (stream->message[0])
        return;
    snprintf(stream->message, sizeof stream->message, "%s (%s)",
             msg ? msg : "", exr_get_error_code_as_string(code));
}

static int64_t stream_read(exr_const_context_t ctxt, void *user, void *buffer,
                           uint64_t size, uint64_t offset,
                           exr_stream_error_func_ptr_t error_cb)
{
    dr_exr_stream *stream = user;
    uint64_t done = 0;
    while (done < size) {
        ssize_t n = pread(stream->fd, (char *)buffer + done,
                          (size_t)(size - done), (off_t)(offset + done));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            error_cb(ctxt, EXR_ERR_READ_IO, "read failed: %s", strerror(errno));
            return -1;
        }
        if (n == 0)
            break; /* end of file: OpenEXR checks the count */
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

static int64_t stream_size(exr_const_context_t ctxt, void *user)
{
    (void)ctxt;
    const dr_exr_stream *stream = user;
    struct stat st;
    if (fstat(stream->fd, &st) != 0)
        return -1; /* unknown size: OpenEXR skips its size checks */
    return (int64_t)st.st_size;
}

static int64_t stream_write(exr_const_context_t ctxt, void *user,
                            const void *buffer, uint64_t size, uint64_t offset,
                            exr_stream_error_func_ptr_t error_cb)
{
    dr_exr_stream *stream = user;
    uint64_t done = 0;
    while (done < size) {
        ssize_t n = pwrite(stream->fd, (const char *)buffer + done,
                           (size_t)(size - done), (off_t)(offset + done));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            error_cb(ctxt, EXR_ERR_WRITE_IO, "write failed: %s", strerror(errno));
            return -1;
        }
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

exr_context_initializer_t dr_exr_stream_initializer(dr_exr_stream *stream,
                                                     int for_write)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    stream->message[0] = '\0';
    init.error_handler_fn = on_exr_error;
    init.user_data = stream;
    if (for_write) {
        init.write_fn = stream_write;
    } else {
        init.read_fn = stream_read;
        init.size_fn = stream_size;
    }
    return init;
}

dr_status dr_exr_fail(dr_error *err, dr_status status,
                      const dr_exr_stream *stream, exr_result_t rv,
                      const char *path, const char *what)
{
    const char *detail = stream && stream->message[0]
                             ? stream->message
                             : exr_get_default_error_message(rv);
    return dr_error_set(err, status, "%s: %s: %s", path, what, detail);
}
