/* cli_optics_run.h — what the `dropref optics` tests (test_cli_optics_*.c)
 * share: running the executable with an argument list (stdout and stderr
 * into temporary files), and holding its JSON output to the C API.
 *
 * A case that must succeed exits 0 with nothing on stderr and exactly one
 * JSON object on one line; every field is compared with the value the C API
 * returns in this process for the same inputs: reals printed with 17
 * significant digits read back as the same double, so the comparison is
 * bitwise. The test counts the fields compared and those that differ
 * (cli_optics_fields_report). The normalisation of user vectors is written
 * out here again from the documented rule (each component divided by
 * sqrt(x*x + y*y + z*z)).
 */
#ifndef DROPREF_TEST_CLI_OPTICS_RUN_H
#define DROPREF_TEST_CLI_OPTICS_RUN_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "dropref/dr_optics.h"
#include "harness.h"

static const char *dropref_path;

/* ---- running the command ------------------------------------------------ */

enum { MAX_ARGS = 40, ARG_SIZE = 128 };

typedef struct arglist {
    int count;
    char text[MAX_ARGS][ARG_SIZE];
} arglist;

static inline void arg(arglist *a, const char *word)
{
    if (a->count >= MAX_ARGS) {
        fprintf(stderr, "test_cli_optics: too many arguments\n");
        exit(EXIT_FAILURE);
    }
    snprintf(a->text[a->count++], ARG_SIZE, "%s", word);
}

/* Appends the words up to a NULL. */
static inline void args(arglist *a, ...)
{
    va_list ap;
    va_start(ap, a);
    for (const char *word = va_arg(ap, const char *); word;
         word = va_arg(ap, const char *))
        arg(a, word);
    va_end(ap);
}

/* Appends "option value" and returns the double the command will parse. */
static inline double arg_real(arglist *a, const char *option, double value)
{
    char text[64];
    snprintf(text, sizeof text, "%.17g", value);
    arg(a, option);
    arg(a, text);
    return strtod(text, NULL);
}

static inline int arg_int(arglist *a, const char *option, int value)
{
    char text[32];
    snprintf(text, sizeof text, "%d", value);
    arg(a, option);
    arg(a, text);
    return value;
}

static inline dr_vec3 arg_vec(arglist *a, const char *option, dr_vec3 v)
{
    char text[ARG_SIZE];
    snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
    arg(a, option);
    arg(a, text);
    char *end = NULL;
    dr_vec3 parsed;
    parsed.x = strtod(text, &end);
    parsed.y = strtod(end + 1, &end);
    parsed.z = strtod(end + 1, &end);
    return parsed;
}

/* The documented normalisation of a user-supplied direction. */
static inline dr_vec3 normalised(dr_vec3 v)
{
    double length = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 u = {v.x / length, v.y / length, v.z / length};
    return u;
}

static inline dr_vec3 arg_direction(arglist *a, const char *option, dr_vec3 v)
{
    return normalised(arg_vec(a, option, v));
}

typedef struct run_result {
    int exit_code; /* -1 when it did not exit normally */
    char *out, *err;
    size_t out_length, err_length;
} run_result;

static inline char *slurp(FILE *file, size_t *length)
{
    fflush(file);
    long size = ftell(file);
    rewind(file);
    char *text = malloc((size_t)(size > 0 ? size : 0) + 1);
    if (!text)
        exit(EXIT_FAILURE);
    *length = fread(text, 1, (size_t)(size > 0 ? size : 0), file);
    text[*length] = '\0';
    fclose(file);
    return text;
}

static inline void describe(const arglist *a, char *text, size_t size)
{
    size_t used = (size_t)snprintf(text, size, "dropref");
    for (int i = 0; i < a->count && used < size; i++)
        used += (size_t)snprintf(text + used, size - used, " %s", a->text[i]);
}

/* Runs dropref with the arguments; stdout and stderr go to temporary files
 * (no pipe can fill up and block the child). */
static inline run_result run_dropref(arglist *a)
{
    run_result r = {-1, NULL, NULL, 0, 0};
    FILE *out = tmpfile(), *err = tmpfile();
    if (!out || !err) {
        perror("tmpfile");
        exit(EXIT_FAILURE);
    }
    char exe[4096];
    snprintf(exe, sizeof exe, "%s", dropref_path);
    char *argv[MAX_ARGS + 2];
    argv[0] = exe;
    for (int i = 0; i < a->count; i++)
        argv[i + 1] = a->text[i];
    argv[a->count + 1] = NULL;

    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        exit(EXIT_FAILURE);
    }
    if (pid == 0) {
        if (dup2(fileno(out), STDOUT_FILENO) < 0 ||
            dup2(fileno(err), STDERR_FILENO) < 0)
            _exit(126);
        execv(exe, argv);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) == pid && WIFEXITED(status))
        r.exit_code = WEXITSTATUS(status);
    r.out = slurp(out, &r.out_length);
    r.err = slurp(err, &r.err_length);
    return r;
}

