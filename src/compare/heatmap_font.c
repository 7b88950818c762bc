/* heatmap_font.c — the glyphs of heatmap_font.h. */
#include <stddef.h>

#include "heatmap_font.h"

static const unsigned char digits[10][HEATMAP_GLYPH_H] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};
static const unsigned char dot[HEATMAP_GLYPH_H] = {0, 0, 0, 0, 2};
static const unsigned char letter_e[HEATMAP_GLYPH_H] = {0, 7, 7, 4, 7};
static const unsigned char minus[HEATMAP_GLYPH_H] = {0, 0, 7, 0, 0};
static const unsigned char plus[HEATMAP_GLYPH_H] = {0, 2, 7, 2, 0};

const unsigned char *heatmap_glyph(char c)
{
    if (c >= '0' && c <= '9')
        return digits[c - '0'];
    switch (c) {
    case '.': return dot;
    case 'e': return letter_e;
    case '-': return minus;
    case '+': return plus;
    default: return NULL;
    }
}
