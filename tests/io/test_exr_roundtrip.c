/* test_exr_roundtrip.c — dr_exr_write then dr_image_read_exr: float channels come
 * back bit-exact, half channels equal an independent float->half rounding
 * (round to nearest even, from the bit patterns), across odd sizes, several
 * layers, both compressions, and string/double/int attributes. */
#include "../harness.h"
#include "dropref/dr_image.h"
#include "io_test_util.h"

#include <math.h>
#include <string.h>

enum { MAX_CHANNELS = 6 };

/* Channel names deliberately unsorted: the writer must sort them. */
static const char *const channel_names[MAX_CHANNELS] = {
    "front_diffuse.R", "B", "depth.Z", "A", "id.id", "front_diffuse.G",
};

/* Values that exercise the half conversion: ties, subnormals, overflow,
 * signed zero, infinities, NaN, and plain random values. */
static float sample_value(th_rng *rng, size_t i)
{
    static const float specials[] = {
        0.0f, -0.0f, 1.0f, -2.5f, 65504.0f, 65519.99f, 65520.0f, 1e6f,
        0x1p-24f, 0x1p-25f, 0x1.8p-25f, 0x1p-26f, 0x1.002p0f /* tie, to even */,
        0x1.006p0f /* tie, to even (up) */, 0x1.ffcp-15f, 6.1e-5f, INFINITY,
        -INFINITY, NAN, 1e-30f, 3.14159265f,
    };
    size_t n = sizeof specials / sizeof specials[0];
    if (i < n)
        return specials[i];
    /* random sign, exponent over the half range and beyond, full mantissa */
    double u = th_uniform(rng);
    double e = -30.0 + 50.0 * th_uniform(rng);
    return (float)((u < 0.5 ? -1.0 : 1.0) * ldexp(1.0 + th_uniform(rng), (int)e));
}

static int same_float_or_both_nan(float a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return (double)a == b && !signbit(a) == !signbit(b);
}

static void run_case(const char *dir, int width, int height, int half,
                     dr_exr_compression compression, size_t channel_count,
                     unsigned long long seed)
{
    char path[4096], label[256];
    snprintf(label, sizeof label, "%dx%d %s %s %zu ch", width, height,
             half ? "half" : "float",
             compression == DR_EXR_COMPRESSION_NONE ? "none" : "zip",
             channel_count);
    char file[64];
    snprintf(file, sizeof file, "case_%d_%d_%d_%d.exr", width, height, half,
             (int)compression);
    tu_join(path, sizeof path, dir, file);

    size_t pixels = (size_t)width * (size_t)height;
    float *planes[MAX_CHANNELS];
    dr_exr_channel channels[MAX_CHANNELS];
    th_rng rng = th_rng_seeded(seed);
    for (size_t c = 0; c < channel_count; c++) {
        planes[c] = malloc(pixels * sizeof(float));
        for (size_t i = 0; i < pixels; i++)
            planes[c][i] = sample_value(&rng, (i * 7 + c * 3) % (pixels + 25));
        channels[c].name = channel_names[c];
        channels[c].data = planes[c];
    }
    const dr_exr_string_attr strings[] = {
        {"dropref:sceneHash", "3f2a9c"},
        {"dropref:effects", "reflection,refraction,tir"},
        {"dropref:version", "0.1.0"},
    };
    const dr_exr_double_attr doubles[] = {{"dropref:exposure", -1.25}};
    const dr_exr_int_attr ints[] = {{"dropref:spp", 4096},
                                    {"dropref:seed", -7}};
    dr_exr_desc desc = {0};
    desc.width = width;
    desc.height = height;
    desc.half = half;
    desc.compression = compression;
    desc.channels = channels;
    desc.channel_count = channel_count;
    desc.strings = strings;
    desc.string_count = 3;
    desc.doubles = doubles;
    desc.double_count = 1;
    desc.ints = ints;
    desc.int_count = 2;

    dr_error err = {0};
    dr_status s = dr_exr_write(path, &desc, &err);
    if (!th_check(s == DR_OK, "%s: write: %s", label, err.message))
        goto done;
    dr_image *img = NULL;
    s = dr_image_read_exr(path, &img, &err);
    if (!th_check(s == DR_OK, "%s: read: %s", label, err.message))
        goto done;

    th_check(dr_image_width(img) == width &&
                 dr_image_height(img) == height,
             "%s: size read back %dx%d", label, dr_image_width(img),
             dr_image_height(img));
    th_check(dr_image_channel_count(img) == channel_count,
             "%s: %zu channels read back", label,
             dr_image_channel_count(img));
    th_check(dr_image_is_half(img) == half, "%s: is_half = %d", label,
             dr_image_is_half(img));
    for (size_t i = 1; i < dr_image_channel_count(img); i++)
        th_check(strcmp(dr_image_channel_name(img, i - 1),
                        dr_image_channel_name(img, i)) < 0,
                 "%s: channels stored sorted", label);
    th_check(dr_image_channel(img, "nonexistent.X") == NULL,
             "%s: absent channel gives NULL", label);

    size_t mismatches = 0;
    for (size_t c = 0; c < channel_count; c++) {
        const float *back = dr_image_channel(img, channel_names[c]);
        if (!th_check(back != NULL, "%s: channel %s missing", label,
                      channel_names[c]))
            continue;
        for (size_t i = 0; i < pixels; i++) {
            float in = planes[c][i];
            if (half) {
                double expected = tu_half_value(tu_float_to_half(in));
                if (!same_float_or_both_nan(back[i], expected))
                    mismatches++;
                if (!same_float_or_both_nan(back[i], expected) && mismatches < 4)
                    printf("  %s %s[%zu]: in %a back %a expected %a\n", label,
                           channel_names[c], i, (double)in, (double)back[i],
                           expected);
            } else if (tu_float_bits(back[i]) != tu_float_bits(in)) {
                mismatches++;
            }
        }
    }
    char name[300];
    snprintf(name, sizeof name, "%s: values differing from reference", label);
    th_measure_le(name, (double)mismatches, 0.0);

    const char *hash = dr_image_attribute(img, "dropref:sceneHash");
    const char *effects = dr_image_attribute(img, "dropref:effects");
    double exposure = 0.0, spp = 0.0, seed_back = 0.0;
    th_check(hash && strcmp(hash, "3f2a9c") == 0, "%s: sceneHash '%s'", label,
             hash ? hash : "(null)");
    th_check(effects && strcmp(effects, "reflection,refraction,tir") == 0,
             "%s: effects '%s'", label, effects ? effects : "(null)");
    th_check(dr_image_attribute_number(img, "dropref:exposure", &exposure) &&
                 exposure == -1.25,
             "%s: exposure %g", label, exposure);
    th_check(dr_image_attribute_number(img, "dropref:spp", &spp) &&
                 spp == 4096.0,
             "%s: spp %g", label, spp);
    th_check(dr_image_attribute_number(img, "dropref:seed", &seed_back) &&
                 seed_back == -7.0,
             "%s: seed %g", label, seed_back);
    th_check(dr_image_attribute(img, "dropref:spp") == NULL,
             "%s: numeric attribute is not a string", label);
    th_check(dr_image_attribute(img, "absent") == NULL,
             "%s: absent attribute gives NULL", label);
    dr_image_destroy(img);
done:
    for (size_t c = 0; c < channel_count; c++)
        free(planes[c]);
}

