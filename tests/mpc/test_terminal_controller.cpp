// Mode 2 of Alg. 4.1 (lines 14–16) for both terminal sets: u = K x̂ for the Alg. 3.3 set; for the
// (3.22) set of estimates λ of x̂(t_k*) once (the minimum-norm fit), the correction sequence on
// x̂, then u = K x̂; and the
// true DT plant from x = x̂ + e with e drawn in E at every step stays in X × U.
#include "safeset/mpc/terminal_controller.hpp"

#include <gtest/gtest.h>

#include <random>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/terminal_set.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

struct Case {
  test::OutputFeedbackPlant plant;
  OutputFeedbackTerminal terminal;
};

const Case& largeCase() {
  static const Case c = [] {
    Case out;
    out.plant = test::randomDetectablePlant(3);
    const ErrorSets errors =
        computeErrorSets(LuenbergerObserver(out.plant.model, out.plant.output), out.plant.initial_error, 5);
    OutputFeedbackTerminalOptions options;
    options.method = TerminalSetMethod::Large;
    options.large.steps = 4;
    out.terminal = outputFeedbackTerminalSet(out.plant.model, out.plant.state_constraints,
                                             out.plant.input_constraints, out.plant.K, errors, options);
    return out;
  }();
  return c;
}

TEST(TerminalModeController, SetOfStatesIsPlainStateFeedback) {
  const Case& c = largeCase();
  TerminalModeController mode2(c.plant.model, c.terminal.scaled);
  const Vector xhat = Vector::Constant(3, 123.0);  // u = K x̂ needs no parameters
  mode2.start(xhat);
  EXPECT_TRUE(mode2.input(xhat).isApprox(c.plant.K * xhat));
}

TEST(TerminalModeController, SetOfEstimatesRunsTheCorrectionsOnTheEstimate) {
  const Case& c = largeCase();
  const SafeSetResult& large = *c.terminal.large;
  const Zonotope& E = c.terminal.problem.estimation_error;
  const SampledModel& m = c.plant.model;
  const Zonotope w = m.W_D();
  const int L = static_cast<int>(large.controller.correction.size());
  std::mt19937 rng(4);
  for (int run = 0; run < 40; ++run) {
    const bool extreme = run % 2 == 0;
    Vector xhat = test::randomPoint(large.safe_set, rng, extreme);
    Vector x = xhat + test::randomPoint(E, rng, extreme);
    TerminalModeController mode2(m, large);
    mode2.start(xhat);
    for (int k = 0; k < 3 * L; ++k) {
      const Vector u = mode2.input(xhat);
      if (k >= L) {
        EXPECT_TRUE(u.isApprox(large.controller.K * xhat, 1e-12));
      }
      ASSERT_TRUE(c.plant.input_constraints.contains(u, 1e-9)) << run << " " << k;
      x = m.A_D * x + m.B_D * u + test::randomPoint(w, rng, extreme);
      ASSERT_TRUE(c.plant.state_constraints.contains(x, 1e-9)) << run << " " << k;
      if (k + 1 == L) {
        ASSERT_TRUE(containsPoint(c.terminal.scaled.safe_set, x)) << run;
      }
      xhat = x - test::randomPoint(E, rng, extreme);
    }
  }
  // At the centre the fit is λ = 0: the input is K x̂ + c_u(t_0).
  TerminalModeController centre(m, large);
  centre.start(large.safe_set.center());
  EXPECT_TRUE(centre.input(large.safe_set.center())
                  .isApprox(large.controller.K * large.safe_set.center() + large.controller.correction[0].center(),
                            1e-9));
}

TEST(TerminalModeController, LineFourteenTakesTheMinimumNormParameters) {
  // x̂ = c + G λ0 with |λ0| <= 0.3: the fit of start() is the minimum-norm λ = G⁺ (x̂ − c)
  // (inside the box), so the first input is K x̂ + c_u(t_0) + G_u(t_0) G⁺ (x̂ − c).
  const Case& c = largeCase();
  const SafeSetResult& large = *c.terminal.large;
  const Zonotope& z = large.safe_set;
  const Matrix pseudo = z.generators().completeOrthogonalDecomposition().pseudoInverse();
  std::mt19937 rng(9);
  for (int run = 0; run < 10; ++run) {
    const Vector lambda0 = 0.3 * test::randomPoint(Zonotope(Vector::Zero(z.numGenerators()),
                                                              Matrix::Identity(z.numGenerators(), z.numGenerators())),
                                                     rng, false);
    const Vector xhat = z.center() + z.generators() * lambda0;
    const Vector lambda = pseudo * (xhat - z.center());
    ASSERT_LE(lambda.lpNorm<Eigen::Infinity>(), 1.0);
    TerminalModeController mode2(c.plant.model, large);
    mode2.start(xhat);
    const Zonotope& first = large.controller.correction[0];
    const Vector expected = large.controller.K * xhat + first.center() + first.generators() * lambda;
    EXPECT_LE((mode2.input(xhat) - expected).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + expected.lpNorm<Eigen::Infinity>()))
        << "run " << run;
  }
}

TEST(TerminalModeController, EstimateOutsideTheSetAndBadInput) {
  const Case& c = largeCase();
  const SafeSetResult& large = *c.terminal.large;
  TerminalModeController mode2(c.plant.model, large);
  EXPECT_EQ(test::codeOf([&] { (void)mode2.input(large.safe_set.center()); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { mode2.start(Vector::Constant(3, 1e3)); }), ErrorCode::NotCertified);
  SafeSetResult states = large;
  states.safe_set_of = InitialSetOf::States;
  EXPECT_EQ(test::codeOf([&] { (void)TerminalModeController(c.plant.model, states); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
