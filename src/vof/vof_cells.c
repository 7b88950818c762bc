/* vof_cells.c — VTK unstructured cells to a polyhedral field.
 *
 * Each cell is a set of faces (the VTK cell type's faces, or the faces a
 * polyhedron lists). Its centre and volume come from the same face-pyramid
 * decomposition OpenFOAM uses (from the mean of the face centres; each
 * pyramid's volume taken unsigned, so either orientation convention works
 * for convex and star-shaped cells). Two cells are face neighbours when they
 * have a face with the same point set: faces are keyed by a 64-bit hash of
 * their sorted point ids, sorted, and equal keys paired. A face shared by
 * three or more cells is an error. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vof_internal.h"

enum { MAX_FACE_POINTS = 1024 };

/* Faces of the fixed VTK cell types, as local point indices, -1 ending a
 * face; the orientation does not matter here. */
static const int tet_faces[] = {0, 1, 3, -1, 1, 2, 3, -1, 2, 0, 3, -1, 0, 2, 1, -1};
static const int voxel_faces[] = {0, 2, 3, 1, -1, 4, 5, 7, 6, -1, 0, 1, 5, 4, -1,
                                  1, 3, 7, 5, -1, 3, 2, 6, 7, -1, 2, 0, 4, 6, -1};
static const int hex_faces[] = {0, 3, 2, 1, -1, 4, 5, 6, 7, -1, 0, 1, 5, 4, -1,
                                1, 2, 6, 5, -1, 2, 3, 7, 6, -1, 3, 0, 4, 7, -1};
static const int wedge_faces[] = {0, 1, 2, -1, 3, 5, 4, -1, 0, 3, 4, 1, -1,
                                  1, 4, 5, 2, -1, 2, 5, 3, 0, -1};
static const int pyramid_faces[] = {0, 3, 2, 1, -1, 0, 1, 4, -1, 1, 2, 4, -1,
                                    2, 3, 4, -1, 3, 0, 4, -1};

typedef struct cell_type {
    int vtk, points, faces;
    const int *list;
    size_t list_size;
} cell_type;

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))
static const cell_type types[] = {
    {10, 4, 4, tet_faces, COUNT(tet_faces)},
    {11, 8, 6, voxel_faces, COUNT(voxel_faces)},
    {12, 8, 6, hex_faces, COUNT(hex_faces)},
    {13, 6, 5, wedge_faces, COUNT(wedge_faces)},
    {14, 5, 5, pyramid_faces, COUNT(pyramid_faces)},
};

static const cell_type *find_type(int vtk)
{
    for (size_t i = 0; i < COUNT(types); i++)
        if (types[i].vtk == vtk)
            return &types[i];
    return NULL;
}

typedef struct face_key {
    uint64_t hash;
    uint32_t cell;
} face_key;

static uint64_t mix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static uint64_t face_hash(const uint32_t *ids, size_t n)
{
    uint32_t s[MAX_FACE_POINTS];
    memcpy(s, ids, n * sizeof *s);
    if (n <= 8) {
        for (size_t i = 1; i < n; i++)
            for (size_t j = i; j > 0 && s[j - 1] > s[j]; j--) {
                uint32_t t = s[j];
                s[j] = s[j - 1];
                s[j - 1] = t;
            }
    } else {
        qsort(s, n, sizeof *s, cmp_u32);
    }
    uint64_t h = mix64(n);
    for (size_t i = 0; i < n; i++)
        h = mix64(h ^ s[i]);
    return h;
}

static int cmp_key(const void *a, const void *b)
{
    const face_key *x = a, *y = b;
    if (x->hash != y->hash)
        return x->hash < y->hash ? -1 : 1;
    return x->cell < y->cell ? -1 : x->cell > y->cell;
}

/* Walks the faces of cell i: calls back with each face's point ids. Returns
 * the face count, or -1 with err filled (bad stream). */
typedef struct walker {
    const char *name;
    const vof_vtk_cells *c;
    size_t poly_start; /* start of the next polyhedron's face stream */
    dr_error *err;
} walker;

typedef void (*face_fn)(void *user, uint32_t cell, const uint32_t *ids, size_t n);

