/* dr_suite.h — validation suites: scenes rendered by two backends,
 * compared (dr_compare.h) and held to the limits each case states
 * (dr_limits.h). The file format, `dropref-suite/1`, is docs/suite.md.
 *
 *     dr_suite *suite;
 *     if (dr_suite_load("golden/suite.json", &suite, err) != DR_OK) ...
 *     for (size_t i = 0; i < dr_suite_case_count(suite); i++) {
 *         dr_suite_result *r;
 *         if (dr_suite_run_case(suite, i, &r, err) != DR_OK) ...
 *         ... dr_suite_result_passed(r) ...
 *         dr_suite_result_destroy(r);
 *     }
 *     dr_suite_destroy(suite);
 *
 * Backends (a case names two, [test, reference]): a backend spec,
 * "NAME" or "NAME:key=value,...", a registered backend (dr_backend.h) with
 * its options and silhouette=exact|hemisphere, or one of the named
 * variants, each a spec (docs/suite.md "Backends"):
 *   "gl"               the GL path, tessellated hemispheres, interpolated
 *                      normals as the paper;
 *   "gl-exact-normal"  the GL path with the per-fragment sphere normal;
 *   "gl-impostor"      the GL path drawing ray-cast impostors;
 *   "model"            the oracle with the hemisphere silhouette, what the
 *                      GL path approximates;
 *   "model-exact"      the oracle with the exact sphere outline;
 *   "physical"         path-traced physics.
 */
#ifndef DROPREF_DR_SUITE_H
#define DROPREF_DR_SUITE_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_compare.h"
#include "dropref/dr_error.h"
#include "dropref/dr_limits.h"
#include "dropref/dr_report.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The named variants, in the order listed above; NULL out of range. */
size_t dr_suite_backend_count(void);
const char *dr_suite_backend_name(size_t index);

typedef struct dr_suite dr_suite;

/* Reads and checks the whole suite (every case, before anything renders).
 * Errors name the file and the place: "FILE: cannot read: REASON",
 * "FILE:LINE:COLUMN: ..." for JSON syntax (a duplicate key included), and
 * "FILE: $.cases[2].thresholds.beauty.interior.max_abs: must be >= 0 (got
 * -1)" for the rest; DR_ERR_IO, DR_ERR_PARSE, DR_ERR_INVALID, DR_ERR_NOMEM.
 * Scene files are not opened here: a missing scene fails its case. */
dr_status dr_suite_load(const char *path, dr_suite **out, dr_error *err);
void dr_suite_destroy(dr_suite *suite);

/* The path the suite was loaded from. */
const char *dr_suite_path(const dr_suite *suite);
/* The suite's "description"; NULL when it has none. */
const char *dr_suite_description(const dr_suite *suite);
size_t dr_suite_case_count(const dr_suite *suite);
/* Accessors of case `index` (< dr_suite_case_count); NULL / 0 out of range. */
const char *dr_suite_case_name(const dr_suite *suite, size_t index);
/* The case's "description"; NULL when it has none (or out of range). */
const char *dr_suite_case_description(const dr_suite *suite, size_t index);
/* The scene path, resolved against the suite's directory. */
const char *dr_suite_case_scene(const dr_suite *suite, size_t index);
const char *dr_suite_case_test_backend(const dr_suite *suite, size_t index);
const char *dr_suite_case_reference_backend(const dr_suite *suite, size_t index);
/* Samples per pixel for both backends; 0: the scene's. */
uint32_t dr_suite_case_spp(const dr_suite *suite, size_t index);
/* 1 when the case must break every one of its thresholds ("expect":
 * "fail", a negative control). */
int dr_suite_case_expect_fail(const dr_suite *suite, size_t index);
/* The limits the case is held to (NONFINITE first, then the thresholds in
 * the file's order); the comparison's fail threshold is *fail_abs. */
const dr_limit *dr_suite_case_limits(const dr_suite *suite, size_t index, size_t *count,
                                     double *fail_abs);

typedef struct dr_suite_result dr_suite_result;

