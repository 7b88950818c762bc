/* layer_stack.h — docs/model.md §9 "layers and compositing": the one
 * place where a droplet layer is weighted by the layers in front of it. The
 * model backend and the GL path's readback both composite through it. */
#ifndef DROPREF_RENDER_LAYER_STACK_H
#define DROPREF_RENDER_LAYER_STACK_H

#include "dropref/dr_render.h"
#include "dropref/dr_types.h"

typedef struct layer_stack {
    dr_rgb term[DR_TERM_COUNT]; /* Σ W_i S_i per term; DR_TERM_BACKGROUND last */
    dr_rgb weight;           /* W of the next layer */
    int refract_env;         /* env_refraction on: τ' = 0 */
} layer_stack;

void layer_stack_begin(layer_stack *s, int refract_env);

/* Adds layer i: its terms (DR_TERM_BACKGROUND ignored) and its transmittance. */
void layer_stack_add(layer_stack *s, const dr_rgb term[DR_TERM_COUNT], dr_rgb transmittance);

/* 1 when nothing behind the layers added so far can be seen. */
int layer_stack_opaque(const layer_stack *s);

/* Adds what lies behind all layers (opaque surface or environment). */
void layer_stack_end(layer_stack *s, dr_rgb background);

#endif
