/* pipeline_harness.h — what the tests of the pipeline's GLSL share
 * (test_gl_pipeline_functions.c, test_gl_pipeline_shading.c): the functions
 * of pipeline_harness.comp, the scene every run shares (a liquid, a light,
 * a sky, two cameras), the uniforms as the pipeline sets them, and the
 * harness built with its permutations. */
#ifndef DROPREF_PIPELINE_HARNESS_H
#define DROPREF_PIPELINE_HARNESS_H

#include <float.h>
#include <math.h>
#include <string.h>

#include "dropref/dr_camera.h"
#include "dropref/dr_optics.h"
#include "droplet_layer.h"
#include "gl_harness.h"
#include "gl_shader.h"
#include "gl_test_util.h"
#include "harness.h"
#include "render_env.h"

#ifndef DROPREF_GL_TEST_DIR
#define DROPREF_GL_TEST_DIR "."
#endif


/* float's machine epsilon, in double. */
#define FEPS ((double)FLT_EPSILON)

enum {
    FN_CAMERA_RAY = 0, FN_SPHERE_FRONT, FN_DROPLET_LOD, FN_ENVIRONMENT, FN_OPAQUE, FN_DROPLET_LAYER,
    FN_SCREEN_BOUND
};

/* The scene every harness run shares: a liquid, a light, a sky and the two
 * cameras. */
static const dr_liquid liquid = {1.33, {0.6, 0.2, 0.08}, {0.1, 0.12, 0.15}, 0.25, 0.9};

static inline dr_light test_light(void)
{
    dr_light l;
    l.direction = unit(-0.3, -0.8, -0.5);
    l.intensity = (dr_rgb){2.5, 2.4, 2.2};
    return l;
}

static inline dr_sky test_sky(void)
{
    dr_sky s;
    memset(&s, 0, sizeof s);
    s.zenith = (dr_rgb){0.15, 0.3, 0.8};
    s.horizon = (dr_rgb){0.8, 0.85, 0.9};
    s.ground = (dr_rgb){0.25, 0.22, 0.2};
    s.has_sun = 1;
    s.sun_direction = unit(0.3, 0.8, 0.5);
    s.sun_angular_radius_degrees = 5.0;
    s.sun_radiance = (dr_rgb){40.0, 38.0, 35.0};
    return s;
}

static inline dr_camera test_camera(int ortho)
{
    dr_camera c;
    memset(&c, 0, sizeof c);
    c.type = ortho ? DR_CAMERA_ORTHOGRAPHIC : DR_CAMERA_PERSPECTIVE;
    c.position = (dr_vec3){0.3, 1.2, 4.5};
    c.look_at = (dr_vec3){0.0, 0.4, 0.0};
    c.up = (dr_vec3){0.0, 1.0, 0.0};
    c.fov_y_degrees = 45.0;
    c.ortho_height = 3.0;
    c.near_plane = 0.1;
    c.far_plane = 50.0;
    c.width = 640;
    c.height = 480;
    return c;
}

/* The single-precision values the pipeline's uniforms hold. */
static inline dr_vec3 fl3(dr_vec3 v)
{
    dr_vec3 r = {fl(v.x), fl(v.y), fl(v.z)};
    return r;
}

static inline void set3(GLuint p, const char *name, dr_vec3 v)
{
    glUniform3f(glGetUniformLocation(p, name), fl(v.x), fl(v.y), fl(v.z));
}

static inline void set_rgb3(GLuint p, const char *name, dr_rgb v)
{
    glUniform3f(glGetUniformLocation(p, name), fl(v.r), fl(v.g), fl(v.b));
}

/* The uniforms of pipeline.glsl, environment.glsl and droplet_layer.glsl, as
 * src/gl/pipeline_uniforms.c sets them. */
