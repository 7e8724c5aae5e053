#include "safeset/traffic/verification.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <limits>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset::traffic {
namespace {

/// A straight road along +x: one lanelet 3.5 m wide (y in [0, 3.5]), 350 m long, 30 m/s limit.
Lanelet straightLanelet(int id, double y0) {
  Lanelet l;
  l.id = id;
  for (double x = -50.0; x <= 300.0; x += 10.0) {
    l.left_border.emplace_back(x, y0 + 3.5);
    l.right_border.emplace_back(x, y0);
  }
  l.speed_limit = 30.0;
  return l;
}

/// A car driving along the lane centre at constant speed v from x0, recorded for 40 steps.
Obstacle car(int id, double x0, double v) {
  Obstacle o;
  o.id = id;
  o.role = ObstacleRole::Dynamic;
  o.type = "car";
  o.shape.rectangles.push_back({4.8, 2.0, Point::Zero(), 0.0});
  o.initial = {0, Point(x0, 1.75), 0.0, v, 0.0};
  for (int k = 1; k <= 40; ++k) o.trajectory.push_back({k, Point(x0 + v * 0.1 * k, 1.75), 0.0, v, 0.0});
  return o;
}

Scenario straightRoad(std::vector<Obstacle> obstacles) {
  Scenario s;
  s.benchmark_id = "TEST_straight";
  s.version = "2018b";
  s.dt = 0.1;
  s.lanelets.push_back(straightLanelet(1, 0.0));
  s.obstacles = std::move(obstacles);
  return s;
}

/// The ego at 10 m/s along the lane centre from x = 0.
EgoTrajectory egoStraight() {
  std::vector<TrajectorySample> samples;
  for (int i = 0; i <= 80; ++i) samples.push_back({0.1 * i, Point(1.0 * i, 1.75), 0.0, 10.0});
  return EgoTrajectory(samples);
}

ScenarioVerificationOptions optionsFor(VerificationAlgorithm algorithm, int steps) {
  ScenarioVerificationOptions o;
  o.algorithm = algorithm;
  o.steps = steps;
  o.horizon = 17;
  o.broad_phase = false;  // these tests look into the models of Alg. 6.1/6.2 (broad phase: below)
  return o;
}

TEST(LazyUpdate, IsACircularShift) {
  OccupancyVector v(3);
  for (int i = 0; i < 3; ++i) v[static_cast<std::size_t>(i)].parts.push_back({{Point(i, 0)}, true});
  const OccupancyVector shifted = lazyUpdate(v);
  ASSERT_EQ(shifted.size(), 3U);
  EXPECT_EQ(shifted[0].parts[0].vertices[0].x(), 1.0);
  EXPECT_EQ(shifted[1].parts[0].vertices[0].x(), 2.0);
  EXPECT_EQ(shifted[2].parts[0].vertices[0].x(), 0.0);
  EXPECT_TRUE(lazyUpdate({}).empty());
}

TEST(Verification, SafeWhenTheCarAheadIsFasterBothAlgorithmsAgree) {
  const Scenario s = straightRoad({car(7, 40.0, 20.0)});
  const EgoTrajectory ego = egoStraight();
  const ScenarioVerification traditional = verifyScenario(s, ego, optionsFor(VerificationAlgorithm::Traditional, 10));
  const ScenarioVerification anytime = verifyScenario(s, ego, optionsFor(VerificationAlgorithm::Anytime, 10));
  ASSERT_EQ(traditional.steps.size(), 10U);
  ASSERT_EQ(anytime.participant_ids, std::vector<int>{7});
  for (int k = 0; k < 10; ++k) {
    const StepVerification& a = anytime.steps[static_cast<std::size_t>(k)];
    const StepVerification& t = traditional.steps[static_cast<std::size_t>(k)];
    EXPECT_TRUE(t.safe) << k;
    EXPECT_TRUE(a.safe) << k;
    ASSERT_EQ(a.participants.size(), 1U);
    const ParticipantVerdict& p = a.participants[0];
    EXPECT_FALSE(p.collision);
    EXPECT_FALSE(p.deadline_reached);
    EXPECT_EQ(p.parameters_changed, k == 0);
    ASSERT_EQ(p.models_used.size(), 17U);
    // Fully refined: every interval intersected with all three models.
    for (const int m : p.models_refined) EXPECT_EQ(m, 3);
    EXPECT_EQ(t.participants[0].models_used, std::vector<int>(17, 2));
    if (k > 0) {
      // Reuse (Prop. 6.4): only the last interval needs new occupancy sets.
      for (std::size_t j = 0; j + 1 < 17; ++j) EXPECT_EQ(p.models_used[j], 0) << k << " " << j;
      EXPECT_GE(p.models_used[16], 1);
    } else {
      for (const int m : p.models_used) EXPECT_GE(m, 1);
    }
  }
}

TEST(Verification, UnsafeWhenACarStandsInTheEgoLane) {
  const Scenario s = straightRoad({car(3, 15.0, 0.0)});
  const EgoTrajectory ego = egoStraight();
  for (const bool refine : {true, false}) {
    ScenarioVerificationOptions a_options = optionsFor(VerificationAlgorithm::Anytime, 3);
    a_options.refine = refine;
    const ScenarioVerification anytime = verifyScenario(s, ego, a_options);
    const ScenarioVerification traditional = verifyScenario(s, ego, optionsFor(VerificationAlgorithm::Traditional, 3));
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_FALSE(anytime.steps[k].safe);
      EXPECT_FALSE(traditional.steps[k].safe);
      EXPECT_EQ(anytime.steps[k].colliding_participant, 3);
      EXPECT_EQ(traditional.steps[k].colliding_participant, 3);
      // Standing car 15 m ahead: front of the ego (2.25 m) meets its rear (12.6 m) after about 1 s.
      EXPECT_GE(anytime.steps[k].first_colliding_interval, 5);
      EXPECT_LE(anytime.steps[k].first_colliding_interval, 12);
      EXPECT_EQ(anytime.steps[k].first_colliding_interval, traditional.steps[k].first_colliding_interval);
    }
  }
}

