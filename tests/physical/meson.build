# Tests of the physical backend, each against a closed form or an
# independent computation (docs/model.md §13).
foreach name : ['closed_forms', 'agreement', 'connections', 'convergence', 'camera_closed_form',
                'camera_mis', 'camera_variance']
  exe = executable('test_physical_' + name, 'test_physical_' + name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [dropref_dep, libm])
  test('physical_' + name, exe, suite : 'physical', timeout : 300)
endforeach
