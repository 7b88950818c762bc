/* vof_vtk_xml.c — VTK XML files: ImageData (.vti), RectilinearGrid (.vtr),
 * UnstructuredGrid (.vtu), one Piece. The elements are found by
 * vof_xml_tokens.c, the DataArrays decoded by vof_xml_array.c (ascii, inline
 * base64 or appended raw or base64, plain or compressed with
 * vtkZLibDataCompressor; header_type UInt32 or UInt64; either byte order);
 * here the dataset becomes the field. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_vtk_xml.h"

/* The DataArray of `section` whose Name is `name`, or NULL. */
static const xml_array *named(xml_file *x, xml_section section, const char *name)
{
    char buf[128];
    for (size_t i = 0; i < x->array_count; i++)
        if (x->arrays[i].section == section &&
            xml_attr(x, x->arrays[i].tag, x->arrays[i].tag_end, "Name", buf, sizeof buf) &&
            strcmp(buf, name) == 0)
            return &x->arrays[i];
    return NULL;
}

static int six_ints(const char *s, long long v[6])
{
    return sscanf(s, "%lld %lld %lld %lld %lld %lld", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 6;
}

static int three_reals(const char *s, double v[3])
{
    return sscanf(s, "%lf %lf %lf", &v[0], &v[1], &v[2]) == 3 && isfinite(v[0]) &&
           isfinite(v[1]) && isfinite(v[2]);
}

/* ImageData (origin + spacing) or RectilinearGrid (three coordinate
 * arrays): WholeExtent gives the cells along each axis. */
static dr_status structured(xml_file *x, dr_vof_field *f)
{
    char buf[256];
    long long ext[6];
    if (!xml_attr(x, x->grid_tag, x->grid_tag_end, "WholeExtent", buf, sizeof buf) ||
        !six_ints(buf, ext))
        return xml_fail(x, x->grid_tag, "WholeExtent: expected six integers");
    size_t cells = 1;
    for (int a = 0; a < 3; a++) {
        long long d = ext[2 * a + 1] - ext[2 * a];
        if (d < 1 || d > (1 << 24))
            return dr_error_set(x->b->err, DR_ERR_UNSUPPORTED,
                                "%s: WholeExtent spans %lld cells along %c (a 2-D grid has no cell "
                                "volumes; at most 2^24)", x->t.name, d, "xyz"[a]);
        f->dims[a] = (size_t)d;
        if (cells > DR_VOF_DEFAULT_MAX_CELLS / (size_t)d)
            return xml_fail(x, x->grid_tag, "more than %zu cells", DR_VOF_DEFAULT_MAX_CELLS);
        cells *= (size_t)d;
    }
    f->n = cells;
    if (x->grid == 1) {
        double org[3] = {0, 0, 0}, sp[3] = {1, 1, 1};
        if (xml_attr(x, x->grid_tag, x->grid_tag_end, "Origin", buf, sizeof buf) &&
            !three_reals(buf, org))
            return xml_fail(x, x->grid_tag, "Origin: expected three finite numbers");
        if (xml_attr(x, x->grid_tag, x->grid_tag_end, "Spacing", buf, sizeof buf) &&
            (!three_reals(buf, sp) || !(sp[0] > 0 && sp[1] > 0 && sp[2] > 0)))
            return xml_fail(x, x->grid_tag, "Spacing: expected three finite numbers > 0");
        if (xml_attr(x, x->grid_tag, x->grid_tag_end, "Direction", buf, sizeof buf)) {
            double m[9];
            if (sscanf(buf, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &m[0], &m[1], &m[2], &m[3], &m[4],
                       &m[5], &m[6], &m[7], &m[8]) != 9 ||
                m[0] != 1 || m[4] != 1 || m[8] != 1 || m[1] != 0 || m[2] != 0 || m[3] != 0 ||
                m[5] != 0 || m[6] != 0 || m[7] != 0)
                return dr_error_set(x->b->err, DR_ERR_UNSUPPORTED,
                                    "%s: ImageData Direction \"%s\": only the identity is supported",
                                    x->t.name, buf);
        }
        f->kind = VOF_REGULAR;
        for (int a = 0; a < 3; a++) {
            if (!(f->coords[a] = vof_alloc(x->b, f->dims[a] + 1, sizeof(double), "coordinates")))
                return DR_ERR_NOMEM;
            for (size_t k = 0; k <= f->dims[a]; k++)
                f->coords[a][k] = org[a] + (double)(ext[2 * a] + (long long)k) * sp[a];
        }
        return DR_OK;
    }
    f->kind = VOF_RECTILINEAR;
    size_t k = 0;
    for (size_t i = 0; i < x->array_count && k < 3; i++) {
        if (x->arrays[i].section != S_COORDS)
            continue;
        size_t n;
        static const char *const what[3] = {"x coordinates", "y coordinates", "z coordinates"};
        dr_status s = xml_decode(x, &x->arrays[i], what[k], f->dims[k] + 1, &f->coords[k], &n);
        if (s)
            return s;
        for (size_t j = 0; j <= f->dims[k]; j++)
            if (!isfinite(f->coords[k][j]) || (j && !(f->coords[k][j] > f->coords[k][j - 1])))
                return xml_fail(x, x->arrays[i].tag, "%s must be finite and increasing (value %zu)",
                                what[k], j);
        k++;
    }
    if (k != 3)
        return xml_fail(x, x->grid_tag, "RectilinearGrid: Coordinates must hold 3 DataArrays");
    return DR_OK;
}

/* UnstructuredGrid: points and cells (vof_build_vtk_cells). */
static dr_status unstructured(xml_file *x, dr_vof_field *f)
{
    char buf[64];
    unsigned long long np = 0, nc = 0;
    if (!xml_attr(x, x->piece_tag, x->piece_tag_end, "NumberOfPoints", buf, sizeof buf) ||
        sscanf(buf, "%llu", &np) != 1 ||
        !xml_attr(x, x->piece_tag, x->piece_tag_end, "NumberOfCells", buf, sizeof buf) ||
        sscanf(buf, "%llu", &nc) != 1)
        return xml_fail(x, x->piece_tag, "Piece: NumberOfPoints and NumberOfCells are required");
    if (nc == 0 || nc > DR_VOF_DEFAULT_MAX_CELLS || np > x->t.size || nc > x->t.size)
        return xml_fail(x, x->piece_tag,
                        "Piece: %llu cells, %llu points do not fit a %zu-byte file", nc, np,
                        x->t.size);
    const xml_array *pa = NULL;
    for (size_t i = 0; i < x->array_count && !pa; i++)
        if (x->arrays[i].section == S_POINTS)
            pa = &x->arrays[i];
    const xml_array *ca = named(x, S_CELLS, "connectivity"), *oa = named(x, S_CELLS, "offsets"),
                 *ta = named(x, S_CELLS, "types"), *fa = named(x, S_CELLS, "faces"),
                 *foa = named(x, S_CELLS, "faceoffsets");
    if (!pa || !ca || !oa || !ta)
        return xml_fail(x, x->piece_tag, "UnstructuredGrid needs Points and the Cells arrays "
                                      "connectivity, offsets and types");
    double *pts = NULL;
    int64_t *conn = NULL, *off = NULL, *types = NULL, *faces = NULL, *foff = NULL;
    uint8_t *t8 = NULL;
    size_t n, n_conn = 0, n_faces = 0;
    dr_status s;
    if ((s = xml_decode(x, pa, "points", 3 * (size_t)np, &pts, &n)) ||
        (s = xml_decode_ints(x, ca, "connectivity", 0, &conn, &n_conn)) ||
        (s = xml_decode_ints(x, oa, "offsets", (size_t)nc, &off, &n)) ||
        (s = xml_decode_ints(x, ta, "types", (size_t)nc, &types, &n)))
        goto done;
    if (fa && foa && ((s = xml_decode_ints(x, fa, "faces", 0, &faces, &n_faces)) ||
                      (s = xml_decode_ints(x, foa, "faceoffsets", (size_t)nc, &foff, &n))))
        goto done;
    if (!(t8 = vof_alloc(x->b, (size_t)nc, 1, "cell types"))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < nc; i++)
        t8[i] = (uint8_t)(types[i] >= 0 && types[i] < 256 ? types[i] : 0);
    for (size_t i = 0; i < 3 * np; i++)
        if (!isfinite(pts[i])) {
            s = xml_fail(x, pa->tag, "point %zu is not finite", i / 3);
            goto done;
        }
    vof_vtk_cells c = {(size_t)np, pts, (size_t)nc, conn, n_conn, off, t8, faces, n_faces, foff};
    s = vof_build_vtk_cells(x->t.name, &c, x->b, f);
done:
    free(pts);
    free(conn);
    free(off);
    free(types);
    free(faces);
    free(foff);
    free(t8);
    return s;
}

dr_status vof_read_vtk_xml(const char *name, const unsigned char *bytes, size_t size,
                           const dr_vof_read_desc *desc, vof_budget *b, dr_vof_field **out)
{
    xml_file *x = calloc(1, sizeof *x);
    if (!x)
        return dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory", name);
    vof_text_init(&x->t, name, bytes, size, b->err);
    x->b = b;
    dr_vof_field *f = NULL;
    dr_status s = xml_scan(x);
    char buf[128];
    if (s)
        goto done;
    if (!x->file_tag_end) {
        s = xml_fail(x, 0, "no <VTKFile> element");
        goto done;
    }
    if (xml_attr(x, x->file_tag, x->file_tag_end, "type", buf, sizeof buf) &&
        strcmp(buf, "vtkMultiBlockDataSet") == 0) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                         "%s: a multiblock file (.vtm) names other files; read it by its path", name);
        goto done;
    }
    if (!x->grid) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                         "%s: the VTKFile type \"%s\" is not supported (ImageData, "
                         "RectilinearGrid, UnstructuredGrid are)", name, buf);
        goto done;
    }
    if (x->pieces != 1) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED, "%s: %d pieces; only files of one piece are "
                                                     "read", name, x->pieces);
        goto done;
    }
    if (xml_attr(x, x->file_tag, x->file_tag_end, "byte_order", buf, sizeof buf))
        x->big_endian = strcmp(buf, "BigEndian") == 0;
    if (xml_attr(x, x->file_tag, x->file_tag_end, "header_type", buf, sizeof buf)) {
        if (strcmp(buf, "UInt64") == 0)
            x->header64 = 1;
        else if (strcmp(buf, "UInt32") != 0) {
            s = xml_fail(x, x->file_tag, "header_type \"%s\" (UInt32 or UInt64)", buf);
            goto done;
        }
    }
    if (xml_attr(x, x->file_tag, x->file_tag_end, "compressor", buf, sizeof buf) && buf[0]) {
        if (strcmp(buf, "vtkZLibDataCompressor") != 0) {
            s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                             "%s: compressor %s is not supported (vtkZLibDataCompressor is)", name,
                             buf);
            goto done;
        }
        x->zlib = 1;
    }
    /* The cell array first: its name decides the field's name. */
    const char *names[XML_MAX_ARRAYS];
    char store[64][128];
    size_t idx[64], n_names = 0;
    for (size_t i = 0; i < x->array_count && n_names < 64; i++)
        if (x->arrays[i].section == S_CELLDATA &&
            xml_attr(x, x->arrays[i].tag, x->arrays[i].tag_end, "Name", store[n_names],
                     sizeof store[0])) {
            names[n_names] = store[n_names];
            idx[n_names++] = i;
        }
    int pick = vof_pick_array(name, names, n_names, desc->field, b->err);
    if (pick < 0) {
        s = DR_ERR_INVALID;
        goto done;
    }
    const xml_array *fa = &x->arrays[idx[pick]];
    if (xml_attr(x, fa->tag, fa->tag_end, "NumberOfComponents", buf, sizeof buf) &&
        strcmp(buf, "1") != 0) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: cell array \"%s\" has %s components (a "
                                                 "volume fraction has 1)", name, names[pick], buf);
        goto done;
    }
    if (!(f = vof_field_new(name, names[pick], "", b->err))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    if ((s = x->grid == 3 ? unstructured(x, f) : structured(x, f)))
        goto done;
    size_t max_cells = desc->max_cells ? desc->max_cells : DR_VOF_DEFAULT_MAX_CELLS;
    if (f->n > max_cells) {
        s = dr_error_set(b->err, DR_ERR_NOMEM, "%s: %zu cells exceed the limit of %zu (max_cells)",
                         name, f->n, max_cells);
        goto done;
    }
    size_t n;
    if ((s = xml_decode(x, fa, names[pick], 0, &f->alpha, &n)))
        goto done;
    if (n != f->n) {
        s = dr_error_set(b->err, DR_ERR_INVALID,
                         "%s: cell array \"%s\" has %zu values but the grid has %zu cells", name,
                         names[pick], n, f->n);
        goto done;
    }
    if ((s = vof_check_alpha(f, name, b->err)))
        goto done;
    f->bytes = b->used;
done:
    free(x);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}
