/* test_cli_optics_rays.c — `dropref optics fresnel`, `hemisphere`,
 * `refract-view` and `entry` print exactly what the C API says
 * (cli_optics_run.h): for many argument sets per subcommand, edge cases
 * included (grazing and normal incidence, the critical angle and its
 * neighbours, total reflection, the hemisphere's corners, every lit status
 * and path count of the entry solve), every field bitwise equal to the value
 * dr_optics.h returns for the same inputs, with exactly the documented
 * fields and JSON types.
 *
 * Usage: test_cli_optics_rays PATH_TO_DROPREF
 */
#include "cli_optics_run.h"

/* A floor under the number of fields these cases compare (about 3100). */
enum { RAYS_FIELDS_AT_LEAST = 2500 };

/* ---- fresnel ------------------------------------------------------------ */

static int fresnel_saw_tir, fresnel_saw_no_tir;

static void fresnel_case(double n_in, double cos_in, int side)
{
    arglist a = {0};
    args(&a, "optics", "fresnel", NULL);
    double n = arg_real(&a, "--n", n_in);
    double c = arg_real(&a, "--cos", cos_in);
    if (side >= 0)
        args(&a, "--from", side ? "inside" : "outside", NULL);
    char where[2048];
    describe(&a, where, sizeof where);

    dr_fresnel f = dr_fresnel_unpolarized(n, c, side == 1 ? DR_FROM_INSIDE
                                                          : DR_FROM_OUTSIDE);
    json_t *o = run_json(&a);
    if (!o)
        return;
    check_size(where, o, 6);
    check_real(where, o, "Rs", f.rs);
    check_real(where, o, "Rp", f.rp);
    check_real(where, o, "R", f.r);
    check_real(where, o, "T", f.t);
    check_real(where, o, "cos_t", f.cos_t);
    check_bool(where, o, "tir", f.tir);
    if (f.tir)
        fresnel_saw_tir = 1;
    else
        fresnel_saw_no_tir = 1;
    json_decref(o);
}

static void test_fresnel(void)
{
    const double ns[] = {1.0, 1.0 + 1e-9, 1.33, 1.5, 2.4, 100.0};
    /* 0: grazing; 1: normal; cos of the critical angle for n = 1.5 and its
     * neighbours; tiny cosines. */
    const double critical = sqrt(1.0 - 1.0 / (1.5 * 1.5));
    const double cosines[] = {0.0,      1e-300,   1e-12,
                              0.1,      0.5,      critical,
                              nextafter(critical, 0.0),
                              nextafter(critical, 1.0),
                              0.999999999, 1.0};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (size_t j = 0; j < sizeof cosines / sizeof cosines[0]; j++)
            for (int side = -1; side <= 1; side++)
                fresnel_case(ns[i], cosines[j], side);
    th_rng rng = th_rng_seeded(11);
    for (int k = 0; k < 30; k++)
        fresnel_case(1.0 + 3.0 * th_uniform(&rng), th_uniform(&rng),
                     (int)(th_uniform(&rng) * 2.0));
    th_check(fresnel_saw_tir && fresnel_saw_no_tir,
             "fresnel cases cover both total reflection and transmission");
}


/* ---- hemisphere --------------------------------------------------------- */

static void hemisphere_case(double u_in, double v_in, double radius_in)
{
    arglist a = {0};
    args(&a, "optics", "hemisphere", NULL);
    double u = arg_real(&a, "--u", u_in);
    double v = arg_real(&a, "--v", v_in);
    double radius = arg_real(&a, "--radius", radius_in);
    char where[2048];
    describe(&a, where, sizeof where);
    dr_vec3 p = dr_hemisphere_offset(u, v, radius);
    json_t *o = run_json(&a);
    if (!o)
        return;
    check_size(where, o, 3);
    check_real(where, o, "x", p.x);
    check_real(where, o, "y", p.y);
    check_real(where, o, "z", p.z);
    json_decref(o);
}

static void test_hemisphere(void)
{
    const double grid[] = {0.0, 1e-17, 0.25, 0.5, nextafter(0.5, 1.0), 0.75,
                           1.0};
    size_t count = sizeof grid / sizeof grid[0];
    for (size_t i = 0; i < count; i++)
        for (size_t j = 0; j < count; j++)
            hemisphere_case(grid[i], grid[j], (i + j) % 2 ? 1.0 : 0.37);
    th_rng rng = th_rng_seeded(33);
    for (int k = 0; k < 20; k++)
        hemisphere_case(th_uniform(&rng), th_uniform(&rng),
                        pow(10.0, -3.0 + 6.0 * th_uniform(&rng)));
}

/* ---- refract-view ------------------------------------------------------- */

