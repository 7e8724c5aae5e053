// `safeset filter SPEC --out RESULT.json`: the robust safety filter of Chapter 5 end to end
// (jobs/filter_job.hpp): training data (uniform from X, U, W_D of the true plant, or --data),
// identification (5.6), the filter design, and the closed loop of the true plant under Alg. 5.1
// with online model updates; exit 5 on any constraint violation.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/filter_result.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/jobs/filter_job.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/plot/svg_canvas.hpp"

namespace safeset::cli {
namespace {

struct FilterArgs {
  std::string spec_path;
  std::string out_path;
  std::string data_path;
  std::string plot_path;
  std::string plot_updates_path;
  int steps = 0;
  std::uint64_t seed = 1;
  Verbosity verbosity = Verbosity::Normal;
};

std::string us(double seconds) { return std::to_string(static_cast<long long>(seconds * 1e6 + 0.5)) + " us"; }

int runFilter(const FilterArgs& args) {
  const ProblemSpec spec = loadSpec(args.spec_path);
  FilterJobOptions options;
  options.steps = args.steps;
  options.seed = args.seed;
  if (!args.data_path.empty()) {
    options.data = loadTransitionCsv(args.data_path);
    options.data_source = args.data_path;
  }
  options.record = !args.plot_path.empty();
  if (args.verbosity != Verbosity::Quiet)
    options.progress = [](const std::string& line) { std::cerr << "safeset: filter: " << line << std::endl; };
  const FilterJobResult result = runFilterJob(spec, options);
  const nlohmann::json j = filterResultToJson(spec, result);
  if (!args.out_path.empty()) writeJsonFile(j, args.out_path);
  if (!args.plot_path.empty()) writeSvgFile(plotFilterInputsSvg(j, &spec, PlotOptions{}, "filter result"), args.plot_path);
  if (!args.plot_updates_path.empty())
    writeSvgFile(plotFilterUpdatesSvg(j, &spec, PlotOptions{}, "filter result"), args.plot_updates_path);

  std::ostream& summary = args.out_path == "-" ? std::cerr : std::cout;
  if (args.verbosity != Verbosity::Quiet || result.totalViolations() > 0) {
    const UpdatingFilterCounts& c = result.counts;
    summary << "violations: " << result.totalViolations() << " in " << result.steps << " steps; interventions "
            << c.interventions << ", backup steps " << c.backup_steps << " (" << c.update_backup_steps
            << " during updates), updates " << c.updates << " (" << c.failed_updates << " failed); filter step median "
            << us(result.filter_step.median) << ", p99 " << us(result.filter_step.p99) << ", max "
            << us(result.filter_step.max) << "; design " << result.design_seconds << " s" << std::endl;
  }
  if (result.counts.failed_updates > 0 && args.verbosity != Verbosity::Quiet)
    std::cerr << "safeset: filter: " << result.counts.failed_updates
              << " model update(s) found no safe set; the old backup kept running (see updates[].message)" << std::endl;
  if (result.totalViolations() == 0) return 0;
  return printError(std::to_string(result.totalViolations()) + " constraint violations of the true plant",
                    static_cast<int>(ErrorCode::NotCertified));
}

}  // namespace

Command addFilterCommand(CLI::App& app) {
  auto args = std::make_shared<FilterArgs>();
  CLI::App* filter = app.add_subcommand(
      "filter",
      "robust safety filter (Ch. 5): identify, design, closed loop with online model updates; exit 5 on any violation");
  filter->add_option("SPEC", args->spec_path, "problem spec of the true DT plant with a 'filter:' section")->required();
  filter->add_option("--out,-o", args->out_path, "result JSON file ('-' for stdout)");
  filter->add_option("--steps,-n", args->steps, "closed-loop steps T (default: the spec's filter.steps)")
      ->check(CLI::Range(1, 100000000));
  filter->add_option("--seed", args->seed, "random seed (training data, desired inputs, disturbances)")
      ->capture_default_str();
  filter->add_option("--data", args->data_path,
                     "training data CSV (x1.., u1.., x1_next..) instead of uniform samples of the true plant");
  filter->add_option("--plot", args->plot_path, "also draw desired vs applied input into this SVG file (Fig. 5.3)");
  filter->add_option("--plot-updates", args->plot_updates_path,
                     "also draw the model updates over log time and the bounds of W_D into this SVG file (Figs. 5.5, 5.6)");
  addVerbosityFlags(*filter, args->verbosity, "");
  return {filter, [args] { return runFilter(*args); }};
}

}  // namespace safeset::cli
