/* vof_openfoam.c — an OpenFOAM case: picks the time directory, finds the
 * mesh (TIME/polyMesh or constant/polyMesh) and the field, and turns the
 * polyMesh into cell centres, volumes and face pairs exactly as OpenFOAM's
 * primitiveMesh does (face-centre pyramids from an estimated centre). */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "vof_foam_file.h"

enum { F_POINTS, F_FACES, F_OWNER, F_NEIGHBOUR, F_FIELD, F_COUNT };

/* Cell centres and volumes from the faces (primitiveMeshCellCentresAndVols):
 * cEst = mean of the cell's face centres; each face adds the pyramid from
 * cEst, volume (A·(Cf − cEst))/3, centroid ¾Cf + ¼cEst, signed by whether
 * the cell owns the face. The face geometry is computed twice instead of
 * stored, to keep 48 bytes per face out of memory. */
static dr_status mesh_geometry(const char *name, const double *pts, const size_t *off,
                               const uint32_t *lab, const uint32_t *own, const uint32_t *nei,
                               size_t n_faces, size_t n_internal, vof_budget *b,
                               dr_vof_field *f)
{
    size_t n = f->n;
    double *cest = vof_calloc(b, n, 3 * sizeof(double), "cell centre estimates");
    uint32_t *nf = vof_calloc(b, n, sizeof(uint32_t), "cell face counts");
    f->centre = vof_calloc(b, n, 3 * sizeof(double), "cell centres");
    f->volume = vof_calloc(b, n, sizeof(double), "cell volumes");
    if (!cest || !nf || !f->centre || !f->volume) {
        free(cest);
        free(nf);
        return DR_ERR_NOMEM;
    }
    double fc[3], fa[3];
    for (size_t i = 0; i < n_faces; i++) {
        vof_face_geometry(pts, lab + off[i], off[i + 1] - off[i], fc, fa);
        for (int side = 0; side < (i < n_internal ? 2 : 1); side++) {
            uint32_t c = side ? nei[i] : own[i];
            for (int a = 0; a < 3; a++)
                cest[3 * (size_t)c + (size_t)a] += fc[a];
            nf[c]++;
        }
    }
    for (size_t c = 0; c < n; c++) {
        if (nf[c] < 4) {
            dr_status s = dr_error_set(b->err, DR_ERR_INVALID,
                                       "%s: cell %zu has %u faces (a closed cell has at least 4)",
                                       name, c, nf[c]);
            free(cest);
            free(nf);
            return s;
        }
        for (int a = 0; a < 3; a++)
            cest[3 * c + (size_t)a] /= (double)nf[c];
    }
    for (size_t i = 0; i < n_faces; i++) {
        vof_face_geometry(pts, lab + off[i], off[i + 1] - off[i], fc, fa);
        for (int side = 0; side < (i < n_internal ? 2 : 1); side++) {
            uint32_t c = side ? nei[i] : own[i];
            const double *e = cest + 3 * (size_t)c;
            double pyr3 = fa[0] * (fc[0] - e[0]) + fa[1] * (fc[1] - e[1]) + fa[2] * (fc[2] - e[2]);
            if (side)
                pyr3 = -pyr3;
            for (int a = 0; a < 3; a++)
                f->centre[3 * (size_t)c + (size_t)a] += pyr3 * (0.75 * fc[a] + 0.25 * e[a]);
            f->volume[c] += pyr3;
        }
    }
    for (size_t c = 0; c < n; c++) {
        double v = f->volume[c];
        for (int a = 0; a < 3; a++)
            f->centre[3 * c + (size_t)a] =
                fabs(v) > 1e-300 ? f->centre[3 * c + (size_t)a] / v : cest[3 * c + (size_t)a];
        f->volume[c] = v / 3.0;
        if (!(f->volume[c] > 0.0) || !isfinite(f->volume[c])) {
            dr_status s = dr_error_set(b->err, DR_ERR_INVALID,
                                       "%s: cell %zu has volume %g (faces inside out, or the "
                                       "owner/neighbour lists do not match the faces)",
                                       name, c, f->volume[c]);
            free(cest);
            free(nf);
            return s;
        }
    }
    vof_release(b, n, 3 * sizeof(double));
    vof_release(b, n, sizeof(uint32_t));
    free(cest);
    free(nf);
    return DR_OK;
}

