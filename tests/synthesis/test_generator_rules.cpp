#include "safeset/synthesis/generator_rules.hpp"

#include <gtest/gtest.h>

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

TEST(GeneratorRules, RejectsBadCounts) {
  EXPECT_EQ(test::codeOf([] { (void)halfCircleGenerators(0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)halfSphereGenerators(3, 2); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
