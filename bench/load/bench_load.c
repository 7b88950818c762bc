/* bench_load.c — how fast droplet files load: the reader alone
 * (dr_droplets_read), a whole scene load (dr_scene_load: the reader, then
 * the scene's hash and bounds) and the writer (dr_droplets_write), for the
 * two formats of docs/scene.md at two sizes.
 *
 * How to run (built with the project, never by `meson test`):
 *
 *     meson setup build-release --buildtype=release
 *     ninja -C build-release bench/load/bench_load
 *     build-release/bench/load/bench_load [--quick] [--sizes N,N,...]
 *         [--rounds R] [--baseline LIB]
 *
 * Sizes 10^6 and 10^7 droplets (--quick: 10^5 and 10^6), 3 rounds (--quick:
 * 1). It writes its own files to a new directory under $TMPDIR (removed at
 * the end): droplets with centres uniform in a 2-unit cube and log-normal
 * radii about 1e-3, as random doubles, so a CSV row holds the 15 to 17
 * digits each needs ("%.17g"-like, 80 to 90 bytes a row). Every load runs
 * in a child process of its own, so its peak resident memory (ru_maxrss)
 * is the load's alone; the files are in the page cache (read once before),
 * so this is the parse, not the disk. MB/s are the file's bytes over the
 * best round's seconds, the rounds of one size interleaved.
 *
 * --baseline LIB: the same scene loads, in the same rounds, by another
 * build's shared library (dlopen'ed in the child: its dr_scene_load and
 * dr_scene_destroy), e.g. /tmp/base/build-release/src/library/libdropref.so
 * of the commit before a change: the before/after side by side.
 * Prints markdown.
 */
#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dropref/dr_droplet_file.h"
#include "dropref/dr_scene.h"

enum { MAX_SIZES = 8, MAX_ROUNDS = 16 };

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static unsigned long long mix(unsigned long long x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static double uniform(unsigned long long key)
{
    return (double)(mix(key) >> 11) * 0x1.0p-53;
}

typedef struct options {
    size_t sizes[MAX_SIZES];
    int size_count, rounds;
    const char *baseline;
} options;

static int parse_options(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->sizes[0] = 1000000;
    o->sizes[1] = 10000000;
    o->size_count = 2;
    o->rounds = 3;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--quick") == 0) {
            o->sizes[0] = 100000;
            o->sizes[1] = 1000000;
            o->size_count = 2;
            o->rounds = 1;
        } else if (strcmp(a, "--sizes") == 0 && v) {
            o->size_count = 0;
            for (char *p = argv[++i]; *p && o->size_count < MAX_SIZES;) {
                char *end;
                double n = strtod(p, &end);
                if (end == p || n < 1)
                    return 0;
                o->sizes[o->size_count++] = (size_t)n;
                p = *end == ',' ? end + 1 : end;
            }
        } else if (strcmp(a, "--rounds") == 0 && v) {
            o->rounds = atoi(argv[++i]);
            if (o->rounds < 1 || o->rounds > MAX_ROUNDS)
                return 0;
        } else if (strcmp(a, "--baseline") == 0 && v) {
            o->baseline = argv[++i];
        } else {
            return 0;
        }
    }
    return 1;
}

static dr_droplet *make_droplets(size_t n)
{
    dr_droplet *d = malloc(n * sizeof *d);
    for (size_t i = 0; d && i < n; i++) {
        d[i].center.x = 2.0 * uniform(5 * i) - 1.0;
        d[i].center.y = 2.0 * uniform(5 * i + 1);
        d[i].center.z = 2.0 * uniform(5 * i + 2) - 1.0;
        /* log-normal by Box-Muller, clamped to a factor 20 of the median */
        double u = uniform(5 * i + 3) + 0x1.0p-54, w = uniform(5 * i + 4);
        double z = sqrt(-2.0 * log(u)) * cos(6.283185307179586 * w);
        z = z < -3.0 ? -3.0 : z > 3.0 ? 3.0 : z;
        d[i].radius = 1e-3 * exp(z);
    }
    return d;
}

