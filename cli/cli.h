/* cli.h: shared command-line handling of the squeal subcommands. */
#ifndef CLI_H
#define CLI_H

#include "../core/sq.h"

#define CLI_MAX_SETS 128
#define CLI_MAX_CASES 64
#define CLI_MAX_POS 8
#define CLI_MAX_VARY 8

typedef struct cli_opts {
    const char *pos[CLI_MAX_POS]; /* positional arguments: CONFIG first */
    int npos;
    const char *sets[CLI_MAX_SETS]; /* --set key.path=VALUE, in order */
    int nsets;
    const char *out;  /* where the command writes: --out DIR, or its stage (cli/main.c), or NULL */
    const char *out_shown; /* the directory the user named, when out is its stage (NULL: out) */
    const char *case_name; /* --case NAME or NULL (the first of several) */
    const char *cases[CLI_MAX_CASES]; /* every --case (squeal run, study: these cases) */
    int ncases;
    int json;         /* --json */
    int resume;       /* --resume */
    int help;         /* --help */
    int quiet;        /* --quiet: no progress */
    int jobs;         /* --jobs N: cases run by N worker processes (squeal run) */
    int worker;       /* --worker (internal): a worker of --jobs, no report */
    const char *vary[CLI_MAX_VARY]; /* --vary KEY=V1,V2,... (squeal study) */
    int nvary;
    int sample;       /* --sample N: a Latin hypercube of N points (squeal study; 0: the grid) */
    unsigned long seed; /* --seed S of the sample (default 1) */
    int seed_given;
} cli_opts;

typedef struct cli_command {
    const char *name;
    const char *summary;
    const char *usage;  /* options after the command name */
    const char *help;   /* longer text */
    int (*run)(const cli_opts *o);
    const char *default_out; /* the output directory without --out (NULL: none written) */
    int staged;              /* writes a set of files, put in place whole on success */
} cli_command;

/* Parses argv after the command name; prints the problem and returns 1 on bad usage. */
int cli_parse(const cli_command *cmd, int argc, char **argv, cli_opts *o);
/* Prints "squeal: <error>" on stderr and returns the exit code of the status. */
int cli_fail(const sq_error *err, int status);
void cli_progress(void *ctx, const char *stage, double fraction);
/* "squeal: warning: [prefix]where: what" on stderr for each (whatever --quiet says). */
void cli_warnings(const sq_warnings *w, const char *prefix);
/* path as the user knows it: a path in the stage o->out with the stage replaced by the directory
 * the user named (into buf[n]); path itself otherwise. */
const char *cli_shown(const cli_opts *o, const char *path, char *buf, size_t n);
/* The 3-D viewer's scripts beside a page in dir (pl_viewer_assets; three_dir NULL: the default):
 * a failure is a warning on stderr, the page then says what is missing. */
void cli_viewer_assets(const char *dir, const char *three_dir);
/* A result file on stdout (--json). */
void cli_cat(const char *path);
void cli_command_help(const cli_command *cmd);
/* A case for a worker (a process of this program, or an MPI rank): run directory out, the case,
 * what progress calls it, the --set list that makes the run the parent's (pl_run_sets), and an
 * estimate of its size (the largest first). */
typedef struct work_item {
    const char *out, *name, *label;
    const char *const *sets;
    int nsets;
    double cost;
    int wave;                      /* 0: a sweep's basis case (pipeline.reuse), before every wave-1 item */
} work_item;

/* MPI (cli/mpi.c): launched by mpirun or srun, MPI is initialised (1), else nothing happens (0). */
int cli_mpi_start(int *argc, char ***argv);
int cli_mpi_rank(void); /* 0 without MPI */
int cli_mpi_size(void); /* 1 without MPI */
/* MPI_Finalize under MPI; returns status. */
int cli_mpi_end(int status);
/* The items over the ranks: rank 0's it[n] (n < 0: rank 0 failed before them; the other ranks'
 * it and n are ignored) to every rank; each rank runs the next one when free, until none is left;
 * returns on every rank once all have finished, *got the list's length (0 or less: the last list,
 * the ranks stop). A failing item aborts the job. */
int cli_mpi_items(const cli_opts *o, const work_item *it, int n, int (*run)(const cli_opts *, const work_item *, sq_error *),
                  int *got, sq_error *err);

int cmd_minimal(const cli_opts *o);
int cmd_vehicle(const cli_opts *o);
int cmd_modes(const cli_opts *o);
int cmd_condense(const cli_opts *o);
int cmd_mbd(const cli_opts *o);
int cmd_kc(const cli_opts *o);
int cmd_cea(const cli_opts *o);

int cmd_run(const cli_opts *o);
int cmd_corner(const cli_opts *o);
int cmd_compare(const cli_opts *o);
int cmd_study(const cli_opts *o);
int cmd_mac(const cli_opts *o);

#endif
