#include "safeset/traffic/lane.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "traffic/commonroad_samples.hpp"

namespace safeset::traffic {
namespace {

/// Straight lanelet from x0 to x1 at |y| <= 2 (driving towards +x), with `points` points per border.
Lanelet straight(int id, double x0, double x1, std::vector<int> successors, double limit = kNoSpeedLimit,
                 int points = 2) {
  Lanelet l;
  l.id = id;
  for (int i = 0; i < points; ++i) {
    const double x = x0 + (x1 - x0) * i / (points - 1);
    l.left_border.emplace_back(x, 2.0);
    l.right_border.emplace_back(x, -2.0);
  }
  l.successors = std::move(successors);
  l.speed_limit = limit;
  return l;
}

Scenario network(std::vector<Lanelet> lanelets) {
  Scenario s;
  std::sort(lanelets.begin(), lanelets.end(), [](const Lanelet& a, const Lanelet& b) { return a.id < b.id; });
  s.lanelets = std::move(lanelets);
  return s;
}

double signedArea(const Polygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    const Point& u = p.vertices[i];
    const Point& v = p.vertices[(i + 1) % p.vertices.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

TEST(Lanes, ChainStopsOnceMinLengthIsCovered) {
  const Scenario s = network({straight(1, 0, 10, {2}, 10.0), straight(2, 10, 20, {3}, 15.0, 3),
                              straight(3, 20, 30, {}, 12.0)});
  const auto one = lanesFrom(s, 1, 5.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].lanelet_ids, std::vector<int>{1});
  EXPECT_DOUBLE_EQ(one[0].speed_limit, 10.0);
  const auto two = lanesFrom(s, 1, 15.0);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_EQ(two[0].lanelet_ids, (std::vector<int>{1, 2}));
  // 2 + 3 border points, the joint point at x = 10 shared: 4 points.
  ASSERT_EQ(two[0].left_border.size(), 4u);
  ASSERT_EQ(two[0].center_line.size(), 4u);
  EXPECT_EQ(two[0].center_line[1], Point(10, 0));
  EXPECT_EQ(two[0].right_border.back(), Point(20, -2));
  EXPECT_DOUBLE_EQ(two[0].speed_limit, 15.0);  // the largest along the lane
  const auto all = lanesFrom(s, 1, std::numeric_limits<double>::infinity());
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].lanelet_ids, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(lanesFrom(s, 3, 100.0).at(0).lanelet_ids, std::vector<int>{3});
}

TEST(Lanes, BranchesGiveOneLaneEachAndCyclesEnd) {
  const Scenario s = network({straight(1, 0, 10, {2, 3}), straight(2, 10, 20, {4}), straight(3, 10, 20, {1}),
                              straight(4, 20, 30, {2})});
  const auto lanes = lanesFrom(s, 1, 1000.0);
  ASSERT_EQ(lanes.size(), 2u);
  EXPECT_EQ(lanes[0].lanelet_ids, (std::vector<int>{1, 2, 4}));  // 4 -> 2 already on the lane
  EXPECT_EQ(lanes[1].lanelet_ids, (std::vector<int>{1, 3}));     // 3 -> 1 already on the lane
  EXPECT_EQ(lanes[0].speed_limit, kNoSpeedLimit);
  const Scenario twice = network({straight(1, 0, 10, {2, 2, 1}), straight(2, 10, 20, {})});
  EXPECT_EQ(lanesFrom(twice, 1, 1000.0).size(), 1u);
}

TEST(Lanes, NoSpeedLimitAnywhereOnTheLaneMeansNone) {
  const Scenario s = network({straight(1, 0, 10, {2}, 10.0), straight(2, 10, 20, {})});
  EXPECT_EQ(lanesFrom(s, 1, 15.0).at(0).speed_limit, kNoSpeedLimit);
}

TEST(Lanes, InvalidArgumentsThrow) {
  const Scenario s = network({straight(1, 0, 10, {7})});
  EXPECT_THROW((void)lanesFrom(s, 2, 10.0), Error);
  EXPECT_THROW((void)lanesFrom(s, 1, 100.0), Error);  // dangling successor
  EXPECT_THROW((void)lanesFrom(s, 1, std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW((void)lanesFrom(s, 1, -1.0), Error);
  EXPECT_NO_THROW((void)lanesFrom(s, 1, 5.0));  // the successor is not needed
}

TEST(Lanes, EveryLaneOfTheRealScenariosFollowsSuccessors) {
  const auto dir = std::filesystem::path(SAFESET_SOURCE_DIR) / "data" / "commonroad";
  for (const char* file : {"2018b/DEU_Muc-3_1_T-1.xml", "2020a/USA_Peach-3_1_T-1.xml"}) {
    SCOPED_TRACE(file);
    const Scenario s = readCommonRoad((dir / file).string());
    for (const Lanelet& l : s.lanelets) {
      for (const Lane& lane : lanesFrom(s, l.id, 100.0)) {
        ASSERT_EQ(lane.lanelet_ids.front(), l.id);
        for (std::size_t i = 1; i < lane.lanelet_ids.size(); ++i) {
          const auto& succ = s.lanelet(lane.lanelet_ids[i - 1])->successors;
          EXPECT_NE(std::find(succ.begin(), succ.end(), lane.lanelet_ids[i]), succ.end());
        }
        EXPECT_EQ(lane.left_border.size(), lane.right_border.size());
        EXPECT_EQ(lane.center_line.size(), lane.left_border.size());
      }
    }
  }
}

TEST(Lanes, LaneletPolygonIsCounterClockwise) {
  const Lanelet l = straight(1, 0, 10, {}, kNoSpeedLimit, 3);
  const Polygon p = laneletPolygon(l);
  EXPECT_EQ(p.vertices.size(), 6u);
  EXPECT_FALSE(p.convex);
  EXPECT_NEAR(signedArea(p), 40.0, 1e-12);
  Lanelet swapped = l;
  std::swap(swapped.left_border, swapped.right_border);
  EXPECT_NEAR(signedArea(laneletPolygon(swapped)), 40.0, 1e-12);
  Lanelet pointed = l;  // borders meet at the start: the shared point appears once
  pointed.left_border.front() = pointed.right_border.front() = Point(0, 0);
  EXPECT_EQ(laneletPolygon(pointed).vertices.size(), 5u);
}

TEST(Lanes, LaneletsContainingIncludesBorders) {
  const Scenario s = parseCommonRoad(testing::kScenario2018b, "mini.xml");
  EXPECT_EQ(laneletsContaining(s, Point(5, 0)), std::vector<int>{1});
  EXPECT_EQ(laneletsContaining(s, Point(10, 0)), (std::vector<int>{1, 2}));  // the joint
  EXPECT_EQ(laneletsContaining(s, Point(5, 2)), (std::vector<int>{1, 3}));   // the shared border
  EXPECT_EQ(laneletsContaining(s, Point(5, 4)), std::vector<int>{3});
  EXPECT_TRUE(laneletsContaining(s, Point(25, 0)).empty());
  EXPECT_TRUE(laneletsContaining(s, Point(5, -2.001)).empty());
  EXPECT_TRUE(laneletsContaining(s, Point(std::numeric_limits<double>::quiet_NaN(), 0)).empty());
  const Scenario muc = readCommonRoad(
      (std::filesystem::path(SAFESET_SOURCE_DIR) / "data" / "commonroad" / "2018b" / "DEU_Muc-3_1_T-1.xml").string());
  for (const Obstacle& o : muc.obstacles) EXPECT_FALSE(laneletsContaining(muc, o.initial.position).empty()) << o.id;
}

}  // namespace
}  // namespace safeset::traffic
