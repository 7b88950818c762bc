/* bench_gl.c — the GL path's geometries side by side: the paper's
 * tessellated cap, the ray-cast impostor and a naive instanced sphere, at
 * equal silhouette error, by pass.
 *
 * How to run (built with the project, never by `meson test`):
 *
 *     ninja -C build bench/gl/bench_gl
 *     ./build/bench/gl/bench_gl [--quick] [--max-n N] [--repeat R] [--no-accuracy]
 *
 * For N = 10^3, 10^4, 10^5, 10^6 droplets (up to --max-n, default 10^6;
 * --quick: 10^3 and 10^4) of a splash-like cloud over a ground plane at
 * 1280×720, one shaded layer (env_refraction on), Δp = 0.5, every droplet
 * goes through the same culling pass and is drawn three ways, shaded by
 * the same fragment shader:
 *
 *  - "tessellation": the method (docs/model.md §2, §3): the visible cap at
 *    the bound-keeping LOD level, outline within Δp;
 *  - "impostor": one quad per droplet bounding its projection, the
 *    fragment shader meets the ray with the sphere (§12): the outline is
 *    the sphere's, up to float rounding;
 *  - "naive sphere": every droplet as an instanced full UV sphere with as
 *    many segments around as the LOD formula asks for the largest
 *    projected droplet (within Δp for that one, smaller for the others).
 *
 * It prints one markdown table: the pixels a droplet covers (each is shaded
 * once: on a software renderer that is most of the draw), per-pass
 * milliseconds of a warm frame, the
 * best of R runs (--repeat, default 3; the three geometries take turns, so
 * a load that drifts during the run weighs on all of them), then the draw
 * and frame times as ratios (the tessellation's time over this geometry's:
 * above 1 is faster than the method). For the smallest N
 * (unless --no-accuracy) it also measures each geometry's outline against
 * the oracle (dr_render, exact silhouette, spp 1) on the same droplets
 * without the ground and with culling off: the largest distance from a
 * pixel centre covered by one image only to the exact projected outline
 * (gl_compare.h), the "equal silhouette error" the comparison rests on.
 *
 * One warm-up pass precedes each timed pass (llvmpipe compiles shaders on
 * first use); context creation, shader builds and uploads are setup, not
 * frame time. The same binary runs on a GPU machine (the GL context falls
 * back to an EGL device there); the renderer is named in the output, and
 * a software renderer (llvmpipe) is called out as such. Progress goes to
 * stderr on a terminal.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gl_options.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_scene.h"
#include "gl_compare.h"
#include "pipeline_internal.h"

static const char naive_vertex_stage[] =
    "// The naive baseline: an instanced unit sphere mesh scaled to each droplet.\n"
    "layout(location = 0) in vec4 a_sphere;\n"
    "layout(location = 1) in uint a_id;\n"
    "layout(location = 2) in vec3 a_unit;\n"
    "out vec3 pl_offset;\n"
    "flat out vec4 pl_sphere;\n"
    "flat out uint pl_id;\n"
    "void main()\n"
    "{\n"
    "    pl_offset = a_unit * a_sphere.w;\n"
    "    pl_sphere = a_sphere;\n"
    "    pl_id = a_id;\n"
    "    gl_Position = u_view_proj * vec4(a_sphere.xyz + pl_offset, 1.0);\n"
    "}\n";

typedef struct naive_mesh {
    float *unit; /* triangle list, 3 floats per vertex, CCW from outside */
    GLsizei vertices;
    GLuint vbo, vao;
    GLuint bound_droplets;
} naive_mesh;

static void sphere_point(float *out, int ring, int rings, int seg, int segments)
{
    double theta = 3.14159265358979323846 * ring / rings;
    double phi = 6.283185307179586 * seg / segments;
    out[0] = (float)(sin(theta) * cos(phi));
    out[1] = (float)cos(theta);
    out[2] = (float)(-sin(theta) * sin(phi));
}

