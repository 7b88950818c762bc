/* conformance.c — the one test body every registered backend is run
 * through (as Mitsuba's tests run one body over every variant): what any
 * backend's image, metadata and statistics must be, whatever it computes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "conformance.h"
#include "dropref/dr_render.h"

typedef struct run {
    dr_image *image;
    dr_stats *stats;
    dr_status status;
    char message[DR_ERROR_MESSAGE_SIZE];
} run;

static run render(const dr_backend_info *b, const dr_scene *scene, const char *options,
                  uint32_t spp, int threads)
{
    run r = {NULL, NULL, DR_OK, ""};
    dr_error err;
    dr_error_clear(&err);
    dr_stats_create(&r.stats, &err);
    dr_render_desc d = {0};
    d.scene = scene;
    d.backend = b->name;
    d.options = options;
    d.spp = spp;
    d.threads = (b->caps & DR_BACKEND_CAP_ROWS) ? threads : 0;
    d.stats = r.stats;
    r.status = dr_render(&d, &r.image, &err);
    snprintf(r.message, sizeof r.message, "%s", err.message);
    return r;
}

static void release(run *r)
{
    dr_image_destroy(r->image);
    dr_stats_destroy(r->stats);
    r->image = NULL;
    r->stats = NULL;
}

static size_t pixels_of(const dr_image *img)
{
    return (size_t)dr_image_width(img) * (size_t)dr_image_height(img);
}

/* The channels a backend's image must have, exactly. */
static void check_channels(const dr_backend_info *b, const dr_image *img, uint32_t spp,
                           conf_report *rep)
{
    static const char *const fixed[] = {"R", "G", "B", "A", "depth.Z", "normal.X", "normal.Y",
                                        "normal.Z", "id.id", "layers.count"};
    static const char *const rgb[3] = {"R", "G", "B"};
    size_t want = sizeof fixed / sizeof fixed[0] + 3 * b->layer_count + (spp > 1 ? 3 : 0);
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
        if (!dr_image_channel(img, fixed[i]))
            conf_violate(rep, RULE_CHANNELS, "no channel %s", fixed[i]);
    char name[96];
    for (size_t k = 0; k < b->layer_count; k++)
        for (int c = 0; c < 3; c++) {
            snprintf(name, sizeof name, "%s.%s", b->layers[k], rgb[c]);
            if (!dr_image_channel(img, name))
                conf_violate(rep, RULE_CHANNELS, "no channel %s of its layer %s", name,
                             b->layers[k]);
        }
    for (int c = 0; spp > 1 && c < 3; c++) {
        snprintf(name, sizeof name, "variance.%s", rgb[c]);
        if (!dr_image_channel(img, name))
            conf_violate(rep, RULE_VARIANCE, "spp %u: no channel %s", spp, name);
    }
    if (dr_image_channel_count(img) != want)
        conf_violate(rep, RULE_CHANNELS, "%zu channels, want %zu (its %zu layers, spp %u)",
                     dr_image_channel_count(img), want, b->layer_count, spp);
}

static void check_metadata(const dr_backend_info *b, const dr_scene *scene, const dr_image *img,
                           uint32_t spp, conf_report *rep)
{
    const dr_scene_data *s = dr_scene_get(scene);
    char spp_text[32];
    snprintf(spp_text, sizeof spp_text, "%u", spp);
    const struct {
        const char *name, *value; /* value NULL: present, any value */
    } want[] = {
        {"dropref:backend", b->name},    {"dropref:spp", spp_text},
        {"dropref:scene_hash", s->hash_hex}, {"dropref:version", NULL},
        {"dropref:seed", NULL},          {"dropref:effects", NULL},
        {"dropref:silhouette", NULL},    {"dropref:hemisphere_pole", NULL},
        {"dropref:layers", "2"},         {"dropref:entry_solve", NULL},
        {"dropref:scene", s->name},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const char *v = dr_image_attribute(img, want[i].name);
        if (!v || (want[i].value && strcmp(v, want[i].value) != 0))
            conf_violate(rep, RULE_METADATA, "attribute %s is '%s', want '%s'", want[i].name,
                         v ? v : "(none)", want[i].value ? want[i].value : "(any)");
    }
    const char *sil = dr_image_attribute(img, "dropref:silhouette");
    if (sil && strcmp(sil, "exact") != 0 && strcmp(sil, "hemisphere") != 0)
        conf_violate(rep, RULE_METADATA, "dropref:silhouette is '%s'", sil);
}

