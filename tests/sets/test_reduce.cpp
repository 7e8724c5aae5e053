#include "safeset/sets/reduce.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/vertices.hpp"
#include "sets/random_sets.hpp"

namespace safeset {
namespace {

constexpr ReductionMethod kMethods[] = {ReductionMethod::Girard, ReductionMethod::Pca,
                                        ReductionMethod::Combastel, ReductionMethod::Box};

TEST(Reduce, MethodNames) {
  for (ReductionMethod m : kMethods) EXPECT_EQ(parseReductionMethod(toString(m)), m);
  EXPECT_EQ(parseReductionMethod("pca"), ReductionMethod::Pca);
  try {
    (void)parseReductionMethod("PCA ");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
  }
}

TEST(Reduce, RejectsInvalidOrder) {
  const Zonotope z(Vector::Zero(2), Matrix::Identity(2, 2));
  EXPECT_THROW((void)reduce(z, 0.5, ReductionMethod::Girard), Error);
  EXPECT_THROW((void)reduce(z, std::nan(""), ReductionMethod::Pca), Error);
  EXPECT_THROW((void)reduce(z, std::numeric_limits<double>::infinity(), ReductionMethod::Box),
               Error);
}

TEST(Reduce, KeepsZonotopesWithinOrder) {
  std::mt19937 rng(1);
  const Zonotope z = test::randomZonotope(rng, 3, 5);
  for (ReductionMethod m : kMethods) {
    const Zonotope r = reduce(z, 2.0, m);
    EXPECT_EQ(r.generators(), z.generators());
    EXPECT_EQ(r.center(), z.center());
  }
}

TEST(Reduce, OrderOneShapes) {
  std::mt19937 rng(2);
  const Zonotope z = test::randomZonotope(rng, 4, 13);
  const Zonotope box = reduce(z, 1.0, ReductionMethod::Box);
  const Zonotope girard = reduce(z, 1.0, ReductionMethod::Girard);
  const Zonotope pca = reduce(z, 1.0, ReductionMethod::Pca);
  const Interval hull = z.intervalHull();
  for (const Zonotope* r : {&box, &girard}) {  // both are the interval hull (2.7)
    EXPECT_EQ(r->numGenerators(), 4);
    const Interval h = r->intervalHull();
    EXPECT_LT((h.lower() - hull.lower()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((h.upper() - hull.upper()).cwiseAbs().maxCoeff(), 1e-12);
  }
  // PCA: a parallelotope whose generators are orthogonal.
  EXPECT_EQ(pca.numGenerators(), 4);
  const Matrix gram = pca.generators().transpose() * pca.generators();
  EXPECT_LT((gram - Matrix(gram.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-9);
  // Box of a high-order zonotope asked for order 3 is still the interval hull.
  EXPECT_EQ(reduce(z, 3.0, ReductionMethod::Box).numGenerators(), 4);
}

// Exact check in R^2 and R^3: Z ⊆ Z_red iff (2.14) holds with the half-space form of Z_red.
TEST(Reduce, EnclosesExactlyInLowDimensions) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<Index> extra(1, 9);
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 12; ++trial) {
      const Zonotope z = test::randomZonotope(rng, n, n + extra(rng));
      for (double order : {1.0, 1.5, 2.0, 3.0}) {
        for (ReductionMethod m : kMethods) {
          const Zonotope r = reduce(z, order, m);
          EXPECT_LE(r.numGenerators(), static_cast<Index>(std::floor(order * n)));
          EXPECT_LT((r.center() - z.center()).norm(), 1e-14);
          const double margin = containmentMargin(toHPolytope(r), z);
          EXPECT_GE(margin, -1e-9) << toString(m) << " n=" << n << " order=" << order;
        }
      }
    }
  }
}

// Higher dimensions: support(Z, d) <= support(Z_red, d) in random and axis directions.
TEST(Reduce, EnclosesInSupportFunctionInHighDimensions) {
  std::mt19937 rng(4);
  for (Index n : {6, 20}) {
    const Zonotope z = test::randomZonotope(rng, n, 5 * n);
    for (double order : {1.0, 2.0, 4.5}) {
      for (ReductionMethod m : kMethods) {
        const Zonotope r = reduce(z, order, m);
        EXPECT_LE(r.numGenerators(), static_cast<Index>(std::floor(order * n)));
        for (int k = 0; k < 60 + 2 * n; ++k) {
          const Vector d = k < 2 * n ? Vector((k % 2 == 0 ? 1.0 : -1.0) * Vector::Unit(n, k / 2))
                                     : test::randomDirection(rng, n);
          EXPECT_LE(z.support(d), r.support(d) + 1e-9 * (1.0 + std::abs(z.support(d))))
              << toString(m) << " n=" << n << " order=" << order;
        }
      }
    }
  }
}

TEST(Reduce, DegenerateZonotopes) {
  // A segment in R^3 with many parallel generators: boxing drops zero-length generators.
  Matrix g(3, 8);
  for (Index j = 0; j < 8; ++j) g.col(j) = (1.0 + j) * Vector::Unit(3, 0);
  const Zonotope seg(Vector::Zero(3), g);
  for (ReductionMethod m : kMethods) {
    const Zonotope r = reduce(seg, 1.0, m);
    EXPECT_EQ(r.numGenerators(), 1) << toString(m);
    EXPECT_NEAR(r.support(Vector::Unit(3, 0)), 36.0, 1e-9);
    EXPECT_NEAR(r.support(Vector::Unit(3, 1)), 0.0, 1e-9);
  }
  const Zonotope point = Zonotope::point(Vector::Ones(2));
  EXPECT_EQ(reduce(point, 1.0, ReductionMethod::Pca).numGenerators(), 0);
}

}  // namespace
}  // namespace safeset
