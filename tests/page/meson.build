# The HTML pages in a headless browser (Debian's chromium): the suite page of
# `dropref validate --html` (src/validate) and the speed–accuracy report of
# bench/report at --tiny. Each checks that every image and plot loaded, that
# no script error occurred and that every reference/test image flips, and
# keeps a screenshot in this build folder (validate-page.png,
# report-page.png); the report's plots are then held to their data
# (tests/report/check_plots.py report). Without chromium (or, for the report, python3-numpy and
# python3-matplotlib) the tests skip and say why.
check_page = files('check_page.py')
test('validate_page', python3,
  args : [check_page, 'make-validate', dropref_exe, files('page_suite.json'),
          meson.current_build_dir() / 'validate-page',
          meson.current_build_dir() / 'validate-page.png'],
  suite : 'page', timeout : 300)
test('report_page', python3,
  args : [check_page, 'make-report', meson.project_source_root() / 'bench' / 'report',
          meson.project_build_root(), meson.current_build_dir() / 'report-page',
          meson.current_build_dir() / 'report-page.png',
          meson.project_source_root() / 'tests' / 'report' / 'check_plots.py'],
  depends : [dropref_exe, bench_trace_exe, exr_planes_exe],
  suite : 'page', timeout : 900)
