// droplet.vert — trivial: one droplet record per patch vertex.
// @libraries: pipeline.glsl
layout(location = 0) in vec4 a_sphere;
layout(location = 1) in uint a_id;
out vec4 vs_sphere;
flat out uint vs_id;
void main()
{
    vs_sphere = a_sphere;
    vs_id = a_id;
}
