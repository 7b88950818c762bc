/* test_render_limits.c — what the oracle refuses before it renders, and how
 * it fails: an image larger than the memory budget (refused with its
 * numbers, nothing allocated), an allocation that fails anyway (the message
 * names the real size: it was once read from the freed result), environment
 * images that are not square cube faces or hold NaN/Inf texels (refused
 * with the scene key), and the last-line check that no non-finite value is
 * ever written. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dropref/dr_image.h"
#include "harness.h"
#include "render_test_util.h"
#include "render_plan.h"
#include "render_result.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif

static void scene_text(char *out, size_t size, int width, int height, int layers,
                       const char *environment)
{
    snprintf(out, size,
             "{\"format\": \"dropref-scene/1\","
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 4], \"look_at\": [0, 0, 0],"
             "  \"fov_y_degrees\": 40, \"width\": %d, \"height\": %d},"
             " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
             " \"environment\": %s, \"droplets\": [[0, 0, 0, 0.5]],"
             " \"render\": {\"layers\": %d, \"spp\": 1}}",
             width, height, environment, layers);
}

static dr_status render_text(const char *json, const char *base_dir, size_t max_memory,
                             dr_error *err)
{
    dr_scene_load_desc load = {0};
    load.max_memory_bytes = max_memory;
    dr_scene *scene = NULL;
    dr_status st = dr_scene_from_string(json, "limits.json", base_dir, &load, &scene, err);
    if (st != DR_OK)
        return st;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 1;
    dr_image *r = NULL;
    st = dr_render(&desc, &r, err);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
    return st;
}

/* 16384^2 x 8 layers is within the pixel-layer limit (2^31) but needs 34 GiB
 * of float planes: refused with the numbers, before any allocation. */
static void check_budget(void)
{
    char json[2048];
    scene_text(json, sizeof json, 16384, 16384, 8, "{\"type\": \"constant\", \"color\": [1, 1, 1]}");
    dr_error err;
    dr_error_clear(&err);
    dr_status st = render_text(json, ".", 0, &err);
    printf("16384^2 x 8 layers: %s\n", err.message);
    th_check(st == DR_ERR_NOMEM &&
                 strstr(err.message, "limits.json: the model backend's image needs 31 float "
                                     "planes of 16384x16384 pixels = 33285996544 bytes") &&
                 strstr(err.message, "max_memory_bytes"),
             "image over the budget: %s %s", dr_status_name(st), err.message);
    /* The same image within a raised budget passes the check (and is then
     * not rendered here: the check is all this measures). */
    dr_scene *scene = NULL;
    dr_scene_load_desc load = {0};
    load.max_memory_bytes = (size_t)64 << 30;
    th_check(dr_scene_from_string(json, "limits.json", ".", &load, &scene, &err) == DR_OK &&
                 dr_scene_get(scene)->max_memory_bytes == load.max_memory_bytes &&
                 dr_scene_get(scene)->memory_bytes == sizeof(dr_droplet),
             "scene data does not carry the budget");
    dr_scene_destroy(scene);
}

/* An allocation that fails although the budget allows it: the message must
 * carry the image's real size. It was once formatted from the result after
 * freeing it ("-290706240x32666"). The test runs itself again as a child
 * whose large allocations fail: under AddressSanitizer by its
 * max_allocation_size_mb (which also catches the use after free itself),
 * otherwise under an address-space limit. */
static int allocation_child(void)
{
#ifndef UNDER_ASAN
    struct rlimit lim = {(rlim_t)3 << 30, (rlim_t)3 << 30}; /* 3 GiB of address space */
    setrlimit(RLIMIT_AS, &lim);
#endif
    char json[2048];
    scene_text(json, sizeof json, 16384, 16384, 1, "{\"type\": \"constant\", \"color\": [1, 1, 1]}");
    dr_error err;
    dr_error_clear(&err);
    dr_status st = render_text(json, ".", SIZE_MAX, &err);
    printf("%d %s", (int)st, err.message);
    return 0;
}

