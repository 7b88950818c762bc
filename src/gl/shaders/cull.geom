// cull.geom — the culling pass of method.md §2.4, captured by transform
// feedback into an array of the same record format.
//
// First pass: a droplet is kept when (a) its sphere meets the view frustum,
// (b) the point of the sphere nearest the eye (orthographic: nearest along
// the view axis), projected, is nearer than the opaque depth at that pixel
// (the paper's one-pixel test: a droplet crossing a surface can be lost), and
// (c) with PL_LOD_CULL, it is not below LOD tolerance (docs/model.md §2).
//
// Cascade (PL_CASCADE): a droplet already kept may reach the next peel only
// where the previous peel drew ANOTHER droplet in front of it (a droplet
// has one front-facing fragment per pixel, so where the previous layer is
// its own it is done). It is kept when at some pixel centre of its
// footprint the previous layer holds another droplet's fragment (layer
// depth < opaque depth, id ≠ its own), the view ray meets the sphere there,
// the sphere's far side lies behind that fragment and its near side before
// the opaque surface. The tessellated hemisphere lies inside the sphere, so
// its fragment there lies between the two: nothing the next peel would
// draw is dropped (up to float rounding).
// @libraries: pipeline.glsl
layout(points) in;
layout(points, max_vertices = 1) out;
in vec4 vs_sphere[];
flat in uint vs_id[];
out vec4 cull_sphere;
flat out uint cull_id;

uniform sampler2D u_opaque_depth; // window depth of the opaque pass
uniform sampler2D u_layer_depth;  // PL_CASCADE: window depth of the last peel
uniform sampler2D u_layer_id;     // PL_CASCADE: the last peel's target PL_ALPHA_DROPLET_INDEX
uniform vec4 u_frustum[6];        // planes (n, d), n·p + d ≥ 0 inside, |n| = 1
uniform int u_footprint_limit;    // PL_CASCADE: larger footprints are kept

bool pl_in_frustum(vec4 s)
{
    for (int i = 0; i < 6; i++)
        if (dot(u_frustum[i].xyz, s.xyz) + u_frustum[i].w < -s.w)
            return false;
    return true;
}

bool pl_nearest_point_visible(vec4 s)
{
#if PL_CAMERA_ORTHO
    vec3 nearest = s.xyz - u_cam_forward * s.w;
#else
    vec3 to_eye = u_eye - s.xyz;
    float d = length(to_eye);
    if (d <= s.w)
        return false; // the eye is inside: no ray from it enters the sphere
    vec3 nearest = s.xyz + to_eye * (s.w / d);
#endif
    vec2 pixel;
    bool in_front;
    float z = pl_window_depth(nearest, pixel, in_front);
    // Off screen, behind the eye plane or before the near plane: the one
    // pixel has no depth to test against; the frustum test decides.
    if (!in_front || z < 0.0 || any(lessThan(pixel, vec2(0.0))) ||
        any(greaterThanEqual(pixel, u_viewport)))
        return true;
    float background = texelFetch(u_opaque_depth, ivec2(pixel), 0).r;
    return z < background;
}

bool pl_below_tolerance(vec4 s)
{
    return dr_droplet_lod(s).below_tolerance;
}

#if PL_CASCADE
bool pl_may_reach_next_layer(vec4 s, uint id)
{
    // The footprint: the projected corners of the sphere's view-aligned box.
    vec2 lo = vec2(1e30), hi = vec2(-1e30);
    for (int k = 0; k < 8; k++) {
        vec3 corner = s.xyz + s.w * (((k & 1) != 0 ? 1.0 : -1.0) * u_cam_side +
                                     ((k & 2) != 0 ? 1.0 : -1.0) * u_cam_up +
                                     ((k & 4) != 0 ? 1.0 : -1.0) * u_cam_forward);
        vec2 pixel;
        bool in_front;
        pl_window_depth(corner, pixel, in_front);
        if (!in_front)
            return true; // the box reaches behind the eye plane: no bound
        lo = min(lo, pixel);
        hi = max(hi, pixel);
    }
    ivec2 p0 = max(ivec2(floor(lo - 0.5)), ivec2(0));
    ivec2 p1 = min(ivec2(floor(hi + 0.5)), ivec2(u_viewport) - 1);
    if (p1.x < p0.x || p1.y < p0.y)
        return false;
    if ((p1.x - p0.x + 1) * (p1.y - p0.y + 1) > u_footprint_limit)
        return true;
    for (int y = p0.y; y <= p1.y; y++)
        for (int x = p0.x; x <= p1.x; x++) {
            ivec2 q = ivec2(x, y);
            float layer = texelFetch(u_layer_depth, q, 0).r;
            float opaque = texelFetch(u_opaque_depth, q, 0).r;
            if (!(layer < opaque))
                continue; // nothing peeled here: nothing lies behind it
            if (texelFetch(u_layer_id, q, 0).a == float(id))
                continue; // its own fragment: done here
            vec3 origin, dir;
            dr_camera_ray(pl_image_point(vec2(q) + 0.5), origin, dir);
            drk_sphere_hit hit = drk_sphere_front_hit(origin, dir, s.xyz, s.w);
            if (!hit.met)
                continue;
            float t = hit.t;
            // The far side: t_far = 2 (closest approach) − t_near.
            float t_far = 2.0 * dot(s.xyz - origin, dir) - t;
            vec2 pixel;
            bool in_front;
            float z_near = pl_window_depth(origin + t * dir, pixel, in_front);
            float z_far = pl_window_depth(origin + t_far * dir, pixel, in_front);
            if (z_far > layer && z_near < opaque)
                return true;
        }
    return false;
}
#endif

void main()
{
    vec4 s = vs_sphere[0];
#if PL_CASCADE
    bool keep = pl_may_reach_next_layer(s, vs_id[0]);
#else
    bool keep = pl_in_frustum(s) && pl_nearest_point_visible(s);
#if PL_LOD_CULL
    keep = keep && !pl_below_tolerance(s);
#endif
#endif
    if (keep) {
        cull_sphere = s;
        cull_id = vs_id[0];
        EmitVertex();
        EndPrimitive();
    }
}
