/* dr_optics.h — the analytic optics of the droplet method, in double precision.
 *
 * Every function here is a formula of docs/model.md and carries the name that
 * document gives it. They depend on libm only, keep no state and allocate
 * nothing. Conventions (docs/model.md §1):
 *
 *  - Vectors are dr_vec3 in any right-handed orthonormal frame; "unit" means
 *    the caller normalised it.
 *  - A normal is always the OUTER normal of the sphere at that point.
 *  - The light direction L is the direction light PROPAGATES (from the light
 *    into the scene); a view direction D is the direction the view ray
 *    propagates (from the eye into the scene).
 *  - n is the relative refractive index, liquid over surrounding medium, n ≥ 1.
 *  - Angles are in radians.
 *  - Sphere-local results (chords, entry normals) are for the unit sphere:
 *    scale lengths by the radius R.
 *
 * The hot kernels (Fresnel, refraction, entry solve, shading lobes) are total
 * functions on their documented domain and return values directly; callers
 * validate input once at the boundary (scene loading, the CLI). Calls that can
 * be handed bad input from a user (dr_lod_compute) return a dr_status.
 */
#ifndef DROPREF_DR_OPTICS_H
#define DROPREF_DR_OPTICS_H

#include "dropref/dr_error.h"
#include "dropref/dr_tables.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Level of detail — model.md §2 "LOD sector formula"                      */
/* ------------------------------------------------------------------------ */

typedef struct dr_lod_desc {
    double radius;   /* R > 0, world units */
    double distance; /* d > 0: eye to sphere centre (ignored when ortho) */
    int width;       /* image width in pixels, > 0 */
    int height;      /* image height in pixels, > 0 */
    double sx, sy;   /* projection matrix P[0][0], P[1][1], > 0 */
    double dp;       /* allowed silhouette error Δp in pixels, > 0 */
    int ortho;       /* nonzero: orthographic projection (d = 1) */
    int cap;         /* tessellation level cap (GL_MAX_TESS_GEN_LEVEL); 0 = none */
} dr_lod_desc;

typedef struct dr_lod {
    double alpha;        /* largest sector angle keeping the error ≤ Δp, (0, 2π] */
    int sectors;         /* N = ceil(2π / α), ≥ 1 */
    int below_tolerance; /* the projected diameter is ≤ Δp: the arccos argument
                            was clamped at −1; the droplet may be culled */
    int paper_level;     /* the paper's edge level ceil(N / 4), ≥ 1 */
    int edge_level;      /* the quad edge level whose outer ring keeps the
                            error ≤ Δp (model.md §2 "bound-keeping level") */
    int level;           /* edge_level clamped to the cap: what a TCS emits */
    int bound_holds;     /* edge_level ≤ cap (always 1 without a cap) */
} dr_lod;

/* The LOD sector formula. Fails (DR_ERR_INVALID, message names the field) on
 * a non-finite or non-positive input. */
dr_status dr_lod_compute(const dr_lod_desc *desc, dr_lod *out, dr_error *err);

/* The largest central angle between consecutive vertices of the outer ring of
 * a quad tessellated with `level` segments per edge and mapped to the circle
 * by the hemisphere parametrisation (model.md §2 "outer-ring sector"). */
double dr_lod_ring_max_sector(int level);

/* The smallest level ≥ 1 whose outer-ring sector is ≤ alpha. */
int dr_lod_bound_keeping_level(double alpha);

/* ------------------------------------------------------------------------ */
/* Hemisphere parametrisation — model.md §3                                */
/* ------------------------------------------------------------------------ */

/* (u, v) ∈ [0,1]² → offset from the sphere centre in the hemisphere frame
 * (z along the pole, toward the viewer); |offset| = R, z ≥ 0. */
dr_vec3 dr_hemisphere_offset(double u, double v, double radius);

/* **Visible cap parametrisation** (model.md §3): (u, v) ∈ [0,1]² → offset
 * from the centre, in the hemisphere frame, of the point where the ray from
 * an eye on the pole axis at distance R/q through the hemisphere
 * parametrisation's disk point (scaled to the outline's angular radius
 * asin q) meets the sphere. q = R/d in [0, 1): 0 is the hemisphere
 * (dr_hemisphere_offset, bit for bit); the outer ring lies on the tangent
 * circle z = R q, and the eye sees the quad's grid undistorted. */
dr_vec3 dr_cap_offset(double u, double v, double radius, double q);