TEST(Verification, ZeroDeadlineGivesTheBackupVerdict) {
  const Scenario s = straightRoad({car(7, 40.0, 20.0)});
  ScenarioVerificationOptions options = optionsFor(VerificationAlgorithm::Anytime, 4);
  options.budget = std::chrono::nanoseconds(0);
  const ScenarioVerification v = verifyScenario(s, egoStraight(), options);
  for (const StepVerification& step : v.steps) {
    EXPECT_FALSE(step.safe);
    ASSERT_EQ(step.participants.size(), 1U);
    EXPECT_TRUE(step.participants[0].deadline_reached);
    EXPECT_TRUE(step.participants[0].collision);
    EXPECT_EQ(step.colliding_participant, 7);
  }
}

TEST(Verification, ParallelParticipantsGiveTheSameVerdicts) {
  const Scenario s = straightRoad({car(1, 40.0, 20.0), car(2, 15.0, 0.0), car(3, -40.0, 10.0)});
  ScenarioVerificationOptions options = optionsFor(VerificationAlgorithm::Anytime, 3);
  const ScenarioVerification sequential = verifyScenario(s, egoStraight(), options);
  options.parallel = true;
  const ScenarioVerification parallel = verifyScenario(s, egoStraight(), options);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(parallel.steps[k].participants.size(), 3U);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(parallel.steps[k].participants[i].collision, sequential.steps[k].participants[i].collision);
      EXPECT_EQ(parallel.steps[k].participants[i].models_used, sequential.steps[k].participants[i].models_used);
    }
    EXPECT_EQ(parallel.steps[k].safe, sequential.steps[k].safe);
  }
}

TEST(Verification, RejectsATrajectoryThatEndsTooEarlyAndEmptyModelLists) {
  const Scenario s = straightRoad({car(7, 40.0, 20.0)});
  ScenarioVerificationOptions options = optionsFor(VerificationAlgorithm::Anytime, 70);
  EXPECT_EQ(test::codeOf([&] { (void)verifyScenario(s, egoStraight(), options); }), ErrorCode::InvalidInput);
  ParticipantPredictor predictor(s, s.obstacles[0], {}, 0.1, 17);
  AnytimeMemory memory;
  const std::vector<Polygon> ego = egoOccupancies(egoStraight(), 0.0, 17, 0.1, {});
  EXPECT_EQ(test::codeOf([&] { (void)anytimeVerification(predictor, s.obstacles[0].initial, ego, {}, memory); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)traditionalVerification(predictor, s.obstacles[0].initial, ego, {}); }),
            ErrorCode::InvalidInput);
}

double area(const OccupancySet& set) {
  double a = 0.0;
  for (const Polygon& p : set.parts) a += traffic::area(p);
  return a;
}

/// Distance of p from the set (0 inside).
double distanceFrom(const OccupancySet& set, const Point& p) {
  if (set.whole_plane) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& part : set.parts) {
    if (contains(part, p)) return 0.0;
    for (std::size_t i = 0; i < part.vertices.size(); ++i) {
      best = std::min(best, segmentDistance(p, p, part.vertices[i], part.vertices[(i + 1) % part.vertices.size()]));
    }
  }
  return best;
}

