/* vof_foam_file.c — the OpenFOAM file format: C/C++ comments, the FoamFile
 * header dictionary, and the frame of a list: `N ( ... )`, `N{value}` (every
 * element equal) or, in binary files, `N (` + N raw elements + `)`. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_foam_file.h"

/* What ends a word besides blanks. */
static const char foam_punct[] = "(){};[]\"";

dr_status foam_fail(foam_file *f, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = vof_text_failv(&f->text, DR_ERR_PARSE, at, fmt, ap);
    va_end(ap);
    return s;
}

size_t foam_word(foam_file *f, char *buf, size_t cap)
{
    vof_text *t = &f->text;
    vof_text_skip_blank(t);
    if (t->pos < t->size && t->d[t->pos] == '"') {
        size_t n = 0;
        t->pos++;
        while (t->pos < t->size && t->d[t->pos] != '"') {
            if (n + 1 < cap)
                buf[n++] = (char)t->d[t->pos];
            t->pos++;
        }
        if (t->pos < t->size)
            t->pos++;
        buf[n] = '\0';
        return n ? n : 1;
    }
    return vof_text_word(t, foam_punct, buf, cap);
}

static dr_status parse_header(foam_file *f)
{
    vof_text *t = &f->text;
    size_t save = t->pos;
    char word[128];
    if (foam_word(f, word, sizeof word) == 0 || strcmp(word, "FoamFile") != 0) {
        t->pos = save; /* no header: plain ASCII with the default sizes */
        return DR_OK;
    }
    size_t at = vof_text_token(t);
    if (!vof_text_char(t, '{'))
        return foam_fail(f, at, "expected '{' after FoamFile");
    for (;;) {
        if (vof_text_char(t, '}'))
            return DR_OK;
        at = vof_text_token(t);
        char key[64], value[128];
        if (foam_word(f, key, sizeof key) == 0)
            return foam_fail(f, at, "the FoamFile header is not closed with '}'");
        value[0] = '\0';
        size_t vn = 0;
        while (!vof_text_char(t, ';')) {
            char part[128];
            size_t vat = vof_text_token(t);
            if (foam_word(f, part, sizeof part) == 0)
                return foam_fail(f, vat, "FoamFile entry \"%s\": expected 'value;'", key);
            int w = snprintf(value + vn, sizeof value - vn, "%s%s", vn ? " " : "", part);
            vn = w > 0 && (size_t)w < sizeof value - vn ? vn + (size_t)w : sizeof value - 1;
        }
        if (strcmp(key, "format") == 0) {
            if (strcmp(value, "binary") == 0)
                f->binary = 1;
            else if (strcmp(value, "ascii") != 0)
                return foam_fail(f, at, "format \"%s\": expected ascii or binary", value);
        } else if (strcmp(key, "class") == 0) {
            snprintf(f->class_name, sizeof f->class_name, "%s", value);
        } else if (strcmp(key, "arch") == 0) {
            f->big_endian = strstr(value, "MSB") != NULL;
            const char *l = strstr(value, "label="), *s = strstr(value, "scalar=");
            if (l)
                f->label_bytes = atoi(l + 6) / 8;
            if (s)
                f->scalar_bytes = atoi(s + 7) / 8;
            if ((f->label_bytes != 4 && f->label_bytes != 8) ||
                (f->scalar_bytes != 4 && f->scalar_bytes != 8))
                return foam_fail(f, at, "arch \"%s\": labels must be 32 or 64 bits, scalars 32 "
                                        "or 64 bits", value);
        }
    }
}

dr_status foam_open(foam_file *f, const char *name, const void *bytes, size_t size,
                    vof_budget *b)
{
    memset(f, 0, sizeof *f);
    f->budget = b;
    f->label_bytes = 4;
    f->scalar_bytes = 8;
    dr_status s = bytes ? vof_bytes_copy(b, name, bytes, size, VOF_GUNZIP, &f->bytes)
                        : vof_bytes_read(b, name, VOF_GUNZIP, &f->bytes);
    if (s)
        return s;
    vof_text_init(&f->text, name, f->bytes.data, f->bytes.size, b->err);
    f->text.comments = 1;
    if ((s = parse_header(f)))
        foam_close(f); /* the caller only closes what opened */
    return s;
}

void foam_close(foam_file *f)
{
    vof_bytes_free(f->budget, &f->bytes);
}

dr_status foam_list_start(foam_file *f, const char *what, size_t min_ascii, size_t elem_bytes,
                          size_t *count, int *braced)
{
    vof_text *t = &f->text;
    size_t at = vof_text_token(t); /* the count, named by the errors about it */
    char here[48];
    if (!vof_text_count(t, count)) {
        vof_text_describe(t, here, sizeof here);
        return foam_fail(f, t->pos, "expected the number of %s, got %s", what, here);
    }
    vof_text_skip_blank(t);
    *braced = 0;
    if (t->pos < t->size && t->d[t->pos] == '{') {
        t->pos++;
        *braced = 1;
        return DR_OK;
    }
    if (!vof_text_char(t, '(')) {
        vof_text_describe(t, here, sizeof here);
        return foam_fail(f, t->pos, "expected '(' after the count of %s, got %s", what, here);
    }
    size_t left = t->size - t->pos;
    if (f->binary && elem_bytes) {
        if (*count > left / elem_bytes)
            return foam_fail(f, at,
                             "%zu %s declared: %.0f bytes, but only %zu bytes are left in the "
                             "file", *count, what, (double)*count * (double)elem_bytes, left);
        vof_text_binary_from(t, t->pos);
    } else if (*count > left / min_ascii + 1) {
        return foam_fail(f, at,
                         "%zu %s declared, but the %zu bytes left in the file can hold at most "
                         "%zu", *count, what, left, left / min_ascii + 1);
    }
    return DR_OK;
}

dr_status foam_list_end(foam_file *f, const char *what, int braced)
{
    char here[48];
    if (!vof_text_char(&f->text, braced ? '}' : ')')) {
        vof_text_describe(&f->text, here, sizeof here);
        return foam_fail(f, f->text.pos, "expected '%c' closing the %s, got %s",
                         braced ? '}' : ')', what, here);
    }
    return DR_OK;
}
