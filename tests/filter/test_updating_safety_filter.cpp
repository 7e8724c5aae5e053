// Alg. 5.1 with the online box updates of Sec. 5.4.4 (updating_safety_filter.hpp) on the 2-D
// mass-spring-damper of Sec. 5.5.1. The model is the true (A, B) with Ŵ_D = [-0.01, 0.01]^2,
// but the true disturbance is uniform in [-kTrueW, kTrueW]^2, larger than the model's: the
// training data "did not show" it, so non-conformant samples arrive and updates fire.
#include "safeset/filter/updating_safety_filter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "msd_filter_model.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

constexpr double kTrueW = 0.013;

UpdateOptions updateOptions(UpdateClock clock = UpdateClock::Fixed, int periods = 1) {
  UpdateOptions options;
  options.clock = clock;
  options.periods = periods;
  options.design = test::msdDesignOptions();
  return options;
}

struct LoopRun {
  int state_violations = 0;
  int input_violations = 0;
  UpdatingFilterCounts counts;
  std::vector<UpdateRecord> updates;
  std::vector<Vector> inputs;
};

// Closed loop of the true plant under bang-bang desired inputs ũ = ±2.5.
LoopRun closedLoop(unsigned seed, int steps, const UpdateOptions& options) {
  const FilterModel& model = test::msdInitialModel();
  const HPolytope& X = model.problem.state_constraints;
  const HPolytope& U = model.problem.input_constraints;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  UpdatingSafetyFilter filter(model, options);
  filter.reset(Vector::Zero(1));
  LoopRun run;
  Vector x = Vector::Zero(2);
  for (int k = 0; k < steps; ++k) {
    const Vector desired = Vector::Constant(1, std::bernoulli_distribution(0.5)(rng) ? 2.5 : -2.5);
    const UpdatingFilterStep s = filter.step(x, desired);
    run.inputs.push_back(s.input);
    if (!U.contains(s.input, 1e-9)) ++run.input_violations;
    x = test::msdPlantA() * x + test::msdPlantB() * s.input + Vector{{kTrueW * unit(rng), kTrueW * unit(rng)}};
    if (!X.contains(x, 1e-9)) ++run.state_violations;
  }
  run.counts = filter.counts();
  run.updates = filter.updates();
  return run;
}

TEST(UpdatingSafetyFilter, UpdatesFireAndNoConstraintIsViolated) {
  int updates = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const LoopRun run = closedLoop(seed, 120, updateOptions());
    EXPECT_EQ(run.state_violations, 0) << "seed " << seed;
    EXPECT_EQ(run.input_violations, 0) << "seed " << seed;
    EXPECT_GT(run.counts.conformance_violations, 0);
    EXPECT_EQ(run.counts.failed_updates, 0);
    EXPECT_GT(run.counts.interventions, 0);
    EXPECT_EQ(run.counts.steps, 120);
    updates += run.counts.updates;
    DisturbanceBox previous = disturbanceBoxOf(test::msdInitialModel().problem.model.disturbance);
    for (const UpdateRecord& u : run.updates) {
      EXPECT_TRUE(u.succeeded) << u.message;
      EXPECT_EQ(u.periods, 1);  // the Fixed clock
      EXPECT_EQ(u.installed_step, u.start_step + 1);
      EXPECT_GT(u.seconds, 0.0);
      EXPECT_GT(u.cpu_seconds, 0.0);
      EXPECT_LE(u.cpu_seconds, u.seconds + 1e-3);  // the worker's CPU time, within the wall clock
      EXPECT_GE(u.violations, 1);
      // The bounds only grow, never beyond the true disturbance.
      EXPECT_TRUE((u.box.lower.array() <= previous.lower.array()).all());
      EXPECT_TRUE((u.box.upper.array() >= previous.upper.array()).all());
      EXPECT_TRUE((u.box.upper.array() <= kTrueW).all());
      EXPECT_TRUE((u.box.lower.array() >= -kTrueW).all());
      previous = u.box;
    }
  }
  EXPECT_GT(updates, 4);
}

// The scaled update (Fig. 5.8) in the same closed loop: updates fire, every scaled set is
// certified, and no constraint is violated.
TEST(UpdatingSafetyFilter, ScaledUpdatesFireAndNoConstraintIsViolated) {
  UpdateOptions options = updateOptions();
  options.rule = UpdateRule::Scaled;
  int updates = 0;
  for (unsigned seed = 1; seed <= 2; ++seed) {
    const LoopRun run = closedLoop(seed, 120, options);
    EXPECT_EQ(run.state_violations, 0) << "seed " << seed;
    EXPECT_EQ(run.input_violations, 0) << "seed " << seed;
    EXPECT_GT(run.counts.conformance_violations, 0);
    updates += run.counts.updates;
    for (const UpdateRecord& u : run.updates) EXPECT_TRUE(u.succeeded) << u.message;
  }
  EXPECT_GT(updates, 2);
}

// The Fixed clock makes a run independent of the machine: the same seed, the same inputs.
TEST(UpdatingSafetyFilter, FixedClockRunsAreReproducible) {
  const LoopRun a = closedLoop(9, 60, updateOptions(UpdateClock::Fixed, 3));
  const LoopRun b = closedLoop(9, 60, updateOptions(UpdateClock::Fixed, 3));
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (size_t k = 0; k < a.inputs.size(); ++k) EXPECT_EQ(a.inputs[k], b.inputs[k]) << "step " << k;
  EXPECT_EQ(a.counts.updates, b.counts.updates);
  EXPECT_GT(a.counts.update_backup_steps, 0);
  for (const UpdateRecord& u : a.updates) EXPECT_EQ(u.installed_step, u.start_step + 3);
}

