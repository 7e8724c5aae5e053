// `safeset identify DATA.csv --method M --out MODEL.yaml`: set-membership identification of a
// conformant DT model (jobs/identify_job.hpp), written as a spec.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/spec_node.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/jobs/identify_job.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset::cli {
namespace {

struct IdentifyArgs {
  std::string data_path;
  std::string method = "box";
  std::string generators;
  std::string template_path;
  std::string out_path;
  double dt = 1.0;
  Verbosity verbosity = Verbosity::Normal;
};

void printMatrix(const char* name, const Matrix& m) {
  std::cerr << "safeset: " << name << " =";
  for (Index r = 0; r < m.rows(); ++r) {
    std::cerr << (r == 0 ? " [" : "; ");
    for (Index c = 0; c < m.cols(); ++c) std::fprintf(stderr, "%s%.6g", c == 0 ? "" : ", ", m(r, c));
  }
  std::cerr << "]\n";
}

int runIdentify(const IdentifyArgs& args) {
  const Stopwatch start;
  const TransitionData data = loadTransitionCsv(args.data_path);
  IdentifyJobOptions options;
  options.method = identificationMethodFromString(args.method);
  options.generators = args.generators;
  options.dt = args.dt;
  if (!args.template_path.empty()) {
    options.template_text = readTextFile(args.template_path);
    options.template_source = args.template_path;
  }
  const IdentifyJobResult result = computeIdentifyJob(data, options);
  if (args.out_path == "-") {
    std::cout << result.spec.text << std::flush;
    if (!std::cout) throw Error(ErrorCode::IoError, "cannot write to standard output");
  } else {
    writeTextFileAtomically(args.out_path, result.spec.text);
  }

  const IdentifiedModel& m = result.model;
  if (args.verbosity == Verbosity::Verbose) {
    printMatrix("A_D", m.A_D);
    printMatrix("B_D", m.B_D);
    const Interval hull = m.W.intervalHull();
    printMatrix("W_D lower", hull.lower().transpose());
    printMatrix("W_D upper", hull.upper().transpose());
    std::cerr << "safeset: solver " << m.solve.solver << ", " << m.solve.iterations << " iterations, "
              << m.solve.num_variables << " variables, " << m.solve.num_constraints << " rows, solve "
              << m.solve.solve_seconds << " s\n";
  }
  if (args.verbosity != Verbosity::Quiet) {
    std::cerr << "safeset: identify: " << toString(m.method) << " " << reference(m.method) << ", "
              << data.numSamples() << " samples, n_x = " << data.nx() << ", n_u = " << data.nu() << ": W_D with "
              << m.W.numGenerators() << " generators";
    if (m.volume) std::cerr << ", volume " << *m.volume;
    if (m.state_scaling) std::cerr << ", s_X " << *m.state_scaling;
    std::cerr << "; conformance: " << m.conformance.samples << " samples inside, margin " << m.conformance.margin()
              << " (tolerance " << m.conformance.tolerance << ") -> " << (args.out_path == "-" ? "stdout" : args.out_path)
              << " (" << m.seconds << " s identification, " << start.seconds() << " s in all)" << std::endl;
  }
  return 0;
}

}  // namespace

Command addIdentifyCommand(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "identify", "Set-membership identification (Sec. 5.3) of a conformant DT model from data, written as a spec");
  sub->add_option("DATA", args->data_path, "training data CSV: header x1..,u1..,x1_next..; one sample per line")
      ->required();
  sub->add_option("--method,-m", args->method, "box (5.6) | parallelotope (5.5) | zonotope (5.7) | lls (baseline)")
      ->capture_default_str();
  sub->add_option("--generators", args->generators,
                  "G_fixed of --method zonotope: identity | half_circle:P | half_sphere:P[:SEED]");
  sub->add_option("--template", args->template_path,
                  "YAML with the other spec sections (constraints, feedback, synthesis, ...), copied into the output");
  sub->add_option("--dt", args->dt, "sampling period of the data [s], written as system.dt")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--out,-o", args->out_path, "spec YAML file to write ('-' for stdout)")->required();
  addVerbosityFlags(*sub, args->verbosity, "print A_D, B_D, the box of W_D and the solver's statistics");
  return {sub, [args] { return runIdentify(*args); }};
}

}  // namespace safeset::cli
