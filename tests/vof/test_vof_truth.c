/* test_vof_truth.c — droplets found from fields whose spheres are known.
 *
 * The test builds, by its own code (vof_test_mesh.h, vof_write_*.h), what
 * blockMesh + setFields sphereToCell would: a grid of the unit cube, its
 * lower half in x refined 2:1 (hanging nodes at x = 0.5), and α from
 * spheres, either
 *   binary: α = 1 where the cell centre lies inside a sphere (sphereToCell),
 *   partial: α = the fraction of S³ sub-samples per lattice unit inside,
 * plus a bulk pool (y < 0.1) that must be counted and left out. It writes
 * the case as OpenFOAM ASCII and binary, uniform, and as .vtu polyhedra in
 * every encoding; and a regular grid as .vti/.vtr/legacy files.
 *
 * Two references, each printed beside its bound:
 *  1. exact: Σα·V and the α·V-weighted centroid of each sphere's cells,
 *     summed here in long double from the test's own cell list: the readers
 *     and the rule must reproduce them to 1e-12 (relative, centroid in cell
 *     units);
 *  2. the placed sphere: a sample point is counted when its sampling box
 *     (side s) has its centre inside, so the counted set lies between the
 *     spheres of radius r ± d, d = s·√3/2: |V − V_true| ≤ V(r+d) − V(r−d) =
 *     ΔV, and |c − c_true| ≤ ΔV·(r+d)/V (the first moment of the symmetric
 *     difference over the counted volume).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_vof.h"
#include "harness.h"
#include "vof_test_mesh.h"
#include "vof_write_foam.h"
#include "vof_write_vtk_legacy.h"
#include "vof_write_vtk_xml.h"

enum { N = 12, S = 6, MAX_CELLS = 500 };
static const double PI = 3.14159265358979323846;

typedef struct sphere {
    double c[3], r;
} sphere;

/* Straddling the interface, coarse only, fine only, and one inside a single
 * fine cell (the paper rule's case). */
static const sphere spheres[] = {
    {{0.513, 0.47, 0.52}, 0.13},
    {{0.76, 0.71, 0.27}, 0.1},
    {{0.23, 0.3, 0.75}, 0.06},
    {{0.3125, 0.6458333333333333, 0.3958333333333333}, 0.018},
};
enum { NS = sizeof spheres / sizeof spheres[0] };

static double ball(double r)
{
    return r > 0 ? 4.0 / 3.0 * PI * r * r * r : 0.0;
}

static int inside(const double p[3], int *which)
{
    for (int k = 0; k < NS; k++) {
        double dx = p[0] - spheres[k].c[0], dy = p[1] - spheres[k].c[1], dz = p[2] - spheres[k].c[2];
        if (dx * dx + dy * dy + dz * dz < spheres[k].r * spheres[k].r) {
            *which = k;
            return 1;
        }
    }
    if (p[1] < 0.1) {
        *which = NS; /* the pool */
        return 1;
    }
    return 0;
}

/* α of one box (lattice units lo..hi, unit u): binary from the centre,
 * partial from sub-samples; *which = the sphere it belongs to (or -1). */
static double box_alpha(const int lo[3], const int hi[3], double u, int partial, int *which)
{
    *which = -1;
    if (!partial) {
        double p[3];
        for (int a = 0; a < 3; a++)
            p[a] = 0.5 * (lo[a] + hi[a]) * u;
        return inside(p, which) ? 1.0 : 0.0;
    }
    int ns[3], in = 0, total = 1;
    for (int a = 0; a < 3; a++) {
        ns[a] = (hi[a] - lo[a]) * S;
        total *= ns[a];
    }
    for (int k = 0; k < ns[2]; k++)
        for (int j = 0; j < ns[1]; j++)
            for (int i = 0; i < ns[0]; i++) {
                double p[3] = {(lo[0] + (i + 0.5) / S) * u, (lo[1] + (j + 0.5) / S) * u,
                               (lo[2] + (k + 0.5) / S) * u};
                int w;
                if (inside(p, &w)) {
                    in++;
                    *which = w;
                }
            }
    return (double)in / total;
}

typedef struct expect {
    long double w, wx[3];
    int cells;
} expect;

static void build_mesh(tw_mesh *m)
{
    memset(m, 0, sizeof *m);
    m->L = 2 * N;
    m->unit = 1.0 / m->L;
    m->cells = malloc(sizeof(tw_cell) * 8 * N * N * N);
    /* Cell order: fine cells (x < 0.5) then coarse ones, each x fastest. */
    for (int z = 0; z < 2 * N; z++)
        for (int y = 0; y < 2 * N; y++)
            for (int x = 0; x < N; x++)
                m->cells[m->n_cells++] = (tw_cell){{x, y, z}, {x + 1, y + 1, z + 1}};
    for (int z = 0; z < N; z++)
        for (int y = 0; y < N; y++)
            for (int x = N / 2; x < N; x++)
                m->cells[m->n_cells++] = (tw_cell){{2 * x, 2 * y, 2 * z}, {2 * x + 2, 2 * y + 2, 2 * z + 2}};
    tw_mesh_build(m);
}