static double file_mb(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (double)st.st_size / 1e6 : 0.0;
}

/* The scene file of one droplet file. */
static int write_scene(const char *path, const char *droplets, const char *format)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return 0;
    fprintf(f,
            "{\"format\": \"dropref-scene/1\",\n"
            " \"camera\": {\"type\": \"perspective\", \"position\": [0, 1, 4], \"look_at\": [0, 1, 0],\n"
            "   \"fov_y_degrees\": 40, \"near\": 0.1, \"far\": 100, \"width\": 1, \"height\": 1},\n"
            " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},\n"
            " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},\n"
            " \"render\": {\"spp\": 1, \"layers\": 1},\n"
            " \"droplets\": {\"file\": \"%s\", \"format\": \"%s\"}}\n",
            droplets, format);
    return fclose(f) == 0;
}

/* What one child measured. */
typedef struct sample {
    double seconds, peak_mib;
    int ok;
} sample;

typedef enum job { JOB_READ, JOB_SCENE, JOB_BASELINE_SCENE } job;

typedef dr_status (*scene_load_fn)(const char *, const dr_scene_load_desc *, dr_scene **,
                                   dr_error *);
typedef void (*scene_destroy_fn)(dr_scene *);

/* The baseline library's dr_scene_load on `file` (its own copy of the whole
 * library, loaded privately beside this program's). */
static int baseline_load(const char *lib, const char *file, double *seconds, dr_error *err)
{
    void *h = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        snprintf(err->message, sizeof err->message, "%s", dlerror());
        return 0;
    }
    scene_load_fn load;
    scene_destroy_fn destroy;
    *(void **)&load = dlsym(h, "dr_scene_load");
    *(void **)&destroy = dlsym(h, "dr_scene_destroy");
    if (!load || !destroy) {
        snprintf(err->message, sizeof err->message, "%s: no dr_scene_load", lib);
        return 0;
    }
    dr_scene *s = NULL;
    double t0 = now();
    int ok = load(file, NULL, &s, err) == DR_OK; /* desc NULL: any version's defaults */
    destroy(s);
    *seconds = now() - t0;
    return ok;
}

static void child_run(job j, const char *file, dr_droplet_format format, const char *lib,
                      int fd)
{
    dr_error err;
    double t0 = now(), baseline_seconds = 0.0;
    int ok;
    if (j == JOB_BASELINE_SCENE) {
        ok = baseline_load(lib, file, &baseline_seconds, &err);
    } else if (j == JOB_READ) {
        dr_droplet *d = NULL;
        size_t n = 0;
        ok = dr_droplets_read(file, format, NULL, &d, &n, &err) == DR_OK;
        free(d);
    } else {
        dr_scene *s = NULL;
        ok = dr_scene_load(file, NULL, &s, &err) == DR_OK;
        dr_scene_destroy(s);
    }
    sample r = {j == JOB_BASELINE_SCENE ? baseline_seconds : now() - t0, 0.0, ok};
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    r.peak_mib = (double)ru.ru_maxrss / 1024.0;
    if (!ok)
        fprintf(stderr, "bench_load: %s\n", err.message);
    ssize_t w = write(fd, &r, sizeof r);
    _exit(w == (ssize_t)sizeof r ? 0 : 1);
}

static sample measure(job j, const char *file, dr_droplet_format format, const char *lib)
{
    sample r = {0.0, 0.0, 0};
    int fds[2];
    if (pipe(fds) != 0)
        return r;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        child_run(j, file, format, lib, fds[1]);
    }
    close(fds[1]);
    if (pid > 0 && read(fds[0], &r, sizeof r) != (ssize_t)sizeof r)
        r.ok = 0;
    close(fds[0]);
    if (pid > 0)
        waitpid(pid, NULL, 0);
    return r;
}

static void keep_best(sample *best, sample s)
{
    if (s.ok && (!best->ok || s.seconds < best->seconds))
        *best = s;
    if (s.ok && s.peak_mib > best->peak_mib)
        best->peak_mib = s.peak_mib;
}

