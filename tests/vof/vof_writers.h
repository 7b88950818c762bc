/* vof_writers.h — the tests' own writers of OpenFOAM cases and VTK files
 * (independent of src/vof): a grid of axis-aligned boxes on an integer
 * lattice, with 2:1 refinement allowed (hanging nodes), and its α values. */
#ifndef DROPREF_TEST_VOF_WRITERS_H
#define DROPREF_TEST_VOF_WRITERS_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

typedef struct tw_cell {
    int lo[3], hi[3]; /* lattice units */
} tw_cell;

typedef struct tw_face {
    int owner, neighbour; /* neighbour -1 on the boundary */
    int corner[4];        /* point ids, normal out of the owner */
} tw_face;

typedef struct tw_mesh {
    int L;          /* lattice points per axis - 1 */
    double unit;    /* lattice unit length */
    int n_cells;
    tw_cell *cells;
    int n_points;
    int *point_id;  /* (L+1)^3 -> id or -1 */
    int *point_xyz; /* 3 per point, lattice coordinates */
    int n_faces, n_internal;
    tw_face *faces;
} tw_mesh;

static int tw_lat(const tw_mesh *m, int x, int y, int z)
{
    return (z * (m->L + 1) + y) * (m->L + 1) + x;
}

static int tw_point(tw_mesh *m, int x, int y, int z)
{
    int k = tw_lat(m, x, y, z);
    if (m->point_id[k] < 0) {
        m->point_id[k] = m->n_points;
        m->point_xyz[3 * m->n_points] = x;
        m->point_xyz[3 * m->n_points + 1] = y;
        m->point_xyz[3 * m->n_points + 2] = z;
        m->n_points++;
    }
    return m->point_id[k];
}

static int tw_cmp_face(const void *a, const void *b)
{
    const tw_face *x = a, *y = b;
    int bx = x->neighbour < 0, by = y->neighbour < 0;
    if (bx != by)
        return bx - by;
    if (x->owner != y->owner)
        return x->owner - y->owner;
    return x->neighbour - y->neighbour;
}

/* Faces between boxes: every side of every cell is cut into the unit
 * squares of the lattice; each square belongs to the face between the cell
 * and the cell on the other side. A face is the smaller of the two sides. */
