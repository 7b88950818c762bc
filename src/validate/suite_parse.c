/* suite_parse.c — the `dropref-suite/1` parser (docs/suite.md). Strict, as
 * the scene's, with the same JSON reader (json_reader.h): every error names
 * the file and the JSON path of the value
 * ("FILE: $.cases[2].thresholds.beauty.interior.max_abs: ..."). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_reader.h"
#include "suite_internal.h"

enum { MAX_SPP = 1 << 20 };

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

static dr_status push(const jr_reader *r, limit_list *list, dr_limit limit)
{
    if (list->count == list->capacity) {
        size_t capacity = list->capacity ? 2 * list->capacity : 8;
        dr_limit *grown = realloc(list->items, capacity * sizeof *grown);
        if (!grown)
            return jr_fail(r, DR_ERR_NOMEM, NULL, "out of memory");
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

/* A bound: a finite number >= 0. */
static dr_status bound(const jr_reader *r, const json_t *v, const jr_path *path, double *out)
{
    dr_status st = jr_number(r, v, path, out);
    return st != DR_OK ? st : jr_check_ge(r, path, *out, 0.0);
}

/* "<layer>": {"<mask>": {"<metric>": bound}}; with fail_percent, the first
 * metric of each layer × mask is followed by its PERCENT limit. */
static dr_status parse_layer(const jr_reader *r, const json_t *masks, const jr_path *path,
                             const char *layer, int has_fail_percent, double fail_percent,
                             limit_list *list)
{
    dr_status st = jr_expect_object(r, masks, path);
    if (st != DR_OK)
        return st;
    const char *mask_key;
    json_t *metrics;
    json_object_foreach((json_t *)(uintptr_t)masks, mask_key, metrics) {
        jr_path at = jr_key(path, mask_key);
        int mask = dr_compare_mask_find(mask_key);
        if (mask < 0) {
            const char *names[DR_COMPARE_MASK_COUNT + 1] = {NULL};
            for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
                names[m] = dr_compare_mask_name((dr_compare_mask)m);
            char allowed[128];
            jr_join(names, 0, allowed, sizeof allowed);
            return jr_fail(r, DR_ERR_INVALID, &at, "unknown mask (allowed: %s)", allowed);
        }
        if ((st = jr_expect_object(r, metrics, &at)) != DR_OK)
            return st;
        const char *metric_key;
        json_t *value;
        json_object_foreach(metrics, metric_key, value) {
            jr_path at_metric = jr_key(&at, metric_key);
            int metric = dr_limit_metric_find(metric_key);
            if (metric < 0) {
                const char *names[DR_METRIC_COUNT + 1] = {NULL};
                for (int m = 0; m < DR_METRIC_COUNT; m++)
                    names[m] = dr_limit_metric_name((dr_limit_metric)m);
                char allowed[128];
                jr_join(names, 0, allowed, sizeof allowed);
                return jr_fail(r, DR_ERR_INVALID, &at_metric, "unknown metric (allowed: %s)",
                               allowed);
            }
            dr_limit l = {0};
            l.kind = DR_LIMIT_METRIC;
            l.layer = layer;
            l.mask = (dr_compare_mask)mask;
            l.metric = (dr_limit_metric)metric;
            if ((st = bound(r, value, &at_metric, &l.max)) != DR_OK ||
                (st = push(r, list, l)) != DR_OK)
                return st;
            if (has_fail_percent && !has_percent(list, layer, l.mask)) {
                dr_limit p = {0};
                p.kind = DR_LIMIT_PERCENT;
                p.layer = layer;
                p.mask = l.mask;
                p.max = fail_percent;
                if ((st = push(r, list, p)) != DR_OK)
                    return st;
            }
        }
    }
    return st;
}

