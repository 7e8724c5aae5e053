#pragma once
/// A CommonRoad traffic scenario (formats 2018b and 2020a): road network of lanelets, static
/// and dynamic obstacles, planning problems. Units: metres, seconds, radians, m/s, m/s^2;
/// time is counted in integer steps of `dt` from the scenario's initial time step.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "safeset/traffic/geometry.hpp"

namespace safeset::traffic {

inline constexpr double kNoSpeedLimit = std::numeric_limits<double>::infinity();

/// A neighbouring lanelet and whether it is driven in the same direction.
struct AdjacentLanelet {
  int id = -1;  ///< -1: none
  bool same_direction = true;
};

struct Lanelet {
  int id = 0;
  Polyline left_border;   ///< in driving direction; same number of points as right_border
  Polyline right_border;
  std::vector<int> predecessors;
  std::vector<int> successors;
  AdjacentLanelet adjacent_left;
  AdjacentLanelet adjacent_right;
  double speed_limit = kNoSpeedLimit;  ///< m/s; 2018b <speedLimit>, 2020a traffic sign MAX_SPEED
  std::vector<std::string> types;      ///< lanelet types / 2018b-era lanelet attributes, as in the file
  /// centre line: midpoints of the border points (same count)
  [[nodiscard]] Polyline centerLine() const;
};

/// Shape of an obstacle or goal region, in the frame of the state it belongs to (centre at
/// the state's position, rotated by its orientation) or absolute (goal regions).
struct Rectangle {
  double length = 0.0, width = 0.0;
  Point center = Point::Zero();
  double orientation = 0.0;
};
struct Circle {
  double radius = 0.0;
  Point center = Point::Zero();
};
struct Shape {
  std::vector<Rectangle> rectangles;
  std::vector<Circle> circles;
  std::vector<Polygon> polygons;
  [[nodiscard]] bool empty() const { return rectangles.empty() && circles.empty() && polygons.empty(); }
};

/// Closed interval [lo, hi] of a state component (exact values have lo == hi).
struct ValueInterval {
  double lo = 0.0, hi = 0.0;
  [[nodiscard]] bool contains(double v) const { return lo <= v && v <= hi; }
};

/// Exact state of an obstacle or of a planning problem's initial state.
struct ObstacleState {
  int time_step = 0;
  Point position = Point::Zero();
  double orientation = 0.0;                               ///< rad
  double velocity = 0.0;  ///< m/s, along the orientation; required for dynamic obstacles, 0 if a static one has none
  double acceleration = std::numeric_limits<double>::quiet_NaN();  ///< NaN if not given
};

enum class ObstacleRole { Static, Dynamic };

struct Obstacle {
  int id = 0;
  ObstacleRole role = ObstacleRole::Dynamic;
  std::string type;        ///< "car", "truck", "pedestrian", "parkedVehicle", ... as in the file
  Shape shape;             ///< body in the obstacle's own frame
  ObstacleState initial;
  std::vector<ObstacleState> trajectory;  ///< time steps after initial.time_step, strictly increasing
  /// State at `time_step` (initial or trajectory); nullopt outside the recorded range.
  [[nodiscard]] std::optional<ObstacleState> stateAt(int time_step) const;
};

struct GoalState {
  std::optional<ValueInterval> time_step;  ///< interval of integer steps
  Shape position;                          ///< empty: anywhere
  std::vector<int> lanelets;               ///< 2020a <lanelet> position references
  std::optional<ValueInterval> orientation;
  std::optional<ValueInterval> velocity;
};

struct PlanningProblem {
  int id = 0;
  ObstacleState initial;
  std::vector<GoalState> goals;  ///< alternatives
};

struct Scenario {
  std::string benchmark_id;   ///< e.g. "DEU_Muc-3_1_T-1"
  std::string version;        ///< commonRoadVersion: "2018b" or "2020a"
  std::string source;         ///< the optional `source` attribute, e.g. "Next Generation Simulation (NGSIM) ..."
  double dt = 0.1;            ///< s
  std::vector<Lanelet> lanelets;
  std::vector<Obstacle> obstacles;
  std::vector<PlanningProblem> planning_problems;
  /// Lanelet by id; nullptr if absent. O(log n) (lanelets are sorted by id after reading).
  [[nodiscard]] const Lanelet* lanelet(int id) const;
};

/// Whether the obstacle states are recorded measurements (the `source` names a recorded data
/// set: NGSIM, highD, inD, rounD, exiD), so they carry measurement error, rather than
/// simulated or hand-made exact states.
[[nodiscard]] bool isRecordedData(const Scenario& scenario);

}  // namespace safeset::traffic
