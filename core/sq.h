/* sq.h: squeal core -- status codes, error record, allocation, YAML configs with a schema,
 * --set overrides, JSON/CSV writers, atomic files, progress and small dense math. */
#ifndef SQ_H
#define SQ_H

#include <stddef.h>
#include <stdarg.h>
#include <complex.h>
#include <stdio.h>

#define SQ_VERSION "0.1.0"
#define SQ_PI 3.14159265358979323846
#define SQ_DEG (SQ_PI / 180.0) /* rad per degree */

/* ---------------------------------------------------------------------------------------------
 * Status codes: 0 ok, < 0 error, > 0 warning (the result is still valid).
 * X(name, value, message, cli exit code)
 * ------------------------------------------------------------------------------------------- */
#define SQ_STATUS_LIST(X)                                                          \
    X(SQ_OK, 0, "ok", 0)                                                           \
    X(SQ_WARN_NOT_CONVERGED, 1, "converged only loosely", 0)                       \
    X(SQ_WARN_CHECK, 2, "a check of the result is outside its tolerance", 0)       \
    X(SQ_ERR_INPUT, -1, "bad input", 1)                                            \
    X(SQ_ERR_ARG, -2, "invalid argument", 1)                                       \
    X(SQ_ERR_NOMEM, -3, "out of memory", 2)                                        \
    X(SQ_ERR_NUMERIC, -4, "numerical failure", 2)                                  \
    X(SQ_ERR_IO, -5, "input/output error", 3)                                      \
    X(SQ_ERR_EXTERNAL, -6, "external program failed", 3)

enum sq_status {
#define SQ_X_ENUM(name, value, msg, exitcode) name = value,
    SQ_STATUS_LIST(SQ_X_ENUM)
#undef SQ_X_ENUM
};

const char *sq_status_message(int status);
int sq_status_exit_code(int status); /* 0 ok, 1 bad input, 2 numerical, 3 I/O */

/* Error record, filled by the function that failed; the first error wins. */
typedef struct sq_error {
    int status;          /* one of SQ_*, 0 when empty */
    char file[256];      /* config or mesh file, or "--set a.b" for an override; "" if none */
    int line, col;       /* 1-based; 0 when not known */
    char entity[160];    /* what is wrong: "shoe.inertia_kgm2[1]", "element 4121", "point lca_outer" */
    char value[96];      /* the offending value as text, "" if none */
    char expected[160];  /* what was expected: "> 0", "a number", "" if none */
    char what[320];      /* free text explanation, "" if none */
} sq_error;

void sq_error_clear(sq_error *e);
/* Fills e (if e is non-NULL and still empty) and returns status. Any string may be NULL. */
int sq_error_set(sq_error *e, int status, const char *file, int line, int col, const char *entity,
                 const char *value, const char *expected, const char *what_fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 9, 10)))
#endif
    ;
/* "file:line:col: entity = value, expected X: what" into buf; returns buf. */
char *sq_error_format(const sq_error *e, char *buf, size_t n);

/* Warnings a result carries: the result stands, but its user must see them (case files,
 * reports, the command line). The first SQ_MAX_WARNINGS are kept, the rest counted. */
#define SQ_MAX_WARNINGS 16
typedef struct sq_warning {
    int status;          /* > 0: SQ_WARN_* */
    char where[64];      /* the stage or entity: "real modes", "pad inner" */
    char what[320];
} sq_warning;

typedef struct sq_warnings {
    int n, dropped;
    sq_warning w[SQ_MAX_WARNINGS];
} sq_warnings;

