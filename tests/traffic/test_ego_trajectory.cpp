#include "safeset/traffic/ego_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset::traffic {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryCsv, ParsesHeaderCommentsAndOptionalSpeed) {
  const EgoTrajectory t = parseTrajectoryCsv("t,x,y,theta,v\n# comment\n0, 0, 0, 0, 10\n\n0.1,1,0,0\r\n0.2,2,0.5,0.1,3\n",
                                             "plan.csv");
  ASSERT_EQ(t.samples().size(), 3U);
  EXPECT_DOUBLE_EQ(t.samples()[1].position.x(), 1.0);
  EXPECT_DOUBLE_EQ(t.samples()[1].v, 0.0);
  EXPECT_DOUBLE_EQ(t.samples()[2].theta, 0.1);
  EXPECT_DOUBLE_EQ(t.samples()[2].v, 3.0);
}

TEST(TrajectoryCsv, ErrorsNameLineAndColumn) {
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("t,x,y,theta\n0,0,0,0\n0.1,1,zz,0\n", "p.csv"); }),
            "p.csv:3: column 3 (y): 'zz' is not a number");
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("0,0,0,0\n0.1,1,0\n", "p.csv"); }),
            "p.csv:2: expected 4 or 5 columns (t,x,y,theta[,v]), got 3");
  EXPECT_NE(errorOf([] { (void)parseTrajectoryCsv("0,0,0,0\n0,1,0,0\n", "p.csv"); }).find("p.csv:2: column 1 (t)"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("0,0,0,nan\n0.1,1,0,0\n", "p.csv"); }),
            "p.csv:1: column 4 (theta): value is not finite");
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("0,0,0,1e999\n", "p.csv"); }).rfind("p.csv:1: column 4", 0), 0U);
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("0,0,0,0\n", "p.csv"); }),
            "p.csv: a trajectory needs at least two samples, got 1");
  EXPECT_EQ(errorOf([] { (void)parseTrajectoryCsv("0,0,0,0\nt,x,y,theta\n", "p.csv"); }),
            "p.csv:2: column 1 (t): 't' is not a number");
  EXPECT_EQ(test::codeOf([] { (void)readTrajectoryCsv("/nonexistent/plan.csv"); }), ErrorCode::IoError);
}

TEST(TrajectoryCsv, RoundTrip) {
  const EgoTrajectory t({{0.0, Point(1, 2), 0.5, 3.0}, {0.1, Point(1.3, 2.1), 0.55, 3.1}});
  const EgoTrajectory back = parseTrajectoryCsv(trajectoryToCsv(t), "x");
  ASSERT_EQ(back.samples().size(), 2U);
  EXPECT_EQ(back.samples()[1].position, t.samples()[1].position);
  EXPECT_EQ(back.samples()[1].theta, t.samples()[1].theta);
}

TEST(EgoTrajectory, InterpolatesHeadingAlongTheShorterArc) {
  const double pi = std::numbers::pi;
  const EgoTrajectory t({{0.0, Point(0, 0), pi - 0.1, 0.0}, {1.0, Point(2, 0), -pi + 0.1, 0.0}});
  const TrajectorySample mid = t.at(0.5);
  EXPECT_NEAR(mid.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(std::cos(mid.theta), -1.0, 1e-12);
  EXPECT_EQ(test::codeOf([&] { (void)t.at(1.5); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { EgoTrajectory({{0.0, Point(0, 0), 0, 0}, {0.0, Point(1, 0), 0, 0}}); }),
            ErrorCode::InvalidInput);
}

/// Body corners of the interpolated motion, densely sampled, lie in T_k^(j).
TEST(EgoOccupancy, CoversTheSweptBodyOfTheInterpolatedMotion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const EgoBody body{4.5, 1.8, 0.0};
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<TrajectorySample> samples;
    Point p(0, 0);
    double theta = u(rng) * 3.0;
    for (int i = 0; i <= 12; ++i) {
      samples.push_back({0.05 * i, p, theta, 10.0});
      theta += 0.6 * u(rng);  // up to 0.6 rad between samples: a large deviation from the chords
      p += Point(std::cos(theta), std::sin(theta)) * (0.5 + 0.5 * u(rng));
    }
    const EgoTrajectory trajectory(samples);
    const double dt = 0.1;
    for (int j = 1; j <= 5; ++j) {
      const Polygon occupancy = egoOccupancy(trajectory, 0.03, j, dt, body);
      ASSERT_TRUE(occupancy.convex);
      for (int s = 0; s <= 200; ++s) {
        const TrajectorySample x = trajectory.at(0.03 + (j - 1 + s / 200.0) * dt);
        const Point along(std::cos(x.theta), std::sin(x.theta));
        const Point across(-along.y(), along.x());
        for (const double a : {-1.0, 1.0}) {
          for (const double b : {-1.0, 1.0}) {
            const Point corner = x.position + a * 0.5 * body.length * along + b * 0.5 * body.width * across;
            ASSERT_TRUE(contains(occupancy, corner)) << "trial " << trial << " j " << j << " s " << s;
          }
        }
      }
    }
  }
}

TEST(EgoOccupancy, MarginEnlargesAndInvalidArgumentsThrow) {
  const EgoTrajectory t({{0.0, Point(0, 0), 0.0, 10.0}, {1.0, Point(10, 0), 0.0, 10.0}});
  const Polygon tight = egoOccupancy(t, 0.0, 1, 0.1, {4.0, 2.0, 0.0});
  const Polygon wide = egoOccupancy(t, 0.0, 1, 0.1, {4.0, 2.0, 0.5});
  EXPECT_NEAR(area(tight), 5.0 * 2.0, 1e-9);  // straight: length 4 + 1 m travelled, width 2
  EXPECT_NEAR(area(wide), 6.0 * 3.0, 1e-9);
  EXPECT_EQ(test::codeOf([&] { (void)egoOccupancy(t, 0.0, 0, 0.1, {}); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)egoOccupancy(t, 0.0, 11, 0.1, {}); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)egoOccupancy(t, 0.0, 1, 0.1, {4.0, 2.0, -0.1}); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)egoOccupancy(t, 0.0, 1, 0.0, {}); }), ErrorCode::InvalidInput);
}

