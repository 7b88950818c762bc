/* test_silhouette.c — EXACT versus HEMISPHERE silhouettes on a perspective
 * and an orthographic image of a droplet cloud.
 *
 *  - HEMISPHERE with the EYE pole, rays from the eye: every front hit lies in
 *    the eye-facing hemisphere, so the image equals EXACT, pixel for pixel.
 *  - HEMISPHERE with the AXIS pole in perspective: off-axis droplets lose a
 *    crescent of their front surface; the coverage is a strict subset of
 *    EXACT's and equals a brute-force __float128 reference applying the
 *    (P − c)·axis ≥ 0 rule.
 *  - Orthographic rays along −axis: AXIS equals EXACT again.
 */
#include "harness.h"

#include "trace_ref.h"

#include <stdio.h>
#include <string.h>

enum { SIZE = 160, K = 4, DROPS = 60 };

static double uniform(th_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * th_uniform(rng);
}

static int same_hits(int na, const dr_droplet_hit *a, int nb, const dr_droplet_hit *b)
{
    if (na != nb)
        return 0;
    for (int k = 0; k < na; k++)
        if (a[k].droplet != b[k].droplet || a[k].t != b[k].t)
            return 0;
    return 1;
}

/* The brute-force hemisphere list: front hits whose exact point P has
 * (P − c)·pole ≥ 0; *undecided when one is within 1e-9 r of the rim. */
static int ref_hemisphere_hits(const dr_ray *ray, const dr_droplet *drops, size_t count,
                               dr_vec3 axis, ref_hit *out, int *undecided)
{
    ref_hit all[DROPS];
    int n = ref_all_hits(ray, drops, count, all, DROPS);
    int m = 0;
    for (int k = 0; k < n && m < K; k++) {
        const dr_droplet *d = &drops[all[k].index];
        ref_q px = (ref_q)ray->origin.x + all[k].t * ray->dir.x - d->center.x;
        ref_q py = (ref_q)ray->origin.y + all[k].t * ray->dir.y - d->center.y;
        ref_q pz = (ref_q)ray->origin.z + all[k].t * ray->dir.z - d->center.z;
        ref_q side = px * axis.x + py * axis.y + pz * axis.z;
        if (fabsq(side) <= (ref_q)1e-9 * d->radius)
            *undecided = 1;
        if (side >= 0)
            out[m++] = all[k];
    }
    return m;
}

static void check_validate(void)
{
    dr_error err;
    dr_silhouette s = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_AXIS, {0, 0, 0}, {0, 0, 2}};
    th_check(dr_silhouette_validate(&s, &err) == DR_ERR_INVALID &&
                 strstr(err.message, "silhouette.axis") != NULL,
             "non-unit axis accepted or unnamed: %s", err.message);
    s.axis = (dr_vec3){0, 0, 1};
    th_check(dr_silhouette_validate(&s, &err) == DR_OK, "unit axis rejected: %s", err.message);
    s.pole = DR_POLE_EYE;
    s.eye.x = NAN;
    th_check(dr_silhouette_validate(&s, &err) == DR_ERR_INVALID &&
                 strstr(err.message, "silhouette.eye") != NULL,
             "NaN eye accepted or unnamed: %s", err.message);
    s.mode = (dr_silhouette_mode)7;
    th_check(dr_silhouette_validate(&s, &err) == DR_ERR_INVALID &&
                 strstr(err.message, "silhouette.mode") != NULL,
             "mode 7 accepted or unnamed: %s", err.message);
    th_check(dr_silhouette_validate(NULL, &err) == DR_OK, "NULL (= EXACT) rejected");
}

