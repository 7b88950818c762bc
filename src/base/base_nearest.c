/* base_nearest.c — optimal string alignment distance, for suggestions. */
#include "base_nearest.h"

#include <string.h>

enum { MAX_WORD = 64 };

/* Levenshtein with transpositions of neighbours (optimal string alignment),
 * on words of at most MAX_WORD bytes (longer: no suggestion). */
static size_t distance(const char *a, const char *b)
{
    size_t n = strlen(a), m = strlen(b);
    if (n > MAX_WORD || m > MAX_WORD)
        return (size_t)-1;
    size_t d[MAX_WORD + 1][MAX_WORD + 1];
    for (size_t i = 0; i <= n; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= m; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= n; i++)
        for (size_t j = 1; j <= m; j++) {
            size_t cost = a[i - 1] != b[j - 1];
            size_t best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best)
                best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[n][m];
}

const char *base_nearest_word(const char *typed, const char *const *words, size_t count)
{
    if (!typed || !*typed)
        return NULL;
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    size_t typed_len = strlen(typed);
    for (size_t i = 0; i < count; i++) {
        if (!words[i])
            continue;
        size_t d = typed_len >= 3 && strncmp(words[i], typed, typed_len) == 0 ? 1 : distance(typed, words[i]);
        size_t len = strlen(words[i]) > typed_len ? strlen(words[i]) : typed_len;
        size_t allowed = len / 3;
        if (allowed < 1)
            allowed = 1;
        if (allowed > 3)
            allowed = 3;
        if (d <= allowed && d < best_d) {
            best = words[i];
            best_d = d;
        }
    }
    return best;
}
