/* scene.c — dr_scene_load / dr_scene_from_string: parse the JSON text with
 * jansson (duplicate keys rejected), check the format version, build every
 * section, then fill dr_scene_data and the hash. */
#include "scene_internal.h"

#include "base_progress.h"
#include "dropref/dr_frames.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

struct dr_scene {
    dr_scene_data data;
    char *name;
    char *base_dir;
    dr_object *objects;
    dr_droplet *droplets;
    char **inputs;
    size_t input_count;
};

static void free_inputs(char **inputs, size_t count)
{
    for (size_t i = 0; i < count; i++)
        free(inputs[i]);
    free(inputs);
}

void dr_scene_destroy(dr_scene *scene)
{
    if (!scene)
        return;
    sc_environment_free(&scene->data.environment);
    sc_objects_free(scene->objects, scene->data.object_count);
    free(scene->droplets);
    free_inputs(scene->inputs, scene->input_count);
    free(scene->name);
    free(scene->base_dir);
    free(scene);
}

const dr_scene_data *dr_scene_get(const dr_scene *scene)
{
    return scene ? &scene->data : NULL;
}

static dr_status check_format(sc_ctx *ctx, const json_t *root, const sc_path *root_path)
{
    const char *format = NULL;
    dr_status s = jr_string_member(&ctx->json, root, root_path, "format", 1, &format);
    if (s)
        return s;
    if (strcmp(format, DR_SCENE_FORMAT) == 0)
        return DR_OK;
    sc_path p = jr_key(root_path, "format");
    int other_version = strncmp(format, "dropref-scene/", 14) == 0;
    return sc_fail(ctx, other_version ? DR_ERR_UNSUPPORTED : DR_ERR_INVALID, &p,
                   "unsupported format \"%s\" (this reader knows \"%s\")", format,
                   DR_SCENE_FORMAT);
}

/* Droplets per block of the hash-and-bounds pass: about a millisecond of
 * hashing between two looks at the clock. */
enum { HASH_BLOCK = 1 << 16 };

/* The box of the spheres and the largest radius, with comparisons (every
 * value is finite, checked at load) so the loop costs nothing beside the
 * hash of the same block. */
static void add_bounds(const dr_droplet *d, size_t n, dr_vec3 *lo, dr_vec3 *hi, double *rmax)
{
    for (size_t i = 0; i < n; i++) {
        const dr_droplet *p = &d[i];
        double r = p->radius;
        double ax = p->center.x - r, ay = p->center.y - r, az = p->center.z - r;
        double bx = p->center.x + r, by = p->center.y + r, bz = p->center.z + r;
        lo->x = ax < lo->x ? ax : lo->x;
        lo->y = ay < lo->y ? ay : lo->y;
        lo->z = az < lo->z ? az : lo->z;
        hi->x = bx > hi->x ? bx : hi->x;
        hi->y = by > hi->y ? by : hi->y;
        hi->z = bz > hi->z ? bz : hi->z;
        *rmax = r > *rmax ? r : *rmax;
    }
}

/* The hash (dr_scene_data.hash: the text, every droplet, every mesh) and
 * the droplets' bounds, in one pass over the droplets. */
static void hash_and_bound(const char *text, size_t len, dr_scene *sc, const sc_ctx *ctx)
{
    dr_scene_data *d = &sc->data;
    base_progress pr;
    base_progress_begin(&pr, ctx->progress, ctx->progress_user, DR_PROGRESS_SCENE_HASH,
                        "hashing %zu droplets of %s", d->droplet_count, ctx->json.file);
    dr_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    double rmax = 0.0;
    uint64_t h = sc_fnv1a(SC_FNV1A_OFFSET, text, len);
    for (size_t first = 0; first < d->droplet_count; first += HASH_BLOCK) {
        size_t k = d->droplet_count - first < HASH_BLOCK ? d->droplet_count - first : HASH_BLOCK;
        h = sc_fnv1a_droplets(h, sc->droplets + first, k);
        add_bounds(sc->droplets + first, k, &lo, &hi, &rmax);
        base_progress_update(&pr, (double)(first + k) / (double)d->droplet_count);
    }
    for (size_t k = 0; k < d->object_count; k++) {
        const dr_mesh *m = &sc->objects[k].mesh;
        for (size_t i = 0; i < 3 * m->vertex_count; i++)
            h = sc_fnv1a_float(h, m->positions[i]);
        for (size_t i = 0; i < 3 * m->triangle_count; i++)
            h = sc_fnv1a_u32(h, m->indices[i]);
    }
    base_progress_end(&pr, 1);
    d->droplet_bounds_min = lo;
    d->droplet_bounds_max = hi;
    d->droplet_radius_max = rmax;
    d->hash = h;
}

