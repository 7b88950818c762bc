/* test_cli_outputs.c — what `dropref render` writes, and what it refuses to
 * replace: a symbolic link, a FIFO, a directory, /dev/null, the scene or
 * one of its input files (also through a hard link), a path without the
 * right extension; all refused before the render, with exit status 2 and
 * the path in the message. The preview is reported on stdout. A SIGINT,
 * SIGTERM or SIGHUP that arrives while the EXR is being written leaves no
 * temporary file and no half image: the process ends by that signal once
 * the write is complete. argv[1] = the dropref executable. */
/* realpath() is an X/Open function. */
#define _XOPEN_SOURCE 700

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dropref/dr_image.h"
#include "harness.h"

static const char *dropref;
static char dir[256];

static void path_in(char *out, size_t size, const char *name)
{
    snprintf(out, size, "%s/%s", dir, name);
}

static void write_text(const char *name, const char *text)
{
    char path[512];
    path_in(path, sizeof path, name);
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* Runs `dropref render ARGS` in dir; returns the exit status, stdout's and
 * stderr's text in out/errtext. */
static int run(const char *args, char *out, size_t out_size, char *errtext, size_t err_size)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' render %s >stdout.txt 2>stderr.txt", dir, dropref,
             args);
    int st = system(cmd);
    const char *names[2] = {"stdout.txt", "stderr.txt"};
    char *bufs[2] = {out, errtext};
    size_t sizes[2] = {out_size, err_size};
    for (int i = 0; i < 2; i++) {
        char path[512];
        path_in(path, sizeof path, names[i]);
        bufs[i][0] = '\0';
        FILE *f = fopen(path, "r");
        if (f) {
            size_t n = fread(bufs[i], 1, sizes[i] - 1, f);
            bufs[i][n] = '\0';
            fclose(f);
        }
        unlink(path);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect_refused(const char *args, const char *needle1, const char *needle2)
{
    char out[4096], err[4096];
    int code = run(args, out, sizeof out, err, sizeof err);
    printf("render %-40s -> %d %s", args, code, err);
    th_check(code == 2 && strstr(err, needle1) && (!needle2 || strstr(err, needle2)),
             "render %s: exit %d, stderr \"%s\"; want 2 with \"%s\"%s%s", args, code, err, needle1,
             needle2 ? " and " : "", needle2 ? needle2 : "");
    th_check(strstr(out, "wrote") == NULL, "render %s rendered before refusing: %s", args, out);
}

static size_t count_temps(void)
{
    size_t n = 0;
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp-"))
            n++;
    closedir(d);
    return n;
}

static void check_refusals(void)
{
    char path[512], target[512];
    /* The input droplets live in a file whose name looks like an output. */
    write_text("drops.exr", "x,y,z,r\n0,0,0,0.5\n");
    write_text("scene.json",
               "{\"format\": \"dropref-scene/1\","
               " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
               "  \"ortho_height\": 2, \"width\": 16, \"height\": 16},"
               " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, -0.3], \"intensity\": [1, 1, 1]},"
               " \"environment\": {\"type\": \"constant\", \"color\": [0.2, 0.3, 0.4]},"
               " \"droplets\": {\"file\": \"drops.exr\", \"format\": \"csv\"},"
               " \"render\": {\"spp\": 1, \"layers\": 1}}");
    write_text("keep.exr", "not an image: must survive");
    path_in(target, sizeof target, "keep.exr");
    path_in(path, sizeof path, "link.exr");
    th_check(symlink(target, path) == 0, "symlink: %s", strerror(errno));
    path_in(path, sizeof path, "plink.png");
    th_check(symlink(target, path) == 0, "symlink: %s", strerror(errno));
    path_in(path, sizeof path, "fifo.exr");
    th_check(mkfifo(path, 0600) == 0, "mkfifo: %s", strerror(errno));
    path_in(path, sizeof path, "dir.exr");
    th_check(mkdir(path, 0700) == 0, "mkdir: %s", strerror(errno));
    path_in(target, sizeof target, "scene.json");
    path_in(path, sizeof path, "hard.exr");
    th_check(link(target, path) == 0, "link: %s", strerror(errno));

    expect_refused("scene.json -o link.exr", "-o link.exr: is a symbolic link", NULL);
    expect_refused("scene.json -o fifo.exr", "-o fifo.exr: is a FIFO", NULL);
    expect_refused("scene.json -o dir.exr", "-o dir.exr: is a directory", NULL);
    expect_refused("scene.json -o /dev/null", "-o /dev/null: the file must end in .exr", NULL);
    expect_refused("scene.json -o drops.exr", "-o drops.exr: is the input file", "drops.exr");
    expect_refused("scene.json -o hard.exr", "-o hard.exr: is the input file", "scene.json");
    expect_refused("scene.json -o out.png", "-o out.png: the file must end in .exr", NULL);
    expect_refused("scene.json -o out.exr --preview out.exr", "--preview out.exr: the file must end in .png",
                   NULL);
    expect_refused("scene.json -o out.exr --preview plink.png", "--preview plink.png: is a symbolic link",
                   NULL);
    struct stat st;
    th_check(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode), "/dev/null is no longer a device");
    path_in(path, sizeof path, "keep.exr");
    FILE *f = fopen(path, "r");
    char text[64] = "";
    if (f) {
        if (!fgets(text, sizeof text, f))
            text[0] = '\0';
        fclose(f);
    }
    th_check(strcmp(text, "not an image: must survive") == 0, "the link's target was replaced");
    path_in(path, sizeof path, "drops.exr");
    th_check(stat(path, &st) == 0 && st.st_size == 18, "the input droplet file was replaced");
    th_measure_le("temporary files left by the refusals", (double)count_temps(), 0);

    /* A good run reports both files it wrote. */
    char out[4096], err[4096];
    int code = run("scene.json -o out.exr --preview out.png", out, sizeof out, err, sizeof err);
    th_check(code == 0 && strstr(out, "wrote out.exr") && strstr(out, "wrote out.png"),
             "good render: exit %d, stdout \"%s\", stderr \"%s\"", code, out, err);
    const char *leftovers[] = {"link.exr", "plink.png", "fifo.exr", "hard.exr", "keep.exr", "drops.exr",
                               "scene.json", "out.exr", "out.png"};
    for (size_t i = 0; i < sizeof leftovers / sizeof leftovers[0]; i++) {
        path_in(path, sizeof path, leftovers[i]);
        unlink(path);
    }
    path_in(path, sizeof path, "dir.exr");
    rmdir(path);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Sends sig as soon as the EXR's temporary file appears. */
static void check_signal(int sig, const char *name)
{
    write_text("big.json",
               "{\"format\": \"dropref-scene/1\","
               " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
               "  \"ortho_height\": 2, \"width\": 1024, \"height\": 1024},"
               " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, -0.3], \"intensity\": [1, 1, 1]},"
               " \"environment\": {\"type\": \"constant\", \"color\": [0.2, 0.3, 0.4]},"
               " \"droplets\": [[0, 0, 0, 0.01]], \"render\": {\"spp\": 1, \"layers\": 1}}");
    char out_path[512];
    path_in(out_path, sizeof out_path, "big.exr");
    unlink(out_path);
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        /* Whatever this test inherited, the run starts with the defaults. */
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        signal(SIGHUP, SIG_DFL);
        int null = open("/dev/null", O_WRONLY);
        dup2(null, STDOUT_FILENO);
        execl(dropref, dropref, "render", "big.json", "-o", "big.exr", "--threads", "2",
              (char *)NULL);
        _exit(127);
    }
    int sent = 0, status = 0;
    double start = now();
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (!sent && count_temps() > 0) {
            kill(pid, sig);
            sent = 1;
        }
        if (now() - start > 240) { /* a hung run is a failure, not a wait */
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            break;
        }
        struct timespec pause = {0, 200000}; /* 0.2 ms */
        nanosleep(&pause, NULL);
    }
    printf("%s during the EXR write: sent %d, %s %d, temporaries left %zu\n", name, sent,
           WIFSIGNALED(status) ? "ended by signal" : "exit status",
           WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status), count_temps());
    th_check(sent, "%s: the temporary file was never seen (the write was too quick to test)",
             name);
    th_check(WIFSIGNALED(status) && WTERMSIG(status) == sig,
             "%s: the run did not end by the signal", name);
    th_measure_le("temporary files left after the signal", (double)count_temps(), 0);
    /* Held until the write was complete: the image is whole. */
    dr_image *img = NULL;
    dr_error err;
    th_check(dr_image_read_exr(out_path, &img, &err) == DR_OK && dr_image_width(img) == 1024,
             "%s: the EXR is not whole: %s", name, err.message);
    dr_image_destroy(img);
    unlink(out_path);
    char scene[512];
    path_in(scene, sizeof scene, "big.json");
    unlink(scene);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        printf("usage: test_cli_outputs DROPREF\n");
        return EXIT_FAILURE;
    }
    /* The runs change directory: the executable's path must be absolute. */
    static char exe[4096];
    if (!realpath(argv[1], exe)) {
        printf("FAIL: %s: %s\n", argv[1], strerror(errno));
        return EXIT_FAILURE;
    }
    dropref = exe;
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/dropref-outputs-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        printf("FAIL: mkdtemp: %s\n", strerror(errno));
        return EXIT_FAILURE;
    }
    check_refusals();
    check_signal(SIGINT, "SIGINT");
    check_signal(SIGTERM, "SIGTERM");
    check_signal(SIGHUP, "SIGHUP");
    rmdir(dir);
    return th_finish("cli_outputs");
}