/* The reference itself, on values whose halves are known by hand. */
static void check_reference(void)
{
    struct { float in; uint16_t half; } known[] = {
        {1.0f, 0x3C00}, {-2.0f, 0xC000}, {65504.0f, 0x7BFF},
        {65520.0f, 0x7C00}, {0x1p-24f, 0x0001}, {0x1p-25f, 0x0000},
        {0x1.8p-25f, 0x0001}, {0x1.002p0f, 0x3C00}, {0x1.006p0f, 0x3C02},
        {0x1.ffep-15f, 0x0400}, {0.333333343f, 0x3555}, {-0.0f, 0x8000},
    };
    size_t bad = 0;
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (tu_float_to_half(known[i].in) != known[i].half) {
            bad++;
            printf("  reference: %a -> 0x%04x, expected 0x%04x\n",
                   (double)known[i].in, tu_float_to_half(known[i].in),
                   known[i].half);
        }
    th_measure_le("reference float->half on hand-checked values: wrong",
                  (double)bad, 0.0);
}

/* Names over 31 bytes need the EXR long-name flag; 255 is the limit. */
static void check_long_names(const char *dir)
{
    char path[4096], too_long[300];
    tu_join(path, sizeof path, dir, "long_names.exr");
    float v[2] = {0.25f, -8.0f};
    const char *long_name = "back_specular_transmission_layer.R"; /* 34 */
    const char *long_attr = "dropref:a_rather_long_attribute_name";
    dr_exr_channel ch[] = {{long_name, v}};
    dr_exr_string_attr s[] = {{long_attr, "yes"}};
    dr_exr_desc d = {0};
    d.width = 2;
    d.height = 1;
    d.channels = ch;
    d.channel_count = 1;
    d.strings = s;
    d.string_count = 1;
    dr_error err = {0};
    dr_image *img = NULL;
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "long names: write: %s",
             err.message);
    if (th_check(dr_image_read_exr(path, &img, &err) == DR_OK,
                 "long names: read: %s", err.message)) {
        const float *back = dr_image_channel(img, long_name);
        const char *a = dr_image_attribute(img, long_attr);
        th_check(back && back[0] == 0.25f && back[1] == -8.0f,
                 "long channel name round trip");
        th_check(a && strcmp(a, "yes") == 0, "long attribute name round trip");
        dr_image_destroy(img);
    }
    memset(too_long, 'x', 256);
    too_long[256] = '\0';
    ch[0].name = too_long;
    th_check(dr_exr_write(path, &d, &err) == DR_ERR_INVALID &&
                 strstr(err.message, "at most 255"),
             "256-byte channel name refused: %s", err.message);
}

