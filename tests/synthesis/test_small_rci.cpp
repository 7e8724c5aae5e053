#include "safeset/synthesis/small_rci.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "disturbance_feedback_runner.hpp"
#include "msd_chain.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

SmallRciOptions originOptions() {
  SmallRciOptions o;
  o.scaling_point = Vector::Zero(2);
  return o;
}

// Section 3.6.1: the dissertation needs gen >= 8 (with its W~). Ours reduces Π_x W~ to a box
// (disturbance_order 1), so the minimum may differ; the search must return the smallest
// feasible count (m - 1 infeasible) and a certified RCI set.
TEST(SmallRciSet, DoubleIntegratorSearchFindsTheSmallestCertifiedCount) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  const SafeSetResult r = smallRci(problem, originOptions());
  const Index m = static_cast<Index>(r.values.at("generators"));
  std::cout << "cop3.15 double integrator: min gen = " << m << ", s_X = " << r.cost << ", programs "
            << r.solver.programs << ", " << r.timing.total_seconds << " s (solve " << r.timing.solve_seconds
            << " s), last LP " << r.solver.last.num_variables << " vars / " << r.solver.last.num_constraints
            << " rows\n";
  EXPECT_EQ(r.method, "cop3.15");
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_EQ(r.safe_set.numGenerators(), m);
  EXPECT_EQ(r.return_step, 1);
  EXPECT_EQ(r.controller.kind, ControllerKind::DisturbanceFeedback);
  EXPECT_EQ(r.controller.after, AfterSequence::Restart);
  ASSERT_EQ(r.controller.correction.size(), 1u);
  EXPECT_GT(r.cost, 0.0);
  EXPECT_LT(r.cost, 1.0);
  EXPECT_TRUE(isContained(r.safe_set, problem.state_constraints.scaled(r.cost * (1.0 + 1e-6), Vector::Zero(2)), 1e-9));

  SmallRciOptions fewer = originOptions();
  fewer.generators = m - 1;
  EXPECT_EQ(test::codeOf([&] { (void)smallRci(problem, fewer); }), ErrorCode::Infeasible);

  // Prop. 3.10: the cost does not increase with more generators.
  SmallRciOptions more = originOptions();
  more.generators = m + 4;
  const SafeSetResult r_more = smallRci(problem, more);
  EXPECT_TRUE(r_more.certificate.holds);
  EXPECT_LE(r_more.cost, r.cost + 1e-6);
  std::cout << "cop3.15 double integrator: gen = " << m + 4 << ": s_X = " << r_more.cost << "\n";

  const test::MonteCarloCount mc = test::runDisturbanceFeedback(problem, r, 3, 100, DisturbanceProfile::BangBang);
  EXPECT_EQ(mc.state_violations, 0);
  EXPECT_EQ(mc.input_violations, 0);
  EXPECT_EQ(mc.missed_returns, 0);
  EXPECT_EQ(mc.restarts, 300);
}

// Table 3.3, N = 2: min gen 16, s_X* = 0.130 at gen 100. With Π_x W~ reduced to order 2 (8
// generators) the search also ends at 16 here; order 1 (4 generators) needs only 8.
TEST(SmallRciSet, MassSpringDamperChainTwo) {
  const SafeSetProblem problem = test::safeSetProblem(test::msdChain(2));
  SmallRciOptions o;
  o.disturbance_order = 2;
  const SafeSetResult r = smallRci(problem, o);
  const Index m = static_cast<Index>(r.values.at("generators"));
  std::cout << "cop3.15 MSD N = 2, Π_x W~ order 2: min gen = " << m << ", s_X = " << r.cost << ", "
            << r.timing.total_seconds << " s, last LP " << r.solver.last.num_variables << " vars / "
            << r.solver.last.num_constraints << " rows\n";
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_GE(m, 8);
  EXPECT_LE(m, 24);
  EXPECT_GT(r.cost, 0.1);
  EXPECT_LT(r.cost, 0.2);
  const test::MonteCarloCount mc = test::runDisturbanceFeedback(problem, r, 2, 50, DisturbanceProfile::RandomUniform);
  EXPECT_EQ(mc.state_violations, 0);
  EXPECT_EQ(mc.input_violations, 0);
  EXPECT_EQ(mc.missed_returns, 0);
}

TEST(SmallRciSet, RejectsInvalidOptions) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  SmallRciOptions outside = originOptions();
  outside.scaling_point = Vector::Constant(2, 2.0);
  EXPECT_EQ(test::codeOf([&] { (void)smallRci(problem, outside); }), ErrorCode::InvalidInput);
  SmallRciOptions bad_range = originOptions();
  bad_range.min_generators = 5;
  bad_range.max_generators = 4;
  EXPECT_EQ(test::codeOf([&] { (void)smallRci(problem, bad_range); }), ErrorCode::InvalidInput);
}

TEST(SmallRciSet, TooFewGeneratorsAllowedIsInfeasible) {
  const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  SmallRciOptions o = originOptions();
  o.max_generators = 3;
  EXPECT_EQ(test::codeOf([&] { (void)smallRci(problem, o); }), ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
