/* test_render_effects.c — the effect switches (each removes exactly its
 * term), beauty = the sum of the term layers, the same bits for 1 and 2
 * threads and for two runs, and a 10^5-droplet smoke test. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "render_test_util.h"

static const char *const terms[] = {"front_diffuse", "front_specular", "back_diffuse",
                                    "back_specular", "env_reflection", "env_refraction",
                                    "background"};
enum { TERMS = 7 };

/* A few droplets (two overlapping, one over the ground) under a sky. */
static void make_scene(char *out, size_t size, const char *effects, int spp)
{
    snprintf(out, size,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0.6, 4], \"look_at\": [0, 0.3, 0],"
             "  \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 50, \"width\": 48, \"height\": 32},\n"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.2, 0.1, 0.05], \"diffuse\": [0.2, 0.3, 0.4],"
             "  \"roughness\": 0.25, \"specular_weight\": 0.8},\n"
             " \"light\": {\"direction\": [-0.3, -0.5, 0.8], \"intensity\": [3, 3, 3]},\n"
             " \"environment\": {\"type\": \"sky\", \"zenith\": [0.2, 0.4, 0.9], \"horizon\": [0.8, 0.85, 0.9],"
             "  \"ground\": [0.3, 0.25, 0.2]},\n"
             " \"objects\": [{\"type\": \"ground\", \"height\": 0, \"extent\": 20, \"albedo\": [0.5, 0.5, 0.5]}],\n"
             " \"droplets\": [[0, 0.4, 0, 0.35], [0.25, 0.5, 0.3, 0.2], [-0.6, 0.1, 0.2, 0.15],"
             "  [0.7, 0.2, -0.5, 0.3]],\n"
             " \"effects\": %s,\n"
             " \"render\": {\"spp\": %d, \"layers\": 4, \"seed\": 7}}\n",
             effects, spp);
}

static size_t pixels(const dr_image *r)
{
    return (size_t)dr_image_width(r) * (size_t)dr_image_height(r);
}

/* Largest |a − b| over a term's three channels. */
static double term_diff(const dr_image *a, const dr_image *b, const char *term)
{
    double worst = 0;
    static const char *const ch[3] = {"R", "G", "B"};
    char name[64];
    for (int c = 0; c < 3; c++) {
        snprintf(name, sizeof name, "%s.%s", term, ch[c]);
        const float *x = rt_channel(a, name), *y = rt_channel(b, name);
        for (size_t p = 0; p < pixels(a); p++)
            worst = fmax(worst, fabs((double)x[p] - (double)y[p]));
    }
    return worst;
}

static double term_max(const dr_image *a, const char *term)
{
    double worst = 0;
    static const char *const ch[3] = {"R", "G", "B"};
    char name[64];
    for (int c = 0; c < 3; c++) {
        snprintf(name, sizeof name, "%s.%s", term, ch[c]);
        const float *x = rt_channel(a, name);
        for (size_t p = 0; p < pixels(a); p++)
            worst = fmax(worst, fabs((double)x[p]));
    }
    return worst;
}

