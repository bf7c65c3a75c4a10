/* cholmod.c: sparse Cholesky of A - sigma B through CHOLMOD (supernodal, OpenBLAS); the only file
 * that includes CHOLMOD. */
#include "fe.h"

#include <cholmod.h>
#include <string.h>

struct fe_chol {
    cholmod_common c;
    cholmod_factor *L;
    fe_int n;
    fe_int nnz;              /* a plan: the analysed pattern's entries and fingerprint */
    unsigned long long hash;
};

static void wrap(const fe_csc *a, cholmod_sparse *s)
{
    memset(s, 0, sizeof *s);
    s->nrow = s->ncol = (size_t)a->n;
    s->nzmax = (size_t)a->nnz;
    s->p = a->p;
    s->i = a->i;
    s->x = a->x;
    s->stype = 1; /* upper triangle stored */
    s->itype = CHOLMOD_LONG;
    s->xtype = CHOLMOD_REAL;
    s->dtype = CHOLMOD_DOUBLE;
    s->sorted = 1;
    s->packed = 1;
}

/* A pattern's fingerprint: FNV-1a over the column pointers and row indices. */
static unsigned long long pattern_hash(const fe_csc *A)
{
    unsigned long long h = 1469598103934665603ull;
    fe_int k;
    for (k = 0; k <= A->n; k++) h = (h ^ (unsigned long long)A->p[k]) * 1099511628211ull;
    for (k = 0; k < A->nnz; k++) h = (h ^ (unsigned long long)A->i[k]) * 1099511628211ull;
    return h;
}

/* The numeric factorisation of A (wrapped) into F->L; the errors of fe_chol_factor. */
static int numeric(fe_chol *F, cholmod_sparse *A, fe_int *failed, sq_error *err)
{
    cholmod_l_factorize(A, F->L, &F->c);
    if (F->c.status == CHOLMOD_NOT_POSDEF) {
        if (failed) *failed = (fe_int)F->L->minor;
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "CHOLMOD", NULL, NULL,
                            "the matrix is not positive definite (column %lld of %lld)", (long long)F->L->minor,
                            (long long)F->n);
    }
    if (F->c.status < 0)
        return sq_error_set(err, F->c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC, NULL, 0, 0,
                            "CHOLMOD", NULL, NULL, "factorisation failed (status %d)", F->c.status);
    return SQ_OK;
}

/* CHOLMOD's allocations through ours (core/alloc.c), so its factors and work arrays get the
 * huge-page advice; the functions are malloc's, so memory it allocated before is freed alike. */
static void start(cholmod_common *c)
{
#if SUITESPARSE_MAIN_VERSION >= 7
    SuiteSparse_config_malloc_func_set(sq_sys_malloc);
    SuiteSparse_config_calloc_func_set(sq_sys_calloc);
    SuiteSparse_config_realloc_func_set(sq_sys_realloc);
#else
    SuiteSparse_config.malloc_func = sq_sys_malloc;
    SuiteSparse_config.calloc_func = sq_sys_calloc;
    SuiteSparse_config.realloc_func = sq_sys_realloc;
#endif
    cholmod_l_start(c);
}

static fe_chol *chol_new(fe_int n)
{
    fe_chol *F = sq_calloc(1, sizeof *F);
    if (!F) return NULL;
    start(&F->c);
    F->c.print = 0;
    F->c.error_handler = NULL;
    F->c.supernodal = CHOLMOD_AUTO;
    F->n = n;
    return F;
}

int fe_chol_factor_planned(fe_chol **plan, const fe_csc *A, fe_chol **out, fe_int *failed, sq_error *err)
{
    cholmod_sparse sa;
    unsigned long long h;
    fe_chol *F;
    int rc;
    *out = NULL;
    if (failed) *failed = -1;
    if (!plan) return fe_chol_factor(A, NULL, 0, out, failed, err);
    h = pattern_hash(A);
    wrap(A, &sa);
    if (!*plan || (*plan)->n != A->n || (*plan)->nnz != A->nnz || (*plan)->hash != h) { /* analyse this pattern */
        fe_chol *P = chol_new(A->n);
        if (!P) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        if (!(P->L = cholmod_l_analyze(&sa, &P->c))) {
            rc = sq_error_set(err, P->c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC, NULL, 0, 0,
                              "CHOLMOD", NULL, NULL, "ordering failed (status %d)", P->c.status);
            fe_chol_free(&P);
            return rc;
        }
        P->nnz = A->nnz;
        P->hash = h;
        fe_chol_free(plan);
        *plan = P;
    }
    if (!(F = chol_new(A->n))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (!(F->L = cholmod_l_copy_factor((*plan)->L, &F->c))) {
        fe_chol_free(&F);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, "CHOLMOD", NULL, NULL, "copy of the analysis failed");
    }
    if ((rc = numeric(F, &sa, failed, err)) != SQ_OK) {
        fe_chol_free(&F);
        return rc;
    }
    *out = F;
    return SQ_OK;
}

