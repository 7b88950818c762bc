/* test_cli_optics_usage.c — `dropref optics` answers bad command lines and
 * asks for help as documented: a bad command line (unknown command,
 * subcommand or option, a missing, malformed or out-of-domain value, a zero
 * vector, a value given to a flag) exits 2 with a message naming the
 * argument on stderr and nothing on stdout; every help line (--help, -h,
 * help, per subcommand, help winning over a broken line) exits 0 naming the
 * subcommands, options and conventions; --version prints the version.
 *
 * Usage: test_cli_optics_usage PATH_TO_DROPREF VERSION
 */
#include "cli_optics_run.h"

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
    test_bad_arguments();
    test_help_and_version(argv[2]);
    return th_finish("test_cli_optics_usage");
}
