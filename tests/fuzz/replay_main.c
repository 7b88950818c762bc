/* replay_main.c — replays a target's corpus (tests/corpus/<target>/) as a
 * test, without libFuzzer. argv[1] is the corpus directory; its MANIFEST
 * says what each input must give:
 *
 *     # comment
 *     FILE EXPECT [MESSAGE]
 *     truncate FILE EXPECT
 *
 * EXPECT is ok, invalid, parse, io, nomem, unsupported, backend, nonfinite
 * (that dr_status), fail (any failure) or any; MESSAGE, the rest of the line, is a
 * text the error message must contain (where the place or the words
 * matter). "truncate" runs every proper prefix of FILE (0 .. size - 1
 * bytes), each of which must give EXPECT. For every input, a failure must
 * carry a message naming the input's place (fuzz_target_place), and an
 * accepted scene must render to finite values in every channel (the
 * property of fuzz_common.h). Every file of the directory must be in the
 * MANIFEST, so a new find cannot sit there without its expectation. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

/* Under AddressSanitizer, unwind every allocation fully: the libraries the
 * corpus reaches (assimp, OpenImageIO) have no frame pointers, and the
 * suppressions of their leaks (tests/sanitizers/lsan.supp) match only a
 * whole stack. ASAN_OPTIONS, when it says otherwise, still wins. */
const char *__asan_default_options(void);
const char *__asan_default_options(void)
{
    return "fast_unwind_on_malloc=0";
}

typedef struct tally {
    size_t inputs, prefixes, accepted, prefixes_accepted, rendered, failed;
} tally;

static const struct {
    const char *word;
    int status; /* a dr_status, or -1 fail, -2 any */
} expectations[] = {
    {"ok", DR_OK},           {"invalid", DR_ERR_INVALID}, {"parse", DR_ERR_PARSE},
    {"io", DR_ERR_IO},       {"nomem", DR_ERR_NOMEM},     {"unsupported", DR_ERR_UNSUPPORTED},
    {"backend", DR_ERR_BACKEND}, {"nonfinite", DR_ERR_NONFINITE}, {"fail", -1},
    {"any", -2},
};

static int parse_expect(const char *word, int *status)
{
    for (size_t i = 0; i < sizeof expectations / sizeof expectations[0]; i++)
        if (strcmp(word, expectations[i].word) == 0) {
            *status = expectations[i].status;
            return 1;
        }
    return 0;
}

static unsigned char *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0, got;
    unsigned char *buf = malloc(cap);
    while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            unsigned char *grown = realloc(buf, cap *= 2);
            if (!grown)
                free(buf);
            buf = grown;
        }
    }
    fclose(f);
    *size = n;
    return buf;
}

/* Runs one input; prints and counts a failure. `render`: check the
 * property on an accepted scene. */
static void check_one(const char *what, const unsigned char *data, size_t size, int expect,
                      const char *needle, int render, tally *t)
{
    fuzz_outcome out;
    fuzz_target_run(data, size, &out);
    const char *problem = NULL;
    char detail[DR_ERROR_MESSAGE_SIZE + 64] = "";
    int status_ok = expect == -2 || (expect == -1 ? out.status != DR_OK : (int)out.status == expect);
    if (!status_ok)
        problem = "unexpected status";
    else if (out.status != DR_OK &&
             (!out.err.message[0] || !strstr(out.err.message, fuzz_target_place)))
        problem = "the message does not name the input's place";
    else if (needle && needle[0] && !strstr(out.err.message, needle))
        problem = "the message lacks the expected text";
    if (out.status == DR_OK) {
        if (render)
            t->accepted++;
        else
            t->prefixes_accepted++;
    }
    if (out.status == DR_OK && out.scene) {
        int rendered = 0;
        dr_error err;
        dr_error_clear(&err);
        if (render && !problem && !fuzz_scene_renders_finite(out.scene, &rendered, &err)) {
            problem = "an accepted scene renders non-finite values";
            snprintf(detail, sizeof detail, " (%s)", err.message);
        }
        t->rendered += (size_t)rendered;
    }
    if (problem) {
        t->failed++;
        printf("FAIL: %s: %s: got %s \"%s\"%s\n", what, problem, dr_status_name(out.status),
               out.err.message, detail);
    }
    dr_scene_destroy(out.scene);
}

