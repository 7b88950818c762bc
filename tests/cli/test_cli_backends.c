/* test_cli_backends.c — the registry on the command line: `dropref backends
 * --json` is the library's registry (names, options, domains, flags), the
 * render flags come from it (a backend's flag refused for another backend,
 * naming the ones that take it), and `render --stats` writes the render's
 * statistics as JSON. argv[1] = dropref, argv[2] = the source root. */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dropref/dr_backend.h"
#include "harness.h"

static const char *dropref, *root;

/* Runs `dropref ARGS` with stdout to out.txt and stderr to err.txt;
 * returns the exit status. */
static int run(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' %s >cli_backends_out.txt 2>cli_backends_err.txt", dropref,
             args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *path)
{
    static char buf[1 << 16];
    FILE *f = fopen(path, "r");
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[n] = '\0';
    if (f)
        fclose(f);
    return buf;
}

static void test_json_listing(void)
{
    th_check(run("backends --json") == 0, "backends --json: exit");
    json_error_t je;
    json_t *j = json_loads(slurp("cli_backends_out.txt"), 0, &je);
    if (!th_check(j != NULL, "not JSON: %s", je.text))
        return;
    json_t *list = json_object_get(j, "backends");
    th_check(json_array_size(list) == dr_backend_count(), "%zu backends listed, the registry has %zu",
             json_array_size(list), dr_backend_count());
    for (size_t i = 0; i < json_array_size(list) && i < dr_backend_count(); i++) {
        const dr_backend_info *b = dr_backend_at(i);
        json_t *e = json_array_get(list, i);
        th_check(strcmp(json_string_value(json_object_get(e, "name")), b->name) == 0,
                 "backend %zu is %s", i, b->name);
        json_t *opts = json_object_get(e, "options");
        th_check(json_array_size(opts) == b->option_count, "%s: %zu options listed, %zu in the table",
                 b->name, json_array_size(opts), b->option_count);
        for (size_t k = 0; k < b->option_count && k < json_array_size(opts); k++) {
            json_t *o = json_array_get(opts, k);
            const char *flag = json_string_value(json_object_get(o, "flag"));
            char want[64];
            snprintf(want, sizeof want, "--%s", b->options[k].key);
            for (char *p = want; *p; p++)
                *p = *p == '_' ? '-' : *p;
            th_check(strcmp(json_string_value(json_object_get(o, "key")), b->options[k].key) == 0 &&
                         flag && strcmp(flag, want) == 0 &&
                         strcmp(json_string_value(json_object_get(o, "default")),
                                b->options[k].default_value) == 0,
                     "%s option %zu: key, flag %s (want %s) or default differ", b->name, k,
                     flag ? flag : "-", want);
        }
        th_check(json_array_size(json_object_get(e, "layers")) == b->layer_count,
                 "%s: the layers", b->name);
    }
    json_decref(j);
    /* Every backend's help lists its own flags. */
    th_check(run("render --help") == 0, "render --help");
    const char *help = slurp("cli_backends_out.txt");
    for (size_t i = 0; i < dr_backend_count(); i++) {
        char head[64];
        snprintf(head, sizeof head, "--backend %s:", dr_backend_at(i)->name);
        th_check(strstr(help, head) != NULL, "render --help has no section '%s'", head);
    }
    th_check(strstr(help, "Exit status") != NULL, "render --help has no exit status");
}

static void test_flags_and_stats(void)
{
    char args[2048];
    /* A backend's option given to another backend: usage error naming who takes it. */
    snprintf(args, sizeof args, "render '%s/golden/scenes/single_ortho.json' -o x.exr --geometry impostor",
             root);
    th_check(run(args) == 2 && strstr(slurp("cli_backends_err.txt"), "--geometry applies to --backend gl"),
             "--geometry with the model: %s", slurp("cli_backends_err.txt"));
    snprintf(args, sizeof args, "render '%s/golden/scenes/single_ortho.json' -o x.exr --backend gl --threads 2",
             root);
    th_check(run(args) == 2 && strstr(slurp("cli_backends_err.txt"), "--threads applies to --backend model, physical"),
             "--threads with gl: %s", slurp("cli_backends_err.txt"));
    snprintf(args, sizeof args, "render '%s/golden/scenes/single_ortho.json' -o x.exr --backend physical --connection-orders 99",
             root);
    th_check(run(args) == 2 && strstr(slurp("cli_backends_err.txt"), "--connection-orders: expected an integer in [1, 8]"),
             "--connection-orders 99: %s", slurp("cli_backends_err.txt"));
    snprintf(args, sizeof args, "render '%s/golden/scenes/single_ortho.json' -o x.exr --backend phisical",
             root);
    th_check(run(args) == 2 && strstr(slurp("cli_backends_err.txt"), "did you mean 'physical'"),
             "a misspelt backend: %s", slurp("cli_backends_err.txt"));
    /* --stats: the render's statistics, the same as the summary's. */
    unlink("cli_backends.stats.json");
    snprintf(args, sizeof args,
             "render '%s/golden/scenes/single_ortho.json' -o cli_backends.exr --backend physical "
             "--spp 2 --no-connections --stats cli_backends.stats.json",
             root);
    th_check(run(args) == 0, "render --stats: %s", slurp("cli_backends_err.txt"));
    json_error_t je;
    json_t *j = json_load_file("cli_backends.stats.json", 0, &je);
    if (th_check(j != NULL, "the stats file: %s", je.text)) {
        json_t *r = json_object_get(j, "render");
        const char *options = json_string_value(json_object_get(r, "options"));
        th_check(strcmp(json_string_value(json_object_get(r, "backend")), "physical") == 0 &&
                     json_integer_value(json_object_get(r, "spp")) == 2 && options &&
                     strstr(options, "no_connections=1"),
                 "render group: backend, spp 2, options '%s'", options ? options : "-");
        th_check(json_object_get(json_object_get(j, "physical"), "paths") != NULL &&
                     json_object_get(json_object_get(j, "command"), "seconds") != NULL,
                 "the physical and command groups");
        json_decref(j);
    }
    unlink("cli_backends.exr");
    unlink("cli_backends.stats.json");
    unlink("cli_backends_out.txt");
    unlink("cli_backends_err.txt");
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        printf("usage: test_cli_backends DROPREF SOURCE_ROOT\n");
        return EXIT_FAILURE;
    }
    dropref = argv[1];
    root = argv[2];
    test_json_listing();
    test_flags_and_stats();
    return th_finish("cli_backends");
}
