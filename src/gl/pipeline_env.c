/* pipeline_env.c — the environment of docs/model.md §10 on the GPU: the
 * images the oracle loaded (render_env_init), uploaded unchanged, and the
 * uniforms of environment.glsl. */
#include <math.h>

#include "pipeline_internal.h"

static void set_filtering(GLenum target, GLint wrap_s)
{
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, wrap_s);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
}

dr_status pl_env_upload(const render_env *env, pl_env_gpu *out, dr_error *err)
{
    out->cube = out->latlong = 0;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    /* No cross-face filtering: the oracle filters inside one face. */
    glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    if (env->type == DR_ENVIRONMENT_CUBEMAP) {
        glGenTextures(1, &out->cube);
        glActiveTexture(GL_TEXTURE0 + PL_UNIT_CUBE);
        glBindTexture(GL_TEXTURE_CUBE_MAP, out->cube);
        /* Faces top row first: GL's t = 0 is the first row uploaded, which
         * is the oracle's face row 0 (docs/model.md §10). */
        for (int f = 0; f < DR_CUBE_FACE_COUNT; f++)
            glTexImage2D((GLenum)(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGB32F,
                         env->faces[f].width, env->faces[f].height, 0, GL_RGB, GL_FLOAT,
                         env->faces[f].rgb);
        set_filtering(GL_TEXTURE_CUBE_MAP, GL_CLAMP_TO_EDGE);
    } else if (env->type == DR_ENVIRONMENT_LATLONG) {
        glGenTextures(1, &out->latlong);
        glActiveTexture(GL_TEXTURE0 + PL_UNIT_LATLONG);
        glBindTexture(GL_TEXTURE_2D, out->latlong);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, env->latlong.width, env->latlong.height, 0,
                     GL_RGB, GL_FLOAT, env->latlong.rgb);
        set_filtering(GL_TEXTURE_2D, GL_REPEAT);
    }
    glActiveTexture(GL_TEXTURE0);
    return gl_check("environment upload", err);
}

void pl_env_release(pl_env_gpu *g)
{
    if (g->cube)
        glDeleteTextures(1, &g->cube);
    if (g->latlong)
        glDeleteTextures(1, &g->latlong);
    g->cube = g->latlong = 0;
}

void pl_env_uniforms(const pl_program *p, const render_env *env)
{
    pl_set_rgb(p, PL_U_ENV_COLOR, env->color);
    glUniform1i(p->loc[PL_U_ENV_CUBE], PL_UNIT_CUBE);
    glUniform1i(p->loc[PL_U_ENV_LATLONG], PL_UNIT_LATLONG);
    const dr_sky *sky = &env->sky;
    pl_set_rgb(p, PL_U_SKY_ZENITH, sky->zenith);
    pl_set_rgb(p, PL_U_SKY_HORIZON, sky->horizon);
    pl_set_rgb(p, PL_U_SKY_GROUND, sky->ground);
    glUniform1i(p->loc[PL_U_SKY_HAS_SUN], sky->has_sun ? 1 : 0);
    glUniform3f(p->loc[PL_U_SKY_SUN_DIRECTION], (float)sky->sun_direction.x,
                (float)sky->sun_direction.y, (float)sky->sun_direction.z);
    glUniform1f(p->loc[PL_U_SKY_SUN_COS], (float)cos(sky->sun_angular_radius_degrees * DR_PI / 180.0));
    pl_set_rgb(p, PL_U_SKY_SUN_RADIANCE, sky->sun_radiance);
}
