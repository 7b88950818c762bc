# Tests of the optics core, each against a reference that shares no code with
# src/optics (brute force, __float128, dense sampling). The __float128
# references need the type and libquadmath (tests/quad_ref.h); without them
# each test is still registered and reports SKIP, so none disappears.
# test_root also drives the root kernel by hand (src/optics/kernels/root.h)
# to hold the function-pointer form to it bit for bit.
foreach name : ['fresnel', 'refraction', 'hemisphere', 'lod', 'shading', 'entry', 'connection',
                'root']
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
