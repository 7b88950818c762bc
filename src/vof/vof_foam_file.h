/* vof_foam_file.h — one OpenFOAM file in memory: its FoamFile header and
 * the lists after it, ASCII or binary (not installed). vof_foam_file.c
 * opens the file, reads the header and the frame of a list; the lists
 * themselves are in vof_foam_lists.c. */
#ifndef DROPREF_VOF_FOAM_FILE_H
#define DROPREF_VOF_FOAM_FILE_H

#include "vof_internal.h"
#include "vof_text.h"

typedef struct foam_file {
    vof_bytes bytes;         /* owned */
    vof_text text;           /* the cursor over bytes; C/C++ comments are blanks */
    int binary;              /* header: format binary */
    int label_bytes;         /* 4 or 8 (arch label=32|64) */
    int scalar_bytes;        /* 4 or 8 (arch scalar=32|64) */
    int big_endian;          /* arch MSB */
    char class_name[64];     /* header: class */
    vof_budget *budget;
} foam_file;

/* Loads the file: from `bytes` (size of them) when not NULL, else from the
 * file at `name` (vof_bytes_read); gzip data is inflated; all counted in
 * the budget. Then reads the FoamFile header when there is one. */
dr_status foam_open(foam_file *f, const char *name, const void *bytes, size_t size,
                    vof_budget *b);
void foam_close(foam_file *f);

/* DR_ERR_PARSE naming byte `at` (vof_text_fail). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
dr_status foam_fail(foam_file *f, size_t at, const char *fmt, ...);

/* A word (up to blanks or OpenFOAM's punctuation), or a quoted string
 * without its quotes (length 1 at least, even when empty). 0 at
 * punctuation or the end. */
size_t foam_word(foam_file *f, char *buf, size_t cap);

/* Reads "N" then "(" or "{" and checks N against what the rest of the file
 * can hold: ASCII elements take at least min_ascii bytes, binary ones
 * exactly elem_bytes (0: never binary). *braced: the `N{value}` form. */
dr_status foam_list_start(foam_file *f, const char *what, size_t min_ascii, size_t elem_bytes,
                          size_t *count, int *braced);
/* The ')' (or '}' when braced) that closes the list. */
dr_status foam_list_end(foam_file *f, const char *what, int braced);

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

/* --- the case (vof_openfoam.c) --------------------------------------------------- */

enum { F_POINTS, F_FACES, F_OWNER, F_NEIGHBOUR, F_FIELD, F_COUNT };

/* Assembles the field from the five files named names[] (the field's time
 * is `time`): bytes[k] in memory (sizes[k] of them), or read from the file
 * names[k] when bytes[k] is NULL (foam_open). */
dr_status foam_read_case(const char *case_name, const char *const names[F_COUNT],
                         const void *const bytes[F_COUNT], const size_t sizes[F_COUNT],
                         const dr_vof_read_desc *desc, const char *time, vof_budget *b,
                         dr_vof_field **out);

#endif
