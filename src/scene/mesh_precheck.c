/* mesh_precheck.c — the checks a mesh file passes before assimp sees it.
 *
 * assimp 5.2 trusts what a file declares: a PLY header without end_header
 * makes it loop forever, a 160-byte PLY declaring 10^9 vertices makes it
 * allocate gigabytes, and a binary STL whose triangle count wraps around
 * 32 bits passes its own size test. So the header is read here first and
 * every declared count is held against the bytes the file really has: after
 * this, what assimp allocates is bounded by a small multiple of the file's
 * size. Messages name the file and the header line (1-based) or the count.
 */
#include "scene_internal.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* A PLY header longer than this is not a mesh header (real ones are a few
 * hundred bytes). */
enum { PLY_HEADER_MAX = 1 << 16, PLY_MAX_ELEMENTS = 64, PLY_MAX_PROPERTIES = 256 };

typedef struct ply_element {
    char name[64];
    unsigned long long count;
    unsigned long long min_bytes; /* per item: binary, fixed sizes and list counts */
    unsigned properties;
} ply_element;

/* Bytes of a PLY scalar type; 0 when it is not one. */
static unsigned ply_type_size(const char *t)
{
    static const struct {
        const char *name;
        unsigned size;
    } types[] = {
        {"char", 1},   {"uchar", 1},  {"int8", 1},    {"uint8", 1},   {"short", 2},
        {"ushort", 2}, {"int16", 2},  {"uint16", 2},  {"int", 4},     {"uint", 4},
        {"int32", 4},  {"uint32", 4}, {"float", 4},   {"float32", 4}, {"double", 8},
        {"float64", 8},
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].name, t) == 0)
            return types[i].size;
    return 0;
}

static int ply_integer_type(const char *t)
{
    return ply_type_size(t) != 0 && strncmp(t, "float", 5) != 0 && strcmp(t, "double") != 0;
}

/* Splits line (modified) into at most max blank-separated words. */
static int split_words(char *line, char **words, int max)
{
    int n = 0;
    char *p = line;
    while (*p && n < max) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (!*p)
            break;
        words[n++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r')
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

typedef enum ply_format { PLY_ASCII, PLY_BINARY } ply_format;

static dr_status precheck_ply(sc_ctx *ctx, const sc_path *path, const char *file,
                              const unsigned char *bytes, size_t size)
{
    if (size < 4 || memcmp(bytes, "ply", 3) != 0 || (bytes[3] != '\n' && bytes[3] != '\r'))
        return sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": not a PLY file (no \"ply\" line)",
                       file);
    size_t limit = size < PLY_HEADER_MAX ? size : PLY_HEADER_MAX;
    /* The header ends with the line "end_header". */
    size_t header_end = 0;
    for (size_t i = 0; i + 10 <= limit && !header_end; i++)
        if ((i == 0 || bytes[i - 1] == '\n') && memcmp(bytes + i, "end_header", 10) == 0) {
            size_t j = i + 10;
            while (j < size && bytes[j] == '\r')
                j++;
            if (j < size && bytes[j] == '\n')
                header_end = j + 1;
            else if (j == size)
                header_end = size;
        }
    if (!header_end)
        return sc_fail(ctx, DR_ERR_PARSE, path,
                       "\"%s\": no \"end_header\" line in the first %zu bytes of the PLY header",
                       file, limit);
    char *header = malloc(header_end + 1);
    if (!header)
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory for the header of \"%s\"", file);
    memcpy(header, bytes, header_end);
    header[header_end] = '\0';

    dr_status s = DR_OK;
    int have_format = 0;
    ply_format format = PLY_ASCII;
    ply_element elements[PLY_MAX_ELEMENTS];
    int element_count = 0;
    int line_no = 0;
    char *save = NULL;
    for (char *line = strtok_r(header, "\n", &save); line && !s;
         line = strtok_r(NULL, "\n", &save)) {
        line_no++;
        char *w[8];
        int n = split_words(line, w, 8);
        if (line_no == 1 || n == 0 || strcmp(w[0], "comment") == 0 ||
            strcmp(w[0], "obj_info") == 0 || strcmp(w[0], "end_header") == 0)
            continue;
        if (strcmp(w[0], "format") == 0) {
            if (n != 3 || strcmp(w[2], "1.0") != 0 ||
                (strcmp(w[1], "ascii") != 0 && strcmp(w[1], "binary_little_endian") != 0 &&
                 strcmp(w[1], "binary_big_endian") != 0))
                s = sc_fail(ctx, DR_ERR_PARSE, path,
                            "\"%s\": header line %d: expected \"format ascii|binary_little_endian|"
                            "binary_big_endian 1.0\"",
                            file, line_no);
            format = strcmp(w[1], "ascii") == 0 ? PLY_ASCII : PLY_BINARY;
            have_format = 1;
        } else if (strcmp(w[0], "element") == 0) {
            char *end = NULL;
            errno = 0;
            unsigned long long count = n == 3 && isdigit((unsigned char)w[2][0])
                                           ? strtoull(w[2], &end, 10)
                                           : 0;
            if (n != 3 || !end || *end || errno || count > UINT32_MAX)
                s = sc_fail(ctx, DR_ERR_PARSE, path,
                            "\"%s\": header line %d: expected \"element NAME COUNT\" with COUNT "
                            "in [0, 4294967295]",
                            file, line_no);
            else if (element_count == PLY_MAX_ELEMENTS)
                s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": more than %d PLY elements", file,
                            PLY_MAX_ELEMENTS);
            else {
                ply_element *e = &elements[element_count++];
                memset(e, 0, sizeof *e);
                snprintf(e->name, sizeof e->name, "%s", w[1]);
                e->count = count;
            }
        } else if (strcmp(w[0], "property") == 0) {
            ply_element *e = element_count ? &elements[element_count - 1] : NULL;
            int list = n >= 2 && strcmp(w[1], "list") == 0;
            int ok = e && (list ? n == 5 && ply_integer_type(w[2]) && ply_type_size(w[3])
                                : n == 3 && ply_type_size(w[1]));
            if (!ok)
                s = sc_fail(ctx, DR_ERR_PARSE, path,
                            "\"%s\": header line %d: expected \"property TYPE NAME\" or "
                            "\"property list COUNT_TYPE ITEM_TYPE NAME\" after an element",
                            file, line_no);
            else if (e->properties == PLY_MAX_PROPERTIES)
                s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": element \"%s\" has more than %d "
                            "properties", file, e->name, PLY_MAX_PROPERTIES);
            else {
                e->properties++;
                /* A list costs at least its count (it may be empty). */
                e->min_bytes += ply_type_size(list ? w[2] : w[1]);
            }
        } else {
            s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": header line %d: unknown keyword \"%s\"",
                        file, line_no, w[0]);
        }
    }
    free(header);
    if (s)
        return s;
    if (!have_format)
        return sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": the PLY header has no \"format\" line",
                       file);
    /* Every declared item must fit in the bytes after the header: at least
     * its fixed-size fields in binary, at least one character and a blank
     * per property in ASCII. */
    unsigned long long have = (unsigned long long)(size - header_end), need = 0;
    for (int i = 0; i < element_count; i++) {
        const ply_element *e = &elements[i];
        if (e->count && e->properties == 0)
            return sc_fail(ctx, DR_ERR_PARSE, path,
                           "\"%s\": element \"%s\" declares %llu items with no properties", file,
                           e->name, e->count);
        unsigned long long per = format == PLY_BINARY ? e->min_bytes : 2ull * e->properties;
        need += e->count * per; /* < 2^32 * 2^11 * 64 elements: no overflow */
    }
    if (format == PLY_ASCII && need > 0)
        need -= 1; /* the last line may lack its newline */
    if (need > have) {
        char list[256] = "";
        for (int i = 0; i < element_count; i++) {
            size_t len = strlen(list);
            if (sizeof list - len < 80)
                break; /* a long list is cut, never overflowed */
            snprintf(list + len, sizeof list - len, "%s%llu %.40s", i ? ", " : "",
                     elements[i].count, elements[i].name);
        }
        return sc_fail(ctx, DR_ERR_PARSE, path,
                       "\"%s\": the PLY header declares %s, which need at least %llu bytes; the "
                       "file has %llu after the header (truncated, or a wrong count)",
                       file, list, need, have);
    }
    return DR_OK;
}

