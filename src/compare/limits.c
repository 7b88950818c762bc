/* limits.c — the one threshold engine (dr_limits.h): `dropref compare`'s
 * fail / warn percentages and `dropref validate`'s per-case thresholds are
 * both lists of dr_limit judged here. */
#include "dropref/dr_limits.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A result with the strings it points to. */
typedef struct entry {
    dr_limit_result result;
    char *layer;
    char *text;
} entry;

struct dr_verdict {
    dr_verdict_level level;
    size_t count;
    entry *entries;
    size_t breach_count;
    const dr_limit_result **breaches;
};

static const char *const metric_names[DR_METRIC_COUNT] = {"max_abs", "mean_abs", "rmse",
                                                          "mean_rel"};

const char *dr_limit_metric_name(dr_limit_metric metric)
{
    return (int)metric >= 0 && metric < DR_METRIC_COUNT ? metric_names[metric] : "?";
}

int dr_limit_metric_find(const char *name)
{
    for (int m = 0; name && m < DR_METRIC_COUNT; m++)
        if (strcmp(metric_names[m], name) == 0)
            return m;
    return -1;
}

double dr_limit_metric_value(const dr_compare_stats *s, dr_limit_metric metric)
{
    switch (metric) {
    case DR_METRIC_MAX_ABS: return s->max_abs;
    case DR_METRIC_MEAN_ABS: return s->mean_abs;
    case DR_METRIC_RMSE: return s->rmse;
    case DR_METRIC_MEAN_REL: return s->mean_rel;
    default: return NAN;
    }
}

/* ---- checking the limits ------------------------------------------------- */

static int bad_bound(double bound) { return !(bound >= 0.0); } /* NaN too */

static dr_status check_limit(const dr_limit *l, size_t i, dr_error *err)
{
    if ((int)l->kind < 0 || l->kind >= DR_LIMIT_KIND_COUNT)
        return dr_error_set(err, DR_ERR_INVALID, "limits[%zu]: unknown kind %d", i, (int)l->kind);
    int on_layer = l->kind == DR_LIMIT_METRIC || l->kind == DR_LIMIT_PERCENT;
    int bounded = on_layer || l->kind == DR_LIMIT_SILHOUETTE;
    if (on_layer && !l->layer)
        return dr_error_set(err, DR_ERR_INVALID, "limits[%zu]: no layer named", i);
    if (on_layer && ((int)l->mask < 0 || l->mask >= DR_COMPARE_MASK_COUNT))
        return dr_error_set(err, DR_ERR_INVALID, "limits[%zu]: unknown mask %d", i, (int)l->mask);
    if (l->kind == DR_LIMIT_METRIC && ((int)l->metric < 0 || l->metric >= DR_METRIC_COUNT))
        return dr_error_set(err, DR_ERR_INVALID, "limits[%zu]: unknown metric %d", i,
                            (int)l->metric);
    if (bounded && bad_bound(l->max))
        return dr_error_set(err, DR_ERR_INVALID, "limits[%zu].max: expected a number >= 0, got %g",
                            i, l->max);
    if (bounded && l->has_warn && bad_bound(l->warn_max))
        return dr_error_set(err, DR_ERR_INVALID,
                            "limits[%zu].warn_max: expected a number >= 0, got %g", i, l->warn_max);
    return DR_OK;
}

/* ---- judging one limit ----------------------------------------------------- */

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static char *text_of(dr_status *st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *text = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!text) {
        *st = DR_ERR_NOMEM;
        return NULL;
    }
    va_start(ap, fmt);
    vsnprintf(text, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return text;
}

/* Fail at `max`, else warn at `warn_max`: the level of value. */
static dr_verdict_level level_of(double value, double warn_value, const dr_limit *l)
{
    if (!(value <= l->max))
        return DR_VERDICT_FAIL;
    if (l->has_warn && !(warn_value <= l->warn_max))
        return DR_VERDICT_WARN;
    return DR_VERDICT_PASS;
}

/* The stats of the limit's layer × mask, or NULL with the reason and text
 * of why there are none. */
