/* test_cli_optics.c — `dropref optics` prints exactly what the C API says.
 *
 * Usage: test_cli_optics PATH_TO_DROPREF VERSION
 *
 * For many argument sets per subcommand (edge cases included) the test runs
 * the executable, parses its stdout with jansson and holds every field to
 * the value the C API returns in this process for the same inputs: reals
 * printed with 17 significant digits read back as the same double, so the
 * comparison is bitwise (0 differing fields allowed). It also checks the
 * output is exactly one JSON object on one line with exactly the documented
 * fields and JSON types, that bad command lines exit 2 with a message naming
 * the argument on stderr and nothing on stdout, and that the help texts and
 * --version answer with exit 0.
 *
 * The reference values come from dr_optics.h directly; the only code shared
 * with the command is that API. The normalisation of user vectors is
 * written out here again from the documented rule (each component divided
 * by sqrt(x*x + y*y + z*z)).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "dropref/dr_optics.h"
#include "harness.h"

static const char *dropref_path;

/* ---- running the command ------------------------------------------------ */

enum { MAX_ARGS = 40, ARG_SIZE = 128 };

typedef struct arglist {
    int count;
    char text[MAX_ARGS][ARG_SIZE];
} arglist;

static void arg(arglist *a, const char *word)
{
    if (a->count >= MAX_ARGS) {
        fprintf(stderr, "test_cli_optics: too many arguments\n");
        exit(EXIT_FAILURE);
    }
    snprintf(a->text[a->count++], ARG_SIZE, "%s", word);
}

/* Appends the words up to a NULL. */
static void args(arglist *a, ...)
{
    va_list ap;
    va_start(ap, a);
    for (const char *word = va_arg(ap, const char *); word;
         word = va_arg(ap, const char *))
        arg(a, word);
    va_end(ap);
}

/* Appends "option value" and returns the double the command will parse. */
static double arg_real(arglist *a, const char *option, double value)
{
    char text[64];
    snprintf(text, sizeof text, "%.17g", value);
    arg(a, option);
    arg(a, text);
    return strtod(text, NULL);
}

static int arg_int(arglist *a, const char *option, int value)
{
    char text[32];
    snprintf(text, sizeof text, "%d", value);
    arg(a, option);
    arg(a, text);
    return value;
}

static dr_vec3 arg_vec(arglist *a, const char *option, dr_vec3 v)
{
    char text[ARG_SIZE];
    snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
    arg(a, option);
    arg(a, text);
    char *end = NULL;
    dr_vec3 parsed;
    parsed.x = strtod(text, &end);
    parsed.y = strtod(end + 1, &end);
    parsed.z = strtod(end + 1, &end);
    return parsed;
}

/* The documented normalisation of a user-supplied direction. */
static dr_vec3 normalised(dr_vec3 v)
{
    double length = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 u = {v.x / length, v.y / length, v.z / length};
    return u;
}

static dr_vec3 arg_direction(arglist *a, const char *option, dr_vec3 v)
{
    return normalised(arg_vec(a, option, v));
}

typedef struct run_result {
    int exit_code; /* -1 when it did not exit normally */
    char *out, *err;
    size_t out_length, err_length;
} run_result;

static char *slurp(FILE *file, size_t *length)
{
    fflush(file);
    long size = ftell(file);
    rewind(file);
    char *text = malloc((size_t)(size > 0 ? size : 0) + 1);
    if (!text)
        exit(EXIT_FAILURE);
    *length = fread(text, 1, (size_t)(size > 0 ? size : 0), file);
    text[*length] = '\0';
    fclose(file);
    return text;
}

static void describe(const arglist *a, char *text, size_t size)
{
    size_t used = (size_t)snprintf(text, size, "dropref");
    for (int i = 0; i < a->count && used < size; i++)
        used += (size_t)snprintf(text + used, size - used, " %s", a->text[i]);
}

/* Runs dropref with the arguments; stdout and stderr go to temporary files
 * (no pipe can fill up and block the child). */
