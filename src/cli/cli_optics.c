/* cli_optics.c — `dropref optics SUB`: one formula of include/dropref/
 * dr_optics.h evaluated on the command line, printed as one JSON object.
 *
 * It exists so the analytic core can be checked by hand and from scripts
 * (other renderers, notebooks) without writing C. Every input is validated
 * here, at the boundary, because the kernels are total functions only on
 * their documented domain.
 */
#include <ctype.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "cli.h"
#include "cli_args.h"
#include "cli_json.h"
#include "dropref/dr_camera.h"
#include "dropref/dr_optics.h"
#include "dropref/dr_scene.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

typedef struct optics_subcommand {
    const char *name;
    const char *usage;   /* the options line after "dropref optics NAME" */
    const char *summary; /* one line */
    const cli_option *options;
    size_t option_count;
    const char *output; /* help text describing the JSON fields */
    /* Reads the options and fills `result`. Returns a CLI_EXIT_* code and,
     * unless it is CLI_EXIT_OK, a message in *err. */
    int (*run)(const cli_args *args, json_t *result, dr_error *err);
} optics_subcommand;

/* Getter failures are the user's: exit 2. */
#define READ(call)                                                           \
    do {                                                                     \
        if ((call) != DR_OK)                                                 \
            return CLI_EXIT_USAGE;                                           \
    } while (0)

/* Output failures are ours: exit 1. */
static int finish(dr_status status)
{
    return status == DR_OK ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
}

/* ---- fresnel ----------------------------------------------------------- */

static const cli_option fresnel_options[] = {
    {"--n", CLI_OPTION_VALUE, "N",
     "relative refractive index, liquid over medium;\n"
     ">= 1 (required), as for every droplet formula: light\n"
     "inside the liquid is --from inside"},
    {"--cos", CLI_OPTION_VALUE, "C",
     "cosine of the incidence angle, in [0, 1] (required);\n"
     "1 = normal incidence, 0 = grazing"},
    {"--from", CLI_OPTION_VALUE, "SIDE",
     "outside (default): the ray arrives from the\n"
     "surrounding medium; inside: it arrives from the liquid\n"
     "(total internal reflection when n > 1 and the angle\n"
     "passes the critical one)"},
};

static int run_fresnel(const cli_args *args, json_t *result, dr_error *err)
{
    static const char *const sides[] = {"outside", "inside"};
    double n = 0.0, cos_i = 0.0;
    int side = 0;
    /* n < 1 from outside is total reflection reported as "tir": false by
     * dr_fresnel_unpolarized (its flag means reflection inside the liquid):
     * the droplet formulas take n >= 1, and so does this one. */
    READ(cli_args_real(args, "--n", CLI_AT_LEAST_1, &n, err));
    READ(cli_args_real(args, "--cos", CLI_UNIT_RANGE, &cos_i, err));
    READ(cli_args_choice(args, "--from", sides, COUNT(sides), 0, &side, err));

    dr_fresnel f = dr_fresnel_unpolarized(
        n, cos_i, side == 1 ? DR_FROM_INSIDE : DR_FROM_OUTSIDE);
    dr_status st = DR_OK;
    st = cli_json_put_real(result, "Rs", f.rs, st, err);
    st = cli_json_put_real(result, "Rp", f.rp, st, err);
    st = cli_json_put_real(result, "R", f.r, st, err);
    st = cli_json_put_real(result, "T", f.t, st, err);
    st = cli_json_put_real(result, "cos_t", f.cos_t, st, err);
    st = cli_json_put_bool(result, "tir", f.tir, st, err);
    return finish(st);
}

/* ---- lod --------------------------------------------------------------- */