static void test_switches(void)
{
    static char json[4096];
    make_scene(json, sizeof json, "{}", 1);
    dr_image *all = rt_render(json, 2, DR_RENDER_SILHOUETTE_SCENE);
    for (int t = 0; t < TERMS - 1; t++)
        th_check(term_max(all, terms[t]) > 1e-4, "term %s is zero with every effect on", terms[t]);
    /* Each term effect off: its layer is zero, the others are unchanged. The
     * background changes with env_refraction (its pass-through, §9). */
    for (int t = 0; t < TERMS - 1; t++) {
        char effects[128];
        snprintf(effects, sizeof effects, "{\"%s\": false}", terms[t]);
        make_scene(json, sizeof json, effects, 1);
        dr_image *off = rt_render(json, 2, DR_RENDER_SILHOUETTE_SCENE);
        char label[128];
        snprintf(label, sizeof label, "%s off: its layer, max |value|", terms[t]);
        th_measure_le(label, term_max(off, terms[t]), 0.0);
        double others = 0;
        for (int u = 0; u < TERMS; u++) {
            if (u == t)
                continue;
            int behind = strcmp(terms[t], "env_refraction") == 0;
            if (behind && strcmp(terms[u], "background") == 0)
                continue;
            /* With env_refraction off, deeper layers show through (§9): the
             * first layer's terms keep, the sum gains the layers behind. */
            if (behind)
                continue;
            others = fmax(others, term_diff(all, off, terms[u]));
        }
        snprintf(label, sizeof label, "%s off: the other layers, max change", terms[t]);
        th_measure_le(label, others, 0.0);
        if (strcmp(terms[t], "env_refraction") == 0)
            th_check(term_max(off, "background") > 1e-4,
                     "env_refraction off: the background must show through droplets");
        dr_image_destroy(off);
    }
    /* The weighting effects change their terms and leave the others. */
    static const struct {
        const char *effect;
        const char *untouched[4];
    } weights[] = {
        {"light_refraction", {"env_reflection", "env_refraction", "background", NULL}},
        {"absorption", {"env_reflection", NULL, NULL, NULL}},
        {"fresnel", {NULL}},
    };
    for (size_t w = 0; w < sizeof weights / sizeof weights[0]; w++) {
        char effects[128];
        snprintf(effects, sizeof effects, "{\"%s\": false}", weights[w].effect);
        make_scene(json, sizeof json, effects, 1);
        dr_image *off = rt_render(json, 2, DR_RENDER_SILHOUETTE_SCENE);
        double changed = 0;
        for (int u = 0; u < TERMS; u++)
            changed = fmax(changed, term_diff(all, off, terms[u]));
        th_check(changed > 1e-5, "%s off changes nothing", weights[w].effect);
        for (int k = 0; weights[w].untouched[k]; k++) {
            char label[128];
            snprintf(label, sizeof label, "%s off: %s unchanged", weights[w].effect,
                     weights[w].untouched[k]);
            th_measure_le(label, term_diff(all, off, weights[w].untouched[k]), 0.0);
        }
        dr_image_destroy(off);
    }
    /* beauty = Σ term layers (§9), up to the float rounding of each layer. */
    double worst = 0;
    static const char *const ch[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; c++) {
        const float *beauty = rt_channel(all, ch[c]);
        for (size_t p = 0; p < pixels(all); p++) {
            double sum = 0;
            char name[64];
            for (int t = 0; t < TERMS; t++) {
                snprintf(name, sizeof name, "%s.%s", terms[t], ch[c]);
                sum += (double)rt_channel(all, name)[p];
            }
            worst = fmax(worst, fabs(sum - (double)beauty[p]) / fmax(1e-3, fabs((double)beauty[p])));
        }
    }
    th_measure_le("beauty vs sum of term layers, max rel difference", worst, 1e-6);
    dr_image_destroy(all);
}

static void test_determinism(void)
{
    static char json[4096];
    make_scene(json, sizeof json, "{\"env_refraction\": false}", 6);
    dr_image *one = rt_render(json, 1, DR_RENDER_SILHOUETTE_SCENE);
    dr_image *two = rt_render(json, 2, DR_RENDER_SILHOUETTE_SCENE);
    dr_image *again = rt_render(json, 2, DR_RENDER_SILHOUETTE_SCENE);
    /* The small BVH (four droplets per Embree primitive) changes no pixel. */
    dr_scene *scene = NULL;
    dr_error err;
    dr_image *small = NULL;
    if (dr_scene_from_string(json, "test-scene", NULL, NULL, &scene, &err) == DR_OK) {
        dr_render_desc desc = {0};
        desc.scene = scene;
        desc.threads = 2;
        desc.tracer_memory = DR_TRACER_MEMORY_SMALL;
        if (dr_render(&desc, &small, &err) != DR_OK)
            small = NULL;
    }
    th_check(small != NULL, "the small-BVH render failed: %s", err.message);
    size_t differ_threads = 0, differ_runs = 0, differ_memory = 0;
    size_t n = dr_image_channel_count(one);
    th_check(n == dr_image_channel_count(two), "channel counts differ");
    for (size_t c = 0; c < n; c++) {
        const char *name = dr_image_channel_name(one, c);
        const float *a = rt_channel(one, name), *b = rt_channel(two, name), *d = rt_channel(again, name);
        differ_threads += memcmp(a, b, pixels(one) * sizeof *a) != 0;
        differ_runs += memcmp(b, d, pixels(one) * sizeof *a) != 0;
        if (small)
            differ_memory += memcmp(b, rt_channel(small, name), pixels(one) * sizeof *a) != 0;
    }
    printf("determinism: %zu channels; differing 1 vs 2 threads: %zu, run vs run: %zu, fast vs "
           "small BVH: %zu\n",
           n, differ_threads, differ_runs, differ_memory);
    th_check(differ_threads == 0 && differ_runs == 0 && differ_memory == 0,
             "images are not bitwise identical");
    dr_image_destroy(small);
    dr_scene_destroy(scene);
    dr_image_destroy(one);
    dr_image_destroy(two);
    dr_image_destroy(again);
}