static inline void release(run_result *r)
{
    free(r->out);
    free(r->err);
}

/* ---- checking the JSON -------------------------------------------------- */

static int fields_compared, fields_differing;

/* Runs a case that must succeed; returns its object (caller decrefs) or
 * NULL after recording why not. */
static inline json_t *run_json(arglist *a)
{
    char line[2048];
    describe(a, line, sizeof line);
    run_result r = run_dropref(a);
    json_t *root = NULL;
    int ok = th_check(r.exit_code == 0, "%s: exit %d (stderr: %s)", line,
                      r.exit_code, r.err);
    ok = ok && th_check(r.err_length == 0, "%s: stderr not empty: %s", line,
                        r.err);
    /* One line: the object, then exactly one '\n' at the very end. */
    ok = ok && th_check(r.out_length > 0 && r.out[r.out_length - 1] == '\n' &&
                            memchr(r.out, '\n', r.out_length - 1) == NULL,
                        "%s: stdout is not one line: '%s'", line, r.out);
    if (ok) {
        json_error_t error;
        /* Flags 0: text after the first value is an error, so this also
         * proves exactly one value was printed. */
        root = json_loadb(r.out, r.out_length, 0, &error);
        if (!th_check(root != NULL, "%s: not one JSON value (%d:%d %s): %s",
                      line, error.line, error.column, error.text, r.out))
            root = NULL;
        else if (!th_check(json_is_object(root), "%s: not an object: %s",
                           line, r.out)) {
            json_decref(root);
            root = NULL;
        }
    }
    release(&r);
    return root;
}

static inline int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static inline void check_real_value(const char *where, const char *key,
                                    const json_t *value, double expected)
{
    fields_compared++;
    int ok = json_is_real(value) &&
             same_double(json_real_value(value), expected);
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s = %.17g (%s), API %.17g", where, key,
             json_is_number(value) ? json_number_value(value) : (double)NAN,
             json_is_real(value) ? "real" : "not a JSON real", expected);
}

static inline void check_real(const char *where, const json_t *object,
                              const char *key, double expected)
{
    check_real_value(where, key, json_object_get(object, key), expected);
}

static inline void check_int(const char *where, const json_t *object,
                             const char *key, long long expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_integer(value) && json_integer_value(value) == expected;
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s %lld, API %lld", where, key,
             json_is_integer(value) ? "integer" : "not a JSON integer",
             json_is_integer(value) ? (long long)json_integer_value(value) : 0,
             expected);
}

static inline void check_bool(const char *where, const json_t *object,
                              const char *key, int expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_boolean(value) && json_is_true(value) == (expected != 0);
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s, API %s", where, key,
             !json_is_boolean(value) ? "not a JSON boolean"
             : json_is_true(value)   ? "true"
                                     : "false",
             expected ? "true" : "false");
}

static inline void check_string(const char *where, const json_t *object,
                                const char *key, const char *expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_string(value) && strcmp(json_string_value(value),
                                             expected) == 0;
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s, API \"%s\"", where, key,
             json_is_string(value) ? json_string_value(value)
                                   : "not a JSON string",
             expected);
}

static inline void check_vec3(const char *where, const json_t *object,
                              const char *key, dr_vec3 expected)
{
    const json_t *value = json_object_get(object, key);
    if (!th_check(json_is_array(value) && json_array_size(value) == 3,
                  "%s: field %s is not an array of 3", where, key)) {
        fields_compared++;
        fields_differing++;
        return;
    }
    const double component[3] = {expected.x, expected.y, expected.z};
    for (size_t i = 0; i < 3; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s[%zu]", key, i);
        check_real_value(where, name, json_array_get(value, i),
                         component[i]);
    }
}

static inline void check_size(const char *where, const json_t *object, size_t size)
{
    th_check(json_object_size(object) == size,
             "%s: %zu fields, expected exactly %zu", where,
             json_object_size(object), size);
}

/* The totals of the JSON comparison: no field may differ, and at least
 * `at_least` fields must have been compared (a floor that catches a test
 * whose cases stopped running). */
static inline void cli_optics_fields_report(int at_least)
{
    printf("JSON fields compared with the C API: %d\n", fields_compared);
    th_measure_le("JSON fields not bitwise equal to the C API",
                  fields_differing, 0.0);
    th_check(fields_compared > at_least, "compared %d fields, expected > %d",
             fields_compared, at_least);
}

#endif
