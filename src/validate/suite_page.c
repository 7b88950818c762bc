/* suite_page.c — the HTML page of a suite run (dr_suite.h, `dropref
 * validate SUITE.json --html DIR`): one static folder, the images written
 * as each case is added, index.html at the end. The style sheet and script
 * are page_assets.html, embedded at build time (suite_page_assets.h), the
 * same file bench/report puts into the speed–accuracy report. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dropref/dr_atomic_file.h"
#include "suite_internal.h"
#include "suite_page_assets.h"

/* ---- a growing text --------------------------------------------------------- */

typedef struct page_text {
    char *bytes;
    size_t size, capacity;
    int out_of_memory;
} page_text;

static void text_add(page_text *t, const char *s, size_t n)
{
    if (t->out_of_memory)
        return;
    if (t->size + n + 1 > t->capacity) {
        size_t capacity = t->capacity ? t->capacity : 8192;
        while (capacity < t->size + n + 1)
            capacity *= 2;
        char *grown = realloc(t->bytes, capacity);
        if (!grown) {
            t->out_of_memory = 1;
            return;
        }
        t->bytes = grown;
        t->capacity = capacity;
    }
    memcpy(t->bytes + t->size, s, n);
    t->size += n;
    t->bytes[t->size] = '\0';
}

static void text_raw(page_text *t, const char *s) { text_add(t, s, strlen(s)); }

/* printf into the page: only for markup and numbers, never for text that
 * comes from a file (that goes through text_escaped). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void text_printf(page_text *t, const char *fmt, ...)
{
    char small[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        t->out_of_memory = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        text_add(t, small, (size_t)n);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        t->out_of_memory = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    text_add(t, big, (size_t)n);
    free(big);
}

/* Text as HTML character data or an attribute value: & < > " ' escaped. */
static void text_escaped(page_text *t, const char *s)
{
    for (const char *p = s ? s : ""; *p; p++) {
        switch (*p) {
        case '&': text_raw(t, "&amp;"); break;
        case '<': text_raw(t, "&lt;"); break;
        case '>': text_raw(t, "&gt;"); break;
        case '"': text_raw(t, "&quot;"); break;
        case '\'': text_raw(t, "&#39;"); break;
        default: text_add(t, p, 1);
        }
    }
}

/* A number as the tables print it: %.4g, "inf", "–" for NaN. */
static void text_number(page_text *t, double v)
{
    if (isnan(v))
        text_raw(t, "–");
    else if (isinf(v))
        text_raw(t, v > 0 ? "inf" : "-inf");
    else
        text_printf(t, "%.4g", v);
}

/* ---- the page ----------------------------------------------------------------- */

struct dr_suite_page {
    const dr_suite *suite;
    char *dir;
    page_text summary; /* the rows of the summary table */
    page_text cases;   /* one section per case */
    size_t added, passed;
};

static char *copy_of(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    if (c)
        memcpy(c, s, n);
    return c;
}

dr_status dr_suite_page_create(const dr_suite *suite, const char *dir, dr_suite_page **out,
                               dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_page_create: out is NULL");
    *out = NULL;
    if (!suite || !dir || !dir[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_page_create: %s is NULL or empty",
                            suite ? "dir" : "suite");
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return dr_error_set(err, DR_ERR_IO, "%s: exists and is not a directory", dir);
    } else if (errno != ENOENT || mkdir(dir, 0777) != 0) {
        return dr_error_set(err, DR_ERR_IO, "%s: cannot create the page's directory: %s", dir,
                            strerror(errno));
    }
    dr_suite_page *page = calloc(1, sizeof *page);
    if (page)
        page->dir = copy_of(dir);
    if (!page || !page->dir) {
        free(page);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", dir);
    }
    page->suite = suite;
    *out = page;
    return DR_OK;
}

void dr_suite_page_destroy(dr_suite_page *page)
{
    if (!page)
        return;
    free(page->summary.bytes);
    free(page->cases.bytes);
    free(page->dir);
    free(page);
}

/* CASE-NN-<name>-<kind>.png: the name with everything outside
 * [A-Za-z0-9_-] replaced, so any case name makes a plain file name. */
