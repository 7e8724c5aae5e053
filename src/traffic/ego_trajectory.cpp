#include "safeset/traffic/ego_trajectory.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <set>
#include <sstream>

#include "safeset/core/error.hpp"
#include "safeset/traffic/lane.hpp"

namespace safeset::traffic {

namespace {

constexpr double kPi = std::numbers::pi;

/// Angle difference b - a wrapped to [-pi, pi].
double angleDifference(double a, double b) {
  double d = std::fmod(b - a, 2.0 * kPi);
  if (d > kPi) d -= 2.0 * kPi;
  if (d < -kPi) d += 2.0 * kPi;
  return d;
}

void appendRectangle(std::vector<Point>& out, const Point& center, double theta, double half_length,
                     double half_width) {
  const Point along(std::cos(theta), std::sin(theta));
  const Point across(-along.y(), along.x());
  for (const double sl : {1.0, -1.0}) {
    for (const double sw : {1.0, -1.0}) out.push_back(center + sl * half_length * along + sw * half_width * across);
  }
}

double polylineLength(const Polyline& line) {
  double length = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

/// Closest point of a polyline to p: its arc length and the point.
struct Projection {
  double s = 0.0;
  Point point = Point::Zero();
  double distance = std::numeric_limits<double>::infinity();
};
Projection project(const Polyline& line, const Point& p) {
  Projection best;
  double s = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Point d = line[i] - line[i - 1];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - line[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Point q = line[i - 1] + u * d;
    const double dist = (p - q).norm();
    if (dist < best.distance) best = {s + u * std::sqrt(len2), q, dist};
    s += std::sqrt(len2);
  }
  if (line.size() == 1) best = {0.0, line[0], (p - line[0]).norm()};
  return best;
}

/// Point at arc length s (clamped to the polyline).
Point pointAt(const Polyline& line, double s) {
  if (line.size() == 1 || s <= 0.0) return line.front();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const double len = (line[i] - line[i - 1]).norm();
    if (s <= len && len > 0.0) return line[i - 1] + (s / len) * (line[i] - line[i - 1]);
    s -= len;
  }
  return line.back();
}

/// Heading of a polyline near arc length s (direction of the segment containing s).
double headingAt(const Polyline& line, double s) {
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Point d = line[i] - line[i - 1];
    const double len = d.norm();
    if ((s <= len || i + 1 == line.size()) && len > 0.0) return std::atan2(d.y(), d.x());
    s -= len;
  }
  const Point d = line.back() - line.front();
  return std::atan2(d.y(), d.x());
}

/// Quintic smoothstep: 0 -> 1 with zero first and second derivatives at both ends.
double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

const Lanelet& laneletOf(const Scenario& scenario, int id) {
  const Lanelet* l = scenario.lanelet(id);
  require(l != nullptr, "route: lanelet " + std::to_string(id) + " does not exist");
  return *l;
}

double parseNumber(std::string_view field, std::string_view source, int line, int column, const char* name) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r')) field.remove_suffix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  const std::string where = std::string(source) + ":" + std::to_string(line) + ": column " + std::to_string(column) +
                            " (" + name + "): ";
  require(!field.empty(), where + "empty value");
  require(ec == std::errc() && ptr == field.data() + field.size(),
          where + "'" + std::string(field) + "' is not a number");
  require(std::isfinite(value), where + "value is not finite");
  return value;
}

}  // namespace

EgoTrajectory::EgoTrajectory(std::vector<TrajectorySample> samples) : samples_(std::move(samples)) {
  require(samples_.size() >= 2, "trajectory: at least two samples are needed, got " + std::to_string(samples_.size()));
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const TrajectorySample& s = samples_[i];
    require(std::isfinite(s.t) && s.position.allFinite() && std::isfinite(s.theta) && std::isfinite(s.v),
            "trajectory: sample " + std::to_string(i + 1) + " has a value that is not finite");
    require(i == 0 || s.t > samples_[i - 1].t,
            "trajectory: sample " + std::to_string(i + 1) + ": times must increase strictly");
  }
}

TrajectorySample EgoTrajectory::at(double t) const {
  const double eps = 1e-9 * std::max(1.0, std::abs(endTime()));
  require(std::isfinite(t) && t >= startTime() - eps && t <= endTime() + eps,
          "trajectory: time " + std::to_string(t) + " s is outside the trajectory [" + std::to_string(startTime()) +
              ", " + std::to_string(endTime()) + "] s");
  t = std::clamp(t, startTime(), endTime());
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](double time, const TrajectorySample& s) { return time < s.t; });
  if (it == samples_.end()) return samples_.back();
  const TrajectorySample& b = *it;
  const TrajectorySample& a = *(it - 1);
  const double u = (t - a.t) / (b.t - a.t);
  return {t, a.position + u * (b.position - a.position), a.theta + u * angleDifference(a.theta, b.theta),
          a.v + u * (b.v - a.v)};
}

