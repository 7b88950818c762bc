/* cli.h — what the `dropref` command's parts share.
 *
 * main.c dispatches on the first word through a table of cli_command; each
 * command lives in its own file (cli_optics.c, ...) and exposes exactly the
 * two functions its table row names.
 *
 * Exit codes are the same for every command.
 */
#ifndef DROPREF_CLI_H
#define DROPREF_CLI_H

#include <stdio.h>

enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_FAILURE = 1, /* the work itself failed (output, internal error) */
    CLI_EXIT_USAGE = 2    /* bad command line: nothing was done */
};

/* One row of the top-level dispatch table. */
typedef struct cli_command {
    const char *name;    /* the first word after `dropref` */
    const char *summary; /* one line for `dropref --help` */
    /* Runs the command. argv[0] is the command's own name; argv[argc] is
     * NULL. Returns a CLI_EXIT_* code. */
    int (*run)(int argc, char **argv);
    /* Prints the indented lines `dropref --help` shows under the command
     * (its subcommands, or its usage). */
    void (*print_overview)(FILE *out);
} cli_command;

/* The conventions every command follows, printed by the help texts. */
void cli_print_conventions(FILE *out);

/* `dropref optics SUB ...` (cli_optics.c). */
int cli_optics_run(int argc, char **argv);
void cli_optics_print_overview(FILE *out);

/* `dropref render SCENE.json -o OUT.exr ...` (cli_render.c). */
int cli_render_run(int argc, char **argv);
void cli_render_print_overview(FILE *out);

/* `dropref backends [--json]` (cli_backends.c). */
int cli_backends_run(int argc, char **argv);
void cli_backends_print_overview(FILE *out);

/* `dropref compare A.exr B.exr ...` (cli_compare.c). */
int cli_compare_run(int argc, char **argv);
void cli_compare_print_overview(FILE *out);

/* `dropref validate SUITE.json` (cli_validate.c). */
int cli_validate_run(int argc, char **argv);
void cli_validate_print_overview(FILE *out);

/* `dropref extract INPUT -o OUT.csv|OUT.f32` (cli_extract.c). */
int cli_extract_run(int argc, char **argv);
void cli_extract_print_overview(FILE *out);

#endif
