/* cli.h: shared command-line handling of the squeal subcommands. */
#ifndef CLI_H
#define CLI_H

#include "../core/sq.h"

#define CLI_MAX_SETS 128
#define CLI_MAX_POS 8

typedef struct cli_opts {
    const char *pos[CLI_MAX_POS]; /* positional arguments: CONFIG first */
    int npos;
    const char *sets[CLI_MAX_SETS]; /* --set key.path=VALUE, in order */
    int nsets;
    const char *out;  /* --out DIR or NULL */
    const char *case_name; /* --case NAME or NULL */
    int json;         /* --json */
    int resume;       /* --resume */
    int help;         /* --help */
    int quiet;        /* --quiet: no progress */
    int jobs;         /* --jobs N: cases run by N worker processes (squeal run) */
    int worker;       /* --worker (internal): a worker of --jobs, no report */
} cli_opts;

typedef struct cli_command {
    const char *name;
    const char *summary;
    const char *usage;  /* options after the command name */
    const char *help;   /* longer text */
    int (*run)(const cli_opts *o);
} cli_command;

/* Parses argv after the command name; prints the problem and returns 1 on bad usage. */
int cli_parse(const cli_command *cmd, int argc, char **argv, cli_opts *o);
/* Prints "squeal: <error>" on stderr and returns the exit code of the status. */
int cli_fail(const sq_error *err, int status);
void cli_progress(void *ctx, const char *stage, double fraction);
/* "squeal: warning: [prefix]where: what" on stderr for each (whatever --quiet says). */
void cli_warnings(const sq_warnings *w, const char *prefix);
void cli_command_help(const cli_command *cmd);
/* snprintf into a path buffer; a path that does not fit is an error (never a truncated name). */
int cli_path(char *out, size_t n, sq_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* rel against the directory of file (rel absolute: itself), as configs name their files */
int cli_beside(const char *file, const char *rel, char *out, size_t n, sq_error *err);
int cmd_minimal(const cli_opts *o);
int cmd_vehicle(const cli_opts *o);
int cmd_modes(const cli_opts *o);
int cmd_condense(const cli_opts *o);
int cmd_mbd(const cli_opts *o);
int cmd_kc(const cli_opts *o);
int cmd_cea(const cli_opts *o);

/* The outputs of one CEA run into dir (cea.json, tables, pressure maps, root locus, VTU, map),
 * shared by `squeal cea` and `squeal run`. */
struct fe_cea_study;
struct fe_cea_run;
int cli_cea_outputs(const char *dir, const struct fe_cea_study *s, const struct fe_cea_run *r,
                    const char *json, sq_error *err);
/* The "pads" array of a run: per pad Sq, pressures, contact ratio, force, centre of pressure. */
void cli_cea_pads_json(const struct fe_cea_study *s, const struct fe_cea_run *r, sq_json *j);
/* The pads' filled pressure maps (PNG at path), or with ref_p (the reference's pressures per
 * pair, its name and its Sq per pad) the maps of the change from it. */
int cli_pad_maps(const char *path, const struct fe_cea_study *s, const struct fe_cea_run *r, const double *ref_p,
                 const char *ref_name, const double *ref_sq, sq_error *err);
/* The squeal.cea/1 JSON of a run (an object). */
void cli_cea_json(const struct fe_cea_study *s, const struct fe_cea_run *r, sq_json *j);
int cmd_run(const cli_opts *o);
int cmd_corner(const cli_opts *o);
struct mbd_config;
/* The brake corner FE model of the vehicle config's brake.front dimensions (Gmsh on
 * pipeline.corner_geo at pipeline.corner_level, gmsh_post beside this program) in dir: its path
 * (dir/corner.inp) into inp. An unchanged mesh (dir/corner.params) is kept. */
int cli_corner_mesh(const char *config, const struct mbd_config *cfg, const char *dir, int quiet, char *inp,
                    size_t ninp, sq_error *err);
int cmd_compare(const cli_opts *o);

#endif
