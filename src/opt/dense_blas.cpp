// Dense BLAS/LAPACK kernels (see dense_blas.hpp).
#include "dense_blas.hpp"

#include <limits>

#include "safeset/core/error.hpp"

extern "C" {
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
}

namespace safeset::detail {

namespace {

int blasInt(Index v) {
  require(v >= 0 && v <= std::numeric_limits<int>::max(), "dense BLAS: dimension exceeds the 32-bit BLAS interface");
  return static_cast<int>(v);
}

}  // namespace

void syrkLowerTransposed(Matrix& c, const Eigen::Ref<const Matrix>& a, double alpha, double beta) {
  const int n = blasInt(a.cols()), k = blasInt(a.rows());
  if (n == 0) return;
  if (k == 0) {
    c.triangularView<Eigen::Lower>() *= beta;
    return;
  }
  const int lda = blasInt(a.outerStride()), ldc = blasInt(c.outerStride());
  dsyrk_("L", "T", &n, &k, &alpha, a.data(), &lda, &beta, c.data(), &ldc);
}

void syrkLowerAdd(double* c, Index ldc, const Eigen::Ref<const Matrix>& a, double alpha) {
  const int n = blasInt(a.rows()), k = blasInt(a.cols());
  if (n == 0 || k == 0) return;
  const int lda = blasInt(a.outerStride()), ld = blasInt(ldc);
  const double one = 1.0;
  dsyrk_("L", "N", &n, &k, &alpha, a.data(), &lda, &one, c, &ld);
}

bool choleskyLower(Matrix& c) {
  const int n = blasInt(c.rows());
  if (n == 0) return true;
  const int lda = blasInt(c.outerStride());
  int info = 0;
  dpotrf_("L", &n, c.data(), &lda, &info);
  return info == 0;
}

void solveRightLowerTransposed(const Matrix& l, Matrix& b) {
  const int m = blasInt(b.rows()), n = blasInt(b.cols());
  if (m == 0 || n == 0) return;
  const int lda = blasInt(l.outerStride()), ldb = blasInt(b.outerStride());
  const double one = 1.0;
  dtrsm_("R", "L", "T", "N", &m, &n, &one, l.data(), &lda, b.data(), &ldb);
}

}  // namespace safeset::detail
