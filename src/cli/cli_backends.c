/* cli_backends.c — `dropref backends [--json]`: the registry (dr_backend.h)
 * as text or as one JSON object, for people and for scripts (the report
 * reads it instead of `render --help`). */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_args.h"
#include "cli_backend_flags.h"
#include "dropref/dr_backend.h"

static const struct {
    unsigned bit;
    const char *name;
} cap_names[] = {
    {DR_BACKEND_CAP_ROWS, "rows"},
    {DR_BACKEND_CAP_EXACT_OUTLINE, "exact_outline"},
    {DR_BACKEND_CAP_HEMISPHERE_OUTLINE, "hemisphere_outline"},
    {DR_BACKEND_CAP_OUTLINE_BY_OPTION, "outline_by_option"},
    {DR_BACKEND_CAP_ENTRY_SOLVE, "entry_solve"},
    {DR_BACKEND_CAP_GL, "gl"},
};
enum { CAP_COUNT = sizeof cap_names / sizeof cap_names[0] };

static json_t *option_json(const dr_backend_option *o)
{
    json_t *j = json_object();
    char flag[64];
    snprintf(flag, sizeof flag, "--%s", o->key);
    for (char *p = flag + 2; *p; p++)
        if (*p == '_')
            *p = '-';
    json_object_set_new(j, "key", json_string(o->key));
    json_object_set_new(j, "flag", json_string(flag));
    json_object_set_new(j, "type", json_string(dr_option_type_name(o->type)));
    if (o->type == DR_OPTION_CHOICE) {
        json_t *words = json_array();
        for (const char *p = o->choices; p && *p;) {
            size_t n = strcspn(p, "|");
            json_array_append_new(words, json_stringn(p, n));
            p += n + (p[n] == '|');
        }
        json_object_set_new(j, "choices", words);
    }
    if (o->type == DR_OPTION_INT || o->type == DR_OPTION_REAL) {
        json_object_set_new(j, "min", json_real(o->min));
        json_object_set_new(j, "max", json_real(o->max));
    }
    json_object_set_new(j, "default", json_string(o->default_value));
    json_object_set_new(j, "help", json_string(o->help));
    return j;
}

static json_t *registry_json(void)
{
    json_t *list = json_array();
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        json_t *j = json_object(), *caps = json_array(), *layers = json_array(),
               *options = json_array();
        for (size_t c = 0; c < CAP_COUNT; c++)
            if (info->caps & cap_names[c].bit)
                json_array_append_new(caps, json_string(cap_names[c].name));
        for (size_t k = 0; k < info->layer_count; k++)
            json_array_append_new(layers, json_string(info->layers[k]));
        for (size_t k = 0; k < info->option_count; k++)
            json_array_append_new(options, option_json(&info->options[k]));
        json_object_set_new(j, "name", json_string(info->name));
        json_object_set_new(j, "summary", json_string(info->summary));
        json_object_set_new(j, "capabilities", caps);
        json_object_set_new(j, "layers", layers);
        json_object_set_new(j, "options", options);
        json_array_append_new(list, j);
    }
    json_t *root = json_object();
    json_object_set_new(root, "backends", list);
    return root;
}

static const cli_option backends_options[] = {
    {"--json", CLI_OPTION_FLAG, NULL, "print the registry as one JSON object"},
};

void cli_backends_print_overview(FILE *out)
{
    fputs("             dropref backends [--json]\n", out);
}

int cli_backends_run(int argc, char **argv)
{
    if (cli_args_wants_help(argc - 1, argv + 1)) {
        fputs("Usage: dropref backends [--json]\n\n"
              "Lists the backends `dropref render --backend` takes, what each can do and\n"
              "its options (the flags of `dropref render`, the keys of a suite's backend\n"
              "spec \"NAME:key=value\", docs/suite.md).\n\nOptions:\n",
              stdout);
        cli_args_print_help(stdout, backends_options, 1);
        fputs("\nExit status: 0 listed; 2 bad command line.\n", stdout);
        return CLI_EXIT_OK;
    }
    cli_args args;
    dr_error err;
    if (cli_args_parse(&args, backends_options, 1, argc - 1, argv + 1, &err) != DR_OK) {
        fprintf(stderr, "dropref backends: %s (see 'dropref backends --help')\n", err.message);
        return CLI_EXIT_USAGE;
    }
    if (cli_args_given(&args, "--json")) {
        json_t *root = registry_json();
        char *text = root ? json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) : NULL;
        json_decref(root);
        if (!text) {
            fputs("dropref backends: out of memory\n", stderr);
            return CLI_EXIT_FAILURE;
        }
        printf("%s\n", text);
        free(text);
        return CLI_EXIT_OK;
    }
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        printf("%s%s\n  capabilities:", b ? "\n" : "", info->name);
        for (size_t c = 0; c < CAP_COUNT; c++)
            if (info->caps & cap_names[c].bit)
                printf(" %s", cap_names[c].name);
        printf("\n  layers:");
        for (size_t k = 0; k < info->layer_count; k++)
            printf(" %s", info->layers[k]);
        printf("\n  %s\n", info->summary);
    }
    cli_backend_flags_print_help(stdout);
    return CLI_EXIT_OK;
}
