# Tests of the optics core, each against a reference that shares no code with
# src/optics (brute force, __float128, dense sampling). The __float128
# references need the type and libquadmath (tests/quad_ref.h); without them
# each test is still registered and reports SKIP, so none disappears.
# test_root also drives the root kernel by hand (src/optics/kernels/root.h)
# to hold the function-pointer form to it bit for bit.
foreach name : ['fresnel', 'refraction', 'hemisphere', 'lod', 'shading', 'entry_figures', 'entry_hard',
    'entry_random', 'connection', 'root']
  if have_float128
    exe = executable('test_optics_' + name, 'test_' + name + '.c',
      include_directories : [inc, test_inc, include_directories('../../src/optics')],
      dependencies : [optics_dep, quadmath_dep, libm])
    test('optics_' + name, exe, suite : 'optics', timeout : 120)
  else
    test('optics_' + name, skip_without_float128, args : skip_float128_args,
      suite : 'optics')
  endif
endforeach

# dr_lod_compute's refusal of inputs outside its domain (needs no reference).
test('optics_lod_invalid', executable('test_optics_lod_invalid', 'test_lod_invalid.c',
    include_directories : [inc, test_inc],
    dependencies : [optics_dep, libm]),
  suite : 'optics', timeout : 60)

# The connection's property test and closed-form checks: long double
# references (80-bit on x86-64; they report SKIP where long double is double).
foreach name : ['connection_roots', 'connection_far', 'pixel_measure']
  exe = executable('test_optics_' + name, 'test_' + name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [optics_dep, libm])
  test('optics_' + name, exe, suite : 'optics', timeout : 120)
endforeach
