#include "safeset/reach/lqr.hpp"

#include <cmath>
#include <complex>
#include <string>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"

namespace safeset {
namespace {


double relativeAsymmetry(const Matrix& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  return scale == 0.0 ? 0.0 : (m - m.transpose()).cwiseAbs().maxCoeff() / scale;
}

/// Structured doubling algorithm for the DARE P = A^T P A - A^T P B (R + B^T P B)^{-1} B^T P A + Q
/// (Chu, Fan, Lin, Wang 2004): with G = B R^{-1} B^T and H = Q,
///   A+ = A (I + G H)^{-1} A,  G+ = G + A (I + G H)^{-1} G A^T,  H+ = H + A^T H (I + G H)^{-1} A,
/// H converges quadratically to the stabilising solution whenever it exists (stabilisable pair,
/// no unobservable mode of (Q, A) on the unit circle), including for unstable A.
Matrix solveDareDoubling(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const Index n = A.rows();
  Matrix a = A;
  Matrix g = B * R.llt().solve(B.transpose());
  g = 0.5 * (g + g.transpose());
  Matrix h = Q;
  const Matrix identity = Matrix::Identity(n, n);
  constexpr int kMaxIterations = 200;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::PartialPivLU<Matrix> lu(identity + g * h);
    const Matrix w_a = lu.solve(a);        // (I + G H)^{-1} A
    const Matrix w_g = lu.solve(g);        // (I + G H)^{-1} G
    const Matrix h_next = h + a.transpose() * h * w_a;
    g = g + a * w_g * a.transpose();
    a = a * w_a;
    const double change = (h_next - h).cwiseAbs().maxCoeff();
    h = 0.5 * (h_next + h_next.transpose());
    g = 0.5 * (g + g.transpose());
    if (!h.allFinite() || !g.allFinite() || !a.allFinite())
      throw Error(ErrorCode::SolverFailure, "dlqr: Riccati doubling iteration diverged");
    if (change <= 1e-14 * (1.0 + h.cwiseAbs().maxCoeff()) ||
        a.cwiseAbs().maxCoeff() <= 1e-300)
      return h;
  }
  throw Error(ErrorCode::SolverFailure, "dlqr: Riccati doubling iteration did not converge");
}

}  // namespace

double spectralRadius(const Matrix& M) {
  require(M.rows() == M.cols() && M.rows() > 0, "spectralRadius: matrix must be square, non-empty");
  requireFinite(M, "spectralRadius: matrix");
  const Eigen::EigenSolver<Matrix> eig(M, false);
  if (eig.info() != Eigen::Success)
    throw Error(ErrorCode::SolverFailure, "spectralRadius: eigenvalue computation failed");
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

bool isStabilizable(const Matrix& A, const Matrix& B, double tol) {
  require(A.rows() == A.cols() && A.rows() > 0, "isStabilizable: A must be square, non-empty");
  require(B.rows() == A.rows(), "isStabilizable: B must have as many rows as A");
  requireFinite(A, "isStabilizable: A");
  requireFinite(B, "isStabilizable: B");
  const Index n = A.rows();
  const Eigen::EigenSolver<Matrix> eig(A, false);
  if (eig.info() != Eigen::Success)
    throw Error(ErrorCode::SolverFailure, "isStabilizable: eigenvalue computation failed");
  double scale = 1.0;
  if (n > 0) scale = std::max(1.0, std::max(A.cwiseAbs().maxCoeff(), B.cwiseAbs().maxCoeff()));
  for (Index i = 0; i < n; ++i) {
    const std::complex<double> lambda = eig.eigenvalues()(i);
    if (std::abs(lambda) < 1.0 - tol) continue;
    // PBH: rank [A - λ I, B] = n for every |λ| >= 1. The complex M = [A - λ I, B] is tested
    // through its real form [Re M, -Im M; Im M, Re M], which has every singular value of M
    // twice (a real SVD is instantiated once for the whole library, a complex one is not).
    const Index m = n + B.cols();
    Matrix real_form = Matrix::Zero(2 * n, 2 * m);
    real_form.topLeftCorner(n, n) = A;
    real_form.topLeftCorner(n, n).diagonal().array() -= lambda.real();
    real_form.block(0, n, n, B.cols()) = B;
    real_form.bottomRightCorner(n, m) = real_form.topLeftCorner(n, m);
    real_form.block(0, m, n, n).diagonal().array() += lambda.imag();   // -Im M = +Im(λ) I
    real_form.block(n, 0, n, n).diagonal().array() -= lambda.imag();   //  Im M = -Im(λ) I
    const Eigen::JacobiSVD<Matrix> svd(real_form);
    if (svd.singularValues()(2 * n - 1) <= std::max(tol, 1e-12) * scale * static_cast<double>(n))
      return false;
  }
  return true;
}

Matrix dlqr(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  require(A.rows() == A.cols() && A.rows() > 0, "dlqr: A must be a non-empty square matrix");
  require(B.rows() == A.rows() && B.cols() > 0, "dlqr: B must have as many rows as A");
  require(Q.rows() == A.rows() && Q.cols() == A.rows(), "dlqr: Q must be n_x x n_x");
  require(R.rows() == B.cols() && R.cols() == B.cols(), "dlqr: R must be n_u x n_u");
  requireFinite(A, "dlqr: A");
  requireFinite(B, "dlqr: B");
  requireFinite(Q, "dlqr: Q");
  requireFinite(R, "dlqr: R");
  require(relativeAsymmetry(Q) <= 1e-10, "dlqr: Q must be symmetric");
  require(relativeAsymmetry(R) <= 1e-10, "dlqr: R must be symmetric");
  const Matrix q = 0.5 * (Q + Q.transpose());
  const Matrix r = 0.5 * (R + R.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix> q_eig(q);
  require(q_eig.eigenvalues().minCoeff() >= -1e-10 * std::max(1.0, q.cwiseAbs().maxCoeff()),
          "dlqr: Q must be positive semidefinite");
  const Eigen::SelfAdjointEigenSolver<Matrix> r_eig(r);
  require(r_eig.eigenvalues().minCoeff() > 1e-12 * std::max(1.0, r.cwiseAbs().maxCoeff()),
          "dlqr: R must be positive definite");
  require(isStabilizable(A, B), "dlqr: (A, B) is not stabilizable (PBH test)");

  const Matrix P = solveDareDoubling(A, B, q, r);
  const Matrix gain_lhs = r + B.transpose() * P * B;
  const Matrix K = -gain_lhs.ldlt().solve(B.transpose() * P * A);  // u = K x

  const Matrix residual =
      A.transpose() * P * A - A.transpose() * P * B * (-K) + q - P;  // DARE with K substituted
  const double scale = 1.0 + P.cwiseAbs().maxCoeff() + q.cwiseAbs().maxCoeff();
  if (!K.allFinite() || residual.cwiseAbs().maxCoeff() > 1e-7 * scale)
    throw Error(ErrorCode::SolverFailure,
                "dlqr: Riccati solution inaccurate (residual " +
                    std::to_string(residual.cwiseAbs().maxCoeff()) + ")");
  if (spectralRadius(A + B * K) >= 1.0)
    throw Error(ErrorCode::SolverFailure,
                "dlqr: no stabilising Riccati solution (A + B K not Schur; (Q, A) may have an "
                "unobservable mode on the unit circle)");
  return K;
}

}  // namespace safeset
