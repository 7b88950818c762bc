/* suite_run.c — one case of a suite: load the scene, render it with both
 * backends, compare, judge the case's limits (dr_suite.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "suite_internal.h"

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static char *text_of(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *text = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (text) {
        va_start(ap, fmt);
        vsnprintf(text, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    return text;
}

static dr_status render_with(const suite_case *c, const suite_backend *b, const dr_scene *scene,
                             dr_image **out, dr_error *err)
{
    dr_status st = suite_backend_render(b, scene, c->spp, out, err);
    if (st != DR_OK)
        dr_error_prefix(err, "case '%s', backend '%s'", c->name, b->name);
    return st;
}

/* Renders, compares and judges; an error here is the case's, not the
 * caller's. The two images stay in the result (the page writes them). */
static dr_status run(const suite_case *c, dr_suite_result *r, dr_error *err)
{
    dr_scene *scene = NULL;
    dr_image *test = NULL, *reference = NULL;
    dr_status st = dr_scene_load(c->scene_path, NULL, &scene, err);
    if (st != DR_OK)
        dr_error_prefix(err, "case '%s': scene", c->name);
    if (st == DR_OK)
        st = render_with(c, &c->test, scene, &test, err);
    if (st == DR_OK)
        st = render_with(c, &c->reference, scene, &reference, err);
    if (st == DR_OK) {
        dr_compare_desc desc = {0};
        desc.test = test;
        desc.test_label = r->test_label;
        desc.reference = reference;
        desc.reference_label = r->reference_label;
        /* The percentage rules count pixels over fail_abs (0 without them). */
        desc.fail_abs = desc.warn_abs = c->fail_abs;
        st = dr_compare_run(&desc, &r->report, err);
    }
    if (st == DR_OK)
        st = dr_verdict_create(r->report, c->limits, c->limit_count, &r->verdict, err);
    if (st == DR_OK) {
        r->test = test;
        r->reference = reference;
    } else {
        dr_image_destroy(test);
        dr_image_destroy(reference);
    }
    dr_scene_destroy(scene);
    return st;
}

static int add_note(dr_suite_result *r, char *note)
{
    char **grown = note ? realloc(r->notes, (r->note_count + 1) * sizeof *grown) : NULL;
    if (!grown) {
        free(note);
        return 0;
    }
    r->notes = grown;
    r->notes[r->note_count++] = note;
    return 1;
}

/* passed and the notes that say why not. Expect pass: the breaches. Expect
 * fail: no NaN/Inf, and every threshold measured and over its bound; each
 * one that held (or could not be measured) is a note. */
static int judge(const suite_case *c, dr_suite_result *r)
{
    int ok = 1;
    if (!c->expect_fail) {
        for (size_t i = 0; ok && i < dr_verdict_breach_count(r->verdict); i++)
            ok = add_note(r, text_of("%s", dr_verdict_breach(r->verdict, i)->text));
    } else {
        for (size_t i = 0; ok && i < dr_verdict_result_count(r->verdict); i++) {
            const dr_limit_result *res = dr_verdict_result(r->verdict, i);
            int broken = res->level == DR_VERDICT_FAIL && res->reason == DR_LIMIT_MEASURED;
            if (res->kind == DR_LIMIT_NONFINITE ? !broken : broken)
                continue;
            if (res->kind != DR_LIMIT_NONFINITE && res->reason == DR_LIMIT_MEASURED)
                ok = add_note(r, text_of("held, expected to break: %s", res->text));
            else
                ok = add_note(r, text_of("%s", res->text));
        }
    }
    r->passed = ok && r->note_count == 0;
    return ok;
}

dr_status dr_suite_run_case(const dr_suite *suite, size_t index, dr_suite_result **out,
                            dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_run_case: out is NULL");
    *out = NULL;
    if (!suite || index >= suite->case_count)
        return dr_error_set(err, DR_ERR_INVALID, "dr_suite_run_case: no case %zu", index);
    const suite_case *c = &suite->cases[index];
    dr_suite_result *r = calloc(1, sizeof *r);
    if (r) {
        r->index = index;
        r->name = text_of("%s", c->name);
        r->test_label = text_of("%s [%s]", c->name, c->test.name);
        r->reference_label = text_of("%s [%s]", c->name, c->reference.name);
        r->expect_fail = c->expect_fail;
    }
    if (!r || !r->name || !r->test_label || !r->reference_label) {
        dr_suite_result_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "case '%s': out of memory", c->name);
    }
    dr_error_clear(&r->error);
    r->ran = run(c, r, &r->error) == DR_OK;
    if (!r->ran) {
        dr_compare_report_destroy(r->report);
        r->report = NULL;
    } else if (!judge(c, r)) {
        dr_suite_result_destroy(r);
        return dr_error_set(err, DR_ERR_NOMEM, "case '%s': out of memory", c->name);
    }
    *out = r;
    return DR_OK;
}

void dr_suite_result_destroy(dr_suite_result *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < r->note_count; i++)
        free(r->notes[i]);
    free(r->notes);
    dr_verdict_destroy(r->verdict);
    dr_compare_report_destroy(r->report);
    dr_image_destroy(r->test);
    dr_image_destroy(r->reference);
    free(r->name);
    free(r->test_label);
    free(r->reference_label);
    free(r);
}

const char *dr_suite_result_case_name(const dr_suite_result *r) { return r->name; }
const char *dr_suite_result_test_label(const dr_suite_result *r) { return r->test_label; }

const char *dr_suite_result_reference_label(const dr_suite_result *r)
{
    return r->reference_label;
}

const char *dr_suite_result_error(const dr_suite_result *r)
{
    return r->ran ? "" : r->error.message;
}

const dr_compare_report *dr_suite_result_report(const dr_suite_result *r)
{
    return r->ran ? r->report : NULL;
}

const dr_verdict *dr_suite_result_verdict(const dr_suite_result *r)
{
    return r->ran ? r->verdict : NULL;
}

int dr_suite_result_passed(const dr_suite_result *r) { return r->passed; }

size_t dr_suite_result_note_count(const dr_suite_result *r) { return r->note_count; }

const char *dr_suite_result_note(const dr_suite_result *r, size_t index)
{
    return index < r->note_count ? r->notes[index] : NULL;
}

dr_status dr_suite_result_add_to_report(const dr_suite_result *r, dr_report_validate *doc,
                                        dr_error *err)
{
    if (!r->ran)
        return dr_report_validate_add_error(doc, r->name, r->error.message, err);
    return dr_report_validate_add_case(doc, r->name, r->report, r->test_label,
                                       r->reference_label, r->expect_fail, r->passed, err);
}
