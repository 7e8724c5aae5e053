#pragma once
/// Set-based occupancy prediction of one other traffic participant (Section 6.2, docs/numerics.md §7):
/// the models M1 (infinite acceleration, Example 6.3), M2 (acceleration-based, SPOT's M_1) and
/// M3 (lane-following per reachable lane, SPOT's M_2) under the constraints C1-C5, for the
/// prediction intervals [t_{j-1}, t_j) = [(j-1) dt, j dt), j = 1..N, relative to the time of
/// the last observation. Over-approximation is the contract: every motion of the participant
/// that satisfies the constraints keeps its body inside each model's occupancy, hence inside
/// their intersection (6.3).
#include <map>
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

/// Model parameters, the constraints C1-C5 (docs/numerics.md §7.2); defaults as in SPOT.
struct ParticipantConstraints {
  double v_max = 50.0;           ///< C1 absolute maximum speed, m/s
  double speeding_factor = 0.2;  ///< C1 speed limit times (1 + factor)
  double a_max = 5.0;            ///< C4 maximum absolute acceleration, m/s^2
  double v_switch = 30.0;        ///< C2 v_s: above it a <= a_max v_s / v, m/s
  bool no_backward = true;       ///< C3
  bool lane_following = true;    ///< C5: only adjacent lanes of the same direction (M3 valid)
};

/// Bounds on the measurement error of an observed state (beyond the dissertation, whose models
/// take exact states): the true position lies within `position` metres (Euclidean) of the
/// observed one, the true heading within `heading` rad, the true speed within `speed` m/s.
/// The models grow by them (docs/traffic.md, "Uncertain initial states"); all zero = exact.
struct MeasurementError {
  double position = 0.0;  ///< m
  double heading = 0.0;   ///< rad, at most pi
  double speed = 0.0;     ///< m/s
  [[nodiscard]] bool exact() const { return position == 0.0 && heading == 0.0 && speed == 0.0; }
};

/// The default for recorded data (isRecordedData: NGSIM and the like): 0.2 m, 0.05 rad,
/// 0.5 m/s. The NGSIM scenarios USA_US101 need 0.1 m, 0.02 rad, 0.2 m/s (docs/traffic.md,
/// "Uncertain initial states"; USA_Peach needs 1.5 m, its vehicles leave their lanes).
inline constexpr MeasurementError kRecordedMeasurementError{0.2, 0.05, 0.5};

/// InvalidInput "<who>: measurement error <field> must be ..." unless every bound is finite and
/// >= 0 (heading <= pi).
void requireValidMeasurementError(const MeasurementError& error, const std::string& who);

enum class OccupancyModelKind { InfiniteAcceleration /*M1*/, AccelerationBased /*M2*/, LaneFollowing /*M3*/ };

[[nodiscard]] std::string modelName(OccupancyModelKind kind);  ///< "M1", "M2", "M3"

/// Furthest distance (m) a participant starting at speed v0 >= 0 can travel along any path in
/// time t >= 0 (M3, docs/numerics.md §7.5, three phases): full acceleration a_max up to
/// min(v_switch, v_limit), then the power limit a = a_max v_switch / v (C2) up to v_limit (C1),
/// then constant speed. A v0 above v_limit is kept (the participant cannot be slower than
/// braking allows, but the bound must still cover it).
[[nodiscard]] double furthestReach(double v0, double v_limit, double a_max, double v_switch, double t);

/// Smallest progress (m) in time t >= 0 from speed v0 >= 0 braking with a_max and stopping
/// (C3): v0 t1 - a_max t1^2 / 2, t1 = min(v0 / a_max, t).
[[nodiscard]] double closestReach(double v0, double a_max, double t);

/// M1 (Example 6.3) for [t_begin, t_end): the square of half-width t_end v_max + body_radius
/// centred at the position (any heading: the body enters by its circumradius).
[[nodiscard]] Polygon infiniteAccelerationOccupancy(const Point& position, double v_max, double body_radius,
                                                    double t_end);

/// M2 for [t_begin, t_end): positions reachable with a total acceleration |a| <= a_max from
/// `position` at speed v0 along `heading` lie in the discs <p + v0 t e, a_max t^2 / 2>; their
/// union over the interval lies in the convex hull of the two end discs (the radius is convex
/// in t), each over-approximated by a circumscribed octagon. The body (length x width,
/// centred) is added by Minkowski sum with its swept footprint: it is oriented along the
/// velocity, whose direction deviates from the heading by at most asin(a_max t_end / v0), or
/// freely (circumradius octagon) once the speed may reach zero. Sound without C3.
/// With a measurement error the disc radius grows by error.position + t (error.speed +
/// 2 |v0| sin(error.heading / 2)) (the true velocity differs from the observed one by at most
/// that; the radius stays convex in t), and the velocity direction by error.heading, with the
/// speed bound v0 - error.speed in asin(.).
[[nodiscard]] Polygon accelerationBasedOccupancy(const Point& position, double heading, double v0, double length,
                                                 double width, double a_max, double t_begin, double t_end,
                                                 const MeasurementError& error = {});

