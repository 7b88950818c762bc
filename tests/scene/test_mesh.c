/* test_mesh.c — meshes against geometry known in closed form: OBJ/PLY/STL
 * files written here and imported through assimp (triangle counts, bounds
 * after scale/translate), the tyre torus (every vertex on the tube at the
 * minor radius, closed and outward-oriented, volume near 2 pi^2 R r^2), the
 * box (closed, volume = product of sides) and the ground quad (normal +y). */
#include "dropref/dr_scene.h"
#include "harness.h"
#include "scene_test_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const double PI = 3.14159265358979323846;

#define SCENE_HEAD                                                                              \
    "{\"format\": \"dropref-scene/1\","                                                         \
    " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"  \
    "  \"fov_y_degrees\": 40, \"width\": 64, \"height\": 48},"                                   \
    " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]}," \
    " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"                         \
    " \"droplets\": [[0, 0, 0, 0.1]], \"objects\": "

static dr_scene *load_objects(const tu_dir *dir, const char *objects_json)
{
    char text[4096];
    snprintf(text, sizeof text, "%s%s}", SCENE_HEAD, objects_json);
    dr_scene *sc = NULL;
    dr_error err;
    if (dr_scene_from_string(text, "mesh-test", dir->path, NULL, &sc, &err) != DR_OK) {
        th_check(0, "scene rejected: %s", err.message);
        return NULL;
    }
    return sc;
}

static void bounds(const dr_mesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (size_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], (double)m->positions[3 * v + k]);
            hi[k] = fmax(hi[k], (double)m->positions[3 * v + k]);
        }
}

static double bounds_error(const dr_mesh *m, const double want_lo[3], const double want_hi[3])
{
    double lo[3], hi[3], e = 0;
    bounds(m, lo, hi);
    for (int k = 0; k < 3; k++)
        e = fmax(e, fmax(fabs(lo[k] - want_lo[k]), fabs(hi[k] - want_hi[k])));
    return e;
}

/* Counts directed edges; a closed, consistently oriented mesh has every
 * directed edge once and its reverse once. Returns the number of edges that
 * break this. */
static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static size_t open_edges(const dr_mesh *m)
{
    size_t n = 3 * m->triangle_count;
    uint64_t *e = malloc(n * sizeof *e);
    for (size_t t = 0; t < m->triangle_count; t++)
        for (int k = 0; k < 3; k++) {
            uint64_t a = m->indices[3 * t + k], b = m->indices[3 * t + (k + 1) % 3];
            e[3 * t + k] = a << 32 | b;
        }
    qsort(e, n, sizeof *e, cmp_u64);
    size_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (i + 1 < n && e[i + 1] == e[i])
            bad++; /* the same directed edge twice */
        uint64_t rev = (e[i] & 0xffffffffu) << 32 | e[i] >> 32;
        if (!bsearch(&rev, e, n, sizeof *e, cmp_u64))
            bad++;
    }
    free(e);
    return bad;
}

/* Signed volume by the divergence theorem (positive when outward CCW). */
static double signed_volume(const dr_mesh *m)
{
    double v = 0;
    for (size_t t = 0; t < m->triangle_count; t++) {
        const float *a = m->positions + 3 * m->indices[3 * t];
        const float *b = m->positions + 3 * m->indices[3 * t + 1];
        const float *c = m->positions + 3 * m->indices[3 * t + 2];
        double ax = (double)a[0], ay = (double)a[1], az = (double)a[2], bx = (double)b[0], by = (double)b[1], bz = (double)b[2], cx = (double)c[0],
               cy = (double)c[1], cz = (double)c[2];
        v += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    }
    return v / 6.0;
}

