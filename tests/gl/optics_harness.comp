// optics_harness.comp — runs one optics kernel (src/optics/kernels) or one
// function of optics.glsl on every record of an input buffer
// (tests/gl/test_gl_optics.c, tests/gl/test_gl_entry.c). Assembled like
// every stage: version, the core parts (common.glsl, the kernels,
// optics.glsl), this file.
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Inputs { float inputs[]; };
layout(std430, binding = 1) writeonly buffer Outputs { float outputs[]; };

uniform int u_function; // which function (FN_* in the test)
uniform int u_count;    // records

const int IN_STRIDE = 16;
const int OUT_STRIDE = 64;

float arg(int i, int k) { return inputs[i * IN_STRIDE + k]; }
vec3 arg3(int i, int k) { return vec3(arg(i, k), arg(i, k + 1), arg(i, k + 2)); }
void put(int i, int k, float v) { outputs[i * OUT_STRIDE + k] = v; }
void put3(int i, int k, vec3 v) { put(i, k, v.x); put(i, k + 1, v.y); put(i, k + 2, v.z); }

// The test functions of the root finder (FN_ROOT): 0, t³ − k (root the
// cube root of k); 1, (t − k)³ + 10⁻³ (t − k), flat at its root k.
float root_g(int f, float k, float t)
{
    float u = t - k;
    return f == 0 ? t * t * t - k : u * u * u + 1e-3 * u;
}

float root_slope(int f, float k, float t)
{
    float u = t - k;
    return f == 0 ? 3.0 * t * t : 3.0 * u * u + 1e-3;
}

void main()
{
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count)
        return;
    if (u_function == 0) { // (n, cos_i, from_inside) → Fresnel
        drk_fresnel f = drk_fresnel_unpolarized(arg(i, 0), arg(i, 1), arg(i, 2) != 0.0);
        put(i, 0, f.rs); put(i, 1, f.rp); put(i, 2, f.r); put(i, 3, f.t);
        put(i, 4, f.cos_t); put(i, 5, f.tir ? 1.0 : 0.0);
    } else if (u_function == 1) { // (dir, normal, eta) → Snell
        drk_refraction r = drk_refract(arg3(i, 0), arg3(i, 3), arg(i, 6));
        put(i, 0, r.refracted ? 1.0 : 0.0); put3(i, 1, r.dir);
    } else if (u_function == 2) { // (n, dir, normal) → view chord
        drk_view_chord c = dr_view_refract(arg(i, 0), arg3(i, 1), arg3(i, 4));
        put(i, 0, c.cos_i); put(i, 1, c.cos_t); put(i, 2, c.chord);
        put3(i, 3, c.inside_dir); put3(i, 6, c.exit_normal); put3(i, 9, c.exit_dir);
    } else if (u_function == 3) { // (n, L, m, iterations) → entry solve
        drk_entry_paths r = drk_entry_solve(arg(i, 0), arg3(i, 1), arg3(i, 4), int(arg(i, 7)));
        put(i, 0, r.lit_directly ? -1.0 : float(r.count));
        for (int k = 0; k < r.count; k++) {
            drk_entry_path p = r.paths[k];
            int o = 1 + 14 * k;
            put(i, o + 0, p.t); put(i, o + 1, p.phi); put(i, o + 2, p.beta);
            put3(i, o + 3, p.entry_normal); put3(i, o + 6, p.chord_dir);
            put(i, o + 9, p.path_length); put(i, o + 10, p.transmission);
            put(i, o + 11, float(p.side)); put(i, o + 12, float(p.iterations));
            put(i, o + 13, p.residual);
        }
    } else if (u_function == 4) { // (n, c, t) → quartic, residual
        put(i, 0, drk_entry_quartic(arg(i, 0), arg(i, 1), arg(i, 2)));
        put(i, 1, drk_entry_residual(arg(i, 0), arg(i, 1), arg(i, 2)));
        put(i, 2, drk_entry_turning_t(arg(i, 0)));
        put(i, 3, drk_entry_deviation(arg(i, 0), arg(i, 3)));
    } else if (u_function == 5) { // (surface, arrival, t_view, t_light) → Table 1
        drk_factors f = drk_table1(arg(i, 0) != 0.0, arg(i, 1) != 0.0, arg(i, 2), arg(i, 3));
        put(i, 0, f.diffuse); put(i, 1, f.specular);
    } else if (u_function == 6) { // (N, l, v, roughness, chi, len) → lobes, Beer
        put(i, 0, drk_diffuse_lobe(arg3(i, 0), arg3(i, 3)));
        put(i, 1, drk_specular_lobe(arg3(i, 0), arg3(i, 3), arg3(i, 6), arg(i, 9)));
        put3(i, 2, dr_beer(arg3(i, 10), arg(i, 13)));
    } else if (u_function == 7) { // (u, v, radius, pole, q) → hemisphere, visible cap
        vec3 o = drk_hemisphere_offset(arg(i, 0), arg(i, 1), arg(i, 2));
        drk_frame f = drk_hemisphere_frame(arg3(i, 3));
        drk_uv uv = drk_hemisphere_uv(o, arg(i, 2));
        put3(i, 0, o); put3(i, 3, f.tx); put3(i, 6, f.ty); put(i, 9, uv.u); put(i, 10, uv.v);
        put3(i, 11, drk_cap_offset(arg(i, 0), arg(i, 1), arg(i, 2), arg(i, 6)));
    } else if (u_function == 8) { // (R, d, w, h, sx, sy, dp, ortho, cap) → LOD
        drk_lod lod = dr_lod_compute(arg(i, 0), arg(i, 1), vec2(arg(i, 2), arg(i, 3)),
                                      vec2(arg(i, 4), arg(i, 5)), arg(i, 6), arg(i, 7) != 0.0,
                                      int(arg(i, 8)));
        put(i, 0, lod.alpha); put(i, 1, lod.below_tolerance ? 1.0 : 0.0);
        put(i, 2, float(lod.sectors));
        put(i, 3, float(lod.edge_level));
        put(i, 4, float(lod.paper_level));
        put(i, 5, float(lod.level));
        put(i, 6, lod.bound_holds ? 1.0 : 0.0);
    } else if (u_function == 9) { // (level, alpha, x) → ring sector, level, inverse trig
        put(i, 0, drk_lod_ring_max_sector(int(arg(i, 0))));
        put(i, 1, float(drk_lod_bound_keeping_level(arg(i, 1))));
        put(i, 2, dr_asin(arg(i, 2))); put(i, 3, dr_acos(arg(i, 2)));
        put(i, 4, dr_atan(arg(i, 3)));
    } else if (u_function == 10) { // (f, k, a, b, steps, converge, derivative) → root
        int f = int(arg(i, 0));
        float k = arg(i, 1), a = arg(i, 2), b = arg(i, 3);
        drk_root s = drk_root_begin(a, root_g(f, k, a), b, root_g(f, k, b), int(arg(i, 4)),
                                    arg(i, 5) != 0.0, 0.0);
        while (s.state != DRK_ROOT_DONE) {
            if (s.state == DRK_ROOT_WANTS_G)
                s = drk_root_take_g(s, root_g(f, k, s.t));
            else
                s = drk_root_take_step(s, arg(i, 6) != 0.0 ? s.gt / root_slope(f, k, s.t)
                                                             : DRK_INFINITY);
        }
        put(i, 0, s.t); put(i, 1, s.gt); put(i, 2, float(s.steps)); put(i, 3, float(s.fallbacks));
    }
}
