# The speed–accuracy report's plots (bench/speed_accuracy/plots.py) held to
# their data (check_plots.py, rules in plot_rules.py): plots drawn by the
# report's own code from hard data, and negative controls (plots the test
# draws itself, each breaking one rule) that must be rejected. The plots
# of a real report are checked by the report_page test (its --tiny run)
# and by .ci/run (the --quick run). Without python3-matplotlib it skips and
# says why.
test('report_plots', python3,
  args : [files('check_plots.py'), 'selftest',
          meson.project_source_root() / 'bench' / 'report',
          meson.current_build_dir() / 'selftest'],
  suite : 'report', timeout : 300)
