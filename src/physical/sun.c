/* sun.c — docs/model.md §13 "sun": the directional light as a disc of
 * uniform radiance, E / (π sin² θs), so that a surface facing it receives E
 * (∫ L cos over the cone is L π sin² θs) as from the method's delta. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "physical_internal.h"
#include "render_rgb.h"

void phys_sun_init(phys_sun *sun, const dr_light *light)
{
    dr_vec3 to = {-light->direction.x, -light->direction.y, -light->direction.z};
    sun->to_sun = to;
    dr_hemisphere_frame(to, &sun->t1, &sun->t2);
    double radius = light->angular_radius_degrees * DR_PI / 180.0;
    sun->radius = radius;
    sun->delta = !(radius > 0.0);
    sun->irradiance = light->intensity;
    sun->cos_radius = cos(radius);
    /* 1 − cos θ = 2 sin²(θ/2), without cancellation for the sun's 0.27°. */
    double half = sin(0.5 * radius);
    sun->solid_angle = 4.0 * DR_PI * half * half;
    double s = sin(radius);
    sun->radiance = sun->delta ? rgb_all(0.0) : rgb_scale(light->intensity, 1.0 / (DR_PI * s * s));
}

dr_vec3 phys_sun_sample(const phys_sun *sun, double u1, double u2)
{
    if (sun->delta)
        return sun->to_sun;
    /* Uniform in the cone: 1 − cos θ uniform in [0, 1 − cos θs]. */
    double half = sin(0.5 * sun->radius);
    double one_minus = u1 * 2.0 * half * half;
    double ct = 1.0 - one_minus;
    double st = sqrt(fmax(0.0, one_minus * (2.0 - one_minus)));
    double a = DR_TWO_PI * u2;
    dr_vec3 d;
    d.x = ct * sun->to_sun.x + st * (cos(a) * sun->t1.x + sin(a) * sun->t2.x);
    d.y = ct * sun->to_sun.y + st * (cos(a) * sun->t1.y + sin(a) * sun->t2.y);
    d.z = ct * sun->to_sun.z + st * (cos(a) * sun->t1.z + sin(a) * sun->t2.z);
    double len = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    d.x /= len;
    d.y /= len;
    d.z /= len;
    return d;
}

int phys_sun_contains(const phys_sun *sun, dr_vec3 d)
{
    if (sun->delta)
        return 0;
    return d.x * sun->to_sun.x + d.y * sun->to_sun.y + d.z * sun->to_sun.z >= sun->cos_radius;
}

dr_rgb phys_sun_sample_weight(const phys_sun *sun)
{
    return sun->delta ? sun->irradiance : rgb_scale(sun->radiance, sun->solid_angle);
}
