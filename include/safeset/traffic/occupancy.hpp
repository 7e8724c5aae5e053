#pragma once
/// Set-based occupancy prediction of one other traffic participant (Section 6.2, TRAFFIC.md):
/// the models M1 (infinite acceleration, Example 6.3), M2 (acceleration-based, SPOT's M_1) and
/// M3 (lane-following per reachable lane, SPOT's M_2) under the constraints C1-C5, for the
/// prediction intervals [t_{j-1}, t_j) = [(j-1) dt, j dt), j = 1..N, relative to the time of
/// the last observation. Over-approximation is the contract: every motion of the participant
/// that satisfies the constraints keeps its body inside each model's occupancy, hence inside
/// their intersection (6.3).
#include <memory>
#include <string>
#include <vector>

#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/lane.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

/// A set in the road plane: the whole plane, or the union of `parts` (empty union = empty set).
struct OccupancySet {
  bool whole_plane = false;
  std::vector<Polygon> parts;
  [[nodiscard]] static OccupancySet plane() { return {true, {}}; }
  [[nodiscard]] bool empty() const { return !whole_plane && parts.empty(); }
};

/// this ∩ other (6.3). Exact for polygons (convex clipping when both parts are convex,
/// Boost.Geometry otherwise); the plane is the identity.
[[nodiscard]] OccupancySet intersect(const OccupancySet& a, const OccupancySet& b);

/// Non-empty intersection test of an occupancy with a polygon (the collision check of
/// Alg. 6.1 line 4 / Alg. 6.2 lines 11, 15). Touching boundaries count as a collision.
[[nodiscard]] bool intersects(const OccupancySet& occupancy, const Polygon& ego);

/// Model parameters, the constraints C1-C5 (TRAFFIC.md); defaults as in SPOT.
struct ParticipantConstraints {
  double v_max = 50.0;           ///< C1 absolute maximum speed, m/s
  double speeding_factor = 0.2;  ///< C1 speed limit times (1 + factor)
  double a_max = 5.0;            ///< C4 maximum absolute acceleration, m/s^2
  double v_switch = 30.0;        ///< C2 v_s: above it a <= a_max v_s / v, m/s
  bool no_backward = true;       ///< C3
  bool lane_following = true;    ///< C5: only adjacent lanes of the same direction (M3 valid)
};

enum class OccupancyModelKind { InfiniteAcceleration /*M1*/, AccelerationBased /*M2*/, LaneFollowing /*M3*/ };

[[nodiscard]] std::string modelName(OccupancyModelKind kind);  ///< "M1", "M2", "M3"

/// Prediction of one participant of a scenario. Not thread-safe per object; distinct objects
/// may be used from different threads (the scenario is read-only).
class ParticipantPredictor {
 public:
  /// Predicts up to `horizon` intervals (N) of length `dt` seconds. `scenario` must outlive the
  /// predictor. InvalidInput for a non-positive dt or horizon, a participant without a body
  /// shape, or constraint parameters that are not positive and finite.
  ParticipantPredictor(const Scenario& scenario, const Obstacle& participant, ParticipantConstraints constraints,
                       double dt, int horizon);

  /// updateModelParameters() of Alg. 6.1/6.2: takes the observed state at the current time,
  /// relaxes every constraint the observation violates (speed above the bound, acceleration
  /// above a_max, backward driving, position outside the reachable lanes) and recomputes the
  /// reachable lanes. Returns true if a parameter changed or this is the first observation.
  bool updateModelParameters(const ObstacleState& observed);

  /// Q_k^(j)(M): occupancy of the body during [t_{j-1}, t_j), j = 1..N, for the last
  /// observation. M3 gives one polygon per reachable lane, or the plane once C5 was relaxed.
  /// InvalidInput before the first observation or for j outside 1..horizon.
  [[nodiscard]] OccupancySet occupancy(OccupancyModelKind model, int j) const;

  [[nodiscard]] const ParticipantConstraints& constraints() const { return constraints_; }
  [[nodiscard]] const std::vector<Lane>& reachableLanes() const { return lanes_; }
  [[nodiscard]] int participantId() const { return participant_id_; }

 private:
  const Scenario* scenario_;
  int participant_id_ = 0;
  double length_ = 0.0, width_ = 0.0;  ///< body bounding rectangle
  double dt_ = 0.1;
  int horizon_ = 1;
  ParticipantConstraints constraints_;
  bool observed_ = false;
  ObstacleState state_;
  std::vector<Lane> lanes_;
};

}  // namespace safeset::traffic