static long walk_cell(walker *w, size_t i, face_fn fn, void *user)
{
    const vof_vtk_cells *c = w->c;
    size_t begin = i ? (size_t)c->offsets[i - 1] : 0, end = (size_t)c->offsets[i];
    uint32_t ids[MAX_FACE_POINTS];
    int type = c->types[i];
    if (type == 42) {
        if (!c->poly_faces || !c->poly_offsets || c->poly_offsets[i] < 0) {
            dr_error_set(w->err, DR_ERR_PARSE,
                         "%s: cell %zu is a polyhedron but its faces are not given", w->name, i);
            return -1;
        }
        size_t p = w->poly_start, stop = (size_t)c->poly_offsets[i];
        if (stop > c->poly_faces_size || stop < p + 1) {
            dr_error_set(w->err, DR_ERR_PARSE, "%s: cell %zu: face offsets out of order or past "
                                               "the end of the faces array", w->name, i);
            return -1;
        }
        int64_t nf = c->poly_faces[p++];
        if (nf < 4) {
            dr_error_set(w->err, DR_ERR_PARSE, "%s: polyhedron %zu has %lld faces (at least 4)",
                         w->name, i, (long long)nf);
            return -1;
        }
        for (int64_t k = 0; k < nf; k++) {
            int64_t np = p < stop ? c->poly_faces[p++] : -1;
            if (np < 3 || np > MAX_FACE_POINTS || (size_t)np > stop - p) {
                dr_error_set(w->err, DR_ERR_PARSE,
                             "%s: polyhedron %zu, face %lld: bad point count %lld", w->name, i,
                             (long long)k, (long long)np);
                return -1;
            }
            for (int64_t j = 0; j < np; j++) {
                int64_t id = c->poly_faces[p++];
                if (id < 0 || (size_t)id >= c->point_count) {
                    dr_error_set(w->err, DR_ERR_PARSE,
                                 "%s: polyhedron %zu refers to point %lld of %zu", w->name, i,
                                 (long long)id, c->point_count);
                    return -1;
                }
                ids[j] = (uint32_t)id;
            }
            if (fn)
                fn(user, (uint32_t)i, ids, (size_t)np);
        }
        if (p != stop) {
            dr_error_set(w->err, DR_ERR_PARSE,
                         "%s: polyhedron %zu: its face stream has %zu values past its faces",
                         w->name, i, stop - p);
            return -1;
        }
        w->poly_start = stop;
        return (long)nf;
    }
    const cell_type *t = find_type(type);
    if (!t) {
        dr_error_set(w->err, DR_ERR_UNSUPPORTED,
                     "%s: cell %zu has VTK type %d; supported are volume cells: tetra (10), "
                     "voxel (11), hexahedron (12), wedge (13), pyramid (14), polyhedron (42)",
                     w->name, i, type);
        return -1;
    }
    if (end - begin != (size_t)t->points) {
        dr_error_set(w->err, DR_ERR_PARSE, "%s: cell %zu (type %d) has %zu points, expected %d",
                     w->name, i, type, end - begin, t->points);
        return -1;
    }
    size_t n = 0;
    for (size_t k = 0; k < t->list_size; k++) {
        if (t->list[k] < 0) {
            if (fn)
                fn(user, (uint32_t)i, ids, n);
            n = 0;
            continue;
        }
        ids[n++] = (uint32_t)c->conn[begin + (size_t)t->list[k]];
    }
    return t->faces;
}

typedef struct geom_acc {
    const double *pts;
    double cest[3];
    int pass;
    double centre[3], vol3;
    face_key *keys;
    size_t key_count;
} geom_acc;

static void on_face(void *user, uint32_t cell, const uint32_t *ids, size_t n)
{
    geom_acc *g = user;
    double fc[3], fa[3];
    vof_face_geometry(g->pts, ids, n, fc, fa);
    if (g->pass == 0) {
        for (int a = 0; a < 3; a++)
            g->cest[a] += fc[a];
        g->keys[g->key_count].hash = face_hash(ids, n);
        g->keys[g->key_count].cell = cell;
        g->key_count++;
        return;
    }
    double pyr3 = fabs(fa[0] * (fc[0] - g->cest[0]) + fa[1] * (fc[1] - g->cest[1]) +
                       fa[2] * (fc[2] - g->cest[2]));
    for (int a = 0; a < 3; a++)
        g->centre[a] += pyr3 * (0.75 * fc[a] + 0.25 * g->cest[a]);
    g->vol3 += pyr3;
}

