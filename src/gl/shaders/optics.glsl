// optics.glsl — the analytic optics of docs/model.md in float: a port of
// src/optics/*.c (include/dropref/dr_optics.h) with the same names, the same
// conventions and the same branch structure. tests/gl/test_gl_optics.c runs
// every function here in a compute shader and compares it with the C oracle.
//
// Conventions (model.md §1): normals are OUTER normals; the light direction
// L is the direction light propagates; a view direction D is the direction
// the view ray propagates; n is liquid over surrounding medium, n >= 1;
// sphere-local quantities are for the unit sphere.
//
// Where the port differs from a word-for-word transcription, it computes the
// same quantity in a form that keeps float accuracy:
//  - asin/acos/atan come from dr_asin/dr_acos/dr_atan below: GLSL leaves
//    their precision to the implementation (Mesa's are polynomials with
//    errors near 1e-4), these are within a few ulp;
//  - dr_lod_compute takes 2 acos(1 - q) as 4 asin(sqrt(q / 2)) (the same
//    angle), which does not lose the digits of a small q to the 1 - q;
//  - the entry solve's tolerances are float's (2 and 4 ulp for convergence,
//    |Δa| <= 1e-6 for "the same path"), exact mode takes at most 32 steps.

// ---------------------------------------------------------------------------
// Inverse trigonometry to float accuracy (Cephes asinf/atanf polynomials).
// ---------------------------------------------------------------------------

float dr_asin(float x)
{
    float a = abs(x);
    float r;
    if (a > 0.5) {
        // asin(a) = π/2 − 2 asin(sqrt((1 − a)/2))
        float z = 0.5 * (1.0 - a);
        float s = sqrt(z);
        float p = ((((4.2163199048e-2 * z + 2.4181311049e-2) * z + 4.5470025998e-2) * z
                    + 7.4953002686e-2) * z + 1.6666752422e-1) * z;
        r = DR_HALF_PI - 2.0 * (s + s * p);
    } else {
        float z = a * a;
        float p = ((((4.2163199048e-2 * z + 2.4181311049e-2) * z + 4.5470025998e-2) * z
                    + 7.4953002686e-2) * z + 1.6666752422e-1) * z;
        r = a + a * p;
    }
    return x < 0.0 ? -r : r;
}

float dr_acos(float x)
{
    if (x > 0.5)
        return 2.0 * dr_asin(sqrt(0.5 * (1.0 - x)));
    if (x < -0.5)
        return DR_PI - 2.0 * dr_asin(sqrt(0.5 * (1.0 + x)));
    return DR_HALF_PI - dr_asin(x);
}

float dr_atan(float x)
{
    float a = abs(x);
    float y = 0.0;
    if (a > 2.414213562373095) {
        y = DR_HALF_PI;
        a = -1.0 / a;
    } else if (a > 0.4142135623730950) {
        y = 0.25 * DR_PI;
        a = (a - 1.0) / (a + 1.0);
    }
    float z = a * a;
    y += (((8.05374449538e-2 * z - 1.38776856032e-1) * z + 1.99777106478e-1) * z
          - 3.33329491539e-1) * z * a + a;
    return x < 0.0 ? -y : y;
}

// copysign(1, x), −0 included (the hemisphere frame needs the sign bit).
float dr_sign_bit_one(float x)
{
    return (floatBitsToUint(x) >> 31u) != 0u ? -1.0 : 1.0;
}

// ---------------------------------------------------------------------------
// Level of detail — model.md §2
// ---------------------------------------------------------------------------

// The widest central angle between consecutive vertices of the outer ring of
// a quad with `level` segments per edge (model.md §2 "outer-ring sector").
float dr_lod_ring_max_sector(int level)
{
    if (level < 1)
        return DR_TWO_PI;
    if (level % 2 == 0)
        return dr_atan(2.0 / float(level));
    return 2.0 * dr_atan(1.0 / float(level));
}

// The smallest level ≥ 1 whose outer-ring sector is ≤ alpha.
int dr_lod_bound_keeping_level(float alpha)
{
    if (!(alpha > 0.0))
        return 1 << 30;
    if (alpha >= dr_lod_ring_max_sector(1))
        return 1;
    // ring_max_sector(L) ≈ 2/L and decreases with L: start at the estimate
    // and step to the smallest level that fits (a few steps at most; the
    // bound keeps a broken driver from spinning).
    float estimate = 2.0 / tan(alpha);
    if (estimate > float(1 << 29))
        return 1 << 30;
    int level = estimate > 1.0 ? int(estimate) : 1;
    for (int i = 0; i < 64 && level > 1 && dr_lod_ring_max_sector(level - 1) <= alpha; i++)
        level--;
    for (int i = 0; i < 64 && dr_lod_ring_max_sector(level) > alpha; i++)
        level++;
    return level;
}

