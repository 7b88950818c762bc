/* test_exr_errors.c — bad input is refused with a message naming the file and
 * the problem; writes are atomic (temp + rename): a failed write leaves no
 * temporary file and does not touch an existing file, a good one replaces
 * it; reading a missing or non-EXR file fails naming it. */
#include "../harness.h"
#include "dropref/dr_atomic_file.h"
#include "dropref/dr_image.h"
#include "io_test_util.h"

#include <fcntl.h>
#include <limits.h>
#include <string.h>
#include <sys/stat.h>

static float pixels_a[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
static float pixels_b[12] = {-1, -2, -3, -4, -5, -6, -7, -8, -9, -10, -11, -12};

static dr_exr_desc small_desc(const dr_exr_channel *channels, size_t count)
{
    dr_exr_desc d = {0};
    d.width = 4;
    d.height = 3;
    d.channels = channels;
    d.channel_count = count;
    return d;
}

/* The call must fail with `status` and a message containing every needle. */
static void expect_failure(const char *label, dr_status got, dr_status want,
                           const dr_error *err, const char *needle1,
                           const char *needle2)
{
    th_check(got == want, "%s: status %s, expected %s", label,
             dr_status_name(got), dr_status_name(want));
    th_check(strstr(err->message, needle1) != NULL,
             "%s: message '%s' lacks '%s'", label, err->message, needle1);
    if (needle2)
        th_check(strstr(err->message, needle2) != NULL,
                 "%s: message '%s' lacks '%s'", label, err->message, needle2);
    printf("%-40s -> %s\n", label, err->message);
}

/* First value of channel R of path, or NAN if unreadable. */
static float first_r(const char *path)
{
    dr_image *img = NULL;
    dr_error err = {0};
    if (dr_image_read_exr(path, &img, &err) != DR_OK)
        return NAN;
    const float *r = dr_image_channel(img, "R");
    float v = r ? r[0] : NAN;
    dr_image_destroy(img);
    return v;
}

static void check_validation(const char *dir)
{
    char path[4096];
    tu_join(path, sizeof path, dir, "invalid.exr");
    dr_error err = {0};
    dr_exr_channel one[] = {{"R", pixels_a}};
    dr_exr_channel dup[] = {{"R", pixels_a}, {"G", pixels_a}, {"R", pixels_b}};
    dr_exr_channel empty[] = {{"", pixels_a}};
    dr_exr_channel nodata[] = {{"R", NULL}};

    dr_exr_desc d = small_desc(one, 1);
    d.width = 0;
    expect_failure("zero width", dr_exr_write(path, &d, &err), DR_ERR_INVALID,
                   &err, path, "0x3");
    d = small_desc(one, 1);
    d.width = INT_MAX;
    d.height = INT_MAX;
    expect_failure("size overflow", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "too large");
    d = small_desc(dup, 3);
    expect_failure("duplicate channel", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "\"R\" is given twice");
    d = small_desc(empty, 1);
    expect_failure("empty channel name", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "empty name");
    d = small_desc(nodata, 1);
    expect_failure("channel without data", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "no data");
    d = small_desc(one, 0);
    expect_failure("no channels", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "no channels");

    dr_exr_string_attr reserved[] = {{"compression", "zip"}};
    d = small_desc(one, 1);
    d.strings = reserved;
    d.string_count = 1;
    expect_failure("reserved attribute", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "compression");
    dr_exr_string_attr s1[] = {{"spp", "16"}};
    dr_exr_int_attr i1[] = {{"spp", 16}};
    d = small_desc(one, 1);
    d.strings = s1;
    d.string_count = 1;
    d.ints = i1;
    d.int_count = 1;
    expect_failure("attribute given twice", dr_exr_write(path, &d, &err),
                   DR_ERR_INVALID, &err, path, "\"spp\" is given twice");
    th_check(access(path, F_OK) != 0, "no file is created by invalid writes");
}

static void check_atomicity(const char *dir)
{
    char path[4096], missing_dir_path[4096], subdir[4096];
    dr_error err = {0};
    dr_exr_channel a[] = {{"R", pixels_a}};
    dr_exr_channel b[] = {{"R", pixels_b}};
    dr_exr_channel dup[] = {{"R", pixels_b}, {"R", pixels_b}};

    /* Non-existent directory: fails naming the path, leaves nothing. */
    tu_join(missing_dir_path, sizeof missing_dir_path, dir,
            "no_such_dir/out.exr");
    dr_exr_desc d = small_desc(a, 1);
    expect_failure("directory does not exist",
                   dr_exr_write(missing_dir_path, &d, &err), DR_ERR_IO, &err,
                   missing_dir_path, "No such file or directory");

    /* A good write, then a failed one over it: the first survives. */
    tu_join(path, sizeof path, dir, "keep.exr");
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "first write: %s",
             err.message);
    th_check(first_r(path) == 1.0f, "first write reads back R[0] = %g",
             (double)first_r(path));
    d = small_desc(dup, 2);
    th_check(dr_exr_write(path, &d, &err) != DR_OK,
             "invalid second write fails");
    th_check(first_r(path) == 1.0f,
             "existing file untouched by a failed write (R[0] = %g)",
             (double)first_r(path));

    /* A failure after the temporary file exists: the target is a directory,
     * so the final rename fails. The temp must be gone afterwards. */
    tu_join(subdir, sizeof subdir, dir, "a_directory.exr");
    th_check(mkdir(subdir, 0777) == 0, "mkdir %s", subdir);
    d = small_desc(b, 1);
    expect_failure("rename over a directory", dr_exr_write(subdir, &d, &err),
                   DR_ERR_IO, &err, subdir, "renaming");

    /* A good write replaces the old file. */
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "replacing write: %s",
             err.message);
    th_check(first_r(path) == -1.0f, "replaced file reads R[0] = %g",
             (double)first_r(path));

    /* dr_atomic_file directly: abort removes the temp and keeps the target. */
    dr_atomic_file f;
    th_check(dr_atomic_begin(path, &f, &err) == DR_OK, "atomic begin: %s",
             err.message);
    th_check(write(f.fd, "garbage", 7) == 7, "write into temp");
    th_check(access(f.temp_path, F_OK) == 0, "temp exists while open");
    th_check(strncmp(f.temp_path, path, strlen(path)) == 0 &&
                 strstr(f.temp_path, ".tmp-") != NULL,
             "temp '%s' sits next to the target", f.temp_path);
    dr_atomic_abort(&f);
    th_check(first_r(path) == -1.0f, "abort keeps the target");
    dr_atomic_file zeroed;
    memset(&zeroed, 0, sizeof zeroed);
    int stdin_open_before = fcntl(0, F_GETFD) != -1;
    dr_atomic_abort(&zeroed); /* must not close fd 0 */
    th_check((fcntl(0, F_GETFD) != -1) == stdin_open_before,
             "abort of a zeroed struct leaves fd 0 alone");

    int leftovers = tu_count_entries(dir, ".tmp-");
    th_measure_le("temporary files left in the output directory",
                  (double)leftovers, 0.0);
}

