#pragma once
/// Lanes: chains of successor lanelets (a vehicle following the road passes through them in
/// order), with their merged borders, their length coordinate and the polygon of a section
/// between two path lengths (M3, docs/numerics.md §7.5).
#include <vector>

#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

struct Lane {
  std::vector<int> lanelet_ids;  ///< in driving order; successive ids are successors
  Polyline left_border;          ///< merged borders (duplicate joint points removed)
  Polyline right_border;
  Polyline center_line;
  double speed_limit = kNoSpeedLimit;  ///< the largest limit along the lane (sound for M3)
};

/// Every lane that starts in lanelet `start_id` and follows successors until `min_length`
/// metres of centre line are covered or the road ends (branches give several lanes; a lanelet
/// is not visited twice in one lane). InvalidInput if the lanelet does not exist.
[[nodiscard]] std::vector<Lane> lanesFrom(const Scenario& scenario, int start_id, double min_length);

/// Ids of the lanelets whose polygon contains `p` (borders included).
[[nodiscard]] std::vector<int> laneletsContaining(const Scenario& scenario, const Point& p);

/// The outline of a lanelet: right border followed by the reversed left border, oriented
/// counter-clockwise (reversed if the file's borders are swapped), consecutive duplicate
/// points removed; `convex` is false. Not validated: borders that cross give a
/// self-intersecting outline.
[[nodiscard]] Polygon laneletPolygon(const Lanelet& lanelet);

}  // namespace safeset::traffic
