# Tests of the optics core, each against a reference that shares no code with
# src/optics (brute force, __float128, dense sampling).
quadmath = cc.find_library('quadmath', required : true)
foreach name : ['fresnel', 'refraction', 'hemisphere', 'lod', 'shading', 'entry', 'connection']
  src = 'test_' + name + '.c'
  if fs.exists(src)
    exe = executable('test_optics_' + name, src,
      include_directories : [inc, test_inc],
      dependencies : [optics_dep, quadmath, libm])
    test('optics_' + name, exe, suite : 'optics', timeout : 120)
  endif
endforeach