static void check_bad_reads(const char *dir)
{
    char path[4096];
    dr_error err = {0};
    dr_image *img = (dr_image *)&err; /* must be reset to NULL */

    tu_join(path, sizeof path, dir, "missing.exr");
    expect_failure("read missing file", dr_image_read_exr(path, &img, &err),
                   DR_ERR_IO, &err, path, "No such file");
    th_check(img == NULL, "failed read leaves *out NULL");

    tu_join(path, sizeof path, dir, "not_an_exr.exr");
    FILE *fp = fopen(path, "wb");
    fputs("this is plain text, not an OpenEXR image\n", fp);
    fclose(fp);
    expect_failure("read non-EXR file", dr_image_read_exr(path, &img, &err),
                   DR_ERR_PARSE, &err, path, "not a readable OpenEXR file");

    /* A truncated EXR: a real file cut in half. */
    float big[64 * 64];
    th_rng rng = th_rng_seeded(7);
    for (int i = 0; i < 64 * 64; i++)
        big[i] = (float)th_uniform(&rng);
    dr_exr_channel ch[] = {{"R", big}};
    dr_exr_desc d = {0};
    d.width = 64;
    d.height = 64;
    d.channels = ch;
    d.channel_count = 1;
    d.compression = DR_EXR_COMPRESSION_NONE;
    tu_join(path, sizeof path, dir, "truncated.exr");
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "write for truncation: %s",
             err.message);
    th_check(truncate(path, 8000) == 0, "truncate");
    dr_status s = dr_image_read_exr(path, &img, &err);
    th_check(s != DR_OK && strstr(err.message, path) != NULL,
             "truncated EXR: status %s, message '%s'", dr_status_name(s),
             err.message);
    printf("%-40s -> %s\n", "read truncated EXR", err.message);
    if (s == DR_OK)
        dr_image_destroy(img);

    /* A damaged EXR read as an image keeps our reader's message: it is not
     * handed on to a second decoder. */
    dr_float_image fi;
    tu_join(path, sizeof path, dir, "truncated.exr");
    s = dr_image_read_linear(path, &fi, &err);
    th_check(s == DR_ERR_PARSE && strstr(err.message, "decoding EXR pixels"),
             "truncated EXR through read_linear: %s '%s'", dr_status_name(s), err.message);
    if (s == DR_OK)
        dr_float_image_free(&fi);
    /* The decoded size is held to the bound before anything is allocated. */
    tu_join(path, sizeof path, dir, "bounded.exr");
    th_check(dr_exr_write(path, &d, &err) == DR_OK, "write: %s", err.message);
    s = dr_image_read_exr_bounded(path, 64 * 64 * 4 - 1, &img, &err);
    th_check(s == DR_ERR_NOMEM && strstr(err.message, "64x64 pixels x 1 channels need 16384"),
             "EXR over its bound: %s '%s'", dr_status_name(s), err.message);
    printf("%-40s -> %s\n", "read EXR over its bound", err.message);
    s = dr_image_read_linear_bounded(path, 64 * 64 * 4, &fi, &err);
    th_check(s == DR_ERR_NOMEM, "RGB of a one-channel EXR over its bound: %s '%s'",
             dr_status_name(s), err.message);
    if (s == DR_OK)
        dr_float_image_free(&fi);
    th_check(dr_image_read_exr_bounded(path, 64 * 64 * 4, &img, &err) == DR_OK,
             "EXR within its bound: %s", err.message);
    dr_image_destroy(img);
    img = NULL;

    tu_join(path, sizeof path, dir, "missing.png");
    expect_failure("read_linear missing file",
                   dr_image_read_linear(path, &fi, &err), DR_ERR_IO, &err,
                   path, "cannot read");
    th_check(fi.rgb == NULL && fi.width == 0, "failed read_linear zeroes out");
    tu_join(path, sizeof path, dir, "not_an_exr.exr");
    s = dr_image_read_linear(path, &fi, &err);
    th_check(s != DR_OK && strstr(err.message, path) != NULL,
             "read_linear of text: status %s, message '%s'",
             dr_status_name(s), err.message);
    printf("%-40s -> %s\n", "read_linear non-image", err.message);
}

int main(void)
{
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "exr-errors");
    check_validation(dir);
    check_atomicity(dir);
    check_bad_reads(dir);
    tu_remove_dir(dir);
    return th_finish("test_exr_errors");
}
