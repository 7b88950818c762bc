/* dr_scene.h — a scene: camera, liquid, light, environment, opaque objects,
 * droplets and render settings, read from a "dropref-scene/1" JSON file
 * (docs/scene.md) or built in (dr_scene_demo).
 *
 * Everything in dr_scene_data has been validated at load time: finite, in
 * domain, paths resolved and checked to exist. The renderer reads the struct
 * directly; it lives as long as the dr_scene.
 */
#ifndef DROPREF_DR_SCENE_H
#define DROPREF_DR_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_camera.h"
#include "dropref/dr_error.h"
#include "dropref/dr_progress.h"
#include "dropref/dr_tables.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The format string a scene file must carry in its "format" key. */
#define DR_SCENE_FORMAT "dropref-scene/1"

/* The largest radiance or irradiance a scene may give: light intensity,
 * environment colours, sky and sun, environment image texels. With the
 * model's largest gain (a sharp specular lobe seen at grazing incidence,
 * about 1e5 at roughness 1e-3) and specular_weight <= 100, every output
 * channel, and its square in the variance layer, stays finite in float. */
#define DR_RADIANCE_MAX 1e9

/* Which terms of the model are drawn (all on by default): DR_EFFECT_<NAME>
 * = 1 << bit for each row of DR_EFFECT_TABLE (dr_tables.h). */
typedef enum dr_effect {
#define DR_EFFECT_ROW(NAME, key, bit) DR_EFFECT_##NAME = 1u << (bit),
    DR_EFFECT_TABLE(DR_EFFECT_ROW)
#undef DR_EFFECT_ROW
#define DR_EFFECT_ROW(NAME, key, bit) +1
    DR_EFFECT_COUNT = 0 DR_EFFECT_TABLE(DR_EFFECT_ROW),
#undef DR_EFFECT_ROW
    DR_EFFECT_ALL = (1u << DR_EFFECT_COUNT) - 1u
} dr_effect;

/* The scene key of effect bit `bit` ("front_diffuse" for bit 0, ...), NULL
 * past the last. */
const char *dr_effect_name(unsigned bit);

/* The names of the effects that are on, comma-separated ("none" when none
 * is), cut to fit `size` bytes. */
void dr_effects_describe(uint32_t effects, char *buf, size_t size);

/* The liquid all droplets are made of. */
typedef struct dr_liquid {
    double n;               /* relative refractive index, [1, 100] */
    dr_rgb absorption;      /* Beer coefficient chi per world unit, >= 0 */
    dr_rgb diffuse;         /* Lambert colour, each in [0, 1] */
    double roughness;       /* Beckmann RMS slope m of Cook-Torrance, [1e-3, 100] */
    double specular_weight; /* scale of the Cook-Torrance term, [0, 100] */
} dr_liquid;

/* The sun's mean angular radius in degrees: the default of a light's
 * angular_radius_degrees. */
#define DR_SUN_ANGULAR_RADIUS_DEGREES 0.2665

/* One directional light. */
typedef struct dr_light {
    dr_vec3 direction; /* propagation direction (from the light), unit length */
    dr_rgb intensity;  /* irradiance on a surface facing the light, [0, DR_RADIANCE_MAX] */
    /* Angular radius of the light's disc, [0, 90) degrees (default the
     * sun's). The model and GL backends treat the light as a delta (the
     * method's directional light); the physical backend draws a disc of
     * uniform radiance E / (π sin² radius), 0 = a delta there too. */
    double angular_radius_degrees;
} dr_light;

typedef enum dr_environment_type {
    DR_ENVIRONMENT_CONSTANT = 0,
    DR_ENVIRONMENT_CUBEMAP = 1,
    DR_ENVIRONMENT_LATLONG = 2,
    DR_ENVIRONMENT_SKY = 3
} dr_environment_type;

/* Cube faces in GL order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + index). */
typedef enum dr_cube_face {
    DR_CUBE_PX = 0,
    DR_CUBE_NX,
    DR_CUBE_PY,
    DR_CUBE_NY,
    DR_CUBE_PZ,
    DR_CUBE_NZ,
    DR_CUBE_FACE_COUNT
} dr_cube_face;

