/* test_json_reader.c — the JSON reader the scene and suite parsers share
 * (src/json/json_reader.h): the JSON path of every value (keys that are not
 * identifiers quoted and escaped, long paths cut visibly), the exact
 * message of each typed getter and domain check, syntax errors located by
 * line and column, and an absent dr_error. Every expected message is
 * written out here by hand. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "json_reader.h"

static dr_error err;
static const jr_reader reader = {"f.json", &err};

/* Parses text (which must be valid JSON). */
static json_t *doc(const char *text)
{
    json_t *v = NULL;
    if (jr_parse(&reader, text, strlen(text), &v) != DR_OK) {
        printf("FAIL: test JSON does not parse: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return v;
}

/* st must be status and the message exactly "f.json: " + want. */
static void expect_error(const char *what, dr_status st, dr_status status, const char *want)
{
    char full[600];
    snprintf(full, sizeof full, "f.json: %s", want);
    th_check(st == status && strcmp(err.message, full) == 0,
             "%s: status %d (want %d)\n  got:  %s\n  want: %s", what, (int)st, (int)status,
             err.message, full);
}

static void test_paths(void)
{
    jr_path root = jr_root();
    jr_path a = jr_key(&root, "objects");
    jr_path b = jr_index(&a, 12);
    jr_path c = jr_key(&b, "albedo_2");
    th_check(strcmp(c.text, "$.objects[12].albedo_2") == 0, "identifier path: %s", c.text);
    jr_path d = jr_key(&root, "e-vironment");
    th_check(strcmp(d.text, "$[\"e-vironment\"]") == 0, "non-identifier key: %s", d.text);
    jr_path e = jr_key(&root, "2d");
    th_check(strcmp(e.text, "$[\"2d\"]") == 0, "key starting with a digit: %s", e.text);
    jr_path f = jr_key(&root, "q\"b\\");
    th_check(strcmp(f.text, "$[\"q\\\"b\\\\\"]") == 0, "quote and backslash escaped: %s", f.text);
    jr_path g = jr_key(&root, "a\001b\177");
    th_check(strcmp(g.text, "$[\"a\\u0001b\\u007f\"]") == 0, "control bytes escaped: %s", g.text);
    jr_path h = jr_key(&root, "");
    th_check(strcmp(h.text, "$[\"\"]") == 0, "empty key: %s", h.text);

    /* A key longer than the path: cut, and ending in "..." to say so. */
    char longkey[400];
    memset(longkey, 'x', sizeof longkey - 1);
    longkey[sizeof longkey - 1] = '\0';
    longkey[0] = '-'; /* not an identifier: the quoted form */
    jr_path l = jr_key(&root, longkey);
    size_t n = strlen(l.text);
    th_check(n < JR_PATH_SIZE && n > JR_PATH_SIZE - 16 && strcmp(l.text + n - 3, "...") == 0 &&
                 strncmp(l.text, "$[\"-xxx", 7) == 0,
             "long quoted key cut with ...: %zu chars, %.12s...%s", n, l.text, l.text + n - 6);
    /* So is a path that grows past its buffer. */
    jr_path deep = root;
    for (int i = 0; i < 100; i++)
        deep = jr_key(&deep, "level");
    n = strlen(deep.text);
    th_check(n == JR_PATH_SIZE - 1 && strcmp(deep.text + n - 3, "...") == 0,
             "deep path: %zu chars, ends \"%s\"", n, deep.text + n - 8);
}

static void test_parse(void)
{
    json_t *v = NULL;
    dr_status st = jr_parse(&reader, "{\"a\": 1,\n \"a\": 2}", 17, &v);
    th_check(st == DR_ERR_PARSE && v == NULL &&
                 strncmp(err.message, "f.json:2:", 9) == 0 &&
                 strstr(err.message, "duplicate object key") != NULL,
             "duplicate key: line 2: %s", err.message);
    st = jr_parse(&reader, "[1,\n\n  x]", 9, &v);
    th_check(st == DR_ERR_PARSE && strncmp(err.message, "f.json:3:", 9) == 0,
             "syntax error on line 3: %s", err.message);
    st = jr_parse(&reader, "", 0, &v);
    th_check(st == DR_ERR_PARSE && strncmp(err.message, "f.json:1:0:", 11) == 0,
             "empty text: %s", err.message);
    /* Only length bytes are read. */
    st = jr_parse(&reader, "{}garbage", 2, &v);
    th_check(st == DR_OK && json_is_object(v), "length bounds the text: %s", err.message);
    json_decref(v);
}

static void test_shapes(void)
{
    jr_path root = jr_root();
    json_t *v = doc("{\"n\": 1, \"colour\": [1, 2], \"s\": \"x\"}");
    static const char *const allowed[] = {"n", "s", NULL};
    expect_error("unknown key", jr_check_keys(&reader, v, &root, allowed), DR_ERR_INVALID,
                 "$.colour: unknown key (allowed: n, s)");
    static const char *const all[] = {"n", "s", "colour", NULL};
    th_check(jr_check_keys(&reader, v, &root, all) == DR_OK, "known keys pass");
    const json_t *m = NULL;
    expect_error("missing key", jr_member(&reader, v, &root, "light", 1, &m), DR_ERR_INVALID,
                 "$: missing required key \"light\"");
    th_check(jr_member(&reader, v, &root, "light", 0, &m) == DR_OK && m == NULL,
             "missing optional key: NULL");
    jr_path pc = jr_key(&root, "colour");
    expect_error("array length", jr_expect_array(&reader, json_object_get(v, "colour"), &pc, 3,
                                                 "3 numbers"),
                 DR_ERR_INVALID, "$.colour: must be an array of 3 numbers (got an array of "
                                 "another length)");
    jr_path ps = jr_key(&root, "s");
    expect_error("not an array", jr_expect_array(&reader, json_object_get(v, "s"), &ps, 3,
                                                 "3 numbers"),
                 DR_ERR_INVALID, "$.s: must be an array of 3 numbers (got a string)");
    expect_error("not an object", jr_expect_object(&reader, json_object_get(v, "colour"), &pc),
                 DR_ERR_INVALID, "$.colour: must be an object (got an array)");
    json_decref(v);
}

static void test_numbers(void)
{
    jr_path root = jr_root();
    json_t *v = doc("{\"i\": 3, \"r\": 2.5, \"s\": \"1\", \"v\": [1, \"2\", 3], \"w\": [4, 5.5, 6],"
                    " \"f\": 3.0, \"big\": 70000}");
    double x = -1.0;
    int present = -1;
    th_check(jr_number_member(&reader, v, &root, "i", 1, &x, &present) == DR_OK && x == 3.0 &&
                 present == 1,
             "integer as number: %g", x);
    th_check(jr_number_member(&reader, v, &root, "r", 1, &x, NULL) == DR_OK && x == 2.5,
             "real: %g", x);
    x = 7.0;
    th_check(jr_number_member(&reader, v, &root, "none", 0, &x, &present) == DR_OK && x == 7.0 &&
                 present == 0,
             "missing optional number keeps the default: %g", x);
    expect_error("string as number", jr_number_member(&reader, v, &root, "s", 1, &x, NULL),
                 DR_ERR_INVALID, "$.s: must be a number (got a string)");

    double t[3] = {9, 9, 9};
    expect_error("bad element", jr_numbers_member(&reader, v, &root, "v", 1, 3, t, NULL),
                 DR_ERR_INVALID, "$.v[1]: must be a number (got a string)");
    th_check(t[0] == 9 && t[1] == 9 && t[2] == 9, "a failed array leaves out unchanged");
    th_check(jr_numbers_member(&reader, v, &root, "w", 1, 3, t, NULL) == DR_OK && t[0] == 4 &&
                 t[1] == 5.5 && t[2] == 6,
             "array of 3: %g %g %g", t[0], t[1], t[2]);
    expect_error("array of 2 wanted", jr_numbers_member(&reader, v, &root, "w", 1, 2, t, NULL),
                 DR_ERR_INVALID,
                 "$.w: must be an array of 2 numbers (got an array of another length)");

    long long n = 0;
    expect_error("3.0 is not an integer",
                 jr_int_member(&reader, v, &root, "f", 1, 0, 10, &n, NULL), DR_ERR_INVALID,
                 "$.f: must be an integer (got a number)");
    expect_error("integer range", jr_int_member(&reader, v, &root, "big", 1, 1, 65536, &n, NULL),
                 DR_ERR_INVALID, "$.big: must be in [1, 65536] (got 70000)");
    th_check(jr_int_member(&reader, v, &root, "i", 1, 3, 3, &n, &present) == DR_OK && n == 3,
             "integer at both ends of its range: %lld", n);
    json_decref(v);
}

static void test_domains(void)
{
    jr_path p = jr_key(&(jr_path){"$"}, "x");
    expect_error("gt", jr_check_gt(&reader, &p, 0.0, 0.0), DR_ERR_INVALID,
                 "$.x: must be > 0 (got 0)");
    th_check(jr_check_gt(&reader, &p, 1e-300, 0.0) == DR_OK, "gt passes just above");
    expect_error("ge", jr_check_ge(&reader, &p, -0.5, 0.0), DR_ERR_INVALID,
                 "$.x: must be >= 0 (got -0.5)");
    th_check(jr_check_ge(&reader, &p, 0.0, 0.0) == DR_OK, "ge passes at the bound");
    /* %.15g when it reads back, %.17g when it would hide the value. */
    expect_error("range, 17 digits", jr_check_range(&reader, &p, 0.1 + 0.2, 0.0, 0.3),
                 DR_ERR_INVALID, "$.x: must be in [0, 0.3] (got 0.30000000000000004)");
    expect_error("range", jr_check_range(&reader, &p, 1.7e308, 1.0, 100.0), DR_ERR_INVALID,
                 "$.x: must be in [1, 100] (got 1.7e+308)");
    th_check(jr_check_range(&reader, &p, 100.0, 1.0, 100.0) == DR_OK, "range is closed");
    expect_error("open range", jr_check_range_open(&reader, &p, 1.0, 0.0, 1.0), DR_ERR_INVALID,
                 "$.x: must be in (0, 1) (got 1)");
    th_check(jr_check_range_open(&reader, &p, 0.5, 0.0, 1.0) == DR_OK, "open range inside");
    expect_error("NaN fails every domain", jr_check_ge(&reader, &p, NAN, 0.0), DR_ERR_INVALID,
                 "$.x: must be >= 0 (got nan)");
}

static void test_strings(void)
{
    jr_path root = jr_root();
    json_t *v = doc("{\"s\": \"ok\", \"e\": \"\", \"b\": true, \"nb\": 1,"
                    " \"k\": \"impostor\", \"bad\": \"spheres\"}");
    /* jr_parse refuses \u0000; a document built otherwise may hold one. */
    json_object_set_new(v, "z", json_stringn("a\0b", 3));
    const char *s = NULL;
    th_check(jr_string_member(&reader, v, &root, "s", 1, &s) == DR_OK && strcmp(s, "ok") == 0,
             "string");
    expect_error("empty string", jr_string_member(&reader, v, &root, "e", 1, &s), DR_ERR_INVALID,
                 "$.e: must not be empty");
    expect_error("NUL in string", jr_string_member(&reader, v, &root, "z", 1, &s),
                 DR_ERR_INVALID, "$.z: must not contain NUL characters");
    int flag = 0;
    th_check(jr_bool_member(&reader, v, &root, "b", &flag) == DR_OK && flag == 1, "bool");
    expect_error("not a bool", jr_bool_member(&reader, v, &root, "nb", &flag), DR_ERR_INVALID,
                 "$.nb: must be true or false (got an integer)");
    static const char *const kinds[] = {"tessellation", "impostor", NULL};
    int k = -1;
    th_check(jr_enum_member(&reader, v, &root, "k", 1, kinds, &k) == DR_OK && k == 1,
             "enum index: %d", k);
    expect_error("enum", jr_enum_member(&reader, v, &root, "bad", 1, kinds, &k), DR_ERR_INVALID,
                 "$.bad: must be one of \"tessellation\", \"impostor\" (got \"spheres\")");
    json_decref(v);
}

static void test_u64(void)
{
    jr_path root = jr_root();
    json_t *v = doc("{\"a\": 5, \"hex\": \"0xFFFFFFFFFFFFFFFF\", \"dec\": \"18446744073709551615\","
                    " \"lead\": \"010\", \"neg\": -1, \"oct\": \"0777x\", \"sign\": \"-1\","
                    " \"over\": \"18446744073709551616\", \"r\": 1.5}");
    uint64_t u = 0;
    th_check(jr_u64_member(&reader, v, &root, "a", &u) == DR_OK && u == 5, "integer: %llu",
             (unsigned long long)u);
    th_check(jr_u64_member(&reader, v, &root, "hex", &u) == DR_OK && u == UINT64_MAX,
             "hex string: %llx", (unsigned long long)u);
    th_check(jr_u64_member(&reader, v, &root, "dec", &u) == DR_OK && u == UINT64_MAX,
             "decimal string: %llu", (unsigned long long)u);
    th_check(jr_u64_member(&reader, v, &root, "lead", &u) == DR_OK && u == 10,
             "a leading 0 is decimal, never octal: %llu", (unsigned long long)u);
    u = 77;
    th_check(jr_u64_member(&reader, v, &root, "none", &u) == DR_OK && u == 77,
             "missing keeps the default");
    expect_error("negative", jr_u64_member(&reader, v, &root, "neg", &u), DR_ERR_INVALID,
                 "$.neg: must be >= 0 (got -1)");
    expect_error("trailing text", jr_u64_member(&reader, v, &root, "oct", &u), DR_ERR_INVALID,
                 "$.oct: must be an unsigned 64-bit integer (\"0777x\" is not)");
    expect_error("signed text", jr_u64_member(&reader, v, &root, "sign", &u), DR_ERR_INVALID,
                 "$.sign: must be an unsigned 64-bit integer (\"-1\" is not)");
    expect_error("2^64", jr_u64_member(&reader, v, &root, "over", &u), DR_ERR_INVALID,
                 "$.over: must be an unsigned 64-bit integer (\"18446744073709551616\" is not)");
    expect_error("real", jr_u64_member(&reader, v, &root, "r", &u), DR_ERR_INVALID,
                 "$.r: must be an integer >= 0 or a string holding one (got a number)");
    json_decref(v);
}

static void test_fail(void)
{
    jr_path p = jr_root();
    expect_error("no path", jr_fail(&reader, DR_ERR_NOMEM, NULL, "out of %s", "memory"),
                 DR_ERR_NOMEM, "out of memory");
    expect_error("with path", jr_fail(&reader, DR_ERR_IO, &p, "x %d", 3), DR_ERR_IO, "$: x 3");
    const jr_reader silent = {"f.json", NULL};
    th_check(jr_fail(&silent, DR_ERR_INVALID, &p, "nowhere") == DR_ERR_INVALID,
             "no dr_error: the status still comes back");
    json_t *v = doc("{\"n\": \"x\"}");
    double x;
    th_check(jr_number_member(&silent, v, &p, "n", 1, &x, NULL) == DR_ERR_INVALID,
             "a getter without a dr_error");
    json_decref(v);
}

int main(void)
{
    dr_error_clear(&err);
    test_paths();
    test_parse();
    test_shapes();
    test_numbers();
    test_domains();
    test_strings();
    test_u64();
    test_fail();
    return th_finish("json_reader");
}
