/* cli_args.c — parsing `--key value` lines and converting values. */
#include "cli_args.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "base_nearest.h"

const cli_interval CLI_ANY_REAL = {-HUGE_VAL, HUGE_VAL, 1, 1};
const cli_interval CLI_POSITIVE = {0.0, HUGE_VAL, 1, 1};
const cli_interval CLI_AT_LEAST_1 = {1.0, HUGE_VAL, 0, 1};
const cli_interval CLI_UNIT_RANGE = {0.0, 1.0, 0, 0};

static int is_help_word(const char *word)
{
    return strcmp(word, "--help") == 0 || strcmp(word, "-h") == 0;
}

int cli_args_wants_help(int argc, char **argv)
{
    for (int i = 0; i < argc; i++)
        if (is_help_word(argv[i]))
            return 1;
    return 0;
}

/* The option named by `word` up to `length` characters, or -1. */
static int find_option(const cli_option *options, size_t count,
                       const char *word, size_t length)
{
    for (size_t i = 0; i < count; i++)
        if (strlen(options[i].name) == length &&
            strncmp(options[i].name, word, length) == 0)
            return (int)i;
    return -1;
}

dr_status cli_args_parse(cli_args *args, const cli_option *options,
                         size_t option_count, int argc, char **argv,
                         dr_error *err)
{
    memset(args, 0, sizeof *args);
    if (option_count > CLI_MAX_OPTIONS)
        return dr_error_set(err, DR_ERR_INVALID,
                            "internal: %zu options exceed the table size %d",
                            option_count, CLI_MAX_OPTIONS);
    args->options = options;
    args->option_count = option_count;

    for (int i = 0; i < argc; i++) {
        const char *word = argv[i];
        if (strncmp(word, "--", 2) != 0 || word[2] == '\0')
            return dr_error_set(err, DR_ERR_INVALID,
                                "unexpected argument '%s' (options are "
                                "written --name value)",
                                word);
        const char *equals = strchr(word, '=');
        size_t name_length = equals ? (size_t)(equals - word) : strlen(word);
        int index = find_option(options, option_count, word, name_length);
        if (index < 0) {
            char typed[128];
            snprintf(typed, sizeof typed, "%.*s", (int)name_length, word);
            const char *names[CLI_MAX_OPTIONS];
            for (size_t k = 0; k < option_count; k++)
                names[k] = options[k].name;
            const char *near = base_nearest_word(typed, names, option_count);
            if (near)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "unknown option '%s' (did you mean '%s'?)", typed, near);
            return dr_error_set(err, DR_ERR_INVALID, "unknown option '%s'", typed);
        }
        const cli_option *option = &options[index];
        if (args->value[index])
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: given more than once", option->name);
        if (option->kind == CLI_OPTION_FLAG) {
            if (equals)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s: takes no value, got '%s'",
                                    option->name, equals + 1);
            args->value[index] = "";
            continue;
        }
        const char *value;
        if (equals) {
            value = equals + 1;
        } else {
            /* No value can start with "--" (numbers, vectors and words never
             * do), so "--n --cos 1" is a missing value, not n = "--cos". */
            if (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s: missing value (expected %s %s)",
                                    option->name, option->name,
                                    option->value_name);
            value = argv[++i];
        }
        if (value[0] == '\0')
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: missing value (expected %s %s)",
                                option->name, option->name,
                                option->value_name);
        args->value[index] = value;
    }
    return DR_OK;
}

static int option_index(const cli_args *args, const char *name)
{
    return find_option(args->options, args->option_count, name,
                       strlen(name));
}

int cli_args_given(const cli_args *args, const char *name)
{
    int index = option_index(args, name);
    return index >= 0 && args->value[index] != NULL;
}

const char *cli_args_text(const cli_args *args, const char *name)
{
    int index = option_index(args, name);
    return index >= 0 ? args->value[index] : NULL;
}

/* The text of a required value option, or an error naming it. */
static dr_status required_text(const cli_args *args, const char *name,
                               const char **text, dr_error *err)
{
    int index = option_index(args, name);
    if (index < 0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "internal: option %s is not declared", name);
    if (!args->value[index])
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: missing required option (expected %s %s)",
                            name, name, args->options[index].value_name);
    *text = args->value[index];
    return DR_OK;
}

