/* test_entry_figures.c — the worked figures of the entry-point solve
 * (method.md §5.3): dr_entry_turning_t and dr_entry_deviation against the
 * table of method.md, against the turning point acos(sqrt((n²−1)/3)) in
 * __float128, and against the exit angle of the brute-force tracer
 * (entry_reference.h) over a grid of n and φ, whose minimum must lie at the
 * turning point.
 */
#include <stdio.h>

#include "entry_check.h"
#include "harness.h"

static void test_worked_figures(void)
{
    static const struct {
        double n, phi1, xi_min, xi_90;
    } rows[] = {{1.33, 59.58, 68.74, 82.49},
                {1.5, 49.80, 78.58, 96.38},
                {1.7, 37.46, 85.53, 107.94},
                {2.0, -1, -1, 120.00},
                {2.1, -1, -1, 123.13}};
    const double deg = 180 / (double)PI_L;
    double worst_table = 0, worst_dev = 0, worst_turn = 0;
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        double n = rows[i].n;
        double t1 = dr_entry_turning_t(n);
        double xi90 = dr_entry_deviation(n, (double)PI_L / 2) * deg;
        worst_table = dmax(worst_table, fabs(xi90 - rows[i].xi_90));
        if (rows[i].phi1 > 0) {
            double phi1 = asin(n * t1) * deg;
            double ximin = dr_entry_deviation(n, asin(n * t1)) * deg;
            worst_table = dmax(worst_table, fabs(phi1 - rows[i].phi1));
            worst_table = dmax(worst_table, fabs(ximin - rows[i].xi_min));
            worst_turn = dmax(worst_turn,
                              fabs((double)(asinq((qd)n * (qd)t1) -
                                            turning_phi_q((qd)n))));
        } else {
            th_check(t1 == 0, "dr_entry_turning_t(%g) = %g, expected 0", n, t1);
        }
    }
    th_measure_le("method.md 5.3 table vs deviation/turning_t (deg)",
                  worst_table, 0.01);
    th_measure_le("turning point phi vs acos(sqrt((n^2-1)/3)) (rad)",
                  worst_turn, 1e-13);
    th_check(dr_entry_turning_t(1.0) == 1.0, "turning_t(1) = 1/n");
    th_check(dr_entry_turning_t(4.0) == 0.0, "turning_t(4) = 0");
    /* The deviation against the tracer over a grid of n and φ. */
    for (int a = 0; a <= 40; a++) {
        double n = 1 + 3 * a / 40.0 + (a == 0 ? 1e-6 : 0);
        for (int b = 0; b <= 200; b++) {
            double phi = (double)PI_L / 2 * b / 200.0;
            double d = dr_entry_deviation(n, phi) -
                       (double)traced_deviation((qd)n, (qd)phi);
            worst_dev = dmax(worst_dev, fabs(d));
        }
    }
    th_measure_le("dr_entry_deviation vs traced exit angle (rad)", worst_dev,
                  1e-13);
    /* The turning point is the minimum of the traced deviation. */
    double worst_min = 0;
    for (int a = 1; a < 40; a++) {
        double n = 1 + a / 40.0;
        double t1 = dr_entry_turning_t(n);
        qd phi1 = asinq((qd)n * (qd)t1), h = (qd)1e-4L;
        qd x0 = traced_deviation((qd)n, phi1);
        qd dl = traced_deviation((qd)n, phi1 - h) - x0;
        qd dr = traced_deviation((qd)n, phi1 + h) - x0;
        worst_min = dmax(worst_min, (double)(-(dl < dr ? dl : dr)));
    }
    th_measure_le("traced deviation below its value at turning_t", worst_min,
                  1e-15);
}


int main(void)
{
    test_worked_figures();
    return th_finish("test_optics_entry_figures");
}
