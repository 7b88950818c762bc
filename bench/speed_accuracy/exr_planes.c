/* exr_planes.c — the report's one window into an EXR's pixels: writes the
 * named channels of IN.exr, as float32 planes (native byte order) one after the
 * other (row 0 at the top), to OUT.f32 and prints {"width", "height",
 * "channels"} as JSON. bench/report reads the planes with numpy; reading
 * through the library's own EXR reader keeps the script free of an EXR
 * parser of its own.
 *
 *     exr_planes IN.exr OUT.f32 A id.id
 */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_image.h"

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s IN.exr OUT.f32 CHANNEL...\n", argv[0]);
        return 2;
    }
    dr_image *img = NULL;
    dr_error err;
    dr_error_clear(&err);
    if (dr_image_read_exr(argv[1], &img, &err) != DR_OK) {
        fprintf(stderr, "exr_planes: %s\n", err.message);
        return 1;
    }
    int w = dr_image_width(img), h = dr_image_height(img);
    FILE *out = fopen(argv[2], "wb");
    if (!out) {
        fprintf(stderr, "exr_planes: cannot write %s\n", argv[2]);
        dr_image_destroy(img);
        return 1;
    }
    int ok = 1;
    for (int c = 3; c < argc && ok; c++) {
        const float *plane = dr_image_channel(img, argv[c]);
        if (!plane) {
            fprintf(stderr, "exr_planes: %s has no channel %s\n", argv[1], argv[c]);
            ok = 0;
        } else {
            ok = fwrite(plane, sizeof(float), (size_t)w * (size_t)h, out) == (size_t)w * (size_t)h;
        }
    }
    ok = fclose(out) == 0 && ok;
    dr_image_destroy(img);
    if (!ok)
        return 1;
    printf("{\"width\": %d, \"height\": %d, \"channels\": %d}\n", w, h, argc - 3);
    return 0;
}