static dr_status build_sections(sc_ctx *ctx, const json_t *root, dr_scene *sc)
{
    static const char *const keys[] = {"format", "camera", "liquid", "light", "environment",
                                       "objects", "droplets", "effects", "render", NULL};
    sc_path root_path = jr_root();
    dr_status s;
    if ((s = jr_expect_object(&ctx->json, root, &root_path)) ||
        (s = check_format(ctx, root, &root_path)) ||
        (s = jr_check_keys(&ctx->json, root, &root_path, keys)))
        return s;
    dr_scene_data *d = &sc->data;
    const json_t *camera, *liquid, *light, *env, *droplets;
    if ((s = jr_member(&ctx->json, root, &root_path, "camera", 1, &camera)) ||
        (s = jr_member(&ctx->json, root, &root_path, "liquid", 1, &liquid)) ||
        (s = jr_member(&ctx->json, root, &root_path, "light", 1, &light)) ||
        (s = jr_member(&ctx->json, root, &root_path, "environment", 1, &env)) ||
        (s = jr_member(&ctx->json, root, &root_path, "droplets", 1, &droplets)))
        return s;
    sc_path pr = jr_key(&root_path, "render"), pc = jr_key(&root_path, "camera"),
            pl = jr_key(&root_path, "liquid"), plt = jr_key(&root_path, "light"),
            pe = jr_key(&root_path, "environment"),
            po = jr_key(&root_path, "objects"),
            pd = jr_key(&root_path, "droplets"),
            pf = jr_key(&root_path, "effects");
    /* render first: the camera's size check needs the layer count. */
    if ((s = sc_parse_render(ctx, json_object_get(root, "render"), &pr, &d->render)) ||
        (s = sc_parse_camera(ctx, camera, &pc, d->render.layers, &d->camera)) ||
        (s = sc_parse_liquid(ctx, liquid, &pl, &d->liquid)) ||
        (s = sc_parse_light(ctx, light, &plt, &d->light)) ||
        (s = sc_parse_effects(ctx, json_object_get(root, "effects"), &pf, &d->effects)) ||
        (s = sc_parse_environment(ctx, env, &pe, &d->environment)))
        return s;
    size_t object_count = 0;
    if ((s = sc_parse_objects(ctx, json_object_get(root, "objects"), &po, &sc->objects,
                              &object_count)))
        return s;
    d->object_count = object_count;
    d->objects = sc->objects;
    size_t droplet_count = 0;
    if ((s = sc_parse_droplets(ctx, droplets, &pd, &sc->droplets, &droplet_count)))
        return s;
    d->droplet_count = droplet_count;
    d->droplets = sc->droplets;
    return DR_OK;
}

