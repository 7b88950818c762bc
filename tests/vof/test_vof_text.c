/* test_vof_text.c — what the three VoF readers share (src/vof/vof_text.h,
 * vof_bytes.c, vof_codec.c's number loading): the line and column of every
 * byte of random texts against a reference that splits the text into lines
 * first; the one error function (line:column in text, the byte offset in
 * and after binary data); the tokens; a file loaded as is and gunzipped,
 * with the budget given back; binary numbers of every size in both byte
 * orders against values stored by memcpy. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "harness.h"
#include "vof_internal.h"
#include "vof_text.h"

/* Reference: the start offset of each line, then the line holding `at`. */
static void reference_where(const unsigned char *d, size_t size, size_t at, size_t *line,
                            size_t *column)
{
    size_t starts[4096], n = 0;
    starts[n++] = 0;
    for (size_t i = 0; i < size; i++)
        if (d[i] == '\n')
            starts[n++] = i + 1;
    size_t l = n;
    while (l > 1 && starts[l - 1] > at)
        l--;
    *line = l;
    *column = at - starts[l - 1] + 1;
}

static void test_where(void)
{
    static const char alphabet[] = "ab \n\t(x\r";
    int bad = 0;
    size_t positions = 0;
    for (unsigned seed = 0; seed < 200; seed++) {
        th_rng rng = th_rng_seeded(seed);
        unsigned char text[600];
        size_t size = (size_t)(th_uniform(&rng) * 590);
        for (size_t i = 0; i < size; i++)
            text[i] = (unsigned char)alphabet[(size_t)(th_uniform(&rng) * 8)];
        text[size] = '\0';
        vof_text t;
        vof_text_init(&t, "t", text, size, NULL);
        for (size_t at = 0; at <= size; at++, positions++) {
            size_t l, c, rl, rc;
            vof_text_where(&t, at, &l, &c);
            reference_where(text, size, at, &rl, &rc);
            if (l != rl || c != rc) {
                if (!bad++)
                    printf("FAIL: seed %u byte %zu: %zu:%zu, reference %zu:%zu\n", seed, at, l, c,
                           rl, rc);
            }
        }
        size_t l, c, rl, rc;
        vof_text_where(&t, size + 50, &l, &c); /* past the end: clamped */
        reference_where(text, size, size, &rl, &rc);
        bad += l != rl || c != rc;
    }
    printf("vof_text_where: %zu positions, %d differ from the reference\n", positions, bad);
    th_check(bad == 0, "line and column of every byte");
}

static void test_fail(void)
{
    static const unsigned char text[] = "line one\n  two\n\0\1\2 binary\nfour";
    size_t size = sizeof text - 1;
    dr_error err;
    vof_text t;
    vof_text_init(&t, "case/points", text, size, &err);
    dr_status st = vof_text_fail(&t, DR_ERR_PARSE, 11, "expected %s", "x");
    th_check(st == DR_ERR_PARSE && strcmp(err.message, "case/points:2:3: expected x") == 0,
             "text position: %s", err.message);
    vof_text_fail(&t, DR_ERR_UNSUPPORTED, 0, "first");
    th_check(err.status == DR_ERR_UNSUPPORTED && strcmp(err.message, "case/points:1:1: first") == 0,
             "status and first byte: %s", err.message);
    vof_text_binary_from(&t, 20);
    vof_text_binary_from(&t, 16); /* the earliest wins */
    vof_text_binary_from(&t, 30);
    vof_text_fail(&t, DR_ERR_PARSE, 15, "before");
    th_check(strcmp(err.message, "case/points:3:1: before") == 0, "before binary data: %s",
             err.message);
    vof_text_fail(&t, DR_ERR_PARSE, 16, "at");
    th_check(strcmp(err.message, "case/points: byte offset 16: at") == 0,
             "binary data: byte offset: %s", err.message);
    vof_text_fail(&t, DR_ERR_PARSE, size + 9, "end");
    char want[64];
    snprintf(want, sizeof want, "case/points: byte offset %zu: end", size);
    th_check(strcmp(err.message, want) == 0, "past the end: clamped: %s", err.message);
}

