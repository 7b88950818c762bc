// lod_probe.vert — runs the TCS's level computation on each kept droplet
// and hands it to transform feedback, so the reported levels are the ones
// the GPU drew with.
// @libraries: pipeline.glsl
layout(location = 0) in vec4 a_sphere;
layout(location = 1) in uint a_id;
flat out int probe_level;
flat out int probe_bound_holds;
void main()
{
    drk_lod lod = dr_droplet_lod(a_sphere);
    probe_level = lod.level;
    probe_bound_holds = lod.bound_holds ? 1 : 0;
}
