/* json_read.c — typed, strict access to jansson values. Every error names the
 * scene and the JSON path of the offending value, so a user can find it. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

sc_path sc_path_root(void)
{
    sc_path p;
    snprintf(p.text, sizeof p.text, "$");
    return p;
}

/* Appends text to a copy of parent; a path too long for the buffer ends in
 * "..." rather than being cut silently. */
static sc_path path_append(const sc_path *parent, const char *text)
{
    sc_path p = *parent;
    size_t have = strlen(p.text), add = strlen(text);
    if (have + add < sizeof p.text) {
        memcpy(p.text + have, text, add + 1);
    } else {
        memcpy(p.text + sizeof p.text - 4, "...", 4);
    }
    return p;
}

sc_path sc_path_key(const sc_path *parent, const char *key)
{
    sc_path dot = path_append(parent, ".");
    return path_append(&dot, key);
}

sc_path sc_path_index(const sc_path *parent, size_t index)
{
    char text[32];
    snprintf(text, sizeof text, "[%zu]", index);
    return path_append(parent, text);
}

dr_status sc_fail(sc_ctx *ctx, dr_status status, const sc_path *path, const char *fmt, ...)
{
    if (ctx->err) {
        char what[DR_ERROR_MESSAGE_SIZE];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(what, sizeof what, fmt, ap);
        va_end(ap);
        if (path)
            dr_error_set(ctx->err, status, "%s: %s: %s", ctx->file, path->text, what);
        else
            dr_error_set(ctx->err, status, "%s: %s", ctx->file, what);
    }
    return status;
}

void sc_format_double(double v, char buf[32])
{
    /* %.15g reads nicely ("0.9"); fall back to %.17g when it would not round
     * trip, so the message never hides the real value. */
    snprintf(buf, 32, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, 32, "%.17g", v);
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER: return "an integer";
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    }
    return "an unknown value";
}

dr_status sc_expect_object(sc_ctx *ctx, const json_t *value, const sc_path *path)
{
    if (!json_is_object(value))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be an object (got %s)",
                       type_name(value));
    return DR_OK;
}

dr_status sc_check_keys(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *const *allowed)
{
    const char *key;
    json_t *value;
    json_object_foreach((json_t *)(uintptr_t)obj, key, value) {
        int known = 0;
        for (size_t i = 0; allowed[i]; i++)
            if (strcmp(allowed[i], key) == 0)
                known = 1;
        if (!known) {
            char list[512] = "";
            for (size_t i = 0; allowed[i]; i++) {
                size_t len = strlen(list);
                snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", allowed[i]);
            }
            return sc_fail(ctx, DR_ERR_INVALID, path, "unknown key \"%s\" (allowed: %s)",
                           key, list);
        }
    }
    return DR_OK;
}

dr_status sc_member(sc_ctx *ctx, const json_t *obj, const sc_path *path, const char *key,
                    int required, const json_t **out)
{
    *out = json_object_get(obj, key);
    if (!*out && required)
        return sc_fail(ctx, DR_ERR_INVALID, path, "missing required key \"%s\"", key);
    return DR_OK;
}

dr_status sc_number(sc_ctx *ctx, const json_t *value, const sc_path *path, double *out)
{
    if (!json_is_number(value))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be a number (got %s)",
                       type_name(value));
    double v = json_number_value(value);
    /* jansson already rejects literals that overflow; this guards the rest. */
    if (!isfinite(v))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be a finite number");
    *out = v;
    return DR_OK;
}

dr_status sc_number_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                           const char *key, int required, double *out, int *present)
{
    const json_t *v;
    dr_status s = sc_member(ctx, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    sc_path p = sc_path_key(path, key);
    return sc_number(ctx, v, &p, out);
}

static dr_status triple_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                               const char *key, int required, double out[3], int *present)
{
    const json_t *v;
    dr_status s = sc_member(ctx, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    sc_path p = sc_path_key(path, key);
    if (!json_is_array(v) || json_array_size(v) != 3)
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must be an array of 3 numbers (got %s%s)",
                       type_name(v), json_is_array(v) ? " of another length" : "");
    for (size_t i = 0; i < 3; i++) {
        sc_path pi = sc_path_index(&p, i);
        s = sc_number(ctx, json_array_get(v, i), &pi, &out[i]);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_vec3_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                         const char *key, int required, dr_vec3 *out, int *present)
{
    double t[3] = {out->x, out->y, out->z};
    dr_status s = triple_member(ctx, obj, path, key, required, t, present);
    if (s == DR_OK) {
        out->x = t[0];
        out->y = t[1];
        out->z = t[2];
    }
    return s;
}

dr_status sc_rgb_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *key, int required, dr_rgb *out, int *present)
{
    double t[3] = {out->r, out->g, out->b};
    dr_status s = triple_member(ctx, obj, path, key, required, t, present);
    if (s == DR_OK) {
        out->r = t[0];
        out->g = t[1];
        out->b = t[2];
    }
    return s;
}

