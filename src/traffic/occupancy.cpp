#include "safeset/traffic/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <tuple>

#include "safeset/core/error.hpp"

namespace safeset::traffic {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Largest angle between sampled body orientations of M2's swept footprint.
constexpr double kFootprintStep = std::numbers::pi / 8.0;
/// Relative slack in the convexity test of merged quads: the hull is a superset either way, a
/// small slack merges gently curved runs into one piece (fewer pieces, at most 1% more area).
constexpr double kRunAreaSlack = 1e-2;
/// Lanes are extended at most this many times (doubling) to cover the furthest reach.
constexpr int kMaxLaneExtensions = 5;
/// At most this many start lanelets (containing + adjacent) per participant.
constexpr std::size_t kMaxStartLanelets = 64;

Point rotate(const Point& p, double c, double s) { return {c * p.x() - s * p.y(), s * p.x() + c * p.y()}; }

double pointSegmentDistance(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Euclidean distance from p to a convex polygon (0 inside).
double distanceToConvex(const Polygon& poly, const Point& p) {
  if (contains(poly, p)) return 0.0;
  double d = kInf;
  const std::size_t n = poly.vertices.size();
  for (std::size_t i = 0; i < n; ++i) d = std::min(d, pointSegmentDistance(p, poly.vertices[i], poly.vertices[(i + 1) % n]));
  return d;
}

/// Square <p, half I> as a polygon.
Polygon square(const Point& p, double half) {
  return Polygon{{p + Point(-half, -half), p + Point(half, -half), p + Point(half, half), p + Point(-half, half)}, true};
}

/// Clip `piece` to the square <p, half I> unless the square contains its bounding box.
Polygon clipToSquare(Polygon piece, const Point& p, double half) {
  const Box b = boundingBox(piece);
  if (b.lo.x() >= p.x() - half && b.lo.y() >= p.y() - half && b.hi.x() <= p.x() + half && b.hi.y() <= p.y() + half)
    return piece;
  return clipConvex(piece, square(p, half));
}

void pushPiece(std::vector<Polygon>& out, Polygon piece) {
  if (piece.vertices.size() >= 3) out.push_back(std::move(piece));
}

/// Cross-section of quad i at fraction lambda: its left and right end points.
std::pair<Point, Point> section(const LaneTrack& lane, std::size_t i, double lambda) {
  return {lane.left[i] + lambda * (lane.left[i + 1] - lane.left[i]), lane.right[i] + lambda * (lane.right[i + 1] - lane.right[i])};
}

/// Fractions lambda in [0, 1] with p on the line of the interpolated cross-section of quad i:
/// cross(R(l) - L(l), p - L(l)) = 0 is quadratic in l.
std::vector<double> sectionFractions(const LaneTrack& lane, std::size_t i, const Point& p) {
  const Point d0 = lane.right[i] - lane.left[i];
  const Point dd = (lane.right[i + 1] - lane.left[i + 1]) - d0;
  const Point dl = lane.left[i + 1] - lane.left[i];
  const Point p0 = p - lane.left[i];
  const auto cr = [](const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); };
  const double qa = -cr(dd, dl), qb = cr(dd, p0) - cr(d0, dl), qc = cr(d0, p0);
  std::vector<double> roots;
  const double scale = std::max({std::abs(qa), std::abs(qb), std::abs(qc), 1e-300});
  if (std::abs(qa) <= 1e-12 * scale) {
    if (std::abs(qb) > 0.0) roots.push_back(-qc / qb);
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      roots.push_back((-qb + sq) / (2.0 * qa));
      roots.push_back((-qb - sq) / (2.0 * qa));
    }
  }
  std::vector<double> out;
  for (double r : roots)
    if (r >= -1e-9 && r <= 1.0 + 1e-9) out.push_back(std::clamp(r, 0.0, 1.0));
  return out;
}

/// (quad, fraction) of centre-line coordinate s, clamped to the lane.
std::pair<std::size_t, double> locateCoordinate(const LaneTrack& lane, double s) {
  const std::size_t nq = lane.quads.size();
  const auto it = std::upper_bound(lane.s.begin(), lane.s.end(), s);
  std::size_t i = it == lane.s.begin() ? 0 : static_cast<std::size_t>(it - lane.s.begin()) - 1;
  i = std::min(i, nq - 1);
  const double ds = lane.s[i + 1] - lane.s[i];
  const double lambda = ds > 0.0 ? std::clamp((s - lane.s[i]) / ds, 0.0, 1.0) : 0.0;
  return {i, lambda};
}