dr_status vof_build_vtk_cells(const char *name, const vof_vtk_cells *c, vof_budget *b,
                              dr_vof_field *f)
{
    dr_error *err = b->err;
    size_t n = c->cell_count;
    /* Validate the connectivity before trusting any index. */
    for (size_t i = 0; i < n; i++) {
        int64_t end = c->offsets[i], begin = i ? c->offsets[i - 1] : 0;
        if (end < begin || (uint64_t)end > c->conn_size)
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s: cell %zu: offset %lld is out of order or past the %zu "
                                "connectivity entries", name, i, (long long)end, c->conn_size);
    }
    for (size_t k = 0; k < c->conn_size; k++)
        if (c->conn[k] < 0 || (uint64_t)c->conn[k] >= c->point_count)
            return dr_error_set(err, DR_ERR_PARSE,
                                "%s: connectivity entry %zu refers to point %lld, but there are "
                                "%zu points", name, k, (long long)c->conn[k], c->point_count);
    walker w = {name, c, 0, err};
    size_t total_faces = 0;
    for (size_t i = 0; i < n; i++) {
        long nf = walk_cell(&w, i, NULL, NULL);
        if (nf < 0)
            return err ? err->status : DR_ERR_PARSE;
        total_faces += (size_t)nf;
    }
    face_key *keys = vof_alloc(b, total_faces, sizeof *keys, "cell faces");
    if (!keys)
        return DR_ERR_NOMEM;
    f->centre = vof_alloc(b, n, 3 * sizeof(double), "cell centres");
    f->volume = vof_alloc(b, n, sizeof(double), "cell volumes");
    if (!f->centre || !f->volume) {
        free(keys);
        return DR_ERR_NOMEM;
    }
    geom_acc g;
    memset(&g, 0, sizeof g);
    g.pts = c->points;
    g.keys = keys;
    w.poly_start = 0;
    walker w2 = w;
    for (size_t i = 0; i < n; i++) {
        memset(g.cest, 0, sizeof g.cest);
        memset(g.centre, 0, sizeof g.centre);
        g.vol3 = 0.0;
        g.pass = 0;
        size_t k0 = g.key_count;
        long nf = walk_cell(&w, i, on_face, &g);
        for (int a = 0; a < 3; a++)
            g.cest[a] /= (double)nf;
        (void)k0;
        g.pass = 1;
        walk_cell(&w2, i, on_face, &g);
        double v = g.vol3 / 3.0;
        if (!(v > 0.0) || !isfinite(v)) {
            free(keys);
            return dr_error_set(err, DR_ERR_INVALID, "%s: cell %zu has volume %g (degenerate)",
                                name, i, v);
        }
        for (int a = 0; a < 3; a++)
            f->centre[3 * i + (size_t)a] = g.centre[a] / g.vol3;
        f->volume[i] = v;
    }
    qsort(keys, total_faces, sizeof *keys, cmp_key);
    size_t pairs = 0;
    for (size_t i = 0; i < total_faces;) {
        size_t j = i + 1;
        while (j < total_faces && keys[j].hash == keys[i].hash)
            j++;
        if (j - i > 2) {
            dr_status s = dr_error_set(err, DR_ERR_INVALID,
                                       "%s: one face is shared by %zu cells (cells %u, %u, %u): "
                                       "duplicate or overlapping cells", name, j - i, keys[i].cell,
                                       keys[i + 1].cell, keys[i + 2].cell);
            free(keys);
            return s;
        }
        pairs += j - i == 2 && keys[i].cell != keys[i + 1].cell;
        i = j;
    }
    f->pairs = vof_alloc(b, pairs, 2 * sizeof(uint32_t), "face pairs");
    if (!f->pairs) {
        free(keys);
        return DR_ERR_NOMEM;
    }
    size_t k = 0;
    for (size_t i = 0; i + 1 < total_faces; i++)
        if (keys[i].hash == keys[i + 1].hash && keys[i].cell != keys[i + 1].cell) {
            f->pairs[2 * k] = keys[i].cell;
            f->pairs[2 * k + 1] = keys[i + 1].cell;
            k++;
            i++;
        }
    f->pair_count = k;
    vof_release(b, total_faces, sizeof *keys);
    free(keys);
    f->kind = VOF_POLYHEDRAL;
    f->n = n;
    return DR_OK;
}
