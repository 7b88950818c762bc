// droplet.tese — the front hemisphere (docs/model.md §3): the tessellated
// unit square mapped by dr_hemisphere_offset, oriented by the hemisphere
// frame the TCS computed once per patch (pole toward the eye, or −view axis
// with PL_POLE_AXIS). Triangles wind counter-clockwise seen from the pole,
// so the fold beyond the tangent circle faces away from the eye and is
// culled.
// @libraries: pipeline.glsl
layout(quads, equal_spacing, ccw) in;
patch in vec4 tc_sphere;
patch in uint tc_id;
patch in vec3 tc_pole;
patch in vec3 tc_tx;
patch in vec3 tc_ty;
out vec3 pl_offset;       // vertex − centre, world
flat out vec4 pl_sphere;  // centre, radius
flat out uint pl_id;      // index in the scene's droplet array
void main()
{
    vec3 h = dr_hemisphere_offset(gl_TessCoord.xy, tc_sphere.w);
    vec3 offset = h.x * tc_tx + h.y * tc_ty + h.z * tc_pole;
    pl_offset = offset;
    pl_sphere = tc_sphere;
    pl_id = tc_id;
    gl_Position = u_view_proj * vec4(tc_sphere.xyz + offset, 1.0);
}