static const cli_option lod_options[] = {
    {"--radius", CLI_OPTION_VALUE, "R",
     "sphere radius, world units; > 0 (required)"},
    {"--distance", CLI_OPTION_VALUE, "D",
     "eye to sphere centre, world units; > 0 (required unless\n"
     "--ortho; ignored with --ortho)"},
    {"--width", CLI_OPTION_VALUE, "W", "image width, pixels; integer > 0 (required)"},
    {"--height", CLI_OPTION_VALUE, "H",
     "image height, pixels; integer > 0 (required)"},
    {"--sx", CLI_OPTION_VALUE, "SX",
     "projection matrix entry P[0][0]; > 0 (required)"},
    {"--sy", CLI_OPTION_VALUE, "SY",
     "projection matrix entry P[1][1]; > 0 (required)"},
    {"--dp", CLI_OPTION_VALUE, "DP",
     "allowed silhouette error, pixels; > 0 (required)"},
    {"--ortho", CLI_OPTION_FLAG, NULL,
     "orthographic projection: no perspective divide (d = 1)"},
    {"--cap", CLI_OPTION_VALUE, "LEVEL",
     "tessellation level cap (GL_MAX_TESS_GEN_LEVEL, 64 on\n"
     "llvmpipe); integer >= 0, 0 = no cap (default)"},
};

static int run_lod(const cli_args *args, json_t *result, dr_error *err)
{
    dr_lod_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.ortho = cli_args_given(args, "--ortho");
    READ(cli_args_real(args, "--radius", CLI_POSITIVE, &desc.radius, err));
    /* With --ortho the API ignores the distance; d = 1 is what it uses. */
    desc.distance = 1.0;
    if (!desc.ortho || cli_args_given(args, "--distance"))
        READ(cli_args_real(args, "--distance", CLI_POSITIVE, &desc.distance,
                           err));
    READ(cli_args_int(args, "--width", 1, INT_MAX, &desc.width, err));
    READ(cli_args_int(args, "--height", 1, INT_MAX, &desc.height, err));
    READ(cli_args_real(args, "--sx", CLI_POSITIVE, &desc.sx, err));
    READ(cli_args_real(args, "--sy", CLI_POSITIVE, &desc.sy, err));
    READ(cli_args_real(args, "--dp", CLI_POSITIVE, &desc.dp, err));
    READ(cli_args_int_or(args, "--cap", 0, INT_MAX, 0, &desc.cap, err));

    dr_lod lod;
    /* Every field was checked above; a refusal here is still the input's. */
    READ(dr_lod_compute(&desc, &lod, err));
    dr_status st = DR_OK;
    st = cli_json_put_real(result, "alpha", lod.alpha, st, err);
    st = cli_json_put_int(result, "sectors", lod.sectors, st, err);
    st = cli_json_put_bool(result, "bound_holds", lod.bound_holds, st, err);
    st = cli_json_put_bool(result, "below_tolerance", lod.below_tolerance, st,
                           err);
    st = cli_json_put_int(result, "paper_level", lod.paper_level, st, err);
    st = cli_json_put_int(result, "edge_level", lod.edge_level, st, err);
    st = cli_json_put_int(result, "level", lod.level, st, err);
    return finish(st);
}

/* ---- hemisphere -------------------------------------------------------- */

static const cli_option hemisphere_options[] = {
    {"--u", CLI_OPTION_VALUE, "U",
     "tessellation coordinate u, in [0, 1] (required)"},
    {"--v", CLI_OPTION_VALUE, "V",
     "tessellation coordinate v, in [0, 1] (required)"},
    {"--radius", CLI_OPTION_VALUE, "R",
     "sphere radius, world units; > 0 (required)"},
};

static int run_hemisphere(const cli_args *args, json_t *result, dr_error *err)
{
    double u = 0.0, v = 0.0, radius = 0.0;
    READ(cli_args_real(args, "--u", CLI_UNIT_RANGE, &u, err));
    READ(cli_args_real(args, "--v", CLI_UNIT_RANGE, &v, err));
    READ(cli_args_real(args, "--radius", CLI_POSITIVE, &radius, err));

    dr_vec3 offset = dr_hemisphere_offset(u, v, radius);
    dr_status st = DR_OK;
    st = cli_json_put_real(result, "x", offset.x, st, err);
    st = cli_json_put_real(result, "y", offset.y, st, err);
    st = cli_json_put_real(result, "z", offset.z, st, err);
    return finish(st);
}

/* ---- refract-view ------------------------------------------------------ */

static const cli_option refract_view_options[] = {
    {"--n", CLI_OPTION_VALUE, "N",
     "relative refractive index, liquid over medium;\n"
     ">= 1 (required)"},
    {"--dir", CLI_OPTION_VALUE, "X,Y,Z",
     "view direction: where the view ray propagates,\n"
     "eye -> scene; normalised by dropref (required)"},
    {"--normal", CLI_OPTION_VALUE, "X,Y,Z",
     "outer normal at the front hit, facing the eye:\n"
     "dot(dir, normal) <= 0; normalised by dropref (required)"},
};

