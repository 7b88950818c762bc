/* fuzz_vof.c — a VoF field from memory, as the vof readers take it
 * (dr_vof_read_openfoam_memory, dr_vof_read_vtk_memory), then both droplet
 * rules (dr_vof_extract).
 *
 * An input that starts with "FOAM\n" is an OpenFOAM case: the rest split at
 * lines "@@" into points, faces, owner, neighbour and the field file (each
 * may be gzip). Anything else is one VTK file (legacy or XML). Messages name
 * the input "<fuzz>" (the case's files "<fuzz>/points", ...). The limits are
 * small, so that an input cannot ask for gigabytes. */
#include "fuzz_common.h"

#include <stdlib.h>
#include <string.h>

#include "dropref/dr_vof.h"

const char fuzz_target_name[] = "vof";
const char fuzz_target_place[] = "<fuzz>";

enum { FOAM_PARTS = 5 };

/* Splits an OpenFOAM input after its "FOAM\n" at lines "@@". */
static void split_case(const uint8_t *data, size_t size, dr_vof_openfoam_files *files)
{
    const uint8_t *part[FOAM_PARTS] = {NULL};
    size_t len[FOAM_PARTS] = {0};
    const uint8_t *p = data + 5, *end = data + size;
    int k = 0;
    part[0] = p;
    while (p < end && k < FOAM_PARTS - 1) {
        const uint8_t *mark = NULL;
        for (const uint8_t *q = p; q + 3 <= end; q++)
            if (q[0] == '@' && q[1] == '@' && q[2] == '\n' && (q == data + 5 || q[-1] == '\n')) {
                mark = q;
                break;
            }
        if (!mark)
            break;
        len[k] = (size_t)(mark - part[k]);
        part[++k] = mark + 3;
        p = mark + 3;
    }
    len[k] = (size_t)(end - part[k]);
    dr_vof_openfoam_files f = {"<fuzz>", part[0], part[1], part[2], part[3], part[4],
                               len[0],   len[1],  len[2],  len[3],  len[4]};
    *files = f;
}

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    out->scene = NULL;
    dr_error_clear(&out->err);
    dr_vof_read_desc rd = {0};
    rd.max_memory_bytes = (size_t)64 << 20;
    rd.max_cells = 1u << 20;
    dr_vof_field *field = NULL;
    dr_status s;
    if (size >= 5 && memcmp(data, "FOAM\n", 5) == 0) {
        dr_vof_openfoam_files files;
        split_case(data, size, &files);
        s = dr_vof_read_openfoam_memory(&files, &rd, &field, &out->err);
    } else {
        s = dr_vof_read_vtk_memory(data, size, "<fuzz>", &rd, &field, &out->err);
    }
    if (s == DR_OK) {
        dr_vof_field_info info;
        dr_vof_field_get_info(field, &info);
    }
    for (int rule = 0; rule < 2 && s == DR_OK; rule++) {
        dr_vof_extract_desc xd = {0};
        xd.rule = rule ? DR_VOF_RULE_PAPER : DR_VOF_RULE_COMPONENTS;
        xd.max_memory_bytes = (size_t)64 << 20;
        dr_droplet *droplets = NULL;
        size_t count = 0;
        s = dr_vof_extract(field, &xd, &droplets, &count, NULL, &out->err);
        free(droplets);
    }
    dr_vof_field_destroy(field);
    out->status = s;
}