/// Cross-section geometry of one lane for M3: cross-sections C_i = [left_i, right_i] between
/// the equally long borders, convex pieces hull(C_i, C_{i+1}) ("quads"), the centre-line
/// coordinate s_i and gap_i, a lower bound on the length of any path from C_i to C_{i+1}
/// (their segment distance).
struct LaneTrack {
  std::vector<Point> left, right;
  std::vector<double> s;       ///< centre-line length at cross-section i
  std::vector<double> gap;     ///< n-1 entries
  std::vector<Point> normal;   ///< unit normal of the line through C_i, pointing forward
  std::vector<Polygon> quads;  ///< n-1 convex pieces
  /// Maximal runs of consecutive quads whose hull exceeds the sum of their areas by at most
  /// 1% (convex or nearly convex unions; the hull is a superset): [first, last] and the hull.
  struct Run {
    std::size_t first = 0, last = 0;
    Polygon hull;
  };
  std::vector<Run> runs;
  std::vector<std::size_t> run_of;  ///< run index of each quad
  double speed_limit = kNoSpeedLimit;
  std::vector<int> lanelet_ids;
};

/// InvalidInput unless both borders have the same number (>= 2) of finite points.
[[nodiscard]] LaneTrack makeLaneTrack(const Lane& lane);

/// Where a reference point lies relative to one lane (computed once per observation).
struct LaneStart {
  bool contains = false;  ///< the point lies in one of the quads
  std::size_t quad = 0;   ///< first quad containing it
  double s_lo = 0.0;      ///< its smallest centre-line coordinate
  /// contains: lower bound on the path length from the point to cross-section i (0 for
  /// i <= quad); otherwise: Euclidean distance from the point to quad i.
  std::vector<double> cost;
  /// Centre-line coordinate gained per metre moved along the heading (contains; >= 0).
  double progress_rate = 0.0;
};
/// euclidean: as if the lane did not contain p (only Euclidean distances to the quads).
[[nodiscard]] LaneStart locateOnLane(const LaneTrack& lane, const Point& p, double heading, bool euclidean = false);

/// M3 pieces (convex) on one lane for one interval, sound for every motion whose body stays
/// in the lane (C5), whose reference point travels a path of length <= reach_max (from
/// furthestReach at the interval end) and, if `progress_min` is finite, advances its
/// centre-line coordinate by at least progress_min (closestReach at the interval begin).
/// The body enters by `body_radius` (circumradius) along the lane: the section extends
/// behind the lower cut and beyond the reach by path distance body_radius. If the lane does
/// not contain the start, only the Euclidean bound reach_max + body_radius applies.
[[nodiscard]] std::vector<Polygon> laneFollowingOccupancy(const LaneTrack& lane, const LaneStart& start,
                                                          const Point& position, double body_radius,
                                                          double progress_min, double reach_max);

/// M3 of one participant for [t_begin, t_end) on its reachable lanes (one LaneStart per
/// track, for `state`): on every lane containing the reference point the centre-line
/// progress is at least closestReach(v0 progress_rate, a_max, t_begin) (SPOT's lane-following
/// abstraction: the progress along the lane starts at the observed rate and decelerates by at
/// most a_max), and on every lane the path length is at most furthestReach with the lane's
/// v' = min(v_max, speed limit (1 + speeding factor)) at t_end. The plane if C5 or C3 was
/// relaxed. With a measurement error (not exact()) every lane gets only the Euclidean bound
/// (pass starts located with locateOnLane(.., euclidean = true)): pieces within
/// furthestReach(v0 + error.speed) + body_radius + error.position of the observed position, no
/// lower cut (the true position, heading and speed only lie near the observed ones), and every
/// piece grown by error.position (C5 weakened to: the body stays within the position error of
/// the lanes, as lane membership is judged on measured bodies).
[[nodiscard]] OccupancySet laneFollowingSet(const std::vector<LaneTrack>& tracks, const std::vector<LaneStart>& starts,
                                            const ObstacleState& state, double body_radius,
                                            const ParticipantConstraints& constraints, double t_begin, double t_end,
                                            const MeasurementError& error = {});

/// Prediction of one participant of a scenario. Not thread-safe per object; distinct objects
/// may be used from different threads (the scenario is read-only).
class ParticipantPredictor {
 public:
  /// Predicts up to `horizon` intervals (N) of length `dt` seconds. `scenario` must outlive the
  /// predictor. InvalidInput for a non-positive dt or horizon, a participant without a body
  /// shape, or constraint parameters that are not positive and finite.
  /// `error` bounds the measurement error of every observed state (InvalidInput unless valid).
  ParticipantPredictor(const Scenario& scenario, const Obstacle& participant, ParticipantConstraints constraints,
                       double dt, int horizon, MeasurementError error = {});

