/* compare.c — dr_compare_run: checks the inputs, then measures every layer
 * present in both images over the four masks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare_internal.h"

/* 1 when every channel of the layer is in the image. */
static int has_layer(const compare_image *image, const compare_layer_def *def)
{
    for (int c = 0; c < def->channel_count; c++)
        if (!compare_channel(image, def->channels[c]))
            return 0;
    return 1;
}

static const compare_layer_def *find_def(const char *name)
{
    for (size_t i = 0; i < compare_layer_def_count; i++)
        if (strcmp(compare_layer_defs[i].name, name) == 0)
            return &compare_layer_defs[i];
    return NULL;
}

static dr_status check_required(const compare_desc *d, const char *name, dr_error *err)
{
    const compare_layer_def *def = find_def(name);
    if (!def) {
        dr_error_set(err, DR_ERR_INVALID, "unknown layer '%s' (one of", name);
        for (size_t i = 0; i < compare_layer_def_count; i++) {
            size_t used = strlen(err ? err->message : "");
            if (err && used < sizeof err->message)
                snprintf(err->message + used, sizeof err->message - used, "%s %s",
                         i ? "," : "", compare_layer_defs[i].name);
        }
        if (err) {
            size_t used = strlen(err->message);
            if (used + 1 < sizeof err->message)
                snprintf(err->message + used, sizeof err->message - used, ")");
        }
        return DR_ERR_INVALID;
    }
    const compare_image *images[2] = {&d->test, &d->reference};
    for (int i = 0; i < 2; i++)
        if (!has_layer(images[i], def))
            for (int c = 0; c < def->channel_count; c++)
                if (!compare_channel(images[i], def->channels[c]))
                    return dr_error_set(
                        err, DR_ERR_INVALID,
                        "comparing %s with %s: layer '%s' (channel '%s') is missing from %s",
                        d->test.label,
                        d->reference.label, name,
                        def->channels[c], images[i]->label);
    return DR_OK;
}

static dr_status check_inputs(const compare_desc *d, dr_error *err)
{
    const char *lt = d->test.label;
    const char *lr = d->reference.label;
    if (d->test.width <= 0 || d->test.height <= 0 || d->reference.width <= 0 ||
        d->reference.height <= 0)
        return dr_error_set(err, DR_ERR_INVALID, "comparing %s (%dx%d) with %s (%dx%d): empty image",
                            lt, d->test.width, d->test.height, lr, d->reference.width,
                            d->reference.height);
    if (d->test.width != d->reference.width || d->test.height != d->reference.height)
        return dr_error_set(err, DR_ERR_INVALID,
                            "comparing %s with %s: the sizes differ: %dx%d and %dx%d", lt, lr,
                            d->test.width, d->test.height, d->reference.width,
                            d->reference.height);
    double values[6] = {d->fail_abs, d->fail_relative, d->warn_abs, d->warn_relative,
                        d->epsilon, d->alpha};
    static const char *const names[6] = {"fail_abs", "fail_relative", "warn_abs",
                                         "warn_relative", "epsilon", "alpha"};
    for (int i = 0; i < 6; i++)
        if (!isfinite(values[i]) || values[i] < 0.0)
            return dr_error_set(err, DR_ERR_INVALID, "%s: expected a finite number >= 0, got %g",
                                names[i], values[i]);
    if (d->alpha >= 1.0)
        return dr_error_set(err, DR_ERR_INVALID, "alpha: expected a number in (0, 1), got %g",
                            d->alpha);
    dr_status st = check_required(d, "beauty", err);
    for (size_t i = 0; st == DR_OK && i < d->required_layer_count; i++)
        st = check_required(d, d->required_layers[i], err);
    return st;
}

/* Records the first non-finite value of one plane. */
static void scan_nonfinite(const float *plane, size_t n, int width, const char *channel,
                           const char *label, dr_compare_summary *s)
{
    if (!plane)
        return;
    for (size_t p = 0; p < n; p++)
        if (!isfinite(plane[p])) {
            if (s->nonfinite++ == 0) {
                s->nonfinite_x = (int)(p % (size_t)width);
                s->nonfinite_y = (int)(p / (size_t)width);
                s->nonfinite_channel = channel;
                s->nonfinite_image = label;
            }
        }
}

static void scan_all_nonfinite(const compare_image *image, const char *label,
                               dr_compare_summary *s)
{
    static const char *const extra[] = {"A", "id.id", "layers.count", "variance.R",
                                        "variance.G", "variance.B"};
    size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t i = 0; i < compare_layer_def_count; i++)
        for (int c = 0; c < compare_layer_defs[i].channel_count; c++)
            scan_nonfinite(compare_channel(image, compare_layer_defs[i].channels[c]), n,
                           image->width, compare_layer_defs[i].channels[c], label, s);
    for (size_t i = 0; i < sizeof extra / sizeof extra[0]; i++)
        scan_nonfinite(compare_channel(image, extra[i]), n, image->width, extra[i], label, s);
}

