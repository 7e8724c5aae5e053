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
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/io/json_format.hpp"
#include "safeset/io/reach_job.hpp"
#include "safeset/io/simulate_job.hpp"
#include "safeset/io/spec.hpp"
#include "safeset/io/synth_job.hpp"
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

struct SynthArgs {
  std::string spec_path;
  std::string out_path;
  int taylor_order = 0;
  bool quiet = false;
  bool verbose = false;
};

struct SimulateArgs {
  std::string spec_path;
  std::string result_path;
  std::string out_path;
  int runs = 0;
  int steps = 0;
  int substeps = 10;
  std::uint64_t seed = 1;
  int taylor_order = 0;
  bool quiet = false;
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

int runSynth(const SynthArgs& args) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const Verbosity verbosity = args.quiet ? Verbosity::Quiet : (args.verbose ? Verbosity::Verbose : Verbosity::Normal);
  const safeset::ProblemSpec spec = safeset::loadSpec(args.spec_path);

  safeset::SynthJobOptions options;
  options.discretization.taylor_order = args.taylor_order;
  if (verbosity != Verbosity::Quiet) {
    options.progress = [](const std::string& line) { std::cerr << "safeset: synth: " << line << std::endl; };
  }
  // Throws NotCertified (exit 5) rather than return an uncertified set: nothing is written then.
  const safeset::SynthJobResult job = safeset::computeSynthJob(spec, options);
  nlohmann::json j = safeset::synthResultToJson(spec, job);
  j["timing"]["total_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  safeset::writeJsonFile(j, args.out_path);

  if (verbosity == Verbosity::Quiet) return 0;
  const std::string target = args.out_path == "-" ? "stdout" : args.out_path;
  const double seconds = j["timing"]["total_s"].get<double>();
  if (job.rci) {
    std::cerr << "safeset: synth: alg2.2: polytope with " << job.rci->safe_set.numHalfspaces() << " half-spaces after "
              << job.rci->iterations << " iterations, RCI condition holds at every vertex -> " << target << " ("
              << seconds << " s)" << std::endl;
    return 0;
  }
  const safeset::SafeSetResult& r = *job.result;
  if (verbosity == Verbosity::Verbose) {
    for (const safeset::CertificateCheck& check : r.certificate.checks) {
      std::cerr << "safeset: synth: check " << check.condition << " by (" << check.test << "): margin " << check.margin
                << (check.holds ? "" : " FAILS") << "\n";
    }
  }
  std::cerr << "safeset: synth: " << r.method << ": safe set with " << r.safe_set.numGenerators()
            << " generators, return step " << r.return_step << ", " << r.controller.correction.size()
            << " corrections; certificate: " << r.certificate.summary << " -> " << target << " (" << seconds << " s)"
            << std::endl;
  return 0;
}

int runSimulate(const SimulateArgs& args) {
  const safeset::ProblemSpec spec = safeset::loadSpec(args.spec_path);
  const safeset::SynthResultFile result = safeset::readSynthResultFile(args.result_path);
  safeset::SimulateJobOptions options;
  options.runs = args.runs;
  options.steps = args.steps;
  options.substeps = args.substeps;
  options.seed = args.seed;
  options.discretization.taylor_order = args.taylor_order;
  const safeset::SimulateJobReport report = safeset::runSimulateJob(spec, result, options);
  if (!args.out_path.empty()) {
    safeset::writeJsonFile(safeset::simulateReportToJson(spec, args.result_path, result, report), args.out_path);
  }
  // The summary goes to stdout unless the report itself does.
  std::ostream& summary = args.out_path == "-" ? std::cerr : std::cout;
  if (!args.quiet || report.totalViolations() > 0) {
    summary << "violations: " << report.totalViolations() << " (state " << report.state_violations << ", input "
            << report.input_violations << ", controller " << report.controller_violations << ") in " << report.runs
            << " runs x " << report.steps << " steps" << std::endl;
  }
  if (report.totalViolations() == 0) return 0;
  std::string first;
  if (!report.first_violations.empty()) {
    const safeset::RunViolation& v = report.first_violations.front();
    first = " (first: run " + std::to_string(v.run) + ", step " + std::to_string(v.step) + ", " + v.kind +
            (v.kind == "controller" ? ": " + v.message : ", margin " + std::to_string(v.margin)) + ")";
  }
  return printError(std::to_string(report.runs_with_violation) + " of " + std::to_string(report.runs) +
                        " runs violate the guarantee" + first,
                    static_cast<int>(safeset::ErrorCode::NotCertified));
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

  SynthArgs synth_args;
  CLI::App* synth = app.add_subcommand(
      "synth", "Safe set with an executable safety-preserving controller (the spec's synthesis section), certified");
  synth->add_option("SPEC", synth_args.spec_path, "problem spec with a synthesis section (YAML or JSON)")->required();
  synth->add_option("--out,-o", synth_args.out_path, "result JSON file ('-' for stdout)")->required();
  synth->add_option("--taylor-order", synth_args.taylor_order, "Taylor order eta (0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  CLI::Option* synth_quiet = synth->add_flag("--quiet,-q", synth_args.quiet, "print nothing but errors");
  synth->add_flag("--verbose,-v", synth_args.verbose, "also print every certificate check")->excludes(synth_quiet);

  SimulateArgs sim_args;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Monte-Carlo runs of the true plant under a synth result's controller; exit 5 on any violation");
  simulate->add_option("SPEC", sim_args.spec_path, "problem spec (the plant, X and U)")->required();
  simulate->add_option("RESULT", sim_args.result_path, "result file of 'safeset synth'")->required();
  simulate->add_option("--runs,-r", sim_args.runs, "number of runs R (initial states in the safe set)")
      ->required()
      ->check(CLI::Range(1, 10000000));
  simulate->add_option("--steps,-n", sim_args.steps, "sampling steps T per run")->required()->check(CLI::Range(1, 10000000));
  simulate->add_option("--substeps", sim_args.substeps, "sub-steps per sampling period (CT; exact, constant disturbance each)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  simulate->add_option("--seed", sim_args.seed, "random seed (initial states, disturbances)")->capture_default_str();
  simulate->add_option("--taylor-order", sim_args.taylor_order, "Taylor order eta used by synth (0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  simulate->add_option("--out,-o", sim_args.out_path, "report JSON file ('-' for stdout)");
  simulate->add_flag("--quiet,-q", sim_args.quiet, "no summary line unless there are violations");

  // CLI11 would report an unknown command as "A subcommand is required".
  const auto known = app.get_subcommands([&](CLI::App* sub) { return argc > 1 && sub->check_name(argv[1]); });
  if (argc > 1 && argv[1][0] != '-' && known.empty()) {
    return printError(std::string("unknown command '") + argv[1] + "' (commands: reach, synth, simulate; see 'safeset --help')",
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
    if (synth->parsed()) return runSynth(synth_args);
    if (simulate->parsed()) return runSimulate(sim_args);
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