/* The scene key of cube face `face` ("px", "nx", "py", "ny", "pz", "nz",
 * in dr_cube_face order), NULL past the last. */
const char *dr_cube_face_key(int face);

/* A procedural sky, world +y up (docs/model.md §10 "sky radiance" is the
 * exact formula). */
typedef struct dr_sky {
    dr_rgb zenith;         /* radiance straight up */
    dr_rgb horizon;        /* radiance at the horizon, from above */
    dr_rgb ground;         /* radiance of every direction below the horizon */
    int has_sun;           /* 0: no sun disc */
    dr_vec3 sun_direction; /* unit vector TOWARD the sun */
    double sun_angular_radius_degrees; /* (0, 90) */
    dr_rgb sun_radiance;   /* added inside the disc, >= 0 */
} dr_sky;

typedef struct dr_environment {
    dr_environment_type type;
    dr_rgb color;                          /* CONSTANT: radiance, >= 0 */
    const char *faces[DR_CUBE_FACE_COUNT]; /* CUBEMAP: resolved image paths */
    const char *path;                      /* LATLONG: resolved image path */
    dr_sky sky;                            /* SKY */
} dr_environment;


typedef enum dr_object_kind {
    DR_OBJECT_GROUND = 0, /* a large finite quad, normal +y */
    DR_OBJECT_BOX = 1,
    DR_OBJECT_TYRE = 2,   /* a torus */
    DR_OBJECT_MESH = 3    /* imported from a file */
} dr_object_kind;

/* An opaque Lambert object, already triangulated in world space. */
typedef struct dr_object {
    dr_object_kind kind;
    dr_mesh mesh; /* mesh.albedo is the object's albedo */
} dr_object;

/* Named dr_scene_* to stay apart from the tracer's dr_silhouette (dr_trace.h),
 * which carries the pole vector as well. */
typedef enum dr_scene_silhouette {
    DR_SCENE_SILHOUETTE_EXACT = 0,     /* the true tangent-cone silhouette */
    DR_SCENE_SILHOUETTE_HEMISPHERE = 1 /* the paper's tessellated hemisphere */
} dr_scene_silhouette;

typedef enum dr_scene_pole {
    DR_SCENE_POLE_EYE = 0,      /* hemisphere pole toward the eye */
    DR_SCENE_POLE_VIEW_AXIS = 1 /* hemisphere pole along -view axis */
} dr_scene_pole;

/* What the GL backend rasterises for a droplet (its option "geometry",
 * dr_backend.h). */
typedef enum dr_scene_gl_geometry {
    DR_SCENE_GL_TESSELLATION = 0, /* the paper's tessellated visible cap */
    DR_SCENE_GL_IMPOSTOR = 1      /* a ray-cast sphere impostor */
} dr_scene_gl_geometry;

typedef struct dr_render_settings {
    uint32_t spp;       /* samples per pixel, >= 1 (default 4) */
    uint64_t seed;      /* sampling seed (default 0) */
    uint32_t layers;    /* depth-peeling layers K, >= 1 (default 4) */
    double lod_dp;      /* allowed silhouette error in pixels, [1e-3, 1e3] (default 0.5) */
    dr_scene_silhouette silhouette;           /* default EXACT */
    dr_scene_pole hemisphere_pole; /* default EYE */
    dr_scene_gl_geometry gl_geometry; /* default TESSELLATION */
} dr_render_settings;

