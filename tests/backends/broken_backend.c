/* broken_backend.c — the conformance body's negative control: a test-only
 * backend that breaks two of the rules every backend keeps (its radiance
 * layers do not sum to the beauty; at one sample per pixel its coverage A
 * and its id layer disagree). The conformance test must find both. */
#include "backend.h"
#include "render_result.h"

static const char *const layers[1] = {"nothing"};

static dr_status broken_render(const render_plan *plan, dr_image **out, dr_stats *stats,
                               dr_error *err)
{
    (void)stats;
    result_planes pl;
    dr_status st = render_result_create(plan, 0, out, &pl, err);
    if (st != DR_OK)
        return st;
    size_t pixels = (size_t)plan->scene->camera.width * plan->scene->camera.height;
    for (size_t p = 0; p < pixels; p++) {
        pl.beauty[0][p] = pl.beauty[1][p] = pl.beauty[2][p] = 1.0f; /* the layer holds 0 */
        pl.beauty[3][p] = 1.0f;                                    /* covered ... */
        pl.id[p] = -1.0f;                                          /* ... by no droplet */
        pl.depth[p] = 1.0f;
    }
    return DR_OK;
}

const backend_ops broken_backend = {
    .info = {
        .name = "broken",
        .summary = "test only: breaks the conformance rules on purpose",
        .caps = DR_BACKEND_CAP_EXACT_OUTLINE | DR_BACKEND_CAP_HEMISPHERE_OUTLINE,
        .layers = layers,
        .layer_count = 1,
    },
    .render = broken_render,
};