// The LOD sector formula (C: dr_lod_compute, dr_lod): α the largest sector
// angle keeping the silhouette error ≤ dp pixels, N = ceil(2π / α) sectors,
// the paper's level ceil(N / 4), the bound-keeping edge level and the level
// a TCS emits (capped; bound_holds = the uncapped level fits the cap, always
// with cap 0). viewport = (width, height) in pixels, sxsy = (P[0][0],
// P[1][1]); distance is ignored when ortho. below_tolerance: the projected
// diameter is ≤ dp (the arccos argument reached −1), α = 2π.
struct dr_lod_t {
    float alpha;
    int sectors;
    bool below_tolerance;
    int paper_level;
    int edge_level;
    int level;
    bool bound_holds;
};

dr_lod_t dr_lod_compute(float radius, float distance, vec2 viewport, vec2 sxsy, float dp,
                        bool ortho, int cap)
{
    dr_lod_t r;
    float d = ortho ? 1.0 : distance;
    float s = max(sxsy.x, sxsy.y);
    float p = max(viewport.x, viewport.y);
    // arg = 1 − q; α = 2 acos(1 − q) = 4 asin(sqrt(q/2)).
    float q = 2.0 * dp * d / (radius * s * p);
    if (q >= 2.0) {
        r.below_tolerance = true;
        r.alpha = DR_TWO_PI;
    } else {
        r.below_tolerance = false;
        r.alpha = 4.0 * dr_asin(sqrt(0.5 * q));
    }
    float n = ceil(DR_TWO_PI / r.alpha);
    r.sectors = n < float(1 << 30) ? int(n) : (1 << 30);
    r.paper_level = (r.sectors + 3) / 4;
    r.edge_level = dr_lod_bound_keeping_level(r.alpha);
    r.bound_holds = cap == 0 || r.edge_level <= cap;
    r.level = cap > 0 && r.edge_level > cap ? cap : r.edge_level;
    return r;
}

// ---------------------------------------------------------------------------
// Hemisphere — model.md §3
// ---------------------------------------------------------------------------

// (u, v) ∈ [0,1]² → offset from the centre in the hemisphere frame (z along
// the pole); |offset| = radius, z ≥ 0.
vec3 dr_hemisphere_offset(vec2 uv, float radius)
{
    float up = 2.0 * uv.x - 1.0, vp = 2.0 * uv.y - 1.0;
    float r = max(abs(up), abs(vp)); // concentric squares → circles
    float len = length(vec2(up, vp));
    if (len == 0.0)
        return vec3(0.0, 0.0, radius); // the pole
    float k = radius * r / len;
    return vec3(k * up, k * vp, radius * dr_sqrt_one_minus_sq(r));
}

// **Visible cap parametrisation** (model.md §3; C: dr_cap_offset): the
// point where the ray from an eye on the pole axis at distance radius/q
// through the disk point of (u, v) meets the sphere; q = 0 is
// dr_hemisphere_offset, the outer ring lies on the tangent circle z = R q.
vec3 dr_cap_offset(vec2 uv, float radius, float q)
{
    float up = 2.0 * uv.x - 1.0, vp = 2.0 * uv.y - 1.0;
    float r = max(abs(up), abs(vp));
    float len = length(vec2(up, vp));
    if (len == 0.0)
        return vec3(0.0, 0.0, radius); // the pole
    float w = dr_sqrt_one_minus_sq(r);
    float den = 1.0 + q * w;
    float k = radius * r * dr_sqrt_one_minus_sq(q) / (den * len);
    return vec3(k * up, k * vp, radius * (q + w) / den);
}

// The inverse of dr_hemisphere_offset; (0.5, 0.5) at the pole.
vec2 dr_hemisphere_uv(vec3 offset, float radius)
{
    float rho = length(offset.xy);
    if (rho == 0.0)
        return vec2(0.5);
    // r = sin(polar angle): from the (x, y) radius near the pole, from z
    // near the rim, whichever is better conditioned.
    float r = rho / radius;
    if (r > 0.70710678118654752)
        r = dr_sqrt_one_minus_sq(offset.z / radius);
    r = min(r, 1.0);
    vec2 c = offset.xy / rho;
    float m = max(abs(c.x), abs(c.y));
    return 0.5 * (r * c / m + 1.0);
}