/* Assembles the field from the five files (already in memory). */
static dr_status read_case(const char *case_name, const char *const names[F_COUNT],
                           const void *const bytes[F_COUNT], const size_t sizes[F_COUNT],
                           const dr_vof_read_desc *desc, const char *time, vof_budget *b,
                           dr_vof_field **out)
{
    foam_file ff;
    dr_status s;
    double *pts = NULL;
    size_t *off = NULL;
    uint32_t *lab = NULL, *own = NULL, *nei = NULL;
    double *values = NULL;
    size_t n_points = 0, n_faces = 0, n_own = 0, n_nei = 0, n_values = 0;
    dr_vof_field *f = NULL;
    const char *field = desc->field ? desc->field : DR_VOF_DEFAULT_FIELD;

    if ((s = foam_open(&ff, names[F_POINTS], bytes[F_POINTS], sizes[F_POINTS], b)))
        goto done;
    s = foam_read_points(&ff, &pts, &n_points);
    foam_close(&ff);
    if (s)
        goto done;
    if ((s = foam_open(&ff, names[F_FACES], bytes[F_FACES], sizes[F_FACES], b)))
        goto done;
    s = foam_read_faces(&ff, &off, &lab, &n_faces);
    foam_close(&ff);
    if (s)
        goto done;
    if ((s = foam_open(&ff, names[F_OWNER], bytes[F_OWNER], sizes[F_OWNER], b)))
        goto done;
    s = foam_read_labels(&ff, "owner labels", &own, &n_own);
    foam_close(&ff);
    if (s)
        goto done;
    if ((s = foam_open(&ff, names[F_NEIGHBOUR], bytes[F_NEIGHBOUR], sizes[F_NEIGHBOUR], b)))
        goto done;
    s = foam_read_labels(&ff, "neighbour labels", &nei, &n_nei);
    foam_close(&ff);
    if (s)
        goto done;

    /* Consistency: every face has an owner, internal faces a neighbour, and
     * every label points inside its list. */
    if (n_own != n_faces) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: %zu owner labels for %zu faces (%s)",
                         case_name, n_own, n_faces, names[F_OWNER]);
        goto done;
    }
    if (n_nei > n_faces) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: %zu neighbour labels for %zu faces (%s)",
                         case_name, n_nei, n_faces, names[F_NEIGHBOUR]);
        goto done;
    }
    for (size_t i = 0; i < off[n_faces]; i++)
        if (lab[i] >= n_points) {
            s = dr_error_set(b->err, DR_ERR_INVALID,
                             "%s: a face refers to point %u, but there are %zu points", names[F_FACES],
                             lab[i], n_points);
            goto done;
        }
    size_t n_cells = 0;
    for (size_t i = 0; i < n_faces; i++) {
        size_t c = (size_t)own[i] + 1;
        n_cells = c > n_cells ? c : n_cells;
    }
    for (size_t i = 0; i < n_nei; i++) {
        size_t c = (size_t)nei[i] + 1;
        n_cells = c > n_cells ? c : n_cells;
        if (nei[i] == own[i]) {
            s = dr_error_set(b->err, DR_ERR_INVALID, "%s: face %zu has cell %u on both sides",
                             names[F_NEIGHBOUR], i, own[i]);
            goto done;
        }
    }
    size_t max_cells = desc->max_cells ? desc->max_cells : DR_VOF_DEFAULT_MAX_CELLS;
    if (n_cells > max_cells || n_cells > DR_VOF_DEFAULT_MAX_CELLS) {
        s = dr_error_set(b->err, DR_ERR_NOMEM, "%s: %zu cells exceed the limit of %zu (max_cells)",
                         case_name, n_cells, max_cells);
        goto done;
    }
    if (n_cells == 0) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: the mesh has no cells", case_name);
        goto done;
    }

    int uniform = 0;
    double uniform_value = 0.0;
    if ((s = foam_open(&ff, names[F_FIELD], bytes[F_FIELD], sizes[F_FIELD], b)))
        goto done;
    s = foam_read_internal_field(&ff, &uniform, &uniform_value, &values, &n_values);
    foam_close(&ff);
    if (s)
        goto done;
    if (!uniform && n_values != n_cells) {
        s = dr_error_set(b->err, DR_ERR_INVALID,
                         "%s: the field has %zu values but the mesh has %zu cells (the largest "
                         "owner/neighbour label + 1): field and mesh do not belong together",
                         names[F_FIELD], n_values, n_cells);
        goto done;
    }
    if (!(f = vof_field_new(case_name, field, time, b->err))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    f->kind = VOF_POLYHEDRAL;
    f->n = n_cells;
    if (uniform) {
        if (!(f->alpha = vof_alloc(b, n_cells, sizeof(double), "field values"))) {
            s = DR_ERR_NOMEM;
            goto done;
        }
        for (size_t i = 0; i < n_cells; i++)
            f->alpha[i] = uniform_value;
    } else {
        f->alpha = values;
        values = NULL;
    }
    if ((s = mesh_geometry(case_name, pts, off, lab, own, nei, n_faces, n_nei, b, f)))
        goto done;
    if (!(f->pairs = vof_alloc(b, n_nei, 2 * sizeof(uint32_t), "face pairs"))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < n_nei; i++) {
        f->pairs[2 * i] = own[i];
        f->pairs[2 * i + 1] = nei[i];
    }
    f->pair_count = n_nei;
    f->bytes = n_cells * (8 + 24 + 8) + n_nei * 8;
done:
    free(pts);
    free(off);
    free(lab);
    free(own);
    free(nei);
    free(values);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}

