/* test_gl_pipeline.c — the GL path's bookkeeping, against references
 * computed here:
 *   - peeling stops at the first peel that draws nothing: one droplet with
 *     K = 8 draws at most 2 peels (cascade on and off), three droplets in a
 *     row at most 4, and the image equals the K = 1 (resp. oracle count)
 *     image;
 *   - an image larger than the implementation's texture size is refused
 *     with a message naming the scene, the size and the limit;
 *   - at spp > 1, beauty = Σ term layers (background included) per pixel, up
 *     to the float rounding of the stored channels;
 *   - `dropref render --backend gl --silhouette exact` is a usage error.
 * argv[1] = the dropref executable. GL is probed once at the start
 * (gl_test_util.h); without a GL 4 context for the pipeline the command-line
 * checks (no GL needed) still run and the GL parts are skipped (exit 77
 * when nothing failed); a render that fails after the probe fails the
 * test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "gl_options.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "gl_test_util.h"
#include "gl_render_util.h"
#include "harness.h"

static const char *const terms[] = {"front_diffuse", "front_specular", "back_diffuse", "back_specular",
                                    "env_reflection", "env_refraction", "background"};
enum { TERMS = 7 };

static char *scene_json(const char *droplets, int layers, int env_refraction, int width, int height,
                        int spp)
{
    static const char fmt[] =
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"perspective\", \"position\": [0.3, 0.2, 4], \"look_at\": [0, 0, 0],"
        "  \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 40,"
        "  \"width\": %d, \"height\": %d},"
        " \"liquid\": {\"n\": 1.33, \"absorption\": [0.9, 0.35, 0.1], \"diffuse\": [0.05, 0.07, 0.09],"
        "  \"roughness\": 0.3, \"specular_weight\": 1.0},"
        " \"light\": {\"direction\": [0.4, -0.6, -0.7], \"intensity\": [3, 3, 3]},"
        " \"environment\": {\"type\": \"sky\", \"zenith\": [0.15, 0.3, 0.8], \"horizon\": [0.8, 0.85, 0.9],"
        "  \"ground\": [0.25, 0.22, 0.2]},"
        " \"effects\": {\"env_refraction\": %s},"
        " \"droplets\": %s, \"render\": {\"layers\": %d, \"spp\": %d, \"lod_dp\": 0.5}}";
    size_t n = sizeof fmt + strlen(droplets) + 64;
    char *s = malloc(n);
    snprintf(s, n, fmt, width, height, env_refraction ? "true" : "false", droplets, layers, spp);
    return s;
}

static dr_scene *load(const char *json)
{
    dr_scene *scene = NULL;
    dr_error err = {0};
    if (!th_check(dr_scene_from_string(json, "pipeline test", NULL, NULL, &scene, &err) == DR_OK,
                  "scene: %s", err.message))
        return NULL;
    return scene;
}

static dr_image *render_geometry(const dr_scene *scene, gl_geometry geometry, int no_cascade,
                                         uint32_t spp, gl_stats *st)
{
    dr_render_desc d = {0};
    char options[128];
    d.options = gru_options(options, sizeof options, geometry, 0, no_cascade, 0);
    d.scene = scene;
    d.spp = spp;
    dr_image *r = NULL;
    dr_error err = {0};
    dr_status status = gru_render(&d, st, NULL, &r, &err);
    if (!th_check(status == DR_OK, "gru_render (GL, %s, %s, spp %u): %s: %s",
                  dr_scene_get(scene)->name, gl_geometry_name(geometry), (unsigned)spp,
                  dr_status_name(status), err.message))
        return NULL;
    return r;
}

static dr_image *render_gl(const dr_scene *scene, int no_cascade, uint32_t spp, gl_stats *st)
{
    return render_geometry(scene, GL_GEOMETRY_SCENE, no_cascade, spp, st);
}

/* Channels of a and b whose bits differ somewhere (every channel, in a's
 * order; the names must agree too). */