  /// updateModelParameters() of Alg. 6.1/6.2: takes the observed state at the current time,
  /// relaxes every constraint the observation violates and recomputes the reachable lanes:
  /// speed above v_max raises v_max; speed above speed limit (1 + factor) of the lanes
  /// containing the position raises the factor; |acceleration| (given, or estimated from the
  /// previous observation) above a_max raises a_max, above the C2 bound raises v_switch;
  /// negative speed or a displacement against the heading turns C3 off; a body corner outside
  /// every reachable lane turns C5 off (M3 is then the plane). Relaxations are permanent.
  /// Returns true if a parameter changed or this is the first observation. InvalidInput for
  /// a state that is not finite.
  /// Observations deferred by observeDeferred() are replayed first, in order (see there).
  bool updateModelParameters(const ObstacleState& observed);

  /// The constraints updateModelParameters(observed) would leave for M1 and M2: this
  /// observation's relaxations of C1 (v_max), C2, C3 and C4 applied to the current ones (the
  /// lane-based C5 and speeding factor, which only M3 uses, are left as they are). Changes
  /// nothing. InvalidInput for a state that is not finite.
  [[nodiscard]] ParticipantConstraints kinematicConstraintsAfter(const ObstacleState& observed) const;

  /// Broad phase (verifyScenario): observes the state with the kinematic relaxations of
  /// updateModelParameters() (C1 v_max, C2, C3, C4; M1 and M2 are then valid for it) and defers
  /// its lane part (reachable lanes, C5, speeding factor). The next updateModelParameters()
  /// replays the lane part of every deferred observation in order, each with the constraints
  /// of its own time, so the predictor ends exactly as if updateModelParameters() had been
  /// called at every observation (same relaxations, same parameters). Until then occupancy()
  /// of M3 is unavailable. Returns true if a kinematic parameter changed or this is the first
  /// observation. Memory: one state per deferred observation.
  bool observeDeferred(const ObstacleState& observed);

  /// Half the diagonal of the body's bounding rectangle (m): the body enters every model by it.
  [[nodiscard]] double bodyRadius() const;

  /// Q_k^(j)(M): occupancy of the body during [t_{j-1}, t_j), j = 1..N, for the last
  /// observation. M3 gives one polygon per reachable lane, or the plane once C5 was relaxed.
  /// InvalidInput before the first observation, for j outside 1..horizon, or for M3 while
  /// observations are deferred.
  [[nodiscard]] OccupancySet occupancy(OccupancyModelKind model, int j) const;

  [[nodiscard]] const ParticipantConstraints& constraints() const { return constraints_; }
  [[nodiscard]] const MeasurementError& measurementError() const { return error_; }
  [[nodiscard]] const std::vector<Lane>& reachableLanes() const { return lanes_; }
  [[nodiscard]] int participantId() const { return participant_id_; }

 private:
  const Scenario* scenario_;
  int participant_id_ = 0;
  double length_ = 0.0, width_ = 0.0;  ///< body bounding rectangle
  double dt_ = 0.1;
  int horizon_ = 1;
  ParticipantConstraints constraints_;
  MeasurementError error_;
  bool observed_ = false;
  ObstacleState state_;
  std::vector<Lane> lanes_;
  std::vector<LaneTrack> tracks_;   ///< one per reachable lane
  std::vector<LaneStart> starts_;   ///< the last observation on each track
  std::vector<LaneStart> euclidean_starts_;  ///< the same located Euclidean only (measurement error)
  bool lanes_incomplete_ = false;   ///< lanes could not be extended beyond the reach: M3 = plane
  /// Lanes from each start lanelet, built for at least `min_length` metres (reused while long
  /// enough: the road network does not change).
  struct CachedLanes {
    double min_length = 0.0;
    std::vector<Lane> lanes;
    std::vector<LaneTrack> tracks;
  };
  std::map<int, CachedLanes> lane_cache_;
  /// Observations whose lane part is deferred, with the kinematic constraints of their time.
  struct DeferredObservation {
    ObstacleState state;
    ParticipantConstraints constraints;
  };
  std::vector<DeferredObservation> deferred_;
  /// The kinematic part of updateModelParameters() (C1 v_max, C2, C3, C4) for `observed` after
  /// the last observation (if any): the new constraints and whether they changed.
  [[nodiscard]] std::pair<ParticipantConstraints, bool> kinematicUpdate(const ObstacleState& observed) const;
  /// The lane part for state_ with constraints_: reachable lanes, C5, speeding factor.
  bool updateLanes();
  void computeLanes();
};

}  // namespace safeset::traffic
