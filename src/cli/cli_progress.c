/* cli_progress.c — cli_progress.h: what a long step shows on stderr. */
#include "cli_progress.h"

#include <stdio.h>
#include <unistd.h>

/* A step that ends sooner is not worth a line. */
static const double SHOW_AFTER_SECONDS = 1.0;

void cli_progress_init(cli_progress *p, const char *command)
{
    p->command = command;
    p->terminal = isatty(STDERR_FILENO);
    p->shown = 0;
}

static void draw_bar(const dr_progress_event *e)
{
    enum { WIDTH = 30 };
    int filled = (int)(e->fraction * WIDTH + 0.5);
    fputc('\r', stderr);
    fputc('[', stderr);
    for (int i = 0; i < WIDTH; i++)
        fputc(i < filled ? '#' : '.', stderr);
    /* \033[K: clear what a longer line drawn before left */
    fprintf(stderr, "] %5.1f%% %s (%.0f s)\033[K", 100.0 * e->fraction, e->what, e->seconds);
}

void cli_progress_step(void *user, const dr_progress_event *e)
{
    cli_progress *p = user;
    if (!p->shown && e->seconds < SHOW_AFTER_SECONDS)
        return;
    int first = !p->shown;
    p->shown = 1;
    if (p->terminal) {
        draw_bar(e);
        if (e->last)
            fputs(e->fraction >= 1.0 ? "\n" : " stopped\n", stderr);
    } else {
        /* One line: its start when the step passes a second, its end with
         * the step's. */
        if (first)
            fprintf(stderr, "%s: %s ...", p->command, e->what);
        if (e->last)
            fprintf(stderr, e->fraction >= 1.0 ? " done in %.1f s\n" : " stopped after %.1f s\n",
                    e->seconds);
    }
    fflush(stderr);
    if (e->last)
        p->shown = 0;
}
