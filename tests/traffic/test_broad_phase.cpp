#include "safeset/traffic/broad_phase.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/crowded_scenario.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/verification.hpp"
#include "traffic/bundled_plans.hpp"

namespace safeset::traffic {
namespace {

constexpr double kDt = 0.1;
constexpr int kHorizon = 17;

const std::vector<OccupancyModelKind> kAllModels{OccupancyModelKind::InfiniteAcceleration,
                                                 OccupancyModelKind::AccelerationBased,
                                                 OccupancyModelKind::LaneFollowing};

/// T_k of an ego driving +x at 20 m/s from the origin (4.5 m x 1.8 m boxes per interval).
std::vector<Polygon> straightEgo() {
  std::vector<Polygon> ego;
  for (int j = 1; j <= kHorizon; ++j) {
    const double x0 = 20.0 * (j - 1) * kDt, x1 = 20.0 * j * kDt;
    ego.push_back(convexHull({{x0 - 2.25, -0.9}, {x1 + 2.25, -0.9}, {x1 + 2.25, 0.9}, {x0 - 2.25, 0.9}}));
  }
  return ego;
}

ObstacleState stateAt(double x, double y, double heading, double v) { return {0, Point(x, y), heading, v, 0.0}; }

TEST(BroadPhase, FarParticipantsAreDiscardedNearOnesKept) {
  const EgoCorridor corridor = egoCorridor(straightEgo());
  const ParticipantConstraints c;
  const double r = 0.5 * std::hypot(4.5, 1.8);
  // 80 m behind at the same speed: M2 reaches 20 * 1.7 + 7.2 m, far from the ego.
  EXPECT_FALSE(mayInteract(stateAt(-80.0, 0.0, 0.0, 20.0), c, r, kDt, kAllModels, corridor));
  // 15 m ahead standing: the ego drives into it.
  EXPECT_TRUE(mayInteract(stateAt(15.0, 0.0, 0.0, 0.0), c, r, kDt, kAllModels, corridor));
  // Backward speed points backward: a car 60 m ahead reversing at 20 m/s comes towards the ego.
  EXPECT_TRUE(mayInteract(stateAt(60.0, 0.0, 0.0, -20.0), c, r, kDt, kAllModels, corridor));
  EXPECT_FALSE(mayInteract(stateAt(60.0, 0.0, 0.0, 20.0), c, r, kDt, kAllModels, corridor));
  // M3 alone: no bound, nothing discarded.
  EXPECT_TRUE(mayInteract(stateAt(-500.0, 0.0, 0.0, 0.0), c, r, kDt, {OccupancyModelKind::LaneFollowing}, corridor));
  // M1 alone bounds by v_max = 50 m/s: 100 m away is out of reach, 60 m is not.
  const std::vector<OccupancyModelKind> m1{OccupancyModelKind::InfiniteAcceleration};
  EXPECT_FALSE(mayInteract(stateAt(0.0, 100.0, 0.0, 0.0), c, r, kDt, m1, corridor));
  EXPECT_TRUE(mayInteract(stateAt(0.0, 60.0, 0.0, 0.0), c, r, kDt, m1, corridor));
}

// Soundness of the bound against the models themselves: whenever mayInteract() is false, no
// interval of M1 and M2 (built by the predictor's functions) meets its T_k^(j).
TEST(BroadPhase, BoundContainsEveryModelInterval) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-60.0, 90.0), ang(-3.2, 3.2), speed(-5.0, 40.0), acc(0.5, 12.0);
  const std::vector<Polygon> ego = straightEgo();
  const EgoCorridor corridor = egoCorridor(ego);
  int discarded = 0, kept = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ObstacleState s = stateAt(pos(rng), 0.4 * pos(rng), ang(rng), speed(rng));
    ParticipantConstraints c;
    c.a_max = acc(rng);
    c.v_max = std::max(std::abs(s.velocity), 10.0 + acc(rng));
    const double length = 2.0 + 0.5 * acc(rng), width = 1.0 + 0.1 * acc(rng);
    const double r = 0.5 * std::hypot(length, width);
    for (const OccupancyModelKind model : {OccupancyModelKind::InfiniteAcceleration, OccupancyModelKind::AccelerationBased}) {
      if (mayInteract(s, c, r, kDt, {model}, corridor)) {
        ++kept;
        continue;
      }
      ++discarded;
      for (int j = 1; j <= kHorizon; ++j) {
        const Polygon& t = ego[static_cast<std::size_t>(j - 1)];
        const Polygon q = model == OccupancyModelKind::AccelerationBased
                              ? accelerationBasedOccupancy(s.position, s.orientation, s.velocity, length, width, c.a_max,
                                                           (j - 1) * kDt, j * kDt)
                              : infiniteAccelerationOccupancy(s.position, c.v_max, r, j * kDt);
        ASSERT_FALSE(overlap(q, t)) << "trial " << trial << " " << modelName(model) << " j " << j;
      }
    }
  }
  EXPECT_GT(discarded, 600);
  EXPECT_GT(kept, 600);
}

