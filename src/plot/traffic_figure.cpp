// The figure of a traffic result file: lanelets, occupancies, ego, obstacle bodies.
#include "safeset/plot/traffic_figure.hpp"

#include <nlohmann/json.hpp>

#include <iterator>

#include "safeset/core/error.hpp"
#include "safeset/plot/svg_canvas.hpp"
#include "safeset/traffic/lane.hpp"

namespace safeset {

namespace {

using nlohmann::json;

/// Reads the entries of a result file, naming "<source>: <field>" in every error.
struct Reader {
  std::string source;

  [[nodiscard]] std::string where(const std::string& field) const { return source + ": " + field; }

  const json& field(const json& object, const std::string& key, const std::string& path) const {
    require(object.is_object(), where(path) + ": expected an object");
    const auto it = object.find(key);
    require(it != object.end(), where(path.empty() ? key : path + "." + key) + ": missing");
    return *it;
  }
  /// A figure entry: missing means the file was written without figure data.
  const json& figureField(const json& object, const std::string& key, const std::string& path) const {
    const auto it = object.find(key);
    require(it != object.end(), where(path + "." + key) +
                                    ": missing (no figure data: the result was written with --figure-data none)");
    return *it;
  }
  double number(const json& v, const std::string& path) const {
    require(v.is_number(), where(path) + ": expected a number");
    return v.get<double>();
  }
  int integer(const json& v, const std::string& path) const {
    require(v.is_number_integer(), where(path) + ": expected an integer");
    return v.get<int>();
  }
  std::string string(const json& v, const std::string& path) const {
    require(v.is_string(), where(path) + ": expected a string");
    return v.get<std::string>();
  }
  bool boolean(const json& v, const std::string& path) const {
    require(v.is_boolean(), where(path) + ": expected true or false");
    return v.get<bool>();
  }
  Point2 point(const json& v, const std::string& path) const {
    require(v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number(),
            where(path) + ": expected a point [x, y]");
    return {v[0].get<double>(), v[1].get<double>()};
  }
  std::vector<Point2> polygon(const json& v, const std::string& path) const {
    require(v.is_array(), where(path) + ": expected a polygon (a list of points [x, y])");
    std::vector<Point2> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(point(v[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<std::vector<Point2>> polygons(const json& v, const std::string& path) const {
    require(v.is_array(), where(path) + ": expected a list of polygons");
    std::vector<std::vector<Point2>> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(polygon(v[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
  const json& list(const json& v, const std::string& path) const {
    require(v.is_array(), where(path) + ": expected a list");
    return v;
  }
};

std::vector<Point2> toPoints(const std::vector<traffic::Point>& points) {
  std::vector<Point2> out;
  out.reserve(points.size());
  for (const traffic::Point& p : points) out.push_back({p.x(), p.y()});
  return out;
}

void includeBox(WorldBox& box, const std::vector<Point2>& points) {
  for (const Point2& p : points) box.include(p);
}

struct Occupancy {
  bool whole_plane = false;
  std::vector<std::vector<Point2>> parts;
};

struct Participant {
  int id = 0;
  bool collision = false;
  std::vector<Occupancy> occupancy;  ///< O_k^(j), j = 1..N
};

struct ObstacleBody {
  int id = 0;
  Point2 position;
  std::vector<std::vector<Point2>> parts;
};

}  // namespace

std::string trafficResultSvg(const json& result, int k, const std::string& source,
                             const std::vector<traffic::Lanelet>* lanelets, const std::string& title) {
  const Reader r{source};
  require(result.is_object(), source + ": expected a JSON object (a traffic result)");
  const char* algorithm_key = result.contains("anytime") ? "anytime" : "traditional";
  require(result.contains(algorithm_key), r.where("anytime") + ": missing (the file has neither anytime nor traditional steps)");
  const std::string steps_path = std::string(algorithm_key) + ".steps";
  const json& steps = r.list(r.field(result[algorithm_key], "steps", algorithm_key), steps_path);
  require(k >= 0 && static_cast<std::size_t>(k) < steps.size(),
          "--step: " + std::to_string(k) + " is not a verified step of " + source +
              (steps.empty() ? std::string(" (it has none)") : " (k = 0.." + std::to_string(steps.size() - 1) + ")"));
  const std::string path = steps_path + "[" + std::to_string(k) + "]";
  const json& step = steps[static_cast<std::size_t>(k)];
  require(step.is_object(), r.where(path) + ": expected an object");

  // Read everything before drawing: a malformed file fails with its field named.
  const int step_k = r.integer(r.field(step, "k", path), path + ".k");
  const double t = r.number(r.field(step, "t", path), path + ".t");
  const std::string verdict = r.string(r.field(step, "verdict", path), path + ".verdict");
  require(verdict == "safe" || verdict == "unsafe", r.where(path + ".verdict") + ": expected \"safe\" or \"unsafe\"");
  const bool safe = verdict == "safe";
  const int colliding_interval =
      safe ? 0 : r.integer(r.field(step, "first_colliding_interval", path), path + ".first_colliding_interval");
  const int colliding_participant =
      safe ? -1 : r.integer(r.field(step, "colliding_participant", path), path + ".colliding_participant");

  std::vector<Participant> participants;
  const json& ps = r.list(r.field(step, "participants", path), path + ".participants");
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string pp = path + ".participants[" + std::to_string(i) + "]";
    Participant p;
    p.id = r.integer(r.field(ps[i], "id", pp), pp + ".id");
    p.collision = r.string(r.field(ps[i], "verdict", pp), pp + ".verdict") == "unsafe";
    const json& occupancy = r.list(r.figureField(ps[i], "occupancy", pp), pp + ".occupancy");
    for (std::size_t j = 0; j < occupancy.size(); ++j) {
      const std::string op = pp + ".occupancy[" + std::to_string(j) + "]";
      Occupancy o;
      o.whole_plane = r.boolean(r.field(occupancy[j], "whole_plane", op), op + ".whole_plane");
      o.parts = r.polygons(r.field(occupancy[j], "parts", op), op + ".parts");
      p.occupancy.push_back(std::move(o));
    }
    participants.push_back(std::move(p));
  }
  const std::vector<std::vector<Point2>> ego =
      r.polygons(r.figureField(step, "ego_occupancy", path), path + ".ego_occupancy");
  std::vector<ObstacleBody> obstacles;
  const json& bodies = r.list(r.figureField(step, "obstacle_bodies", path), path + ".obstacle_bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string bp = path + ".obstacle_bodies[" + std::to_string(i) + "]";
    ObstacleBody b;
    b.id = r.integer(r.field(bodies[i], "id", bp), bp + ".id");
    b.position = r.point(r.field(bodies[i], "position", bp), bp + ".position");
    b.parts = r.polygons(r.field(bodies[i], "parts", bp), bp + ".parts");
    obstacles.push_back(std::move(b));
  }
  const json& ego_body_entry = r.figureField(step, "ego_body", path);
  const std::optional<std::vector<Point2>> ego_body =
      ego_body_entry.is_null() ? std::nullopt : std::optional(r.polygon(ego_body_entry, path + ".ego_body"));
  const std::string benchmark =
      r.string(r.field(r.field(result, "scenario", ""), "benchmark_id", "scenario"), "scenario.benchmark_id");
  const std::string algorithm = std::string(algorithm_key) == "anytime" ? "Alg. 6.2" : "Alg. 6.1";

  SvgFigure figure(1, 1, 900.0, 640.0, 220.0);
  SvgPanel& panel = figure.panel(0, 0);
  panel.setAxisLabels("x / m", "y / m");
  panel.setTitle(!title.empty() ? title
                                : benchmark + ", k = " + std::to_string(step_k) + " (t = " +
                                      std::to_string(t).substr(0, std::to_string(t).find('.') + 3) + " s), " +
                                      algorithm + ": " +
                                      (safe ? "safe"
                                            : "unsafe (interval " + std::to_string(colliding_interval) +
                                                  ", participant " + std::to_string(colliding_participant) + ")"));

  // View: everything that moves, padded by 15 m (the road network may be far larger).
  WorldBox view;
  for (const auto& p : ego) includeBox(view, p);
  for (const ObstacleBody& o : obstacles) {
    for (const auto& p : o.parts) includeBox(view, p);
  }
  if (!view.empty()) {
    constexpr double kPad = 15.0;
    panel.setLimits({view.x_min - kPad, view.x_max + kPad, view.y_min - kPad, view.y_max + kPad});
  }

  if (lanelets != nullptr) {
    const Style lanelet_style = Style::filledOutlined(Color{235, 235, 235}, 1.0, Color{150, 150, 150}, 0.6);
    for (const traffic::Lanelet& l : *lanelets) {
      panel.polygon(toPoints(traffic::laneletPolygon(l).vertices), lanelet_style);
    }
    figure.addLegendEntry("lanelets", lanelet_style);
  }

  static const Color kParticipantColors[] = {{31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {140, 86, 75},
                                             {23, 190, 207}, {188, 189, 34}};
  const Color white{255, 255, 255};
  for (std::size_t i = 0; i < participants.size(); ++i) {
    const Participant& p = participants[i];
    const Color base = kParticipantColors[i % std::size(kParticipantColors)];
    const std::size_t n = p.occupancy.size();
    for (std::size_t j = n; j-- > 0;) {  // later intervals first, lighter
      const Occupancy& o = p.occupancy[j];
      if (o.whole_plane) continue;
      const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
      const Style style = Style::filledOutlined(Color::mix(base, white, lightness), 0.9, base, 0.4);
      for (const auto& part : o.parts) {
        if (part.size() >= 3) panel.polygon(part, style);
      }
    }
    figure.addLegendEntry("occupancy of " + std::to_string(p.id) + (p.collision ? " (collision)" : ""),
                          Style::filled(Color::mix(base, white, 0.4), 0.9));
  }
  const Color ego_color{214, 39, 40};
  const std::size_t n = ego.size();
  for (std::size_t j = n; j-- > 0;) {
    const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
    panel.polygon(ego[j], Style::filledOutlined(Color::mix(ego_color, white, lightness), 0.8, ego_color, 0.4));
  }
  figure.addLegendEntry("ego occupancy T_k^(j)", Style::filled(Color::mix(ego_color, white, 0.4), 0.8));

  const Style body_style = Style::filledOutlined(Color{20, 40, 110}, 1.0, Color{0, 0, 0}, 0.8);
  for (const ObstacleBody& o : obstacles) {
    for (const auto& p : o.parts) panel.polygon(p, body_style);
    panel.text({o.position.x, o.position.y + 3.0}, std::to_string(o.id), 12.0, "middle");
  }
  figure.addLegendEntry("obstacles at t_k", body_style);
  if (ego_body) {
    const Style ego_style = Style::filledOutlined(Color{255, 255, 255}, 1.0, Color{0, 0, 0}, 1.0);
    panel.polygon(*ego_body, ego_style);
    figure.addLegendEntry("ego at t_k", ego_style);
  }
  return figure.render();
}

}  // namespace safeset
