/* vof_internal.h — what the files of src/vof share (not installed). */
#ifndef DROPREF_VOF_INTERNAL_H
#define DROPREF_VOF_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_vof.h"

/* --- the memory budget of one read ---------------------------------------- */

typedef struct vof_budget {
    size_t limit;
    size_t used;
    const char *name; /* the file or case, for messages */
    dr_error *err;
} vof_budget;

/* malloc(count * size) after checking the product and the budget; on failure
 * fills err (DR_ERR_NOMEM, naming `what` and the numbers) and returns NULL. */
void *vof_alloc(vof_budget *b, size_t count, size_t size, const char *what);
/* Only the budget check and accounting of vof_alloc (for a realloc). */
dr_status vof_reserve(vof_budget *b, size_t count, size_t size, const char *what);
/* Returns bytes to the budget (the caller frees the pointer). */
void vof_release(vof_budget *b, size_t count, size_t size);
/* As vof_alloc, zero-filled. */
void *vof_calloc(vof_budget *b, size_t count, size_t size, const char *what);

/* --- the field ------------------------------------------------------------ */

typedef enum vof_kind { VOF_REGULAR, VOF_RECTILINEAR, VOF_POLYHEDRAL } vof_kind;

struct dr_vof_field {
    vof_kind kind;
    size_t n; /* cells */
    double *alpha;
    /* VOF_REGULAR / VOF_RECTILINEAR: dims[a] cells along axis a; coords[a]
     * holds dims[a] + 1 node coordinates. Neighbours are implicit. */
    size_t dims[3];
    double *coords[3];
    /* VOF_POLYHEDRAL: explicit centres (3 per cell), volumes, and the pairs
     * of cells that share a face (2 per pair). */
    double *centre;
    double *volume;
    size_t pair_count;
    uint32_t *pairs;
    char *source, *field_name, *time;
    size_t bytes;
};

/* A field with nothing in it yet (all pointers NULL); NULL when out of memory. */
dr_vof_field *vof_field_new(const char *source, const char *field_name, const char *time,
                            dr_error *err);
void vof_cell_geometry(const dr_vof_field *f, size_t i, double c[3], double *volume);
/* Checks every α is finite; names the first bad one. */
dr_status vof_check_alpha(const dr_vof_field *f, const char *where, dr_error *err);

/* Visits the interior faces in blocks: fills up to cap pairs (2·cap
 * indices) from *cursor on, returns how many (0 at the end). */
size_t vof_pairs_next(const dr_vof_field *f, size_t *cursor, uint32_t *buf, size_t cap);

/* --- polyhedral geometry (OpenFOAM's primitiveMesh algorithm) -------------- */

/* Face centre and area vector of the polygon pts[ids[0..n)] (3 doubles per
 * point): a fan of triangles around the mean point, centres weighted by
 * their areas. */
void vof_face_geometry(const double *pts, const uint32_t *ids, size_t n, double centre[3],
                       double area[3]);

/* --- a file's bytes (vof_bytes.c) ------------------------------------------- */

/* A file in memory: size bytes and a NUL after them (the text scanners stop
 * at it), counted in the budget until vof_bytes_free. */
typedef struct vof_bytes {
    unsigned char *data;
    size_t size;
} vof_bytes;

/* How a loader treats gzip data (bytes starting 1f 8b). */
typedef enum vof_gzip { VOF_AS_IS, VOF_GUNZIP } vof_gzip;

/* The file at path, budgeted under its own name; gunzipped with VOF_GUNZIP
 * when it is gzip data. */
dr_status vof_bytes_read(vof_budget *b, const char *path, vof_gzip gzip, vof_bytes *out);
/* The same from size bytes in memory (copied, or inflated), named `name`. */
dr_status vof_bytes_copy(vof_budget *b, const char *name, const void *data, size_t size,
                         vof_gzip gzip, vof_bytes *out);
/* Frees the bytes and gives them back to the budget; *bytes is emptied. */
void vof_bytes_free(vof_budget *b, vof_bytes *bytes);

/* --- decoding (vof_codec.c) ------------------------------------------------- */

/* An unsigned integer of size (1 to 8) bytes in either byte order. */
uint64_t vof_load_uint(const unsigned char *p, int size, int big_endian);
/* A number stored in size bytes: an IEEE float (size 4) or double (8) when
 * is_float, else a signed or unsigned integer, as a double. */
double vof_load_number(const unsigned char *p, int size, int is_float, int is_signed,
                       int big_endian);

/* Inflates a gzip stream (data starting with 1f 8b) into a malloc'ed buffer
 * with a NUL after it; the size read is checked against the budget, which
 * then counts *out_size + 1 bytes (as vof_bytes_free gives back). */
dr_status vof_gunzip(vof_budget *b, const unsigned char *data, size_t size,
                     unsigned char **out, size_t *out_size);

/* Inflates one zlib block of exactly `want` bytes into out. */
dr_status vof_inflate_block(const unsigned char *in, size_t in_size, unsigned char *out,
                            size_t want, const char *where, dr_error *err);

/* A base64 text decoded quartet by quartet, so that pieces encoded apart
 * (each with its own padding) read as one stream. */
typedef struct vof_b64 {
    const char *p, *end;
    unsigned char carry[3];
    int carry_n, carry_at;
} vof_b64;

/* Reads n bytes; 0 when the text ends first or holds a bad character. */
int vof_b64_read(vof_b64 *s, unsigned char *out, size_t n);

/* --- the readers ------------------------------------------------------------ */

dr_status vof_read_openfoam_case(const char *dir, const dr_vof_read_desc *desc, vof_budget *b,
                                 dr_vof_field **out);

dr_status vof_read_vtk_legacy(const char *name, const unsigned char *bytes, size_t size,
                              const dr_vof_read_desc *desc, vof_budget *b,
                              dr_vof_field **out);
dr_status vof_read_vtk_xml(const char *name, const unsigned char *bytes, size_t size,
                           const dr_vof_read_desc *desc, vof_budget *b, dr_vof_field **out);

/* The mesh of VTK unstructured cells (VTK cell types 10-14, 42), turned into
 * a polyhedral field: centres, volumes and face pairs (faces matched by
 * their point sets). conn/offsets as in the XML format (offsets[i] is the
 * end of cell i); poly_faces/poly_offsets as VTK's faces/faceoffsets (may be
 * NULL when no cell is a polyhedron). */
typedef struct vof_vtk_cells {
    size_t point_count;
    const double *points; /* 3 per point */
    size_t cell_count;
    const int64_t *conn;
    size_t conn_size;
    const int64_t *offsets;
    const uint8_t *types;
    const int64_t *poly_faces;
    size_t poly_faces_size;
    const int64_t *poly_offsets;
} vof_vtk_cells;

dr_status vof_build_vtk_cells(const char *name, const vof_vtk_cells *c, vof_budget *b,
                              dr_vof_field *f);

/* Picks the cell array: desc->field, or the default name, or the only name
 * starting with "alpha". names[i] for i < n; returns the index or -1 with
 * err filled. */
int vof_pick_array(const char *name, const char *const *names, size_t n, const char *wanted,
                   dr_error *err);

/* A malloc'ed copy of s ("" for NULL). */
char *vof_strdup(const char *s);

#endif
