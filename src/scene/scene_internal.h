/* scene_internal.h — what the files of src/scene share (not installed). */
#ifndef DROPREF_SCENE_INTERNAL_H
#define DROPREF_SCENE_INTERNAL_H

#include <jansson.h>

#include "dropref/dr_droplet_file.h"
#include "dropref/dr_scene.h"
#include "json_reader.h"

/* Everything one load needs to report errors and enforce limits. */
typedef struct sc_ctx {
    jr_reader json;       /* the scene's name in messages, and the error */
    const char *base_dir; /* relative paths are resolved against it */
    size_t max_droplets;
    size_t max_memory_bytes;
    uint64_t max_pixel_layers;
    size_t memory_used; /* droplets + meshes allocated so far */
    int has_frame;      /* loaded for a frame (dr_scene_load_desc.has_frame) */
    int64_t frame;      /* that frame; 0 without one */
    size_t frame_uses;  /* keys that depended on it (frames.c) */
    char **inputs;      /* every file read so far (malloc'ed copies) */
    size_t input_count, input_capacity;
    dr_progress_fn progress; /* dr_scene_load_desc.progress (may be NULL) */
    void *progress_user;
} sc_ctx;

/* The scene's JSON path, "$.objects[2].albedo" (json_reader.h: jr_key,
 * jr_index). The JSON values themselves are read with json_reader.h's
 * getters on &ctx->json. */
typedef jr_path sc_path;

/* "FILE: PATH: message" (path NULL: "FILE: message"); scene_load.c. Returns
 * status. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
dr_status sc_fail(sc_ctx *ctx, dr_status status, const sc_path *path, const char *fmt, ...);

/* --- the scene's own kinds of values (scene_values.c) ----------------------- */

/* [x, y, z] and [r, g, b] members (json_reader.h's rules for a member: *out
 * keeps its value when an optional one is missing). */
dr_status sc_vec3_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                         const char *key, int required, dr_vec3 *out, int *present);
dr_status sc_rgb_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *key, int required, dr_rgb *out, int *present);
dr_status sc_check_rgb_ge0(sc_ctx *ctx, const sc_path *path, dr_rgb c);
/* Each channel in [0, DR_RADIANCE_MAX] (a radiance or irradiance). */
dr_status sc_check_rgb_radiance(sc_ctx *ctx, const sc_path *path, dr_rgb c);
/* Each component in [-DR_COORDINATE_MAX, DR_COORDINATE_MAX]
 * (dr_geometry_limits.h): a point the tracer and the float depth layer can
 * hold. */
dr_status sc_check_coordinates(sc_ctx *ctx, const sc_path *path, dr_vec3 v);
dr_status sc_check_rgb_unit(sc_ctx *ctx, const sc_path *path, dr_rgb c);
/* Normalises v in place; zero length is an error. */
dr_status sc_normalize(sc_ctx *ctx, const sc_path *path, dr_vec3 *v);

/* --- memory budget (scene_load.c) ----------------------------------------- */

/* Reserves bytes against ctx->max_memory_bytes or fails naming path and what. */
dr_status sc_reserve(sc_ctx *ctx, const sc_path *path, size_t count, size_t elem_size,
                     const char *what);

/* --- input files (scene_load.c) ------------------------------------------- */

/* Remembers a file the scene reads (dr_scene_data.inputs); DR_ERR_NOMEM
 * naming path when the copy cannot be made. */
dr_status sc_add_input(sc_ctx *ctx, const sc_path *path, const char *file);

/* Resolves rel against ctx->base_dir (absolute paths stay) and checks that a
 * readable regular file is there. *out is malloc'ed. */
dr_status sc_resolve_file(sc_ctx *ctx, const sc_path *path, const char *rel, char **out);

/* --- the parts of a scene -------------------------------------------------- */

dr_status sc_parse_camera(sc_ctx *ctx, const json_t *v, const sc_path *path,
                          uint32_t layers, dr_camera *out);
dr_status sc_parse_liquid(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_liquid *out);
dr_status sc_parse_light(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_light *out);
dr_status sc_parse_effects(sc_ctx *ctx, const json_t *v, const sc_path *path, uint32_t *out);
dr_status sc_parse_render(sc_ctx *ctx, const json_t *v, const sc_path *path,
                          dr_render_settings *out);

/* Paths inside *out are malloc'ed; free with sc_environment_free. */
dr_status sc_parse_environment(sc_ctx *ctx, const json_t *v, const sc_path *path,
                               dr_environment *out);