static dr_vec3 random_direction(th_rng *rng)
{
    double z = 2.0 * th_uniform(rng) - 1.0;
    double a = 6.283185307179586 * th_uniform(rng);
    double s = sqrt(1.0 - z * z);
    dr_vec3 v = {s * cos(a), s * sin(a), z};
    return v;
}

static dr_vec3 scaled(dr_vec3 v, double k)
{
    dr_vec3 r = {v.x * k, v.y * k, v.z * k};
    return r;
}

static double dot(dr_vec3 a, dr_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static void refract_case(double n_in, dr_vec3 dir_in, dr_vec3 normal_in)
{
    arglist a = {0};
    args(&a, "optics", "refract-view", NULL);
    double n = arg_real(&a, "--n", n_in);
    dr_vec3 dir = arg_direction(&a, "--dir", dir_in);
    dr_vec3 normal = arg_direction(&a, "--normal", normal_in);
    char where[2048];
    describe(&a, where, sizeof where);
    if (!th_check(dot(dir, normal) <= 0.0, "%s: test case faces away", where))
        return;
    dr_view_chord c = dr_view_refract(n, dir, normal);
    json_t *o = run_json(&a);
    if (!o)
        return;
    check_size(where, o, 6);
    check_real(where, o, "cos_i", c.cos_i);
    check_real(where, o, "cos_t", c.cos_t);
    check_real(where, o, "chord", c.chord);
    check_vec3(where, o, "inside_dir", c.inside_dir);
    check_vec3(where, o, "exit_normal", c.exit_normal);
    check_vec3(where, o, "exit_dir", c.exit_dir);
    json_decref(o);
}

static void test_refract_view(void)
{
    const double ns[] = {1.0, 1.0 + 1e-9, 1.33, 1.5, 2.4};
    const dr_vec3 down = {0.0, 0.0, -1.0}, up = {0.0, 0.0, 1.0};
    const dr_vec3 side = {1.0, 0.0, 0.0};
    const dr_vec3 tilted = {0.6, 0.0, 0.8};
    const dr_vec3 long_dir = {3.0, -4.0, -12.0}; /* length 13 */
    const dr_vec3 grazing_normal = {0.0, 0.0, 1.0};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        refract_case(ns[i], down, up);              /* normal incidence */
        refract_case(ns[i], side, grazing_normal);  /* grazing, dot = 0 */
        refract_case(ns[i], down, tilted);
        refract_case(ns[i], long_dir, scaled(up, 7.5)); /* unnormalised */
        /* Almost grazing. */
        dr_vec3 nearly = {1.0, 0.0, -1e-9};
        refract_case(ns[i], nearly, grazing_normal);
    }
    th_rng rng = th_rng_seeded(44);
    for (int k = 0; k < 40; k++) {
        dr_vec3 dir = random_direction(&rng);
        dr_vec3 normal = random_direction(&rng);
        if (dot(dir, normal) > 0.0)
            normal = scaled(normal, -1.0);
        refract_case(1.0 + 1.5 * th_uniform(&rng), dir, normal);
    }
}

/* ---- entry -------------------------------------------------------------- */

static int entry_saw[3], entry_saw_three;

static const char *lit_word(dr_lit lit)
{
    return lit == DR_LIT_DIRECT      ? "direct"
           : lit == DR_LIT_REFRACTED ? "refracted"
                                     : "none";
}

/* iterations: DR_ENTRY_EXACT - 1 means "leave the option out". Returns the
 * API's path count. */
static int entry_case(double n_in, dr_vec3 light_in, dr_vec3 normal_in,
                      int iterations)
{
    arglist a = {0};
    args(&a, "optics", "entry", NULL);
    double n = arg_real(&a, "--n", n_in);
    dr_vec3 light = arg_direction(&a, "--light", light_in);
    dr_vec3 normal = arg_direction(&a, "--normal", normal_in);
    int k = DR_ENTRY_EXACT;
    if (iterations == DR_ENTRY_EXACT)
        args(&a, "--iterations", "exact", NULL);
    else if (iterations >= 0)
        k = arg_int(&a, "--iterations", iterations);
    char where[2048];
    describe(&a, where, sizeof where);

    dr_entry_result s = dr_entry_solve(n, light, normal, k);
    json_t *o = run_json(&a);
    if (!o)
        return s.count;
    check_size(where, o, 2);
    check_string(where, o, "lit", lit_word(s.lit));
    const json_t *paths = json_object_get(o, "paths");
    if (th_check(json_is_array(paths) &&
                     json_array_size(paths) == (size_t)s.count,
                 "%s: paths is not an array of %d", where, s.count)) {
        for (int i = 0; i < s.count; i++) {
            const dr_entry_path *p = &s.paths[i];
            const json_t *q = json_array_get(paths, (size_t)i);
            char at[2100];
            snprintf(at, sizeof at, "%s: paths[%d]", where, i);
            if (!th_check(json_is_object(q), "%s: not an object", at))
                continue;
            check_size(at, q, 10);
            check_real(at, q, "t", p->t);
            check_real(at, q, "phi", p->phi);
            check_real(at, q, "beta", p->beta);
            check_vec3(at, q, "entry_normal", p->entry_normal);
            check_vec3(at, q, "chord_dir", p->chord_dir);
            check_real(at, q, "length", p->length);
            check_real(at, q, "T", p->transmission);
            check_int(at, q, "side", p->side);
            check_int(at, q, "iterations", p->iterations);
            check_real(at, q, "residual", p->residual);
        }
    }
    if (s.lit >= DR_LIT_NONE && s.lit <= DR_LIT_REFRACTED)
        entry_saw[s.lit] = 1;
    json_decref(o);
    return s.count;
}