int main(void)
{
    th_rng rng = th_rng_seeded(4242);
    dr_droplet drops[DROPS];
    for (int i = 0; i < DROPS; i++) {
        drops[i].center = (dr_vec3){uniform(&rng, -5, 5), uniform(&rng, -5, 5),
                                    uniform(&rng, -2, 2)};
        drops[i].radius = uniform(&rng, 0.3, 0.9);
    }
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = DROPS;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        printf("dr_tracer_create: %s\n", err.message);
        return EXIT_FAILURE;
    }

    dr_vec3 eye = {0, 0, 12};
    dr_vec3 toward_viewer = {0, 0, 1};
    dr_silhouette exact = {DR_SILHOUETTE_EXACT, DR_POLE_EYE, eye, toward_viewer};
    dr_silhouette hem_eye = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_EYE, eye, toward_viewer};
    dr_silhouette hem_axis = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_AXIS, eye, toward_viewer};
    double tan_half = tan(atan(1.0) * 4.0 / 6.0); /* half of a 60° field of view */

    int covered_exact = 0, covered_axis = 0, eye_differs = 0, null_differs = 0;
    int axis_differs = 0, axis_not_subset = 0, axis_vs_ref = 0, undecided = 0;
    int occluded_wrong = 0;
    for (int y = 0; y < SIZE; y++) {
        for (int x = 0; x < SIZE; x++) {
            double sx = (2.0 * (x + 0.5) / SIZE - 1.0) * tan_half;
            double sy = (2.0 * (y + 0.5) / SIZE - 1.0) * tan_half;
            dr_ray ray = {eye, ref_normalize((dr_vec3){sx, sy, -1.0}), 0.0, INFINITY};
            dr_droplet_hit he[K], hn[K], hy[K], ha[K];
            int ne = dr_tracer_droplet_layers(tracer, &ray, &exact, K, he);
            int nn = dr_tracer_droplet_layers(tracer, &ray, NULL, K, hn);
            int ny = dr_tracer_droplet_layers(tracer, &ray, &hem_eye, K, hy);
            int na = dr_tracer_droplet_layers(tracer, &ray, &hem_axis, K, ha);
            covered_exact += ne > 0;
            covered_axis += na > 0;
            null_differs += !same_hits(ne, he, nn, hn);
            eye_differs += !same_hits(ne, he, ny, hy);
            axis_differs += !same_hits(ne > 0, he, na > 0, ha);
            axis_not_subset += na > 0 && ne == 0;
            occluded_wrong += dr_tracer_droplet_occluded(tracer, &ray, &exact) != (ne > 0);
            occluded_wrong += dr_tracer_droplet_occluded(tracer, &ray, &hem_eye) != (ny > 0);
            occluded_wrong += dr_tracer_droplet_occluded(tracer, &ray, &hem_axis) != (na > 0);

            ref_hit ref[K];
            int und = 0;
            int nr = ref_hemisphere_hits(&ray, drops, DROPS, toward_viewer, ref, &und);
            int bad = nr != na;
            for (int k = 0; k < na && !bad; k++)
                bad = ha[k].droplet != ref[k].index;
            if (bad && und)
                undecided++;
            else
                axis_vs_ref += bad;
        }
    }
    printf("perspective %dx%d, %d droplets, K = %d: covered EXACT %d, HEMISPHERE/AXIS %d "
           "pixels; nearest layer differs in %d pixels; %d undecided at the rim\n",
           SIZE, SIZE, DROPS, K, covered_exact, covered_axis, axis_differs, undecided);
    th_check(covered_exact > SIZE * SIZE / 5, "only %d pixels covered", covered_exact);
    th_measure_le("pixels where sil NULL != EXACT", null_differs, 0);
    th_measure_le("pixels where HEMISPHERE/EYE != EXACT (K layers)", eye_differs, 0);
    th_measure_le("pixels covered by AXIS but not by EXACT", axis_not_subset, 0);
    th_measure_le("AXIS layers different from the brute-force rule", axis_vs_ref, 0);
    th_measure_le("occluded != (layers > 0), three silhouettes", occluded_wrong, 0);
    /* Off-axis droplets must lose a visible crescent: at least 1% of the
     * covered pixels change their nearest droplet. */
    th_check(axis_differs * 100 >= covered_exact,
             "HEMISPHERE/AXIS differs in only %d of %d covered pixels (expected >= 1%%)",
             axis_differs, covered_exact);

    int ortho_differs = 0, ortho_covered = 0;
    for (int y = 0; y < SIZE; y++) {
        for (int x = 0; x < SIZE; x++) {
            dr_ray ray = {{(2.0 * (x + 0.5) / SIZE - 1.0) * 7.0,
                           (2.0 * (y + 0.5) / SIZE - 1.0) * 7.0, 12.0},
                          {0, 0, -1}, 0.0, INFINITY};
            dr_droplet_hit he[K], ha[K];
            int ne = dr_tracer_droplet_layers(tracer, &ray, &exact, K, he);
            int na = dr_tracer_droplet_layers(tracer, &ray, &hem_axis, K, ha);
            ortho_covered += ne > 0;
            ortho_differs += !same_hits(ne, he, na, ha);
        }
    }
    printf("orthographic: %d pixels covered\n", ortho_covered);
    th_check(ortho_covered > SIZE * SIZE / 5, "orthographic: only %d covered", ortho_covered);
    th_measure_le("orthographic: pixels where AXIS != EXACT", ortho_differs, 0);

    check_validate();
    dr_tracer_destroy(tracer);
    return th_finish("trace_silhouette");
}