/// Half-width (m) bounds of a shape in its own frame: the centred rectangle covering it.
void bodyExtent(const Shape& shape, double& length, double& width) {
  double hx = 0.0, hy = 0.0;
  const auto add = [&](const Point& p) {
    hx = std::max(hx, std::abs(p.x()));
    hy = std::max(hy, std::abs(p.y()));
  };
  for (const Rectangle& r : shape.rectangles)
    for (const Point& c : orientedRectangle(r.center, r.length, r.width, r.orientation).vertices) add(c);
  for (const Circle& c : shape.circles) {
    add(c.center + Point(c.radius, c.radius));
    add(c.center - Point(c.radius, c.radius));
  }
  for (const Polygon& p : shape.polygons)
    for (const Point& v : p.vertices) add(v);
  length = 2.0 * hx;
  width = 2.0 * hy;
}

bool finiteState(const ObstacleState& s) {
  return s.position.allFinite() && std::isfinite(s.orientation) && std::isfinite(s.velocity);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Reach bounds (M3, docs/numerics.md §7.5)

double furthestReach(double v0, double v_limit, double a_max, double v_switch, double t) {
  if (t <= 0.0) return 0.0;
  double v = std::max(v0, 0.0);
  const double v_top = std::max(v, v_limit);
  double dist = 0.0;
  // Phase 1: full acceleration up to min(v_s, v').
  const double v1 = std::min(v_switch, v_top);
  if (v < v1) {
    const double t1 = (v1 - v) / a_max;
    if (t <= t1) return dist + v * t + 0.5 * a_max * t * t;
    dist += (v1 * v1 - v * v) / (2.0 * a_max);
    t -= t1;
    v = v1;
  }
  // Phase 2: power-limited a = a_max v_s / v (C2) up to v'.
  if (v < v_top) {
    const double k = a_max * v_switch;
    const double t2 = (v_top * v_top - v * v) / (2.0 * k);
    const double tau = std::min(t, t2);
    dist += (std::pow(2.0 * k * tau + v * v, 1.5) - v * v * v) / (3.0 * k);
    if (t <= t2) return dist;
    t -= t2;
    v = v_top;
  }
  // Phase 3: constant speed v'.
  return dist + v * t;
}

double closestReach(double v0, double a_max, double t) {
  if (t <= 0.0 || v0 <= 0.0) return 0.0;
  const double t1 = std::min(v0 / a_max, t);
  return v0 * t1 - 0.5 * a_max * t1 * t1;
}

// ---------------------------------------------------------------------------------------
// M1, M2

Polygon infiniteAccelerationOccupancy(const Point& position, double v_max, double body_radius, double t_end) {
  return square(position, t_end * v_max + body_radius);  // Example 6.3 plus the body's circumradius
}

Polygon accelerationBasedOccupancy(const Point& position, double heading, double v0, double length, double width,
                                   double a_max, double t_begin, double t_end, const MeasurementError& error) {
  if (v0 < 0.0) {  // driving backward: the point-mass discs only see the velocity vector
    v0 = -v0;
    heading += std::numbers::pi;
  }
  const double c = std::cos(heading), s = std::sin(heading);
  const Point e(c, s);
  // Reference positions: hull of the end discs <p + v0 t e, a_max t^2 / 2 + growth(t)>; with a
  // measurement error the true velocity lies within error.speed + 2 v0 sin(error.heading / 2)
  // of the observed one and the true position within error.position.
  const double velocity_error = error.speed + 2.0 * v0 * std::sin(0.5 * error.heading);
  const auto radius = [&](double t) { return 0.5 * a_max * t * t + error.position + velocity_error * t; };
  const Polygon d0 = circumscribedOctagon(position + v0 * t_begin * e, radius(t_begin));
  const Polygon d1 = circumscribedOctagon(position + v0 * t_end * e, radius(t_end));
  std::vector<Point> pts = d0.vertices;
  pts.insert(pts.end(), d1.vertices.begin(), d1.vertices.end());
  const Polygon reference = convexHull(std::move(pts));
  // Body footprint swept over the possible orientations.
  Polygon footprint;
  const double v_low = v0 - error.speed;
  const double ratio = v_low > 0.0 ? a_max * t_end / v_low : kInf;
  const double phi = ratio < 1.0 ? std::asin(ratio) + error.heading : kInf;
  if (phi >= 0.5 * std::numbers::pi) {  // any orientation (a half turn covers the rectangle's symmetry)
    footprint = circumscribedOctagon(Point::Zero(), 0.5 * std::hypot(length, width));
  } else {
    const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * phi / kFootprintStep)));
    const double step = 2.0 * phi / steps;
    // Corners on arcs between sampled orientations stay inside the chords moved out by
    // 1 / cos(step / 2) (the chord then touches the arc's circle).
    const double scale = 1.0 / std::cos(0.5 * step);
    const Point corners[4] = {{0.5 * length, 0.5 * width}, {-0.5 * length, 0.5 * width},
                              {-0.5 * length, -0.5 * width}, {0.5 * length, -0.5 * width}};
    std::vector<Point> fp;
    fp.reserve(4 * static_cast<std::size_t>(steps + 1));
    for (int k = 0; k <= steps; ++k) {
      const double a = heading - phi + k * step;
      const double ca = std::cos(a), sa = std::sin(a);
      for (const Point& q : corners) fp.push_back(scale * rotate(q, ca, sa));
    }
    footprint = convexHull(std::move(fp));
  }
  return minkowskiSum(reference, footprint);
}

