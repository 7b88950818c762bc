/* test_cli_optics_lod.c — `dropref optics lod` and `dropref optics
 * droplet-lod` print exactly what the C API says (cli_optics_run.h).
 *
 * Usage: test_cli_optics_lod PATH_TO_DROPREF
 *
 * lod: perspective droplets near and far, capped levels, droplets below
 * tolerance, orthographic with and without a (then ignored) distance, and
 * random cases; every field bitwise equal to dr_lod_compute. droplet-lod:
 * scenes written here, their LOD inputs derived from the camera by the GL
 * manual's formulas and held to dr_lod_compute.
 */
#include "cli_optics_run.h"

/* A floor under the number of fields these cases compare (about 500). */
enum { LOD_FIELDS_AT_LEAST = 400 };

/* ---- lod ---------------------------------------------------------------- */

static int lod_saw_capped, lod_saw_below, lod_saw_ortho;

static void lod_case(double radius, double distance, int width, int height,
                     double sx, double sy, double dp, int ortho, int cap,
                     int give_distance)
{
    arglist a = {0};
    args(&a, "optics", "lod", NULL);
    dr_lod_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.radius = arg_real(&a, "--radius", radius);
    desc.distance = 1.0; /* documented: with --ortho and no --distance */
    if (give_distance)
        desc.distance = arg_real(&a, "--distance", distance);
    desc.width = arg_int(&a, "--width", width);
    desc.height = arg_int(&a, "--height", height);
    desc.sx = arg_real(&a, "--sx", sx);
    desc.sy = arg_real(&a, "--sy", sy);
    desc.dp = arg_real(&a, "--dp", dp);
    desc.ortho = ortho;
    if (ortho)
        arg(&a, "--ortho");
    if (cap >= 0)
        desc.cap = arg_int(&a, "--cap", cap);
    char where[2048];
    describe(&a, where, sizeof where);

    dr_lod lod;
    dr_error err;
    if (!th_check(dr_lod_compute(&desc, &lod, &err) == DR_OK,
                  "%s: the API refuses the case: %s", where, err.message))
        return;
    json_t *o = run_json(&a);
    if (!o)
        return;
    check_size(where, o, 7);
    check_real(where, o, "alpha", lod.alpha);
    check_int(where, o, "sectors", lod.sectors);
    check_bool(where, o, "bound_holds", lod.bound_holds);
    check_bool(where, o, "below_tolerance", lod.below_tolerance);
    check_int(where, o, "paper_level", lod.paper_level);
    check_int(where, o, "edge_level", lod.edge_level);
    check_int(where, o, "level", lod.level);
    lod_saw_capped |= !lod.bound_holds;
    lod_saw_below |= lod.below_tolerance;
    lod_saw_ortho |= ortho;
    json_decref(o);
}

static void test_lod(void)
{
    /* Typical perspective droplets, near and far. */
    lod_case(1.0, 10.0, 1280, 720, 1.7320508075688772, 3.0789, 0.5, 0, -1, 1);
    lod_case(0.01, 3.0, 1920, 1080, 1.0, 1.7777, 0.25, 0, 0, 1);
    lod_case(5.0, 5.5, 640, 480, 2.0, 2.0, 1.0, 0, 64, 1);
    /* Capped: the level the error needs passes the cap. */
    lod_case(1.0, 2.0, 4096, 4096, 2.0, 2.0, 0.05, 0, 64, 1);
    lod_case(1.0, 10.0, 1280, 720, 1.7, 3.0, 0.5, 0, 4, 1);
    lod_case(1.0, 10.0, 1280, 720, 1.7, 3.0, 0.5, 0, 1, 1);
    /* Below tolerance: the whole droplet is smaller than dp. */
    lod_case(1e-4, 100.0, 64, 64, 1.0, 1.0, 2.0, 0, -1, 1);
    lod_case(1e-9, 1e9, 1, 1, 1e-3, 1e-3, 10.0, 0, -1, 1);
    /* Orthographic, with and without a (then ignored) distance. */
    lod_case(1.0, 0.0, 800, 600, 0.1, 0.1, 0.5, 1, -1, 0);
    lod_case(1.0, 123.0, 800, 600, 0.1, 0.1, 0.5, 1, -1, 1);
    lod_case(0.5, 0.0, 800, 600, 0.01, 0.02, 1.0, 1, 64, 0);
    lod_case(2.0, 0.0, 4096, 4096, 1.0, 1.0, 0.01, 1, 64, 0);
    th_rng rng = th_rng_seeded(22);
    for (int k = 0; k < 40; k++) {
        int ortho = th_uniform(&rng) < 0.3;
        int caps[] = {-1, 0, 4, 16, 64};
        lod_case(pow(10.0, -3.0 + 4.0 * th_uniform(&rng)),
                 1.0 + 100.0 * th_uniform(&rng),
                 1 + (int)(4096.0 * th_uniform(&rng)),
                 1 + (int)(4096.0 * th_uniform(&rng)),
                 0.1 + 3.0 * th_uniform(&rng), 0.1 + 3.0 * th_uniform(&rng),
                 0.01 + 2.0 * th_uniform(&rng), ortho,
                 caps[(int)(th_uniform(&rng) * 5.0)], !ortho || k % 2);
    }
    th_check(lod_saw_capped && lod_saw_below && lod_saw_ortho,
             "lod cases cover a broken bound (%d), below tolerance (%d), "
             "ortho (%d)",
             lod_saw_capped, lod_saw_below, lod_saw_ortho);
}

/* ---- droplet-lod -------------------------------------------------------- */

