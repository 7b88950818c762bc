/* external_program.c — a program outside the source tree, built against an
 * installed dropref with `pkg-config --cflags --libs dropref` only
 * (tests/install/test_install.sh): it uses the optics and renders a tiny
 * scene, and checks what it gets against closed forms. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <dropref/dr_optics.h>
#include <dropref/dr_render.h>
#include <dropref/dr_scene.h>

static int failures;

static void check(int ok, const char *what, double got, double want)
{
    printf("%-44s got %.17g, want %.17g %s\n", what, got, want, ok ? "ok" : "FAIL");
    failures += !ok;
}

int main(void)
{
    /* Normal incidence on n = 1.5: R = ((n − 1)/(n + 1))² = 0.04. */
    dr_fresnel f = dr_fresnel_unpolarized(1.5, 1.0, DR_FROM_OUTSIDE);
    check(fabs(f.r - 0.04) <= 1e-15, "Fresnel R at normal incidence, n = 1.5", f.r, 0.04);
    check(fabs(f.t - 0.96) <= 1e-15, "Fresnel T at normal incidence, n = 1.5", f.t, 0.96);

    /* One droplet in the middle of an 8×6 orthographic image over a
     * constant environment: the corner sees the environment exactly. */
    static const char scene_json[] =
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
        "  \"up\": [0, 1, 0], \"ortho_height\": 2, \"near\": 0.1, \"far\": 10, \"width\": 8,"
        "  \"height\": 6},"
        " \"liquid\": {\"n\": 1.33},"
        " \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
        " \"environment\": {\"type\": \"constant\", \"color\": [0.25, 0.5, 0.75]},"
        " \"droplets\": [[0, 0, 0, 0.5]],"
        " \"render\": {\"spp\": 1}}";
    dr_error err;
    dr_scene *scene = NULL;
    if (dr_scene_from_string(scene_json, "external scene", NULL, NULL, &scene, &err) != DR_OK) {
        printf("FAIL: the scene: %s\n", err.message);
        return EXIT_FAILURE;
    }
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 1;
    dr_image *r = NULL;
    if (dr_render(&desc, &r, &err) != DR_OK) {
        printf("FAIL: the render: %s\n", err.message);
        dr_scene_destroy(scene);
        return EXIT_FAILURE;
    }
    int w = dr_image_width(r), h = dr_image_height(r);
    check(w == 8 && h == 6, "image width", w, 8);
    const float *red = dr_image_channel(r, "R"), *alpha = dr_image_channel(r, "A");
    check(red && red[0] == 0.25f, "corner R (the environment)", red ? red[0] : -1.0, 0.25);
    size_t centre = (size_t)(h / 2) * (size_t)w + (size_t)(w / 2);
    check(alpha && alpha[centre] == 1.0f, "centre A (the droplet)", alpha ? alpha[centre] : -1.0,
          1.0);
    check(alpha && alpha[0] == 0.0f, "corner A", alpha ? alpha[0] : -1.0, 0.0);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
    printf("external program: %d failed\n", failures);
    return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
