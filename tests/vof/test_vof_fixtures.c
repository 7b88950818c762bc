/* test_vof_fixtures.c — files written by OpenFOAM 1912 itself (data/, made by
 * data/regenerate: blockMesh, setFields sphereToCell, refineHexMesh,
 * foamFormatConvert, foamToVTK, postProcess writeCellCentres/Volumes).
 * Every form of the same case gives the same droplets, and our cell centres
 * and volumes match OpenFOAM's own C and V fields (read here by a separate
 * line scanner). argv[1] = tests/vof/data. */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_vof.h"
#include "harness.h"

/* The values of OpenFOAM's C (vectors) or V (scalars): one per line after
 * the count line that follows "internalField". */
static double *read_foam_values(const char *path, int comps, size_t *n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    char line[512];
    double *v = NULL;
    *n = 0;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "internalField", 13) == 0)
            break;
    double u;
    if (!strstr(line, "nonuniform") && sscanf(line, "internalField uniform %lf", &u) == 1) {
        /* "uniform V": *n = SIZE_MAX says every cell has v[0]. */
        fclose(f);
        v = malloc(sizeof *v);
        v[0] = u;
        *n = SIZE_MAX;
        return v;
    }
    if (fgets(line, sizeof line, f) && sscanf(line, "%zu", n) == 1 && fgets(line, sizeof line, f)) {
        v = malloc(*n * (size_t)comps * sizeof *v);
        for (size_t i = 0; i < *n && fgets(line, sizeof line, f); i++)
            if (comps == 3)
                sscanf(line, " (%lf %lf %lf)", &v[3 * i], &v[3 * i + 1], &v[3 * i + 2]);
            else
                sscanf(line, "%lf", &v[i]);
    }
    fclose(f);
    return v;
}

static void check_case(const char *root, const char *name, size_t want_drops, double want_volume,
                       int has_cv)
{
    static const char *const forms[] = {"", "/vtk-xml/internal.vtu", "/vtk-xml-ascii/internal.vtu",
                                        "/vtk-legacy/internal.vtk", "/vtk-legacy-ascii/internal.vtk"};
    char path[2048];
    size_t pairs0 = 0;
    for (size_t k = 0; k < sizeof forms / sizeof forms[0]; k++) {
        snprintf(path, sizeof path, "%s/%s%s", root, name, forms[k]);
        FILE *probe = fopen(path, "r");
        if (k && !probe)
            continue;
        if (probe)
            fclose(probe);
        dr_vof_field *f = NULL;
        dr_error err;
        if (!th_check(dr_vof_read(path, NULL, &f, &err) == DR_OK, "%s: %s", path, err.message))
            continue;
        dr_vof_field_info info;
        dr_vof_field_get_info(f, &info);
        if (k == 0)
            pairs0 = info.face_pair_count;
        else
            th_check(info.face_pair_count == pairs0, "%s: %zu interior faces, OpenFOAM %zu", path,
                     info.face_pair_count, pairs0);
        dr_droplet *d = NULL;
        size_t n = 0;
        dr_vof_extract_stats st;
        dr_vof_extract_desc xd = {0};
        char label[160];
        if (th_check(dr_vof_extract(f, &xd, &d, &n, &st, &err) == DR_OK, "%s", err.message)) {
            th_check(n == want_drops, "%s: %zu droplets, want %zu", path, n, want_drops);
            snprintf(label, sizeof label, "%s%s: droplet volume vs placed cells", name, forms[k]);
            th_measure_le(label, fabs(st.droplet_volume - want_volume) / want_volume, 1e-7);
        }
        free(d);
        if (k == 0 && has_cv) {
            /* OpenFOAM's own centres and volumes. */
            size_t nc, nv;
            snprintf(path, sizeof path, "%s/%s/0/C", root, name);
            double *c = read_foam_values(path, 3, &nc);
            snprintf(path, sizeof path, "%s/%s/0/V", root, name);
            double *v = read_foam_values(path, 1, &nv);
            if (th_check(c && v && nc == info.cell_count && (nv == nc || nv == SIZE_MAX),
                         "%s: C/V unreadable", name)) {
                double worst = 0;
                for (size_t i = 0; i < nc; i++) {
                    dr_vec3 x;
                    double vol;
                    dr_vof_field_cell(f, i, &x, &vol, NULL, NULL);
                    double e = fabs(x.x - c[3 * i]) + fabs(x.y - c[3 * i + 1]) + fabs(x.z - c[3 * i + 2]) +
                               fabs(vol - v[nv == SIZE_MAX ? 0 : i]) / v[nv == SIZE_MAX ? 0 : i];
                    worst = e > worst ? e : worst;
                }
                snprintf(label, sizeof label, "%s: centres and volumes vs OpenFOAM's C, V", name);
                th_measure_le(label, worst, 1e-10); /* C and V are written with 12 digits */
            }
            free(c);
            free(v);
        }
        dr_vof_field_destroy(f);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        printf("usage: test_vof_fixtures DATA_DIR\n");
        return EXIT_FAILURE;
    }
    /* Sphere B: the 8 cells of 0.25^3 around (0.75)^3 (α = 1); sphere A: one
     * fine cell of 0.125^3 at α = 0.75 in the refined case. */
    check_case(argv[1], "foam-uniform", 1, 0.125, 1);
    check_case(argv[1], "foam-binary", 1, 0.125, 0);
    check_case(argv[1], "foam-gzip", 1, 0.125, 0);
    check_case(argv[1], "foam-refined", 2, 0.125 + 0.75 / 512.0, 1);
    return th_finish("vof_fixtures");
}
