#include "safeset/sets/ellipsoid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "sets/random_sets.hpp"

namespace safeset {
namespace {

Matrix spd(std::mt19937& rng, Index n) {
  const Matrix a = test::randomMatrix(rng, n, n);
  return a * a.transpose() + 0.1 * Matrix::Identity(n, n);
}

TEST(Ellipsoid, RejectsInvalidShapes) {
  EXPECT_THROW(Ellipsoid(Vector::Zero(2), Matrix::Identity(3, 3)), Error);
  Matrix nonsym(2, 2);
  nonsym << 1, 0.5, 0, 1;
  EXPECT_THROW(Ellipsoid(Vector::Zero(2), nonsym), Error);
  Matrix indefinite(2, 2);
  indefinite << 1, 0, 0, -1;
  EXPECT_THROW(Ellipsoid(Vector::Zero(2), indefinite), Error);
  EXPECT_THROW(Ellipsoid(Vector::Zero(2), Matrix::Zero(2, 2)), Error);
  Matrix nan = Matrix::Identity(2, 2);
  nan(0, 0) = std::nan("");
  EXPECT_THROW(Ellipsoid(Vector::Zero(2), nan), Error);
  EXPECT_THROW(Ellipsoid(Vector::Zero(0), Matrix::Zero(0, 0)), Error);
  try {
    Ellipsoid(Vector::Zero(2), indefinite);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
  }
}

TEST(Ellipsoid, RootSquaresToShape) {
  std::mt19937 rng(11);
  for (Index n : {1, 2, 5}) {
    const Ellipsoid e(test::randomVector(rng, n), spd(rng, n));
    const Matrix r = e.root();
    EXPECT_LT((r * r - e.shape()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((r - r.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Ellipsoid, ContainsSupportAndHull) {
  std::mt19937 rng(12);
  const Index n = 3;
  const Ellipsoid e(test::randomVector(rng, n), spd(rng, n));
  const Matrix root = e.root();
  const Interval hull = e.intervalHull();
  for (int k = 0; k < 50; ++k) {
    const Vector d = test::randomDirection(rng, n);
    // The boundary point c + S d / sqrt(d^T S d) attains the support in direction d.
    const Vector boundary = e.center() + e.shape() * d / std::sqrt(d.dot(e.shape() * d));
    EXPECT_NEAR(d.dot(boundary), e.support(d), 1e-10);
    EXPECT_TRUE(e.contains(boundary, 1e-9));
    EXPECT_FALSE(e.contains(e.center() + 1.01 * (boundary - e.center())));
    EXPECT_TRUE(hull.contains(boundary, 1e-9));
    EXPECT_TRUE(e.contains(e.center() + root * (0.99 * d)));
  }
  // The hull is tight: each face is touched.
  for (Index i = 0; i < n; ++i)
    EXPECT_NEAR(hull.upper()(i), e.support(Vector::Unit(n, i)), 1e-12);
}

TEST(Ellipsoid, LinearMapAndVolume) {
  const Ellipsoid unitDisc(Vector::Zero(2), Matrix::Identity(2, 2));
  EXPECT_NEAR(unitDisc.volume(), std::numbers::pi, 1e-12);
  Matrix m(2, 2);
  m << 2, 1, 0, 3;
  const Ellipsoid mapped = unitDisc.linearMap(m);
  EXPECT_NEAR(mapped.volume(), std::numbers::pi * 6.0, 1e-10);
  EXPECT_LT((mapped.shape() - m * m.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  const Ellipsoid ball(Vector::Ones(3), 4.0 * Matrix::Identity(3, 3));
  EXPECT_NEAR(ball.volume(), 4.0 / 3.0 * std::numbers::pi * 8.0, 1e-10);
  // A projection to R^1 (full row rank) is allowed, a rank-deficient map is not.
  Matrix proj(1, 2);
  proj << 1, 1;
  EXPECT_NEAR(unitDisc.linearMap(proj).shape()(0, 0), 2.0, 1e-12);
  EXPECT_THROW((void)unitDisc.linearMap(Matrix::Zero(2, 2)), Error);
  EXPECT_THROW((void)unitDisc.linearMap(Matrix::Identity(3, 3)), Error);
}

}  // namespace
}  // namespace safeset
