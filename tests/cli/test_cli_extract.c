/* test_cli_extract.c — `dropref extract` as a user runs it: on the OpenFOAM
 * 1912 fixtures of tests/vof/data, the droplets it writes (CSV in shortest round-trip
 * digits, f32 records) are the library's own extraction (dr_vof_extract),
 * value for value; a scene reads the written file back; and every bad
 * command line or input gets its documented exit status (2 usage, 1 the
 * work failed) with a message naming what is wrong, and leaves no output
 * and no temporary file behind.
 *
 * argv[1]: the dropref executable; argv[2]: the source root.
 */
#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dropref/dr_scene.h"
#include "dropref/dr_vof.h"
#include "harness.h"

static const char *dropref;
static char out_text[65536], err_text[65536];

/* Runs dropref with the NULL-terminated words; captures stdout and stderr. */
static int run(const char *first, ...)
{
    const char *argv[32];
    int argc = 0;
    argv[argc++] = dropref;
    argv[argc++] = first;
    va_list ap;
    va_start(ap, first);
    const char *w;
    while (argc < 31 && (w = va_arg(ap, const char *)) != NULL)
        argv[argc++] = w;
    va_end(ap);
    argv[argc] = NULL;
    char out_path[] = "/tmp/dropref-extract-out-XXXXXX", err_path[] = "/tmp/dropref-extract-err-XXXXXX";
    int out_fd = mkstemp(out_path), err_fd = mkstemp(err_path);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(out_fd, 1);
        dup2(err_fd, 2);
        execv(dropref, (char **)(void *)argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    for (int k = 0; k < 2; k++) {
        char *text = k ? err_text : out_text;
        int fd = k ? err_fd : out_fd;
        lseek(fd, 0, SEEK_SET);
        ssize_t n = read(fd, text, sizeof out_text - 1);
        text[n > 0 ? n : 0] = '\0';
        close(fd);
        unlink(k ? err_path : out_path);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* The library's droplets for a case (the reference of the CLI). */
static dr_droplet *library_droplets(const char *path, double threshold, dr_vof_rule rule,
                                    size_t *count)
{
    dr_vof_field *field = NULL;
    dr_error err;
    *count = 0;
    if (!th_check(dr_vof_read(path, NULL, &field, &err) == DR_OK, "%s", err.message))
        return NULL;
    dr_vof_extract_desc desc = {0};
    desc.threshold = threshold;
    desc.rule = rule;
    dr_droplet *d = NULL;
    th_check(dr_vof_extract(field, &desc, &d, count, NULL, &err) == DR_OK, "%s", err.message);
    dr_vof_field_destroy(field);
    return d;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Entries of dir whose name contains `part` (a left-over temporary file). */
static int entries_with(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += strstr(e->d_name, part) != NULL;
    if (d)
        closedir(d);
    return n;
}

static void check_csv_and_f32(const char *data, const char *dir)
{
    char input[4200], csv[4200], f32[4200];
    snprintf(input, sizeof input, "%s/foam-refined", data);
    snprintf(csv, sizeof csv, "%s/droplets.csv", dir);
    snprintf(f32, sizeof f32, "%s/droplets.f32", dir);
    size_t n = 0;
    dr_droplet *want = library_droplets(input, 0.5, DR_VOF_RULE_COMPONENTS, &n);
    int rc = run("extract", input, "-o", csv, NULL);
    th_check(rc == 0, "extract -o csv: exit %d, stderr %s", rc, err_text);
    th_check(strstr(out_text, "wrote ") != NULL, "the summary names what was written: %s", out_text);
    FILE *f = fopen(csv, "r");
    size_t rows = 0, differing = 0;
    char line[512];
    if (th_check(f != NULL, "no %s", csv)) {
        th_check(fgets(line, sizeof line, f) && strcmp(line, "x,y,z,r\n") == 0, "CSV header: %s", line);
        double v[4];
        while (fgets(line, sizeof line, f) && sscanf(line, "%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3]) == 4) {
            if (rows < n)
                differing += v[0] != want[rows].center.x || v[1] != want[rows].center.y ||
                             v[2] != want[rows].center.z || v[3] != want[rows].radius;
            rows++;
        }
        fclose(f);
    }
    printf("extract %s: %zu droplets in the CSV, the library finds %zu\n", input, rows, n);
    th_check(rows == n && n > 0, "rows %zu, library %zu", rows, n);
    th_measure_le("CSV droplets differing from dr_vof_extract (bit for bit)", (double)differing, 0.0);

    rc = run("extract", input, "-o", f32, NULL);
    th_check(rc == 0, "extract -o f32: exit %d, stderr %s", rc, err_text);
    f = fopen(f32, "rb");
    float rec[4];
    size_t records = 0;
    differing = 0;
    while (f && fread(rec, sizeof rec, 1, f) == 1) {
        if (records < n)
            differing += rec[0] != (float)want[records].center.x ||
                         rec[1] != (float)want[records].center.y ||
                         rec[2] != (float)want[records].center.z ||
                         rec[3] != (float)want[records].radius;
        records++;
    }
    if (f)
        fclose(f);
    th_check(records == n, "f32 records %zu, library %zu", records, n);
    th_measure_le("f32 droplets differing from dr_vof_extract rounded to float", (double)differing,
                  0.0);

    /* A scene reads the written droplets back. */
    char scene_json[8192];
    snprintf(scene_json, sizeof scene_json,
             "{\"format\": \"dropref-scene/1\","
             " \"camera\": {\"type\": \"perspective\", \"position\": [0.5, 0.5, 3], \"look_at\": [0.5, 0.5, 0.5],"
             "  \"up\": [0, 1, 0], \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 10, \"width\": 8, \"height\": 8},"
             " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
             " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"
             " \"droplets\": {\"file\": \"%s\"}}",
             csv);
    dr_scene *scene = NULL;
    dr_error err;
    if (th_check(dr_scene_from_string(scene_json, "readback", NULL, NULL, &scene, &err) == DR_OK,
                 "the CSV does not load as a droplet file: %s", err.message)) {
        th_check(dr_scene_get(scene)->droplet_count == n, "the scene reads %zu droplets, want %zu",
                 dr_scene_get(scene)->droplet_count, n);
        dr_scene_destroy(scene);
    }
    free(want);
    unlink(csv);
    unlink(f32);
}

static void check_bad_input(const char *data, const char *dir)
{
    char input[4200], out[4200];
    snprintf(input, sizeof input, "%s/foam-refined", data);
    snprintf(out, sizeof out, "%s/bad.csv", dir);
    static const struct {
        const char *words[6];
        int status;
        const char *names; /* the message must contain this */
    } cases[] = {
        {{"extract", "IN", NULL}, 2, "-o"},
        {{"extract", "IN", "-o", "OUT", "--threshold", "2"}, 2, "--threshold"},
        {{"extract", "IN", "-o", "OUT", "--rule", "bogus"}, 2, "--rule"},
        {{"extract", "IN", "-o", "OUT", "--max-cells", "-3"}, 2, "--max-cells"},
        {{"extract", "/no/such/case", "-o", "OUT", NULL}, 1, "/no/such/case"},
        {{"extract", "IN", "-o", "OUT", "--field", "alpha.oil"}, 1, "alpha.oil"},
        {{"extract", "IN", "-o", "OUT", "--time", "7"}, 1, "7"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *w[6];
        for (int k = 0; k < 6; k++)
            w[k] = cases[i].words[k] == NULL ? NULL
                   : strcmp(cases[i].words[k], "IN") == 0 ? input
                   : strcmp(cases[i].words[k], "OUT") == 0 ? out
                                                           : cases[i].words[k];
        unlink(out);
        int rc = run(w[0], w[1], w[2], w[3], w[4], w[5], NULL);
        th_check(rc == cases[i].status && strstr(err_text, cases[i].names) != NULL,
                 "case %zu (%s %s %s): exit %d (want %d), stderr '%s' must name '%s'", i, w[1],
                 w[2] ? w[2] : "", w[4] ? w[4] : "", rc, cases[i].status, err_text,
                 cases[i].names);
        th_check(!file_exists(out), "case %zu left %s", i, out);
    }
    /* The output is a directory: refused, nothing written into it. */
    int rc = run("extract", input, "-o", dir, "--format", "csv", NULL);
    th_check(rc != 0 && strstr(err_text, dir) != NULL, "-o DIRECTORY: exit %d, stderr %s", rc,
             err_text);
    th_check(entries_with(dir, ".tmp") == 0, "a temporary file was left in %s", dir);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s DROPREF SOURCE_ROOT\n", argv[0]);
        return 2;
    }
    dropref = argv[1];
    char data[4096], dir[] = "/tmp/dropref-cli-extract-XXXXXX";
    snprintf(data, sizeof data, "%s/tests/vof/data", argv[2]);
    if (!th_check(mkdtemp(dir) != NULL, "mkdtemp"))
        return th_finish("cli_extract");
    check_csv_and_f32(data, dir);
    check_bad_input(data, dir);
    rmdir(dir);
    return th_finish("cli_extract");
}