static int differing_channels(const dr_image *a, const dr_image *b, const char *label)
{
    int differ = 0;
    size_t n = (size_t)dr_image_width(a) * (size_t)dr_image_height(a);
    if (!th_check(dr_image_channel_count(a) == dr_image_channel_count(b),
                  "%s: %zu vs %zu channels", label, dr_image_channel_count(a),
                  dr_image_channel_count(b)))
        return 1 << 20;
    for (size_t c = 0; c < dr_image_channel_count(a); c++) {
        const char *name = dr_image_channel_name(a, c);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y || memcmp(x, y, n * sizeof *x) != 0) {
            if (differ++ < 4)
                printf("  %s: channel %s differs\n", label, name);
        }
    }
    return differ;
}

static double max_abs_diff(const dr_image *a, const dr_image *b, const char *channel)
{
    const float *x = dr_image_channel(a, channel), *y = dr_image_channel(b, channel);
    if (!th_check(x && y, "channel %s missing", channel))
        return INFINITY;
    size_t n = (size_t)dr_image_width(a) * (size_t)dr_image_height(a);
    double m = 0.0;
    for (size_t p = 0; p < n; p++) {
        double d = fabs((double)x[p] - (double)y[p]);
        if (!(d <= m))
            m = d;
    }
    return m;
}

static float channel_max(const dr_image *r, const char *channel)
{
    const float *x = dr_image_channel(r, channel);
    size_t n = (size_t)dr_image_width(r) * (size_t)dr_image_height(r);
    float m = 0.0f;
    for (size_t p = 0; x && p < n; p++)
        if (x[p] > m)
            m = x[p];
    return m;
}

/* K = 8 over `droplets`: the peels drawn stay ≤ limit, the image equals the
 * one rendered with K = reference_layers (which holds every layer there is). */
static void check_early_stop(const char *label, const char *droplets, int env_refraction,
                             int reference_layers, int peel_limit, float want_count)
{
    char *json8 = scene_json(droplets, 8, env_refraction, 40, 32, 1);
    char *jsonk = scene_json(droplets, reference_layers, env_refraction, 40, 32, 1);
    dr_scene *s8 = load(json8), *sk = load(jsonk);
    free(json8);
    free(jsonk);
    for (int no_cascade = 0; s8 && sk && no_cascade <= 1; no_cascade++) {
        gl_stats st8, stk;
        dr_image *r8 = render_gl(s8, no_cascade, 1, &st8), *rk = render_gl(sk, no_cascade, 1, &stk);
        if (r8 && rk) {
            char name[200];
            printf("%s, cascade %s: K = 8 drew %d peels (%d shaded), K = %d drew %d; per layer kept",
                   label, no_cascade ? "off" : "on", st8.layers, st8.shaded_layers, reference_layers,
                   stk.layers);
            for (int k = 0; k < st8.layers; k++)
                printf(" %zu", st8.kept_after_cascade[k]);
            printf("\n");
            snprintf(name, sizeof name, "%s, cascade %s: peels drawn with K = 8", label,
                     no_cascade ? "off" : "on");
            th_measure_le(name, st8.layers, peel_limit);
            float count = channel_max(r8, "layers.count");
            th_check(count == want_count, "%s: layers.count max %g, want %g", label, (double)count,
                     (double)want_count);
            static const char *const channels[] = {"R", "G", "B", "A", "depth.Z", "id.id", "layers.count"};
            for (size_t c = 0; c < sizeof channels / sizeof channels[0]; c++) {
                snprintf(name, sizeof name, "%s, cascade %s: %s, K = 8 vs K = %d, max |diff|", label,
                         no_cascade ? "off" : "on", channels[c], reference_layers);
                th_measure_le(name, max_abs_diff(r8, rk, channels[c]), 0.0);
            }
        }
        dr_image_destroy(r8);
        dr_image_destroy(rk);
    }
    dr_scene_destroy(s8);
    dr_scene_destroy(sk);
}

/* The impostor with one droplet: K = 8 equals K = 1 bit for bit in every
 * channel (the second peel finds nothing behind the sphere's one front
 * fragment per pixel: peeling compares the depth the fragment shader
 * writes with itself), cascade on and off, env_refraction on and off. */
