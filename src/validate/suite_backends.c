/* suite_backends.c — the backends a suite names (docs/suite.md "Backends"):
 * a backend of the registry with its options, "BACKEND" or
 * "BACKEND:key=value,...", where the key silhouette=exact|hemisphere sets
 * the outline and every other key is the backend's own option
 * (dr_backend.h); and the named variants below, each one such spec. */
#include <stdio.h>
#include <string.h>

#include "suite_internal.h"

/* The tessellated GL rows draw hemispheres, the model rows name their
 * outline; the plain "gl" has the paper's interpolated normals,
 * "gl-exact-normal" the per-fragment sphere normal (docs/model.md §12):
 * what is left of the difference then is the outline and float arithmetic;
 * "gl-impostor" draws ray-cast sphere impostors, the scene's outline with
 * the exact normal: float arithmetic only; "physical" is what physics says
 * (path traced exact spheres, dr_physical.h) at the case's spp, its
 * variance layer there for the z-test (docs/suite.md). */
static const struct {
    const char *name, *spec;
} variants[] = {
    {"gl", "gl:geometry=tessellation,silhouette=hemisphere"},
    {"gl-exact-normal", "gl:geometry=tessellation,exact_normal,silhouette=hemisphere"},
    {"gl-impostor", "gl:geometry=impostor"},
    {"model", "model:silhouette=hemisphere"},
    {"model-exact", "model:silhouette=exact"},
    {"physical", "physical:silhouette=exact"},
};
enum { VARIANT_COUNT = sizeof variants / sizeof variants[0] };

size_t dr_suite_backend_count(void) { return VARIANT_COUNT; }

const char *dr_suite_backend_name(size_t index)
{
    return index < VARIANT_COUNT ? variants[index].name : NULL;
}

/* Takes "silhouette=..." out of the option list into b->silhouette and
 * keeps the rest as the backend's options. */
static int split_options(const char *text, suite_backend *b, char *why, size_t why_size)
{
    b->options[0] = '\0';
    size_t used = 0;
    for (const char *p = text; p && *p;) {
        const char *comma = strchr(p, ',');
        size_t n = comma ? (size_t)(comma - p) : strlen(p);
        if (n > 11 && strncmp(p, "silhouette=", 11) == 0) {
            if (n == 16 && strncmp(p + 11, "exact", 5) == 0)
                b->silhouette = DR_RENDER_SILHOUETTE_EXACT;
            else if (n == 21 && strncmp(p + 11, "hemisphere", 10) == 0)
                b->silhouette = DR_RENDER_SILHOUETTE_HEMISPHERE;
            else {
                snprintf(why, why_size, "silhouette must be exact or hemisphere (got '%.*s')",
                         (int)(n - 11), p + 11);
                return 0;
            }
        } else {
            if (used + n + 2 > sizeof b->options) {
                snprintf(why, why_size, "the options are longer than %zu bytes",
                         sizeof b->options - 1);
                return 0;
            }
            used += (size_t)snprintf(b->options + used, sizeof b->options - used, "%s%.*s",
                                     used ? "," : "", (int)n, p);
        }
        p = comma ? comma + 1 : p + n;
    }
    return 1;
}

int suite_backend_parse(const char *spec, suite_backend *out, char *why, size_t why_size)
{
    memset(out, 0, sizeof *out);
    if (!spec || strlen(spec) >= sizeof out->name) {
        snprintf(why, why_size, "a backend spec is at most %zu bytes", sizeof out->name - 1);
        return 0;
    }
    snprintf(out->name, sizeof out->name, "%s", spec);
    for (size_t i = 0; i < VARIANT_COUNT; i++)
        if (strcmp(spec, variants[i].name) == 0)
            spec = variants[i].spec;
    const char *colon = strchr(spec, ':');
    size_t n = colon ? (size_t)(colon - spec) : strlen(spec);
    char backend[64];
    snprintf(backend, sizeof backend, "%.*s", (int)n, spec);
    dr_error err;
    if (dr_backend_find(backend, &out->backend, &err) != DR_OK) {
        char known[256] = "";
        for (size_t i = 0, used = 0; i < VARIANT_COUNT; i++)
            used += (size_t)snprintf(known + used, sizeof known - used, ", \"%s\"",
                                     variants[i].name);
        snprintf(why, why_size, "%s; or one of the named variants%s", err.message, known + 1);
        return 0;
    }
    if (!split_options(colon ? colon + 1 : "", out, why, why_size))
        return 0;
    if (dr_backend_options_check(out->backend, out->options, &err) != DR_OK) {
        snprintf(why, why_size, "%s", err.message);
        return 0;
    }
    return 1;
}

dr_status suite_backend_render(const suite_backend *b, const dr_scene *scene, uint32_t spp,
                               dr_image **out, dr_error *err)
{
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = b->backend->name;
    desc.options = b->options;
    desc.spp = spp;
    desc.silhouette = b->silhouette;
    return dr_render(&desc, out, err);
}