typedef struct accumulator {
    size_t pixels, values, over_fail, over_warn;
    double max_abs, sum_abs, sum_sq, sum_rel;
    int max_x, max_y, max_c;
} accumulator;

static int is_over(double diff, double rel, double abs_limit, double rel_limit)
{
    return diff > abs_limit && (rel_limit == 0.0 || rel > rel_limit);
}

static void measure_layer(const compare_desc *d, const compare_layer_def *def,
                          const unsigned char *classes, dr_compare_stats *out)
{
    const float *a[3], *b[3];
    for (int c = 0; c < def->channel_count; c++) {
        a[c] = compare_channel(&d->test, def->channels[c]);
        b[c] = compare_channel(&d->reference, def->channels[c]);
    }
    int w = d->reference.width;
    size_t n = (size_t)w * (size_t)d->reference.height;
    double peak = 0.0;
    for (int c = 0; c < def->channel_count; c++)
        for (size_t p = 0; p < n; p++)
            if (isfinite(b[c][p]) && fabs((double)b[c][p]) > peak)
                peak = fabs((double)b[c][p]);
    accumulator acc[DR_COMPARE_MASK_COUNT];
    memset(acc, 0, sizeof acc);
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
        acc[m].max_x = acc[m].max_y = acc[m].max_c = -1;
    for (size_t p = 0; p < n; p++) {
        int targets[2] = {DR_COMPARE_MASK_ALL, classes ? classes[p] : -1};
        int fail = 0, warn = 0;
        for (int t = 0; t < 2; t++)
            if (targets[t] >= 0)
                acc[targets[t]].pixels++;
        for (int c = 0; c < def->channel_count; c++) {
            double va = a[c][p], vb = b[c][p];
            if (!isfinite(va) || !isfinite(vb))
                continue;
            double diff = fabs(va - vb);
            double rel = diff / fmax(fabs(vb), d->epsilon);
            fail |= is_over(diff, rel, d->fail_abs, d->fail_relative);
            warn |= is_over(diff, rel, d->warn_abs, d->warn_relative);
            for (int t = 0; t < 2; t++) {
                if (targets[t] < 0)
                    continue;
                accumulator *q = &acc[targets[t]];
                q->values++;
                q->sum_abs += diff;
                q->sum_sq += diff * diff;
                q->sum_rel += rel;
                if (diff > q->max_abs || q->max_c < 0) {
                    q->max_abs = diff;
                    q->max_x = (int)(p % (size_t)w);
                    q->max_y = (int)(p / (size_t)w);
                    q->max_c = c;
                }
            }
        }
        for (int t = 0; t < 2; t++)
            if (targets[t] >= 0) {
                acc[targets[t]].over_fail += (size_t)fail;
                acc[targets[t]].over_warn += (size_t)warn;
            }
    }
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++) {
        const accumulator *q = &acc[m];
        dr_compare_stats *s = &out[m];
        s->pixels = q->pixels;
        s->values = q->values;
        s->peak = peak;
        s->max_abs = q->max_abs;
        s->max_x = q->max_x;
        s->max_y = q->max_y;
        s->max_channel = q->max_c >= 0 ? def->channels[q->max_c] : "";
        if (q->values) {
            s->mean_abs = q->sum_abs / (double)q->values;
            s->rmse = sqrt(q->sum_sq / (double)q->values);
            s->mean_rel = q->sum_rel / (double)q->values;
        }
        s->psnr = s->rmse > 0.0 ? 20.0 * log10(peak / s->rmse) : HUGE_VAL;
        s->over_fail = q->over_fail;
        s->over_warn = q->over_warn;
        if (q->pixels) {
            s->percent_over_fail = 100.0 * (double)q->over_fail / (double)q->pixels;
            s->percent_over_warn = 100.0 * (double)q->over_warn / (double)q->pixels;
        }
    }
}

static void beauty_error(const compare_desc *d, double *out)
{
    /* The planes are looked up once: a lookup is a scan by channel name. */
    const compare_layer_def *def = &compare_layer_defs[0];
    const float *a[3], *b[3];
    for (int c = 0; c < 3; c++) {
        a[c] = compare_channel(&d->test, def->channels[c]);
        b[c] = compare_channel(&d->reference, def->channels[c]);
    }
    size_t n = (size_t)d->reference.width * (size_t)d->reference.height;
    for (size_t p = 0; p < n; p++) {
        double e = 0.0;
        for (int c = 0; c < 3; c++) {
            double diff = (double)a[c][p] - (double)b[c][p];
            if (!isfinite(diff)) {
                e = NAN;
                break;
            }
            e = fmax(e, fabs(diff));
        }
        out[p] = e;
    }
}

