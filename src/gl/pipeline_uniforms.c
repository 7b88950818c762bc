/* pipeline_uniforms.c — the uniforms of every stage, and the camera of one
 * pass (the sample's jitter folded into the projection). */
#include <math.h>

#include "dropref/dr_camera.h"
#include "pipeline_internal.h"

static void set_vec3(const pl_program *p, pl_uniform u, dr_vec3 v)
{
    glUniform3f(p->loc[u], (float)v.x, (float)v.y, (float)v.z);
}

void pl_set_rgb(const pl_program *p, pl_uniform u, dr_rgb v)
{
    glUniform3f(p->loc[u], (float)v.r, (float)v.g, (float)v.b);
}

void pl_set_uniforms(const pl_frame *f, const pl_program *p)
{
    const dr_scene_data *s = f->scene;
    const dr_camera *cam = &s->camera;
    double view[16], proj[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    glUniformMatrix4fv(p->loc[PL_U_VIEW_PROJ], 1, GL_FALSE, f->view_proj);
    glUniform2f(p->loc[PL_U_VIEWPORT], (float)f->width, (float)f->height);
    glUniform2f(p->loc[PL_U_SAMPLE_OFFSET], f->sample_offset[0], f->sample_offset[1]);
    set_vec3(p, PL_U_EYE, cam->position);
    dr_vec3 side = {view[0], view[4], view[8]}, up = {view[1], view[5], view[9]};
    dr_vec3 fwd = dr_camera_forward(cam);
    set_vec3(p, PL_U_CAM_SIDE, side);
    set_vec3(p, PL_U_CAM_UP, up);
    set_vec3(p, PL_U_CAM_FORWARD, fwd);
    glUniform2f(p->loc[PL_U_PROJ_SCALE], (float)proj[0], (float)proj[5]);
    glUniform1f(p->loc[PL_U_NEAR], (float)cam->near_plane);
    glUniform1f(p->loc[PL_U_FAR], (float)cam->far_plane);
    pl_env_uniforms(p, f->env);
    set_vec3(p, PL_U_LIGHT_DIR, s->light.direction);
    pl_set_rgb(p, PL_U_LIGHT_RGB, s->light.intensity);
    glUniform1f(p->loc[PL_U_N], (float)s->liquid.n);
    pl_set_rgb(p, PL_U_ABSORPTION, s->liquid.absorption);
    pl_set_rgb(p, PL_U_DIFFUSE, s->liquid.diffuse);
    glUniform1f(p->loc[PL_U_ROUGHNESS], (float)s->liquid.roughness);
    glUniform1f(p->loc[PL_U_SPECULAR_WEIGHT], (float)s->liquid.specular_weight);
    glUniform1i(p->loc[PL_U_ENTRY_ITERATIONS], f->plan->entry_iterations);
    glUniform1f(p->loc[PL_U_LOD_DP], (float)s->render.lod_dp);
    glUniform1i(p->loc[PL_U_LOD_CAP], f->level_cap);
    glUniform4fv(p->loc[PL_U_FRUSTUM], 6, f->frustum);
    glUniform1i(p->loc[PL_U_FOOTPRINT_LIMIT], DR_GL_FOOTPRINT_LIMIT);
    glUniform1i(p->loc[PL_U_OPAQUE_DEPTH], PL_UNIT_OPAQUE_DEPTH);
    glUniform1i(p->loc[PL_U_LAYER_DEPTH], PL_UNIT_LAYER_DEPTH);
    glUniform1i(p->loc[PL_U_PREV_DEPTH], PL_UNIT_LAYER_DEPTH);
    glUniform1i(p->loc[PL_U_LAYER_ID], PL_UNIT_LAYER_ID);
}

void pl_frame_set_sample(pl_frame *f, double ox, double oy)
{
    const dr_camera *cam = &f->scene->camera;
    double view[16], proj[16], m[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    /* Translate NDC so the sample point (i + ox, j + oy) lands on GL's
     * pixel centre: dx = 2(½ − ox)/w, dy = 2(oy − ½)/h (image y is down). */
    double dx = 2.0 * (0.5 - ox) / cam->width, dy = 2.0 * (oy - 0.5) / cam->height;
    for (int c = 0; c < 4; c++) {
        proj[c * 4 + 0] += dx * proj[c * 4 + 3];
        proj[c * 4 + 1] += dy * proj[c * 4 + 3];
    }
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            double sum = 0.0;
            for (int k = 0; k < 4; k++)
                sum += proj[k * 4 + r] * view[c * 4 + k];
            m[c * 4 + r] = sum;
        }
    for (int i = 0; i < 16; i++)
        f->view_proj[i] = (float)m[i];
    /* Frustum planes (Gribb–Hartmann): row3 ± row0, row3 ± row1, row3 ± row2. */
    for (int pl = 0; pl < 6; pl++) {
        int row = pl / 2;
        double sign = (pl % 2) ? -1.0 : 1.0;
        double q[4];
        for (int c = 0; c < 4; c++)
            q[c] = m[c * 4 + 3] + sign * m[c * 4 + row];
        double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (int c = 0; c < 4; c++)
            f->frustum[pl * 4 + c] = (float)(q[c] / len);
    }
    f->sample_offset[0] = (float)ox;
    f->sample_offset[1] = (float)oy;
}

