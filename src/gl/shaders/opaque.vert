// opaque.vert — opaque triangles in world space, one face normal per
// triangle (the tracer's geometric normal from the CCW winding).
// @libraries: pipeline.glsl environment.glsl
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_face_normal;
out vec3 v_world;
flat out vec3 v_normal;
void main()
{
    v_world = a_position;
    v_normal = a_face_normal;
    gl_Position = u_view_proj * vec4(a_position, 1.0);
}
