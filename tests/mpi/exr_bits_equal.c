/* exr_bits_equal.c — `exr_bits_equal A.exr B.exr`: exits 0 when the two
 * images are the same bit for bit: the same size, the same channels, every
 * float of every channel with the same bits (memcmp, so -0 and NaN
 * payloads count), and the same string attributes. Prints what it compared,
 * or the first difference. The MPI tests hold a render over ranks to the
 * single-process render with it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_image.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: exr_bits_equal A.exr B.exr\n");
        return 2;
    }
    dr_image *a = NULL, *b = NULL;
    dr_error err;
    if (dr_image_read_exr(argv[1], &a, &err) != DR_OK || dr_image_read_exr(argv[2], &b, &err) != DR_OK) {
        printf("DIFFER: %s\n", err.message);
        return 1;
    }
    int w = dr_image_width(a), h = dr_image_height(a);
    size_t channels = dr_image_channel_count(a);
    int bad = 0;
    if (w != dr_image_width(b) || h != dr_image_height(b) ||
        channels != dr_image_channel_count(b)) {
        printf("DIFFER: %dx%d with %zu channels against %dx%d with %zu\n", w, h, channels,
               dr_image_width(b), dr_image_height(b), dr_image_channel_count(b));
        bad = 1;
    }
    size_t pixels = (size_t)w * (size_t)h;
    for (size_t c = 0; !bad && c < channels; c++) {
        const char *name = dr_image_channel_name(a, c);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y) {
            printf("DIFFER: %s has no channel %s\n", argv[2], name);
            bad = 1;
            break;
        }
        for (size_t p = 0; p < pixels; p++)
            if (memcmp(&x[p], &y[p], sizeof x[p]) != 0) {
                printf("DIFFER: channel %s, pixel (%zu, %zu): %.9g against %.9g\n", name,
                       p % (size_t)w, p / (size_t)w, (double)x[p], (double)y[p]);
                bad = 1;
                break;
            }
    }
    size_t attrs = dr_image_attribute_count(a);
    for (size_t i = 0; !bad && i < attrs; i++) {
        const char *name = dr_image_attribute_name(a, i);
        const char *x = dr_image_attribute(a, name), *y = dr_image_attribute(b, name);
        if (x && (!y || strcmp(x, y) != 0)) {
            printf("DIFFER: attribute %s is '%s' against '%s'\n", name, x, y ? y : "(none)");
            bad = 1;
        }
    }
    if (!bad)
        printf("identical: %zu channels x %dx%d pixels, %zu attributes (%s, %s)\n", channels, w,
               h, attrs, argv[1], argv[2]);
    dr_image_destroy(a);
    dr_image_destroy(b);
    return bad;
}
