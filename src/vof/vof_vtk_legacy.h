/* vof_vtk_legacy.h — what the files of the VTK legacy reader share (not
 * installed): the cursor over the file, the values of a data block
 * (vof_vtk_legacy_values.c), the keyword pass that finds the dataset and
 * the cell arrays (vof_vtk_legacy_parse.c); vof_vtk_legacy.c builds the
 * field from them. */
#ifndef DROPREF_VOF_VTK_LEGACY_H
#define DROPREF_VOF_VTK_LEGACY_H

#include "vof_internal.h"
#include "vof_text.h"

enum { LG_MAX_ARRAYS = 256 };

/* The file being read: ASCII, or BINARY (big-endian data blocks after
 * their keyword lines, which stay text). */
typedef struct lg_reader {
    vof_text t;
    int binary;
    vof_budget *b;
} lg_reader;

/* DR_ERR_PARSE naming byte `at` (vof_text_fail). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
dr_status lg_fail(lg_reader *r, size_t at, const char *fmt, ...);

/* The next blank-separated word (cut to cap - 1); 0 at the end. */
size_t lg_word(lg_reader *r, char *buf, size_t cap);
/* The next word when it is a decimal count (nothing after the digits);
 * else 0 and the cursor at that word. */
int lg_count(lg_reader *r, size_t *out);
/* Skips a METADATA block: lines up to the first empty one. */
void lg_skip_metadata(lg_reader *r);

/* --- data blocks (vof_vtk_legacy_values.c) ----------------------------------- */

/* Reads (out != NULL) or skips count values of the VTK data type `type`
 * ("float", "vtktypeint64", ...). ASCII values must be numbers; binary ones
 * start on the line after the keyword. The count is checked against the
 * bytes left first. */
dr_status lg_values(lg_reader *r, const char *what, const char *type, size_t count,
                    double *out);
/* As lg_values into a malloc'ed (budgeted) array. */
dr_status lg_read_doubles(lg_reader *r, const char *what, const char *type, size_t count,
                          double **out);
/* As lg_read_doubles, each value an integer (|x| <= 9e15). */
dr_status lg_read_ints(lg_reader *r, const char *what, const char *type, size_t count,
                       int64_t **out);

/* --- the keyword pass (vof_vtk_legacy_parse.c) -------------------------------- */

typedef enum lg_dataset {
    LG_STRUCTURED_POINTS = 1,
    LG_RECTILINEAR_GRID,
    LG_UNSTRUCTURED_GRID
} lg_dataset;

/* A cell array found by the pass: its data starts at byte `at`. */
typedef struct lg_cell_array {
    char name[128];
    size_t comps, at;
    char type[64];
} lg_cell_array;

typedef struct lg_file {
    lg_dataset dataset;
    size_t dims[3];
    int has_dims;
    double origin[3], spacing[3];
    double *coords[3];
    size_t coord_n[3];
    double *points;
    size_t n_points;
    int64_t *cells_raw; /* old layout, or the connectivity of the 5.1 layout */
    size_t cells_n, cells_size;
    int64_t *offsets51; /* 5.1 layout: cells_n + 1 offsets */
    int64_t *types;
    size_t types_n;
    size_t cell_data_n;
    int has_cell_data;
    lg_cell_array arrays[LG_MAX_ARRAYS];
    size_t array_count;
} lg_file;

/* The whole file once: the header, the dataset's geometry (read), the cell
 * arrays (found, their data skipped). */
dr_status lg_parse(lg_reader *r, lg_file *L);
void lg_file_free(lg_file *L);

#endif
