// `safeset traffic SCENARIO.xml --out FILE`: anytime safety verification of the ego vehicle's
// trajectory in a CommonRoad scenario (Chapter 6, jobs/traffic_job.hpp).
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/jobs/traffic_job.hpp"
#include "safeset/plot/plot.hpp"

namespace safeset::cli {
namespace {

struct TrafficArgs {
  TrafficJobOptions job;
  std::string out_path;
  std::string plot_path;
  std::string trajectory_out_path;
  int plot_step = 0;
  std::string algorithm = "anytime";
  std::string figure_data = "none";
  std::string anytime_models, traditional_models;
  double deadline_ms = -1.0;
  bool no_refine = false;
  bool no_broad_phase = false;
  std::string measurement_error = "auto";
  std::vector<std::string> participant_errors;
  Verbosity verbosity = Verbosity::Normal;
};

void writeTextFile(const std::string& text, const std::string& path, const char* what) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Error(ErrorCode::IoError, path + ": cannot write the " + what);
}

void printSummary(const char* name, const nlohmann::json& v) {
  const auto& totals = v["totals"];
  std::cerr << "safeset: " << name << ": " << totals["safe_steps"].get<int>() << " safe, "
            << totals["unsafe_steps"].get<int>() << " unsafe steps; " << totals["mean_verdict_us_per_step"].get<double>()
            << " us per step until the verdict, " << totals["mean_total_us_per_step"].get<double>() << " us in all\n";
}

int runTraffic(TrafficArgs& args) {
  args.job.algorithm = parseTrafficAlgorithm(args.algorithm);
  if (!args.anytime_models.empty()) args.job.anytime_models = parseModelList(args.anytime_models, "--models");
  if (!args.traditional_models.empty()) args.job.traditional_models = parseModelList(args.traditional_models, "--traditional-models");
  if (args.deadline_ms >= 0.0) args.job.deadline_ms = args.deadline_ms;
  args.job.refine = !args.no_refine;
  args.job.broad_phase = !args.no_broad_phase;
  if (args.measurement_error != "auto") {
    args.job.measurement_error = parseMeasurementError(args.measurement_error, "--measurement-error");
  }
  for (const std::string& p : args.participant_errors) {
    const auto [id, error] = parseParticipantError(p, "--participant-error");
    require(args.job.participant_measurement_errors.emplace(id, error).second,
            "--participant-error: participant " + std::to_string(id) + " is given twice");
  }
  args.job.figure_data = parseTrafficFigureData(args.figure_data);
  require(args.plot_step >= 0 && args.plot_step < args.job.steps,
          "--plot-step: " + std::to_string(args.plot_step) + " is not in [0, --steps)");

  const TrafficJobResult result = runTrafficJob(args.job);
  const nlohmann::json j = trafficResultToJson(args.job, result);
  writeJsonFile(j, args.out_path);
  if (!args.plot_path.empty()) {
    // The figure is drawn from the result file's data, as `safeset plot` draws it.
    nlohmann::json with_figure_data;
    if (args.job.figure_data != TrafficFigureData::All) {
      TrafficJobOptions all = args.job;
      all.figure_data = TrafficFigureData::All;
      with_figure_data = trafficResultToJson(all, result);
    }
    PlotOptions options;
    options.step = args.plot_step;
    const std::string svg = plotResultSvg(with_figure_data.is_null() ? j : with_figure_data, options, nullptr,
                                          args.out_path, &result.scenario);
    writeTextFile(svg, args.plot_path, "figure");
  }
  if (!args.trajectory_out_path.empty()) {
    writeTextFile(traffic::trajectoryToCsv(*result.trajectory), args.trajectory_out_path, "trajectory");
  }

  if (args.verbosity == Verbosity::Verbose) {
    for (const char* name : {"traditional", "anytime"}) {
      if (!j.contains(name)) continue;
      for (const auto& step : j[name]["steps"]) {
        std::cerr << "safeset: " << name << " k = " << step["k"].get<int>() << ": " << step["verdict"].get<std::string>();
        if (!step["first_colliding_interval"].is_null()) {
          std::cerr << " (interval " << step["first_colliding_interval"].get<int>() << ", participant "
                    << step["colliding_participant"].get<int>() << ")";
        }
        std::cerr << ", " << step["verdict_us"].get<double>() << " us\n";
      }
    }
  }
  if (args.verbosity != Verbosity::Quiet) {
    if (j.contains("traditional")) printSummary("Alg. 6.1", j["traditional"]);
    if (j.contains("anytime")) printSummary("Alg. 6.2", j["anytime"]);
    if (j.contains("comparison")) {
      const auto& c = j["comparison"];
      std::cerr << "safeset: verdicts " << (c["verdicts_agree"].get<bool>() ? "agree" : "DISAGREE") << " on "
                << c["compared_steps"].get<int>() << " steps; speed-up of Alg. 6.2 over Alg. 6.1: "
                << c["speedup"]["overall"].dump() << "\n";
    }
    if (result.measurement_error_source != "exact") {
      const traffic::MeasurementError& e = result.measurement_error;
      std::cerr << "safeset: measurement error (" << result.measurement_error_source << "): " << e.position << " m, "
                << e.heading << " rad, " << e.speed << " m/s\n";
    }
    if (result.unsafe_from_start_by_measurement_error) {
      std::cerr << "safeset: warning: the measurement-error bounds alone make the plan unsafe from k = 0 "
                   "(it is safe there with exact states)\n";
    }
    std::cerr << "safeset: traffic -> " << (args.out_path == "-" ? "stdout" : args.out_path) << std::endl;
  }
  return 0;
}

}  // namespace

