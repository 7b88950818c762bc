/* bench_vof.c — extraction time and memory for generated VoF fields.
 *
 * How to run (built with the project, never by `meson test`):
 *
 *     ninja -C build-release bench/vof/bench_vof
 *     ./build-release/bench/vof/bench_vof [--quick]
 *
 * For regular grids of 10^6 and 10^7 cells (--quick: 10^5 and 10^6) holding
 * random spheres of 0.5 to 3 cells radius (about 1 droplet per 2000 cells)
 * and a bulk pool in the lowest tenth, it times dr_vof_extract with both
 * rules, and reading the same field back from a raw-appended .vti written
 * to $TMPDIR; it prints the process's peak resident memory after each size.
 * Prints a markdown table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "dropref/dr_vof.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double peak_mib(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0;
}

static unsigned long long mix(unsigned long long x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    size_t sizes[2] = {quick ? 46 : 100, quick ? 100 : 215};
    printf("| cells | droplets (components) | components s | paper s | write .vti s | read .vti s | peak RSS MiB |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (int s = 0; s < 2; s++) {
        size_t n = sizes[s], cells = n * n * n;
        double *a = calloc(cells, sizeof *a);
        size_t drops = cells / 2000;
        for (size_t k = 0; k < drops; k++) {
            double c[3], r = 0.5 + 2.5 * (double)(mix(4 * k + 3) >> 11) * 0x1.0p-53;
            for (int ax = 0; ax < 3; ax++)
                c[ax] = 4 + (double)(n - 8) * (double)(mix(4 * k + (unsigned)ax) >> 11) * 0x1.0p-53;
            c[1] = c[1] < 0.1 * n + 4 ? 0.1 * n + 4 : c[1];
            for (long z = (long)(c[2] - r); z <= (long)(c[2] + r) + 1; z++)
                for (long y = (long)(c[1] - r); y <= (long)(c[1] + r) + 1; y++)
                    for (long x = (long)(c[0] - r); x <= (long)(c[0] + r) + 1; x++) {
                        if (x < 0 || y < 0 || z < 0 || x >= (long)n || y >= (long)n || z >= (long)n)
                            continue;
                        double dx = x + 0.5 - c[0], dy = y + 0.5 - c[1], dz = z + 0.5 - c[2];
                        if (dx * dx + dy * dy + dz * dz < r * r)
                            a[((size_t)z * n + (size_t)y) * n + (size_t)x] = 1.0;
                    }
        }
        for (size_t i = 0; i < n * n * (n / 10); i++)
            a[i] = 1.0;
        dr_vof_grid_desc gd = {0};
        gd.nx = gd.ny = gd.nz = n;
        gd.spacing = (dr_vec3){1.0 / (double)n, 1.0 / (double)n, 1.0 / (double)n};
        gd.alpha = a;
        dr_vof_field *f;
        dr_error err;
        if (dr_vof_field_create_grid(&gd, &f, &err)) {
            printf("%s\n", err.message);
            return 1;
        }
        double t[4];
        size_t got = 0;
        for (int rule = 0; rule < 2; rule++) {
            dr_vof_extract_desc xd = {0};
            xd.rule = rule ? DR_VOF_RULE_PAPER : DR_VOF_RULE_COMPONENTS;
            dr_droplet *d;
            size_t k;
            double t0 = now();
            if (dr_vof_extract(f, &xd, &d, &k, NULL, &err)) {
                printf("%s\n", err.message);
                return 1;
            }
            t[rule] = now() - t0;
            if (!rule)
                got = k;
            free(d);
        }
        dr_vof_field_destroy(f);
        const char *tmp = getenv("TMPDIR");
        char path[1024];
        snprintf(path, sizeof path, "%s/bench_vof.vti", tmp && tmp[0] ? tmp : "/tmp");
        double t0 = now();
        FILE *fp = fopen(path, "wb");
        fprintf(fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                    "<ImageData WholeExtent=\"0 %zu 0 %zu 0 %zu\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"0 %zu 0 %zu 0 %zu\">\n"
                    "<CellData><DataArray type=\"Float32\" Name=\"alpha.water\" format=\"appended\" offset=\"0\"/></CellData>\n"
                    "</Piece>\n</ImageData>\n<AppendedData encoding=\"raw\">\n_", n, n, n, n, n, n);
        unsigned long long nb = cells * 4;
        fwrite(&nb, 8, 1, fp);
        for (size_t i = 0; i < cells; i++) {
            float v = (float)a[i];
            fwrite(&v, 4, 1, fp);
        }
        fputs("\n</AppendedData>\n</VTKFile>\n", fp);
        fclose(fp);
        t[2] = now() - t0;
        free(a);
        t0 = now();
        if (dr_vof_read(path, NULL, &f, &err)) {
            printf("%s\n", err.message);
            return 1;
        }
        t[3] = now() - t0;
        dr_vof_field_destroy(f);
        remove(path);
        printf("| %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.0f |\n", cells, got, t[0], t[1], t[2], t[3],
               peak_mib());
        fflush(stdout);
    }
    return 0;
}
