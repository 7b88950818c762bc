/* output_path.c — the checks of dr_output_path.h. They run before a render,
 * so a bad output path costs nothing; the atomic write that follows is
 * still the only thing that touches the path. */
#include "dropref/dr_output_path.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind_of(mode_t mode)
{
    if (S_ISLNK(mode))
        return "a symbolic link (dropref replaces the link itself, never what it points "
               "to: give the target's path)";
    if (S_ISDIR(mode))
        return "a directory";
    if (S_ISCHR(mode) || S_ISBLK(mode))
        return "a device";
    if (S_ISFIFO(mode))
        return "a FIFO";
    if (S_ISSOCK(mode))
        return "a socket";
    return "not a regular file";
}

dr_status dr_output_path_check(const char *path, const dr_output_path_desc *desc,
                               dr_error *err)
{
    const char *option = desc && desc->option ? desc->option : "output";
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "%s: the path is empty", option);
    const char *ext = desc ? desc->extension : NULL;
    size_t len = strlen(path);
    if (ext && (len < strlen(ext) || strcasecmp(path + len - strlen(ext), ext) != 0))
        return dr_error_set(err, DR_ERR_INVALID, "%s %s: the file must end in %s", option, path,
                            ext);
    struct stat st;
    if (lstat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode))
            return dr_error_set(err, DR_ERR_INVALID, "%s %s: is %s; refusing to replace it",
                                option, path, kind_of(st.st_mode));
        for (size_t i = 0; desc && i < desc->input_count; i++) {
            struct stat in;
            if (desc->inputs[i] && stat(desc->inputs[i], &in) == 0 &&
                in.st_dev == st.st_dev && in.st_ino == st.st_ino)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s %s: is the input file %s; refusing to overwrite it",
                                    option, path, desc->inputs[i]);
        }
    } else if (errno != ENOENT) {
        int e = errno;
        return dr_error_set(err, DR_ERR_IO, "%s %s: %s", option, path, strerror(e));
    }
    /* The directory must take the temporary file the write will create.
     * Asked, not tried: a probe file would itself be a temporary that a
     * signal could leave behind. */
    char *dir = strdup(path);
    if (!dir)
        return dr_error_set(err, DR_ERR_NOMEM, "%s %s: out of memory", option, path);
    char *slash = strrchr(dir, '/');
    const char *parent = slash == dir ? "/" : slash ? (*slash = '\0', dir) : ".";
    struct stat ds;
    dr_status status = DR_OK;
    if (stat(parent, &ds) != 0) {
        int e = errno;
        status = dr_error_set(err, DR_ERR_IO, "%s %s: directory %s: %s", option, path, parent,
                              strerror(e));
    } else if (!S_ISDIR(ds.st_mode)) {
        status = dr_error_set(err, DR_ERR_IO, "%s %s: %s is not a directory", option, path,
                              parent);
    } else if (faccessat(AT_FDCWD, parent, W_OK | X_OK, AT_EACCESS) != 0) {
        int e = errno;
        status = dr_error_set(err, DR_ERR_IO, "%s %s: cannot create files in %s: %s", option,
                              path, parent, strerror(e));
    }
    free(dir);
    return status;
}
