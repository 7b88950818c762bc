/* vof_write_foam.h — the vof tests' own writer of OpenFOAM cases
 * (independent of src/vof): constant/polyMesh of a vof_test_mesh.h mesh and
 * TIME/alpha.water, ASCII or binary, a field or a uniform value. */
#ifndef DROPREF_TEST_VOF_WRITE_FOAM_H
#define DROPREF_TEST_VOF_WRITE_FOAM_H

#include <stdint.h>
#include <stdio.h>
#include <sys/stat.h>

#include "vof_test_mesh.h"

static void tw_header(FILE *f, const char *format, const char *cls, const char *object)
{
    fprintf(f, "/*--------------------------------*- C++ -*----------------------------------*\\\n"
               "  written by the dropref tests\n"
               "\\*---------------------------------------------------------------------------*/\n"
               "FoamFile\n{\n    version     2.0;\n    format      %s;\n    class       %s;\n"
               "    arch        \"LSB;label=32;scalar=64\";\n    object      %s;\n}\n"
               "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n",
               format, cls, object);
}

static FILE *tw_open(const char *dir, const char *name)
{
    char path[1024];
    int n = snprintf(path, sizeof path, "%s/%s", dir, name);
    return n > 0 && (size_t)n < sizeof path ? fopen(path, "wb") : NULL;
}

static void tw_labels(FILE *f, int binary, const int *v, int n)
{
    fprintf(f, "%d\n(", n);
    if (binary) {
        for (int i = 0; i < n; i++) {
            int32_t x = v[i];
            fwrite(&x, 4, 1, f);
        }
    } else {
        fputc('\n', f);
        for (int i = 0; i < n; i++)
            fprintf(f, "%d\n", v[i]);
    }
    fputs(")\n", f);
}

/* An OpenFOAM case: constant/polyMesh and TIME/alpha.water (uniform_value
 * >= 0 writes "uniform"). */
static int tw_write_foam(const tw_mesh *m, const double *alpha, const char *dir, const char *time,
                         int binary, double uniform_value)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/constant", dir);
    mkdir(dir, 0777);
    mkdir(p, 0777);
    snprintf(p, sizeof p, "%s/constant/polyMesh", dir);
    mkdir(p, 0777);
    const char *fmt = binary ? "binary" : "ascii";
    FILE *f = tw_open(p, "points");
    if (!f)
        return 0;
    tw_header(f, fmt, "vectorField", "points");
    fprintf(f, "%d\n(", m->n_points);
    if (!binary)
        fputc('\n', f);
    for (int i = 0; i < m->n_points; i++) {
        double x[3];
        for (int a = 0; a < 3; a++)
            x[a] = m->point_xyz[3 * i + a] * m->unit;
        if (binary)
            fwrite(x, 8, 3, f);
        else
            fprintf(f, "(%.17g %.17g %.17g)\n", x[0], x[1], x[2]);
    }
    fputs(")\n", f);
    fclose(f);
    f = tw_open(p, "faces");
    tw_header(f, fmt, binary ? "faceCompactList" : "faceList", "faces");
    if (binary) {
        int *off = malloc((size_t)(m->n_faces + 1) * sizeof *off);
        int *lab = malloc((size_t)m->n_faces * 4 * sizeof *lab);
        for (int i = 0; i <= m->n_faces; i++)
            off[i] = 4 * i;
        for (int i = 0; i < m->n_faces; i++)
            memcpy(lab + 4 * i, m->faces[i].corner, 4 * sizeof(int));
        tw_labels(f, 1, off, m->n_faces + 1);
        tw_labels(f, 1, lab, 4 * m->n_faces);
        free(off);
        free(lab);
    } else {
        fprintf(f, "%d\n(\n", m->n_faces);
        for (int i = 0; i < m->n_faces; i++)
            fprintf(f, "4(%d %d %d %d)\n", m->faces[i].corner[0], m->faces[i].corner[1],
                    m->faces[i].corner[2], m->faces[i].corner[3]);
        fputs(")\n", f);
    }
    fclose(f);
    int *v = malloc((size_t)m->n_faces * sizeof *v);
    for (int i = 0; i < m->n_faces; i++)
        v[i] = m->faces[i].owner;
    f = tw_open(p, "owner");
    tw_header(f, fmt, "labelList", "owner");
    tw_labels(f, binary, v, m->n_faces);
    fclose(f);
    for (int i = 0; i < m->n_internal; i++)
        v[i] = m->faces[i].neighbour;
    f = tw_open(p, "neighbour");
    tw_header(f, fmt, "labelList", "neighbour");
    tw_labels(f, binary, v, m->n_internal);
    fclose(f);
    free(v);
    snprintf(p, sizeof p, "%s/%s", dir, time);
    mkdir(p, 0777);
    f = tw_open(p, "alpha.water");
    tw_header(f, fmt, "volScalarField", "alpha.water");
    fputs("dimensions      [0 0 0 0 0 0 0];\n\n", f);
    if (uniform_value >= 0) {
        fprintf(f, "internalField   uniform %.17g;\n", uniform_value);
    } else {
        fprintf(f, "internalField   nonuniform List<scalar> \n%d\n(", m->n_cells);
        if (binary) {
            fwrite(alpha, 8, (size_t)m->n_cells, f);
        } else {
            fputc('\n', f);
            for (int i = 0; i < m->n_cells; i++)
                fprintf(f, "%.17g\n", alpha[i]);
        }
        fputs(")\n;\n", f);
    }
    fputs("\nboundaryField\n{\n    walls\n    {\n        type            zeroGradient;\n    }\n}\n", f);
    fclose(f);
    return 1;
}
#endif