// Duff et al. 2017, "Building an Orthonormal Basis, Revisited": tx, ty, pole
// form a right-handed basis (model.md §3 "hemisphere frame").
void dr_hemisphere_frame(vec3 pole, out vec3 tx, out vec3 ty)
{
    float s = dr_sign_bit_one(pole.z);
    float a = -1.0 / (s + pole.z);
    float b = pole.x * pole.y * a;
    tx = vec3(1.0 + s * pole.x * pole.x * a, s * b, -s * pole.x);
    ty = vec3(b, s + pole.y * pole.y * a, -pole.y);
}

// ---------------------------------------------------------------------------
// Fresnel, unpolarised — model.md §5
// ---------------------------------------------------------------------------

struct dr_fresnel_t {
    float rs, rp; // s- and p-polarised reflectances
    float r;      // (rs + rp) / 2
    float t;      // transmittance from the transmission amplitudes
    float cos_t;  // cosine of the transmission angle; 0 on TIR
    bool tir;     // total internal reflection: r = 1, t = 0
};

// cos_i ∈ [0, 1]; from_inside: the ray arrives from inside the liquid.
dr_fresnel_t dr_fresnel_unpolarized(float n, float cos_i, bool from_inside)
{
    float n1 = from_inside ? n : 1.0;
    float n2 = from_inside ? 1.0 : n;
    dr_fresnel_t f;
    // cos² θt = 1 − r² sin² θi = (1 − r)(1 + r) + r² cos² θi, r = n1/n2: the
    // first form near normal incidence, the second near grazing.
    float r = n1 / n2;
    float cos2_t = cos_i * cos_i > 0.5 ? 1.0 - r * r * (1.0 - cos_i) * (1.0 + cos_i)
                                       : (1.0 - r) * (1.0 + r) + r * r * cos_i * cos_i;
    if (cos2_t <= 0.0) {
        f.rs = 1.0;
        f.rp = 1.0;
        f.r = 1.0;
        f.t = 0.0;
        f.cos_t = 0.0;
        f.tir = true;
        return f;
    }
    float cos_t = sqrt(cos2_t);
    float a = n1 * cos_i, b = n2 * cos_t; // s terms
    float c = n2 * cos_i, d = n1 * cos_t; // p terms
    float rs = (a - b) / (a + b);
    float rp = (c - d) / (c + d);
    f.rs = rs * rs;
    f.rp = rp * rp;
    f.r = 0.5 * (f.rs + f.rp);
    if (a + b == 0.0 || c + d == 0.0) {
        // cos_i = 0: both are 0/0; grazing light is reflected.
        f.rs = 1.0;
        f.rp = 1.0;
        f.r = 1.0;
        f.t = 0.0;
    } else {
        // T from the transmission amplitudes: accurate where R → 1.
        float prod = 4.0 * n1 * cos_i * n2 * cos_t;
        float ts = prod / ((a + b) * (a + b));
        float tp = prod / ((c + d) * (c + d));
        f.t = 0.5 * (ts + tp);
    }
    f.cos_t = cos_t;
    f.tir = false;
    return f;
}

// ---------------------------------------------------------------------------
// Refraction and the view chord — model.md §4
// ---------------------------------------------------------------------------

// Snell refraction of the unit `dir` at a surface whose unit `normal` faces
// the incident side; eta = n_incident / n_transmitted. Returns false on
// total internal reflection (then t is set to 0: GLSL has no "unchanged"
// for an out parameter).
bool dr_refract(vec3 dir, vec3 normal, float eta, out vec3 t)
{
    float cos_i = -dot(dir, normal);
    float sin2_t = eta * eta * (1.0 - cos_i) * (1.0 + cos_i);
    if (sin2_t > 1.0) {
        t = vec3(0.0);
        return false;
    }
    float cos_t = sqrt(1.0 - sin2_t);
    t = dir * eta + normal * (eta * cos_i - cos_t); // T = η D + (η cos θi − cos θt) N
    return true;
}

struct dr_view_chord_t {
    float cos_i;      // incidence cosine at the front point
    float cos_t;      // refraction cosine
    float chord;      // |P_b − P_f| on the unit sphere, 2 cos θt
    vec3 inside_dir;  // refracted direction inside
    vec3 exit_normal; // outer normal at the back point
    vec3 exit_dir;    // direction after leaving through P_b
};

