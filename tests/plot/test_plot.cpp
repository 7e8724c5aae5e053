// Plots of result files (plot/plot.hpp): exact projections, where the sets land in pixels,
// labels, and the errors of bad dims and malformed files.
#include "safeset/plot/plot.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "safeset/core/error.hpp"
#include "test_support.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "source_dir.hpp"

namespace safeset {
namespace {

const char* kSpec3 = R"(
system: {time: discrete, A: [[0.5, 0, 0], [0, 0.5, 0], [0, 0, 0.5]], B: [[1], [0], [0]]}
constraints:
  state: {lower: [-4, -4, -4], upper: [4, 4, 4]}
  input: {lower: [-1], upper: [1]}
disturbance: {lower: [-0.1, -0.1, -0.1], upper: [0.1, 0.1, 0.1]}
feedback: {K: [[0, 0, 0]]}
initial_set: {center: [1, 2, 3], generators: [[1, 0, 0], [0, 1, 1]]}
names: {states: [position, velocity, accel]}
)";

/// The world -> pixel map of panel `index` read back from the SVG's data attributes.
PanelTransform transformFromSvg(const std::string& svg, int index) {
  const std::string tag = "<g id=\"panel" + std::to_string(index) + "\" data-view=\"";
  const std::size_t at = svg.find(tag);
  EXPECT_NE(at, std::string::npos);
  PanelTransform t;
  std::istringstream view(svg.substr(at + tag.size()));
  view >> t.view.x_min >> t.view.x_max >> t.view.y_min >> t.view.y_max;
  const std::string area = "data-plot-area=\"";
  std::istringstream rect(svg.substr(svg.find(area, at) + area.size()));
  rect >> t.left >> t.top >> t.width >> t.height;
  return t;
}

std::string pixelText(const PanelTransform& t, double x, double y) {
  const Point2 p = t.toPixel(Point2{x, y});
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f,%.2f", p.x, p.y);
  return buffer;
}

TEST(Plot, ProjectsAZonotopeExactly) {
  Vector c(3);
  c << 1, 2, 3;
  Matrix g(3, 2);
  g << 1, 0, 0, 1, 0, 1;
  const std::vector<Point2> v = projectZonotope(Zonotope(c, g), 0, 2);
  ASSERT_EQ(v.size(), 4u);  // the square [0, 2] x [2, 4]
  for (const Point2& p : v) {
    EXPECT_NEAR(std::abs(p.x - 1.0), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(p.y - 3.0), 1.0, 1e-12);
  }
}

TEST(Plot, ProjectsPolytopesExactlyWhenItCan) {
  // A 4-D box: a product, exact.
  Matrix H(8, 4);
  H << Matrix::Identity(4, 4), -Matrix::Identity(4, 4);
  Vector h(8);
  h << 1, 2, 3, 4, 1, 2, 3, 4;
  const ProjectedPolytope box = projectPolytope(HPolytope(H, h), 1, 3);
  EXPECT_TRUE(box.exact);
  ASSERT_EQ(box.vertices.size(), 4u);
  for (const Point2& p : box.vertices) {
    EXPECT_NEAR(std::abs(p.x), 2.0, 1e-9);
    EXPECT_NEAR(std::abs(p.y), 4.0, 1e-9);
  }
  // The 3-D cross-polytope |x| + |y| + |z| <= 1: its projection onto (x, z) is the diamond.
  Matrix O(8, 3);
  Vector o = Vector::Ones(8);
  for (int r = 0; r < 8; ++r) O.row(r) << ((r & 1) ? 1 : -1), ((r & 2) ? 1 : -1), ((r & 4) ? 1 : -1);
  const ProjectedPolytope diamond = projectPolytope(HPolytope(O, o), 0, 2);
  EXPECT_TRUE(diamond.exact);
  ASSERT_EQ(diamond.vertices.size(), 4u);
  for (const Point2& p : diamond.vertices) EXPECT_NEAR(std::abs(p.x) + std::abs(p.y), 1.0, 1e-9);
  // A coupled 4-D polytope: only the bounds of its projection, by LP.
  Matrix C(10, 4);
  Vector ch = Vector::Ones(10);
  C << Matrix::Identity(4, 4), -Matrix::Identity(4, 4), Matrix::Ones(1, 4), -Matrix::Ones(1, 4);
  const ProjectedPolytope bounds = projectPolytope(HPolytope(C, ch), 0, 1);
  EXPECT_FALSE(bounds.exact);
  ASSERT_EQ(bounds.vertices.size(), 4u);
  for (const Point2& p : bounds.vertices) {
    EXPECT_NEAR(std::abs(p.x), 1.0, 1e-7);
    EXPECT_NEAR(std::abs(p.y), 1.0, 1e-7);
  }
}

TEST(Plot, ReachResultLandsWhereTheNumbersSay) {
  const ProblemSpec spec = parseSpec(kSpec3, "spec3.yaml");
  ReachJobOptions reach;
  reach.steps = 3;
  const nlohmann::json result = runReachJob(spec, reach);
  PlotOptions options;
  options.dims = {{0, 2}};
  const std::string svg = plotResultSvg(result, options, &spec, "reach.json");
  const PanelTransform t = transformFromSvg(svg, 0);
  // The initial set <(1, 2, 3), [(1, 0, 0), (0, 1, 1)]> projects onto (x_1, x_3) as [0, 2] x [2, 4].
  for (const auto& [x, y] : {std::pair{0.0, 2.0}, {2.0, 2.0}, {2.0, 4.0}, {0.0, 4.0}}) {
    EXPECT_NE(svg.find(pixelText(t, x, y)), std::string::npos) << x << ", " << y;
  }
  // X = [-4, 4]^3: its projection's corners.
  for (const auto& [x, y] : {std::pair{-4.0, -4.0}, {4.0, -4.0}, {4.0, 4.0}, {-4.0, 4.0}}) {
    EXPECT_NE(svg.find(pixelText(t, x, y)), std::string::npos) << x << ", " << y;
  }
  // Labels from the spec's state names; DT: time-point sets only.
  EXPECT_NE(svg.find(">position</text>"), std::string::npos);
  EXPECT_NE(svg.find(">accel</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">velocity</text>"), std::string::npos);
  EXPECT_NE(svg.find("R(t_k), k = 0..3"), std::string::npos);
  EXPECT_NE(svg.find("constraint set X"), std::string::npos);
}

TEST(Plot, GridOfPanelsAndDefaultLabels) {
  ProblemSpec spec = parseSpec(kSpec3, "spec3.yaml");
  spec.state_names.reset();
  ReachJobOptions reach;
  reach.steps = 2;
  nlohmann::json result = runReachJob(spec, reach);
  result.erase("names");
  PlotOptions options;
  options.dims = {{0, 1}, {0, 2}, {1, 2}, {2, 0}};
  const std::string svg = plotResultSvg(result, options, nullptr, "reach.json");
  EXPECT_NE(svg.find("id=\"panel3\""), std::string::npos);  // 2 rows of 3
  EXPECT_EQ(svg.find("id=\"panel4\""), std::string::npos);
  EXPECT_NE(svg.find(">x_3</text>"), std::string::npos);
  EXPECT_EQ(svg.find("constraint set X"), std::string::npos);  // no spec: no X
}

TEST(Plot, BadDimsAreInvalidInput) {
  const ProblemSpec spec = parseSpec(kSpec3, "spec3.yaml");
  ReachJobOptions reach;
  reach.steps = 1;
  const nlohmann::json result = runReachJob(spec, reach);
  PlotOptions options;
  options.dims = {{0, 3}};
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(result, options, &spec); }).find("--dims: dimensions 1,4 out of range"),
            std::string::npos);
  options.dims = {{1, 1}};
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(result, options, &spec); }).find("must differ"),
            std::string::npos);
  EXPECT_NO_THROW(requirePlotDims(PlotOptions{}, 2));
  options.dims = {{0, 2}};
  EXPECT_NE(test::invalidInputMessage([&] { requirePlotDims(options, 2); }).find("--dims"), std::string::npos);
  EXPECT_EQ(parseDimsPair("2,3"), (std::pair<Index, Index>{1, 2}));
  for (const char* bad : {"1", "1,1", "0,2", "a,b", "1,2,3", "", ",2", "-1,2"}) {
    EXPECT_NE(test::invalidInputMessage([&] { (void)parseDimsPair(bad); }).find("--dims"), std::string::npos) << bad;
  }
}

