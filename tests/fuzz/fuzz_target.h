/* fuzz_target.h — one fuzz target: an untrusted input handed to dropref
 * exactly as dropref reads that kind of input (through the scene loader, the
 * environment loader, `dropref validate`'s suite reader).
 *
 * A target is one file that defines the two symbols below. Two mains drive
 * every target: libfuzzer_main.c (libFuzzer, built with -Dfuzz=true and
 * clang) and replay_main.c (the corpus test, built always, no fuzzer
 * needed), which runs tests/corpus/<target>/ against its MANIFEST. */
#ifndef DROPREF_FUZZ_TARGET_H
#define DROPREF_FUZZ_TARGET_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_scene.h"

typedef struct fuzz_outcome {
    dr_status status;
    dr_error err;    /* the message when status is not DR_OK */
    dr_scene *scene; /* when accepted: the scene the input became, for the
                        finite-output property (NULL for targets without
                        one); the caller destroys it */
} fuzz_outcome;

/* The target's name (tests/corpus/<name>/) and a text every failure message
 * must contain: the place of the input ("$.droplets", "scene.json"...). */
extern const char fuzz_target_name[];
extern const char fuzz_target_place[];

/* Feeds one input. Never aborts on bad input: a crash, hang or leak here is
 * a defect of dropref. */
void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out);

#endif
