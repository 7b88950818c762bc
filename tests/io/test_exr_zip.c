/* test_exr_zip.c — the EXR writer's ZIP chunks (src/io/exr_zip.c):
 *   1. exr_zip_predict equals the format's preprocessing written out here
 *      in two steps as the OpenEXR file layout describes it (split the
 *      bytes at even and odd offsets, then a running difference + 128), for
 *      every length 0..300 and a few large odd and even ones;
 *   2. images that compress well (zeros, a smooth ramp) and one that does
 *      not (random bits: every chunk stored as packed) come back bit-exact
 *      through dr_image_read_exr, at zip levels 1 and 9 and on 1 and 3 threads,
 *      and the files are the same bytes for any thread count. */
#include "../harness.h"
#include "dropref/dr_image.h"
#include "exr_zip.h"
#include "io_test_util.h"

#include <stdint.h>
#include <string.h>

static void reference_predict(uint8_t *out, const uint8_t *in, size_t n)
{
    uint8_t *split = malloc(n ? n : 1);
    size_t half = (n + 1) / 2;
    for (size_t i = 0; i < n; i++)
        split[i % 2 ? half + i / 2 : i / 2] = in[i];
    for (size_t k = 0; k < n; k++)
        out[k] = k == 0 ? split[0] : (uint8_t)((split[k] - split[k - 1] + 384) % 256);
    free(split);
}

static void check_one(th_rng *rng, size_t n)
{
    uint8_t *in = calloc(n + 1, 1), *a = calloc(n + 1, 1), *b = calloc(n + 1, 1);
    for (size_t i = 0; i < n; i++)
        in[i] = (uint8_t)(th_uniform(rng) * 256.0);
    exr_zip_predict(a, in, n);
    reference_predict(b, in, n);
    th_check(memcmp(a, b, n) == 0, "predictor differs at length %zu", n);
    free(in);
    free(a);
    free(b);
}

static void check_predictor(void)
{
    th_rng rng = th_rng_seeded(17);
    const size_t large[] = {123457, 123458, 640 * 16 * 31 * 4};
    for (size_t n = 0; n <= 300; n++)
        check_one(&rng, n);
    for (size_t i = 0; i < sizeof large / sizeof large[0]; i++)
        check_one(&rng, large[i]);
    printf("predictor: lengths 0..300, 123457, 123458, %d equal to the two-step reference\n",
           640 * 16 * 31 * 4);
}

static char *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    *size = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc(*size + 1);
    if (b && fread(b, 1, *size, f) != *size) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

static void roundtrip(const char *dir, const char *kind, int level)
{
    enum { W = 97, H = 61, C = 3 };
    static float data[C][W * H];
    th_rng rng = th_rng_seeded(5);
    for (int c = 0; c < C; c++)
        for (int i = 0; i < W * H; i++) {
            if (strcmp(kind, "zeros") == 0)
                data[c][i] = 0.0f;
            else if (strcmp(kind, "ramp") == 0)
                data[c][i] = (float)(i % W) * 0.01f + (float)c;
            else {
                uint32_t bits = (uint32_t)(th_uniform(&rng) * 4294967296.0);
                bits &= 0xBF7FFFFFu; /* finite: exponent never all ones */
                memcpy(&data[c][i], &bits, 4);
            }
        }
    dr_exr_channel ch[C] = {{"R", data[0]}, {"G", data[1]}, {"B", data[2]}};
    char path[2][4096];
    size_t sizes[2] = {0, 0};
    for (int t = 0; t < 2; t++) {
        char name[64];
        snprintf(name, sizeof name, "%s-%d-%d.exr", kind, level, t);
        tu_join(path[t], sizeof path[t], dir, name);
        dr_exr_desc d = {0};
        d.width = W;
        d.height = H;
        d.compression = DR_EXR_COMPRESSION_ZIP;
        d.channels = ch;
        d.channel_count = C;
        d.zip_level = level;
        d.threads = t ? 3 : 1;
        dr_error err = {0};
        th_check(dr_exr_write(path[t], &d, &err) == DR_OK, "%s write: %s", kind, err.message);
        dr_image *img = NULL;
        th_check(dr_image_read_exr(path[t], &img, &err) == DR_OK, "%s read: %s", kind, err.message);
        int same = img != NULL;
        for (int c = 0; same && c < C; c++) {
            const float *got = dr_image_channel(img, ch[c].name);
            same = got && memcmp(got, data[c], sizeof data[c]) == 0;
        }
        th_check(same, "%s (level %d, %d threads) does not read back bit-exact", kind, level,
                 d.threads);
        dr_image_destroy(img);
    }
    char *a = read_file(path[0], &sizes[0]), *b = read_file(path[1], &sizes[1]);
    th_check(a && b && sizes[0] == sizes[1] && memcmp(a, b, sizes[0]) == 0,
             "%s: the file depends on the thread count", kind);
    printf("%-6s level %d: %zu bytes for %zu of pixel data\n", kind, level, sizes[0],
           sizeof data);
    if (strcmp(kind, "random") == 0)
        th_check(sizes[0] > sizeof data, "random data cannot shrink (%zu bytes)", sizes[0]);
    else
        th_check(sizes[0] < sizeof data / 10, "%s should compress (%zu bytes)", kind, sizes[0]);
    free(a);
    free(b);
}

int main(void)
{
    check_predictor();
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "exr_zip");
    const char *kinds[] = {"zeros", "ramp", "random"};
    for (int k = 0; k < 3; k++)
        for (int level = 1; level <= 9; level += 8)
            roundtrip(dir, kinds[k], level);
    tu_remove_dir(dir);
    return th_finish("test_exr_zip");
}