/* Adds a warning (a repeat of one already held, the same status, where and text, is dropped). */
void sq_warn(sq_warnings *w, int status, const char *where, const char *what_fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Appends every warning of src to dst (in order), where prefixed by prefix (or not, NULL). */
void sq_warnings_add(sq_warnings *dst, const sq_warnings *src, const char *prefix);

/* ---------------------------------------------------------------------------------------------
 * Allocation: every allocation of the project goes through these, so a test can make the k-th
 * one fail (sq_alloc_fail_after(k); k < 0 disables).
 * ------------------------------------------------------------------------------------------- */
void *sq_malloc(size_t n);
void *sq_calloc(size_t count, size_t size);
void *sq_realloc(void *p, size_t n);
void sq_free(void *p);
char *sq_strdup(const char *s);
void sq_alloc_fail_after(long k);
long sq_alloc_count(void); /* allocations made so far (for fault-injection loops) */
/* The same allocations without fault injection, for the hooks of the libraries we call
 * (CHOLMOD's), so their large blocks get the huge-page advice too. */
void *sq_sys_malloc(size_t n);
void *sq_sys_calloc(size_t count, size_t size);
void *sq_sys_realloc(void *p, size_t n);

/* ---------------------------------------------------------------------------------------------
 * Growable text buffer.
 * ------------------------------------------------------------------------------------------- */
typedef struct sq_buf {
    char *data; /* [cap], NUL-terminated at len */
    size_t len, cap;
    int failed; /* set when an allocation failed; later appends are no-ops */
} sq_buf;

void sq_buf_init(sq_buf *b);
void sq_buf_free(sq_buf *b);
void sq_buf_append(sq_buf *b, const char *s, size_t n);
void sq_buf_puts(sq_buf *b, const char *s);
void sq_buf_printf(sq_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* ---------------------------------------------------------------------------------------------
 * Files.
 * ------------------------------------------------------------------------------------------- */
/* Writes data to path through "path.tmp.<pid>" and rename(), so a crash never leaves a
 * half-written file. */
int sq_file_write_atomic(const char *path, const char *data, size_t n, sq_error *err);
int sq_mkdir_p(const char *dir, sq_error *err);
/* Whether dir can be written (made, if it does not exist) without making it: the directory or
 * its nearest existing ancestor is a directory this process may write in; SQ_ERR_IO otherwise. */
int sq_out_dir_check(const char *dir, sq_error *err);
/* An output set written whole (core/outset.c): the command writes into stage; commit puts the
 * files in dir (one rename when dir is new, file by file over an existing dir), abort removes
 * them, leaving dir as it was. begin also removes stages left by killed processes. */
typedef struct sq_outset {
    char dir[4096];   /* the directory named by the user, without trailing '/' */
    char stage[4300]; /* where the command writes */
    int inside;       /* the stage is inside dir (dir existed) */
    int open;         /* begun, neither committed nor aborted */
} sq_outset;
int sq_outset_begin(sq_outset *s, const char *dir, sq_error *err);
int sq_outset_commit(sq_outset *s, sq_error *err);
void sq_outset_abort(sq_outset *s);
/* dir + "/" + name into out[n]; SQ_ERR_ARG if it does not fit. */
int sq_path_join(char *out, size_t n, const char *dir, const char *name, sq_error *err);
/* snprintf into a path buffer; a path that does not fit is an error (never a truncated name). */
int sq_pathf(char *out, size_t n, sq_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Opens an input file for reading: NULL if it cannot be opened or is not a regular file (a
 * directory, a device such as /dev/zero, a pipe: none has an end a reader can trust), *why then
 * the reason (a static text). */
FILE *sq_input_open(const char *path, const char *mode, const char **why);
/* Copies the regular file from to to (written atomically). */
int sq_file_copy(const char *from, const char *to, sq_error *err);
/* Reads one line of a text file into *buf (grown as needed, NUL-terminated, the newline kept):
 * 1 a line, 0 end of file, SQ_ERR_NOMEM. *bad_col is the 1-based column of its first control byte
 * (NUL or below 0x20 other than tab, CR, LF; or DEL), 0 for none: text input holds none. */
int sq_read_line(FILE *f, char **buf, size_t *cap, size_t *len, size_t *bad_col);
/* SQ_ERR_INPUT "a control byte (0xNN) in a text file" at path:line:col (col: sq_read_line's
 * bad_col of text). */
int sq_control_byte_error(sq_error *err, const char *path, int line, const char *text, size_t col);
/* A name that can be a file-name component (a case's directory): 1..63 letters, digits, '_',
 * '-', '.', '+', not starting with '.' or '-'. */
int sq_name_ok(const char *s);
/* rel against the directory of file (rel absolute: itself), as configs name their files. */
int sq_path_beside(const char *file, const char *rel, char *out, size_t n, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * YAML document tree (libyaml), with marks for error messages.
 * ------------------------------------------------------------------------------------------- */
typedef enum { SQ_NODE_SCALAR, SQ_NODE_MAP, SQ_NODE_SEQ } sq_node_kind;

typedef struct sq_node {
    sq_node_kind kind;
    char *text;            /* scalar text (SCALAR), NULL otherwise */
    int plain;             /* scalar was unquoted */
    const char *file;      /* owned by the document */
    int line, col;         /* 1-based; line 0 for override nodes */
    size_t n;              /* number of children */
    size_t cap;            /* room in kids (and keys, key_line, key_col) */
    char **keys;           /* [n] map keys (MAP) */
    int *key_line, *key_col; /* [n] marks of the keys (MAP) */
    struct sq_node **kids; /* [n] children */
} sq_node;

typedef struct sq_doc sq_doc; /* opaque: owns nodes and file names */

int sq_doc_load_file(const char *path, sq_doc **doc, sq_error *err);
int sq_doc_load_string(const char *text, const char *name, sq_doc **doc, sq_error *err);
void sq_doc_free(sq_doc **doc);
sq_node *sq_doc_root(const sq_doc *doc);  /* a MAP; an empty document gives an empty map */
const char *sq_doc_path(const sq_doc *doc); /* the file it was read from */
sq_node *sq_node_get(const sq_node *map, const char *key); /* NULL if absent */
const char *sq_node_kind_name(const sq_node *n);
/* The node at a dotted path ("cases.3.name": numbers index lists), or NULL. */
const sq_node *sq_node_find(const sq_node *root, const char *path);
/* SQ_ERR_INPUT at the mark of path in doc (for checks across keys, after the schema fill). */
int sq_doc_error(const sq_doc *doc, sq_error *err, const char *path, const char *value,
                 const char *expected, const char *what);

/* ---------------------------------------------------------------------------------------------
 * Schema: a table of keys that fills a C struct from a document tree.
 * ------------------------------------------------------------------------------------------- */
typedef enum {
    SQ_T_NUM,  /* double */
    SQ_T_INT,  /* int */
    SQ_T_BOOL, /* int 0/1 */
    SQ_T_STR,  /* char * (allocated; sq_schema_free frees it) */
    SQ_T_ENUM, /* int index into enums[] */
    SQ_T_VEC,  /* double[n_max] at off, count (int) at off_n; n_min..n_max values */
    SQ_T_LIST  /* list of records: pointer at off, count (int) at off_n, sub-schema */
} sq_type;

enum {
    SQ_REQ = 1,     /* required */
    SQ_LO_OPEN = 2, /* value > lo, not >= lo */
    SQ_HI_OPEN = 4  /* value < hi */
};

typedef struct sq_schema sq_schema;

typedef struct sq_key {
    const char *path;   /* dotted path within the record: "shoe.inertia_kgm2" */
    sq_type type;
    const char *unit;   /* "kg m^2", "-" for dimensionless, "" for text */
    double lo, hi;      /* range, applied to numbers and every vector element */
    int flags;          /* SQ_REQ | SQ_LO_OPEN | SQ_HI_OPEN */
    size_t off;         /* offsetof the field */
    size_t off_n;       /* offsetof the int count (VEC, LIST) */
    int n_min, n_max;   /* VEC/LIST length range */
    const char *def;    /* default as YAML text, NULL for none */
    const char *const *enums; /* ENUM names, NULL-terminated */
    const sq_schema *sub;     /* LIST element schema */
    const char *doc;    /* one line for the key reference */
} sq_key;

struct sq_schema {
    const char *name;  /* "drum_shoe", for messages */
    const sq_key *keys;
    size_t n;
    size_t size;       /* sizeof the record (LIST elements) */
    /* top-level sections of the document that other schemas read, NULL-terminated ("*": every
     * section this schema has no key under); they pass the unknown-key check. NULL: none. */
    const char *const *foreign;
};

/* Fills out (zeroed by the caller) from map; unknown keys, wrong types, missing required keys
 * and out-of-range values are SQ_ERR_INPUT with the mark. prefix is prepended to key paths in
 * messages ("cases[2]."), may be "". */
int sq_schema_fill(const sq_schema *s, const sq_node *map, const char *prefix, void *out,
                   sq_error *err);
void sq_schema_free(const sq_schema *s, void *rec); /* frees STR and LIST fields */
const sq_key *sq_schema_find(const sq_schema *s, const char *path);

/* --set: applies "a.b.c=VALUE" (VALUE parsed as YAML) to doc, after checking the path against
 * the schema (list indices as numbers: "cases.2.name"). */
int sq_doc_override(sq_doc *doc, const sq_schema *s, const char *assignment, sq_error *err);

/* Parses one scalar as a number with an end pointer, isfinite check. 0 ok. */
int sq_parse_double(const char *text, double *v);

/* ---------------------------------------------------------------------------------------------
 * JSON writer (pretty, to a buffer). key is NULL inside arrays.
 * ------------------------------------------------------------------------------------------- */
typedef struct sq_json {
    sq_buf buf;
    int depth;
    int first[64]; /* per depth: no element written yet */
} sq_json;

void sq_json_init(sq_json *j);
void sq_json_free(sq_json *j);
void sq_json_object_begin(sq_json *j, const char *key);
void sq_json_object_end(sq_json *j);
void sq_json_array_begin(sq_json *j, const char *key);
void sq_json_array_end(sq_json *j);
void sq_json_num(sq_json *j, const char *key, double v); /* non-finite -> null */
void sq_json_int(sq_json *j, const char *key, long v);
void sq_json_bool(sq_json *j, const char *key, int v);
void sq_json_str(sq_json *j, const char *key, const char *s);
void sq_json_null(sq_json *j, const char *key);
void sq_json_nums(sq_json *j, const char *key, const double *v, size_t n);
/* Writes the record as the config it was read as (after overrides and defaults), with units
 * in a parallel "units" object. */
void sq_json_config(sq_json *j, const char *key, const sq_schema *s, const void *rec);
/* Standard header of every result: format, program version, units note. */
void sq_json_header(sq_json *j, const char *format);
/* The array `key` of {status, message, where, what} objects (an empty array when none). */
void sq_json_warnings(sq_json *j, const char *key, const sq_warnings *w);
const char *sq_json_text(const sq_json *j); /* NULL if an allocation failed */

/* ---------------------------------------------------------------------------------------------
 * CSV writer (to a buffer): a header row, then rows of numbers and text.
 * ------------------------------------------------------------------------------------------- */
typedef struct sq_csv {
    sq_buf buf;
    int col;
} sq_csv;

void sq_csv_init(sq_csv *c, const char *header_comma_separated);
void sq_csv_num(sq_csv *c, double v);
void sq_csv_str(sq_csv *c, const char *s);
void sq_csv_endrow(sq_csv *c);
void sq_csv_free(sq_csv *c);
int sq_csv_write(sq_csv *c, const char *path, sq_error *err);

/* ---------------------------------------------------------------------------------------------
 * Progress: libraries report through a callback; the CLI prints it on stderr.
 * ------------------------------------------------------------------------------------------- */
typedef void (*sq_progress_fn)(void *ctx, const char *stage, double fraction);
typedef struct sq_progress {
    sq_progress_fn fn; /* NULL: silent */
    void *ctx;
} sq_progress;

void sq_progress_report(const sq_progress *p, const char *stage, double fraction);

/* A meter of a long loop: sq_meter_start reports "STAGE: TOTAL UNITS" (fraction 0), then
 * sq_meter_step at most every SQ_METER_INTERVAL_S seconds "STAGE: DONE of TOTAL UNITS, RATE/s,
 * about ETA left" with fraction DONE/TOTAL (total <= 0: unknown, and past an estimated total,
 * the count and rate only, at fraction 0). */
#define SQ_METER_INTERVAL_S 5.0
typedef struct sq_meter {
    const sq_progress *prog;
    char stage[96], units[32];
    long total;
    double t0, tlast;
    char text[256];
} sq_meter;
void sq_meter_start(sq_meter *m, const sq_progress *prog, const char *stage, long total, const char *units);
void sq_meter_step(sq_meter *m, long done);
double sq_seconds(void); /* a monotonic clock, s */

/* ---------------------------------------------------------------------------------------------
 * Dense linear algebra (LAPACK behind one file). Matrices are row-major.
 * ------------------------------------------------------------------------------------------- */
/* Eigenvalues of the general n x n matrix A (A is overwritten). */
int sq_dense_eigvals(int n, double *A, double complex *lambda, sq_error *err);
/* Eigenvalues and right eigenvectors: column j of V (row-major n x n) belongs to lambda[j]. */
int sq_dense_eigvecs(int n, double *A, double complex *lambda, double complex *V, sq_error *err);
/* The same with the left eigenvectors too (VL NULL: none): column j of VL is u_j with
 * u_j^H A = lambda_j u_j^H. */
int sq_dense_eigvecs_lr(int n, double *A, double complex *lambda, double complex *VL, double complex *VR,
                        sq_error *err);
/* A complex general n x n matrix A (overwritten): its eigenvalues, and with VL / VR non-NULL the
 * left and right eigenvectors (row-major, column j for lambda[j]; u_j^H A = lambda_j u_j^H). */
int sq_zdense_eig(int n, double complex *A, double complex *lambda, double complex *VL, double complex *VR,
                  sq_error *err);
/* An estimate of the seconds sq_dense_eigvals (vectors 0) or sq_dense_eigvecs_lr with both
 * vector sets (1), or with cplx sq_zdense_eig, takes on an n x n matrix on this machine now (a timed run of order <= 160,
 * scaled as n^3; milliseconds); negative if memory ran out. */
double sq_dense_eig_seconds(int n, int vectors, int cplx);
/* Symmetric-definite K v = w M v: ascending w[n], K overwritten by the M-orthonormal
 * eigenvectors (column j of the row-major matrix is vector j), M by its Cholesky factor. */
/* Symmetric A (upper triangle read, row-major): eigenvalues ascending into w; vectors != 0: the
 * orthonormal eigenvectors overwrite A, column j the j-th (LAPACK dsyev). */
int sq_dense_sym_eig(int n, double *A, double *w, int vectors, sq_error *err);
int sq_dense_sym_geneig(int n, double *K, double *M, double *w, sq_error *err);
/* Solves A X = B for X (A n x n overwritten, B n x nrhs overwritten with X). */
int sq_dense_solve(int n, int nrhs, double *A, double *B, sq_error *err);
/* C = alpha op(A) B + beta C, column-major (BLAS dgemm): op(A) = A (ta 0) or A^T (ta 1), m x k;
 * lda, ldb, ldc the leading dimensions. For the tall products of a mode basis with coefficient
 * blocks. */
void sq_gemm(int ta, int m, int n, int k, double alpha, const double *A, int lda, const double *B, int ldb,
             double beta, double *C, int ldc);

/* ---------------------------------------------------------------------------------------------
 * ODE integration: Dormand-Prince 5(4) with error control (SUNDIALS ARKODE behind one file).
 * ------------------------------------------------------------------------------------------- */
typedef int (*sq_ode_rhs)(double t, const double *y, double *ydot, void *ctx); /* 0 ok */
typedef int (*sq_ode_sample)(double t, const double *y, void *ctx);           /* 0 go on */

typedef struct sq_ode_problem {
    int n;              /* number of states */
    sq_ode_rhs f;       /* y' = f(t, y) */
    void *ctx;          /* passed to f */
    const double *y0;   /* [n] state at t = 0 */
    double t_end;       /* s */
    double dt_out;      /* sampling interval, s; sample() is called at 0, dt, 2 dt, ... t_end */
    double rtol, atol;  /* error control */
    double y_limit;     /* |y| beyond this is divergence (SQ_ERR_NUMERIC) */
    sq_ode_sample sample;
    void *sample_ctx;
} sq_ode_problem;

int sq_ode_dopri(const sq_ode_problem *p, sq_error *err);

/* 3-vectors: c = a - b, a . b, |a|, c = a x b (c may alias a or b). */
void sq_v3_sub(const double *a, const double *b, double *c);
double sq_v3_dot(const double *a, const double *b);
double sq_v3_norm(const double *a);
void sq_v3_cross(const double *a, const double *b, double *c);
/* Rotation vector <-> rotation matrix (row-major 3x3, Rodrigues). */
void sq_rotvec_to_matrix(const double *th, double *R);
void sq_matrix_to_rotvec(const double *R, double *th);
/* Best rigid motion (Kabsch, SVD through LAPACK) taking points p0[3n] to p1[3n]:
 * p1 ~ R p0 + t. SQ_ERR_NUMERIC when the points are collinear (n < 3 or degenerate). */
int sq_rigid_fit(int n, const double *p0, const double *p1, double *R, double *t, sq_error *err);

#endif
