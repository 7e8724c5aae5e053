#include "safeset/traffic/commonroad_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "safeset/core/error.hpp"
#include "traffic/commonroad_samples.hpp"

namespace safeset::traffic {
namespace {

namespace fs = std::filesystem;
using testing::kScenario2018b;
using testing::kScenario2020a;
using testing::lineOf;
using testing::replaced;

const fs::path kDataDir = fs::path(SAFESET_SOURCE_DIR) / "data" / "commonroad";

std::vector<fs::path> dataFiles() {
  std::vector<fs::path> files;
  for (const char* version : {"2018b", "2020a"})
    for (const auto& entry : fs::directory_iterator(kDataDir / version))
      if (entry.path().extension() == ".xml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// The InvalidInput message of parsing `text` ("" if it parses).
std::string errorOf(std::string_view text) {
  try {
    (void)parseCommonRoad(text, "mini.xml");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "parsed without error";
  return "";
}

/// The message names the source, the line and the element: "mini.xml:<line>: <element>: ...".
void expectLocated(const std::string& message, std::size_t line, const std::string& element) {
  EXPECT_EQ(message.rfind("mini.xml:" + std::to_string(line) + ": <" + element + ">: ", 0), 0u) << message;
}

TEST(CommonRoadReader, EveryScenarioOfTheDataDirectoryParses) {
  const auto files = dataFiles();
  ASSERT_EQ(files.size(), 11u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const Scenario s = readCommonRoad(file.string());
    EXPECT_EQ(s.version, file.parent_path().filename().string());
    EXPECT_EQ(s.benchmark_id, file.stem().string());
    EXPECT_DOUBLE_EQ(s.dt, 0.1);
    ASSERT_FALSE(s.lanelets.empty());
    EXPECT_FALSE(s.obstacles.empty());
    EXPECT_EQ(s.planning_problems.size(), 1u);
    for (std::size_t i = 0; i < s.lanelets.size(); ++i) {
      const Lanelet& l = s.lanelets[i];
      if (i > 0) {
        EXPECT_LT(s.lanelets[i - 1].id, l.id);
      }
      EXPECT_EQ(s.lanelet(l.id), &l);
      EXPECT_EQ(l.left_border.size(), l.right_border.size());
      EXPECT_GE(l.left_border.size(), 2u);
      for (const int succ : l.successors) EXPECT_NE(s.lanelet(succ), nullptr);
      if (s.version == "2020a") {
        EXPECT_FALSE(l.types.empty());
      }
    }
    for (const Obstacle& o : s.obstacles) {
      EXPECT_FALSE(o.shape.empty());
      int last = o.initial.time_step;
      for (const ObstacleState& st : o.trajectory) {
        EXPECT_GT(st.time_step, last);
        last = st.time_step;
        EXPECT_TRUE(st.position.allFinite());
      }
    }
    EXPECT_FALSE(s.planning_problems[0].goals.empty());
    EXPECT_TRUE(s.planning_problems[0].goals[0].time_step.has_value());
  }
}

TEST(CommonRoadReader, MunichIntersectionFacts) {
  const Scenario s = readCommonRoad((kDataDir / "2018b" / "DEU_Muc-3_1_T-1.xml").string());
  // 33 <lanelet> elements; the 34th "<lanelet" of the file is the goal's <lanelet ref="504"/>.
  EXPECT_EQ(s.lanelets.size(), 33u);
  ASSERT_EQ(s.obstacles.size(), 3u);
  for (const Obstacle& o : s.obstacles) {
    EXPECT_EQ(o.role, ObstacleRole::Dynamic);
    EXPECT_EQ(o.type, "car");
    ASSERT_EQ(o.shape.rectangles.size(), 1u);
    EXPECT_DOUBLE_EQ(o.shape.rectangles[0].length, 4.8);
    EXPECT_DOUBLE_EQ(o.shape.rectangles[0].width, 2.0);
    ASSERT_EQ(o.trajectory.size(), 50u);
    EXPECT_EQ(o.initial.time_step, 0);
    EXPECT_EQ(o.trajectory.front().time_step, 1);
    EXPECT_EQ(o.trajectory.back().time_step, 50);
  }
  const Obstacle& first = s.obstacles[0];
  EXPECT_EQ(first.id, 1);
  EXPECT_DOUBLE_EQ(first.initial.position.x(), -9.6435);
  EXPECT_DOUBLE_EQ(first.initial.position.y(), 65.3305);
  EXPECT_DOUBLE_EQ(first.initial.orientation, -1.841);
  EXPECT_DOUBLE_EQ(first.initial.velocity, 11.1111);
  EXPECT_DOUBLE_EQ(first.initial.acceleration, 1.0);
  EXPECT_DOUBLE_EQ(first.stateAt(2)->position.x(), -10.237);
  EXPECT_FALSE(first.stateAt(51).has_value());
  for (const Lanelet& l : s.lanelets) EXPECT_DOUBLE_EQ(l.speed_limit, 13.89);
  ASSERT_EQ(s.planning_problems.size(), 1u);
  const PlanningProblem& p = s.planning_problems[0];
  EXPECT_EQ(p.id, 10);
  EXPECT_DOUBLE_EQ(p.initial.velocity, 11.1111);
  EXPECT_DOUBLE_EQ(p.initial.orientation, 2.8731);
  ASSERT_EQ(p.goals.size(), 1u);
  EXPECT_EQ(p.goals[0].lanelets, std::vector<int>{504});
  EXPECT_TRUE(p.goals[0].position.empty());
  EXPECT_DOUBLE_EQ(p.goals[0].orientation->lo, -2.2337);
  EXPECT_DOUBLE_EQ(p.goals[0].orientation->hi, -1.4483);
  EXPECT_DOUBLE_EQ(p.goals[0].time_step->lo, 0.0);
  EXPECT_DOUBLE_EQ(p.goals[0].time_step->hi, 50.0);
  EXPECT_FALSE(p.goals[0].velocity.has_value());
}

TEST(CommonRoadReader, ThreeLaneHighwayFacts) {
  const Scenario s = readCommonRoad((kDataDir / "2018b" / "DEU_A9-2_1_T-1.xml").string());
  // 3 <lanelet> elements (the three lanes); the 4th "<lanelet" is the goal's reference.
  ASSERT_EQ(s.lanelets.size(), 3u);
  ASSERT_EQ(s.obstacles.size(), 2u);
  for (const Obstacle& o : s.obstacles) {
    EXPECT_EQ(o.type, "car");
    EXPECT_EQ(o.trajectory.size(), 50u);
  }
  // Three parallel lanes: exactly one lanelet has neighbours on both sides, all same direction.
  int middle = 0;
  for (const Lanelet& l : s.lanelets) {
    if (l.adjacent_left.id >= 0 && l.adjacent_right.id >= 0) ++middle;
    for (const AdjacentLanelet* a : {&l.adjacent_left, &l.adjacent_right})
      if (a->id >= 0) {
        EXPECT_TRUE(a->same_direction);
      }
    EXPECT_EQ(l.speed_limit, kNoSpeedLimit);
  }
  EXPECT_EQ(middle, 1);
}

TEST(CommonRoadReader, US101InBothFormatsIsTheSameScenario) {
  const Scenario a = readCommonRoad((kDataDir / "2018b" / "USA_US101-1_1_T-1.xml").string());
  const Scenario b = readCommonRoad((kDataDir / "2020a" / "USA_US101-1_1_T-1.xml").string());
  ASSERT_EQ(a.lanelets.size(), b.lanelets.size());
  for (std::size_t i = 0; i < a.lanelets.size(); ++i) {
    const Lanelet& la = a.lanelets[i];
    const Lanelet& lb = b.lanelets[i];
    SCOPED_TRACE(la.id);
    EXPECT_EQ(la.id, lb.id);
    EXPECT_EQ(la.adjacent_left.id, lb.adjacent_left.id);
    EXPECT_EQ(la.adjacent_right.id, lb.adjacent_right.id);
    EXPECT_EQ(la.successors, lb.successors);
    EXPECT_EQ(la.predecessors, lb.predecessors);
    // The 2020a release extends every lanelet by one point at its start; the rest agree.
    ASSERT_EQ(la.left_border.size() + 1, lb.left_border.size());
    for (std::size_t k = 0; k < la.left_border.size(); ++k) {
      EXPECT_LT((la.left_border[k] - lb.left_border[k + 1]).norm(), 1e-9);
      EXPECT_LT((la.right_border[k] - lb.right_border[k + 1]).norm(), 1e-9);
    }
    EXPECT_EQ(lb.types, std::vector<std::string>{"urban"});
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const Obstacle& oa = a.obstacles[i];
    const Obstacle& ob = b.obstacles[i];
    EXPECT_EQ(oa.id, ob.id);
    EXPECT_EQ(oa.type, ob.type);
    EXPECT_EQ(oa.role, ob.role);
    EXPECT_DOUBLE_EQ(oa.shape.rectangles.at(0).length, ob.shape.rectangles.at(0).length);
    ASSERT_EQ(oa.trajectory.size(), ob.trajectory.size());
    for (std::size_t k = 0; k < oa.trajectory.size(); ++k) {
      EXPECT_EQ(oa.trajectory[k].time_step, ob.trajectory[k].time_step);
      EXPECT_LT((oa.trajectory[k].position - ob.trajectory[k].position).norm(), 1e-9);
      EXPECT_NEAR(oa.trajectory[k].velocity, ob.trajectory[k].velocity, 1e-9);
      EXPECT_NEAR(oa.trajectory[k].orientation, ob.trajectory[k].orientation, 1e-9);
    }
  }
  ASSERT_EQ(a.planning_problems.size(), b.planning_problems.size());
  EXPECT_EQ(a.planning_problems[0].goals[0].lanelets, b.planning_problems[0].goals[0].lanelets);
  EXPECT_DOUBLE_EQ(a.planning_problems[0].goals[0].velocity->hi, b.planning_problems[0].goals[0].velocity->hi);
}

TEST(CommonRoadReader, SpeedLimitSigns2020aAreInMetresPerSecond) {
  const Scenario moelln = readCommonRoad((kDataDir / "2020a" / "DEU_Moelln-7_1_T-1.xml").string());
  // Lanelet 54312... references sign 53023 (274, 30 km/h); unreferenced lanelets have no limit.
  int limited = 0;
  for (const Lanelet& l : moelln.lanelets) {
    if (l.speed_limit == kNoSpeedLimit) continue;
    ++limited;
    EXPECT_TRUE(std::abs(l.speed_limit - 30 / 3.6) < 1e-9 || std::abs(l.speed_limit - 50 / 3.6) < 1e-9)
        << l.speed_limit;
  }
  EXPECT_EQ(limited, 4);
  const Scenario peach = readCommonRoad((kDataDir / "2020a" / "USA_Peach-3_1_T-1.xml").string());
  std::set<double> limits;
  for (const Lanelet& l : peach.lanelets) limits.insert(l.speed_limit);
  EXPECT_EQ(limits, (std::set<double>{3.5763, 11.176, 15.6464}));  // US R2-1: 8, 25, 35 mph
}

TEST(CommonRoadReader, MiniScenario2018b) {
  const Scenario s = parseCommonRoad(kScenario2018b, "mini.xml");
  EXPECT_EQ(s.benchmark_id, "TEST_Mini-1_1_T-1");
  ASSERT_EQ(s.lanelets.size(), 3u);
  const Lanelet& l1 = *s.lanelet(1);
  EXPECT_EQ(l1.successors, std::vector<int>{2});
  EXPECT_EQ(l1.adjacent_left.id, 3);
  EXPECT_FALSE(l1.adjacent_left.same_direction);
  EXPECT_EQ(l1.adjacent_right.id, -1);
  EXPECT_DOUBLE_EQ(l1.speed_limit, 13.89);
  EXPECT_EQ(s.lanelet(3)->speed_limit, kNoSpeedLimit);
  EXPECT_EQ(s.lanelet(4), nullptr);
  ASSERT_EQ(s.obstacles.size(), 2u);
  const Obstacle& car = s.obstacles[0];
  EXPECT_EQ(car.role, ObstacleRole::Dynamic);
  EXPECT_EQ(car.trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(car.initial.acceleration, 0.5);
  EXPECT_TRUE(std::isnan(car.trajectory[0].acceleration));
  const Obstacle& parked = s.obstacles[1];
  EXPECT_EQ(parked.role, ObstacleRole::Static);
  EXPECT_EQ(parked.initial.velocity, 0.0);
  ASSERT_EQ(parked.shape.circles.size(), 1u);
  ASSERT_EQ(parked.shape.polygons.size(), 1u);
  const Polygon& tri = parked.shape.polygons[0];
  EXPECT_TRUE(tri.convex);
  // Written clockwise in the file: stored counter-clockwise.
  const Point e1 = tri.vertices[1] - tri.vertices[0], e2 = tri.vertices[2] - tri.vertices[1];
  EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0.0);
  const PlanningProblem& p = s.planning_problems.at(0);
  ASSERT_EQ(p.goals.size(), 2u);
  EXPECT_EQ(p.goals[0].lanelets, std::vector<int>{2});
  EXPECT_DOUBLE_EQ(p.goals[0].velocity->lo, 5.0);
  ASSERT_EQ(p.goals[1].position.rectangles.size(), 1u);
  EXPECT_DOUBLE_EQ(p.goals[1].position.rectangles[0].orientation, 0.5);
  EXPECT_DOUBLE_EQ(p.goals[1].position.rectangles[0].center.x(), 18.0);
}

TEST(CommonRoadReader, MiniScenario2020a) {
  const Scenario s = parseCommonRoad(kScenario2020a, "mini.xml");
  EXPECT_DOUBLE_EQ(s.dt, 0.2);
  ASSERT_EQ(s.lanelets.size(), 2u);
  EXPECT_NEAR(s.lanelet(1)->speed_limit, 30 / 3.6, 1e-12);
  EXPECT_DOUBLE_EQ(s.lanelet(2)->speed_limit, 15.6464);  // the larger of 274 and R2-1; 206 (stop) sets none
  EXPECT_EQ(s.lanelet(2)->types, (std::vector<std::string>{"urban", "intersection"}));
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].role, ObstacleRole::Static);
  EXPECT_EQ(s.obstacles[0].type, "parkedVehicle");
  EXPECT_EQ(s.obstacles[1].role, ObstacleRole::Dynamic);
  EXPECT_EQ(s.obstacles[1].type, "bicycle");
  const Obstacle& building = s.obstacles[2];
  EXPECT_EQ(building.role, ObstacleRole::Static);
  EXPECT_EQ(building.type, "building");
  ASSERT_EQ(building.shape.polygons.size(), 1u);
  EXPECT_FALSE(building.shape.polygons[0].convex);
  EXPECT_EQ(building.initial.position, Point::Zero());
  EXPECT_FALSE(s.planning_problems.at(0).goals.at(0).orientation.has_value());
}

TEST(CommonRoadReader, TruncatedXmlNamesTheLine) {
  const std::string text(kScenario2018b.substr(0, kScenario2018b.find("<obstacle id=\"11\">") + 5));
  const std::string message = errorOf(text);
  EXPECT_NE(message.find("XML syntax error"), std::string::npos) << message;
  EXPECT_EQ(message.rfind("mini.xml:" + std::to_string(lineOf(kScenario2018b, "<obstacle id=\"11\">")) + ":", 0), 0u) << message;
}

TEST(CommonRoadReader, MissingAttributeNamesElementAndLine) {
  const std::string text = replaced(kScenario2018b, "<lanelet id=\"2\">", "<lanelet>");
  const std::string message = errorOf(text);
  expectLocated(message, lineOf(kScenario2018b, "<lanelet id=\"2\">"), "lanelet");
  EXPECT_NE(message.find("missing attribute 'id'"), std::string::npos) << message;
  const std::string no_dir = errorOf(replaced(kScenario2018b, " drivingDir=\"opposite\"", ""));
  expectLocated(no_dir, lineOf(kScenario2018b, "drivingDir=\"opposite\""), "adjacentLeft");
}

TEST(CommonRoadReader, BadNumbersNameElementAndLine) {
  const std::size_t line = lineOf(kScenario2018b, "<x>15</x>");
  for (const char* bad : {"abc", "nan", "inf", "-Inf", "1e999", "", "1.5.5", "0x10", "1,5", "+-1", "++1", "- 1"}) {
    SCOPED_TRACE(bad);
    const std::string message = errorOf(replaced(kScenario2018b, "<x>15</x>", std::string("<x>") + bad + "</x>"));
    expectLocated(message, line, "x");
  }
  EXPECT_NO_THROW((void)parseCommonRoad(replaced(kScenario2018b, "<x>15</x>", "<x> +15.0e0 </x>"), "mini.xml"));
  EXPECT_NO_THROW((void)parseCommonRoad(replaced(kScenario2018b, "<x>15</x>", "<x>1.5e+1</x>"), "mini.xml"));
  const std::string negative = errorOf(replaced(kScenario2018b, "<length>4.5</length>", "<length>-4.5</length>"));
  expectLocated(negative, lineOf(kScenario2018b, "<length>4.5</length>"), "length");
  const std::string time = errorOf(replaced(kScenario2018b, "<exact>2</exact>", "<exact>2.5</exact>"));
  expectLocated(time, lineOf(kScenario2018b, "<exact>2</exact>"), "exact");
  const std::string dt = errorOf(replaced(kScenario2018b, "timeStepSize=\"0.1\"", "timeStepSize=\"0\""));
  expectLocated(dt, 2, "commonRoad");
}

TEST(CommonRoadReader, UnknownElementNamesElementAndLine) {
  const std::string top = errorOf(replaced(kScenario2018b, "  <obstacle id=\"10\">", "  <foo/>\n  <obstacle id=\"10\">"));
  expectLocated(top, lineOf(kScenario2018b, "<obstacle id=\"10\">"), "foo");
  EXPECT_NE(top.find("unknown element"), std::string::npos) << top;
  // A 2020a element in a 2018b file, a typo inside a lanelet.
  expectLocated(errorOf(replaced(kScenario2018b, "  <obstacle id=\"10\">", "  <dynamicObstacle/>\n  <obstacle id=\"10\">")),
                lineOf(kScenario2018b, "<obstacle id=\"10\">"), "dynamicObstacle");
  expectLocated(errorOf(replaced(kScenario2018b, "<successor ref=\"2\"/>", "<sucessor ref=\"2\"/>")),
                lineOf(kScenario2018b, "<successor ref=\"2\"/>"), "sucessor");
  const std::string version = errorOf(replaced(kScenario2018b, "commonRoadVersion=\"2018b\"", "commonRoadVersion=\"2017a\""));
  EXPECT_NE(version.find("unsupported commonRoadVersion '2017a'"), std::string::npos) << version;
  const std::string root = errorOf("<?xml version=\"1.0\"?>\n<road/>\n");
  expectLocated(root, 2, "road");
  EXPECT_NE(errorOf("").find("XML syntax error"), std::string::npos);
}

TEST(CommonRoadReader, DanglingReferencesNameTheReferrer) {
  const std::string message = errorOf(replaced(kScenario2018b, "<successor ref=\"2\"/>", "<successor ref=\"99\"/>"));
  expectLocated(message, lineOf(kScenario2018b, "<successor ref=\"2\"/>"), "successor");
  EXPECT_NE(message.find("lanelet 99 (referenced by lanelet 1) does not exist"), std::string::npos) << message;
  const std::string goal = errorOf(replaced(kScenario2018b, "<lanelet ref=\"2\"/>", "<lanelet ref=\"5\"/>"));
  EXPECT_NE(goal.find("referenced by planning problem 20"), std::string::npos) << goal;
  const std::string sign = errorOf(replaced(kScenario2020a, "<trafficSignRef ref=\"101\"/>", "<trafficSignRef ref=\"7\"/>"));
  expectLocated(sign, lineOf(kScenario2020a, "<trafficSignRef ref=\"101\"/>"), "trafficSignRef");
  const std::string duplicate = errorOf(replaced(kScenario2018b, "<lanelet id=\"3\">", "<lanelet id=\"1\">"));
  expectLocated(duplicate, lineOf(kScenario2018b, "<lanelet id=\"3\">"), "lanelet");
  EXPECT_NE(duplicate.find("duplicate id 1"), std::string::npos) << duplicate;
}

TEST(CommonRoadReader, UnsupportedOrInconsistentContentIsRejected) {
  // Interval-valued obstacle state: the occupancy models need exact states.
  const std::string interval = errorOf(replaced(kScenario2018b, "<orientation><exact>0.01</exact></orientation>",
                                                "<orientation><intervalStart>0</intervalStart><intervalEnd>0.1</intervalEnd></orientation>"));
  expectLocated(interval, lineOf(kScenario2018b, "<exact>0.01</exact>"), "orientation");
  const std::string set_position = errorOf(replaced(kScenario2018b, "<position><point><x>3</x><y>0</y></point></position>",
                                                    "<position><circle><radius>1</radius></circle></position>"));
  expectLocated(set_position, lineOf(kScenario2018b, "<x>3</x>"), "position");
  const std::string no_velocity = errorOf(replaced(kScenario2018b, "<velocity><exact>10.05</exact></velocity>", ""));
  expectLocated(no_velocity, lineOf(kScenario2018b, "<x>3</x>") - 1, "state");
  const std::string order = errorOf(replaced(kScenario2018b, "<time><exact>2</exact></time>", "<time><exact>1</exact></time>"));
  EXPECT_NE(order.find("does not follow"), std::string::npos) << order;
  const std::string borders = errorOf(replaced(kScenario2018b, "<point><x>15</x><y>2</y></point>", ""));
  expectLocated(borders, lineOf(kScenario2018b, "<lanelet id=\"2\">"), "lanelet");
  const std::string twice = errorOf(replaced(kScenario2018b, "<x>15</x>", "<x>15</x><x>16</x>"));
  expectLocated(twice, lineOf(kScenario2018b, "<x>15</x>"), "x");
  const std::string bowtie = errorOf(replaced(kScenario2020a, "<point><x>35</x><y>33</y></point>",
                                              "<point><x>45</x><y>33</y></point><point><x>25</x><y>33</y></point>"));
  EXPECT_NE(bowtie.find("self-intersecting"), std::string::npos) << bowtie;
  const std::string occupancy = errorOf(replaced(kScenario2018b, "<trajectory>\n      <state>", "<occupancySet/>\n<trajectory>\n      <state>"));
  EXPECT_NE(occupancy.find("occupancy-set predictions are not supported"), std::string::npos) << occupancy;
  const std::string max_speed = errorOf(replaced(kScenario2020a, "<additionalValue>15.6464</additionalValue>", ""));
  expectLocated(max_speed, lineOf(kScenario2020a, "<trafficSignID>R2-1</trafficSignID>") - 1, "trafficSignElement");
}

TEST(CommonRoadReader, WindowsLineEndingsKeepLineNumbers) {
  std::string crlf;
  for (const char c : replaced(kScenario2018b, "<successor ref=\"2\"/>", "<successor ref=\"99\"/>")) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  expectLocated(errorOf(crlf), lineOf(kScenario2018b, "<successor ref=\"2\"/>"), "successor");
}

TEST(CommonRoadReader, DeepNestingIsRejectedWithoutRecursion) {
  std::string deep(kScenario2018b.substr(0, kScenario2018b.find("<x>15</x>")));
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  EXPECT_NE(errorOf(deep).find("XML syntax error"), std::string::npos);
  std::string closed(kScenario2018b);
  std::string inner;
  for (int i = 0; i < 100000; ++i) inner += "<a>";
  for (int i = 0; i < 100000; ++i) inner += "</a>";
  closed.insert(closed.find("15</x>"), inner);
  expectLocated(errorOf(closed), lineOf(kScenario2018b, "<x>15</x>"), "a");
}

TEST(CommonRoadReader, MissingFileIsAnIoError) {
  try {
    (void)readCommonRoad((kDataDir / "no_such_file.xml").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
    EXPECT_NE(std::string(e.what()).find("no_such_file.xml"), std::string::npos);
  }
  try {
    (void)readCommonRoad(kDataDir.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
}

}  // namespace
}  // namespace safeset::traffic
