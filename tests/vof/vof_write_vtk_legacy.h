/* vof_write_vtk_legacy.h — the vof tests' own writer of legacy VTK files
 * (independent of src/vof): a regular grid as STRUCTURED_POINTS or
 * RECTILINEAR_GRID with its α values, ASCII or binary (big-endian). */
#ifndef DROPREF_TEST_VOF_WRITE_VTK_LEGACY_H
#define DROPREF_TEST_VOF_WRITE_VTK_LEGACY_H

#include <stdio.h>

static void tw_be(FILE *f, const void *p, size_t size)
{
    const unsigned char *b = p;
    for (size_t i = size; i-- > 0;)
        fputc(b[i], f);
}

/* A regular grid as a legacy STRUCTURED_POINTS or RECTILINEAR_GRID. */
static int tw_write_legacy(int n, double h, const double *alpha, const char *path, int binary,
                           int rectilinear)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fprintf(f, "# vtk DataFile Version 3.0\ndropref test\n%s\n", binary ? "BINARY" : "ASCII");
    if (rectilinear) {
        fprintf(f, "DATASET RECTILINEAR_GRID\nDIMENSIONS %d %d %d\n", n + 1, n + 1, n + 1);
        for (int a = 0; a < 3; a++) {
            fprintf(f, "%c_COORDINATES %d double\n", 'X' + a, n + 1);
            for (int i = 0; i <= n; i++) {
                double c = i * h;
                if (binary)
                    tw_be(f, &c, 8);
                else
                    fprintf(f, "%.17g\n", c);
            }
            if (binary)
                fputc('\n', f);
        }
    } else {
        fprintf(f, "DATASET STRUCTURED_POINTS\nDIMENSIONS %d %d %d\nORIGIN 0 0 0\nSPACING %.17g %.17g %.17g\n",
                n + 1, n + 1, n + 1, h, h, h);
    }
    size_t nc = (size_t)n * n * n;
    fprintf(f, "CELL_DATA %zu\nSCALARS p double 1\nLOOKUP_TABLE default\n", nc);
    for (size_t i = 0; i < nc; i++) {
        double z = 0.0;
        if (binary)
            tw_be(f, &z, 8);
        else
            fputs("0\n", f);
    }
    if (binary)
        fputc('\n', f);
    fprintf(f, "FIELD FieldData 1\nalpha.water 1 %zu double\n", nc);
    for (size_t i = 0; i < nc; i++) {
        if (binary)
            tw_be(f, &alpha[i], 8);
        else
            fprintf(f, "%.17g\n", alpha[i]);
    }
    if (binary)
        fputc('\n', f);
    fclose(f);
    return 1;
}
#endif