/* scene_file: the file the text came from (an input), NULL for a string. */
static dr_status build(const char *text, size_t len, const char *name, const char *base_dir,
                       const char *scene_file, const dr_scene_load_desc *desc, dr_scene **out,
                       dr_error *err)
{
    sc_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.json.file = name;
    ctx.base_dir = base_dir;
    ctx.json.err = err;
    if (scene_file && sc_add_input(&ctx, NULL, scene_file) != DR_OK)
        return DR_ERR_NOMEM;
    ctx.max_droplets = desc && desc->max_droplets ? desc->max_droplets
                                                   : DR_SCENE_DEFAULT_MAX_DROPLETS;
    ctx.max_memory_bytes = desc && desc->max_memory_bytes ? desc->max_memory_bytes
                                                           : DR_SCENE_DEFAULT_MAX_MEMORY;
    ctx.max_pixel_layers = desc && desc->max_pixel_layers ? desc->max_pixel_layers
                                                           : DR_SCENE_DEFAULT_MAX_PIXEL_LAYERS;
    if (desc) {
        ctx.progress = desc->progress;
        ctx.progress_user = desc->progress_user;
    }
    if (desc && desc->has_frame) {
        if (desc->frame < 0 || desc->frame > DR_FRAME_MAX)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: dr_scene_load_desc.frame must be in [0, %lld] (got %lld)", name,
                                (long long)DR_FRAME_MAX, (long long)desc->frame);
        ctx.has_frame = 1;
        ctx.frame = desc->frame;
    }

    json_t *root;
    dr_status parsed = jr_parse(&ctx.json, text, len, &root);
    if (parsed != DR_OK) {
        free_inputs(ctx.inputs, ctx.input_count);
        return parsed;
    }
    dr_scene *sc = calloc(1, sizeof *sc);
    dr_status s = DR_OK;
    if (!sc || !(sc->name = strdup(name)) || !(sc->base_dir = strdup(base_dir)))
        s = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", name);
    if (!s)
        s = build_sections(&ctx, root, sc);
    json_decref(root);
    if (sc) { /* the scene owns the list from here, on success or failure */
        sc->inputs = ctx.inputs;
        sc->input_count = ctx.input_count;
    } else {
        free_inputs(ctx.inputs, ctx.input_count);
    }
    if (s) {
        dr_scene_destroy(sc);
        return s;
    }
    sc->data.inputs = (const char *const *)sc->inputs;
    sc->data.input_count = sc->input_count;
    sc->data.name = sc->name;
    sc->data.base_dir = sc->base_dir;
    sc->data.has_frame = ctx.has_frame;
    sc->data.frame = ctx.frame;
    sc->data.frame_dependent = ctx.frame_uses > 0;
    if (ctx.has_frame && desc && desc->require_frame_key && !sc->data.frame_dependent) {
        dr_error_set(err, DR_ERR_INVALID,
                     "%s: no key of the scene depends on the frame (docs/scene.md \"Frames\"): "
                     "every frame would be the same image",
                     sc->name);
        dr_scene_destroy(sc);
        return DR_ERR_INVALID;
    }
    sc->data.max_memory_bytes = ctx.max_memory_bytes;
    sc->data.memory_bytes = ctx.memory_used;
    hash_and_bound(text, len, sc, &ctx);
    snprintf(sc->data.hash_hex, sizeof sc->data.hash_hex, "%016llx",
             (unsigned long long)sc->data.hash);
    *out = sc;
    dr_error_clear(err);
    return DR_OK;
}

dr_status dr_scene_from_string(const char *json, const char *name_for_messages,
                               const char *base_dir, const dr_scene_load_desc *desc,
                               dr_scene **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_from_string: out is NULL");
    *out = NULL;
    if (!json)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_from_string: json is NULL");
    return build(json, strlen(json), name_for_messages ? name_for_messages : "<string>",
                 base_dir ? base_dir : ".", NULL, desc, out, err);
}

dr_status dr_scene_load(const char *path, const dr_scene_load_desc *desc, dr_scene **out,
                        dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_load: out is NULL");
    *out = NULL;
    if (!path)
        return dr_error_set(err, DR_ERR_INVALID, "dr_scene_load: path is NULL");
    FILE *f = fopen(path, "rb");
    if (!f)
        return dr_error_set(err, DR_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return dr_error_set(err, DR_ERR_IO, "%s: not a regular file", path);
    }
    size_t len = (size_t)st.st_size;
    char *text = malloc(len + 1);
    if (!text) {
        fclose(f);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for %zu bytes", path, len);
    }
    size_t got = fread(text, 1, len, f);
    fclose(f);
    if (got != len) {
        free(text);
        return dr_error_set(err, DR_ERR_IO, "%s: short read (%zu of %zu bytes)", path, got, len);
    }
    text[len] = '\0';
    /* Relative paths inside the scene are relative to its directory. */
    char *dir = strdup(path);
    if (!dir) {
        free(text);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    }
    char *slash = strrchr(dir, '/');
    if (slash == dir)
        dir[1] = '\0';
    else if (slash)
        *slash = '\0';
    else
        snprintf(dir, strlen(dir) + 1, ".");
    dr_status s = build(text, len, path, dir, path, desc, out, err);
    free(dir);
    free(text);
    return s;
}
