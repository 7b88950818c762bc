/* registry.c — the backend registry (backend.h): the table of
 * registry.def, and the public view of it (dr_backend.h).
 *
 * A build may list more backends after those (a test's own, say) by
 * defining DROPREF_EXTRA_BACKENDS as the name of a file of the same form. */
#include <stdio.h>
#include <string.h>

#include "backend.h"
#include "base_nearest.h"

#define BACKEND(ops) extern const backend_ops ops;
#include "registry.def"
#ifdef DROPREF_EXTRA_BACKENDS
#include DROPREF_EXTRA_BACKENDS
#endif
#undef BACKEND

static const backend_ops *const registry[] = {
#define BACKEND(ops) &ops,
#include "registry.def"
#ifdef DROPREF_EXTRA_BACKENDS
#include DROPREF_EXTRA_BACKENDS
#endif
#undef BACKEND
};
enum { REGISTRY_COUNT = sizeof registry / sizeof registry[0] };

size_t backend_registry_count(void) { return REGISTRY_COUNT; }

const backend_ops *backend_registry_at(size_t index)
{
    return index < REGISTRY_COUNT ? registry[index] : NULL;
}

const backend_ops *backend_registry_ops(const dr_backend_info *info)
{
    for (size_t i = 0; info && i < REGISTRY_COUNT; i++)
        if (&registry[i]->info == info)
            return registry[i];
    return NULL;
}

size_t dr_backend_count(void) { return REGISTRY_COUNT; }

const dr_backend_info *dr_backend_at(size_t index)
{
    return index < REGISTRY_COUNT ? &registry[index]->info : NULL;
}

dr_status dr_backend_find(const char *name, const dr_backend_info **out, dr_error *err)
{
    *out = NULL;
    if (!name || !*name) {
        *out = &registry[0]->info;
        return DR_OK;
    }
    const char *names[REGISTRY_COUNT];
    char known[256] = "";
    size_t used = 0;
    for (size_t i = 0; i < REGISTRY_COUNT; i++) {
        names[i] = registry[i]->info.name;
        if (strcmp(name, names[i]) == 0) {
            *out = &registry[i]->info;
            return DR_OK;
        }
        int n = snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "", names[i]);
        if (n > 0 && (size_t)n < sizeof known - used)
            used += (size_t)n;
    }
    const char *near = base_nearest_word(name, names, REGISTRY_COUNT);
    if (near)
        return dr_error_set(err, DR_ERR_INVALID, "unknown backend '%s' (did you mean '%s'? one of %s)",
                            name, near, known);
    return dr_error_set(err, DR_ERR_INVALID, "unknown backend '%s' (one of %s)", name, known);
}