dr_status sc_int_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *key, int required, long long lo, long long hi,
                        long long *out, int *present)
{
    const json_t *v;
    dr_status s = sc_member(ctx, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    sc_path p = sc_path_key(path, key);
    if (!json_is_integer(v))
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must be an integer (got %s)", type_name(v));
    long long n = (long long)json_integer_value(v);
    if (n < lo || n > hi)
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must be in [%lld, %lld] (got %lld)", lo, hi,
                       n);
    *out = n;
    return DR_OK;
}

dr_status sc_bool_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                         const char *key, int *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v)
        return DR_OK;
    if (!json_is_boolean(v)) {
        sc_path p = sc_path_key(path, key);
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must be true or false (got %s)",
                       type_name(v));
    }
    *out = json_is_true(v);
    return DR_OK;
}

dr_status sc_string_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                           const char *key, int required, const char **out)
{
    const json_t *v;
    dr_status s = sc_member(ctx, obj, path, key, required, &v);
    if (s || !v)
        return s;
    sc_path p = sc_path_key(path, key);
    if (!json_is_string(v))
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must be a string (got %s)", type_name(v));
    if (strlen(json_string_value(v)) != json_string_length(v))
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must not contain NUL characters");
    if (json_string_length(v) == 0)
        return sc_fail(ctx, DR_ERR_INVALID, &p, "must not be empty");
    *out = json_string_value(v);
    return DR_OK;
}

dr_status sc_u64_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *key, uint64_t *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v)
        return DR_OK;
    sc_path p = sc_path_key(path, key);
    if (json_is_integer(v)) {
        json_int_t n = json_integer_value(v);
        if (n < 0)
            return sc_fail(ctx, DR_ERR_INVALID, &p, "must be >= 0 (got %lld)", (long long)n);
        *out = (uint64_t)n;
        return DR_OK;
    }
    if (json_is_string(v)) {
        /* Strings carry seeds above 2^63, which a JSON integer cannot. */
        const char *text = json_string_value(v);
        char *end = NULL;
        errno = 0;
        int hex = text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
        /* Decimal, or hexadecimal after "0x": never octal (docs/scene.md). */
        unsigned long long n = strtoull(text, &end, hex ? 16 : 10);
        if (text[0] < '0' || text[0] > '9' || errno || !end || *end != '\0')
            return sc_fail(ctx, DR_ERR_INVALID, &p,
                           "must be an unsigned 64-bit integer (\"%s\" is not)", text);
        *out = (uint64_t)n;
        return DR_OK;
    }
    return sc_fail(ctx, DR_ERR_INVALID, &p,
                   "must be an integer >= 0 or a string holding one (got %s)", type_name(v));
}

dr_status sc_enum_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                         const char *key, int required, const char *const *names,
                         int *out)
{
    const char *text = NULL;
    dr_status s = sc_string_member(ctx, obj, path, key, required, &text);
    if (s || !text)
        return s;
    for (int i = 0; names[i]; i++) {
        if (strcmp(names[i], text) == 0) {
            *out = i;
            return DR_OK;
        }
    }
    char list[256] = "";
    for (int i = 0; names[i]; i++) {
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s\"%s\"", i ? ", " : "", names[i]);
    }
    sc_path p = sc_path_key(path, key);
    return sc_fail(ctx, DR_ERR_INVALID, &p, "must be one of %s (got \"%s\")", list, text);
}

dr_status sc_check_gt(sc_ctx *ctx, const sc_path *path, double v, double bound)
{
    if (v > bound)
        return DR_OK;
    char a[32], b[32];
    sc_format_double(bound, a);
    sc_format_double(v, b);
    return sc_fail(ctx, DR_ERR_INVALID, path, "must be > %s (got %s)", a, b);
}

dr_status sc_check_ge(sc_ctx *ctx, const sc_path *path, double v, double bound)
{
    if (v >= bound)
        return DR_OK;
    char a[32], b[32];
    sc_format_double(bound, a);
    sc_format_double(v, b);
    return sc_fail(ctx, DR_ERR_INVALID, path, "must be >= %s (got %s)", a, b);
}

dr_status sc_check_range_open(sc_ctx *ctx, const sc_path *path, double v, double lo,
                              double hi)
{
    if (v > lo && v < hi)
        return DR_OK;
    char a[32], b[32], c[32];
    sc_format_double(lo, a);
    sc_format_double(hi, b);
    sc_format_double(v, c);
    return sc_fail(ctx, DR_ERR_INVALID, path, "must be in (%s, %s) (got %s)", a, b, c);
}