/* The shaded point's normal at angle xi from the light's perpendicular:
 * (L, m) = sin xi, with L = +z. */
static dr_vec3 normal_at_xi(double xi)
{
    dr_vec3 m = {cos(xi), 0.0, sin(xi)};
    return m;
}

static void test_entry(void)
{
    const double degree = 3.14159265358979323846 / 180.0;
    const dr_vec3 light = {0.0, 0.0, 1.0};
    const int iteration_choices[] = {DR_ENTRY_EXACT - 1, DR_ENTRY_EXACT, 0,
                                     1, 2, 5};
    /* n = 1.5, xi = 85 degrees: three paths (model.md §5.3). */
    for (size_t i = 0; i < sizeof iteration_choices / sizeof(int); i++) {
        int count = entry_case(1.5, light, normal_at_xi(85.0 * degree),
                               iteration_choices[i]);
        entry_saw_three |= count == 3;
    }
    /* The antipode: m = L, reached straight through the centre. */
    for (size_t i = 0; i < sizeof iteration_choices / sizeof(int); i++) {
        entry_case(1.33, light, light, iteration_choices[i]);
        entry_case(1.0 + 1e-9, light, light, iteration_choices[i]);
    }
    entry_case(1.5, scaled(light, 4.0), scaled(light, 0.25), DR_ENTRY_EXACT);
    /* n barely above 1, across the shadow side and at the terminator. */
    for (int d = 0; d <= 90; d += 10)
        entry_case(1.0 + 1e-9, light, normal_at_xi(d * degree),
                   DR_ENTRY_EXACT - 1);
    entry_case(1.33, light, normal_at_xi(0.0), DR_ENTRY_EXACT);
    /* Water: no light below 68.74 degrees, two paths above. */
    const double water_xis[] = {30.0, 68.0, 69.0, 75.0, 82.0, 83.0, 89.9};
    for (size_t i = 0; i < sizeof water_xis / sizeof water_xis[0]; i++)
        entry_case(1.33, light, normal_at_xi(water_xis[i] * degree), 3);
    /* Directly lit points. */
    entry_case(1.33, light, normal_at_xi(-30.0 * degree), DR_ENTRY_EXACT);
    entry_case(1.33, light, scaled(light, -1.0), DR_ENTRY_EXACT);
    /* n >= 2: no turning point. */
    entry_case(2.0, light, normal_at_xi(80.0 * degree), DR_ENTRY_EXACT);
    entry_case(2.4, light, normal_at_xi(89.0 * degree), 2);
    th_rng rng = th_rng_seeded(55);
    for (int k = 0; k < 40; k++) {
        int choice = (int)(th_uniform(&rng) * 6.0);
        entry_case(1.0 + 1.5 * th_uniform(&rng), random_direction(&rng),
                   random_direction(&rng), iteration_choices[choice]);
    }
    th_check(entry_saw[DR_LIT_NONE] && entry_saw[DR_LIT_DIRECT] &&
                 entry_saw[DR_LIT_REFRACTED] && entry_saw_three,
             "entry cases cover none (%d), direct (%d), refracted (%d), "
             "three paths (%d)",
             entry_saw[DR_LIT_NONE], entry_saw[DR_LIT_DIRECT],
             entry_saw[DR_LIT_REFRACTED], entry_saw_three);
}


int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s PATH_TO_DROPREF\n", argv[0]);
        return EXIT_FAILURE;
    }
    dropref_path = argv[1];
    test_fresnel();
    test_hemisphere();
    test_refract_view();
    test_entry();
    cli_optics_fields_report(RAYS_FIELDS_AT_LEAST);
    return th_finish("test_cli_optics_rays");
}
