#include "safeset/synthesis/invariant_baselines.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "safeset/core/error.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/vertices.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

/// DT double integrator with a full-dimensional box disturbance (E = I): W_D is a box, so
/// line 7 of Alg. 2.1 is in closed form.
test::PlantWithSets boxDisturbedDiscretePlant() {
  test::PlantWithSets p;
  p.system = test::doubleIntegratorDT();
  p.system.E = Matrix::Identity(2, 2);
  p.disturbance = Interval::symmetric(Vector::Constant(2, 0.05)).toZonotope();
  p.state_constraints = Interval::symmetric(Vector::Constant(2, 5.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 2.0)).toPolytope();
  return p;
}

void expectRobustlyInvariant(const SafeSetProblem& problem, const Zonotope& S, std::uint64_t seed) {
  const Matrix closed_loop = problem.model.A_D + problem.model.B_D * problem.K;
  const Zonotope wd = problem.model.W_D();
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution coin(0.5);
  auto vertex = [&](Index m) {
    Vector l(m);
    for (Index j = 0; j < m; ++j) l(j) = coin(rng) ? 1.0 : -1.0;
    return l;
  };
  for (int run = 0; run < 10; ++run) {
    Vector x = S.pointAt(vertex(S.numGenerators()));
    for (int k = 0; k < 20; ++k) {
      x = closed_loop * x + wd.pointAt(vertex(wd.numGenerators()));
      ASSERT_TRUE(containsPoint(S, x)) << "run " << run << " step " << k;
    }
  }
}

TEST(RpiOuter, ContinuousDoubleIntegrator) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  RpiOuterOptions options;
  options.epsilon = 0.1;  // fewer iterations keep the (2.15) check of the certificate small
  const SafeSetResult r = rpiOuter(problem, options);
  EXPECT_EQ(r.method, "alg2.1");
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  const double alpha = r.values.at("alpha");
  const double beta = r.values.at("beta");
  const int i = static_cast<int>(r.values.at("iterations"));
  EXPECT_LE(alpha, options.epsilon / (options.epsilon + beta));
  // Line 11's 1/(1-α), enlarged by 1e-9 so the RPI condition holds with a positive margin.
  EXPECT_NEAR(*r.scaling, (1.0 + 1e-9) / (1.0 - alpha), 1e-15);
  EXPECT_GT(r.certificate.min_margin, 0.0);
  EXPECT_EQ(r.safe_set.numGenerators(), i * problem.model.W_D().withoutZeroGenerators().numGenerators());
  EXPECT_EQ(r.return_step, 1);
  EXPECT_TRUE(r.controller.correction.empty());
  expectRobustlyInvariant(problem, r.safe_set, 3);
  std::cout << "alg2.1 CT double integrator: i = " << i << ", alpha = " << alpha << ", total "
            << r.timing.total_seconds << " s\n";
}

TEST(RpiOuter, BoxDisturbanceUsesTheExactScaling) {
  const SafeSetProblem problem = test::safeSetProblem(boxDisturbedDiscretePlant());
  const SafeSetResult r = rpiOuter(problem);
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  // Line 7 in closed form equals the (2.15) LP value for a parallelotope outer set.
  const Matrix closed_loop = problem.model.A_D + problem.model.B_D * problem.K;
  const int i = static_cast<int>(r.values.at("iterations"));
  Matrix power = problem.model.W_D().generators();
  for (int j = 0; j < i; ++j) power = closed_loop * power;
  const Zonotope wd = problem.model.W_D();
  const double lp = containedIn(Zonotope(Vector::Zero(2), power), wd).scaling;
  EXPECT_NEAR(r.values.at("alpha"), lp, 1e-7);
  expectRobustlyInvariant(problem, r.safe_set, 5);
}

TEST(RpiOuter, InvalidInputsAndFailures) {
  const SafeSetProblem base = test::safeSetProblem(test::doubleIntegratorPlant());
  SafeSetProblem p = base;
  p.K = Matrix();
  EXPECT_EQ(test::codeOf([&] { (void)rpiOuter(p); }), ErrorCode::InvalidInput);
  p.K = Matrix::Zero(1, 2);
  EXPECT_EQ(test::codeOf([&] { (void)rpiOuter(p); }), ErrorCode::InvalidInput);
  // A segment W_D (E = [1; 1]) has no interior: line 7 is undefined.
  test::PlantWithSets segment = boxDisturbedDiscretePlant();
  segment.system.E = Matrix{{1.0}, {1.0}};
  segment.disturbance = Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope();
  EXPECT_EQ(test::codeOf([&] { (void)rpiOuter(test::safeSetProblem(segment)); }),
            ErrorCode::InvalidInput);
  RpiOuterOptions options;
  options.max_iterations = 2;
  EXPECT_EQ(test::codeOf([&] { (void)rpiOuter(base, options); }), ErrorCode::NotCertified);
  // Tight input bounds: the RPI set violates U.
  p = test::safeSetProblem(boxDisturbedDiscretePlant());
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 0.01)).toPolytope();
  EXPECT_EQ(test::codeOf([&] { (void)rpiOuter(p); }), ErrorCode::NotCertified);
}