/* Renders the case with both backends, compares them and judges the
 * limits. A case that cannot run (its scene cannot be loaded, a backend
 * fails, e.g. no GL context) still gives DR_OK and a result that failed,
 * with the reason in dr_suite_result_error(); a non-OK status means no
 * result (bad arguments, out of memory for the result itself). The result
 * keeps both rendered images until it is destroyed (dr_suite_page_add
 * writes them): destroy each result when done with it. */
dr_status dr_suite_run_case(const dr_suite *suite, size_t index, dr_suite_result **out,
                            dr_error *err);
void dr_suite_result_destroy(dr_suite_result *result);

const char *dr_suite_result_case_name(const dr_suite_result *result);
/* "NAME [BACKEND]": how the two images are named in the report. */
const char *dr_suite_result_test_label(const dr_suite_result *result);
const char *dr_suite_result_reference_label(const dr_suite_result *result);
/* Why the case could not run; "" when it ran. */
const char *dr_suite_result_error(const dr_suite_result *result);
/* NULL when the case could not run. */
const dr_compare_report *dr_suite_result_report(const dr_suite_result *result);
const dr_verdict *dr_suite_result_verdict(const dr_suite_result *result);
/* A case passes when it ran and its verdict is not FAIL; with expect
 * "fail", when it ran, has no NaN/Inf and every threshold is over its
 * bound. */
int dr_suite_result_passed(const dr_suite_result *result);
/* The lines that say why the case failed (none when it passed): the
 * breaches; for expect "fail", each threshold that held. */
size_t dr_suite_result_note_count(const dr_suite_result *result);
const char *dr_suite_result_note(const dr_suite_result *result, size_t index);

/* Adds the result to a dropref-validate/1 document (dr_report.h). */
dr_status dr_suite_result_add_to_report(const dr_suite_result *result,
                                        dr_report_validate *doc, dr_error *err);

/* ---- the suite's page (`dropref validate SUITE.json --html DIR`) ----------
 *
 * One static folder: DIR/index.html and the PNG images it shows, no
 * network. The page has the suite's description, a summary table (one row
 * per case, as `dropref validate` prints), and per case its description,
 * backends, scene and spp, every limit with its bound, the measured value
 * and whether it held, the notes that say why a case failed, the beauty's
 * metrics per mask, and three images side by side: the reference (a click
 * flips it to the test image and back), the test and the heatmap of
 * |test − reference| (dr_compare_write_heatmap). A case that could not run
 * shows its error. The style sheet and script are those of every dropref
 * page (src/validate/page_assets.html); the script records in the page
 * whether every image loaded (#dr-page-status), for a browser test.
 *
 *     dr_suite_page *page;
 *     dr_suite_page_create(suite, "out/page", &page, err);
 *     ... for each case: dr_suite_run_case(...); dr_suite_page_add(page, r, err); ...
 *     dr_suite_page_write(page, err);
 *     dr_suite_page_destroy(page);
 *
 * Images are written when a case is added (so its renders need not be
 * kept), as CASE-NN-<name>-{reference,test,heatmap}.png, <name> the case
 * name with every character outside [A-Za-z0-9_-] replaced by '_'; each
 * image and index.html are written to a temporary file and renamed. */
typedef struct dr_suite_page dr_suite_page;

/* Creates `dir` when it does not exist (its parent must); fails with
 * DR_ERR_IO naming dir when it cannot, or when it exists and is not a
 * directory. The suite must outlive the page. */
dr_status dr_suite_page_create(const dr_suite *suite, const char *dir, dr_suite_page **out,
                               dr_error *err);
/* Adds a case of the page's suite: writes its images (previews as `dropref
 * render --preview` at exposure 0) and keeps its part of the page. */
dr_status dr_suite_page_add(dr_suite_page *page, const dr_suite_result *result, dr_error *err);
/* Writes DIR/index.html with every case added so far. */
dr_status dr_suite_page_write(dr_suite_page *page, dr_error *err);
void dr_suite_page_destroy(dr_suite_page *page);

#ifdef __cplusplus
}
#endif
#endif