static void tw_mesh_build(tw_mesh *m)
{
    int L = m->L, n3 = L * L * L;
    int *owner_of = malloc((size_t)n3 * sizeof *owner_of);
    for (int c = 0; c < m->n_cells; c++)
        for (int z = m->cells[c].lo[2]; z < m->cells[c].hi[2]; z++)
            for (int y = m->cells[c].lo[1]; y < m->cells[c].hi[1]; y++)
                for (int x = m->cells[c].lo[0]; x < m->cells[c].hi[0]; x++)
                    owner_of[(z * L + y) * L + x] = c;
    size_t lat = (size_t)(L + 1) * (L + 1) * (L + 1);
    m->point_id = malloc(lat * sizeof *m->point_id);
    m->point_xyz = malloc(3 * lat * sizeof *m->point_xyz);
    memset(m->point_id, 0xff, lat * sizeof *m->point_id);
    m->n_points = 0;
    m->faces = malloc((size_t)m->n_cells * 6 * 4 * sizeof *m->faces);
    m->n_faces = 0;
    for (int c = 0; c < m->n_cells; c++) {
        const tw_cell *cc = &m->cells[c];
        for (int a = 0; a < 3; a++)
            for (int side = 0; side < 2; side++) {
                int b = (a + 1) % 3, e = (a + 2) % 3;
                int plane = side ? cc->hi[a] : cc->lo[a];
                int out = side ? plane : plane - 1; /* the lattice layer across */
                /* The neighbour cells along this side, each face once: owner
                 * is the smaller id; a face between c and d is emitted by the
                 * cell whose side is the smaller (or by the smaller id). */
                for (int v = cc->lo[e]; v < cc->hi[e]; v++)
                    for (int u = cc->lo[b]; u < cc->hi[b]; u++) {
                        int d = -1;
                        if (out >= 0 && out < L) {
                            int q[3];
                            q[a] = out;
                            q[b] = u;
                            q[e] = v;
                            d = owner_of[(q[2] * L + q[1]) * L + q[0]];
                        }
                        /* The face rectangle: the side of the smaller cell. */
                        const tw_cell *small = cc;
                        if (d >= 0) {
                            const tw_cell *dc = &m->cells[d];
                            int sc = (cc->hi[b] - cc->lo[b]) * (cc->hi[e] - cc->lo[e]);
                            int sd = (dc->hi[b] - dc->lo[b]) * (dc->hi[e] - dc->lo[e]);
                            if (sd < sc || (sd == sc && d < c))
                                continue; /* d emits it */
                            small = cc;
                        }
                        /* Emit once per rectangle: only at its first unit square. */
                        if (u != small->lo[b] && d >= 0)
                            continue;
                        if (v != small->lo[e] && d >= 0)
                            continue;
                        if (d < 0 && (u != cc->lo[b] || v != cc->lo[e]))
                            continue;
                        int u0 = small->lo[b], u1 = small->hi[b], v0 = small->lo[e], v1 = small->hi[e];
                        int uv[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
                        tw_face *f = &m->faces[m->n_faces++];
                        int own = d < 0 || c < d ? c : d, nei = d < 0 ? -1 : (c < d ? d : c);
                        f->owner = own;
                        f->neighbour = nei;
                        /* Normal +a for (b, e) counter-clockwise; it must point
                         * out of the owner. */
                        int plus = (own == c) == (side == 1);
                        for (int k = 0; k < 4; k++) {
                            int kk = plus ? k : 3 - k, q[3];
                            q[a] = plane;
                            q[b] = uv[kk][0];
                            q[e] = uv[kk][1];
                            f->corner[k] = tw_point(m, q[0], q[1], q[2]);
                        }
                    }
            }
    }
    /* Boundary sides of coarse cells were emitted once per cell; interior
     * faces once per pair. Order like blockMesh: interior faces by owner,
     * then neighbour; then the boundary. */
    qsort(m->faces, (size_t)m->n_faces, sizeof *m->faces, tw_cmp_face);
    m->n_internal = 0;
    while (m->n_internal < m->n_faces && m->faces[m->n_internal].neighbour >= 0)
        m->n_internal++;
    free(owner_of);
}

static void tw_mesh_free(tw_mesh *m)
{
    free(m->cells);
    free(m->point_id);
    free(m->point_xyz);
    free(m->faces);
}

static void tw_header(FILE *f, const char *format, const char *cls, const char *object)
{
    fprintf(f, "/*--------------------------------*- C++ -*----------------------------------*\\\n"
               "  written by the dropref tests\n"
               "\\*---------------------------------------------------------------------------*/\n"
               "FoamFile\n{\n    version     2.0;\n    format      %s;\n    class       %s;\n"
               "    arch        \"LSB;label=32;scalar=64\";\n    object      %s;\n}\n"
               "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n",
               format, cls, object);
}

static FILE *tw_open(const char *dir, const char *name)
{
    char path[1024];
    int n = snprintf(path, sizeof path, "%s/%s", dir, name);
    return n > 0 && (size_t)n < sizeof path ? fopen(path, "wb") : NULL;
}

static void tw_labels(FILE *f, int binary, const int *v, int n)
{
    fprintf(f, "%d\n(", n);
    if (binary) {
        for (int i = 0; i < n; i++) {
            int32_t x = v[i];
            fwrite(&x, 4, 1, f);
        }
    } else {
        fputc('\n', f);
        for (int i = 0; i < n; i++)
            fprintf(f, "%d\n", v[i]);
    }
    fputs(")\n", f);
}

/* An OpenFOAM case: constant/polyMesh and TIME/alpha.water (uniform_value
 * >= 0 writes "uniform"). */
static int tw_write_foam(const tw_mesh *m, const double *alpha, const char *dir, const char *time,
                         int binary, double uniform_value)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/constant", dir);
    mkdir(dir, 0777);
    mkdir(p, 0777);
    snprintf(p, sizeof p, "%s/constant/polyMesh", dir);
    mkdir(p, 0777);
    const char *fmt = binary ? "binary" : "ascii";
    FILE *f = tw_open(p, "points");
    if (!f)
        return 0;
    tw_header(f, fmt, "vectorField", "points");
    fprintf(f, "%d\n(", m->n_points);
    if (!binary)
        fputc('\n', f);
    for (int i = 0; i < m->n_points; i++) {
        double x[3];
        for (int a = 0; a < 3; a++)
            x[a] = m->point_xyz[3 * i + a] * m->unit;
        if (binary)
            fwrite(x, 8, 3, f);
        else
            fprintf(f, "(%.17g %.17g %.17g)\n", x[0], x[1], x[2]);
    }
    fputs(")\n", f);
    fclose(f);
    f = tw_open(p, "faces");
    tw_header(f, fmt, binary ? "faceCompactList" : "faceList", "faces");
    if (binary) {
        int *off = malloc((size_t)(m->n_faces + 1) * sizeof *off);
        int *lab = malloc((size_t)m->n_faces * 4 * sizeof *lab);
        for (int i = 0; i <= m->n_faces; i++)
            off[i] = 4 * i;
        for (int i = 0; i < m->n_faces; i++)
            memcpy(lab + 4 * i, m->faces[i].corner, 4 * sizeof(int));
        tw_labels(f, 1, off, m->n_faces + 1);
        tw_labels(f, 1, lab, 4 * m->n_faces);
        free(off);
        free(lab);
    } else {
        fprintf(f, "%d\n(\n", m->n_faces);
        for (int i = 0; i < m->n_faces; i++)
            fprintf(f, "4(%d %d %d %d)\n", m->faces[i].corner[0], m->faces[i].corner[1],
                    m->faces[i].corner[2], m->faces[i].corner[3]);
        fputs(")\n", f);
    }
    fclose(f);
    int *v = malloc((size_t)m->n_faces * sizeof *v);
    for (int i = 0; i < m->n_faces; i++)
        v[i] = m->faces[i].owner;
    f = tw_open(p, "owner");
    tw_header(f, fmt, "labelList", "owner");
    tw_labels(f, binary, v, m->n_faces);
    fclose(f);
    for (int i = 0; i < m->n_internal; i++)
        v[i] = m->faces[i].neighbour;
    f = tw_open(p, "neighbour");
    tw_header(f, fmt, "labelList", "neighbour");
    tw_labels(f, binary, v, m->n_internal);
    fclose(f);
    free(v);
    snprintf(p, sizeof p, "%s/%s", dir, time);
    mkdir(p, 0777);
    f = tw_open(p, "alpha.water");
    tw_header(f, fmt, "volScalarField", "alpha.water");
    fputs("dimensions      [0 0 0 0 0 0 0];\n\n", f);
    if (uniform_value >= 0) {
        fprintf(f, "internalField   uniform %.17g;\n", uniform_value);
    } else {
        fprintf(f, "internalField   nonuniform List<scalar> \n%d\n(", m->n_cells);
        if (binary) {
            fwrite(alpha, 8, (size_t)m->n_cells, f);
        } else {
            fputc('\n', f);
            for (int i = 0; i < m->n_cells; i++)
                fprintf(f, "%.17g\n", alpha[i]);
        }
        fputs(")\n;\n", f);
    }
    fputs("\nboundaryField\n{\n    walls\n    {\n        type            zeroGradient;\n    }\n}\n", f);
    fclose(f);
    return 1;
}

