// optics_harness.comp — runs one function of optics.glsl on every record of
// an input buffer (tests/gl/test_gl_optics.c). Assembled like every stage:
// version, common.glsl, optics.glsl, this file.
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

void main()
{
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count)
        return;
    if (u_function == 0) { // (n, cos_i, from_inside) → Fresnel
        dr_fresnel_t f = dr_fresnel_unpolarized(arg(i, 0), arg(i, 1), arg(i, 2) != 0.0);
        put(i, 0, f.rs); put(i, 1, f.rp); put(i, 2, f.r); put(i, 3, f.t);
        put(i, 4, f.cos_t); put(i, 5, f.tir ? 1.0 : 0.0);
    } else if (u_function == 1) { // (dir, normal, eta) → Snell
        vec3 t;
        bool ok = dr_refract(arg3(i, 0), arg3(i, 3), arg(i, 6), t);
        put(i, 0, ok ? 1.0 : 0.0); put3(i, 1, t);
    } else if (u_function == 2) { // (n, dir, normal) → view chord
        dr_view_chord_t c = dr_view_refract(arg(i, 0), arg3(i, 1), arg3(i, 4));
        put(i, 0, c.cos_i); put(i, 1, c.cos_t); put(i, 2, c.chord);
        put3(i, 3, c.inside_dir); put3(i, 6, c.exit_normal); put3(i, 9, c.exit_dir);
    } else if (u_function == 3) { // (n, L, m, iterations) → entry solve
        dr_entry_path_t p[DR_ENTRY_MAX_PATHS];
        int count = dr_entry_solve(arg(i, 0), arg3(i, 1), arg3(i, 4), int(arg(i, 7)), p);
        put(i, 0, float(count));
        for (int k = 0; k < DR_ENTRY_MAX_PATHS; k++) {
            int o = 1 + 14 * k;
            put(i, o + 0, p[k].t); put(i, o + 1, p[k].phi); put(i, o + 2, p[k].beta);
            put3(i, o + 3, p[k].entry_normal); put3(i, o + 6, p[k].chord_dir);
            put(i, o + 9, p[k].len); put(i, o + 10, p[k].transmission);
            put(i, o + 11, float(p[k].side)); put(i, o + 12, float(p[k].iterations));
            put(i, o + 13, p[k].residual);
        }
    } else if (u_function == 4) { // (n, c, t) → quartic, residual
        put(i, 0, dr_entry_quartic(arg(i, 0), arg(i, 1), arg(i, 2)));
        put(i, 1, dr_entry_residual(arg(i, 0), arg(i, 1), arg(i, 2)));
        put(i, 2, dr_entry_turning_t(arg(i, 0)));
        put(i, 3, dr_entry_deviation(arg(i, 0), arg(i, 3)));
    } else if (u_function == 5) { // (surface, arrival, t_view, t_light) → Table 1
        vec2 f = dr_table1(int(arg(i, 0)), int(arg(i, 1)), arg(i, 2), arg(i, 3));
        put(i, 0, f.x); put(i, 1, f.y);
    } else if (u_function == 6) { // (N, l, v, roughness, chi, len) → lobes, Beer
        put(i, 0, dr_diffuse_lobe(arg3(i, 0), arg3(i, 3)));
        put(i, 1, dr_specular_lobe(arg3(i, 0), arg3(i, 3), arg3(i, 6), arg(i, 9)));
        put3(i, 2, dr_beer(arg3(i, 10), arg(i, 13)));
    } else if (u_function == 7) { // (u, v, radius, pole, q) → hemisphere, visible cap
        vec3 o = dr_hemisphere_offset(vec2(arg(i, 0), arg(i, 1)), arg(i, 2));
        vec3 tx, ty;
        dr_hemisphere_frame(arg3(i, 3), tx, ty);
        vec2 uv = dr_hemisphere_uv(o, arg(i, 2));
        put3(i, 0, o); put3(i, 3, tx); put3(i, 6, ty); put(i, 9, uv.x); put(i, 10, uv.y);
        put3(i, 11, dr_cap_offset(vec2(arg(i, 0), arg(i, 1)), arg(i, 2), arg(i, 6)));
    } else if (u_function == 8) { // (R, d, w, h, sx, sy, dp, ortho, cap) → LOD
        dr_lod_t lod = dr_lod_compute(arg(i, 0), arg(i, 1), vec2(arg(i, 2), arg(i, 3)),
                                      vec2(arg(i, 4), arg(i, 5)), arg(i, 6), arg(i, 7) != 0.0,
                                      int(arg(i, 8)));
        put(i, 0, lod.alpha); put(i, 1, lod.below_tolerance ? 1.0 : 0.0);
        put(i, 2, float(lod.sectors));
        put(i, 3, float(lod.edge_level));
        put(i, 4, float(lod.paper_level));
        put(i, 5, float(lod.level));
        put(i, 6, lod.bound_holds ? 1.0 : 0.0);
    } else if (u_function == 9) { // (level, alpha, x) → ring sector, level, inverse trig
        put(i, 0, dr_lod_ring_max_sector(int(arg(i, 0))));
        put(i, 1, float(dr_lod_bound_keeping_level(arg(i, 1))));
        put(i, 2, dr_asin(arg(i, 2))); put(i, 3, dr_acos(arg(i, 2)));
        put(i, 4, dr_atan(arg(i, 3)));
    }
}