/* The inverse: an offset with z ≥ 0 on the sphere of the given radius →
 * (u, v). At the pole returns (0.5, 0.5). */
void dr_hemisphere_uv(dr_vec3 offset, double radius, double *u, double *v);

/* The orthonormal frame of a hemisphere whose pole is the unit vector `pole`:
 * *tx, *ty, pole form a right-handed basis (model.md §3 "hemisphere frame"). */
void dr_hemisphere_frame(dr_vec3 pole, dr_vec3 *tx, dr_vec3 *ty);

/* ------------------------------------------------------------------------ */
/* Refraction and the view chord — model.md §4                           */
/* ------------------------------------------------------------------------ */

/* Snell refraction of the unit direction `dir` at a surface with unit normal
 * `normal` facing the incident side (dot(dir, normal) ≤ 0); eta = n_incident /
 * n_transmitted. Returns 0 on total internal reflection (then *out is left
 * unchanged), 1 otherwise. */
int dr_refract(dr_vec3 dir, dr_vec3 normal, double eta, dr_vec3 *out);

typedef struct dr_view_chord {
    double cos_i;        /* cosine of the incidence angle at the front point */
    double cos_t;        /* cosine of the refraction angle */
    double chord;        /* |P_b − P_f| on the unit sphere, 2 cos θt */
    dr_vec3 inside_dir;  /* refracted direction inside the sphere */
    dr_vec3 exit_normal; /* outer normal at the back point P_b */
    dr_vec3 exit_dir;    /* direction after leaving through P_b */
} dr_view_chord;

/* The view-ray chord through the unit sphere: `dir` the unit view direction,
 * `normal` the unit outer normal at the front hit (dot(dir, normal) ≤ 0). The
 * chord never totally reflects at the back point (model.md §4). */
dr_view_chord dr_view_refract(double n, dr_vec3 dir, dr_vec3 normal);

/* ------------------------------------------------------------------------ */
/* Fresnel, unpolarised — model.md §5                                    */
/* ------------------------------------------------------------------------ */

typedef enum dr_side {
    DR_FROM_OUTSIDE = 0, /* the ray arrives from the surrounding medium */
    DR_FROM_INSIDE = 1   /* the ray arrives from inside the liquid */
} dr_side;

typedef struct dr_fresnel {
    double rs, rp; /* s- and p-polarised reflectances */
    double r;      /* (rs + rp) / 2 */
    double t;      /* unpolarised transmittance, computed from the
                      transmission amplitudes (so r + t = 1 is a check) */
    double ts, tp; /* s- and p-polarised transmittances (model.md §13
                      "Fresnel s/p"), from the amplitudes: t = (ts + tp)/2 */
    double cos_t;  /* cosine of the transmission angle; 0 on TIR */
    int tir;       /* total internal reflection: r = 1, t = 0 */
} dr_fresnel;

/* cos_i ∈ [0, 1] is the cosine of the incidence angle, n > 0. */
dr_fresnel dr_fresnel_unpolarized(double n, double cos_i, dr_side side);

/* **Fresnel s/p** (model.md §13): the same evaluation, named for the
 * callers that carry the two polarisations separately (rs, rp, ts, tp). */
dr_fresnel dr_fresnel_sp(double n, double cos_i, dr_side side);

/* ------------------------------------------------------------------------ */
/* Entry-point solve for refracted directional light — model.md §6       */
/* ------------------------------------------------------------------------ */

/* DR_ENTRY_MAX_PATHS (room for the paths of one point: the geometry allows
 * 3) and DR_ENTRY_EXACT (iterations: Newton on the residual until a step is
 * below 2 ulp, at most 200 steps; model.md §6) are limits of dr_tables.h. */

typedef enum dr_lit {
    DR_LIT_NONE = 0,     /* (L, m) ≥ 0 and no refracted path reaches m */
    DR_LIT_DIRECT = 1,   /* (L, m) < 0: lit from outside */
    DR_LIT_REFRACTED = 2 /* (L, m) ≥ 0 and ≥ 1 refracted path reaches m */
} dr_lit;

typedef struct dr_entry_path {
    double t;             /* sin β, the root of the entry quartic */
    double phi;           /* incidence angle at the entry point */
    double beta;          /* refraction angle at the entry point */
    dr_vec3 entry_normal; /* outer normal a at the entry point */
    dr_vec3 chord_dir;    /* unit direction of the light inside, a → m */
    double length;        /* internal path length on the unit sphere, 2 cos β */
    double transmission;  /* Fresnel T of the path (one crossing, model.md §5) */
    int side;             /* +1: entry on m's side of L; −1: the opposite side */
    int iterations;       /* refinement steps spent */
    double residual;      /* sin(2β − φ) ∓ cos ξ at the returned t */
} dr_entry_path;

