/* cli_json.c — the JSON output of the dropref command (jansson). */
#include "cli_json.h"

#include <math.h>
#include <stdlib.h>

static dr_status out_of_memory(const char *key, dr_error *err)
{
    return dr_error_set(err, DR_ERR_NOMEM,
                        "out of memory while writing field '%s'", key);
}

dr_status cli_json_put_new(json_t *object, const char *key, json_t *value,
                           dr_status status, dr_error *err)
{
    if (status != DR_OK) {
        json_decref(value);
        return status;
    }
    /* json_object_set_new releases `value` also when it fails. */
    if (!value || json_object_set_new(object, key, value) != 0)
        return out_of_memory(key, err);
    return DR_OK;
}

dr_status cli_json_put_real(json_t *object, const char *key, double value,
                            dr_status status, dr_error *err)
{
    if (status != DR_OK)
        return status;
    if (!isfinite(value))
        return dr_error_set(err, DR_ERR_NONFINITE,
                            "internal error: field '%s' is not finite (%g)",
                            key, value);
    return cli_json_put_new(object, key, json_real(value), status, err);
}

dr_status cli_json_put_int(json_t *object, const char *key, long long value,
                           dr_status status, dr_error *err)
{
    if (status != DR_OK)
        return status;
    return cli_json_put_new(object, key, json_integer((json_int_t)value),
                            status, err);
}

dr_status cli_json_put_bool(json_t *object, const char *key, int value,
                            dr_status status, dr_error *err)
{
    if (status != DR_OK)
        return status;
    return cli_json_put_new(object, key, json_boolean(value), status, err);
}

dr_status cli_json_put_string(json_t *object, const char *key,
                              const char *value, dr_status status,
                              dr_error *err)
{
    if (status != DR_OK)
        return status;
    return cli_json_put_new(object, key, json_string(value), status, err);
}

dr_status cli_json_put_vec3(json_t *object, const char *key, dr_vec3 value,
                            dr_status status, dr_error *err)
{
    if (status != DR_OK)
        return status;
    const double component[3] = {value.x, value.y, value.z};
    for (int i = 0; i < 3; i++)
        if (!isfinite(component[i]))
            return dr_error_set(err, DR_ERR_NONFINITE,
                                "internal error: field '%s'[%d] is not finite "
                                "(%g)",
                                key, i, component[i]);
    json_t *array = json_array();
    for (int i = 0; i < 3 && array; i++) {
        if (json_array_append_new(array, json_real(component[i])) != 0) {
            json_decref(array);
            array = NULL;
        }
    }
    return cli_json_put_new(object, key, array, status, err);
}

dr_status cli_json_append_new(json_t *array, json_t *value, dr_status status,
                              dr_error *err)
{
    if (status != DR_OK) {
        json_decref(value);
        return status;
    }
    if (!value || json_array_append_new(array, value) != 0)
        return dr_error_set(err, DR_ERR_NOMEM,
                            "out of memory while writing an array element");
    return DR_OK;
}

dr_status cli_json_print(const json_t *object, FILE *out, dr_error *err)
{
    char *text = json_dumps(object, JSON_COMPACT | JSON_REAL_PRECISION(17));
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM,
                            "out of memory while formatting the output");
    int failed = fputs(text, out) == EOF || fputc('\n', out) == EOF;
    free(text);
    failed = fflush(out) != 0 || failed || ferror(out);
    if (failed)
        return dr_error_set(err, DR_ERR_IO, "writing the output failed");
    return DR_OK;
}
