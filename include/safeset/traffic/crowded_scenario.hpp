#pragma once
/// Synthetic crowded scenarios for the benchmarks and tests of the traffic layer (beyond the
/// dissertation, which times scenes of 2-3 cars; Chapter 6 motivates "more than 100"
/// participants): a straight multi-lane highway along +x with N cars driving straight in
/// their lanes' centres at constant speed, and a planning problem for the ego vehicle in
/// lane 0 (the rightmost). The result is CommonRoad 2020a XML text, readable by
/// parseCommonRoad, so the whole chain (reader, planner, verification) is exercised.
///
/// Deterministic: the same options (seed included) give the same text on every machine (the
/// generator draws from std::mt19937_64 and converts the bits itself).
#include <cstdint>
#include <string>

namespace safeset::traffic {

struct CrowdedHighwayOptions {
  int participants = 100;    ///< N >= 0 other cars
  int lanes = 4;             ///< >= 1, all driven along +x
  double lane_width = 3.5;   ///< m
  double ego_speed = 30.0;   ///< m/s, the ego's initial speed in the planning problem
  int recorded_steps = 40;   ///< states at time steps 0..recorded_steps of every car (>= 1)
  double dt = 0.1;           ///< s, timeStepSize
  /// Safe plan: every car drives the ego's speed (plus a uniform deviation in
  /// [-speed_spread, speed_spread], clamped at 0) and starts at least `min_gap` metres (centre
  /// to centre, along the road) ahead of or behind the ego, in any lane.
  double min_gap = 80.0;
  double speed_spread = 0.0;  ///< m/s
  /// Unsafe plan: one more car (id after the others) 15 m ahead of the ego in its lane at 60 %
  /// of its speed; an ego driving its initial speed closes in on it within the horizon.
  bool unsafe = false;
  std::uint64_t seed = 1;
};

/// The scenario as CommonRoad 2020a XML ("ZAM_Crowded-<N>_<seed>_T-1"). Cars are 4.5 m x 1.8 m,
/// placed on slots every 20 m per lane (a random subset of the slots outside the min_gap zone
/// of the ego, which is at x = 0). The road extends 200 m beyond the last car and the ego's
/// path over recorded_steps + 100 steps, in lanelets of 200 m with successors and
/// same-direction neighbours; the goal is the last lanelet of lane 0. InvalidInput for
/// options out of range (N < 0, lanes < 1, non-positive or non-finite sizes, speeds, dt,
/// negative gap or spread, recorded_steps < 1, more than 100000 participants).
[[nodiscard]] std::string crowdedHighwayXml(const CrowdedHighwayOptions& options);

}  // namespace safeset::traffic
