// The `safeset` command-line tool. Kept thin: every command is a job of the io layer
// (include/safeset/io/), so its logic is tested there.
//
// Exit codes: 0 success; otherwise the safeset::ErrorCode of the failure (2 invalid input,
// including command-line errors; 3 infeasible; 4 solver failure; 5 not certified; 6 I/O;
// 70 internal). Errors are one line on stderr: "safeset: error: <message>".
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/io/json_format.hpp"
#include "safeset/io/reach_job.hpp"
#include "safeset/io/spec.hpp"
#include "safeset/io/version.hpp"

namespace {

enum class Verbosity { Quiet, Normal, Verbose };

struct ReachArgs {
  std::string spec_path;
  std::string out_path;
  int steps = 10;
  int taylor_order = 0;
  int max_generators = 0;
  bool quiet = false;
  bool verbose = false;
};

int printError(const std::string& message, int code) {
  std::string line = message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "safeset: error: " << line << std::endl;
  return code;
}

std::string formatMatrix(const safeset::Matrix& m) {
  std::string out = "[";
  for (safeset::Index r = 0; r < m.rows(); ++r) {
    out += r == 0 ? "[" : ", [";
    for (safeset::Index c = 0; c < m.cols(); ++c) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%s%.6g", c == 0 ? "" : ", ", m(r, c));
      out += buffer;
    }
    out += "]";
  }
  return out + "]";
}

int runReach(const ReachArgs& args) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const Verbosity verbosity = args.quiet ? Verbosity::Quiet : (args.verbose ? Verbosity::Verbose : Verbosity::Normal);

  const safeset::ProblemSpec spec = safeset::loadSpec(args.spec_path);
  const double parse_seconds = std::chrono::duration<double>(Clock::now() - start).count();

  safeset::ReachJobOptions options;
  options.steps = args.steps;
  options.discretization.taylor_order = args.taylor_order;
  options.max_generators = args.max_generators;
  const safeset::ReachJobResult result = safeset::computeReachJob(spec, options);
  nlohmann::json j = safeset::reachResultToJson(spec, result);
  j["timing"]["parse_s"] = parse_seconds;
  j["timing"]["total_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  safeset::writeJsonFile(j, args.out_path);

  if (verbosity == Verbosity::Verbose) {
    std::cerr << "safeset: model: n_x = " << result.model.nx() << ", n_u = " << result.model.nu()
              << ", dt = " << result.model.system.dt << ", taylor order " << result.model.taylor_order
              << ", remainder " << result.model.remainder_norm << "\n"
              << "safeset: K = " << formatMatrix(result.K) << (result.K_from_lqr ? " (LQR)" : " (given)")
              << ", spectral radius of A_D + B_D K = " << result.closed_loop_spectral_radius << "\n";
    if (j["constraints"].contains("state")) {
      std::cerr << "safeset: state constraints " << (j["constraints"]["state"]["satisfied"].get<bool>() ? "" : "NOT ")
                << "satisfied by every set (worst: " << j["constraints"]["state"]["worst_set"].get<std::string>()
                << ")\n";
    }
    if (j["constraints"].contains("input")) {
      std::cerr << "safeset: input constraints " << (j["constraints"]["input"]["satisfied"].get<bool>() ? "" : "NOT ")
                << "satisfied by every set (worst: " << j["constraints"]["input"]["worst_set"].get<std::string>()
                << ")\n";
    }
  }
  if (verbosity != Verbosity::Quiet) {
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

int main(int argc, char** argv) {
  CLI::App app{"safeset: reachable sets and safe sets of linear sampled-data systems"};
  app.set_version_flag("--version", std::string(safeset::safesetVersion()));
  app.require_subcommand(1);

  ReachArgs reach_args;
  CLI::App* reach = app.add_subcommand("reach", "Closed-loop reachable sets of u = K x(t_k) from the spec's initial_set");
  reach->add_option("SPEC", reach_args.spec_path, "problem spec (YAML or JSON)")->required();
  reach->add_option("--steps,-n", reach_args.steps, "number of sampling steps N")
      ->check(CLI::Range(1, safeset::kMaxReachSteps))
      ->capture_default_str();
  reach->add_option("--out,-o", reach_args.out_path, "result JSON file ('-' for stdout)")->required();
  reach->add_option("--taylor-order", reach_args.taylor_order, "Taylor order eta (0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  reach->add_option("--max-generators", reach_args.max_generators,
                    "reduce the disturbance part of every set to this many generators (0 = exact; exact sets "
                    "grow by gen(W~) generators per step)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI::Option* quiet = reach->add_flag("--quiet,-q", reach_args.quiet, "print nothing but errors");
  reach->add_flag("--verbose,-v", reach_args.verbose, "print model, gain and constraint summary")->excludes(quiet);

  // CLI11 would report an unknown command as "A subcommand is required".
  const auto known = app.get_subcommands([&](CLI::App* sub) { return argc > 1 && sub->check_name(argv[1]); });
  if (argc > 1 && argv[1][0] != '-' && known.empty()) {
    return printError(std::string("unknown command '") + argv[1] + "' (commands: reach; see 'safeset --help')",
                      static_cast<int>(safeset::ErrorCode::InvalidInput));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return printError(std::string(e.what()) + " (see 'safeset --help')", static_cast<int>(safeset::ErrorCode::InvalidInput));
  }

  try {
    if (reach->parsed()) return runReach(reach_args);
    return printError("no command given (see 'safeset --help')", static_cast<int>(safeset::ErrorCode::InvalidInput));
  } catch (const safeset::Error& e) {
    return printError(e.what(), static_cast<int>(e.code()));
  } catch (const std::bad_alloc&) {
    return printError("out of memory", static_cast<int>(safeset::ErrorCode::Internal));
  } catch (const std::exception& e) {
    return printError(std::string("internal error: ") + e.what(), static_cast<int>(safeset::ErrorCode::Internal));
  } catch (...) {
    return printError("internal error: unknown exception", static_cast<int>(safeset::ErrorCode::Internal));
  }
}
