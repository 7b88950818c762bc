/* test_shading.c — Table 1, Beer, the Lambert lobe and the Cook–Torrance
 * lobe against literal values and an independent __float128 evaluation.
 *
 * Table 1 is method §5.5 written out as literal numbers (a regression table):
 *   front/direct     diffuse 1          specular 1 − T_f
 *   front/refracted  diffuse T_f        specular T · T_f
 *   back/direct      diffuse T          specular T_b · T
 *   back/refracted   diffuse T_b · T    specular T_b (1 − T_b) T
 * Specular reference (written here from the textbook formulas): Beckmann
 * D = exp(−tan²θh / m²) / (π m² cos⁴θh), G = min(1, 2(N·H)(N·V)/(V·H),
 * 2(N·H)(N·L)/(V·H)), value D G / (4 (N·L)(N·V)) · (N·L); N flipped to the
 * side of l, v mirrored through the tangent plane when on the other side, 0
 * when N·l = 0 or N·v = 0.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;

static const double eps = DBL_EPSILON;
static const double pi_d = 3.141592653589793238462643383279;

typedef struct qv {
    quad x, y, z;
} qv;

static qv q3(dr_vec3 a) { qv r = {a.x, a.y, a.z}; return r; }
static quad qd(qv a, qv b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static qv qs(qv a, quad s) { qv r = {a.x * s, a.y * s, a.z * s}; return r; }
static qv qa(qv a, qv b) { qv r = {a.x + b.x, a.y + b.y, a.z + b.z}; return r; }

typedef struct spec_ref {
    quad value;
    double nl, nv, vh, nh; /* after the flip/mirror rule, for the error bound */
} spec_ref;

static spec_ref ref_specular(dr_vec3 normal, dr_vec3 to_light, dr_vec3 to_viewer, double m_d)
{
    spec_ref r;
    memset(&r, 0, sizeof r);
    qv N = q3(normal), L = q3(to_light), V = q3(to_viewer);
    quad m = m_d;
    quad nl = qd(N, L);
    if (nl < 0) {
        N = qs(N, -1);
        nl = -nl;
    }
    quad nv = qd(N, V);
    if (nv < 0) {
        V = qa(V, qs(N, -2 * nv)); /* mirror through the tangent plane */
        nv = qd(N, V);
    }
    if (nl == 0 || nv == 0) {
        r.value = 0;
        return r;
    }
    qv H = qa(L, V);
    quad hl = sqrtq(qd(H, H));
    H = qs(H, 1 / hl);
    quad nh = qd(N, H), vh = qd(V, H);
    quad c2 = nh * nh;
    quad tan2 = (1 - c2) / c2;
    quad pi = acosq(-1);
    quad D = expq(-tan2 / (m * m)) / (pi * m * m * c2 * c2);
    quad g1 = 2 * nh * nv / vh, g2 = 2 * nh * nl / vh;
    quad G = 1;
    if (g1 < G) G = g1;
    if (g2 < G) G = g2;
    r.value = D * G / (4 * nl * nv) * nl;
    r.nl = (double)nl;
    r.nv = (double)nv;
    r.vh = (double)vh;
    r.nh = (double)nh;
    return r;
}

/* Relative error allowed for a double evaluation: every unit-vector dot
 * product carries an absolute error ≤ 4 eps (sums of three products, the
 * mirror), and N·H more where l + v is short: H = (l + v)/|l + v| with
 * |l + v| = 2 V·H, so Δc ≤ 4 eps + 2 eps / (V·H). D's exponent x = tan²/m²
 * moves by 2Δc/(c³m²) (d tan²/dc = −2/c³) plus its own rounding x·eps, its
 * c⁻⁴ by 4Δc/c; 1/(N·V), G's quotients and the min by Δ over their
 * denominators; a factor 2 of margin. */
static double spec_bound(const spec_ref *r, double m)
{
    double D = 4 * eps;
    double c = r->nh;
    double dc = D + 2 * eps / r->vh;
    double x = (1 - c * c) / (c * c * m * m);
    double rel = 8 * eps + x * eps + dc * (2 / (c * c * c * m * m) + 4 / c) +
                 D * (2 / r->nv + 2 / r->nl + 2 / r->vh);
    return 2 * rel;
}

static dr_vec3 rand_unit(th_rng *g)
{
    double z = 2 * th_uniform(g) - 1, ph = 2 * pi_d * th_uniform(g);
    double s = sqrt(1 - z * z);
    dr_vec3 p = {s * cos(ph), s * sin(ph), z};
    return p;
}

static dr_vec3 vnorm(dr_vec3 a)
{
    double l = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    dr_vec3 r = {a.x / l, a.y / l, a.z / l};
    return r;
}

