/* test_cli_progress.c — what `dropref render` shows of the library's long
 * steps (src/cli/cli_progress.c), fed events as the library sends them:
 * nothing for a step that ends within a second; in a log, one line per long
 * step, begun when it passes a second and ended with its time ("done in",
 * "stopped after" when it failed); on a terminal, a bar redrawn in place
 * and ended by a newline. stderr is sent to a file and read back. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_progress.h"
#include "harness.h"

static void send(cli_progress *p, double fraction, double seconds, int last)
{
    dr_progress_event e = {0};
    e.stage = DR_PROGRESS_DROPLET_BVH;
    e.what = "building the BVH of 5 droplets";
    e.fraction = fraction;
    e.seconds = seconds;
    e.last = last;
    cli_progress_step(p, &e);
}

/* Runs the events of `steps` (fraction, seconds, last triples ending with a
 * negative fraction) and returns what reached stderr. */
static char *shown(int terminal, const double *steps)
{
    char path[] = "/tmp/dropref-cli-progress-XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        return NULL;
    fflush(stderr);
    int saved = dup(STDERR_FILENO);
    dup2(fd, STDERR_FILENO);
    cli_progress p;
    cli_progress_init(&p, "dropref render");
    p.terminal = terminal;
    for (const double *s = steps; s[0] >= 0.0; s += 3)
        send(&p, s[0], s[1], (int)s[2]);
    fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    static char text[4096];
    FILE *f = fdopen(fd, "r");
    rewind(f);
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    unlink(path);
    return text;
}

static void expect(const char *what, const char *got, const char *want)
{
    if (!th_check(got && strcmp(got, want) == 0, "%s: got \"%s\", want \"%s\"", what,
                  got ? got : "(null)", want))
        return;
    printf("%-34s %s", what, strchr(want, '\n') || !*want ? "" : "\n");
    for (const char *c = want; *c; c++)
        putchar(*c == '\r' ? '|' : *c == '\033' ? '^' : *c);
    if (!*want)
        puts("(nothing)");
}

int main(void)
{
    const double short_step[] = {0, 0, 0, 0.5, 0.4, 0, 1, 0.9, 1, -1};
    expect("log, a step of 0.9 s", shown(0, short_step), "");
    expect("terminal, a step of 0.9 s", shown(1, short_step), "");
    const double long_step[] = {0, 0, 0, 0.3, 0.5, 0, 0.6, 1.2, 0, 0.8, 1.9, 0, 1, 2.5, 1, -1};
    expect("log, a step of 2.5 s", shown(0, long_step),
           "dropref render: building the BVH of 5 droplets ... done in 2.5 s\n");
    expect("terminal, a step of 2.5 s", shown(1, long_step),
           "\r[##################............]  60.0% building the BVH of 5 droplets (1 s)\033[K"
           "\r[########################......]  80.0% building the BVH of 5 droplets (2 s)\033[K"
           "\r[##############################] 100.0% building the BVH of 5 droplets (2 s)\033[K"
           "\n");
    const double failed[] = {0, 0, 0, 0.4, 1.5, 0, 0.45, 3.0, 1, -1};
    expect("log, a step failing at 3 s", shown(0, failed),
           "dropref render: building the BVH of 5 droplets ... stopped after 3.0 s\n");
    const double only_last[] = {0, 0, 0, 1, 1.25, 1, 0, 0, 0, 1, 0.1, 1, -1};
    expect("log, a long step then a short one", shown(0, only_last),
           "dropref render: building the BVH of 5 droplets ... done in 1.2 s\n");
    return th_finish("test_cli_progress");
}
