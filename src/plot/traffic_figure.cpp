// The figure of a traffic result: lanelets, occupancies, ego, obstacle bodies.
#include "safeset/plot/traffic_figure.hpp"

#include <algorithm>
#include <iterator>

#include "safeset/core/error.hpp"
#include "safeset/plot/svg_canvas.hpp"
#include "safeset/traffic/lane.hpp"

namespace safeset {

namespace {

std::vector<Point2> toPoints(const std::vector<traffic::Point>& points) {
  std::vector<Point2> out;
  out.reserve(points.size());
  for (const traffic::Point& p : points) out.push_back({p.x(), p.y()});
  return out;
}

void includeBox(WorldBox& box, const std::vector<traffic::Point>& points) {
  for (const traffic::Point& p : points) box.include(Point2{p.x(), p.y()});
}

}  // namespace

std::string trafficResultToSvg(const TrafficJobResult& result, int k) {
  const traffic::ScenarioVerification* v = result.anytime ? &*result.anytime : (result.traditional ? &*result.traditional : nullptr);
  require(v != nullptr && k >= 0 && k < static_cast<int>(v->steps.size()),
          "--plot-step: " + std::to_string(k) + " is not a verified step");
  const traffic::StepVerification& step = v->steps[static_cast<std::size_t>(k)];
  const std::string algorithm = result.anytime ? "Alg. 6.2" : "Alg. 6.1";

  SvgFigure figure(1, 1, 900.0, 640.0, 220.0);
  SvgPanel& panel = figure.panel(0, 0);
  panel.setAxisLabels("x / m", "y / m");
  panel.setTitle(result.scenario.benchmark_id + ", k = " + std::to_string(step.k) + " (t = " +
                 std::to_string(step.t).substr(0, std::to_string(step.t).find('.') + 3) + " s), " + algorithm + ": " +
                 (step.safe ? "safe" : "unsafe (interval " + std::to_string(step.first_colliding_interval) +
                                           ", participant " + std::to_string(step.colliding_participant) + ")"));

  // View: everything that moves, padded by 15 m (the road network may be far larger).
  WorldBox view;
  for (const traffic::Polygon& p : step.ego) includeBox(view, p.vertices);
  for (const traffic::Obstacle& o : result.scenario.obstacles) {
    if (const auto state = o.stateAt(step.time_step)) {
      for (const traffic::Polygon& p : traffic::obstacleBody(o, *state)) includeBox(view, p.vertices);
    }
  }
  if (!view.empty()) {
    constexpr double kPad = 15.0;
    panel.setLimits({view.x_min - kPad, view.x_max + kPad, view.y_min - kPad, view.y_max + kPad});
  }

  const Style lanelet_style = Style::filledOutlined(Color{235, 235, 235}, 1.0, Color{150, 150, 150}, 0.6);
  for (const traffic::Lanelet& l : result.scenario.lanelets) {
    panel.polygon(toPoints(traffic::laneletPolygon(l).vertices), lanelet_style);
  }
  figure.addLegendEntry("lanelets", lanelet_style);

  static const Color kParticipantColors[] = {{31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {140, 86, 75},
                                             {23, 190, 207}, {188, 189, 34}};
  const Color white{255, 255, 255};
  for (std::size_t i = 0; i < step.participants.size(); ++i) {
    const traffic::ParticipantVerdict& p = step.participants[i];
    const Color base = kParticipantColors[i % std::size(kParticipantColors)];
    const std::size_t n = p.occupancy.size();
    for (std::size_t j = n; j-- > 0;) {  // later intervals first, lighter
      const traffic::OccupancySet& o = p.occupancy[j];
      if (o.whole_plane) continue;
      const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
      const Style style = Style::filledOutlined(Color::mix(base, white, lightness), 0.9, base, 0.4);
      for (const traffic::Polygon& part : o.parts) {
        if (part.vertices.size() >= 3) panel.polygon(toPoints(part.vertices), style);
      }
    }
    figure.addLegendEntry("occupancy of " + std::to_string(p.participant_id) + (p.collision ? " (collision)" : ""),
                          Style::filled(Color::mix(base, white, 0.4), 0.9));
  }
  const Color ego_color{214, 39, 40};
  const std::size_t n = step.ego.size();
  for (std::size_t j = n; j-- > 0;) {
    const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
    panel.polygon(toPoints(step.ego[j].vertices),
                  Style::filledOutlined(Color::mix(ego_color, white, lightness), 0.8, ego_color, 0.4));
  }
  figure.addLegendEntry("ego occupancy T_k^(j)", Style::filled(Color::mix(ego_color, white, 0.4), 0.8));

  const Style body_style = Style::filledOutlined(Color{20, 40, 110}, 1.0, Color{0, 0, 0}, 0.8);
  for (const traffic::Obstacle& o : result.scenario.obstacles) {
    const auto state = o.stateAt(step.time_step);
    if (!state) continue;
    for (const traffic::Polygon& p : traffic::obstacleBody(o, *state)) panel.polygon(toPoints(p.vertices), body_style);
    panel.text({state->position.x(), state->position.y() + 3.0}, std::to_string(o.id), 12.0, "middle");
  }
  figure.addLegendEntry("obstacles at t_k", body_style);
  if (result.trajectory) {
    const traffic::TrajectorySample s = result.trajectory->at(std::clamp(step.t, result.trajectory->startTime(), result.trajectory->endTime()));
    const Style ego_body = Style::filledOutlined(Color{255, 255, 255}, 1.0, Color{0, 0, 0}, 1.0);
    panel.polygon(toPoints(traffic::orientedRectangle(s.position, result.ego.length, result.ego.width, s.theta).vertices), ego_body);
    figure.addLegendEntry("ego at t_k", ego_body);
  }
  return figure.render();
}

}  // namespace safeset