static double dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/* ---- Table 1 ---- */

typedef struct table_row {
    double t, tl;
    double fd_d, fd_s, fr_d, fr_s, bd_d, bd_s, br_d, br_s;
    int exact; /* dyadic inputs: every product is exact */
} table_row;

static const table_row table[] = {
    /*  T     Tl     front/direct  front/refr.     back/direct     back/refracted */
    {0.5, 0.25, 1, 0.75, 0.25, 0.125, 0.5, 0.125, 0.125, 0.09375, 1},
    {0.75, 0.125, 1, 0.875, 0.125, 0.09375, 0.75, 0.09375, 0.09375, 0.08203125, 1},
    {1, 1, 1, 0, 1, 1, 1, 1, 1, 0, 1},
    {0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1},
    {1, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1},
    {0, 1, 1, 0, 1, 0, 0, 0, 0, 0, 1},
    {0.96, 0.9, 1, 0.1, 0.9, 0.864, 0.96, 0.864, 0.864, 0.0864, 0},
    {0.625, 0.5, 1, 0.5, 0.5, 0.3125, 0.625, 0.3125, 0.3125, 0.15625, 1},
};

static double table_error(double got, double want, int exact)
{
    double e = fabs(got - want);
    /* non-dyadic: the literal and the product differ by ≤ 3 roundings */
    return exact ? (e == 0 ? 0 : HUGE_VAL) : e / (4 * eps);
}

static void check_table(void)
{
    double worst = 0;
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        const table_row *r = &table[i];
        struct {
            dr_surface s;
            dr_arrival a;
            double d, sp;
            const char *name;
        } cells[4] = {
            {DR_SURFACE_FRONT, DR_ARRIVAL_DIRECT, r->fd_d, r->fd_s, "front/direct"},
            {DR_SURFACE_FRONT, DR_ARRIVAL_REFRACTED, r->fr_d, r->fr_s, "front/refracted"},
            {DR_SURFACE_BACK, DR_ARRIVAL_DIRECT, r->bd_d, r->bd_s, "back/direct"},
            {DR_SURFACE_BACK, DR_ARRIVAL_REFRACTED, r->br_d, r->br_s, "back/refracted"},
        };
        for (int c = 0; c < 4; c++) {
            dr_factors f = dr_table1(cells[c].s, cells[c].a, r->t, r->tl);
            double ed = table_error(f.diffuse, cells[c].d, r->exact);
            double es = table_error(f.specular, cells[c].sp, r->exact);
            th_check(ed <= 1 && es <= 1,
                     "Table 1 %s T=%g Tl=%g: (%.17g, %.17g), want (%.17g, %.17g)", cells[c].name,
                     r->t, r->tl, f.diffuse, f.specular, cells[c].d, cells[c].sp);
            if (ed > worst) worst = ed;
            if (es > worst) worst = es;
        }
    }
    th_measure_le("Table 1: literal table, max error (0 exact; /4eps else)", worst, 1.0);
}

