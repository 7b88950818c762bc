// droplet.tesc — sets every outer and inner level of the quad from the LOD
// formula (docs/model.md §2: the bound-keeping level, capped), and the
// hemisphere's pole and frame (§3), which are the same for every vertex of
// the patch.
// @libraries: pipeline.glsl
layout(vertices = 1) out;
in vec4 vs_sphere[];
flat in uint vs_id[];
patch out vec4 tc_sphere;
patch out uint tc_id;
patch out vec3 tc_pole; // toward the eye, or −view axis with PL_POLE_AXIS
patch out vec3 tc_tx;   // dr_hemisphere_frame of the pole
patch out vec3 tc_ty;
void main()
{
    tc_sphere = vs_sphere[0];
    tc_id = vs_id[0];
    vec3 pole = pl_pole(vs_sphere[0].xyz);
    vec3 tx, ty;
    dr_hemisphere_frame(pole, tx, ty);
    tc_pole = pole;
    tc_tx = tx;
    tc_ty = ty;
    float level = float(dr_droplet_lod(vs_sphere[0]).level);
    gl_TessLevelOuter[0] = level;
    gl_TessLevelOuter[1] = level;
    gl_TessLevelOuter[2] = level;
    gl_TessLevelOuter[3] = level;
    gl_TessLevelInner[0] = level;
    gl_TessLevelInner[1] = level;
}