static dr_status precheck_stl(sc_ctx *ctx, const sc_path *path, const char *file,
                              const unsigned char *bytes, size_t size)
{
    if (size >= 84) {
        uint32_t count = (uint32_t)bytes[80] | (uint32_t)bytes[81] << 8 |
                         (uint32_t)bytes[82] << 16 | (uint32_t)bytes[83] << 24;
        unsigned long long want = 84ull + 50ull * count;
        if (want == size)
            return DR_OK; /* binary, and exactly the size it declares */
        /* assimp computes 84 + 50·count in 32 bits: a count that wraps to
         * the file's size would pass its own test. */
        if ((uint32_t)want == (uint32_t)size)
            return sc_fail(ctx, DR_ERR_PARSE, path,
                           "\"%s\": binary STL declares %u triangles (%llu bytes); the file has "
                           "%zu",
                           file, count, want, size);
    }
    size_t i = 0;
    while (i < size && isspace(bytes[i]))
        i++;
    if (size - i >= 5 && strncasecmp((const char *)bytes + i, "solid", 5) == 0)
        return DR_OK; /* ASCII: no counts to check */
    if (size < 84)
        return sc_fail(ctx, DR_ERR_PARSE, path,
                       "\"%s\": %zu bytes is neither an ASCII STL (\"solid ...\") nor a binary "
                       "STL (at least 84 bytes)",
                       file, size);
    uint32_t count = (uint32_t)bytes[80] | (uint32_t)bytes[81] << 8 |
                     (uint32_t)bytes[82] << 16 | (uint32_t)bytes[83] << 24;
    return sc_fail(ctx, DR_ERR_PARSE, path,
                   "\"%s\": binary STL declares %u triangles (%llu bytes); the file has %zu "
                   "(truncated or not an STL)",
                   file, count, 84ull + 50ull * count, size);
}

dr_status sc_mesh_precheck(sc_ctx *ctx, const sc_path *path, const char *file,
                           const unsigned char *bytes, size_t size)
{
    const char *dot = strrchr(file, '.');
    if (dot && strcasecmp(dot, ".ply") == 0)
        return precheck_ply(ctx, path, file, bytes, size);
    if (dot && strcasecmp(dot, ".stl") == 0)
        return precheck_stl(ctx, path, file, bytes, size);
    /* OBJ declares no counts; assimp reads it line by line, and the file IO
     * of mesh_import.c keeps it from opening anything else (mtllib). */
    return DR_OK;
}