/* 1 when name is one of the manifest's files. */
static int listed(char (*names)[256], size_t count, const char *name)
{
    for (size_t i = 0; i < count; i++)
        if (strcmp(names[i], name) == 0)
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
        return 2;
    }
    const char *corpus = argv[1];
    char path[4096];
    snprintf(path, sizeof path, "%s/MANIFEST", corpus);
    FILE *manifest = fopen(path, "r");
    if (!manifest) {
        printf("FAIL: %s: cannot open\n", path);
        return 1;
    }
    tally t = {0, 0, 0, 0, 0, 0};
    enum { MAX_FILES = 4096 };
    static char names[MAX_FILES][256];
    size_t name_count = 0;
    char line[2048];
    int line_no = 0;
    while (fgets(line, sizeof line, manifest)) {
        line_no++;
        line[strcspn(line, "\r\n")] = '\0';
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '\0' || *p == '#')
            continue;
        char first[256] = "", file[256] = "", word[32] = "";
        int used = 0;
        if (sscanf(p, "%255s %n", first, &used) != 1)
            continue;
        int truncate = strcmp(first, "truncate") == 0;
        const char *rest = p + used;
        int used2 = 0;
        if (truncate) {
            if (sscanf(rest, "%255s %31s %n", file, word, &used2) != 2) {
                printf("FAIL: MANIFEST:%d: expected \"truncate FILE EXPECT\"\n", line_no);
                t.failed++;
                continue;
            }
        } else {
            snprintf(file, sizeof file, "%s", first);
            if (sscanf(rest, "%31s %n", word, &used2) != 1) {
                printf("FAIL: MANIFEST:%d: expected \"FILE EXPECT [MESSAGE]\"\n", line_no);
                t.failed++;
                continue;
            }
        }
        const char *needle = rest + used2;
        int expect = 0;
        if (!parse_expect(word, &expect)) {
            printf("FAIL: MANIFEST:%d: unknown expectation \"%s\"\n", line_no, word);
            t.failed++;
            continue;
        }
        if (name_count < MAX_FILES && !listed(names, name_count, file))
            snprintf(names[name_count++], sizeof names[0], "%s", file);
        snprintf(path, sizeof path, "%s/%s", corpus, file);
        size_t size = 0;
        unsigned char *data = read_file(path, &size);
        if (!data) {
            printf("FAIL: MANIFEST:%d: cannot read %s\n", line_no, path);
            t.failed++;
            continue;
        }
        if (truncate) {
            for (size_t n = 0; n < size; n++) {
                char what[512];
                snprintf(what, sizeof what, "%s cut to %zu bytes", file, n);
                check_one(what, data, n, expect, needle, 0, &t);
                t.prefixes++;
            }
        } else {
            check_one(file, data, size, expect, needle, 1, &t);
            t.inputs++;
        }
        free(data);
    }
    fclose(manifest);
    DIR *d = opendir(corpus);
    struct dirent *e;
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "MANIFEST") == 0)
            continue;
        if (!listed(names, name_count, e->d_name)) {
            printf("FAIL: %s/%s is not in the MANIFEST (give it its expected status)\n",
                   corpus, e->d_name);
            t.failed++;
        }
    }
    if (d)
        closedir(d);
    printf("corpus %s: %zu inputs (%zu accepted, %zu of them scenes rendered with every "
           "channel finite) and %zu truncated prefixes (%zu accepted) replayed; %zu failed\n",
           fuzz_target_name, t.inputs, t.accepted, t.rendered, t.prefixes, t.prefixes_accepted,
           t.failed);
    return t.failed ? 1 : 0;
}
