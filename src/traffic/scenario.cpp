#include "safeset/traffic/scenario.hpp"

#include <algorithm>

namespace safeset::traffic {

Polyline Lanelet::centerLine() const {
  Polyline center;
  const std::size_t n = std::min(left_border.size(), right_border.size());
  center.reserve(n);
  for (std::size_t i = 0; i < n; ++i) center.push_back(0.5 * (left_border[i] + right_border[i]));
  return center;
}

std::optional<ObstacleState> Obstacle::stateAt(int time_step) const {
  if (time_step == initial.time_step) return initial;
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), time_step,
                                   [](const ObstacleState& s, int t) { return s.time_step < t; });
  if (it == trajectory.end() || it->time_step != time_step) return std::nullopt;
  return *it;
}

bool isRecordedData(const Scenario& scenario) {
  for (const char* dataset : {"NGSIM", "highD", "inD", "rounD", "exiD"})
    if (scenario.source.find(dataset) != std::string::npos) return true;
  return false;
}

const Lanelet* Scenario::lanelet(int id) const {
  const auto it = std::lower_bound(lanelets.begin(), lanelets.end(), id,
                                   [](const Lanelet& l, int i) { return l.id < i; });
  return it != lanelets.end() && it->id == id ? &*it : nullptr;
}

}  // namespace safeset::traffic
