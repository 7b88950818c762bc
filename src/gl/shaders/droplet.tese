// droplet.tese — the visible cap (docs/model.md §3): the tessellated unit
// square mapped by drk_cap_offset — the part of the sphere the eye sees, up
// to the tangent circle, with the quad's grid undistorted as the eye sees
// it (q = 0: the paper's hemisphere, drk_hemisphere_offset) — oriented by
// the hemisphere frame the TCS computed once per patch (pole toward the
// eye, or −view axis with PL_POLE_AXIS). Triangles wind counter-clockwise
// seen from the pole; with the view-axis pole the hemisphere folds away
// from the eye beyond the tangent circle, and that fold is culled.
// @libraries: pipeline.glsl
layout(quads, equal_spacing, ccw) in;
patch in vec4 tc_sphere;
patch in uint tc_id;
patch in vec3 tc_pole;
patch in vec3 tc_tx;
patch in vec3 tc_ty;
patch in float tc_q;
out vec3 pl_offset;       // vertex − centre, world
flat out vec4 pl_sphere;  // centre, radius
flat out uint pl_id;      // index in the scene's droplet array
void main()
{
    vec3 h = drk_cap_offset(gl_TessCoord.x, gl_TessCoord.y, tc_sphere.w, tc_q);
    vec3 offset = h.x * tc_tx + h.y * tc_ty + h.z * tc_pole;
    pl_offset = offset;
    pl_sphere = tc_sphere;
    pl_id = tc_id;
    gl_Position = u_view_proj * vec4(tc_sphere.xyz + offset, 1.0);
}