static void check_values(const dr_backend_info *b, const dr_image *img, uint32_t spp,
                         size_t droplets, conf_report *rep)
{
    size_t n = pixels_of(img);
    for (size_t c = 0; c < dr_image_channel_count(img); c++) {
        const char *name = dr_image_channel_name(img, c);
        const float *v = dr_image_channel(img, name);
        for (size_t p = 0; p < n; p++)
            if (!isfinite(v[p])) {
                conf_violate(rep, RULE_FINITE, "channel %s is %g at pixel %zu", name,
                             (double)v[p], p);
                break;
            }
    }
    static const char *const rgb[3] = {"R", "G", "B"};
    double worst = 0.0;
    for (int c = 0; c < 3; c++) {
        const float *beauty = dr_image_channel(img, rgb[c]);
        const float *layer[16] = {NULL};
        char name[96];
        for (size_t k = 0; k < b->layer_count && k < 16; k++) {
            snprintf(name, sizeof name, "%s.%s", b->layers[k], rgb[c]);
            layer[k] = dr_image_channel(img, name);
        }
        for (size_t p = 0; beauty && p < n; p++) {
            double sum = 0.0;
            for (size_t k = 0; k < b->layer_count && k < 16; k++)
                sum += layer[k] ? (double)layer[k][p] : 0.0;
            worst = fmax(worst, fabs(sum - (double)beauty[p]) / (1.0 + fabs((double)beauty[p])));
        }
    }
    /* Each layer and the beauty are floats of double means: their sum agrees
     * with the beauty to a few float roundings. */
    if (!(worst <= 1e-6 * (1.0 + (double)b->layer_count)))
        conf_violate(rep, RULE_LAYER_SUM, "the layers miss the beauty by %.3g (relative)", worst);
    const float *a = dr_image_channel(img, "A"), *id = dr_image_channel(img, "id.id");
    const float *count = dr_image_channel(img, "layers.count"), *depth = dr_image_channel(img, "depth.Z");
    const float *nx = dr_image_channel(img, "normal.X"), *ny = dr_image_channel(img, "normal.Y"),
                *nz = dr_image_channel(img, "normal.Z");
    if (!a || !id || !count || !depth || !nx || !ny || !nz)
        return;
    size_t covered = 0, bad = 0;
    for (size_t p = 0; p < n; p++) {
        int hit = id[p] >= 0.0f;
        covered += hit;
        double len = sqrt((double)nx[p] * (double)nx[p] + (double)ny[p] * (double)ny[p] +
                          (double)nz[p] * (double)nz[p]);
        int ok = a[p] >= 0.0f && a[p] <= 1.0f && id[p] == floorf(id[p]) && id[p] >= -1.0f &&
                 id[p] < (float)droplets && count[p] == floorf(count[p]) && count[p] >= 0.0f &&
                 count[p] <= 2.0f && (count[p] > 0.0f) == hit && depth[p] > 0.0f &&
                 (!hit || fabs(len - 1.0) < 1e-5);
        /* At one sample per pixel the sample is the pixel-centre ray the
         * auxiliary layers come from. */
        if (spp == 1)
            ok = ok && (a[p] == 1.0f) == hit;
        if (!ok && bad++ == 0)
            conf_violate(rep, RULE_AUX,
                         "pixel %zu: A %g, id %g, count %g, depth %g, |normal| %.6g are not "
                         "consistent",
                         p, (double)a[p], (double)id[p], (double)count[p], (double)depth[p], len);
    }
    if (covered == 0 || covered == n)
        conf_violate(rep, RULE_AUX, "%zu of %zu pixels covered: the scene shows droplets and "
                     "ground", covered, n);
}

