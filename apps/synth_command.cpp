// `safeset synth SPEC --out FILE`: certified safe set with its controller (jobs/synth_job.hpp).
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "plot_args.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "safeset/jobs/synthesis_methods.hpp"

namespace safeset::cli {
namespace {

struct SynthArgs {
  std::string spec_path;
  std::string out_path;
  int taylor_order = 0;
  Verbosity verbosity = Verbosity::Normal;
  PlotArgs plot;
};

int runSynth(const SynthArgs& args) {
  const Stopwatch start;
  const ProblemSpec spec = loadSpec(args.spec_path);
  PlotOptions plot_options = plotOptionsFromArgs(args.plot);
  plot_options.discretization.taylor_order = args.taylor_order;
  requirePlotDims(plot_options, spec.system.nx());

  SynthJobOptions options;
  options.discretization.taylor_order = args.taylor_order;
  if (args.verbosity != Verbosity::Quiet) {
    options.progress = [](const std::string& line) { std::cerr << "safeset: synth: " << line << std::endl; };
  }
  // Throws NotCertified (exit 5) rather than return an uncertified set: nothing is written then.
  const SynthJobResult job = computeSynthJob(spec, options);
  nlohmann::json j = synthResultToJson(spec, job);
  j["timing"]["total_s"] = start.seconds();
  writeJsonFile(j, args.out_path);
  if (!args.plot.out_path.empty()) {
    writeSvgFile(plotResultSvg(j, plot_options, &spec, args.out_path == "-" ? "synth" : args.out_path),
                 args.plot.out_path);
  }

  if (args.verbosity == Verbosity::Quiet) return 0;
  const std::string target = args.out_path == "-" ? "stdout" : args.out_path;
  const double seconds = j["timing"]["total_s"].get<double>();
  if (job.rci) {
    std::cerr << "safeset: synth: alg2.2: polytope with " << job.rci->safe_set.numHalfspaces() << " half-spaces after "
              << job.rci->iterations << " iterations, RCI condition holds at every vertex -> " << target << " ("
              << seconds << " s)" << std::endl;
    return 0;
  }
  const SafeSetResult& r = *job.result;
  if (args.verbosity == Verbosity::Verbose) {
    for (const CertificateCheck& check : r.certificate.checks) {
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

}  // namespace

Command addSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* synth = app.add_subcommand(
      "synth", "Safe set with an executable safety-preserving controller (the spec's synthesis section), certified");
  synth->add_option("SPEC", args->spec_path, "problem spec with a synthesis section (YAML or JSON)")->required();
  synth->add_option("--out,-o", args->out_path, "result JSON file ('-' for stdout)")->required();
  synth->add_option("--taylor-order", args->taylor_order, "Taylor order eta (0 = adaptive)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  synth->add_option("--plot", args->plot.out_path,
                    "also draw X, the safe set and the controller's reachable sets into this SVG file");
  addDimsOption(*synth, args->plot);
  addVerbosityFlags(*synth, args->verbosity, "also print every certificate check");
  synth
      ->add_flag_callback(
          "--list-methods",
          [] {
            std::cout << synthesisMethodsMarkdown();
            throw CLI::Success();
          },
          "print every method with its keys (markdown, as in docs/methods.md) and exit")
      ->trigger_on_parse();
  // The methods the spec's `method:` accepts, from the registry.
  std::string footer = "Methods (synthesis.method: id or name; keys: --list-methods):";
  for (const SynthesisMethod& m : synthesisMethods()) {
    std::string row = "\n  " + std::string(m.id);
    row.resize(11, ' ');
    row += std::string(m.name);
    row.resize(40, ' ');
    footer += row + std::string(m.reference) + ": " + std::string(m.summary);
  }
  synth->footer(footer);
  return {synth, [args] { return runSynth(*args); }};
}

}  // namespace safeset::cli
