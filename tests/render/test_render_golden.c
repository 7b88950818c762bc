/* test_render_golden.c — each scene of golden/scenes against its reference
 * EXR in golden/ (regenerate with golden/regenerate after a deliberate model
 * change). Every channel must agree within |a − b| ≤ 1e-6 + 1e-5 |b|: the
 * renderer is deterministic, so a difference means the model changed (or
 * libm did). On failure the per-pixel difference of the beauty layer is
 * written next to the test as golden-diff-<scene>.exr for a person to look
 * at. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_image.h"
#include "harness.h"
#include "render_test_util.h"

static const char *const scenes[] = {"single_ortho", "layers_perspective", "splash"};

static void write_diff(const char *name, const dr_image *r, const dr_image *ref)
{
    int w = dr_image_width(r), h = dr_image_height(r);
    static const char *const ch[3] = {"R", "G", "B"};
    float *diff[3];
    dr_exr_channel channels[3];
    for (int c = 0; c < 3; c++) {
        diff[c] = malloc((size_t)w * (size_t)h * sizeof(float));
        const float *a = rt_channel(r, ch[c]), *b = dr_image_channel(ref, ch[c]);
        for (int p = 0; p < w * h; p++)
            diff[c][p] = b ? fabsf(a[p] - b[p]) : INFINITY;
        channels[c].name = ch[c];
        channels[c].data = diff[c];
    }
    char path[256];
    snprintf(path, sizeof path, "golden-diff-%s.exr", name);
    dr_exr_desc desc = {0};
    desc.width = w;
    desc.height = h;
    desc.channels = channels;
    desc.channel_count = 3;
    dr_error err;
    if (dr_exr_write(path, &desc, &err) == DR_OK)
        printf("  difference image written: %s\n", path);
    else
        printf("  could not write the difference image: %s\n", err.message);
    for (int c = 0; c < 3; c++)
        free(diff[c]);
}

static void check_scene(const char *name)
{
    char scene_path[1024], ref_path[1024];
    snprintf(scene_path, sizeof scene_path, "%s/golden/scenes/%s.json", DROPREF_SOURCE_ROOT, name);
    snprintf(ref_path, sizeof ref_path, "%s/golden/%s.exr", DROPREF_SOURCE_ROOT, name);
    dr_error err;
    dr_scene *scene;
    if (!th_check(dr_scene_load(scene_path, NULL, &scene, &err) == DR_OK, "%s", err.message))
        return;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 2;
    dr_image *r;
    if (!th_check(dr_render(&desc, &r, &err) == DR_OK, "%s", err.message)) {
        dr_scene_destroy(scene);
        return;
    }
    dr_image *ref;
    if (th_check(dr_image_read_exr(ref_path, &ref, &err) == DR_OK, "%s", err.message)) {
        int w = dr_image_width(r), h = dr_image_height(r);
        if (!th_check(dr_image_width(ref) == w && dr_image_height(ref) == h,
                      "%s: the render is %dx%d, the reference %dx%d: nothing more to compare",
                      name, w, h, dr_image_width(ref), dr_image_height(ref))) {
            dr_image_destroy(ref);
            dr_image_destroy(r);
            dr_scene_destroy(scene);
            return;
        }
        double worst = 0;
        const char *worst_channel = "";
        for (size_t c = 0; c < dr_image_channel_count(r); c++) {
            const char *cn = dr_image_channel_name(r, c);
            const float *a = rt_channel(r, cn), *b = dr_image_channel(ref, cn);
            if (!th_check(b != NULL, "%s: the reference has no channel %s", name, cn))
                continue;
            for (int p = 0; p < w * h; p++) {
                double e = fabs((double)a[p] - (double)b[p]) / (1e-6 + 1e-5 * fabs((double)b[p]));
                if (!(e <= worst)) { /* NaN counts as worst */
                    worst = isnan(e) ? (double)INFINITY : e;
                    worst_channel = cn;
                }
            }
        }
        char label[128];
        snprintf(label, sizeof label, "%s: max |diff| / (1e-6 + 1e-5|ref|) (%s)", name, worst_channel);
        if (!th_measure_le(label, worst, 1.0))
            write_diff(name, r, ref);
        th_check(dr_image_channel_count(ref) == dr_image_channel_count(r),
                 "%s: channel count differs from the reference", name);
        dr_image_destroy(ref);
    }
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

int main(void)
{
    for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++)
        check_scene(scenes[i]);
    return th_finish("render_golden");
}
