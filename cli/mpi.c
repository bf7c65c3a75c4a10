/* mpi.c: squeal run and squeal study over the ranks of an MPI job (Open MPI's mpirun, or Slurm's
 * srun launching the same binary). The only file that includes mpi.h. Rank 0 prepares the run
 * (the knuckle, the corners) and lists the cases; every rank, rank 0 too, takes the next case
 * when it is free (dynamic assignment: rank 0 hands them out from a thread of its own, the
 * largest models first); rank 0 writes the report once every rank has finished. A rank that dies
 * ends the job (the launcher stops the others): what is finished is in the case files, and
 * --resume carries on. Without a launcher nothing here runs MPI and the program is as it was. */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include "cli.h"

#include <dlfcn.h>
#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { TAG_ASK = 1, TAG_NEXT = 2, TAG_END = 3 };

static int mpi_on, mpi_rank, mpi_size;

/* One BLAS thread per rank unless the environment says otherwise: OpenBLAS read its variable
 * before main, so its setter, where the BLAS has one. */
static void one_blas_thread(void)
{
    void *sym;
    void (*set)(int);
    if (getenv("OPENBLAS_NUM_THREADS") || getenv("OMP_NUM_THREADS")) return;
    setenv("OMP_NUM_THREADS", "1", 0);
    if (!(sym = dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) return;
    memcpy(&set, &sym, sizeof set);
    set(1);
}

int cli_mpi_start(int *argc, char ***argv)
{
    int provided = 0;
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_RANK")) return 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "squeal: error: MPI_Init_thread failed\n");
        exit(2);
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
    if (mpi_size > 1 && provided < MPI_THREAD_MULTIPLE) {
        if (mpi_rank == 0)
            fprintf(stderr, "squeal: error: this MPI gives thread level %d, not MPI_THREAD_MULTIPLE (rank 0 hands out "
                            "the cases from a thread while it runs one)\n", provided);
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    mpi_on = 1;
    one_blas_thread();
    return 1;
}

int cli_mpi_rank(void)
{
    return mpi_on ? mpi_rank : 0;
}

int cli_mpi_size(void)
{
    return mpi_on ? mpi_size : 1;
}

int cli_mpi_end(int status)
{
    if (mpi_on) MPI_Finalize(); /* a failure while ranks still run aborted the job where it happened */
    return status;
}

/* ---- the items: rank 0's list to every rank ------------------------------------------------ */

/* n, then per item out, name, label, nsets and the sets, NUL-separated. */
static char *pack(const work_item *it, int n, size_t *len)
{
    size_t cap = 64, k = 0;
    char *b = sq_malloc(cap), num[32];
    int i, j;
#define PUT(s)                                                              \
    do {                                                                    \
        size_t l_ = strlen(s) + 1;                                          \
        while (b && k + l_ > cap) {                                         \
            char *nb_ = sq_realloc(b, cap *= 2);                            \
            if (!nb_) sq_free(b);                                           \
            b = nb_;                                                        \
        }                                                                   \
        if (b) memcpy(b + k, s, l_);                                        \
        k += l_;                                                            \
    } while (0)
    snprintf(num, sizeof num, "%d", n);
    PUT(num);
    for (i = 0; i < n; i++) {
        PUT(it[i].out);
        PUT(it[i].name);
        PUT(it[i].label);
        snprintf(num, sizeof num, "%d", it[i].nsets);
        PUT(num);
        for (j = 0; j < it[i].nsets; j++) PUT(it[i].sets[j]);
    }
#undef PUT
    *len = k;
    return b;
}

/* The items of a packed list, pointing into b; *sets receives the set pointers' array. */
static work_item *unpack(char *b, size_t len, int *n, const char ***sets)
{
    char *p = b, *end = b + len;
    int i, j, total = 0;
    work_item *it;
    const char **sp;
    char *q;
    *n = atoi(p);
    /* the set pointers: count them first */
    for (q = p + strlen(p) + 1, i = 0; i < *n && q < end; i++) {
        int ns;
        q += strlen(q) + 1;
        q += strlen(q) + 1;
        q += strlen(q) + 1;
        ns = atoi(q);
        q += strlen(q) + 1;
        total += ns;
        for (j = 0; j < ns && q < end; j++) q += strlen(q) + 1;
    }
    it = sq_calloc((size_t)(*n > 0 ? *n : 1), sizeof *it);
    sp = sq_calloc((size_t)(total > 0 ? total : 1), sizeof *sp);
    if (!it || !sp) {
        sq_free(it);
        sq_free(sp);
        return NULL;
    }
    *sets = sp;
    for (q = p + strlen(p) + 1, i = 0; i < *n; i++) {
        it[i].out = q;
        q += strlen(q) + 1;
        it[i].name = q;
        q += strlen(q) + 1;
        it[i].label = q;
        q += strlen(q) + 1;
        it[i].nsets = atoi(q);
        q += strlen(q) + 1;
        it[i].sets = sp;
        for (j = 0; j < it[i].nsets; j++) {
            *sp++ = q;
            q += strlen(q) + 1;
        }
    }
    return it;
}

/* ---- handing them out ---------------------------------------------------------------------- */

typedef struct dispatch {
    pthread_mutex_t mu;
    int next, n;
} dispatch;

static int take(dispatch *d)
{
    int k;
    pthread_mutex_lock(&d->mu);
    k = d->next < d->n ? d->next++ : -1;
    pthread_mutex_unlock(&d->mu);
    return k;
}

/* Waits for req, polling every 20 ms: a blocking MPI_Recv spins (Open MPI's progress loop) and
 * would take a core from the case rank 0 runs beside it, or from a rank still computing. */
static void wait_idle(MPI_Request *req, MPI_Status *st)
{
    const struct timespec nap = {0, 20000000};
    int flag = 0;
    for (;;) {
        MPI_Test(req, &flag, st);
        if (flag) return;
        nanosleep(&nap, NULL);
    }
}

/* Rank 0's thread: the next item to every rank that asks, until each has been told "none". */
static void *serve(void *arg)
{
    dispatch *d = arg;
    int finished = 0;
    while (finished < mpi_size - 1) {
        int ask, k;
        MPI_Status st;
        MPI_Request req;
        MPI_Irecv(&ask, 1, MPI_INT, MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &req);
        wait_idle(&req, &st);
        k = take(d);
        if (k < 0) finished++;
        MPI_Send(&k, 1, MPI_INT, st.MPI_SOURCE, TAG_NEXT, MPI_COMM_WORLD);
    }
    return NULL;
}

int cli_mpi_items(const cli_opts *o, const work_item *it, int n, int (*run)(const cli_opts *, const work_item *, sq_error *),
                  int *got, sq_error *err)
{
    char *blob = NULL;
    long len = 0;
    size_t plen = 0;
    work_item *mine = NULL;
    const char **sets = NULL;
    int count = n, rc = SQ_OK, k;
    dispatch d;
    pthread_t th;
    if (mpi_rank == 0) { /* the list, or -1: rank 0 failed before it (its error is printed) */
        if (n >= 0 && !(blob = pack(it, n, &plen))) count = -1;
        len = count < 0 ? -1 : (long)plen;
    }
    MPI_Bcast(&len, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    *got = -1;
    if (len < 0) { /* rank 0 failed before the cases, and says why; the others have nothing to do */
        sq_free(blob);
        if (mpi_rank == 0 && n >= 0) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        return SQ_OK;
    }
    if (mpi_rank != 0 && !(blob = sq_malloc((size_t)len))) MPI_Abort(MPI_COMM_WORLD, 3);
    MPI_Bcast(blob, (int)len, MPI_CHAR, 0, MPI_COMM_WORLD);
    if (!(mine = unpack(blob, (size_t)len, &count, &sets))) MPI_Abort(MPI_COMM_WORLD, 3);
    *got = count;
    d.next = 0;
    d.n = count;
    pthread_mutex_init(&d.mu, NULL);
    if (mpi_rank == 0 && mpi_size > 1 && pthread_create(&th, NULL, serve, &d) != 0) MPI_Abort(MPI_COMM_WORLD, 3);
    for (;;) {
        if (mpi_rank == 0) {
            k = take(&d);
        } else {
            int ask = 1;
            MPI_Request req;
            MPI_Send(&ask, 1, MPI_INT, 0, TAG_ASK, MPI_COMM_WORLD);
            MPI_Irecv(&k, 1, MPI_INT, 0, TAG_NEXT, MPI_COMM_WORLD, &req);
            wait_idle(&req, MPI_STATUS_IGNORE);
        }
        if (k < 0) break;
        if (!o->quiet) fprintf(stderr, "squeal: rank %d: case %s (%d of %d): started\n", mpi_rank, mine[k].label, k + 1, count);
        if ((rc = run(o, &mine[k], err)) != SQ_OK) { /* the job ends; --resume carries on */
            char pre[64];
            snprintf(pre, sizeof pre, "rank %d", mpi_rank);
            fprintf(stderr, "squeal: %s: case %s failed; the job stops (--resume carries on)\n", pre, mine[k].label);
            cli_fail(err, rc);
            MPI_Abort(MPI_COMM_WORLD, rc > 0 ? rc : 2);
        }
        if (!o->quiet) fprintf(stderr, "squeal: rank %d: case %s (%d of %d): done\n", mpi_rank, mine[k].label, k + 1, count);
    }
    if (mpi_rank == 0 && mpi_size > 1) { /* every rank has finished: tell them so */
        int end = 1, r;
        pthread_join(th, NULL);
        for (r = 1; r < mpi_size; r++) MPI_Send(&end, 1, MPI_INT, r, TAG_END, MPI_COMM_WORLD);
    } else if (mpi_size > 1) { /* idle (not spinning) while others still compute */
        int end;
        MPI_Request req;
        MPI_Irecv(&end, 1, MPI_INT, 0, TAG_END, MPI_COMM_WORLD, &req);
        wait_idle(&req, MPI_STATUS_IGNORE);
    }
    pthread_mutex_destroy(&d.mu);
    sq_free(mine);
    sq_free(sets);
    sq_free(blob);
    return SQ_OK;
}
