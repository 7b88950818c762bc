/* vof_text.h — the tokenizer the three VoF readers share (OpenFOAM files,
 * VTK legacy and VTK XML), and their one error function (not installed).
 *
 * A vof_text is a cursor over a file's bytes in memory (vof_bytes: a NUL
 * after the last byte, which every scan here stops at). Positions are byte
 * offsets; the line and column of one are counted only when an error needs
 * them (vof_text_where), so reading a list of millions of numbers pays
 * nothing for them. A file may hold binary data (OpenFOAM `format binary`,
 * legacy BINARY, XML raw appended data): from its first binary byte on,
 * lines mean nothing, and errors there name the byte offset instead. */
#ifndef DROPREF_VOF_TEXT_H
#define DROPREF_VOF_TEXT_H

#include <stdarg.h>
#include <stddef.h>

#include "dropref/dr_error.h"

typedef struct vof_text {
    const char *name;        /* the file, for messages */
    const unsigned char *d;  /* size bytes, then a NUL */
    size_t size;
    size_t pos;              /* the cursor */
    size_t binary_at;        /* the first byte of binary data (SIZE_MAX: none yet) */
    int comments;            /* C and C++ comments are blanks (OpenFOAM) */
    dr_error *err;
} vof_text;

/* A cursor at byte 0 of d (size bytes and a NUL), no binary data, no
 * comments. */
void vof_text_init(vof_text *t, const char *name, const unsigned char *d, size_t size,
                   dr_error *err);

/* Binary data starts at byte `at` (the earliest call wins). */
void vof_text_binary_from(vof_text *t, size_t at);

/* --- tokens -------------------------------------------------------------------- */

/* Skips blanks (and comments when t->comments). */
void vof_text_skip_blank(vof_text *t);
/* Skips the blanks; returns where the next token starts (for messages). */
size_t vof_text_token(vof_text *t);
/* After the blanks, the next word: bytes up to a blank, a NUL or one of
 * `stops` (NULL: blanks only), cut to cap - 1 into buf. Returns the word's
 * length; 0 at a stop or at the end. */
size_t vof_text_word(vof_text *t, const char *stops, char *buf, size_t cap);
/* After the blanks, a decimal count (digits only, no sign, no overflow).
 * 0 when there is none; the cursor is then at the token that is not one. */
int vof_text_count(vof_text *t, size_t *out);
/* After the blanks, a number as strtod reads it, within the file. 0 when
 * there is none; the cursor is then at the token that is not one. */
int vof_text_real(vof_text *t, double *out);
/* After the blanks, the byte c: consumed and 1, else 0. */
int vof_text_char(vof_text *t, char c);
/* Past the next newline (binary data follows its keyword's line). */
void vof_text_next_line(vof_text *t);
/* The first occurrence of s at or after byte from; t->size when none. */
size_t vof_text_find(const vof_text *t, size_t from, const char *s);
/* What is at the cursor, for "got ..." in messages: "\"word\"" (unprintable
 * bytes as '?', at most 24) or "the end of the file". */
void vof_text_describe(const vof_text *t, char *buf, size_t cap);

/* --- places and errors ------------------------------------------------------------ */

/* The 1-based line and column of byte `at` (clamped to the size). */
void vof_text_where(const vof_text *t, size_t at, size_t *line, size_t *column);

/* The readers' one error function: "NAME:LINE:COLUMN: message" for byte
 * `at` of text, "NAME: byte offset N: message" for a byte in or after binary
 * data, into t->err. Returns status (DR_ERR_PARSE for malformed input). */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
dr_status vof_text_fail(const vof_text *t, dr_status status, size_t at, const char *fmt, ...);
#if defined(__GNUC__)
__attribute__((format(printf, 4, 0)))
#endif
dr_status vof_text_failv(const vof_text *t, dr_status status, size_t at, const char *fmt,
                         va_list ap);

#endif