// ---------------------------------------------------------------------------------------
// M3 lane geometry

LaneTrack makeLaneTrack(const Lane& lane) {
  const std::size_t n = lane.left_border.size();
  require(n >= 2 && lane.right_border.size() == n, "lane: borders need the same number (>= 2) of points");
  LaneTrack t;
  t.left = lane.left_border;
  t.right = lane.right_border;
  for (std::size_t i = 0; i < n; ++i)
    require(t.left[i].allFinite() && t.right[i].allFinite(), "lane: border points must be finite");
  t.speed_limit = lane.speed_limit;
  t.lanelet_ids = lane.lanelet_ids;
  t.s.resize(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    t.s[i] = t.s[i - 1] + (0.5 * (t.left[i] + t.right[i]) - 0.5 * (t.left[i - 1] + t.right[i - 1])).norm();
  t.gap.resize(n - 1);
  t.quads.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    t.gap[i] = segmentDistance(t.left[i], t.right[i], t.left[i + 1], t.right[i + 1]);
    t.quads[i] = convexHull({t.left[i], t.left[i + 1], t.right[i + 1], t.right[i]});
  }
  t.normal.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point forward = i + 1 < n ? 0.5 * (t.left[i + 1] + t.right[i + 1] - t.left[i] - t.right[i])
                                    : 0.5 * (t.left[i] + t.right[i] - t.left[i - 1] - t.right[i - 1]);
    const Point d = t.right[i] - t.left[i];
    Point nrm = d.norm() > 0.0 ? Point(-d.y(), d.x()) / d.norm() : forward.normalized();
    if (nrm.dot(forward) < 0.0) nrm = -nrm;
    t.normal[i] = nrm.allFinite() ? nrm : Point(1.0, 0.0);
  }
  // Greedy runs of quads with a convex union (hull area equals the sum of areas).
  t.run_of.resize(n - 1);
  std::size_t first = 0;
  while (first + 1 < n) {
    std::vector<Point> pts = t.quads[first].vertices;
    double sum = area(t.quads[first]);
    Polygon hull = t.quads[first];
    std::size_t last = first;
    while (last + 2 < n) {
      std::vector<Point> trial = hull.vertices;
      trial.insert(trial.end(), t.quads[last + 1].vertices.begin(), t.quads[last + 1].vertices.end());
      Polygon h = convexHull(std::move(trial));
      const double a = sum + area(t.quads[last + 1]);
      if (area(h) > a * (1.0 + kRunAreaSlack) + 1e-12) break;
      hull = std::move(h);
      sum = a;
      ++last;
    }
    for (std::size_t i = first; i <= last; ++i) t.run_of[i] = t.runs.size();
    t.runs.push_back({first, last, std::move(hull)});
    first = last + 1;
  }
  return t;
}

namespace {

/// Smallest centre-line coordinate of p over the quads containing it (NaN if none); the
/// first containing quad in `quad`.
double coordinateOf(const LaneTrack& lane, const Point& p, std::size_t* quad) {
  double s_lo = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < lane.quads.size(); ++i) {
    const Polygon& q = lane.quads[i];
    if (q.vertices.size() < 3 || !boundingBox(q).overlaps(Box{p, p}) || !contains(q, p)) continue;
    if (std::isnan(s_lo) && quad != nullptr) *quad = i;
    const std::vector<double> f = sectionFractions(lane, i, p);
    const double lambda = f.empty() ? 0.0 : *std::min_element(f.begin(), f.end());
    const double s = lane.s[i] + lambda * (lane.s[i + 1] - lane.s[i]);
    s_lo = std::isnan(s_lo) ? s : std::min(s_lo, s);
  }
  return s_lo;
}

}  // namespace

