// designMpc: the collected offline design on a small random plant, and the errors it throws
// for the bad inputs of issue 13 (undetectable pair, noise or error set without 0, unstable L,
// infeasible pieces).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/mpc/mpc_design.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;
using test::invalidInputMessage;

MpcProblem randomProblem() {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(3);
  MpcProblem problem;
  problem.model = p.model;
  problem.output = p.output;
  problem.initial_error = p.initial_error;
  problem.state_constraints = p.state_constraints;
  problem.input_constraints = p.input_constraints;
  problem.K = p.K;
  problem.horizon = 4;
  return problem;
}

TEST(MpcDesign, CollectsTheOfflineDesign) {
  const MpcProblem problem = randomProblem();
  const MpcDesign d = designMpc(problem);
  EXPECT_EQ(d.horizon, 4);
  EXPECT_EQ(d.errors.horizon(), 4);
  EXPECT_TRUE(d.terminal.scaled.certificate.holds);
  EXPECT_EQ(d.maps.numParameters(), 3 + 4 * 1);
  EXPECT_EQ(d.constraints.upper.size(), 5u);
  EXPECT_EQ(d.terminal_constraint.gamma_bound.size(), 5u);
  ASSERT_EQ(d.radii.size(), 5u);
  EXPECT_EQ(d.radii[0].radius.size(), 5u);
  EXPECT_LT(d.observer().spectralRadius(), 1.0);
  // The zero plan from x̂ = 0 satisfies every tightened row (the sets contain the origin).
  for (int k = 0; k <= 4; ++k)
    for (int i = 0; i < 4; ++i) EXPECT_LE(d.constraints.violation(k, i, Vector::Zero(7)), 0.0);
  // A user gain is taken as given.
  MpcProblem with_gain = problem;
  with_gain.L = d.L;
  EXPECT_TRUE(designMpc(with_gain).L == d.L);
}

TEST(MpcDesign, QuadrotorDesign) {
  // Sec. 4.5.2: N = 20, ε = 0.1 for Alg. 3.1 and 3.3; the uncontrollable tubes are reduced to
  // 5 n_x generators per step (sound) to keep the Γ* LPs small.
  const test::OutputFeedbackPlant p = test::quadrotor();
  MpcProblem problem;
  problem.model = p.model;
  problem.output = p.output;
  problem.initial_error = p.initial_error;
  problem.state_constraints = p.state_constraints;
  problem.input_constraints = p.input_constraints;
  problem.K = p.K;
  problem.horizon = 20;
  MpcDesignOptions options;
  options.terminal.small.epsilon = 0.1;
  options.terminal.scaled.epsilon = 0.1;
  options.reach.max_generators = 60;
  const Stopwatch clock;
  const MpcDesign d = designMpc(problem, options);
  std::cout << "quadrotor design: " << clock.seconds() << " s, Z* with " << d.terminal.scaled.safe_set.numGenerators()
            << " generators, max ||Gamma*||_inf " << *std::max_element(d.terminal_constraint.gamma_norm.begin(),
                                                                     d.terminal_constraint.gamma_norm.end())
            << "\n";
  EXPECT_TRUE(d.terminal.scaled.certificate.holds);
  for (int k = 0; k <= 20; ++k) EXPECT_LE(d.terminal_constraint.gamma_norm[static_cast<size_t>(k)], 1.0);
}

TEST(MpcDesign, BadInputIsRejected) {
  const MpcProblem base = randomProblem();
  {
    MpcProblem p = base;
    p.output.C_D = Matrix::Zero(1, 3);  // nothing observed, ρ(A) = 1.1
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("not detectable"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.output.V_D = p.output.V_D + Vector::Constant(1, 0.02);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("V_D"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.initial_error = p.initial_error + Vector::Constant(3, 0.2);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("E(t_0)"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.L = Matrix::Zero(3, 1);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("not Schur"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.horizon = 0;
    EXPECT_EQ(codeOf([&] { (void)designMpc(p); }), ErrorCode::InvalidInput);
  }
  {
    // E(t_0) larger than X: the uncontrollable part of start index 0 leaves nothing of X
    // (a long horizon lets E(t_N) decay, so that the terminal set exists).
    MpcProblem p = base;
    p.horizon = 30;
    p.initial_error = Interval::symmetric(Vector::Constant(3, 6.0)).toZonotope();
    try {
      (void)designMpc(p);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Infeasible) << e.what();
    }
  }
}

}  // namespace
}  // namespace safeset
