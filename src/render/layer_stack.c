/* layer_stack.c — docs/model.md §9. */
#include "layer_stack.h"

#include <string.h>

#include "render_rgb.h"

void layer_stack_begin(layer_stack *s, int refract_env)
{
    memset(s, 0, sizeof *s);
    s->weight = rgb_all(1.0);
    s->refract_env = refract_env;
}

void layer_stack_add(layer_stack *s, const dr_rgb term[DR_TERM_COUNT], dr_rgb transmittance)
{
    for (int t = 0; t < DR_TERM_BACKGROUND; t++)
        s->term[t] = rgb_add(s->term[t], rgb_mul(s->weight, term[t]));
    /* τ' = 0 with env_refraction on (the refracted environment stands in for
     * everything behind), τ' = τ otherwise. */
    s->weight = s->refract_env ? rgb_all(0.0) : rgb_mul(s->weight, transmittance);
}

int layer_stack_opaque(const layer_stack *s)
{
    return s->weight.r == 0.0 && s->weight.g == 0.0 && s->weight.b == 0.0;
}

void layer_stack_end(layer_stack *s, dr_rgb background)
{
    s->term[DR_TERM_BACKGROUND] = rgb_mul(s->weight, background);
}
