/* linalg.c: dense eigenvalues and solves through LAPACK (the only core file that includes it). */
#include "sq.h"

#include <lapacke.h>
#include <math.h>

int sq_dense_eigvals(int n, double *A, double complex *lambda, sq_error *err)
{
    double *wr, *wi;
    lapack_int info;
    int i;
    if (n <= 0 || !A || !lambda)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "sq_dense_eigvals: bad argument");
    for (i = 0; i < n * n; i++)
        if (!isfinite(A[i]))
            return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "matrix", NULL, "finite entries",
                                "dgeev input has a non-finite entry");
    wr = sq_malloc(2 * (size_t)n * sizeof *wr);
    if (!wr) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    wi = wr + n;
    /* A = V diag(lambda) V^-1, eigenvalues only */
    info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, A, n, wr, wi, NULL, 1, NULL, 1);
    if (info != 0) {
        sq_free(wr);
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "dgeev", NULL, NULL,
                            "LAPACK dgeev failed with info = %d", (int)info);
    }
    for (i = 0; i < n; i++) lambda[i] = wr[i] + I * wi[i];
    sq_free(wr);
    return SQ_OK;
}

int sq_dense_solve(int n, int nrhs, double *A, double *B, sq_error *err)
{
    lapack_int *ipiv, info;
    if (n <= 0 || nrhs <= 0 || !A || !B)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "sq_dense_solve: bad argument");
    ipiv = sq_malloc((size_t)n * sizeof *ipiv);
    if (!ipiv) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    /* A = P L U; X = U \ (L \ (P^T B)) */
    info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, nrhs, A, n, ipiv, B, nrhs);
    sq_free(ipiv);
    if (info > 0)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "dgesv", NULL, NULL,
                            "matrix is singular (zero pivot at row %d)", (int)info);
    if (info < 0)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "dgesv", NULL, NULL,
                            "LAPACK dgesv: argument %d is invalid", (int)-info);
    return SQ_OK;
}

int sq_dense_sym_geneig(int n, double *K, double *M, double *w, sq_error *err)
{
    lapack_int info;
    if (n <= 0 || !K || !M || !w)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "sq_dense_sym_geneig: bad argument");
    /* K v = w M v, M = L L^T; eigenvectors (M-orthonormal) overwrite K row-major by columns */
    info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', n, K, n, M, n, w);
    if (info > n)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "dsygv", NULL, NULL,
                            "the mass matrix is not positive definite (minor %d)", (int)(info - n));
    if (info != 0)
        return sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "dsygv", NULL, NULL,
                            "LAPACK dsygv failed with info = %d", (int)info);
    return SQ_OK;
}
