/* json_reader.c — the JSON path, the messages, and the typed getters of
 * json_reader.h. Strict on purpose: a wrong type, an unknown key or a value
 * outside its domain is an error naming its path, never a silent default. */
#include "json_reader.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* --- paths and messages ---------------------------------------------------- */

jr_path jr_root(void)
{
    jr_path p;
    snprintf(p.text, sizeof p.text, "$");
    return p;
}

static jr_path path_append(const jr_path *parent, const char *text)
{
    jr_path p = *parent;
    size_t have = strlen(p.text), add = strlen(text);
    if (have + add < sizeof p.text)
        memcpy(p.text + have, text, add + 1);
    else
        memcpy(p.text + sizeof p.text - 4, "...", 4);
    return p;
}

static int is_identifier(const char *key)
{
    if (!isalpha((unsigned char)key[0]) && key[0] != '_')
        return 0;
    for (const char *c = key; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_')
            return 0;
    return 1;
}

jr_path jr_key(const jr_path *parent, const char *key)
{
    if (is_identifier(key)) {
        jr_path dot = path_append(parent, ".");
        return path_append(&dot, key);
    }
    /* Any other key, as an unknown one may be ("e-vironment", "px{", ""),
     * in brackets and quoted so the path still reads one way. */
    char quoted[JR_PATH_SIZE];
    size_t n = 0;
    quoted[n++] = '[';
    quoted[n++] = '"';
    const unsigned char *c = (const unsigned char *)key;
    for (; *c && n + 10 < sizeof quoted; c++) {
        if (*c == '"' || *c == '\\') {
            quoted[n++] = '\\';
            quoted[n++] = (char)*c;
        } else if (*c < 0x20 || *c == 0x7f) {
            n += (size_t)snprintf(quoted + n, sizeof quoted - n, "\\u%04x", *c);
        } else {
            quoted[n++] = (char)*c;
        }
    }
    if (*c) { /* too long: cut, and said to be */
        memcpy(quoted + n, "...", 4);
    } else {
        quoted[n++] = '"';
        quoted[n++] = ']';
        quoted[n] = '\0';
    }
    return path_append(parent, quoted);
}

jr_path jr_index(const jr_path *parent, size_t index)
{
    char text[32];
    snprintf(text, sizeof text, "[%zu]", index);
    return path_append(parent, text);
}

dr_status jr_vfail(const jr_reader *r, dr_status status, const jr_path *path, const char *fmt,
                   va_list ap)
{
    if (r->err) {
        char what[DR_ERROR_MESSAGE_SIZE];
        vsnprintf(what, sizeof what, fmt, ap);
        if (path)
            dr_error_set(r->err, status, "%s: %s: %s", r->file, path->text, what);
        else
            dr_error_set(r->err, status, "%s: %s", r->file, what);
    }
    return status;
}

dr_status jr_fail(const jr_reader *r, dr_status status, const jr_path *path, const char *fmt,
                  ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = jr_vfail(r, status, path, fmt, ap);
    va_end(ap);
    return s;
}

dr_status jr_parse(const jr_reader *r, const char *text, size_t length, json_t **out)
{
    json_error_t jerr;
    *out = json_loadb(text, length, JSON_REJECT_DUPLICATES, &jerr);
    if (!*out)
        return dr_error_set(r->err, DR_ERR_PARSE, "%s:%d:%d: %s", r->file, jerr.line,
                            jerr.column, jerr.text);
    return DR_OK;
}

const char *jr_type_name(const json_t *v)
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

void jr_format_double(double v, char buf[32])
{
    /* %.15g reads nicely ("0.9"); %.17g when it would not round trip, so a
     * message never hides the real value. */
    snprintf(buf, 32, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, 32, "%.17g", v);
}

void jr_join(const char *const *words, int quoted, char *out, size_t size)
{
    out[0] = '\0';
    for (size_t i = 0; words[i]; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, quoted ? "%s\"%s\"" : "%s%s", i ? ", " : "",
                 words[i]);
    }
}

/* --- shapes ------------------------------------------------------------------ */

dr_status jr_expect_object(const jr_reader *r, const json_t *v, const jr_path *path)
{
    if (!json_is_object(v))
        return jr_fail(r, DR_ERR_INVALID, path, "must be an object (got %s)", jr_type_name(v));
    return DR_OK;
}

