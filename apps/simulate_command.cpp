// `safeset simulate SPEC RESULT --runs R --steps T`: Monte-Carlo runs of the true plant under a
// synth result's controller (jobs/simulate_job.hpp); exit 5 on any violation.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "plot_args.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"

namespace safeset::cli {
namespace {

struct SimulateArgs {
  std::string spec_path;
  std::string result_path;
  std::string out_path;
  int runs = 0;
  int steps = 0;
  int substeps = 10;
  std::uint64_t seed = 1;
  int taylor_order = 0;
  int trajectories = -1;  ///< -1: not given (0, or min(R, 50) with --plot)
  Verbosity verbosity = Verbosity::Normal;
  PlotArgs plot;
};

int runSimulate(const SimulateArgs& args) {
  const ProblemSpec spec = loadSpec(args.spec_path);
  const SynthResultFile result = readSynthResultFile(args.result_path);
  PlotOptions plot_options = plotOptionsFromArgs(args.plot);
  plot_options.discretization.taylor_order = args.taylor_order;
  requirePlotDims(plot_options, spec.system.nx());
  SimulateJobOptions options;
  options.runs = args.runs;
  options.steps = args.steps;
  options.substeps = args.substeps;
  options.seed = args.seed;
  options.discretization.taylor_order = args.taylor_order;
  const bool plotting = !args.plot.out_path.empty();
  if (args.verbosity != Verbosity::Quiet) {
    options.progress = [](const std::string& line) { std::cerr << "safeset: simulate: " << line << std::endl; };
  }
  options.keep_trajectories = args.trajectories >= 0 ? args.trajectories : (plotting ? std::min(args.runs, 50) : 0);
  const SimulateJobReport report = runSimulateJob(spec, result, options);
  if (!args.out_path.empty() || plotting) {
    const nlohmann::json j = simulateReportToJson(spec, args.result_path, result, report);
    if (!args.out_path.empty()) writeJsonFile(j, args.out_path);
    if (plotting) {
      std::vector<nlohmann::json> files = {readJsonFile(args.result_path)};
      if (options.keep_trajectories > 0) files.push_back(j);  // --trajectories 0: the sets only
      writeSvgFile(plotResultsSvg(files, plot_options, &spec, {args.result_path, "simulate report"}),
                   args.plot.out_path);
    }
  }
  // The summary goes to stdout unless the report itself does.
  std::ostream& summary = args.out_path == "-" ? std::cerr : std::cout;
  if (args.verbosity != Verbosity::Quiet || report.totalViolations() > 0) {
    summary << "violations: " << report.totalViolations() << " (state " << report.state_violations << ", input "
            << report.input_violations << ", controller " << report.controller_violations << ") in " << report.runs
            << " runs x " << report.steps << " steps" << std::endl;
  }
  if (args.verbosity == Verbosity::Verbose) {
    summary << "worst margins: state " << report.worst_state_margin << ", input " << report.worst_input_margin
            << " (" << report.seconds << " s)" << std::endl;
  }
  if (report.totalViolations() == 0) return 0;
  std::string first;
  if (!report.first_violations.empty()) {
    const RunViolation& v = report.first_violations.front();
    first = " (first: run " + std::to_string(v.run) + ", step " + std::to_string(v.step) + ", " + v.kind +
            (v.kind == "controller" ? ": " + v.message : ", margin " + std::to_string(v.margin)) + ")";
  }
  return printError(std::to_string(report.runs_with_violation) + " of " + std::to_string(report.runs) +
                        " runs violate the guarantee" + first,
                    static_cast<int>(ErrorCode::NotCertified));
}

}  // namespace

Command addSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Monte-Carlo runs of the true plant under a synth result's controller; exit 5 on any violation");
  simulate->add_option("SPEC", args->spec_path, "problem spec (the plant, X and U)")->required();
  simulate->add_option("RESULT", args->result_path, "result file of 'safeset synth'")->required();
  simulate->add_option("--runs,-r", args->runs, "number of runs R (initial states in the safe set)")
      ->required()
      ->check(CLI::Range(1, 10000000));
  simulate->add_option("--steps,-n", args->steps, "sampling steps T per run")->required()->check(CLI::Range(1, 10000000));
  simulate->add_option("--substeps", args->substeps, "sub-steps per sampling period (CT; exact, constant disturbance each)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  simulate->add_option("--seed", args->seed, "random seed (initial states, disturbances)")->capture_default_str();
  simulate->add_option("--taylor-order", args->taylor_order, "Taylor order eta used by synth (0 = the one the result records; results without system.taylor_order: 0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  simulate->add_option("--out,-o", args->out_path, "report JSON file ('-' for stdout)");
  simulate->add_option("--trajectories", args->trajectories,
                       "keep the states of the first K runs in the report (default 0; min(R, 50) with --plot)")
      ->check(CLI::Range(0, 10000000));
  simulate->add_option("--plot", args->plot.out_path,
                       "also draw X, the safe set, its reachable sets and the kept trajectories into this SVG file");
  addDimsOption(*simulate, args->plot);
  addVerbosityFlags(*simulate, args->verbosity, "also print the worst state and input margins");
  return {simulate, [args] { return runSimulate(*args); }};
}

}  // namespace safeset::cli
