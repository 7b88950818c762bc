/* test_physical_agreement.c — the model and the physical backend where they
 * must agree (docs/model.md §13 "model vs physics"): one droplet under a sky
 * (no light, no sun disc) with an absorption so strong that nothing passes
 * through it (τ = exp(−χ · chord) < 1e-300), seen by a perspective camera.
 * The physical image is then the front reflection R · env(reflect(D)) and
 * the environment around (with a second droplet, the reflection would
 * show it: physics has interreflection, the model's env(reflect(D)) does
 * not); the model with env_reflection alone (Fresnel
 * on, env_refraction off, so τ' = τ = 0 hides what lies behind) computes
 * (1 − T) · env(reflect(D)) with the same unpolarised R. Both use the same
 * sample positions, 4096 per pixel (the reflection is a rare event of the
 * physical estimator, R ≈ 2 % at normal incidence: each pixel must see
 * many for its variance estimate to hold); dropref compare's z-test (Šidák, α = 0.01) against the
 * two variance layers must pass. Then a control: with the physical image's
 * Fresnel changed (s/p at n = 2.5 against an unpolarised model — the same
 * mean for one reflection, so still a pass) and with the model's Fresnel
 * switched off (1 − T → 1: must fail), so the test can tell.
 */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_compare.h"
#include "physical_test_util.h"

static char json[4096];

static void scene_text(double n, int fresnel)
{
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"perspective\", \"position\": [0.3, 0.4, 3.2], \"look_at\": [0, 0.1, 0],"
             "  \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 100, \"width\": 32, \"height\": 24},\n"
             " \"liquid\": {\"n\": %.17g, \"absorption\": [5000, 5000, 5000]},\n"
             " \"light\": {\"direction\": [0, -1, 0], \"intensity\": [0, 0, 0]},\n"
             " \"environment\": {\"type\": \"sky\", \"zenith\": [0.2, 0.38, 0.85],"
             "  \"horizon\": [0.95, 0.82, 0.62], \"ground\": [0.12, 0.31, 0.1]},\n"
             " \"droplets\": [[0, 0.1, 0, 0.8]],\n"
             " \"effects\": {\"front_diffuse\": false, \"front_specular\": false, \"back_diffuse\": false,"
             "  \"back_specular\": false, \"light_refraction\": false, \"env_refraction\": false,"
             "  \"env_reflection\": true, \"fresnel\": %s},\n"
             " \"render\": {\"spp\": 4096, \"layers\": 4}}\n",
             n, fresnel ? "true" : "false");
}

/* Runs the z-test of physical (test) against model (reference). */
static int ztest(const dr_image *phys, const dr_image *model, const char *what,
                 int expect_pass)
{
    dr_compare_desc d = {0};
    d.test = phys;
    d.test_label = "physical";
    d.reference = model;
    d.reference_label = "model";
    d.alpha = 0.01;
    dr_compare_report *rep = NULL;
    dr_error err;
    if (dr_compare_run(&d, &rep, &err) != DR_OK) {
        printf("FAIL: compare: %s\n", err.message);
        return 0;
    }
    dr_compare_summary s;
    dr_compare_report_summary(rep, &s);
    printf("%s: z-test %zu values, %zu rejected at per-value alpha %.3g, min p %.3g (at %d,%d)\n",
           what, s.ztest_values, s.ztest_rejected, s.alpha_value, s.ztest_min_p, s.ztest_worst_x,
           s.ztest_worst_y);
    int ok = s.has_ztest && s.ztest_test_variance;
    if (expect_pass)
        th_measure_le(what, (double)s.ztest_rejected, 0);
    else
        th_check(ok && s.ztest_rejected > 0, "%s: the z-test should reject (it rejected %zu)", what,
                 s.ztest_rejected);
    dr_compare_report_destroy(rep);
    return ok;
}

int main(void)
{
    scene_text(1.33, 1);
    dr_scene *scene = pt_scene(json);
    dr_image *model = pt_render(scene, "model", NULL, 4096, 21, 2);
    dr_image *phys = pt_render(scene, "physical", NULL, 4096, 21, 2);
    th_check(ztest(phys, model, "n = 1.33: physical vs model front reflection, z rejections", 1),
             "no z-test ran (variance layers missing)");
    /* The reflection is the only droplet term on both sides. */
    th_measure_le("physical: class layers vs beauty", pt_class_sum_error(phys), 1e-6);
    const float *tr = pt_channel(phys, "transmitted.G");
    double leak = 0;
    for (int p = 0; p < 32 * 24; p++)
        leak = leak > (double)tr[p] ? leak : (double)tr[p];
    th_measure_le("physical: light through the opaque-absorbing droplets", leak, 0);
    dr_image_destroy(phys);

    dr_image *phys_sp = pt_render(scene, "physical", "polarization=sp", 4096, 22, 2);
    ztest(phys_sp, model, "n = 1.33: s/p physical vs model (one reflection: same mean), z rejections", 1);
    dr_image_destroy(phys_sp);
    dr_image_destroy(model);
    dr_scene_destroy(scene);

    /* Control: the model without Fresnel reflects everything. */
    scene_text(1.33, 0);
    dr_scene *nofresnel = pt_scene(json);
    dr_image *model_nf = pt_render(nofresnel, "model", NULL, 4096, 21, 2);
    scene_text(1.33, 1);
    dr_scene *again = pt_scene(json);
    dr_image *phys2 = pt_render(again, "physical", NULL, 4096, 21, 2);
    ztest(phys2, model_nf, "control: physical vs model without Fresnel", 0);
    dr_image_destroy(phys2);
    dr_image_destroy(model_nf);
    dr_scene_destroy(again);
    dr_scene_destroy(nofresnel);
    return th_finish("physical_agreement");
}
