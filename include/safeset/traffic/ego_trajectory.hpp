#pragma once
/// The ego vehicle's planned trajectory and its occupancy T_k^(j) (Section 6.2): samples read
/// from a CSV file or produced by a simple centre-line planner, and the convex polygon that
/// covers the ego's body during a prediction interval [t_{j-1}, t_j).
///
/// Motion between samples: position and heading are interpolated linearly (the heading along
/// the shorter arc). This interpolated motion is the plan; the tracking margin must bound how
/// far the real vehicle's body may deviate from the planned body (tracking error, and the
/// real path's deviation from the chords between samples).
#include <string>
#include <string_view>
#include <vector>

#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

struct TrajectorySample {
  double t = 0.0;      ///< s, absolute scenario time (time step k is at k dt)
  Point position = Point::Zero();
  double theta = 0.0;  ///< rad, heading of the body's length axis
  double v = 0.0;      ///< m/s (informative; the occupancy uses only positions and headings)
};

/// A planned trajectory: samples with strictly increasing times, at least two.
class EgoTrajectory {
 public:
  /// InvalidInput if fewer than two samples, times not strictly increasing, or any value not
  /// finite.
  explicit EgoTrajectory(std::vector<TrajectorySample> samples);

  [[nodiscard]] const std::vector<TrajectorySample>& samples() const { return samples_; }
  [[nodiscard]] double startTime() const { return samples_.front().t; }
  [[nodiscard]] double endTime() const { return samples_.back().t; }

  /// Linearly interpolated state at time t (heading along the shorter arc).
  /// InvalidInput outside [startTime(), endTime()].
  [[nodiscard]] TrajectorySample at(double t) const;

 private:
  std::vector<TrajectorySample> samples_;
};

/// Parses CSV text "t,x,y,theta[,v]" (SI units, radians): one sample per line, optional
/// header line starting with a letter, '#' comments and blank lines ignored. InvalidInput
/// "<source>:<line>: column <c> (<name>): <problem>" on malformed numbers, a wrong column
/// count, or times that do not increase.
[[nodiscard]] EgoTrajectory parseTrajectoryCsv(std::string_view text, std::string_view source_name);

/// Reads and parses a CSV file; IoError if it cannot be read.
[[nodiscard]] EgoTrajectory readTrajectoryCsv(const std::string& path);

/// The ego vehicle's body and tracking error.
struct EgoBody {
  double length = 4.508;           ///< m, CommonRoad vehicle model 2 (BMW 320i, the "MW1" of the benchmarks)
  double width = 1.610;            ///< m
  double tracking_margin = 0.1;    ///< m, bound on the distance of the real body from the planned one
};

/// T_k^(j): a convex polygon containing, for every t in [t_k + (j-1) dt, t_k + j dt], the body
/// of the interpolated motion enlarged by the tracking margin. Construction: the convex hull
/// of the body rectangles at both interval ends and at every sample inside, each rectangle
/// enlarged on all sides by margin + delta, where delta = r (1 - cos(|dtheta| / 2)) is the
/// largest deviation of a body point (at distance <= r = circumradius from the centre) from the
/// chord between its positions at two consecutive samples whose headings differ by dtheta.
/// Since the position moves along the chord, every body point lies within delta of the
/// convex hull of its two end positions, so the hull covers the swept body.
/// InvalidInput if j < 1, dt <= 0, the body has non-positive size or a negative margin, or
/// the interval is not inside the trajectory's time range.
[[nodiscard]] Polygon egoOccupancy(const EgoTrajectory& trajectory, double t_k, int j, double dt, const EgoBody& body);

/// T_k = [T_k^(1), .., T_k^(N)].
[[nodiscard]] std::vector<Polygon> egoOccupancies(const EgoTrajectory& trajectory, double t_k, int horizon, double dt,
                                                  const EgoBody& body);

struct CenterLinePlannerOptions {
  double lane_change_duration = 3.0;  ///< s, duration of the lateral blend onto the adjacent lane
  double lane_change_cost = 20.0;     ///< m, route-search penalty of one lane change (fewer lane changes first)
  double sample_dt = 0.0;             ///< s between samples; 0 = the scenario's dt
  double speed = 0.0;                 ///< m/s; 0 = the initial speed (capped by the speed limits either way)
};

/// A route of lanelets and the kind of each transition.
struct LaneletRoute {
  std::vector<int> lanelet_ids;  ///< from the initial lanelet to a goal lanelet
  std::vector<bool> lane_change; ///< lane_change[i]: lanelet_ids[i] -> [i + 1] is a change to an adjacent lanelet
};

/// Shortest route (length along the centre lines, plus lane_change_cost per lane change) from
/// the lanelet containing the problem's initial position (the one whose direction is closest to
/// the initial orientation) to a lanelet of any goal (its lanelet references, or the lanelets
/// containing the centre of a goal shape), over successors and adjacent lanelets of the same
/// direction. InvalidInput if the initial position is on no lanelet, no goal lanelet exists or
/// no route reaches one.
[[nodiscard]] LaneletRoute planLaneletRoute(const Scenario& scenario, const PlanningProblem& problem,
                                            const CenterLinePlannerOptions& options = {});

/// A trajectory of `steps` sampling intervals of the scenario's dt (plus samples to cover the
/// whole last prediction horizon if `extra_steps` > 0) that drives the route's centre lines at
/// the initial speed (or options.speed), capped by the smallest speed limit along the route, starting at the
/// initial position (its offset from the centre line fades out over the first 10 m), with a
/// smooth lateral blend (quintic smoothstep over lane_change_duration) for each lane change.
/// Past the end of the route it follows first successors, and past the end of the road it
/// continues straight. InvalidInput as planLaneletRoute, or for steps < 1.
[[nodiscard]] EgoTrajectory planCenterLineTrajectory(const Scenario& scenario, const PlanningProblem& problem,
                                                     int steps, int extra_steps = 0,
                                                     const CenterLinePlannerOptions& options = {});

/// Writes samples as CSV "t,x,y,theta,v" with a header (readable by readTrajectoryCsv).
[[nodiscard]] std::string trajectoryToCsv(const EgoTrajectory& trajectory);

}  // namespace safeset::traffic