static int naive_mesh_make(naive_mesh *m, int segments)
{
    int rings = segments / 2 > 2 ? segments / 2 : 2;
    memset(m, 0, sizeof *m);
    m->unit = malloc((size_t)rings * (size_t)segments * 6 * 3 * sizeof(float));
    if (!m->unit)
        return 0;
    float *v = m->unit;
    for (int r = 0; r < rings; r++)
        for (int s = 0; s < segments; s++) {
            float a[3], b[3], c[3], d[3];
            sphere_point(a, r, rings, s, segments);
            sphere_point(b, r + 1, rings, s, segments);
            sphere_point(c, r + 1, rings, s + 1, segments);
            sphere_point(d, r, rings, s + 1, segments);
            const float *tri[6] = {a, b, c, a, c, d};
            for (int k = 0; k < 6; k++) {
                memcpy(v, tri[k], 3 * sizeof(float));
                v += 3;
            }
        }
    m->vertices = (GLsizei)((v - m->unit) / 3);
    return 1;
}

static void naive_draw(void *user, GLuint droplets, GLsizei count)
{
    naive_mesh *m = user;
    if (!m->vao) {
        glGenVertexArrays(1, &m->vao);
        glGenBuffers(1, &m->vbo);
        glBindVertexArray(m->vao);
        glBindBuffer(GL_ARRAY_BUFFER, m->vbo);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)m->vertices * 3 * sizeof(float)), m->unit,
                     GL_STATIC_DRAW);
        glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), (const void *)0);
        glEnableVertexAttribArray(2);
    }
    glBindVertexArray(m->vao);
    if (m->bound_droplets != droplets) {
        glBindBuffer(GL_ARRAY_BUFFER, droplets);
        glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(pl_record), (const void *)0);
        glVertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(pl_record), (const void *)offsetof(pl_record, id));
        glVertexAttribDivisor(0, 1);
        glVertexAttribDivisor(1, 1);
        glEnableVertexAttribArray(0);
        glEnableVertexAttribArray(1);
        m->bound_droplets = droplets;
    }
    glDrawArraysInstanced(GL_TRIANGLES, 0, m->vertices, count);
    glBindVertexArray(0);
}

/* The GL objects of the mesh belong to one render's context: forget them
 * before the next render. */
static void naive_mesh_reset(naive_mesh *m)
{
    m->vao = m->vbo = 0;
    m->bound_droplets = 0;
}

/* The bench scene: a cloud 3 × 1.5 × 3 with the radius shrinking as N grows
 * (constant filled volume, about 2 %), some below the ground (culled);
 * ground = 0: the same droplets over the sky alone (the accuracy runs). */
static char *scene_json(size_t n, int ground)
{
    size_t cap = 1024 + n * 64;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    size_t len = (size_t)snprintf(
        s, cap,
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"perspective\", \"position\": [0, 1.2, 4.5], \"look_at\": [0, 0.5, 0],"
        "  \"up\": [0, 1, 0], \"fov_y_degrees\": 45, \"near\": 0.1, \"far\": 50, \"width\": 1280, \"height\": 720},"
        " \"liquid\": {\"n\": 1.33, \"absorption\": [0.6, 0.2, 0.08], \"diffuse\": [0.1, 0.12, 0.15],"
        "  \"roughness\": 0.25, \"specular_weight\": 0.9},"
        " \"light\": {\"direction\": [-0.3, -0.8, -0.5], \"intensity\": [2.5, 2.4, 2.2]},"
        " \"environment\": {\"type\": \"sky\", \"zenith\": [0.15, 0.3, 0.8], \"horizon\": [0.8, 0.85, 0.9],"
        "  \"ground\": [0.25, 0.22, 0.2]},"
        "%s"
        " \"render\": {\"spp\": 1, \"layers\": 1, \"lod_dp\": 0.5},"
        " \"droplets\": [",
        ground ? " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 20, \"albedo\": [0.35, 0.33, 0.3]}],"
               : "");
    double r0 = 0.6 * pow((double)n, -1.0 / 3.0) * 0.5;
    unsigned long long x = 12345;
    for (size_t i = 0; i < n; i++) {
        double u[4];
        for (int k = 0; k < 4; k++) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            u[k] = (double)(x >> 11) * 0x1.0p-53;
        }
        len += (size_t)snprintf(s + len, cap - len, "%s[%.5f,%.5f,%.5f,%.5f]", i ? "," : "", -1.5 + 3.0 * u[0],
                                -0.2 + 1.7 * u[1], -2.0 + 3.0 * u[2], r0 * (0.5 + u[3]));
    }
    snprintf(s + len, cap - len, "]}");
    return s;
}