/// Deferred observations replayed by updateModelParameters() leave the predictor exactly as
/// observing every state with updateModelParameters().
TEST(BroadPhase, DeferredObservationsReplayExactly) {
  for (const char* file : {"2018b/DEU_Muc-3_1_T-1.xml", "2020a/USA_Peach-3_1_T-1.xml"}) {
    const Scenario sc = readCommonRoad(std::string(SAFESET_SOURCE_DIR) + "/data/commonroad/" + file);
    int compared = 0;
    for (const Obstacle& o : sc.obstacles) {
      if (o.role != ObstacleRole::Dynamic || o.trajectory.size() < 20) continue;
      ParticipantPredictor full(sc, o, {}, sc.dt, kHorizon), deferred(sc, o, {}, sc.dt, kHorizon);
      std::vector<ObstacleState> states{o.initial};
      states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
      for (std::size_t k = 0; k < states.size() && k < 60; ++k) {
        const bool changed_full = full.updateModelParameters(states[k]);
        const bool changed = k % 7 < 5 ? deferred.observeDeferred(states[k]) : deferred.updateModelParameters(states[k]);
        if (k % 7 < 5) {
          // The kinematic part is the same; the full flag may add a lane relaxation.
          EXPECT_LE(changed, changed_full) << file << " " << o.id << " k " << k;
          continue;
        }
        EXPECT_EQ(changed, changed_full) << file << " " << o.id << " k " << k;
        const ParticipantConstraints& a = full.constraints();
        const ParticipantConstraints& b = deferred.constraints();
        ASSERT_EQ(a.v_max, b.v_max);
        ASSERT_EQ(a.a_max, b.a_max);
        ASSERT_EQ(a.v_switch, b.v_switch);
        ASSERT_EQ(a.speeding_factor, b.speeding_factor);
        ASSERT_EQ(a.no_backward, b.no_backward);
        ASSERT_EQ(a.lane_following, b.lane_following);
        for (int j : {1, 9, kHorizon}) {
          const OccupancySet m3a = full.occupancy(OccupancyModelKind::LaneFollowing, j);
          const OccupancySet m3b = deferred.occupancy(OccupancyModelKind::LaneFollowing, j);
          ASSERT_EQ(m3a.whole_plane, m3b.whole_plane);
          ASSERT_EQ(m3a.parts.size(), m3b.parts.size());
          for (std::size_t i = 0; i < m3a.parts.size(); ++i) ASSERT_EQ(m3a.parts[i].vertices, m3b.parts[i].vertices);
        }
        ++compared;
      }
      // M3 is not available while the lane part is deferred.
      ParticipantPredictor pending(sc, o, {}, sc.dt, kHorizon);
      static_cast<void>(pending.observeDeferred(o.initial));
      EXPECT_NO_THROW(static_cast<void>(pending.occupancy(OccupancyModelKind::AccelerationBased, 1)));
      EXPECT_THROW(static_cast<void>(pending.occupancy(OccupancyModelKind::LaneFollowing, 1)), Error);
    }
    EXPECT_GT(compared, 10) << file;
  }
}

/// Everything per step and participant that the broad phase must not change.
void expectSameVerdicts(const ScenarioVerification& with, const ScenarioVerification& without, const std::string& what) {
  ASSERT_EQ(with.steps.size(), without.steps.size()) << what;
  for (std::size_t k = 0; k < with.steps.size(); ++k) {
    const StepVerification& a = with.steps[k];
    const StepVerification& b = without.steps[k];
    ASSERT_EQ(a.safe, b.safe) << what << " k " << k;
    ASSERT_EQ(a.first_colliding_interval, b.first_colliding_interval) << what << " k " << k;
    ASSERT_EQ(a.colliding_participant, b.colliding_participant) << what << " k " << k;
    ASSERT_EQ(a.participants.size(), b.participants.size()) << what << " k " << k;
    for (std::size_t i = 0; i < a.participants.size(); ++i) {
      ASSERT_EQ(a.participants[i].participant_id, b.participants[i].participant_id);
      ASSERT_EQ(a.participants[i].collision, b.participants[i].collision)
          << what << " k " << k << " participant " << a.participants[i].participant_id;
      ASSERT_EQ(a.participants[i].first_colliding_interval, b.participants[i].first_colliding_interval);
      if (a.participants[i].discarded) {
        ASSERT_FALSE(b.participants[i].collision);
      }
    }
  }
}

