# The library as a product: installed into a temporary root and used by a
# program outside the tree through pkg-config (test_install.sh).
test('install', find_program('test_install.sh'),
  args : [meson.project_build_root(), meson.project_source_root()],
  suite : 'install', timeout : 300,
  depends : [dropref_lib.get_shared_lib(), dropref_lib.get_static_lib(), dropref_exe])
