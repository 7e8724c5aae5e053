#include "safeset/plot/plot.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/reach_result.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/vertices.hpp"
#include "safeset/plot/traffic_figure.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/geometry.hpp"

namespace safeset {

namespace {

// Colours: constraint set grey, safe sets blue, reachable sets green (dark = early, light =
// late), trajectories dark grey (red if the run violated the guarantee).
const Color kConstraintFill{226, 226, 226}, kConstraintStroke{110, 110, 110};
const Color kSafeFill{173, 203, 240}, kSafeStroke{31, 86, 168};
const Color kRecurrentStroke{120, 40, 160}, kTerminalStroke{200, 110, 0};
const Color kReachEarly{0, 105, 70}, kReachLate{175, 230, 205};
const Color kInitialStroke{0, 0, 0};
constexpr double kReachOpacity = 0.18;
const Color kTrajectory{45, 45, 45}, kViolating{210, 20, 20};
// Points drawn per trajectory at most (the recorded states are thinned evenly beyond it).
constexpr std::size_t kMaxDrawnPathPoints = 4000;

/// What a shape is: a zonotope or a polytope (projected per panel) or a path of states.
struct Shape {
  enum class Kind { Zonotope, Polytope, Path, Marker };
  Kind kind = Kind::Zonotope;
  Zonotope zonotope;
  HPolytope polytope;
  std::vector<Vector> path;  ///< Path: the states; Marker: one state
  Style style;
  std::string bounds_label;  ///< Polytope: legend label if only the bounds can be drawn
};

/// Layers in drawing order (bottom first).
enum Layer { kConstraintLayer, kSafeLayer, kIntervalLayer, kPointLayer, kOutlineLayer, kPathLayer, kMarkerLayer,
             kLayerCount };

struct Figure {
  std::vector<Shape> layers[kLayerCount];
  std::vector<std::pair<std::string, Style>> legend;
  std::optional<std::vector<std::string>> state_names;
  std::string title;
  Index nx = -1;
  std::string nx_source;

