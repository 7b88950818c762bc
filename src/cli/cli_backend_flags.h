/* cli_backend_flags.h — the command-line flags of the backends' options,
 * made from the registry (dr_backend.h): option key "no_cull" is the flag
 * "--no-cull"; a flag option takes no value, the others one. Two backends'
 * options of the same key share one flag. */
#ifndef DROPREF_CLI_BACKEND_FLAGS_H
#define DROPREF_CLI_BACKEND_FLAGS_H

#include <stdio.h>

#include "cli_args.h"
#include "dropref/dr_backend.h"

enum { CLI_BACKEND_FLAGS_MAX = 32 };

typedef struct cli_backend_flags {
    size_t count;
    cli_option options[CLI_BACKEND_FLAGS_MAX];
    const char *keys[CLI_BACKEND_FLAGS_MAX];
    char names[CLI_BACKEND_FLAGS_MAX][48];
    char value_names[CLI_BACKEND_FLAGS_MAX][96];
} cli_backend_flags;

/* One flag per option key of every registered backend. */
void cli_backend_flags_init(cli_backend_flags *f);

/* The option text ("key=value,key") of backend b from the flags given in
 * args, each value checked against its option's domain. DR_ERR_INVALID for a
 * flag b does not take (naming the backends that do) or a bad value (naming
 * the flag). */
dr_status cli_backend_flags_text(const cli_backend_flags *f, const cli_args *args,
                                 const dr_backend_info *b, char *out, size_t size, dr_error *err);

/* Prints, per backend, the flags of its options with their defaults. */
void cli_backend_flags_print_help(FILE *out);

/* The backends with all of caps, "model, physical" (for messages). */
void cli_backends_with(unsigned caps, char *out, size_t size);

#endif
