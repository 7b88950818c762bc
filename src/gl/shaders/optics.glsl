// optics.glsl — the analytic optics of docs/model.md in float: the parts
// GLSL computes its own way. Everything else is a kernel of
// src/optics/kernels (embedded in front of this file, real = float), which
// the stages call directly (drk_*); the C oracle runs the same kernels in
// double behind dr_optics.h. tests/gl/test_gl_optics.c and
// tests/gl/test_gl_entry.c run every kernel and every function here in a
// compute shader against the C oracle.
//
// Conventions (model.md §1): normals are OUTER normals; the light direction
// L is the direction light propagates; a view direction D is the direction
// the view ray propagates; n is liquid over surrounding medium, n >= 1;
// sphere-local quantities are for the unit sphere.

// **LOD sector formula** (model.md §2; C: dr_lod_compute): α the largest
// sector angle keeping the silhouette error ≤ dp pixels, then the kernel's
// counts and levels. viewport = (width, height) in pixels, sxsy = (P[0][0],
// P[1][1]); distance is ignored when ortho. C takes α = 2 acos(1 − q);
// here the same angle is 4 asin(sqrt(q / 2)), which does not lose the
// digits of a small q to the 1 − q.
drk_lod dr_lod_compute(float radius, float distance, vec2 viewport, vec2 sxsy, float dp,
                       bool ortho, int cap)
{
    float d = ortho ? 1.0 : distance;
    float q = drk_lod_q(radius, d, max(sxsy.x, sxsy.y), max(viewport.x, viewport.y), dp);
    bool below = q >= 2.0;
    return drk_lod_levels(below ? DR_TWO_PI : 4.0 * dr_asin(sqrt(0.5 * q)), below, cap);
}

// **View chord** (model.md §4; C: dr_view_refract): the kernel's chord, and
// the exit direction E = n T − (n cos θt − cos θi) n_b with the entry
// cosines — the C oracle re-measures both angles at P_b, equal up to its
// rounding; in float, sqrt(1 − n² sin² θ) near grazing would cost 1e-4.
drk_view_chord dr_view_refract(float n, vec3 dir, vec3 normal)
{
    drk_view_chord c = drk_view_chord_enter(n, dir, normal);
    c.exit_dir = normalize(c.inside_dir * n - c.exit_normal * (n * c.cos_t - c.cos_i));
    return c;
}

// **Bouguer–Beer** (model.md §7; C: dr_beer) per channel.
vec3 dr_beer(vec3 chi, float len)
{
    return vec3(drk_beer(chi.x, len), drk_beer(chi.y, len), drk_beer(chi.z, len));
}
