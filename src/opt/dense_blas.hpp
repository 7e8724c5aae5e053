#pragma once
// Internal to safeset_opt: the three dense BLAS/LAPACK kernels of the reduced Newton method
// (interior_point_reduced.cpp), called directly on Eigen's column-major storage. The system
// BLAS (Debian's serial OpenBLAS after scripts/install-deps.sh, else the reference BLAS)
// dispatches to the CPU at run time; Eigen's own kernels are compiled for the x86-64 baseline
// (SSE2): measured on the 2-core VM, dsyrk 900 x 120 43 GFlop/s against Eigen's rankUpdate
// 13.9, dpotrf n = 900 29 against Eigen's LLT 10 (docs/numerics.md §5.6).
#include "safeset/core/linalg.hpp"

namespace safeset::detail {

/// C (n x n, lower triangle) = beta C + alpha A^T A for A (k x n).
void syrkLowerTransposed(Matrix& c, const Eigen::Ref<const Matrix>& a, double alpha, double beta);
/// C (n x n, lower triangle) += alpha A A^T for A (n x k), C given by pointer and leading
/// dimension (a block of a larger matrix).
void syrkLowerAdd(double* c, Index ldc, const Eigen::Ref<const Matrix>& a, double alpha);
/// In-place Cholesky factor of the lower triangle of c (n x n): false if not positive definite.
[[nodiscard]] bool choleskyLower(Matrix& c);
/// B (m x n) = B L^-T for the lower-triangular factor L (n x n) of choleskyLower.
void solveRightLowerTransposed(const Matrix& l, Matrix& b);

}  // namespace safeset::detail
