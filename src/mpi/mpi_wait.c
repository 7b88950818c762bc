/* mpi_wait.c — waits that sleep instead of spinning, and the host name. */
#include <stdio.h>
#include <time.h>

#include "mpi_internal.h"

void mt_wait(MPI_Request *req, MPI_Status *status)
{
    /* A few tests back to back first: an answer already on its way costs
     * no sleep. */
    long sleep_ns = 2000;
    for (int spins = 0;; spins++) {
        int done = 0;
        MPI_Test(req, &done, status ? status : MPI_STATUS_IGNORE);
        if (done)
            return;
        if (spins < 64)
            continue;
        struct timespec pause = {0, sleep_ns};
        nanosleep(&pause, NULL);
        if (sleep_ns < 1000000L)
            sleep_ns *= 2;
    }
}

void mpi_barrier(MPI_Comm comm)
{
    MPI_Request req;
    MPI_Ibarrier(comm, &req);
    mt_wait(&req, NULL);
}

double mt_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void mpi_host_name(char *out, size_t size)
{
    char name[MPI_MAX_PROCESSOR_NAME];
    int len = 0;
    if (MPI_Get_processor_name(name, &len) != MPI_SUCCESS || len <= 0)
        snprintf(name, sizeof name, "unknown host");
    snprintf(out, size, "%s", name);
}