static dr_scene *load_scene(size_t n, int ground)
{
    char *json = scene_json(n, ground);
    dr_scene *scene = NULL;
    dr_error err = {0};
    if (!json || dr_scene_from_string(json, "bench scene", NULL, NULL, &scene, &err) != DR_OK)
        fprintf(stderr, "bench_gl: %s\n", json ? err.message : "no memory for the scene");
    free(json);
    return scene;
}

/* Segments around for the naive sphere: the LOD formula's N for the
 * largest projected droplet. */
static int naive_segments(const dr_scene_data *s)
{
    int worst = 3;
    for (size_t i = 0; i < s->droplet_count; i++) {
        dr_lod lod;
        if (dr_droplet_lod(&s->camera, &s->droplets[i], s->render.lod_dp, 0, &lod, NULL) == DR_OK &&
            lod.sectors > worst)
            worst = lod.sectors;
    }
    return worst;
}

enum { TESSELLATION, IMPOSTOR, NAIVE, VARIANTS };
static const char *const variant_names[VARIANTS] = {"tessellation", "impostor", "naive sphere"};

typedef struct run {
    gl_stats st;
    dr_image *image; /* kept when asked for */
    size_t covered;          /* pixels with a droplet fragment (what is shaded) */
    int ok;
} run;

static run render(const dr_scene *scene, int variant, naive_mesh *mesh, int no_cull, int keep_image)
{
    run r;
    memset(&r, 0, sizeof r);
    char options[96];
    snprintf(options, sizeof options, "geometry=%s,no_cascade%s",
             variant == IMPOSTOR ? "impostor" : "tessellation", no_cull ? ",no_cull" : "");
    dr_render_desc d = {0};
    d.scene = scene;
    d.backend = "gl";
    d.options = options;
    d.spp = 1;
    pl_geometry_hook hook = {naive_vertex_stage, naive_draw, mesh};
    naive_mesh_reset(mesh);
    pl_render_options opt = {variant == NAIVE ? &hook : NULL, 1, NULL};
    dr_error err = {0};
    render_plan plan;
    const dr_backend_info *info = NULL;
    gl_options gl;
    if (dr_backend_find("gl", &info, &err) != DR_OK ||
        render_plan_make(&d, backend_registry_ops(info), &plan, &err) != DR_OK ||
        (gl = gl_plan_options(&plan), pl_render(&plan, &gl, &opt, &r.image, &r.st, &err)) != DR_OK) {
        fprintf(stderr, "bench_gl: %s: %s\n", variant_names[variant], err.message);
        return r;
    }
    const float *alpha = dr_image_channel(r.image, "A");
    size_t pixels = (size_t)dr_image_width(r.image) * (size_t)dr_image_height(r.image);
    for (size_t p = 0; alpha && p < pixels; p++)
        r.covered += alpha[p] > 0.0f;
    if (!keep_image) {
        dr_image_destroy(r.image);
        r.image = NULL;
    }
    r.ok = 1;
    return r;
}

static double frame_ms(const gl_stats *s)
{
    return s->opaque_ms + s->cull_ms + s->cascade_ms + s->draw_total_ms + s->readback_ms + s->composite_ms;
}

/* How far the image's droplet outline strays from the exact one: the
 * largest distance from a pixel centre covered by one image only to the
 * nearest exact outline, and how many such pixels. */
typedef struct accuracy {
    double worst_px;
    long mismatched;
    int measured;
} accuracy;

