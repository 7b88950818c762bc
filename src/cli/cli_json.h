/* cli_json.h — building and printing the one JSON object a command outputs.
 *
 * Reals are printed with 17 significant digits (JSON_REAL_PRECISION(17)),
 * so a reader's strtod gets back the very double the API returned; integers
 * and booleans keep their JSON types.
 *
 * The cli_json_put_* functions thread a status: each does nothing and
 * returns `status` unchanged when it is already a failure, so a command
 * writes a run of puts and checks once at the end. They fail on a value
 * jansson cannot represent (a non-finite real, DR_ERR_NONFINITE: the API
 * promised a finite one, so that is an internal error worth reporting) and
 * on lack of memory.
 */
#ifndef DROPREF_CLI_JSON_H
#define DROPREF_CLI_JSON_H

#include <stdio.h>

#include <jansson.h>

#include "dropref/dr_error.h"
#include "dropref/dr_types.h"

dr_status cli_json_put_real(json_t *object, const char *key, double value,
                            dr_status status, dr_error *err);
dr_status cli_json_put_int(json_t *object, const char *key, long long value,
                           dr_status status, dr_error *err);
dr_status cli_json_put_bool(json_t *object, const char *key, int value,
                            dr_status status, dr_error *err);
dr_status cli_json_put_string(json_t *object, const char *key,
                              const char *value, dr_status status,
                              dr_error *err);
/* [x, y, z] */
dr_status cli_json_put_vec3(json_t *object, const char *key, dr_vec3 value,
                            dr_status status, dr_error *err);
/* Takes ownership of `value` (a fresh array or object; NULL counts as out of
 * memory) in every case. */
dr_status cli_json_put_new(json_t *object, const char *key, json_t *value,
                           dr_status status, dr_error *err);
/* Appends, taking ownership of `value` in every case. */
dr_status cli_json_append_new(json_t *array, json_t *value, dr_status status,
                              dr_error *err);

/* Writes `object` on one line followed by '\n' and flushes; fails with
 * DR_ERR_IO when the stream reports an error. */
dr_status cli_json_print(const json_t *object, FILE *out, dr_error *err);

#endif
