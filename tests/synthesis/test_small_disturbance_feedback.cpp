#include "safeset/synthesis/small_disturbance_feedback.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "disturbance_feedback_runner.hpp"
#include "msd_chain.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/synthesis/small_rci.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

void print(const char* what, const SafeSetResult& r) {
  std::cout << what << ": s_X = " << r.cost << ", iterations " << r.values.at("iterations") << ", generators "
            << r.safe_set.numGenerators() << ", programs " << r.solver.programs << ", " << r.timing.total_seconds
            << " s (solve " << r.timing.solve_seconds << " s, certify " << r.timing.certify_seconds
            << " s), last LP " << r.solver.last.num_variables << " vars / " << r.solver.last.num_constraints
            << " rows / " << r.solver.last.num_nonzeros << " nnz\n";
}

void expectShape(const SafeSetResult& r, int steps, Index generators) {
  EXPECT_EQ(r.method, "alg3.2");
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_EQ(r.return_step, steps);
  EXPECT_EQ(r.controller.kind, ControllerKind::DisturbanceFeedback);
  EXPECT_EQ(r.controller.after, AfterSequence::Restart);
  EXPECT_EQ(static_cast<int>(r.controller.correction.size()), steps);
  EXPECT_LE(r.safe_set.numGenerators(), generators);
  EXPECT_GT(r.cost, 0.0);
  EXPECT_LT(r.cost, 1.0);
}

SmallDisturbanceFeedbackOptions originOptions(int steps) {
  SmallDisturbanceFeedbackOptions o;
  o.steps = steps;
  o.order = 1;
  o.scaling_point = Vector::Zero(2);
  return o;
}

SmallRciOptions rciOriginOptions() {
  SmallRciOptions o;
  o.scaling_point = Vector::Zero(2);
  return o;
}

// Section 3.6.1 (Fig. 3.4): k_x0 = 1 (an RCI set) and k_x0 = 5 with order 1.
TEST(DisturbanceFeedbackSafeSet, DoubleIntegratorIsCertifiedAndSafeInSimulation) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  for (int steps : {1, 5}) {
    const SmallDisturbanceFeedbackOptions o = originOptions(steps);
    const SafeSetResult r = smallDisturbanceFeedback(problem, o);
    print(steps == 1 ? "alg3.2 double integrator k_x0 = 1" : "alg3.2 double integrator k_x0 = 5", r);
    expectShape(r, steps, 2);
    EXPECT_TRUE(isContained(r.safe_set, problem.state_constraints.scaled(r.cost * (1.0 + 1e-6), Vector::Zero(2)), 1e-9));
    const test::MonteCarloCount mc = test::runDisturbanceFeedback(problem, r, 3, 100, DisturbanceProfile::BangBang);
    EXPECT_EQ(mc.state_violations, 0);
    EXPECT_EQ(mc.input_violations, 0);
    EXPECT_EQ(mc.missed_returns, 0);
    EXPECT_EQ(mc.restarts, 3 * ((100 + steps - 1) / steps));
  }
}

// Section 3.6.1: with k_x0 = 1, Alg. 3.2 finds for o > 1 the RCI set of (3.15) (8 generators)
// with only 4 generators.
TEST(DisturbanceFeedbackSafeSet, DoubleIntegratorOrderTwoMatchesTheRciSet) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  SmallDisturbanceFeedbackOptions o = originOptions(1);
  o.order = 2;
  const SafeSetResult r = smallDisturbanceFeedback(problem, o);
  const SafeSetResult reference = smallRci(problem, rciOriginOptions());
  print("alg3.2 double integrator k_x0 = 1, o = 2", r);
  expectShape(r, 1, 4);
  EXPECT_NEAR(r.cost, reference.cost, 1e-4);
  EXPECT_LT(r.safe_set.numGenerators(), reference.safe_set.numGenerators());
}

// Table 3.4: MSD chain N = 2, k_x0 = 3, o = 1; the dissertation reports s_X* = 0.053.
TEST(DisturbanceFeedbackSafeSet, MassSpringDamperChainTwo) {
  const SafeSetProblem problem = test::safeSetProblem(test::msdChain(2));
  SmallDisturbanceFeedbackOptions o;
  o.steps = 3;
  o.order = 1;
  const SafeSetResult r = smallDisturbanceFeedback(problem, o);
  print("alg3.2 MSD N = 2 k_x0 = 3 o = 1", r);
  expectShape(r, 3, 4);
  EXPECT_LT(r.cost, 0.2);
  const test::MonteCarloCount mc = test::runDisturbanceFeedback(problem, r, 2, 60, DisturbanceProfile::RandomUniform);
  EXPECT_EQ(mc.state_violations, 0);
  EXPECT_EQ(mc.input_violations, 0);
  EXPECT_EQ(mc.missed_returns, 0);
}

// Clp's barrier without crossover returned an answer for (3.16) here that failed safeset's
// dual/gap acceptance test; the simplex fallback must still produce the certified set. Since
// addContainmentRows drops negligible box coefficients, Clp's own retry may already repair
// the barrier answer ("clp-barrier-nocross+dual"), so either path is accepted.
TEST(DisturbanceFeedbackSafeSet, RecoversFromAnLpNumericalFailure) {
  const SafeSetProblem problem = test::safeSetProblem(test::msdChain(2));
  SmallDisturbanceFeedbackOptions o;
  o.steps = 3;
  o.lp.crossover = false;  // Automatic: barrier for (3.16) (> 5k nonzeros)
  const SafeSetResult r = smallDisturbanceFeedback(problem, o);
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_LT(r.cost, 0.2);
  const std::string& solver = r.solver.last.solver;
  EXPECT_TRUE(solver.rfind("clp-barrier", 0) == std::string::npos || solver.find('+') != std::string::npos)
      << solver;  // a simplex fallback, or Clp's retry after the rejected barrier answer
}

TEST(DisturbanceFeedbackSafeSet, RejectsInvalidOptions) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  SmallDisturbanceFeedbackOptions o;
  o.steps = 0;
  EXPECT_EQ(test::codeOf([&] { (void)smallDisturbanceFeedback(problem, o); }), ErrorCode::InvalidInput);
  o.steps = 1;
  o.order = 0;
  EXPECT_EQ(test::codeOf([&] { (void)smallDisturbanceFeedback(problem, o); }), ErrorCode::InvalidInput);
  o.order = 1;
  o.scaling_point = Vector::Constant(2, 3.0);
  EXPECT_EQ(test::codeOf([&] { (void)smallDisturbanceFeedback(problem, o); }), ErrorCode::InvalidInput);
}

// U = [-0.01, 0.01] cannot reject W = [-0.1, 0.1]^2 around the origin.
TEST(DisturbanceFeedbackSafeSet, TooSmallInputSetIsInfeasible) {
  SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  problem.input_constraints = HPolytope(Matrix{{1.0}, {-1.0}}, Vector{{0.01}, {0.01}});
  SmallDisturbanceFeedbackOptions o;
  o.max_iterations = 2;
  EXPECT_EQ(test::codeOf([&] { (void)smallDisturbanceFeedback(problem, o); }), ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
