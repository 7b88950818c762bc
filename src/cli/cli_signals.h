/* cli_signals.h — SIGINT, SIGTERM and SIGHUP while an output is written.
 *
 * Outputs are written to a temporary file and renamed (dr_atomic_file.h).
 * A signal that killed the process between the two left the temporary file
 * behind. So while an output is being written such a signal is held, and
 * delivered (with its default action: the process ends by it) as soon as
 * the write is complete or abandoned and the temporary file gone. At any
 * other time it acts at once, as usual. This is process state, so it lives
 * in the command, not in the library.
 */
#ifndef DROPREF_CLI_SIGNALS_H
#define DROPREF_CLI_SIGNALS_H

/* Installs the handlers; main() calls it once, before any thread starts. */
void cli_signals_install(void);

/* Brackets the writing of one or more outputs. */
void cli_output_begin(void);
void cli_output_end(void);

#endif