dr_status jr_check_keys(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *const *allowed)
{
    const char *key;
    json_t *value;
    json_object_foreach((json_t *)(uintptr_t)obj, key, value) {
        int known = 0;
        for (size_t i = 0; allowed[i] && !known; i++)
            known = strcmp(allowed[i], key) == 0;
        if (!known) {
            char list[512];
            jr_join(allowed, 0, list, sizeof list);
            jr_path at = jr_key(path, key);
            return jr_fail(r, DR_ERR_INVALID, &at, "unknown key (allowed: %s)", list);
        }
    }
    return DR_OK;
}

dr_status jr_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                    const char *key, int required, const json_t **out)
{
    *out = json_object_get(obj, key);
    if (!*out && required)
        return jr_fail(r, DR_ERR_INVALID, path, "missing required key \"%s\"", key);
    return DR_OK;
}

dr_status jr_expect_array(const jr_reader *r, const json_t *v, const jr_path *path, size_t n,
                          const char *what)
{
    if (!json_is_array(v) || json_array_size(v) != n)
        return jr_fail(r, DR_ERR_INVALID, path, "must be an array of %s (got %s%s)", what,
                       jr_type_name(v), json_is_array(v) ? " of another length" : "");
    return DR_OK;
}

/* --- typed values ------------------------------------------------------------ */

dr_status jr_number(const jr_reader *r, const json_t *v, const jr_path *path, double *out)
{
    if (!json_is_number(v))
        return jr_fail(r, DR_ERR_INVALID, path, "must be a number (got %s)", jr_type_name(v));
    double x = json_number_value(v);
    /* jansson already rejects literals that overflow; this guards the rest. */
    if (!isfinite(x))
        return jr_fail(r, DR_ERR_INVALID, path, "must be a finite number");
    *out = x;
    return DR_OK;
}

dr_status jr_number_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                           const char *key, int required, double *out, int *present)
{
    const json_t *v;
    dr_status s = jr_member(r, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    jr_path at = jr_key(path, key);
    return jr_number(r, v, &at, out);
}

dr_status jr_numbers_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                            const char *key, int required, size_t n, double *out,
                            int *present)
{
    const json_t *v;
    dr_status s = jr_member(r, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    jr_path at = jr_key(path, key);
    char what[32];
    snprintf(what, sizeof what, "%zu numbers", n);
    double read[16];
    if (n > sizeof read / sizeof read[0])
        return jr_fail(r, DR_ERR_INVALID, &at, "an array of %zu numbers is too long to read", n);
    if ((s = jr_expect_array(r, v, &at, n, what)))
        return s;
    for (size_t i = 0; i < n; i++) {
        jr_path at_i = jr_index(&at, i);
        if ((s = jr_number(r, json_array_get(v, i), &at_i, &read[i])))
            return s;
    }
    memcpy(out, read, n * sizeof *out);
    return DR_OK;
}

dr_status jr_int_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *key, int required, long long lo, long long hi,
                        long long *out, int *present)
{
    const json_t *v;
    dr_status s = jr_member(r, obj, path, key, required, &v);
    if (present)
        *present = v != NULL;
    if (s || !v)
        return s;
    jr_path at = jr_key(path, key);
    if (!json_is_integer(v))
        return jr_fail(r, DR_ERR_INVALID, &at, "must be an integer (got %s)", jr_type_name(v));
    long long n = (long long)json_integer_value(v);
    if (n < lo || n > hi)
        return jr_fail(r, DR_ERR_INVALID, &at, "must be in [%lld, %lld] (got %lld)", lo, hi, n);
    *out = n;
    return DR_OK;
}

dr_status jr_bool_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                         const char *key, int *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v)
        return DR_OK;
    if (!json_is_boolean(v)) {
        jr_path at = jr_key(path, key);
        return jr_fail(r, DR_ERR_INVALID, &at, "must be true or false (got %s)",
                       jr_type_name(v));
    }
    *out = json_is_true(v);
    return DR_OK;
}

