/* test_parse.c — a full scene read back value by value, and a table of
 * malformed scenes, each with the status and the message text it must give. */
#include "dropref/dr_scene.h"
#include "harness.h"
#include "scene_test_util.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static const char full_scene[] =
    "{\n"
    "  \"format\": \"dropref-scene/1\",\n"
    "  \"camera\": {\"type\": \"perspective\", \"position\": [1, 2, 3], \"look_at\": [0, 0.5, 0],\n"
    "             \"up\": [0, 1, 0], \"fov_y_degrees\": 45, \"near\": 0.1, \"far\": 50,\n"
    "             \"width\": 320, \"height\": 200},\n"
    "  \"liquid\": {\"n\": 1.33, \"absorption\": [0.5, 0.25, 0.125], \"diffuse\": [0.1, 0.2, 0.3],\n"
    "             \"roughness\": 0.2, \"specular_weight\": 0.75},\n"
    "  \"light\": {\"direction\": [0, -2, 0], \"intensity\": [1, 2, 3]},\n"
    "  \"environment\": {\"type\": \"cubemap\", \"faces\": {\"px\": \"px.exr\", \"nx\": \"nx.exr\",\n"
    "                  \"py\": \"py.exr\", \"ny\": \"ny.exr\", \"pz\": \"pz.exr\", \"nz\": \"nz.exr\"}},\n"
    "  \"objects\": [\n"
    "    {\"type\": \"ground\", \"height\": -0.25, \"extent\": 10, \"albedo\": [0.5, 0.5, 0.5]},\n"
    "    {\"type\": \"box\", \"center\": [1, 1, 1], \"size\": [2, 4, 6], \"albedo\": [1, 0, 0]},\n"
    "    {\"type\": \"tyre\", \"center\": [0, 0.3, 0], \"axis\": [0, 0, 3], \"major_radius\": 0.2,\n"
    "     \"minor_radius\": 0.05, \"segments\": [12, 6], \"albedo\": [0, 0, 0]},\n"
    "    {\"type\": \"mesh\", \"path\": \"tri.obj\", \"albedo\": [0.25, 0.5, 0.75],\n"
    "     \"translate\": [1, 0, 0], \"scale\": 2}\n"
    "  ],\n"
    "  \"droplets\": [[0, 1, 2, 0.5], [-1, -2, -3, 0.25]],\n"
    "  \"effects\": {\"front_specular\": false, \"env_refraction\": false, \"fresnel\": true},\n"
    "  \"render\": {\"spp\": 16, \"seed\": \"0xffffffffffffffff\", \"layers\": 6, \"lod_dp\": 0.25,\n"
    "             \"silhouette\": \"hemisphere\", \"hemisphere_pole\": \"view_axis\",\n"
    "             \"gl_geometry\": \"impostor\"}\n"
    "}\n";

static int near_eq(double a, double b)
{
    return fabs(a - b) <= 1e-15 * fmax(1.0, fabs(b));
}