int main(void)
{
    check_table();

    /* ---- Beer ---- */
    {
        double worst = 0;
        for (int i = 0; i < 100000; i++) {
            unsigned long long seed = 100ull + (unsigned long long)i;
            th_rng g = th_rng_seeded(seed);
            double chi = (i % 3 == 0) ? 50 * th_uniform(&g) : pow(10.0, -6 + 7 * th_uniform(&g));
            double len = (i % 5 == 0) ? 0.0 : 20 * th_uniform(&g);
            if (i % 7 == 0)
                chi = 0;
            double got = dr_beer(chi, len);
            quad ref = expq(-(quad)chi * (quad)len);
            /* χ·l rounds (relative eps/2 → χl·eps/2 in the result), exp ≤ 1 ulp */
            double bound = eps * (2 + chi * len / 2);
            double e = fabs((double)(((quad)got - ref) / ref));
            if (ref < 1e-300)
                e = fabs(got - (double)ref) <= 1e-300 ? 0 : HUGE_VAL;
            if (e / bound > worst)
                worst = e / bound;
            if (e > bound && worst < 1e30)
                printf("  beer seed %llu: chi %.17g l %.17g got %.17g\n", seed, chi, len, got);
        }
        th_check(dr_beer(0, 5) == 1.0 && dr_beer(3, 0) == 1.0, "Beer at 0 is not exactly 1");
        th_measure_le("Beer: max rel |beer - exp(-chi l)| / ((2 + chi l/2) eps)", worst, 1.0);
    }

    /* ---- Lambert ---- */
    {
        double worst = 0;
        for (int i = 0; i < 100000; i++) {
            th_rng g = th_rng_seeded(200000ull + (unsigned long long)i);
            dr_vec3 N = rand_unit(&g), l = rand_unit(&g);
            double got = dr_diffuse_lobe(N, l);
            quad ref = fabsq(qd(q3(N), q3(l))) / acosq(-1);
            /* the dot product: ≤ 2 eps absolute (unit vectors), /π: one more
             * rounding relative */
            double bound = 2 * eps / pi_d + 2 * eps * (double)ref;
            double e = fabs((double)((quad)got - ref));
            if (e / bound > worst)
                worst = e / bound;
        }
        dr_vec3 z = {0, 0, 1}, mz = {0, 0, -1}, x = {1, 0, 0};
        th_check(fabs(dr_diffuse_lobe(z, mz) - 1 / pi_d) <= eps / pi_d,
                 "Lambert at normal incidence != 1/π");
        th_check(dr_diffuse_lobe(z, x) == 0, "Lambert at grazing != 0");
        th_measure_le("Lambert: max |lobe - |N.l|/pi| / bound", worst, 1.0);
    }

    /* ---- Cook–Torrance ---- */
    {
        static const double rough[] = {0.02, 0.05, 0.1, 0.3, 0.5, 1.0};
        double worst = 0, worst_abs_rel = 0, worst_flip = 0, worst_sym = 0;
        long mirrored = 0, peak = 0, cases = 0;
        for (size_t k = 0; k < sizeof rough / sizeof rough[0]; k++) {
            double m = rough[k];
            for (int i = 0; i < 40000; i++) {
                unsigned long long seed = 3000000ull * (k + 1) + (unsigned long long)i;
                th_rng g = th_rng_seeded(seed);
                dr_vec3 N = rand_unit(&g), l = rand_unit(&g), v;
                if (i % 2 == 0) {
                    /* near the mirror direction of l about ±N, within a few m */
                    double s = dot(N, l) < 0 ? -1 : 1;
                    dr_vec3 Nf = {s * N.x, s * N.y, s * N.z};
                    double c = dot(Nf, l);
                    dr_vec3 mir = {2 * c * Nf.x - l.x, 2 * c * Nf.y - l.y, 2 * c * Nf.z - l.z};
                    dr_vec3 p = rand_unit(&g);
                    double a = 3 * m * th_uniform(&g);
                    v = vnorm((dr_vec3){mir.x + a * p.x, mir.y + a * p.y, mir.z + a * p.z});
                    if (i % 4 == 0) /* and put it on the other side: mirrored */
                        v = vnorm((dr_vec3){v.x - 2 * dot(v, Nf) * Nf.x,
                                            v.y - 2 * dot(v, Nf) * Nf.y,
                                            v.z - 2 * dot(v, Nf) * Nf.z});
                    peak++;
                } else {
                    v = rand_unit(&g);
                }
                if ((dot(N, l) < 0) != (dot(N, v) < 0))
                    mirrored++;
                double got = dr_specular_lobe(N, l, v, m);
                spec_ref ref = ref_specular(N, l, v, m);
                cases++;
                if (ref.value == 0) {
                    th_check(got == 0, "specular should be 0 (seed %llu): %.17g", seed, got);
                    continue;
                }
                double bound = spec_bound(&ref, m);
                double e = fabs((double)(((quad)got - ref.value) / ref.value));
                if (ref.value < 1e-280) /* underflowing D: absolute */
                    e = fabs(got - (double)ref.value) <= 1e-280 ? 0 : HUGE_VAL;
                if (e / bound > worst) {
                    worst = e / bound;
                    if (worst > 1)
                        printf("  specular seed %llu m=%g: got %.17g ref %.17g rel %.3g bound %.3g\n",
                               seed, m, got, (double)ref.value, e, bound);
                }
                if (ref.nh > 0.5 && ref.nv > 0.1 && ref.nl > 0.1 && e > worst_abs_rel &&
                    e < HUGE_VAL)
                    worst_abs_rel = e;
                /* the rule makes the lobe independent of N's orientation */
                dr_vec3 mN = {-N.x, -N.y, -N.z};
                double gf = dr_specular_lobe(mN, l, v, m);
                double ef = got > 0 ? fabs(gf - got) / got : fabs(gf);
                if (ef > worst_flip)
                    worst_flip = ef;
                /* reciprocity of the BRDF (lobe / N·l) for l, v on one side */
                if ((dot(N, l) < 0) == (dot(N, v) < 0)) {
                    double gs = dr_specular_lobe(N, v, l, m);
                    spec_ref rs = ref_specular(N, v, l, m);
                    if (rs.value > 1e-280) {
                        double a1 = got / ref.nl, a2 = gs / rs.nl;
                        double es = fabs(a1 - a2) / a1 / (bound + spec_bound(&rs, m));
                        if (es > worst_sym)
                            worst_sym = es;
                    }
                }
            }
        }
        printf("specular: %ld cases (%ld near the peak, %ld with v mirrored)\n", cases, peak,
               mirrored);
        th_measure_le("specular: max rel error / conditioned bound", worst, 1.0);
        /* N·H > 0.5, N·v, N·l > 0.1: Δ·(2/(c³m²) + ...) ≤ ~64 eps/m² at m = 0.02
         * is the conditioned bound; reported for scale */
        printf("specular: max rel error where N.H > 0.5, N.v, N.l > 0.1: %.3g (%.3g eps)\n",
               worst_abs_rel, worst_abs_rel / eps);
        th_measure_le("specular: lobe(-N) vs lobe(N), max rel", worst_flip, 4 * eps);
        th_measure_le("specular: reciprocity lobe(l,v)/N.l vs lobe(v,l)/N.v / bound", worst_sym,
                      1.0);

        /* exact zeros: N·l = 0 or N·v = 0 (also after mirroring) */
        dr_vec3 z = {0, 0, 1}, x = {1, 0, 0}, y = {0, 1, 0};
        dr_vec3 l45 = vnorm((dr_vec3){1, 0, 1});
        th_check(dr_specular_lobe(z, x, l45, 0.3) == 0, "N.l = 0 does not give 0");
        th_check(dr_specular_lobe(z, l45, y, 0.3) == 0, "N.v = 0 does not give 0");
        th_check(dr_specular_lobe(z, x, y, 0.3) == 0, "both grazing does not give 0");
        /* l below, v above: N flips to l's side, v mirrors to (−1,0,−1)/√2 …
         * v above mirrors onto l's side */
        dr_vec3 lb = vnorm((dr_vec3){1, 0, -1}), va = vnorm((dr_vec3){-1, 0, 1});
        spec_ref rb = ref_specular(z, lb, va, 0.3);
        double gb = dr_specular_lobe(z, lb, va, 0.3);
        th_check(rb.value > 0 && fabs(gb - (double)rb.value) <= 1e-14 * (double)rb.value,
                 "mirror case: %.17g vs %.17g", gb, (double)rb.value);

        /* energy: ∫ lobe(v) (N·v) dω_v over the hemisphere of v, for fixed l,
         * integrated in half-vector space (dω_v = 4 (V·H) dω_h) on a polar grid
         * around N covering θh ≤ 8m; the Beckmann D integrates to 1 against
         * N·H, so the result is ≈ N·l (less by the shadowing G) */
        static const double angles[] = {0.0, 30.0, 60.0, 80.0};
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
            double m = 0.05, th = angles[a] * pi_d / 180;
            dr_vec3 l = {sin(th), 0, cos(th)};
            double E = 0, Eref = 0;
            const int NT = 400, NP = 256;
            double tmax = 8 * m;
            for (int it = 0; it < NT; it++) {
                double t = (it + 0.5) * tmax / NT;
                for (int ip = 0; ip < NP; ip++) {
                    double p = (ip + 0.5) * 2 * pi_d / NP;
                    dr_vec3 h = {sin(t) * cos(p), sin(t) * sin(p), cos(t)};
                    double lh = dot(l, h);
                    dr_vec3 v = {2 * lh * h.x - l.x, 2 * lh * h.y - l.y, 2 * lh * h.z - l.z};
                    if (v.z <= 0 || lh <= 0)
                        continue;
                    double dw = sin(t) * (tmax / NT) * (2 * pi_d / NP) * 4 * lh;
                    E += dr_specular_lobe(z, l, v, m) * v.z * dw;
                    Eref += (double)ref_specular(z, l, v, m).value * v.z * dw;
                }
            }
            char name[128];
            printf("energy m=0.05 theta_l=%2.0f deg: E = %.9g, N.l = %.9g, E/N.l = %.6f\n",
                   angles[a], E, cos(th), E / cos(th));
            snprintf(name, sizeof name, "energy theta_l=%.0f: |E - E_ref| / E_ref", angles[a]);
            th_measure_le(name, fabs(E - Eref) / Eref, 1e-12);
            th_check(isfinite(E) && E > 0, "energy not finite and positive: %g", E);
            /* ≤ N·l (G ≤ 1, D normalised) up to the quadrature error, and
             * not far below it at this small roughness */
            snprintf(name, sizeof name, "energy theta_l=%.0f: |E/N.l - 1|", angles[a]);
            th_measure_le(name, fabs(E / cos(th) - 1), angles[a] >= 80 ? 0.2 : 0.02);
        }
    }
    return th_finish("test_shading");
}
