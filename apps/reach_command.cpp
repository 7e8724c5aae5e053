// `safeset reach SPEC --out FILE`: closed-loop reachable sets (jobs/reach_job.hpp).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "plot_args.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/formats/spec.hpp"

namespace safeset::cli {
namespace {

struct ReachArgs {
  std::string spec_path;
  std::string out_path;
  int steps = 10;
  int taylor_order = 0;
  int max_generators = 0;
  Verbosity verbosity = Verbosity::Normal;
  PlotArgs plot;
};

std::string formatMatrix(const Matrix& m) {
  std::string out = "[";
  for (Index r = 0; r < m.rows(); ++r) {
    out += r == 0 ? "[" : ", [";
    for (Index c = 0; c < m.cols(); ++c) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%s%.6g", c == 0 ? "" : ", ", m(r, c));
      out += buffer;
    }
    out += "]";
  }
  return out + "]";
}

void printConstraintSummary(const nlohmann::json& constraints, const char* key, const char* what) {
  if (!constraints.contains(key)) return;
  std::cerr << "safeset: " << what << " constraints " << (constraints[key]["satisfied"].get<bool>() ? "" : "NOT ")
            << "satisfied by every set (worst: " << constraints[key]["worst_set"].get<std::string>() << ")\n";
}

int runReach(const ReachArgs& args) {
  const Stopwatch start;
  const ProblemSpec spec = loadSpec(args.spec_path);
  const double parse_seconds = start.seconds();
  const PlotOptions plot_options = plotOptionsFromArgs(args.plot);
  requirePlotDims(plot_options, spec.system.nx());

  ReachJobOptions options;
  options.steps = args.steps;
  options.discretization.taylor_order = args.taylor_order;
  options.max_generators = args.max_generators;
  const ReachJobResult result = computeReachJob(spec, options);
  nlohmann::json j = reachResultToJson(spec, result);
  j["timing"]["parse_s"] = parse_seconds;
  j["timing"]["total_s"] = start.seconds();
  writeJsonFile(j, args.out_path);
  if (!args.plot.out_path.empty()) {
    writeSvgFile(plotResultSvg(j, plot_options, &spec, args.out_path == "-" ? "reach" : args.out_path),
                 args.plot.out_path);
  }

  if (args.verbosity == Verbosity::Verbose) {
    std::cerr << "safeset: model: n_x = " << result.model.nx() << ", n_u = " << result.model.nu()
              << ", dt = " << result.model.system.dt << ", taylor order " << result.model.taylor_order
              << ", remainder " << result.model.remainder_norm << "\n"
              << "safeset: K = " << formatMatrix(result.K) << (result.K_from_lqr ? " (LQR)" : " (given)")
              << ", spectral radius of A_D + B_D K = " << result.closed_loop_spectral_radius << "\n";
    printConstraintSummary(j["constraints"], "state", "state");
    printConstraintSummary(j["constraints"], "input", "input");
  }
  if (args.verbosity != Verbosity::Quiet) {
    if (result.closed_loop_spectral_radius >= 1.0) {
      std::cerr << "safeset: warning: A_D + B_D K is not Schur stable (spectral radius "
                << result.closed_loop_spectral_radius << "); the sets grow without bound\n";
    }
    std::cerr << "safeset: reach: " << args.steps << " steps, " << (args.steps + 1) << " time-point and "
              << args.steps << " time-interval sets -> " << (args.out_path == "-" ? "stdout" : args.out_path) << " ("
              << j["timing"]["total_s"].get<double>() << " s)" << std::endl;
  }
  return 0;
}

}  // namespace

Command addReachCommand(CLI::App& app) {
  auto args = std::make_shared<ReachArgs>();
  CLI::App* reach = app.add_subcommand("reach", "Closed-loop reachable sets of u = K x(t_k) from the spec's initial_set");
  reach->add_option("SPEC", args->spec_path, "problem spec (YAML or JSON)")->required();
  reach->add_option("--steps,-n", args->steps, "number of sampling steps N")
      ->check(CLI::Range(1, kMaxReachSteps))
      ->capture_default_str();
  reach->add_option("--out,-o", args->out_path, "result JSON file ('-' for stdout)")->required();
  reach->add_option("--taylor-order", args->taylor_order, "Taylor order eta (0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  reach->add_option("--max-generators", args->max_generators,
                    "reduce the disturbance part of every set to this many generators (0 = exact; exact sets "
                    "grow by gen(W~) generators per step)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  reach->add_option("--plot", args->plot.out_path, "also draw the sets (and X) into this SVG file");
  addDimsOption(*reach, args->plot);
  addVerbosityFlags(*reach, args->verbosity, "print model, gain and constraint summary");
  return {reach, [args] { return runReach(*args); }};
}

}  // namespace safeset::cli
