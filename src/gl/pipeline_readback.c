/* pipeline_readback.c — which targets a layer needs on the host, the host
 * buffers of one pass, and reading them back. */
#include <stdlib.h>
#include <string.h>

#include "pipeline_internal.h"

void pl_read_target(GLuint fbo, int attachment, int w, int h, float *dst)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer((GLenum)(GL_COLOR_ATTACHMENT0 + attachment));
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, dst);
}

unsigned pl_layer_targets(int k, int shaded_layers, unsigned what)
{
    unsigned need = 0;
    if ((what & PL_PASS_TERMS) && k < shaded_layers)
        need |= PL_TERM_TARGETS | 1u << PL_ALPHA_TAU_R | 1u << PL_ALPHA_TAU_G | 1u << PL_ALPHA_TAU_B |
                1u << PL_ALPHA_COVERED;
    if (what & PL_PASS_AUX) {
        need |= 1u << PL_ALPHA_COVERED; /* layers.count */
        if (k == 0)
            need |= 1u << PL_ALPHA_VIEW_DEPTH | 1u << PL_ALPHA_DROPLET_INDEX | 1u << PL_TARGET_NORMAL;
    }
    return need;
}

size_t pl_pass_output_planes(int layers, int shaded_layers)
{
    size_t planes = 8; /* opaque colour and normal, 4 floats each */
    for (int k = 0; k < layers; k++) {
        unsigned need = pl_layer_targets(k, shaded_layers, PL_PASS_TERMS | PL_PASS_AUX);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            planes += (need & (1u << t)) ? 4 : 0;
    }
    return planes;
}

dr_status pl_pass_output_alloc(pl_pass_output *o, int width, int height, int layers,
                               int shaded_layers)
{
    memset(o, 0, sizeof *o);
    size_t n = (size_t)width * (size_t)height * 4;
    o->opaque_color = malloc(n * sizeof(float));
    o->opaque_normal = malloc(n * sizeof(float));
    if (!o->opaque_color || !o->opaque_normal)
        return DR_ERR_NOMEM;
    for (int k = 0; k < layers; k++) {
        unsigned need = pl_layer_targets(k, shaded_layers, PL_PASS_TERMS | PL_PASS_AUX);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            if ((need & (1u << t)) && !(o->layer[k][t] = malloc(n * sizeof(float))))
                return DR_ERR_NOMEM;
    }
    return DR_OK;
}

void pl_pass_output_free(pl_pass_output *o)
{
    free(o->opaque_color);
    free(o->opaque_normal);
    for (int k = 0; k < DR_GL_MAX_LAYERS; k++)
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            free(o->layer[k][t]);
    memset(o, 0, sizeof *o);
}
