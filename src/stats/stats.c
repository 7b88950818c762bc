/* stats.c — dr_stats: an ordered list of named numbers, number lists and
 * texts (dr_stats.h). A render sets a few dozen entries, so a linear search
 * by key is the simplest thing that is fast enough. */
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_stats.h"

typedef struct stat_entry {
    char key[64];
    dr_stat_kind kind;
    double number;
    double *numbers; /* DR_STAT_NUMBERS */
    size_t count;
    char *text;      /* DR_STAT_TEXT */
} stat_entry;

struct dr_stats {
    stat_entry *entries;
    size_t count, capacity;
};

dr_status dr_stats_create(dr_stats **out, dr_error *err)
{
    *out = calloc(1, sizeof **out);
    return *out ? DR_OK : dr_error_set(err, DR_ERR_NOMEM, "stats: out of memory");
}

static void entry_free(stat_entry *e)
{
    free(e->numbers);
    free(e->text);
}

void dr_stats_clear(dr_stats *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->count; i++)
        entry_free(&s->entries[i]);
    s->count = 0;
}

void dr_stats_destroy(dr_stats *s)
{
    if (!s)
        return;
    dr_stats_clear(s);
    free(s->entries);
    free(s);
}

size_t dr_stats_count(const dr_stats *s) { return s ? s->count : 0; }

const char *dr_stats_key(const dr_stats *s, size_t index)
{
    return s && index < s->count ? s->entries[index].key : NULL;
}

int dr_stats_kind_of(const dr_stats *s, size_t index)
{
    return s && index < s->count ? (int)s->entries[index].kind : -1;
}

static size_t find_index(const dr_stats *s, const char *key)
{
    for (size_t i = 0; s && key && i < s->count; i++)
        if (strcmp(s->entries[i].key, key) == 0)
            return i;
    return (size_t)-1;
}

static const stat_entry *find(const dr_stats *s, const char *key)
{
    size_t i = find_index(s, key);
    return i == (size_t)-1 ? NULL : &s->entries[i];
}

int dr_stats_number(const dr_stats *s, const char *key, double *out)
{
    const stat_entry *e = find(s, key);
    if (!e || e->kind != DR_STAT_NUMBER)
        return 0;
    *out = e->number;
    return 1;
}

double dr_stats_number_or(const dr_stats *s, const char *key, double fallback)
{
    double v;
    return dr_stats_number(s, key, &v) ? v : fallback;
}

size_t dr_stats_numbers(const dr_stats *s, const char *key, const double **values)
{
    const stat_entry *e = find(s, key);
    if (!e || e->kind != DR_STAT_NUMBERS) {
        *values = NULL;
        return 0;
    }
    *values = e->numbers;
    return e->count;
}

const char *dr_stats_text(const dr_stats *s, const char *key)
{
    const stat_entry *e = find(s, key);
    return e && e->kind == DR_STAT_TEXT ? e->text : NULL;
}

/* group.name: [A-Za-z0-9_]+ '.' [A-Za-z0-9_]+, at most 63 bytes. */
static int key_is_valid(const char *key)
{
    size_t n = key ? strlen(key) : 0;
    if (n == 0 || n > 63)
        return 0;
    int dots = 0;
    size_t run = 0;
    for (size_t i = 0; i < n; i++) {
        char c = key[i];
        if (c == '.') {
            if (run == 0)
                return 0;
            dots++;
            run = 0;
        } else if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                   c == '_') {
            run++;
        } else {
            return 0;
        }
    }
    return dots == 1 && run > 0;
}

/* The entry for `key` of `kind`: the existing one (its old value freed) or a
 * new one at the end. */
static dr_status slot(dr_stats *s, const char *key, dr_stat_kind kind, stat_entry **out,
                      dr_error *err)
{
    if (!key_is_valid(key))
        return dr_error_set(err, DR_ERR_INVALID,
                            "stats: key '%s' is not of the form group.name (letters, digits, '_')",
                            key ? key : "(null)");
    size_t index = find_index(s, key);
    stat_entry *e = index == (size_t)-1 ? NULL : &s->entries[index];
    if (e && e->kind != kind)
        return dr_error_set(err, DR_ERR_INVALID, "stats: key '%s' already holds another kind", key);
    if (e) {
        entry_free(e);
        e->numbers = NULL;
        e->text = NULL;
        *out = e;
        return DR_OK;
    }
    if (s->count == s->capacity) {
        size_t cap = s->capacity ? 2 * s->capacity : 32;
        stat_entry *grown = realloc(s->entries, cap * sizeof *grown);
        if (!grown)
            return dr_error_set(err, DR_ERR_NOMEM, "stats: out of memory");
        s->entries = grown;
        s->capacity = cap;
    }
    e = &s->entries[s->count++];
    memset(e, 0, sizeof *e);
    memcpy(e->key, key, strlen(key) + 1);
    e->kind = kind;
    *out = e;
    return DR_OK;
}

dr_status dr_stats_set_number(dr_stats *s, const char *key, double value, dr_error *err)
{
    stat_entry *e;
    dr_status st = slot(s, key, DR_STAT_NUMBER, &e, err);
    if (st == DR_OK)
        e->number = value;
    return st;
}

dr_status dr_stats_set_numbers(dr_stats *s, const char *key, const double *values, size_t count,
                               dr_error *err)
{
    double *copy = malloc((count ? count : 1) * sizeof *copy);
    if (!copy)
        return dr_error_set(err, DR_ERR_NOMEM, "stats: out of memory");
    if (count)
        memcpy(copy, values, count * sizeof *copy);
    stat_entry *e;
    dr_status st = slot(s, key, DR_STAT_NUMBERS, &e, err);
    if (st != DR_OK) {
        free(copy);
        return st;
    }
    e->numbers = copy;
    e->count = count;
    return DR_OK;
}

dr_status dr_stats_set_text(dr_stats *s, const char *key, const char *text, dr_error *err)
{
    char *copy = strdup(text ? text : "");
    if (!copy)
        return dr_error_set(err, DR_ERR_NOMEM, "stats: out of memory");
    stat_entry *e;
    dr_status st = slot(s, key, DR_STAT_TEXT, &e, err);
    if (st != DR_OK) {
        free(copy);
        return st;
    }
    e->text = copy;
    return DR_OK;
}

dr_status dr_stats_merge(dr_stats *to, const dr_stats *from, dr_error *err)
{
    dr_status st = DR_OK;
    for (size_t i = 0; from && i < from->count && st == DR_OK; i++) {
        const stat_entry *e = &from->entries[i];
        if (e->kind == DR_STAT_NUMBER)
            st = dr_stats_set_number(to, e->key, e->number, err);
        else if (e->kind == DR_STAT_NUMBERS)
            st = dr_stats_set_numbers(to, e->key, e->numbers, e->count, err);
        else
            st = dr_stats_set_text(to, e->key, e->text, err);
    }
    return st;
}
