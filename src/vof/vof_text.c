/* vof_text.c — the shared tokenizer and error function of vof_text.h. */
#include "vof_text.h"

#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void vof_text_init(vof_text *t, const char *name, const unsigned char *d, size_t size,
                   dr_error *err)
{
    memset(t, 0, sizeof *t);
    t->name = name;
    t->d = d;
    t->size = size;
    t->binary_at = SIZE_MAX;
    t->err = err;
}

void vof_text_binary_from(vof_text *t, size_t at)
{
    if (at < t->binary_at)
        t->binary_at = at;
}

void vof_text_skip_blank(vof_text *t)
{
    const unsigned char *d = t->d;
    while (t->pos < t->size) {
        unsigned char c = d[t->pos];
        if (isspace(c)) {
            t->pos++;
        } else if (t->comments && c == '/' && t->pos + 1 < t->size && d[t->pos + 1] == '/') {
            while (t->pos < t->size && d[t->pos] != '\n')
                t->pos++;
        } else if (t->comments && c == '/' && t->pos + 1 < t->size && d[t->pos + 1] == '*') {
            t->pos += 2;
            while (t->pos + 1 < t->size && !(d[t->pos] == '*' && d[t->pos + 1] == '/'))
                t->pos++;
            t->pos = t->pos + 2 <= t->size ? t->pos + 2 : t->size;
        } else {
            break;
        }
    }
}

size_t vof_text_token(vof_text *t)
{
    vof_text_skip_blank(t);
    return t->pos;
}

size_t vof_text_word(vof_text *t, const char *stops, char *buf, size_t cap)
{
    vof_text_skip_blank(t);
    size_t n = 0;
    while (t->pos < t->size) {
        unsigned char c = t->d[t->pos];
        if (isspace(c) || c == '\0' || (stops && strchr(stops, c)))
            break;
        if (n + 1 < cap)
            buf[n++] = (char)c;
        t->pos++;
    }
    buf[n] = '\0';
    return n;
}

int vof_text_count(vof_text *t, size_t *out)
{
    vof_text_skip_blank(t);
    size_t p = t->pos, v = 0;
    if (p >= t->size || !isdigit(t->d[p]))
        return 0;
    while (p < t->size && isdigit(t->d[p])) {
        size_t digit = (size_t)(t->d[p] - '0');
        if (v > (SIZE_MAX - digit) / 10)
            return 0;
        v = v * 10 + digit;
        p++;
    }
    t->pos = p;
    *out = v;
    return 1;
}

int vof_text_real(vof_text *t, double *out)
{
    vof_text_skip_blank(t);
    if (t->pos >= t->size)
        return 0;
    /* The NUL after the bytes stops strtod at the end of the file. */
    const char *s = (const char *)t->d + t->pos;
    char *end;
    double v = strtod(s, &end);
    if (end == s || (size_t)(end - (const char *)t->d) > t->size)
        return 0;
    t->pos = (size_t)(end - (const char *)t->d);
    *out = v;
    return 1;
}

int vof_text_char(vof_text *t, char c)
{
    vof_text_skip_blank(t);
    if (t->pos < t->size && t->d[t->pos] == (unsigned char)c) {
        t->pos++;
        return 1;
    }
    return 0;
}

void vof_text_next_line(vof_text *t)
{
    while (t->pos < t->size && t->d[t->pos] != '\n')
        t->pos++;
    if (t->pos < t->size)
        t->pos++;
}

size_t vof_text_find(const vof_text *t, size_t from, const char *s)
{
    size_t n = strlen(s);
    for (size_t i = from; i + n <= t->size; i++)
        if (t->d[i] == (unsigned char)s[0] && memcmp(t->d + i, s, n) == 0)
            return i;
    return t->size;
}

void vof_text_describe(const vof_text *t, char *buf, size_t cap)
{
    if (t->pos >= t->size) {
        snprintf(buf, cap, "the end of the file");
        return;
    }
    size_t n = 0;
    while (t->pos + n < t->size && n < 24 && !isspace(t->d[t->pos + n]) &&
           t->d[t->pos + n] != '\0')
        n++;
    if (n == 0)
        n = 1;
    char text[32];
    for (size_t k = 0; k < n; k++)
        text[k] = isprint(t->d[t->pos + k]) ? (char)t->d[t->pos + k] : '?';
    text[n] = '\0';
    snprintf(buf, cap, "\"%s\"", text);
}

void vof_text_where(const vof_text *t, size_t at, size_t *line, size_t *column)
{
    if (at > t->size)
        at = t->size;
    size_t l = 1, line_start = 0;
    for (size_t i = 0; i < at; i++)
        if (t->d[i] == '\n') {
            l++;
            line_start = i + 1;
        }
    *line = l;
    *column = at - line_start + 1;
}

dr_status vof_text_failv(const vof_text *t, dr_status status, size_t at, const char *fmt,
                         va_list ap)
{
    char msg[768];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (at > t->size)
        at = t->size;
    if (at >= t->binary_at)
        return dr_error_set(t->err, status, "%s: byte offset %zu: %s", t->name, at, msg);
    size_t line, column;
    vof_text_where(t, at, &line, &column);
    return dr_error_set(t->err, status, "%s:%zu:%zu: %s", t->name, line, column, msg);
}

dr_status vof_text_fail(const vof_text *t, dr_status status, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = vof_text_failv(t, status, at, fmt, ap);
    va_end(ap);
    return s;
}
