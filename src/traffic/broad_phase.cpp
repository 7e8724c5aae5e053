#include "safeset/traffic/broad_phase.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace safeset::traffic {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Box boxOf(const Point& a, const Point& b, double radius) {
  return {a.cwiseMin(b) - Point(radius, radius), a.cwiseMax(b) + Point(radius, radius)};
}

/// Whether the segment [a, b] comes within `radius` of the convex polygon (counter-clockwise or
/// clockwise): an end point inside, or some edge within the radius (segmentDistance is 0 when
/// they cross).
bool segmentNear(const Point& a, const Point& b, double radius, const Polygon& polygon) {
  const std::size_t n = polygon.vertices.size();
  if (n < 3) return false;
  if (contains(polygon, a) || contains(polygon, b)) return true;
  for (std::size_t i = 0; i < n; ++i)
    if (segmentDistance(a, b, polygon.vertices[i], polygon.vertices[(i + 1) % n]) <= radius) return true;
  return false;
}

/// Some M2 interval bound (capsule) meets its T_k^(j).
bool accelerationBasedMayInteract(const ObstacleState& s, double a_max, double r, double dt, const EgoCorridor& ego,
                                  const MeasurementError& error) {
  const std::size_t n = ego.intervals.size();
  const Point v = s.velocity * Point(std::cos(s.orientation), std::sin(s.orientation));
  const double inflate = 1.0 / std::cos(std::numbers::pi / 8.0);
  const double t_n = static_cast<double>(n) * dt;
  const double margin = kBroadPhaseMargin * (1.0 + s.position.cwiseAbs().maxCoeff() * 1e-6);
  const double velocity_error = error.speed + 2.0 * std::abs(s.velocity) * std::sin(0.5 * error.heading);
  const auto radius = [&](double t) {
    return (0.5 * a_max * t * t + error.position + velocity_error * t + r) * inflate + margin;
  };
  if (!boxOf(s.position, s.position + t_n * v, radius(t_n)).overlaps(ego.box)) return false;
  for (std::size_t j = 0; j < n; ++j) {
    const double t0 = static_cast<double>(j) * dt, t1 = static_cast<double>(j + 1) * dt;
    const Point a = s.position + t0 * v, b = s.position + t1 * v;
    const double rho = radius(t1);
    if (boxOf(a, b, rho).overlaps(ego.boxes[j]) && segmentNear(a, b, rho, ego.intervals[j])) return true;
  }
  return false;
}

/// Some M1 square meets its T_k^(j) (the squares are axis-aligned: box test, then SAT).
bool infiniteAccelerationMayInteract(const ObstacleState& s, double v_max, double r, double dt, const EgoCorridor& ego) {
  const std::size_t n = ego.intervals.size();
  const double margin = kBroadPhaseMargin * (1.0 + s.position.cwiseAbs().maxCoeff() * 1e-6);
  for (std::size_t j = 0; j < n; ++j) {
    const double half = static_cast<double>(j + 1) * dt * v_max + r + margin;
    const Box square = boxOf(s.position, s.position, half);
    if (!square.overlaps(ego.boxes[j])) continue;
    const Polygon q{{square.lo, Point(square.hi.x(), square.lo.y()), square.hi, Point(square.lo.x(), square.hi.y())}, true};
    if (convexOverlap(q, ego.intervals[j])) return true;
  }
  return false;
}

}  // namespace

EgoCorridor egoCorridor(const std::vector<Polygon>& ego) {
  EgoCorridor c;
  c.intervals = ego;
  c.box = {Point(kInf, kInf), Point(-kInf, -kInf)};
  for (const Polygon& p : ego) {
    c.boxes.push_back(boundingBox(p));
    if (p.vertices.empty()) continue;
    c.box.lo = c.box.lo.cwiseMin(c.boxes.back().lo);
    c.box.hi = c.box.hi.cwiseMax(c.boxes.back().hi);
  }
  return c;
}

bool mayInteract(const ObstacleState& observed, const ParticipantConstraints& constraints, double body_radius,
                 double dt, const std::vector<OccupancyModelKind>& models, const EgoCorridor& corridor,
                 const MeasurementError& error) {
  const auto has = [&](OccupancyModelKind m) { return std::find(models.begin(), models.end(), m) != models.end(); };
  const bool m1 = has(OccupancyModelKind::InfiniteAcceleration), m2 = has(OccupancyModelKind::AccelerationBased);
  if (!m1 && !m2) return true;
  if (m2 && !accelerationBasedMayInteract(observed, constraints.a_max, body_radius, dt, corridor, error)) return false;
  if (m1 && !infiniteAccelerationMayInteract(observed, constraints.v_max, body_radius + error.position, dt, corridor))
    return false;
  return true;
}

}  // namespace safeset::traffic