static void check_stats(const dr_backend_info *b, const dr_image *img, const dr_stats *s,
                        uint32_t spp, conf_report *rep)
{
    const char *backend = dr_stats_text(s, "render.backend");
    if (!backend || strcmp(backend, b->name) != 0)
        conf_violate(rep, RULE_STATS, "render.backend is '%s'", backend ? backend : "(none)");
    const struct {
        const char *key;
        double want; /* NAN: present and ≥ 0 */
    } want[] = {
        {"render.spp", spp},
        {"render.width", dr_image_width(img)},
        {"render.height", dr_image_height(img)},
        {"render.image_bytes", (double)dr_image_bytes(img)},
        {"render.seconds", NAN},
        {"render.threads", NAN},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        double v;
        int have = dr_stats_number(s, want[i].key, &v);
        if (!have || (isnan(want[i].want) ? !(v >= 0.0) : v != want[i].want))
            conf_violate(rep, RULE_STATS, "%s is %g, want %g", want[i].key,
                         have ? v : (double)NAN, want[i].want);
    }
    if (!dr_stats_text(s, "render.options") || !dr_stats_text(s, "render.plan_hash"))
        conf_violate(rep, RULE_STATS, "render.options or render.plan_hash missing");
}

static int same_bits(const dr_image *x, const dr_image *y, char *first, size_t size)
{
    if (!x || !y || dr_image_channel_count(x) != dr_image_channel_count(y) ||
        pixels_of(x) != pixels_of(y))
        return snprintf(first, size, "(shape)"), 0;
    for (size_t c = 0; c < dr_image_channel_count(x); c++) {
        const char *name = dr_image_channel_name(x, c);
        const float *a = dr_image_channel(x, name), *b = dr_image_channel(y, name);
        if (!b || memcmp(a, b, pixels_of(x) * sizeof *a) != 0)
            return snprintf(first, size, "%s", name), 0;
    }
    return 1;
}

/* A value of option o outside its domain. */
static void bad_value(const dr_backend_option *o, char *out, size_t size)
{
    switch (o->type) {
    case DR_OPTION_FLAG: snprintf(out, size, "maybe"); break;
    case DR_OPTION_CHOICE: snprintf(out, size, "no_such_word"); break;
    default:
        if (o->min > -1e300)
            snprintf(out, size, "%.17g", o->min - 1.0 - fabs(o->min));
        else
            snprintf(out, size, "not_a_number");
        break;
    }
}

typedef struct bad_case {
    const char *what;
    dr_render_desc desc;
    dr_status want;
    const char *needle; /* in the message; NULL: any */
} bad_case;

static void check_bad_inputs(const dr_backend_info *b, const dr_scene *scene, conf_report *rep)
{
    static dr_tile_source tiles; /* never asked: the plan refuses it first */
    bad_case cases[8 + 16];
    size_t n = 0;
    dr_render_desc base = {0};
    base.scene = scene;
    base.backend = b->name;
    cases[n++] = (bad_case){"an unknown option", base, DR_ERR_INVALID, "no_such_key"};
    cases[n - 1].desc.options = "no_such_key=1";
    cases[n++] = (bad_case){"no scene", base, DR_ERR_INVALID, NULL};
    cases[n - 1].desc.scene = NULL;
    cases[n++] = (bad_case){"threads -1", base, DR_ERR_INVALID, "threads"};
    cases[n - 1].desc.threads = -1;
    if (!(b->caps & DR_BACKEND_CAP_ROWS)) {
        cases[n++] = (bad_case){"tiles", base, DR_ERR_UNSUPPORTED, NULL};
        cases[n - 1].desc.tiles = &tiles;
    }
    if (!(b->caps & DR_BACKEND_CAP_ENTRY_SOLVE)) {
        cases[n++] = (bad_case){"entry_iterations", base, DR_ERR_UNSUPPORTED, NULL};
        cases[n - 1].desc.entry_iterations = 3;
    }
    if (!(b->caps & (DR_BACKEND_CAP_EXACT_OUTLINE | DR_BACKEND_CAP_OUTLINE_BY_OPTION))) {
        cases[n++] = (bad_case){"an exact silhouette", base, DR_ERR_UNSUPPORTED, NULL};
        cases[n - 1].desc.silhouette = DR_RENDER_SILHOUETTE_EXACT;
    }
    if (!(b->caps & (DR_BACKEND_CAP_HEMISPHERE_OUTLINE | DR_BACKEND_CAP_OUTLINE_BY_OPTION))) {
        cases[n++] = (bad_case){"a hemisphere silhouette", base, DR_ERR_UNSUPPORTED, NULL};
        cases[n - 1].desc.silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
    }
    static char texts[16][160];
    for (size_t k = 0; k < b->option_count && k < 16; k++) {
        char value[64];
        bad_value(&b->options[k], value, sizeof value);
        snprintf(texts[k], sizeof texts[k], "%s=%s", b->options[k].key, value);
        cases[n++] = (bad_case){"an option outside its domain", base, DR_ERR_INVALID,
                                b->options[k].key};
        cases[n - 1].desc.options = texts[k];
    }
    for (size_t i = 0; i < n; i++) {
        dr_image *img = NULL;
        dr_error err;
        dr_error_clear(&err);
        dr_status st = dr_render(&cases[i].desc, &img, &err);
        if (st != cases[i].want || img || (cases[i].needle && !strstr(err.message, cases[i].needle)))
            conf_violate(rep, RULE_BAD_INPUT, "%s (%s): status %s, want %s; message '%s'",
                         cases[i].what, cases[i].desc.options ? cases[i].desc.options : "",
                         dr_status_name(st), dr_status_name(cases[i].want), err.message);
        dr_image_destroy(img);
    }
}