static accuracy outline_error(const dr_scene_data *s, const gc_outlines *o, const dr_image *oracle,
                              const dr_image *gl)
{
    accuracy a = {0.0, 0, 1};
    const float *ao = dr_image_channel(oracle, "A"), *ag = dr_image_channel(gl, "A");
    const float *io = dr_image_channel(oracle, "id.id"), *ig = dr_image_channel(gl, "id.id");
    int w = (int)s->camera.width, h = (int)s->camera.height;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            size_t p = (size_t)j * (size_t)w + (size_t)i;
            if (gc_covered(ao, io, p) == gc_covered(ag, ig, p))
                continue;
            a.mismatched++;
            size_t which;
            double d = gc_outline_distance(o, i + 0.5, j + 0.5, &which);
            if (d > a.worst_px)
                a.worst_px = d;
        }
    return a;
}

/* The accuracy runs at N droplets without the ground, culling off. */
static int measure_accuracy(size_t n, accuracy out[VARIANTS])
{
    dr_scene *scene = load_scene(n, 0);
    if (!scene)
        return 0;
    const dr_scene_data *s = dr_scene_get(scene);
    dr_render_desc d = {0};
    d.scene = scene;
    d.spp = 1;
    d.silhouette = DR_RENDER_SILHOUETTE_EXACT;
    dr_image *oracle = NULL;
    dr_error err = {0};
    if (dr_render(&d, &oracle, &err) != DR_OK) {
        fprintf(stderr, "bench_gl: oracle: %s\n", err.message);
        dr_scene_destroy(scene);
        return 0;
    }
    gc_outlines o = gc_outlines_make(s);
    naive_mesh mesh;
    int ok = naive_mesh_make(&mesh, naive_segments(s));
    for (int v = 0; ok && v < VARIANTS; v++) {
        run r = render(scene, v, &mesh, 1, 1);
        if (!r.ok) {
            ok = 0;
            break;
        }
        out[v] = outline_error(s, &o, oracle, r.image);
        dr_image_destroy(r.image);
    }
    free(mesh.unit);
    gc_outlines_free(&o);
    dr_image_destroy(oracle);
    dr_scene_destroy(scene);
    return ok;
}

static void progress(const char *what, size_t n, int round, int rounds)
{
    if (isatty(STDERR_FILENO))
        fprintf(stderr, "\rbench_gl: N = %zu, %-36s run %d of %d", n, what, round + 1, rounds);
}

/* Keeps the best (smallest) time of each pass over the runs. */
static void keep_best(gl_stats *best, const gl_stats *s, int first)
{
    if (first) {
        *best = *s;
        return;
    }
    double *b[] = {&best->opaque_ms, &best->cull_ms, &best->cascade_ms, &best->draw_total_ms,
                   &best->readback_ms, &best->composite_ms};
    const double *v[] = {&s->opaque_ms, &s->cull_ms, &s->cascade_ms, &s->draw_total_ms,
                         &s->readback_ms, &s->composite_ms};
    for (size_t k = 0; k < sizeof b / sizeof b[0]; k++)
        if (*v[k] < *b[k])
            *b[k] = *v[k];
}

static int usage(void)
{
    fprintf(stderr, "usage: bench_gl [--quick] [--max-n N] [--repeat R] [--no-accuracy]\n"
                    "  --quick        N = 10^3 and 10^4 only, 2 runs each\n"
                    "  --max-n N      the largest N (default 10^6; powers of ten from 10^3)\n"
                    "  --repeat R     runs per geometry and N, the best kept (default 3)\n"
                    "  --no-accuracy  skip the outline measurement against the oracle\n");
    return 2;
}

