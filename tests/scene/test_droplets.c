/* test_droplets.c — droplet sources: the splash generator's determinism and
 * counter-based independence, its physics against closed-form ballistics
 * and its distributions against their definitions; 10^6 droplets under the
 * default limits and a clear refusal above a limit; CSV and float32 files
 * read back value for value. */
#include "dropref/dr_scene.h"
#include "harness.h"
#include "scene_test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const double PI = 3.14159265358979323846;

#define SCENE_HEAD                                                                              \
    "{\"format\": \"dropref-scene/1\","                                                         \
    " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"  \
    "  \"fov_y_degrees\": 40, \"width\": 64, \"height\": 48},"                                   \
    " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]}," \
    " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"                         \
    " \"droplets\": "

static dr_status load_droplets(const char *base_dir, const char *droplets_json,
                               const dr_scene_load_desc *desc, dr_scene **sc, dr_error *err)
{
    size_t n = strlen(SCENE_HEAD) + strlen(droplets_json) + 2;
    char *text = malloc(n);
    snprintf(text, n, "%s%s}", SCENE_HEAD, droplets_json);
    dr_status s = dr_scene_from_string(text, "droplet-test", base_dir, desc, sc, err);
    free(text);
    return s;
}

static dr_scene *splash(unsigned long long seed, size_t count, const char *extra)
{
    char json[1024];
    snprintf(json, sizeof json,
             "{\"generator\": \"splash\", \"seed\": %llu, \"count\": %zu,"
             " \"source\": [0, 0.03, 0.1], \"source_extent\": [0.07, 0.01, 0.03],"
             " \"direction\": [0, 0.55, 1], \"spread_degrees\": 28, \"speed\": 3.2,"
             " \"radius\": {\"median\": 0.001, \"sigma\": 0.5, \"min\": 1e-6, \"max\": 1},"
             " \"time_min\": 0.02, \"time_max\": 0.3%s}",
             seed, count, extra ? extra : "");
    dr_scene *sc = NULL;
    dr_error err;
    if (load_droplets(".", json, NULL, &sc, &err) != DR_OK) {
        th_check(0, "splash rejected: %s", err.message);
        return NULL;
    }
    return sc;
}

static void check_determinism(void)
{
    dr_scene *a = splash(7, 20000, NULL), *b = splash(7, 20000, NULL), *c = splash(8, 20000, NULL);
    dr_scene *prefix = splash(7, 1000, NULL);
    if (!a || !b || !c || !prefix)
        return;
    const dr_scene_data *da = dr_scene_get(a), *db = dr_scene_get(b), *dc = dr_scene_get(c),
                        *dp = dr_scene_get(prefix);
    size_t bytes = da->droplet_count * sizeof(dr_droplet);
    th_check(memcmp(da->droplets, db->droplets, bytes) == 0, "same seed gave different droplets");
    th_check(da->hash == db->hash, "same seed gave different hashes");
    size_t same = 0;
    for (size_t i = 0; i < da->droplet_count; i++)
        same += memcmp(&da->droplets[i], &dc->droplets[i], sizeof(dr_droplet)) == 0;
    th_measure_le("seed 7 vs 8: droplets that coincide", (double)same, 0);
    th_check(da->hash != dc->hash, "different seeds gave the same hash");
    /* Counter-based: droplet i does not depend on how many are made. */
    th_check(memcmp(dp->droplets, da->droplets, 1000 * sizeof(dr_droplet)) == 0,
             "the first 1000 droplets change with count");
    dr_scene_destroy(a);
    dr_scene_destroy(b);
    dr_scene_destroy(c);
    dr_scene_destroy(prefix);
}

