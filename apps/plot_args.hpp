#pragma once
// The figure options shared by `safeset plot` and the `--plot FILE` option of reach, synth and
// simulate (plot/plot.hpp draws).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "safeset/plot/plot.hpp"

namespace safeset::cli {

struct PlotArgs {
  std::string out_path;            ///< the SVG file ('-' = stdout); empty = no plot (--plot)
  std::vector<std::string> dims;   ///< "i,j" pairs counted from 1
  std::string title;
  int columns = 0;
  double panel_width = 480.0, panel_height = 420.0;
  int max_sets = 30, max_steps = 200, max_trajectories = 1000;
  int step = 0;                    ///< traffic results: the step k drawn
  bool equal_axes = false;
};

/// Adds --dims (repeatable). The output option is the caller's: --out for plot, --plot for the
/// others.
void addDimsOption(CLI::App& app, PlotArgs& args);
/// Adds the figure options of `safeset plot`: --title, --columns, --panel-width,
/// --panel-height, --max-sets, --max-steps, --max-trajectories, --equal-axes, --step.
void addFigureOptions(CLI::App& app, PlotArgs& args);

/// PlotOptions of parsed arguments (InvalidInput naming --dims for a malformed pair).
[[nodiscard]] PlotOptions plotOptionsFromArgs(const PlotArgs& args);

}  // namespace safeset::cli