static double dot3(dr_vec3 a, dr_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static int run_refract_view(const cli_args *args, json_t *result,
                            dr_error *err)
{
    double n = 0.0;
    dr_vec3 dir, normal;
    READ(cli_args_real(args, "--n", CLI_AT_LEAST_1, &n, err));
    READ(cli_args_direction(args, "--dir", &dir, err));
    READ(cli_args_direction(args, "--normal", &normal, err));
    double facing = dot3(dir, normal);
    if (facing > 0.0) {
        dr_error_set(err, DR_ERR_INVALID,
                     "--dir, --normal: the view ray leaves the surface "
                     "(dot(dir, normal) = %.17g > 0); --normal must be the "
                     "outer normal at the front hit, facing the eye",
                     facing);
        return CLI_EXIT_USAGE;
    }

    dr_view_chord chord = dr_view_refract(n, dir, normal);
    dr_status st = DR_OK;
    st = cli_json_put_real(result, "cos_i", chord.cos_i, st, err);
    st = cli_json_put_real(result, "cos_t", chord.cos_t, st, err);
    st = cli_json_put_real(result, "chord", chord.chord, st, err);
    st = cli_json_put_vec3(result, "inside_dir", chord.inside_dir, st, err);
    st = cli_json_put_vec3(result, "exit_normal", chord.exit_normal, st, err);
    st = cli_json_put_vec3(result, "exit_dir", chord.exit_dir, st, err);
    return finish(st);
}

/* ---- entry ------------------------------------------------------------- */

static const cli_option entry_options[] = {
    {"--n", CLI_OPTION_VALUE, "N",
     "relative refractive index, liquid over medium;\n"
     ">= 1 (required)"},
    {"--light", CLI_OPTION_VALUE, "X,Y,Z",
     "light direction: where the light propagates,\n"
     "light -> scene; normalised by dropref (required)"},
    {"--normal", CLI_OPTION_VALUE, "X,Y,Z",
     "outer normal of the shaded point of the sphere;\n"
     "normalised by dropref (required)"},
    {"--iterations", CLI_OPTION_VALUE, "K",
     "safeguarded Newton steps per root after the initial\n"
     "guess: an integer >= 0, or exact (default): refine\n"
     "until the bracket collapses"},
};

static const char *lit_name(dr_lit lit)
{
    switch (lit) {
    case DR_LIT_DIRECT: return "direct";
    case DR_LIT_REFRACTED: return "refracted";
    case DR_LIT_NONE: return "none";
    }
    return "unknown"; /* defensive: a value outside the enum */
}

static dr_status put_path(json_t *paths, const dr_entry_path *path,
                          dr_status st, dr_error *err)
{
    if (st != DR_OK)
        return st;
    json_t *object = json_object();
    if (!object)
        return cli_json_append_new(paths, NULL, st, err);
    st = cli_json_put_real(object, "t", path->t, st, err);
    st = cli_json_put_real(object, "phi", path->phi, st, err);
    st = cli_json_put_real(object, "beta", path->beta, st, err);
    st = cli_json_put_vec3(object, "entry_normal", path->entry_normal, st, err);
    st = cli_json_put_vec3(object, "chord_dir", path->chord_dir, st, err);
    st = cli_json_put_real(object, "length", path->length, st, err);
    st = cli_json_put_real(object, "T", path->transmission, st, err);
    st = cli_json_put_int(object, "side", path->side, st, err);
    st = cli_json_put_int(object, "iterations", path->iterations, st, err);
    st = cli_json_put_real(object, "residual", path->residual, st, err);
    return cli_json_append_new(paths, object, st, err);
}

static int run_entry(const cli_args *args, json_t *result, dr_error *err)
{
    double n = 0.0;
    dr_vec3 light, normal;
    int iterations = DR_ENTRY_EXACT;
    READ(cli_args_real(args, "--n", CLI_AT_LEAST_1, &n, err));
    READ(cli_args_direction(args, "--light", &light, err));
    READ(cli_args_direction(args, "--normal", &normal, err));
    const char *text = cli_args_text(args, "--iterations");
    if (text && strcmp(text, "exact") != 0 &&
        cli_args_int_or(args, "--iterations", 0, INT_MAX, DR_ENTRY_EXACT,
                        &iterations, err) != DR_OK) {
        dr_error_set(err, DR_ERR_INVALID,
                     "--iterations: expected an integer >= 0 or 'exact', "
                     "got '%s'",
                     text);
        return CLI_EXIT_USAGE;
    }

    dr_entry_result solve = dr_entry_solve(n, light, normal, iterations);
    int count = solve.count;
    if (count < 0 || count > DR_ENTRY_MAX_PATHS) {
        dr_error_set(err, DR_ERR_INVALID,
                     "internal error: the entry solve returned %d paths",
                     count);
        return CLI_EXIT_FAILURE;
    }
    dr_status st = DR_OK;
    st = cli_json_put_string(result, "lit", lit_name(solve.lit), st, err);
    json_t *paths = json_array();
    for (int i = 0; i < count && paths; i++)
        st = put_path(paths, &solve.paths[i], st, err);
    st = cli_json_put_new(result, "paths", paths, st, err);
    return finish(st);
}

/* ---- droplet-lod ---------------------------------------------------------- */

static const cli_option droplet_lod_options[] = {
    {"--scene", CLI_OPTION_VALUE, "SCENE.json", "a dropref-scene/1 file (required)"},
    {"--droplet", CLI_OPTION_VALUE, "I",
     "index of the droplet in the scene's droplet list;\n"
     "integer >= 0 (required)"},
    {"--cap", CLI_OPTION_VALUE, "LEVEL",
     "tessellation level cap (GL_MAX_TESS_GEN_LEVEL, 64 on\n"
     "llvmpipe); integer >= 0, 0 = no cap (default)"},
};

/* The LOD of one droplet of a scene as the GL path's TCS computes it: the
 * scene's camera and Δp (render.lod_dp), dr_droplet_lod. */
static int run_droplet_lod(const cli_args *args, json_t *result, dr_error *err)
{
    const char *path = cli_args_text(args, "--scene");
    if (!path)
        return dr_error_set(err, DR_ERR_INVALID, "--scene: required"), CLI_EXIT_USAGE;
    int index = 0, cap = 0;
    READ(cli_args_int(args, "--droplet", 0, INT_MAX, &index, err));
    READ(cli_args_int_or(args, "--cap", 0, INT_MAX, 0, &cap, err));
    dr_scene *scene = NULL;
    if (dr_scene_load(path, NULL, &scene, err) != DR_OK)
        return CLI_EXIT_FAILURE;
    const dr_scene_data *s = dr_scene_get(scene);
    if ((size_t)index >= s->droplet_count) {
        dr_error_set(err, DR_ERR_INVALID, "--droplet: %d is not a droplet of %s (it has %zu)",
                     index, path, s->droplet_count);
        dr_scene_destroy(scene);
        return CLI_EXIT_USAGE;
    }
    dr_lod lod;
    dr_status st = dr_droplet_lod(&s->camera, &s->droplets[index], s->render.lod_dp, cap, &lod,
                                  err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s: droplet %d", path, index);
        dr_scene_destroy(scene);
        return CLI_EXIT_FAILURE;
    }
    st = cli_json_put_real(result, "dp", s->render.lod_dp, st, err);
    st = cli_json_put_real(result, "alpha", lod.alpha, st, err);
    st = cli_json_put_int(result, "sectors", lod.sectors, st, err);
    st = cli_json_put_bool(result, "bound_holds", lod.bound_holds, st, err);
    st = cli_json_put_bool(result, "below_tolerance", lod.below_tolerance, st, err);
    st = cli_json_put_int(result, "paper_level", lod.paper_level, st, err);
    st = cli_json_put_int(result, "edge_level", lod.edge_level, st, err);
    st = cli_json_put_int(result, "level", lod.level, st, err);
    dr_scene_destroy(scene);
    return finish(st);
}

/* ---- the table and the command ------------------------------------------ */

static const optics_subcommand subcommands[] = {
    {"fresnel", "--n N --cos C [--from outside|inside]",
     "unpolarised Fresnel reflectance and transmittance",
     fresnel_options, COUNT(fresnel_options),
     "  Rs, Rp   s- and p-polarised reflectances\n"
     "  R        (Rs + Rp) / 2\n"
     "  T        unpolarised transmittance (from the transmission\n"
     "           amplitudes, so R + T = 1 is a check)\n"
     "  cos_t    cosine of the transmission angle; 0 on total reflection\n"
     "  tir      boolean: total internal reflection (R = 1, T = 0)\n",
     run_fresnel},
    {"lod",
     "--radius R --distance D --width W --height H\n"
     "      --sx SX --sy SY --dp DP [--ortho] [--cap LEVEL]",
     "LOD sector formula: sectors and tessellation levels",
     lod_options, COUNT(lod_options),
     "  alpha            largest sector angle keeping the error <= DP,\n"
     "                   radians, in (0, 2 pi]\n"
     "  sectors          integer N = ceil(2 pi / alpha)\n"
     "  bound_holds      boolean: edge_level <= cap (true without a cap)\n"
     "  below_tolerance  boolean: the projected diameter is <= DP (the\n"
     "                   arccos argument was clamped); may be culled\n"
     "  paper_level      integer: the paper's edge level ceil(N / 4)\n"
     "  edge_level       integer: the quad edge level whose outer ring keeps\n"
     "                   the error <= DP\n"
     "  level            integer: edge_level clamped to the cap\n",
     run_lod},
    {"droplet-lod", "--scene SCENE.json --droplet I [--cap LEVEL]",
     "droplet LOD level: one droplet of a scene seen by its camera",
     droplet_lod_options, COUNT(droplet_lod_options),
     "  dp               the scene's render.lod_dp\n"
     "  alpha, sectors, bound_holds, below_tolerance, paper_level,\n"
     "  edge_level, level  as 'dropref optics lod' gives them for the\n"
     "                   droplet's radius, its distance from the eye (1 for\n"
     "                   an orthographic camera) and the camera's image size\n"
     "                   and projection: what the GL path's tessellation\n"
     "                   control shader emits for it\n",
     run_droplet_lod},
    {"hemisphere", "--u U --v V --radius R",
     "hemisphere parametrisation: (u, v) -> vertex offset",
     hemisphere_options, COUNT(hemisphere_options),
     "  x, y, z  offset from the sphere centre in the hemisphere frame,\n"
     "           world units: z along the pole (toward the viewer),\n"
     "           z >= 0, |(x, y, z)| = R\n",
     run_hemisphere},
    {"refract-view", "--n N --dir X,Y,Z --normal X,Y,Z",
     "the view ray's chord through the unit sphere",
     refract_view_options, COUNT(refract_view_options),
     "  cos_i        cosine of the incidence angle at the front hit\n"
     "  cos_t        cosine of the refraction angle\n"
     "  chord        chord length on the unit sphere, 2 cos_t (scale by R)\n"
     "  inside_dir   [x, y, z] refracted direction inside the sphere\n"
     "  exit_normal  [x, y, z] outer normal at the back point\n"
     "  exit_dir     [x, y, z] direction after leaving through the back\n"
     "               point (the chord never totally reflects)\n",
     run_refract_view},
    {"entry", "--n N --light X,Y,Z --normal X,Y,Z [--iterations K]",
     "refracted paths of directional light to a point",
     entry_options, COUNT(entry_options),
     "  lit    \"direct\" when dot(light, normal) < 0; otherwise \"refracted\"\n"
     "         when at least one refracted path reaches the point, else\n"
     "         \"none\"\n"
     "  paths  array, sorted by t, of the refracted paths (empty unless\n"
     "         lit is \"refracted\"), each an object:\n"
     "    t             sin(beta), the root of the entry quartic\n"
     "    phi           incidence angle at the entry point, radians\n"
     "    beta          refraction angle at the entry point, radians\n"
     "    entry_normal  [x, y, z] outer normal at the entry point\n"
     "    chord_dir     [x, y, z] unit direction inside, entry -> point\n"
     "    length        internal path length on the unit sphere, 2 cos(beta)\n"
     "    T             Fresnel transmission of the path (one crossing)\n"
     "    side          integer +1: entry on the point's side of the light\n"
     "                  axis, -1: the opposite side\n"
     "    iterations    integer: refinement steps spent\n"
     "    residual      sin(2 beta - phi) -/+ cos(xi) at the returned t\n",
     run_entry},
};

static const optics_subcommand *find_subcommand(const char *name)
{
    for (size_t i = 0; i < COUNT(subcommands); i++)
        if (strcmp(subcommands[i].name, name) == 0)
            return &subcommands[i];
    return NULL;
}

void cli_optics_print_overview(FILE *out)
{
    for (size_t i = 0; i < COUNT(subcommands); i++)
        fprintf(out, "    optics %-14s %s\n", subcommands[i].name,
                subcommands[i].summary);
}

static void print_subcommand_names(FILE *out)
{
    for (size_t i = 0; i < COUNT(subcommands); i++)
        fprintf(out, "%s%s", i ? ", " : "", subcommands[i].name);
}

static void print_optics_help(FILE *out)
{
    fputs("Usage: dropref optics SUB [--key value ...]\n"
          "       dropref optics SUB --help\n"
          "\n"
          "Evaluates one formula of the droplet method (dr_optics.h) and\n"
          "prints the result as one JSON object on one line.\n"
          "\n"
          "Subcommands:\n",
          out);
    for (size_t i = 0; i < COUNT(subcommands); i++)
        fprintf(out, "  %-14s %s\n", subcommands[i].name,
                subcommands[i].summary);
    fputs("\n", out);
    for (size_t i = 0; i < COUNT(subcommands); i++)
        fprintf(out, "  dropref optics %s %s\n", subcommands[i].name,
                subcommands[i].usage);
    fputs("\n", out);
    cli_print_conventions(out);
}

static void print_subcommand_help(FILE *out, const optics_subcommand *sub)
{
    /* The summary is a phrase in the tables; here it opens a sentence. */
    fprintf(out, "Usage: dropref optics %s %s\n\n%c%s.\n\nOptions:\n",
            sub->name, sub->usage, toupper((unsigned char)sub->summary[0]),
            sub->summary + 1);
    cli_args_print_help(out, sub->options, sub->option_count);
    static const cli_option help_option = {"--help", CLI_OPTION_FLAG, NULL,
                                           "print this help and exit"};
    cli_args_print_help(out, &help_option, 1);
    fprintf(out, "\nOutput: one JSON object on one line:\n%s\n",
            sub->output);
    cli_print_conventions(out);
}

int cli_optics_run(int argc, char **argv)
{
    if (argc < 2) {
        fputs("dropref optics: missing subcommand (one of ", stderr);
        print_subcommand_names(stderr);
        fputs("; see 'dropref optics --help')\n", stderr);
        return CLI_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
        strcmp(name, "help") == 0) {
        /* "dropref optics help SUB" reads as "dropref optics SUB --help". */
        if (argc >= 3 && strcmp(name, "help") == 0 && find_subcommand(argv[2])) {
            print_subcommand_help(stdout, find_subcommand(argv[2]));
            return CLI_EXIT_OK;
        }
        print_optics_help(stdout);
        return CLI_EXIT_OK;
    }
    const optics_subcommand *sub = find_subcommand(name);
    if (!sub) {
        fprintf(stderr, "dropref optics: unknown subcommand '%s' (one of ",
                name);
        print_subcommand_names(stderr);
        fputs(")\n", stderr);
        return CLI_EXIT_USAGE;
    }

    int option_argc = argc - 2;
    char **option_argv = argv + 2;
    if (cli_args_wants_help(option_argc, option_argv)) {
        print_subcommand_help(stdout, sub);
        return CLI_EXIT_OK;
    }

    dr_error err;
    dr_error_clear(&err);
    cli_args args;
    if (cli_args_parse(&args, sub->options, sub->option_count, option_argc,
                       option_argv, &err) != DR_OK) {
        fprintf(stderr, "dropref optics %s: %s (see 'dropref optics %s --help')\n",
                sub->name, err.message, sub->name);
        return CLI_EXIT_USAGE;
    }
    json_t *result = json_object();
    if (!result) {
        fprintf(stderr, "dropref optics %s: out of memory\n", sub->name);
        return CLI_EXIT_FAILURE;
    }
    int code = sub->run(&args, result, &err);
    if (code == CLI_EXIT_OK && cli_json_print(result, stdout, &err) != DR_OK)
        code = CLI_EXIT_FAILURE;
    json_decref(result);
    if (code != CLI_EXIT_OK)
        fprintf(stderr, "dropref optics %s: %s\n", sub->name, err.message);
    return code;
}
