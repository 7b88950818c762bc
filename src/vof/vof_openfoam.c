/* vof_openfoam.c — an OpenFOAM case's five files (points, faces, owner,
 * neighbour, the field) into a field: the polyMesh turned into cell centres,
 * volumes and face pairs exactly as OpenFOAM's primitiveMesh does
 * (face-centre pyramids from an estimated centre). The case directory is
 * found in vof_openfoam_case.c; the files are read by vof_foam_*.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_foam_file.h"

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

dr_status foam_read_case(const char *case_name, const char *const names[F_COUNT],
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
    return foam_read_case(name, np, bytes, sizes, &d, "", &b, out);
}
