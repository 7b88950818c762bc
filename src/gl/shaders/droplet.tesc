// droplet.tesc — sets every outer and inner level of the quad from the LOD
// formula (docs/model.md §2: the bound-keeping level for the outline seen
// from the eye, capped), and the visible cap's pole, frame and q = R/d
// (§3), which are the same for every vertex of the patch.
// @libraries: pipeline.glsl
layout(vertices = 1) out;
in vec4 vs_sphere[];
flat in uint vs_id[];
patch out vec4 tc_sphere;
patch out uint tc_id;
patch out vec3 tc_pole; // toward the eye, or −view axis with PL_POLE_AXIS
patch out vec3 tc_tx;   // drk_hemisphere_frame of the pole
patch out vec3 tc_ty;
patch out float tc_q;   // drk_cap_offset's q: R/d toward the eye, 0 for the hemisphere
void main()
{
    tc_sphere = vs_sphere[0];
    tc_id = vs_id[0];
    vec3 pole = pl_pole(vs_sphere[0].xyz);
    drk_frame frame = drk_hemisphere_frame(pole);
    tc_pole = pole;
    tc_tx = frame.tx;
    tc_ty = frame.ty;
#if PL_CAMERA_ORTHO || PL_POLE_AXIS
    tc_q = 0.0; // the hemisphere: orthographic, or the view-axis pole's literal reading
#else
    // The eye inside the sphere (dropped by the culling pass) would give
    // q ≥ 1; clamped, the cap shrinks to the pole.
    tc_q = min(vs_sphere[0].w / length(u_eye - vs_sphere[0].xyz), 1.0);
#endif
    float level = float(dr_droplet_lod(vs_sphere[0]).level);
    gl_TessLevelOuter[0] = level;
    gl_TessLevelOuter[1] = level;
    gl_TessLevelOuter[2] = level;
    gl_TessLevelOuter[3] = level;
    gl_TessLevelInner[0] = level;
    gl_TessLevelInner[1] = level;
}
