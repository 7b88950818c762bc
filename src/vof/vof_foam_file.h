/* vof_foam_file.h — one OpenFOAM file in memory: its FoamFile header and
 * the lists after it, ASCII or binary (not installed). */
#ifndef DROPREF_VOF_FOAM_FILE_H
#define DROPREF_VOF_FOAM_FILE_H

#include "vof_internal.h"

typedef struct foam_file {
    const char *name;        /* for messages: the path */
    unsigned char *data;     /* NUL-terminated, owned */
    size_t size;             /* without the NUL */
    size_t pos;
    int binary;              /* header: format binary */
    int label_bytes;         /* 4 or 8 (arch label=32|64) */
    int scalar_bytes;        /* 4 or 8 (arch scalar=32|64) */
    int big_endian;          /* arch MSB */
    char class_name[64];     /* header: class */
    vof_budget *budget;
} foam_file;

/* Takes the bytes (inflating gzip, copying otherwise; both counted in the
 * budget) and reads the FoamFile header when there is one. */
dr_status foam_open(foam_file *f, const char *name, const void *bytes, size_t size,
                    vof_budget *b);
void foam_close(foam_file *f);

/* Fails with "NAME:LINE: message" (ASCII) or "NAME: byte offset N: message". */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
dr_status foam_fail(foam_file *f, size_t at, const char *fmt, ...);

/* Lists after the header (or after the current position). Each checks the
 * declared count against the bytes left and the budget before allocating. */
dr_status foam_read_labels(foam_file *f, const char *what, uint32_t **out, size_t *count);
dr_status foam_read_points(foam_file *f, double **out, size_t *count);
/* faceList or faceCompactList: offsets (count + 1, offsets[0] = 0) and point
 * labels. */
dr_status foam_read_faces(foam_file *f, size_t **offsets, uint32_t **labels, size_t *count);
/* internalField of a volScalarField: *uniform set and *values NULL for
 * "uniform V"; else the values. */
dr_status foam_read_internal_field(foam_file *f, int *uniform, double *uniform_value,
                                   double **values, size_t *count);

#endif
