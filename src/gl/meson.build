# The GL path: a headless OpenGL context (EGL + libepoxy), GLSL programs built
# from shader files embedded at build time, and the droplet pipeline.

# The pipeline's .c files, its shader files under shaders/ (stages .vert
# .tesc .tese .geom .frag .comp and libraries .glsl), and every #define a
# stage may be built with: the build-time check compiles each stage with all
# of them on (a multi-valued one, NAME=A|B|..., once per value) and with none.
gl_pipeline_sources = [
  'pipeline_programs.c',
  'pipeline_env.c',
  'pipeline_frame.c',
  'pipeline_render.c',
]
gl_pipeline_shaders = [
  'pipeline.glsl',
  'environment.glsl',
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
  'lod_probe.vert',
]
gl_shader_permutation_defines = [
  'DR_EFFECT_FRONT_DIFFUSE',
  'DR_EFFECT_FRONT_SPECULAR',
  'DR_EFFECT_BACK_DIFFUSE',
  'DR_EFFECT_BACK_SPECULAR',
  'DR_EFFECT_ENV_REFLECTION',
  'DR_EFFECT_ENV_REFRACTION',
  'DR_EFFECT_LIGHT_REFRACTION',
  'DR_EFFECT_ABSORPTION',
  'DR_EFFECT_FRESNEL',
  'PL_CAMERA_ORTHO',
  'PL_POLE_AXIS',
  'PL_ENV=0|1|2|3', # constant, cubemap, lat-long, sky
  'PL_EXACT_NORMAL',
  'PL_PEEL',
  'PL_COUNT_ONLY',
  'PL_CASCADE',
  'PL_LOD_CULL',
]

epoxy_dep = dependency('epoxy')
egl_dep = dependency('egl')
python3 = find_program('python3')
glslang = find_program('glslangValidator', required : false)

gl_shader_files = []
foreach name : ['common.glsl', 'optics.glsl'] + gl_pipeline_shaders
  gl_shader_files += files('shaders' / name)
endforeach

embed_script = files('embed_shaders.py')
gl_shader_sources = custom_target('gl_shader_sources',
  input : gl_shader_files,
  output : ['gl_shader_sources.c', 'gl_shader_sources.h'],
  command : [python3, embed_script, 'embed',
             '--c', '@OUTPUT0@', '--h', '@OUTPUT1@', '@INPUT@'],
  depend_files : embed_script)

# The same assembly the host compiles, validated at build time: a shader
# error fails the build with glslang's message naming the file.
if glslang.found()
  gl_shader_check = custom_target('gl_shader_check',
    input : gl_shader_files,
    output : 'gl_shader_check.stamp',
    command : [python3, embed_script, 'check',
               '--validator', glslang,
               '--stamp', '@OUTPUT@',
               '--work', meson.current_build_dir() / 'shader_check',
               '--defines', ','.join(gl_shader_permutation_defines),
               '@INPUT@'],
    depend_files : embed_script,
    build_by_default : true)
else
  warning('glslangValidator not found (Debian: glslang-tools): GLSL is not checked at build time')
endif

gl_sources = files('gl_context.c', 'gl_shader.c') + files(gl_pipeline_sources)

gl_generated_inc = include_directories('.')  # build dir twin holds the generated header
gl_lib = static_library('dropref_gl',
  gl_sources, gl_shader_sources,
  include_directories : [inc, render_internal_inc, gl_generated_inc],
  dependencies : [epoxy_dep, egl_dep, render_dep, scene_dep, io_dep, optics_dep])
gl_dep = declare_dependency(link_with : gl_lib,
  sources : gl_shader_sources[1],
  include_directories : [inc, render_internal_inc, gl_generated_inc],
  dependencies : [epoxy_dep, egl_dep, render_dep, scene_dep, io_dep, optics_dep])
