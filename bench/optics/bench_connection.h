/* bench_connection.h — the --connection mode of bench_optics. */
#ifndef DROPREF_BENCH_CONNECTION_H
#define DROPREF_BENCH_CONNECTION_H

/* Prints the markdown table of connection solves per second; quick: a
 * smaller batch. */
void bench_connection(int quick);

#endif
