# The GL path: a headless OpenGL context (EGL + libepoxy), GLSL programs built
# from shader files embedded at build time, and the droplet pipeline.

# The pipeline's .c files and its shader files under shaders/ (stages .vert
# .tesc .tese .geom .frag .comp and libraries .glsl). The permutations a
# stage may be built with come from the tables (include/dropref/dr_tables.h
# DR_EFFECT_TABLE, pipeline_permutations.h): the build-time check compiles
# each stage with all of them on (a multi-valued one once per value) and off.
gl_pipeline_sources = [
  'pipeline_programs.c',
  'pipeline_env.c',
  'pipeline_resources.c',
  'pipeline_uniforms.c',
  'pipeline_passes.c',
  'pipeline_readback.c',
  'pipeline_composite.c',
  'pipeline_render.c',
  'gl_stats.c',
  'gl_backend.c',
]
gl_pipeline_shaders = [
  'pipeline.glsl',
  'environment.glsl',
  'droplet_layer.glsl',
  'opaque_shading.glsl',
  'background.vert',
  'background.frag',
  'opaque.vert',
  'opaque.frag',
  'cull.vert',
  'cull.geom',
  'droplet.vert',
  'droplet.tesc',
  'droplet.tese',
  'droplet.frag',
  'impostor.geom',
  'lod_probe.vert',
]

epoxy_dep = dependency('epoxy')
egl_dep = dependency('egl')
python3 = find_program('python3')
glslang = find_program('glslangValidator', required : false)
embed_script = files('embed_shaders.py')

# The shared tables as GLSL: the first part of every stage.
gl_table_headers = files('../../include/dropref/dr_tables.h', 'pipeline_permutations.h')
gl_tables_glsl = custom_target('gl_tables_glsl',
  input : gl_table_headers,
  output : 'tables.glsl',
  command : [python3, embed_script, 'tables', '--out', '@OUTPUT@', '@INPUT@'],
  depend_files : embed_script)

gl_shader_files = []
foreach name : ['common.glsl', 'optics.glsl'] + gl_pipeline_shaders
  gl_shader_files += files('shaders' / name)
endforeach

# The optics kernels (src/optics/meson.build), embedded after common.glsl
# in their order: C and GLSL at once.
kernel_args = []
foreach k : optics_kernels
  kernel_args += ['--kernel', k]
endforeach

gl_shader_sources = custom_target('gl_shader_sources',
  input : [gl_tables_glsl] + gl_shader_files,
  output : ['gl_shader_sources.c', 'gl_shader_sources.h'],
  command : [python3, embed_script, 'embed',
             '--c', '@OUTPUT0@', '--h', '@OUTPUT1@'] + kernel_args + ['@INPUT@'],
  depend_files : [embed_script, optics_kernels])

# The same assembly the host compiles, validated at build time: a shader
# error fails the build with glslang's message naming the file.
if glslang.found()
  table_args = []
  foreach h : gl_table_headers
    table_args += ['--tables', h]
  endforeach
  gl_shader_check = custom_target('gl_shader_check',
    input : [gl_tables_glsl] + gl_shader_files,
    output : 'gl_shader_check.stamp',
    command : [python3, embed_script, 'check',
               '--validator', glslang,
               '--stamp', '@OUTPUT@',
               '--work', meson.current_build_dir() / 'shader_check'] +
              table_args + kernel_args + ['@INPUT@'],
    depend_files : [embed_script, gl_table_headers, optics_kernels],
    build_by_default : true)
else
  warning('glslangValidator not found (Debian: glslang-tools): GLSL is not checked at build time')
endif

gl_sources = files('gl_context.c', 'gl_shader.c', 'gl_stage.c') + files(gl_pipeline_sources)

gl_generated_inc = include_directories('.')  # build dir twin holds the generated header
gl_lib = static_library('dropref_gl',
  gl_sources, gl_shader_sources,
  include_directories : [inc, gl_generated_inc, base_inc],
  dependencies : [epoxy_dep, egl_dep, render_dep, scene_dep, io_dep, optics_dep])
gl_dep = declare_dependency(link_with : gl_lib,
  sources : gl_shader_sources[1],
  include_directories : [inc, gl_generated_inc],
  dependencies : [epoxy_dep, egl_dep, render_dep, scene_dep, io_dep, optics_dep])
backend_deps += gl_dep
