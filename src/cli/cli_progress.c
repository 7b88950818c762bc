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
    p->tenths = 0;
    p->round = 0;
}

static void bar(double fraction)
{
    enum { WIDTH = 30 };
    int filled = (int)(fraction * WIDTH + 0.5);
    fputc('[', stderr);
    for (int i = 0; i < WIDTH; i++)
        fputc(i < filled ? '#' : '.', stderr);
    fprintf(stderr, "] %5.1f%%", 100.0 * fraction);
}

/* A round toward a noise target: what is known, since the total is not. */
static void round_text(const dr_progress_event *e)
{
    if (e->last) {
        fprintf(stderr, "%u spp in %d rounds, noise %.4g (target %.4g), %.1f s", e->spp, e->round,
                e->noise, e->target_noise, e->seconds);
        return;
    }
    fprintf(stderr, "round %d: %u spp + %u", e->round, e->spp, e->round_spp);
    if (e->round > 1)
        fprintf(stderr, ", noise %.4g against %.4g", e->noise, e->target_noise);
    if (e->last_round_seconds > 0.0)
        fprintf(stderr, ", last round %.1f s", e->last_round_seconds);
}

static void time_left(const dr_progress_event *e)
{
    if (!e->last && e->fraction > 0.02)
        fprintf(stderr, ", about %.0f s left", e->seconds * (1.0 - e->fraction) / e->fraction);
}

static void on_terminal(cli_progress *p, const dr_progress_event *e)
{
    (void)p;
    fputc('\r', stderr);
    if (e->stage == DR_PROGRESS_ROUND) {
        round_text(e);
        if (!e->last) {
            fputs("  ", stderr);
            bar(e->fraction);
        }
    } else {
        bar(e->fraction);
        fprintf(stderr, " %s (%.0f s", e->what, e->seconds);
        if (e->stage == DR_PROGRESS_PIXELS)
            time_left(e);
        fputc(')', stderr);
    }
    /* \033[K: clear what a longer line drawn before left */
    fputs("\033[K", stderr);
    if (e->last)
        fputs(e->stage == DR_PROGRESS_ROUND || e->fraction >= 1.0 ? "\n" : " stopped\n", stderr);
}

/* Not a terminal: the load and BVH steps on one line, begun when they pass
 * a second and ended with their time; the pixels one line per tenth; the
 * rounds one line each. */
static void in_a_log(cli_progress *p, const dr_progress_event *e, int first)
{
    if (e->stage == DR_PROGRESS_ROUND) {
        if (e->round == p->round && !e->last)
            return;
        p->round = e->round;
        fprintf(stderr, "%s: ", p->command);
        round_text(e);
        fputc('\n', stderr);
        return;
    }
    if (e->stage == DR_PROGRESS_PIXELS) {
        int tenths = (int)(e->fraction * 10.0);
        if (!first && tenths <= p->tenths && !e->last)
            return;
        p->tenths = tenths;
        fprintf(stderr, "%s: %s %3.0f%% (%.1f s", p->command, e->what, 100.0 * e->fraction,
                e->seconds);
        time_left(e);
        fputs(e->last ? ", done)\n" : ")\n", stderr);
        return;
    }
    if (first)
        fprintf(stderr, "%s: %s ...", p->command, e->what);
    if (e->last)
        fprintf(stderr, e->fraction >= 1.0 ? " done in %.1f s\n" : " stopped after %.1f s\n",
                e->seconds);
}

void cli_progress_step(void *user, const dr_progress_event *e)
{
    cli_progress *p = user;
    if (!p->shown && e->seconds < SHOW_AFTER_SECONDS)
        return;
    int first = !p->shown;
    p->shown = 1;
    if (p->terminal)
        on_terminal(p, e);
    else
        in_a_log(p, e, first);
    fflush(stderr);
    if (e->last) {
        p->shown = 0;
        p->tenths = 0;
        p->round = 0;
    }
}
