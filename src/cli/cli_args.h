/* cli_args.h — `--key value` command lines with typed, validated getters.
 *
 * A command declares its options in a table of cli_option, parses argv once
 * with cli_args_parse (which rejects unknown, repeated and value-less
 * options), then reads each option through a getter that converts the text,
 * checks it against the option's domain and, on failure, fills a dr_error
 * whose message starts with the option's name and quotes the offending text:
 *
 *     --cos: expected a number in [0, 1], got '1.5'
 *
 * The caller prefixes the command ("dropref optics fresnel: ") and exits
 * with CLI_EXIT_USAGE. Numbers are parsed with strtod (decimal or C99 hex),
 * rejecting empty text, surrounding blanks, trailing characters, NaN and
 * infinities; integers are decimal only.
 */
#ifndef DROPREF_CLI_ARGS_H
#define DROPREF_CLI_ARGS_H

#include <stddef.h>
#include <stdio.h>

#include "dropref/dr_error.h"
#include "dropref/dr_types.h"

typedef enum cli_option_kind {
    CLI_OPTION_VALUE, /* --name VALUE (or --name=VALUE) */
    CLI_OPTION_FLAG   /* --name, no value */
} cli_option_kind;

typedef struct cli_option {
    const char *name;       /* with the dashes: "--cos" */
    cli_option_kind kind;
    const char *value_name; /* shown in help: "C"; NULL for a flag */
    const char *help;       /* one line or more, '\n'-separated, no final '\n' */
} cli_option;

enum { CLI_MAX_OPTIONS = 64 };

typedef struct cli_args {
    const cli_option *options;
    size_t option_count;
    const char *value[CLI_MAX_OPTIONS]; /* NULL while absent; "" for a flag */
} cli_args;

/* A set of reals: [lo, hi] with each end open or closed; ±HUGE_VAL for no
 * bound. Named constants below cover the usual domains. */
typedef struct cli_interval {
    double lo, hi;
    int lo_open, hi_open;
} cli_interval;

extern const cli_interval CLI_ANY_REAL;    /* any finite number */
extern const cli_interval CLI_POSITIVE;    /* (0, ∞) */
extern const cli_interval CLI_AT_LEAST_1;  /* [1, ∞) */
extern const cli_interval CLI_UNIT_RANGE;  /* [0, 1] */

/* Does argv (after the command words) ask for help: "--help" or "-h" in an
 * option position? Help wins over every other problem on the line. */
int cli_args_wants_help(int argc, char **argv);

/* Parses argv[0..argc) against the table. Fails with DR_ERR_INVALID on an
 * argument that is not an option, an unknown option, a repeated option, a
 * value option without a value (end of line, or the next word starts with
 * "--") and a flag given a value with "="; an unknown option's message
 * names the nearest known one when a typo is plausible. */
dr_status cli_args_parse(cli_args *args, const cli_option *options,
                         size_t option_count, int argc, char **argv,
                         dr_error *err);

/* Whether the option appeared. */
int cli_args_given(const cli_args *args, const char *name);

/* The raw text of a value option, NULL when absent. */
const char *cli_args_text(const cli_args *args, const char *name);

/* A required real within `domain`. */
dr_status cli_args_real(const cli_args *args, const char *name,
                        cli_interval domain, double *out, dr_error *err);

/* A required integer in [lo, hi]. */
dr_status cli_args_int(const cli_args *args, const char *name, long lo,
                       long hi, int *out, dr_error *err);

/* An optional integer in [lo, hi]; *out = fallback when absent. */
dr_status cli_args_int_or(const cli_args *args, const char *name, long lo,
                          long hi, int fallback, int *out, dr_error *err);

/* A required vector "x,y,z": exactly three finite numbers. */
dr_status cli_args_vec3(const cli_args *args, const char *name, dr_vec3 *out,
                        dr_error *err);

/* A required direction "x,y,z", normalised: each component divided by
 * sqrt(x*x + y*y + z*z). Rejects a zero vector and one whose squared length
 * underflows to 0 or overflows. */
dr_status cli_args_direction(const cli_args *args, const char *name,
                             dr_vec3 *out, dr_error *err);

/* An optional choice among `count` words; *out = its index, or fallback when
 * the option is absent. */
dr_status cli_args_choice(const cli_args *args, const char *name,
                          const char *const *words, size_t count, int fallback,
                          int *out, dr_error *err);

/* Parses one real, as the getters do; 1 on success. For values with their
 * own syntax (a word or a number). */
int cli_parse_real(const char *text, double *out);

/* Prints the option table as help lines: "  --cos C   text", continuation
 * lines aligned. */
void cli_args_print_help(FILE *out, const cli_option *options,
                         size_t option_count);

#endif
