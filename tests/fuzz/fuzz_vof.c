/* fuzz_vof.c — libFuzzer target over the vof readers (OpenFOAM files and
 * VTK legacy/XML from memory) and both droplet rules. Build with clang
 * -fsanitize=fuzzer,address,undefined; the seed corpus is tests/corpus/vof
 * (MANIFEST lists the expected status of each file). */
#include <stddef.h>
#include <stdint.h>

#include "../vof/vof_fuzz_input.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    dr_error err;
    vof_fuzz_run(data, size, &err);
    return 0;
}
