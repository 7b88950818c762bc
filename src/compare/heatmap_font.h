/* heatmap_font.h — a 3×5 bitmap font for the heatmap's legend numbers. */
#ifndef DROPREF_HEATMAP_FONT_H
#define DROPREF_HEATMAP_FONT_H

enum { HEATMAP_GLYPH_W = 3, HEATMAP_GLYPH_H = 5 };

/* Five rows, top first, bit 2 = left column; NULL for a character the font
 * lacks (digits, '.', 'e', '-', '+' are there). */
const unsigned char *heatmap_glyph(char c);

#endif