  void noteDimension(Index n, const std::string& source) {
    if (nx < 0) {
      nx = n;
      nx_source = source;
    } else if (n != nx) {
      throw Error(ErrorCode::InvalidInput, source + ": sets of dimension " + std::to_string(n) + ", but " + nx_source +
                                               " has dimension " + std::to_string(nx));
    }
  }
  void add(Layer layer, Shape shape) { layers[layer].push_back(std::move(shape)); }
  void legendEntry(const std::string& label, const Style& style) { legend.emplace_back(label, style); }
};

Shape zonotopeShape(const Zonotope& z, const Style& style) {
  Shape s;
  s.kind = Shape::Kind::Zonotope;
  s.zonotope = z;
  s.style = style;
  return s;
}

/// Indices 0..count-1 thinned evenly to at most `limit` (first and last kept).
std::vector<std::size_t> thinned(std::size_t count, std::size_t limit) {
  std::vector<std::size_t> out;
  if (count == 0 || limit == 0) return out;
  if (count <= limit) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  if (limit == 1) return {count - 1};
  for (std::size_t k = 0; k < limit; ++k) {
    out.push_back(static_cast<std::size_t>(
        std::llround(static_cast<double>(k) * static_cast<double>(count - 1) / static_cast<double>(limit - 1))));
  }
  return out;
}

Color tone(std::size_t k, std::size_t count) {
  const double t = count > 1 ? static_cast<double>(k) / static_cast<double>(count - 1) : 0.0;
  return Color::mix(kReachEarly, kReachLate, t);
}

/// Reachable sets of one sequence (state space), filled (time intervals) or outlined (time
/// points), tones lighter for later steps.
void addReachSets(Figure& fig, const std::vector<Zonotope>& sets, bool filled, const PlotOptions& options,
                  const std::string& label) {
  const std::vector<std::size_t> drawn = thinned(sets.size(), static_cast<std::size_t>(options.max_sets));
  for (const std::size_t k : drawn) {
    const Color c = tone(k, sets.size());
    fig.add(filled ? kIntervalLayer : kPointLayer,
            zonotopeShape(sets[k], filled ? Style::filledOutlined(c, kReachOpacity, c, 0.7) : Style::outlined(c, 1.0)));
  }
  if (drawn.empty()) return;
  const std::string shown =
      drawn.size() < sets.size() ? " (" + std::to_string(drawn.size()) + " of " + std::to_string(sets.size()) + ")" : "";
  fig.legendEntry(label + shown, filled ? Style::filledOutlined(kReachEarly, kReachOpacity, kReachEarly, 0.7)
                                        : Style::outlined(kReachEarly, 1.0));
  if (sets.size() > 1) {
    fig.legendEntry("  lighter: later steps", filled ? Style::filledOutlined(kReachLate, kReachOpacity, kReachLate, 0.7)
                                                     : Style::outlined(kReachLate, 1.0));
  }
}

void addConstraintSet(Figure& fig, const HPolytope& X) {
  Shape s;
  s.kind = Shape::Kind::Polytope;
  s.polytope = X;
  s.style = Style::filledOutlined(kConstraintFill, 1.0, kConstraintStroke, 1.2);
  s.bounds_label = "X: bounds of its projection";
  fig.add(kConstraintLayer, std::move(s));
  fig.legendEntry("constraint set X", Style::filledOutlined(kConstraintFill, 1.0, kConstraintStroke, 1.2));
}

std::string fileName(const nlohmann::json& j) {
  const auto it = j.find("name");
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

void takeNames(Figure& fig, const nlohmann::json& j, const std::string& source) {
  if (fig.state_names) return;
  const auto names = j.find("names");
  if (names == j.end() || !names->is_object() || !names->contains("states")) return;
  const nlohmann::json& states = (*names)["states"];
  require(states.is_array(), source + ": names.states: expected a list of strings");
  std::vector<std::string> out;
  for (const nlohmann::json& s : states) {
    require(s.is_string(), source + ": names.states: expected a list of strings");
    out.push_back(s.get<std::string>());
  }
  fig.state_names = std::move(out);
}

void addReachResult(Figure& fig, const nlohmann::json& j, const PlotOptions& options, const std::string& source) {
  const ReachResultSets sets = reachResultFromJson(j, source);
  fig.noteDimension(sets.initial_set.dim(), source);
  const std::size_t n = sets.time_interval.size();
  if (sets.time == TimeDomain::Continuous && n > 0) {
    addReachSets(fig, sets.time_interval, true, options, "R([t_k, t_k+1]), k = 0.." + std::to_string(n - 1));
    addReachSets(fig, sets.time_point, false, options, "R(t_k), k = 0.." + std::to_string(n));
  } else {
    addReachSets(fig, sets.time_point, true, options, "R(t_k), k = 0.." + std::to_string(n));
  }
  fig.add(kOutlineLayer, zonotopeShape(sets.initial_set, Style::outlined(kInitialStroke, 1.6)));
  fig.legendEntry("initial set", Style::outlined(kInitialStroke, 1.6));
  if (fig.title.empty()) fig.title = (fileName(j).empty() ? "" : fileName(j) + ": ") + "reachable sets";
}

void addSynthResult(Figure& fig, const nlohmann::json& j, const PlotOptions& options, const ProblemSpec* spec,
                    const std::string& source) {
  const std::string method = j.contains("method") && j["method"].is_string() ? j["method"].get<std::string>() : "";
  if (fig.title.empty()) fig.title = (fileName(j).empty() ? "" : fileName(j) + ": ") + method + " safe set";
  const Style safe_style = Style::filledOutlined(kSafeFill, 1.0, kSafeStroke, 1.6);
  if (j.contains("safe_set_polytope")) {  // alg2.2
    Shape s;
    s.kind = Shape::Kind::Polytope;
    s.polytope = polytopeFromJson(j["safe_set_polytope"], source + ": safe_set_polytope");
    s.style = safe_style;
    s.bounds_label = "safe set: bounds of its projection";
    fig.noteDimension(s.polytope.dim(), source);
    fig.add(kSafeLayer, std::move(s));
    fig.legendEntry("safe set (polytope)", safe_style);
    return;
  }
  const SynthResultFile file = synthResultFromJson(j, source);
  const SafeSetResult& r = file.result;
  fig.noteDimension(r.safe_set.dim(), source);
  fig.add(kSafeLayer, zonotopeShape(r.safe_set, safe_style));
  fig.add(kOutlineLayer, zonotopeShape(r.safe_set, Style::outlined(kSafeStroke, 1.6)));  // visible over R
  fig.legendEntry("safe set S", safe_style);
  if (j.contains("recurrent")) {
    const SafeSetResult recurrent = safeSetResultFromJson(j["recurrent"], source + ": recurrent", r.safe_set.dim());
    Style style = Style::outlined(kRecurrentStroke, 1.4);
    style.dash = "5 3";
    fig.add(kOutlineLayer, zonotopeShape(recurrent.safe_set, style));
    fig.legendEntry("recurrent set S_Kx", style);
  }
  if (r.controller.terminal) {
    Style style = Style::outlined(kTerminalStroke, 1.4);
    style.dash = "5 3";
    fig.add(kOutlineLayer, zonotopeShape(r.controller.terminal->safe_set, style));
    fig.legendEntry("terminal set", style);
  }
  if (spec == nullptr || options.max_steps == 0) return;
  const SafeSetProblem problem =
      makeSafeSetProblem(*spec, sampledModelOfResult(*spec, file, options.discretization, source));
  const int length = static_cast<int>(r.controller.correction.size());
  const int steps = std::min(length > 0 ? length : r.return_step, options.max_steps);
  if (steps < 1) return;
  const ReachSequence seq = controllerReach(problem, r, steps);
  const Index nx = r.safe_set.dim();
  std::vector<Zonotope> points, intervals;
  for (const Zonotope& z : seq.time_point) points.push_back(z.project(0, nx));
  for (const Zonotope& z : seq.time_interval) intervals.push_back(z.project(0, nx));
  const std::string range = std::to_string(steps);
  if (problem.model.continuous()) {
    addReachSets(fig, intervals, true, options,
                 "R([t_k, t_k+1]) of the controller, k < " + range);
    addReachSets(fig, points, false, options, "R(t_k) of the controller, k <= " + range);
  } else {
    addReachSets(fig, points, true, options, "R(t_k) of the controller, k <= " + range);
  }
}

void addSimulateReport(Figure& fig, const nlohmann::json& j, const PlotOptions& options, const std::string& source) {
  if (fig.title.empty()) fig.title = "simulated trajectories";
  const auto it = j.find("trajectories");
  if (it == j.end()) {
    throw Error(ErrorCode::InvalidInput,
                source + ": trajectories: missing (run simulate with --trajectories K to record some)");
  }
  require(it->is_array(), source + ": trajectories: expected a list");
  std::set<long long> violating;
  if (j.contains("first_violations") && j["first_violations"].is_array()) {
    for (const nlohmann::json& v : j["first_violations"]) {
      if (v.is_object() && v.contains("run") && v["run"].is_number_integer()) violating.insert(v["run"].get<long long>());
    }
  }
  const std::size_t count = std::min(it->size(), static_cast<std::size_t>(options.max_trajectories));
  bool any_violating = false;
  Style line = Style::outlined(kTrajectory, 0.8);
  line.stroke_opacity = 0.75;
  Style bad = Style::outlined(kViolating, 1.0);
  const Style start = Style::filled(kTrajectory);
  for (std::size_t r = 0; r < count; ++r) {
    const nlohmann::json& t = (*it)[r];
    const std::string path = source + ": trajectories[" + std::to_string(r) + "]";
    require(t.is_object(), path + ": expected an object");
    // CT reports hold the sub-step states, DT reports only the sampled ones.
    const char* key = t.contains("substates") && t["substates"].is_array() && !t["substates"].empty() ? "substates"
                                                                                                       : "states";
    require(t.contains(key) && t[key].is_array() && !t[key].empty(), path + ": states: expected a nonempty list");
    const nlohmann::json& states = t[key];
    Shape s;
    s.kind = Shape::Kind::Path;
    for (const std::size_t i : thinned(states.size(), kMaxDrawnPathPoints)) {
      s.path.push_back(vectorFromJson(states[i], path + "." + key + "[" + std::to_string(i) + "]"));
      fig.noteDimension(s.path.back().size(), path);
    }
    const bool violated = t.contains("run") && t["run"].is_number_integer() && violating.count(t["run"].get<long long>());
    any_violating = any_violating || violated;
    s.style = violated ? bad : line;
    Shape m;
    m.kind = Shape::Kind::Marker;
    m.path = {s.path.front()};
    m.style = start;
    if (s.path.size() >= 2) fig.add(kPathLayer, std::move(s));
    fig.add(kMarkerLayer, std::move(m));
  }
  if (count > 0) {
    fig.legendEntry(std::to_string(count) + " simulated trajectories", line);
    fig.legendEntry("x(t_0)", start);
  }
  if (any_violating) fig.legendEntry("trajectory with a violation", bad);
}

/// `safeset mpc` result (Fig. 4.4): the terminal set Z*, the reachable sets of the first
/// recorded run's initial plan (interval hulls of Π_x R~(t_i|t_0), i = 0..N) and the recorded
/// runs, x solid and the estimate x̂ dashed, both at the sampling times.
void addMpcResult(Figure& fig, const nlohmann::json& j, const PlotOptions& options, const std::string& source) {
  if (fig.title.empty())
    fig.title = "output-feedback MPC: terminal set, reachable sets of the initial plan, x and x^ of the runs";
  require(j.contains("design") && j["design"].is_object() && j["design"].contains("terminal_set"),
          source + ": design.terminal_set: missing");
  const Zonotope terminal = zonotopeFromJson(j["design"]["terminal_set"], source + ": design.terminal_set");
  fig.noteDimension(terminal.dim(), source);
  fig.add(kSafeLayer, zonotopeShape(terminal, Style::filledOutlined(kSafeFill, 0.6, kSafeStroke, 1.0)));
  fig.add(kOutlineLayer, zonotopeShape(terminal, Style::outlined(kSafeStroke, 1.6)));
  fig.legendEntry("terminal set Z*(t_N)", Style::outlined(kSafeStroke, 1.6));
  const auto it = j.find("trajectories");
  if (it == j.end() || !it->is_array() || it->empty()) return;
  const nlohmann::json& first = it->front();
  if (first.is_object() && first.contains("initial_plan")) {
    const std::string path = source + ": trajectories[0].initial_plan.reachable_sets";
    const nlohmann::json& plan = first["initial_plan"];
    require(plan.is_object() && plan.contains("reachable_sets") && plan["reachable_sets"].is_array(),
            path + ": expected a list");
    std::vector<Zonotope> sets;
    for (std::size_t i = 0; i < plan["reachable_sets"].size(); ++i)
      sets.push_back(intervalFromJson(plan["reachable_sets"][i], path + "[" + std::to_string(i) + "]").toZonotope());
    for (const Zonotope& z : sets) fig.noteDimension(z.dim(), path);
    addReachSets(fig, sets, false, options, "reachable sets of the initial plan (run 0)");
  }
  Style line = Style::outlined(kTrajectory, 0.8);
  line.stroke_opacity = 0.75;
  Style estimate = Style::outlined(kTerminalStroke, 0.8);
  estimate.dash = "3 2";
  const Style start = Style::filled(kTrajectory);
  for (std::size_t r = 0; r < it->size(); ++r) {
    const nlohmann::json& t = (*it)[r];
    const std::string path = source + ": trajectories[" + std::to_string(r) + "]";
    for (const char* key : {"states", "estimates"}) {
      require(t.is_object() && t.contains(key) && (*t.find(key)).is_array(), path + "." + key + ": expected a list");
      const nlohmann::json& states = t[key];
      Shape s;
      s.kind = Shape::Kind::Path;
      for (const std::size_t i : thinned(states.size(), kMaxDrawnPathPoints)) {
        s.path.push_back(vectorFromJson(states[i], path + "." + key + "[" + std::to_string(i) + "]"));
        fig.noteDimension(s.path.back().size(), path);
      }
      s.style = std::string(key) == "states" ? line : estimate;
      if (s.path.size() >= 2) fig.add(kPathLayer, std::move(s));
    }
    Shape m;
    m.kind = Shape::Kind::Marker;
    m.path = {vectorFromJson(t["states"][0], path + ".states[0]")};
    m.style = start;
    fig.add(kMarkerLayer, std::move(m));
  }
  fig.legendEntry(std::to_string(it->size()) + " runs: x(t_k)", line);
  fig.legendEntry("x^(t_k)", estimate);
  fig.legendEntry("x(t_0)", start);
}

void requireDims(Index i, Index j, Index n, const std::string& what) {
  require(i >= 0 && j >= 0 && i < n && j < n,
          what + ": dimensions " + std::to_string(i + 1) + "," + std::to_string(j + 1) + " out of range (the state has " +
              std::to_string(n) + " dimensions, numbered from 1)");
  require(i != j, what + ": the two dimensions must differ (got " + std::to_string(i + 1) + "," +
                      std::to_string(j + 1) + ")");
}

std::string axisLabel(const Figure& fig, Index i) {
  if (fig.state_names && static_cast<std::size_t>(i) < fig.state_names->size() &&
      !(*fig.state_names)[static_cast<std::size_t>(i)].empty()) {
    return (*fig.state_names)[static_cast<std::size_t>(i)];
  }
  return "x_" + std::to_string(i + 1);
}

std::string render(Figure& fig, const PlotOptions& options) {
  require(options.max_sets >= 1, "plot: max_sets must be >= 1");
  require(options.max_steps >= 0, "plot: max_steps must be >= 0");
  require(options.max_trajectories >= 0, "plot: max_trajectories must be >= 0");
  require(options.columns >= 0, "plot: columns must be >= 0");
  require(fig.nx >= 2, fig.nx < 0 ? "plot: nothing to draw" : "plot: the state has 1 dimension; plots need 2");
  std::vector<std::pair<Index, Index>> dims = options.dims;
  if (dims.empty()) dims.emplace_back(0, 1);
  require(dims.size() <= 100, "--dims: at most 100 panels");
  for (const auto& [i, j] : dims) requireDims(i, j, fig.nx, "--dims");
  const int panels = static_cast<int>(dims.size());
  const int cols = options.columns > 0 ? std::min(options.columns, panels) : std::min(panels, 3);
  const int rows = (panels + cols - 1) / cols;
  SvgFigure svg(rows, cols, options.panel_width, options.panel_height);
  svg.setTitle(options.title.empty() ? fig.title : options.title);
  std::set<std::string> bounds_labels;
  for (int p = 0; p < panels; ++p) {
    const auto [i, j] = dims[static_cast<std::size_t>(p)];
    SvgPanel& panel = svg.panel(p / cols, p % cols);
    panel.setAspect(options.aspect);
    panel.setAxisLabels(axisLabel(fig, i), axisLabel(fig, j));
    if (panels > 1) panel.setTitle(axisLabel(fig, j) + " over " + axisLabel(fig, i));
    for (const std::vector<Shape>& layer : fig.layers) {
      for (const Shape& s : layer) {
        switch (s.kind) {
          case Shape::Kind::Zonotope:
            panel.polygon(projectZonotope(s.zonotope, i, j), s.style);
            break;
          case Shape::Kind::Polytope: {
            const ProjectedPolytope projected = projectPolytope(s.polytope, i, j);
            Style style = s.style;
            if (!projected.exact) {
              style.dash = "6 3";
              bounds_labels.insert(s.bounds_label);
            }
            if (!projected.vertices.empty()) panel.polygon(projected.vertices, style);
            break;
          }
          case Shape::Kind::Path: {
            std::vector<Point2> points;
            points.reserve(s.path.size());
            for (const Vector& x : s.path) points.push_back(Point2{x(i), x(j)});
            panel.polyline(points, s.style);
            break;
          }
          case Shape::Kind::Marker:
            panel.marker(Point2{s.path.front()(i), s.path.front()(j)}, 2.2, s.style);
            break;
        }
      }
    }
  }
  for (const auto& [label, style] : fig.legend) svg.addLegendEntry(label, style);
  for (const std::string& label : bounds_labels) {
    Style dashed = Style::outlined(kConstraintStroke, 1.2);
    dashed.dash = "6 3";
    svg.addLegendEntry(label + " (exact projection too costly)", dashed);
  }
  return svg.render();
}

void addFile(Figure& fig, const nlohmann::json& j, const PlotOptions& options, const ProblemSpec* spec,
             const std::string& source) {
  require(j.is_object(), source + ": expected a JSON object (a reach or synth result or a simulate report)");
  const auto it = j.find("command");
  require(it != j.end() && it->is_string(),
          source + ": command: missing (not a result file of safeset reach, synth or simulate)");
  const std::string command = it->get<std::string>();
  takeNames(fig, j, source);
  if (command == "reach") {
    addReachResult(fig, j, options, source);
  } else if (command == "synth") {
    addSynthResult(fig, j, options, spec, source);
  } else if (command == "simulate") {
    addSimulateReport(fig, j, options, source);
  } else if (command == "mpc") {
    addMpcResult(fig, j, options, source);
  } else {
    throw Error(ErrorCode::InvalidInput,
                source + ": command: '" + command + "' cannot be plotted (expected reach, synth, simulate, mpc or traffic)");
  }
}

}  // namespace

std::vector<Point2> projectZonotope(const Zonotope& z, Index i, Index j) {
  requireDims(i, j, z.dim(), "projection");
  Vector c(2);
  c << z.center()(i), z.center()(j);
  Matrix g(2, z.numGenerators());
  g.row(0) = z.generators().row(i);
  g.row(1) = z.generators().row(j);
  std::vector<Point2> out;
  for (const Vector& v : vertices2d(Zonotope(c, g))) out.push_back(Point2{v(0), v(1)});
  return out;
}

ProjectedPolytope projectPolytope(const HPolytope& p, Index i, Index j) {
  const Index n = p.dim();
  requireDims(i, j, n, "projection");
  require(!p.isEmpty(), "projection: the polytope is empty");
  const Matrix& H = p.H();
  // P is a product P_ij × P_rest when no row couples (x_i, x_j) with the other coordinates;
  // its projection is then exactly P_ij (P_rest is nonempty since P is).
  std::vector<Index> rows_ij;
  bool product = true;
  for (Index r = 0; r < H.rows() && product; ++r) {
    const bool on_ij = H(r, i) != 0.0 || H(r, j) != 0.0;
    bool off = false;
    for (Index k = 0; k < n; ++k) off = off || (k != i && k != j && H(r, k) != 0.0);
    if (on_ij && off) product = false;
    if (on_ij && !off) rows_ij.push_back(r);
  }
  ProjectedPolytope out;
  if (product) {
    Matrix H2(static_cast<Index>(rows_ij.size()), 2);
    Vector h2(static_cast<Index>(rows_ij.size()));
    for (std::size_t k = 0; k < rows_ij.size(); ++k) {
      const Index r = rows_ij[k];
      H2(static_cast<Index>(k), 0) = H(r, i);
      H2(static_cast<Index>(k), 1) = H(r, j);
      h2(static_cast<Index>(k)) = p.h()(r);
    }
    require(!rows_ij.empty(), "projection: the polytope is unbounded in the plotted dimensions");
    for (const Vector& v : vertices(HPolytope(H2, h2))) out.vertices.push_back(Point2{v(0), v(1)});
    return out;
  }
  if (n == 3) {
    std::vector<traffic::Point> points;
    for (const Vector& v : vertices(p)) points.emplace_back(v(i), v(j));
    for (const traffic::Point& v : traffic::convexHull(std::move(points)).vertices) out.vertices.push_back(Point2{v.x(), v.y()});
    return out;
  }
  const Interval box = p.boxEnclosure();
  const double x0 = box.lower()(i), x1 = box.upper()(i), y0 = box.lower()(j), y1 = box.upper()(j);
  out.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  out.exact = false;
  return out;
}

std::pair<Index, Index> parseDimsPair(const std::string& text, const std::string& what) {
  const std::size_t comma = text.find(',');
  const auto number = [&](const std::string& part) -> Index {
    require(!part.empty() && part.size() <= 6 && std::all_of(part.begin(), part.end(), [](char c) {
              return c >= '0' && c <= '9';
            }),
            what + ": expected two state numbers 'i,j' counted from 1, got '" + text + "'");
    const Index v = std::stol(part);
    require(v >= 1, what + ": state numbers are counted from 1, got '" + text + "'");
    return v - 1;
  };
  require(comma != std::string::npos, what + ": expected two state numbers 'i,j' counted from 1, got '" + text + "'");
  const Index i = number(text.substr(0, comma)), j = number(text.substr(comma + 1));
  require(i != j, what + ": the two dimensions must differ, got '" + text + "'");
  return {i, j};
}

namespace {

std::string stringEntry(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

bool isTrafficResult(const nlohmann::json& j) { return stringEntry(j, "command") == "traffic"; }

/// A traffic result is a figure of its own (road plane, one step), not a state-space projection.
void requireTrafficAlone(const std::vector<nlohmann::json>& files, const std::vector<std::string>& sources) {
  if (files.size() < 2) return;
  for (std::size_t f = 0; f < files.size(); ++f) {
    if (!isTrafficResult(files[f])) continue;
    throw Error(ErrorCode::InvalidInput,
                "plot: " + (f < sources.size() ? sources[f] : "file " + std::to_string(f + 1)) +
                    " is a traffic result: it is drawn alone (one step in the road plane) and cannot be combined "
                    "with other files (reach, synth, simulate or another traffic result)");
  }
}

}  // namespace

std::string plotFilterInputsSvg(const nlohmann::json& result, const ProblemSpec* spec, const PlotOptions& options,
                                const std::string& source) {
  require(result.is_object() && stringEntry(result, "command") == "filter",
          source + ": command: expected a filter result");
  const auto it = result.find("trajectory");
  require(it != result.end() && it->is_object(), source + ": trajectory: missing (run filter with --plot)");
  const auto read = [&](const char* key) {
    require(it->contains(key) && (*it)[key].is_array() && !(*it)[key].empty(),
            source + ": trajectory." + key + ": expected a nonempty list");
    std::vector<Vector> out;
    for (std::size_t i = 0; i < (*it)[key].size(); ++i)
      out.push_back(vectorFromJson((*it)[key][i], source + ": trajectory." + key + "[" + std::to_string(i) + "]"));
    return out;
  };
  const std::vector<Vector> desired = read("desired"), applied = read("applied");
  require(desired.size() == applied.size(), source + ": trajectory: desired and applied differ in length");
  require(result.contains("design") && result["design"].is_object(), source + ": design: missing");
  const double dt = spec ? spec->system.dt : 1.0;
  const Index nu = applied.front().size();
  std::vector<int> installed;
  if (result.contains("updates") && result["updates"].is_array())
    for (const nlohmann::json& u : result["updates"])
      if (u.contains("installed_step") && u["installed_step"].is_number_integer())
        installed.push_back(u["installed_step"].get<int>());
  const int panels = static_cast<int>(nu);
  require(panels >= 1 && panels <= 100, "plot: 1 to 100 input panels");
  const int cols = options.columns > 0 ? options.columns : std::min(panels, 3);
  const int rows = (panels + cols - 1) / cols;
  SvgFigure svg(rows, cols, options.panel_width, options.panel_height * 0.6);
  svg.setTitle(options.title.empty() ? "safety filter: desired and applied input (Fig. 5.3)" : options.title);
  Style applied_style = Style::outlined(kTrajectory, 1.0);
  Style desired_style = Style::outlined(kTerminalStroke, 1.0);
  desired_style.dash = "4 2";
  Style intervention = Style::filledOutlined(kViolating, 1.0, kViolating, 0.5);
  Style update = Style::outlined(kRecurrentStroke, 0.8);
  Style bound = Style::outlined(kConstraintStroke, 1.2);
  bound.dash = "6 3";
  const double t_end = dt * static_cast<double>(applied.size() - 1);
  for (int p = 0; p < panels; ++p) {
    SvgPanel& panel = svg.panel(p / cols, p % cols);
    panel.setAspect(Aspect::Free);
    const std::string label = spec && spec->input_names && static_cast<std::size_t>(p) < spec->input_names->size()
                                  ? (*spec->input_names)[static_cast<std::size_t>(p)]
                                  : "u_" + std::to_string(p + 1);
    panel.setAxisLabels("t [s]", label);
    std::vector<Point2> want, got;
    for (std::size_t k = 0; k < applied.size(); ++k) {
      require(applied[k].size() == nu && desired[k].size() == nu, source + ": trajectory: vectors of different sizes");
      want.push_back({dt * static_cast<double>(k), desired[k](p)});
      got.push_back({dt * static_cast<double>(k), applied[k](p)});
    }
    if (want.size() >= 2) {
      panel.polyline(want, desired_style);
      panel.polyline(got, applied_style);
    }
    for (std::size_t k = 1; k < applied.size(); ++k)
      if (applied[k] != desired[k]) panel.marker(got[k], 2.0, intervention);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::vector<Point2>* series : {&want, &got}) {
      for (const Point2& q : *series) {
        lo = std::min(lo, q.y);
        hi = std::max(hi, q.y);
      }
    }
    if (spec && spec->input_constraints && spec->input_constraints->dim() == nu) {
      const Interval box = spec->input_constraints->boxEnclosure();
      for (const double v : {box.lower()(p), box.upper()(p)})
        if (std::isfinite(v)) {
          panel.polyline({{0.0, v}, {t_end, v}}, bound);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
    }
    for (const int k : installed)
      if (k >= 0 && std::isfinite(lo)) panel.polyline({{dt * k, lo}, {dt * k, hi}}, update);
  }
  svg.addLegendEntry("desired input", desired_style);
  svg.addLegendEntry("applied input", applied_style);
  svg.addLegendEntry("intervention (applied differs from desired)", intervention);
  if (!installed.empty()) svg.addLegendEntry("model update installed", update);
  if (spec) svg.addLegendEntry("bounds of U", bound);
  return svg.render();
}

std::string plotFilterUpdatesSvg(const nlohmann::json& result, const ProblemSpec* spec, const PlotOptions& options,
                                 const std::string& source) {
  require(result.is_object() && stringEntry(result, "command") == "filter",
          source + ": command: expected a filter result");
  require(result.contains("identification") && result["identification"].contains("W_D"),
          source + ": identification.W_D: missing");
  require(result.contains("updates") && result["updates"].is_array(), source + ": updates: missing");
  const auto boundsOf = [&](const nlohmann::json& box, const std::string& where) {
    require(box.is_object() && box.contains("lower") && box.contains("upper"), source + ": " + where + ": expected {lower, upper}");
    return std::make_pair(vectorFromJson(box["lower"], source + ": " + where + ".lower"),
                          vectorFromJson(box["upper"], source + ": " + where + ".upper"));
  };
  const double dt = spec ? spec->system.dt : 1.0;
  // Log time axis (Fig. 5.5): log10 of t = k dt; an update starts at k >= 1 (a violation is seen
  // one step after its sample), and the identified bounds are drawn from t = dt.
  const auto logTime = [&](double k) { return std::log10(dt * std::max(1.0, k)); };
  const auto identified = boundsOf(result["identification"]["W_D"], "identification.W_D");
  const Index n = identified.first.size();
  std::vector<double> times;
  std::vector<std::pair<Vector, Vector>> bounds{identified};
  for (std::size_t u = 0; u < result["updates"].size(); ++u) {
    const nlohmann::json& update = result["updates"][u];
    require(update.contains("start_step") && update["start_step"].is_number_integer(),
            source + ": updates[" + std::to_string(u) + "].start_step: expected an integer");
    times.push_back(logTime(update["start_step"].get<double>()));
    bounds.push_back(boundsOf(update["W_D"], "updates[" + std::to_string(u) + "].W_D"));
    require(bounds.back().first.size() == n, source + ": updates[" + std::to_string(u) + "].W_D: wrong dimension");
  }
  const double t_end = logTime(result.contains("steps") && result["steps"].is_number() ? result["steps"].get<double>()
                                                                                         : 1.0);
  const int panels = static_cast<int>(n) + 1;
  const int cols = options.columns > 0 ? options.columns : std::min(panels, 3);
  const int rows = (panels + cols - 1) / cols;
  SvgFigure svg(rows, cols, options.panel_width, options.panel_height * 0.6);
  svg.setTitle(options.title.empty() ? "safety filter: model updates (Fig. 5.5) and bounds of W_D (Fig. 5.6)"
                                     : options.title);
  const Style count_style = Style::outlined(kTrajectory, 1.2);
  const Style event = Style::filledOutlined(kRecurrentStroke, 1.0, kRecurrentStroke, 0.8);
  const Style upper_style = Style::outlined(kViolating, 1.2);
  const Style lower_style = Style::outlined(kTerminalStroke, 1.2);
  const double t0 = logTime(1.0);
  {
    SvgPanel& panel = svg.panel(0, 0);
    panel.setAspect(Aspect::Free);
    panel.setAxisLabels("log10 t [s]", "updates");
    std::vector<Point2> staircase{{t0, 0.0}};
    for (std::size_t u = 0; u < times.size(); ++u) {
      staircase.push_back({times[u], static_cast<double>(u)});
      staircase.push_back({times[u], static_cast<double>(u + 1)});
      panel.marker({times[u], static_cast<double>(u + 1)}, 2.0, event);
    }
    staircase.push_back({std::max(t_end, staircase.back().x), static_cast<double>(times.size())});
    panel.polyline(staircase, count_style);
  }
  for (Index i = 0; i < n; ++i) {
    const int p = static_cast<int>(i) + 1;
    SvgPanel& panel = svg.panel(p / cols, p % cols);
    panel.setAspect(Aspect::Free);
    const std::string name = spec && spec->state_names && static_cast<std::size_t>(i) < spec->state_names->size()
                                 ? (*spec->state_names)[static_cast<std::size_t>(i)]
                                 : "x_" + std::to_string(i + 1);
    panel.setAxisLabels("log10 t [s]", "W_D bounds, " + name);
    std::vector<Point2> lower{{t0, bounds[0].first(i)}}, upper{{t0, bounds[0].second(i)}};
    for (std::size_t u = 0; u < times.size(); ++u) {
      lower.push_back({times[u], lower.back().y});
      lower.push_back({times[u], bounds[u + 1].first(i)});
      upper.push_back({times[u], upper.back().y});
      upper.push_back({times[u], bounds[u + 1].second(i)});
    }
    const double last = std::max(t_end, lower.back().x);
    lower.push_back({last, lower.back().y});
    upper.push_back({last, upper.back().y});
    panel.polyline(lower, lower_style);
    panel.polyline(upper, upper_style);
  }
  svg.addLegendEntry("number of updates (at their start)", count_style);
  svg.addLegendEntry("upper bound of W_D", upper_style);
  svg.addLegendEntry("lower bound of W_D", lower_style);
  return svg.render();
}

std::string plotMpcTimeSeriesSvg(const nlohmann::json& result, const ProblemSpec* spec, const PlotOptions& options,
                                 const std::string& source) {
  require(result.is_object() && stringEntry(result, "command") == "mpc", source + ": command: expected an mpc result");
  const auto it = result.find("trajectories");
  require(it != result.end() && it->is_array() && !it->empty(),
          source + ": trajectories: missing (run mpc with --trajectories K or --plot-series)");
  require(result.contains("design") && result["design"].contains("dt") && result["design"]["dt"].is_number(),
          source + ": design.dt: missing");
  const double dt = result["design"]["dt"].get<double>();
  const std::size_t runs = std::min(it->size(), static_cast<std::size_t>(options.max_trajectories));
  require(runs >= 1, "plot: max_trajectories must be >= 1 for a time series");
  // x(t_k), x^(t_k) and u(t_k) of every run, by run.
  std::vector<std::vector<Vector>> states, estimates, inputs;
  for (std::size_t r = 0; r < runs; ++r) {
    const nlohmann::json& t = (*it)[r];
    const std::string path = source + ": trajectories[" + std::to_string(r) + "]";
    const auto read = [&](const char* key) {
      require(t.is_object() && t.contains(key) && t[key].is_array() && !t[key].empty(),
              path + "." + key + ": expected a nonempty list");
      std::vector<Vector> out;
      for (std::size_t i = 0; i < t[key].size(); ++i)
        out.push_back(vectorFromJson(t[key][i], path + "." + key + "[" + std::to_string(i) + "]"));
      return out;
    };
    states.push_back(read("states"));
    estimates.push_back(read("estimates"));
    inputs.push_back(read("inputs"));
  }
  const Index nx = states.front().front().size();
  const Index nu = inputs.front().front().size();
  const int panels = static_cast<int>(nx + nu);
  require(panels <= 100, "plot: at most 100 panels");
  const int cols = options.columns > 0 ? options.columns : std::min(panels, 3);
  const int rows = (panels + cols - 1) / cols;
  SvgFigure svg(rows, cols, options.panel_width, options.panel_height * 0.6);
  svg.setTitle(options.title.empty() ? "output-feedback MPC: time series of the runs" : options.title);
  Style line = Style::outlined(kTrajectory, 0.8);
  line.stroke_opacity = 0.75;
  Style estimate = Style::outlined(kTerminalStroke, 0.8);
  estimate.dash = "3 2";
  Style bound = Style::outlined(kConstraintStroke, 1.2);
  bound.dash = "6 3";
  const auto names = [&](const std::optional<std::vector<std::string>>& given, Index i, const char* prefix) {
    return given && static_cast<std::size_t>(i) < given->size() ? (*given)[static_cast<std::size_t>(i)]
                                                                  : prefix + std::to_string(i + 1);
  };
  for (int p = 0; p < panels; ++p) {
    SvgPanel& panel = svg.panel(p / cols, p % cols);
    panel.setAspect(Aspect::Free);
    const bool is_state = p < nx;
    const Index c = is_state ? p : p - nx;
    const std::string label = is_state ? names(spec ? spec->state_names : std::nullopt, c, "x_")
                                       : names(spec ? spec->input_names : std::nullopt, c, "u_");
    panel.setAxisLabels("t [s]", label);
    const auto series = [&](const std::vector<Vector>& values, const Style& style) {
      std::vector<Point2> points;
      for (std::size_t k = 0; k < values.size(); ++k) {
        require(values[k].size() == (is_state ? nx : nu), source + ": trajectories: vectors of different sizes");
        points.push_back({dt * static_cast<double>(k), values[k](c)});
      }
      if (points.size() >= 2) panel.polyline(points, style);
    };
    for (std::size_t r = 0; r < runs; ++r) {
      if (is_state) {
        series(states[r], line);
        series(estimates[r], estimate);
      } else {
        series(inputs[r], line);
      }
    }
    // The box bounds of X or U, where the spec's polytope has them.
    const std::optional<HPolytope>& set = spec ? (is_state ? spec->state_constraints : spec->input_constraints)
                                                : std::optional<HPolytope>();
    if (set && set->dim() == (is_state ? nx : nu)) {
      const double t_end = dt * static_cast<double>(states.front().size() - 1);
      const Interval box = set->boxEnclosure();
      for (const double v : {box.lower()(c), box.upper()(c)})
        if (std::isfinite(v)) panel.polyline({{0.0, v}, {t_end, v}}, bound);
    }
  }
  svg.addLegendEntry(std::to_string(runs) + " runs: x(t_k), u(t_k)", line);
  svg.addLegendEntry("x^(t_k)", estimate);
  if (spec) svg.addLegendEntry("bounds of X and U", bound);
  return svg.render();
}

std::string plotResultsSvg(const std::vector<nlohmann::json>& files, const PlotOptions& options,
                           const ProblemSpec* spec, const std::vector<std::string>& sources,
                           const traffic::Scenario* scenario) {
  require(!files.empty(), "plot: no file to plot");
  requireTrafficAlone(files, sources);
  if (isTrafficResult(files.front())) {
    return trafficResultSvg(files.front(), options.step, sources.empty() ? "file 1" : sources.front(),
                            scenario != nullptr ? &scenario->lanelets : nullptr, options.title);
  }
  Figure fig;
  if (spec != nullptr) {
    fig.state_names = spec->state_names;
    if (spec->state_constraints) {
      fig.noteDimension(spec->state_constraints->dim(), spec->source.empty() ? "the spec" : spec->source);
      addConstraintSet(fig, *spec->state_constraints);
    }
  }
  for (std::size_t f = 0; f < files.size(); ++f) {
    addFile(fig, files[f], options, spec, f < sources.size() ? sources[f] : "file " + std::to_string(f + 1));
  }
  return render(fig, options);
}

std::string plotResultSvg(const nlohmann::json& result, const PlotOptions& options, const ProblemSpec* spec,
                          const std::string& source, const traffic::Scenario* scenario) {
  return plotResultsSvg({result}, options, spec, {source}, scenario);
}

void requirePlotDims(const PlotOptions& options, Index nx) {
  for (const auto& [i, j] : options.dims) requireDims(i, j, nx, "--dims");
}

std::optional<std::string> findReferencedFile(const nlohmann::json& file, const std::string& key,
                                              const std::string& file_path) {
  namespace fs = std::filesystem;
  if (!file.is_object() || !file.contains(key) || !file[key].is_string()) return std::nullopt;
  const std::string name = file[key].get<std::string>();
  if (name.empty()) return std::nullopt;
  std::error_code ec;
  if (fs::is_regular_file(name, ec)) return name;
  if (fs::path(name).is_relative()) {
    const fs::path beside = fs::path(file_path).parent_path() / name;
    if (fs::is_regular_file(beside, ec)) return beside.string();
  }
  return std::nullopt;
}

std::optional<traffic::Scenario> findTrafficScenario(const nlohmann::json& result, const std::string& file_path,
                                                     std::vector<std::string>& notes) {
  const auto it = result.is_object() ? result.find("scenario") : result.end();
  if (it == result.end() || !it->is_object()) return std::nullopt;  // the figure names the missing field
  const std::string name = stringEntry(*it, "path");
  const auto path = findReferencedFile(*it, "path", file_path);
  if (!path) {
    notes.push_back(file_path + ": its scenario file '" + name + "' was not found: the lanelets are not drawn");
    return std::nullopt;
  }
  traffic::Scenario scenario = traffic::readCommonRoad(*path);
  const std::string benchmark = stringEntry(*it, "benchmark_id");
  if (!benchmark.empty() && scenario.benchmark_id != benchmark) {
    notes.push_back(file_path + ": its scenario file '" + *path + "' holds " + scenario.benchmark_id + ", not " +
                    benchmark + ": the lanelets are not drawn");
    return std::nullopt;
  }
  return scenario;
}

PlotInputs loadPlotInputs(const std::vector<std::string>& paths, const std::optional<std::string>& spec_path) {
  require(!paths.empty(), "plot: no file to plot");
  PlotInputs in;
  bool has_synth = false;
  for (const std::string& path : paths) {
    in.files.push_back(readJsonFile(path));
    in.sources.push_back(path);
    const nlohmann::json& j = in.files.back();
    has_synth = has_synth || stringEntry(j, "command") == "synth";
  }
  requireTrafficAlone(in.files, in.sources);
  if (isTrafficResult(in.files.front())) {  // no spec: the road comes from the scenario file
    in.scenario = findTrafficScenario(in.files.front(), in.sources.front(), in.notes);
    return in;
  }
  // A simulate report alone: its safe set comes from the synth result it names.
  if (!has_synth) {
    for (std::size_t f = 0; f < in.files.size(); ++f) {
      const nlohmann::json& j = in.files[f];
      if (stringEntry(j, "command") != "simulate") continue;
      if (const auto result = findReferencedFile(j, "result", in.sources[f])) {
        in.files.insert(in.files.begin() + static_cast<std::ptrdiff_t>(f), readJsonFile(*result));
        in.sources.insert(in.sources.begin() + static_cast<std::ptrdiff_t>(f), *result);
      } else {
        in.notes.push_back(in.sources[f] + ": its result file '" + stringEntry(j, "result") +
                           "' was not found: the safe set is not drawn (give the synth result too)");
      }
      break;
    }
  }
  if (spec_path) {
    in.spec = loadSpec(*spec_path);
    return in;
  }
  for (std::size_t f = 0; f < in.files.size(); ++f) {
    if (const auto spec = findReferencedFile(in.files[f], "spec", in.sources[f])) {
      in.spec = loadSpec(*spec);
      return in;
    }
  }
  in.notes.push_back("no spec found (the files' \"spec\" entries do not exist here): X and the controller's "
                     "reachable sets are not drawn (give --spec)");
  return in;
}

}  // namespace safeset
