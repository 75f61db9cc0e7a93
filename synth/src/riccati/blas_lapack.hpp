#pragma once
// Internal: prototypes of the BLAS / LAPACK routines the doubling iteration, the native SDP
// solver (lmi/native_backend.cpp) and the LMI presolve (lmi/lowering.cpp) call directly
// (the system BLAS, e.g. Debian's OpenBLAS, runs the level-3 products with the machine's
// widest vector unit, which Eigen compiled for baseline x86-64 does not). Fortran calling
// convention as in slicot.hpp: arguments by reference, column-major, one hidden size_t
// length per CHARACTER argument.
#include <cstddef>

extern "C" {

/// C ← α op(A) op(B) + β C.
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc, std::size_t transa_len,
            std::size_t transb_len);
/// LU factorisation with partial pivoting, A = P L U.
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
/// Solves op(A) X = B with the factors of dgetrf_.
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_len);
/// Reciprocal condition estimate (1-norm when norm = '1') from the factors of dgetrf_.
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t norm_len);

/// Cholesky factorisation A = Uᵀ U (uplo = 'U': the upper triangle is read and overwritten).
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t uplo_len);
/// Solves A X = B with the factor of dpotrf_.
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, double* b,
             const int* ldb, int* info, std::size_t uplo_len);

/// Cholesky factorisation with complete (diagonal) pivoting, Pᵀ A P = L Lᵀ, stopping when the
/// largest remaining diagonal is ≤ tol; rank = pivots taken, piv the 1-based pivot order.
void dpstrf_(const char* uplo, const int* n, double* a, const int* lda, int* piv, int* rank, const double* tol,
             double* work, int* info, std::size_t uplo_len);

}  // extern "C"
