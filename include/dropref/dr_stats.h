/* dr_stats.h — what a render cost and did, as data: named numbers, number
 * lists and texts, in the order they were set, written out as JSON.
 *
 *     dr_stats *stats;
 *     dr_stats_create(&stats, err);
 *     desc.stats = stats;                       // dr_render fills it
 *     dr_render(&desc, &image, err);
 *     double s;
 *     if (dr_stats_number(stats, "render.seconds", &s)) ...
 *     dr_stats_write_json(stats, "stats.json", err);
 *
 * Keys are dotted paths, "group.name": the JSON file nests them by group
 * ({"render": {"seconds": 0.42, ...}, "gl": {...}}). docs/stats.md lists
 * every key each backend sets, with its unit. A key set again keeps its
 * place and takes the new value.
 */
#ifndef DROPREF_DR_STATS_H
#define DROPREF_DR_STATS_H

#include <stddef.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_stats dr_stats;

typedef enum dr_stat_kind {
    DR_STAT_NUMBER = 0,
    DR_STAT_NUMBERS = 1, /* a list of numbers (per layer, per rank, ...) */
    DR_STAT_TEXT = 2
} dr_stat_kind;

dr_status dr_stats_create(dr_stats **out, dr_error *err);
void dr_stats_destroy(dr_stats *stats);
/* Removes every entry. */
void dr_stats_clear(dr_stats *stats);

size_t dr_stats_count(const dr_stats *stats);
/* Entry `index` in the order set; NULL / -1 out of range. */
const char *dr_stats_key(const dr_stats *stats, size_t index);
int dr_stats_kind_of(const dr_stats *stats, size_t index);

/* 1 and *out when `key` holds a number; 0 otherwise (*out untouched). */
int dr_stats_number(const dr_stats *stats, const char *key, double *out);
/* The number of `key`, or `fallback` when it holds none. */
double dr_stats_number_or(const dr_stats *stats, const char *key, double fallback);
/* The list of `key`: its length, *values pointing at it (NULL when the key
 * holds no list: then 0). */
size_t dr_stats_numbers(const dr_stats *stats, const char *key, const double **values);
/* The text of `key`; NULL when it holds none. */
const char *dr_stats_text(const dr_stats *stats, const char *key);

/* Setters: DR_ERR_INVALID for a key that is empty, longer than 63 bytes,
 * not of the form group.name (letters, digits, '_', one '.') or already of
 * another kind; DR_ERR_NOMEM. A non-finite number is stored as it is and
 * written to JSON as null. */
dr_status dr_stats_set_number(dr_stats *stats, const char *key, double value, dr_error *err);
dr_status dr_stats_set_numbers(dr_stats *stats, const char *key, const double *values,
                               size_t count, dr_error *err);
dr_status dr_stats_set_text(dr_stats *stats, const char *key, const char *text, dr_error *err);
/* Every entry of `from` set into `to` (for putting several parts together). */
dr_status dr_stats_merge(dr_stats *to, const dr_stats *from, dr_error *err);

/* The entries as one JSON object, nested by group, numbers with 17
 * significant digits; the caller frees the text. NULL on lack of memory. */
char *dr_stats_to_json(const dr_stats *stats);
/* The same into a file, through a temporary file renamed on success. */
dr_status dr_stats_write_json(const dr_stats *stats, const char *path, dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
