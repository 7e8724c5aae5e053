#pragma once
/// 2-D projections of result files as SVG figures (`safeset plot`, `--plot` of reach, synth and
/// simulate; plot/svg_canvas.hpp draws). One panel per dimension pair (i, j), in a grid.
///
/// What is drawn, by the files' "command" (several files are overlaid in one figure):
///   reach     the time-interval sets R([t_k, t_{k+1}]) (filled, lighter for later k) and the
///             time-point sets R(t_k) (outlined, same tones), the initial set;
///   synth     the safe set (blue), the recurrent set S_Kx (cop3.20) and the terminal set
///             (cop3.22) if the file has them; with a spec, also the reachable sets of the
///             exported controller from the whole safe set (synthesis/certificate.hpp
///             controllerReach) up to the return step (restart, recurrent sets) or to the end
///             of the correction sequence, at most PlotOptions::max_steps; alg2.2: the polytope;
///   simulate  the recorded trajectories (simulate --trajectories K: thin dark lines, a marker
///             at x(t_0), red if the run violated the guarantee) and the safe set and X stored
///             with them.
///   traffic   one step k (PlotOptions::step) in the road plane, drawn alone: the lanelets of
///             the scenario the file names, the occupancies O_k^(j), T_k^(j) and the bodies at
///             t_k (plot/traffic_figure.hpp trafficResultSvg); dims and panel sizes do not apply.
///   X (grey) from the spec when one is given, else from a simulate report.
/// Every set is projected exactly: a zonotope by 2-D vertex enumeration of its projection
/// (vertices2d, O(m log m)); a polytope P = {x : H x <= h} exactly when its rows split into rows
/// on x_i, x_j only and rows without them (P is then a product, e.g. a box), or when n <= 3
/// (vertex enumeration, then the 2-D hull); otherwise its projection's bounding box is drawn
/// (2 n LPs), dashed, and the legend says "bounds".
/// Axis labels are the spec's state names (names.states of the file or spec), else x_i
/// (numbered from 1).
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "safeset/formats/spec.hpp"
#include "safeset/plot/svg_canvas.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset {

struct PlotOptions {
  /// Dimension pairs (0-based state indices), one panel each; empty = {(0, 1)}. Each pair
  /// must have i != j, both < n_x (InvalidInput otherwise).
  std::vector<std::pair<Index, Index>> dims;
  /// Panels per row of the grid (0 = all in one row up to 3, then rows of 3).
  int columns = 0;
  double panel_width = 480.0, panel_height = 420.0;  ///< pixels, [100, 10000]
  std::string title;                                 ///< empty: the file's name / method
  /// Most reachable sets drawn per sequence (time point, time interval); longer sequences are
  /// thinned evenly, keeping the first and the last. >= 1.
  int max_sets = 30;
  /// Most controller steps of a synth result whose reachable sets are computed. >= 0 (0: none).
  int max_steps = 200;
  /// Most trajectories drawn from a simulate report. >= 0.
  int max_trajectories = 1000;
  Aspect aspect = Aspect::Free;
  /// Traffic results: the verified step k drawn (`--step`; InvalidInput if not verified).
  int step = 0;
  /// Must reproduce the synth result's A_D, B_D when its reachable sets are computed.
  DiscretizationOptions discretization;
};

/// The figure of one result file (reach / synth result or simulate report). `spec` (may be
/// null) is the problem the file was computed for: its X and names are drawn and synth results
/// get their controller's reachable sets. InvalidInput "<source>: <field>: <problem>" for a
/// malformed file, an unknown "command", bad dims, or a result of another system.
/// A traffic result draws step options.step; `scenario` (may be null: no lanelets) is the one
/// it names (findTrafficScenario).
[[nodiscard]] std::string plotResultSvg(const nlohmann::json& result, const PlotOptions& options,
                                        const ProblemSpec* spec = nullptr, const std::string& source = "result",
                                        const traffic::Scenario* scenario = nullptr);

/// Several files overlaid in one figure (e.g. a synth result and a simulate report of it);
/// sources[i] names files[i] in messages (may be shorter: "file i"). A traffic result must be
/// the only file (InvalidInput "plot: <source> is a traffic result: it is drawn alone ..").
[[nodiscard]] std::string plotResultsSvg(const std::vector<nlohmann::json>& files, const PlotOptions& options,
                                         const ProblemSpec* spec = nullptr,
                                         const std::vector<std::string>& sources = {},
                                         const traffic::Scenario* scenario = nullptr);

