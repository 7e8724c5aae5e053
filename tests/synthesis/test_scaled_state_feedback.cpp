#include "safeset/synthesis/scaled_state_feedback.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "safeset/core/error.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"
#include "synthesis/msd_chain.hpp"
#include "synthesis/msd_safe_sets.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

struct ScalingCase {
  int N;
  double min_I;  ///< docs/numerics.md §4.5 (Table 3.5: 1.826 and 1.420)
};

class SafeSetScalingMsd : public ::testing::TestWithParam<ScalingCase> {};

// Table 3.5 at eps = 1e-2 with the PCA order-1 S_Kx of Alg. 3.1.
TEST_P(SafeSetScalingMsd, ReproducesTable35) {
  const ScalingCase c = GetParam();
  const SafeSetProblem& problem = test::msdChainProblem(c.N);
  const SafeSetResult& small = test::msdSmallSafeSet(c.N, 1e-2);
  ASSERT_EQ(small.return_step, 60);
  ASSERT_EQ(small.notes.at("reduction"), "pca");
  ASSERT_EQ(small.values.at("order"), 1.0);
  ScaledStateFeedbackOptions options;
  options.epsilon = 1e-2;
  const SafeSetResult large = scaledStateFeedback(problem, small, options);
  ASSERT_TRUE(large.scaling.has_value());
  EXPECT_NEAR(*large.scaling, c.min_I, 0.01);
  EXPECT_EQ(large.cost, *large.scaling);
  EXPECT_EQ(large.method, "alg3.3");
  EXPECT_EQ(large.return_step, small.return_step);
  EXPECT_TRUE(large.certificate.holds) << large.certificate.summary;
  EXPECT_TRUE(large.safe_set.generators().isApprox(*large.scaling * small.safe_set.generators()));
  EXPECT_GE(large.values.at("alpha_upper"), *large.scaling);
  EXPECT_GT(large.values.at("bisections"), 0.0);
  if (c.N == 2) {
    // min(I) + 2.5 eps is beyond the interval: the conditions fail there (the certificate says so).
    SafeSetResult too_large = large;
    too_large.safe_set = Zonotope(small.safe_set.center(), (*large.scaling + 2.5 * options.epsilon) *
                                                                small.safe_set.generators());
    EXPECT_FALSE(certifySafeSet(problem, too_large).holds);
  }
  std::cout << "N=" << c.N << " min(I)=" << *large.scaling << " alpha_upper=" << large.values.at("alpha_upper")
            << " total " << large.timing.total_seconds << " s (certify " << large.timing.certify_seconds << " s)\n";
}

INSTANTIATE_TEST_SUITE_P(Table35, SafeSetScalingMsd,
                         ::testing::Values(ScalingCase{2, 1.823}, ScalingCase{3, 1.425}));

const SafeSetProblem& doubleIntegrator() {
  static const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  return problem;
}

TEST(SafeSetScaling, DoubleIntegratorGrowsAndStaysSafe) {
  const SafeSetProblem& problem = doubleIntegrator();
  const SafeSetResult small = smallStateFeedback(problem);
  const SafeSetResult large = scaledStateFeedback(problem, small);
  EXPECT_TRUE(large.certificate.holds) << large.certificate.summary;
  EXPECT_GT(*large.scaling, 1.0);
  // Monte-Carlo of the plant from vertices of the scaled set.
  const test::PlantWithSets plant = test::doubleIntegratorPlant();
  std::mt19937_64 rng(3);
  std::bernoulli_distribution coin(0.5);
  for (int run = 0; run < 20; ++run) {
    Vector lambda(large.safe_set.numGenerators());
    for (Index j = 0; j < lambda.size(); ++j) lambda(j) = coin(rng) ? 1.0 : -1.0;
    SimulationOptions sim;
    sim.steps = 2 * large.return_step;
    sim.disturbance = DisturbanceProfile::BangBang;
    sim.seed = 7 + static_cast<std::uint64_t>(run);
    const Trajectory t =
        simulateStateFeedback(plant.system, plant.disturbance, large.safe_set.pointAt(lambda), problem.K, sim);
    for (const Vector& x : t.substates)
      ASSERT_TRUE(((problem.state_constraints.H() * x - problem.state_constraints.h()).array() <= 1e-12).all());
    for (const Vector& u : t.inputs)
      ASSERT_TRUE(((problem.input_constraints.H() * u - problem.input_constraints.h()).array() <= 1e-12).all());
    ASSERT_TRUE(containsPoint(large.safe_set, t.states[static_cast<size_t>(large.return_step)]));
  }
}

TEST(SafeSetScaling, OutputFeedbackIsCertified) {
  SafeSetProblem problem = doubleIntegrator();
  problem.estimation_error = Interval::symmetric(Vector::Constant(2, 0.02)).toZonotope();
  const SafeSetResult small = smallStateFeedback(problem);
  const SafeSetResult large = scaledStateFeedback(problem, small);
  EXPECT_TRUE(large.certificate.holds) << large.certificate.summary;
  EXPECT_GE(*large.scaling, 1.0);
  // The estimation error uses part of X × U: the state-feedback set, certified for this
  // problem, has a smaller margin than for its own.
  const SafeSetResult state_feedback = scaledStateFeedback(doubleIntegrator(), smallStateFeedback(doubleIntegrator()));
  EXPECT_LT(certifySafeSet(problem, state_feedback).min_margin, state_feedback.certificate.min_margin);
}

TEST(SafeSetScaling, InvalidInputs) {
  const SafeSetProblem& problem = doubleIntegrator();
  const SafeSetResult small = smallStateFeedback(problem);
  SafeSetResult with_correction = small;
  with_correction.controller.correction.push_back(Zonotope(Vector::Zero(1), Matrix::Zero(1, 2)));
  EXPECT_EQ(test::codeOf([&] { (void)scaledStateFeedback(problem, with_correction); }), ErrorCode::InvalidInput);
  SafeSetResult no_return = small;
  no_return.return_step = 0;
  EXPECT_EQ(test::codeOf([&] { (void)scaledStateFeedback(problem, no_return); }), ErrorCode::InvalidInput);
  SafeSetResult outside = small;
  outside.safe_set = Zonotope(small.safe_set.center(), 10.0 * small.safe_set.generators());
  EXPECT_EQ(test::codeOf([&] { (void)scaledStateFeedback(problem, outside); }), ErrorCode::InvalidInput);
  ScaledStateFeedbackOptions options;
  options.epsilon = -1.0;
  EXPECT_EQ(test::codeOf([&] { (void)scaledStateFeedback(problem, small, options); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