void conformance_run(const dr_backend_info *b, const dr_scene *scene, const char *options,
                     conf_report *rep)
{
    size_t droplets = dr_scene_get(scene)->droplet_count;
    run one = render(b, scene, options, 1, 1);
    if (one.status != DR_OK || !one.image) {
        conf_violate(rep, RULE_RENDERS, "a plain render failed: %s: %s", dr_status_name(one.status),
                     one.message);
        release(&one);
        return;
    }
    check_channels(b, one.image, 1, rep);
    check_metadata(b, scene, one.image, 1, rep);
    check_values(b, one.image, 1, droplets, rep);
    check_stats(b, one.image, one.stats, 1, rep);
    char first[96];
    /* The same bits on other threads (a CPU backend), or again. */
    run again = render(b, scene, options, 1, 3);
    if (again.status != DR_OK || !same_bits(one.image, again.image, first, sizeof first))
        conf_violate(rep, RULE_DETERMINISM, "1 and 3 threads (or a second run) differ: %s",
                     again.status == DR_OK ? first : again.message);
    release(&again);
    /* Every option spelled out, as the plan resolved them: the same bits. */
    dr_render_desc d = {0};
    d.scene = scene;
    d.backend = b->name;
    d.options = options;
    dr_render_resolved res;
    dr_error err;
    if (dr_render_desc_resolve(&d, &res, &err) != DR_OK) {
        conf_violate(rep, RULE_OPTIONS, "resolve: %s", err.message);
    } else {
        for (size_t k = 0; k < b->option_count; k++)
            if (!strstr(res.options, b->options[k].key))
                conf_violate(rep, RULE_OPTIONS, "the resolved options '%s' lack %s", res.options,
                             b->options[k].key);
        run spelled = render(b, scene, res.options, 1, 1);
        if (spelled.status != DR_OK || !same_bits(one.image, spelled.image, first, sizeof first))
            conf_violate(rep, RULE_OPTIONS, "the options '%s' spelled out give other bits: %s",
                         res.options, spelled.status == DR_OK ? first : spelled.message);
        release(&spelled);
    }
    release(&one);
    run four = render(b, scene, options, 4, 2);
    if (four.status != DR_OK) {
        conf_violate(rep, RULE_RENDERS, "spp 4: %s", four.message);
    } else {
        check_channels(b, four.image, 4, rep);
        check_metadata(b, scene, four.image, 4, rep);
        check_values(b, four.image, 4, droplets, rep);
        static const char *const v[3] = {"variance.R", "variance.G", "variance.B"};
        for (int c = 0; c < 3; c++) {
            const float *var = dr_image_channel(four.image, v[c]);
            for (size_t p = 0; var && p < pixels_of(four.image); p++)
                if (!(var[p] >= 0.0f)) {
                    conf_violate(rep, RULE_VARIANCE, "%s is %g at pixel %zu", v[c],
                                 (double)var[p], p);
                    break;
                }
        }
    }
    release(&four);
    check_bad_inputs(b, scene, rep);
}