static void bench_size(const options *o, const char *dir, size_t n)
{
    static const dr_droplet_format formats[2] = {DR_DROPLET_FORMAT_F32, DR_DROPLET_FORMAT_CSV};
    char file[2][4096], scene[2][4096];
    double mb[2], write_s[2];
    dr_droplet *d = make_droplets(n);
    if (!d) {
        fprintf(stderr, "bench_load: no memory for %zu droplets\n", n);
        return;
    }
    for (int f = 0; f < 2; f++) {
        const char *name = dr_droplet_format_name(formats[f]);
        snprintf(file[f], sizeof file[f], "%s/drops-%zu.%s", dir, n, name);
        snprintf(scene[f], sizeof scene[f], "%s/scene-%zu-%s.json", dir, n, name);
        dr_error err;
        double t0 = now();
        if (dr_droplets_write(file[f], formats[f], d, n, &err) != DR_OK ||
            !write_scene(scene[f], file[f], name)) {
            fprintf(stderr, "bench_load: %s\n", err.message);
            free(d);
            return;
        }
        write_s[f] = now() - t0;
        mb[f] = file_mb(file[f]);
    }
    free(d);
    sample read[2] = {{0}}, load[2] = {{0}}, base[2] = {{0}};
    for (int f = 0; f < 2; f++) /* into the page cache */
        measure(JOB_READ, file[f], formats[f], NULL);
    for (int r = 0; r < o->rounds; r++)
        for (int f = 0; f < 2; f++) {
            keep_best(&read[f], measure(JOB_READ, file[f], formats[f], NULL));
            keep_best(&load[f], measure(JOB_SCENE, scene[f], formats[f], NULL));
            if (o->baseline)
                keep_best(&base[f], measure(JOB_BASELINE_SCENE, scene[f], formats[f],
                                            o->baseline));
        }
    for (int f = 0; f < 2; f++) {
        printf("| %zu | %s | %.1f | %.3f s, %.0f MB/s | %.3f s, %.0f MB/s, %.0f MiB | %.3f s, "
               "%.0f MB/s, %.0f MiB |",
               n, dr_droplet_format_name(formats[f]), mb[f], write_s[f], mb[f] / write_s[f],
               read[f].seconds, mb[f] / read[f].seconds, read[f].peak_mib, load[f].seconds,
               mb[f] / load[f].seconds, load[f].peak_mib);
        if (o->baseline && base[f].ok)
            printf(" %.3f s, %.0f MB/s, %.0f MiB | %.1f× |", base[f].seconds,
                   mb[f] / base[f].seconds, base[f].peak_mib, base[f].seconds / load[f].seconds);
        else if (o->baseline)
            printf(" failed | - |");
        printf("\n");
        fflush(stdout);
    }
    for (int f = 0; f < 2; f++) {
        unlink(file[f]);
        unlink(scene[f]);
    }
}

int main(int argc, char **argv)
{
    options o;
    if (!parse_options(argc, argv, &o)) {
        fprintf(stderr, "usage: %s [--quick] [--sizes N,N,...] [--rounds R] [--baseline LIB]\n",
                argv[0]);
        return 2;
    }
    const char *tmp = getenv("TMPDIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/bench_load.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        fprintf(stderr, "bench_load: cannot create %s: %s\n", dir, strerror(errno));
        return 1;
    }
    printf("Droplet files, best of %d round%s (page cache warm; peak = the child's max RSS)\n\n",
           o.rounds, o.rounds == 1 ? "" : "s");
    printf("| droplets | format | MB | dr_droplets_write | dr_droplets_read | dr_scene_load |%s\n",
           o.baseline ? " dr_scene_load (baseline) | speed-up |" : "");
    printf("|---|---|---|---|---|---|%s\n", o.baseline ? "---|---|" : "");
    for (int s = 0; s < o.size_count; s++)
        bench_size(&o, dir, o.sizes[s]);
    rmdir(dir);
    return 0;
}