/* --- VTK XML data arrays ---------------------------------------------------- */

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

static void tw_be(FILE *f, const void *p, size_t size)
{
    const unsigned char *b = p;
    for (size_t i = size; i-- > 0;)
        fputc(b[i], f);
}

/* A regular grid as a legacy STRUCTURED_POINTS or RECTILINEAR_GRID. */
static int tw_write_legacy(int n, double h, const double *alpha, const char *path, int binary,
                           int rectilinear)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fprintf(f, "# vtk DataFile Version 3.0\ndropref test\n%s\n", binary ? "BINARY" : "ASCII");
    if (rectilinear) {
        fprintf(f, "DATASET RECTILINEAR_GRID\nDIMENSIONS %d %d %d\n", n + 1, n + 1, n + 1);
        for (int a = 0; a < 3; a++) {
            fprintf(f, "%c_COORDINATES %d double\n", 'X' + a, n + 1);
            for (int i = 0; i <= n; i++) {
                double c = i * h;
                if (binary)
                    tw_be(f, &c, 8);
                else
                    fprintf(f, "%.17g\n", c);
            }
            if (binary)
                fputc('\n', f);
        }
    } else {
        fprintf(f, "DATASET STRUCTURED_POINTS\nDIMENSIONS %d %d %d\nORIGIN 0 0 0\nSPACING %.17g %.17g %.17g\n",
                n + 1, n + 1, n + 1, h, h, h);
    }
    size_t nc = (size_t)n * n * n;
    fprintf(f, "CELL_DATA %zu\nSCALARS p double 1\nLOOKUP_TABLE default\n", nc);
    for (size_t i = 0; i < nc; i++) {
        double z = 0.0;
        if (binary)
            tw_be(f, &z, 8);
        else
            fputs("0\n", f);
    }
    if (binary)
        fputc('\n', f);
    fprintf(f, "FIELD FieldData 1\nalpha.water 1 %zu double\n", nc);
    for (size_t i = 0; i < nc; i++) {
        if (binary)
            tw_be(f, &alpha[i], 8);
        else
            fprintf(f, "%.17g\n", alpha[i]);
    }
    if (binary)
        fputc('\n', f);
    fclose(f);
    return 1;
}

#endif
