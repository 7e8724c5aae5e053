#include "safeset/core/decompositions.hpp"
#include "safeset/sets/containment.hpp"

#include <gtest/gtest.h>


#include <cmath>
#include <functional>

#include "safeset/core/error.hpp"
#include "safeset/sets/vertices.hpp"
#include "sets/random_sets.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

/// max over the vertices of Z of H_i v, per row (exact support of the vertex set).
Vector vertexSupport(const HPolytope& p, const std::vector<Vector>& verts) {
  Vector best = Vector::Constant(p.numHalfspaces(), -kInf);
  for (const Vector& v : verts) best = best.cwiseMax(p.H() * v);
  return best;
}

TEST(Containment, SlackAgreesWithVertexEnumeration) {  // (2.14)
  std::mt19937 rng(21);
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Zonotope inner = test::randomZonotope(rng, n, n + 1 + trial % 5);
      const HPolytope outer = toHPolytope(test::randomZonotope(rng, n, n + 2, 2.0));
      const Vector slack = containmentSlack(outer, inner);
      const Vector exact = outer.h() - vertexSupport(outer, vertices(inner));
      EXPECT_LT((slack - exact).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(isContained(inner, outer), exact.minCoeff() >= 0.0);
      EXPECT_DOUBLE_EQ(containmentMargin(outer, inner), slack.minCoeff());
    }
  }
}

TEST(Containment, IntervalSpecialCase) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    const Zonotope z = test::randomZonotope(rng, 3, 4);
    const Interval box(-Vector::Constant(3, 4.0), Vector::Constant(3, 4.0));
    const Vector viaInterval = containmentSlack(box, z);
    const Vector viaPolytope = containmentSlack(box.toPolytope(), z);
    EXPECT_LT((viaInterval - viaPolytope).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(isContained(z, box), isContained(z, box.toPolytope()));
  }
  Matrix H(0, 2);
  EXPECT_EQ(containmentMargin(HPolytope(H, Vector(0)), Zonotope::origin(2)), kInf);
  EXPECT_THROW((void)containmentSlack(Interval(Vector::Zero(3), Vector::Ones(3)),
                                      Zonotope::origin(2)),
               Error);
}

TEST(Containment, IntervalHullIsTight) {  // (2.7): every face is touched by a vertex
  std::mt19937 rng(23);
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Zonotope z = test::randomZonotope(rng, n, n + trial % 4);
      const Interval hull = z.intervalHull();
      const std::vector<Vector> verts = vertices(z);
      for (const Vector& v : verts) EXPECT_TRUE(hull.contains(v, 1e-12));
      for (Index i = 0; i < n; ++i) {
        double hi = -kInf, lo = kInf;
        for (const Vector& v : verts) {
          hi = std::max(hi, v(i));
          lo = std::min(lo, v(i));
        }
        EXPECT_NEAR(hi, hull.upper()(i), 1e-9);
        EXPECT_NEAR(lo, hull.lower()(i), 1e-9);
      }
    }
  }
}

TEST(Containment, LpCertificateIsSound) {  // (2.15) never contradicts the exact (2.14)
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> shrink(0.2, 1.2);
  int certified = 0, refuted = 0;
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Zonotope outer = test::randomZonotope(rng, n, n + 1 + trial % 3, 1.0);
      // Inner: shrunk, rotated-ish copy of outer plus a random zonotope, so both answers occur.
      const Matrix map = shrink(rng) * (Matrix::Identity(n, n) + 0.2 * test::randomMatrix(rng, n, n));
      const Zonotope inner = Zonotope(outer.center() + test::randomVector(rng, n, 0.05),
                                      map * outer.generators()) +
                             Zonotope(Vector::Zero(n), test::randomMatrix(rng, n, 2, 0.1));
      const ZonotopeContainment c = containedIn(inner, outer);
      const double exact = containmentMargin(toHPolytope(outer), inner);
      if (c.contained) {
        ++certified;
        EXPECT_GE(exact, -1e-7) << "n=" << n << " trial=" << trial;
        EXPECT_LE(c.generator_residual, 1e-6);
        EXPECT_LE(c.center_residual, 1e-6);
        EXPECT_LE(c.scaling, 1.0 + 1e-7);
        EXPECT_EQ(c.gamma_matrix.rows(), outer.numGenerators());
        EXPECT_EQ(c.gamma_matrix.cols(), inner.numGenerators());
      }
      if (exact < -1e-7) {
        ++refuted;
        EXPECT_FALSE(c.contained);
        EXPECT_GT(c.scaling, 1.0);
      }
    }
  }
  EXPECT_GT(certified, 3);
  EXPECT_GT(refuted, 3);
}

