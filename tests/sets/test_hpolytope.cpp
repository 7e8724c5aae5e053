#include "safeset/sets/hpolytope.hpp"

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

HPolytope box(const Vector& lower, const Vector& upper) {
  return Interval(lower, upper).toPolytope();
}

using test::codeOf;

TEST(HPolytope, RejectsInvalidData) {
  EXPECT_THROW(HPolytope(Matrix::Ones(2, 2), Vector::Ones(3)), Error);
  EXPECT_THROW(HPolytope(Matrix::Ones(2, 0), Vector::Ones(2)), Error);
  Vector h = Vector::Ones(2);
  h(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(HPolytope(Matrix::Ones(2, 2), h), Error);
}

TEST(HPolytope, TranslateScaleMapIntersect) {
  const HPolytope p = box(Vector::Zero(2), Vector::Ones(2));
  EXPECT_TRUE(p.contains(Vector::Constant(2, 0.5)));
  EXPECT_FALSE(p.contains(Vector::Constant(2, 1.1)));
  EXPECT_TRUE(p.contains(Vector::Constant(2, 1.0 + 1e-10), 1e-9));

  const HPolytope t = p.translate(Vector::Constant(2, 2.0));
  EXPECT_TRUE(t.contains(Vector::Constant(2, 2.5)));
  EXPECT_FALSE(t.contains(Vector::Constant(2, 0.5)));

  // scalePolytope about the centre (0.5, 0.5) by 2 gives [-0.5, 1.5]^2.
  const HPolytope s = p.scaled(2.0, Vector::Constant(2, 0.5));
  EXPECT_TRUE(s.contains(Vector::Constant(2, -0.5), 1e-12));
  EXPECT_FALSE(s.contains(Vector::Constant(2, -0.6)));
  EXPECT_THROW((void)p.scaled(0.0, Vector::Zero(2)), Error);
  EXPECT_THROW((void)p.scaled(-1.0, Vector::Zero(2)), Error);

  std::mt19937 rng(3);
  const Matrix m = test::randomMatrix(rng, 2, 2);
  const HPolytope mp = p.linearMap(m);
  for (int k = 0; k < 50; ++k) {
    const Vector x = 0.5 * (test::randomLambda(rng, 2) + Vector::Ones(2));  // in [0, 1]^2
    EXPECT_TRUE(mp.contains(m * x, 1e-9));
    EXPECT_FALSE(mp.contains(m * (x + Vector::Constant(2, 1.01)), 1e-9));
  }
  Matrix singular(2, 2);
  singular << 1, 2, 2, 4;
  EXPECT_EQ(codeOf([&] { (void)p.linearMap(singular); }), ErrorCode::InvalidInput);
  EXPECT_THROW((void)p.linearMap(Matrix::Identity(3, 3)), Error);

  const HPolytope both = p.intersect(t.translate(Vector::Constant(2, -1.5)));  // ∩ [0.5, 1.5]^2
  EXPECT_EQ(both.numHalfspaces(), 8);
  EXPECT_TRUE(both.contains(Vector::Constant(2, 0.75)));
  EXPECT_FALSE(both.contains(Vector::Constant(2, 0.25)));
}

TEST(HPolytope, NormalizedKeepsTheSet) {
  Matrix H(3, 2);
  H << 3, 4, 0, 0, -1, 0;
  Vector h(3);
  h << 10, 1, 0;
  const HPolytope n = HPolytope(H, h).normalized();
  EXPECT_NEAR(n.H().row(0).norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.h()(0), 2.0, 1e-15);
  EXPECT_EQ(n.H().row(1).norm(), 0.0);  // zero rows are kept as they are
  EXPECT_EQ(n.h()(1), 1.0);
}

TEST(HPolytope, BoxEnclosureOfRotatedSquare) {
  // Square |x| + |y| <= 1 (a rotated box): enclosure [-1, 1]^2.
  Matrix H(4, 2);
  H << 1, 1, 1, -1, -1, 1, -1, -1;
  const HPolytope diamond(H, Vector::Ones(4));
  const Interval hull = diamond.boxEnclosure();
  EXPECT_LT((hull.lower() + Vector::Ones(2)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((hull.upper() - Vector::Ones(2)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(HPolytope, BoxEnclosureOfAxisAlignedFacesIsTheLpAnswer) {
  // Faces that are multiples of unit vectors, some redundant: the closed form. The same polytope
  // with one redundant oblique face goes through the LPs of Section 2.2.2.
  Matrix H(5, 2);
  H << 2, 0, 0, -3, 1, 0, 0, 1, -1, 0;
  const Vector h{{2.0, 3.0, 5.0, 4.0, 0.5}};
  const Interval closed = HPolytope(H, h).boxEnclosure();
  EXPECT_EQ(closed.lower(), (Vector{{-0.5, -1.0}}));
  EXPECT_EQ(closed.upper(), (Vector{{1.0, 4.0}}));
  Matrix Ho(6, 2);
  Ho << H, Matrix{{1.0, 1.0}};
  Vector ho(6);
  ho << h, 100.0;
  const Interval lp = HPolytope(Ho, ho).boxEnclosure();
  EXPECT_LT((lp.lower() - closed.lower()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((lp.upper() - closed.upper()).cwiseAbs().maxCoeff(), 1e-9);
  // An inexact bound h / a is rounded outward: the box encloses the polytope.
  const Interval third = HPolytope(Matrix{{3.0}, {-7.0}}, Vector{{1.0, 1.0}}).boxEnclosure();
  EXPECT_GE(3.0 * third.upper()[0], 1.0);
  EXPECT_GE(-7.0 * third.lower()[0], 1.0);
  // A zero face with h < 0: empty.
  EXPECT_EQ(codeOf([&] { (void)HPolytope(Matrix{{1.0}, {0.0}}, Vector{{1.0, -1.0}}).boxEnclosure(); }),
            ErrorCode::InvalidInput);
}

TEST(HPolytope, ChebyshevBall) {
  Vector lo(2), hi(2);
  lo << 0, 0;
  hi << 2, 4;
  const HPolytope::Ball b = box(lo, hi).chebyshevBall();
  EXPECT_NEAR(b.radius, 1.0, 1e-9);
  EXPECT_NEAR(b.center(0), 1.0, 1e-9);
  EXPECT_GE(b.center(1), 1.0 - 1e-9);
  EXPECT_LE(b.center(1), 3.0 + 1e-9);

  // Right triangle with legs 1: inradius (2 - sqrt 2) / 2.
  Matrix H(3, 2);
  H << -1, 0, 0, -1, 1, 1;
  Vector h(3);
  h << 0, 0, 1;
  const HPolytope::Ball t = HPolytope(H, h).chebyshevBall();
  const double r = (2.0 - std::sqrt(2.0)) / 2.0;
  EXPECT_NEAR(t.radius, r, 1e-9);
  EXPECT_NEAR(t.center(0), r, 1e-9);
  EXPECT_NEAR(t.center(1), r, 1e-9);

  // Lower-dimensional: the segment 0 <= x <= 1, y = 0.
  lo << 0, 0;
  hi << 1, 0;
  EXPECT_NEAR(box(lo, hi).chebyshevBall().radius, 0.0, 1e-9);
}

TEST(HPolytope, EmptyAndUnboundedAreReported) {
  Matrix H(2, 1);
  H << 1, -1;
  Vector h(2);
  h << -1, 0;  // x <= -1 and x >= 0
  const HPolytope empty(H, h);
  EXPECT_TRUE(empty.isEmpty());
  EXPECT_EQ(codeOf([&] { (void)empty.boxEnclosure(); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)empty.chebyshevBall(); }), ErrorCode::InvalidInput);

  Matrix Hh(1, 2);
  Hh << 1, 1;
  const HPolytope halfPlane(Hh, Vector::Ones(1));
  EXPECT_FALSE(halfPlane.isEmpty());
  EXPECT_FALSE(halfPlane.hasBoundedRecessionCone());
  EXPECT_EQ(codeOf([&] { (void)halfPlane.boxEnclosure(); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)halfPlane.chebyshevBall(); }), ErrorCode::InvalidInput);

  // A slab: bounded Chebyshev radius, but unbounded polytope.
  Matrix Hs(2, 2);
  Hs << 0, 1, 0, -1;
  const HPolytope slab(Hs, Vector::Ones(2));
  EXPECT_EQ(codeOf([&] { (void)slab.chebyshevBall(); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)slab.boxEnclosure(); }), ErrorCode::InvalidInput);

  const HPolytope unit = box(-Vector::Ones(3), Vector::Ones(3));
  EXPECT_FALSE(unit.isEmpty());
  EXPECT_TRUE(unit.hasBoundedRecessionCone());
}

}  // namespace
}  // namespace safeset