static void image_name(char *out, size_t size, size_t index, const char *name, const char *kind)
{
    int n = snprintf(out, size, "case-%02zu-", index + 1);
    size_t at = n > 0 ? (size_t)n : 0;
    for (const char *p = name; *p && at + 1 < size && at < 64; p++) {
        char c = *p;
        int plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
        out[at++] = plain ? c : '_';
    }
    snprintf(out + at, size - at, "-%s.png", kind);
}

static dr_status write_images(dr_suite_page *page, const dr_suite_result *r, char names[3][128],
                              dr_error *err)
{
    static const char *const kinds[3] = {"reference", "test", "heatmap"};
    for (int k = 0; k < 3; k++)
        image_name(names[k], sizeof names[k], r->index, r->name, kinds[k]);
    char path[4096];
    dr_status st = DR_OK;
    for (int k = 0; k < 3 && st == DR_OK; k++) {
        int n = snprintf(path, sizeof path, "%s/%s", page->dir, names[k]);
        if (n < 0 || (size_t)n >= sizeof path)
            return dr_error_set(err, DR_ERR_IO, "%s: the page's directory name is too long",
                                page->dir);
        if (k == 0)
            st = dr_image_write_preview(r->reference, path, 0.0, err);
        else if (k == 1)
            st = dr_image_write_preview(r->test, path, 0.0, err);
        else
            st = dr_compare_write_heatmap(r->report, path, err);
    }
    return st;
}

static void limits_table(page_text *t, const dr_suite_result *r)
{
    text_raw(t, "<div class=\"dr-wide\"><table class=\"dr-table\"><caption>limits, in the "
                "order they are judged (docs/suite.md)</caption>\n<tr><th>limit</th>"
                "<th>measured</th><th>bound</th><th>result</th></tr>\n");
    for (size_t i = 0; i < dr_verdict_result_count(r->verdict); i++) {
        const dr_limit_result *lr = dr_verdict_result(r->verdict, i);
        int held = lr->level == DR_VERDICT_PASS;
        int measured = lr->reason == DR_LIMIT_MEASURED;
        text_raw(t, "<tr><td>");
        text_escaped(t, lr->text);
        text_raw(t, "</td><td>");
        if (measured)
            text_number(t, lr->value);
        else
            text_raw(t, "not measured");
        text_raw(t, "</td><td>");
        if (lr->kind == DR_LIMIT_NONFINITE || lr->kind == DR_LIMIT_ZTEST)
            text_raw(t, "none allowed");
        else
            text_number(t, lr->bound);
        /* For a negative control a limit is meant to break. */
        int good = r->expect_fail && lr->kind != DR_LIMIT_NONFINITE ? !held && measured : held;
        text_printf(t, "</td><td class=\"%s\">%s%s</td></tr>\n", good ? "dr-pass" : "dr-fail",
                    held ? "held" : "broken",
                    r->expect_fail && lr->kind != DR_LIMIT_NONFINITE ? " (must break)" : "");
    }
    text_raw(t, "</table></div>\n");
}

static void beauty_table(page_text *t, const dr_compare_report *report)
{
    dr_compare_summary s;
    dr_compare_report_summary(report, &s);
    text_raw(t, "<div class=\"dr-wide\"><table class=\"dr-table\"><caption>beauty, per mask "
                "(dr_compare.h)</caption>\n<tr><th>mask</th><th>pixels</th><th>max_abs</th>"
                "<th>mean_abs</th><th>rmse</th><th>mean_rel</th><th>% over fail</th></tr>\n");
    for (int m = 0; m < DR_COMPARE_MASK_COUNT; m++) {
        if (m != DR_COMPARE_MASK_ALL && !s.has_masks)
            continue;
        const dr_compare_stats *st = dr_compare_report_stats(report, 0, (dr_compare_mask)m);
        text_printf(t, "<tr><td>%s</td><td>%zu</td><td>", dr_compare_mask_name((dr_compare_mask)m),
                    st->pixels);
        text_number(t, st->max_abs);
        text_raw(t, "</td><td>");
        text_number(t, st->mean_abs);
        text_raw(t, "</td><td>");
        text_number(t, st->rmse);
        text_raw(t, "</td><td>");
        text_number(t, st->mean_rel);
        text_raw(t, "</td><td>");
        text_number(t, st->percent_over_fail);
        text_raw(t, "</td></tr>\n");
    }
    text_raw(t, "</table></div>\n");
    if (s.has_silhouette) {
        text_raw(t, "<p>silhouette deviation: max ");
        text_number(t, s.silhouette_max_px);
        text_raw(t, " px, mean ");
        text_number(t, s.silhouette_mean_px);
        text_printf(t, " px (%zu / %zu edge pixels)</p>\n", s.edge_pixels_test,
                    s.edge_pixels_reference);
    }
}