TEST(UpdatingSafetyFilter, MeasuredClockChargesWholePeriods) {
  const LoopRun run = closedLoop(5, 60, updateOptions(UpdateClock::Measured));
  EXPECT_EQ(run.state_violations, 0);
  for (const UpdateRecord& u : run.updates) {
    EXPECT_GE(u.periods, 1);
    EXPECT_LE(u.seconds, u.periods * 0.1 + 1e-12);
  }
}

// A jump far outside Ŵ_D asks for a box no safe set exists for: the update fails, the filter
// says so and keeps the old backup running (and stays safe while the plant behaves).
TEST(UpdatingSafetyFilter, FailedUpdateKeepsTheOldBackup) {
  UpdatingSafetyFilter filter(test::msdInitialModel(), updateOptions());
  filter.reset(Vector::Zero(1));
  Vector x = Vector::Zero(2);
  UpdatingFilterStep s = filter.step(x, Vector::Zero(1));
  x = test::msdPlantA() * x + test::msdPlantB() * s.input + Vector{{0.0, 0.35}};  // ŵ_2 = 0.35: X has no room
  s = filter.step(x, Vector::Zero(1));
  EXPECT_FALSE(s.conformant);
  EXPECT_TRUE(s.update_started);
  EXPECT_TRUE(s.backup);
  for (int k = 2; k < 20; ++k) {
    x = test::msdPlantA() * x + test::msdPlantB() * s.input;
    s = filter.step(x, Vector::Constant(1, 2.5));
    EXPECT_TRUE(s.backup);
    EXPECT_TRUE(s.updating);
    EXPECT_TRUE(test::msdInitialModel().problem.state_constraints.contains(x, 1e-9));
  }
  ASSERT_EQ(filter.updates().size(), 1U);
  EXPECT_FALSE(filter.updates()[0].succeeded);
  EXPECT_FALSE(filter.updates()[0].message.empty());
  EXPECT_EQ(filter.counts().failed_updates, 1);
  EXPECT_EQ(&filter.activeModel(), &filter.latestModel());
}

// A violation during a running update is merged into the requested box; the running update is
// installed but superseded (never adopted), and the update restarts at once from its model
// with the merged box (CH4_CH5.md §5 item 17).
TEST(UpdatingSafetyFilter, ViolationDuringAnUpdateRestartsItWithMergedBounds) {
  UpdatingSafetyFilter filter(test::msdInitialModel(), updateOptions(UpdateClock::Fixed, 3));
  filter.reset(Vector::Zero(1));
  Vector x = Vector::Zero(2);
  const Vector jumps[] = {Vector{{0.0, 0.0}}, Vector{{0.012, 0.0}}, Vector{{0.0, -0.012}}};
  std::vector<UpdatingFilterStep> steps;
  for (int k = 0; k < 12; ++k) {
    steps.push_back(filter.step(x, Vector::Zero(1)));
    const Vector w = k < 2 ? jumps[k + 1] : Vector::Zero(2);
    x = test::msdPlantA() * x + test::msdPlantB() * steps.back().input + w;
  }
  EXPECT_TRUE(steps[1].update_started);
  EXPECT_FALSE(steps[2].conformant);
  EXPECT_FALSE(steps[2].update_started);  // merged into the running update's successor
  EXPECT_TRUE(steps[4].update_installed);
  EXPECT_TRUE(steps[4].update_started);   // the restart
  ASSERT_EQ(filter.updates().size(), 2U);
  EXPECT_EQ(filter.updates()[0].start_step, 1);
  EXPECT_EQ(filter.updates()[0].adopted_step, -1);
  EXPECT_EQ(filter.updates()[1].start_step, 4);
  EXPECT_EQ(filter.updates()[1].installed_step, 7);
  EXPECT_EQ(filter.updates()[1].violations, 1);
  EXPECT_DOUBLE_EQ(filter.updates()[1].box.upper[0], filter.updates()[0].box.upper[0]);
  EXPECT_LT(filter.updates()[1].box.lower[1], -test::kMsdModelW);
  EXPECT_GE(filter.updates()[1].adopted_step, 7);
  for (int k = 1; k < 7; ++k) EXPECT_TRUE(steps[static_cast<size_t>(k)].updating) << "step " << k;
  EXPECT_EQ(&filter.activeModel(), &filter.latestModel());
  EXPECT_FALSE(filter.updating());
}

TEST(UpdatingSafetyFilter, BadInputIsInvalidInput) {
  UpdateOptions bad = updateOptions();
  bad.periods = 0;
  EXPECT_EQ(codeOf([&] { UpdatingSafetyFilter f(test::msdInitialModel(), bad); }), ErrorCode::InvalidInput);
  FilterModel rotated = test::msdInitialModel();
  rotated.problem.model.disturbance = Zonotope(Vector::Zero(2), Matrix{{0.01, 0.01}, {-0.01, 0.01}});
  EXPECT_EQ(codeOf([&] { UpdatingSafetyFilter f(rotated, updateOptions()); }), ErrorCode::InvalidInput);
  UpdatingSafetyFilter filter(test::msdInitialModel(), updateOptions());
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(2), Vector::Zero(1)); }), ErrorCode::InvalidInput);
  filter.reset(Vector::Zero(1));
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(3), Vector::Zero(1)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector{{std::nan(""), 0.0}}, Vector::Zero(1)); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
