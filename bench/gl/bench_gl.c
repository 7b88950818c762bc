/* bench_gl.c — frame time of the GL path by pass, against a naive baseline.
 *
 * How to run (built with the project, never by `meson test`):
 *
 *     ninja -C build bench/gl/bench_gl
 *     ./build/bench/gl/bench_gl [--max-n N] [--million]
 *
 * For N = 10^3, 10^4, 10^5 (up to --max-n, default 10^5; --million adds
 * 10^6 — slow on llvmpipe) droplets of a splash-like cloud over a ground
 * plane at 1280×720, one shaded layer (env_refraction on), Δp = 0.5, it
 * renders three ways and prints a markdown table of per-pass milliseconds:
 *
 *  - "tess + cull": the method (culling pass, tessellated hemispheres);
 *  - "tess": the same without the culling pass;
 *  - "naive": every droplet as an instanced full UV sphere, no LOD, no
 *    culling, with as many segments around as the LOD formula asks for the
 *    largest projected droplet (the same silhouette error for that droplet,
 *    smaller for the others), shaded by the same fragment shader.
 *
 * One warm-up pass precedes each timed pass (llvmpipe compiles shaders on
 * first use). Context creation, shader builds and uploads are reported as
 * setup, not frame time. The same binary runs on a GPU machine (the GL
 * context falls back to an EGL device there).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_gl.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_scene.h"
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

static char *scene_json(size_t n)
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
        " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 20, \"albedo\": [0.35, 0.33, 0.3]}],"
        " \"render\": {\"spp\": 1, \"layers\": 1, \"lod_dp\": 0.5},"
        " \"droplets\": [");
    /* A cloud 3 × 1.5 × 3 with the radius shrinking as N grows (constant
     * filled volume, about 2%), some below the ground (culled). */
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

typedef struct run {
    dr_gl_stats st;
    int ok;
} run;

static run render(const dr_scene *scene, int no_cull, const pl_geometry_hook *hook)
{
    run r;
    memset(&r, 0, sizeof r);
    dr_gl_options gl = {0};
    gl.no_cull = no_cull;
    gl.no_cascade = 1;
    gl.stats = &r.st;
    dr_render_desc d = {0};
    d.scene = scene;
    d.backend = DR_BACKEND_GL;
    d.spp = 1;
    d.gl = &gl;
    pl_render_options opt = {hook, 1};
    dr_error err = {0};
    dr_render_result *res = NULL;
    render_plan plan;
    if (render_plan_make(&d, &plan, &err) != DR_OK ||
        pl_render(&plan, &gl, &opt, &res, &err) != DR_OK) {
        fprintf(stderr, "bench_gl: %s\n", err.message);
        return r;
    }
    dr_render_result_destroy(res);
    r.ok = 1;
    return r;
}

static double frame_ms(const dr_gl_stats *s)
{
    return s->opaque_ms + s->cull_ms + s->cascade_ms + s->draw_total_ms + s->readback_ms + s->composite_ms;
}

int main(int argc, char **argv)
{
    size_t max_n = 100000;
    int million = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--max-n") == 0 && i + 1 < argc)
            max_n = (size_t)strtoull(argv[++i], NULL, 10);
        else if (strcmp(argv[i], "--million") == 0)
            million = 1;
        else {
            fprintf(stderr, "usage: bench_gl [--max-n N] [--million]\n");
            return 2;
        }
    }
    if (million && max_n < 1000000)
        max_n = 1000000;
    int header = 0;
    for (size_t n = 1000; n <= max_n; n *= 10) {
        char *json = scene_json(n);
        dr_scene *scene = NULL;
        dr_error err = {0};
        if (!json || dr_scene_from_string(json, "bench scene", NULL, NULL, &scene, &err) != DR_OK) {
            fprintf(stderr, "bench_gl: %s\n", json ? err.message : "no memory");
            free(json);
            return 1;
        }
        free(json);
        naive_mesh mesh;
        int segments = naive_segments(dr_scene_get(scene));
        if (!naive_mesh_make(&mesh, segments)) {
            fprintf(stderr, "bench_gl: no memory for the sphere mesh\n");
            return 1;
        }
        pl_geometry_hook hook = {naive_vertex_stage, naive_draw, &mesh};
        run tc = render(scene, 0, NULL);
        run t = render(scene, 1, NULL);
        run nv = render(scene, 1, &hook);
        if (!tc.ok || !t.ok || !nv.ok)
            return 1;
        if (!header) {
            printf("GL: %s, %s; 1280x720, 1 layer, Δp 0.5, ms per frame (warm)\n\n", tc.st.renderer,
                   tc.st.version);
            printf("| N | variant | kept | levels | opaque | cull | draw | readback | composite | frame | "
                   "naive / this |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
            header = 1;
        }
        const run *all[3] = {&tc, &t, &nv};
        const char *names[3] = {"tess + cull", "tess", "naive"};
        for (int k = 0; k < 3; k++) {
            const dr_gl_stats *s = &all[k]->st;
            char levels[64];
            if (k == 2)
                snprintf(levels, sizeof levels, "UV %d×%d (%d tri)", segments, segments / 2,
                         (int)mesh.vertices / 3);
            else
                snprintf(levels, sizeof levels, "%d..%d", s->level_min, s->level_max);
            printf("| %zu | %s | %zu | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f |\n", n, names[k],
                   k == 0 ? s->kept_after_cull : n, levels, s->opaque_ms, s->cull_ms, s->draw_total_ms,
                   s->readback_ms, s->composite_ms, frame_ms(s), frame_ms(&nv.st) / frame_ms(s));
        }
        fflush(stdout);
        free(mesh.unit);
        dr_scene_destroy(scene);
    }
    return 0;
}