static const dr_compare_stats *layer_stats(const dr_compare_report *r,
                                           const dr_compare_summary *s, entry *e,
                                           dr_status *st)
{
    dr_limit_result *res = &e->result;
    int layer = dr_compare_report_find_layer(r, res->layer);
    if (layer < 0) {
        const char *in = NULL;
        for (size_t i = 0; i < dr_compare_report_missing_count(r); i++) {
            const char *in_i = NULL;
            if (strcmp(dr_compare_report_missing_layer(r, i, &in_i), res->layer) == 0)
                in = in_i;
        }
        res->reason = DR_LIMIT_NO_LAYER;
        e->text = in ? text_of(st, "layer '%s' is only in %s", res->layer, in)
                     : text_of(st, "layer '%s' is in neither image", res->layer);
        return NULL;
    }
    if (res->mask != DR_COMPARE_MASK_ALL && !s->has_masks) {
        res->reason = DR_LIMIT_NO_MASKS;
        e->text = text_of(st, "no coverage layers, so no '%s' mask",
                          dr_compare_mask_name(res->mask));
        return NULL;
    }
    return dr_compare_report_stats(r, (size_t)layer, res->mask);
}

static void judge_metric(const dr_compare_report *r, const dr_compare_summary *s,
                         const dr_limit *l, entry *e, dr_status *st)
{
    dr_limit_result *res = &e->result;
    const dr_compare_stats *stats = layer_stats(r, s, e, st);
    if (!stats)
        return;
    double v = dr_limit_metric_value(stats, l->metric);
    res->level = level_of(v, v, l);
    res->value = v;
    res->bound = res->level == DR_VERDICT_WARN ? l->warn_max : l->max;
    e->text = text_of(st, "%s/%s %s = %.6g %s %.6g", res->layer, dr_compare_mask_name(l->mask),
                     dr_limit_metric_name(l->metric), v, res->level ? ">" : "<=", res->bound);
}

static void judge_percent(const dr_compare_report *r, const dr_compare_summary *s,
                          const dr_limit *l, entry *e, dr_status *st)
{
    dr_limit_result *res = &e->result;
    const dr_compare_stats *stats = layer_stats(r, s, e, st);
    if (!stats)
        return;
    res->level = level_of(stats->percent_over_fail, stats->percent_over_warn, l);
    int warned = res->level == DR_VERDICT_WARN;
    res->value = warned ? stats->percent_over_warn : stats->percent_over_fail;
    res->bound = warned ? l->warn_max : l->max;
    e->text = text_of(st, "%s/%s: %.4g%% of %zu pixels over the %s threshold (%s %.4g%%)",
                     res->layer, dr_compare_mask_name(l->mask), res->value, stats->pixels,
                     warned ? "warn" : "fail", res->level ? ">" : "<=", res->bound);
}

static void judge_silhouette(const dr_compare_summary *s, const dr_limit *l, entry *e,
                             dr_status *st)
{
    dr_limit_result *res = &e->result;
    if (!s->has_silhouette) {
        res->reason = DR_LIMIT_NO_SILHOUETTE;
        e->text = text_of(st, "no coverage layers, so no silhouette deviation");
        return;
    }
    double v = s->silhouette_max_px;
    res->level = level_of(v, v, l);
    res->value = v;
    res->bound = res->level == DR_VERDICT_WARN ? l->warn_max : l->max;
    e->text = text_of(st, "silhouette deviation %.3f px %s %.3f px", v, res->level ? ">" : "<=",
                     res->bound);
}

static void judge_nonfinite(const dr_compare_summary *s, entry *e, dr_status *st)
{
    dr_limit_result *res = &e->result;
    res->value = (double)s->nonfinite;
    if (s->nonfinite) {
        res->level = DR_VERDICT_FAIL;
        e->text = text_of(st, "NaN/Inf: %zu values, first in %s channel %s at (%d, %d)",
                         s->nonfinite, s->nonfinite_image, s->nonfinite_channel, s->nonfinite_x,
                         s->nonfinite_y);
    } else {
        e->text = text_of(st, "no NaN/Inf");
    }
}

static void judge_ztest(const dr_compare_summary *s, entry *e, dr_status *st)
{
    dr_limit_result *res = &e->result;
    res->value = s->has_ztest ? (double)s->ztest_rejected : 0.0;
    if (s->has_ztest && s->ztest_rejected) {
        res->level = DR_VERDICT_FAIL;
        e->text = text_of(st, "the z-test rejects %zu values", s->ztest_rejected);
    } else {
        e->text = text_of(st, "%s",
                          s->has_ztest ? "the z-test rejects no value"
                                       : "no z-test (the reference has no variance)");
    }
}

