/* stats_json.c — dr_stats as one JSON object nested by group (jansson). */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_atomic_file.h"
#include "dropref/dr_stats.h"

static json_t *number_value(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* Integers that a double holds exactly print as JSON integers. */
static json_t *numeric(double v)
{
    if (isfinite(v) && v == floor(v) && fabs(v) < 9007199254740992.0)
        return json_integer((json_int_t)v);
    return number_value(v);
}

static json_t *build(const dr_stats *s)
{
    json_t *root = json_object();
    for (size_t i = 0; root && i < dr_stats_count(s); i++) {
        const char *key = dr_stats_key(s, i);
        const char *dot = strchr(key, '.');
        char group[64];
        size_t g = (size_t)(dot - key);
        memcpy(group, key, g);
        group[g] = '\0';
        json_t *obj = json_object_get(root, group);
        if (!obj) {
            obj = json_object();
            if (!obj || json_object_set_new(root, group, obj) != 0)
                goto fail;
        }
        json_t *value = NULL;
        switch (dr_stats_kind_of(s, i)) {
        case DR_STAT_NUMBER: value = numeric(dr_stats_number_or(s, key, NAN)); break;
        case DR_STAT_NUMBERS: {
            const double *v;
            size_t n = dr_stats_numbers(s, key, &v);
            value = json_array();
            for (size_t k = 0; value && k < n; k++)
                if (json_array_append_new(value, numeric(v[k])) != 0)
                    goto fail_value;
            break;
        }
        default: value = json_string(dr_stats_text(s, key)); break;
        }
        if (!value || json_object_set_new(obj, dot + 1, value) != 0)
            goto fail;
        continue;
    fail_value:
        json_decref(value);
        goto fail;
    }
    return root;
fail:
    json_decref(root);
    return NULL;
}

char *dr_stats_to_json(const dr_stats *s)
{
    json_t *root = build(s);
    char *text = root ? json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(root);
    return text;
}

dr_status dr_stats_write_json(const dr_stats *s, const char *path, dr_error *err)
{
    char *text = dr_stats_to_json(s);
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory formatting the statistics", path);
    dr_atomic_file f;
    dr_status st = dr_atomic_begin(path, &f, err);
    if (st == DR_OK) {
        st = dr_atomic_write_all(&f, text, strlen(text), err);
        if (st == DR_OK)
            st = dr_atomic_write_all(&f, "\n", 1, err);
        if (st == DR_OK)
            st = dr_atomic_commit(&f, err);
        else
            dr_atomic_abort(&f);
    }
    free(text);
    return st;
}