int cli_parse_real(const char *text, double *out)
{
    /* strtod skips leading blanks and accepts "nan"/"inf"; neither is a
     * number a user meant to give here. */
    if (text[0] == '\0' || isspace((unsigned char)text[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    double value = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(value))
        return 0;
    /* ERANGE with a finite result is underflow: the nearest double (a
     * subnormal or zero) is what the text means, so it stands. */
    *out = value;
    return 1;
}

static int interval_contains(cli_interval domain, double value)
{
    int above_lo = domain.lo_open ? value > domain.lo : value >= domain.lo;
    int below_hi = domain.hi_open ? value < domain.hi : value <= domain.hi;
    return above_lo && below_hi;
}

/* "a number in [0, 1]", "a number > 0", "a finite number". */
static void describe_interval(cli_interval domain, char *text, size_t size)
{
    int has_lo = isfinite(domain.lo), has_hi = isfinite(domain.hi);
    if (has_lo && has_hi)
        snprintf(text, size, "a number in %c%.17g, %.17g%c",
                 domain.lo_open ? '(' : '[', domain.lo, domain.hi,
                 domain.hi_open ? ')' : ']');
    else if (has_lo)
        snprintf(text, size, "a number %s %.17g",
                 domain.lo_open ? ">" : ">=", domain.lo);
    else if (has_hi)
        snprintf(text, size, "a number %s %.17g",
                 domain.hi_open ? "<" : "<=", domain.hi);
    else
        snprintf(text, size, "a finite number");
}

dr_status cli_args_real(const cli_args *args, const char *name,
                        cli_interval domain, double *out, dr_error *err)
{
    const char *text = NULL;
    dr_status status = required_text(args, name, &text, err);
    if (status != DR_OK)
        return status;
    double value = 0.0;
    if (!cli_parse_real(text, &value) || !interval_contains(domain, value)) {
        char expected[96];
        describe_interval(domain, expected, sizeof expected);
        return dr_error_set(err, DR_ERR_INVALID, "%s: expected %s, got '%s'",
                            name, expected, text);
    }
    *out = value;
    return DR_OK;
}

static void describe_int_range(long lo, long hi, char *text, size_t size)
{
    if (hi == LONG_MAX)
        snprintf(text, size, "an integer >= %ld", lo);
    else
        snprintf(text, size, "an integer in [%ld, %ld]", lo, hi);
}

static dr_status parse_int(const char *name, const char *text, long lo,
                           long hi, int *out, dr_error *err)
{
    /* An int field of the API receives it, so the range is also an int's. */
    if (lo < INT_MIN)
        lo = INT_MIN;
    if (hi > INT_MAX)
        hi = INT_MAX;
    int ok = text[0] != '\0' && !isspace((unsigned char)text[0]);
    char *end = NULL;
    long value = 0;
    if (ok) {
        errno = 0;
        value = strtol(text, &end, 10);
        ok = end != text && *end == '\0' && errno == 0 && value >= lo &&
             value <= hi;
    }
    if (!ok) {
        char expected[96];
        describe_int_range(lo, hi == INT_MAX ? LONG_MAX : hi, expected,
                           sizeof expected);
        return dr_error_set(err, DR_ERR_INVALID, "%s: expected %s, got '%s'",
                            name, expected, text);
    }
    *out = (int)value;
    return DR_OK;
}

dr_status cli_args_int(const cli_args *args, const char *name, long lo,
                       long hi, int *out, dr_error *err)
{
    const char *text = NULL;
    dr_status status = required_text(args, name, &text, err);
    if (status != DR_OK)
        return status;
    return parse_int(name, text, lo, hi, out, err);
}

dr_status cli_args_int_or(const cli_args *args, const char *name, long lo,
                          long hi, int fallback, int *out, dr_error *err)
{
    const char *text = cli_args_text(args, name);
    if (!text) {
        *out = fallback;
        return DR_OK;
    }
    return parse_int(name, text, lo, hi, out, err);
}

dr_status cli_args_vec3(const cli_args *args, const char *name, dr_vec3 *out,
                        dr_error *err)
{
    const char *text = NULL;
    dr_status status = required_text(args, name, &text, err);
    if (status != DR_OK)
        return status;

    double component[3];
    size_t count = 0;
    const char *start = text;
    for (;;) {
        const char *comma = strchr(start, ',');
        size_t length = comma ? (size_t)(comma - start) : strlen(start);
        if (count == 3)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: expected three comma-separated numbers "
                                "x,y,z, got more in '%s'",
                                name, text);
        char piece[128];
        if (length >= sizeof piece)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: component %zu of '%s' is too long", name,
                                count + 1, text);
        memcpy(piece, start, length);
        piece[length] = '\0';
        if (!cli_parse_real(piece, &component[count]))
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: expected three comma-separated finite "
                                "numbers x,y,z, component %zu of '%s' is '%s'",
                                name, count + 1, text, piece);
        count++;
        if (!comma)
            break;
        start = comma + 1;
    }
    if (count != 3)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: expected three comma-separated numbers x,y,z, "
                            "got %zu in '%s'",
                            name, count, text);
    out->x = component[0];
    out->y = component[1];
    out->z = component[2];
    return DR_OK;
}

