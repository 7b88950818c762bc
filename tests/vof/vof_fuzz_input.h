/* vof_fuzz_input.h — one fuzz input through the vof readers and both rules.
 *
 * An input that starts with "FOAM\n" is an OpenFOAM case: the rest split at
 * lines "@@" into points, faces, owner, neighbour and the field file (each
 * may be gzip). Anything else is one VTK file (legacy or XML). Shared by the
 * libFuzzer target (tests/fuzz/fuzz_vof.c) and the corpus replay test. */
#ifndef DROPREF_TEST_VOF_FUZZ_INPUT_H
#define DROPREF_TEST_VOF_FUZZ_INPUT_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_vof.h"

static dr_status vof_fuzz_run(const uint8_t *data, size_t size, dr_error *err)
{
    /* Small limits: a fuzzer must not be able to ask for gigabytes. */
    dr_vof_read_desc rd = {0};
    rd.max_memory_bytes = (size_t)64 << 20;
    rd.max_cells = 1u << 20;
    dr_vof_field *f = NULL;
    dr_status s;
    if (size >= 5 && memcmp(data, "FOAM\n", 5) == 0) {
        const uint8_t *part[5] = {NULL};
        size_t len[5] = {0};
        const uint8_t *p = data + 5, *end = data + size;
        int k = 0;
        part[0] = p;
        while (p < end && k < 4) {
            const uint8_t *m = NULL;
            for (const uint8_t *q = p; q + 3 <= end; q++)
                if (q[0] == '@' && q[1] == '@' && q[2] == '\n' && (q == data + 5 || q[-1] == '\n')) {
                    m = q;
                    break;
                }
            if (!m)
                break;
            len[k] = (size_t)(m - part[k]);
            part[++k] = m + 3;
            p = m + 3;
        }
        len[k] = (size_t)(end - part[k]);
        dr_vof_openfoam_files files = {"<fuzz>", part[0], part[1], part[2], part[3], part[4],
                                       len[0], len[1], len[2], len[3], len[4]};
        s = dr_vof_read_openfoam_memory(&files, &rd, &f, err);
    } else {
        s = dr_vof_read_vtk_memory(data, size, "<fuzz>", &rd, &f, err);
    }
    if (s)
        return s;
    dr_vof_field_info info;
    dr_vof_field_get_info(f, &info);
    for (int rule = 0; rule < 2 && !s; rule++) {
        dr_vof_extract_desc xd = {0};
        xd.rule = rule ? DR_VOF_RULE_PAPER : DR_VOF_RULE_COMPONENTS;
        xd.max_memory_bytes = (size_t)64 << 20;
        dr_droplet *d = NULL;
        size_t n = 0;
        s = dr_vof_extract(f, &xd, &d, &n, NULL, err);
        free(d);
    }
    dr_vof_field_destroy(f);
    return s;
}

#endif
