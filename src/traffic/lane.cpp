#include "safeset/traffic/lane.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset::traffic {
namespace {

/// Border points of successive lanelets closer than this are the same joint point (m).
constexpr double kJointTolerance = 1e-6;
/// Bound on the number of lanes from one lanelet: branching road networks could otherwise
/// make the enumeration exponential in min_length.
constexpr std::size_t kMaxLanes = 10000;

double length(const Polyline& line) {
  double total = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) total += (line[i] - line[i - 1]).norm();
  return total;
}

const Lanelet& checkedLanelet(const Scenario& scenario, int id, const std::string& context) {
  const Lanelet* l = scenario.lanelet(id);
  require(l != nullptr, context + ": lanelet " + std::to_string(id) + " does not exist");
  require(l->left_border.size() == l->right_border.size() && l->left_border.size() >= 2,
          context + ": lanelet " + std::to_string(id) + " needs equally long borders of at least 2 points");
  return *l;
}

Lane makeLane(const std::vector<const Lanelet*>& path) {
  Lane lane;
  for (const Lanelet* l : path) {
    lane.lanelet_ids.push_back(l->id);
    lane.speed_limit = lane.lanelet_ids.size() == 1 ? l->speed_limit : std::max(lane.speed_limit, l->speed_limit);
    std::size_t first = 0;
    if (!lane.left_border.empty() &&
        (lane.left_border.back() - l->left_border.front()).norm() <= kJointTolerance &&
        (lane.right_border.back() - l->right_border.front()).norm() <= kJointTolerance)
      first = 1;  // drop the joint from both borders so that they keep equal point counts
    lane.left_border.insert(lane.left_border.end(), l->left_border.begin() + static_cast<std::ptrdiff_t>(first),
                            l->left_border.end());
    lane.right_border.insert(lane.right_border.end(), l->right_border.begin() + static_cast<std::ptrdiff_t>(first),
                             l->right_border.end());
  }
  lane.center_line.reserve(lane.left_border.size());
  for (std::size_t i = 0; i < lane.left_border.size(); ++i)
    lane.center_line.push_back(0.5 * (lane.left_border[i] + lane.right_border[i]));
  return lane;
}

/// p on segment [a, b] up to a tolerance relative to the coordinates' magnitude.
bool onSegment(const Point& p, const Point& a, const Point& b) {
  const double tol = 1e-9 * std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm() <= tol;
}

/// Point in simple polygon, boundary included (crossing number plus an on-edge test).
bool covers(const std::vector<Point>& v, const Point& p) {
  bool inside = false;
  const std::size_t n = v.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (onSegment(p, v[j], v[i])) return true;
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x = v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

std::vector<Lane> lanesFrom(const Scenario& scenario, int start_id, double min_length) {
  require(!std::isnan(min_length) && min_length >= 0.0, "lanesFrom: min_length must be >= 0");
  const std::string context = "lanesFrom(" + std::to_string(start_id) + ")";
  // Depth-first over successor chains with an explicit stack (road networks may be long).
  struct Frame {
    const Lanelet* lanelet;
    double length;  ///< centre-line length from the lane start to the end of this lanelet
    std::vector<const Lanelet*> next;
    std::size_t i = 0;
  };
  std::vector<Frame> stack;
  std::set<int> on_path;  ///< ids of the lanelets on the stack
  std::vector<Lane> lanes;
  const auto push = [&](const Lanelet& l, double length_before) {
    Frame f{&l, length_before + length(l.centerLine()), {}, 0};
    on_path.insert(l.id);
    if (f.length < min_length) {
      for (const int s : l.successors) {
        const Lanelet& next = checkedLanelet(scenario, s, context + ": successor of " + std::to_string(l.id));
        if (on_path.count(next.id) == 0 && std::find(f.next.begin(), f.next.end(), &next) == f.next.end())
          f.next.push_back(&next);
      }
    }
    stack.push_back(std::move(f));
  };
  const auto pop = [&] {
    on_path.erase(stack.back().lanelet->id);
    stack.pop_back();
  };
  push(checkedLanelet(scenario, start_id, context), 0.0);
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.next.empty()) {
      std::vector<const Lanelet*> path;
      path.reserve(stack.size());
      for (const Frame& f : stack) path.push_back(f.lanelet);
      lanes.push_back(makeLane(path));
      require(lanes.size() <= kMaxLanes, context + ": more than " + std::to_string(kMaxLanes) +
                                             " lanes within " + std::to_string(min_length) + " m");
      pop();
    } else if (top.i < top.next.size()) {
      const Lanelet& next = *top.next[top.i++];
      push(next, top.length);  // invalidates `top`
    } else {
      pop();
    }
  }
  return lanes;
}

std::vector<int> laneletsContaining(const Scenario& scenario, const Point& p) {
  std::vector<int> ids;
  if (!p.allFinite()) return ids;
  for (const Lanelet& l : scenario.lanelets) {
    if (l.left_border.empty() || l.right_border.empty()) continue;
    Point lo = l.left_border.front(), hi = lo;
    for (const Polyline* border : {&l.left_border, &l.right_border})
      for (const Point& q : *border) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
    if ((p.array() < lo.array() - 1e-9 * (1.0 + lo.cwiseAbs().array())).any() ||
        (p.array() > hi.array() + 1e-9 * (1.0 + hi.cwiseAbs().array())).any())
      continue;
    const Polygon outline = laneletPolygon(l);
    if (outline.vertices.size() >= 3 ? covers(outline.vertices, p)
                                     : outline.vertices.size() == 2 && onSegment(p, outline.vertices[0], outline.vertices[1]))
      ids.push_back(l.id);
  }
  return ids;
}

Polygon laneletPolygon(const Lanelet& lanelet) {
  Polygon poly;
  const auto add = [&](const Point& q) {
    if (poly.vertices.empty() || poly.vertices.back() != q) poly.vertices.push_back(q);
  };
  for (const Point& q : lanelet.right_border) add(q);
  for (auto it = lanelet.left_border.rbegin(); it != lanelet.left_border.rend(); ++it) add(*it);
  while (poly.vertices.size() > 1 && poly.vertices.front() == poly.vertices.back()) poly.vertices.pop_back();
  double twice_area = 0.0;
  const std::size_t n = poly.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = poly.vertices[i];
    const Point& b = poly.vertices[(i + 1) % n];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  if (twice_area < 0.0) std::reverse(poly.vertices.begin(), poly.vertices.end());
  return poly;
}

}  // namespace safeset::traffic