static void check_ballistics(void)
{
    /* No spread, no jitter, a point source, one time, sigma 0: every droplet
     * is at source + v d t + g t^2 / 2 with radius = median. */
    const double t = 0.2, v = 2.5, g[3] = {0.5, -9.81, 0.25};
    const double d[3] = {0.6, 0.8, 0.0}, src[3] = {1, 2, 3};
    char json[1024];
    snprintf(json, sizeof json,
             "{\"generator\": \"splash\", \"seed\": 3, \"count\": 100, \"source\": [1, 2, 3],"
             " \"direction\": [3, 4, 0], \"spread_degrees\": 1e-9, \"speed\": %.17g,"
             " \"speed_jitter\": 0, \"radius\": {\"median\": 0.002, \"sigma\": 0},"
             " \"time_min\": %.17g, \"time_max\": %.17g, \"gravity\": [0.5, -9.81, 0.25]}",
             v, t, t);
    dr_scene *sc = NULL;
    dr_error err;
    if (!th_check(load_droplets(".", json, NULL, &sc, &err) == DR_OK, "%s", err.message))
        return;
    const dr_scene_data *data = dr_scene_get(sc);
    double worst = 0, worst_r = 0;
    for (size_t i = 0; i < data->droplet_count; i++) {
        const dr_droplet *p = &data->droplets[i];
        const double want[3] = {src[0] + v * d[0] * t + 0.5 * g[0] * t * t,
                                src[1] + v * d[1] * t + 0.5 * g[1] * t * t,
                                src[2] + v * d[2] * t + 0.5 * g[2] * t * t};
        worst = fmax(worst, fmax(fabs(p->center.x - want[0]),
                                 fmax(fabs(p->center.y - want[1]), fabs(p->center.z - want[2]))));
        worst_r = fmax(worst_r, fabs(p->radius - 0.002));
    }
    th_measure_le("ballistic position vs closed form", worst, 1e-12);
    th_measure_le("radius with sigma 0 vs median", worst_r, 1e-18);
    dr_scene_destroy(sc);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void check_distributions(void)
{
    /* Zero gravity and a point source: (p - source) / |p - source| is the
     * throw direction. */
    const size_t n = 100000;
    const double spread = 28.0 * PI / 180.0;
    char json[1024];
    snprintf(json, sizeof json,
             "{\"generator\": \"splash\", \"seed\": 11, \"count\": %zu, \"source\": [0, 0, 0],"
             " \"direction\": [0, 0.55, 1], \"spread_degrees\": 28, \"speed\": 3,"
             " \"radius\": {\"median\": 0.001, \"sigma\": 0.5, \"min\": 1e-6, \"max\": 1},"
             " \"time_min\": 0.1, \"time_max\": 0.3, \"gravity\": [0, 0, 0]}",
             n);
    dr_scene *sc = NULL;
    dr_error err;
    if (!th_check(load_droplets(".", json, NULL, &sc, &err) == DR_OK, "%s", err.message))
        return;
    const dr_scene_data *data = dr_scene_get(sc);
    const double dl = sqrt(0.55 * 0.55 + 1.0);
    const double mean_dir[3] = {0, 0.55 / dl, 1 / dl};
    double *log_r = malloc(n * sizeof *log_r);
    double worst_angle = 0, sum = 0, sum2 = 0;
    size_t inner = 0;
    for (size_t i = 0; i < n; i++) {
        const dr_droplet *p = &data->droplets[i];
        double len = sqrt(p->center.x * p->center.x + p->center.y * p->center.y +
                          p->center.z * p->center.z);
        double c = (p->center.x * mean_dir[0] + p->center.y * mean_dir[1] +
                    p->center.z * mean_dir[2]) / len;
        double angle = acos(fmin(1.0, c));
        worst_angle = fmax(worst_angle, angle);
        inner += angle <= spread / 2;
        log_r[i] = log(p->radius);
        sum += log_r[i];
        sum2 += log_r[i] * log_r[i];
    }
    /* Uniform on the cap: P(angle <= s/2) = (1 - cos(s/2)) / (1 - cos s). */
    double want_inner = (1 - cos(spread / 2)) / (1 - cos(spread));
    double got_inner = (double)inner / (double)n;
    th_measure_le("largest angle from the throw direction - spread (rad)", worst_angle - spread, 1e-9);
    th_measure_le("|P(angle <= spread/2) - cap-area ratio|", fabs(got_inner - want_inner), 0.006);
    qsort(log_r, n, sizeof *log_r, cmp_double);
    double median = exp(log_r[n / 2]);
    double mean = sum / (double)n, sd = sqrt(sum2 / (double)n - mean * mean);
    th_measure_le("|median radius / 0.001 - 1|", fabs(median / 0.001 - 1), 0.01);
    th_measure_le("|sd(log r) - 0.5|", fabs(sd - 0.5), 0.01);
    free(log_r);
    dr_scene_destroy(sc);

    /* Clamp and floor: radii within [min, max], every sphere above the floor. */
    dr_scene *f = splash(5, 50000, ", \"floor\": 0.0");
    dr_scene *k = splash(5, 50000, NULL);
    if (f && k) {
        const dr_scene_data *df = dr_scene_get(f);
        double lowest = INFINITY;
        for (size_t i = 0; i < df->droplet_count; i++)
            lowest = fmin(lowest, df->droplets[i].center.y - df->droplets[i].radius);
        size_t below = 0;
        const dr_scene_data *dk = dr_scene_get(k);
        for (size_t i = 0; i < dk->droplet_count; i++)
            below += dk->droplets[i].center.y - dk->droplets[i].radius < 0;
        printf("without a floor %zu of %zu droplets dip below y = 0\n", below, dk->droplet_count);
        th_measure_le("with floor 0: -(lowest sphere bottom)", -lowest, 0);
        th_check(below > 0, "the floor case tests nothing: no droplet goes below 0 anyway");
    }
    dr_scene_destroy(f);
    dr_scene_destroy(k);
    char clamp_json[1024];
    snprintf(clamp_json, sizeof clamp_json,
             "{\"generator\": \"splash\", \"seed\": 2, \"count\": 20000, \"source\": [0, 0, 0],"
             " \"direction\": [0, 1, 0], \"speed\": 1, \"time_max\": 0.1,"
             " \"radius\": {\"median\": 0.001, \"sigma\": 1, \"min\": 0.0005, \"max\": 0.002}}");
    dr_scene *c2 = NULL;
    if (th_check(load_droplets(".", clamp_json, NULL, &c2, &err) == DR_OK, "%s", err.message)) {
        const dr_scene_data *dc = dr_scene_get(c2);
        double lo = INFINITY, hi = 0;
        for (size_t i = 0; i < dc->droplet_count; i++) {
            lo = fmin(lo, dc->droplets[i].radius);
            hi = fmax(hi, dc->droplets[i].radius);
        }
        th_check(lo == 0.0005 && hi == 0.002, "radii not clamped to [min, max]: [%g, %g]", lo, hi);
    }
    dr_scene_destroy(c2);
}

static void check_limits(void)
{
    clock_t t0 = clock();
    dr_scene *big = splash(1, 1000000, NULL);
    double seconds = (double)(clock() - t0) / CLOCKS_PER_SEC;
    if (big) {
        th_check(dr_scene_get(big)->droplet_count == 1000000, "10^6 splash: wrong count");
        printf("10^6 splash droplets generated and hashed in %.3f s (CPU)\n", seconds);
    }
    dr_scene_destroy(big);

    const char *json = "{\"generator\": \"splash\", \"count\": 1000000, \"source\": [0, 0, 0],"
                       " \"direction\": [0, 1, 0], \"speed\": 1, \"time_max\": 0.1,"
                       " \"radius\": {\"median\": 0.001}}";
    dr_scene_load_desc small_memory = {.max_memory_bytes = 16000000};
    dr_scene *sc = NULL;
    dr_error err;
    dr_status s = load_droplets(".", json, &small_memory, &sc, &err);
    printf("16 MB limit: %s\n", err.message);
    th_check(s == DR_ERR_NOMEM && sc == NULL &&
                 strstr(err.message, "$.droplets.count: 1000000 droplets need 32000000 bytes") &&
                 strstr(err.message, "max_memory_bytes"),
             "memory limit not enforced: %s", err.message);
    dr_scene_load_desc few = {.max_droplets = 999999};
    s = load_droplets(".", json, &few, &sc, &err);
    printf("max_droplets 999999: %s\n", err.message);
    th_check(s == DR_ERR_NOMEM && sc == NULL && strstr(err.message, "exceed the limit of 999999"),
             "droplet limit not enforced: %s", err.message);
    /* A count far beyond memory is refused before any allocation is tried. */
    const char *huge = "{\"generator\": \"splash\", \"count\": 4000000000000000000,"
                       " \"source\": [0, 0, 0], \"direction\": [0, 1, 0], \"speed\": 1,"
                       " \"time_max\": 0.1, \"radius\": {\"median\": 0.001}}";
    s = load_droplets(".", huge, NULL, &sc, &err);
    th_check(s == DR_ERR_NOMEM && sc == NULL, "4e18 droplets not refused: %s", err.message);
}

static void check_files(void)
{
    tu_dir dir;
    if (!th_check(tu_dir_create(&dir), "cannot create a temporary directory"))
        return;
    tu_write_text(&dir, "drops.csv",
                  "x,y,z,r\r\n1.5, -2.25 ,3e-3,0.001\r\n\r\n  -7,0,8.125,  2\n0x1p-3,1,2,3\n");
    /* Values exact in float32: 0.5, -1.25, 1024, 0.0625 and 3, 4, -5, 1. */
    const float vals[8] = {0.5f, -1.25f, 1024.0f, 0.0625f, 3.0f, 4.0f, -5.0f, 1.0f};
    unsigned char bin[32];
    for (int i = 0; i < 8; i++) {
        uint32_t u;
        memcpy(&u, &vals[i], 4);
        for (int b = 0; b < 4; b++)
            bin[4 * i + b] = (unsigned char)(u >> (8 * b));
    }
    tu_write_file(&dir, "drops.f32", bin, sizeof bin);
    dr_scene *sc = NULL;
    dr_error err;
    if (th_check(load_droplets(dir.path, "{\"file\": \"drops.csv\"}", NULL, &sc, &err) == DR_OK,
                 "csv: %s", err.message)) {
        const dr_scene_data *d = dr_scene_get(sc);
        th_check(d->droplet_count == 3 && d->droplets[0].center.x == 1.5 &&
                     d->droplets[0].center.y == -2.25 && d->droplets[0].center.z == 3e-3 &&
                     d->droplets[0].radius == 0.001 && d->droplets[1].center.x == -7 &&
                     d->droplets[1].center.z == 8.125 && d->droplets[1].radius == 2 &&
                     d->droplets[2].center.x == 0.125,
                 "csv values differ (count %zu)", d->droplet_count);
    }
    dr_scene_destroy(sc);
    if (th_check(load_droplets(dir.path, "{\"file\": \"drops.f32\", \"format\": \"f32\"}", NULL,
                               &sc, &err) == DR_OK,
                 "f32: %s", err.message)) {
        const dr_scene_data *d = dr_scene_get(sc);
        th_check(d->droplet_count == 2 && d->droplets[0].center.x == 0.5 &&
                     d->droplets[0].center.y == -1.25 && d->droplets[0].center.z == 1024 &&
                     d->droplets[0].radius == 0.0625 && d->droplets[1].center.x == 3 &&
                     d->droplets[1].center.y == 4 && d->droplets[1].center.z == -5 &&
                     d->droplets[1].radius == 1,
                 "f32 values differ");
    }
    dr_scene_destroy(sc);
    tu_dir_remove(&dir);
}

int main(void)
{
    check_determinism();
    check_ballistics();
    check_distributions();
    check_limits();
    check_files();
    return th_finish("scene_droplets");
}