/* Checks the droplets of one read against the exact sums and the spheres. */
static void check_droplets(const char *label, const dr_droplet *d, size_t n,
                           const dr_vof_extract_stats *st, const expect *ex, double sample,
                           int show)
{
    th_check(st->bulk_components == 1, "%s: %zu bulk components, want 1 (the pool)", label,
             st->bulk_components);
    th_check(n == NS, "%s: %zu droplets, want %d", label, n, NS);
    if (n != NS)
        return;
    double worst_v = 0, worst_c = 0;
    for (int k = 0; k < NS; k++) {
        /* Match by nearest centre. */
        int best = 0;
        double bd = HUGE_VAL;
        for (size_t i = 0; i < n; i++) {
            double dd = hypot(hypot(d[i].center.x - spheres[k].c[0], d[i].center.y - spheres[k].c[1]),
                              d[i].center.z - spheres[k].c[2]);
            if (dd < bd) {
                bd = dd;
                best = (int)i;
            }
        }
        double v = ball(d[best].radius);
        double cx = (double)(ex[k].wx[0] / ex[k].w), cy = (double)(ex[k].wx[1] / ex[k].w),
               cz = (double)(ex[k].wx[2] / ex[k].w);
        double ev = fabs(v - (double)ex[k].w) / (double)ex[k].w;
        double ec = hypot(hypot(d[best].center.x - cx, d[best].center.y - cy), d[best].center.z - cz) /
                    sample;
        worst_v = ev > worst_v ? ev : worst_v;
        worst_c = ec > worst_c ? ec : worst_c;
        if (show) {
            double r = spheres[k].r, dd = sample * sqrt(3.0) / 2.0;
            double dv = ball(r + dd) - ball(r - dd), vt = ball(r);
            char name[160];
            snprintf(name, sizeof name, "%s sphere %d |V - V_true| / V_true", label, k);
            th_measure_le(name, fabs(v - vt) / vt, dv / vt);
            snprintf(name, sizeof name, "%s sphere %d |c - c_true| / h_sample", label, k);
            th_measure_le(name, bd / sample, dv * (r + dd) / v / sample);
        }
    }
    char name[160];
    snprintf(name, sizeof name, "%s: volume vs exact sum (relative)", label);
    th_measure_le(name, worst_v, 1e-12);
    snprintf(name, sizeof name, "%s: centre vs exact centroid (cells)", label);
    th_measure_le(name, worst_c, 1e-12);
}

static void run(const char *label, const char *path, const dr_vof_read_desc *rd, double threshold,
                const expect *ex, double sample, int show)
{
    dr_vof_field *f = NULL;
    dr_error err;
    if (!th_check(dr_vof_read(path, rd, &f, &err) == DR_OK, "%s: %s", label, err.message))
        return;
    dr_vof_extract_desc xd = {0};
    xd.threshold = threshold;
    xd.max_cells = MAX_CELLS;
    dr_droplet *d = NULL;
    size_t n = 0;
    dr_vof_extract_stats st;
    if (th_check(dr_vof_extract(f, &xd, &d, &n, &st, &err) == DR_OK, "%s: %s", label, err.message))
        check_droplets(label, d, n, &st, ex, sample, show);
    free(d);
    dr_vof_field_destroy(f);
}

static void sums(const tw_mesh *m, const double *alpha, const int *which, expect *ex)
{
    memset(ex, 0, sizeof(expect) * (NS + 1));
    for (int c = 0; c < m->n_cells; c++) {
        if (which[c] < 0 || alpha[c] <= 0)
            continue;
        const tw_cell *cc = &m->cells[c];
        long double v = 1;
        long double x[3];
        for (int a = 0; a < 3; a++) {
            v *= (long double)(cc->hi[a] - cc->lo[a]) * m->unit;
            x[a] = 0.5L * (cc->lo[a] + cc->hi[a]) * m->unit;
        }
        expect *e = &ex[which[c]];
        e->w += alpha[c] * v;
        for (int a = 0; a < 3; a++)
            e->wx[a] += alpha[c] * v * x[a];
        e->cells++;
    }
}

