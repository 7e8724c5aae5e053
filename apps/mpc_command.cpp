// `safeset mpc SPEC --out RESULT.json`: the offline design of the robust output-feedback MPC of
// Chapter 4 (or --controller CTRL.json), then closed-loop runs of the true plant under the online
// controller (jobs/mpc_job.hpp); exit 5 on any violation.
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
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/mpc_job.hpp"
#include "safeset/plot/plot.hpp"

namespace safeset::cli {
namespace {

struct MpcArgs {
  std::string spec_path;
  std::string out_path;
  std::string controller_out;
  std::string controller_in;
  int runs = 10;
  int steps = 0;
  int substeps = 5;
  std::uint64_t seed = 1;
  double deadline_ms = 0.0;  ///< 0: not given
  bool deadline_given = false;
  std::vector<int> overrun_steps;
  int trajectories = -1;  ///< -1: not given (0, or min(R, 50) with --plot)
  PlotArgs plot;
  std::string series_path;  ///< --plot-series
  Verbosity verbosity = Verbosity::Normal;
};

std::string ms(double seconds) { return std::to_string(seconds * 1e3) + " ms"; }

int runMpc(const MpcArgs& args) {
  if (args.deadline_given && !(args.deadline_ms > 0.0))
    return printError("--deadline-ms must be > 0, got " + std::to_string(args.deadline_ms),
                      static_cast<int>(ErrorCode::InvalidInput));
  const ProblemSpec spec = loadSpec(args.spec_path);
  const PlotOptions plot_options = plotOptionsFromArgs(args.plot);
  const bool plotting = !args.plot.out_path.empty() || !args.series_path.empty();
  if (!args.plot.out_path.empty()) requirePlotDims(plot_options, spec.system.nx());
  MpcJobOptions options;
  options.runs = args.runs;
  options.steps = args.steps;
  options.substeps = args.substeps;
  options.seed = args.seed;
  if (args.deadline_given) options.deadline_seconds = args.deadline_ms * 1e-3;
  options.overrun_steps = args.overrun_steps;
  options.controller_path = args.controller_in;
  options.keep_runs = args.trajectories >= 0 ? args.trajectories : (plotting ? std::min(args.runs, 50) : 0);
  if (args.verbosity != Verbosity::Quiet)
    options.progress = [](const std::string& line) { std::cerr << "safeset: mpc: " << line << std::endl; };
  const MpcJobResult result = runMpcJob(spec, options);
  if (!args.controller_out.empty())
    writeJsonFile(mpcControllerToJson(result.design, result.controller), args.controller_out, -1);
  if (!args.out_path.empty() || plotting) {
    const nlohmann::json j = mpcResultToJson(spec, result);
    if (!args.out_path.empty()) writeJsonFile(j, args.out_path);
    if (!args.plot.out_path.empty())
      writeSvgFile(plotResultsSvg({j}, plot_options, &spec, {"mpc result"}), args.plot.out_path);
    if (!args.series_path.empty())
      writeSvgFile(plotMpcTimeSeriesSvg(j, &spec, plot_options, "mpc result"), args.series_path);
  }

  std::ostream& summary = args.out_path == "-" ? std::cerr : std::cout;
  if (args.verbosity != Verbosity::Quiet || result.totalViolations() > 0) {
    int switched = 0, first_switch = -1;
    for (const MpcRunSummary& r : result.runs)
      if (r.switch_step >= 0) {
        ++switched;
        if (first_switch < 0) first_switch = r.switch_step;
      }
    summary << "violations: " << result.totalViolations() << " in " << result.runs.size() << " runs x "
            << result.steps << " steps; mode 2 reached in " << switched << " runs"
            << (first_switch >= 0 ? " (run 0: k = " + std::to_string(result.runs.front().switch_step) + ")" : "")
            << "; online step median " << ms(result.step.median) << ", p99 " << ms(result.step.p99) << ", max "
            << ms(result.step.max) << " (QP max " << ms(result.qp.max) << "); design " << result.design_seconds
            << " s" << std::endl;
  }
  if (result.totalViolations() == 0) return 0;
  return printError(std::to_string(result.runsWithViolation()) + " of " + std::to_string(result.runs.size()) +
                        " runs violate the guarantee",
                    static_cast<int>(ErrorCode::NotCertified));
}

}  // namespace

Command addMpcCommand(CLI::App& app) {
  auto args = std::make_shared<MpcArgs>();
  CLI::App* mpc = app.add_subcommand(
      "mpc", "robust output-feedback MPC (Ch. 4): offline design, then closed-loop runs; exit 5 on any violation");
  mpc->add_option("SPEC", args->spec_path, "problem spec with an 'mpc:' section")->required();
  mpc->add_option("--out,-o", args->out_path, "result JSON file ('-' for stdout)");
  mpc->add_option("--runs,-r", args->runs, "closed-loop runs R (0: the design only)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  mpc->add_option("--steps,-n", args->steps, "sampling steps T per run (default: 20 s of the plant)")
      ->check(CLI::Range(1, 10000000));
  mpc->add_option("--substeps", args->substeps, "exact sub-steps per sampling period (constraint checks between samples)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  mpc->add_option("--seed", args->seed, "random seed (initial estimates, disturbances, noise)")->capture_default_str();
  mpc->add_option_function<double>(
      "--deadline-ms",
      [args](double v) {
        args->deadline_ms = v;
        args->deadline_given = true;
      },
      "wall-clock budget of each step's QP in ms (> 0; default: the spec's deadline_ms, else dt)");
  mpc->add_option("--overrun-steps", args->overrun_steps,
                  "steps of every run whose QP gets an expired deadline (forced fallbacks, for testing)")
      ->delimiter(',');
  mpc->add_option("--controller-out", args->controller_out, "also write the design as a controller file");
  mpc->add_option("--controller", args->controller_in, "use this controller file instead of designing");
  mpc->add_option("--trajectories", args->trajectories, "keep states, estimates and inputs of the first K runs")
      ->check(CLI::Range(0, 10000000));
  mpc->add_option("--plot", args->plot.out_path,
                  "also draw the terminal set, the reachable sets of run 0's initial plan and x, x^ of the kept runs (default 50 "
                  "with a plot) into this SVG file (Fig. 4.4)");
  addDimsOption(*mpc, args->plot);
  mpc->add_option("--plot-series", args->series_path,
                  "also draw the time series of x, x^ and u of the kept runs into this SVG file (Fig. 4.5)");
  addVerbosityFlags(*mpc, args->verbosity, "");
  return {mpc, [args] { return runMpc(*args); }};
}

}  // namespace safeset::cli
