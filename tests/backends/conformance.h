/* conformance.h — what the conformance body records: each rule a backend
 * breaks, by kind, so that the negative control can be held to the rules it
 * must break. */
#ifndef DROPREF_TEST_CONFORMANCE_H
#define DROPREF_TEST_CONFORMANCE_H

#include <stdarg.h>
#include <stdio.h>

#include "dropref/dr_backend.h"
#include "dropref/dr_scene.h"

typedef enum conf_rule {
    RULE_RENDERS,       /* a plain render succeeds */
    RULE_CHANNELS,      /* exactly the channels its layers and spp call for */
    RULE_METADATA,      /* the common attributes, with the plan's values */
    RULE_FINITE,        /* every value finite */
    RULE_LAYER_SUM,     /* the radiance layers sum to the beauty */
    RULE_AUX,           /* A, id, count, depth and normal consistent */
    RULE_STATS,         /* the common statistics, with the image's values */
    RULE_DETERMINISM,   /* the same bits again (any thread count) */
    RULE_OPTIONS,       /* the canonical options text renders the same bits */
    RULE_BAD_INPUT,     /* each bad input refused with its status, no image */
    RULE_VARIANCE,      /* spp > 1: variance layers, finite and ≥ 0 */
    RULE_COUNT
} conf_rule;

typedef struct conf_report {
    const char *backend;
    int violations;
    int by_rule[RULE_COUNT];
    int quiet; /* print nothing (the negative control's expected breaks) */
} conf_report;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static inline void conf_violate(conf_report *r, conf_rule rule, const char *fmt, ...)
{
    r->violations++;
    r->by_rule[rule]++;
    if (r->quiet && r->by_rule[rule] > 1)
        return;
    va_list ap;
    va_start(ap, fmt);
    printf("%s %s: ", r->quiet ? "  (expected) broken" : "VIOLATION", r->backend);
    vprintf(fmt, ap);
    putchar('\n');
    va_end(ap);
}

/* Runs every rule over backend b with `options` (may be NULL) and scene
 * (which has droplets in view, an opaque ground and K = 2 layers). */
void conformance_run(const dr_backend_info *b, const dr_scene *scene, const char *options,
                     conf_report *report);

#endif
