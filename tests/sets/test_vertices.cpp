#include "safeset/sets/vertices.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "sets/random_sets.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

double cross2(const Vector& a, const Vector& b) { return a(0) * b(1) - a(1) * b(0); }

double shoelaceArea(const std::vector<Vector>& poly) {
  double twice = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) twice += cross2(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * twice;
}

/// Some σ in {±1}^m with v = c + G σ (brute force).
bool isSignPoint(const Zonotope& z, const Vector& v, double tol) {
  const Index m = z.numGenerators();
  for (long mask = 0; mask < (1L << m); ++mask) {
    Vector s(m);
    for (Index j = 0; j < m; ++j) s(j) = (mask >> j) & 1 ? 1.0 : -1.0;
    if ((z.pointAt(s) - v).cwiseAbs().maxCoeff() <= tol) return true;
  }
  return false;
}

TEST(Vertices2d, ConvexCounterClockwiseWithExactArea) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Index m = 1 + trial % 8;
    const Zonotope z = test::randomZonotope(rng, 2, m);
    const std::vector<Vector> v = vertices2d(z);
    ASSERT_EQ(v.size(), static_cast<size_t>(2 * m));
    if (m >= 2) {
      for (size_t i = 0; i < v.size(); ++i) {
        const Vector e1 = v[(i + 1) % v.size()] - v[i];
        const Vector e2 = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
        EXPECT_GT(cross2(e1, e2), 0.0);  // strictly convex, counter-clockwise
      }
      // Area of a 2-D zonotope: 4 Σ_{i<j} |det(g_i, g_j)|.
      double area = 0.0;
      for (Index i = 0; i < m; ++i)
        for (Index j = i + 1; j < m; ++j)
          area += 4.0 * std::abs(cross2(z.generators().col(i), z.generators().col(j)));
      EXPECT_NEAR(shoelaceArea(v), area, 1e-9 * (1.0 + area));
    }
    for (const Vector& p : v) EXPECT_TRUE(isSignPoint(z, p, 1e-9));
    // Every sign point lies inside the polygon.
    for (int k = 0; k < 20; ++k) {
      const Vector p = z.pointAt(test::randomLambda(rng, m).cwiseSign());
      for (size_t i = 0; i < v.size() && m >= 2; ++i)
        EXPECT_GE(cross2(v[(i + 1) % v.size()] - v[i], p - v[i]), -1e-9);
    }
  }
}

TEST(Vertices2d, DegenerateCases) {
  EXPECT_EQ(vertices2d(Zonotope::point(Vector::Ones(2))).size(), 1u);
  Matrix g(2, 3);
  g << 1, -2, 0.5, 1, -2, 0.5;  // all parallel: a segment from -3.5(1,1) to 3.5(1,1)
  const std::vector<Vector> seg = vertices2d(Zonotope(Vector::Zero(2), g));
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_NEAR(std::abs(seg[0](0)), 3.5, 1e-12);
  Matrix box(2, 3);
  box << 1, 0, -1, 0, 1, 1e-18;  // the third is parallel to the first within rounding
  EXPECT_EQ(vertices2d(Zonotope(Vector::Zero(2), box)).size(), 4u);
  EXPECT_EQ(codeOf([] { (void)vertices2d(Zonotope::origin(3)); }), ErrorCode::InvalidInput);
}

TEST(ToHPolytope, MatchesSupportAndContainsSignPoints) {
  std::mt19937 rng(32);
  for (Index n : {2, 3, 4}) {
    const Index m = n + 2;
    const Zonotope z = test::randomZonotope(rng, n, m);
    const HPolytope p = toHPolytope(z);
    EXPECT_EQ(p.numHalfspaces(), 2 * static_cast<Index>(std::round(std::tgamma(m + 1) /
                                                                   std::tgamma(n) /
                                                                   std::tgamma(m - n + 2))));
    for (int k = 0; k < 50; ++k) {
      EXPECT_TRUE(p.contains(z.pointAt(test::randomLambda(rng, m)), 1e-9));
      EXPECT_TRUE(p.contains(z.pointAt(test::randomLambda(rng, m).cwiseSign()), 1e-9));
    }
    // Each facet is attained: h_i = support(H_i).
    for (Index i = 0; i < p.numHalfspaces(); ++i)
      EXPECT_NEAR(p.h()(i), z.support(p.H().row(i).transpose()), 1e-12);
  }
  // A box with repeated generators gives its 2n faces once.
  Matrix g(2, 4);
  g << 1, 0, 2, 0, 0, 1, 0, 3;
  EXPECT_EQ(toHPolytope(Zonotope(Vector::Zero(2), g)).numHalfspaces(), 4);
}

