/* main.c — the `dropref` command: dispatches the first word to a command.
 *
 * Adding a command: write cli_NAME.c with a run and an overview function,
 * declare them in cli.h, add a row to `commands` below and the file to
 * src/cli/meson.build.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_signals.h"

#define COUNT(array) (sizeof(array) / sizeof((array)[0]))

static const cli_command commands[] = {
    {"optics", "evaluate one formula of the droplet method, print JSON",
     cli_optics_run, cli_optics_print_overview},
    {"render", "render a scene (or the demo) to a layered OpenEXR",
     cli_render_run, cli_render_print_overview},
    {"backends", "list the backends, what each can do and its options",
     cli_backends_run, cli_backends_print_overview},
    {"compare", "compare a layered EXR with a reference, per layer and mask",
     cli_compare_run, cli_compare_print_overview},
    {"validate", "render a suite with two backends and compare them",
     cli_validate_run, cli_validate_print_overview},
    {"extract", "turn a VoF field (OpenFOAM case, VTK file) into droplets",
     cli_extract_run, cli_extract_print_overview},
};

void cli_print_conventions(FILE *out)
{
    fputs(
        "Conventions:\n"
        "  - Angles are in radians; a cosine C of incidence is that of the\n"
        "    angle between the ray and the normal.\n"
        "  - n is the relative refractive index, liquid over the surrounding\n"
        "    medium (water in air: 1.33).\n"
        "  - A light direction is the direction the light PROPAGATES (from the\n"
        "    light into the scene); a view direction is the direction the view\n"
        "    ray propagates (from the eye into the scene).\n"
        "  - A normal is the OUTER normal of the sphere at that point.\n"
        "  - Vectors are written X,Y,Z (three numbers, commas, no blanks) in\n"
        "    any right-handed orthonormal frame; dropref normalises directions\n"
        "    and normals (each component divided by sqrt(x*x + y*y + z*z)).\n"
        "  - Sphere-local results (chords, path lengths, entry normals) are\n"
        "    for the unit sphere: scale lengths by the radius R.\n"
        "  - Output is one JSON object on one line on stdout. Reals have 17\n"
        "    significant digits, so they read back as the exact double;\n"
        "    counts are JSON integers, yes/no answers JSON booleans.\n"
        "  - Exit status: 0 done; 1 failed while working; 2 bad command line\n"
        "    (unknown, missing, repeated or malformed option, value outside\n"
        "    its domain): a message naming the option on stderr, nothing on\n"
        "    stdout.\n",
        out);
}

static void print_help(FILE *out)
{
    fputs("Usage: dropref COMMAND [SUB] [--key value ...]\n"
          "       dropref COMMAND --help\n"
          "       dropref help [COMMAND [SUB]]\n"
          "       dropref --version\n"
          "\n"
          "dropref is a double-precision reference renderer for liquid\n"
          "droplets drawn as spheres.\n"
          "\n"
          "Commands:\n",
          out);
    for (size_t i = 0; i < COUNT(commands); i++) {
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
        commands[i].print_overview(out);
    }
    fputs("\n", out);
    cli_print_conventions(out);
}

static const cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < COUNT(commands); i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static int unknown_command(const char *name)
{
    fprintf(stderr, "dropref: unknown command '%s' (one of", name);
    for (size_t i = 0; i < COUNT(commands); i++)
        fprintf(stderr, "%s %s", i ? "," : "", commands[i].name);
    fputs("; see 'dropref --help')\n", stderr);
    return CLI_EXIT_USAGE;
}

/* "dropref help CMD [SUB]" is "dropref CMD [SUB] --help". */
static int run_help(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stdout);
        return CLI_EXIT_OK;
    }
    const cli_command *command = find_command(argv[1]);
    if (!command)
        return unknown_command(argv[1]);
    char help_word[] = "--help";
    char *forwarded[4] = {argv[1], help_word, NULL, NULL};
    int forwarded_count = 2;
    if (argc >= 3) {
        forwarded[1] = argv[2];
        forwarded[2] = help_word;
        forwarded_count = 3;
    }
    return command->run(forwarded_count, forwarded);
}

int main(int argc, char **argv)
{
    cli_signals_install();
    if (argc < 2) {
        fputs("dropref: missing command (see 'dropref --help')\n", stderr);
        return CLI_EXIT_USAGE;
    }
    const char *word = argv[1];
    if (strcmp(word, "--help") == 0 || strcmp(word, "-h") == 0) {
        print_help(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(word, "help") == 0)
        return run_help(argc - 1, argv + 1);
    if (strcmp(word, "--version") == 0) {
        printf("dropref %s\n", DROPREF_VERSION);
        return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
    }
    const cli_command *command = find_command(word);
    if (!command)
        return unknown_command(word);
    return command->run(argc - 1, argv + 1);
}