/* The whole file as bytes (malloc'ed), or NULL. */
static unsigned char *file_bytes(const char *path, long *size)
{
    FILE *f = fopen(path, "rb");
    unsigned char *data = NULL;
    *size = -1;
    if (f && fseek(f, 0, SEEK_END) == 0 && (*size = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (data = malloc((size_t)*size + 1)) && fread(data, 1, (size_t)*size, f) != (size_t)*size) {
        free(data);
        data = NULL;
    }
    if (f)
        fclose(f);
    return data;
}

/* Chunks are compressed on several threads and written in order: the file
 * is byte for byte the same for any thread count, and every zip level
 * decodes to the same floats. */
static void check_threads_and_levels(const char *dir)
{
    enum { W = 61, H = 83, C = MAX_CHANNELS }; /* 6 chunks of 16 lines, the last partial */
    float *planes[C];
    dr_exr_channel channels[C];
    th_rng rng = th_rng_seeded(4242);
    for (int c = 0; c < C; c++) {
        planes[c] = malloc((size_t)W * H * sizeof(float));
        for (size_t i = 0; i < (size_t)W * H; i++)
            planes[c][i] = (i / W) % 5 == 0 ? 0.0f : (float)(th_uniform(&rng) * (c + 1));
        channels[c].name = channel_names[c];
        channels[c].data = planes[c];
    }
    char path[4096], first_path[4096];
    tu_join(first_path, sizeof first_path, dir, "threads_1.exr");
    dr_error err;
    for (int comp = 0; comp <= 1; comp++) {
        long first_size = -1;
        unsigned char *first = NULL;
        static const int threads[] = {1, 2, 3, 8, 0};
        for (size_t t = 0; t < sizeof threads / sizeof threads[0]; t++) {
            dr_exr_desc d = {0};
            d.width = W;
            d.height = H;
            d.channels = channels;
            d.channel_count = C;
            d.compression = (dr_exr_compression)comp;
            d.threads = threads[t];
            char name[64];
            snprintf(name, sizeof name, "threads_%d.exr", threads[t]);
            tu_join(path, sizeof path, dir, name);
            if (!th_check(dr_exr_write(path, &d, &err) == DR_OK, "threads %d: %s", threads[t],
                          err.message))
                continue;
            long size;
            unsigned char *bytes = file_bytes(path, &size);
            if (!first) {
                first = bytes;
                first_size = size;
                continue;
            }
            th_check(bytes && size == first_size && memcmp(bytes, first, (size_t)size) == 0,
                     "%s: %d threads write other bytes than 1 (%ld vs %ld bytes)",
                     comp ? "zip" : "none", threads[t], size, first_size);
            free(bytes);
        }
        free(first);
    }
    long sizes[3];
    static const int levels[] = {1, 6, 9};
    for (int l = 0; l < 3; l++) {
        dr_exr_desc d = {0};
        d.width = W;
        d.height = H;
        d.channels = channels;
        d.channel_count = C;
        d.zip_level = levels[l];
        tu_join(path, sizeof path, dir, "level.exr");
        dr_image *img = NULL;
        if (!th_check(dr_exr_write(path, &d, &err) == DR_OK && dr_image_read_exr(path, &img, &err) == DR_OK,
                      "zip level %d: %s", levels[l], err.message))
            continue;
        free(file_bytes(path, &sizes[l]));
        long wrong = 0;
        for (int c = 0; c < C; c++) {
            const float *back = dr_image_channel(img, channel_names[c]);
            for (size_t i = 0; i < (size_t)W * H; i++)
                wrong += !back || tu_float_bits(back[i]) != tu_float_bits(planes[c][i]);
        }
        th_check(wrong == 0, "zip level %d: %ld values differ after reading back", levels[l], wrong);
        dr_image_destroy(img);
    }
    printf("zip levels 1, 6, 9: %ld, %ld, %ld bytes\n", sizes[0], sizes[1], sizes[2]);
    dr_exr_desc bad = {0};
    bad.width = W;
    bad.height = H;
    bad.channels = channels;
    bad.channel_count = C;
    bad.zip_level = 10;
    th_check(dr_exr_write(path, &bad, &err) == DR_ERR_INVALID && strstr(err.message, "zip_level"),
             "zip level 10 is refused naming the field (got: %s)", err.message);
    for (int c = 0; c < C; c++)
        free(planes[c]);
}

int main(void)
{
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "exr-roundtrip");
    check_reference();
    static const int sizes[][2] = {{1, 1}, {7, 3}, {3, 7}, {37, 19}, {16, 33}};
    unsigned long long seed = 1;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int half = 0; half <= 1; half++)
            for (int comp = 0; comp <= 1; comp++)
                run_case(dir, sizes[s][0], sizes[s][1], half,
                         (dr_exr_compression)comp,
                         s == 0 ? 1 : MAX_CHANNELS, seed++);
    check_long_names(dir);
    check_threads_and_levels(dir);
    tu_remove_dir(dir);
    return th_finish("test_exr_roundtrip");
}
