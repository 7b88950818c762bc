/* pipeline_composite.c — the CPU composite of the peeled layers through
 * layer_stack_* (docs/model.md §9, the model's own rule), the auxiliary
 * layers of the pixel-centre pass, and the per-pixel means.
 *
 * spp = 1 writes the one pass's terms straight into the result planes;
 * spp > 1 adds each pass to double sums (as the model accumulates), so that
 * beauty = Σ term layers + background holds for the means as it does for
 * every sample. */
#include <stdlib.h>
#include <string.h>

#include "layer_stack.h"
#include "pipeline_internal.h"

dr_status pl_accumulator_init(pl_accumulator *a, const result_planes *planes, uint32_t spp,
                              size_t pixels)
{
    memset(a, 0, sizeof *a);
    a->planes = *planes;
    a->spp = spp;
    a->pixels = pixels;
    a->beauty_sum = calloc(pixels * 3, sizeof *a->beauty_sum);
    a->covered = calloc(pixels, sizeof *a->covered);
    if (spp > 1) {
        a->beauty_sq = calloc(pixels * 3, sizeof *a->beauty_sq);
        a->term_sum = calloc(pixels * 3 * DR_TERM_COUNT, sizeof *a->term_sum);
    }
    if (!a->beauty_sum || !a->covered || (spp > 1 && (!a->beauty_sq || !a->term_sum))) {
        pl_accumulator_release(a);
        return DR_ERR_NOMEM;
    }
    return DR_OK;
}

void pl_accumulator_release(pl_accumulator *a)
{
    free(a->term_sum);
    free(a->beauty_sum);
    free(a->beauty_sq);
    free(a->covered);
    memset(a, 0, sizeof *a);
}

/* Layers 0 .. layers_drawn − 1 of one pass (a later layer is absent). */
void pl_composite_pass(const pl_pass_output *o, int width, int height, int shaded_layers,
                       int refract_env, pl_accumulator *a)
{
    for (int gy = 0; gy < height; gy++) {
        int j = height - 1 - gy; /* GL row gy is image row j */
        for (int i = 0; i < width; i++) {
            size_t g = ((size_t)gy * (size_t)width + (size_t)i) * 4;
            size_t p = (size_t)j * (size_t)width + (size_t)i;
            layer_stack stack;
            layer_stack_begin(&stack, refract_env);
            int hit = 0;
            for (int k = 0; k < o->layers_drawn && k < shaded_layers; k++) {
                float *const *t = o->layer[k];
                if (t[PL_ALPHA_COVERED][g + 3] == 0.0f)
                    break; /* peeling: no layer k means no layer k + 1 */
                dr_rgb term[DR_TERM_COUNT];
                for (int q = 0; q < DR_TERM_BACKGROUND; q++) {
                    term[q].r = t[q][g];
                    term[q].g = t[q][g + 1];
                    term[q].b = t[q][g + 2];
                }
                term[DR_TERM_BACKGROUND].r = term[DR_TERM_BACKGROUND].g =
                    term[DR_TERM_BACKGROUND].b = 0.0;
                dr_rgb tau = {t[PL_ALPHA_TAU_R][g + 3], t[PL_ALPHA_TAU_G][g + 3],
                              t[PL_ALPHA_TAU_B][g + 3]};
                layer_stack_add(&stack, term, tau);
                hit = 1;
            }
            if (!layer_stack_opaque(&stack)) {
                dr_rgb bg = {o->opaque_color[g], o->opaque_color[g + 1], o->opaque_color[g + 2]};
                layer_stack_end(&stack, bg);
            }
            double b[3] = {0.0, 0.0, 0.0};
            for (int q = 0; q < DR_TERM_COUNT; q++) {
                double v[3] = {stack.term[q].r, stack.term[q].g, stack.term[q].b};
                for (int c = 0; c < 3; c++) {
                    if (a->term_sum)
                        a->term_sum[((size_t)q * 3 + (size_t)c) * a->pixels + p] += v[c];
                    else
                        a->planes.layer[q][c][p] = (float)v[c];
                    b[c] += v[c];
                }
            }
            for (int c = 0; c < 3; c++) {
                a->beauty_sum[3 * p + (size_t)c] += b[c];
                if (a->beauty_sq)
                    a->beauty_sq[3 * p + (size_t)c] += b[c] * b[c];
            }
            a->covered[p] += (uint32_t)hit;
        }
    }
}

/* depth.Z, normal, id, layers.count from the pixel-centre pass (§11);
 * layers from layers_drawn on are absent. */
void pl_aux_layers(const pl_pass_output *o, int width, int height, const result_planes *pl)
{
    for (int gy = 0; gy < height; gy++) {
        int j = height - 1 - gy;
        for (int i = 0; i < width; i++) {
            size_t g = ((size_t)gy * (size_t)width + (size_t)i) * 4;
            size_t p = (size_t)j * (size_t)width + (size_t)i;
            int count = 0;
            for (int k = 0; k < o->layers_drawn; k++) {
                if (o->layer[k][PL_ALPHA_COVERED][g + 3] == 0.0f)
                    break;
                count++;
            }
            if (count > 0) {
                pl->depth[p] = o->layer[0][PL_ALPHA_VIEW_DEPTH][g + 3];
                for (int c = 0; c < 3; c++)
                    pl->normal[c][p] = o->layer[0][PL_TARGET_NORMAL][g + (size_t)c];
                pl->id[p] = o->layer[0][PL_ALPHA_DROPLET_INDEX][g + 3];
            } else {
                pl->depth[p] = o->opaque_color[g + 3];
                for (int c = 0; c < 3; c++)
                    pl->normal[c][p] = o->opaque_normal[g + (size_t)c];
                pl->id[p] = -1.0f;
            }
            pl->layer_count[p] = (float)count;
        }
    }
}

void pl_accumulator_finish(const pl_accumulator *a)
{
    for (size_t p = 0; p < a->pixels; p++) {
        /* spp = 1 wrote the terms already; the round trip through double is exact. */
        dr_rgb term_sums[DR_TERM_COUNT];
        for (int t = 0; t < DR_TERM_COUNT; t++) {
            double v[3];
            for (int c = 0; c < 3; c++)
                v[c] = a->term_sum ? a->term_sum[((size_t)t * 3 + (size_t)c) * a->pixels + p]
                                   : (double)a->planes.layer[t][c][p];
            term_sums[t] = (dr_rgb){v[0], v[1], v[2]};
        }
        const double *bs = a->beauty_sum + 3 * p;
        dr_rgb bsum = {bs[0], bs[1], bs[2]}, bsq = {0.0, 0.0, 0.0};
        if (a->beauty_sq)
            bsq = (dr_rgb){a->beauty_sq[3 * p], a->beauty_sq[3 * p + 1], a->beauty_sq[3 * p + 2]};
        result_finish_pixel(&a->planes, p, a->spp, DR_TERM_COUNT, term_sums, bsum, bsq, a->covered[p]);
    }
}