static void test_tokens(void)
{
    static const unsigned char text[] =
        "  word(x) 123 99999999999999999999999 -1.5e3x ( // c\n /* y */ 7 \"q\"\n\1rest";
    vof_text t;
    vof_text_init(&t, "t", text, sizeof text - 1, NULL);
    char buf[32];
    th_check(vof_text_word(&t, "()", buf, sizeof buf) == 4 && strcmp(buf, "word") == 0,
             "word up to a stop: %s", buf);
    th_check(vof_text_word(&t, "()", buf, sizeof buf) == 0 && t.d[t.pos] == '(',
             "a stop is no word");
    th_check(vof_text_char(&t, '(') && vof_text_word(&t, NULL, buf, sizeof buf) == 2 &&
                 strcmp(buf, "x)") == 0,
             "without stops only blanks end a word: %s", buf);
    size_t n = 0;
    th_check(vof_text_count(&t, &n) && n == 123, "count %zu", n);
    size_t at = t.pos;
    th_check(!vof_text_count(&t, &n) && t.pos == at + 1 && t.d[t.pos] == '9',
             "an overflowing count is none; the cursor at it");
    vof_text_word(&t, NULL, buf, sizeof buf);
    double x = 0;
    th_check(vof_text_real(&t, &x) && x == -1500.0 && t.d[t.pos] == 'x', "real %g", x);
    t.pos++;
    th_check(!vof_text_count(&t, &n) && t.d[t.pos] == '(', "no count at punctuation");
    th_check(vof_text_char(&t, '(') && !vof_text_char(&t, '7') && t.d[t.pos] == '/',
             "comments are not blanks unless asked");
    t.comments = 1;
    th_check(vof_text_count(&t, &n) && n == 7, "comments skipped: count %zu", n);
    vof_text_skip_blank(&t);
    vof_text_describe(&t, buf, sizeof buf);
    th_check(strcmp(buf, "\"\"q\"\"") == 0, "describe: %s", buf);
    vof_text_next_line(&t);
    vof_text_describe(&t, buf, sizeof buf);
    th_check(strcmp(buf, "\"?rest\"") == 0, "unprintable bytes described as ?: %s", buf);
    size_t found = vof_text_find(&t, 0, "rest");
    th_check(found == sizeof text - 5 && vof_text_find(&t, 0, "none") == t.size,
             "find: %zu", found);
    t.pos = t.size;
    vof_text_describe(&t, buf, sizeof buf);
    th_check(strcmp(buf, "the end of the file") == 0 && !vof_text_real(&t, &x), "the end: %s",
             buf);
}

static void test_numbers(void)
{
    /* Values stored by memcpy in the host's order; the loader is told the
     * host's order, then the bytes reversed and the other order. */
    const uint16_t one = 1;
    int host_big = *(const unsigned char *)&one == 0;
    struct {
        int size, is_float, is_signed;
        double want;
        unsigned char bytes[8];
    } c[8];
    int8_t i8 = -1;
    uint16_t u16 = 65535;
    int32_t i32 = INT32_MIN;
    uint32_t u32 = 4000000000u;
    int64_t i64 = -(INT64_C(1) << 53);
    uint64_t u64 = UINT64_C(1) << 63;
    float f = 1.5f;
    double d = 3.141592653589793;
    int k = 0;
#define CASE(v, fl, sg)                                                                            \
    do {                                                                                       \
        c[k].size = (int)sizeof v;                                                             \
        c[k].is_float = fl;                                                                    \
        c[k].is_signed = sg;                                                                   \
        c[k].want = (double)v;                                                                 \
        memcpy(c[k].bytes, &v, sizeof v);                                                      \
        k++;                                                                                   \
    } while (0)
    CASE(i8, 0, 1);
    CASE(u16, 0, 0);
    CASE(i32, 0, 1);
    CASE(u32, 0, 0);
    CASE(i64, 0, 1);
    CASE(u64, 0, 0);
    CASE(f, 1, 1);
    CASE(d, 1, 1);
#undef CASE
    for (int i = 0; i < k; i++) {
        double got = vof_load_number(c[i].bytes, c[i].size, c[i].is_float, c[i].is_signed,
                                     host_big);
        unsigned char rev[8];
        for (int b = 0; b < c[i].size; b++)
            rev[b] = c[i].bytes[c[i].size - 1 - b];
        double got_rev = vof_load_number(rev, c[i].size, c[i].is_float, c[i].is_signed,
                                         !host_big);
        th_check(got == c[i].want && got_rev == c[i].want,
                 "%d-byte %s: %.17g and %.17g, want %.17g", c[i].size,
                 c[i].is_float ? "float" : c[i].is_signed ? "signed" : "unsigned", got, got_rev,
                 c[i].want);
    }
    const unsigned char be[4] = {0x12, 0x34, 0x56, 0x78};
    th_check(vof_load_uint(be, 4, 1) == 0x12345678u && vof_load_uint(be, 4, 0) == 0x78563412u &&
                 vof_load_uint(be, 3, 1) == 0x123456u,
             "unsigned words in both orders");
}