static void check_imports(tu_dir *dir)
{
    /* A unit cube of 6 quads: triangulated to 12, 8 shared vertices. */
    tu_write_text(dir, "cube.obj",
                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                  "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
    /* A tetrahedron, ASCII PLY. */
    tu_write_text(dir, "tet.ply",
                  "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                  "end_header\n0 0 0\n2 0 0\n0 3 0\n0 0 4\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    /* A square of two facets, ASCII STL (no shared vertices in the file). */
    tu_write_text(dir, "square.stl",
                  "solid sq\n"
                  "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                  "endloop\nendfacet\n"
                  "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
                  "endloop\nendfacet\nendsolid sq\n");
    dr_scene *sc = load_objects(
        dir, "[{\"type\": \"mesh\", \"path\": \"cube.obj\", \"albedo\": [0.5, 0.5, 0.5],"
             "  \"scale\": 2, \"translate\": [1, 0, -1]},"
             " {\"type\": \"mesh\", \"path\": \"tet.ply\", \"albedo\": [0.5, 0.5, 0.5],"
             "  \"scale\": [1, 2, 0.5]},"
             " {\"type\": \"mesh\", \"path\": \"square.stl\", \"albedo\": [0.5, 0.5, 0.5],"
             "  \"translate\": [0, 0, 3]}]");
    if (!sc)
        return;
    const dr_scene_data *d = dr_scene_get(sc);
    if (!th_check(d->object_count == 3, "object count %zu", d->object_count)) {
        dr_scene_destroy(sc);
        return;
    }
    const dr_mesh *cube = &d->objects[0].mesh, *tet = &d->objects[1].mesh,
                  *sq = &d->objects[2].mesh;
    printf("OBJ cube: %zu triangles %zu vertices; PLY tet: %zu/%zu; STL square: %zu/%zu\n",
           cube->triangle_count, cube->vertex_count, tet->triangle_count, tet->vertex_count,
           sq->triangle_count, sq->vertex_count);
    th_check(cube->triangle_count == 12, "OBJ cube: %zu triangles, want 12", cube->triangle_count);
    th_check(tet->triangle_count == 4, "PLY tetrahedron: %zu triangles, want 4", tet->triangle_count);
    th_check(sq->triangle_count == 2, "STL square: %zu triangles, want 2", sq->triangle_count);
    const double cube_lo[3] = {1, 0, -1}, cube_hi[3] = {3, 2, 1};
    const double tet_lo[3] = {0, 0, 0}, tet_hi[3] = {2, 6, 2};
    const double sq_lo[3] = {0, 0, 3}, sq_hi[3] = {1, 1, 3};
    th_measure_le("OBJ cube bounds after scale 2 + translate", bounds_error(cube, cube_lo, cube_hi), 0);
    th_measure_le("PLY tetrahedron bounds after scale [1,2,0.5]", bounds_error(tet, tet_lo, tet_hi), 0);
    th_measure_le("STL square bounds after translate", bounds_error(sq, sq_lo, sq_hi), 0);
    th_measure_le("OBJ cube |volume - 8| (outward, closed)", fabs(signed_volume(cube) - 8.0), 1e-6);
    th_check(open_edges(cube) == 0, "OBJ cube is not closed after joining vertices");
    /* Tetrahedron volume = (2 * 6 * 2) / 6 = 4 after scaling. */
    th_measure_le("PLY tetrahedron |volume - 4|", fabs(fabs(signed_volume(tet)) - 4.0), 1e-6);
    dr_scene_destroy(sc);
}

/* A scene whose one object is `path` must fail with `status` and a message
 * holding `expect`. */
static void expect_refused(const tu_dir *dir, const char *path, dr_status status,
                           const char *expect)
{
    char text[4096];
    snprintf(text, sizeof text,
             "%s[{\"type\": \"mesh\", \"path\": \"%s\", \"albedo\": [1, 1, 1]}]}",
             SCENE_HEAD, path);
    dr_scene *sc = NULL;
    dr_error err;
    dr_error_clear(&err);
    dr_status s = dr_scene_from_string(text, "mesh-test", dir->path, NULL, &sc, &err);
    printf("%-22s %s\n", path, err.message);
    th_check(s == status && sc == NULL && strstr(err.message, expect) &&
                 strstr(err.message, "$.objects[0].path"),
             "%s: got %s \"%s\", want %s with \"%s\"", path, dr_status_name(s), err.message,
             dr_status_name(status), expect);
    dr_scene_destroy(sc);
}

/* Files that made assimp loop for ever, allocate gigabytes or read another
 * file: refused (or confined) before assimp sees them. */
static void check_hostile_files(tu_dir *dir)
{
    /* No end_header: assimp 5.2 loops for ever on it. */
    tu_write_text(dir, "endless.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                  "property float y\nproperty float z\n0 0 0\n1 0 0\n0 1 0\n");
    expect_refused(dir, "endless.ply", DR_ERR_PARSE, "no \"end_header\" line");
    /* 10^9 vertices declared in a file of a few hundred bytes. */
    char big[400];
    int n = snprintf(big, sizeof big,
                     "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                     "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                     "property list uchar int vertex_indices\nend_header\n");
    memset(big + n, 0, sizeof big - (size_t)n);
    tu_write_file(dir, "huge.ply", big, sizeof big);
    expect_refused(dir, "huge.ply", DR_ERR_PARSE, "declares 1000000000 vertex, 1 face");
    /* A binary STL whose 84 + 50 * count wraps around 2^32 to its size. */
    unsigned char stl[184];
    memset(stl, 0, sizeof stl);
    uint32_t count = 0;
    for (unsigned long long k = 1; k < 50 && !count; k++)
        if ((k * 4294967296ull + sizeof stl - 84) % 50 == 0)
            count = (uint32_t)((k * 4294967296ull + sizeof stl - 84) / 50);
    for (int i = 0; i < 4; i++)
        stl[80 + i] = (unsigned char)(count >> (8 * i));
    th_check((uint32_t)(84u + 50u * count) == (uint32_t)sizeof stl, "STL wrap not set up");
    tu_write_file(dir, "wrap.stl", stl, sizeof stl);
    expect_refused(dir, "wrap.stl", DR_ERR_PARSE, "binary STL declares");
    /* An OBJ naming a FIFO as its material library: assimp would block on
     * it for ever; the mesh's own file is the only one it may open. */
    char fifo[1024];
    snprintf(fifo, sizeof fifo, "%s/pipe.mtl", dir->path);
    if (th_check(mkfifo(fifo, 0600) == 0, "mkfifo %s failed", fifo)) {
        tu_write_text(dir, "mtl.obj", "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        dr_scene *sc = load_objects(
            dir, "[{\"type\": \"mesh\", \"path\": \"mtl.obj\", \"albedo\": [1, 1, 1]}]");
        th_check(sc && dr_scene_get(sc)->objects[0].mesh.triangle_count == 1,
                 "OBJ with a FIFO mtllib: not one triangle");
        dr_scene_destroy(sc);
        unlink(fifo);
    }
}

static void check_torus(void)
{
    const double R = 0.25, r = 0.08, cx = 0.1, cy = 0.33, cz = -0.2;
    const double ax = 1 / sqrt(3.0), ay = 1 / sqrt(3.0), az = -1 / sqrt(3.0);
    const unsigned M = 64, m = 24;
    char objects[512];
    snprintf(objects, sizeof objects,
             "[{\"type\": \"tyre\", \"center\": [%.17g, %.17g, %.17g], \"axis\": [2, 2, -2],"
             "  \"major_radius\": %.17g, \"minor_radius\": %.17g, \"segments\": [%u, %u],"
             "  \"albedo\": [0.1, 0.1, 0.1]}]",
             cx, cy, cz, R, r, M, m);
    tu_dir none = {".", {{0}}, 0};
    dr_scene *sc = load_objects(&none, objects);
    if (!sc)
        return;
    const dr_mesh *t = &dr_scene_get(sc)->objects[0].mesh;
    th_check(t->vertex_count == (size_t)M * m, "torus vertices %zu, want %u", t->vertex_count, M * m);
    th_check(t->triangle_count == 2 * (size_t)M * m, "torus triangles %zu, want %u",
             t->triangle_count, 2 * M * m);
    /* Distance of each vertex from the tube's centre circle, computed from
     * the axis given above (not the library's frame). */
    double worst = 0, worst_outward = INFINITY;
    for (size_t v = 0; v < t->vertex_count; v++) {
        double px = (double)t->positions[3 * v] - cx, py = (double)t->positions[3 * v + 1] - cy,
               pz = (double)t->positions[3 * v + 2] - cz;
        double h = px * ax + py * ay + pz * az;
        double qx = px - h * ax, qy = py - h * ay, qz = pz - h * az;
        double rho = sqrt(qx * qx + qy * qy + qz * qz);
        double dist = sqrt((rho - R) * (rho - R) + h * h);
        worst = fmax(worst, fabs(dist - r));
    }
    for (size_t k = 0; k < t->triangle_count; k++) {
        const float *a = t->positions + 3 * t->indices[3 * k];
        const float *b = t->positions + 3 * t->indices[3 * k + 1];
        const float *c = t->positions + 3 * t->indices[3 * k + 2];
        double e1[3] = {(double)b[0] - (double)a[0], (double)b[1] - (double)a[1], (double)b[2] - (double)a[2]};
        double e2[3] = {(double)c[0] - (double)a[0], (double)c[1] - (double)a[1], (double)c[2] - (double)a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        /* Outward: away from the nearest point of the centre circle. */
        double g[3] = {((double)a[0] + (double)b[0] + (double)c[0]) / 3 - cx, ((double)a[1] + (double)b[1] + (double)c[1]) / 3 - cy,
                       ((double)a[2] + (double)b[2] + (double)c[2]) / 3 - cz};
        double h = g[0] * ax + g[1] * ay + g[2] * az;
        double q[3] = {g[0] - h * ax, g[1] - h * ay, g[2] - h * az};
        double ql = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        double o[3] = {g[0] - R * q[0] / ql, g[1] - R * q[1] / ql, g[2] - R * q[2] / ql};
        double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double ol = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        worst_outward = fmin(worst_outward, (n[0] * o[0] + n[1] * o[1] + n[2] * o[2]) / (nl * ol));
    }
    th_measure_le("torus: max |distance from tube circle - minor radius|", worst, 1e-6);
    th_measure_le("torus: -min cos(normal, outward)", -worst_outward, -0.9);
    size_t open = open_edges(t);
    th_measure_le("torus: open or doubled directed edges", (double)open, 0);
    /* The polyhedral torus is smaller than the smooth one by about the
     * area ratio of the inscribed polygons, sinc(2 pi / m) sinc(2 pi / M). */
    double exact = 2 * PI * PI * R * r * r, vol = signed_volume(t);
    double am = 2 * PI / m, aM = 2 * PI / M;
    double ratio = sin(am) / am * sin(aM) / aM;
    printf("torus volume / smooth = %.6f, inscribed-polygon estimate %.6f\n", vol / exact, ratio);
    th_measure_le("torus: |volume / smooth - sinc * sinc|", fabs(vol / exact - ratio), 2e-4);
    th_check(vol > 0, "torus volume %g is not positive (inward triangles)", vol);
    dr_scene_destroy(sc);
}

static void check_box_and_ground(void)
{
    tu_dir none = {".", {{0}}, 0};
    dr_scene *sc = load_objects(
        &none, "[{\"type\": \"box\", \"min\": [-1, 0, 2], \"max\": [0.5, 0.25, 4], \"albedo\": [1, 1, 1]},"
               " {\"type\": \"ground\", \"height\": -0.5, \"extent\": 20, \"albedo\": [0.2, 0.2, 0.2]}]");
    if (!sc)
        return;
    const dr_scene_data *d = dr_scene_get(sc);
    const dr_mesh *box = &d->objects[0].mesh, *ground = &d->objects[1].mesh;
    th_measure_le("box: |volume - 1.5 * 0.25 * 2|", fabs(signed_volume(box) - 0.75), 1e-6);
    th_check(open_edges(box) == 0 && box->triangle_count == 12, "box not a closed 12-triangle mesh");
    const double lo[3] = {-1, 0, 2}, hi[3] = {0.5, 0.25, 4};
    th_measure_le("box bounds", bounds_error(box, lo, hi), 0);
    double worst_up = 1;
    for (size_t k = 0; k < ground->triangle_count; k++) {
        const float *a = ground->positions + 3 * ground->indices[3 * k];
        const float *b = ground->positions + 3 * ground->indices[3 * k + 1];
        const float *c = ground->positions + 3 * ground->indices[3 * k + 2];
        double e1x = (double)b[0] - (double)a[0], e1z = (double)b[2] - (double)a[2], e2x = (double)c[0] - (double)a[0], e2z = (double)c[2] - (double)a[2];
        double ny = e1z * e2x - e1x * e2z;
        worst_up = fmin(worst_up, ny);
    }
    th_check(worst_up > 0, "ground triangle faces down");
    const double glo[3] = {-20, -0.5, -20}, ghi[3] = {20, -0.5, 20};
    th_measure_le("ground bounds", bounds_error(ground, glo, ghi), 0);
    dr_scene_destroy(sc);
}

int main(void)
{
    tu_dir dir;
    if (!tu_dir_create(&dir)) {
        printf("cannot create a temporary directory\n");
        return 1;
    }
    check_imports(&dir);
    check_hostile_files(&dir);
    check_torus();
    check_box_and_ground();
    tu_dir_remove(&dir);
    return th_finish("scene_mesh");
}