LaneStart locateOnLane(const LaneTrack& lane, const Point& p, double heading, bool euclidean) {
  LaneStart st;
  const std::size_t nq = lane.quads.size();
  st.s_lo = euclidean ? std::numeric_limits<double>::quiet_NaN() : coordinateOf(lane, p, &st.quad);
  st.contains = !std::isnan(st.s_lo);
  if (st.contains) {
    // Progress rate by a one-sided difference along the heading; 0 (no lower cut beyond the
    // current position) if the lane ends within the step either way. Shrunk by 1e-3 against
    // the difference's error.
    constexpr double kStep = 1e-3;
    const Point e(std::cos(heading), std::sin(heading));
    const double ahead = coordinateOf(lane, p + kStep * e, nullptr);
    const double behind = coordinateOf(lane, p - kStep * e, nullptr);
    double rate = 0.0;
    if (!std::isnan(ahead)) rate = (ahead - st.s_lo) / kStep;
    else if (!std::isnan(behind)) rate = (st.s_lo - behind) / kStep;
    st.progress_rate = std::max(0.0, rate * (1.0 - 1e-3));
    st.cost.assign(lane.left.size(), 0.0);
    for (std::size_t i = st.quad + 1; i < lane.left.size(); ++i)
      st.cost[i] = i == st.quad + 1 ? pointSegmentDistance(p, lane.left[i], lane.right[i]) : st.cost[i - 1] + lane.gap[i - 1];
  } else {
    st.s_lo = 0.0;
    st.cost.resize(nq);
    for (std::size_t i = 0; i < nq; ++i) st.cost[i] = lane.quads[i].vertices.size() >= 3 ? distanceToConvex(lane.quads[i], p) : kInf;
  }
  return st;
}

std::vector<Polygon> laneFollowingOccupancy(const LaneTrack& lane, const LaneStart& start, const Point& position,
                                            double body_radius, double progress_min, double reach_max) {
  std::vector<Polygon> out;
  const std::size_t nq = lane.quads.size();
  const double budget = reach_max + body_radius;  // path length from the start to any body point
  if (!start.contains) {
    for (std::size_t i = 0; i < nq; ++i)
      if (start.cost[i] <= budget) pushPiece(out, clipToSquare(lane.quads[i], position, budget));
    return out;
  }
  // Forward end: the last quad m that a path of length `budget` can enter.
  std::size_t m = start.quad;
  while (m + 1 < nq && start.cost[m + 1] <= budget) ++m;
  // Lower cut: the reference point's coordinate is at least s_lo + progress_min.
  std::size_t c = 0;
  double lambda_c = 0.0;
  const bool cut = std::isfinite(progress_min);
  if (cut) std::tie(c, lambda_c) = locateCoordinate(lane, start.s_lo + progress_min);
  if (c > m) {  // the cut lies beyond the reach (possible on curves): keep quad m whole
    c = m;
    lambda_c = 0.0;
  }
  const auto endPiece = [&](Polygon piece, std::size_t i) {
    // Quad i of the forward end: within the remaining budget of C_i, or of the start point.
    if (i == start.quad) return clipToSquare(std::move(piece), position, budget);
    const double rest = budget - start.cost[i];
    return clipHalfPlane(piece, lane.normal[i], lane.normal[i].dot(lane.left[i]) + rest);
  };
  // Rear margin: path distance body_radius behind the cut cross-section X.
  if (cut) {
    const auto [xl, xr] = section(lane, c, lambda_c);
    double spent = 0.0;
    if (lambda_c > 0.0) {
      // Normal of X, oriented forward like the quad's end normals.
      const Point d = xr - xl;
      Point nrm = d.norm() > 0.0 ? Point(-d.y(), d.x()) / d.norm() : lane.normal[c];
      if (nrm.dot(lane.normal[c] + lane.normal[c + 1]) < 0.0) nrm = -nrm;
      Polygon behind = convexHull({lane.left[c], xl, xr, lane.right[c]});
      pushPiece(out, clipHalfPlane(behind, -nrm, -nrm.dot(xl) + body_radius));
      spent = segmentDistance(xl, xr, lane.left[c], lane.right[c]);
    }
    for (std::size_t i = c; i-- > 0;) {
      const double rest = body_radius - spent;
      if (rest <= 0.0) break;
      pushPiece(out, clipHalfPlane(lane.quads[i], -lane.normal[i + 1], -lane.normal[i + 1].dot(lane.left[i + 1]) + rest));
      spent += lane.gap[i];
    }
  }
  // Section from the cut to the forward end.
  for (std::size_t i = c; i <= m;) {
    const bool partial_start = i == c && lambda_c > 0.0;
    if (partial_start || i == m) {
      Polygon piece = lane.quads[i];
      if (partial_start) {
        const auto [xl, xr] = section(lane, c, lambda_c);
        piece = convexHull({xl, lane.left[c + 1], lane.right[c + 1], xr});
      }
      if (i == m) piece = endPiece(std::move(piece), i);
      pushPiece(out, std::move(piece));
      ++i;
      continue;
    }
    const LaneTrack::Run& run = lane.runs[lane.run_of[i]];
    if (run.first == i && run.last < m) {
      out.push_back(run.hull);
      i = run.last + 1;
    } else {
      pushPiece(out, lane.quads[i]);
      ++i;
    }
  }
  return out;
}