/* The paper's fixed Newton count for the entry solve (desc.entry_iterations
 * K): the refracted-light terms move toward the exact solve's as K grows,
 * the environment terms do not move at all, and K outside 0..64 is
 * refused. */
static void test_entry_iterations(void)
{
    char json[4096];
    make_scene(json, sizeof json, "{}", 1);
    dr_scene *scene = NULL;
    dr_error err;
    if (!th_check(dr_scene_from_string(json, "entry-scene", NULL, NULL, &scene, &err) == DR_OK,
                  "%s", err.message))
        return;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 2;
    dr_image *exact = NULL;
    if (!th_check(dr_render(&desc, &exact, &err) == DR_OK, "%s", err.message))
        return;
    static const int ks[] = {1, 2, 4, 8, 32};
    double previous = INFINITY, scale = term_max(exact, "front_specular") + term_max(exact, "front_diffuse");
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        desc.entry_iterations = ks[i];
        dr_image *k = NULL;
        if (!th_check(dr_render(&desc, &k, &err) == DR_OK, "K = %d: %s", ks[i], err.message))
            continue;
        double e = 0.0;
        for (int t = 0; t < 4; t++)
            e = fmax(e, term_diff(k, exact, terms[t]));
        printf("entry solve with %2d Newton steps: max |term - exact| = %.3g (terms up to %.3g)\n",
               ks[i], e, scale);
        th_check(term_diff(k, exact, "env_reflection") == 0.0 &&
                     term_diff(k, exact, "env_refraction") == 0.0,
                 "K = %d moves a term without refracted light", ks[i]);
        th_check(e <= previous * 1.0000001 + 1e-12, "K = %d: error %.3g grew from %.3g", ks[i], e,
                 previous);
        previous = e;
        if (ks[i] == 1)
            th_check(e > 1e-3 * scale, "one Newton step is indistinguishable from exact (%.3g)", e);
        dr_image_destroy(k);
    }
    th_measure_le("entry solve, 32 Newton steps: max |term - exact| / max term", previous / scale,
                  1e-6);
    desc.entry_iterations = 65;
    dr_image *bad = NULL;
    th_check(dr_render(&desc, &bad, &err) == DR_ERR_INVALID && strstr(err.message, "entry_iterations"),
             "entry_iterations 65 is refused naming the field (%s)", err.message);
    dr_image_destroy(exact);
    dr_scene_destroy(scene);
}

static void test_smoke_1e5(void)
{
    dr_scene_demo_desc demo = {0};
    demo.width = 64;
    demo.height = 36;
    demo.droplet_count = 100000;
    dr_scene *scene;
    dr_error err;
    if (!th_check(dr_scene_demo(&demo, &scene, &err) == DR_OK, "demo: %s", err.message))
        return;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.spp = 1;
    dr_stats *stats = NULL;
    if (!th_check(dr_stats_create(&stats, &err) == DR_OK, "%s", err.message))
        return;
    desc.stats = stats;
    dr_image *r;
    if (th_check(dr_render(&desc, &r, &err) == DR_OK, "render: %s", err.message)) {
        size_t bad = 0, covered = 0;
        for (size_t c = 0; c < dr_image_channel_count(r); c++) {
            const float *x = rt_channel(r, dr_image_channel_name(r, c));
            for (size_t p = 0; p < pixels(r); p++)
                bad += !isfinite(x[p]);
        }
        const float *a = rt_channel(r, "A");
        for (size_t p = 0; p < pixels(r); p++)
            covered += a[p] > 0;
        double droplets = dr_stats_number_or(stats, "render.droplets", -1);
        printf("smoke: %.0f droplets, %zu covered pixels of %zu, %zu non-finite values\n",
               droplets, covered, pixels(r), bad);
        th_check(droplets == 100000 && bad == 0 && covered > 20,
                 "smoke test: droplets %.0f, non-finite %zu, covered %zu", droplets, bad, covered);
        dr_image_destroy(r);
    }
    dr_stats_destroy(stats);
    dr_scene_destroy(scene);
}

int main(void)
{
    test_switches();
    test_determinism();
    test_entry_iterations();
    test_smoke_1e5();
    return th_finish("render_effects");
}