static void check_impostor_peeling(void)
{
    for (int env_refraction = 0; env_refraction <= 1; env_refraction++) {
        char *json8 = scene_json("[[0.1, -0.05, 0, 0.6]]", 8, env_refraction, 40, 32, 1);
        char *json1 = scene_json("[[0.1, -0.05, 0, 0.6]]", 1, env_refraction, 40, 32, 1);
        dr_scene *s8 = load(json8), *s1 = load(json1);
        free(json8);
        free(json1);
        for (int no_cascade = 0; s8 && s1 && no_cascade <= 1; no_cascade++) {
            gl_stats st8, st1;
            dr_image *r8 = render_geometry(s8, GL_GEOMETRY_IMPOSTOR, no_cascade, 1, &st8);
            dr_image *r1 = render_geometry(s1, GL_GEOMETRY_IMPOSTOR, no_cascade, 1, &st1);
            if (r8 && r1) {
                char label[160];
                snprintf(label, sizeof label, "impostor, one droplet, env_refraction %s, cascade %s",
                         env_refraction ? "on" : "off", no_cascade ? "off" : "on");
                printf("%s: K = 8 drew %d peels, K = 1 drew %d; geometry %s\n", label, st8.layers, st1.layers,
                       gl_geometry_name(st8.geometry));
                th_check(st8.geometry == GL_GEOMETRY_IMPOSTOR, "%s: the stats say %s", label,
                         gl_geometry_name(st8.geometry));
                char name[220];
                snprintf(name, sizeof name, "%s: peels drawn with K = 8", label);
                th_measure_le(name, st8.layers, 2);
                snprintf(name, sizeof name, "%s: channels differing in any bit, K = 8 vs K = 1", label);
                th_measure_le(name, differing_channels(r8, r1, label), 0);
            }
            dr_image_destroy(r8);
            dr_image_destroy(r1);
        }
        dr_scene_destroy(s8);
        dr_scene_destroy(s1);
    }
}

