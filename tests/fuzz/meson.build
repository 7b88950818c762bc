# Fuzz targets for every parser of untrusted input, and the replay of their
# corpora (tests/corpus/<target>/) as tests.
#
# Each target is one file defining fuzz_target_name, fuzz_target_place and
# fuzz_target_run (fuzz_target.h). It is built twice:
#   - corpus_<target>: with replay_main.c, always, as a test that replays
#     tests/corpus/<target>/ against its MANIFEST (no fuzzer needed);
#   - fuzz_<target>: with libfuzzer_main.c, only with -Dfuzz=true (clang),
#     run by tests/fuzz/run-fuzzers for a given time.
#
# Adding a target:
#   1. write tests/fuzz/fuzz_NAME.c (see fuzz_mesh.c for a file named by a
#      scene, fuzz_suite.c for a file read by the library directly,
#      fuzz_vof.c for bytes the library reads from memory);
#   2. add a row to fuzz_targets below: its sources, c_args, dependencies
#      and include directories beyond the common ones;
#   3. create tests/corpus/NAME/ with seed inputs and a MANIFEST giving
#      each one's expected status (replay_main.c describes the format), and
#      optionally tests/fuzz/dict/NAME.dict (libFuzzer's dictionary format);
#   4. ninja && meson test corpus_NAME; tests/fuzz/run-fuzzers --targets NAME.

fuzz_inc = include_directories('.')
fuzz_common = files('fuzz_common.c')
fuzz_targets = {
  'scene_json' : {'sources' : files('fuzz_scene_json.c'), 'c_args' : []},
  'droplets_csv' : {'sources' : files('fuzz_droplet_file.c'),
                    'c_args' : ['-DFUZZ_DROPLET_FORMAT="csv"']},
  'droplets_f32' : {'sources' : files('fuzz_droplet_file.c'),
                    'c_args' : ['-DFUZZ_DROPLET_FORMAT="f32"']},
  'mesh_obj' : {'sources' : files('fuzz_mesh.c'), 'c_args' : ['-DFUZZ_MESH_EXT="obj"']},
  'mesh_ply' : {'sources' : files('fuzz_mesh.c'), 'c_args' : ['-DFUZZ_MESH_EXT="ply"']},
  'mesh_stl' : {'sources' : files('fuzz_mesh.c'), 'c_args' : ['-DFUZZ_MESH_EXT="stl"']},
  'env_exr' : {'sources' : files('fuzz_env_image.c'), 'c_args' : ['-DFUZZ_IMAGE_EXT="exr"']},
  'env_hdr' : {'sources' : files('fuzz_env_image.c'), 'c_args' : ['-DFUZZ_IMAGE_EXT="hdr"']},
  'env_png' : {'sources' : files('fuzz_env_image.c'), 'c_args' : ['-DFUZZ_IMAGE_EXT="png"']},
  'suite' : {'sources' : files('fuzz_suite.c'), 'c_args' : [], 'dependencies' : [validate_dep]},
  'vof' : {'sources' : files('fuzz_vof.c'), 'c_args' : []},
}

fuzz_common_deps = [dropref_dep, libm]
fuzz_common_inc = [inc, fuzz_inc]

foreach name, t : fuzz_targets
  deps = fuzz_common_deps + t.get('dependencies', [])
  incs = fuzz_common_inc + t.get('include_directories', [])
  replay = executable('corpus_' + name, t['sources'], fuzz_common, 'replay_main.c',
    c_args : t['c_args'],
    include_directories : incs,
    dependencies : deps)
  test('corpus_' + name, replay,
    args : [meson.project_source_root() / 'tests' / 'corpus' / name],
    suite : 'corpus', timeout : 300)
  if get_option('fuzz')
    executable('fuzz_' + name, t['sources'], fuzz_common, 'libfuzzer_main.c',
      c_args : t['c_args'],
      link_args : ['-fsanitize=fuzzer'],
      include_directories : incs,
      dependencies : deps)
  endif
endforeach
