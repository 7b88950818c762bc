/* dr_error.h — status codes and human-readable error messages.
 *
 * Every fallible call in dropref returns a dr_status and, when the caller
 * passes a non-NULL dr_error, fills it with a message that names what was
 * wrong (and where: file, line/column or field, when there is one). There is
 * no global "last error": the message travels with the call.
 */
#ifndef DROPREF_DR_ERROR_H
#define DROPREF_DR_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_status {
    DR_OK = 0,
    DR_ERR_INVALID,   /* an argument or input value is outside its domain */
    DR_ERR_PARSE,     /* a file or string could not be parsed */
    DR_ERR_IO,        /* reading or writing a file failed */
    DR_ERR_NOMEM,     /* an allocation failed or would exceed a limit */
    DR_ERR_BACKEND,   /* a library underneath (Embree, OpenEXR, GL) failed */
    DR_ERR_UNSUPPORTED, /* a valid request this build, backend or machine cannot do */
    DR_ERR_NONFINITE  /* a computed result came out NaN or infinite (valid inputs
                         are bounded so that it does not: a defect to report) */
} dr_status;

enum { DR_ERROR_MESSAGE_SIZE = 1024 };

typedef struct dr_error {
    dr_status status;
    char message[DR_ERROR_MESSAGE_SIZE];
} dr_error;

/* A short name for a status ("invalid argument", ...). Never NULL. */
const char *dr_status_name(dr_status status);

/* Fills *err (if non-NULL) with status and a printf-style message; returns
 * status so a caller can write `return dr_error_set(err, DR_ERR_INVALID, ...)`. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
dr_status dr_error_set(dr_error *err, dr_status status, const char *fmt, ...);

/* Prepends "prefix: " to an existing message (for adding a file name or a
 * context as an error travels up). Does nothing if err is NULL. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void dr_error_prefix(dr_error *err, const char *fmt, ...);

/* Resets *err to DR_OK with an empty message. */
void dr_error_clear(dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