dr_status jr_string(const jr_reader *r, const json_t *v, const jr_path *path, const char **out)
{
    if (!json_is_string(v))
        return jr_fail(r, DR_ERR_INVALID, path, "must be a string (got %s)", jr_type_name(v));
    if (strlen(json_string_value(v)) != json_string_length(v))
        return jr_fail(r, DR_ERR_INVALID, path, "must not contain NUL characters");
    if (json_string_length(v) == 0)
        return jr_fail(r, DR_ERR_INVALID, path, "must not be empty");
    *out = json_string_value(v);
    return DR_OK;
}

dr_status jr_string_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                           const char *key, int required, const char **out)
{
    const json_t *v;
    dr_status s = jr_member(r, obj, path, key, required, &v);
    if (s || !v)
        return s;
    jr_path at = jr_key(path, key);
    return jr_string(r, v, &at, out);
}

dr_status jr_u64_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *key, uint64_t *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v)
        return DR_OK;
    jr_path at = jr_key(path, key);
    if (json_is_integer(v)) {
        json_int_t n = json_integer_value(v);
        if (n < 0)
            return jr_fail(r, DR_ERR_INVALID, &at, "must be >= 0 (got %lld)", (long long)n);
        *out = (uint64_t)n;
        return DR_OK;
    }
    if (json_is_string(v)) {
        /* Strings carry values above 2^63, which a JSON integer cannot. */
        const char *text = json_string_value(v);
        char *end = NULL;
        errno = 0;
        int hex = text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
        unsigned long long n = strtoull(text, &end, hex ? 16 : 10);
        if (text[0] < '0' || text[0] > '9' || errno || !end || *end != '\0')
            return jr_fail(r, DR_ERR_INVALID, &at,
                           "must be an unsigned 64-bit integer (\"%s\" is not)", text);
        *out = (uint64_t)n;
        return DR_OK;
    }
    return jr_fail(r, DR_ERR_INVALID, &at,
                   "must be an integer >= 0 or a string holding one (got %s)", jr_type_name(v));
}

dr_status jr_enum(const jr_reader *r, const json_t *v, const jr_path *path,
                  const char *const *names, int *out)
{
    const char *text = NULL;
    dr_status s = jr_string(r, v, path, &text);
    if (s)
        return s;
    for (int i = 0; names[i]; i++) {
        if (strcmp(names[i], text) == 0) {
            *out = i;
            return DR_OK;
        }
    }
    char list[256];
    jr_join(names, 1, list, sizeof list);
    return jr_fail(r, DR_ERR_INVALID, path, "must be one of %s (got \"%s\")", list, text);
}

dr_status jr_enum_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                         const char *key, int required, const char *const *names, int *out)
{
    const json_t *v;
    dr_status s = jr_member(r, obj, path, key, required, &v);
    if (s || !v)
        return s;
    jr_path at = jr_key(path, key);
    return jr_enum(r, v, &at, names, out);
}

/* --- domains ------------------------------------------------------------------ */

dr_status jr_check_gt(const jr_reader *r, const jr_path *path, double v, double bound)
{
    if (v > bound)
        return DR_OK;
    char a[32], b[32];
    jr_format_double(bound, a);
    jr_format_double(v, b);
    return jr_fail(r, DR_ERR_INVALID, path, "must be > %s (got %s)", a, b);
}

dr_status jr_check_ge(const jr_reader *r, const jr_path *path, double v, double bound)
{
    if (v >= bound)
        return DR_OK;
    char a[32], b[32];
    jr_format_double(bound, a);
    jr_format_double(v, b);
    return jr_fail(r, DR_ERR_INVALID, path, "must be >= %s (got %s)", a, b);
}

dr_status jr_check_range(const jr_reader *r, const jr_path *path, double v, double lo,
                         double hi)
{
    if (v >= lo && v <= hi)
        return DR_OK;
    char a[32], b[32], c[32];
    jr_format_double(lo, a);
    jr_format_double(hi, b);
    jr_format_double(v, c);
    return jr_fail(r, DR_ERR_INVALID, path, "must be in [%s, %s] (got %s)", a, b, c);
}

dr_status jr_check_range_open(const jr_reader *r, const jr_path *path, double v, double lo,
                              double hi)
{
    if (v > lo && v < hi)
        return DR_OK;
    char a[32], b[32], c[32];
    jr_format_double(lo, a);
    jr_format_double(hi, b);
    jr_format_double(v, c);
    return jr_fail(r, DR_ERR_INVALID, path, "must be in (%s, %s) (got %s)", a, b, c);
}