/// Prop. 6.4 for one participant's recorded motion. (a) Soundness of the reuse: the recorded
/// body at the start of [t_{j-1}, t_j) after t_k, i.e. at step k + j - 1, lies in the reused
/// Q_{k-1}^(j+1)(M) of every model whenever the parameters did not change. (b) For M1 and M2
/// the model's own sets are nested, Q_k^(j)(M) ⊆ Q_{k-1}^(j+1)(M) (checked by area, one convex
/// part each). Returns the largest distance by which a vertex of a recomputed M3 set lies
/// outside the reused one (M3 sets need not be nested; (a) is what soundness needs).
double expectReuseSound(const Scenario& s, const Obstacle& participant, int horizon) {
  ParticipantPredictor before(s, participant, {}, s.dt, horizon);
  ParticipantPredictor after(s, participant, {}, s.dt, horizon);
  double m3_protrusion = 0.0;
  const int t0 = participant.initial.time_step;
  // The models promise nothing after the participant breaks a constraint: check recorded
  // bodies only before the first step at which the parameters are relaxed.
  int first_relaxed = t0 + 1000000;
  {
    ParticipantPredictor scan(s, participant, {}, s.dt, horizon);
    (void)scan.updateModelParameters(participant.initial);
    for (const ObstacleState& state : participant.trajectory) {
      if (scan.updateModelParameters(state)) {
        first_relaxed = state.time_step;
        break;
      }
    }
  }
  for (int k = 1; k <= 12; ++k) {
    const auto previous = participant.stateAt(t0 + k - 1);
    const auto current = participant.stateAt(t0 + k);
    if (!previous || !current) break;
    (void)before.updateModelParameters(*previous);
    (void)after.updateModelParameters(*previous);
    if (after.updateModelParameters(*current)) continue;  // relaxed: no reuse allowed
    for (const OccupancyModelKind model : {OccupancyModelKind::InfiniteAcceleration,
                                           OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing}) {
      for (int j = 1; j < horizon; ++j) {
        const OccupancySet reused = before.occupancy(model, j + 1);
        const auto future = participant.stateAt(t0 + k + j - 1);
        if (future && future->time_step < first_relaxed) {
          for (const Polygon& body : obstacleBody(participant, *future)) {
            for (const Point& v : body.vertices) {
              EXPECT_LT(distanceFrom(reused, v), 1e-6) << "participant " << participant.id << " model "
                                                       << modelName(model) << " k " << k << " j " << j;
            }
          }
        }
        if (reused.whole_plane) continue;
        const OccupancySet recomputed = after.occupancy(model, j);
        EXPECT_FALSE(recomputed.whole_plane);
        if (model == OccupancyModelKind::LaneFollowing) {
          for (const Polygon& part : recomputed.parts) {
            for (const Point& v : part.vertices) m3_protrusion = std::max(m3_protrusion, distanceFrom(reused, v));
          }
          continue;
        }
        const double a = area(recomputed);
        EXPECT_NEAR(area(intersect(recomputed, reused)), a, 1e-6 * std::max(1.0, a))
            << "participant " << participant.id << " model " << modelName(model) << " k " << k << " j " << j;
      }
    }
  }
  return m3_protrusion;
}

TEST(Verification, ReuseIsSoundStraightRoad) {
  const Scenario s = straightRoad({car(7, 40.0, 20.0), car(8, 10.0, 0.0)});
  for (const Obstacle& o : s.obstacles) {
    const double protrusion = expectReuseSound(s, o, 17);
    std::cout << "straight road participant " << o.id << ": recomputed M3 sets stick out of the reused ones by up to "
              << protrusion << " m\n";
  }
}

TEST(Verification, ReuseIsSoundDissertationScenarios) {
  for (const char* name : {"DEU_Muc-3_1_T-1.xml", "DEU_A9-2_1_T-1.xml"}) {
    const Scenario s = readCommonRoad(test::sourceDir() + "/data/commonroad/2018b/" + name);
    for (const Obstacle& o : s.obstacles) {
      const double protrusion = expectReuseSound(s, o, 17);
      RecordProperty(std::string(name) + "_m3_protrusion_" + std::to_string(o.id), std::to_string(protrusion));
      std::cout << name << " participant " << o.id << ": recomputed M3 sets stick out of the reused ones by up to "
                << protrusion << " m\n";
    }
  }
}

}  // namespace
}  // namespace safeset::traffic
