/* test_light_radius.c — the light's angular_radius_degrees key
 * (docs/scene.md): the sun's 0.2665° when absent, the value given when
 * present, 0 allowed (a delta), and a clear error naming the JSON path for
 * a value outside [0, 90) or of the wrong type. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dropref/dr_scene.h"
#include "harness.h"

static char json[2048];

static void scene_with(const char *light_extra)
{
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\",\n"
             " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
             "  \"ortho_height\": 2, \"width\": 4, \"height\": 4},\n"
             " \"liquid\": {\"n\": 1.33},\n"
             " \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]%s},\n"
             " \"environment\": {\"type\": \"constant\", \"color\": [0, 0, 0]},\n"
             " \"droplets\": [[0, 0, 0, 1]]}\n",
             light_extra);
}

static void expect_value(const char *extra, double want)
{
    scene_with(extra);
    dr_scene *s = NULL;
    dr_error err;
    if (!th_check(dr_scene_from_string(json, "t.json", NULL, NULL, &s, &err) == DR_OK,
                  "'%s' rejected: %s", extra, err.message))
        return;
    double got = dr_scene_get(s)->light.angular_radius_degrees;
    th_check(got == want, "'%s': angular radius %.17g, want %.17g", extra, got, want);
    dr_scene_destroy(s);
}

static void expect_error(const char *extra, const char *needle)
{
    scene_with(extra);
    dr_scene *s = NULL;
    dr_error err;
    dr_status st = dr_scene_from_string(json, "t.json", NULL, NULL, &s, &err);
    th_check(st != DR_OK && strstr(err.message, needle) != NULL,
             "'%s': status %d, message '%s' lacks '%s'", extra, (int)st,
             st != DR_OK ? err.message : "", needle);
    if (st == DR_OK)
        dr_scene_destroy(s);
}

int main(void)
{
    expect_value("", 0.2665);
    th_check(DR_SUN_ANGULAR_RADIUS_DEGREES == 0.2665, "the default is the sun's");
    expect_value(", \"angular_radius_degrees\": 5", 5.0);
    expect_value(", \"angular_radius_degrees\": 0", 0.0);
    expect_value(", \"angular_radius_degrees\": 89.5", 89.5);
    expect_error(", \"angular_radius_degrees\": -0.1", "$.light.angular_radius_degrees");
    expect_error(", \"angular_radius_degrees\": 90", "$.light.angular_radius_degrees");
    expect_error(", \"angular_radius_degrees\": \"0.5\"", "$.light.angular_radius_degrees");
    expect_error(", \"angular_radius\": 0.5", "angular_radius");
    return th_finish("scene_light_radius");
}