/* `droplet-lod` takes the LOD inputs from a scene: the radius, the distance
 * from the eye to the outline (1 orthographic), the image size and the projection's
 * diagonal. The test derives those from the camera by the GL manual's
 * formulas (gluPerspective: P[1][1] = cot(fovy / 2), P[0][0] = P[1][1] /
 * aspect; glOrtho: 2 / (top − bottom), 2 / (right − left)) and holds the
 * output to dr_lod_compute on them: alpha within a few ulps (the matrices
 * round differently), the counts equal away from a level boundary. */
static void droplet_lod_case(const char *camera_json, int ortho, double fov_y, double ortho_h,
                             double w, double h, dr_vec3 eye, const double drop[4], double dp,
                             int cap)
{
    char path[] = "/tmp/dropref-droplet-lod-XXXXXX";
    int fd = mkstemp(path);
    if (!th_check(fd >= 0, "droplet-lod: cannot create a temporary scene"))
        return;
    FILE *f = fdopen(fd, "w");
    fprintf(f,
            "{\"format\": \"dropref-scene/1\", \"camera\": %s, \"liquid\": {\"n\": 1.33},"
            " \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
            " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"
            " \"droplets\": [[%.17g, %.17g, %.17g, %.17g]], \"render\": {\"lod_dp\": %.17g}}\n",
            camera_json, drop[0], drop[1], drop[2], drop[3], dp);
    fclose(f);
    arglist a = {0};
    args(&a, "optics", "droplet-lod", "--scene", path, "--droplet", "0", NULL);
    if (cap >= 0)
        arg_int(&a, "--cap", cap);
    char where[2048];
    describe(&a, where, sizeof where);
    json_t *o = run_json(&a);
    unlink(path);
    if (!o)
        return;
    dr_lod_desc d;
    memset(&d, 0, sizeof d);
    d.radius = drop[3];
    d.ortho = ortho;
    double dx = drop[0] - eye.x, dy = drop[1] - eye.y, dz = drop[2] - eye.z;
    /* The eye's distance to the outline: the tangent length (Pythagoras on
     * the tangent from the eye, docs/model.md §2). */
    d.distance = ortho ? 1.0 : sqrt(dx * dx + dy * dy + dz * dz - drop[3] * drop[3]);
    d.width = (int)w;
    d.height = (int)h;
    if (ortho) {
        d.sy = 2.0 / ortho_h;
        d.sx = 2.0 / (ortho_h * w / h);
    } else {
        d.sy = 1.0 / tan(fov_y * 3.14159265358979323846 / 360.0);
        d.sx = d.sy / (w / h);
    }
    d.dp = dp;
    d.cap = cap > 0 ? cap : 0;
    dr_lod lod;
    dr_error err;
    if (!th_check(dr_lod_compute(&d, &lod, &err) == DR_OK, "%s: reference refused: %s", where,
                  err.message)) {
        json_decref(o);
        return;
    }
    check_size(where, o, 8);
    const json_t *alpha = json_object_get(o, "alpha");
    double got = json_is_real(alpha) ? json_real_value(alpha) : (double)NAN;
    th_check(fabs(got - lod.alpha) <= 8e-16 * lod.alpha + 1e-300, "%s: alpha %.17g, reference %.17g",
             where, got, lod.alpha);
    double ring = dr_lod_ring_max_sector(lod.edge_level);
    double q = 2.0 * 3.14159265358979323846 / lod.alpha;
    if (fabs(ring - lod.alpha) > 1e-12 * lod.alpha && fabs(q - nearbyint(q)) > 1e-9 * q) {
        check_int(where, o, "sectors", lod.sectors);
        check_int(where, o, "edge_level", lod.edge_level);
        check_int(where, o, "paper_level", lod.paper_level);
        check_int(where, o, "level", lod.level);
        check_bool(where, o, "bound_holds", lod.bound_holds);
    }
    check_bool(where, o, "below_tolerance", lod.below_tolerance);
    json_decref(o);
}

static void test_droplet_lod(void)
{
    static const char persp[] =
        "{\"type\": \"perspective\", \"position\": [0.5, 1, 6], \"look_at\": [0, 0, 0],"
        " \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 100,"
        " \"width\": 640, \"height\": 480}";
    static const char ortho[] =
        "{\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
        " \"up\": [0, 1, 0], \"ortho_height\": 3, \"near\": 0.1, \"far\": 100,"
        " \"width\": 800, \"height\": 600}";
    dr_vec3 eye_p = {0.5, 1.0, 6.0}, eye_o = {0.0, 0.0, 5.0};
    th_rng rng = th_rng_seeded(91);
    for (int k = 0; k < 12; k++) {
        double drop[4] = {2.0 * th_uniform(&rng) - 1.0, 2.0 * th_uniform(&rng) - 1.0,
                          2.0 * th_uniform(&rng) - 1.0, pow(10.0, -3.0 + 3.0 * th_uniform(&rng))};
        int caps[] = {-1, 0, 16, 64};
        droplet_lod_case(persp, 0, 40.0, 0.0, 640.0, 480.0, eye_p, drop, 0.5, caps[k % 4]);
        droplet_lod_case(ortho, 1, 0.0, 3.0, 800.0, 600.0, eye_o, drop, 0.25, caps[(k + 1) % 4]);
    }
}


int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s PATH_TO_DROPREF\n", argv[0]);
        return EXIT_FAILURE;
    }
    dropref_path = argv[1];
    test_lod();
    test_droplet_lod();
    cli_optics_fields_report(LOD_FIELDS_AT_LEAST);
    return th_finish("test_cli_optics_lod");
}
