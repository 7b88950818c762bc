/* suite_parse.c — the `dropref-suite/1` parser (docs/suite.md). Strict, as
 * the scene's: every error names the file and the JSON path of the value
 * ("FILE: $.cases[2].thresholds.beauty.interior.max_abs: ..."). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "suite_internal.h"

enum { MAX_SPP = 1 << 20 };

/* ---- JSON paths and messages ---------------------------------------------- */

typedef struct parse_ctx {
    const char *file;
    dr_error *err;
} parse_ctx;

enum { PATH_SIZE = 256 };
typedef struct json_path {
    char text[PATH_SIZE];
} json_path;

/* parent + text; a path too long for the buffer ends in "...". */
static json_path path_append(const json_path *parent, const char *text)
{
    json_path p = *parent;
    size_t have = strlen(p.text), add = strlen(text);
    if (have + add < sizeof p.text)
        memcpy(p.text + have, text, add + 1);
    else
        memcpy(p.text + sizeof p.text - 4, "...", 4);
    return p;
}

static json_path path_key(const json_path *parent, const char *key)
{
    json_path dot = path_append(parent, ".");
    return path_append(&dot, key);
}

static json_path path_index(const json_path *parent, size_t index)
{
    char text[32];
    snprintf(text, sizeof text, "[%zu]", index);
    return path_append(parent, text);
}

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static dr_status fail(parse_ctx *ctx, const json_path *path, const char *fmt, ...)
{
    char what[DR_ERROR_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return dr_error_set(ctx->err, DR_ERR_INVALID, "%s: %s: %s", ctx->file, path->text, what);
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

/* "a, b, c" from a NULL-terminated list. */
static void join(const char *const *words, char *out, size_t size)
{
    out[0] = '\0';
    for (size_t i = 0; words[i]; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i ? ", " : "", words[i]);
    }
}

/* The shortest of %.15g / %.17g that reads back to v (for "got ..."). */
static void format_double(double v, char buf[32])
{
    snprintf(buf, 32, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, 32, "%.17g", v);
}

/* ---- typed values ------------------------------------------------------------ */

static dr_status expect_object(parse_ctx *ctx, const json_t *v, const json_path *path)
{
    if (!json_is_object(v))
        return fail(ctx, path, "must be an object (got %s)", type_name(v));
    return DR_OK;
}

/* Every key of obj must be one of allowed (NULL-terminated). */
static dr_status check_keys(parse_ctx *ctx, const json_t *obj, const json_path *path,
                            const char *const *allowed)
{
    const char *key;
    json_t *value;
    json_object_foreach((json_t *)(uintptr_t)obj, key, value) {
        int known = 0;
        for (size_t i = 0; allowed[i]; i++)
            known |= strcmp(allowed[i], key) == 0;
        if (!known) {
            char list[256];
            join(allowed, list, sizeof list);
            json_path at = path_key(path, key);
            return fail(ctx, &at, "unknown key (allowed: %s)", list);
        }
    }
    return DR_OK;
}

/* A finite number in [lo, hi] (hi = HUGE_VAL: no upper end). */
static dr_status number_in(parse_ctx *ctx, const json_t *v, const json_path *path, double lo,
                           double hi, double *out)
{
    if (!json_is_number(v))
        return fail(ctx, path, "must be a number (got %s)", type_name(v));
    double x = json_number_value(v);
    if (!isfinite(x))
        return fail(ctx, path, "must be a finite number");
    if (!(x >= lo && x <= hi)) {
        char a[32], b[32], got[32];
        format_double(lo, a);
        format_double(hi, b);
        format_double(x, got);
        if (hi == HUGE_VAL)
            return fail(ctx, path, "must be >= %s (got %s)", a, got);
        return fail(ctx, path, "must be in [%s, %s] (got %s)", a, b, got);
    }
    *out = x;
    return DR_OK;
}

/* A non-empty string without NUL characters. */
static dr_status string_value(parse_ctx *ctx, const json_t *v, const json_path *path,
                              const char **out)
{
    if (!json_is_string(v))
        return fail(ctx, path, "must be a string (got %s)", type_name(v));
    if (strlen(json_string_value(v)) != json_string_length(v))
        return fail(ctx, path, "must not contain NUL characters");
    if (json_string_length(v) == 0)
        return fail(ctx, path, "must not be empty");
    *out = json_string_value(v);
    return DR_OK;
}

/* A required (or optional: *out stays NULL) string member. */
static dr_status string_member(parse_ctx *ctx, const json_t *obj, const json_path *path,
                               const char *key, int required, const char **out)
{
    const json_t *v = json_object_get(obj, key);
    *out = NULL;
    if (!v) {
        if (required)
            return fail(ctx, path, "missing required key \"%s\"", key);
        return DR_OK;
    }
    json_path at = path_key(path, key);
    return string_value(ctx, v, &at, out);
}

static char *copy_text(const char *text)
{
    size_t n = strlen(text) + 1;
    char *copy = malloc(n);
    if (copy)
        memcpy(copy, text, n);
    return copy;
}

/* ---- thresholds --------------------------------------------------------------- */

/* The limits of one case as they are read; they are in the file's order. */
typedef struct limit_list {
    dr_limit *items;
    size_t count, capacity;
} limit_list;

static dr_status push(parse_ctx *ctx, limit_list *list, dr_limit limit)
{
    if (list->count == list->capacity) {
        size_t capacity = list->capacity ? 2 * list->capacity : 8;
        dr_limit *grown = realloc(list->items, capacity * sizeof *grown);
        if (!grown)
            return dr_error_set(ctx->err, DR_ERR_NOMEM, "%s: out of memory", ctx->file);
        list->items = grown;
        list->capacity = capacity;
    }
    list->items[list->count++] = limit;
    return DR_OK;
}

/* The known layer's own name string (static), or NULL. */
static const char *known_layer(const char *name)
{
    for (size_t i = 0; i < dr_compare_known_layer_count(); i++)
        if (strcmp(dr_compare_known_layer_name(i), name) == 0)
            return dr_compare_known_layer_name(i);
    return NULL;
}

/* 1 when a PERCENT limit on layer × mask is already listed. */
static int has_percent(const limit_list *list, const char *layer, dr_compare_mask mask)
{
    for (size_t i = 0; i < list->count; i++)
        if (list->items[i].kind == DR_LIMIT_PERCENT && list->items[i].mask == mask &&
            list->items[i].layer == layer)
            return 1;
    return 0;
}

/* "<layer>": {"<mask>": {"<metric>": bound}}; with fail_percent, the first
 * metric of each layer × mask is followed by its PERCENT limit. */
static dr_status parse_layer(parse_ctx *ctx, const json_t *masks, const json_path *path,
                             const char *layer, int has_fail_percent, double fail_percent,
                             limit_list *list)
{
    dr_status st = expect_object(ctx, masks, path);
    if (st != DR_OK)
        return st;
    const char *mask_key;
    json_t *metrics;
    json_object_foreach((json_t *)(uintptr_t)masks, mask_key, metrics) {
        json_path at = path_key(path, mask_key);
        int mask = dr_compare_mask_find(mask_key);
        if (mask < 0) {
            const char *names[DR_COMPARE_MASK_COUNT + 1] = {NULL};
            for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
                names[m] = dr_compare_mask_name((dr_compare_mask)m);
            char allowed[128];
            join(names, allowed, sizeof allowed);
            return fail(ctx, &at, "unknown mask (allowed: %s)", allowed);
        }
        if ((st = expect_object(ctx, metrics, &at)) != DR_OK)
            return st;
        const char *metric_key;
        json_t *value;
        json_object_foreach(metrics, metric_key, value) {
            json_path at_metric = path_key(&at, metric_key);
            int metric = dr_limit_metric_find(metric_key);
            if (metric < 0) {
                const char *names[DR_METRIC_COUNT + 1] = {NULL};
                for (int m = 0; m < DR_METRIC_COUNT; m++)
                    names[m] = dr_limit_metric_name((dr_limit_metric)m);
                char allowed[128];
                join(names, allowed, sizeof allowed);
                return fail(ctx, &at_metric, "unknown metric (allowed: %s)", allowed);
            }
            dr_limit l = {0};
            l.kind = DR_LIMIT_METRIC;
            l.layer = layer;
            l.mask = (dr_compare_mask)mask;
            l.metric = (dr_limit_metric)metric;
            if ((st = number_in(ctx, value, &at_metric, 0.0, HUGE_VAL, &l.max)) != DR_OK ||
                (st = push(ctx, list, l)) != DR_OK)
                return st;
            if (has_fail_percent && !has_percent(list, layer, l.mask)) {
                dr_limit p = {0};
                p.kind = DR_LIMIT_PERCENT;
                p.layer = layer;
                p.mask = l.mask;
                p.max = fail_percent;
                if ((st = push(ctx, list, p)) != DR_OK)
                    return st;
            }
        }
    }
    return st;
}

static dr_status parse_thresholds(parse_ctx *ctx, const json_t *t, const json_path *path,
                                  suite_case *c, limit_list *list)
{
    dr_status st = expect_object(ctx, t, path);
    if (st != DR_OK)
        return st;
    /* The scalars first: fail_percent applies to every layer × mask, and
     * SILHOUETTE goes last whatever the key order. */
    static const char *const scalars[] = {"silhouette_px", "fail_abs", "fail_percent"};
    static const double highest[] = {HUGE_VAL, HUGE_VAL, 100.0};
    double values[3] = {0.0, 0.0, 0.0};
    int given[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        const json_t *v = json_object_get(t, scalars[i]);
        json_path at = path_key(path, scalars[i]);
        if (v && (st = number_in(ctx, v, &at, 0.0, highest[i], &values[i])) != DR_OK)
            return st;
        given[i] = v != NULL;
    }
    if (given[1] != given[2])
        return fail(ctx, path, "fail_abs and fail_percent go together (give both or neither)");
    c->fail_abs = values[1];
    const char *key;
    json_t *value;
    json_object_foreach((json_t *)(uintptr_t)t, key, value) {
        if (strcmp(key, scalars[0]) == 0 || strcmp(key, scalars[1]) == 0 ||
            strcmp(key, scalars[2]) == 0)
            continue;
        json_path at = path_key(path, key);
        const char *layer = known_layer(key);
        if (!layer) {
            char known[256] = "";
            for (size_t i = 0; i < dr_compare_known_layer_count(); i++) {
                size_t used = strlen(known);
                snprintf(known + used, sizeof known - used, "%s, ",
                         dr_compare_known_layer_name(i));
            }
            return fail(ctx, &at, "unknown key (allowed: a layer: %sor silhouette_px, fail_abs, "
                                  "fail_percent)",
                        known);
        }
        if ((st = parse_layer(ctx, value, &at, layer, given[2], values[2], list)) != DR_OK)
            return st;
    }
    if (given[0]) {
        dr_limit l = {0};
        l.kind = DR_LIMIT_SILHOUETTE;
        l.max = values[0];
        st = push(ctx, list, l);
    }
    return st;
}

/* ---- cases -------------------------------------------------------------------- */

/* The directory part of path with its final '/', or "" for a bare name. */
static size_t directory_length(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? (size_t)(slash - path + 1) : 0;
}

static dr_status parse_backends(parse_ctx *ctx, const json_t *j, const json_path *path,
                                suite_case *c)
{
    char why[512];
    suite_backend_parse("gl", &c->test, why, sizeof why);
    suite_backend_parse("model", &c->reference, why, sizeof why);
    const json_t *list = json_object_get(j, "backends");
    if (!list)
        return DR_OK;
    json_path at = path_key(path, "backends");
    if (!json_is_array(list) || json_array_size(list) != 2)
        return fail(ctx, &at, "must be an array of two backend names [test, reference] (got %s%s)",
                    type_name(list), json_is_array(list) ? " of another length" : "");
    suite_backend *slots[2] = {&c->test, &c->reference};
    for (size_t i = 0; i < 2; i++) {
        json_path at_i = path_index(&at, i);
        const char *name = NULL;
        dr_status st = string_value(ctx, json_array_get(list, i), &at_i, &name);
        if (st != DR_OK)
            return st;
        if (!suite_backend_parse(name, slots[i], why, sizeof why))
            return fail(ctx, &at_i, "\"%s\": %s", name, why);
    }
    return DR_OK;
}

static dr_status parse_case(parse_ctx *ctx, const json_t *j, const json_path *path,
                            const char *suite_path, suite_case *c)
{
    static const char *const keys[] = {"name",   "scene",      "backends",    "spp",
                                       "expect", "thresholds", "description", NULL};
    dr_status st = expect_object(ctx, j, path);
    if (st == DR_OK)
        st = check_keys(ctx, j, path, keys);
    const char *name = NULL, *scene = NULL, *description = NULL, *expect = NULL;
    if (st == DR_OK)
        st = string_member(ctx, j, path, "name", 1, &name);
    if (st == DR_OK)
        st = string_member(ctx, j, path, "scene", 1, &scene);
    if (st == DR_OK)
        st = string_member(ctx, j, path, "description", 0, &description);
    if (st == DR_OK)
        st = parse_backends(ctx, j, path, c);
    if (st != DR_OK)
        return st;
    const json_t *spp = json_object_get(j, "spp");
    if (spp) {
        json_path at = path_key(path, "spp");
        if (!json_is_integer(spp))
            return fail(ctx, &at, "must be an integer (got %s)", type_name(spp));
        json_int_t n = json_integer_value(spp);
        if (n < 1 || n > MAX_SPP)
            return fail(ctx, &at, "must be in [1, %d] (got %lld)", MAX_SPP, (long long)n);
        c->spp = (uint32_t)n;
    }
    if ((st = string_member(ctx, j, path, "expect", 0, &expect)) != DR_OK)
        return st;
    json_path at_expect = path_key(path, "expect");
    if (expect && strcmp(expect, "pass") != 0 && strcmp(expect, "fail") != 0)
        return fail(ctx, &at_expect, "must be one of \"pass\", \"fail\" (got \"%s\")", expect);
    c->expect_fail = expect && strcmp(expect, "fail") == 0;

    /* NaN / Inf fails every case; the thresholds follow in the file's order. */
    limit_list list = {0};
    dr_limit nonfinite = {0};
    nonfinite.kind = DR_LIMIT_NONFINITE;
    st = push(ctx, &list, nonfinite);
    const json_t *thresholds = json_object_get(j, "thresholds");
    if (st == DR_OK && thresholds) {
        json_path at = path_key(path, "thresholds");
        st = parse_thresholds(ctx, thresholds, &at, c, &list);
    }
    c->limits = list.items;
    c->limit_count = list.count;
    if (st != DR_OK)
        return st;
    if (c->expect_fail && c->limit_count < 2)
        return fail(ctx, &at_expect, "\"fail\" needs thresholds to break (the case has none)");

    /* A relative scene path is relative to the suite's directory. */
    size_t dir = scene[0] == '/' ? 0 : directory_length(suite_path);
    size_t length = strlen(scene);
    c->name = copy_text(name);
    c->description = description ? copy_text(description) : NULL;
    c->scene_path = malloc(dir + length + 1);
    if (!c->name || !c->scene_path || (description && !c->description))
        return dr_error_set(ctx->err, DR_ERR_NOMEM, "%s: out of memory", ctx->file);
    memcpy(c->scene_path, suite_path, dir);
    memcpy(c->scene_path + dir, scene, length + 1);
    return DR_OK;
}

/* ---- the file ----------------------------------------------------------------- */

dr_status suite_parse(const char *path, const char *text, size_t length, dr_suite *suite,
                      dr_error *err)
{
    parse_ctx ctx = {path, err};
    json_error_t jerr;
    json_t *root = json_loadb(text, length, JSON_REJECT_DUPLICATES, &jerr);
    if (!root)
        return dr_error_set(err, DR_ERR_PARSE, "%s:%d:%d: %s", path, jerr.line, jerr.column,
                            jerr.text);
    static const char *const keys[] = {"format", "description", "cases", NULL};
    json_path at_root;
    snprintf(at_root.text, sizeof at_root.text, "$");
    json_path at_format = path_key(&at_root, "format");
    json_path at_cases = path_key(&at_root, "cases");
    const char *format = NULL, *description = NULL;
    dr_status st = expect_object(&ctx, root, &at_root);
    if (st == DR_OK)
        st = check_keys(&ctx, root, &at_root, keys);
    if (st == DR_OK)
        st = string_member(&ctx, root, &at_root, "format", 1, &format);
    if (st == DR_OK && strcmp(format, "dropref-suite/1") != 0)
        st = fail(&ctx, &at_format, "must be \"dropref-suite/1\" (got \"%s\")", format);
    if (st == DR_OK)
        st = string_member(&ctx, root, &at_root, "description", 0, &description);
    if (st == DR_OK && description && !(suite->description = copy_text(description)))
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    const json_t *cases = json_object_get(root, "cases");
    if (st == DR_OK && !cases)
        st = fail(&ctx, &at_root, "missing required key \"cases\"");
    if (st == DR_OK && (!json_is_array(cases) || json_array_size(cases) == 0))
        st = fail(&ctx, &at_cases, "must be a non-empty array of cases (got %s%s)",
                  type_name(cases), json_is_array(cases) ? ", empty" : "");
    if (st == DR_OK) {
        suite->cases = calloc(json_array_size(cases), sizeof *suite->cases);
        if (!suite->cases)
            st = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    for (size_t i = 0; st == DR_OK && i < json_array_size(cases); i++) {
        json_path at = path_index(&at_cases, i);
        suite->case_count = i + 1;
        st = parse_case(&ctx, json_array_get(cases, i), &at, path, &suite->cases[i]);
    }
    json_decref(root);
    return st;
}
