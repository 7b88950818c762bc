/* dr_report.h — the JSON documents of a comparison and of a validation run.
 *
 * dropref-compare/1: one comparison (dr_compare.h), written by `dropref
 * compare --json`:
 *   {"format": "dropref-compare/1", "test": LABEL, "reference": LABEL,
 *    "width", "height", "settings": {fail_abs, fail_relative, warn_abs,
 *    warn_relative, epsilon, alpha, psnr_peak, relative_error},
 *    "has_masks", "layers": {LAYER: {MASK: STATS}}, "missing_layers":
 *    [{"layer", "present_in"}], "nonfinite": {"count", "first"},
 *    "silhouette": {...} or null, "ztest": {...} or null,
 *    "passed", "warned"}               (the last two with a verdict)
 * with STATS {pixels, values, max_abs, max_at [x, y], max_channel,
 * mean_abs, rmse, psnr, peak, mean_rel, over_fail, percent_over_fail,
 * over_warn, percent_over_warn}; masks other than "all" only when
 * has_masks. A number that is not finite (PSNR of equal images, the
 * silhouette deviation with outlines in one image only) is null.
 *
 * dropref-validate/1: a run of a suite (dr_suite.h), written by `dropref
 * validate --json`:
 *   {"format": "dropref-validate/1", "suite": LABEL,
 *    "cases": [a dropref-compare/1 object without passed/warned, plus
 *              "case": NAME, "expect": "fail" (only for such a case) and
 *              "passed"; or {"case": NAME, "error": MESSAGE, "passed":
 *              false} for a case that could not run],
 *    "passed": every case passed}
 *
 * Reals are written with 17 significant digits (they read back to the same
 * double), indented by 2, with a final newline, to a temporary file renamed
 * over the path (dr_atomic_file.h).
 */
#ifndef DROPREF_DR_REPORT_H
#define DROPREF_DR_REPORT_H

#include "dropref/dr_compare.h"
#include "dropref/dr_error.h"
#include "dropref/dr_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes the dropref-compare/1 document of `report`; `verdict` may be NULL
 * (then no "passed" / "warned": passed is a level below FAIL, warned the
 * level WARN). */
dr_status dr_report_write_compare(const char *path, const dr_compare_report *report,
                                  const char *test_label, const char *reference_label,
                                  const dr_verdict *verdict, dr_error *err);

/* A dropref-validate/1 document, built one case at a time: each report is
 * turned into JSON when it is added, so it need not be kept. */
typedef struct dr_report_validate dr_report_validate;

dr_status dr_report_validate_create(const char *suite_label, dr_report_validate **out,
                                    dr_error *err);
void dr_report_validate_destroy(dr_report_validate *doc);
/* A case that ran. expect_fail: the case is one that must break its
 * limits (docs/suite.md); passed is its outcome either way. */
dr_status dr_report_validate_add_case(dr_report_validate *doc, const char *name,
                                      const dr_compare_report *report,
                                      const char *test_label, const char *reference_label,
                                      int expect_fail, int passed, dr_error *err);
/* A case that could not run, and why (it failed). */
dr_status dr_report_validate_add_error(dr_report_validate *doc, const char *name,
                                       const char *message, dr_error *err);
dr_status dr_report_validate_write(dr_report_validate *doc, const char *path,
                                   dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
