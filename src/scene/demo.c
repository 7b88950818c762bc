/* demo.c — the built-in scene, written as an ordinary "dropref-scene/1" text
 * and loaded through the same parser, so the demo is always a valid scene
 * file and its hash is that of its text.
 *
 * A tyre (torus, outer radius 0.33 m) rolls toward -z on a dark wet road; the
 * contact patch throws a fan of water backward and upward; a low kerb box
 * gives the eye a second reference. Units are metres and seconds. */
#include "scene_internal.h"

#include <stdio.h>
#include <stdlib.h>

/* A macro, not an array, so printf-format checking sees the literal. */
#define DEMO_TEMPLATE \
    "{\n" \
    "  \"format\": \"dropref-scene/1\",\n" \
    "  \"camera\": {\n" \
    "    \"type\": \"perspective\",\n" \
    "    \"position\": [1.55, 0.62, 1.45],\n" \
    "    \"look_at\": [0.0, 0.2, 0.62],\n" \
    "    \"up\": [0, 1, 0],\n" \
    "    \"fov_y_degrees\": 38,\n" \
    "    \"near\": 0.05,\n" \
    "    \"far\": 200,\n" \
    "    \"width\": %u,\n" \
    "    \"height\": %u\n" \
    "  },\n" \
    "  \"liquid\": {\n" \
    "    \"n\": 1.333,\n" \
    "    \"absorption\": [0.45, 0.065, 0.02],\n" \
    "    \"diffuse\": [0.02, 0.025, 0.03],\n" \
    "    \"roughness\": 0.08,\n" \
    "    \"specular_weight\": 1.0\n" \
    "  },\n" \
    "  \"light\": { \"direction\": [-0.45, -0.8, -0.4], \"intensity\": [3.0, 2.9, 2.7] },\n" \
    "  \"environment\": {\n" \
    "    \"type\": \"sky\",\n" \
    "    \"zenith\": [0.2, 0.38, 0.85],\n" \
    "    \"horizon\": [0.75, 0.82, 0.92],\n" \
    "    \"ground\": [0.12, 0.11, 0.1]\n" \
    "  },\n" \
    "  \"objects\": [\n" \
    "    { \"type\": \"ground\", \"height\": 0, \"extent\": 60, \"albedo\": [0.06, 0.06, 0.065] },\n" \
    "    { \"type\": \"tyre\", \"center\": [0, 0.33, 0], \"axis\": [1, 0, 0],\n" \
    "      \"major_radius\": 0.21, \"minor_radius\": 0.12, \"segments\": [128, 40],\n" \
    "      \"albedo\": [0.03, 0.03, 0.03] },\n" \
    "    { \"type\": \"box\", \"min\": [-1.1, 0, -4], \"max\": [-0.9, 0.15, 4],\n" \
    "      \"albedo\": [0.45, 0.44, 0.42] }\n" \
    "  ],\n" \
    "  \"droplets\": {\n" \
    "    \"generator\": \"splash\",\n" \
    "    \"seed\": \"%llu\",\n" \
    "    \"count\": %zu,\n" \
    "    \"source\": [0, 0.03, 0.12],\n" \
    "    \"source_extent\": [0.07, 0.01, 0.03],\n" \
    "    \"direction\": [0, 0.55, 1],\n" \
    "    \"spread_degrees\": 28,\n" \
    "    \"speed\": 3.2,\n" \
    "    \"speed_jitter\": 0.35,\n" \
    "    \"radius\": { \"median\": 0.0012, \"sigma\": 0.45, \"min\": 0.0002, \"max\": 0.005 },\n" \
    "    \"time_min\": 0.02,\n" \
    "    \"time_max\": 0.3,\n" \
    "    \"gravity\": [0, -9.81, 0],\n" \
    "    \"floor\": 0\n" \
    "  },\n" \
    "  \"render\": { \"spp\": 4, \"seed\": 0, \"layers\": 4, \"lod_dp\": 0.5,\n" \
    "              \"silhouette\": \"exact\", \"hemisphere_pole\": \"eye\" }\n" \
    "}\n"

dr_status dr_scene_demo_json(const dr_scene_demo_desc *desc, char **out_json, dr_error *err)
{
    if (!out_json)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_demo_json: out_json is NULL");
    *out_json = NULL;
    unsigned width = desc && desc->width ? desc->width : 1280u;
    unsigned height = desc && desc->height ? desc->height : 720u;
    size_t count = desc && desc->droplet_count ? desc->droplet_count : 200000u;
    unsigned long long seed = desc && desc->seed ? (unsigned long long)desc->seed : 1ull;
    int n = snprintf(NULL, 0, DEMO_TEMPLATE, width, height, seed, count);
    if (n < 0)
        return dr_error_set(err, DR_ERR_INVALID, "demo: cannot format the scene text");
    char *text = malloc((size_t)n + 1);
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM, "demo: out of memory");
    snprintf(text, (size_t)n + 1, DEMO_TEMPLATE, width, height, seed, count);
    *out_json = text;
    return DR_OK;
}

dr_status dr_scene_demo(const dr_scene_demo_desc *desc, dr_scene **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_demo: out is NULL");
    *out = NULL;
    char *text = NULL;
    dr_status s = dr_scene_demo_json(desc, &text, err);
    if (s)
        return s;
    s = dr_scene_from_string(text, "demo", ".", NULL, out, err);
    free(text);
    return s;
}