TEST(ToHPolytope, RejectsDegenerateAndHugeInputs) {
  EXPECT_EQ(codeOf([] { (void)toHPolytope(Zonotope(Vector::Zero(3), Matrix::Identity(3, 2))); }),
            ErrorCode::InvalidInput);
  std::mt19937 rng(33);
  const Zonotope big = test::randomZonotope(rng, 4, 200);  // C(200, 3) > 1.3 million
  EXPECT_EQ(codeOf([&] { (void)toHPolytope(big); }), ErrorCode::InvalidInput);
}

TEST(ZonotopeVertices3d, GenericCountAndSignPoints) {
  std::mt19937 rng(34);
  for (Index m : {3, 4, 6, 8}) {
    const Zonotope z = test::randomZonotope(rng, 3, m);
    const std::vector<Vector> v = vertices(z);
    // Generic zonotope in R^3: 2 (1 + (m-1) + (m-1)(m-2)/2) vertices.
    EXPECT_EQ(static_cast<Index>(v.size()), 2 * (1 + (m - 1) + (m - 1) * (m - 2) / 2));
    for (const Vector& p : v) EXPECT_TRUE(isSignPoint(z, p, 1e-9));
    // They agree with the vertices of the half-space form.
    const std::vector<Vector> viaH = vertices(toHPolytope(z));
    EXPECT_EQ(viaH.size(), v.size());
    for (const Vector& p : viaH) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vector& q : v) best = std::min(best, (p - q).cwiseAbs().maxCoeff());
      EXPECT_LT(best, 1e-8);
    }
  }
  // The unit cube.
  EXPECT_EQ(vertices(Zonotope(Vector::Zero(3), Matrix::Identity(3, 3))).size(), 8u);
  EXPECT_EQ(codeOf([] { (void)vertices(Zonotope::origin(4)); }), ErrorCode::InvalidInput);
}

TEST(PolytopeVertices, SquareTriangleEmptyUnbounded) {
  const std::vector<Vector> sq = vertices(Interval(Vector::Zero(2), Vector::Ones(2)).toPolytope());
  ASSERT_EQ(sq.size(), 4u);
  EXPECT_NEAR(shoelaceArea(sq), 1.0, 1e-12);  // positive: counter-clockwise

  Matrix H(4, 2);  // a triangle plus a redundant row through a vertex
  H << -1, 0, 0, -1, 1, 1, 1, 0;
  Vector h(4);
  h << 0, 0, 1, 1;
  const std::vector<Vector> tri = vertices(HPolytope(H, h));
  ASSERT_EQ(tri.size(), 3u);
  EXPECT_NEAR(shoelaceArea(tri), 0.5, 1e-12);

  Matrix He(2, 1);
  He << 1, -1;
  Vector he(2);
  he << -1, 0;
  EXPECT_TRUE(vertices(HPolytope(He, he)).empty());

  Matrix Hu(2, 2);  // a wedge: one vertex, unbounded
  Hu << -1, 0, 0, -1;
  EXPECT_EQ(codeOf([&] { (void)vertices(HPolytope(Hu, Vector::Zero(2))); }),
            ErrorCode::InvalidInput);
  Matrix Hh(1, 2);  // a half plane: no vertex, unbounded
  Hh << 1, 0;
  EXPECT_EQ(codeOf([&] { (void)vertices(HPolytope(Hh, Vector::Zero(1))); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(vertices(Interval(-Vector::Ones(3), Vector::Ones(3)).toPolytope()).size(), 8u);
  EXPECT_EQ(codeOf([] {
              (void)vertices(Interval(-Vector::Ones(4), Vector::Ones(4)).toPolytope());
            }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
