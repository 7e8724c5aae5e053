// The output-feedback terminal set (Sec. 4.3.3): Alg. 3.1 + Alg. 3.3 with E = (1 + β*) E_∞,
// certified with E, on a random plant and the quadrotor of Sec. 4.5.2 (ε = 0.1).
#include <gtest/gtest.h>

#include <iostream>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/mpc/terminal_set.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

void expectCertifiedTerminalSet(const test::OutputFeedbackPlant& p, int N, double epsilon, const char* name) {
  const Stopwatch clock;
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets errors = computeErrorSets(observer, p.initial_error, N);
  const double error_seconds = clock.seconds();
  OutputFeedbackTerminalOptions options;
  options.small.epsilon = epsilon;
  options.scaled.epsilon = epsilon;
  const OutputFeedbackTerminal terminal =
      outputFeedbackTerminalSet(p.model, p.state_constraints, p.input_constraints, p.K, errors, options);
  EXPECT_TRUE(terminal.small.certificate.holds) << terminal.small.certificate.summary;
  EXPECT_TRUE(terminal.scaled.certificate.holds) << terminal.scaled.certificate.summary;
  EXPECT_EQ(terminal.problem.estimation_error.numGenerators(), errors.bound.numGenerators());
  EXPECT_GE(*terminal.scaled.scaling, 1.0);
  // The certificate really uses E: without it the same set holds with at least the margin.
  SafeSetProblem state_feedback = terminal.problem;
  state_feedback.estimation_error = Zonotope();
  const Certificate easier = certifySafeSet(state_feedback, terminal.scaled);
  EXPECT_TRUE(easier.holds);
  EXPECT_GE(easier.min_margin, terminal.scaled.certificate.min_margin);
  std::cout << name << ": E_inf " << errors.rpi.iterations << " iterations, " << errors.invariant.numGenerators()
            << " generators, beta* = " << errors.beta << " (" << error_seconds << " s); Alg. 3.1 k_Kx = "
            << terminal.small.return_step << " (" << terminal.small.timing.total_seconds << " s), Alg. 3.3 scaling "
            << *terminal.scaled.scaling << " (" << terminal.scaled.timing.total_seconds << " s)\n";
}

TEST(OutputFeedbackTerminalSet, RandomPlantIsCertified) {
  expectCertifiedTerminalSet(test::randomDetectablePlant(3), 5, 0.01, "random plant");
}

TEST(OutputFeedbackTerminalSet, ReducedErrorEnclosesTheBound) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(3);
  const ErrorSets errors = computeErrorSets(LuenbergerObserver(p.model, p.output), p.initial_error, 5);
  OutputFeedbackTerminalOptions options;
  options.error_order = 1.0;
  const OutputFeedbackTerminal terminal =
      outputFeedbackTerminalSet(p.model, p.state_constraints, p.input_constraints, p.K, errors, options);
  EXPECT_EQ(terminal.problem.estimation_error.numGenerators(), 3);
  ContainmentOptions check;
  check.minimize_scaling = false;
  EXPECT_TRUE(containedIn(errors.bound, terminal.problem.estimation_error, check).contained);
  EXPECT_TRUE(terminal.scaled.certificate.holds);
  options.error_order = -1.0;
  EXPECT_THROW((void)outputFeedbackTerminalSet(p.model, p.state_constraints, p.input_constraints, p.K, errors, options),
               Error);
}

// Large: (3.22) into the Alg. 3.3 set (Sec. 4.5.1's method on a small plant): a certified set of
// estimates with a correction sequence, handing over to the Alg. 3.3 set.
TEST(OutputFeedbackTerminalSet, LargeSetOfEstimatesIsCertified) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(3);
  const ErrorSets errors = computeErrorSets(LuenbergerObserver(p.model, p.output), p.initial_error, 5);
  OutputFeedbackTerminalOptions options;
  options.method = TerminalSetMethod::Large;
  options.large.steps = 4;
  options.large.cost = VolumeCost::GeometricMean;
  const OutputFeedbackTerminal terminal =
      outputFeedbackTerminalSet(p.model, p.state_constraints, p.input_constraints, p.K, errors, options);
  ASSERT_TRUE(terminal.large.has_value());
  const SafeSetResult& large = *terminal.large;
  EXPECT_EQ(&terminal.set(), &*terminal.large);
  EXPECT_EQ(large.method, "cop3.22");
  EXPECT_EQ(large.safe_set_of, InitialSetOf::Estimates);
  EXPECT_TRUE(large.certificate.holds) << large.certificate.summary;
  EXPECT_EQ(large.controller.correction.size(), 4U);
  // G_fixed = reduce(S*, 2) (scaled) and the columns of −box(E) at scale 1 (Sec. 4.3.3 point 2).
  const Zonotope box = reduce(terminal.problem.estimation_error, 1.0, ReductionMethod::Box).withoutZeroGenerators();
  EXPECT_EQ(large.safe_set.numGenerators(),
            reduce(terminal.scaled.safe_set, 2.0, ReductionMethod::Pca).numGenerators() + box.numGenerators());
  EXPECT_TRUE(large.safe_set.generators().rightCols(box.numGenerators()).isApprox(-box.generators(), 1e-12));
  EXPECT_TRUE(certifySafeSet(terminal.problem, large).holds);
  options.generator_order = 0.5;
  EXPECT_EQ(test::codeOf([&] {
              (void)outputFeedbackTerminalSet(p.model, p.state_constraints, p.input_constraints, p.K, errors, options);
            }),
            ErrorCode::InvalidInput);
}

TEST(OutputFeedbackTerminalSet, QuadrotorIsCertified) {
  expectCertifiedTerminalSet(test::quadrotor(), 20, 0.1, "quadrotor");
}

}  // namespace
}  // namespace safeset