EgoTrajectory parseTrajectoryCsv(std::string_view text, std::string_view source_name) {
  static constexpr const char* kNames[] = {"t", "x", "y", "theta", "v"};
  std::vector<TrajectorySample> samples;
  int line_number = 0;
  std::size_t pos = 0;
  bool header_allowed = true;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    if (header_allowed && std::isalpha(static_cast<unsigned char>(line[first])) != 0) {
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    std::vector<std::string_view> fields;
    std::size_t field_start = 0;
    while (true) {
      const std::size_t comma = line.find(',', field_start);
      fields.push_back(line.substr(field_start, comma == std::string_view::npos ? line.npos : comma - field_start));
      if (comma == std::string_view::npos) break;
      field_start = comma + 1;
    }
    const std::string where = std::string(source_name) + ":" + std::to_string(line_number) + ": ";
    require(fields.size() == 4 || fields.size() == 5,
            where + "expected 4 or 5 columns (t,x,y,theta[,v]), got " + std::to_string(fields.size()));
    double values[5] = {0, 0, 0, 0, 0};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      values[c] = parseNumber(fields[c], source_name, line_number, static_cast<int>(c + 1), kNames[c]);
    }
    if (!samples.empty() && !(values[0] > samples.back().t)) {
      throw Error(ErrorCode::InvalidInput, where + "column 1 (t): time " + std::to_string(values[0]) +
                                               " does not increase (previous " + std::to_string(samples.back().t) + ")");
    }
    samples.push_back({values[0], Point(values[1], values[2]), values[3], values[4]});
    if (end == text.size()) break;
  }
  require(samples.size() >= 2, std::string(source_name) + ": a trajectory needs at least two samples, got " +
                                   std::to_string(samples.size()));
  return EgoTrajectory(std::move(samples));
}

EgoTrajectory readTrajectoryCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::IoError, path + ": cannot open the trajectory file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseTrajectoryCsv(text.str(), path);
}

Polygon egoOccupancy(const EgoTrajectory& trajectory, double t_k, int j, double dt, const EgoBody& body) {
  require(j >= 1, "ego occupancy: interval index j must be >= 1");
  require(std::isfinite(dt) && dt > 0.0, "ego occupancy: dt must be positive");
  require(std::isfinite(body.length) && body.length > 0.0 && std::isfinite(body.width) && body.width > 0.0,
          "ego occupancy: body length and width must be positive");
  require(std::isfinite(body.tracking_margin) && body.tracking_margin >= 0.0,
          "ego occupancy: tracking margin must be non-negative");
  const double t0 = t_k + (j - 1) * dt, t1 = t_k + j * dt;
  // The interval ends, and every sample strictly inside.
  std::vector<TrajectorySample> states{trajectory.at(t0)};
  const auto& samples = trajectory.samples();
  for (auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                                  [](double time, const TrajectorySample& s) { return time < s.t; });
       it != samples.end() && it->t < t1; ++it) {
    states.push_back(*it);
  }
  states.push_back(trajectory.at(t1));
  const double r = 0.5 * std::hypot(body.length, body.width);
  double delta = 0.0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    delta = std::max(delta, r * (1.0 - std::cos(0.5 * std::abs(angleDifference(states[i - 1].theta, states[i].theta)))));
  }
  const double grow = body.tracking_margin + delta;
  std::vector<Point> corners;
  corners.reserve(4 * states.size());
  for (const TrajectorySample& s : states) {
    appendRectangle(corners, s.position, s.theta, 0.5 * body.length + grow, 0.5 * body.width + grow);
  }
  return convexHull(std::move(corners));
}

std::vector<Polygon> egoOccupancies(const EgoTrajectory& trajectory, double t_k, int horizon, double dt,
                                    const EgoBody& body) {
  require(horizon >= 1, "ego occupancy: horizon must be >= 1");
  std::vector<Polygon> out;
  out.reserve(static_cast<std::size_t>(horizon));
  for (int j = 1; j <= horizon; ++j) out.push_back(egoOccupancy(trajectory, t_k, j, dt, body));
  return out;
}

