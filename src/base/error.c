/* error.c — status names and message formatting (libc only). */
#include "dropref/dr_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *dr_status_name(dr_status status)
{
    switch (status) {
    case DR_OK: return "ok";
    case DR_ERR_INVALID: return "invalid argument";
    case DR_ERR_PARSE: return "parse error";
    case DR_ERR_IO: return "i/o error";
    case DR_ERR_NOMEM: return "out of memory";
    case DR_ERR_BACKEND: return "backend error";
    case DR_ERR_UNSUPPORTED: return "unsupported";
    case DR_ERR_NONFINITE: return "non-finite result";
    }
    return "unknown status"; /* defensive: a value outside the enum */
}

dr_status dr_error_set(dr_error *err, dr_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->status = status;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return status;
}

void dr_error_prefix(dr_error *err, const char *fmt, ...)
{
    if (!err)
        return;
    char prefix[DR_ERROR_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    char joined[DR_ERROR_MESSAGE_SIZE];
    /* A message longer than the buffer is cut, never overflowed. */
    int n = snprintf(joined, sizeof joined, "%.*s: %s", (int)(sizeof joined / 2), prefix,
                     err->message);
    if (n < 0)
        return;
    memcpy(err->message, joined, sizeof joined);
}

void dr_error_clear(dr_error *err)
{
    if (err) {
        err->status = DR_OK;
        err->message[0] = '\0';
    }
}