static void check_round_trip(tu_dir *dir)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/scene.json", dir->path);
    tu_write_text(dir, "scene.json", full_scene);
    dr_scene *sc = NULL;
    dr_error err;
    dr_status s = dr_scene_load(path, NULL, &sc, &err);
    if (!th_check(s == DR_OK, "full scene rejected: %s", err.message))
        return;
    const dr_scene_data *d = dr_scene_get(sc);
    const dr_camera *c = &d->camera;
    th_check(c->type == DR_CAMERA_PERSPECTIVE && c->position.x == 1 && c->position.y == 2 &&
                 c->position.z == 3 && c->look_at.y == 0.5 && c->up.y == 1 &&
                 c->fov_y_degrees == 45 && c->near_plane == 0.1 && c->far_plane == 50 &&
                 c->width == 320 && c->height == 200,
             "camera values differ");
    const dr_liquid *l = &d->liquid;
    th_check(l->n == 1.33 && l->absorption.r == 0.5 && l->absorption.g == 0.25 &&
                 l->absorption.b == 0.125 && l->diffuse.r == 0.1 && l->diffuse.g == 0.2 &&
                 l->diffuse.b == 0.3 && l->roughness == 0.2 && l->specular_weight == 0.75,
             "liquid values differ");
    th_check(d->light.direction.x == 0 && d->light.direction.y == -1 &&
                 d->light.direction.z == 0 && d->light.intensity.r == 1 &&
                 d->light.intensity.g == 2 && d->light.intensity.b == 3,
             "light values differ (direction must be normalised)");
    th_check(d->environment.type == DR_ENVIRONMENT_CUBEMAP, "environment type");
    static const char *const faces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    for (int i = 0; i < 6; i++) {
        char want[1100];
        snprintf(want, sizeof want, "%s/%s.exr", dir->path, faces[i]);
        th_check(d->environment.faces[i] && strcmp(d->environment.faces[i], want) == 0,
                 "face %s resolved to %s, want %s", faces[i],
                 d->environment.faces[i] ? d->environment.faces[i] : "(null)", want);
    }
    th_check(d->object_count == 4, "object count %zu, want 4", d->object_count);
    if (d->object_count == 4) {
        const dr_object *o = d->objects;
        th_check(o[0].kind == DR_OBJECT_GROUND && o[0].mesh.triangle_count == 2 &&
                     o[0].mesh.positions[1] == -0.25f && o[0].mesh.albedo.g == 0.5,
                 "ground differs");
        float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
        for (size_t v = 0; v < o[1].mesh.vertex_count; v++)
            for (int k = 0; k < 3; k++) {
                lo[k] = fminf(lo[k], o[1].mesh.positions[3 * v + k]);
                hi[k] = fmaxf(hi[k], o[1].mesh.positions[3 * v + k]);
            }
        th_check(o[1].kind == DR_OBJECT_BOX && o[1].mesh.triangle_count == 12 && lo[0] == 0 &&
                     hi[0] == 2 && lo[1] == -1 && hi[1] == 3 && lo[2] == -2 && hi[2] == 4 &&
                     o[1].mesh.albedo.r == 1,
                 "box differs");
        th_check(o[2].kind == DR_OBJECT_TYRE && o[2].mesh.vertex_count == 72 &&
                     o[2].mesh.triangle_count == 144,
                 "tyre differs (%zu vertices)", o[2].mesh.vertex_count);
        th_check(o[3].kind == DR_OBJECT_MESH && o[3].mesh.triangle_count == 1 &&
                     o[3].mesh.albedo.b == 0.75,
                 "mesh differs");
    }
    th_check(d->droplet_count == 2 && d->droplets[0].center.y == 1 &&
                 d->droplets[0].radius == 0.5 && d->droplets[1].center.z == -3 &&
                 d->droplets[1].radius == 0.25,
             "droplets differ");
    th_check(near_eq(d->droplet_bounds_min.x, -1.25) && near_eq(d->droplet_bounds_max.y, 1.5) &&
                 d->droplet_radius_max == 0.5,
             "droplet bounds differ");
    uint32_t want_effects = DR_EFFECT_ALL & ~(uint32_t)(DR_EFFECT_FRONT_SPECULAR | DR_EFFECT_ENV_REFRACTION);
    th_check(d->effects == want_effects, "effects 0x%x, want 0x%x", d->effects, want_effects);
    th_check(d->render.spp == 16 && d->render.seed == UINT64_MAX && d->render.layers == 6 &&
                 d->render.lod_dp == 0.25 && d->render.silhouette == DR_SCENE_SILHOUETTE_HEMISPHERE &&
                 d->render.hemisphere_pole == DR_SCENE_POLE_VIEW_AXIS &&
                 d->render.gl_geometry == DR_SCENE_GL_IMPOSTOR,
             "render settings differ");
    th_check(strlen(d->hash_hex) == 16, "hash text \"%s\"", d->hash_hex);

    /* Same text from a string with the same base: same hash; one byte more
     * (a space) changes it. */
    dr_scene *again = NULL;
    s = dr_scene_from_string(full_scene, "again", dir->path, NULL, &again, &err);
    th_check(s == DR_OK && dr_scene_get(again)->hash == d->hash, "hash not reproducible");
    char changed[sizeof full_scene + 1];
    snprintf(changed, sizeof changed, " %s", full_scene);
    dr_scene *other = NULL;
    s = dr_scene_from_string(changed, "changed", dir->path, NULL, &other, &err);
    th_check(s == DR_OK && dr_scene_get(other)->hash != d->hash, "hash ignores the text");
    dr_scene_destroy(other);
    dr_scene_destroy(again);

    /* Defaults of a minimal scene. */
    static const char minimal[] =
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
        "  \"ortho_height\": 2, \"width\": 8, \"height\": 8},"
        " \"liquid\": {\"n\": 1}, \"light\": {\"direction\": [0, 0, -1], \"intensity\": [1, 1, 1]},"
        " \"environment\": {\"type\": \"constant\", \"color\": [0.5, 0.5, 0.5]},"
        " \"droplets\": [[0, 0, 0, 1]]}";
    dr_scene *m = NULL;
    s = dr_scene_from_string(minimal, "minimal", NULL, NULL, &m, &err);
    if (th_check(s == DR_OK, "minimal scene rejected: %s", err.message)) {
        const dr_scene_data *md = dr_scene_get(m);
        th_check(md->effects == DR_EFFECT_ALL && md->render.spp == 4 && md->render.seed == 0 &&
                     md->render.layers == 4 && md->render.lod_dp == 0.5 &&
                     md->render.silhouette == DR_SCENE_SILHOUETTE_EXACT &&
                     md->render.hemisphere_pole == DR_SCENE_POLE_EYE &&
                     md->render.gl_geometry == DR_SCENE_GL_TESSELLATION && md->object_count == 0 &&
                     md->liquid.roughness == 0.1 && md->liquid.specular_weight == 1 &&
                     md->liquid.absorption.r == 0 && md->camera.up.y == 1 &&
                     md->camera.near_plane == 0.01 && md->camera.far_plane == 1000,
                 "defaults differ from docs/scene.md");
    }
    dr_scene_destroy(m);
    dr_scene_destroy(sc);
}