void sc_environment_free(dr_environment *env);

/* *out is a malloc'ed array of *count objects; free with sc_objects_free. */
dr_status sc_parse_objects(sc_ctx *ctx, const json_t *v, const sc_path *path,
                           dr_object **out, size_t *count);
void sc_objects_free(dr_object *objects, size_t count);
void sc_mesh_free(dr_mesh *mesh);

/* Mesh builders (world space, outward counter-clockwise triangles). */
dr_status sc_mesh_ground(sc_ctx *ctx, const sc_path *path, double height, double cx,
                         double cz, double extent, dr_mesh *out);
dr_status sc_mesh_box(sc_ctx *ctx, const sc_path *path, dr_vec3 lo, dr_vec3 hi,
                      dr_mesh *out);
dr_status sc_mesh_torus(sc_ctx *ctx, const sc_path *path, dr_vec3 center, dr_vec3 axis,
                        double major_radius, double minor_radius, uint32_t major_segments,
                        uint32_t minor_segments, dr_mesh *out);
/* Checks a mesh file's header and declared counts against its size before
 * assimp sees it (mesh_precheck.c); bytes is the whole file. */
dr_status sc_mesh_precheck(sc_ctx *ctx, const sc_path *path, const char *file,
                           const unsigned char *bytes, size_t size);
/* Imports OBJ/PLY/STL through assimp, then scales and translates. */
dr_status sc_mesh_import(sc_ctx *ctx, const sc_path *path, const char *file, dr_vec3 scale,
                         dr_vec3 translate, dr_mesh *out);

/* *out is a malloc'ed array of *count droplets. */
dr_status sc_parse_droplets(sc_ctx *ctx, const json_t *v, const sc_path *path,
                            dr_droplet **out, size_t *count);
/* A droplet file (dr_droplet_file.h) as a scene reads it: the limits of
 * sc_alloc_droplets, the reader's messages after the scene's and path's
 * (droplet_files.c). */
dr_status sc_droplets_file(sc_ctx *ctx, const sc_path *path, const char *file,
                           dr_droplet_format format, dr_droplet **out, size_t *count);
dr_status sc_droplets_splash(sc_ctx *ctx, const json_t *v, const sc_path *path,
                             dr_droplet **out, size_t *count);
/* {"vof": PATH, ...}: droplets extracted from a VoF field (droplets_vof.c). */
dr_status sc_droplets_vof(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_droplet **out,
                          size_t *count);
/* Checks n against max_droplets and the memory budget (n = 0 is an error),
 * reserves it, then allocates the n droplets (*out NULL on failure);
 * droplet_alloc.c. Each droplet is then checked with dr_droplet_check
 * (dr_geometry_limits.h), the tracer's own rule. */
dr_status sc_alloc_droplets(sc_ctx *ctx, const sc_path *path, size_t n, dr_droplet **out);

/* --- frames (frames.c, docs/scene.md "Frames") ----------------------------- */

/* A key's text that may be a frame pattern (dr_frames.h): *out (malloc'ed)
 * is the text with the frame put in. A bad pattern, or a pattern in a scene
 * loaded without a frame, is an error naming path. *is_pattern (may be
 * NULL) tells whether it was one. */
dr_status sc_frame_text(sc_ctx *ctx, const sc_path *path, const char *text, char **out,
                        int *is_pattern);
/* A frame-dependent key that is not a pattern (the splash's "frame_time", a
 * VoF time series): an error naming path without a frame. */
dr_status sc_frame_need(sc_ctx *ctx, const sc_path *path);
/* path followed by " (frame N)", for the errors of what a pattern named. */
sc_path sc_path_frame(const sc_path *path, int64_t frame);

/* --- hashing --------------------------------------------------------------- */

#define SC_FNV1A_OFFSET UINT64_C(0xcbf29ce484222325)
uint64_t sc_fnv1a(uint64_t h, const void *bytes, size_t n);
uint64_t sc_fnv1a_double(uint64_t h, double v);
uint64_t sc_fnv1a_float(uint64_t h, float v);
uint64_t sc_fnv1a_u32(uint64_t h, uint32_t v);
/* sc_fnv1a_double of every droplet's x, y, z, r in turn. */
uint64_t sc_fnv1a_droplets(uint64_t h, const dr_droplet *d, size_t n);

#endif
