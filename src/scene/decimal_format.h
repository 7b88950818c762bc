/* decimal_format.h — a double as the shortest decimal text that strtod
 * reads back to it (decimal_format.c). Internal: not installed. */
#ifndef DROPREF_DECIMAL_FORMAT_H
#define DROPREF_DECIMAL_FORMAT_H

#include <stddef.h>

enum { DECIMAL_FORMAT_SIZE = 32 };

/* Writes the text of snprintf("%.15g"), "%.16g" or "%.17g" — the first
 * that reads back to v's bits — to out; returns its length. `fast`:
 * decimal_fast_available() (decimal_parse.h). */
size_t decimal_format_shortest(double v, char out[DECIMAL_FORMAT_SIZE], int fast);

#endif
