// impostor.geom — the impostor geometry (docs/model.md §12): one droplet
// record in, one quad out that contains the droplet's whole projection —
// the sphere screen bound (dr_sphere_screen_bound, pipeline.glsl: the
// tangent-plane rectangle of the projected ellipse, exact) padded against
// float rounding, or the whole viewport when the sphere reaches the eye
// plane (its projection is unbounded) or the rectangle is too large for
// float clip coordinates. Rasterisation samples pixel centres, and a pixel
// centre the fragment shader finds on the sphere lies in the ellipse up to
// the shader's own rounding: the quad needs no pixel of margin, only the
// rounding of the bound, of the corners' world positions and of their
// projection — a few float ulps of the tangent-plane coordinates, the
// eye's and the centre's coordinates over the quad's depth, and the
// quad's depth. 2^-16 of their sum is over a hundred ulps. The quad lies at
// the view depth of the sphere's nearest point (clamped to [near, far];
// GL_DEPTH_CLAMP keeps it from being clipped), so every depth the fragment
// shader writes is ≥ the quad's own: the conservative depth it declares
// (depth_greater) holds. A sphere wholly before the near plane or beyond
// the far plane emits nothing. The fragment shader (droplet.frag,
// PL_IMPOSTOR) decides coverage by meeting each pixel's ray with the sphere.
// @libraries: pipeline.glsl
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
in vec4 vs_sphere[];
flat in uint vs_id[];
flat out vec4 pl_sphere;
flat out uint pl_id;

void pl_emit(vec4 clip, vec4 s, uint id)
{
    gl_Position = clip;
    pl_sphere = s;
    pl_id = id;
    EmitVertex();
}

void main()
{
    vec4 s = vs_sphere[0];
    uint id = vs_id[0];
    float z = dot(s.xyz - u_eye, u_cam_forward); // view depth of the centre
    if (z + s.w < u_near || z - s.w > u_far)
        return;
    float depth = clamp(z - s.w, u_near, u_far);
    // The viewport's half extent in the tangent plane.
    vec2 half_view = 1.0 / u_proj_scale;
    drk_screen_bound b = dr_sphere_screen_bound(s);
    vec2 axis = vec2(b.axis_x, b.axis_y);
    float reach = max(max(abs(b.rho_min), abs(b.rho_max)), b.tau);
    if (!b.bounded || !(reach < 64.0 * max(half_view.x, half_view.y))) {
        // The whole viewport, at the near plane (window depth 0).
        for (int k = 0; k < 4; k++)
            pl_emit(vec4((k & 1) != 0 ? 1.0 : -1.0, (k & 2) != 0 ? 1.0 : -1.0, -1.0, 1.0), s, id);
        EndPrimitive();
        return;
    }
    vec3 e = abs(u_eye), c = abs(s.xyz);
    float magnitude = e.x + e.y + e.z + c.x + c.y + c.z;
#if PL_CAMERA_ORTHO
    float pad = (reach + magnitude + depth) * (1.0 / 65536.0);
#else
    float pad = (reach + 1.0 + magnitude / depth) * (1.0 / 65536.0);
#endif
    vec2 across = vec2(-axis.y, axis.x);
    for (int k = 0; k < 4; k++) {
        float rho = (k & 1) != 0 ? b.rho_max + pad : b.rho_min - pad;
        float sigma = (k & 2) != 0 ? b.tau + pad : -(b.tau + pad);
        vec2 t = rho * axis + sigma * across; // tangent-plane point
#if PL_CAMERA_ORTHO
        vec3 world = u_eye + t.x * u_cam_side + t.y * u_cam_up + depth * u_cam_forward;
#else
        vec3 world = u_eye + depth * (t.x * u_cam_side + t.y * u_cam_up + u_cam_forward);
#endif
        pl_emit(u_view_proj * vec4(world, 1.0), s, id);
    }
    EndPrimitive();
}
