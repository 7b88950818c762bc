/* cli_backend_flags.c — the backends' options as command-line flags, from
 * the registry: nothing here knows a backend by name. */
#include "cli_backend_flags.h"

#include <stdio.h>
#include <string.h>

/* "no_cull" → "--no-cull". */
static void flag_name(const char *key, char *out, size_t size)
{
    size_t n = (size_t)snprintf(out, size, "--%s", key);
    for (size_t i = 2; i < n && i < size; i++)
        if (out[i] == '_')
            out[i] = '-';
}

static int find_key(const cli_backend_flags *f, const char *key)
{
    for (size_t i = 0; i < f->count; i++)
        if (strcmp(f->keys[i], key) == 0)
            return (int)i;
    return -1;
}

static void value_name(const dr_backend_option *o, char *out, size_t size)
{
    switch (o->type) {
    case DR_OPTION_INT: snprintf(out, size, "N"); break;
    case DR_OPTION_REAL: snprintf(out, size, "X"); break;
    default: snprintf(out, size, "%s", o->choices ? o->choices : "VALUE"); break;
    }
}

void cli_backend_flags_init(cli_backend_flags *f)
{
    memset(f, 0, sizeof *f);
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        for (size_t k = 0; k < info->option_count; k++) {
            const dr_backend_option *o = &info->options[k];
            if (find_key(f, o->key) >= 0 || f->count == CLI_BACKEND_FLAGS_MAX)
                continue;
            size_t i = f->count++;
            f->keys[i] = o->key;
            flag_name(o->key, f->names[i], sizeof f->names[i]);
            f->options[i].name = f->names[i];
            f->options[i].kind = o->type == DR_OPTION_FLAG ? CLI_OPTION_FLAG : CLI_OPTION_VALUE;
            if (o->type != DR_OPTION_FLAG) {
                value_name(o, f->value_names[i], sizeof f->value_names[i]);
                f->options[i].value_name = f->value_names[i];
            }
            f->options[i].help = o->help;
        }
    }
}

/* The backends that have option `key`, "gl, physical". */
static void backends_with_key(const char *key, char *out, size_t size)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        if (!dr_backend_option_find(info, key))
            continue;
        int n = snprintf(out + used, size - used, "%s%s", used ? ", " : "", info->name);
        if (n > 0 && (size_t)n < size - used)
            used += (size_t)n;
    }
}

void cli_backends_with(unsigned caps, char *out, size_t size)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        if ((info->caps & caps) != caps)
            continue;
        int n = snprintf(out + used, size - used, "%s%s", used ? ", " : "", info->name);
        if (n > 0 && (size_t)n < size - used)
            used += (size_t)n;
    }
}

dr_status cli_backend_flags_text(const cli_backend_flags *f, const cli_args *args,
                                 const dr_backend_info *b, char *out, size_t size, dr_error *err)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < f->count; i++) {
        if (!cli_args_given(args, f->names[i]))
            continue;
        const dr_backend_option *o = dr_backend_option_find(b, f->keys[i]);
        if (!o) {
            char which[256];
            backends_with_key(f->keys[i], which, sizeof which);
            return dr_error_set(err, DR_ERR_INVALID, "%s applies to --backend %s, not %s",
                                f->names[i], which, b->name);
        }
        const char *value = o->type == DR_OPTION_FLAG ? NULL : cli_args_text(args, f->names[i]);
        if (dr_backend_option_check_value(o, value, err) != DR_OK) {
            dr_error_prefix(err, "%s", f->names[i]);
            return DR_ERR_INVALID;
        }
        int n = value ? snprintf(out + used, size - used, "%s%s=%s", used ? "," : "", o->key, value)
                      : snprintf(out + used, size - used, "%s%s", used ? "," : "", o->key);
        if (n < 0 || (size_t)n >= size - used)
            return dr_error_set(err, DR_ERR_INVALID, "the backend options are too long");
        used += (size_t)n;
    }
    return DR_OK;
}

void cli_backend_flags_print_help(FILE *out)
{
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        fprintf(out, "\n--backend %s: %s\n", info->name, info->summary);
        if (info->option_count == 0) {
            fputs("  (no options of its own)\n", out);
            continue;
        }
        cli_option rows[CLI_BACKEND_FLAGS_MAX];
        char names[CLI_BACKEND_FLAGS_MAX][48], values[CLI_BACKEND_FLAGS_MAX][96];
        char help[CLI_BACKEND_FLAGS_MAX][640];
        size_t n = 0;
        for (size_t k = 0; k < info->option_count && n < CLI_BACKEND_FLAGS_MAX; k++, n++) {
            const dr_backend_option *o = &info->options[k];
            flag_name(o->key, names[n], sizeof names[n]);
            rows[n].name = names[n];
            rows[n].kind = o->type == DR_OPTION_FLAG ? CLI_OPTION_FLAG : CLI_OPTION_VALUE;
            value_name(o, values[n], sizeof values[n]);
            rows[n].value_name = o->type == DR_OPTION_FLAG ? NULL : values[n];
            if (o->type == DR_OPTION_FLAG)
                snprintf(help[n], sizeof help[n], "%s", o->help);
            else
                snprintf(help[n], sizeof help[n], "%s (default %s)", o->help, o->default_value);
            rows[n].help = help[n];
        }
        cli_args_print_help(out, rows, n);
    }
}
