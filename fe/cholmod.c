/* cholmod.c: sparse Cholesky of A - sigma B through CHOLMOD (supernodal, OpenBLAS); the only file
 * that includes CHOLMOD. */
#include "fe.h"

#include <cholmod.h>
#include <string.h>

struct fe_chol {
    cholmod_common c;
    cholmod_factor *L;
    fe_int n;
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

int fe_chol_factor(const fe_csc *A, const fe_csc *B, double sigma, fe_chol **out, fe_int *failed,
                   sq_error *err)
{
    fe_chol *F = sq_calloc(1, sizeof *F);
    cholmod_sparse sa, sb, *C = NULL;
    double alpha[2] = {1, 0}, beta[2] = {-sigma, 0};
    int rc = SQ_OK;
    *out = NULL;
    if (failed) *failed = -1;
    if (!F) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    cholmod_l_start(&F->c);
    F->c.print = 0;
    F->c.error_handler = NULL;
    F->n = A->n;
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
    F->c.supernodal = CHOLMOD_AUTO;
    F->L = cholmod_l_analyze(C ? C : &sa, &F->c);
    if (!F->L) {
        rc = sq_error_set(err, F->c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC,
                          NULL, 0, 0, "CHOLMOD", NULL, NULL, "ordering failed (status %d)",
                          F->c.status);
        goto done;
    }
    cholmod_l_factorize(C ? C : &sa, F->L, &F->c);
    if (F->c.status == CHOLMOD_NOT_POSDEF) {
        if (failed) *failed = (fe_int)F->L->minor;
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "CHOLMOD", NULL, NULL,
                          "the matrix is not positive definite (column %lld of %lld)",
                          (long long)F->L->minor, (long long)A->n);
        goto done;
    }
    if (F->c.status < 0) {
        rc = sq_error_set(err, F->c.status == CHOLMOD_OUT_OF_MEMORY ? SQ_ERR_NOMEM : SQ_ERR_NUMERIC,
                          NULL, 0, 0, "CHOLMOD", NULL, NULL, "factorisation failed (status %d)",
                          F->c.status);
        goto done;
    }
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
    if (!F || !F->L)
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
    cholmod_l_start(&c);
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