OccupancySet laneFollowingSet(const std::vector<LaneTrack>& tracks, const std::vector<LaneStart>& starts,
                              const ObstacleState& state, double body_radius, const ParticipantConstraints& c,
                              double t_begin, double t_end, const MeasurementError& error) {
  require(tracks.size() == starts.size(), "laneFollowingSet: one LaneStart per LaneTrack");
  if (!c.lane_following || !c.no_backward) return OccupancySet::plane();
  OccupancySet out;
  const double v0 = std::max(state.velocity, 0.0) + error.speed;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    require(error.exact() || !starts[i].contains, "laneFollowingSet: a measurement error needs Euclidean starts");
    const double v_limit = std::min(c.v_max, tracks[i].speed_limit * (1.0 + c.speeding_factor));
    const double reach = furthestReach(v0, v_limit, c.a_max, c.v_switch, t_end) + error.position;
    const double progress_min =
        starts[i].contains ? closestReach(v0 * starts[i].progress_rate, c.a_max, t_begin) : -kInf;
    std::vector<Polygon> pieces =
        laneFollowingOccupancy(tracks[i], starts[i], state.position, body_radius, progress_min, reach);
    // With a position error C5 is judged on measured bodies: the body stays within the error of
    // the lanes.
    const Polygon grow = circumscribedOctagon(Point::Zero(), error.position);
    for (Polygon& p : pieces) out.parts.push_back(error.position > 0.0 ? minkowskiSum(p, grow) : std::move(p));
  }
  // Lanes branching from shared lanelets give identical pieces for the shared part: keep one.
  auto& parts = out.parts;
  const auto key = [](const Polygon& p) {
    return std::make_tuple(p.vertices.size(), p.vertices.front().x(), p.vertices.front().y(), p.vertices.back().x(),
                           p.vertices.back().y());
  };
  std::sort(parts.begin(), parts.end(), [&](const Polygon& a, const Polygon& b) { return key(a) < key(b); });
  parts.erase(std::unique(parts.begin(), parts.end(),
                          [](const Polygon& a, const Polygon& b) { return a.vertices == b.vertices; }),
              parts.end());
  return out;
}

// ---------------------------------------------------------------------------------------
// Occupancy sets

void requireValidMeasurementError(const MeasurementError& error, const std::string& who) {
  const auto check = [&](double v, const char* field, double max) {
    require(std::isfinite(v) && v >= 0.0 && v <= max, who + ": measurement error " + field + " must be finite, >= 0" +
                                                          (std::isfinite(max) ? " and <= pi" : "") + " (got " +
                                                          std::to_string(v) + ")");
  };
  check(error.position, "position", kInf);
  check(error.heading, "heading", std::numbers::pi);
  check(error.speed, "speed", kInf);
}

std::string modelName(OccupancyModelKind kind) {
  switch (kind) {
    case OccupancyModelKind::InfiniteAcceleration: return "M1";
    case OccupancyModelKind::AccelerationBased: return "M2";
    case OccupancyModelKind::LaneFollowing: return "M3";
  }
  return "M?";
}

OccupancySet intersect(const OccupancySet& a, const OccupancySet& b) {
  if (a.whole_plane) return b;
  if (b.whole_plane) return a;
  OccupancySet out;
  for (const Polygon& p : a.parts)
    for (const Polygon& q : b.parts) {
      std::vector<Polygon> pieces = intersection(p, q);
      for (Polygon& piece : pieces) out.parts.push_back(std::move(piece));
    }
  return out;
}

bool intersects(const OccupancySet& occupancy, const Polygon& ego) {
  if (ego.vertices.empty()) return false;
  if (occupancy.whole_plane) return true;
  const Box box = boundingBox(ego);
  for (const Polygon& part : occupancy.parts)
    if (boundingBox(part).overlaps(box) && overlap(part, ego)) return true;
  return false;
}