// The view-ray chord through the unit sphere (dot(dir, normal) ≤ 0). The
// chord never totally reflects at the back point.
dr_view_chord_t dr_view_refract(float n, vec3 dir, vec3 normal)
{
    dr_view_chord_t c;
    c.cos_i = clamp(-dot(dir, normal), 0.0, 1.0); // back-facing: grazing
    float sin_i = dr_sqrt_one_minus_sq(c.cos_i);
    float sin_t = sin_i / n;
    c.cos_t = dr_sqrt_one_minus_sq(sin_t);
    float eta = 1.0 / n;
    c.inside_dir = dir * eta + normal * (eta * c.cos_i - c.cos_t);
    c.chord = 2.0 * c.cos_t;
    // n_b = n_f + 2 cos θt · T, renormalised to absorb rounding.
    c.exit_normal = normalize(normal + c.inside_dir * c.chord);
    // E = n T − (n cos θt − cos θi) n_b (model.md §4): the chord meets n_b at
    // θt and leaves at θi. The C oracle re-measures both angles at P_b
    // (cos_in = (T, n_b), cos_out from Snell), equal up to its rounding; in
    // float, sqrt(1 − n² sin² θ) near grazing would cost 1e-4, so the entry
    // cosines are used as the formula states.
    c.exit_dir = normalize(c.inside_dir * n - c.exit_normal * (n * c.cos_t - c.cos_i));
    return c;
}

// ---------------------------------------------------------------------------
// Refracted light: the entry solve — model.md §6
// ---------------------------------------------------------------------------

struct dr_entry_path_t {
    float t;           // sin β, the root
    float phi;         // incidence angle at the entry point
    float beta;        // refraction angle at the entry point
    vec3 entry_normal; // outer normal a at the entry point
    vec3 chord_dir;    // unit direction of the light inside, a → m
    float len;         // internal path length on the unit sphere, 2 cos β
    float transmission;// Fresnel T of the path (one crossing)
    int side;          // +1: entry on m's side of L; −1: the opposite side
    int iterations;    // refinement steps spent
    float residual;    // g at the returned t
};

// The entry quartic f(t), eq. (1); c = ±cos ξ.
float dr_entry_quartic(float n, float c, float t)
{
    float nc = n * c;
    return (((4.0 * t - 4.0 * nc) * t + (n * n - 4.0)) * t + 2.0 * nc) * t + c * c;
}

float dr_entry_quartic_slope(float n, float c, float t)
{
    float nc = n * c;
    return ((16.0 * t - 12.0 * nc) * t + 2.0 * (n * n - 4.0)) * t + 2.0 * nc;
}

// The entry residual g(t) = sin(2β − φ) − c (unsquared: no spurious roots).
float dr_entry_residual(float n, float c, float t)
{
    float cos_beta = dr_sqrt_one_minus_sq(t);
    float cos_phi = dr_sqrt_one_minus_sq(n * t);
    return 2.0 * t * cos_beta * cos_phi - n * t * (1.0 - 2.0 * t * t) - c;
}

// dg/dt; infinite at grazing entry (the bracket takes over there).
float dr_entry_residual_slope(float n, float t)
{
    float cos_beta = dr_sqrt_one_minus_sq(t);
    float cos_phi = dr_sqrt_one_minus_sq(n * t);
    if (cos_beta == 0.0 || cos_phi == 0.0)
        return uintBitsToFloat(0x7f800000u); // +infinity
    return 2.0 * cos_beta * cos_phi - 2.0 * t * t * cos_phi / cos_beta
           - 2.0 * n * n * t * t * cos_beta / cos_phi - n + 6.0 * n * t * t;
}

// ξ(φ) = π/2 + φ − 2 arcsin(sin φ / n).
float dr_entry_deviation(float n, float phi)
{
    return DR_HALF_PI + phi - 2.0 * dr_asin(sin(phi) / n);
}

// sin β at the turning point of ξ(φ); 0 when n ≥ 2, 1/n when n ≤ 1.
float dr_entry_turning_t(float n)
{
    if (n >= 2.0)
        return 0.0;
    if (n <= 1.0)
        return 1.0 / n;
    return sqrt((4.0 - n * n) / 3.0) / n;
}

// A bracket [a, b] of g with g(a), g(b) of opposite signs.
struct dr_entry_bracket_t {
    float a, ga, b, gb;
};

void dr_entry_bracket_shrink(inout dr_entry_bracket_t br, float t, float gt)
{
    if ((gt < 0.0) == (br.ga < 0.0)) {
        br.a = t;
        br.ga = gt;
    } else {
        br.b = t;
        br.gb = gt;
    }
}

