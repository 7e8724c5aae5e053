// simulateMpcRun: what a run records, its determinism, and its bad options.
#include <gtest/gtest.h>

#include "designs.hpp"
#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/mpc_simulation.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

TEST(MpcSimulation, RecordsAndIsDeterministic) {
  const MpcDesign d = designMpc(test::problemOf(test::randomDetectablePlant(3), 6));
  MpcController controller(d);
  MpcRunOptions o;
  o.steps = 12;
  o.record = true;
  o.seed = 5;
  const Vector x0 = 0.5 * d.terminal.scaled.safe_set.center();
  const MpcRunResult a = simulateMpcRun(controller, x0, o);
  const MpcRunResult b = simulateMpcRun(controller, x0, o);
  ASSERT_EQ(a.steps.size(), 12u);
  ASSERT_EQ(a.estimates.size(), 12u);
  ASSERT_EQ(a.trajectory.states.size(), 13u);
  EXPECT_EQ(a.violations(), 0);
  for (size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].k, static_cast<int>(k));
    EXPECT_TRUE(a.steps[k].input == a.trajectory.inputs[k]);
    EXPECT_TRUE(a.steps[k].input == b.steps[k].input);
    EXPECT_TRUE(a.estimates[k] == a.steps[k].estimate);
  }
  EXPECT_EQ(a.steps[0].source, MpcPlanSource::Initial);
  int total = 0;
  for (const int n : a.sources) total += n;
  EXPECT_EQ(total, 12);
  // The initial plan's reachable sets (Fig. 4.4): N + 1 boxes; x(t_0) and x(t_1) (the input of
  // t_0 is the initial plan's) lie in the first two.
  ASSERT_EQ(a.initial_plan.sets.size(), static_cast<size_t>(d.horizon + 1));
  ASSERT_EQ(a.initial_plan.nominal.size(), static_cast<size_t>(d.horizon + 1));
  EXPECT_TRUE(a.initial_plan.sets[0].contains(a.trajectory.states[0], 1e-9));
  EXPECT_TRUE(a.initial_plan.sets[1].contains(a.trajectory.states[1], 1e-9));
  EXPECT_TRUE(a.initial_plan.sets[1].contains(a.initial_plan.nominal[1] + d.radii.front().center[1], 1e-12));
  controller.reset(a.estimates[0]);
  (void)controller.step(d.output.C_D * a.estimates[0]);
  EXPECT_EQ(codeOf([&] { (void)initialPlanReach(controller); }), ErrorCode::InvalidInput);  // not at t_0
}

TEST(MpcSimulation, GivenInitialEstimate) {
  const MpcDesign d = designMpc(test::problemOf(test::randomDetectablePlant(3), 6));
  MpcController controller(d);
  MpcRunOptions o;
  o.steps = 4;
  o.record = true;
  const Vector x0 = 0.5 * d.terminal.scaled.safe_set.center();
  o.initial_estimate = x0 + 0.5 * d.errors.at(0).generators().col(0);
  const MpcRunResult r = simulateMpcRun(controller, x0, o);
  ASSERT_EQ(r.estimates.size(), 4u);
  EXPECT_TRUE(r.estimates[0] == o.initial_estimate);
  EXPECT_EQ(r.violations(), 0);
  o.initial_estimate = Vector::Zero(2);
  EXPECT_EQ(codeOf([&] { (void)simulateMpcRun(controller, x0, o); }), ErrorCode::InvalidInput);
}

TEST(MpcSimulation, BadOptions) {
  const MpcDesign d = designMpc(test::problemOf(test::randomDetectablePlant(3), 4));
  MpcController controller(d);
  MpcRunOptions o;
  o.steps = 0;
  EXPECT_EQ(codeOf([&] { (void)simulateMpcRun(controller, Vector::Zero(3), o); }), ErrorCode::InvalidInput);
  o.steps = 3;
  o.profile = DisturbanceProfile::Constant;
  EXPECT_EQ(codeOf([&] { (void)simulateMpcRun(controller, Vector::Zero(3), o); }), ErrorCode::InvalidInput);
  o.profile = DisturbanceProfile::RandomUniform;
  EXPECT_EQ(codeOf([&] { (void)simulateMpcRun(controller, Vector::Zero(2), o); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
