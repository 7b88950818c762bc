/* fuzz_suite.c — a validation suite file, read through `dropref validate`'s
 * own entry point (cli_validate_run, src/cli/cli_validate.c) as the command
 * line reads it. Its cases name scenes relative to the suite, which the
 * fuzz directory does not hold: a case that parses fails to load its scene
 * and nothing is rendered. The command's output (stdout and stderr) is the
 * message; its exit status the status: 0 ok, 1 DR_ERR_PARSE (the suite or a
 * case failed), 2 DR_ERR_INVALID (the command line). */
#include "fuzz_common.h"

#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

const char fuzz_target_name[] = "suite";
const char fuzz_target_place[] = ""; /* the command's own words */

void fuzz_target_run(const uint8_t *data, size_t size, fuzz_outcome *out)
{
    char path[1024], log[1024];
    out->scene = NULL;
    dr_error_clear(&out->err);
    if (!fuzz_write("suite.json", data, size, path, sizeof path)) {
        out->status = dr_error_set(&out->err, DR_ERR_IO, "suite.json: cannot be written");
        return;
    }
    snprintf(log, sizeof log, "%s/stderr.txt", fuzz_dir());
    fflush(stdout);
    fflush(stderr);
    int saved_out = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
    char command[] = "validate";
    char *argv[3] = {command, path, NULL};
    int code = cli_validate_run(2, argv);
    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, STDOUT_FILENO);
    dup2(saved_err, STDERR_FILENO);
    close(saved_out);
    close(saved_err);
    FILE *f = fopen(log, "r");
    size_t n = f ? fread(out->err.message, 1, sizeof out->err.message - 1, f) : 0;
    out->err.message[n] = '\0';
    if (f)
        fclose(f);
    out->status = code == CLI_EXIT_OK ? DR_OK
                  : code == CLI_EXIT_USAGE ? DR_ERR_INVALID
                                           : DR_ERR_PARSE;
    out->err.status = out->status;
}
