#include "safeset/synthesis/generator_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace safeset {
namespace {

TEST(GeneratorRules, HalfCircleHasUnitColumnsOnTheUpperHalf) {
  const Matrix g = halfCircleGenerators(10);
  ASSERT_EQ(g.rows(), 2);
  ASSERT_EQ(g.cols(), 10);
  for (Index j = 0; j < g.cols(); ++j) {
    EXPECT_NEAR(g.col(j).norm(), 1.0, 1e-15);
    EXPECT_GE(g(1, j), 0.0);
  }
  EXPECT_NEAR(g(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(g(0, 5), 0.0, 1e-15);  // 90 degrees
}

TEST(GeneratorRules, HalfSphereSpansEveryAxisAndIsDeterministic) {
  const Matrix g = halfSphereGenerators(5, 20, 7);
  ASSERT_EQ(g.rows(), 5);
  ASSERT_EQ(g.cols(), 20);
  EXPECT_TRUE(g.leftCols(5).isIdentity());
  for (Index j = 0; j < g.cols(); ++j) {
    EXPECT_NEAR(g.col(j).norm(), 1.0, 1e-12);
    EXPECT_GE(g(0, j), 0.0);
  }
  EXPECT_EQ(g, halfSphereGenerators(5, 20, 7));
  EXPECT_NE(g, halfSphereGenerators(5, 20, 8));
}

// I, then the off-axis directions of half_circle:M in the plane of each pair, unit columns.
TEST(GeneratorRules, CoupledPairsAddOffAxisDirectionsPerPlane) {
  const Matrix g = coupledPairGenerators(3, {{0, 2}, {1, 2}}, 4);  // angles 45° and 135° per pair
  ASSERT_EQ(g.rows(), 3);
  ASSERT_EQ(g.cols(), 3 + 2 * 2);
  EXPECT_EQ(Matrix(g.leftCols(3)), Matrix::Identity(3, 3));
  const double r = std::sqrt(0.5);
  EXPECT_NEAR(g(0, 3), r, 1e-15);
  EXPECT_NEAR(g(2, 3), r, 1e-15);
  EXPECT_NEAR(g(0, 4), -r, 1e-15);
  EXPECT_EQ(g(1, 4), 0.0);
  EXPECT_NEAR(g(1, 5), r, 1e-15);
  for (Index j = 0; j < g.cols(); ++j) EXPECT_NEAR(g.col(j).norm(), 1.0, 1e-15);
  EXPECT_EQ(coupledPairGenerators(6, {{0, 2}, {1, 3}, {4, 5}}, 16).cols(), 48);  // the 6-D example
  EXPECT_EQ(coupledPairGenerators(2, {{0, 1}}, 3).cols(), 2 + 2);                 // odd M: no π/2
  EXPECT_EQ(test::codeOf([] { (void)coupledPairGenerators(3, {{0, 0}}, 4); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)coupledPairGenerators(3, {{0, 3}}, 4); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)coupledPairGenerators(3, {{0, 1}}, 1); }), ErrorCode::InvalidInput);
}

TEST(GeneratorRules, RejectsBadCounts) {
  EXPECT_EQ(test::codeOf([] { (void)halfCircleGenerators(0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)halfSphereGenerators(3, 2); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
