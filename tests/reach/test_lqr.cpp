#include <gtest/gtest.h>

#include <random>

#include <unsupported/Eigen/KroneckerProduct>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"

namespace safeset {
namespace {

/// Riccati residual of P recovered from K: P solves P = (A+BK)^T P (A+BK) + Q + K^T R K, and
/// the optimal K satisfies (R + B^T P B) K = -B^T P A. Checked through the stationarity of K on
/// the closed-loop Lyapunov solution (Kronecker form, small n only).
double stationarityResidual(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                            const Matrix& K) {
  const Index n = A.rows();
  const Matrix Acl = A + B * K;
  const Matrix kron = Eigen::kroneckerProduct(Acl.transpose(), Acl.transpose()).eval();
  const Matrix lhs = Matrix::Identity(n * n, n * n) - kron;
  const Matrix rhs_m = Q + K.transpose() * R * K;
  const Vector rhs = Eigen::Map<const Vector>(rhs_m.data(), n * n);
  const Vector p = lhs.fullPivLu().solve(rhs);
  const Matrix P = Eigen::Map<const Matrix>(p.data(), n, n);
  return ((R + B.transpose() * P * B) * K + B.transpose() * P * A).cwiseAbs().maxCoeff() /
         (1.0 + P.cwiseAbs().maxCoeff());
}

TEST(Lqr, DoubleIntegrator) {
  const double dt = 0.1;
  const Matrix A{{1.0, dt}, {0.0, 1.0}};
  const Matrix B{{dt * dt / 2.0}, {dt}};
  for (double r : {1.0, 20.0}) {
    const Matrix Q = Matrix::Identity(2, 2), R = Matrix::Constant(1, 1, r);
    const Matrix K = dlqr(A, B, Q, R);
    EXPECT_LT(spectralRadius(A + B * K), 1.0);
    EXPECT_LT(stationarityResidual(A, B, Q, R, K), 1e-9);
  }
}

TEST(Lqr, RandomUnstableSystems) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 2 + trial % 4, m = 1 + trial % 2;
    Matrix A(n, n), B(n, m);
    for (Index i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
    for (Index i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
    A *= 1.5 / std::sqrt(static_cast<double>(n));  // typically unstable
    const Matrix Q = Matrix::Identity(n, n), R = Matrix::Identity(m, m);
    ASSERT_TRUE(isStabilizable(A, B));
    const Matrix K = dlqr(A, B, Q, R);
    EXPECT_LT(spectralRadius(A + B * K), 1.0) << trial;
    EXPECT_LT(stationarityResidual(A, B, Q, R, K), 1e-8) << trial;
  }
}

TEST(Lqr, SemidefiniteWeight) {
  // Q = e1 e1^T with an unstable but detectable pair.
  const Matrix A{{1.2, 1.0}, {0.0, 1.1}};
  const Matrix B{{0.0}, {1.0}};
  Matrix Q = Matrix::Zero(2, 2);
  Q(0, 0) = 1.0;
  const Matrix K = dlqr(A, B, Q, Matrix::Identity(1, 1));
  EXPECT_LT(spectralRadius(A + B * K), 1.0);
}

TEST(Lqr, Stabilizability) {
  const Matrix A{{1.5, 0.0}, {0.0, 0.5}};
  EXPECT_FALSE(isStabilizable(A, Matrix{{0.0}, {1.0}}));  // unstable mode not reachable
  EXPECT_TRUE(isStabilizable(A, Matrix{{1.0}, {0.0}}));   // stable mode may be uncontrollable
  EXPECT_TRUE(isStabilizable(Matrix{{1.0, 1.0}, {0.0, 1.0}}, Matrix{{0.0}, {1.0}}));
  try {
    (void)dlqr(A, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
    ADD_FAILURE() << "dlqr accepted a non-stabilizable pair";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("stabilizable"), std::string::npos);
  }
}

TEST(Lqr, InvalidInputs) {
  const Matrix A = Matrix::Identity(2, 2), B = Matrix::Ones(2, 1);
  const Matrix Q = Matrix::Identity(2, 2), R = Matrix::Identity(1, 1);
  EXPECT_THROW((void)dlqr(A, B, Q, Matrix::Zero(1, 1)), Error);        // R not PD
  EXPECT_THROW((void)dlqr(A, B, -Q, R), Error);                        // Q not PSD
  EXPECT_THROW((void)dlqr(A, B, Matrix{{1.0, 1.0}, {0.0, 1.0}}, R), Error);  // Q asymmetric
  EXPECT_THROW((void)dlqr(A, Matrix::Ones(3, 1), Q, R), Error);
  Matrix bad = A;
  bad(0, 1) = std::nan("");
  EXPECT_THROW((void)dlqr(bad, B, Q, R), Error);
  EXPECT_NEAR(spectralRadius(Matrix{{0.0, -2.0}, {2.0, 0.0}}), 2.0, 1e-12);
}

}  // namespace
}  // namespace safeset
