// droplet.tesc — sets every outer and inner level of the quad from the LOD
// formula (docs/model.md §2: the bound-keeping level, capped).
// @libraries: pipeline.glsl
layout(vertices = 1) out;
in vec4 vs_sphere[];
flat in uint vs_id[];
patch out vec4 tc_sphere;
patch out uint tc_id;
void main()
{
    tc_sphere = vs_sphere[0];
    tc_id = vs_id[0];
    bool bound_holds, below;
    float level = float(pl_lod_level(vs_sphere[0], bound_holds, below));
    gl_TessLevelOuter[0] = level;
    gl_TessLevelOuter[1] = level;
    gl_TessLevelOuter[2] = level;
    gl_TessLevelOuter[3] = level;
    gl_TessLevelInner[0] = level;
    gl_TessLevelInner[1] = level;
}
