/* suite.c — loading a suite file and reading its cases (dr_suite.h); the
 * parsing itself is suite_parse.c. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "suite_internal.h"

/* The whole file in a malloc'ed buffer; errors say it cannot be read and
 * why. */
static dr_status read_file(const char *path, char **text, size_t *length, dr_error *err)
{
    *text = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return dr_error_set(err, DR_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    struct stat st;
    int stat_failed = fstat(fileno(f), &st) != 0;
    if (stat_failed || !S_ISREG(st.st_mode)) {
        const char *why = stat_failed           ? strerror(errno)
                          : S_ISDIR(st.st_mode) ? strerror(EISDIR)
                                                : "not a regular file";
        dr_error_set(err, DR_ERR_IO, "%s: cannot read: %s", path, why);
        fclose(f);
        return DR_ERR_IO;
    }
    size_t n = (size_t)st.st_size;
    char *buffer = malloc(n + 1);
    if (!buffer) {
        fclose(f);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for %zu bytes", path, n);
    }
    size_t got = fread(buffer, 1, n, f);
    int e = ferror(f) ? errno : 0;
    fclose(f);
    if (got != n) {
        free(buffer);
        return dr_error_set(err, DR_ERR_IO, "%s: cannot read: %s", path,
                            e ? strerror(e) : "the file shrank while it was read");
    }
    buffer[n] = '\0';
    *text = buffer;
    *length = n;
    return DR_OK;
}

dr_status dr_suite_load(const char *path, dr_suite **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_load: out is NULL");
    *out = NULL;
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_load: no path");
    char *text = NULL;
    size_t length = 0;
    dr_status st = read_file(path, &text, &length, err);
    if (st != DR_OK)
        return st;
    dr_suite *suite = calloc(1, sizeof *suite);
    size_t n = strlen(path) + 1;
    if (suite && (suite->path = malloc(n)) != NULL)
        memcpy(suite->path, path, n);
    if (!suite || !suite->path)
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    else
        st = suite_parse(path, text, length, suite, err);
    free(text);
    if (st != DR_OK) {
        dr_suite_destroy(suite);
        return st;
    }
    *out = suite;
    return DR_OK;
}

void dr_suite_destroy(dr_suite *suite)
{
    if (!suite)
        return;
    for (size_t i = 0; suite->cases && i < suite->case_count; i++) {
        free(suite->cases[i].name);
        free(suite->cases[i].description);
        free(suite->cases[i].scene_path);
        free(suite->cases[i].limits);
    }
    free(suite->cases);
    free(suite->path);
    free(suite->description);
    free(suite);
}

const char *dr_suite_path(const dr_suite *suite) { return suite->path; }

const char *dr_suite_description(const dr_suite *suite) { return suite->description; }

size_t dr_suite_case_count(const dr_suite *suite) { return suite->case_count; }

static const suite_case *case_at(const dr_suite *suite, size_t index)
{
    return suite && index < suite->case_count ? &suite->cases[index] : NULL;
}

const char *dr_suite_case_name(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->name : NULL;
}

const char *dr_suite_case_description(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->description : NULL;
}

const char *dr_suite_case_scene(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->scene_path : NULL;
}

const char *dr_suite_case_test_backend(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->test.name : NULL;
}

const char *dr_suite_case_reference_backend(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->reference.name : NULL;
}

uint32_t dr_suite_case_spp(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->spp : 0;
}

int dr_suite_case_expect_fail(const dr_suite *suite, size_t index)
{
    const suite_case *c = case_at(suite, index);
    return c ? c->expect_fail : 0;
}

const dr_limit *dr_suite_case_limits(const dr_suite *suite, size_t index, size_t *count,
                                     double *fail_abs)
{
    const suite_case *c = case_at(suite, index);
    if (count)
        *count = c ? c->limit_count : 0;
    if (fail_abs)
        *fail_abs = c ? c->fail_abs : 0.0;
    return c ? c->limits : NULL;
}
