/* droplet_write.c — dr_droplets_write: the droplet files the readers of
 * droplet_csv.c and droplet_f32.c take, written through a temporary file
 * renamed on success (dr_atomic_file.h). Each droplet is held, as it will
 * read back, to the same rule the reader applies (dr_geometry_limits.h),
 * so what is written is what reads. */
#include "decimal_format.h"
#include "decimal_parse.h"
#include "droplet_file_internal.h"

#include "dropref/dr_atomic_file.h"
#include "dropref/dr_geometry_limits.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { WRITE_BLOCK = 1 << 20, CSV_ROW_MAX = 4 * DECIMAL_FORMAT_SIZE + 8 };

static void put_le_float(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    p[0] = (unsigned char)u;
    p[1] = (unsigned char)(u >> 8);
    p[2] = (unsigned char)(u >> 16);
    p[3] = (unsigned char)(u >> 24);
}

/* v rounded to float32; 0 when it lies beyond the largest float. */
static int to_float(double v, float *out)
{
    if (!(fabs(v) <= (double)FLT_MAX))
        return 0;
    *out = (float)v;
    return 1;
}

/* The droplet as it reads back from F32 (each value via float32) into
 * *back; 0 with *part set when a value does not fit float32 at all. */
static int via_float(const dr_droplet *d, dr_droplet *back, float f[4], dr_droplet_part *part)
{
    const double v[4] = {d->center.x, d->center.y, d->center.z, d->radius};
    for (int k = 0; k < 4; k++)
        if (!to_float(v[k], &f[k])) {
            *part = (dr_droplet_part)k;
            return 0;
        }
    back->center.x = (double)f[0];
    back->center.y = (double)f[1];
    back->center.z = (double)f[2];
    back->radius = (double)f[3];
    return 1;
}

/* DR_OK, or DR_ERR_INVALID naming the droplet, the field and the rule's
 * words (for F32, of the droplet rounded to float32). */
static dr_status check_droplet(const char *path, dr_droplet_format format, const dr_droplet *d,
                               size_t i, float f[4], dr_error *err)
{
    dr_droplet_part part = DR_DROPLET_RADIUS;
    dr_error why;
    if (dr_droplet_check(d, &part, &why) != DR_OK)
        return dr_error_set(err, DR_ERR_INVALID, "%s: droplet %zu, field %s: %.600s", path, i,
                            droplet_field_names[part], why.message);
    if (format == DR_DROPLET_FORMAT_CSV)
        return DR_OK;
    dr_droplet back;
    if (!via_float(d, &back, f, &part))
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: droplet %zu, field %s: %.17g is beyond float32's range "
                            "(it does not fit float32: write CSV)",
                            path, i, droplet_field_names[part],
                            part == DR_DROPLET_RADIUS ? d->radius
                            : part == DR_DROPLET_X    ? d->center.x
                            : part == DR_DROPLET_Y    ? d->center.y
                                                      : d->center.z);
    if (dr_droplet_check(&back, &part, &why) != DR_OK)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: droplet %zu, field %s: rounded to float32, %.600s (it does not "
                            "fit float32: write CSV)",
                            path, i, droplet_field_names[part], why.message);
    return DR_OK;
}

static size_t csv_row(const dr_droplet *d, char *out, int fast)
{
    const double v[4] = {d->center.x, d->center.y, d->center.z, d->radius};
    size_t len = 0;
    for (int k = 0; k < 4; k++) {
        len += decimal_format_shortest(v[k], out + len, fast);
        out[len++] = k < 3 ? ',' : '\n';
    }
    return len;
}

static dr_status write_rows(dr_atomic_file *f, const char *path, dr_droplet_format format,
                            const dr_droplet *d, size_t count, char *block, dr_error *err)
{
    int fast = decimal_fast_available();
    size_t used = 0;
    if (format == DR_DROPLET_FORMAT_CSV) {
        memcpy(block, "x,y,z,r\n", 8);
        used = 8;
    }
    for (size_t i = 0; i < count; i++) {
        float fl[4];
        dr_status s = check_droplet(path, format, &d[i], i, fl, err);
        if (s)
            return s;
        if (format == DR_DROPLET_FORMAT_CSV) {
            used += csv_row(&d[i], block + used, fast);
        } else {
            for (int k = 0; k < 4; k++)
                put_le_float((unsigned char *)block + used + 4 * (size_t)k, fl[k]);
            used += 16;
        }
        if (used > WRITE_BLOCK - CSV_ROW_MAX) {
            if ((s = dr_atomic_write_all(f, block, used, err)))
                return s;
            used = 0;
        }
    }
    return used ? dr_atomic_write_all(f, block, used, err) : DR_OK;
}

dr_status dr_droplets_write(const char *path, dr_droplet_format format,
                            const dr_droplet *droplets, size_t count, dr_error *err)
{
    if (!path)
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_write: path is NULL");
    if (!dr_droplet_format_name(format))
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_write: unknown format %d",
                            (int)format);
    if (count && !droplets)
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_write: droplets is NULL with "
                            "count %zu", count);
    char *block = malloc(WRITE_BLOCK);
    if (!block)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the write buffer", path);
    dr_atomic_file f;
    dr_status s = dr_atomic_begin(path, &f, err);
    if (s == DR_OK) {
        s = write_rows(&f, path, format, droplets, count, block, err);
        if (s)
            dr_atomic_abort(&f);
        else
            s = dr_atomic_commit(&f, err);
    }
    free(block);
    if (s == DR_OK)
        dr_error_clear(err);
    return s;
}
