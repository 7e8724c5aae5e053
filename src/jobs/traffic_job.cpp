#include "safeset/jobs/traffic_job.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/version.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/lane.hpp"

namespace safeset {

namespace {

using nlohmann::json;
using traffic::OccupancyModelKind;

traffic::ScenarioVerificationOptions verificationOptions(const TrafficJobOptions& options, const TrafficJobResult& result,
                                                          traffic::VerificationAlgorithm algorithm) {
  traffic::ScenarioVerificationOptions v;
  v.algorithm = algorithm;
  v.first_time_step = result.problem->initial.time_step;
  v.steps = options.steps;
  v.horizon = options.horizon;
  v.models = trafficModels(
      algorithm == traffic::VerificationAlgorithm::Anytime ? options.anytime_models : options.traditional_models,
      algorithm);
  v.constraints = options.constraints;
  v.ego = options.ego;
  if (options.deadline_ms) {
    v.budget = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double, std::milli>(*options.deadline_ms));
  }
  v.refine = options.refine;
  v.parallel = options.parallel;
  v.broad_phase = options.broad_phase;
  return v;
}

}  // namespace

std::vector<OccupancyModelKind> parseModelList(const std::string& list, const std::string& option) {
  std::vector<OccupancyModelKind> models;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    OccupancyModelKind kind{};
    if (name == "M1") {
      kind = OccupancyModelKind::InfiniteAcceleration;
    } else if (name == "M2") {
      kind = OccupancyModelKind::AccelerationBased;
    } else if (name == "M3") {
      kind = OccupancyModelKind::LaneFollowing;
    } else {
      throw Error(ErrorCode::InvalidInput, option + ": '" + name + "' is not one of M1, M2, M3 (list: '" + list + "')");
    }
    require(std::find(models.begin(), models.end(), kind) == models.end(),
            option + ": '" + name + "' is listed twice (list: '" + list + "')");
    models.push_back(kind);
  }
  require(!models.empty(), option + ": the list is empty");
  return models;
}

TrafficJobResult runTrafficJob(const TrafficJobOptions& options) {
  require(options.steps >= 1 && options.steps <= kMaxTrafficSteps,
          "--steps: must be in [1, " + std::to_string(kMaxTrafficSteps) + "]");
  require(options.horizon >= 1 && options.horizon <= kMaxTrafficHorizon,
          "--horizon: must be in [1, " + std::to_string(kMaxTrafficHorizon) + "]");
  require(!options.deadline_ms || (std::isfinite(*options.deadline_ms) && *options.deadline_ms >= 0.0 &&
                                   *options.deadline_ms <= 1e9),
          "--deadline-ms: must be a finite number >= 0");
  const Stopwatch start;
  TrafficJobResult result;
  result.ego = options.ego;
  result.scenario = traffic::readCommonRoad(options.scenario_path);
  require(!result.scenario.planning_problems.empty(), options.scenario_path + ": the scenario has no planning problem");
  if (options.planning_problem_id < 0) {
    result.problem = &result.scenario.planning_problems.front();
  } else {
    for (const traffic::PlanningProblem& p : result.scenario.planning_problems) {
      if (p.id == options.planning_problem_id) result.problem = &p;
    }
    require(result.problem != nullptr, "--planning-problem: " + options.scenario_path + " has no planning problem " +
                                           std::to_string(options.planning_problem_id));
  }
  result.read_seconds = start.seconds();

  const Stopwatch plan_start;
  if (options.trajectory_path.empty()) {
    result.route = traffic::planLaneletRoute(result.scenario, *result.problem, options.planner);
    result.trajectory =
        traffic::planCenterLineTrajectory(result.scenario, *result.problem, options.steps, options.horizon, options.planner);
  } else {
    result.trajectory = traffic::readTrajectoryCsv(options.trajectory_path);
  }
  result.plan_seconds = plan_start.seconds();

  if (options.algorithm != TrafficAlgorithm::Anytime) {
    result.traditional = traffic::verifyScenario(
        result.scenario, *result.trajectory,
        verificationOptions(options, result, traffic::VerificationAlgorithm::Traditional));
  }
  if (options.algorithm != TrafficAlgorithm::Traditional) {
    result.anytime = traffic::verifyScenario(result.scenario, *result.trajectory,
                                             verificationOptions(options, result, traffic::VerificationAlgorithm::Anytime));
  }
  result.total_seconds = start.seconds();
  return result;
}

}  // namespace safeset
