/* vof_read.c — dr_vof_read: a directory is an OpenFOAM case; a file is told
 * by its first bytes (VTK legacy header, or an XML <VTKFile>); a .vtm
 * multiblock file is followed to its "internal" dataset (what foamToVTK
 * writes). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "vof_internal.h"

static dr_vof_read_desc defaults(const dr_vof_read_desc *desc)
{
    dr_vof_read_desc d = {0};
    if (desc)
        d = *desc;
    if (!d.max_memory_bytes)
        d.max_memory_bytes = DR_VOF_DEFAULT_MAX_MEMORY;
    return d;
}

static int is_legacy(const unsigned char *p, size_t n)
{
    return n >= 22 && memcmp(p, "# vtk DataFile Version", 22) == 0;
}

static int is_xml(const unsigned char *p, size_t n)
{
    size_t lim = n < 4096 ? n : 4096;
    for (size_t i = 0; i + 8 <= lim; i++)
        if (memcmp(p + i, "<VTKFile", 8) == 0)
            return 1;
    return 0;
}

/* Reads bytes that must be a VTK file; they carry a NUL after size. */
static dr_status read_vtk(const char *name, const unsigned char *bytes, size_t size,
                          const dr_vof_read_desc *d, vof_budget *b, dr_vof_field **out)
{
    if ((d->format == DR_VOF_FORMAT_AUTO || d->format == DR_VOF_FORMAT_VTK_LEGACY) &&
        is_legacy(bytes, size))
        return vof_read_vtk_legacy(name, bytes, size, d, b, out);
    if ((d->format == DR_VOF_FORMAT_AUTO || d->format == DR_VOF_FORMAT_VTK_XML) &&
        is_xml(bytes, size))
        return vof_read_vtk_xml(name, bytes, size, d, b, out);
    if (d->format == DR_VOF_FORMAT_OPENFOAM)
        return dr_error_set(b->err, DR_ERR_INVALID,
                            "%s: an OpenFOAM case is a directory (give the case directory, "
                            "not one of its files)", name);
    return dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                        "%s: not a VTK file (neither \"# vtk DataFile Version\" at the start nor "
                        "a <VTKFile> element)%s", name,
                        d->format == DR_VOF_FORMAT_VTK_LEGACY ? " of the legacy kind asked for"
                        : d->format == DR_VOF_FORMAT_VTK_XML  ? " of the XML kind asked for"
                                                              : "");
}

dr_status dr_vof_read_vtk_memory(const void *bytes, size_t size, const char *name,
                                 const dr_vof_read_desc *desc, dr_vof_field **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_read_vtk_memory: out is NULL");
    *out = NULL;
    if (!bytes && size)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_read_vtk_memory: NULL bytes");
    dr_vof_read_desc d = defaults(desc);
    const char *nm = name ? name : "<memory>";
    vof_budget b = {d.max_memory_bytes, 0, nm, err};
    /* A private copy with a NUL after it: the text scanners rely on it. */
    vof_bytes copy;
    dr_status s = vof_bytes_copy(&b, nm, bytes, size, VOF_AS_IS, &copy);
    if (s)
        return s;
    s = read_vtk(nm, copy.data, copy.size, &d, &b, out);
    vof_bytes_free(&b, &copy);
    return s;
}

/* The file of the dataset named "internal" (else the first) of a .vtm. */
static dr_status follow_vtm(const char *path, const unsigned char *text, size_t size,
                            vof_budget *b, char *target, size_t cap)
{
    const char *p = (const char *)text, *end = p + size, *first = NULL, *internal = NULL;
    while ((p = strstr(p, "<DataSet")) && p < end) {
        const char *gt = strchr(p, '>');
        if (!gt)
            break;
        const char *nm = strstr(p, "name=");
        if (nm && nm < gt && strncmp(nm + 6, "internal", 8) == 0 && (nm[14] == '"' || nm[14] == '\''))
            internal = internal ? internal : p;
        if (!first)
            first = p;
        p = gt;
    }
    const char *pick = internal ? internal : first;
    const char *file = pick ? strstr(pick, "file=") : NULL;
    if (!pick || !file || file > strchr(pick, '>'))
        return dr_error_set(b->err, DR_ERR_PARSE, "%s: the multiblock file names no DataSet file",
                            path);
    char q = file[5];
    const char *v = file + 6, *ve = strchr(v, q);
    if ((q != '"' && q != '\'') || !ve)
        return dr_error_set(b->err, DR_ERR_PARSE, "%s: a DataSet file attribute is not quoted",
                            path);
    const char *slash = strrchr(path, '/');
    int dir_len = slash ? (int)(slash - path + 1) : 0;
    if ((size_t)dir_len + (size_t)(ve - v) + 1 > cap)
        return dr_error_set(b->err, DR_ERR_INVALID, "%s: a DataSet path is too long", path);
    snprintf(target, cap, "%.*s%.*s", v[0] == '/' ? 0 : dir_len, path, (int)(ve - v), v);
    return DR_OK;
}

dr_status dr_vof_read(const char *path, const dr_vof_read_desc *desc, dr_vof_field **out,
                      dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_read: out is NULL");
    *out = NULL;
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_read: the path is empty");
    dr_vof_read_desc d = defaults(desc);
    vof_budget b = {d.max_memory_bytes, 0, path, err};
    struct stat st;
    if (stat(path, &st) != 0)
        return dr_error_set(err, DR_ERR_IO, "cannot open \"%s\": %s", path, strerror(errno));
    if (S_ISDIR(st.st_mode)) {
        if (d.format != DR_VOF_FORMAT_AUTO && d.format != DR_VOF_FORMAT_OPENFOAM)
            return dr_error_set(err, DR_ERR_INVALID, "%s is a directory, not a VTK file", path);
        return vof_read_openfoam_case(path, &d, &b, out);
    }
    if (d.time)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: a time applies to OpenFOAM case directories only", path);
    char target[4096];
    const char *name = path;
    vof_bytes bytes;
    dr_status s = vof_bytes_read(&b, path, VOF_AS_IS, &bytes);
    if (s)
        return s;
    if (is_xml(bytes.data, bytes.size) &&
        strstr((const char *)bytes.data, "vtkMultiBlockDataSet")) {
        s = follow_vtm(path, bytes.data, bytes.size, &b, target, sizeof target);
        vof_bytes_free(&b, &bytes);
        if (s)
            return s;
        name = target;
        if ((s = vof_bytes_read(&b, target, VOF_AS_IS, &bytes)))
            return s;
    }
    s = read_vtk(name, bytes.data, bytes.size, &d, &b, out);
    vof_bytes_free(&b, &bytes);
    return s;
}
