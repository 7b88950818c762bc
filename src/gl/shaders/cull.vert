// cull.vert — passes one droplet record (sphere, original index) on to the
// culling geometry shader.
// @libraries: pipeline.glsl
layout(location = 0) in vec4 a_sphere; // centre, radius
layout(location = 1) in uint a_id;     // index in the scene's droplet array
out vec4 vs_sphere;
flat out uint vs_id;
void main()
{
    vs_sphere = a_sphere;
    vs_id = a_id;
}
