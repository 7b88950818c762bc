/* backend_options.c — a backend's option text ("key=value,key", dr_backend.h)
 * into its values, and back into the canonical text. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "base_nearest.h"

const char *dr_option_type_name(dr_option_type type)
{
    switch (type) {
    case DR_OPTION_FLAG: return "flag";
    case DR_OPTION_INT: return "int";
    case DR_OPTION_REAL: return "real";
    case DR_OPTION_CHOICE: return "choice";
    }
    return NULL;
}

const dr_backend_option *dr_backend_option_find(const dr_backend_info *b, const char *key)
{
    for (size_t i = 0; b && key && i < b->option_count; i++)
        if (strcmp(b->options[i].key, key) == 0)
            return &b->options[i];
    return NULL;
}

/* The index of `word` among the '|'-separated words of `choices`, or -1. */
static int choice_index(const char *choices, const char *word, size_t len)
{
    int index = 0;
    for (const char *p = choices; p && *p; index++) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (n == len && strncmp(p, word, len) == 0)
            return index;
        if (!bar)
            break;
        p = bar + 1;
    }
    return -1;
}

const char *backend_choice_word(const dr_backend_option *o, int value, char *buf, size_t size)
{
    const char *p = o->choices;
    for (int i = 0; p && *p; i++) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (i == value) {
            snprintf(buf, size, "%.*s", (int)n, p);
            return buf;
        }
        if (!bar)
            break;
        p = bar + 1;
    }
    snprintf(buf, size, "?");
    return buf;
}

/* What option o takes, for messages: "on or off", "an integer in [1, 8]",
 * "one of tessellation, impostor". */
void dr_backend_option_describe(const dr_backend_option *o, char *buf, size_t size)
{
    switch (o->type) {
    case DR_OPTION_FLAG: snprintf(buf, size, "on or off (1/0)"); return;
    case DR_OPTION_INT: snprintf(buf, size, "an integer in [%.17g, %.17g]", o->min, o->max); return;
    case DR_OPTION_REAL: snprintf(buf, size, "a number in [%.17g, %.17g]", o->min, o->max); return;
    case DR_OPTION_CHOICE: {
        size_t used = 0;
        buf[0] = '\0';
        char word[64];
        for (int i = 0; strcmp(backend_choice_word(o, i, word, sizeof word), "?") != 0; i++) {
            int n = snprintf(buf + used, size - used, "%s%s", i ? ", " : "one of ", word);
            if (n < 0 || (size_t)n >= size - used)
                return;
            used += (size_t)n;
        }
        return;
    }
    }
    snprintf(buf, size, "?");
}

/* Parses one value text of option o; 1 on success. */
static int parse_value(const dr_backend_option *o, const char *text, size_t len, int bare,
                       double *out)
{
    char buf[128];
    if (len >= sizeof buf)
        return 0;
    memcpy(buf, text, len);
    buf[len] = '\0';
    switch (o->type) {
    case DR_OPTION_FLAG:
        if (bare || !strcmp(buf, "1") || !strcmp(buf, "on") || !strcmp(buf, "yes") ||
            !strcmp(buf, "true")) {
            *out = 1.0;
            return 1;
        }
        if (!strcmp(buf, "0") || !strcmp(buf, "off") || !strcmp(buf, "no") ||
            !strcmp(buf, "false")) {
            *out = 0.0;
            return 1;
        }
        return 0;
    case DR_OPTION_INT: {
        if (!len || buf[0] == ' ' || buf[0] == '+')
            return 0;
        char *end;
        errno = 0;
        long long v = strtoll(buf, &end, 10);
        if (errno || *end || (double)v < o->min || (double)v > o->max)
            return 0;
        *out = (double)v;
        return 1;
    }
    case DR_OPTION_REAL: {
        if (!len || buf[0] == ' ' || buf[0] == '+')
            return 0;
        char *end;
        errno = 0;
        double v = strtod(buf, &end);
        if (errno || *end || !isfinite(v) || v < o->min || v > o->max)
            return 0;
        *out = v;
        return 1;
    }
    case DR_OPTION_CHOICE: {
        int i = choice_index(o->choices, buf, len);
        if (i < 0)
            return 0;
        *out = i;
        return 1;
    }
    }
    return 0;
}

