/* cli_signals.c — see cli_signals.h. The handler touches only two
 * sig_atomic_t flags and async-signal-safe calls (signal, raise), so it is
 * safe on whichever thread the signal lands. */
#include "cli_signals.h"

#include <signal.h>
#include <string.h>

static volatile sig_atomic_t writing;
static volatile sig_atomic_t held;

static void on_signal(int sig)
{
    if (writing) {
        held = sig;
        return;
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_signals_install(void)
{
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESTART; /* a held signal must not fail a write with EINTR */
        struct sigaction old;
        /* A signal the caller ignores (nohup) stays ignored. */
        if (sigaction(signals[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(signals[i], &sa, NULL);
    }
}

void cli_output_begin(void)
{
    writing = 1;
}

void cli_output_end(void)
{
    writing = 0;
    int sig = held;
    if (sig) {
        held = 0;
        signal(sig, SIG_DFL);
        raise(sig);
    }
}
