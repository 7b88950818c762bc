/* fuzz_suite.c — a validation suite file, read by the library's suite
 * reader (dr_suite_load, src/validate/), which `dropref validate` calls
 * before anything renders. An accepted suite has every accessor of every
 * case walked (the limits included), so what the reader built is read
 * back whole; its cases are not run: their scenes are the scene loader's
 * targets, and rendering them belongs to the suite tests. The status and
 * message are dr_suite_load's. */
#include "fuzz_common.h"

#include <string.h>

#include "dropref/dr_suite.h"

const char fuzz_target_name[] = "suite";
const char fuzz_target_place[] = "suite.json";

/* Reads every field of every case; returns 0 when one is missing where the
 * reader promised it. */
static int walk(const dr_suite *suite)
{
    size_t cases = dr_suite_case_count(suite);
    size_t bytes = 0;
    for (size_t i = 0; i < cases; i++) {
        const char *text[4] = {dr_suite_case_name(suite, i), dr_suite_case_scene(suite, i),
                               dr_suite_case_test_backend(suite, i),
                               dr_suite_case_reference_backend(suite, i)};
        for (int k = 0; k < 4; k++) {
            if (!text[k])
                return 0;
            bytes += strlen(text[k]);
        }
        size_t count = 0;
        double fail_abs = 0.0;
        const dr_limit *limits = dr_suite_case_limits(suite, i, &count, &fail_abs);
        if (count && !limits)
            return 0;
        for (size_t k = 0; k < count; k++)
            bytes += limits[k].layer ? strlen(limits[k].layer) : 0;
        bytes += dr_suite_case_spp(suite, i) + (size_t)dr_suite_case_expect_fail(suite, i);
    }
    return bytes > 0 || cases == 0;
}

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("suite.json", data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "suite.json: cannot be written");
        return;
    }
    dr_suite *suite = NULL;
    out->status = dr_suite_load(path, &suite, &out->err);
    if (out->status == DR_OK && !walk(suite))
        out->status = dr_error_set(&out->err, DR_ERR_INVALID,
                                   "suite.json: an accepted case lacks a field");
    dr_suite_destroy(suite);
}
