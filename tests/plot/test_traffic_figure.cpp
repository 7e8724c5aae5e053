// The figure of a traffic result file (plot/traffic_figure.hpp, `safeset plot` of a traffic
// result) on a bundled scenario: drawn from the JSON alone plus the scenario's lanelets.
#include "safeset/plot/traffic_figure.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/jobs/traffic_job.hpp"
#include "safeset/plot/plot.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

namespace fs = std::filesystem;

std::string mucPath() { return test::sourceDir() + "/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml"; }

/// DEU_Muc-3_1_T-1, 3 steps, both algorithms (computed once for all tests).
struct MucRun {
  TrafficJobOptions options;
  TrafficJobResult result;
  nlohmann::json json;
  MucRun() {
    options.scenario_path = mucPath();
    options.steps = 3;
    options.algorithm = TrafficAlgorithm::Both;
    options.figure_data = TrafficFigureData::All;
    options.broad_phase = false;  // every participant has its sets in every step
    result = runTrafficJob(options);
    json = trafficResultToJson(options, result);
  }
};

const MucRun& muc() {
  static const MucRun run;
  return run;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(TrafficFigure, ResultFileRecordsTheFigureData) {
  const nlohmann::json& j = muc().json;
  EXPECT_EQ(j["options"]["figure_data"], "all");
  for (const char* algorithm : {"traditional", "anytime"}) {
    const nlohmann::json& steps = j[algorithm]["steps"];
    ASSERT_EQ(steps.size(), 3u);
    for (const nlohmann::json& s : steps) {
      ASSERT_EQ(s["ego_occupancy"].size(), 17u) << algorithm;  // T_k^(j), j = 1..N
      for (const nlohmann::json& polygon : s["ego_occupancy"]) EXPECT_GE(polygon.size(), 3u);
      EXPECT_EQ(s["ego_body"].size(), 4u);
      EXPECT_FALSE(s["obstacle_bodies"].empty());
      for (const nlohmann::json& b : s["obstacle_bodies"]) {
        EXPECT_TRUE(b["id"].is_number_integer());
        EXPECT_EQ(b["position"].size(), 2u);
        EXPECT_FALSE(b["parts"].empty());
      }
      for (const nlohmann::json& p : s["participants"]) {
        ASSERT_EQ(p["occupancy"].size(), 17u);  // O_k^(j), j = 1..N
        for (const nlohmann::json& o : p["occupancy"]) {
          EXPECT_TRUE(o["whole_plane"].is_boolean());
          EXPECT_TRUE(o["parts"].is_array());
        }
      }
    }
  }
  // --figure-data none: the same file without the figure fields.
  TrafficJobOptions none = muc().options;
  none.figure_data = TrafficFigureData::None;
  nlohmann::json stripped = trafficResultToJson(none, muc().result);
  EXPECT_EQ(stripped["options"]["figure_data"], "none");
  nlohmann::json expected = muc().json;
  expected["options"]["figure_data"] = "none";
  expected["timing"] = stripped["timing"];
  for (const char* algorithm : {"traditional", "anytime"}) {
    for (nlohmann::json& s : expected[algorithm]["steps"]) {
      for (const char* key : {"ego_occupancy", "ego_body", "obstacle_bodies"}) s.erase(key);
      for (nlohmann::json& p : s["participants"]) p.erase("occupancy");
    }
  }
  EXPECT_EQ(stripped, expected);
  EXPECT_EQ(TrafficJobOptions{}.figure_data, TrafficFigureData::None);  // the default: small files
  EXPECT_EQ(parseTrafficFigureData("all"), TrafficFigureData::All);
  EXPECT_NE(test::invalidInputMessage([&] { (void)parseTrafficFigureData("some"); }).find("--figure-data"), std::string::npos);
}

TEST(TrafficFigure, DrawsAVerifiedStepFromTheJson) {
  const std::string svg = trafficResultSvg(muc().json, 1, "muc.json", &muc().result.scenario.lanelets);
  EXPECT_EQ(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0, true);
  EXPECT_NE(svg.find("DEU_Muc-3_1_T-1, k = 1"), std::string::npos);
  EXPECT_NE(svg.find("Alg. 6.2"), std::string::npos);  // the anytime result when both ran
  for (const char* label : {"lanelets", "occupancy of ", "ego occupancy T_k^(j)", "obstacles at t_k", "ego at t_k"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  // At least the lanelets, the 17 ego occupancies, an obstacle body and the ego body.
  EXPECT_GE(count(svg, "<polygon"), muc().result.scenario.lanelets.size() + 17 + 2);
  // Without the scenario: everything but the road.
  const std::string bare = trafficResultSvg(muc().json, 1, "muc.json");
  EXPECT_EQ(bare.find(">lanelets<"), std::string::npos);
  EXPECT_EQ(count(svg, "<polygon") - count(bare, "<polygon"), muc().result.scenario.lanelets.size());
  // The traditional result alone is drawn as Alg. 6.1.
  nlohmann::json traditional = muc().json;
  traditional.erase("anytime");
  EXPECT_NE(trafficResultSvg(traditional, 0, "muc.json").find("Alg. 6.1"), std::string::npos);
  // A title of one's own.
  EXPECT_NE(trafficResultSvg(muc().json, 0, "muc.json", nullptr, "my title").find("my title"), std::string::npos);
}

TEST(TrafficFigure, TheFileGivesTheFigureOfTrafficPlot) {
  // `safeset traffic --plot` draws plotResultSvg(the result JSON, step, scenario in memory);
  // `safeset plot r.json --step 1` reads the file and the scenario it names.
  PlotOptions options;
  options.step = 1;
  const std::string in_memory = plotResultSvg(muc().json, options, nullptr, "r.json", &muc().result.scenario);
  EXPECT_EQ(in_memory, trafficResultSvg(muc().json, 1, "r.json", &muc().result.scenario.lanelets));

  const fs::path dir = fs::temp_directory_path() / ("safeset_traffic_figure_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // The scenario path is relative to the result's directory: found beside it.
  fs::copy_file(mucPath(), dir / "muc.xml", fs::copy_options::overwrite_existing);
  nlohmann::json relative = muc().json;
  relative["scenario"]["path"] = "muc.xml";
  writeJsonFile(relative, (dir / "r.json").string());
  const PlotInputs in = loadPlotInputs({(dir / "r.json").string()});
  EXPECT_TRUE(in.notes.empty());
  ASSERT_TRUE(in.scenario.has_value());
  EXPECT_EQ(in.scenario->benchmark_id, "DEU_Muc-3_1_T-1");
  EXPECT_FALSE(in.spec.has_value());
  EXPECT_EQ(plotResultsSvg(in.files, options, nullptr, in.sources, &*in.scenario), in_memory);

  // A scenario that cannot be found: a note, the figure without the road.
  nlohmann::json missing = muc().json;
  missing["scenario"]["path"] = "nonexistent/muc.xml";
  writeJsonFile(missing, (dir / "m.json").string());
  const PlotInputs without = loadPlotInputs({(dir / "m.json").string()});
  ASSERT_EQ(without.notes.size(), 1u);
  EXPECT_NE(without.notes[0].find("nonexistent/muc.xml' was not found: the lanelets are not drawn"), std::string::npos);
  EXPECT_FALSE(without.scenario.has_value());
  EXPECT_EQ(plotResultsSvg(without.files, options, nullptr, without.sources), trafficResultSvg(muc().json, 1, "m.json"));
  fs::remove_all(dir);
}

TEST(TrafficFigure, UnverifiedStepsAndMalformedFilesAreInvalidInput) {
  const nlohmann::json& j = muc().json;
  EXPECT_NE(test::invalidInputMessage([&] { (void)trafficResultSvg(j, 3, "r.json"); })
                .find("--step: 3 is not a verified step of r.json (k = 0..2)"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([&] { (void)trafficResultSvg(j, -1, "r.json"); }).find("--step: -1 is not a verified step"),
            std::string::npos);
  PlotOptions options;
  options.step = 5;
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(j, options, nullptr, "r.json"); }).find("--step: 5"),
            std::string::npos);

  const auto messageOf = [](const nlohmann::json& file) {
    return test::invalidInputMessage([&] { (void)trafficResultSvg(file, 1, "r.json"); });
  };
  nlohmann::json bad = j;
  bad["anytime"]["steps"][1].erase("ego_occupancy");
  EXPECT_NE(messageOf(bad).find("r.json: anytime.steps[1].ego_occupancy: missing (no figure data"), std::string::npos);
  bad = j;
  bad["anytime"]["steps"][1]["ego_occupancy"][2][1] = {1.0, "y"};
  EXPECT_NE(messageOf(bad).find("r.json: anytime.steps[1].ego_occupancy[2][1]: expected a point [x, y]"),
            std::string::npos);
  bad = j;
  bad["anytime"]["steps"][1]["participants"][0]["occupancy"][4]["parts"] = "none";
  EXPECT_NE(messageOf(bad).find("r.json: anytime.steps[1].participants[0].occupancy[4].parts: expected a list"),
            std::string::npos);
  bad = j;
  bad["anytime"]["steps"][1]["obstacle_bodies"][0].erase("position");
  EXPECT_NE(messageOf(bad).find("r.json: anytime.steps[1].obstacle_bodies[0].position: missing"), std::string::npos);
  bad = j;
  bad["anytime"]["steps"][1]["verdict"] = "maybe";
  EXPECT_NE(messageOf(bad).find("r.json: anytime.steps[1].verdict"), std::string::npos);
  bad = j;
  bad.erase("scenario");
  EXPECT_NE(messageOf(bad).find("r.json: scenario: missing"), std::string::npos);
  EXPECT_NE(messageOf({{"command", "traffic"}}).find("r.json: anytime: missing"), std::string::npos);
  EXPECT_NE(messageOf(nlohmann::json::array()).find("r.json: expected a JSON object"), std::string::npos);

  // A result written with --figure-data none cannot be drawn.
  TrafficJobOptions none = muc().options;
  none.figure_data = TrafficFigureData::None;
  EXPECT_NE(messageOf(trafficResultToJson(none, muc().result)).find("--figure-data none"), std::string::npos);
}

TEST(TrafficFigure, ATrafficResultIsDrawnAlone) {
  ReachJobOptions reach;
  reach.steps = 1;
  const nlohmann::json reach_result = runReachJob(parseSpec(R"(
system: {time: discrete, A: [[0.5, 0], [0, 0.5]], B: [[1], [0]]}
constraints:
  state: {lower: [-4, -4], upper: [4, 4]}
  input: {lower: [-1], upper: [1]}
disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}
feedback: {K: [[0, 0]]}
initial_set: {center: [1, 2], generators: [[1, 0], [0, 1]]}
)", "spec.yaml"), reach);
  for (const auto& files : {std::vector<nlohmann::json>{reach_result, muc().json},
                            std::vector<nlohmann::json>{muc().json, muc().json}}) {
    EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultsSvg(files, PlotOptions{}, nullptr, {"a.json", "b.json"}); })
                  .find("is a traffic result: it is drawn alone"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace safeset
