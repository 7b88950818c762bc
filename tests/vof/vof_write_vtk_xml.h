/* vof_write_vtk_xml.h — the vof tests' own writer of VTK XML files
 * (independent of src/vof): an unstructured grid (.vtu) of a
 * vof_test_mesh.h mesh, or a regular grid as ImageData or RectilinearGrid,
 * with its α values; data arrays in ASCII, base64 or raw appended data,
 * plain or zlib-compressed. */
#ifndef DROPREF_TEST_VOF_WRITE_VTK_XML_H
#define DROPREF_TEST_VOF_WRITE_VTK_XML_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "vof_test_mesh.h"

enum { TW_ASCII, TW_BASE64, TW_RAW, TW_ZLIB_RAW, TW_ZLIB_BASE64 };

static void tw_b64(FILE *f, const unsigned char *p, size_t n)
{
    static const char t[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        fputc(t[v >> 18 & 63], f);
        fputc(t[v >> 12 & 63], f);
        fputc(i + 1 < n ? t[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? t[v & 63] : '=', f);
    }
}

/* The bytes of one array in its encoded form (header + data), as VTK
 * writes them; compressed data in blocks of 4096 bytes (many blocks). */
typedef struct tw_blob {
    unsigned char *head, *body;
    size_t head_n, body_n;
} tw_blob;

static tw_blob tw_encode(const void *data, size_t n, int zlib)
{
    tw_blob b = {0};
    if (!zlib) {
        b.head = malloc(8);
        uint64_t h = n;
        memcpy(b.head, &h, 8);
        b.head_n = 8;
        b.body = malloc(n ? n : 1);
        memcpy(b.body, data, n);
        b.body_n = n;
        return b;
    }
    size_t bs = 4096, nb = (n + bs - 1) / bs;
    b.head_n = 8 * (3 + nb);
    b.head = malloc(b.head_n);
    uint64_t h3[3] = {nb, bs, n % bs};
    memcpy(b.head, h3, 24);
    b.body = malloc(compressBound(bs) * (nb ? nb : 1));
    for (size_t k = 0; k < nb; k++) {
        size_t in = k + 1 == nb && n % bs ? n % bs : bs;
        uLongf out = compressBound(bs);
        compress2(b.body + b.body_n, &out, (const unsigned char *)data + k * bs, in, 6);
        uint64_t c = out;
        memcpy(b.head + 24 + 8 * k, &c, 8);
        b.body_n += out;
    }
    return b;
}

typedef struct tw_xml {
    FILE *f;
    int mode;
    unsigned char *app;
    size_t app_n, app_cap;
} tw_xml;

static void tw_app(tw_xml *x, const unsigned char *p, size_t n)
{
    if (x->app_n + n > x->app_cap) {
        x->app_cap = 2 * (x->app_n + n) + 64;
        x->app = realloc(x->app, x->app_cap);
    }
    memcpy(x->app + x->app_n, p, n);
    x->app_n += n;
}

/* One DataArray; type "Float64", "Int64", "UInt8". */
static void tw_array(tw_xml *x, const char *type, const char *name, int comps, const void *data,
                     size_t count)
{
    size_t es = type[0] == 'U' ? 1 : 8;
    fprintf(x->f, "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" ", type, name, comps);
    if (x->mode == TW_ASCII) {
        fputs("format=\"ascii\">\n", x->f);
        for (size_t i = 0; i < count; i++) {
            if (es == 1)
                fprintf(x->f, "%u ", ((const uint8_t *)data)[i]);
            else if (type[0] == 'I')
                fprintf(x->f, "%lld ", (long long)((const int64_t *)data)[i]);
            else
                fprintf(x->f, "%.17g ", ((const double *)data)[i]);
            if (i % 6 == 5)
                fputc('\n', x->f);
        }
        fputs("\n</DataArray>\n", x->f);
        return;
    }
    int zlib = x->mode == TW_ZLIB_RAW || x->mode == TW_ZLIB_BASE64;
    tw_blob b = tw_encode(data, count * es, zlib);
    if (x->mode == TW_BASE64 || x->mode == TW_ZLIB_BASE64) {
        fputs("format=\"binary\">\n", x->f);
        tw_b64(x->f, b.head, b.head_n); /* header and data apart, as VTK does */
        tw_b64(x->f, b.body, b.body_n);
        fputs("\n</DataArray>\n", x->f);
    } else {
        fprintf(x->f, "format=\"appended\" offset=\"%zu\"/>\n", x->app_n);
        tw_app(x, b.head, b.head_n);
        tw_app(x, b.body, b.body_n);
    }
    free(b.head);
    free(b.body);
}

static void tw_xml_begin(tw_xml *x, const char *type)
{
    fprintf(x->f, "<?xml version=\"1.0\"?>\n<!-- dropref test -->\n<VTKFile type=\"%s\" version=\"1.0\" "
                  "byte_order=\"LittleEndian\" header_type=\"UInt64\"%s>\n", type,
            x->mode >= TW_ZLIB_RAW ? " compressor=\"vtkZLibDataCompressor\"" : "");
}

static void tw_xml_end(tw_xml *x)
{
    if (x->app_n) {
        fputs("<AppendedData encoding=\"raw\">\n_", x->f);
        fwrite(x->app, 1, x->app_n, x->f);
        fputs("\n</AppendedData>\n", x->f);
    }
    fputs("</VTKFile>\n", x->f);
    free(x->app);
    fclose(x->f);
}

/* The mesh as a .vtu of polyhedra (type 42) in the given encoding. */
static int tw_write_vtu(const tw_mesh *m, const double *alpha, const char *path, int mode)
{
    tw_xml x = {fopen(path, "wb"), mode, NULL, 0, 0};
    if (!x.f)
        return 0;
    tw_xml_begin(&x, "UnstructuredGrid");
    fprintf(x.f, "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n<Points>\n",
            m->n_points, m->n_cells);
    double *pts = malloc((size_t)m->n_points * 3 * sizeof *pts);
    for (int i = 0; i < 3 * m->n_points; i++)
        pts[i] = m->point_xyz[i] * m->unit;
    tw_array(&x, "Float64", "Points", 3, pts, 3 * (size_t)m->n_points);
    fputs("</Points>\n<Cells>\n", x.f);
    /* Per cell: its faces (from the face list), connectivity = the points
     * of its faces (repeats allowed here), faces stream. */
    int *nf = calloc((size_t)m->n_cells, sizeof *nf);
    for (int i = 0; i < m->n_faces; i++) {
        nf[m->faces[i].owner]++;
        if (m->faces[i].neighbour >= 0)
            nf[m->faces[i].neighbour]++;
    }
    int **cf = malloc((size_t)m->n_cells * sizeof *cf), *fill = calloc((size_t)m->n_cells, sizeof *fill);
    for (int c = 0; c < m->n_cells; c++)
        cf[c] = malloc((size_t)nf[c] * sizeof **cf);
    for (int i = 0; i < m->n_faces; i++) {
        cf[m->faces[i].owner][fill[m->faces[i].owner]++] = i;
        if (m->faces[i].neighbour >= 0)
            cf[m->faces[i].neighbour][fill[m->faces[i].neighbour]++] = i;
    }
    size_t nconn = 0, nfs = 0;
    for (int c = 0; c < m->n_cells; c++) {
        nconn += 4 * (size_t)nf[c];
        nfs += 1 + 5 * (size_t)nf[c];
    }
    int64_t *conn = malloc(nconn * 8), *off = malloc((size_t)m->n_cells * 8), *fs = malloc(nfs * 8),
            *foff = malloc((size_t)m->n_cells * 8);
    uint8_t *types = malloc((size_t)m->n_cells);
    size_t k = 0, q = 0;
    for (int c = 0; c < m->n_cells; c++) {
        fs[q++] = nf[c];
        for (int j = 0; j < nf[c]; j++) {
            fs[q++] = 4;
            for (int t = 0; t < 4; t++) {
                conn[k++] = m->faces[cf[c][j]].corner[t];
                fs[q++] = m->faces[cf[c][j]].corner[t];
            }
        }
        off[c] = (int64_t)k;
        foff[c] = (int64_t)q;
        types[c] = 42;
        free(cf[c]);
    }
    tw_array(&x, "Int64", "connectivity", 1, conn, nconn);
    tw_array(&x, "Int64", "offsets", 1, off, (size_t)m->n_cells);
    tw_array(&x, "UInt8", "types", 1, types, (size_t)m->n_cells);
    tw_array(&x, "Int64", "faces", 1, fs, nfs);
    tw_array(&x, "Int64", "faceoffsets", 1, foff, (size_t)m->n_cells);
    fputs("</Cells>\n<CellData Scalars=\"alpha.water\">\n", x.f);
    tw_array(&x, "Float64", "p_rgh", 1, alpha, (size_t)m->n_cells); /* a second array to skip */
    tw_array(&x, "Float64", "alpha.water", 1, alpha, (size_t)m->n_cells);
    fputs("</CellData>\n</Piece>\n</UnstructuredGrid>\n", x.f);
    tw_xml_end(&x);
    free(pts);
    free(nf);
    free(cf);
    free(fill);
    free(conn);
    free(off);
    free(fs);
    free(foff);
    free(types);
    return 1;
}

/* A regular grid n^3 of spacing h from the origin: .vti or .vtr. */
static int tw_write_structured_xml(int n, double h, const double *alpha, const char *path, int mode,
                                   int rectilinear)
{
    tw_xml x = {fopen(path, "wb"), mode, NULL, 0, 0};
    if (!x.f)
        return 0;
    tw_xml_begin(&x, rectilinear ? "RectilinearGrid" : "ImageData");
    if (rectilinear)
        fprintf(x.f, "<RectilinearGrid WholeExtent=\"0 %d 0 %d 0 %d\">\n", n, n, n);
    else
        fprintf(x.f, "<ImageData WholeExtent=\"0 %d 0 %d 0 %d\" Origin=\"0 0 0\" Spacing=\"%.17g %.17g %.17g\">\n",
                n, n, n, h, h, h);
    fprintf(x.f, "<Piece Extent=\"0 %d 0 %d 0 %d\">\n", n, n, n);
    if (rectilinear) {
        double *c = malloc((size_t)(n + 1) * sizeof *c);
        for (int i = 0; i <= n; i++)
            c[i] = i * h;
        fputs("<Coordinates>\n", x.f);
        tw_array(&x, "Float64", "x", 1, c, (size_t)n + 1);
        tw_array(&x, "Float64", "y", 1, c, (size_t)n + 1);
        tw_array(&x, "Float64", "z", 1, c, (size_t)n + 1);
        fputs("</Coordinates>\n", x.f);
        free(c);
    }
    fputs("<CellData>\n", x.f);
    tw_array(&x, "Float64", "alpha.water", 1, alpha, (size_t)n * n * n);
    fputs("</CellData>\n</Piece>\n", x.f);
    fprintf(x.f, "</%s>\n", rectilinear ? "RectilinearGrid" : "ImageData");
    tw_xml_end(&x);
    return 1;
}
#endif