static void check_allocation_failure(const char *self)
{
    int fds[2];
    if (!th_check(pipe(fds) == 0, "pipe: %s", strerror(errno)))
        return;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        dup2(fds[1], STDOUT_FILENO);
        char options[1024];
        const char *old = getenv("ASAN_OPTIONS");
        snprintf(options, sizeof options, "%s%smax_allocation_size_mb=512:allocator_may_return_null=1",
                 old ? old : "", old && old[0] ? ":" : "");
        setenv("ASAN_OPTIONS", options, 1);
        execl(self, self, "--allocation-child", (char *)NULL);
        _exit(127);
    }
    close(fds[1]);
    char buf[2048] = "";
    size_t got = 0;
    ssize_t n;
    while (got + 1 < sizeof buf && (n = read(fds[0], buf + got, sizeof buf - 1 - got)) > 0)
        got += (size_t)n;
    buf[got] = '\0';
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    printf("16384^2 with large allocations failing: %s\n", buf);
    th_check(WIFEXITED(status) && WEXITSTATUS(status) == 0 && atoi(buf) == (int)DR_ERR_NOMEM &&
                 strstr(buf, "no memory for a 16384x16384 image"),
             "allocation failure message: \"%s\" (child status %d)", buf, status);
}

static int write_exr(const char *path, int w, int h, float fill, int bad_index, float bad)
{
    size_t n = (size_t)w * (size_t)h;
    float *c = malloc(n * sizeof *c);
    if (!c)
        return 0;
    for (size_t i = 0; i < n; i++)
        c[i] = fill;
    if (bad_index >= 0)
        c[bad_index] = bad;
    dr_exr_channel ch[3] = {{"R", c}, {"G", c}, {"B", c}};
    dr_exr_desc d = {0};
    d.width = w;
    d.height = h;
    d.channels = ch;
    d.channel_count = 3;
    dr_error err;
    int ok = dr_exr_write(path, &d, &err) == DR_OK;
    free(c);
    return ok;
}

static void expect_env_refused(const char *dir, const char *environment, const char *want1,
                               const char *want2)
{
    char json[2048];
    scene_text(json, sizeof json, 8, 8, 1, environment);
    dr_error err;
    dr_error_clear(&err);
    dr_status st = render_text(json, dir, 0, &err);
    printf("%s\n", err.message);
    th_check(st == DR_ERR_INVALID && strstr(err.message, want1) && strstr(err.message, want2),
             "environment %s: %s \"%s\", want \"%s\" and \"%s\"", environment,
             dr_status_name(st), err.message, want1, want2);
}

