#pragma once
/// Broad phase of the verification (beyond the dissertation; docs/traffic.md, "Crowded scenes"):
/// before any occupancy model is built, a cheap bound per participant decides whether it can
/// interact with the ego within the horizon at all. A participant whose bound misses every
/// T_k^(j) cannot collide by the models either, so Alg. 6.1/6.2 would find no collision for it:
/// it is discarded without changing any verdict.
///
/// Soundness: the bound contains the set M1 or M2 produces for each interval (the intersection
/// of the models (6.3) lies in each of them), with the constraints the observation leaves after
/// updateModelParameters() (ParticipantPredictor::kinematicConstraintsAfter), enlarged by
/// kBroadPhaseMargin against rounding (the collision checks count touching as a collision).
///   M2, interval [t_{j-1}, t_j): the hull of two octagons circumscribing the discs
///     <p + v t e, a_max t^2 / 2> at the interval ends, Minkowski-added to a body footprint
///     inside the disc of radius r / cos(pi/8) (accelerationBasedOccupancy), lies in the capsule
///     around the segment [p + v t_{j-1} e, p + v t_j e] with radius
///     (a_max t_j^2 / 2 + r) / cos(pi/8) (v signed: backward speeds point backward); with a
///     measurement error the disc radius grows by e_p + t_j (e_v + 2 |v| sin(e_theta / 2)).
///   M1: the square of half-width t_j v_max + r (+ e_p) around p (infiniteAccelerationOccupancy).
/// Without M1 and M2 among the models (M3 alone) nothing is discarded.
#include <vector>

#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/occupancy.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

/// Added to every bound radius (m): covers rounding in the models' vertices and the 1e-9 m
/// touching tolerance of convexOverlap (docs/numerics.md §8).
inline constexpr double kBroadPhaseMargin = 1e-6;

/// T_k with the bounding box of each T_k^(j) and of their union (the ego's swept corridor).
struct EgoCorridor {
  std::vector<Polygon> intervals;
  std::vector<Box> boxes;
  Box box;
};
[[nodiscard]] EgoCorridor egoCorridor(const std::vector<Polygon>& ego);

/// False only if no interval j = 1..N of M1 or M2 (whichever of them `models` holds, each
/// tested) from `observed`, with `constraints` (after the observation's relaxations), body
/// radius r and interval length dt, meets T_k^(j). True (must be verified) otherwise, also if
/// `models` has neither M1 nor M2. N = corridor.intervals.size().
[[nodiscard]] bool mayInteract(const ObstacleState& observed, const ParticipantConstraints& constraints,
                               double body_radius, double dt, const std::vector<OccupancyModelKind>& models,
                               const EgoCorridor& corridor, const MeasurementError& error = {});

}  // namespace safeset::traffic