/* The summary row, as `dropref validate` prints it. */
static void summary_row(page_text *t, const dr_suite *suite, const dr_suite_result *r)
{
    text_printf(t, "<tr><td><a href=\"#case-%zu\">", r->index + 1);
    text_escaped(t, r->name);
    text_raw(t, "</a></td><td>");
    text_escaped(t, dr_suite_case_test_backend(suite, r->index));
    text_raw(t, " / ");
    text_escaped(t, dr_suite_case_reference_backend(suite, r->index));
    text_raw(t, "</td>");
    if (!r->ran) {
        text_raw(t, "<td colspan=\"5\" class=\"dr-missing\">did not run</td>");
    } else {
        dr_compare_summary s;
        dr_compare_report_summary(r->report, &s);
        dr_compare_mask inside = s.has_masks ? DR_COMPARE_MASK_INTERIOR : DR_COMPARE_MASK_ALL;
        dr_compare_mask edge = s.has_masks ? DR_COMPARE_MASK_SILHOUETTE : DR_COMPARE_MASK_ALL;
        const dr_compare_stats *in = dr_compare_report_stats(r->report, 0, inside);
        const dr_compare_stats *sil = dr_compare_report_stats(r->report, 0, edge);
        const double v[5] = {in->max_abs, in->mean_abs, sil->max_abs, sil->mean_abs,
                             s.has_silhouette ? s.silhouette_max_px : (double)NAN};
        for (int i = 0; i < 5; i++) {
            text_raw(t, "<td>");
            text_number(t, v[i]);
            text_raw(t, "</td>");
        }
    }
    text_printf(t, "<td class=\"%s\">%s</td></tr>\n", r->passed ? "dr-pass" : "dr-fail",
                r->passed ? "PASS" : "FAIL");
}

dr_status dr_suite_page_add(dr_suite_page *page, const dr_suite_result *r, dr_error *err)
{
    if (!page || !r)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_page_add: %s is NULL",
                            page ? "result" : "page");
    const dr_suite *suite = page->suite;
    if (r->index >= dr_suite_case_count(suite) ||
        strcmp(dr_suite_case_name(suite, r->index), r->name) != 0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_suite_page_add: case '%s' is not a case of %s", r->name,
                            dr_suite_path(suite));
    char names[3][128];
    if (r->ran) {
        dr_status st = write_images(page, r, names, err);
        if (st != DR_OK)
            return st;
    }
    summary_row(&page->summary, suite, r);
    page_text *t = &page->cases;
    text_printf(t, "<h2 id=\"case-%zu\">", r->index + 1);
    text_escaped(t, r->name);
    text_printf(t, " <span class=\"%s\">%s</span></h2>\n", r->passed ? "dr-pass" : "dr-fail",
                r->passed ? "PASS" : "FAIL");
    const char *description = dr_suite_case_description(suite, r->index);
    if (description) {
        text_raw(t, "<p>");
        text_escaped(t, description);
        text_raw(t, "</p>\n");
    }
    text_raw(t, "<p class=\"dr-note\">test <code>");
    text_escaped(t, dr_suite_case_test_backend(suite, r->index));
    text_raw(t, "</code> against the reference <code>");
    text_escaped(t, dr_suite_case_reference_backend(suite, r->index));
    text_raw(t, "</code>; scene <code>");
    text_escaped(t, dr_suite_case_scene(suite, r->index));
    uint32_t spp = dr_suite_case_spp(suite, r->index);
    if (spp)
        text_printf(t, "</code>; spp %u", (unsigned)spp);
    else
        text_raw(t, "</code>; the scene's spp");
    text_raw(t, r->expect_fail ? "; a negative control: every threshold must break</p>\n"
                               : "</p>\n");
    if (!r->ran) {
        text_raw(t, "<p class=\"dr-fail\">could not run: ");
        text_escaped(t, r->error.message);
        text_raw(t, "</p>\n");
    } else {
        limits_table(t, r);
        if (r->note_count) {
            text_raw(t, "<ul>\n");
            for (size_t i = 0; i < r->note_count; i++) {
                text_raw(t, "<li class=\"dr-fail\">");
                text_escaped(t, r->notes[i]);
                text_raw(t, "</li>\n");
            }
            text_raw(t, "</ul>\n");
        }
        beauty_table(t, r->report);
        text_raw(t, "<div class=\"dr-compare\">\n<figure><img class=\"dr-flip\" src=\"");
        text_escaped(t, names[0]);
        text_raw(t, "\" data-flip=\"");
        text_escaped(t, names[1]);
        text_raw(t, "\" data-label=\"reference: ");
        text_escaped(t, r->reference_label);
        text_raw(t, "\" data-flip-label=\"test: ");
        text_escaped(t, r->test_label);
        text_raw(t, "\" alt=\"reference: ");
        text_escaped(t, r->reference_label);
        text_raw(t, "\"><figcaption><span class=\"dr-flip-label\">reference: ");
        text_escaped(t, r->reference_label);
        text_raw(t, "</span> (click to flip)</figcaption></figure>\n<figure><img src=\"");
        text_escaped(t, names[1]);
        text_raw(t, "\" alt=\"test\"><figcaption>test: ");
        text_escaped(t, r->test_label);
        text_raw(t, "</figcaption></figure>\n<figure><img src=\"");
        text_escaped(t, names[2]);
        text_raw(t, "\" alt=\"|test - reference|\"><figcaption>|test − reference| (beauty, "
                    "log scale)</figcaption></figure>\n</div>\n");
    }
    if (page->summary.out_of_memory || page->cases.out_of_memory)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the page", page->dir);
    page->added++;
    page->passed += (size_t)(r->passed != 0);
    return DR_OK;
}

