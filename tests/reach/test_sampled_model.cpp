#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "reach/systems.hpp"

namespace safeset {
namespace {

LinearSystem doubleIntegrator(double dt) { return test::doubleIntegratorCT(dt); }

Zonotope box(const Vector& radius) { return Interval::symmetric(radius).toZonotope(); }

TEST(Discretize, DoubleIntegratorClosedForm) {
  const double dt = 0.1;
  const SampledModel m = discretize(doubleIntegrator(dt), box(Vector::Constant(2, 0.1)));
  EXPECT_TRUE(m.A_D.isApprox(Matrix{{1.0, dt}, {0.0, 1.0}}, 1e-14));
  EXPECT_TRUE(m.B_D.isApprox(Matrix{{dt * dt / 2.0}, {dt}}, 1e-14));
  EXPECT_TRUE(m.exp_A_aug.bottomRows(1).isApprox(Matrix{{0.0, 0.0, 1.0}}, 0.0));
  EXPECT_GE(m.taylor_order, 1);
  EXPECT_LE(m.remainder_norm, 1e-12);
  // The input rows of W~ and F are zero: u is held between samples.
  EXPECT_EQ(m.W_aug.project(2, 1).intervalHull().radius()(0), 0.0);
  EXPECT_EQ(m.W_aug.center()(2), 0.0);
  EXPECT_TRUE(m.F.lower().bottomRows(1).isZero(0.0));
  EXPECT_TRUE(m.F.upper().bottomRows(1).isZero(0.0));
  // F contains the zero matrix (its scalar intervals all contain 0).
  EXPECT_TRUE((m.F.lower().array() <= 0.0).all());
  EXPECT_TRUE((m.F.upper().array() >= 0.0).all());
}

TEST(Discretize, AdaptiveTaylorOrderMeetsTolerance) {
  const LinearSystem s = doubleIntegrator(0.5);
  const Zonotope w = box(Vector::Constant(2, 0.1));
  int previous = 0;
  for (double tol : {1e-4, 1e-8, 1e-12, 1e-16}) {
    DiscretizationOptions o;
    o.remainder_tolerance = tol;
    const SampledModel m = discretize(s, w, o);
    EXPECT_LE(m.remainder_norm, tol);
    EXPECT_GE(m.taylor_order, previous);
    previous = m.taylor_order;
    // One order less would not meet the tolerance (the order is the smallest one).
    if (m.taylor_order > 1) {
      DiscretizationOptions fixed = o;
      fixed.taylor_order = m.taylor_order - 1;
      EXPECT_GT(discretize(s, w, fixed).remainder_norm, tol);
    }
  }
}

TEST(Discretize, RemainderMatchesDirectDifference) {
  // For a low fixed order the tail is large and e^{M} - sum_{i<=η} M^i/i! has no cancellation.
  LinearSystem s;
  s.A = Matrix{{-1.0, 2.0}, {0.5, -3.0}};
  s.B = Matrix{{1.0}, {0.0}};
  s.E = Matrix::Identity(2, 2);
  s.dt = 0.3;
  DiscretizationOptions o;
  o.taylor_order = 3;
  const SampledModel m = discretize(s, box(Vector::Ones(2)), o);
  const Matrix M = m.A_aug.cwiseAbs() * s.dt;
  const Matrix direct = M.exp() - (Matrix::Identity(3, 3) + M + M * M / 2.0 + M * M * M / 6.0);
  EXPECT_NEAR(m.remainder_norm, direct.cwiseAbs().rowwise().sum().maxCoeff(), 1e-12);
  EXPECT_EQ(m.taylor_order, 3);
}

TEST(Discretize, ScalarDisturbanceSetIsTight) {
  // x' = a x + u + w, |w| <= 1: the exact reachable disturbance set over dt is
  // [-(e^{a dt} - 1)/a, (e^{a dt} - 1)/a]; W~ must contain it. The term-wise Minkowski sum of
  // [A10, Thm. 3.2] sums |a|^i dt^{i+1}/(i+1)!, i.e. its radius is (e^{|a| dt} - 1)/|a|: tight
  // for a > 0, conservative for a < 0.
  for (double a : {-2.0, -0.5, 0.7, 1.5}) {
    LinearSystem s;
    s.A = Matrix::Constant(1, 1, a);
    s.B = Matrix::Ones(1, 1);
    s.E = Matrix::Ones(1, 1);
    s.dt = 0.2;
    const SampledModel m = discretize(s, box(Vector::Ones(1)));
    const double exact = (std::exp(a * s.dt) - 1.0) / a;
    const double radius = m.W_D().intervalHull().radius()(0);
    EXPECT_GE(radius, exact * (1.0 - 1e-14)) << a;
    const double termwise = (std::exp(std::abs(a) * s.dt) - 1.0) / std::abs(a);
    EXPECT_LE(radius, termwise * (1.0 + 1e-9)) << a;
    EXPECT_NEAR(m.W_D().center()(0), 0.0, 0.0);
  }
}

TEST(Discretize, NegligibleGeneratorsAreMergedIntoABox) {
  LinearSystem s = doubleIntegrator(0.1);  // made non-nilpotent, so no Taylor term vanishes
  s.A(1, 0) = -2.0;
  s.A(1, 1) = -0.5;
  const Zonotope w = box(Vector::Constant(2, 0.1));
  DiscretizationOptions keep_all;
  keep_all.negligible_generator_ratio = 0.0;
  keep_all.taylor_order = 12;
  DiscretizationOptions merged = keep_all;
  merged.negligible_generator_ratio = 1e-6;
  const SampledModel a = discretize(s, w, keep_all);
  const SampledModel b = discretize(s, w, merged);
  EXPECT_LT(b.W_aug.numGenerators(), a.W_aug.numGenerators());
  // Merged set encloses the unmerged one (checked on the interval hull and support functions).
  for (int k = 0; k < 16; ++k) {
    const double phi = 2.0 * M_PI * k / 16.0;
    Vector d(3);
    d << std::cos(phi), std::sin(phi), 0.0;
    EXPECT_GE(b.W_aug.support(d), a.W_aug.support(d) - 1e-16);
    EXPECT_LE(b.W_aug.support(d), a.W_aug.support(d) * (1.0 + 1e-5));
  }
}

TEST(Discretize, GeneralDisturbanceMatrix) {
  LinearSystem s = doubleIntegrator(0.1);
  s.E = Matrix{{1.0}, {0.5}};
  const SampledModel m = discretize(s, box(Vector::Constant(1, 0.2)));
  // First-order term dt E W dominates.
  const Vector r = m.W_D().intervalHull().radius();
  EXPECT_NEAR(r(0), 0.1 * 0.2 * 1.0, 0.1 * 0.2 * 0.1);
  EXPECT_NEAR(r(1), 0.1 * 0.2 * 0.5, 0.1 * 0.2 * 0.1);
}

TEST(Discretize, DiscreteTimeModel) {
  const LinearSystem s = test::doubleIntegratorDT();
  const Zonotope w(Vector::Constant(1, 0.05), Matrix::Constant(1, 1, 0.1));  // need not contain 0
  const SampledModel m = discretize(s, w);
  EXPECT_FALSE(m.continuous());
  EXPECT_EQ(m.taylor_order, 0);
  EXPECT_EQ(m.remainder_norm, 0.0);
  EXPECT_TRUE(m.A_D.isApprox(s.A, 0.0));
  EXPECT_TRUE(m.B_D.isApprox(s.B, 0.0));
  Matrix expected = Matrix::Identity(3, 3);
  expected.topRows(2) << s.A, s.B;
  EXPECT_TRUE(m.exp_A_aug.isApprox(expected, 0.0));
  EXPECT_TRUE(m.W_aug.center().isApprox(Vector{{0.05, 0.05, 0.0}}, 1e-15));
  EXPECT_TRUE(m.W_aug.generators().isApprox(Matrix{{0.1}, {0.1}, {0.0}}, 1e-15));
  EXPECT_TRUE(m.F.lower().isZero(0.0));
  EXPECT_TRUE(m.F.upper().isZero(0.0));
}

TEST(Discretize, OriginTestForContinuousDisturbance) {
  const LinearSystem s = doubleIntegrator(0.1);
  auto expectRejected = [&](const Zonotope& w) {
    try {
      (void)discretize(s, w);
      ADD_FAILURE() << "accepted a W without the origin";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    }
  };
  // A single point other than the origin; the origin itself is fine (W = {0}).
  expectRejected(Zonotope::point(Vector{{0.1, 0.0}}));
  EXPECT_EQ(discretize(s, Zonotope::origin(2)).W_aug.numGenerators(), 0);
  // Outside the interval hull.
  expectRejected(Zonotope(Vector{{2.0, 0.0}}, Matrix::Identity(2, 2)));
  // Inside the interval hull but not in the (thin, rotated) parallelotope.
  expectRejected(Zonotope(Vector{{0.5, -0.5}}, Matrix{{1.0, 0.0}, {1.0, 0.01}}));
  // Inside the hull, not in the zonotope, more generators than dimensions (LP stage).
  expectRejected(Zonotope(Vector{{0.9, -0.9}}, Matrix{{1.0, 0.05, 0.0}, {1.0, 0.0, 0.05}}));
  // Contains the origin with an offset centre: min-norm stage and LP stage.
  EXPECT_NO_THROW((void)discretize(s, Zonotope(Vector{{0.5, 0.5}}, Matrix{{1.0, 0.0}, {1.0, 0.01}})));
  EXPECT_NO_THROW((void)discretize(
      s, Zonotope(Vector{{0.9, 0.93}}, Matrix{{1.0, 0.05, 0.0, 0.0}, {1.0, 0.0, 0.05, 0.0}})));
}

TEST(Discretize, InvalidInputs) {
  const Zonotope w = box(Vector::Constant(2, 0.1));
  LinearSystem s = doubleIntegrator(0.1);
  EXPECT_THROW((void)discretize(s, box(Vector::Ones(3))), Error);  // dim(W) != E.cols()
  s.dt = 0.0;
  EXPECT_THROW((void)discretize(s, w), Error);
  s.dt = std::nan("");
  EXPECT_THROW((void)discretize(s, w), Error);
  s = doubleIntegrator(0.1);
  s.A(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)discretize(s, w), Error);
  s = doubleIntegrator(0.1);
  DiscretizationOptions o;
  o.remainder_tolerance = -1.0;
  EXPECT_THROW((void)discretize(s, w, o), Error);
  o = {};
  o.negligible_generator_ratio = 1.0;
  EXPECT_THROW((void)discretize(s, w, o), Error);
  o = {};
  o.taylor_order = 50;
  EXPECT_THROW((void)discretize(s, w, o), Error);
}

}  // namespace
}  // namespace safeset
