#include "safeset/jobs/traffic_job.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "safeset/core/error.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

std::string scenarioPath(const std::string& name) { return test::sourceDir() + "/data/commonroad/2018b/" + name; }

TrafficJobOptions bothOn(const std::string& name, int steps) {
  TrafficJobOptions o;
  o.scenario_path = scenarioPath(name);
  o.steps = steps;
  o.algorithm = TrafficAlgorithm::Both;
  return o;
}

void expectStepShape(const nlohmann::json& step, int horizon) {
  for (const char* key : {"k", "time_step", "t", "verdict", "first_colliding_interval", "colliding_participant",
                          "verdict_us", "total_us", "ego_us", "discarded_participants", "broad_phase_us",
                          "static_collisions", "participants"}) {
    EXPECT_TRUE(step.contains(key)) << key;
  }
  const std::string verdict = step["verdict"];
  EXPECT_TRUE(verdict == "safe" || verdict == "unsafe");
  EXPECT_EQ(step["first_colliding_interval"].is_null(), verdict == "safe");
  for (const auto& p : step["participants"]) {
    for (const char* key : {"id", "verdict", "first_colliding_interval", "deadline_reached", "parameters_changed",
                            "models_used", "models_refined", "collision_checks", "verdict_us", "total_us"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
    EXPECT_EQ(p["models_used"].size(), static_cast<std::size_t>(horizon));
    EXPECT_EQ(p["models_refined"].size(), static_cast<std::size_t>(horizon));
  }
}

TEST(TrafficJob, IntersectionBothAlgorithmsJsonShape) {
  const TrafficJobOptions options = bothOn("DEU_Muc-3_1_T-1.xml", 3);
  const TrafficJobResult result = runTrafficJob(options);
  const nlohmann::json j = trafficResultToJson(options, result);
  EXPECT_EQ(j["command"], "traffic");
  EXPECT_EQ(j["scenario"]["benchmark_id"], "DEU_Muc-3_1_T-1");
  EXPECT_EQ(j["planning_problem"], 10);
  EXPECT_EQ(j["participants"], nlohmann::json::array({1, 2, 3}));
  EXPECT_EQ(j["options"]["models"]["anytime"], nlohmann::json::array({"M1", "M2", "M3"}));
  EXPECT_EQ(j["options"]["models"]["traditional"], nlohmann::json::array({"M2", "M3"}));
  EXPECT_TRUE(j["options"]["deadline_ms"].is_null());
  EXPECT_EQ(j["trajectory"]["source"], "planner");
  EXPECT_EQ(j["trajectory"]["route"].front(), 1178);
  EXPECT_EQ(j["trajectory"]["route"].back(), 504);
  for (const char* algorithm : {"traditional", "anytime"}) {
    ASSERT_TRUE(j.contains(algorithm));
    ASSERT_EQ(j[algorithm]["steps"].size(), 3U);
    for (const auto& step : j[algorithm]["steps"]) {
      expectStepShape(step, 17);
      EXPECT_EQ(step["participants"].size(), 3U);
    }
    const auto& totals = j[algorithm]["totals"];
    EXPECT_EQ(totals["safe_steps"].get<int>() + totals["unsafe_steps"].get<int>(), 3);
    EXPECT_TRUE(totals["participants"].contains("1"));
  }
  const auto& c = j["comparison"];
  EXPECT_TRUE(c["verdicts_agree"].get<bool>());
  EXPECT_EQ(c["compared_steps"], 3);
  EXPECT_EQ(c["speedup_steps"], nlohmann::json::array({1, 2}));
  EXPECT_TRUE(c["speedup"]["overall"].is_number());
  // Participant 3 is discarded by the broad phase at k = 1, 2 (no time in either algorithm).
  EXPECT_TRUE(c["speedup"]["participants"]["2"].is_number());
  EXPECT_TRUE(c["speedup"]["participants"]["3"].is_null());
  EXPECT_TRUE(c["speedup_with_refinement"]["overall"].is_number());
  EXPECT_GT(j["anytime"]["totals"]["discarded_participant_steps"].get<int>(), 0);
  EXPECT_EQ(j["options"]["measurement_error"]["source"], "exact");
}

TEST(TrafficJob, HighwayWithM2M3LaneChangeAndTrajectoryFile) {
  TrafficJobOptions options = bothOn("DEU_A9-2_1_T-1.xml", 2);
  options.anytime_models = parseModelList("M2,M3");
  const TrafficJobResult planned = runTrafficJob(options);
  const nlohmann::json j = trafficResultToJson(options, planned);
  EXPECT_EQ(j["participants"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["trajectory"]["lane_changes"], nlohmann::json::array({true}));
  EXPECT_EQ(j["options"]["models"]["anytime"], nlohmann::json::array({"M2", "M3"}));

  // The same trajectory from a CSV file gives the same verdicts.
  const std::string csv = testing::TempDir() + "/safeset_highway_plan.csv";
  {
    std::ofstream out(csv);
    out << traffic::trajectoryToCsv(*planned.trajectory);
  }
  options.trajectory_path = csv;
  const TrafficJobResult from_file = runTrafficJob(options);
  const nlohmann::json jf = trafficResultToJson(options, from_file);
  EXPECT_EQ(jf["trajectory"]["source"], csv);
  EXPECT_FALSE(jf["trajectory"].contains("route"));
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(jf["anytime"]["steps"][k]["verdict"], j["anytime"]["steps"][k]["verdict"]);
    EXPECT_EQ(jf["traditional"]["steps"][k]["verdict"], j["traditional"]["steps"][k]["verdict"]);
  }
  std::remove(csv.c_str());
}

TEST(TrafficJob, DeadlineZeroIsUnsafeEverywhere) {
  TrafficJobOptions options = bothOn("DEU_A9-2_1_T-1.xml", 2);
  options.algorithm = TrafficAlgorithm::Anytime;
  options.deadline_ms = 0.0;
  const nlohmann::json j = trafficResultToJson(options, runTrafficJob(options));
  EXPECT_EQ(j["options"]["deadline_ms"], 0.0);
  EXPECT_FALSE(j.contains("traditional"));
  EXPECT_FALSE(j.contains("comparison"));
  for (const auto& step : j["anytime"]["steps"]) {
    EXPECT_EQ(step["verdict"], "unsafe");
    for (const auto& p : step["participants"]) EXPECT_TRUE(p["deadline_reached"].get<bool>());
  }
}

TEST(TrafficJob, OptionErrors) {
  EXPECT_EQ(parseTrafficAlgorithm("both"), TrafficAlgorithm::Both);
  EXPECT_EQ(test::codeOf([] { (void)parseTrafficAlgorithm("fast"); }), ErrorCode::InvalidInput);
  EXPECT_EQ(parseModelList("M3,M1").size(), 2U);
  EXPECT_EQ(test::codeOf([] { (void)parseModelList("M1,M4"); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)parseModelList("M1,M1"); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([] { (void)parseModelList(""); }), ErrorCode::InvalidInput);
  TrafficJobOptions options = bothOn("DEU_A9-2_1_T-1.xml", 0);
  EXPECT_EQ(test::codeOf([&] { (void)runTrafficJob(options); }), ErrorCode::InvalidInput);
  options.steps = 1;
  options.planning_problem_id = 99;
  EXPECT_EQ(test::codeOf([&] { (void)runTrafficJob(options); }), ErrorCode::InvalidInput);
  options.planning_problem_id = -1;
  options.scenario_path = "/nonexistent.xml";
  EXPECT_EQ(test::codeOf([&] { (void)runTrafficJob(options); }), ErrorCode::IoError);
}

}  // namespace
}  // namespace safeset