static inline void set_scene_uniforms(GLuint p, const dr_camera *cam, double lod_dp, int lod_cap)
{
    double view[16], proj[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    glUseProgram(p);
    glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)cam->width, (float)cam->height);
    glUniform2f(glGetUniformLocation(p, "u_sample_offset"), 0.5f, 0.5f);
    set3(p, "u_eye", cam->position);
    set3(p, "u_cam_side", (dr_vec3){view[0], view[4], view[8]});
    set3(p, "u_cam_up", (dr_vec3){view[1], view[5], view[9]});
    set3(p, "u_cam_forward", dr_camera_forward(cam));
    glUniform2f(glGetUniformLocation(p, "u_proj_scale"), fl(proj[0]), fl(proj[5]));
    glUniform1f(glGetUniformLocation(p, "u_near"), fl(cam->near_plane));
    glUniform1f(glGetUniformLocation(p, "u_far"), fl(cam->far_plane));
    dr_light l = test_light();
    set3(p, "u_light_dir", l.direction);
    set_rgb3(p, "u_light_rgb", l.intensity);
    glUniform1f(glGetUniformLocation(p, "u_n"), fl(liquid.n));
    set_rgb3(p, "u_absorption", liquid.absorption);
    set_rgb3(p, "u_diffuse", liquid.diffuse);
    glUniform1f(glGetUniformLocation(p, "u_roughness"), fl(liquid.roughness));
    glUniform1f(glGetUniformLocation(p, "u_specular_weight"), fl(liquid.specular_weight));
    glUniform1i(glGetUniformLocation(p, "u_entry_iterations"), DR_ENTRY_EXACT);
    glUniform1f(glGetUniformLocation(p, "u_lod_dp"), fl(lod_dp));
    glUniform1i(glGetUniformLocation(p, "u_lod_cap"), lod_cap);
    dr_sky s = test_sky();
    set_rgb3(p, "u_env_color", (dr_rgb){0.4, 0.5, 0.6});
    set_rgb3(p, "u_sky_zenith", s.zenith);
    set_rgb3(p, "u_sky_horizon", s.horizon);
    set_rgb3(p, "u_sky_ground", s.ground);
    glUniform1i(glGetUniformLocation(p, "u_sky_has_sun"), 1);
    set3(p, "u_sky_sun_direction", s.sun_direction);
    glUniform1f(glGetUniformLocation(p, "u_sky_sun_cos"),
                fl(cos(s.sun_angular_radius_degrees * DR_PI / 180.0)));
    set_rgb3(p, "u_sky_sun_radiance", s.sun_radiance);
}

/* The C side's camera, environment and light with every value rounded to
 * the float the uniform holds, so that the comparison measures the GLSL. */
static inline dr_camera float_camera(const dr_camera *c)
{
    dr_camera r = *c;
    r.position = fl3(c->position);
    return r;
}

static inline render_env float_env(int sky)
{
    render_env e;
    memset(&e, 0, sizeof e);
    e.type = sky ? DR_ENVIRONMENT_SKY : DR_ENVIRONMENT_CONSTANT;
    e.color = (dr_rgb){fl(0.4), fl(0.5), fl(0.6)};
    e.sky = test_sky();
    e.sky.sun_direction = fl3(e.sky.sun_direction);
    return e;
}

static inline GLuint build_harness(const char *text, int ortho, int sky)
{
    /* The core parts and the libraries the harness names (@libraries). */
    gl_stage_source stage;
    dr_error err = {0};
    if (!th_check(gl_stage_from_text(GL_COMPUTE_SHADER, "pipeline_harness.comp", text, &stage,
                                     &err) == DR_OK,
                  "assembling the pipeline harness: %s", err.message))
        return 0;
    const char *defines[16];
    int n = 0;
#define EFFECT_ON(NAME, key, bit) defines[n++] = "DR_EFFECT_" #NAME;
    DR_EFFECT_TABLE(EFFECT_ON)
#undef EFFECT_ON
    if (ortho)
        defines[n++] = "PL_CAMERA_ORTHO";
    defines[n++] = sky ? "PL_ENV=3" : "PL_ENV=0";
    GLuint program = 0;
    th_check(gl_program_build(&stage, 1, defines, n, &program, &err) == DR_OK,
             "building the pipeline harness (ortho %d, sky %d): %s", ortho, sky, err.message);
    return program;
}

/* The harness of pipeline_harness.comp read from the test directory, or
 * NULL (a failed check). */
static inline char *pipeline_harness_text(void)
{
    char *text = gtu_read_text(DROPREF_GL_TEST_DIR "/pipeline_harness.comp");
    th_check(text != NULL, "the harness shader could not be read");
    return text;
}

#endif