bool dr_entry_bracket_collapsed(dr_entry_bracket_t br)
{
    float scale = max(abs(br.a), abs(br.b));
    return abs(br.b - br.a) <= 4.0 * DR_FLT_EPSILON * scale || br.b == br.a;
}

float dr_entry_secant(dr_entry_bracket_t br)
{
    return br.a + (br.b - br.a) * (br.ga / (br.ga - br.gb));
}

// Refines the root of g in br: `iterations` Newton steps on the quartic, or
// (DR_ENTRY_EXACT) Newton on g until a step is below 2 ulp, at most 32
// steps. A step leaving the bracket becomes its secant point or its
// midpoint, alternately.
float dr_entry_refine_root(float n, float c, dr_entry_bracket_t br, int iterations,
                           out int spent, out float residual)
{
    bool exact = iterations == DR_ENTRY_EXACT;
    int limit = exact ? 32 : iterations;
    float t = dr_entry_secant(br);
    if (!(t > br.a && t < br.b))
        t = 0.5 * (br.a + br.b);
    float gt = dr_entry_residual(n, c, t);
    dr_entry_bracket_shrink(br, t, gt);
    int k = 0, fallbacks = 0;
    while (k < limit && gt != 0.0) {
        if (exact && dr_entry_bracket_collapsed(br))
            break;
        float step = exact ? gt / dr_entry_residual_slope(n, t)
                           : dr_entry_quartic(n, c, t) / dr_entry_quartic_slope(n, c, t);
        if (exact && abs(step) <= 2.0 * DR_FLT_EPSILON * abs(t))
            break;
        float next = t - step;
        if (!(next > br.a && next < br.b)) {
            fallbacks++;
            next = (fallbacks & 1) != 0 ? dr_entry_secant(br) : 0.5 * (br.a + br.b);
            if (!(next > br.a && next < br.b))
                next = 0.5 * (br.a + br.b);
        }
        k++;
        if (next == t)
            break;
        t = next;
        gt = dr_entry_residual(n, c, t);
        dr_entry_bracket_shrink(br, t, gt);
    }
    if (exact) {
        // The best of the final iterate and the bracket ends.
        if (abs(br.ga) < abs(gt)) {
            t = br.a;
            gt = br.ga;
        }
        if (abs(br.gb) < abs(gt)) {
            t = br.b;
            gt = br.gb;
        }
    }
    spent = k;
    residual = gt;
    return t;
}

dr_entry_path_t dr_entry_make_path(float n, vec3 light, vec3 x_axis, int side, float t,
                                   int spent, float residual)
{
    dr_entry_path_t p;
    float sin_phi = min(n * t, 1.0);
    float cos_phi = dr_sqrt_one_minus_sq(sin_phi);
    p.t = t;
    p.phi = dr_asin(sin_phi);
    p.beta = dr_asin(t);
    // a = −cos φ L ± sin φ X
    p.entry_normal = light * -cos_phi + x_axis * (float(side) * sin_phi);
    float cos_beta = dr_sqrt_one_minus_sq(t);
    p.chord_dir = light * (1.0 / n) + p.entry_normal * (cos_phi / n - cos_beta);
    p.len = 2.0 * cos_beta;
    p.transmission = dr_fresnel_unpolarized(n, cos_phi, false).t;
    p.side = side;
    p.iterations = spent;
    p.residual = residual;
    return p;
}