TEST(Plot, MalformedFilesAreInvalidInputNamingTheField) {
  PlotOptions options;
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(nlohmann::json::array(), options, nullptr, "a.json"); })
                .find("a.json: expected a JSON object"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(nlohmann::json::object(), options, nullptr, "a.json"); })
                .find("a.json: command: missing"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg({{"command", "traffic"}}, options, nullptr, "a.json"); })
                .find("a.json: anytime: missing"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg({{"command", "filter"}}, options, nullptr, "a.json"); })
                .find("'filter' cannot be plotted"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg({{"command", "simulate"}}, options, nullptr, "s.json"); })
                .find("--trajectories"),
            std::string::npos);
  const nlohmann::json bad_states = {{"command", "simulate"},
                                     {"trajectories", {{{"run", 0}, {"states", {{0.0, "x"}}}}}}};
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(bad_states, options, nullptr, "s.json"); })
                .find("s.json: trajectories[0].states[0]"),
            std::string::npos);
  const ProblemSpec spec = parseSpec(kSpec3, "spec3.yaml");
  ReachJobOptions reach;
  reach.steps = 1;
  nlohmann::json result = runReachJob(spec, reach);
  result["time_point"][1] = "not a set";
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotResultSvg(result, options, nullptr, "r.json"); }).find("r.json"),
            std::string::npos);
}

