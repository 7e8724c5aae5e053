#pragma once
/// The figure of a traffic result (Figs. 6.2, 6.8, 6.9).
#include <string>

#include "safeset/formats/traffic_result.hpp"

namespace safeset {

/// SVG of step `k` (Figs. 6.2, 6.8, 6.9): lanelets, the occupancy sets O_k^(j) of every
/// participant (lighter for later intervals), the ego occupancies T_k^(j), and the bodies of
/// the obstacles and the ego at t_k. Uses the anytime result if present, else the traditional.
/// InvalidInput if k is not a verified step.
[[nodiscard]] std::string trafficResultToSvg(const TrafficJobResult& result, int k = 0);

}  // namespace safeset