static void check_size_limit(GLint max_texture_size)
{
    if (max_texture_size >= 65536) {
        printf("GL_MAX_TEXTURE_SIZE %d: a scene cannot exceed it (width ≤ 65536); not checked\n",
               (int)max_texture_size);
        return;
    }
    int width = max_texture_size + 1;
    char *json = scene_json("[[0, 0, 0, 0.5]]", 1, 1, width, 1, 1);
    dr_scene *scene = load(json);
    free(json);
    if (!scene)
        return;
    dr_render_desc d = {0};
    d.backend = "gl";
    d.scene = scene;
    dr_image *r = NULL;
    dr_error err = {0};
    dr_status st = dr_render(&d, &r, &err);
    printf("a %dx1 image: status %d, \"%s\"\n", width, (int)st, err.message);
    th_check(st == DR_ERR_UNSUPPORTED, "a %dx1 image: status %d, want DR_ERR_UNSUPPORTED", width, (int)st);
    char size[64], limit[32];
    snprintf(size, sizeof size, "%dx1", width);
    snprintf(limit, sizeof limit, "%d", (int)max_texture_size);
    th_check(strstr(err.message, "pipeline test") && strstr(err.message, size) && strstr(err.message, limit),
             "the message '%s' does not name the scene, the size %s and the limit %s", err.message, size, limit);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

/* beauty = Σ term layers (the background layer is one of them), per pixel,
 * relative to Σ |term|: each stored channel is rounded to float once. */
static void check_term_sum(void)
{
    char *json = scene_json("[[0, 0, 0, 0.7], [0.35, 0.2, -0.9, 0.7], [-0.3, -0.15, 0.6, 0.4]]", 3, 0, 40,
                            32, 64);
    dr_scene *scene = load(json);
    free(json);
    gl_stats st;
    dr_image *r = scene ? render_gl(scene, 0, 64, &st) : NULL;
    if (r) {
        const float *beauty[3], *term[TERMS][3];
        static const char *const rgb[] = {"R", "G", "B"};
        int ok = 1;
        for (int c = 0; c < 3; c++) {
            ok &= (beauty[c] = dr_image_channel(r, rgb[c])) != NULL;
            for (int t = 0; t < TERMS; t++) {
                char name[64];
                snprintf(name, sizeof name, "%s.%s", terms[t], rgb[c]);
                ok &= (term[t][c] = dr_image_channel(r, name)) != NULL;
            }
        }
        if (th_check(ok, "spp 64: a beauty or term channel is missing")) {
            size_t n = (size_t)dr_image_width(r) * (size_t)dr_image_height(r);
            double worst = 0.0;
            for (size_t p = 0; p < n; p++)
                for (int c = 0; c < 3; c++) {
                    double sum = 0.0, mag = 0.0;
                    for (int t = 0; t < TERMS; t++) {
                        sum += (double)term[t][c][p];
                        mag += fabs((double)term[t][c][p]);
                    }
                    double rel = mag > 0.0 ? fabs((double)beauty[c][p] - sum) / mag : 0.0;
                    if (!(rel <= worst))
                        worst = rel;
                }
            printf("spp 64, %u passes: max |beauty − Σ terms| / Σ |terms| = %.3e\n", st.passes, worst);
            /* 8 float roundings (7 terms, beauty) of at most 2^-24 each. */
            th_measure_le("spp 64: |beauty − Σ term layers| / Σ |terms|", worst, 8.0 * 0x1p-24);
        }
    }
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

static int run_cli(const char *dropref, const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' render %s >/dev/null 2>gl_pipeline_stderr.txt", dropref, args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        printf("usage: test_gl_pipeline DROPREF\n");
        return EXIT_FAILURE;
    }
    gl_limits limits;
    char no_gl[1280];
    int have_gl = gtu_probe_pipeline(&limits, no_gl, sizeof no_gl);
    /* No GL needed: the command line is refused before any rendering. */
    int code = run_cli(argv[1], "--demo --width 8 --height 8 --droplets 1 -o gl_pipeline.exr --backend gl "
                                "--silhouette exact");
    th_check(code == 2, "render --backend gl --silhouette exact: exit %d, want 2 (usage)", code);
    code = run_cli(argv[1], "--demo --width 8 --height 8 --droplets 1 -o gl_pipeline.exr --backend gl "
                            "--threads 2");
    th_check(code == 2, "render --backend gl --threads 2: exit %d, want 2 (usage)", code);
    code = run_cli(argv[1], "--demo --width 8 --height 8 --droplets 1 -o gl_pipeline.exr --geometry impostor");
    th_check(code == 2, "render --geometry impostor with the model backend: exit %d, want 2 (usage)", code);
    code = run_cli(argv[1], "--demo --width 8 --height 8 --droplets 1 -o gl_pipeline.exr --backend gl "
                            "--geometry spheres");
    th_check(code == 2, "render --backend gl --geometry spheres: exit %d, want 2 (usage)", code);
    remove("gl_pipeline_stderr.txt");

    if (!have_gl) {
        if (th_failures)
            return th_finish("test_gl_pipeline");
        gtu_no_gl("the GL parts of test_gl_pipeline", "the GL pipeline cannot run", no_gl);
    }
    GLint max_texture_size = limits.max_texture_size;

    check_early_stop("one droplet, env_refraction off", "[[0, 0, 0, 0.6]]", 0, 1, 2, 1.0f);
    check_early_stop("one droplet, env_refraction on", "[[0, 0, 0, 0.6]]", 1, 1, 2, 1.0f);
    check_early_stop("three droplets in a row, env_refraction off",
                     "[[0, 0, 0, 0.5], [0.05, 0.0, -1.2, 0.7], [0.1, 0.0, -2.6, 0.9]]", 0, 3, 4, 3.0f);
    check_impostor_peeling();
    /* The impostor draws the exact outline: --silhouette exact is accepted. */
    code = run_cli(argv[1], "--demo --width 16 --height 12 --droplets 20 -o gl_pipeline.exr --backend gl "
                            "--geometry impostor --silhouette exact --spp 1");
    th_check(code == 0, "render --backend gl --geometry impostor --silhouette exact: exit %d, want 0", code);
    remove("gl_pipeline.exr");
    remove("gl_pipeline_stderr.txt");
    check_size_limit(max_texture_size);
    check_term_sum();
    return th_finish("test_gl_pipeline");
}