// ---------------------------------------------------------------------------------------
// ParticipantPredictor

ParticipantPredictor::ParticipantPredictor(const Scenario& scenario, const Obstacle& participant,
                                           ParticipantConstraints constraints, double dt, int horizon,
                                           MeasurementError error)
    : scenario_(&scenario),
      participant_id_(participant.id),
      dt_(dt),
      horizon_(horizon),
      constraints_(constraints),
      error_(error) {
  const std::string who = "participant " + std::to_string(participant.id);
  requireValidMeasurementError(error, who);
  require(std::isfinite(dt) && dt > 0.0, who + ": dt must be positive and finite");
  require(horizon >= 1, who + ": horizon must be >= 1");
  require(!participant.shape.empty(), who + ": has no body shape");
  bodyExtent(participant.shape, length_, width_);
  require(std::isfinite(length_) && std::isfinite(width_), who + ": body shape must be finite");
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  require(positive(constraints.v_max), who + ": v_max must be positive and finite");
  require(positive(constraints.a_max), who + ": a_max must be positive and finite");
  require(positive(constraints.v_switch), who + ": v_switch must be positive and finite");
  require(std::isfinite(constraints.speeding_factor) && constraints.speeding_factor >= 0.0,
          who + ": speeding_factor must be >= 0 and finite");
}

std::pair<ParticipantConstraints, bool> ParticipantPredictor::kinematicUpdate(const ObstacleState& observed) const {
  require(finiteState(observed), "participant " + std::to_string(participant_id_) + ": observed state must be finite");
  ParticipantConstraints c = constraints_;
  bool changed = false;
  const MeasurementError& e = error_;
  const double speed = std::abs(observed.velocity);
  // C3: backward driving (negative speed, or a displacement against the heading), beyond what
  // the measurement error explains.
  bool backward = observed.velocity < -e.speed;
  if (observed_ && observed.time_step > state_.time_step) {
    const Point heading(std::cos(state_.orientation), std::sin(state_.orientation));
    backward = backward || (observed.position - state_.position).dot(heading) < -1e-3 - 2.0 * e.position;
  }
  if (backward && c.no_backward) {
    c.no_backward = false;
    changed = true;
  }
  // C1: absolute speed bound (the true speed may be up to the error higher).
  if (speed + e.speed > c.v_max) {
    c.v_max = speed + e.speed;
    changed = true;
  }
  // C4 / C2: observed acceleration, or estimated from the previous observation (only what the
  // measurement errors of both observations cannot explain).
  double a_long = std::isfinite(observed.acceleration) ? observed.acceleration : 0.0;
  double a_total = std::abs(a_long);
  if (!std::isfinite(observed.acceleration) && observed_ && observed.time_step > state_.time_step) {
    const double elapsed = (observed.time_step - state_.time_step) * dt_;
    const double dv = observed.velocity - state_.velocity;
    a_long = std::copysign(std::max(0.0, std::abs(dv) - 2.0 * e.speed), dv) / elapsed;
    const double turn = std::remainder(observed.orientation - state_.orientation, 2.0 * std::numbers::pi);
    const double turn_beyond_error = std::max(0.0, std::abs(turn) - 2.0 * e.heading);
    a_total = std::hypot(a_long, 0.5 * (speed + std::abs(state_.velocity)) * turn_beyond_error / elapsed);
  }
  if (a_total > c.a_max) {
    c.a_max = a_total;
    changed = true;
  }
  if (speed > c.v_switch && a_long > c.a_max * c.v_switch / speed) {
    c.v_switch = a_long * speed / c.a_max;
    changed = true;
  }
  return {c, changed};
}

ParticipantConstraints ParticipantPredictor::kinematicConstraintsAfter(const ObstacleState& observed) const {
  return kinematicUpdate(observed).first;
}

double ParticipantPredictor::bodyRadius() const { return 0.5 * std::hypot(length_, width_); }

bool ParticipantPredictor::observeDeferred(const ObstacleState& observed) {
  auto [c, changed] = kinematicUpdate(observed);
  changed = changed || !observed_;
  constraints_ = c;
  state_ = observed;
  observed_ = true;
  deferred_.push_back({state_, constraints_});
  return changed;
}

