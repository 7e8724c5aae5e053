// Example 2.9 of the dissertation as a smoke test of the zonotope operations, plus basic
// properties of the operations in zonotope.hpp, interval.hpp and interval_matrix.hpp.
#include "safeset/sets/zonotope.hpp"

#include <gtest/gtest.h>

#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/interval_matrix.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/sets/vertices.hpp"
#include "sets/random_sets.hpp"

namespace safeset {
namespace {

struct Example29 {
  Zonotope z1, z2;
  Matrix m;
  IntervalMatrix im;
  Example29() {
    Vector c1(2), c2(2);
    c1 << 3, 0;
    c2 << 20, 6;
    Matrix g1(2, 3), g2(2, 3);
    g1 << 0, 3, 1, 3, 0, 1;
    g2 << 3, 3, 1, 0, -3, 1;
    z1 = Zonotope(c1, g1);
    z2 = Zonotope(c2, g2);
    m = Matrix(2, 2);
    m << 0.8, 0, 0, 0.4;
    Matrix lo(2, 2), hi(2, 2);
    lo << 0.8, -1.2, -1.2, -0.2;
    hi << 1.2, -0.8, -0.8, 0.2;
    im = IntervalMatrix(lo, hi);
  }
};

/// Exact: every vertex of `inner` satisfies the half-spaces of `outer`.
double exactMargin(const Zonotope& inner, const Zonotope& outer) {
  return containmentMargin(toHPolytope(outer), inner);
}

TEST(Example29, LinearMapAndMinkowskiSum) {
  const Example29 ex;
  const Zonotope mz = ex.m * ex.z1;  // (2.10b)
  EXPECT_EQ(mz.center(), ex.m * ex.z1.center());
  EXPECT_EQ(mz.generators(), ex.m * ex.z1.generators());
  const Zonotope sum = ex.z1 + ex.z2;  // (2.10a)
  EXPECT_EQ(sum.numGenerators(), 6);
  Vector c(2);
  c << 23, 6;
  EXPECT_EQ(sum.center(), c);
  std::mt19937 rng(41);
  for (int k = 0; k < 20; ++k) {
    const Vector d = test::randomDirection(rng, 2);
    EXPECT_NEAR(sum.support(d), ex.z1.support(d) + ex.z2.support(d), 1e-12);
  }
}

TEST(Example29, ConvexHullOverEnclosesBoth) {  // (2.12)
  const Example29 ex;
  const Zonotope hull = convexHullOver(ex.z1, ex.z2);
  EXPECT_EQ(hull.numGenerators(), 7);
  EXPECT_GE(exactMargin(ex.z1, hull), -1e-9);
  EXPECT_GE(exactMargin(ex.z2, hull), -1e-9);
}

TEST(Example29, IntervalHull) {  // (2.7)
  const Example29 ex;
  const Interval i1 = ex.z1.intervalHull();
  Vector lo(2), hi(2);
  lo << -1, -4;
  hi << 7, 4;
  EXPECT_EQ(i1.lower(), lo);
  EXPECT_EQ(i1.upper(), hi);
  EXPECT_GE(exactMargin(ex.z1, i1.toZonotope()), -1e-12);
}

TEST(Example29, IntervalMatrixProductEnclosesSampledProducts) {  // (2.13)
  const Example29 ex;
  const Zonotope mz = multiplyOver(ex.im, ex.z1);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const HPolytope outer = toHPolytope(mz);
  for (int k = 0; k < 200; ++k) {
    Matrix sample(2, 2);
    for (Index i = 0; i < 2; ++i)
      for (Index j = 0; j < 2; ++j)
        sample(i, j) = ex.im.lower()(i, j) + u(rng) * (ex.im.upper()(i, j) - ex.im.lower()(i, j));
    EXPECT_GE(containmentMargin(outer, sample * ex.z1), -1e-9);
  }
}

TEST(Example29, PcaReductionEnclosesZ1) {
  const Example29 ex;
  const Zonotope red = reduce(ex.z1, 1.0, ReductionMethod::Pca);
  EXPECT_EQ(red.numGenerators(), 2);  // a parallelotope
  EXPECT_GE(exactMargin(ex.z1, red), -1e-9);
  EXPECT_TRUE(containedIn(ex.z1, red).contained);
}

TEST(ZonotopeOperations, CartesianProductStackProject) {
  std::mt19937 rng(43);
  const Zonotope a = test::randomZonotope(rng, 2, 3);
  const Zonotope b = test::randomZonotope(rng, 3, 3);
  const Zonotope prod = a.cartesianProduct(b);
  EXPECT_EQ(prod.dim(), 5);
  EXPECT_EQ(prod.numGenerators(), 6);
  const Zonotope back = prod.project(2, 3);
  for (int k = 0; k < 10; ++k) {
    const Vector d = test::randomDirection(rng, 3);
    EXPECT_NEAR(back.support(d), b.support(d), 1e-12);
  }
  const Zonotope st = a.stack(b);
  EXPECT_EQ(st.numGenerators(), 3);
  EXPECT_EQ(st.project(0, 2).generators(), a.generators());
  EXPECT_THROW((void)a.stack(test::randomZonotope(rng, 2, 4)), Error);
  EXPECT_THROW((void)(a + b), Error);
}

}  // namespace
}  // namespace safeset
