#include "safeset/traffic/crowded_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/verification.hpp"

namespace safeset::traffic {
namespace {

CrowdedHighwayOptions small(int participants, bool unsafe) {
  CrowdedHighwayOptions o;
  o.participants = participants;
  o.unsafe = unsafe;
  o.recorded_steps = 5;
  return o;
}

TEST(CrowdedScenario, ParsesWithTheRequestedContent) {
  CrowdedHighwayOptions o = small(30, false);
  o.lanes = 3;
  const Scenario s = parseCommonRoad(crowdedHighwayXml(o), "crowded.xml");
  EXPECT_EQ(s.version, "2020a");
  EXPECT_EQ(s.benchmark_id, "ZAM_Crowded-30_1_T-1");
  ASSERT_EQ(s.obstacles.size(), 30u);
  ASSERT_EQ(s.planning_problems.size(), 1u);
  EXPECT_DOUBLE_EQ(s.planning_problems.front().initial.velocity, 30.0);
  for (const Obstacle& car : s.obstacles) {
    EXPECT_EQ(car.role, ObstacleRole::Dynamic);
    EXPECT_EQ(car.trajectory.size(), 5u);
    EXPECT_GE(std::abs(car.initial.position.x()), 80.0);  // the safe plan's gap
    const double lane = car.initial.position.y() / o.lane_width;
    EXPECT_NEAR(lane, std::round(lane), 1e-9);
    EXPECT_LE(std::round(lane), 2.0);
    EXPECT_DOUBLE_EQ(car.initial.velocity, 30.0);
  }
}

TEST(CrowdedScenario, IsDeterministicBySeed) {
  const std::string a = crowdedHighwayXml(small(50, false));
  EXPECT_EQ(a, crowdedHighwayXml(small(50, false)));
  CrowdedHighwayOptions other = small(50, false);
  other.seed = 2;
  EXPECT_NE(a, crowdedHighwayXml(other));
}

/// The planner's plan in the safe scene is verified safe by both algorithms, the unsafe one
/// unsafe from k = 0 by the added slow car.
TEST(CrowdedScenario, SafeAndUnsafePlans) {
  for (const bool unsafe : {false, true}) {
    const Scenario s = parseCommonRoad(crowdedHighwayXml(small(40, unsafe)), "crowded.xml");
    const EgoTrajectory plan = planCenterLineTrajectory(s, s.planning_problems.front(), 3, 17);
    for (const VerificationAlgorithm a : {VerificationAlgorithm::Traditional, VerificationAlgorithm::Anytime}) {
      ScenarioVerificationOptions o;
      o.algorithm = a;
      o.steps = 3;
      const ScenarioVerification v = verifyScenario(s, plan, o);
      for (const StepVerification& step : v.steps) EXPECT_EQ(step.safe, !unsafe) << "k = " << step.k;
      if (unsafe) {
        EXPECT_EQ(v.steps.front().colliding_participant, s.obstacles.back().id);
      }
    }
  }
}

TEST(CrowdedScenario, RejectsOptionsOutOfRange) {
  const auto rejects = [](auto change) {
    CrowdedHighwayOptions o;
    change(o);
    EXPECT_THROW(static_cast<void>(crowdedHighwayXml(o)), Error);
  };
  rejects([](CrowdedHighwayOptions& o) { o.participants = -1; });
  rejects([](CrowdedHighwayOptions& o) { o.participants = 100001; });
  rejects([](CrowdedHighwayOptions& o) { o.lanes = 0; });
  rejects([](CrowdedHighwayOptions& o) { o.ego_speed = std::nan(""); });
  rejects([](CrowdedHighwayOptions& o) { o.dt = 0.0; });
  rejects([](CrowdedHighwayOptions& o) { o.min_gap = -1.0; });
  rejects([](CrowdedHighwayOptions& o) { o.recorded_steps = 0; });
  CrowdedHighwayOptions none;
  none.participants = 0;
  EXPECT_TRUE(parseCommonRoad(crowdedHighwayXml(none), "empty.xml").obstacles.empty());
}

}  // namespace
}  // namespace safeset::traffic