/* ---- malformed scenes --------------------------------------------------- */

#define F_FORMAT "\"format\": \"dropref-scene/1\", "
#define F_CAMERA "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"width\": 64, \"height\": 48}, "
#define F_LIQUID "\"liquid\": {\"n\": 1.33}, "
#define F_LIGHT "\"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]}, "
#define F_ENV "\"environment\": {\"type\": \"sky\", \"zenith\": [0, 0, 1], \"horizon\": [1, 1, 1], \"ground\": [0.2, 0.2, 0.2]}, "
#define F_OBJECTS "\"objects\": [], "
#define F_DROPLETS "\"droplets\": [[0, 0, 0, 0.1]]"

typedef struct bad_case {
    const char *name;
    const char *format, *camera, *liquid, *light, *env, *objects, *droplets, *extra;
    dr_status status;
    const char *expect; /* substring of the message */
    size_t max_memory;  /* 0: default */
} bad_case;

static const bad_case cases[] = {
    {"unknown key", 0, 0, "\"liquid\": {\"n\": 1.33, \"colour\": [1, 1, 1]}, ", 0, 0, 0, 0, 0,
     DR_ERR_INVALID, "scene.json: $.liquid.colour: unknown key (allowed: n, ", 0},
    {"unknown top-level key", 0, 0, 0, 0, 0, 0, 0, ", \"lights\": []", DR_ERR_INVALID,
     "$.lights: unknown key (allowed: ", 0},
    {"wrong type", 0, 0, "\"liquid\": {\"n\": \"1.33\"}, ", 0, 0, 0, 0, 0, DR_ERR_INVALID,
     "$.liquid.n: must be a number (got a string)", 0},
    {"wrong type vector", 0, 0, 0, "\"light\": {\"direction\": [0, -1], \"intensity\": [1, 1, 1]}, ",
     0, 0, 0, 0, DR_ERR_INVALID, "$.light.direction: must be an array of 3 numbers", 0},
    {"overflowing number", 0, 0, "\"liquid\": {\"n\": 1e999}, ", 0, 0, 0, 0, 0, DR_ERR_PARSE,
     "scene.json:1:", 0},
    {"NaN literal", 0, 0, "\"liquid\": {\"n\": NaN}, ", 0, 0, 0, 0, 0, DR_ERR_PARSE,
     "scene.json:1:", 0},
    {"duplicate key", 0, 0, "\"liquid\": {\"n\": 1.33, \"n\": 1.5}, ", 0, 0, 0, 0, 0,
     DR_ERR_PARSE, "duplicate", 0},
    {"radius zero", 0, 0, 0, 0, 0, 0, "\"droplets\": [[0, 0, 0, 1], [1, 2, 3, 0]]", 0,
     DR_ERR_INVALID, "$.droplets[1][3]: radius 0 is not a finite positive number", 0},
    {"radius negative", 0, 0, 0, 0, 0, 0, "\"droplets\": [[0, 0, 0, -0.5]]", 0, DR_ERR_INVALID,
     "$.droplets[0][3]: radius -0.5 is not a finite positive number", 0},
    {"n below 1", 0, 0, "\"liquid\": {\"n\": 0.9}, ", 0, 0, 0, 0, 0, DR_ERR_INVALID,
     "scene.json: $.liquid.n: must be in [1, 100] (got 0.9)", 0},
    {"zero width", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"width\": 0, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera.width: must be in [1, 65536] (got 0)", 0},
    {"fractional width", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"width\": 64.5, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera.width: must be an integer", 0},
    {"fov 180", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 180, \"width\": 64, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera.fov_y_degrees: must be in (0, 180) (got 180)", 0},
    {"far not beyond near", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"near\": 2, \"far\": 2, \"width\": 64, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera.far: must be > 2 (got 2)", 0},
    {"ortho key on perspective", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"ortho_height\": 3, \"width\": 64, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera.ortho_height: not allowed for a perspective camera", 0},
    {"degenerate up", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"up\": [0, 0, 2], \"fov_y_degrees\": 40, \"width\": 64, \"height\": 48}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_INVALID, "$.camera: up must not be parallel", 0},
    {"too many pixel layers", 0,
     "\"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"width\": 65536, \"height\": 65536}, ",
     0, 0, 0, 0, 0, 0, DR_ERR_NOMEM, "exceeds the limit", 0},
    {"missing required section", 0, 0, 0, "", 0, 0, 0, 0, DR_ERR_INVALID,
     "scene.json: $: missing required key \"light\"", 0},
    {"missing required field", 0, 0, "\"liquid\": {\"absorption\": [0, 0, 0]}, ", 0, 0, 0, 0, 0,
     DR_ERR_INVALID, "$.liquid: missing required key \"n\"", 0},
    {"bad version", "\"format\": \"dropref-scene/2\", ", 0, 0, 0, 0, 0, 0, 0,
     DR_ERR_UNSUPPORTED, "$.format: unsupported format \"dropref-scene/2\"", 0},
    {"missing version", "", 0, 0, 0, 0, 0, 0, 0, DR_ERR_INVALID,
     "$: missing required key \"format\"", 0},
    {"diffuse above 1", 0, 0, "\"liquid\": {\"n\": 1.33, \"diffuse\": [0.5, 1.5, 0]}, ", 0, 0, 0,
     0, 0, DR_ERR_INVALID, "$.liquid.diffuse[1]: must be in [0, 1] (got 1.5)", 0},
    {"zero light direction", 0, 0, 0,
     "\"light\": {\"direction\": [0, 0, 0], \"intensity\": [1, 1, 1]}, ", 0, 0, 0, 0,
     DR_ERR_INVALID, "$.light.direction: must be a non-zero", 0},
    {"bad enum", 0, 0, 0, 0, 0, 0, 0, ", \"render\": {\"silhouette\": \"round\"}", DR_ERR_INVALID,
     "$.render.silhouette: must be one of \"exact\", \"hemisphere\" (got \"round\")", 0},
    {"bad GL geometry", 0, 0, 0, 0, 0, 0, 0, ", \"render\": {\"gl_geometry\": \"spheres\"}", DR_ERR_INVALID,
     "$.render.gl_geometry: must be one of \"tessellation\", \"impostor\" (got \"spheres\")", 0},
    {"effect not boolean", 0, 0, 0, 0, 0, 0, 0, ", \"effects\": {\"fresnel\": 1}",
     DR_ERR_INVALID, "$.effects.fresnel: must be true or false", 0},
    {"unknown effect", 0, 0, 0, 0, 0, 0, 0, ", \"effects\": {\"caustics\": true}", DR_ERR_INVALID,
     "$.effects.caustics: unknown key (allowed: ", 0},
    {"spp zero", 0, 0, 0, 0, 0, 0, 0, ", \"render\": {\"spp\": 0}", DR_ERR_INVALID,
     "$.render.spp: must be in [1,", 0},
    {"no droplets", 0, 0, 0, 0, 0, 0, "\"droplets\": []", 0, DR_ERR_INVALID,
     "$.droplets: must hold at least one droplet", 0},
    {"CSV bad cell", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"bad.csv\"}", 0, DR_ERR_PARSE,
     "bad.csv:3:3: field y: expected a number, got \"abc\"", 0},
    {"CSV bad header", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"header.csv\"}", 0,
     DR_ERR_PARSE, "header.csv:1:1: the header must be", 0},
    {"CSV missing field", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"short.csv\"}", 0,
     DR_ERR_PARSE, "short.csv:2:6: expected 4 fields x,y,z,r, got 3", 0},
    {"CSV radius zero", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"zero.csv\"}", 0,
     DR_ERR_INVALID, "zero.csv:2:7: field r: radius 0 is not a finite positive number", 0},
    {"truncated binary", 0, 0, 0, 0, 0, 0,
     "\"droplets\": {\"file\": \"trunc.bin\", \"format\": \"f32\"}", 0, DR_ERR_PARSE,
     "size 40 bytes is not a multiple of 16", 0},
    {"binary bad record", 0, 0, 0, 0, 0, 0,
     "\"droplets\": {\"file\": \"badrec.bin\", \"format\": \"f32\"}", 0, DR_ERR_INVALID,
     "badrec.bin: record 2 (byte offset 32)", 0},
    {"binary without format", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"good.bin\"}", 0,
     DR_ERR_INVALID, "cannot tell the format", 0},
    {"missing droplet file", 0, 0, 0, 0, 0, 0, "\"droplets\": {\"file\": \"nowhere.csv\"}", 0,
     DR_ERR_IO, "$.droplets.file: cannot open", 0},
    {"missing mesh file", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"mesh\", \"path\": \"missing.obj\", \"albedo\": [1, 1, 1]}], ", 0,
     0, DR_ERR_IO, "$.objects[0].path: cannot open", 0},
    {"unsupported mesh format", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"mesh\", \"path\": \"bad.csv\", \"albedo\": [1, 1, 1]}], ", 0, 0,
     DR_ERR_UNSUPPORTED, "only .obj, .ply and .stl", 0},
    {"missing cubemap face", 0, 0, 0, 0,
     "\"environment\": {\"type\": \"cubemap\", \"faces\": {\"px\": \"good.bin\", \"nx\": \"good.bin\", \"py\": \"good.bin\", \"ny\": \"nope.exr\", \"pz\": \"good.bin\", \"nz\": \"good.bin\"}}, ",
     0, 0, 0, DR_ERR_IO, "$.environment.faces.ny: cannot open", 0},
    {"constant env key on sky", 0, 0, 0, 0,
     "\"environment\": {\"type\": \"sky\", \"color\": [1, 1, 1]}, ", 0, 0, 0, DR_ERR_INVALID,
     "$.environment.color: unknown key (allowed: ", 0},
    {"tyre minor >= major", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"tyre\", \"center\": [0, 0, 0], \"axis\": [1, 0, 0], \"major_radius\": 0.1, \"minor_radius\": 0.1, \"albedo\": [0, 0, 0]}], ",
     0, 0, DR_ERR_INVALID, "$.objects[0].minor_radius: must be in (0, 0.1) (got 0.1)", 0},
    {"box both forms", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"box\", \"min\": [0, 0, 0], \"size\": [1, 1, 1], \"albedo\": [0, 0, 0]}], ",
     0, 0, DR_ERR_INVALID, "give either", 0},
    {"box inverted", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"box\", \"min\": [0, 0, 0], \"max\": [1, -1, 1], \"albedo\": [0, 0, 0]}], ",
     0, 0, DR_ERR_INVALID, "$.objects[0].max[1]: must be > 0 (got -1)", 0},
    {"radius below the tracer's limit", 0, 0, 0, 0, 0, 0, "\"droplets\": [[0, 0, 0, 1e-200]]", 0,
     DR_ERR_INVALID,
     "$.droplets[0][3]: radius 1e-200 is below 1e-150 (its square underflows double precision)",
     0},
    {"centre beyond Embree's float range", 0, 0, 0, 0, 0, 0,
     "\"droplets\": [[0, 0, 0, 1], [0, -1e18, 0, 1e3]]", 0, DR_ERR_INVALID,
     "$.droplets[1][1]: |centre| + radius = 1.000000000000001e+18 exceeds 1e+18", 0},
    {"CSV radius below the tracer's limit", 0, 0, 0, 0, 0, 0,
     "\"droplets\": {\"file\": \"tiny.csv\"}", 0, DR_ERR_INVALID,
     "tiny.csv:3:10: field r: radius 1e-151 is below 1e-150", 0},
    {"f32 centre beyond Embree's float range", 0, 0, 0, 0, 0, 0,
     "\"droplets\": {\"file\": \"far.bin\", \"format\": \"f32\"}", 0, DR_ERR_INVALID,
     "far.bin: record 1 (byte offset 16), field z: |centre| + radius = ", 0},
    {"box vertices beyond float range", 0, 0, 0, 0, 0,
     "\"objects\": [{\"type\": \"box\", \"center\": [0, 0, 0], \"size\": [1, 1e300, 1], \"albedo\": [0, 0, 0]}], ",
     0, 0, DR_ERR_INVALID, "$.objects[0]: vertex 0: coordinate 1 is -inf (must be finite", 0},
    {"inline droplets over memory limit", 0, 0, 0, 0, 0, 0,
     "\"droplets\": [[0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]]", 0, DR_ERR_NOMEM,
     "memory limit", 64},
};

static void check_bad_cases(tu_dir *dir)
{
    /* Files the table refers to. */
    tu_write_text(dir, "bad.csv", "x,y,z,r\n0,0,0,0.1\n1,abc,2,0.1\n");
    tu_write_text(dir, "header.csv", "x,y,r,z\n0,0,0,0.1\n");
    tu_write_text(dir, "short.csv", "x,y,z,r\n0,0,0\n");
    tu_write_text(dir, "zero.csv", "x,y,z,r\n0,0,0,0\n");
    tu_write_text(dir, "tiny.csv", "x,y,z,r\n0,0,0,1\n0, 0, 0, 1e-151\n");
    unsigned char far[32];
    memset(far, 0, sizeof far);
    far[14] = 0x80; /* record 0: radius 1 */
    far[15] = 0x3f;
    far[16 + 11] = 0x7f; /* record 1: z = 0x7f000000 = 1.7e38, radius 1 */
    far[16 + 14] = 0x80;
    far[16 + 15] = 0x3f;
    tu_write_file(dir, "far.bin", far, sizeof far);
    unsigned char bin[48];
    memset(bin, 0, sizeof bin);
    for (int i = 0; i < 3; i++) { /* radius 1.0f = 0x3f800000, little-endian */
        bin[16 * i + 14] = 0x80;
        bin[16 * i + 15] = 0x3f;
    }
    tu_write_file(dir, "good.bin", bin, sizeof bin);
    tu_write_file(dir, "trunc.bin", bin, 40);
    bin[16 * 2 + 15] = 0xbf; /* record 2: radius -1 */
    tu_write_file(dir, "badrec.bin", bin, sizeof bin);

    char path[1024];
    snprintf(path, sizeof path, "%s/scene.json", dir->path);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const bad_case *c = &cases[i];
        char text[4096];
        snprintf(text, sizeof text, "{%s%s%s%s%s%s%s%s}", c->format ? c->format : F_FORMAT,
                 c->camera ? c->camera : F_CAMERA, c->liquid ? c->liquid : F_LIQUID,
                 c->light ? c->light : F_LIGHT, c->env ? c->env : F_ENV,
                 c->objects ? c->objects : F_OBJECTS, c->droplets ? c->droplets : F_DROPLETS,
                 c->extra ? c->extra : "");
        tu_write_text(dir, "scene.json", text);
        dr_scene_load_desc desc = {.max_memory_bytes = c->max_memory};
        dr_scene *sc = NULL;
        dr_error err;
        dr_error_clear(&err);
        dr_status s = dr_scene_load(path, &desc, &sc, &err);
        int ok = s == c->status && strstr(err.message, c->expect) != NULL && sc == NULL;
        printf("%-34s %-18s %s\n", c->name, dr_status_name(s), err.message);
        th_check(ok, "%s: got status %s, message \"%s\"; want %s with \"%s\"", c->name,
                 dr_status_name(s), err.message, dr_status_name(c->status), c->expect);
        dr_scene_destroy(sc);
    }

    /* The base itself must load: otherwise every case above would pass for
     * the wrong reason. */
    tu_write_text(dir, "scene.json",
                  "{" F_FORMAT F_CAMERA F_LIQUID F_LIGHT F_ENV F_OBJECTS F_DROPLETS "}");
    dr_scene *sc = NULL;
    dr_error err;
    th_check(dr_scene_load(path, NULL, &sc, &err) == DR_OK, "base scene rejected: %s",
             err.message);
    dr_scene_destroy(sc);
}

int main(void)
{
    tu_dir dir;
    if (!tu_dir_create(&dir)) {
        printf("cannot create a temporary directory\n");
        return 1;
    }
    static const char obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    tu_write_text(&dir, "tri.obj", obj);
    static const char *const faces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    for (int i = 0; i < 6; i++) {
        char name[16];
        snprintf(name, sizeof name, "%s.exr", faces[i]);
        tu_write_text(&dir, name, "not read by the scene layer");
    }
    check_round_trip(&dir);
    check_bad_cases(&dir);
    tu_dir_remove(&dir);
    return th_finish("scene_parse");
}