static dr_status unknown_key(const dr_backend_info *b, const char *key, size_t len,
                             dr_error *err)
{
    char typed[128], known[512] = "";
    snprintf(typed, sizeof typed, "%.*s", (int)len, key);
    const char *words[BACKEND_MAX_OPTIONS];
    size_t used = 0;
    for (size_t i = 0; i < b->option_count && i < BACKEND_MAX_OPTIONS; i++) {
        words[i] = b->options[i].key;
        int n = snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "",
                         b->options[i].key);
        if (n > 0 && (size_t)n < sizeof known - used)
            used += (size_t)n;
    }
    const char *near = base_nearest_word(typed, words, b->option_count);
    if (b->option_count == 0)
        return dr_error_set(err, DR_ERR_INVALID, "backend %s: unknown option '%s' (it takes none)",
                            b->name, typed);
    if (near)
        return dr_error_set(err, DR_ERR_INVALID,
                            "backend %s: unknown option '%s' (did you mean '%s'? it takes %s)",
                            b->name, typed, near, known);
    return dr_error_set(err, DR_ERR_INVALID, "backend %s: unknown option '%s' (it takes %s)",
                        b->name, typed, known);
}

dr_status backend_values_parse(const dr_backend_info *b, const char *text, backend_values *out,
                               dr_error *err)
{
    memset(out, 0, sizeof *out);
    if (b->option_count > BACKEND_MAX_OPTIONS)
        return dr_error_set(err, DR_ERR_INVALID, "backend %s: more than %d options", b->name,
                            BACKEND_MAX_OPTIONS);
    for (size_t i = 0; i < b->option_count; i++) {
        const dr_backend_option *o = &b->options[i];
        if (!parse_value(o, o->default_value, strlen(o->default_value), 0, &out->v[i]))
            return dr_error_set(err, DR_ERR_INVALID, "backend %s: option %s: bad default '%s'",
                                b->name, o->key, o->default_value);
    }
    unsigned char seen[BACKEND_MAX_OPTIONS] = {0};
    for (const char *p = text; p && *p;) {
        const char *comma = strchr(p, ',');
        size_t item = comma ? (size_t)(comma - p) : strlen(p);
        const char *eq = memchr(p, '=', item);
        size_t klen = eq ? (size_t)(eq - p) : item;
        if (item == 0)
            return dr_error_set(err, DR_ERR_INVALID,
                                "backend %s: empty option in '%s' (options are key=value pairs "
                                "separated by commas)",
                                b->name, text);
        size_t index = b->option_count;
        for (size_t i = 0; i < b->option_count; i++)
            if (strlen(b->options[i].key) == klen && strncmp(b->options[i].key, p, klen) == 0)
                index = i;
        if (index == b->option_count)
            return unknown_key(b, p, klen, err);
        const dr_backend_option *o = &b->options[index];
        if (seen[index])
            return dr_error_set(err, DR_ERR_INVALID, "backend %s: option %s given twice", b->name,
                                o->key);
        seen[index] = 1;
        const char *value = eq ? eq + 1 : p + item;
        size_t vlen = eq ? item - klen - 1 : 0;
        if ((!eq && o->type != DR_OPTION_FLAG) ||
            !parse_value(o, value, vlen, !eq, &out->v[index])) {
            char domain[256];
            dr_backend_option_describe(o, domain, sizeof domain);
            return dr_error_set(err, DR_ERR_INVALID, "backend %s: option %s: expected %s, got '%.*s'",
                                b->name, o->key, domain, (int)vlen, value);
        }
        p = comma ? comma + 1 : p + item;
        if (comma && !*p)
            return dr_error_set(err, DR_ERR_INVALID, "backend %s: option text '%s' ends with a comma",
                                b->name, text);
    }
    return DR_OK;
}

void backend_values_format(const dr_backend_info *b, const backend_values *values, char *out,
                           size_t size)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < b->option_count && used < size; i++) {
        const dr_backend_option *o = &b->options[i];
        char value[64];
        if (o->type == DR_OPTION_CHOICE)
            backend_choice_word(o, (int)values->v[i], value, sizeof value);
        else if (o->type == DR_OPTION_REAL)
            snprintf(value, sizeof value, "%.17g", values->v[i]);
        else
            snprintf(value, sizeof value, "%lld", (long long)values->v[i]);
        int n = snprintf(out + used, size - used, "%s%s=%s", i ? "," : "", o->key, value);
        if (n < 0 || (size_t)n >= size - used)
            break;
        used += (size_t)n;
    }
}

dr_status dr_backend_option_check_value(const dr_backend_option *o, const char *value,
                                        dr_error *err)
{
    double v;
    if (value ? parse_value(o, value, strlen(value), 0, &v)
              : o->type == DR_OPTION_FLAG)
        return DR_OK;
    char domain[256];
    dr_backend_option_describe(o, domain, sizeof domain);
    return dr_error_set(err, DR_ERR_INVALID, "expected %s, got '%s'", domain, value ? value : "");
}

dr_status dr_backend_options_check(const dr_backend_info *b, const char *options, dr_error *err)
{
    backend_values v;
    return backend_values_parse(b, options, &v, err);
}