static run_result run_dropref(arglist *a)
{
    run_result r = {-1, NULL, NULL, 0, 0};
    FILE *out = tmpfile(), *err = tmpfile();
    if (!out || !err) {
        perror("tmpfile");
        exit(EXIT_FAILURE);
    }
    char exe[4096];
    snprintf(exe, sizeof exe, "%s", dropref_path);
    char *argv[MAX_ARGS + 2];
    argv[0] = exe;
    for (int i = 0; i < a->count; i++)
        argv[i + 1] = a->text[i];
    argv[a->count + 1] = NULL;

    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        exit(EXIT_FAILURE);
    }
    if (pid == 0) {
        if (dup2(fileno(out), STDOUT_FILENO) < 0 ||
            dup2(fileno(err), STDERR_FILENO) < 0)
            _exit(126);
        execv(exe, argv);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) == pid && WIFEXITED(status))
        r.exit_code = WEXITSTATUS(status);
    r.out = slurp(out, &r.out_length);
    r.err = slurp(err, &r.err_length);
    return r;
}

static void release(run_result *r)
{
    free(r->out);
    free(r->err);
}

/* ---- checking the JSON -------------------------------------------------- */

static int fields_compared, fields_differing;

/* Runs a case that must succeed; returns its object (caller decrefs) or
 * NULL after recording why not. */
static json_t *run_json(arglist *a)
{
    char line[2048];
    describe(a, line, sizeof line);
    run_result r = run_dropref(a);
    json_t *root = NULL;
    int ok = th_check(r.exit_code == 0, "%s: exit %d (stderr: %s)", line,
                      r.exit_code, r.err);
    ok = ok && th_check(r.err_length == 0, "%s: stderr not empty: %s", line,
                        r.err);
    /* One line: the object, then exactly one '\n' at the very end. */
    ok = ok && th_check(r.out_length > 0 && r.out[r.out_length - 1] == '\n' &&
                            memchr(r.out, '\n', r.out_length - 1) == NULL,
                        "%s: stdout is not one line: '%s'", line, r.out);
    if (ok) {
        json_error_t error;
        /* Flags 0: text after the first value is an error, so this also
         * proves exactly one value was printed. */
        root = json_loadb(r.out, r.out_length, 0, &error);
        if (!th_check(root != NULL, "%s: not one JSON value (%d:%d %s): %s",
                      line, error.line, error.column, error.text, r.out))
            root = NULL;
        else if (!th_check(json_is_object(root), "%s: not an object: %s",
                           line, r.out)) {
            json_decref(root);
            root = NULL;
        }
    }
    release(&r);
    return root;
}

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static void check_real_value(const char *where, const char *key,
                             const json_t *value, double expected)
{
    fields_compared++;
    int ok = json_is_real(value) &&
             same_double(json_real_value(value), expected);
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s = %.17g (%s), API %.17g", where, key,
             json_is_number(value) ? json_number_value(value) : (double)NAN,
             json_is_real(value) ? "real" : "not a JSON real", expected);
}

static void check_real(const char *where, const json_t *object,
                       const char *key, double expected)
{
    check_real_value(where, key, json_object_get(object, key), expected);
}

static void check_int(const char *where, const json_t *object,
                      const char *key, long long expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_integer(value) && json_integer_value(value) == expected;
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s %lld, API %lld", where, key,
             json_is_integer(value) ? "integer" : "not a JSON integer",
             json_is_integer(value) ? (long long)json_integer_value(value) : 0,
             expected);
}

static void check_bool(const char *where, const json_t *object,
                       const char *key, int expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_boolean(value) && json_is_true(value) == (expected != 0);
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s, API %s", where, key,
             !json_is_boolean(value) ? "not a JSON boolean"
             : json_is_true(value)   ? "true"
                                     : "false",
             expected ? "true" : "false");
}

static void check_string(const char *where, const json_t *object,
                         const char *key, const char *expected)
{
    const json_t *value = json_object_get(object, key);
    fields_compared++;
    int ok = json_is_string(value) && strcmp(json_string_value(value),
                                             expected) == 0;
    if (!ok)
        fields_differing++;
    th_check(ok, "%s: field %s is %s, API \"%s\"", where, key,
             json_is_string(value) ? json_string_value(value)
                                   : "not a JSON string",
             expected);
}

static void check_vec3(const char *where, const json_t *object,
                       const char *key, dr_vec3 expected)
{
    const json_t *value = json_object_get(object, key);
    if (!th_check(json_is_array(value) && json_array_size(value) == 3,
                  "%s: field %s is not an array of 3", where, key)) {
        fields_compared++;
        fields_differing++;
        return;
    }
    const double component[3] = {expected.x, expected.y, expected.z};
    for (size_t i = 0; i < 3; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s[%zu]", key, i);
        check_real_value(where, name, json_array_get(value, i),
                         component[i]);
    }
}

