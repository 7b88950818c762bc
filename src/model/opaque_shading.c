/* opaque_shading.c — docs/model.md §9 "opaque shading". */
#include "opaque_shading.h"

#include "render_rgb.h"

dr_vec3 opaque_facing_normal(dr_vec3 normal, dr_vec3 view_dir)
{
    if (normal.x * view_dir.x + normal.y * view_dir.y + normal.z * view_dir.z > 0.0) {
        normal.x = -normal.x;
        normal.y = -normal.y;
        normal.z = -normal.z;
    }
    return normal;
}

dr_rgb dr_opaque_shade(const dr_light *light, const render_env *env, dr_rgb albedo,
                       dr_vec3 normal, dr_vec3 view_dir)
{
    normal = opaque_facing_normal(normal, view_dir);
    double lambert = -(light->direction.x * normal.x + light->direction.y * normal.y +
                       light->direction.z * normal.z);
    if (lambert < 0.0)
        lambert = 0.0;
    dr_rgb irradiance = rgb_add(rgb_scale(light->intensity, lambert / DR_PI),
                                 dr_environment_lookup(env, normal));
    return rgb_mul(albedo, irradiance);
}
