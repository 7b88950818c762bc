/* mpi_agree.c — every rank's status agreed, the failing rank named by
 * rank 0. Only the lowest failing rank's message travels (no gather of
 * every rank's message), so the cost does not grow with the ranks. */
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "mpi_internal.h"

typedef struct agree_report {
    char host[64];
    char message[DR_ERROR_MESSAGE_SIZE];
} agree_report;

dr_status mpi_agree(MPI_Comm comm, dr_status mine, dr_error *err)
{
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    int key = mine != DR_OK ? rank : INT_MAX, first = INT_MAX;
    MPI_Request req;
    MPI_Iallreduce(&key, &first, 1, MPI_INT, MPI_MIN, comm, &req);
    mt_wait(&req, NULL);
    if (first == INT_MAX)
        return DR_OK;
    int32_t status = (int32_t)mine;
    MPI_Ibcast(&status, 1, MPI_INT32_T, first, comm, &req);
    mt_wait(&req, NULL);
    if (first != 0 && rank == first) {
        agree_report r;
        memset(&r, 0, sizeof r);
        mpi_host_name(r.host, sizeof r.host);
        snprintf(r.message, sizeof r.message, "%s", err ? err->message : "(no message)");
        MPI_Isend(&r, (int)sizeof r, MPI_BYTE, 0, MT_TAG_AGREE, comm, &req);
        mt_wait(&req, NULL);
    } else if (first != 0 && rank == 0) {
        agree_report r;
        MPI_Irecv(&r, (int)sizeof r, MPI_BYTE, first, MT_TAG_AGREE, comm, &req);
        mt_wait(&req, NULL);
        r.host[sizeof r.host - 1] = '\0';
        r.message[sizeof r.message - 1] = '\0';
        dr_error_set(err, (dr_status)status, "rank %d of %d on %s: %s", first, size, r.host,
                     r.message);
    }
    if (rank != 0 && mine == DR_OK)
        dr_error_set(err, (dr_status)status, "rank %d of %d failed (rank 0 reports why)", first,
                     size);
    return (dr_status)status;
}