dr_status dr_vof_read_openfoam_memory(const dr_vof_openfoam_files *files,
                                      const dr_vof_read_desc *desc, dr_vof_field **out,
                                      dr_error *err)
{
    if (!out || !files)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_read_openfoam_memory: NULL argument");
    *out = NULL;
    dr_vof_read_desc d = {0};
    if (desc)
        d = *desc;
    const char *name = files->name ? files->name : "<memory>";
    char names[F_COUNT][600];
    static const char *const parts[F_COUNT] = {"points", "faces", "owner", "neighbour", NULL};
    for (int k = 0; k < F_COUNT; k++)
        snprintf(names[k], sizeof names[k], "%s/%s", name,
                 parts[k] ? parts[k] : (d.field ? d.field : DR_VOF_DEFAULT_FIELD));
    const char *np[F_COUNT] = {names[0], names[1], names[2], names[3], names[4]};
    const void *bytes[F_COUNT] = {files->points, files->faces, files->owner, files->neighbour,
                                  files->field};
    size_t sizes[F_COUNT] = {files->points_size, files->faces_size, files->owner_size,
                             files->neighbour_size, files->field_size};
    for (int k = 0; k < F_COUNT; k++)
        if (!bytes[k] && sizes[k])
            return dr_error_set(err, DR_ERR_INVALID, "%s: NULL bytes with size %zu", np[k],
                                sizes[k]);
    static const unsigned char empty = 0;
    for (int k = 0; k < F_COUNT; k++)
        if (!bytes[k])
            bytes[k] = &empty;
    vof_budget b = {d.max_memory_bytes ? d.max_memory_bytes : DR_VOF_DEFAULT_MAX_MEMORY, 0, name,
                    err};
    return read_case(name, np, bytes, sizes, &d, "", &b, out);
}

/* --- the case directory ----------------------------------------------------- */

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

dr_status vof_slurp(const char *path, vof_budget *b, unsigned char **out, size_t *size)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return dr_error_set(b->err, DR_ERR_IO, "cannot open \"%s\": %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return dr_error_set(b->err, DR_ERR_IO, "\"%s\" is not a readable file", path);
    }
    size_t n = (size_t)st.st_size;
    const char *outer = b->name;
    b->name = path;
    unsigned char *buf = vof_alloc(b, n + 1, 1, "bytes of file");
    b->name = outer;
    if (!buf) {
        fclose(fp);
        return DR_ERR_NOMEM;
    }
    if (n && fread(buf, 1, n, fp) != n) {
        fclose(fp);
        free(buf);
        return dr_error_set(b->err, DR_ERR_IO, "%s: read failed", path);
    }
    fclose(fp);
    buf[n] = '\0';
    *out = buf;
    *size = n;
    return DR_OK;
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
        !pathf(path, sizeof path, "%s/faces", mesh_dir) || !find_file(path, found[0], sizeof found[0]))
        pathf(mesh_dir, sizeof mesh_dir, "%s/constant/polyMesh", dir);
    for (int k = 0; k < 4; k++) {
        if (!pathf(path, sizeof path, "%s/%s", mesh_dir, parts[k]) ||
            !find_file(path, found[k], sizeof found[k]))
            return dr_error_set(b->err, DR_ERR_IO, "%s: the mesh file %s is missing (looked for "
                                                   "%s and %s.gz)", dir, parts[k], path, path);
    }
    unsigned char *bytes[F_COUNT] = {NULL};
    size_t sizes[F_COUNT] = {0};
    dr_status s = DR_OK;
    for (int k = 0; k < F_COUNT && !s; k++)
        s = vof_slurp(found[k], b, &bytes[k], &sizes[k]);
    if (!s) {
        const char *np[F_COUNT] = {found[0], found[1], found[2], found[3], found[4]};
        const void *bp[F_COUNT] = {bytes[0], bytes[1], bytes[2], bytes[3], bytes[4]};
        s = read_case(dir, np, bp, sizes, desc, time_name, b, out);
    }
    for (int k = 0; k < F_COUNT; k++)
        if (bytes[k]) {
            vof_release(b, sizes[k] + 1, 1);
            free(bytes[k]);
        }
    return s;
}
