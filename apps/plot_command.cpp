// `safeset plot FILE.. --out fig.svg [--dims i,j]..`: 2-D projections of reach / synth results
// and simulate reports as SVG (plot/plot.hpp); `safeset plot TRAFFIC.json --step K`: one step of
// a traffic result in the road plane (plot/traffic_figure.hpp); `safeset plot MPC.json --series`:
// the time series of an mpc result's kept runs (Fig. 4.5, plotMpcTimeSeriesSvg).
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "plot_args.hpp"
#include "safeset/core/error.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/plot/svg_canvas.hpp"

namespace safeset::cli {
namespace {

struct PlotCommandArgs {
  std::vector<std::string> files;
  std::string spec_path;
  PlotArgs plot;
  bool series = false;  ///< --series: time series of one mpc result
  Verbosity verbosity = Verbosity::Normal;
};

int runPlot(const PlotCommandArgs& args) {
  const PlotOptions options = plotOptionsFromArgs(args.plot);
  const PlotInputs in =
      loadPlotInputs(args.files, args.spec_path.empty() ? std::nullopt : std::optional<std::string>(args.spec_path));
  if (args.verbosity != Verbosity::Quiet) {
    for (const std::string& note : in.notes) std::cerr << "safeset: plot: note: " << note << "\n";
  }
  if (args.verbosity == Verbosity::Verbose) {
    for (const std::string& source : in.sources) std::cerr << "safeset: plot: read " << source << "\n";
  }
  if (args.series)
    require(in.files.size() == 1, "plot: --series draws one mpc result, got " + std::to_string(in.files.size()) + " files");
  const std::string svg =
      args.series ? plotMpcTimeSeriesSvg(in.files.front(), in.spec ? &*in.spec : nullptr, options, in.sources.front())
                  : plotResultsSvg(in.files, options, in.spec ? &*in.spec : nullptr, in.sources,
                                   in.scenario ? &*in.scenario : nullptr);
  writeSvgFile(svg, args.plot.out_path);
  if (args.verbosity != Verbosity::Quiet) {
    std::cerr << "safeset: plot: " << in.files.size() << " file(s)" << (in.spec ? ", spec " + in.spec->source : "")
              << (in.scenario ? ", scenario " + in.scenario->benchmark_id : "")
              << " -> " << (args.plot.out_path == "-" ? "stdout" : args.plot.out_path) << std::endl;
  }
  return 0;
}

}  // namespace

Command addPlotCommand(CLI::App& app) {
  auto args = std::make_shared<PlotCommandArgs>();
  CLI::App* plot = app.add_subcommand(
      "plot", "SVG figure of reach/synth results and simulate reports: 2-D projections of the sets and trajectories; "
      "or one step of a traffic result");
  plot->add_option("FILE", args->files,
                   "result files of reach, synth or simulate (overlaid in one figure), or one traffic result")
      ->required();
  plot->add_option("--out,-o", args->plot.out_path, "SVG file ('-' for stdout)")->required();
  plot->add_option("--spec", args->spec_path,
                   "problem spec (X, state names, the controller's reachable sets); default: the file's \"spec\"");
  addDimsOption(*plot, args->plot);
  plot->add_flag("--series", args->series,
                 "time series of one mpc result's kept runs instead: a panel per state (x, x^) and per input (Fig. 4.5)");
  addFigureOptions(*plot, args->plot);
  addVerbosityFlags(*plot, args->verbosity, "also list the files read");
  return {plot, [args] { return runPlot(*args); }};
}

}  // namespace safeset::cli
