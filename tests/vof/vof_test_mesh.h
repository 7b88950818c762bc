/* vof_test_mesh.h — the vof tests' own mesh (independent of src/vof): a grid
 * of axis-aligned boxes on an integer lattice, with 2:1 refinement allowed
 * (hanging nodes), its points and its faces in the order OpenFOAM wants
 * them (internal faces first, by owner, then by neighbour). The writers of
 * vof_write_foam.h and vof_write_vtk_xml.h write it with its α values. */
#ifndef DROPREF_TEST_VOF_TEST_MESH_H
#define DROPREF_TEST_VOF_TEST_MESH_H

#include <stdlib.h>
#include <string.h>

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
#endif