dr_status dr_suite_page_write(dr_suite_page *page, dr_error *err)
{
    if (!page)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_page_write: page is NULL");
    const dr_suite *suite = page->suite;
    page_text t = {0};
    text_raw(&t, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                 "<title>dropref validate: ");
    text_escaped(&t, dr_suite_path(suite));
    text_raw(&t, "</title>\n");
    text_raw(&t, suite_page_assets);
    text_raw(&t, "\n</head>\n<body>\n<h1>dropref validate: ");
    text_escaped(&t, dr_suite_path(suite));
    text_raw(&t, "</h1>\n");
    if (dr_suite_description(suite)) {
        text_raw(&t, "<p>");
        text_escaped(&t, dr_suite_description(suite));
        text_raw(&t, "</p>\n");
    }
    text_printf(&t, "<p><span class=\"%s\">%zu of %zu cases passed</span>",
                page->passed == page->added ? "dr-pass" : "dr-fail", page->passed, page->added);
    if (page->added < dr_suite_case_count(suite))
        text_printf(&t, " (%zu of the suite's %zu cases ran)", page->added,
                    dr_suite_case_count(suite));
    text_raw(&t, ". Images: the reference flips to the test image on a click; the heatmap "
                 "is |test − reference| of the beauty on a log scale.</p>\n"
                 "<div class=\"dr-wide\"><table class=\"dr-table\">\n<tr><th>case</th>"
                 "<th>test / reference</th><th>interior max</th><th>interior mean</th>"
                 "<th>silhouette max</th><th>silhouette mean</th><th>edge px</th>"
                 "<th>result</th></tr>\n");
    if (page->summary.bytes)
        text_raw(&t, page->summary.bytes);
    text_raw(&t, "</table></div>\n");
    if (page->cases.bytes)
        text_raw(&t, page->cases.bytes);
    text_raw(&t, "<div id=\"dr-page-status\" data-state=\"loading\"></div>\n</body>\n</html>\n");
    if (t.out_of_memory) {
        free(t.bytes);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the page", page->dir);
    }
    char path[4096];
    int n = snprintf(path, sizeof path, "%s/index.html", page->dir);
    if (n < 0 || (size_t)n >= sizeof path) {
        free(t.bytes);
        return dr_error_set(err, DR_ERR_IO, "%s: the page's directory name is too long",
                            page->dir);
    }
    dr_atomic_file f;
    dr_status st = dr_atomic_begin(path, &f, err);
    if (st == DR_OK) {
        st = dr_atomic_write_all(&f, t.bytes, t.size, err);
        if (st == DR_OK)
            st = dr_atomic_commit(&f, err);
        else
            dr_atomic_abort(&f);
    }
    free(t.bytes);
    return st;
}
