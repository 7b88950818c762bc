/* env_sample.c — docs/model.md §13 "environment sampling": a piecewise
 * constant density over the lat-long cells of the environment, mixed with
 * the uniform density on the sphere. */
#include <math.h>
#include <stdlib.h>

#include "render_env.h"

enum { CELLS_U = 128, CELLS_V = 64, SUB = 4 };

static const double four_pi = 4.0 * DR_PI;

/* The unit direction of lat-long coordinates (u, cos θ), the inverse of
 * §10's u = ½ + atan2(d_x, −d_z)/(2π), v = acos(d_y)/π. */
static dr_vec3 latlong_dir(double u, double cos_t)
{
    double a = DR_TWO_PI * (u - 0.5);
    double sin_t = sqrt(fmax(0.0, (1.0 - cos_t) * (1.0 + cos_t)));
    dr_vec3 d = {sin_t * sin(a), cos_t, -sin_t * cos(a)};
    return d;
}

/* cos θ at the top (v = j/H) of row j. */
static double row_cos(int j, int height) { return cos(DR_PI * j / height); }

dr_status render_env_sampler_init(render_env_sampler *s, const render_env *env, dr_error *err)
{
    s->width = s->height = 0;
    s->cdf = NULL;
    s->uniform = 1.0;
    if (env->type == DR_ENVIRONMENT_CONSTANT)
        return DR_OK;
    size_t cells = (size_t)CELLS_U * CELLS_V;
    s->cdf = malloc((cells + 1) * sizeof *s->cdf);
    if (!s->cdf)
        return dr_error_set(err, DR_ERR_NOMEM, "environment sampling: no memory for %zu cells",
                            cells);
    s->width = CELLS_U;
    s->height = CELLS_V;
    double total = 0.0;
    s->cdf[0] = 0.0;
    for (int j = 0; j < CELLS_V; j++) {
        double c0 = row_cos(j, CELLS_V), c1 = row_cos(j + 1, CELLS_V);
        double solid = DR_TWO_PI / CELLS_U * (c0 - c1);
        for (int i = 0; i < CELLS_U; i++) {
            double mean = 0.0;
            for (int a = 0; a < SUB; a++)
                for (int b = 0; b < SUB; b++) {
                    double u = (i + (a + 0.5) / SUB) / CELLS_U;
                    double ct = c0 + (c1 - c0) * (b + 0.5) / SUB;
                    dr_rgb c = dr_environment_lookup(env, latlong_dir(u, ct));
                    mean += (c.r + c.g + c.b) / 3.0;
                }
            mean /= SUB * SUB;
            total += mean * solid;
            s->cdf[(size_t)j * CELLS_U + i + 1] = total;
        }
    }
    if (!(total > 0.0)) {
        /* A black table: sample uniformly. */
        render_env_sampler_release(s);
        return DR_OK;
    }
    for (size_t k = 1; k <= cells; k++)
        s->cdf[k] /= total;
    s->cdf[cells] = 1.0;
    s->uniform = 0.1;
    return DR_OK;
}

void render_env_sampler_release(render_env_sampler *s)
{
    free(s->cdf);
    s->cdf = NULL;
    s->width = s->height = 0;
    s->uniform = 1.0;
}

static double cell_density(const render_env_sampler *s, size_t k)
{
    int j = (int)(k / (size_t)s->width);
    double solid = DR_TWO_PI / s->width * (row_cos(j, s->height) - row_cos(j + 1, s->height));
    return (s->cdf[k + 1] - s->cdf[k]) / solid;
}

static dr_vec3 uniform_dir(double u1, double u2)
{
    return latlong_dir(u1, 1.0 - 2.0 * u2);
}

dr_vec3 render_env_sample(const render_env_sampler *s, double u1, double u2, double u3,
                          double *pdf)
{
    dr_vec3 d;
    if (!s->cdf || u3 < s->uniform) {
        d = uniform_dir(u1, u2);
    } else {
        /* The cell whose cumulative interval holds u1, then u1 re-used
         * inside it. */
        size_t cells = (size_t)s->width * s->height, lo = 0, hi = cells;
        while (hi - lo > 1) {
            size_t mid = lo + (hi - lo) / 2;
            if (s->cdf[mid] <= u1)
                lo = mid;
            else
                hi = mid;
        }
        double span = s->cdf[lo + 1] - s->cdf[lo];
        double fu = span > 0.0 ? (u1 - s->cdf[lo]) / span : 0.5;
        fu = fu < 0.0 ? 0.0 : (fu >= 1.0 ? 0.999999999999 : fu);
        int i = (int)(lo % (size_t)s->width), j = (int)(lo / (size_t)s->width);
        double c0 = row_cos(j, s->height), c1 = row_cos(j + 1, s->height);
        d = latlong_dir((i + fu) / s->width, c0 + (c1 - c0) * u2);
    }
    *pdf = render_env_pdf(s, d);
    return d;
}

double render_env_pdf(const render_env_sampler *s, dr_vec3 d)
{
    double p = s->uniform / four_pi;
    if (!s->cdf)
        return p;
    double y = d.y > 1.0 ? 1.0 : (d.y < -1.0 ? -1.0 : d.y);
    double u = 0.5 + atan2(d.x, -d.z) / DR_TWO_PI;
    double v = acos(y) / DR_PI;
    int i = (int)(u * s->width), j = (int)(v * s->height);
    i = i < 0 ? 0 : (i >= s->width ? s->width - 1 : i);
    j = j < 0 ? 0 : (j >= s->height ? s->height - 1 : j);
    return p + (1.0 - s->uniform) * cell_density(s, (size_t)j * s->width + i);
}
