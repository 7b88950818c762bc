/* test_suite_page.c — the suite's HTML page (dr_suite_page_*, dropref
 * validate --html) on the oracle only (no GL needed):
 *   - a case whose name and description hold HTML's special characters
 *     comes out escaped in the text and as a plain file name in its images;
 *   - a case that ran has its three images (reference, test, heatmap) as
 *     PNG files, a failed case shows its broken limits, a case that could
 *     not run shows why and has no image;
 *   - every src= and data-flip= of the page names a file in the folder
 *     (the page is one static folder);
 *   - the page carries src/validate/page_assets.html byte for byte (the one
 *     source of the style sheet and script the report shares);
 *   - no temporary file is left; a folder that is a file, or whose parent
 *     is missing, is an error that names it.
 * The browser test (tests/page) checks that the page loads in Chromium.
 *
 * Usage: test_suite_page SOURCE_ROOT
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dropref/dr_suite.h"
#include "harness.h"

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        text = NULL;
    }
    if (text)
        text[n] = '\0';
    fclose(f);
    return text;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) == EOF || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(EXIT_FAILURE);
    }
}

static int is_png(const char *dir, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    unsigned char magic[8] = {0};
    int ok = f && fread(magic, 1, 8, f) == 8 && memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0;
    if (f)
        fclose(f);
    return ok;
}

/* Every value of `attribute="..."` in html names a file in dir. */
static void check_references(const char *html, const char *dir, const char *attribute,
                             int *count)
{
    char key[32];
    snprintf(key, sizeof key, " %s=\"", attribute);
    for (const char *p = strstr(html, key); p; p = strstr(p + 1, key)) {
        const char *start = p + strlen(key), *end = strchr(start, '"');
        if (!end)
            break;
        char name[512];
        snprintf(name, sizeof name, "%.*s", (int)(end - start), start);
        th_check(is_png(dir, name), "%s=\"%s\" names no PNG in %s", attribute, name, dir);
        (*count)++;
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s SOURCE_ROOT\n", argv[0]);
        return 2;
    }
    char dir[256], suite_path[512], page_dir[512], scene[1024];
    snprintf(dir, sizeof dir, "/tmp/test_suite_page_XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    snprintf(scene, sizeof scene, "%s/tests/validate/scenes/off_axis_view_axis.json", argv[1]);
    snprintf(suite_path, sizeof suite_path, "%s/suite.json", dir);
    char suite_text[4096];
    snprintf(suite_text, sizeof suite_text,
             "{\"format\": \"dropref-suite/1\", \"description\": \"suite <desc> & more\",\n"
             " \"cases\": [\n"
             "  {\"name\": \"a <b> & \\\"c\\\"\", \"description\": \"case <i>one</i>\",\n"
             "   \"scene\": \"%s\", \"backends\": [\"model-exact\", \"model\"], \"spp\": 1},\n"
             "  {\"name\": \"tight\", \"scene\": \"%s\", \"backends\": [\"model-exact\", "
             "\"model\"],\n"
             "   \"spp\": 1, \"thresholds\": {\"beauty\": {\"all\": {\"max_abs\": 0}}}},\n"
             "  {\"name\": \"missing\", \"scene\": \"nope.json\"}]}\n",
             scene, scene);
    write_text(suite_path, suite_text);
    snprintf(page_dir, sizeof page_dir, "%s/page", dir);

    dr_error err = {0};
    dr_suite *suite = NULL;
    if (dr_suite_load(suite_path, &suite, &err) != DR_OK) {
        printf("dr_suite_load: %s\n", err.message);
        return EXIT_FAILURE;
    }
    dr_suite_page *page = NULL;
    th_check(dr_suite_page_create(suite, page_dir, &page, &err) == DR_OK, "page_create: %s",
             err.message);
    for (size_t i = 0; page && i < dr_suite_case_count(suite); i++) {
        dr_suite_result *r = NULL;
        th_check(dr_suite_run_case(suite, i, &r, &err) == DR_OK, "run case %zu: %s", i,
                 err.message);
        th_check(dr_suite_page_add(page, r, &err) == DR_OK, "page_add %zu: %s", i, err.message);
        dr_suite_result_destroy(r);
    }
    th_check(page && dr_suite_page_write(page, &err) == DR_OK, "page_write: %s", err.message);
    dr_suite_page_destroy(page);

    char path[1024];
    snprintf(path, sizeof path, "%s/index.html", page_dir);
    char *html = read_all(path);
    th_check(html != NULL, "no %s", path);
    if (html) {
        th_check(strstr(html, "a &lt;b&gt; &amp; &quot;c&quot;") != NULL,
                 "the case name is not escaped");
        th_check(strstr(html, "a <b>") == NULL, "the raw case name is in the page");
        th_check(strstr(html, "suite &lt;desc&gt; &amp; more") != NULL,
                 "the suite's description is missing or not escaped");
        th_check(strstr(html, "case &lt;i&gt;one&lt;/i&gt;") != NULL,
                 "the case's description is missing or not escaped");
        th_check(strstr(html, "1 of 3 cases passed") != NULL, "the summary count is wrong");
        th_check(strstr(html, "could not run") != NULL && strstr(html, "nope.json") != NULL,
                 "the case that could not run does not say why");
        th_check(strstr(html, "beauty/all max_abs") != NULL && strstr(html, "broken") != NULL,
                 "the failed case does not show its broken limit");
        int srcs = 0, flips = 0;
        check_references(html, page_dir, "src", &srcs);
        check_references(html, page_dir, "data-flip", &flips);
        printf("images referenced: %d src, %d flips (expected 6 and 2)\n", srcs, flips);
        th_check(srcs == 6 && flips == 2, "%d images and %d flips in the page", srcs, flips);
        th_check(is_png(page_dir, "case-01-a__b_____c_-reference.png") &&
                     is_png(page_dir, "case-01-a__b_____c_-test.png") &&
                     is_png(page_dir, "case-01-a__b_____c_-heatmap.png"),
                 "case 1's images are not named case-01-a__b_____c_-*.png");
        char assets_path[1024];
        snprintf(assets_path, sizeof assets_path, "%s/src/validate/page_assets.html", argv[1]);
        char *assets = read_all(assets_path);
        th_check(assets && strstr(html, assets) != NULL,
                 "the page does not carry %s byte for byte", assets_path);
        free(assets);
        free(html);
    }
    DIR *d = opendir(page_dir);
    int files = 0, temporaries = 0, of_case_3 = 0;
    for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.')
            continue;
        files++;
        temporaries += strstr(e->d_name, ".tmp") != NULL;
        of_case_3 += strncmp(e->d_name, "case-03", 7) == 0;
    }
    if (d)
        closedir(d);
    printf("files in the page's folder: %d (expected 7)\n", files);
    th_check(files == 7 && temporaries == 0 && of_case_3 == 0,
             "%d files, %d temporaries, %d images of the case that did not run", files,
             temporaries, of_case_3);

    /* A folder that is a file, and one whose parent does not exist. */
    dr_suite_page *bad = NULL;
    th_check(dr_suite_page_create(suite, path, &bad, &err) == DR_ERR_IO &&
                 strstr(err.message, path) && strstr(err.message, "not a directory"),
             "a file as the folder: %s", err.message);
    snprintf(path, sizeof path, "%s/no/such", dir);
    th_check(dr_suite_page_create(suite, path, &bad, &err) == DR_ERR_IO &&
                 strstr(err.message, path),
             "a missing parent: %s", err.message);
    printf("errors: %s\n", err.message);
    dr_suite_destroy(suite);
    char command[600];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (system(command) != 0)
        printf("could not remove %s\n", dir);
    return th_finish("test_suite_page");
}