Command addTrafficCommand(CLI::App& app) {
  auto args = std::make_shared<TrafficArgs>();
  CLI::App* traffic = app.add_subcommand(
      "traffic", "Verify the ego trajectory of a CommonRoad scenario against the other participants (Alg. 6.1/6.2)");
  TrafficJobOptions& job = args->job;
  traffic->add_option("SCENARIO", job.scenario_path, "CommonRoad scenario (XML, 2018b or 2020a)")->required();
  traffic->add_option("--trajectory", job.trajectory_path,
                      "ego trajectory CSV t,x,y,theta[,v] (default: plan along the lanelet centre lines)");
  traffic->add_option("--steps,-n", job.steps, "verify time steps k = 0..N-1")
      ->check(CLI::Range(1, kMaxTrafficSteps))
      ->capture_default_str();
  traffic->add_option("--horizon", job.horizon, "prediction intervals N")
      ->check(CLI::Range(1, kMaxTrafficHorizon))
      ->capture_default_str();
  traffic->add_option("--algorithm", args->algorithm, "anytime (Alg. 6.2), traditional (Alg. 6.1) or both")
      ->check(CLI::IsMember({"anytime", "traditional", "both"}))
      ->capture_default_str();
  traffic->add_option("--deadline-ms", args->deadline_ms,
                      "Alg. 6.2 time budget per step in ms; when it passes, unverified intervals count as unsafe "
                      "(default: none)")
      ->check(CLI::Range(0.0, 1e9));
  traffic->add_option("--models", args->anytime_models, "Alg. 6.2 models, cheapest first (default M1,M2,M3)");
  traffic->add_option("--traditional-models", args->traditional_models, "Alg. 6.1 models (default M2,M3 as SPOT)");
  traffic->add_flag("--no-refine", args->no_refine,
                    "Alg. 6.2 returns at the verdict (no refinement, lines 19-23; as timed in Section 6.5)");
  traffic->add_flag("--parallel", job.parallel, "one thread per participant and step");
  traffic->add_option("--measurement-error", args->measurement_error,
                      "bounds P,H,V (m, rad, m/s) on the error of every observed state; auto: 0.2,0.05,0.5 on "
                      "recorded data (NGSIM, highD, ...), exact otherwise")
      ->capture_default_str();
  traffic->add_option("--participant-error", args->participant_errors,
                      "ID:P,H,V, bounds for one participant (repeatable; overrides --measurement-error)");
  traffic->add_flag("--no-broad-phase", args->no_broad_phase,
                    "build the models for every participant (default: first discard those that cannot reach the ego)");
  traffic->add_option("--planning-problem", job.planning_problem_id, "planning problem id (default: the first)");
  traffic->add_option("--ego-length", job.ego.length, "ego body length, m")->check(CLI::PositiveNumber)->capture_default_str();
  traffic->add_option("--ego-width", job.ego.width, "ego body width, m")->check(CLI::PositiveNumber)->capture_default_str();
  traffic->add_option("--tracking-margin", job.ego.tracking_margin, "tracking error bound added to the ego body, m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  traffic->add_option("--lane-change-s", job.planner.lane_change_duration, "planner: duration of a lane change, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  traffic->add_option("--ego-speed", job.planner.speed, "planner: speed, m/s (default: the initial speed)")
      ->check(CLI::PositiveNumber);
  traffic->add_option("--out,-o", args->out_path, "result JSON file ('-' for stdout)")->required();
  traffic->add_option("--plot", args->plot_path, "SVG figure of one step (Figs. 6.2, 6.8, 6.9)");
  traffic->add_option("--plot-step", args->plot_step, "the step k drawn by --plot")->capture_default_str();
  traffic->add_option("--figure-data", args->figure_data,
                      "what the result file records for `safeset plot`: all (every step's occupancy sets and bodies; "
                      "50-200 times larger) or none (--plot works either way)")
      ->check(CLI::IsMember({"all", "none"}))
      ->capture_default_str();
  traffic->add_option("--write-trajectory", args->trajectory_out_path, "write the ego trajectory used as CSV");
  addVerbosityFlags(*traffic, args->verbosity, "print the verdict of every step");
  return {traffic, [args] { return runTraffic(*args); }};
}

}  // namespace safeset::cli
