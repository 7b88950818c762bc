// environment.glsl — the environment lookup env(d) of docs/model.md §10
// (C: src/render/environment.c), one permutation per type (PL_ENV: 0
// constant, 1 cubemap, 2 lat-long, 3 sky). The textures are uploaded top row
// first with GL_LINEAR filtering, clamp to edge (lat-long: repeat in s) and
// no mipmaps; GL_TEXTURE_CUBE_MAP_SEAMLESS stays off, so GL filters exactly
// as the model (bilinear inside one face).

uniform vec3 u_env_color;        // constant
uniform samplerCube u_env_cube;  // cubemap
uniform sampler2D u_env_latlong; // lat-long
uniform vec3 u_sky_zenith;       // sky
uniform vec3 u_sky_horizon;
uniform vec3 u_sky_ground;
uniform int u_sky_has_sun;
uniform vec3 u_sky_sun_direction; // unit, toward the sun
uniform float u_sky_sun_cos;      // cos of the sun's angular radius
uniform vec3 u_sky_sun_radiance;

// **Sky radiance** (docs/model.md §10; C: dr_sky_radiance).
vec3 dr_sky_radiance(vec3 d)
{
    vec3 c;
    if (d.y >= 0.0)
        c = u_sky_horizon + (u_sky_zenith - u_sky_horizon) * sqrt(min(d.y, 1.0));
    else
        c = u_sky_ground;
    if (u_sky_has_sun != 0 && dot(d, u_sky_sun_direction) >= u_sky_sun_cos)
        c += u_sky_sun_radiance;
    return c;
}

// **Environment lookup** (docs/model.md §10; C: dr_environment_lookup).
vec3 dr_environment_lookup(vec3 d)
{
#if PL_ENV == 1
    return textureLod(u_env_cube, d, 0.0).rgb;
#elif PL_ENV == 2
    // v = acos(d_y)/π written as atan(|d_xz|, d_y)/π (equal for a unit d):
    // acos in float is ill-conditioned at the poles (a rounding of d_y near
    // ±1 moves acos by its square root) and GLSL leaves its accuracy to the
    // implementation (Mesa's polynomial is off by ~1e-4 rad); atan is well
    // conditioned everywhere and accurate to float there.
    float u = 0.5 + atan(d.x, -d.z) / DR_TWO_PI;
    float v = atan(length(d.xz), d.y) / DR_PI;
    return textureLod(u_env_latlong, vec2(u, v), 0.0).rgb;
#elif PL_ENV == 3
    return dr_sky_radiance(d);
#else
    return u_env_color;
#endif
}
