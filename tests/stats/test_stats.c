/* test_stats.c — dr_stats: keys, kinds, replacement in place, merge, and
 * the JSON it writes read back by jansson (an independent parser). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_stats.h"
#include "harness.h"

static void test_keys_and_kinds(void)
{
    dr_stats *s = NULL;
    dr_error err;
    th_check(dr_stats_create(&s, &err) == DR_OK, "create: %s", err.message);
    static const char *const bad[] = {"", "nogroup", ".name", "group.", "a.b.c", "sp ace.x",
                                      "g.ü",
                                      "g.xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        th_check(dr_stats_set_number(s, bad[i], 1.0, &err) == DR_ERR_INVALID,
                 "key '%s' accepted", bad[i]);
    th_check(dr_stats_count(s) == 0, "a refused key was stored");
    dr_stats_set_number(s, "render.seconds", 1.5, NULL);
    dr_stats_set_text(s, "render.backend", "model", NULL);
    double list[3] = {1, 2.5, NAN};
    dr_stats_set_numbers(s, "gl.draw_ms", list, 3, NULL);
    th_check(dr_stats_set_text(s, "render.seconds", "x", &err) == DR_ERR_INVALID,
             "a number replaced by a text");
    /* Set again: the same place, the new value. */
    dr_stats_set_number(s, "render.seconds", 2.0, NULL);
    double v = 0;
    th_check(dr_stats_count(s) == 3 && strcmp(dr_stats_key(s, 0), "render.seconds") == 0 &&
                 dr_stats_number(s, "render.seconds", &v) && v == 2.0,
             "replacement: %zu entries, first %s = %g", dr_stats_count(s), dr_stats_key(s, 0), v);
    const double *got;
    th_check(dr_stats_numbers(s, "gl.draw_ms", &got) == 3 && got[1] == 2.5 && isnan(got[2]),
             "the list");
    th_check(dr_stats_numbers(s, "render.seconds", &got) == 0 && got == NULL,
             "a number read as a list");
    th_check(!dr_stats_number(s, "render.backend", &v) && dr_stats_number_or(s, "x.y", 7) == 7,
             "a text read as a number, or a missing key");
    dr_stats *t = NULL;
    dr_stats_create(&t, NULL);
    dr_stats_set_number(t, "render.seconds", 3.0, NULL);
    dr_stats_set_number(t, "command.seconds", 4.0, NULL);
    th_check(dr_stats_merge(s, t, &err) == DR_OK && dr_stats_count(s) == 4 &&
                 dr_stats_number_or(s, "render.seconds", 0) == 3.0,
             "merge");
    dr_stats_clear(t);
    th_check(dr_stats_count(t) == 0, "clear");
    dr_stats_destroy(t);
    dr_stats_destroy(s);
}

static void test_json(void)
{
    dr_stats *s = NULL;
    dr_stats_create(&s, NULL);
    dr_stats_set_number(s, "render.seconds", 0.1, NULL);
    dr_stats_set_number(s, "render.rays", 12345678901.0, NULL);
    dr_stats_set_number(s, "render.noise", INFINITY, NULL);
    dr_stats_set_text(s, "gl.renderer", "llvmpipe \"quoted\"", NULL);
    double list[2] = {0.25, -3};
    dr_stats_set_numbers(s, "gl.draw_ms", list, 2, NULL);
    char dir[] = "/tmp/dropref-stats-XXXXXX";
    if (!th_check(mkdtemp(dir) != NULL, "mkdtemp"))
        return;
    char path[256];
    snprintf(path, sizeof path, "%s/s.json", dir);
    dr_error err;
    th_check(dr_stats_write_json(s, path, &err) == DR_OK, "write: %s", err.message);
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (th_check(root != NULL, "the file is not JSON: %s", je.text)) {
        json_t *r = json_object_get(root, "render"), *g = json_object_get(root, "gl");
        th_check(json_real_value(json_object_get(r, "seconds")) == 0.1, "0.1 read back as %.17g",
                 json_real_value(json_object_get(r, "seconds")));
        th_check(json_is_integer(json_object_get(r, "rays")) &&
                     json_integer_value(json_object_get(r, "rays")) == 12345678901LL,
                 "an integer-valued count as a JSON integer");
        th_check(json_is_null(json_object_get(r, "noise")), "infinity as null");
        th_check(strcmp(json_string_value(json_object_get(g, "renderer")), "llvmpipe \"quoted\"") == 0,
                 "the text");
        json_t *a = json_object_get(g, "draw_ms");
        th_check(json_array_size(a) == 2 && json_real_value(json_array_get(a, 0)) == 0.25 &&
                     json_integer_value(json_array_get(a, 1)) == -3,
                 "the list");
        json_decref(root);
    }
    char bad[300];
    snprintf(bad, sizeof bad, "%s/no/such/dir/s.json", dir);
    th_check(dr_stats_write_json(s, bad, &err) == DR_ERR_IO && strstr(err.message, bad),
             "an unwritable path: %s", err.message);
    unlink(path);
    th_check(rmdir(dir) == 0, "a temporary file was left in %s", dir);
    dr_stats_destroy(s);
}

int main(void)
{
    test_keys_and_kinds();
    test_json();
    return th_finish("stats");
}