typedef struct dr_scene_data {
    const char *name;     /* the file path, name_for_messages or "demo" */
    const char *base_dir; /* where relative paths were resolved from */
    dr_camera camera;
    dr_liquid liquid;
    dr_light light;
    dr_environment environment;
    size_t object_count;
    const dr_object *objects;
    size_t droplet_count; /* >= 1 */
    const dr_droplet *droplets;
    dr_vec3 droplet_bounds_min; /* axis-aligned box of all spheres */
    dr_vec3 droplet_bounds_max;
    double droplet_radius_max;
    uint32_t effects; /* dr_effect bits */
    dr_render_settings render;
    /* dr_scene_load_desc.max_memory_bytes (or its default), and the bytes
     * the droplets and meshes took of it: a renderer holds its image to
     * the rest before allocating it. */
    size_t max_memory_bytes;
    size_t memory_bytes;
    /* Every file the scene was read from: the scene file itself
     * (dr_scene_load only), then the droplet files, meshes and environment
     * images as resolved paths, so that no output can replace one. */
    size_t input_count;
    const char *const *inputs;
    /* FNV-1a 64 of the scene text bytes, then of every droplet and every
     * mesh (doubles / floats / indices as little-endian bytes). */
    uint64_t hash;
    char hash_hex[17]; /* the same, 16 lower-case hex digits */
    /* Frames (docs/scene.md "Frames"): has_frame and frame as loaded
     * (dr_scene_load_desc); frame_dependent: some key of the scene depends
     * on the frame (a pattern in a droplet path, a VoF time series, the
     * splash's frame_time). */
    int has_frame;
    int64_t frame;
    int frame_dependent;
} dr_scene_data;

typedef struct dr_scene dr_scene;

/* Limits; zero fields mean the defaults below. */
typedef struct dr_scene_load_desc {
    size_t max_droplets;      /* default DR_SCENE_DEFAULT_MAX_DROPLETS */
    size_t max_memory_bytes;  /* droplets + meshes + a render's image planes;
                                 default DR_SCENE_DEFAULT_MAX_MEMORY */
    uint64_t max_pixel_layers; /* width * height * layers; default DR_SCENE_DEFAULT_MAX_PIXEL_LAYERS */
    /* Nonzero: load the scene for frame `frame` (0..DR_FRAME_MAX, dr_frames.h) of
     * its time series (docs/scene.md "Frames"). Zero: a scene with a
     * frame-dependent key is an error naming that key. */
    int has_frame;
    int64_t frame;
    /* With has_frame, nonzero: a scene no key of which depends on the frame
     * is an error (every frame of the series would be the same image). */
    int require_frame_key;
    /* The load's long steps (dr_progress.h): each droplet file read
     * (DR_PROGRESS_DROPLET_FILE), then the hash and bounds
     * (DR_PROGRESS_SCENE_HASH). May be NULL. */
    dr_progress_fn progress;
    void *progress_user;
} dr_scene_load_desc;

#define DR_SCENE_DEFAULT_MAX_DROPLETS ((size_t)100000000)
#define DR_SCENE_DEFAULT_MAX_MEMORY ((size_t)4 << 30)
#define DR_SCENE_DEFAULT_MAX_PIXEL_LAYERS ((uint64_t)1 << 31)

/* Reads a scene file. Relative paths inside are resolved against the
 * directory of path. desc may be NULL. */
dr_status dr_scene_load(const char *path, const dr_scene_load_desc *desc,
                        dr_scene **out, dr_error *err);

/* Reads a scene from a NUL-terminated JSON text. name_for_messages prefixes
 * error messages (NULL: "<string>"); base_dir resolves relative paths (NULL:
 * the current directory). desc may be NULL. */
dr_status dr_scene_from_string(const char *json, const char *name_for_messages,
                               const char *base_dir, const dr_scene_load_desc *desc,
                               dr_scene **out, dr_error *err);

/* The built-in scene: a tyre rolling on a wet ground plane throwing a splash
 * under a procedural sky. Zero fields mean the defaults. */
typedef struct dr_scene_demo_desc {
    uint32_t width;       /* default 1280 */
    uint32_t height;      /* default 720 */
    size_t droplet_count; /* default 200000 */
    uint64_t seed;        /* splash seed, default 1 */
} dr_scene_demo_desc;

dr_status dr_scene_demo(const dr_scene_demo_desc *desc, dr_scene **out, dr_error *err);

/* The JSON text a demo scene is built from (NUL-terminated, malloc'ed; free
 * it with free()). The same text in a file loads to the same scene. */
dr_status dr_scene_demo_json(const dr_scene_demo_desc *desc, char **out_json,
                             dr_error *err);

void dr_scene_destroy(dr_scene *scene);

const dr_scene_data *dr_scene_get(const dr_scene *scene);

#ifdef __cplusplus
}
#endif
#endif