/// Runs both algorithms with and without the broad phase; returns the discarded participant-steps.
int compareWithFullComputation(const Scenario& s, const EgoTrajectory& plan, int first_time_step, int steps,
                               const std::string& what, const MeasurementError& error = {}) {
  int discarded = 0;
  for (const VerificationAlgorithm a : {VerificationAlgorithm::Traditional, VerificationAlgorithm::Anytime}) {
    for (const bool refine : {true, false}) {
      if (a == VerificationAlgorithm::Traditional && !refine) continue;
      ScenarioVerificationOptions o;
      o.algorithm = a;
      o.first_time_step = first_time_step;
      o.steps = steps;
      o.refine = refine;
      o.measurement_error = error;
      ScenarioVerificationOptions full = o;
      full.broad_phase = false;
      const ScenarioVerification with = verifyScenario(s, plan, o);
      expectSameVerdicts(with, verifyScenario(s, plan, full), what + (a == VerificationAlgorithm::Anytime ? " 6.2" : " 6.1"));
      for (const StepVerification& step : with.steps) discarded += step.discarded_participants;
    }
  }
  return discarded;
}

TEST(BroadPhase, VerdictsAgreeWithTheFullComputationOnEveryBundledScenario) {
  int discarded = 0, scenarios = 0;
  for (const std::string& file : testing::bundledScenarios(SAFESET_SOURCE_DIR)) {
    const Scenario s = readCommonRoad(file);
    if (s.planning_problems.empty()) continue;
    const PlanningProblem& problem = s.planning_problems.front();
    // The planner's plan at the initial speed and at 1.5 times it (more unsafe steps).
    for (const double factor : {1.0, 1.5}) {
      constexpr int kSteps = 8;
      const EgoTrajectory plan = testing::planOrStraight(s, problem, kSteps, kHorizon, factor * problem.initial.velocity);
      const std::string what = std::filesystem::path(file).filename().string() + " x" + std::to_string(factor);
      discarded += compareWithFullComputation(s, plan, problem.initial.time_step, kSteps, what);
      if (isRecordedData(s)) {  // and with the recorded-data measurement error
        discarded += compareWithFullComputation(s, plan, problem.initial.time_step, kSteps, what + " with error",
                                                kRecordedMeasurementError);
      }
    }
    ++scenarios;
  }
  EXPECT_GE(scenarios, 11);
  EXPECT_GT(discarded, 0);
}

TEST(BroadPhase, VerdictsAgreeWithTheFullComputationOnGeneratedScenarios) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> gap(0.0, 60.0), spread(0.0, 8.0), speed(10.0, 35.0);
  int discarded = 0, unsafe_steps = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    CrowdedHighwayOptions g;
    g.participants = 25;
    g.lanes = 1 + static_cast<int>(seed % 4);
    g.seed = seed;
    g.min_gap = gap(rng);
    g.speed_spread = spread(rng);
    g.ego_speed = speed(rng);
    g.unsafe = seed % 3 == 0;
    g.recorded_steps = 5;
    const Scenario s = parseCommonRoad(crowdedHighwayXml(g), "generated.xml");
    const EgoTrajectory plan = planCenterLineTrajectory(s, s.planning_problems.front(), 4, kHorizon);
    discarded += compareWithFullComputation(s, plan, 0, 4, "seed " + std::to_string(seed));
    ScenarioVerificationOptions o;
    o.steps = 4;
    for (const StepVerification& step : verifyScenario(s, plan, o).steps) unsafe_steps += step.safe ? 0 : 1;
  }
  EXPECT_GT(discarded, 100);
  EXPECT_GT(unsafe_steps, 4);  // both verdicts occur
  EXPECT_LT(unsafe_steps, 60);
}

}  // namespace
}  // namespace safeset::traffic