TEST(Containment, LpScalingMatchesParallelotopeClosedForm) {
  // For a parallelotope outer set (2.15) is exact: s* = max_k (|G2^{-1} G1| 1 + |G2^{-1}(c1-c2)|)_k.
  std::mt19937 rng(25);
  for (int trial = 0; trial < 10; ++trial) {
    const Zonotope outer = test::randomZonotope(rng, 3, 3);
    const Zonotope inner = test::randomZonotope(rng, 3, 5, 0.3);
    const Matrix inv = outer.generators().inverse();
    const double expected = ((inv * inner.generators()).cwiseAbs().rowwise().sum() +
                             (inv * (inner.center() - outer.center())).cwiseAbs())
                                .maxCoeff();
    const ZonotopeContainment c = containedIn(inner, outer);
    ASSERT_TRUE(c.info.optimal());
    EXPECT_NEAR(c.scaling, expected, 1e-6 * (1.0 + expected));
    EXPECT_EQ(c.contained, expected <= 1.0);
  }
}

TEST(Containment, LpSpecialCases) {
  std::mt19937 rng(26);
  const Zonotope z = test::randomZonotope(rng, 3, 6);
  const ZonotopeContainment self = containedIn(z, z);
  EXPECT_TRUE(self.contained);
  EXPECT_NEAR(self.scaling, 1.0, 1e-7);
  const ZonotopeContainment half = containedIn(Zonotope(z.center(), 0.5 * z.generators()), z);
  EXPECT_TRUE(half.contained);
  EXPECT_NEAR(half.scaling, 0.5, 1e-7);
  // G1 outside the range of G2: infeasible LP, a regular "not contained".
  const Zonotope flat(Vector::Zero(3), Matrix::Identity(3, 2));
  const ZonotopeContainment out = containedIn(z, flat);
  EXPECT_FALSE(out.contained);
  EXPECT_EQ(out.scaling, kInf);
  // Point outer set.
  EXPECT_TRUE(containedIn(Zonotope::point(Vector::Ones(2)), Zonotope::point(Vector::Ones(2)))
                  .contained);
  EXPECT_FALSE(containedIn(z, Zonotope::point(Vector::Ones(3))).contained);
  // Point inner set.
  EXPECT_TRUE(containedIn(Zonotope::point(z.center()), z).contained);
  EXPECT_EQ(codeOf([&] { (void)containedIn(z, Zonotope::origin(2)); }), ErrorCode::InvalidInput);
}

TEST(Containment, HausdorffDistanceToInterval) {  // (2.8g), closed form
  const Zonotope z(Vector::Zero(2), Matrix::Identity(2, 2));  // [-1, 1]^2
  Vector lo(2), hi(2);
  lo << -0.5, -2.0;
  hi << 2.0, 0.25;
  const Interval box(lo, hi);
  EXPECT_NEAR(hausdorffDistance(z, box), 0.75, 1e-15);
  Vector w(2);
  w << 0.25, 2.0;
  EXPECT_NEAR(hausdorffDistance(z, box, &w), 2.0, 1e-15);  // max(0.5 / 0.25, 0.75 / 2)
  EXPECT_EQ(hausdorffDistance(z, Interval(-Vector::Ones(2), Vector::Ones(2))), 0.0);
  Vector bad(2);
  bad << 1.0, 0.0;
  EXPECT_EQ(codeOf([&] { (void)hausdorffDistance(z, box, &bad); }), ErrorCode::InvalidInput);
  const Vector shortW = Vector::Ones(3);
  EXPECT_EQ(codeOf([&] { (void)hausdorffDistance(z, box, &shortW); }), ErrorCode::InvalidInput);
}