static void check_environment_images(void)
{
    char dir[] = "/tmp/dropref-limits-XXXXXX";
    if (!th_check(mkdtemp(dir) != NULL, "mkdtemp"))
        return;
    static const char *const names[] = {"sq.exr", "wide.exr", "nan.exr", "inf.exr", "big.exr"};
    char path[512];
    int ok = 1;
    snprintf(path, sizeof path, "%s/sq.exr", dir);
    ok &= write_exr(path, 4, 4, 0.5f, -1, 0.0f);
    snprintf(path, sizeof path, "%s/wide.exr", dir);
    ok &= write_exr(path, 8, 4, 0.5f, -1, 0.0f);
    snprintf(path, sizeof path, "%s/nan.exr", dir);
    ok &= write_exr(path, 8, 4, 0.5f, 8 + 3, NAN);
    snprintf(path, sizeof path, "%s/inf.exr", dir);
    ok &= write_exr(path, 8, 4, 0.5f, 0, INFINITY);
    snprintf(path, sizeof path, "%s/big.exr", dir);
    ok &= write_exr(path, 8, 4, 0.5f, 5, 3e9f);
    if (th_check(ok, "writing the test images failed")) {
        /* GL fails non-square cube faces (GL_INVALID_VALUE); the oracle
         * refuses them by the same rule, naming the face's key. */
        expect_env_refused(dir,
                           "{\"type\": \"cubemap\", \"faces\": {\"px\": \"sq.exr\", \"nx\": \"sq.exr\","
                           " \"py\": \"sq.exr\", \"ny\": \"wide.exr\", \"pz\": \"sq.exr\", \"nz\": \"sq.exr\"}}",
                           "limits.json: $.environment.faces.ny: ", "cube face is 8x4: cube faces must be square");
        expect_env_refused(dir,
                           "{\"type\": \"cubemap\", \"faces\": {\"px\": \"wide.exr\", \"nx\": \"wide.exr\","
                           " \"py\": \"wide.exr\", \"ny\": \"wide.exr\", \"pz\": \"wide.exr\", \"nz\": \"wide.exr\"}}",
                           "limits.json: $.environment.faces.px: ", "must be square");
        expect_env_refused(dir, "{\"type\": \"latlong\", \"path\": \"nan.exr\"}",
                           "limits.json: $.environment.path: ", "texel (3, 1) channel R is nan");
        expect_env_refused(dir, "{\"type\": \"latlong\", \"path\": \"inf.exr\"}",
                           "$.environment.path: ", "texel (0, 0) channel R is inf");
        expect_env_refused(dir, "{\"type\": \"latlong\", \"path\": \"big.exr\"}",
                           "$.environment.path: ", "texel (5, 0) channel R is 3e+09");
        char json[2048];
        scene_text(json, sizeof json, 8, 8, 1, "{\"type\": \"latlong\", \"path\": \"wide.exr\"}");
        dr_error err;
        th_check(render_text(json, dir, 0, &err) == DR_OK, "a good lat-long image: %s",
                 err.message);
    }
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        remove(path);
    }
    rmdir(dir);
}

/* The last line: a result with one Inf is refused, naming channel and pixel. */
static void check_finite_guard(void)
{
    static const char json[] =
        "{\"format\": \"dropref-scene/1\","
        " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
        "  \"up\": [0, 1, 0], \"ortho_height\": 2, \"near\": 0.1, \"far\": 10, \"width\": 5,"
        "  \"height\": 3},"
        " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
        " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"
        " \"droplets\": [[0, 0, 0, 0.5]]}";
    dr_error err;
    dr_scene *scene = NULL;
    if (!th_check(dr_scene_from_string(json, "x.json", NULL, NULL, &scene, &err) == DR_OK, "%s",
                  err.message))
        return;
    dr_render_desc desc = {0};
    desc.scene = scene;
    render_plan plan;
    dr_image *r = NULL;
    result_planes planes;
    if (!th_check(render_plan_make(&desc, backend_registry_at(0), &plan, &err) == DR_OK &&
                      render_result_create(&plan, 0, &r, &planes, &err) == DR_OK,
                  "%s", err.message)) {
        dr_scene_destroy(scene);
        return;
    }
    th_check(render_result_check_finite(r, "x.json", &err) == DR_OK, "finite result refused");
    planes.layer[DR_TERM_FRONT_SPECULAR][1][1 * 5 + 2] = INFINITY;
    dr_error_clear(&err);
    dr_status st = render_result_check_finite(r, "x.json", &err);
    printf("%s\n", err.message);
    th_check(strcmp(dr_status_name(DR_ERR_NONFINITE), "non-finite result") == 0,
             "dr_status_name(DR_ERR_NONFINITE) is \"%s\"", dr_status_name(DR_ERR_NONFINITE));
    th_check(st == DR_ERR_NONFINITE &&
                 strstr(err.message, "x.json: channel front_specular.G is inf at pixel (2, 1)"),
             "non-finite result: %s %s, want %s naming the channel and pixel", dr_status_name(st),
             err.message, dr_status_name(DR_ERR_NONFINITE));
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--allocation-child") == 0)
        return allocation_child();
    check_budget();
    check_allocation_failure(argv[0]);
    check_environment_images();
    check_finite_guard();
    return th_finish("render_limits");
}