typedef struct dr_entry_result {
    dr_lit lit;
    int count; /* number of refracted paths, sorted by t */
    dr_entry_path paths[DR_ENTRY_MAX_PATHS];
} dr_entry_result;

/* All refracted paths of directional light (unit propagation direction
 * `light`) that reach the point of the unit sphere with unit outer normal
 * `normal`. n ≥ 1. `iterations` ≥ 0 is the number of safeguarded Newton steps
 * per root after the initial guess, or DR_ENTRY_EXACT. */
dr_entry_result dr_entry_solve(double n, dr_vec3 light, dr_vec3 normal,
                               int iterations);

/* The pieces of the solve, exposed for tests and the bench. c = ±cos ξ. */
double dr_entry_quartic(double n, double c, double t);  /* f(t), eq. (1) */
double dr_entry_residual(double n, double c, double t); /* sin(2β−φ) − c */
double dr_entry_deviation(double n, double phi);        /* ξ(φ) */
/* sin β at the turning point of ξ(φ); returns 0 when n ≥ 2 (no turning
 * point) and 1/n when n ≤ 1. */
double dr_entry_turning_t(double n);

/* ------------------------------------------------------------------------ */
/* Sun connections through one sphere — model.md §13                       */
/* ------------------------------------------------------------------------ */

/* DR_CONNECTION_MAX_PATHS (room for the paths of one order to one point)
 * is a limit of dr_tables.h. */

/* One light path from a directional light through the unit sphere to a
 * point: in at the entry point, `order` internal reflections, out at the
 * exit point toward the point. All in the plane of the light direction,
 * the centre and the point. */
typedef struct dr_sphere_path {
    double phi;           /* signed incidence angle at entry, [−π/2, π/2] */
    double beta;          /* signed refraction angle, sin β = sin φ / n */
    int order;            /* k, internal reflections; −1: the external
                             reflection (exit = entry point) */
    dr_vec3 entry_point;  /* = its outer normal (unit sphere) */
    dr_vec3 exit_point;   /* = its outer normal */
    dr_vec3 exit_dir;     /* unit direction of the light leaving the sphere */
    double distance;      /* from the exit point to the point (unit sphere;
                             dr_connect_direction: HUGE_VAL) */
    double length;        /* inside, (k + 1) · 2 cos β (unit sphere) */
    double ws, wp;        /* Fresnel products Ts² Rs^k and Tp² Rp^k */
    double w;             /* the per-interface unpolarised product T² R^k */
    double jacobian;      /* **Path density** dω_point / dω_light
                             (dr_connect_direction: the far-field density) */
    double residual;      /* the miss h(φ) at the returned φ
                             (dr_connect_direction: α(φ) − Θ − 2πm) */
} dr_sphere_path;

typedef struct dr_connection_result {
    int count; /* paths found, sorted by φ */
    dr_sphere_path paths[DR_CONNECTION_MAX_PATHS];
} dr_connection_result;

/* **Sphere path map** (model.md §13): for the signed incidence angle φ of a
 * ray of direction `light` (unit, propagation) at the unit sphere, the
 * polar angle θe of its exit point and α of its exit direction after k
 * internal reflections, in the plane frame (e1 = light, e2 ⊥ light):
 *   θe = π − φ − (k + 1)(π − 2β),   α = −(2(φ − β) + k(π − 2β));
 * order −1, the external reflection: θe = π − φ, α = π − 2φ. */
void dr_sphere_path_map(double n, int order, double phi, double *theta_exit,
                        double *alpha_exit);

/* **Exit-angle range** (model.md §13): the angles between the light
 * direction and the exit direction that paths of `order` internal
 * reflections take, [*lo, *hi] in [0, π], from a dense scan of φ padded by
 * its step (a bound, not the exact extremes). A point at distance d (sphere
 * units) from the centre whose direction from the centre makes the angle ψ
 * with the light can be reached only if ψ ∈ [lo − asin(1/d), hi + asin(1/d)]
 * (the exit line passes within the sphere's angular radius of the centre). */
void dr_exit_angle_range(double n, int order, double *lo, double *hi);

