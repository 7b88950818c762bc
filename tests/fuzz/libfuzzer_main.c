/* libfuzzer_main.c — libFuzzer's entry point for every target. Beyond the
 * sanitizers' own checks it aborts (a finding) when a failure has no
 * message or does not name the input's place, or when an accepted scene
 * does not render to finite values. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_outcome out;
    fuzz_target_run(data, size, &out);
    if (out.status != DR_OK &&
        (out.err.message[0] == '\0' || !strstr(out.err.message, fuzz_target_place))) {
        fprintf(stderr, "fuzz %s: a failure (%s) without its place \"%s\": \"%s\"\n",
                fuzz_target_name, dr_status_name(out.status), fuzz_target_place,
                out.err.message);
        abort();
    }
    if (out.status == DR_OK && out.scene) {
        int rendered = 0;
        dr_error err;
        dr_error_clear(&err);
        if (!fuzz_scene_renders_finite(out.scene, &rendered, &err)) {
            fprintf(stderr, "fuzz %s: an accepted scene renders non-finite values: %s\n",
                    fuzz_target_name, err.message);
            abort();
        }
    }
    dr_scene_destroy(out.scene);
    return 0;
}