static void judge(const dr_compare_report *r, const dr_compare_summary *s, const dr_limit *l,
                  entry *e, dr_status *st)
{
    dr_limit_result *res = &e->result;
    res->kind = l->kind;
    res->mask = l->mask;
    res->metric = l->metric;
    if (l->kind == DR_LIMIT_METRIC || l->kind == DR_LIMIT_PERCENT) {
        e->layer = text_of(st, "%s", l->layer);
        res->layer = e->layer;
        if (!e->layer)
            return;
    }
    switch (l->kind) {
    case DR_LIMIT_METRIC: judge_metric(r, s, l, e, st); break;
    case DR_LIMIT_PERCENT: judge_percent(r, s, l, e, st); break;
    case DR_LIMIT_SILHOUETTE: judge_silhouette(s, l, e, st); break;
    case DR_LIMIT_NONFINITE: judge_nonfinite(s, e, st); break;
    default: judge_ztest(s, e, st); break;
    }
    /* A limit that cannot be measured never holds. */
    if (res->reason != DR_LIMIT_MEASURED)
        res->level = DR_VERDICT_FAIL;
    res->text = e->text;
}

/* 1 when an earlier breach says the same thing: the same reason a limit
 * could not be measured, for the same layer (or mask, or silhouette). */
static int repeats(const dr_verdict *v, const dr_limit_result *res)
{
    if (res->reason == DR_LIMIT_MEASURED)
        return 0;
    for (size_t i = 0; i < v->breach_count; i++) {
        const dr_limit_result *b = v->breaches[i];
        if (b->reason != res->reason)
            continue;
        if (res->reason == DR_LIMIT_NO_SILHOUETTE ||
            (res->reason == DR_LIMIT_NO_MASKS && b->mask == res->mask) ||
            (res->reason == DR_LIMIT_NO_LAYER && strcmp(b->layer, res->layer) == 0))
            return 1;
    }
    return 0;
}

dr_status dr_verdict_create(const dr_compare_report *report, const dr_limit *limits,
                            size_t count, dr_verdict **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_verdict_create: out is NULL");
    *out = NULL;
    if (!report || (count && !limits))
        return dr_error_set(err, DR_ERR_INVALID, "dr_verdict_create: no report or no limits");
    for (size_t i = 0; i < count; i++) {
        dr_status st = check_limit(&limits[i], i, err);
        if (st != DR_OK)
            return st;
    }
    dr_verdict *v = calloc(1, sizeof *v);
    if (v && count) {
        v->entries = calloc(count, sizeof *v->entries);
        v->breaches = calloc(count, sizeof *v->breaches);
    }
    if (!v || (count && (!v->entries || !v->breaches))) {
        dr_verdict_destroy(v);
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory judging %zu limits", count);
    }
    v->count = count;
    dr_compare_summary s;
    dr_compare_report_summary(report, &s);
    dr_status st = DR_OK;
    for (size_t i = 0; i < count && st == DR_OK; i++) {
        dr_limit_result *res = &v->entries[i].result;
        res->limit = i;
        judge(report, &s, &limits[i], &v->entries[i], &st);
        if (st != DR_OK)
            break;
        if (res->level > v->level)
            v->level = res->level;
        if (res->level != DR_VERDICT_PASS && !repeats(v, res))
            v->breaches[v->breach_count++] = res;
    }
    if (st != DR_OK) {
        dr_verdict_destroy(v);
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory judging %zu limits", count);
    }
    *out = v;
    return DR_OK;
}

void dr_verdict_destroy(dr_verdict *v)
{
    if (!v)
        return;
    for (size_t i = 0; v->entries && i < v->count; i++) {
        free(v->entries[i].layer);
        free(v->entries[i].text);
    }
    free(v->entries);
    free(v->breaches);
    free(v);
}

dr_verdict_level dr_verdict_level_of(const dr_verdict *v) { return v->level; }

size_t dr_verdict_result_count(const dr_verdict *v) { return v->count; }

const dr_limit_result *dr_verdict_result(const dr_verdict *v, size_t index)
{
    return index < v->count ? &v->entries[index].result : NULL;
}

size_t dr_verdict_breach_count(const dr_verdict *v) { return v->breach_count; }

const dr_limit_result *dr_verdict_breach(const dr_verdict *v, size_t index)
{
    return index < v->breach_count ? v->breaches[index] : NULL;
}
