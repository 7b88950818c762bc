/* vof_vtk_xml.h — what the files of the VTK XML reader share (not
 * installed): the elements found by the tokenizer (vof_xml_tokens.c), the
 * DataArray codec (vof_xml_array.c); vof_vtk_xml.c builds the datasets. */
#ifndef DROPREF_VOF_VTK_XML_H
#define DROPREF_VOF_VTK_XML_H

#include "vof_internal.h"
#include "vof_text.h"

enum { XML_MAX_ARRAYS = 1024 };

/* The element a DataArray sits in. */
typedef enum xml_section { S_OTHER, S_POINTS, S_CELLS, S_CELLDATA, S_COORDS } xml_section;

/* A DataArray: its start tag's text [tag, tag_end) (for attributes), and
 * its body [body, body_end). */
typedef struct xml_array {
    xml_section section;
    size_t tag, tag_end;
    size_t body, body_end;
} xml_array;

typedef struct xml_file {
    vof_text t;
    vof_budget *b;
    size_t file_tag, file_tag_end; /* <VTKFile ...> */
    size_t grid_tag, grid_tag_end; /* <ImageData ...> etc. */
    size_t piece_tag, piece_tag_end;
    int pieces;
    int grid; /* 1 image, 2 rectilinear, 3 unstructured */
    int has_appended, appended_b64;
    size_t appended; /* first byte after '_' */
    size_t appended_end;
    xml_array arrays[XML_MAX_ARRAYS];
    size_t array_count;
    int header64, big_endian, zlib; /* from <VTKFile> */
} xml_file;

/* DR_ERR_PARSE naming byte `at` (vof_text_fail). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
dr_status xml_fail(xml_file *x, size_t at, const char *fmt, ...);

/* --- tokens (vof_xml_tokens.c) ------------------------------------------------- */

/* One pass over the elements up to <AppendedData>: the tags of the file,
 * grid and piece, every DataArray and its section, the appended data. */
dr_status xml_scan(xml_file *x);
/* The value of attribute `key` in the tag text [tag, end), cut to cap - 1:
 * 1 if found. */
int xml_attr(const xml_file *x, size_t tag, size_t end, const char *key, char *buf, size_t cap);

/* --- DataArrays (vof_xml_array.c) ---------------------------------------------- */

/* Decodes array a (ascii, base64, appended raw or base64; zlib blocks
 * when the file says so) into a malloc'ed array of *count doubles. expect:
 * the number of values wanted, or 0 for "whatever is there" (checked by
 * the caller). what names the array in messages. */
dr_status xml_decode(xml_file *x, const xml_array *a, const char *what, size_t expect,
                     double **out, size_t *count);
/* As xml_decode, each value an integer (|x| <= 9e15). */
dr_status xml_decode_ints(xml_file *x, const xml_array *a, const char *what, size_t expect,
                          int64_t **out, size_t *count);

#endif
