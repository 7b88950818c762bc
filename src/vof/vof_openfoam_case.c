/* vof_openfoam_case.c — an OpenFOAM case directory: picks the time
 * directory (the one asked for, or the latest that holds the field), finds
 * the mesh (TIME/polyMesh for a moving mesh, else constant/polyMesh) and
 * each file as itself or NAME.gz, and hands them to foam_read_case. */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "vof_foam_file.h"

/* snprintf for paths: 0 when the result does not fit (then it is not used). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int pathf(char *buf, size_t cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, cap, fmt, ap);
    va_end(ap);
    return n >= 0 && (size_t)n < cap;
}

/* path or path.gz, whichever exists as a regular file (into buf). */
static int find_file(const char *path, char *buf, size_t cap)
{
    struct stat st;
    if (!pathf(buf, cap, "%s", path))
        return 0;
    if (stat(buf, &st) == 0 && S_ISREG(st.st_mode))
        return 1;
    if (!pathf(buf, cap, "%s.gz", path))
        return 0;
    return stat(buf, &st) == 0 && S_ISREG(st.st_mode);
}

/* A time directory's name: a finite number, nothing after it. */
static int time_value(const char *name, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(name, &end);
    if (end == name || *end || errno || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

typedef struct time_dir {
    double value;
    char name[256];
} time_dir;

static int by_time_desc(const void *a, const void *b)
{
    double x = ((const time_dir *)a)->value, y = ((const time_dir *)b)->value;
    return x < y ? 1 : x > y ? -1 : 0;
}

dr_status vof_read_openfoam_case(const char *dir, const dr_vof_read_desc *desc, vof_budget *b,
                                 dr_vof_field **out)
{
    const char *field = desc->field ? desc->field : DR_VOF_DEFAULT_FIELD;
    DIR *dp = opendir(dir);
    if (!dp)
        return dr_error_set(b->err, DR_ERR_IO, "cannot open the case directory \"%s\": %s", dir,
                            strerror(errno));
    size_t cap = 16, n = 0;
    time_dir *times = malloc(cap * sizeof *times);
    struct dirent *e;
    while (times && (e = readdir(dp))) {
        double v;
        char full[4096];
        struct stat st;
        if (!time_value(e->d_name, &v) || strlen(e->d_name) >= sizeof times[0].name)
            continue;
        if (!pathf(full, sizeof full, "%s/%s", dir, e->d_name))
            continue;
        if (stat(full, &st) != 0 || !S_ISDIR(st.st_mode))
            continue;
        if (n == cap) {
            time_dir *more = realloc(times, 2 * cap * sizeof *times);
            if (!more) {
                free(times);
                times = NULL;
                break;
            }
            times = more;
            cap *= 2;
        }
        times[n].value = v;
        snprintf(times[n].name, sizeof times[n].name, "%s", e->d_name);
        n++;
    }
    closedir(dp);
    if (!times)
        return dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory listing times", dir);
    qsort(times, n, sizeof *times, by_time_desc);
    char path[4096], found[F_COUNT][4096];
    const char *chosen = NULL;
    if (desc->time) {
        double want;
        if (!time_value(desc->time, &want)) {
            free(times);
            return dr_error_set(b->err, DR_ERR_INVALID, "time \"%s\" is not a number", desc->time);
        }
        for (size_t i = 0; i < n && !chosen; i++)
            if (times[i].value == want || strcmp(times[i].name, desc->time) == 0)
                chosen = times[i].name;
        if (!chosen) {
            char list[512] = "";
            size_t used = 0;
            for (size_t i = 0; i < n && used + 1 < sizeof list; i++) {
                int w = snprintf(list + used, sizeof list - used, "%s%s", i ? " " : "",
                                 times[n - 1 - i].name);
                used = w > 0 ? used + (size_t)w : used;
            }
            dr_status s = dr_error_set(b->err, DR_ERR_INVALID,
                                       "%s: no time directory %s (times: %s)", dir, desc->time,
                                       n ? list : "none");
            free(times);
            return s;
        }
        if (!pathf(path, sizeof path, "%s/%s/%s", dir, chosen, field) ||
            !find_file(path, found[F_FIELD], sizeof found[F_FIELD])) {
            dr_status s = dr_error_set(b->err, DR_ERR_IO, "%s: time %s has no field \"%s\" (%s)",
                                       dir, chosen, field, path);
            free(times);
            return s;
        }
    } else {
        for (size_t i = 0; i < n && !chosen; i++) {
            if (pathf(path, sizeof path, "%s/%s/%s", dir, times[i].name, field) &&
                find_file(path, found[F_FIELD], sizeof found[F_FIELD]))
                chosen = times[i].name;
        }
        if (!chosen) {
            dr_status s = dr_error_set(b->err, DR_ERR_IO,
                                       "%s: no time directory holds the field \"%s\" (%zu time "
                                       "directories; is this an OpenFOAM case?)",
                                       dir, field, n);
            free(times);
            return s;
        }
    }
    char time_name[256];
    snprintf(time_name, sizeof time_name, "%s", chosen);
    free(times);
    /* A moving mesh writes its polyMesh into the time directory. */
    static const char *const parts[4] = {"points", "faces", "owner", "neighbour"};
    char mesh_dir[4096];
    if (!pathf(mesh_dir, sizeof mesh_dir, "%s/%s/polyMesh", dir, time_name) ||
        !pathf(path, sizeof path, "%s/faces", mesh_dir) ||
        !find_file(path, found[0], sizeof found[0]))
        pathf(mesh_dir, sizeof mesh_dir, "%s/constant/polyMesh", dir);
    for (int k = 0; k < 4; k++) {
        if (!pathf(path, sizeof path, "%s/%s", mesh_dir, parts[k]) ||
            !find_file(path, found[k], sizeof found[k]))
            return dr_error_set(b->err, DR_ERR_IO, "%s: the mesh file %s is missing (looked for "
                                                   "%s and %s.gz)", dir, parts[k], path, path);
    }
    /* No bytes: each file is read when its turn comes, so one of them at a
     * time is in memory. */
    const char *np[F_COUNT] = {found[0], found[1], found[2], found[3], found[4]};
    const void *const none[F_COUNT] = {NULL};
    const size_t sizes[F_COUNT] = {0};
    return foam_read_case(dir, np, none, sizes, desc, time_name, b, out);
}