LaneletRoute planLaneletRoute(const Scenario& scenario, const PlanningProblem& problem,
                              const CenterLinePlannerOptions& options) {
  const std::string name = "planning problem " + std::to_string(problem.id);
  // Initial lanelet: contains the position, direction closest to the orientation.
  int start = -1;
  double best_heading_error = std::numeric_limits<double>::infinity();
  for (const int id : laneletsContaining(scenario, problem.initial.position)) {
    const Polyline center = laneletOf(scenario, id).centerLine();
    const double s = project(center, problem.initial.position).s;
    const double error = std::abs(angleDifference(headingAt(center, s), problem.initial.orientation));
    if (error < best_heading_error) {
      best_heading_error = error;
      start = id;
    }
  }
  require(start >= 0, name + ": the initial position is on no lanelet");
  std::set<int> goals;
  for (const GoalState& goal : problem.goals) {
    for (const int id : goal.lanelets) {
      if (scenario.lanelet(id) != nullptr) goals.insert(id);
    }
    for (const Rectangle& rect : goal.position.rectangles) {
      for (const int id : laneletsContaining(scenario, rect.center)) goals.insert(id);
    }
    for (const Circle& circle : goal.position.circles) {
      for (const int id : laneletsContaining(scenario, circle.center)) goals.insert(id);
    }
    for (const Polygon& poly : goal.position.polygons) {
      if (poly.vertices.empty()) continue;
      Point c = Point::Zero();
      for (const Point& p : poly.vertices) c += p;
      for (const int id : laneletsContaining(scenario, c / static_cast<double>(poly.vertices.size()))) goals.insert(id);
    }
  }
  require(!goals.empty(), name + ": no goal lanelet (the goal has neither lanelet references nor a position on a lanelet)");

  // Dijkstra over lanelets: the cost of leaving a lanelet along its successor is its length.
  struct Entry {
    double cost;
    int id;
    bool operator>(const Entry& o) const { return cost > o.cost; }
  };
  std::map<int, double> cost{{start, 0.0}};
  std::map<int, std::pair<int, bool>> previous;  // id -> (previous id, lane change)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  queue.push({0.0, start});
  int reached = -1;
  while (!queue.empty()) {
    const Entry e = queue.top();
    queue.pop();
    if (e.cost > cost[e.id]) continue;
    if (goals.count(e.id) != 0) {
      reached = e.id;
      break;
    }
    const Lanelet& l = laneletOf(scenario, e.id);
    auto relax = [&](int next, double c, bool lane_change) {
      if (scenario.lanelet(next) == nullptr) return;
      auto it = cost.find(next);
      if (it == cost.end() || c < it->second) {
        cost[next] = c;
        previous[next] = {e.id, lane_change};
        queue.push({c, next});
      }
    };
    const double length = polylineLength(l.centerLine());
    for (const int next : l.successors) relax(next, e.cost + length, false);
    for (const AdjacentLanelet& adj : {l.adjacent_left, l.adjacent_right}) {
      if (adj.id >= 0 && adj.same_direction) relax(adj.id, e.cost + options.lane_change_cost, true);
    }
  }
  require(reached >= 0, name + ": no route over successors and same-direction neighbours from lanelet " +
                            std::to_string(start) + " reaches a goal lanelet");
  LaneletRoute route;
  for (int id = reached; id != start; id = previous[id].first) {
    route.lanelet_ids.push_back(id);
    route.lane_change.push_back(previous[id].second);
  }
  route.lanelet_ids.push_back(start);
  std::reverse(route.lanelet_ids.begin(), route.lanelet_ids.end());
  std::reverse(route.lane_change.begin(), route.lane_change.end());
  return route;
}