/// Time series of an `safeset mpc` result's kept runs (Fig. 4.5): one panel per state (x solid,
/// x̂ dashed) and per input over t = k dt, with the box bounds of the spec's X and U dashed
/// (spec may be null; its names label the panels). Uses title, columns, panel_width,
/// panel_height (× 0.6) and max_trajectories of `options`. InvalidInput "<source>: ..." for a
/// file that is not an mpc result or has no trajectories.
[[nodiscard]] std::string plotMpcTimeSeriesSvg(const nlohmann::json& result, const ProblemSpec* spec,
                                               const PlotOptions& options, const std::string& source = "result");

/// Desired vs applied input of a `safeset filter` result (Fig. 5.3): one panel per input over
/// t = k dt (ũ(t_k) dashed, u(t_k) solid), steps where the filter intervened marked, update
/// installations as vertical lines, and U's box bounds (spec may be null). Uses title, columns,
/// panel_width and panel_height (× 0.6). InvalidInput "<source>: ..." for a file that is not a
/// filter result or has no trajectory.
[[nodiscard]] std::string plotFilterInputsSvg(const nlohmann::json& result, const ProblemSpec* spec,
                                              const PlotOptions& options, const std::string& source = "result");

/// The model updates of a `safeset filter` result over a log time axis (log10 of t = k dt):
/// the number of updates at their start steps (Fig. 5.5) and, one panel per state, the lower and
/// upper bounds of Ŵ_D from the identified box through every update (Fig. 5.6). Uses title,
/// columns, panel_width and panel_height (× 0.6). InvalidInput "<source>: ..." for a file that
/// is not a filter result or lacks identification.W_D / updates.
[[nodiscard]] std::string plotFilterUpdatesSvg(const nlohmann::json& result, const ProblemSpec* spec,
                                               const PlotOptions& options, const std::string& source = "result");

/// Parses "i,j" (state numbers counted from 1, as in x_1) into a 0-based pair. InvalidInput
/// naming `what` (e.g. "--dims") if malformed or i == j; the upper bound is checked when plotting.
[[nodiscard]] std::pair<Index, Index> parseDimsPair(const std::string& text, const std::string& what = "--dims");

/// Vertices (counter-clockwise) of the projection of a zonotope onto (x_i, x_j), exact.
[[nodiscard]] std::vector<Point2> projectZonotope(const Zonotope& z, Index i, Index j);

/// Projection of a polytope onto (x_i, x_j): the polygon, exact when `exact`, else the
/// bounding box of the projection (see above). InvalidInput for an empty or unbounded polytope.
struct ProjectedPolytope {
  std::vector<Point2> vertices;
  bool exact = true;
};
[[nodiscard]] ProjectedPolytope projectPolytope(const HPolytope& p, Index i, Index j);

/// Throws InvalidInput (naming --dims) unless every pair of options.dims lies in [0, nx) with
/// i != j; lets commands check --dims before a long job.
void requirePlotDims(const PlotOptions& options, Index nx);

/// The file a result names under `key` ("spec"; a simulate report's "result"): the path as
/// written if it exists (the commands write it as given, relative to their working directory),
/// else relative to the directory of `file_path`. Nothing if the key is absent or neither exists.
[[nodiscard]] std::optional<std::string> findReferencedFile(const nlohmann::json& file, const std::string& key,
                                                            const std::string& file_path);

/// The scenario a traffic result names (scenario.path, found like findReferencedFile: as written,
/// else relative to the directory of `file_path`), read. Nothing, with a note, if the file is
/// not found or holds another benchmark than the result's scenario.benchmark_id; errors of the
/// CommonRoad reader as they come.
[[nodiscard]] std::optional<traffic::Scenario> findTrafficScenario(const nlohmann::json& result,
                                                                   const std::string& file_path,
                                                                   std::vector<std::string>& notes);

/// The files of `safeset plot` read and completed: `paths` read as JSON; the spec from
/// `spec_path` if given, else the first file's referenced "spec" (findReferencedFile); a
/// simulate report without a synth result among `paths` gets its referenced "result" added
/// before it. A traffic result (alone; InvalidInput with other files) gets the scenario it names
/// (findTrafficScenario) instead of a spec. `notes` says what could not be found (and is
/// therefore not drawn).
struct PlotInputs {
  std::vector<nlohmann::json> files;
  std::vector<std::string> sources;
  std::optional<ProblemSpec> spec;
  std::optional<traffic::Scenario> scenario;  ///< traffic results: the lanelets
  std::vector<std::string> notes;
};
[[nodiscard]] PlotInputs loadPlotInputs(const std::vector<std::string>& paths,
                                        const std::optional<std::string>& spec_path = std::nullopt);

}  // namespace safeset