/* **External connection** (model.md §13): every path of `order` internal
 * reflections that carries light of unit propagation direction `light`
 * through the unit sphere (index n ≥ 1, centre at the origin) to the point
 * `point` (|point| > 1, sphere units; none otherwise); order −1: the light
 * reflected off the outside. A point on the axis through the centre along
 * `light` (a focus, where the density is infinite) gets none. The roots
 * are bracketed from closed forms (model.md §13 "Analytic brackets"): every
 * path is found, at any distance, near caustics and rainbows too. Each
 * path's `jacobian` is the path density dω_point / dω_light: the
 * irradiance it brings to `point` (on a surface facing the exit direction)
 * is E · w · Beer(length) · jacobian, E the light's irradiance. */
dr_connection_result dr_connect_external(double n, dr_vec3 light, dr_vec3 point,
                                         int order);

/* **Directional connection** (model.md §13): every path of `order` internal
 * reflections of light of unit propagation direction `light` through the
 * unit sphere (index n ≥ 1) that leaves it along the direction `exit_dir`
 * (any length > 0; the point at infinity of an orthographic camera); order
 * −1: reflected off the outside. The paths are as dr_connect_external's
 * (exit_dir is each path's exit direction, to rounding), except that
 * `distance` is HUGE_VAL, `residual` is the deviation's miss α(φ) − Θ − 2πm
 * (radians), and `jacobian` is the **far-field density** F = dA/dΩ =
 * |sin φ| cos φ / (sin Θ |dα/dφ|), Θ the angle between `light` and
 * `exit_dir`: a parallel beam of irradiance E scatters into the exit
 * direction with intensity E r² · w · Beer(r · length) · F (r the radius),
 * and dr_connect_external's jacobian × d² tends to F as the point recedes
 * to distance d along exit_dir. exit_dir along ±light (a glory or the
 * forward direction: the whole ring, F infinite) gets none. */
dr_connection_result dr_connect_direction(double n, dr_vec3 light, dr_vec3 exit_dir,
                                          int order);

/* **Pinhole solid angle per image area** (model.md §13 "Camera-space
 * measure"): dω/dA = cos³ θ = (1 + a² + b²)^(−3/2) at the point (a, b) of a
 * pinhole camera's image plane at unit distance (a = x_ndc / P[0][0],
 * b = y_ndc / P[1][1], the view direction (a, b, −1)). */
double dr_pinhole_solid_angle_per_area(double a, double b);

/* **Pinhole pixel solid angle** (model.md §13 "Camera-space measure"): the
 * exact solid angle of the rectangle [a0, a1] × [b0, b1] of that image
 * plane (a pixel: width 2 / (P[0][0] · width), height 2 / (P[1][1] ·
 * height)); to second order in its size cos³ θ times its area. */
double dr_pinhole_pixel_solid_angle(double a0, double b0, double a1, double b1);

/* ------------------------------------------------------------------------ */
/* Shading — model.md §7                                     */
/* ------------------------------------------------------------------------ */

typedef enum dr_surface { DR_SURFACE_FRONT = 0, DR_SURFACE_BACK = 1 } dr_surface;
typedef enum dr_arrival { DR_ARRIVAL_DIRECT = 0, DR_ARRIVAL_REFRACTED = 1 } dr_arrival;

typedef struct dr_factors {
    double diffuse, specular;
} dr_factors;

/* Table 1: t_view is T of the view ray at the front surface; t_light is T_f
 * (front) or T_b (back): for direct light the transmittance of the light at
 * that point, for refracted light the transmission of the path. */
dr_factors dr_table1(dr_surface surface, dr_arrival arrival, double t_view,
                     double t_light);

/* Lambert lobe: |(N, l)| / π, with l the unit direction toward where the
 * light comes from (model.md §7 "diffuse lobe"). */
double dr_diffuse_lobe(dr_vec3 normal, dr_vec3 to_light);

/* Cook–Torrance with the Fresnel term left out (Table 1's factor takes its
 * place): D · G / (4 (N, l)(N, v)) · (N, l), Beckmann D with RMS slope
 * `roughness`, the V-cavity G. N is flipped to the light's side and v is
 * mirrored onto that side when it lies on the other (model.md §7
 * "specular lobe"). Returns 0 for a grazing or back-facing configuration. */
double dr_specular_lobe(dr_vec3 normal, dr_vec3 to_light, dr_vec3 to_viewer,
                        double roughness);

/* Bouguer–Beer: exp(−χ l). */
double dr_beer(double chi, double length);

#ifdef __cplusplus
}
#endif
#endif
