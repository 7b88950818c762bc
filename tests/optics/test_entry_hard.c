/* test_entry_hard.c — the entry-point solve (dr_entry_solve, model.md
 * §5.3) on the hard cases, against the brute-force tracer that shares no
 * code with it (entry_reference.h): the antipode of the light (m = L, the
 * fourfold root at n = 2), m next to L, the three paths of n = 1.5 at
 * ξ = 85°, both boundaries of the lit band (the caustic ξ(φ₁) and the
 * grazing end ξ(90°)) and 1e-9 … 1e-3 either side, forward-traced points
 * from grazing and near-axial entry, the extreme indices n → 1 and n = 4,
 * and shadowed points (L·m < 0). Paths missed and spurious must be 0; the
 * errors are held to each root's conditioning (entry_check.h).
 */
#include <stdio.h>

#include "entry_check.h"
#include "harness.h"

static void hard_cases(const scan_grid *g)
{
    stats st;
    memset(&st, 0, sizeof st);
    th_rng rng = th_rng_seeded(77);
    char label[96];

    /* m = L: the antipode of the light. */
    static const struct {
        double n;
        int expect;
    } axial[] = {{1.33, 1}, {1.5, 3}, {1.9, 3}, {4.0, 1},
                 {1.0001, 1}, {1 + 1e-9, 1}, {1.0, 1}};
    for (size_t i = 0; i < sizeof axial / sizeof axial[0]; i++)
        for (int rep = 0; rep < 4; rep++) {
            dr_vec3 L = random_dir(&rng);
            if (rep == 0)
                L.x = 0, L.y = 0, L.z = 1;
            snprintf(label, sizeof label, "m = L, n = %.10g", axial[i].n);
            run_case(g, axial[i].n, L, L, axial[i].expect, &st, NULL, label);
        }
    /* n = 2 at m = L: a fourfold root at t = 0 (the paraxial focus lies on
     * the sphere); only the count and t ≈ 0 are required. */
    {
        dr_vec3 L = {0, 0, 1};
        dr_entry_result r = dr_entry_solve(2.0, L, L, DR_ENTRY_EXACT);
        th_check(r.count == 1, "n = 2, m = L: %d paths, expected 1", r.count);
        double t0 = r.count ? r.paths[0].t : 1;
        printf("n = 2, m = L: %d path(s), t = %.3g (exact 0)\n", r.count, t0);
        th_measure_le("n = 2, m = L: t of the axial path", fabs(t0), 1e-4);
    }
    /* m next to L: the plane is that of L and m. */
    static const double offsets[] = {1e-3, 1e-6, 1e-9};
    for (size_t i = 0; i < 3; i++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        dr_vec3 m = point_at_xi(L, X, (qd)(PI_L / 2) - (qd)offsets[i]);
        snprintf(label, sizeof label, "m = L rotated %g, n = 1.5", offsets[i]);
        run_case(g, 1.5, L, m, 3, &st, NULL, label);
        run_case(g, 1.9, L, m, 3, &st, NULL, label);
        run_case(g, 1.33, L, m, 1, &st, NULL, label);
    }
    /* n = 1.5, ξ = 85°: three paths (method.md §5.3). */
    for (int rep = 0; rep < 8; rep++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        run_case(g, 1.5, L, point_at_xi(L, X, (qd)(85 * DEG_L)), 3, &st, NULL,
                 "n = 1.5, xi = 85 deg");
    }
    /* Boundaries of the lit band: the caustic ξ(φ₁) and the grazing end
     * ξ(90°), on them and 1e-6, 1e-9 (relative) either side. Expected counts
     * come from method.md's table reasoning for n = 1.33 and 1.5. */
    static const double ns[] = {1.33, 1.5, 1.7, 1.9, 1.0001, 1 + 1e-9, 1.99};
    static const double deltas[] = {0, 1e-6, -1e-6, 1e-9, -1e-9, 1e-3, -1e-3};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        qd n = (qd)ns[i];
        qd xi_min = traced_deviation(n, turning_phi_q(n));
        qd xi_90 = traced_deviation(n, acosq(-1) / 2);
        for (size_t d = 0; d < sizeof deltas / sizeof deltas[0]; d++)
            for (int which = 0; which < 2; which++) {
                dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
                qd base = which ? xi_90 : xi_min;
                qd xi = base * (1 + (qd)deltas[d]);
                int expect = -1;
                if (ns[i] == 1.33 && fabs(deltas[d]) >= 1e-6)
                    expect = which == 0 ? (deltas[d] > 0 ? 2 : 0)
                                        : (deltas[d] > 0 ? 1 : 2);
                if (ns[i] == 1.5 && fabs(deltas[d]) >= 1e-6)
                    expect = which == 0 ? (deltas[d] > 0 ? 2 : 0)
                                        : (deltas[d] > 0 ? 2 : 3);
                snprintf(label, sizeof label, "n = %.10g, xi = %s*(1%+g)",
                         ns[i], which ? "xi(90)" : "xi_min", deltas[d]);
                run_case(g, ns[i], L, point_at_xi(L, X, xi), expect, &st, NULL,
                         label);
            }
    }
    /* Forward-traced points: grazing entry φ → 90°, near-axial entry,
     * n → 1, n = 2, n = 4; the traced path must be among the solver's. */
    static const double fn[] = {1.0001, 1 + 1e-9, 1.33, 1.5, 2.0, 4.0, 1.0};
    static const double dphi[] = {1e-1, 1e-2, 1e-4, 1e-6, 1e-8};
    for (size_t i = 0; i < sizeof fn / sizeof fn[0]; i++)
        for (size_t k = 0; k < sizeof dphi / sizeof dphi[0]; k++)
            for (int s = -1; s <= 1; s += 2) {
                dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
                qd half = acosq(-1) / 2;
                snprintf(label, sizeof label, "traced n=%.10g phi=90-%g", fn[i],
                         dphi[k]);
                run_case(g, fn[i], L,
                         point_from_entry(L, X, (qd)fn[i], half - (qd)dphi[k], s),
                         -1, &st, NULL, label);
                snprintf(label, sizeof label, "traced n=%.10g phi=%g", fn[i],
                         dphi[k]);
                run_case(g, fn[i], L,
                         point_from_entry(L, X, (qd)fn[i], (qd)dphi[k], s), -1,
                         &st, NULL, label);
            }
    /* Random points for the extreme indices. */
    static const double en[] = {1.0, 1 + 1e-9, 1.0001, 2.0, 4.0};
    for (size_t i = 0; i < sizeof en / sizeof en[0]; i++)
        for (int rep = 0; rep < 400; rep++) {
            dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
            double xi = (double)PI_L / 2 * th_uniform(&rng);
            if (rep % 4 == 0)
                xi = xi * 1e-3; /* near the equator: where n → 1 lights */
            snprintf(label, sizeof label, "n = %.10g random", en[i]);
            run_case(g, en[i], L, point_at_xi(L, X, (qd)xi), -1, &st, NULL,
                     label);
        }
    /* Points with L·m < 0 (direct), including m = −L and the equator. */
    for (int rep = 0; rep < 200; rep++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        double xi = -(double)PI_L / 2 * th_uniform(&rng);
        if (rep < 3)
            xi = rep == 0 ? -(double)PI_L / 2 : -1e-12;
        run_case(g, rep % 2 ? 1.5 : 1 + 1e-9, L, point_at_xi(L, X, (qd)xi), 0,
                 &st, NULL, "direct");
    }
    print_stats("hard", &st, 0);
}


int main(void)
{
    static scan_grid grid;
    grid_build(&grid);
    hard_cases(&grid);
    return th_finish("test_optics_entry_hard");
}
