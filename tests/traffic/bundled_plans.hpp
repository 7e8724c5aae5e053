#pragma once
/// Ego plans on the bundled scenarios (data/commonroad) for tests and benchmarks that run
/// every scenario: the centre-line planner's trajectory at a given speed, or, for planning
/// problems whose goal has no lanelet (the planner needs one), a straight drive along the
/// initial heading at that speed.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic::testing {

inline EgoTrajectory planOrStraight(const Scenario& s, const PlanningProblem& problem, int steps, int horizon,
                                    double speed) {
  CenterLinePlannerOptions planner;
  planner.speed = speed;
  try {
    return planCenterLineTrajectory(s, problem, steps, horizon, planner);
  } catch (const Error&) {
    std::vector<TrajectorySample> samples;
    const Point e(std::cos(problem.initial.orientation), std::sin(problem.initial.orientation));
    for (int i = 0; i <= steps + horizon; ++i) {
      samples.push_back({(problem.initial.time_step + i) * s.dt, problem.initial.position + speed * (i * s.dt) * e,
                         problem.initial.orientation, speed});
    }
    return EgoTrajectory(samples);
  }
}

/// Every bundled scenario file, sorted.
inline std::vector<std::string> bundledScenarios(const std::string& source_dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_dir + "/data/commonroad"))
    if (entry.path().extension() == ".xml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace safeset::traffic::testing