// All refracted paths of directional light `light` reaching the point with
// outer normal `normal` on the unit sphere, sorted by t. Returns their count
// (0..3), or −1 when the point is lit directly ((L, m) < 0). iterations ≥ 0:
// Newton steps on the quartic per root; DR_ENTRY_EXACT: exact.
int dr_entry_solve(float n, vec3 light, vec3 normal, int iterations,
                   out dr_entry_path_t paths[DR_ENTRY_MAX_PATHS])
{
    for (int i = 0; i < 4; i++)
        paths[i] = dr_entry_path_t(0.0, 0.0, 0.0, vec3(0.0), vec3(0.0), 0.0, 0.0, 0, 0, 0.0);
    float sin_xi = dot(light, normal);
    if (sin_xi < 0.0)
        return -1;
    // cos ξ = |L × m|; X = (L × m) × L / cos ξ. 1e-18: the smallest length
    // whose square stays a normal float.
    vec3 lxm = cross(light, normal);
    float cos_xi = length(lxm);
    vec3 x_axis, unused;
    if (cos_xi > 1e-18) {
        x_axis = normalize(cross(lxm, light));
    } else {
        cos_xi = 0.0; // m = L: X is the first axis of L's hemisphere frame
        dr_hemisphere_frame(light, x_axis, unused);
    }

    float t_max = 1.0 / n;
    float t_turn = dr_entry_turning_t(n);
    float ends[3] = float[3](0.0, t_turn, t_max);
    int pieces = (t_turn > 0.0 && t_turn < t_max) ? 2 : 1;
    if (pieces == 1)
        ends[1] = t_max;

    int count = 0;
    for (int side = 1; side >= -1; side -= 2) {
        float c = float(side) * cos_xi;
        for (int k = 0; k < pieces; k++) {
            dr_entry_bracket_t br = dr_entry_bracket_t(ends[k], dr_entry_residual(n, c, ends[k]),
                                                       ends[k + 1],
                                                       dr_entry_residual(n, c, ends[k + 1]));
            float t, residual = 0.0;
            int spent = 0;
            if (br.ga == 0.0) {
                t = br.a;
            } else if (br.gb == 0.0) {
                t = br.b;
            } else if ((br.ga < 0.0) != (br.gb < 0.0)) {
                t = dr_entry_refine_root(n, c, br, iterations, spent, residual);
            } else {
                continue; // no sign change: no path on this piece
            }
            dr_entry_path_t p = dr_entry_make_path(n, light, x_axis, side, t, spent, residual);
            // One path per entry normal (the axial path at m = L, a root at
            // the shared end of two pieces).
            bool dup = false;
            for (int i = 0; i < count; i++) {
                vec3 d = paths[i].entry_normal - p.entry_normal;
                if (dot(d, d) <= 1e-12)
                    dup = true;
            }
            if (dup || count == DR_ENTRY_MAX_PATHS)
                continue;
            // Insertion keeps the paths sorted by t, then by side.
            int i = count++;
            while (i > 0 && (paths[i - 1].t > p.t ||
                             (paths[i - 1].t == p.t && paths[i - 1].side < p.side))) {
                paths[i] = paths[i - 1];
                i--;
            }
            paths[i] = p;
        }
    }
    return count;
}

// ---------------------------------------------------------------------------
// Shading — model.md §7
// ---------------------------------------------------------------------------

// Table 1: (diffuse, specular) factors. surface 0 front / 1 back; arrival 0
// direct / 1 refracted; t_view = T of the view ray; t_light = T_f or T_b
// (direct) or T_p (refracted).
vec2 dr_table1(int surface, int arrival, float t_view, float t_light)
{
    if (surface == 0) {
        if (arrival == 0)
            return vec2(1.0, 1.0 - t_light);
        return vec2(t_light, t_view * t_light);
    }
    if (arrival == 0)
        return vec2(t_view, t_light * t_view);
    return vec2(t_light * t_view, t_light * (1.0 - t_light) * t_view);
}

// Lambert: |(N, l)| / π, l toward where the light comes from.
float dr_diffuse_lobe(vec3 n, vec3 l)
{
    return abs(dot(n, l)) / DR_PI;
}

// Cook–Torrance without its Fresnel term: D G / (4 (N,l)(N,v)) · (N,l),
// Beckmann D (RMS slope `roughness`), V-cavity G; N flipped to the light's
// side, v mirrored onto that side when on the other. 0 when grazing.
float dr_specular_lobe(vec3 n, vec3 l, vec3 v, float roughness)
{
    float nl = dot(n, l);
    if (nl < 0.0) {
        n = -n;
        nl = -nl;
    }
    float nv = dot(n, v);
    if (nv < 0.0) {
        v = v + n * (-2.0 * nv);
        nv = -nv;
    }
    if (nl <= 0.0 || nv <= 0.0)
        return 0.0;
    vec3 h = l + v;
    float hl = length(h);
    if (hl == 0.0)
        return 0.0;
    h = h * (1.0 / hl);
    float nh = dot(n, h);
    float vh = dot(v, h);
    if (nh <= 0.0 || vh <= 0.0)
        return 0.0;
    float m2 = roughness * roughness;
    float nh2 = nh * nh;
    float tan2 = (1.0 - nh2) / nh2;
    float d = exp(-tan2 / m2) / (DR_PI * m2 * nh2 * nh2);
    float g = min(1.0, min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));
    return d * g / (4.0 * nv);
}

// Bouguer–Beer per channel: exp(−χ l).
vec3 dr_beer(vec3 chi, float len)
{
    return exp(-chi * len);
}
