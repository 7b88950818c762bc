// pipeline_harness.comp — runs one function of the pipeline's GLSL
// (pipeline.glsl, environment.glsl, opaque_shading.glsl, droplet_layer.glsl)
// on every record of an input buffer (tests/gl/test_gl_pipeline_functions.c).
// Assembled like every stage; the test sets the camera, light, liquid and
// environment uniforms as the pipeline does.
// @libraries: pipeline.glsl environment.glsl opaque_shading.glsl droplet_layer.glsl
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
    if (u_function == 0) { // image point (px, py) → camera ray
        vec3 origin, dir;
        dr_camera_ray(vec2(arg(i, 0), arg(i, 1)), origin, dir);
        put3(i, 0, origin); put3(i, 3, dir);
    } else if (u_function == 1) { // (origin, dir, centre, radius) → sphere front hit
        drk_sphere_hit h = drk_sphere_front_hit(arg3(i, 0), arg3(i, 3), arg3(i, 6), arg(i, 9));
        put(i, 0, h.met ? 1.0 : 0.0); put(i, 1, h.t);
    } else if (u_function == 2) { // (centre, radius) → droplet LOD level
        drk_lod lod = dr_droplet_lod(vec4(arg3(i, 0), arg(i, 3)));
        put(i, 0, lod.alpha); put(i, 1, lod.below_tolerance ? 1.0 : 0.0);
        put(i, 2, float(lod.sectors)); put(i, 3, float(lod.edge_level));
        put(i, 4, float(lod.level)); put(i, 5, lod.bound_holds ? 1.0 : 0.0);
    } else if (u_function == 3) { // d → sky radiance, environment lookup
        put3(i, 0, dr_sky_radiance(arg3(i, 0)));
        put3(i, 3, dr_environment_lookup(arg3(i, 0)));
    } else if (u_function == 4) { // (albedo, normal, dir) → opaque shading
        put3(i, 0, dr_opaque_shade(arg3(i, 0), arg3(i, 3), arg3(i, 6)));
    } else if (u_function == 5) { // (radius, normal, dir) → droplet layer
        dr_droplet_shading_t sh = dr_droplet_layer(arg(i, 0), arg3(i, 1), arg3(i, 4));
        for (int q = 0; q < DR_TERM_BACKGROUND; q++)
            put3(i, 3 * q, sh.term[q]);
        put3(i, 3 * DR_TERM_BACKGROUND, sh.transmittance);
    } else if (u_function == 6) { // (centre, radius) → sphere screen bound
        drk_screen_bound b = dr_sphere_screen_bound(vec4(arg3(i, 0), arg(i, 3)));
        put(i, 0, b.bounded ? 1.0 : 0.0); put(i, 1, b.axis_x); put(i, 2, b.axis_y);
        put(i, 3, b.rho_min); put(i, 4, b.rho_max); put(i, 5, b.tau);
    }
}
