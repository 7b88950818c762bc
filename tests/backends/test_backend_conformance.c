/* test_backend_conformance.c — the conformance body (conformance.c) over
 * every backend of the registry this test is built with: the library's
 * (model, gl, physical, ...) and the test-only ones of test_registry.def
 * ("flat", written by nobody else, must conform; "broken", the negative
 * control, must be caught breaking exactly the rules it breaks). A GL
 * backend without a GL context is skipped with the reason, or fails with
 * DROPREF_REQUIRE_GL set (gl_test_util.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conformance.h"
#include "gl_test_util.h"
#include "harness.h"

/* 48×36, perspective, K = 2: droplets in front of a lit ground plane (a
 * mesh) under a sky, some pixels covered, some not. */
static const char scene_json[] =
    "{\"format\": \"dropref-scene/1\","
    " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0.6, 4], \"look_at\": [0, 0, 0],"
    "  \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.05, \"far\": 50, \"width\": 48,"
    "  \"height\": 36},"
    " \"render\": {\"spp\": 1, \"layers\": 2},"
    " \"light\": {\"direction\": [0.3, -1, -0.4], \"intensity\": [2, 2, 2]},"
    " \"liquid\": {\"n\": 1.33, \"absorption\": [0.1, 0.05, 0.02]},"
    " \"environment\": {\"type\": \"constant\", \"color\": [0.3, 0.35, 0.4]},"
    " \"objects\": [{\"type\": \"ground\", \"height\": -0.6, \"extent\": 8,"
    "  \"albedo\": [0.5, 0.45, 0.4]}],"
    " \"droplets\": [[0, 0, 0, 0.35], [0.5, 0.2, -0.6, 0.3], [-0.6, -0.1, 0.4, 0.2],"
    "  [0.05, 0.05, 0.6, 0.12]]}";

int main(void)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (!th_check(dr_scene_from_string(scene_json, "conformance.json", NULL, NULL, &scene, &err) ==
                      DR_OK,
                  "scene: %s", err.message))
        return th_finish("backend_conformance");
    gl_limits lim;
    char why[DR_ERROR_MESSAGE_SIZE + 256] = "";
    int have_gl = gtu_probe_pipeline(&lim, why, sizeof why);
    int conforming = 0, controls = 0;
    for (size_t i = 0; i < dr_backend_count(); i++) {
        const dr_backend_info *b = dr_backend_at(i);
        int control = strcmp(b->name, "broken") == 0;
        if ((b->caps & DR_BACKEND_CAP_GL) && !have_gl) {
            const char *req = getenv("DROPREF_REQUIRE_GL");
            int required = req && *req && strcmp(req, "0") != 0;
            th_check(!required, "%s: DROPREF_REQUIRE_GL is set, but: %s", b->name, why);
            printf("%s: skipped, %s\n", b->name, why);
            continue;
        }
        conf_report rep = {b->name, 0, {0}, control};
        conformance_run(b, scene, NULL, &rep);
        if (control) {
            /* It must be caught breaking what it breaks, and only that. */
            controls++;
            th_check(rep.by_rule[RULE_LAYER_SUM] > 0 && rep.by_rule[RULE_AUX] > 0,
                     "the negative control '%s' was not caught: layer sum %d, aux %d breaks",
                     b->name, rep.by_rule[RULE_LAYER_SUM], rep.by_rule[RULE_AUX]);
            int others = rep.violations - rep.by_rule[RULE_LAYER_SUM] - rep.by_rule[RULE_AUX];
            th_check(others == 0, "the negative control broke %d other rules", others);
            printf("%-10s negative control: %d breaks found (layer sum %d, aux %d), as built\n",
                   b->name, rep.violations, rep.by_rule[RULE_LAYER_SUM], rep.by_rule[RULE_AUX]);
            continue;
        }
        conforming++;
        th_check(rep.violations == 0, "%s breaks %d rules (above)", b->name, rep.violations);
        printf("%-10s %s (%zu layers, %zu options)\n", b->name,
               rep.violations ? "BREAKS THE RULES" : "conforms", b->layer_count, b->option_count);
        /* Each word of each choice option is a variant of its own (the GL
         * tessellation and impostor, the polarisation modes). */
        for (size_t k = 0; k < b->option_count; k++) {
            const dr_backend_option *o = &b->options[k];
            for (const char *w = o->type == DR_OPTION_CHOICE ? o->choices : NULL; w && *w;) {
                size_t len = strcspn(w, "|");
                char options[160];
                snprintf(options, sizeof options, "%s=%.*s", o->key, (int)len, w);
                conf_report variant = {b->name, 0, {0}, 0};
                conformance_run(b, scene, options, &variant);
                th_check(variant.violations == 0, "%s with %s breaks %d rules (above)", b->name,
                         options, variant.violations);
                printf("%-10s %-28s %s\n", b->name, options,
                       variant.violations ? "BREAKS THE RULES" : "conforms");
                conforming++;
                w += len + (w[len] == '|');
            }
        }
    }
    th_check(controls == 1, "the negative control ran %d times", controls);
    th_check(conforming >= 3, "only %d backends ran the body", conforming);
    dr_scene_destroy(scene);
    return th_finish("backend_conformance");
}