static void test_bytes(void)
{
    char dir[] = "/tmp/dropref_vof_text_XXXXXX";
    if (!th_check(mkdtemp(dir) != NULL, "temporary directory"))
        return;
    char plain[300], gz[300];
    snprintf(plain, sizeof plain, "%s/points", dir);
    snprintf(gz, sizeof gz, "%s/points.gz", dir);
    static const char content[] = "FoamFile {}\n3\n(\n(0 0 0)\n(1 0 0)\n(0 1 0)\n)\n";
    FILE *fp = fopen(plain, "wb");
    fwrite(content, 1, sizeof content - 1, fp);
    fclose(fp);
    gzFile g = gzopen(gz, "wb");
    gzwrite(g, content, (unsigned)(sizeof content - 1));
    gzclose(g);

    dr_error err;
    dr_error_clear(&err);
    vof_budget b = {1 << 20, 0, "case", &err};
    vof_bytes as_is, inflated, copy;
    dr_status s1 = vof_bytes_read(&b, plain, VOF_GUNZIP, &as_is);
    dr_status s2 = vof_bytes_read(&b, gz, VOF_GUNZIP, &inflated);
    th_check(s1 == DR_OK && s2 == DR_OK, "both read: %s", err.message);
    th_check(as_is.size == sizeof content - 1 && memcmp(as_is.data, content, as_is.size) == 0 &&
                 as_is.data[as_is.size] == '\0',
             "plain file as is, a NUL after it");
    th_check(inflated.size == sizeof content - 1 &&
                 memcmp(inflated.data, content, inflated.size) == 0 &&
                 inflated.data[inflated.size] == '\0',
             "gzip file inflated (%zu bytes), a NUL after it", inflated.size);
    vof_bytes raw;
    th_check(vof_bytes_read(&b, gz, VOF_AS_IS, &raw) == DR_OK && raw.size > 2 &&
                 raw.data[0] == 0x1f && raw.data[1] == 0x8b,
             "VOF_AS_IS keeps the gzip bytes");
    th_check(vof_bytes_copy(&b, "mem", content, 5, VOF_GUNZIP, &copy) == DR_OK &&
                 copy.size == 5 && memcmp(copy.data, content, 5) == 0 && copy.data[5] == '\0',
             "bytes in memory copied");
    vof_bytes_free(&b, &as_is);
    vof_bytes_free(&b, &inflated);
    vof_bytes_free(&b, &raw);
    vof_bytes_free(&b, &copy);
    printf("budget after freeing every buffer: %zu bytes (want 0)\n", b.used);
    th_check(b.used == 0 && as_is.data == NULL, "the budget is given back");

    vof_budget small = {16, 0, "case", &err};
    dr_status st = vof_bytes_read(&small, plain, VOF_AS_IS, &as_is);
    th_check(st == DR_ERR_NOMEM && strncmp(err.message, plain, strlen(plain)) == 0 &&
                 strstr(err.message, "memory limit") != NULL && small.used == 0,
             "over the budget: the file is named: %s", err.message);
    snprintf(gz, sizeof gz, "%s/missing", dir);
    st = vof_bytes_read(&b, gz, VOF_AS_IS, &as_is);
    th_check(st == DR_ERR_IO && strstr(err.message, "cannot open") != NULL, "missing file: %s",
             err.message);
    st = vof_bytes_read(&b, dir, VOF_AS_IS, &as_is);
    th_check(st == DR_ERR_IO && strstr(err.message, "is not a readable file") != NULL,
             "a directory: %s", err.message);
    remove(plain);
    snprintf(gz, sizeof gz, "%s/points.gz", dir);
    remove(gz);
    rmdir(dir);
}

int main(void)
{
    test_where();
    test_fail();
    test_tokens();
    test_numbers();
    test_bytes();
    return th_finish("vof_text");
}