static void check_size(const char *where, const json_t *object, size_t size)
{
    th_check(json_object_size(object) == size,
             "%s: %zu fields, expected exactly %zu", where,
             json_object_size(object), size);
}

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

/* ---- bad command lines -------------------------------------------------- */

static int bad_cases, bad_cases_failed;

/* The words up to NULL make a command line that must exit 2, print nothing
 * on stdout and name `named` on stderr. */
static void bad(const char *named, ...)
{
    arglist a = {0};
    va_list ap;
    va_start(ap, named);
    for (const char *word = va_arg(ap, const char *); word;
         word = va_arg(ap, const char *))
        arg(&a, word);
    va_end(ap);
    char line[2048];
    describe(&a, line, sizeof line);
    run_result r = run_dropref(&a);
    int ok = th_check(r.exit_code == 2, "%s: exit %d, expected 2", line,
                      r.exit_code);
    ok &= th_check(r.out_length == 0, "%s: stdout not empty: %s", line, r.out);
    ok &= th_check(strstr(r.err, named) != NULL &&
                       strncmp(r.err, "dropref", 7) == 0 &&
                       r.err_length > 0 && r.err[r.err_length - 1] == '\n',
                   "%s: stderr does not name '%s' in a 'dropref...' line: %s",
                   line, named, r.err);
    bad_cases++;
    bad_cases_failed += !ok;
    release(&r);
}

#define F "optics", "fresnel"
#define L "optics", "lod"
#define LOD_OK "--radius", "1", "--width", "64", "--height", "64", "--sx", \
               "1", "--sy", "1", "--dp", "1"
#define E "optics", "entry", "--n", "1.33"
#define RV "optics", "refract-view", "--n", "1.33"