Scenario loadScenario(const std::string& name) {
  return readCommonRoad(test::sourceDir() + "/data/commonroad/2018b/" + name);
}

double distanceToCenterLine(const Lanelet& lanelet, const Point& p) {
  const Polyline line = lanelet.centerLine();
  double best = 1e9;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Point d = line[i] - line[i - 1];
    const double u = std::clamp((p - line[i - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - line[i - 1] - u * d).norm());
  }
  return best;
}

double headingDifference(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi)); }

TEST(CenterLinePlanner, IntersectionTurnsLeftOntoTheGoalLanelet) {
  const Scenario s = loadScenario("DEU_Muc-3_1_T-1.xml");
  const PlanningProblem& problem = s.planning_problems.front();
  const LaneletRoute route = planLaneletRoute(s, problem);
  ASSERT_FALSE(route.lanelet_ids.empty());
  EXPECT_EQ(route.lanelet_ids.front(), 1178);
  EXPECT_EQ(route.lanelet_ids.back(), 504);
  const EgoTrajectory t = planCenterLineTrajectory(s, problem, 50, 0);
  EXPECT_NEAR(t.startTime(), 0.0, 1e-12);
  EXPECT_NEAR(t.endTime(), 5.0, 1e-9);
  EXPECT_NEAR((t.samples().front().position - problem.initial.position).norm(), 0.0, 1e-9);
  EXPECT_LT(headingDifference(t.samples().front().theta, problem.initial.orientation), 0.1);
  // Initial speed 11.1 m/s below the 13.89 m/s limit; after 5 s heading south-west (goal
  // orientation interval [-2.23, -1.45]): a left turn of about 90 degrees.
  EXPECT_NEAR(t.samples().back().v, 11.1111, 1e-3);
  const double final_heading = std::remainder(t.samples().back().theta, 2.0 * std::numbers::pi);
  EXPECT_GT(final_heading, -2.2337);
  EXPECT_LT(final_heading, -1.4483);
  for (std::size_t i = 1; i < t.samples().size(); ++i) {
    EXPECT_NEAR((t.samples()[i].position - t.samples()[i - 1].position).norm(), 1.11111, 0.02) << i;
  }
}

TEST(CenterLinePlanner, HighwayChangesToTheRightLane) {
  const Scenario s = loadScenario("DEU_A9-2_1_T-1.xml");
  const PlanningProblem& problem = s.planning_problems.front();
  const LaneletRoute route = planLaneletRoute(s, problem);
  ASSERT_EQ(route.lanelet_ids.size(), 2U);
  EXPECT_EQ(route.lanelet_ids.front(), 30624);
  EXPECT_EQ(route.lanelet_ids.back(), 30622);
  EXPECT_TRUE(route.lane_change.front());
  CenterLinePlannerOptions options;
  options.lane_change_duration = 3.0;
  const EgoTrajectory t = planCenterLineTrajectory(s, problem, 30, 17, options);
  EXPECT_NEAR(t.endTime(), 4.7, 1e-9);
  // After the lane change the ego is on the right lane's centre line (about 3.6 m to the right).
  const TrajectorySample end = t.at(4.0);
  EXPECT_LT(distanceToCenterLine(*s.lanelet(30622), end.position), 0.05);
  EXPECT_GT(distanceToCenterLine(*s.lanelet(30624), end.position), 3.0);
  EXPECT_LT(distanceToCenterLine(*s.lanelet(30624), t.at(0.0).position), 0.3);
  EXPECT_LT(headingDifference(end.theta, 0.0), 0.05);
  // Smooth: the heading never turns by more than 0.1 rad per step.
  for (std::size_t i = 1; i < t.samples().size(); ++i) {
    EXPECT_LT(std::abs(t.samples()[i].theta - t.samples()[i - 1].theta), 0.1);
  }
}

TEST(CenterLinePlanner, RejectsAnInitialPositionOffTheRoad) {
  Scenario s = loadScenario("DEU_A9-2_1_T-1.xml");
  PlanningProblem problem = s.planning_problems.front();
  problem.initial.position = Point(0.0, 500.0);
  EXPECT_EQ(errorOf([&] { (void)planLaneletRoute(s, problem); }), "planning problem 10: the initial position is on no lanelet");
  problem = s.planning_problems.front();
  problem.goals.clear();
  EXPECT_EQ(test::codeOf([&] { (void)planLaneletRoute(s, problem); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)planCenterLineTrajectory(s, s.planning_problems.front(), 0); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset::traffic