dr_status dr_compare_run(const dr_compare_desc *desc_in, dr_compare_report **out,
                         dr_error *err)
{
    *out = NULL;
    if (!desc_in || !desc_in->test || !desc_in->reference)
        return dr_error_set(err, DR_ERR_INVALID, "compare: no test or no reference image");
    compare_desc d;
    d.test = compare_view(desc_in->test, desc_in->test_label, "test image");
    d.reference = compare_view(desc_in->reference, desc_in->reference_label, "reference image");
    d.fail_abs = desc_in->fail_abs;
    d.fail_relative = desc_in->fail_relative;
    d.warn_abs = desc_in->warn_abs;
    d.warn_relative = desc_in->warn_relative;
    d.epsilon = desc_in->epsilon != 0.0 ? desc_in->epsilon : 1e-3;
    d.alpha = desc_in->alpha != 0.0 ? desc_in->alpha : 0.01;
    d.required_layers = desc_in->required_layers;
    d.required_layer_count = desc_in->required_layer_count;
    dr_status st = check_inputs(&d, err);
    if (st != DR_OK)
        return st;
    dr_compare_report *r = calloc(1, sizeof *r);
    size_t n = (size_t)d.reference.width * (size_t)d.reference.height;
    unsigned char *classes = malloc(n);
    if (r)
        r->beauty_error = malloc(sizeof(double) * n);
    if (!r || !classes || !r->beauty_error) {
        free(classes);
        dr_compare_report_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory comparing %s with %s",
                            d.test.label, d.reference.label);
    }
    dr_compare_summary *s = &r->summary;
    s->width = d.reference.width;
    s->height = d.reference.height;
    s->fail_abs = d.fail_abs;
    s->fail_relative = d.fail_relative;
    s->warn_abs = d.warn_abs;
    s->warn_relative = d.warn_relative;
    s->epsilon = d.epsilon;
    s->alpha = d.alpha;
    s->nonfinite_x = s->nonfinite_y = -1;
    s->nonfinite_channel = s->nonfinite_image = "";
    s->ztest_worst_x = s->ztest_worst_y = -1;
    scan_all_nonfinite(&d.test, d.test.label, s);
    scan_all_nonfinite(&d.reference, d.reference.label, s);
    s->has_masks = compare_build_masks(&d.test, &d.reference, classes);
    for (size_t i = 0; i < compare_layer_def_count; i++) {
        const compare_layer_def *def = &compare_layer_defs[i];
        int in_t = has_layer(&d.test, def), in_r = has_layer(&d.reference, def);
        if (in_t && in_r) {
            r->layers[r->layer_count] = def;
            measure_layer(&d, def, s->has_masks ? classes : NULL, r->stats[r->layer_count]);
            r->layer_count++;
        } else if ((in_t || in_r) && r->missing_count < COMPARE_MAX_MISSING) {
            r->missing[r->missing_count] = def->name;
            r->missing_in[r->missing_count] = in_t ? d.test.label : d.reference.label;
            r->missing_count++;
        }
    }
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++)
        s->mask_pixels[m] = r->stats[0][m].pixels;
    free(classes);
    beauty_error(&d, r->beauty_error);
    compare_ztest(&d.test, &d.reference, d.alpha, s);
    st = compare_silhouette(&d.test, &d.reference, s, err);
    if (st != DR_OK) {
        dr_compare_report_destroy(r);
        return st;
    }
    /* Labels point into the caller's desc: keep them valid only as long as
     * the caller's strings (documented by the header's view types). */
    *out = r;
    return DR_OK;
}

void dr_compare_report_destroy(dr_compare_report *r)
{
    if (!r)
        return;
    free(r->beauty_error);
    free(r);
}

void dr_compare_report_summary(const dr_compare_report *r, dr_compare_summary *out)
{
    *out = r->summary;
}

size_t dr_compare_report_layer_count(const dr_compare_report *r) { return r->layer_count; }

const char *dr_compare_report_layer_name(const dr_compare_report *r, size_t index)
{
    return index < r->layer_count ? r->layers[index]->name : NULL;
}

int dr_compare_report_find_layer(const dr_compare_report *r, const char *name)
{
    for (size_t i = 0; i < r->layer_count; i++)
        if (strcmp(r->layers[i]->name, name) == 0)
            return (int)i;
    return -1;
}

const dr_compare_stats *dr_compare_report_stats(const dr_compare_report *r, size_t layer,
                                                dr_compare_mask mask)
{
    if (layer >= r->layer_count || (int)mask < 0 || mask >= DR_COMPARE_MASK_COUNT)
        return NULL;
    return &r->stats[layer][mask];
}

size_t dr_compare_report_missing_count(const dr_compare_report *r) { return r->missing_count; }

const char *dr_compare_report_missing_layer(const dr_compare_report *r, size_t index,
                                            const char **present_in)
{
    if (index >= r->missing_count)
        return NULL;
    if (present_in)
        *present_in = r->missing_in[index];
    return r->missing[index];
}

int dr_compare_report_passed(const dr_compare_report *r)
{
    return r->summary.nonfinite == 0 &&
           (!r->summary.has_ztest || r->summary.ztest_rejected == 0);
}

const double *dr_compare_report_beauty_error(const dr_compare_report *r)
{
    return r->beauty_error;
}