static void test_bad_arguments(void)
{
    /* Unknown commands, subcommands and options. */
    bad("'bogus'", "bogus", NULL);
    bad("'bogus'", "optics", "bogus", NULL);
    bad("subcommand", "optics", NULL);
    bad("command", NULL);
    bad("--foo", F, "--n", "1.5", "--cos", "0.5", "--foo", "1", NULL);
    bad("--N", F, "--N", "1.5", "--cos", "0.5", NULL);
    bad("'extra'", F, "--n", "1.5", "--cos", "0.5", "extra", NULL);
    bad("'-n'", F, "-n", "1.5", "--cos", "0.5", NULL);
    bad("--distance", "optics", "hemisphere", "--u", "0", "--v", "0",
        "--radius", "1", "--distance", "2", NULL);
    /* Missing options and values. */
    bad("--cos", F, "--n", "1.5", NULL);
    /* n < 1 once answered R = 1, T = 0 with "tir": false: refused, as for
     * the other droplet formulas. */
    bad("--n", F, "--n", "0.5", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "0.999999", "--cos", "1", "--from", "inside", NULL);
    bad("--n", F, "--cos", "0.5", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", NULL);
    bad("--n", F, "--n", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "", "--cos", "0.5", NULL);
    bad("--n", F, "--n=", "--cos", "0.5", NULL);
    bad("--distance", L, LOD_OK, NULL);
    bad("--radius", "optics", "lod", "--distance", "2", "--width", "64",
        "--height", "64", "--sx", "1", "--sy", "1", "--dp", "1", NULL);
    bad("--dp", "optics", "lod", "--radius", "1", "--ortho", "--width", "64",
        "--height", "64", "--sx", "1", "--sy", "1", NULL);
    bad("--light", E, "--normal", "0,0,1", NULL);
    bad("--normal", E, "--light", "0,0,1", NULL);
    bad("--v", "optics", "hemisphere", "--u", "0.5", "--radius", "1", NULL);
    /* Repeated options. */
    bad("--n", F, "--n", "1.5", "--n", "1.5", "--cos", "0.5", NULL);
    bad("--ortho", L, LOD_OK, "--ortho", "--ortho", NULL);
    bad("--cos", F, "--n", "1.5", "--cos=0.5", "--cos", "0.5", NULL);
    /* Not numbers. */
    bad("--n", F, "--n", "abc", "--cos", "0.5", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "0.5x", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "0.5 ", NULL);
    bad("--n", F, "--n", " 1.5", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "nan", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "inf", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "1e999", "--cos", "0.5", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "-nan", NULL);
    bad("--width", L, LOD_OK, "--distance", "2", "--width", "64", NULL);
    bad("--width", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "6.5", "--height", "64", "--sx", "1", "--sy", "1",
        "--dp", "1", NULL);
    bad("--height", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "64", "--height", "99999999999", "--sx", "1", "--sy",
        "1", "--dp", "1", NULL);
    bad("--cap", L, LOD_OK, "--distance", "2", "--cap", "x", NULL);
    bad("--iterations", E, "--light", "0,0,1", "--normal", "1,0,0",
        "--iterations", "fast", NULL);
    bad("--iterations", E, "--light", "0,0,1", "--normal", "1,0,0",
        "--iterations", "2.5", NULL);
    bad("--from", F, "--n", "1.5", "--cos", "0.5", "--from", "above", NULL);
    /* Outside the domain. */
    bad("--n", F, "--n", "0", "--cos", "0.5", NULL);
    bad("--n", F, "--n", "-1.5", "--cos", "0.5", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "1.5", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "-0.1", NULL);
    bad("--cos", F, "--n", "1.5", "--cos", "1.0000000000000002", NULL);
    bad("--n", "optics", "entry", "--n", "0.99", "--light", "0,0,1",
        "--normal", "1,0,0", NULL);
    bad("--n", "optics", "refract-view", "--n", "0.5", "--dir", "0,0,-1",
        "--normal", "0,0,1", NULL);
    bad("--radius", "optics", "hemisphere", "--u", "0.5", "--v", "0.5",
        "--radius", "0", NULL);
    bad("--radius", "optics", "hemisphere", "--u", "0.5", "--v", "0.5",
        "--radius", "-1", NULL);
    bad("--u", "optics", "hemisphere", "--u", "1.5", "--v", "0.5",
        "--radius", "1", NULL);
    bad("--v", "optics", "hemisphere", "--u", "0.5", "--v", "-1e-300",
        "--radius", "1", NULL);
    bad("--radius", "optics", "lod", "--radius", "0", "--distance", "2",
        "--width", "64", "--height", "64", "--sx", "1", "--sy", "1", "--dp",
        "1", NULL);
    bad("--width", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "0", "--height", "64", "--sx", "1", "--sy", "1", "--dp",
        "1", NULL);
    bad("--height", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "64", "--height", "-3", "--sx", "1", "--sy", "1", "--dp",
        "1", NULL);
    bad("--distance", L, LOD_OK, "--distance", "0", NULL);
    bad("--distance", L, LOD_OK, "--ortho", "--distance", "-1", NULL);
    bad("--sx", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "64", "--height", "64", "--sx", "0", "--sy", "1", "--dp",
        "1", NULL);
    bad("--dp", "optics", "lod", "--radius", "1", "--distance", "2",
        "--width", "64", "--height", "64", "--sx", "1", "--sy", "1", "--dp",
        "0", NULL);
    bad("--cap", L, LOD_OK, "--distance", "2", "--cap", "-1", NULL);
    bad("--iterations", E, "--light", "0,0,1", "--normal", "1,0,0",
        "--iterations", "-1", NULL);
    /* Vectors. */
    bad("--light", E, "--light", "0,0,0", "--normal", "1,0,0", NULL);
    bad("--normal", RV, "--dir", "0,0,-1", "--normal", "0,0,0", NULL);
    bad("--dir", RV, "--dir", "0,-0,0", "--normal", "0,0,1", NULL);
    bad("--light", E, "--light", "0,1", "--normal", "1,0,0", NULL);
    bad("--light", E, "--light", "0,0,1,0", "--normal", "1,0,0", NULL);
    bad("--light", E, "--light", "0,,1", "--normal", "1,0,0", NULL);
    bad("--light", E, "--light", "0,0,1,", "--normal", "1,0,0", NULL);
    bad("--light", E, "--light", "1", "--normal", "1,0,0", NULL);
    bad("--normal", E, "--light", "0,0,1", "--normal", "a,b,c", NULL);
    bad("--normal", E, "--light", "0,0,1", "--normal", "1,nan,0", NULL);
    bad("--normal", E, "--light", "0,0,1", "--normal", "1,0,inf", NULL);
    bad("--dir", RV, "--dir", "1e-200,0,0", "--normal", "0,0,1", NULL);
    bad("--dir", RV, "--dir", "1e200,0,0", "--normal", "0,0,1", NULL);
    /* The view ray must arrive at the front hit. */
    bad("--normal", RV, "--dir", "0,0,1", "--normal", "0,0,1", NULL);
    bad("--normal", RV, "--dir", "0.6,0,-0.8", "--normal", "1,0,0", NULL);
    /* Flags take no value. */
    bad("--ortho", L, LOD_OK, "--ortho=yes", NULL);
    printf("bad command lines: %d cases\n", bad_cases);
    th_measure_le("bad command lines not answered as documented",
                  bad_cases_failed, 0.0);
}

/* ---- help and version --------------------------------------------------- */

static run_result run_words(const char *const *words, size_t count)
{
    arglist a = {0};
    for (size_t i = 0; i < count; i++)
        arg(&a, words[i]);
    return run_dropref(&a);
}

static const char *const sub_names[] = {"fresnel", "lod", "hemisphere",
                                        "refract-view", "entry"};
static const char *const sub_options[][10] = {
    {"--n", "--cos", "--from", "outside", "inside", NULL},
    {"--radius", "--distance", "--width", "--height", "--sx", "--sy", "--dp",
     "--ortho", "--cap", NULL},
    {"--u", "--v", "--radius", NULL},
    {"--n", "--dir", "--normal", NULL},
    {"--n", "--light", "--normal", "--iterations", "exact", NULL},
};
static const char *const conventions[] = {"radians", "PROPAGATES",
                                          "OUTER normal", "unit sphere"};

/* Runs a help line: exit 0, nothing on stderr, and stdout containing each
 * word. */
static void help_case(const char *const *line, size_t count,
                      const char *const *words, size_t word_count)
{
    run_result r = run_words(line, count);
    char text[512] = "dropref";
    for (size_t i = 0; i < count; i++) {
        strncat(text, " ", sizeof text - strlen(text) - 1);
        strncat(text, line[i], sizeof text - strlen(text) - 1);
    }
    th_check(r.exit_code == 0 && r.err_length == 0 && r.out_length > 0,
             "%s: exit %d, stderr '%s', %zu bytes on stdout", text,
             r.exit_code, r.err, r.out_length);
    for (size_t i = 0; i < word_count; i++)
        if (words[i])
            th_check(strstr(r.out, words[i]) != NULL,
                     "%s: the help does not mention '%s'", text, words[i]);
    release(&r);
}

static void test_help_and_version(const char *version)
{
    const char *everything[16];
    size_t n = 0;
    everything[n++] = "optics";
    for (size_t i = 0; i < 5; i++)
        everything[n++] = sub_names[i];
    for (size_t i = 0; i < 4; i++)
        everything[n++] = conventions[i];
    const char *const top[][3] = {{"--help"}, {"-h"}, {"help"}};
    for (size_t i = 0; i < 3; i++)
        help_case(top[i], 1, everything, n);
    const char *const optics_lines[][2] = {{"optics", "--help"},
                                           {"help", "optics"},
                                           {"optics", "help"}};
    for (size_t i = 0; i < 3; i++)
        help_case(optics_lines[i], 2, everything, n);
    for (size_t s = 0; s < 5; s++) {
        const char *const line[] = {"optics", sub_names[s], "--help"};
        const char *const via_help[] = {"help", "optics", sub_names[s]};
        /* Help wins over a broken line. */
        const char *const broken[] = {"optics", sub_names[s], "--bogus",
                                      "x", "-h"};
        help_case(line, 3, sub_options[s], 10);
        help_case(line, 3, conventions, 4);
        help_case(via_help, 3, sub_options[s], 10);
        help_case(broken, 5, sub_options[s], 10);
    }

    const char *const version_line[] = {"--version"};
    run_result r = run_words(version_line, 1);
    char expected[256];
    snprintf(expected, sizeof expected, "dropref %s\n", version);
    th_check(r.exit_code == 0 && strcmp(r.out, expected) == 0 &&
                 r.err_length == 0,
             "--version: exit %d, printed '%s', expected '%s'", r.exit_code,
             r.out, expected);
    release(&r);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s PATH_TO_DROPREF VERSION\n", argv[0]);
        return EXIT_FAILURE;
    }
    dropref_path = argv[1];
    test_fresnel();
    test_lod();
    test_droplet_lod();
    test_hemisphere();
    test_refract_view();
    test_entry();
    printf("JSON fields compared with the C API: %d\n", fields_compared);
    th_measure_le("JSON fields not bitwise equal to the C API",
                  fields_differing, 0.0);
    th_check(fields_compared > 1000, "compared %d fields, expected > 1000",
             fields_compared);
    test_bad_arguments();
    test_help_and_version(argv[2]);
    return th_finish("test_cli_optics");
}