TEST(Plot, TrajectoriesAreDrawnWithStartMarkersAndViolationsInRed) {
  const nlohmann::json report = {
      {"command", "simulate"},
      {"first_violations", {{{"run", 1}, {"step", 0}, {"kind", "state"}}}},
      {"trajectories",
       {{{"run", 0}, {"states", {{0.0, 0.0}, {1.0, 1.0}}}, {"substates", {{0.0, 0.0}, {0.5, 0.2}, {1.0, 1.0}}}},
        {{"run", 1}, {"states", {{0.0, 1.0}, {1.0, 0.0}}}, {"substates", nlohmann::json::array()}}}}};
  PlotOptions options;
  const std::string svg = plotResultSvg(report, options, nullptr, "s.json");
  const PanelTransform t = transformFromSvg(svg, 0);
  // Run 0 through its sub-step states, run 1 (DT form) through its states, in red.
  const std::string run0 = pixelText(t, 0.0, 0.0) + " " + pixelText(t, 0.5, 0.2) + " " + pixelText(t, 1.0, 1.0);
  EXPECT_NE(svg.find(run0), std::string::npos);
  const std::size_t run1 = svg.find(pixelText(t, 0.0, 1.0) + " " + pixelText(t, 1.0, 0.0));
  ASSERT_NE(run1, std::string::npos);
  EXPECT_NE(svg.substr(run1, 200).find("stroke=\"#d21414\""), std::string::npos);
  EXPECT_NE(svg.find("trajectory with a violation"), std::string::npos);
  EXPECT_NE(svg.find("2 simulated trajectories"), std::string::npos);
  options.max_trajectories = 1;
  EXPECT_NE(plotResultSvg(report, options).find("1 simulated trajectories"), std::string::npos);
}

TEST(Plot, FindsReferencedFilesBesideTheResult) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("safeset_plot_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  { std::ofstream(dir / "sub" / "spec.yaml") << kSpec3; }
  const nlohmann::json result = {{"command", "reach"}, {"spec", "sub/spec.yaml"}};
  const auto found = findReferencedFile(result, "spec", (dir / "r.json").string());
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(fs::path(*found), dir / "sub" / "spec.yaml");
  EXPECT_FALSE(findReferencedFile(result, "spec", "/nonexistent/r.json").has_value());
  EXPECT_FALSE(findReferencedFile(result, "result", (dir / "r.json").string()).has_value());
  fs::remove_all(dir);
}

TEST(Plot, SimulateReportThinsLongTrajectoriesAndPlotsThem) {
  const ProblemSpec spec = loadSpec(test::sourceDir() + "/examples/double_integrator_ct/alg3.3.yaml");
  const nlohmann::json synth = synthResultToJson(spec, computeSynthJob(spec, {}));
  const SynthResultFile file = synthResultFromJson(synth, "r.json");
  SimulateJobOptions options;
  options.runs = 1;
  options.steps = 2100;
  options.substeps = 10;  // 21001 sub-step states > kMaxReportedSubstates
  options.keep_trajectories = 1;
  const SimulateJobReport report = runSimulateJob(spec, file, options);
  const nlohmann::json j = simulateReportToJson(spec, "r.json", file, report);
  const nlohmann::json& t = j["trajectories"][0];
  EXPECT_EQ(t["substate_stride"], 2);
  EXPECT_EQ(t["substates"].size(), 10501u);  // every 2nd of 21001, the last included
  EXPECT_EQ(t["substates"].back(), vectorToJson(report.trajectories[0].substates.back()));
  EXPECT_EQ(t["states"].size(), 2101u);
  PlotOptions plot;
  plot.max_steps = 0;
  const std::string svg = plotResultsSvg({synth, j}, plot, &spec, {"r.json", "s.json"});
  EXPECT_NE(svg.find("1 simulated trajectories"), std::string::npos);
  EXPECT_NE(svg.find("safe set S"), std::string::npos);
  EXPECT_NE(svg.find(">position</text>"), std::string::npos);
}

