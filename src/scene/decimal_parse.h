/* decimal_parse.h — numbers of a droplet CSV: strtod's result and end
 * pointer, bit for bit, faster for plain decimals (decimal_parse.c says
 * why that is exact). Internal: not installed. */
#ifndef DROPREF_DECIMAL_PARSE_H
#define DROPREF_DECIMAL_PARSE_H

/* 1 when this thread's floating-point environment and locale let the fast
 * path stand for strtod (asked once per file: a host program may change
 * them). */
int decimal_fast_available(void);

/* The fast path alone: 1 with *out and *end as strtod(p, end) would set
 * them, or 0 (nothing set) for a text it leaves to strtod. Only valid when
 * decimal_fast_available(). */
int decimal_parse_fast(const char *p, char **end, double *out);

/* strtod(p, end), through the fast path when `fast` (the value of
 * decimal_fast_available()) allows. */
double decimal_parse(const char *p, char **end, int fast);

#endif
