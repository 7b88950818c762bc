# The library as a product: installed into a temporary root and used by a
# program outside the tree through pkg-config (test_install.sh).
# A sanitized build's library needs the sanitizer runtime in the program that
# links it, so the external program is built with the same compiler and flags.
install_cflags = []
if get_option('b_sanitize') != 'none'
  install_cflags += ['-fsanitize=' + get_option('b_sanitize'), '-fno-omit-frame-pointer']
endif
install_env = environment()
install_env.set('CC', ' '.join(meson.get_compiler('c').cmd_array()))
install_env.set('EXTRA_CFLAGS', ' '.join(install_cflags))
test('install', find_program('test_install.sh'),
  args : [meson.project_build_root(), meson.project_source_root()],
  env : install_env,
  suite : 'install', timeout : 300,
  depends : [dropref_lib.get_shared_lib(), dropref_lib.get_static_lib(), dropref_exe])
