/* base_nearest.h — the nearest of a set of words, for "did you mean"
 * messages (unknown options, keys, backends). Internal: not installed. */
#ifndef DROPREF_BASE_NEAREST_H
#define DROPREF_BASE_NEAREST_H

#include <stddef.h>

/* The word of `words` closest to `typed` by edit distance (insertions,
 * deletions, substitutions and swaps of neighbours, case-sensitive), or NULL
 * when none is within a third of the longer word's length (at least 1, at
 * most 3): a suggestion only where a typo is plausible. A word with `typed`
 * as its prefix (of three bytes or more) counts as distance 1 ("--sp" → "--spp"). */
const char *base_nearest_word(const char *typed, const char *const *words, size_t count);

#endif