int main(int argc, char **argv)
{
    size_t max_n = 1000000;
    int accuracy_on = 1, rounds = 3, rounds_given = 0, quick = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--max-n") == 0 && i + 1 < argc) {
            char *end = NULL;
            unsigned long long v = strtoull(argv[++i], &end, 10);
            if (!end || *end || v < 1000)
                return usage();
            max_n = (size_t)v;
        } else if (strcmp(argv[i], "--quick") == 0) {
            max_n = 10000;
            quick = 1;
        } else if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
            char *end = NULL;
            long v = strtol(argv[++i], &end, 10);
            if (!end || *end || v < 1 || v > 100)
                return usage();
            rounds = (int)v;
            rounds_given = 1;
        } else if (strcmp(argv[i], "--no-accuracy") == 0) {
            accuracy_on = 0;
        } else {
            return usage();
        }
    }
    if (quick && !rounds_given)
        rounds = 2;
    accuracy acc[VARIANTS];
    memset(acc, 0, sizeof acc);
    if (accuracy_on) {
        progress("outline accuracy against the oracle", 1000, 0, 1);
        if (!measure_accuracy(1000, acc))
            return 1;
    }
    int header = 0;
    for (size_t n = 1000; n <= max_n; n *= 10) {
        progress("loading the scene", n, 0, 1);
        dr_scene *scene = load_scene(n, 1);
        if (!scene)
            return 1;
        naive_mesh mesh;
        int segments = naive_segments(dr_scene_get(scene));
        if (!naive_mesh_make(&mesh, segments)) {
            fprintf(stderr, "bench_gl: no memory for the sphere mesh\n");
            return 1;
        }
        run runs[VARIANTS];
        for (int round = 0; round < rounds; round++)
            for (int v = 0; v < VARIANTS; v++) {
                progress(variant_names[v], n, round, rounds);
                run r = render(scene, v, &mesh, 0, 0);
                if (!r.ok)
                    return 1;
                if (round == 0)
                    runs[v] = r;
                keep_best(&runs[v].st, &r.st, round == 0);
            }
        if (isatty(STDERR_FILENO))
            fprintf(stderr, "\r%70s\r", "");
        if (!header) {
            const gl_stats *t = &runs[TESSELLATION].st;
            int software = strstr(t->renderer, "llvmpipe") || strstr(t->renderer, "softpipe");
            printf("GL: %s, %s%s\n", t->renderer, t->version,
                   software ? " — a software renderer: no GPU was available to this run" : "");
            printf("1280x720, 1 layer, Δp 0.5, culling on, ms of a warm frame (best of %d runs); ratios = "
                   "tessellation's time / this geometry's\n",
                   rounds);
            if (accuracy_on)
                printf("outline error: N = 1000 without the ground, culling off, against the oracle's exact "
                       "outline (max px from it over the pixels covered by one image only)\n");
            printf("\n| N | geometry | kept | per droplet | covered px | cull | draw | frame | draw ratio | "
                   "frame ratio | outline error |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
            header = 1;
        }
        for (int v = 0; v < VARIANTS; v++) {
            const gl_stats *s = &runs[v].st;
            char detail[64], err_text[64] = "";
            if (v == NAIVE)
                snprintf(detail, sizeof detail, "UV %d×%d (%d tri)", segments, segments / 2,
                         (int)mesh.vertices / 3);
            else if (v == IMPOSTOR)
                snprintf(detail, sizeof detail, "1 quad (2 tri)");
            else
                snprintf(detail, sizeof detail, "level %d..%d (%d..%d tri)", s->level_min, s->level_max,
                         2 * s->level_min * s->level_min, 2 * s->level_max * s->level_max);
            if (accuracy_on && n == 1000)
                snprintf(err_text, sizeof err_text, "%.3f px (%ld px differ)", acc[v].worst_px, acc[v].mismatched);
            const gl_stats *t = &runs[TESSELLATION].st;
            printf("| %zu | %s | %zu | %s | %zu | %.1f | %.1f | %.1f | %.2f | %.2f | %s |\n", n, variant_names[v],
                   s->kept_after_cull, detail, runs[v].covered, s->cull_ms, s->draw_total_ms, frame_ms(s),
                   t->draw_total_ms / s->draw_total_ms, frame_ms(t) / frame_ms(s), err_text);
        }
        fflush(stdout);
        free(mesh.unit);
        dr_scene_destroy(scene);
    }
    return 0;
}
