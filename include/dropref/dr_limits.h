/* dr_limits.h — holding a comparison to limits: the verdict of
 * `dropref compare` and of every case of `dropref validate`.
 *
 * A caller lists limits (dr_limit), each an upper bound on one quantity of
 * a dr_compare_report (dr_compare.h says how each is measured):
 *   DR_LIMIT_METRIC      one metric (max_abs, mean_abs, rmse, mean_rel) of
 *                        one layer × mask;
 *   DR_LIMIT_PERCENT     the percentage of a layer × mask's pixels over the
 *                        comparison's fail threshold (dr_compare_desc
 *                        fail_abs / fail_relative); its warning bound holds
 *                        the percentage over the warn threshold instead;
 *   DR_LIMIT_SILHOUETTE  the silhouette deviation, max over both images, px;
 *   DR_LIMIT_NONFINITE   no NaN / Inf in either image (no bound);
 *   DR_LIMIT_ZTEST       no value rejected by the z-test, where it was
 *                        measured (the reference has variance); no bound.
 * A bound holds while value <= bound; NaN breaks it. A limit with has_warn
 * first checks `max` (a failure) and, when that holds, `warn_max` (a
 * warning). A limit that cannot be measured fails: its layer is not in both
 * images, its mask is not "all" and the images have no coverage layers
 * (id.id or A), or a silhouette limit without coverage.
 *
 * dr_verdict_create() judges every limit, in the order given, into one
 * result each (held or not, the value, the bound, one line of text), and
 * lists the broken ones as breaches; the verdict is the worst level.
 * `dropref compare` is, per layer × mask checked, a PERCENT limit with
 * max = --failpercent and warn_max = --warnpercent, then NONFINITE and
 * (unless --no-ztest) ZTEST. A `dropref validate` case is NONFINITE, its
 * metric limits (each followed, with fail_percent, by one PERCENT limit
 * per layer × mask, at its first metric) and SILHOUETTE (docs/suite.md).
 */
#ifndef DROPREF_DR_LIMITS_H
#define DROPREF_DR_LIMITS_H

#include <stddef.h>

#include "dropref/dr_compare.h"
#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_limit_kind {
    DR_LIMIT_METRIC = 0,
    DR_LIMIT_PERCENT = 1,
    DR_LIMIT_SILHOUETTE = 2,
    DR_LIMIT_NONFINITE = 3,
    DR_LIMIT_ZTEST = 4,
    DR_LIMIT_KIND_COUNT = 5
} dr_limit_kind;

typedef enum dr_limit_metric {
    DR_METRIC_MAX_ABS = 0,
    DR_METRIC_MEAN_ABS = 1,
    DR_METRIC_RMSE = 2,
    DR_METRIC_MEAN_REL = 3,
    DR_METRIC_COUNT = 4
} dr_limit_metric;

/* "max_abs", "mean_abs", "rmse", "mean_rel"; "?" out of range. */
const char *dr_limit_metric_name(dr_limit_metric metric);
/* The metric named `name`, or -1. */
int dr_limit_metric_find(const char *name);
/* The metric's value in `stats`. */
double dr_limit_metric_value(const dr_compare_stats *stats, dr_limit_metric metric);

/* One limit. Zero fields: a METRIC limit on max_abs of mask "all" with
 * bound 0 and no warning (layer must still be named). */
typedef struct dr_limit {
    dr_limit_kind kind;
    const char *layer;      /* METRIC, PERCENT: a layer name ("beauty") */
    dr_compare_mask mask;   /* METRIC, PERCENT */
    dr_limit_metric metric; /* METRIC */
    double max;             /* METRIC, PERCENT, SILHOUETTE: the fail bound, >= 0 */
    int has_warn;           /* METRIC, PERCENT, SILHOUETTE: also a warning bound */
    double warn_max;        /* >= 0 */
} dr_limit;

typedef enum dr_verdict_level {
    DR_VERDICT_PASS = 0,
    DR_VERDICT_WARN = 1,
    DR_VERDICT_FAIL = 2
} dr_verdict_level;

/* Why a limit has the level it has. */
typedef enum dr_limit_reason {
    DR_LIMIT_MEASURED = 0,   /* measured; held or over its bound */
    DR_LIMIT_NO_LAYER,       /* the layer is not in both images */
    DR_LIMIT_NO_MASKS,       /* the images have no coverage layers, so no mask */
    DR_LIMIT_NO_SILHOUETTE   /* ... so no silhouette deviation */
} dr_limit_reason;

/* The judgement of one limit. */
typedef struct dr_limit_result {
    size_t limit;           /* its index among the limits given */
    dr_limit_kind kind;
    dr_verdict_level level; /* PASS: held; WARN / FAIL: broken */
    dr_limit_reason reason;
    const char *layer;      /* METRIC, PERCENT; NULL otherwise */
    dr_compare_mask mask;
    dr_limit_metric metric;
    /* Measured: the value held to the bound (a percentage for PERCENT —
     * over the warn threshold when the level is WARN —, pixels for
     * SILHOUETTE, counts for NONFINITE and ZTEST) and that bound (0 for
     * NONFINITE and ZTEST). 0 when not measured. */
    double value, bound;
    /* One line without a newline, e.g. "beauty/interior max_abs = 0.5 >
     * 0.1", "beauty/all: 4.167% of 48 pixels over the fail threshold
     * (> 4%)", "NaN/Inf: 3 values, first in a.exr channel G at (0, 0)",
     * "silhouette deviation 1.000 px > 0.500 px", "the z-test rejects 2
     * values", "layer 'depth' is only in b.exr", "no coverage layers, so
     * no 'interior' mask". */
    const char *text;
} dr_limit_result;

typedef struct dr_verdict dr_verdict;

/* Judges every limit against the report. Fails (DR_ERR_INVALID, naming
 * "limits[i]") on a kind, mask or metric out of range, a METRIC or
 * PERCENT limit without a layer, or a bound that is negative or NaN;
 * DR_ERR_NOMEM. Neither the report nor the limits need outlive the
 * verdict. */
dr_status dr_verdict_create(const dr_compare_report *report, const dr_limit *limits,
                            size_t count, dr_verdict **out, dr_error *err);
void dr_verdict_destroy(dr_verdict *verdict);

/* The worst level of the results; PASS with no limits. */
dr_verdict_level dr_verdict_level_of(const dr_verdict *verdict);
/* One result per limit, in the order of the limits; NULL out of range. */
size_t dr_verdict_result_count(const dr_verdict *verdict);
const dr_limit_result *dr_verdict_result(const dr_verdict *verdict, size_t index);
/* The broken limits (level WARN or FAIL) in the same order; a reason other
 * than DR_LIMIT_MEASURED is listed once (the first limit that has it for
 * the same layer, mask or silhouette), so the same line never repeats. */
size_t dr_verdict_breach_count(const dr_verdict *verdict);
const dr_limit_result *dr_verdict_breach(const dr_verdict *verdict, size_t index);

#ifdef __cplusplus
}
#endif
#endif