EgoTrajectory planCenterLineTrajectory(const Scenario& scenario, const PlanningProblem& problem, int steps,
                                       int extra_steps, const CenterLinePlannerOptions& options) {
  require(steps >= 1 && extra_steps >= 0, "planner: steps must be >= 1 and extra steps >= 0");
  require(std::isfinite(options.lane_change_duration) && options.lane_change_duration > 0.0,
          "planner: lane change duration must be positive");
  require(std::isfinite(options.sample_dt) && options.sample_dt >= 0.0, "planner: sample dt must be >= 0");
  const LaneletRoute route = planLaneletRoute(scenario, problem, options);
  const double dt = options.sample_dt > 0.0 ? options.sample_dt : scenario.dt;
  const double t_start = problem.initial.time_step * scenario.dt;
  const double duration = (steps + extra_steps) * scenario.dt;

  require(std::isfinite(options.speed) && options.speed >= 0.0, "planner: speed must be >= 0");
  double speed = options.speed > 0.0 ? options.speed : std::max(0.0, problem.initial.velocity);
  for (const int id : route.lanelet_ids) speed = std::min(speed, laneletOf(scenario, id).speed_limit);
  const double needed_length = speed * duration + 10.0;
  constexpr double kSpacing = 0.25;  // m between points of the dense path

  // Dense path along the route.
  Polyline path;
  Polyline center = laneletOf(scenario, route.lanelet_ids.front()).centerLine();
  double s = project(center, problem.initial.position).s;
  auto walk = [&](const Polyline& line, double from, double to) {
    for (double u = from; u < to; u += kSpacing) path.push_back(pointAt(line, u));
  };
  for (std::size_t i = 0; i + 1 < route.lanelet_ids.size(); ++i) {
    const double length = polylineLength(center);
    const Polyline next = laneletOf(scenario, route.lanelet_ids[i + 1]).centerLine();
    if (!route.lane_change[i]) {
      walk(center, s, length);
      center = next;
      s = 0.0;
      continue;
    }
    // Lateral blend from this centre line to the neighbour's over the lane change distance.
    const double distance = std::min(std::max(speed, 1.0) * options.lane_change_duration, std::max(0.0, length - s));
    for (double u = 0.0; u < distance; u += kSpacing) {
      const Point a = pointAt(center, s + u);
      const Point b = project(next, a).point;
      const double w = smoothstep(u / distance);
      path.push_back((1.0 - w) * a + w * b);
    }
    s = project(next, pointAt(center, s + distance)).s;
    center = next;
  }
  // The last route lanelet, then first successors until long enough.
  double covered = polylineLength(path);
  std::set<int> visited(route.lanelet_ids.begin(), route.lanelet_ids.end());
  int current = route.lanelet_ids.back();
  while (true) {
    const double length = polylineLength(center);
    walk(center, s, length);
    covered += std::max(0.0, length - s);
    const Lanelet& l = laneletOf(scenario, current);
    if (covered >= needed_length || l.successors.empty() || visited.count(l.successors.front()) != 0 ||
        scenario.lanelet(l.successors.front()) == nullptr) {
      break;
    }
    current = l.successors.front();
    visited.insert(current);
    center = laneletOf(scenario, current).centerLine();
    s = 0.0;
  }
  path.push_back(center.back());
  path.erase(std::unique(path.begin(), path.end(), [](const Point& a, const Point& b) { return (a - b).norm() < 1e-9; }),
             path.end());
  if (path.size() < 2) path.push_back(path.back() + Point(std::cos(problem.initial.orientation), std::sin(problem.initial.orientation)));
  // Past the end of the road: straight on.
  const double path_length = polylineLength(path);
  if (path_length < needed_length) {
    const double heading = headingAt(path, path_length);
    path.push_back(path.back() + (needed_length - path_length) * Point(std::cos(heading), std::sin(heading)));
  }
  // The initial offset from the centre line fades out linearly over the first 10 m.
  const Point offset = problem.initial.position - path.front();
  constexpr double kFade = 10.0;
  double arc = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) arc += (path[i] - path[i - 1]).norm();
    if (arc >= kFade) break;
    path[i] += (1.0 - arc / kFade) * offset;
  }

  std::vector<TrajectorySample> samples;
  const int count = static_cast<int>(std::ceil(duration / dt - 1e-9));
  for (int i = 0; i <= count; ++i) {
    const double t = std::min(i * dt, duration);
    const double along = speed * t;
    const double heading = speed > 0.0 ? headingAt(path, along) : problem.initial.orientation;
    samples.push_back({t_start + t, pointAt(path, along), heading, speed});
  }
  // Headings continuous (no 2 pi jumps), so the CSV is easy to read.
  for (std::size_t i = 1; i < samples.size(); ++i) {
    samples[i].theta = samples[i - 1].theta + angleDifference(samples[i - 1].theta, samples[i].theta);
  }
  return EgoTrajectory(std::move(samples));
}

std::string trajectoryToCsv(const EgoTrajectory& trajectory) {
  std::string out = "t,x,y,theta,v\n";
  char buffer[160];
  for (const TrajectorySample& s : trajectory.samples()) {
    std::snprintf(buffer, sizeof buffer, "%.17g,%.17g,%.17g,%.17g,%.17g\n", s.t, s.position.x(), s.position.y(),
                  s.theta, s.v);
    out += buffer;
  }
  return out;
}

}  // namespace safeset::traffic