dr_status sc_check_range(sc_ctx *ctx, const sc_path *path, double v, double lo, double hi)
{
    if (v >= lo && v <= hi)
        return DR_OK;
    char a[32], b[32], c[32];
    sc_format_double(lo, a);
    sc_format_double(hi, b);
    sc_format_double(v, c);
    return sc_fail(ctx, DR_ERR_INVALID, path, "must be in [%s, %s] (got %s)", a, b, c);
}

dr_status sc_check_rgb_radiance(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    for (size_t i = 0; i < 3; i++) {
        sc_path p = sc_path_index(path, i);
        dr_status s = sc_check_range(ctx, &p, t[i], 0.0, DR_RADIANCE_MAX);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_check_coordinates(sc_ctx *ctx, const sc_path *path, dr_vec3 v)
{
    const double t[3] = {v.x, v.y, v.z};
    for (size_t i = 0; i < 3; i++) {
        sc_path p = sc_path_index(path, i);
        dr_status s = sc_check_range(ctx, &p, t[i], -DR_COORDINATE_MAX, DR_COORDINATE_MAX);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_check_rgb_ge0(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    for (size_t i = 0; i < 3; i++) {
        sc_path p = sc_path_index(path, i);
        dr_status s = sc_check_ge(ctx, &p, t[i], 0.0);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_check_rgb_unit(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    for (size_t i = 0; i < 3; i++) {
        if (!(t[i] >= 0.0 && t[i] <= 1.0)) {
            sc_path p = sc_path_index(path, i);
            char b[32];
            sc_format_double(t[i], b);
            return sc_fail(ctx, DR_ERR_INVALID, &p, "must be in [0, 1] (got %s)", b);
        }
    }
    return DR_OK;
}

dr_status sc_normalize(sc_ctx *ctx, const sc_path *path, dr_vec3 *v)
{
    double len = sqrt(v->x * v->x + v->y * v->y + v->z * v->z);
    if (!(len > 0.0) || !isfinite(len))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be a non-zero finite vector");
    v->x /= len;
    v->y /= len;
    v->z /= len;
    return DR_OK;
}

dr_status sc_reserve(sc_ctx *ctx, const sc_path *path, size_t count, size_t elem_size,
                     const char *what)
{
    size_t limit = ctx->max_memory_bytes;
    size_t left = limit > ctx->memory_used ? limit - ctx->memory_used : 0;
    if (elem_size && count > left / elem_size)
        return sc_fail(ctx, DR_ERR_NOMEM, path,
                       "%zu %s need %.0f bytes, more than the %zu bytes left of the memory "
                       "limit (%zu bytes, dr_scene_load_desc.max_memory_bytes)",
                       count, what, (double)count * (double)elem_size, left, limit);
    ctx->memory_used += count * elem_size;
    return DR_OK;
}

dr_status sc_add_input(sc_ctx *ctx, const sc_path *path, const char *file)
{
    if (ctx->input_count == ctx->input_capacity) {
        size_t cap = ctx->input_capacity ? 2 * ctx->input_capacity : 8;
        char **grown = realloc(ctx->inputs, cap * sizeof *grown);
        if (!grown)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        ctx->inputs = grown;
        ctx->input_capacity = cap;
    }
    if (!(ctx->inputs[ctx->input_count] = strdup(file)))
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
    ctx->input_count++;
    return DR_OK;
}

dr_status sc_resolve_file(sc_ctx *ctx, const sc_path *path, const char *rel, char **out)
{
    size_t need;
    char *full;
    if (rel[0] == '/' || !ctx->base_dir || !ctx->base_dir[0]) {
        need = strlen(rel) + 1;
        full = malloc(need);
        if (!full)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        memcpy(full, rel, need);
    } else {
        need = strlen(ctx->base_dir) + 1 + strlen(rel) + 1;
        full = malloc(need);
        if (!full)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        snprintf(full, need, "%s/%s", ctx->base_dir, rel);
    }
    struct stat st;
    if (stat(full, &st) != 0) {
        dr_status s = sc_fail(ctx, DR_ERR_IO, path, "cannot open \"%s\": %s", full,
                              strerror(errno));
        free(full);
        return s;
    }
    if (!S_ISREG(st.st_mode) || access(full, R_OK) != 0) {
        dr_status s = sc_fail(ctx, DR_ERR_IO, path, "\"%s\" is not a readable file", full);
        free(full);
        return s;
    }
    dr_status s = sc_add_input(ctx, path, full);
    if (s) {
        free(full);
        return s;
    }
    *out = full;
    return DR_OK;
}