TEST(Plot, MpcResultAndItsTimeSeries) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "command": "mpc",
    "design": {"dt": 0.5, "terminal_set": {"center": [0, 0], "generators": [[1, 0], [0, 1]]}},
    "trajectories": [{"run": 0, "states": [[1, 2], [0.5, 1], [0, 0]], "estimates": [[1.1, 2], [0.4, 1], [0, 0.1]],
                      "inputs": [[-1], [-0.5]]}]})");
  const std::string figure = plotResultSvg(j, PlotOptions{}, nullptr, "mpc.json");
  EXPECT_NE(figure.find("terminal set Z*(t_N)"), std::string::npos);
  EXPECT_NE(figure.find("1 runs: x(t_k)"), std::string::npos);
  const std::string series = plotMpcTimeSeriesSvg(j, nullptr, PlotOptions{}, "mpc.json");
  EXPECT_NE(series.find("t [s]"), std::string::npos);
  EXPECT_NE(series.find("x_2"), std::string::npos);
  EXPECT_NE(series.find("u_1"), std::string::npos);
  nlohmann::json bare = j;
  bare.erase("trajectories");
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotMpcTimeSeriesSvg(bare, nullptr, PlotOptions{}, "mpc.json"); })
                .find("mpc.json: trajectories: missing"),
            std::string::npos);
  EXPECT_EQ(test::codeOf([&] { (void)plotMpcTimeSeriesSvg(nlohmann::json::object(), nullptr, PlotOptions{}); }),
            ErrorCode::InvalidInput);
}

TEST(Plot, FilterResultUpdatesAndBounds) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "command": "filter", "steps": 1000,
    "identification": {"W_D": {"lower": [-0.03, -0.02], "upper": [0.03, 0.02]}},
    "updates": [{"start_step": 5, "W_D": {"lower": [-0.035, -0.02], "upper": [0.03, 0.02]}},
                {"start_step": 300, "W_D": {"lower": [-0.035, -0.02], "upper": [0.031, 0.025]}}]})");
  const std::string svg = plotFilterUpdatesSvg(j, nullptr, PlotOptions{}, "filter.json");
  EXPECT_NE(svg.find("log10 t [s]"), std::string::npos);
  EXPECT_NE(svg.find("W_D bounds, x_2"), std::string::npos);
  EXPECT_NE(svg.find("upper bound of W_D"), std::string::npos);
  nlohmann::json bare = j;
  bare.erase("identification");
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotFilterUpdatesSvg(bare, nullptr, PlotOptions{}, "filter.json"); })
                .find("filter.json: identification.W_D: missing"),
            std::string::npos);
}

TEST(Plot, FilterResultDesiredAndAppliedInput) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "command": "filter", "design": {"k_x0": 3},
    "updates": [{"installed_step": 2}],
    "trajectory": {"states": [[0, 0], [1, 0], [1, 1]], "desired": [[0.5], [2.0], [1.0]],
                   "applied": [[0.1], [1.5], [1.0]]}})");
  const std::string svg = plotFilterInputsSvg(j, nullptr, PlotOptions{}, "filter.json");
  EXPECT_NE(svg.find("desired input"), std::string::npos);
  EXPECT_NE(svg.find("intervention"), std::string::npos);
  EXPECT_NE(svg.find("model update installed"), std::string::npos);
  EXPECT_NE(svg.find("u_1"), std::string::npos);
  nlohmann::json bare = j;
  bare.erase("trajectory");
  EXPECT_NE(test::invalidInputMessage([&] { (void)plotFilterInputsSvg(bare, nullptr, PlotOptions{}, "filter.json"); })
                .find("filter.json: trajectory: missing"),
            std::string::npos);
  EXPECT_EQ(test::codeOf([&] { (void)plotFilterInputsSvg(nlohmann::json::object(), nullptr, PlotOptions{}); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
