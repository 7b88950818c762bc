/* exr_header_sizes.c — the declared size of every header attribute of an
 * OpenEXR file held to the bytes the file has (exr_header_sizes.h). */
#include "exr_header_sizes.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* OpenEXR names are at most 255 bytes with the long-names flag, 31 without;
 * the longer bound is applied to both (the check is about sizes). */
enum { NAME_MAX_BYTES = 255 };
#define MULTIPART_FLAG 0x1000u

/* Reads a NUL-terminated name of at most NAME_MAX_BYTES: 1 on success, 0
 * at the end of the file, -1 when it is longer. */
static int read_name(FILE *f, char name[NAME_MAX_BYTES + 1])
{
    for (int i = 0; i <= NAME_MAX_BYTES; i++) {
        int c = fgetc(f);
        if (c == EOF)
            return 0;
        name[i] = (char)c;
        if (c == '\0')
            return 1;
    }
    return -1;
}

static void printable(const char *name, char out[64])
{
    size_t k = 0;
    for (size_t i = 0; name[i] && k + 5 < 64; i++) {
        unsigned char c = (unsigned char)name[i];
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\')
            out[k++] = (char)c;
        else
            k += (size_t)snprintf(out + k, 64 - k, "\\x%02x", c);
    }
    out[k] = '\0';
}

static dr_status walk(FILE *f, const char *path, long long file_size, dr_error *err)
{
    unsigned char head[8];
    if (fread(head, 1, 8, f) != 8)
        return dr_error_set(err, DR_ERR_PARSE, "%s: the EXR ends inside its version field",
                            path);
    uint32_t flags = (uint32_t)head[4] | (uint32_t)head[5] << 8 | (uint32_t)head[6] << 16 |
                     (uint32_t)head[7] << 24;
    int multipart = (flags & MULTIPART_FLAG) != 0;
    char name[NAME_MAX_BYTES + 1], type[NAME_MAX_BYTES + 1];
    for (;;) {
        int attributes = 0;
        for (;;) {
            long long at = ftell(f);
            int got = read_name(f, name);
            if (got == 0)
                return dr_error_set(err, DR_ERR_PARSE,
                                    "%s: byte offset %lld: the file ends inside the header "
                                    "(before its terminating NUL)",
                                    path, at);
            if (got < 0)
                return dr_error_set(err, DR_ERR_PARSE,
                                    "%s: byte offset %lld: an attribute name longer than %d "
                                    "bytes",
                                    path, at, NAME_MAX_BYTES);
            if (!name[0])
                break; /* the end of this header */
            unsigned char size_bytes[4];
            if (read_name(f, type) != 1 || fread(size_bytes, 1, 4, f) != 4) {
                char shown[64];
                printable(name, shown);
                return dr_error_set(err, DR_ERR_PARSE,
                                    "%s: byte offset %lld: attribute \"%s\": the file ends "
                                    "inside its type or size",
                                    path, at, shown);
            }
            int32_t size = (int32_t)((uint32_t)size_bytes[0] | (uint32_t)size_bytes[1] << 8 |
                                     (uint32_t)size_bytes[2] << 16 |
                                     (uint32_t)size_bytes[3] << 24);
            long long left = file_size - ftell(f);
            if (size < 0 || (long long)size > left) {
                char shown[64];
                printable(name, shown);
                return dr_error_set(err, DR_ERR_PARSE,
                                    "%s: byte offset %lld: attribute \"%s\" declares %d "
                                    "bytes, but only %lld are left in the file",
                                    path, at, shown, size, left);
            }
            if (fseek(f, size, SEEK_CUR) != 0)
                return dr_error_set(err, DR_ERR_IO, "%s: cannot seek in the file", path);
            attributes++;
        }
        /* A single-part file has one header; in a multi-part file an empty
         * header (a lone NUL) ends the list. */
        if (!multipart || attributes == 0)
            return DR_OK;
    }
}

dr_status dr_exr_check_header_sizes(const char *path, dr_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return dr_error_set(err, DR_ERR_IO, "%s: cannot open the file", path);
    struct stat st;
    dr_status s;
    if (fstat(fileno(f), &st) != 0)
        s = dr_error_set(err, DR_ERR_IO, "%s: cannot read the file's size", path);
    else
        s = walk(f, path, (long long)st.st_size, err);
    fclose(f);
    return s;
}