int fe_chol_factor(const fe_csc *A, const fe_csc *B, double sigma, fe_chol **out, fe_int *failed,
                   sq_error *err)
{
    fe_chol *F = chol_new(A->n);
    cholmod_sparse sa, sb, *C = NULL;
    double alpha[2] = {1, 0}, beta[2] = {-sigma, 0};
    int rc = SQ_OK;
    *out = NULL;
    if (failed) *failed = -1;
    if (!F) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    wrap(A, &sa);
    if (B && sigma != 0) {
        wrap(B, &sb);
        C = cholmod_l_add(&sa, &sb, alpha, beta, 1, 1, &F->c); /* A - sigma B */
        if (!C) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, "CHOLMOD", NULL, NULL,
                              "cholmod_l_add failed (status %d)", F->c.status);
            goto done;
        }
    }
    F->L = cholmod_l_analyze(C ? C : &sa, &F->c);
    if (!F->L) {
        rc = sq_error_set(err, F->c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC,
                          NULL, 0, 0, "CHOLMOD", NULL, NULL, "ordering failed (status %d)",
                          F->c.status);
        goto done;
    }
    rc = numeric(F, C ? C : &sa, failed, err);
done:
    if (C) cholmod_l_free_sparse(&C, &F->c);
    if (rc != SQ_OK) {
        fe_chol_free(&F);
        return rc;
    }
    *out = F;
    return SQ_OK;
}

int fe_chol_solve(fe_chol *F, double *x, int nrhs, sq_error *err)
{
    cholmod_dense b, *X;
    if (!F || !F->L || F->L->xtype == CHOLMOD_PATTERN)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "no factorisation");
    memset(&b, 0, sizeof b);
    b.nrow = (size_t)F->n;
    b.ncol = (size_t)nrhs;
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = x;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    X = cholmod_l_solve(CHOLMOD_A, F->L, &b, &F->c);
    if (!X)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "CHOLMOD", NULL, NULL,
                            "solve failed (status %d)", F->c.status);
    memcpy(x, X->x, b.nzmax * sizeof *x);
    cholmod_l_free_dense(&X, &F->c);
    return SQ_OK;
}

void fe_chol_free(fe_chol **F)
{
    if (!F || !*F) return;
    if ((*F)->L) cholmod_l_free_factor(&(*F)->L, &(*F)->c);
    cholmod_l_finish(&(*F)->c);
    sq_free(*F);
    *F = NULL;
}

int fe_chol_inertia(const fe_csc *A, const fe_csc *B, double sigma, fe_int *nneg, sq_error *err)
{
    cholmod_common c;
    cholmod_sparse sa, sb, *C = NULL;
    cholmod_factor *L = NULL;
    double alpha[2] = {1, 0}, beta[2] = {-sigma, 0};
    int rc = SQ_OK;
    *nneg = -1;
    start(&c);
    c.print = 0;
    c.error_handler = NULL;
    c.supernodal = CHOLMOD_SIMPLICIAL; /* LDL' (the supernodal factor is LL' only) */
    c.final_ll = 0;
    wrap(A, &sa);
    wrap(B, &sb);
    if (!(C = cholmod_l_add(&sa, &sb, alpha, beta, 1, 1, &c)) || !(L = cholmod_l_analyze(C, &c))) {
        rc = sq_error_set(err, c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC, NULL, 0, 0,
                          "CHOLMOD", NULL, NULL, "the Sturm count's LDL' could not start (status %d)", c.status);
        goto done;
    }
    cholmod_l_factorize(C, L, &c);
    if (c.status != CHOLMOD_OK || L->is_ll || L->minor < L->n) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "CHOLMOD", NULL, NULL,
                          "the Sturm count's LDL' failed (status %d, a zero pivot at %lld: the shift is an "
                          "eigenvalue)", c.status, (long long)L->minor);
        goto done;
    }
    { /* D is each column's first entry of the simplicial LDL' */
        const SuiteSparse_long *Lp = L->p;
        const double *Lx = L->x;
        size_t j;
        fe_int neg = 0;
        for (j = 0; j < L->n; j++)
            if (Lx[Lp[j]] < 0) neg++;
        *nneg = neg;
    }
done:
    if (L) cholmod_l_free_factor(&L, &c);
    if (C) cholmod_l_free_sparse(&C, &c);
    cholmod_l_finish(&c);
    return rc;
}