bool ParticipantPredictor::updateModelParameters(const ObstacleState& observed) {
  // Replay the lane part of the deferred observations with the kinematic constraints of
  // their time; the lane-based fields (C5, speeding factor) carry over from one to the next.
  if (!deferred_.empty()) {
    const ParticipantConstraints latest = constraints_;
    for (const DeferredObservation& d : deferred_) {
      const bool lane_following = constraints_.lane_following;
      const double speeding_factor = constraints_.speeding_factor;
      constraints_ = d.constraints;
      constraints_.lane_following = lane_following;
      constraints_.speeding_factor = speeding_factor;
      state_ = d.state;
      static_cast<void>(updateLanes());
    }
    const bool lane_following = constraints_.lane_following;
    const double speeding_factor = constraints_.speeding_factor;
    constraints_ = latest;
    constraints_.lane_following = lane_following;
    constraints_.speeding_factor = speeding_factor;
    deferred_.clear();
  }
  auto [c, changed] = kinematicUpdate(observed);
  changed = changed || !observed_;
  constraints_ = c;
  state_ = observed;
  observed_ = true;
  return updateLanes() || changed;
}

bool ParticipantPredictor::updateLanes() {
  ParticipantConstraints& c = constraints_;
  if (!c.lane_following) return false;
  const double speed = std::abs(state_.velocity);
  bool changed = false;
  computeLanes();
  bool inside = false;
  double tightest_limit = kInf;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!starts_[i].contains) continue;
    inside = true;
    tightest_limit = std::min(tightest_limit, tracks_[i].speed_limit);
  }
  // M3 assumes the whole body within the lanes (SPOT's C5): every corner in some quad.
  const auto inLanes = [&](const Point& q) {
    const Box pt{q, q};
    for (const LaneTrack& t : tracks_)
      for (const Polygon& quad : t.quads)
        if (boundingBox(quad).overlaps(pt) && contains(quad, q)) return true;
    return false;
  };
  for (const Point& corner : orientedRectangle(state_.position, length_, width_, state_.orientation).vertices)
    inside = inside && inLanes(corner);
  if (!inside) {  // C5 violated: off every lane
    c.lane_following = false;
    tracks_.clear();
    starts_.clear();
    euclidean_starts_.clear();
    lanes_.clear();
    changed = true;
  } else if (std::isfinite(tightest_limit) && tightest_limit > 0.0 &&
             speed > tightest_limit * (1.0 + c.speeding_factor)) {
    c.speeding_factor = speed / tightest_limit - 1.0;  // C1: this participant speeds more
    changed = true;
  }
  return changed;
}

