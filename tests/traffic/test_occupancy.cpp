// Occupancy models M1, M2, M3: reach bounds by hand, and the over-approximation contract as a
// property test — sampled feasible motions keep every body corner inside each model's
// occupancy and inside their intersection (6.3).
#include "safeset/traffic/occupancy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "traffic/bundled_plans.hpp"

namespace safeset::traffic {
namespace {

constexpr double kDt = 0.1;
constexpr int kHorizon = 17;

bool inSet(const OccupancySet& set, const Point& p) {
  if (set.whole_plane) return true;
  return std::any_of(set.parts.begin(), set.parts.end(), [&](const Polygon& q) { return contains(q, p); });
}

OccupancySet single(Polygon p) { return OccupancySet{false, {std::move(p)}}; }

std::vector<Point> bodyCorners(const Point& p, double heading, double length, double width) {
  return orientedRectangle(p, length, width, heading).vertices;
}

TEST(Occupancy, ReachBoundsByHand) {
  // Phase 1 only, then phase 3 at the speed limit.
  EXPECT_NEAR(furthestReach(0.0, 10.0, 5.0, 30.0, 1.0), 2.5, 1e-12);
  EXPECT_NEAR(furthestReach(0.0, 10.0, 5.0, 30.0, 3.0), 10.0 + 10.0, 1e-12);
  // Phase 2 (C2): from v_s = 30 with a = a_max v_s / v: v(t)^2 = 900 + 300 t.
  const double t = 0.5;
  const double expected = (std::pow(300.0 * t + 900.0, 1.5) - 27000.0) / 450.0;
  EXPECT_NEAR(furthestReach(30.0, 40.0, 5.0, 30.0, t), expected, 1e-9);
  // Reaching v' = 40 in phase 2 takes (1600 - 900) / 300 s, then constant speed.
  const double t2 = 700.0 / 300.0;
  const double d2 = (std::pow(1600.0, 1.5) - 27000.0) / 450.0;
  EXPECT_NEAR(furthestReach(30.0, 40.0, 5.0, 30.0, t2 + 1.0), d2 + 40.0, 1e-9);
  // Above the limit the observed speed is kept.
  EXPECT_NEAR(furthestReach(20.0, 10.0, 5.0, 30.0, 1.0), 20.0, 1e-12);
  EXPECT_NEAR(closestReach(10.0, 5.0, 1.0), 7.5, 1e-12);
  EXPECT_NEAR(closestReach(10.0, 5.0, 5.0), 10.0, 1e-12);  // stopped after 2 s (C3)
  EXPECT_EQ(closestReach(0.0, 5.0, 1.0), 0.0);
}

TEST(Occupancy, ModelShapes) {
  const Polygon m1 = infiniteAccelerationOccupancy({1, 2}, 10.0, 2.0, 0.5);
  EXPECT_NEAR(area(m1), 14.0 * 14.0, 1e-9);
  const Polygon m2 = accelerationBasedOccupancy({0, 0}, 0.0, 10.0, 4.0, 2.0, 5.0, 0.0, 0.1);
  EXPECT_TRUE(m2.convex);
  EXPECT_TRUE(contains(m2, {3.0, 1.0}));     // front corner after 1 m of travel
  EXPECT_FALSE(contains(m2, {-2.5, 0.0}));   // behind the rear
  EXPECT_FALSE(contains(m2, {1.0, 2.0}));    // beside the body
  EXPECT_LT(area(m2), 20.0);
  // v0 = 0: heading free, still bounded.
  const Polygon still = accelerationBasedOccupancy({0, 0}, 0.0, 0.0, 4.0, 2.0, 5.0, 0.0, 0.1);
  EXPECT_TRUE(contains(still, {0.0, 2.2}));  // body turned by 90 degrees
  EXPECT_LT(area(still), 25.0);
}

/// One motion with piecewise-constant acceleration vectors |a| <= a_max (changed every 0.05 s),
/// speed <= v_max, body along the velocity. Returns body corners per interval.
struct PlaneParticipant {
  Point p0;
  double heading = 0.0, v0 = 0.0, length = 4.5, width = 1.8, a_max = 5.0, v_max = 30.0;
};

std::vector<std::vector<Point>> samplePlaneMotion(const PlaneParticipant& q, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kSub = 10;  // substeps per interval
  const double h = kDt / kSub;
  std::vector<std::vector<Point>> corners(kHorizon);
  Point p = q.p0;
  Point v = q.v0 * Point(std::cos(q.heading), std::sin(q.heading));
  double heading = q.heading;
  Point a = Point::Zero();
  for (int j = 0; j < kHorizon; ++j) {
    for (int k = 0; k <= kSub; ++k) {
      for (const Point& c : bodyCorners(p, heading, q.length, q.width)) corners[static_cast<std::size_t>(j)].push_back(c);
      if (k == kSub) break;
      if (k % 5 == 0) {
        const double dir = 2.0 * std::numbers::pi * unit(rng);
        const double mag = unit(rng) < 0.5 ? q.a_max : q.a_max * unit(rng);
        a = mag * Point(std::cos(dir), std::sin(dir));
      }
      Point step_a = a;
      if ((v + h * a).norm() > q.v_max && v.norm() > 0.0) {  // keep |v| <= v_max: turn only
        const Point e = v.normalized();
        step_a = a - a.dot(e) * e;
      }
      p += h * v + 0.5 * h * h * step_a;
      v += h * step_a;
      if (v.norm() > q.v_max) v *= q.v_max / v.norm();
      if (v.norm() > 1e-9) heading = std::atan2(v.y(), v.x());
    }
  }
  return corners;
}

TEST(OccupancyProperty, M1AndM2CoverFeasibleMotions) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t checked = 0;
  for (int n = 0; n < 40; ++n) {
    PlaneParticipant q;
    q.p0 = Point(200.0 * unit(rng) - 100.0, 200.0 * unit(rng) - 100.0);
    q.heading = 2.0 * std::numbers::pi * unit(rng);
    q.v0 = n % 5 == 0 ? 0.0 : 25.0 * unit(rng);
    q.length = 3.0 + 2.5 * unit(rng);
    q.width = 1.5 + 0.8 * unit(rng);
    q.a_max = 2.0 + 8.0 * unit(rng);
    q.v_max = q.v0 + 1.0 + 20.0 * unit(rng);
    const double radius = 0.5 * std::hypot(q.length, q.width);
    std::vector<OccupancySet> m1, m2, both;
    for (int j = 1; j <= kHorizon; ++j) {
      m1.push_back(single(infiniteAccelerationOccupancy(q.p0, q.v_max, radius, j * kDt)));
      m2.push_back(single(accelerationBasedOccupancy(q.p0, q.heading, q.v0, q.length, q.width, q.a_max, (j - 1) * kDt, j * kDt)));
      both.push_back(intersect(m1.back(), m2.back()));
    }
    for (int motion = 0; motion < 5; ++motion) {
      const auto corners = samplePlaneMotion(q, rng);
      for (std::size_t j = 0; j < corners.size(); ++j)
        for (const Point& c : corners[j]) {
          ASSERT_TRUE(inSet(m1[j], c)) << "M1 participant " << n << " interval " << j + 1;
          ASSERT_TRUE(inSet(m2[j], c)) << "M2 participant " << n << " interval " << j + 1 << " v0 " << q.v0;
          ASSERT_TRUE(inSet(both[j], c)) << "M1 n M2 participant " << n << " interval " << j + 1;
          ++checked;
        }
    }
  }
  EXPECT_GT(checked, 50000U);
}

// ---------------------------------------------------------------------------------------
// M3 on hand-made lanes

constexpr double kLaneWidth = 4.0;

/// Lane along a centre polyline with constant width (left border on the left of driving).
Lane laneAlong(const std::vector<Point>& center, double speed_limit) {
  Lane lane;
  lane.speed_limit = speed_limit;
  for (std::size_t i = 0; i < center.size(); ++i) {
    const Point d = i + 1 < center.size() ? Point(center[i + 1] - center[i]) : Point(center[i] - center[i - 1]);
    const Point prev = i > 0 ? Point(center[i] - center[i - 1]) : d;
    Point t = (d.normalized() + prev.normalized()).normalized();
    const Point n(-t.y(), t.x());
    // Miter so that the borders stay parallel to the centre segments.
    const double scale = 1.0 / std::max(0.2, n.dot(Point(-d.normalized().y(), d.normalized().x())));
    lane.left_border.push_back(center[i] + 0.5 * kLaneWidth * scale * n);
    lane.right_border.push_back(center[i] - 0.5 * kLaneWidth * scale * n);
    lane.center_line.push_back(center[i]);
  }
  return lane;
}

Lane straightLane(double y, double speed_limit, double spacing) {
  std::vector<Point> c;
  for (double x = 0.0; x <= 300.0 + 1e-9; x += spacing) c.emplace_back(x, y);
  return laneAlong(c, speed_limit);
}

/// 40 m straight, a left arc of `radius` over 90 degrees, 100 m straight.
Lane curvedLane(double radius, double speed_limit) {
  std::vector<Point> c;
  for (double x = 0.0; x < 40.0; x += 5.0) c.emplace_back(x, 0.0);
  for (int k = 0; k <= 30; ++k) {
    const double a = k * (std::numbers::pi / 2.0) / 30.0;
    c.emplace_back(40.0 + radius * std::sin(a), radius * (1.0 - std::cos(a)));
  }
  for (double y = 5.0; y <= 100.0; y += 5.0) c.emplace_back(40.0 + radius, radius + y);
  return laneAlong(c, speed_limit);
}

/// Point at centre-line coordinate s and cross-section fraction u (0 left, 1 right; beyond
/// [0, 1] it extrapolates across the borders).
Point lanePoint(const LaneTrack& t, double s, double u) {
  std::size_t i = static_cast<std::size_t>(std::upper_bound(t.s.begin(), t.s.end(), s) - t.s.begin());
  i = std::clamp<std::size_t>(i, 1, t.s.size() - 1) - 1;
  const double lambda = std::clamp((s - t.s[i]) / (t.s[i + 1] - t.s[i]), 0.0, 1.0);
  const Point l = t.left[i] + lambda * (t.left[i + 1] - t.left[i]);
  const Point r = t.right[i] + lambda * (t.right[i + 1] - t.right[i]);
  return l + u * (r - l);
}

Polygon lanePolygon(const LaneTrack& t) {
  Polygon p;
  p.vertices = t.left;
  p.vertices.insert(p.vertices.end(), t.right.rbegin(), t.right.rend());
  return p;
}

struct LaneCase {
  const char* name;
  std::vector<Lane> lanes;
  double u_from;     ///< lateral fraction at the start (0 left border, 1 right border)
  bool lane_change;  ///< drift by one lane width to the right
  double a_long;     ///< bound of the sampled centre-line acceleration (m/s^2)
};

/// Lane-following motions: centre-line progress with piecewise-constant acceleration in
/// [-a_long, a_long] (the extremes half of the time) and speed in [0, v'], a smooth lateral motion (lane change: u moves by
/// one lane width). Physical speed, acceleration and "body in the lanes" are checked on the
/// sampled path; infeasible motions are skipped (counted). With a measurement error the models
/// are built from an observed state within the error of the path's true initial state (on the
/// bounds every other motion).
void checkLaneFollowing(const LaneCase& lc, std::uint32_t seed, const MeasurementError& error = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<LaneTrack> tracks;
  for (const Lane& l : lc.lanes) tracks.push_back(makeLaneTrack(l));
  std::vector<Polygon> outlines;
  for (const LaneTrack& t : tracks) outlines.push_back(lanePolygon(t));
  ParticipantConstraints c;
  c.a_max = 5.0;
  c.v_max = 50.0;
  c.speeding_factor = 0.2;
  const double v_prime = lc.lanes.front().speed_limit * (1.0 + c.speeding_factor);
  const double length = 4.5, width = 1.8, radius = 0.5 * std::hypot(length, width);
  constexpr double h = 0.002;          // integration and feasibility step
  constexpr int kCheckStride = 5;      // body samples every 0.01 s (11 per interval)
  const int per_interval = static_cast<int>(std::lround(kDt / h));
  const int steps = per_interval * kHorizon;
  int feasible = 0, motions = 0;
  std::size_t checked = 0;
  for (int n = 0; n < 40; ++n) {
    ++motions;
    double s = 15.0 + 25.0 * unit(rng);
    const double sdot_max = (1.0 - 1e-9) * v_prime;
    double sdot = sdot_max * unit(rng);
    const double u0 = lc.u_from + 0.15 * (unit(rng) - 0.5);
    const double drift = lc.lane_change ? 1.0 : 0.0;  // fraction of one lane width
    const double amp = lc.lane_change ? 0.0 : 0.08 * unit(rng), omega = 0.5 + unit(rng), phase = 6.28 * unit(rng);
    const double t_change = 2.8 + 0.5 * unit(rng);  // lane change duration (smoothstep), ends after the horizon
    std::vector<Point> path(static_cast<std::size_t>(steps + 2));
    double sddot = 0.0;
    for (int k = 0; k < steps + 2; ++k) {
      const double t = k * h;
      const double x = std::min(1.0, t / t_change);
      const double u = u0 + amp * (std::sin(omega * t + phase) - std::sin(phase)) + drift * x * x * (3.0 - 2.0 * x);
      path[static_cast<std::size_t>(k)] = lanePoint(tracks.front(), s, u);
      // Every fourth motion brakes throughout, every fourth accelerates throughout (the
      // closest and furthest reach are attained there); the others switch every 0.05 s.
      if (n % 4 == 0) sddot = -lc.a_long;
      else if (n % 4 == 1) sddot = lc.a_long;
      else if (k % 25 == 0)
        sddot = unit(rng) < 0.5 ? (unit(rng) < 0.5 ? -lc.a_long : lc.a_long) : lc.a_long * (2.0 * unit(rng) - 1.0);
      double acc = sddot;
      if ((sdot <= 0.0 && acc < 0.0) || (sdot >= sdot_max && acc > 0.0)) acc = 0.0;
      s += h * sdot + 0.5 * h * h * acc;
      sdot = std::clamp(sdot + h * acc, 0.0, sdot_max);
    }
    // Observed state from the path's first step; physical feasibility of the whole path.
    const Point v0v = (path[1] - path[0]) / h;
    ObstacleState state;
    state.position = path[0];
    state.velocity = v0v.norm();
    state.orientation = std::atan2(v0v.y(), v0v.x());
    bool ok = true;
    std::vector<double> heading(path.size(), state.orientation);
    for (std::size_t k = 1; k + 1 < path.size() && ok; ++k) {
      const Point vel = (path[k + 1] - path[k - 1]) / (2 * h);
      const Point acc = (path[k + 1] - 2.0 * path[k] + path[k - 1]) / (h * h);
      if (vel.norm() > v_prime * (1.0 + 1e-9) || acc.norm() > c.a_max * (1.0 + 1e-6)) ok = false;
      if (vel.norm() > 1e-6) heading[k] = std::atan2(vel.y(), vel.x());
      else heading[k] = heading[k - 1];
    }
    for (std::size_t k = 0; k + 1 < path.size() && ok; k += kCheckStride)
      for (const Point& corner : bodyCorners(path[k], heading[k], length, width))
        if (std::none_of(outlines.begin(), outlines.end(), [&](const Polygon& o) { return contains(o, corner); })) ok = false;
    if (!ok) continue;
    ++feasible;
    if (!error.exact()) {  // observe the true state with an error within the bounds
      const bool extreme = n % 2 == 0;
      const double dir = 6.283185307179586 * unit(rng);
      const auto sign = [&] { return extreme ? (unit(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0; };
      state.position += (extreme ? 1.0 : unit(rng)) * error.position * Point(std::cos(dir), std::sin(dir));
      state.orientation += sign() * error.heading;
      state.velocity = std::max(0.0, state.velocity + sign() * error.speed);
    }
    std::vector<LaneStart> starts;
    for (const LaneTrack& t : tracks) starts.push_back(locateOnLane(t, state.position, state.orientation, !error.exact()));
    if (error.exact()) {
      ASSERT_TRUE(starts.front().contains) << lc.name;
    }
    for (int j = 1; j <= kHorizon; ++j) {
      const double t0 = (j - 1) * kDt, t1 = j * kDt;
      const OccupancySet m1 = single(infiniteAccelerationOccupancy(state.position, c.v_max, radius + error.position, t1));
      const OccupancySet m2 = single(accelerationBasedOccupancy(state.position, state.orientation, state.velocity,
                                                                length, width, c.a_max, t0, t1, error));
      const OccupancySet m3 = laneFollowingSet(tracks, starts, state, radius, c, t0, t1, error);
      ASSERT_FALSE(m3.whole_plane);
      const OccupancySet all = intersect(intersect(m1, m2), m3);
      for (int k = (j - 1) * per_interval; k <= j * per_interval; k += kCheckStride) {
        const auto ku = static_cast<std::size_t>(k);
        for (const Point& corner : bodyCorners(path[ku], heading[ku], length, width)) {
          ASSERT_TRUE(inSet(m1, corner)) << lc.name << " M1 motion " << n << " j " << j;
          ASSERT_TRUE(inSet(m2, corner)) << lc.name << " M2 motion " << n << " j " << j;
          ASSERT_TRUE(inSet(m3, corner)) << lc.name << " M3 motion " << n << " j " << j << " t " << k * h
                                         << " corner " << corner.transpose();
          ASSERT_TRUE(inSet(all, corner)) << lc.name << " intersection motion " << n << " j " << j;
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(feasible, motions / 4) << lc.name << ": too few feasible sampled motions";
  EXPECT_GT(checked, 2000U) << lc.name;
}

TEST(OccupancyProperty, M3CoversLaneFollowingOnStraightLanes) {
  checkLaneFollowing({"straight dense", {straightLane(0.0, 10.0, 2.0)}, 0.5, false, 4.9}, 1);
  checkLaneFollowing({"straight sparse", {straightLane(0.0, 10.0, 150.0)}, 0.5, false, 4.9}, 2);
}

TEST(OccupancyProperty, M3CoversLaneFollowingOnCurvedLanes) {
  checkLaneFollowing({"curve r=60", {curvedLane(60.0, 10.0)}, 0.5, false, 3.0}, 3);
  checkLaneFollowing({"curve r=40", {curvedLane(40.0, 8.0)}, 0.5, false, 3.0}, 4);
}

TEST(OccupancyProperty, M3CoversChangesToTheAdjacentLane) {
  // Lane 0 at y = 0, its right neighbour (same direction) at y = -4: u from 0.5 to 1.5.
  checkLaneFollowing({"lane change", {straightLane(0.0, 10.0, 10.0), straightLane(-kLaneWidth, 10.0, 10.0)}, 0.7, true, 4.0}, 5);
}

TEST(OccupancyProperty, M3CoversLaneFollowingFromUncertainInitialStates) {
  const MeasurementError e{0.5, 0.1, 1.0};
  checkLaneFollowing({"straight, uncertain", {straightLane(0.0, 10.0, 2.0)}, 0.5, false, 4.9}, 11, e);
  checkLaneFollowing({"curve r=60, uncertain", {curvedLane(60.0, 10.0)}, 0.5, false, 3.0}, 13, e);
  checkLaneFollowing(
      {"lane change, uncertain", {straightLane(0.0, 10.0, 10.0), straightLane(-kLaneWidth, 10.0, 10.0)}, 0.7, true, 4.0}, 15,
      e);
}

TEST(Occupancy, M3IsTighterThanTheLane) {
  const LaneTrack t = makeLaneTrack(straightLane(0.0, 10.0, 5.0));
  ObstacleState s;
  s.position = {50.0, 0.0};
  s.velocity = 10.0;
  const LaneStart st = locateOnLane(t, s.position, 0.0);
  ASSERT_TRUE(st.contains);
  EXPECT_NEAR(st.s_lo, 50.0, 1e-9);
  EXPECT_NEAR(st.progress_rate, 1.0, 2e-3);
  ParticipantConstraints c;
  const double r = 0.5 * std::hypot(4.5, 1.8);
  const OccupancySet first = laneFollowingSet({t}, {st}, s, r, c, 0.0, kDt);
  const OccupancySet last = laneFollowingSet({t}, {st}, s, r, c, 1.6, 1.7);
  EXPECT_TRUE(inSet(first, {52.2, 1.0}));
  EXPECT_FALSE(inSet(first, {40.0, 0.0}));
  EXPECT_FALSE(inSet(first, {60.0, 0.0}));
  // After 1.6 s the participant has advanced at least closestReach(10, 5, 1.6) = 9.6 m.
  EXPECT_FALSE(inSet(last, {50.0 + 9.6 - r - 0.1, 0.0}));
  EXPECT_TRUE(inSet(last, {50.0 + 9.6 - 2.2, 0.0}));
  EXPECT_FALSE(inSet(last, {50.0 + furthestReach(10.0, 12.0, 5.0, 30.0, 1.7) + r + 0.1, 0.0}));
}


// The dissertation's benchmarks with their recorded trajectories: predicting at every 5th step
// (all states observed in order), every recorded body of the next N steps lies in M1, M2, M3
// and their intersection, and M3 stays a lane set (no constraint is relaxed).
TEST(OccupancyProperty, RecordedTrajectoriesOfTheDissertationScenarios) {
  for (const char* file : {"2018b/DEU_Muc-3_1_T-1.xml", "2018b/DEU_A9-2_1_T-1.xml"}) {
    const Scenario sc = readCommonRoad(std::string(SAFESET_SOURCE_DIR) + "/data/commonroad/" + file);
    std::size_t checked = 0;
    for (const Obstacle& o : sc.obstacles) {
      if (o.role != ObstacleRole::Dynamic || o.trajectory.empty()) continue;
      ASSERT_FALSE(o.shape.rectangles.empty());
      const double length = o.shape.rectangles.front().length, width = o.shape.rectangles.front().width;
      ParticipantPredictor p(sc, o, {}, sc.dt, kHorizon);
      std::vector<ObstacleState> states{o.initial};
      states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
      for (std::size_t k = 0; k < states.size(); ++k) {
        p.updateModelParameters(states[k]);
        if (k % 5 != 0) continue;
        for (std::size_t j = 0; j < static_cast<std::size_t>(kHorizon) && k + j < states.size(); ++j) {
          // The state at t_j lies in the interval [t_j, t_{j+1}) of occupancy j + 1.
          const int interval = static_cast<int>(j) + 1;
          const OccupancySet m1 = p.occupancy(OccupancyModelKind::InfiniteAcceleration, interval);
          const OccupancySet m2 = p.occupancy(OccupancyModelKind::AccelerationBased, interval);
          const OccupancySet m3 = p.occupancy(OccupancyModelKind::LaneFollowing, interval);
          ASSERT_FALSE(m3.whole_plane) << file << " obstacle " << o.id;
          const OccupancySet all = intersect(intersect(m1, m2), m3);
          const ObstacleState& s = states[k + j];
          for (const Point& c : bodyCorners(s.position, s.orientation, length, width)) {
            ASSERT_TRUE(inSet(m1, c)) << file << " obstacle " << o.id << " k " << k << " j " << j;
            ASSERT_TRUE(inSet(m2, c)) << file << " obstacle " << o.id << " k " << k << " j " << j;
            ASSERT_TRUE(inSet(m3, c)) << file << " obstacle " << o.id << " k " << k << " j " << j;
            ASSERT_TRUE(inSet(all, c)) << file << " obstacle " << o.id << " k " << k << " j " << j;
            ++checked;
          }
        }
      }
      EXPECT_TRUE(p.constraints().lane_following && p.constraints().no_backward) << file << " obstacle " << o.id;
    }
    EXPECT_GT(checked, 1000U) << file;
  }
}

// ---------------------------------------------------------------------------------------
// ParticipantPredictor on a hand-made two-lane road (lanelets 1 -> 2 right lane, 3 -> 4 left
// lane, same direction, speed limit 13.9 m/s).

Lanelet straightLanelet(int id, double x0, double x1, double y_right, std::vector<int> succ, std::vector<int> pred) {
  Lanelet l;
  l.id = id;
  for (double x = x0; x <= x1 + 1e-9; x += 10.0) {
    l.left_border.emplace_back(x, y_right + 3.5);
    l.right_border.emplace_back(x, y_right);
  }
  l.successors = std::move(succ);
  l.predecessors = std::move(pred);
  l.speed_limit = 13.9;
  return l;
}

Scenario twoLaneRoad() {
  Scenario sc;
  sc.benchmark_id = "TEST_two_lane";
  sc.version = "2018b";
  sc.dt = kDt;
  sc.lanelets.push_back(straightLanelet(1, 0.0, 100.0, -3.5, {2}, {}));
  sc.lanelets.push_back(straightLanelet(2, 100.0, 200.0, -3.5, {}, {1}));
  sc.lanelets.push_back(straightLanelet(3, 0.0, 100.0, 0.0, {4}, {}));
  sc.lanelets.push_back(straightLanelet(4, 100.0, 200.0, 0.0, {}, {3}));
  sc.lanelets[0].adjacent_left = {3, true};
  sc.lanelets[2].adjacent_right = {1, true};
  sc.lanelets[1].adjacent_left = {4, true};
  sc.lanelets[3].adjacent_right = {2, true};
  Obstacle car;
  car.id = 7;
  car.type = "car";
  car.shape.rectangles.push_back(Rectangle{4.5, 1.8, Point::Zero(), 0.0});
  car.initial.position = {30.0, -1.75};
  car.initial.velocity = 10.0;
  sc.obstacles.push_back(car);
  return sc;
}

TEST(ParticipantPredictor, ValidatesInput) {
  const Scenario sc = twoLaneRoad();
  EXPECT_THROW(ParticipantPredictor(sc, sc.obstacles[0], {}, 0.0, 17), Error);
  EXPECT_THROW(ParticipantPredictor(sc, sc.obstacles[0], {}, 0.1, 0), Error);
  ParticipantConstraints bad;
  bad.a_max = -1.0;
  EXPECT_THROW(ParticipantPredictor(sc, sc.obstacles[0], bad, 0.1, 17), Error);
  Obstacle shapeless = sc.obstacles[0];
  shapeless.shape = {};
  EXPECT_THROW(ParticipantPredictor(sc, shapeless, {}, 0.1, 17), Error);
  ParticipantPredictor p(sc, sc.obstacles[0], {}, 0.1, 17);
  EXPECT_THROW((void)p.occupancy(OccupancyModelKind::AccelerationBased, 1), Error);  // not observed yet
  ObstacleState nan_state;
  nan_state.position = {std::nan(""), 0.0};
  EXPECT_THROW(p.updateModelParameters(nan_state), Error);
  ASSERT_TRUE(p.updateModelParameters(sc.obstacles[0].initial));
  EXPECT_THROW((void)p.occupancy(OccupancyModelKind::AccelerationBased, 0), Error);
  EXPECT_THROW((void)p.occupancy(OccupancyModelKind::AccelerationBased, 18), Error);
  EXPECT_EQ(modelName(OccupancyModelKind::LaneFollowing), "M3");
}

TEST(ParticipantPredictor, ReachableLanesAndOccupancies) {
  const Scenario sc = twoLaneRoad();
  ParticipantPredictor p(sc, sc.obstacles[0], {}, kDt, kHorizon);
  ObstacleState s = sc.obstacles[0].initial;
  EXPECT_TRUE(p.updateModelParameters(s));  // first observation
  // Lanes 1->2 (containing) and 3->4 (adjacent, same direction).
  std::set<int> first_lanelets;
  for (const Lane& l : p.reachableLanes()) first_lanelets.insert(l.lanelet_ids.front());
  EXPECT_EQ(first_lanelets, (std::set<int>{1, 3}));
  for (int j = 1; j <= kHorizon; ++j) {
    const OccupancySet m3 = p.occupancy(OccupancyModelKind::LaneFollowing, j);
    ASSERT_FALSE(m3.whole_plane);
    const OccupancySet m2 = p.occupancy(OccupancyModelKind::AccelerationBased, j);
    const OccupancySet m1 = p.occupancy(OccupancyModelKind::InfiniteAcceleration, j);
    if (j == 1)
      for (const Point& c : bodyCorners(s.position, 0.0, 4.5, 1.8)) {
        EXPECT_TRUE(inSet(m1, c));
        EXPECT_TRUE(inSet(m2, c));
        EXPECT_TRUE(inSet(m3, c));
      }
    EXPECT_FALSE(inSet(m3, {s.position.x() - 10.0, s.position.y()}));  // behind (C3)
    EXPECT_FALSE(inSet(m3, {s.position.x(), 5.0}));                    // off the road
    EXPECT_FALSE(intersects(intersect(m1, intersect(m2, m3)), orientedRectangle({30.0, 6.0}, 4.0, 1.8, 0.0)));
  }
  // A consistent next observation changes nothing.
  s.time_step = 1;
  s.position.x() += 1.0;
  EXPECT_FALSE(p.updateModelParameters(s));
}

TEST(ParticipantPredictor, RelaxesViolatedConstraints) {
  const Scenario sc = twoLaneRoad();
  ParticipantConstraints c;
  ParticipantPredictor p(sc, sc.obstacles[0], c, kDt, kHorizon);
  ObstacleState s = sc.obstacles[0].initial;
  ASSERT_TRUE(p.updateModelParameters(s));
  // Speeding: 13.9 (1 + 0.2) = 16.68 m/s is exceeded -> the speeding factor grows.
  s.time_step = 1;
  s.velocity = 18.0;
  s.acceleration = 1.0;
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_NEAR(p.constraints().speeding_factor, 18.0 / 13.9 - 1.0, 1e-12);
  EXPECT_FALSE(p.updateModelParameters(s));
  // Observed acceleration above a_max.
  s.time_step = 2;
  s.acceleration = 7.5;
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_DOUBLE_EQ(p.constraints().a_max, 7.5);
  // Speed above v_max.
  s.time_step = 3;
  s.acceleration = 0.0;
  s.velocity = 60.0;
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_DOUBLE_EQ(p.constraints().v_max, 60.0);
  // Acceleration estimated from consecutive states when not given: 60 -> 59 in 0.1 s is fine,
  // 59 -> 50 is 90 m/s^2.
  s.time_step = 4;
  s.acceleration = std::nan("");
  s.velocity = 59.5;
  EXPECT_FALSE(p.updateModelParameters(s));
  s.time_step = 5;
  s.velocity = 50.5;
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_NEAR(p.constraints().a_max, 90.0, 1e-9);
  // Backward driving: C3 off, M3 is the plane.
  s.time_step = 6;
  s.velocity = -1.0;
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_FALSE(p.constraints().no_backward);
  EXPECT_TRUE(p.occupancy(OccupancyModelKind::LaneFollowing, 3).whole_plane);
}

TEST(ParticipantPredictor, LeavingTheRoadTurnsLaneFollowingOff) {
  const Scenario sc = twoLaneRoad();
  ParticipantPredictor p(sc, sc.obstacles[0], {}, kDt, kHorizon);
  ObstacleState s = sc.obstacles[0].initial;
  ASSERT_TRUE(p.updateModelParameters(s));
  s.time_step = 1;
  s.position = {31.0, 20.0};
  EXPECT_TRUE(p.updateModelParameters(s));
  EXPECT_FALSE(p.constraints().lane_following);
  EXPECT_TRUE(p.occupancy(OccupancyModelKind::LaneFollowing, 1).whole_plane);
  EXPECT_FALSE(p.occupancy(OccupancyModelKind::AccelerationBased, 1).whole_plane);
}

}  // namespace
}  // namespace safeset::traffic

namespace safeset::traffic {
namespace {

struct RecordedMisses {
  std::size_t checked = 0, m1 = 0, m2 = 0, m3 = 0, all = 0;
};

/// Predicting at every 5th recorded state of every dynamic obstacle (all states observed in
/// order), the recorded body corners of the next N steps outside M1, M2, M3 and their intersection.
RecordedMisses recordedMisses(const Scenario& sc, const MeasurementError& error) {
  RecordedMisses miss;
  for (const Obstacle& o : sc.obstacles) {
    if (o.role != ObstacleRole::Dynamic || o.trajectory.empty() || o.shape.rectangles.empty()) continue;
    const double length = o.shape.rectangles.front().length, width = o.shape.rectangles.front().width;
    ParticipantPredictor p(sc, o, {}, sc.dt, kHorizon, error);
    std::vector<ObstacleState> states{o.initial};
    states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
    for (std::size_t k = 0; k < states.size(); ++k) {
      p.updateModelParameters(states[k]);
      if (k % 5 != 0) continue;
      for (std::size_t j = 0; j < static_cast<std::size_t>(kHorizon) && k + j < states.size(); ++j) {
        const int interval = static_cast<int>(j) + 1;
        const OccupancySet m1 = p.occupancy(OccupancyModelKind::InfiniteAcceleration, interval);
        const OccupancySet m2 = p.occupancy(OccupancyModelKind::AccelerationBased, interval);
        const OccupancySet m3 = p.occupancy(OccupancyModelKind::LaneFollowing, interval);
        const OccupancySet all = intersect(intersect(m1, m2), m3);
        const ObstacleState& s = states[k + j];
        for (const Point& c : bodyCorners(s.position, s.orientation, length, width)) {
          ++miss.checked;
          miss.m1 += inSet(m1, c) ? 0 : 1;
          miss.m2 += inSet(m2, c) ? 0 : 1;
          miss.m3 += inSet(m3, c) ? 0 : 1;
          miss.all += inSet(all, c) ? 0 : 1;
        }
      }
    }
  }
  return miss;
}

/// The measurement-error bounds each bundled scenario needs for all its recorded bodies to lie
/// in M1, M2, M3 and their intersection (docs/traffic.md, "Uncertain initial states"); exact
/// states suffice for the others. The recorded-data default (kRecordedMeasurementError) for the
/// NGSIM scenarios except USA_Peach, whose vehicles leave their lanes by up to 1.48 m.
MeasurementError neededError(const std::string& benchmark_id) {
  if (benchmark_id == "USA_Peach-3_1_T-1") return {1.5, 0.05, 0.5};
  if (benchmark_id == "DEU_Ffb-1_3_T-1") return {0.3, 0.5, 0.5};
  if (benchmark_id == "DEU_Guetersloh-36_1_T-1") return {0.3, 0.05, 0.5};
  if (benchmark_id.rfind("USA_US101", 0) == 0) return kRecordedMeasurementError;
  return {};
}

TEST(OccupancyProperty, RecordedBodiesLieInTheModelsWithTheirMeasurementError) {
  std::size_t scenarios = 0;
  for (const std::string& file : testing::bundledScenarios(SAFESET_SOURCE_DIR)) {
    const Scenario sc = readCommonRoad(file);
    const MeasurementError e = neededError(sc.benchmark_id);
    const RecordedMisses m = recordedMisses(sc, e);
    EXPECT_GT(m.checked, 300U) << file;
    EXPECT_EQ(m.m1 + m.m2 + m.m3 + m.all, 0U) << file << ": m1 " << m.m1 << " m2 " << m.m2 << " m3 " << m.m3;
    if (isRecordedData(sc) && sc.benchmark_id != "USA_Peach-3_1_T-1") {
      EXPECT_EQ(recordedMisses(sc, kRecordedMeasurementError).all, 0U) << file;
    }
    // Exact states are not enough where an error is needed (the bound is not vacuous).
    if (!e.exact()) {
      EXPECT_GT(recordedMisses(sc, {}).all, 0U) << file;
    }
    ++scenarios;
  }
  EXPECT_EQ(scenarios, 11U);
}

// Sampled feasible motions from true initial states anywhere within the measurement-error
// bounds of the observed state stay in M1, M2 and M1 n M2 built from the observed state.
TEST(OccupancyProperty, M1AndM2CoverMotionsFromUncertainInitialStates) {
  std::mt19937 rng(67);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t checked = 0;
  for (int n = 0; n < 40; ++n) {
    PlaneParticipant observed;
    observed.p0 = Point(200.0 * unit(rng) - 100.0, 200.0 * unit(rng) - 100.0);
    observed.heading = 2.0 * std::numbers::pi * unit(rng);
    observed.v0 = n % 5 == 0 ? 0.0 : 25.0 * unit(rng);
    observed.length = 3.0 + 2.5 * unit(rng);
    observed.width = 1.5 + 0.8 * unit(rng);
    observed.a_max = 2.0 + 8.0 * unit(rng);
    const MeasurementError e{1.0 * unit(rng), 0.2 * unit(rng), 2.0 * unit(rng)};
    observed.v_max = observed.v0 + e.speed + 1.0 + 20.0 * unit(rng);
    const double radius = 0.5 * std::hypot(observed.length, observed.width);
    std::vector<OccupancySet> m1, m2, both;
    for (int j = 1; j <= kHorizon; ++j) {
      m1.push_back(single(infiniteAccelerationOccupancy(observed.p0, observed.v_max, radius + e.position, j * kDt)));
      m2.push_back(single(accelerationBasedOccupancy(observed.p0, observed.heading, observed.v0, observed.length,
                                                     observed.width, observed.a_max, (j - 1) * kDt, j * kDt, e)));
      both.push_back(intersect(m1.back(), m2.back()));
    }
    for (int motion = 0; motion < 5; ++motion) {
      // The true state: on the error bounds half of the time (the extreme cases), else inside.
      PlaneParticipant truth = observed;
      const bool extreme = motion % 2 == 0;
      const double dir = 2.0 * std::numbers::pi * unit(rng);
      truth.p0 += (extreme ? 1.0 : unit(rng)) * e.position * Point(std::cos(dir), std::sin(dir));
      truth.heading += (extreme ? (unit(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0) * e.heading;
      truth.v0 = std::max(0.0, observed.v0 + (extreme ? (unit(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0) * e.speed);
      const auto corners = samplePlaneMotion(truth, rng);
      for (std::size_t j = 0; j < corners.size(); ++j)
        for (const Point& c : corners[j]) {
          ASSERT_TRUE(inSet(m1[j], c)) << "M1 participant " << n << " interval " << j + 1;
          ASSERT_TRUE(inSet(m2[j], c)) << "M2 participant " << n << " interval " << j + 1 << " v0 " << observed.v0;
          ASSERT_TRUE(inSet(both[j], c)) << "M1 n M2 participant " << n << " interval " << j + 1;
          ++checked;
        }
    }
  }
  EXPECT_GT(checked, 50000U);
}

TEST(Occupancy, RejectsInvalidMeasurementErrors) {
  const Scenario sc = readCommonRoad(std::string(SAFESET_SOURCE_DIR) + "/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml");
  const Obstacle& o = sc.obstacles.front();
  for (const MeasurementError e : {MeasurementError{-0.1, 0, 0}, MeasurementError{std::nan(""), 0, 0},
                                   MeasurementError{0, 4.0, 0}, MeasurementError{0, 0, -1.0},
                                   MeasurementError{0, 0, std::numeric_limits<double>::infinity()}}) {
    EXPECT_THROW(ParticipantPredictor(sc, o, {}, sc.dt, kHorizon, e), Error);
  }
}

}  // namespace
}  // namespace safeset::traffic
