/* vof_xml_tokens.c — the XML of a VTK file, by a small tokenizer of our
 * own rather than a general XML library: raw appended data is not
 * well-formed XML (binary bytes after `<AppendedData encoding="raw">_`),
 * and a VTK file uses only elements, attributes, comments and the <?xml?>
 * declaration. One pass finds the elements the reader needs; attributes are
 * read from a tag's text when asked for. */
#include <ctype.h>
#include <stdarg.h>
#include <string.h>

#include "vof_vtk_xml.h"

dr_status xml_fail(xml_file *x, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = vof_text_failv(&x->t, DR_ERR_PARSE, at, fmt, ap);
    va_end(ap);
    return s;
}

int xml_attr(const xml_file *x, size_t tag, size_t end, const char *key, char *buf, size_t cap)
{
    size_t kn = strlen(key);
    for (size_t i = tag; i + kn + 2 < end; i++) {
        if (!isspace(x->t.d[i]) || memcmp(x->t.d + i + 1, key, kn) != 0)
            continue;
        size_t p = i + 1 + kn;
        while (p < end && isspace(x->t.d[p]))
            p++;
        if (p >= end || x->t.d[p] != '=')
            continue;
        p++;
        while (p < end && isspace(x->t.d[p]))
            p++;
        if (p >= end || (x->t.d[p] != '"' && x->t.d[p] != '\''))
            continue;
        unsigned char q = x->t.d[p++];
        size_t n = 0;
        while (p < end && x->t.d[p] != q) {
            if (n + 1 < cap)
                buf[n++] = (char)x->t.d[p];
            p++;
        }
        buf[n] = '\0';
        return p < end;
    }
    return 0;
}

static int tag_is(const xml_file *x, size_t p, const char *name)
{
    size_t n = strlen(name);
    return p + n < x->t.size && memcmp(x->t.d + p, name, n) == 0 &&
           (isspace(x->t.d[p + n]) || x->t.d[p + n] == '>' || x->t.d[p + n] == '/');
}

/* One pass over the elements up to <AppendedData>. */
dr_status xml_scan(xml_file *x)
{
    xml_section section = S_OTHER;
    int depth = 0, in_array = 0;
    size_t p = 0;
    while (p < x->t.size) {
        size_t lt = p;
        while (lt < x->t.size && x->t.d[lt] != '<')
            lt++;
        if (lt >= x->t.size)
            break;
        if (lt + 3 < x->t.size && memcmp(x->t.d + lt, "<!--", 4) == 0) {
            size_t e = vof_text_find(&x->t, lt + 4, "-->");
            if (e >= x->t.size)
                return xml_fail(x, lt, "a comment is not closed with -->");
            p = e + 3;
            continue;
        }
        if (lt + 1 < x->t.size && x->t.d[lt + 1] == '?') {
            size_t e = vof_text_find(&x->t, lt + 2, "?>");
            if (e >= x->t.size)
                return xml_fail(x, lt, "<? is not closed with ?>");
            p = e + 2;
            continue;
        }
        size_t gt = lt + 1;
        unsigned char q = 0;
        while (gt < x->t.size && (q || x->t.d[gt] != '>')) {
            if (!q && (x->t.d[gt] == '"' || x->t.d[gt] == '\''))
                q = x->t.d[gt];
            else if (q && x->t.d[gt] == q)
                q = 0;
            gt++;
        }
        if (gt >= x->t.size)
            return xml_fail(x, lt, "a tag is not closed with '>'");
        int closing = x->t.d[lt + 1] == '/';
        int empty = x->t.d[gt - 1] == '/';
        size_t nm = lt + 1 + (size_t)closing;
        if (closing) {
            depth--;
            if (tag_is(x, nm, "DataArray")) {
                if (!in_array)
                    return xml_fail(x, lt, "</DataArray> without <DataArray>");
                x->arrays[x->array_count - 1].body_end = lt;
                in_array = 0;
            } else if (tag_is(x, nm, "Points") || tag_is(x, nm, "Cells") ||
                       tag_is(x, nm, "CellData") || tag_is(x, nm, "Coordinates")) {
                section = S_OTHER;
            }
            if (depth < 0)
                return xml_fail(x, lt, "a closing tag without its opening tag");
            p = gt + 1;
            continue;
        }
        if (in_array)
            return xml_fail(x, lt, "an element inside a DataArray");
        if (!empty)
            depth++;
        if (depth > 64)
            return xml_fail(x, lt, "elements nested more than 64 deep");
        if (tag_is(x, nm, "VTKFile")) {
            x->file_tag = lt;
            x->file_tag_end = gt;
        } else if (tag_is(x, nm, "ImageData") || tag_is(x, nm, "RectilinearGrid") ||
                   tag_is(x, nm, "UnstructuredGrid")) {
            x->grid = x->t.d[nm] == 'I' ? 1 : x->t.d[nm] == 'R' ? 2 : 3;
            x->grid_tag = lt;
            x->grid_tag_end = gt;
        } else if (tag_is(x, nm, "Piece")) {
            x->pieces++;
            x->piece_tag = lt;
            x->piece_tag_end = gt;
        } else if (tag_is(x, nm, "Points")) {
            section = S_POINTS;
        } else if (tag_is(x, nm, "Cells")) {
            section = S_CELLS;
        } else if (tag_is(x, nm, "CellData")) {
            section = S_CELLDATA;
        } else if (tag_is(x, nm, "Coordinates")) {
            section = S_COORDS;
        } else if (tag_is(x, nm, "DataArray")) {
            if (x->array_count == XML_MAX_ARRAYS)
                return xml_fail(x, lt, "more than %d DataArrays", XML_MAX_ARRAYS);
            xml_array *a = &x->arrays[x->array_count++];
            a->section = section;
            a->tag = lt;
            a->tag_end = gt;
            a->body = a->body_end = gt + 1;
            in_array = !empty;
        } else if (tag_is(x, nm, "AppendedData")) {
            char enc[32] = "raw";
            xml_attr(x, lt, gt, "encoding", enc, sizeof enc);
            x->appended_b64 = strcmp(enc, "base64") == 0;
            if (!x->appended_b64 && strcmp(enc, "raw") != 0)
                return xml_fail(x, lt, "AppendedData encoding \"%s\" (raw or base64)", enc);
            size_t u = gt + 1;
            while (u < x->t.size && x->t.d[u] != '_')
                u++;
            if (u >= x->t.size)
                return xml_fail(x, gt, "AppendedData: no '_' before the data");
            x->has_appended = 1;
            x->appended = u + 1;
            if (!x->appended_b64)
                vof_text_binary_from(&x->t, x->appended);
            /* Raw data may hold any byte: its end is the last </AppendedData>. */
            size_t e = x->t.size;
            for (size_t i = x->t.size; i-- > x->appended;)
                if (x->t.d[i] == '<' && i + 15 <= x->t.size &&
                    memcmp(x->t.d + i, "</AppendedData>", 15) == 0) {
                    e = i;
                    break;
                }
            x->appended_end = e;
            return DR_OK;
        }
        p = gt + 1;
    }
    if (in_array)
        return xml_fail(x, x->t.size, "a DataArray is not closed");
    return DR_OK;
}
