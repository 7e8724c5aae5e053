#include "plot_args.hpp"

namespace safeset::cli {

void addDimsOption(CLI::App& app, PlotArgs& args) {
  app.add_option("--dims", args.dims,
                 "state pair 'i,j' to plot (numbered from 1, x_i horizontal; default 1,2); repeat for a grid "
                 "of panels");
}

void addFigureOptions(CLI::App& app, PlotArgs& args) {
  app.add_option("--title", args.title, "figure title (default: from the file)");
  app.add_option("--columns", args.columns, "panels per row (0 = up to 3)")->check(CLI::Range(0, 100));
  app.add_option("--panel-width", args.panel_width, "panel width in pixels")
      ->check(CLI::Range(100.0, 10000.0))
      ->capture_default_str();
  app.add_option("--panel-height", args.panel_height, "panel height in pixels")
      ->check(CLI::Range(100.0, 10000.0))
      ->capture_default_str();
  app.add_option("--max-sets", args.max_sets, "most reachable sets drawn per sequence (evenly thinned)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--max-steps", args.max_steps,
                 "synth results: most controller steps whose reachable sets are drawn (0 = none)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--max-trajectories", args.max_trajectories, "most simulated trajectories drawn")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  app.add_flag("--equal-axes", args.equal_axes, "same scale on both axes");
  app.add_option("--step", args.step, "traffic results: the verified step k drawn")->capture_default_str();
}

PlotOptions plotOptionsFromArgs(const PlotArgs& args) {
  PlotOptions options;
  for (const std::string& pair : args.dims) options.dims.push_back(parseDimsPair(pair, "--dims"));
  options.title = args.title;
  options.columns = args.columns;
  options.panel_width = args.panel_width;
  options.panel_height = args.panel_height;
  options.max_sets = args.max_sets;
  options.max_steps = args.max_steps;
  options.max_trajectories = args.max_trajectories;
  options.aspect = args.equal_axes ? Aspect::Equal : Aspect::Free;
  options.step = args.step;
  return options;
}

}  // namespace safeset::cli
