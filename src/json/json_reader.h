/* json_reader.h — strict, typed reading of a JSON document (jansson), shared
 * by the scene (src/scene) and suite (src/validate) parsers; not installed.
 *
 * Every error names the file, the place and what is wrong: syntax errors
 * the line and column jansson found ("scene.json:3:14: ..."), every other
 * error the JSON path of the value ("scene.json: $.objects[2].albedo[1]:
 * must be in [0, 1] (got 1.5)"). A parsed value carries no position, so
 * past the syntax the path is the place. */
#ifndef DROPREF_JSON_READER_H
#define DROPREF_JSON_READER_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "dropref/dr_error.h"

/* The document being read: its name in messages, and where errors go (err
 * may be NULL: the status is still returned). */
typedef struct jr_reader {
    const char *file;
    dr_error *err;
} jr_reader;

/* A JSON path such as "$.objects[2].albedo", built as the parser descends;
 * one too long for the buffer ends in "..." rather than being cut silently. */
enum { JR_PATH_SIZE = 256 };
typedef struct jr_path {
    char text[JR_PATH_SIZE];
} jr_path;

jr_path jr_root(void);                                   /* "$" */
/* parent.key; a key that is not an identifier as parent["key"], escaped. */
jr_path jr_key(const jr_path *parent, const char *key);
jr_path jr_index(const jr_path *parent, size_t index);   /* parent[index] */

/* "FILE: PATH: message" (path NULL: "FILE: message") into r->err; returns
 * status. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
dr_status jr_fail(const jr_reader *r, dr_status status, const jr_path *path, const char *fmt,
                  ...);
#if defined(__GNUC__)
__attribute__((format(printf, 4, 0)))
#endif
dr_status jr_vfail(const jr_reader *r, dr_status status, const jr_path *path, const char *fmt,
                   va_list ap);

/* Parses length bytes of text; duplicate keys are an error. A syntax error
 * is DR_ERR_PARSE "FILE:LINE:COLUMN: jansson's text". *out: json_decref. */
dr_status jr_parse(const jr_reader *r, const char *text, size_t length, json_t **out);

/* "an object", "a string", ... for "(got ...)" in messages. */
const char *jr_type_name(const json_t *v);
/* The shorter of %.15g / %.17g that reads back to v, for "got ..." text. */
void jr_format_double(double v, char buf[32]);
/* "a, b, c" (quoted: "\"a\", \"b\"") from a NULL-terminated list, cut to size. */
void jr_join(const char *const *words, int quoted, char *out, size_t size);

/* --- shapes ------------------------------------------------------------------ */

dr_status jr_expect_object(const jr_reader *r, const json_t *v, const jr_path *path);
/* Every key of obj must be in the NULL-terminated list allowed; an unknown
 * one is named by its path: "$.liquid.colour: unknown key (allowed: ...)". */
dr_status jr_check_keys(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *const *allowed);
/* Looks key up in obj. Missing and required: an error naming path. Missing
 * and optional: *out = NULL, DR_OK. */
dr_status jr_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                    const char *key, int required, const json_t **out);
/* v is an array of exactly n elements: else "must be an array of WHAT (got
 * a string)" or "(got an array of another length)". */
dr_status jr_expect_array(const jr_reader *r, const json_t *v, const jr_path *path, size_t n,
                          const char *what);

/* --- typed values --------------------------------------------------------------
 * The *_member getters read an optional or required member of obj. When it
 * is missing and optional, *out keeps its value (the caller's default) and
 * *present (which may be NULL) says which. Errors name the member's path. */

/* A finite JSON number (integer or real). */
dr_status jr_number(const jr_reader *r, const json_t *v, const jr_path *path, double *out);
dr_status jr_number_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                           const char *key, int required, double *out, int *present);
/* An array of exactly n finite numbers (n <= 16); out keeps its values
 * unless all n were read. */
dr_status jr_numbers_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                            const char *key, int required, size_t n, double *out,
                            int *present);
/* A JSON integer in [lo, hi] (3.0 is not one). */
dr_status jr_int_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *key, int required, long long lo, long long hi,
                        long long *out, int *present);
/* An optional true or false. */
dr_status jr_bool_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                         const char *key, int *out);
/* A non-empty string without NUL characters. */
dr_status jr_string(const jr_reader *r, const json_t *v, const jr_path *path, const char **out);
dr_status jr_string_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                           const char *key, int required, const char **out);
/* An optional 64-bit unsigned integer: a JSON integer >= 0, or a string
 * holding one in decimal or after "0x" (never octal), for values above 2^63. */
dr_status jr_u64_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                        const char *key, uint64_t *out);
/* A string that is one of the NULL-terminated names; *out = its index. */
dr_status jr_enum(const jr_reader *r, const json_t *v, const jr_path *path,
                  const char *const *names, int *out);
dr_status jr_enum_member(const jr_reader *r, const json_t *obj, const jr_path *path,
                         const char *key, int required, const char *const *names, int *out);

/* --- domains of a number already read from path ------------------------------
 * "must be > 0 (got -1)", "must be in [1, 100] (got 0.9)", ... */

dr_status jr_check_gt(const jr_reader *r, const jr_path *path, double v, double bound);
dr_status jr_check_ge(const jr_reader *r, const jr_path *path, double v, double bound);
dr_status jr_check_range(const jr_reader *r, const jr_path *path, double v, double lo,
                         double hi);
dr_status jr_check_range_open(const jr_reader *r, const jr_path *path, double v, double lo,
                              double hi);

#endif