void ParticipantPredictor::computeLanes() {
  lanes_.clear();
  tracks_.clear();
  starts_.clear();
  lanes_incomplete_ = false;
  const ParticipantConstraints& c = constraints_;
  const double body_radius = 0.5 * std::hypot(length_, width_);
  const double budget = furthestReach(std::abs(state_.velocity) + error_.speed, c.v_max, c.a_max, c.v_switch, horizon_ * dt_) +
                        body_radius + error_.position;
  // Start lanelets: those containing the reference point or a body corner, then their
  // same-direction neighbours (C5 allows changes to them), transitively near the participant.
  std::vector<int> starts;
  std::set<int> seen;
  const auto addStart = [&](int id) {
    if (id >= 0 && seen.insert(id).second && starts.size() < kMaxStartLanelets) starts.push_back(id);
  };
  for (int id : laneletsContaining(*scenario_, state_.position)) addStart(id);
  for (const Point& corner : orientedRectangle(state_.position, length_, width_, state_.orientation).vertices)
    for (int id : laneletsContaining(*scenario_, corner)) addStart(id);
  const auto nearParticipant = [&](const Lanelet& l) {  // bounding box within the reach
    const Point& p = state_.position;
    Box b{Point(kInf, kInf), Point(-kInf, -kInf)};
    for (const Polyline* border : {&l.left_border, &l.right_border})
      for (const Point& q : *border) {
        b.lo = b.lo.cwiseMin(q);
        b.hi = b.hi.cwiseMax(q);
      }
    return b.overlaps(Box{p - Point(budget, budget), p + Point(budget, budget)});
  };
  std::set<std::vector<int>> lane_ids;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const Lanelet* first = scenario_->lanelet(starts[k]);
    if (first == nullptr) continue;
    const double first_length = [&] {
      const Polyline cl = first->centerLine();
      double total = 0.0;
      for (std::size_t i = 1; i < cl.size(); ++i) total += (cl[i] - cl[i - 1]).norm();
      return total;
    }();
    CachedLanes& cached = lane_cache_[starts[k]];
    double min_length = std::max(first_length + 2.0 * budget + 10.0, cached.min_length);
    for (int attempt = 0;; ++attempt) {
      if (cached.tracks.empty() || cached.min_length < min_length) {
        cached.lanes = lanesFrom(*scenario_, starts[k], min_length);
        cached.tracks.clear();
        for (const Lane& lane : cached.lanes) cached.tracks.push_back(makeLaneTrack(lane));
        cached.min_length = min_length;
      }
      const std::vector<Lane>& lanes = cached.lanes;
      const std::vector<LaneTrack>& tracks = cached.tracks;
      bool short_lane = false;
      std::vector<LaneStart> located;
      for (std::size_t i = 0; i < lanes.size(); ++i) {
        located.push_back(locateOnLane(tracks[i], state_.position, state_.orientation));
        const Lanelet* last = scenario_->lanelet(lanes[i].lanelet_ids.back());
        const bool truncated = last != nullptr && !last->successors.empty();
        if (truncated && located.back().cost.back() <= budget) short_lane = true;
      }
      if (short_lane && attempt < kMaxLaneExtensions) {
        min_length *= 2.0;
        continue;
      }
      if (short_lane) lanes_incomplete_ = true;
      for (std::size_t i = 0; i < lanes.size(); ++i) {
        if (!lane_ids.insert(lanes[i].lanelet_ids).second) continue;
        for (int id : lanes[i].lanelet_ids) {
          const Lanelet* l = scenario_->lanelet(id);
          if (l == nullptr || !nearParticipant(*l)) continue;
          if (l->adjacent_left.same_direction) addStart(l->adjacent_left.id);
          if (l->adjacent_right.same_direction) addStart(l->adjacent_right.id);
        }
        lanes_.push_back(lanes[i]);
        tracks_.push_back(tracks[i]);
        starts_.push_back(std::move(located[i]));
      }
      break;
    }
  }
  // Drop lanes whose lanelet chain is a contiguous part of another lane's chain: the longer
  // lane's region contains theirs (same quads, same reach, a longer rear).
  const auto within = [](const std::vector<int>& part, const std::vector<int>& whole) {
    return part.size() < whole.size() && std::search(whole.begin(), whole.end(), part.begin(), part.end()) != whole.end();
  };
  std::vector<bool> keep(lanes_.size(), true);
  for (std::size_t i = 0; i < lanes_.size(); ++i)
    for (std::size_t k = 0; k < lanes_.size() && keep[i]; ++k)
      if (k != i && within(lanes_[i].lanelet_ids, lanes_[k].lanelet_ids)) keep[i] = false;
  std::size_t n = 0;
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    if (!keep[i]) continue;
    if (n != i) {
      lanes_[n] = std::move(lanes_[i]);
      tracks_[n] = std::move(tracks_[i]);
      starts_[n] = std::move(starts_[i]);
    }
    ++n;
  }
  lanes_.resize(n);
  tracks_.resize(n);
  starts_.resize(n);
  euclidean_starts_.clear();
  if (!error_.exact())
    for (const LaneTrack& t : tracks_) euclidean_starts_.push_back(locateOnLane(t, state_.position, state_.orientation, true));
}

OccupancySet ParticipantPredictor::occupancy(OccupancyModelKind model, int j) const {
  const std::string who = "participant " + std::to_string(participant_id_);
  require(observed_, who + ": occupancy before the first observation");
  require(j >= 1 && j <= horizon_, who + ": interval " + std::to_string(j) + " outside 1.." + std::to_string(horizon_));
  const double t_begin = (j - 1) * dt_, t_end = j * dt_;
  const ParticipantConstraints& c = constraints_;
  const double body_radius = 0.5 * std::hypot(length_, width_);
  OccupancySet out;
  switch (model) {
    case OccupancyModelKind::InfiniteAcceleration:  // the true position within error_.position
      out.parts.push_back(
          infiniteAccelerationOccupancy(state_.position, c.v_max, body_radius + error_.position, t_end));
      break;
    case OccupancyModelKind::AccelerationBased:
      out.parts.push_back(accelerationBasedOccupancy(state_.position, state_.orientation, state_.velocity, length_,
                                                     width_, c.a_max, t_begin, t_end, error_));
      break;
    case OccupancyModelKind::LaneFollowing:
      require(deferred_.empty(), who + ": M3 needs updateModelParameters() after deferred observations");
      if (lanes_incomplete_) return OccupancySet::plane();
      if (!error_.exact()) return laneFollowingSet(tracks_, euclidean_starts_, state_, body_radius, c, t_begin, t_end, error_);
      return laneFollowingSet(tracks_, starts_, state_, body_radius, c, t_begin, t_end);
  }
  return out;
}

}  // namespace safeset::traffic