static dr_status parse_thresholds(const jr_reader *r, const json_t *t, const jr_path *path,
                                  suite_case *c, limit_list *list)
{
    dr_status st = jr_expect_object(r, t, path);
    if (st != DR_OK)
        return st;
    /* The scalars first: fail_percent applies to every layer × mask, and
     * SILHOUETTE goes last whatever the key order. */
    static const char *const scalars[] = {"silhouette_px", "fail_abs", "fail_percent"};
    double values[3] = {0.0, 0.0, 0.0};
    int given[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        jr_path at = jr_key(path, scalars[i]);
        if ((st = jr_number_member(r, t, path, scalars[i], 0, &values[i], &given[i])) != DR_OK)
            return st;
        if (given[i] && (st = i == 2 ? jr_check_range(r, &at, values[i], 0.0, 100.0)
                                     : jr_check_ge(r, &at, values[i], 0.0)) != DR_OK)
            return st;
    }
    if (given[1] != given[2])
        return jr_fail(r, DR_ERR_INVALID, path,
                       "fail_abs and fail_percent go together (give both or neither)");
    c->fail_abs = values[1];
    const char *key;
    json_t *value;
    json_object_foreach((json_t *)(uintptr_t)t, key, value) {
        if (strcmp(key, scalars[0]) == 0 || strcmp(key, scalars[1]) == 0 ||
            strcmp(key, scalars[2]) == 0)
            continue;
        jr_path at = jr_key(path, key);
        const char *layer = known_layer(key);
        if (!layer) {
            char known[256] = "";
            for (size_t i = 0; i < dr_compare_known_layer_count(); i++) {
                size_t used = strlen(known);
                snprintf(known + used, sizeof known - used, "%s, ",
                         dr_compare_known_layer_name(i));
            }
            return jr_fail(r, DR_ERR_INVALID, &at,
                           "unknown key (allowed: a layer: %sor silhouette_px, fail_abs, "
                           "fail_percent)",
                           known);
        }
        if ((st = parse_layer(r, value, &at, layer, given[2], values[2], list)) != DR_OK)
            return st;
    }
    if (given[0]) {
        dr_limit l = {0};
        l.kind = DR_LIMIT_SILHOUETTE;
        l.max = values[0];
        st = push(r, list, l);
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

static dr_status parse_backends(const jr_reader *r, const json_t *j, const jr_path *path,
                                suite_case *c)
{
    char why[512];
    suite_backend_parse("gl", &c->test, why, sizeof why);
    suite_backend_parse("model", &c->reference, why, sizeof why);
    const json_t *list = json_object_get(j, "backends");
    if (!list)
        return DR_OK;
    jr_path at = jr_key(path, "backends");
    dr_status st = jr_expect_array(r, list, &at, 2, "two backend names [test, reference]");
    if (st != DR_OK)
        return st;
    suite_backend *slots[2] = {&c->test, &c->reference};
    for (size_t i = 0; i < 2; i++) {
        jr_path at_i = jr_index(&at, i);
        const char *name = NULL;
        if ((st = jr_string(r, json_array_get(list, i), &at_i, &name)) != DR_OK)
            return st;
        if (!suite_backend_parse(name, slots[i], why, sizeof why))
            return jr_fail(r, DR_ERR_INVALID, &at_i, "\"%s\": %s", name, why);
    }
    return DR_OK;
}

static dr_status parse_case(const jr_reader *r, const json_t *j, const jr_path *path,
                            const char *suite_path, suite_case *c)
{
    static const char *const keys[] = {"name",   "scene",      "backends",    "spp",
                                       "expect", "thresholds", "description", NULL};
    static const char *const expectations[] = {"pass", "fail", NULL};
    dr_status st = jr_expect_object(r, j, path);
    if (st == DR_OK)
        st = jr_check_keys(r, j, path, keys);
    const char *name = NULL, *scene = NULL, *description = NULL;
    if (st == DR_OK)
        st = jr_string_member(r, j, path, "name", 1, &name);
    if (st == DR_OK)
        st = jr_string_member(r, j, path, "scene", 1, &scene);
    if (st == DR_OK)
        st = jr_string_member(r, j, path, "description", 0, &description);
    if (st == DR_OK)
        st = parse_backends(r, j, path, c);
    long long spp = 0;
    int has_spp = 0, expect = 0;
    if (st == DR_OK)
        st = jr_int_member(r, j, path, "spp", 0, 1, MAX_SPP, &spp, &has_spp);
    if (st == DR_OK)
        st = jr_enum_member(r, j, path, "expect", 0, expectations, &expect);
    if (st != DR_OK)
        return st;
    c->spp = has_spp ? (uint32_t)spp : 0;
    c->expect_fail = expect == 1;

    /* NaN / Inf fails every case; the thresholds follow in the file's order. */
    limit_list list = {0};
    dr_limit nonfinite = {0};
    nonfinite.kind = DR_LIMIT_NONFINITE;
    st = push(r, &list, nonfinite);
    const json_t *thresholds = json_object_get(j, "thresholds");
    if (st == DR_OK && thresholds) {
        jr_path at = jr_key(path, "thresholds");
        st = parse_thresholds(r, thresholds, &at, c, &list);
    }
    c->limits = list.items;
    c->limit_count = list.count;
    if (st != DR_OK)
        return st;
    jr_path at_expect = jr_key(path, "expect");
    if (c->expect_fail && c->limit_count < 2)
        return jr_fail(r, DR_ERR_INVALID, &at_expect,
                       "\"fail\" needs thresholds to break (the case has none)");

    /* A relative scene path is relative to the suite's directory. */
    size_t dir = scene[0] == '/' ? 0 : directory_length(suite_path);
    size_t length = strlen(scene);
    c->name = copy_text(name);
    c->description = description ? copy_text(description) : NULL;
    c->scene_path = malloc(dir + length + 1);
    if (!c->name || !c->scene_path || (description && !c->description))
        return jr_fail(r, DR_ERR_NOMEM, NULL, "out of memory");
    memcpy(c->scene_path, suite_path, dir);
    memcpy(c->scene_path + dir, scene, length + 1);
    return DR_OK;
}

/* ---- the file ----------------------------------------------------------------- */

dr_status suite_parse(const char *path, const char *text, size_t length, dr_suite *suite,
                      dr_error *err)
{
    const jr_reader r = {path, err};
    json_t *root;
    dr_status st = jr_parse(&r, text, length, &root);
    if (st != DR_OK)
        return st;
    static const char *const keys[] = {"format", "description", "cases", NULL};
    jr_path at_root = jr_root();
    jr_path at_format = jr_key(&at_root, "format");
    jr_path at_cases = jr_key(&at_root, "cases");
    const char *format = NULL, *description = NULL;
    const json_t *cases = NULL;
    st = jr_expect_object(&r, root, &at_root);
    if (st == DR_OK)
        st = jr_check_keys(&r, root, &at_root, keys);
    if (st == DR_OK)
        st = jr_string_member(&r, root, &at_root, "format", 1, &format);
    if (st == DR_OK && strcmp(format, "dropref-suite/1") != 0)
        st = jr_fail(&r, DR_ERR_INVALID, &at_format, "must be \"dropref-suite/1\" (got \"%s\")",
                     format);
    if (st == DR_OK)
        st = jr_string_member(&r, root, &at_root, "description", 0, &description);
    if (st == DR_OK && description && !(suite->description = copy_text(description)))
        st = jr_fail(&r, DR_ERR_NOMEM, NULL, "out of memory");
    if (st == DR_OK)
        st = jr_member(&r, root, &at_root, "cases", 1, &cases);
    if (st == DR_OK && (!json_is_array(cases) || json_array_size(cases) == 0))
        st = jr_fail(&r, DR_ERR_INVALID, &at_cases,
                     "must be a non-empty array of cases (got %s%s)", jr_type_name(cases),
                     json_is_array(cases) ? ", empty" : "");
    if (st == DR_OK) {
        suite->cases = calloc(json_array_size(cases), sizeof *suite->cases);
        if (!suite->cases)
            st = jr_fail(&r, DR_ERR_NOMEM, NULL, "out of memory");
    }
    for (size_t i = 0; st == DR_OK && i < json_array_size(cases); i++) {
        jr_path at = jr_index(&at_cases, i);
        suite->case_count = i + 1;
        st = parse_case(&r, json_array_get(cases, i), &at, path, &suite->cases[i]);
    }
    json_decref(root);
    return st;
}