dr_status cli_args_direction(const cli_args *args, const char *name,
                             dr_vec3 *out, dr_error *err)
{
    dr_vec3 v;
    dr_status status = cli_args_vec3(args, name, &v, err);
    if (status != DR_OK)
        return status;
    const char *text = cli_args_text(args, name);
    if (v.x == 0.0 && v.y == 0.0 && v.z == 0.0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: expected a direction of non-zero length, "
                            "got '%s'",
                            name, text);
    double length2 = v.x * v.x + v.y * v.y + v.z * v.z;
    if (length2 == 0.0 || !isfinite(length2))
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: the squared length of '%s' %s a double; "
                            "give the direction with components nearer 1",
                            name, text,
                            length2 == 0.0 ? "underflows" : "overflows");
    double length = sqrt(length2);
    out->x = v.x / length;
    out->y = v.y / length;
    out->z = v.z / length;
    return DR_OK;
}

dr_status cli_args_choice(const cli_args *args, const char *name,
                          const char *const *words, size_t count, int fallback,
                          int *out, dr_error *err)
{
    const char *text = cli_args_text(args, name);
    if (!text) {
        *out = fallback;
        return DR_OK;
    }
    for (size_t i = 0; i < count; i++) {
        if (strcmp(text, words[i]) == 0) {
            *out = (int)i;
            return DR_OK;
        }
    }
    char expected[160] = "";
    size_t used = 0;
    for (size_t i = 0; i < count && used < sizeof expected; i++)
        used += (size_t)snprintf(expected + used, sizeof expected - used,
                                 "%s%s", i ? (i + 1 == count ? " or " : ", ")
                                           : "",
                                 words[i]);
    return dr_error_set(err, DR_ERR_INVALID, "%s: expected %s, got '%s'",
                        name, expected, text);
}

void cli_args_print_help(FILE *out, const cli_option *options,
                         size_t option_count)
{
    enum { COLUMN = 22 };
    for (size_t i = 0; i < option_count; i++) {
        const cli_option *option = &options[i];
        char head[64];
        if (option->kind == CLI_OPTION_FLAG)
            snprintf(head, sizeof head, "  %s", option->name);
        else
            snprintf(head, sizeof head, "  %s %s", option->name,
                     option->value_name);
        fputs(head, out);
        size_t width = strlen(head);
        if (width + 2 > COLUMN) {
            fputc('\n', out);
            width = 0;
        }
        /* The help text's lines each start at COLUMN. */
        const char *line = option->help;
        for (;;) {
            for (; width < COLUMN; width++)
                fputc(' ', out);
            const char *newline = strchr(line, '\n');
            size_t length = newline ? (size_t)(newline - line) : strlen(line);
            fwrite(line, 1, length, out);
            fputc('\n', out);
            if (!newline)
                break;
            line = newline + 1;
            width = 0;
        }
    }
}