/// The DT double integrator of Section 3.6.2 (docs/numerics.md §4.3): W_D = [1; 1] [-0.1, 0.1],
/// X = [-1, 1]^2, U = [-1, 1].
SafeSetProblem discreteDoubleIntegrator() {
  SafeSetProblem p;
  p.model = discretize(test::doubleIntegratorDT(), Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope());
  p.state_constraints = Interval::symmetric(Vector::Constant(2, 1.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 1.0)).toPolytope();
  return p;
}

TEST(RciInner, DiscreteDoubleIntegrator) {
  const SafeSetProblem problem = discreteDoubleIntegrator();
  const PolytopicRciResult r = rciInner(problem);
  EXPECT_TRUE(r.certified);
  EXPECT_GT(r.iterations, 1);
  EXPECT_GT(r.volume, 0.5);
  EXPECT_LT(r.volume, 4.0);
  EXPECT_TRUE(r.safe_set.contains(Vector::Zero(2)));
  // Every vertex is in X and can be steered into S robustly; the half-spaces are irredundant.
  const std::vector<Vector> corners = vertices(r.safe_set);
  EXPECT_EQ(corners.size(), static_cast<size_t>(r.safe_set.numHalfspaces()));
  for (const Vector& v : corners) EXPECT_TRUE(problem.state_constraints.contains(v, 1e-12));
  // Random closed-loop check: from each vertex, the best input of a grid keeps the successor
  // set of W_D in S.
  const Zonotope wd = problem.model.W_D();
  for (const Vector& v : corners) {
    bool found = false;
    for (int j = 0; j <= 2000 && !found; ++j) {
      const double u = -1.0 + j * 0.001;
      const Vector next = problem.model.A_D * v + problem.model.B_D * Vector::Constant(1, u);
      found = r.safe_set.contains(next + wd.generators().col(0), 1e-6) &&
              r.safe_set.contains(next - wd.generators().col(0), 1e-6);
    }
    EXPECT_TRUE(found);
  }
  std::cout << "alg2.2 DT double integrator: " << r.iterations << " iterations, " << r.safe_set.numHalfspaces()
            << " half-spaces, area " << r.volume << ", " << r.seconds << " s\n";
}

TEST(RciInner, ScalarSystemConvergesToTheKnownMrciSet) {
  // x+ = 1.2 x + u + w, |u| <= 1, |w| <= 0.1, X = [-10, 10]: the MRCI set is [-4.5, 4.5].
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = Matrix::Constant(1, 1, 1.2);
  s.B = Matrix::Identity(1, 1);
  s.E = Matrix::Identity(1, 1);
  s.dt = 1.0;
  SafeSetProblem p;
  p.model = discretize(s, Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope());
  p.state_constraints = Interval::symmetric(Vector::Constant(1, 10.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 1.0)).toPolytope();
  const PolytopicRciResult r = rciInner(p);
  EXPECT_TRUE(r.certified);
  EXPECT_NEAR(r.volume, 9.0, 1e-7);
  EXPECT_LE(r.volume, 9.0);
}

TEST(RciInner, InvalidInputsAndEmptySets) {
  SafeSetProblem p = test::safeSetProblem(test::msdChain(2));
  EXPECT_EQ(test::codeOf([&] { (void)rciInner(p); }), ErrorCode::InvalidInput);
  p = discreteDoubleIntegrator();
  RciInnerOptions options;
  options.epsilon = 0.0;
  EXPECT_EQ(test::codeOf([&] { (void)rciInner(p, options); }), ErrorCode::InvalidInput);
  // W_D too large for U: no RCI set.
  p.model = discretize(test::doubleIntegratorDT(), Interval::symmetric(Vector::Constant(1, 0.9)).toZonotope());
  EXPECT_EQ(test::codeOf([&] { (void)rciInner(p); }), ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