int main(void)
{
    char dir[] = "/tmp/dropref-vof-truth-XXXXXX";
    if (!mkdtemp(dir)) {
        printf("cannot create a temporary directory\n");
        return EXIT_FAILURE;
    }
    tw_mesh m;
    build_mesh(&m);
    printf("adaptive grid: %d cells (%d fine, %d coarse), %d points, %d faces (%d interior)\n",
           m.n_cells, 2 * N * 2 * N * N, m.n_cells - 2 * N * 2 * N * N, m.n_points, m.n_faces,
           m.n_internal);
    double *alpha = malloc((size_t)m.n_cells * sizeof *alpha);
    int *which = malloc((size_t)m.n_cells * sizeof *which);
    expect ex[NS + 1];
    char path[1024];
    for (int partial = 0; partial < 2; partial++) {
        for (int c = 0; c < m.n_cells; c++)
            alpha[c] = box_alpha(m.cells[c].lo, m.cells[c].hi, m.unit, partial, &which[c]);
        sums(&m, alpha, which, ex);
        /* Binary α: the sampling box is the cell (the coarse one bounds it);
         * partial α: the sub-sample box. Components hold every cell with
         * liquid (threshold below the smallest α). */
        double sample = partial ? m.unit / S : 2 * m.unit;
        double threshold = partial ? 1e-9 : 0.5;
        const char *kind = partial ? "partial" : "binary";
        for (int binary = 0; binary < 2; binary++) {
            snprintf(path, sizeof path, "%s/%s-%s", dir, kind, binary ? "bin" : "ascii");
            tw_write_foam(&m, alpha, path, "0.25", binary, -1);
            char label[64];
            snprintf(label, sizeof label, "openfoam %s %s", binary ? "binary" : "ascii", kind);
            run(label, path, NULL, threshold, ex, sample, !binary);
        }
        static const char *const modes[] = {"ascii", "base64", "raw", "zlib-raw", "zlib-base64"};
        for (int mode = 0; mode < 5; mode++) {
            snprintf(path, sizeof path, "%s/%s-%s.vtu", dir, kind, modes[mode]);
            tw_write_vtu(&m, alpha, path, mode);
            char label[64];
            snprintf(label, sizeof label, "vtu %s %s", modes[mode], kind);
            run(label, path, NULL, threshold, ex, sample, 0);
        }
    }

    /* The time directory: the latest holding the field, or --time. */
    snprintf(path, sizeof path, "%s/times", dir);
    tw_write_foam(&m, alpha, path, "0", 0, 0.0);
    tw_write_foam(&m, alpha, path, "0.5", 0, -1);
    char later[1100];
    snprintf(later, sizeof later, "%s/1e-0", path); /* time 1 without the field */
    mkdir(later, 0777);
    dr_vof_field *f = NULL;
    dr_error err;
    dr_vof_field_info info;
    if (th_check(dr_vof_read(path, NULL, &f, &err) == DR_OK, "times: %s", err.message)) {
        dr_vof_field_get_info(f, &info);
        th_check(strcmp(info.time, "0.5") == 0 && info.alpha_max > 0.9,
                 "latest time holding the field: %s, want 0.5", info.time);
        dr_vof_field_destroy(f);
    }
    dr_vof_read_desc rd = {0};
    rd.time = "0.0";
    if (th_check(dr_vof_read(path, &rd, &f, &err) == DR_OK, "--time 0.0: %s", err.message)) {
        dr_vof_field_get_info(f, &info);
        th_check(strcmp(info.time, "0") == 0 && info.alpha_max == 0.0 && info.cell_count == (size_t)m.n_cells,
                 "time 0 (uniform 0): time %s, alpha max %g", info.time, info.alpha_max);
        dr_vof_field_destroy(f);
    }
    rd.time = "1";
    th_check(dr_vof_read(path, &rd, &f, &err) != DR_OK && strstr(err.message, "no field"),
             "time 1 without the field: %s", err.message);

    /* Cell geometry: exact for boxes, also across the hanging nodes. */
    snprintf(path, sizeof path, "%s/partial-ascii", dir);
    if (th_check(dr_vof_read(path, NULL, &f, &err) == DR_OK, "%s", err.message)) {
        double worst = 0;
        for (int c = 0; c < m.n_cells; c++) {
            dr_vec3 x;
            double v;
            dr_vof_field_cell(f, (size_t)c, &x, &v, NULL, NULL);
            double want[3], wv = 1;
            for (int a = 0; a < 3; a++) {
                want[a] = 0.5 * (m.cells[c].lo[a] + m.cells[c].hi[a]) * m.unit;
                wv *= (m.cells[c].hi[a] - m.cells[c].lo[a]) * m.unit;
            }
            double e = fabs(x.x - want[0]) + fabs(x.y - want[1]) + fabs(x.z - want[2]);
            e = e / m.unit + fabs(v - wv) / wv;
            worst = e > worst ? e : worst;
        }
        th_measure_le("cell centres and volumes vs boxes (cells, relative)", worst, 1e-12);
        dr_vof_field_get_info(f, &info);
        th_check(info.face_pair_count == (size_t)m.n_internal, "interior faces %zu, want %d",
                 info.face_pair_count, m.n_internal);
        /* Paper rule: only the sphere inside one fine cell is isolated; its
         * droplet is at that cell's centre with volume α·V. */
        dr_vof_extract_desc xd = {0};
        xd.rule = DR_VOF_RULE_PAPER;
        xd.threshold = 0.05;
        dr_droplet *d = NULL;
        size_t n = 0;
        dr_vof_extract_stats st;
        if (th_check(dr_vof_extract(f, &xd, &d, &n, &st, &err) == DR_OK, "%s", err.message) &&
            th_check(n == 1, "paper rule: %zu droplets, want 1", n)) {
            const sphere *s = &spheres[3];
            double dd = m.unit / S * sqrt(3.0) / 2.0, dv = ball(s->r + dd) - ball(s->r - dd);
            th_measure_le("paper: |c - cell centre| (cells)",
                          hypot(hypot(d[0].center.x - s->c[0], d[0].center.y - s->c[1]), d[0].center.z - s->c[2]) / m.unit,
                          1e-12);
            th_measure_le("paper: |V - V_true| / V_true", fabs(ball(d[0].radius) - ball(s->r)) / ball(s->r),
                          dv / ball(s->r));
            th_check(st.paper_skipped == st.cells_above - 1, "paper: %zu skipped of %zu above",
                     st.paper_skipped, st.cells_above);
        }
        free(d);
        dr_vof_field_destroy(f);
    }

    /* A regular grid in every structured form: the same droplets. */
    int n = 2 * N;
    double h = 1.0 / n;
    size_t nc = (size_t)n * n * n;
    double *ga = malloc(nc * sizeof *ga);
    int *gw = malloc(nc * sizeof *gw);
    tw_mesh g;
    memset(&g, 0, sizeof g);
    g.L = n;
    g.unit = h;
    g.cells = malloc(nc * sizeof *g.cells);
    for (int z = 0; z < n; z++)
        for (int y = 0; y < n; y++)
            for (int x = 0; x < n; x++) {
                tw_cell c = {{x, y, z}, {x + 1, y + 1, z + 1}};
                g.cells[g.n_cells] = c;
                ga[g.n_cells] = box_alpha(c.lo, c.hi, h, 1, &gw[g.n_cells]);
                g.n_cells++;
            }
    sums(&g, ga, gw, ex);
    static const char *const smodes[] = {"ascii", "base64", "raw", "zlib-raw", "zlib-base64"};
    for (int rect = 0; rect < 2; rect++)
        for (int mode = 0; mode < 5; mode++) {
            snprintf(path, sizeof path, "%s/grid-%s.%s", dir, smodes[mode], rect ? "vtr" : "vti");
            tw_write_structured_xml(n, h, ga, path, mode, rect);
            char label[64];
            snprintf(label, sizeof label, "%s %s", rect ? "vtr" : "vti", smodes[mode]);
            run(label, path, NULL, 1e-9, ex, h / S, 0);
        }
    for (int rect = 0; rect < 2; rect++)
        for (int bin = 0; bin < 2; bin++) {
            snprintf(path, sizeof path, "%s/grid-%d-%d.vtk", dir, rect, bin);
            tw_write_legacy(n, h, ga, path, bin, rect);
            char label[64];
            snprintf(label, sizeof label, "legacy %s %s", rect ? "RECTILINEAR_GRID" : "STRUCTURED_POINTS",
                     bin ? "BINARY" : "ASCII");
            run(label, path, NULL, 1e-9, ex, h / S, bin == 0 && rect == 0);
        }
    dr_vof_grid_desc gd = {0};
    gd.nx = gd.ny = gd.nz = (size_t)n;
    gd.spacing = (dr_vec3){h, h, h};
    gd.alpha = ga;
    if (th_check(dr_vof_field_create_grid(&gd, &f, &err) == DR_OK, "%s", err.message)) {
        dr_vof_extract_desc xd = {0};
        xd.threshold = 1e-9;
        xd.max_cells = MAX_CELLS;
        dr_droplet *d = NULL;
        size_t k = 0;
        dr_vof_extract_stats st;
        if (th_check(dr_vof_extract(f, &xd, &d, &k, &st, &err) == DR_OK, "%s", err.message))
            check_droplets("array grid", d, k, &st, ex, h / S, 0);
        free(d);
        dr_vof_field_destroy(f);
    }
    free(ga);
    free(gw);
    free(g.cells);
    free(alpha);
    free(which);
    tw_mesh_free(&m);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
    return th_finish("vof_truth");
}