TEST(Containment, HausdorffUpperBound) {
  std::mt19937 rng(27);
  for (int trial = 0; trial < 8; ++trial) {
    const Zonotope inner = test::randomZonotope(rng, 3, 5);
    const Interval outerBox(-Vector::Constant(3, 0.5), Vector::Constant(3, 0.8));
    Vector w = Vector::Ones(3);
    w(trial % 3) = 0.5;
    const double exact = hausdorffDistance(inner, outerBox, &w);
    // For a box outer set the augmented generator matrix is a box again, so (2.15) is exact.
    const double bound = hausdorffDistanceUpperBound(inner, outerBox.toZonotope(), &w);
    EXPECT_NEAR(bound, exact, 1e-6 * (1.0 + exact));
    // A general outer zonotope: the bound certifies inner ⊆ outer ⊕ δ box (exact check).
    const Zonotope outer = test::randomZonotope(rng, 3, 4);
    const double d = hausdorffDistanceUpperBound(inner, outer, &w);
    EXPECT_GE(d, 0.0);
    const Zonotope grown = outer + Zonotope(Vector::Zero(3), Matrix((d * w).asDiagonal()));
    EXPECT_GE(containmentMargin(toHPolytope(grown), inner), -1e-7);
  }
  EXPECT_NEAR(hausdorffDistanceUpperBound(Zonotope::origin(2),
                                          Zonotope(Vector::Zero(2), Matrix::Identity(2, 2))),
              0.0, 1e-9);
}

TEST(Containment, ParameterVector) {  // (2.1), (2.2)
  std::mt19937 rng(28);
  const Zonotope z = test::randomZonotope(rng, 3, 7);
  for (int k = 0; k < 10; ++k) {
    const Vector lambda0 = test::randomLambda(rng, 7);
    const Vector p = z.pointAt(lambda0);
    for (ParameterCost cost :
         {ParameterCost::InfNorm, ParameterCost::OneNorm, ParameterCost::Feasibility}) {
      const Vector lambda = parameterVector(z, p, cost);
      ASSERT_EQ(lambda.size(), 7);
      EXPECT_LE(lambda.cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LT((z.pointAt(lambda) - p).cwiseAbs().maxCoeff(), 1e-6);
      if (cost == ParameterCost::InfNorm) {
        EXPECT_LE(lambda.cwiseAbs().maxCoeff(), lambda0.cwiseAbs().maxCoeff() + 1e-7);
      }
      if (cost == ParameterCost::OneNorm) {
        EXPECT_LE(lambda.cwiseAbs().sum(), lambda0.cwiseAbs().sum() + 1e-7);
      }
    }
  }
  // Outside: the support-maximising vertex pushed outwards.
  const Vector d = test::randomDirection(rng, 3);
  const Vector far = z.center() + z.generators() * (z.generators().transpose() * d)
                                                       .cwiseSign() + 0.01 * d;
  EXPECT_EQ(codeOf([&] { (void)parameterVector(z, far); }), ErrorCode::Infeasible);
  EXPECT_EQ(codeOf([&] { (void)parameterVector(z, Vector::Zero(2)); }), ErrorCode::InvalidInput);

  // Parallelotope: closed form (2.2).
  const Zonotope par = test::randomZonotope(rng, 3, 3);
  const Vector l0 = test::randomLambda(rng, 3);
  EXPECT_LT((parameterVector(par, par.pointAt(l0)) - l0).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(codeOf([&] { (void)parameterVector(par, par.pointAt(1.01 * Vector::Ones(3))); }),
            ErrorCode::Infeasible);
  // Point zonotope.
  EXPECT_EQ(parameterVector(Zonotope::point(Vector::Ones(2)), Vector::Ones(2)).size(), 0);
  EXPECT_EQ(codeOf([&] {
              (void)parameterVector(Zonotope::point(Vector::Ones(2)), Vector::Zero(2));
            }),
            ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
