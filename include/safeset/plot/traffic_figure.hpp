#pragma once
/// The figure of a traffic result file (Figs. 6.2, 6.8, 6.9), drawn from the file alone
/// (formats/traffic_result.hpp, written with --figure-data all) and, for the road, the lanelets
/// of the scenario it names. `safeset plot RESULT.json --step K` and `safeset traffic --plot`
/// both draw through trafficResultSvg.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "safeset/traffic/scenario.hpp"

namespace safeset {

/// SVG of step `k` (Figs. 6.2, 6.8, 6.9): the lanelets (if given), the occupancy sets O_k^(j)
/// of every participant (lighter for later intervals), the ego occupancies T_k^(j), and the
/// bodies of the obstacles and the ego at t_k. Uses the anytime result if the file has one,
/// else the traditional. `title` empty: "<benchmark>, k = .. (t = .. s), Alg. 6.x: <verdict>".
/// InvalidInput "--step: K is not a verified step of <source> (..)" if k is not a verified
/// step, "<source>: <field>: <problem>" for a malformed file or one without figure data.
[[nodiscard]] std::string trafficResultSvg(const nlohmann::json& result, int k, const std::string& source = "result",
                                           const std::vector<traffic::Lanelet>* lanelets = nullptr,
                                           const std::string& title = "");

}  // namespace safeset
