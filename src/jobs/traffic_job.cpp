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
  v.measurement_error = result.measurement_error;
  v.participant_measurement_errors = options.participant_measurement_errors;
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

traffic::MeasurementError parseMeasurementError(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    require(used > 0 && used == item.size(), option + ": '" + item + "' is not a number (expected P,H,V in m, rad, m/s)");
    values.push_back(v);
  }
  require(values.size() == 3, option + ": expected three bounds P,H,V (m, rad, m/s), got '" + text + "'");
  const traffic::MeasurementError e{values[0], values[1], values[2]};
  traffic::requireValidMeasurementError(e, option);
  return e;
}

std::pair<int, traffic::MeasurementError> parseParticipantError(const std::string& text, const std::string& option) {
  const std::size_t colon = text.find(':');
  require(colon != std::string::npos && colon > 0, option + ": expected ID:P,H,V, got '" + text + "'");
  std::size_t used = 0;
  int id = 0;
  try {
    id = std::stoi(text.substr(0, colon), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  require(used == colon, option + ": '" + text.substr(0, colon) + "' is not a participant id");
  return {id, parseMeasurementError(text.substr(colon + 1), option + " " + std::to_string(id))};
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
  if (options.trajectory) {
    result.trajectory = options.trajectory;
  } else if (options.trajectory_path.empty()) {
    result.route = traffic::planLaneletRoute(result.scenario, *result.problem, options.planner);
    result.trajectory =
        traffic::planCenterLineTrajectory(result.scenario, *result.problem, options.steps, options.horizon, options.planner);
  } else {
    result.trajectory = traffic::readTrajectoryCsv(options.trajectory_path);
  }
  result.plan_seconds = plan_start.seconds();

  if (options.measurement_error) {
    traffic::requireValidMeasurementError(*options.measurement_error, "--measurement-error");
    result.measurement_error = *options.measurement_error;
    result.measurement_error_source = "option";
  } else if (traffic::isRecordedData(result.scenario)) {
    result.measurement_error = traffic::kRecordedMeasurementError;
    result.measurement_error_source = "recorded-data default";
  } else {
    result.measurement_error_source = "exact";
  }
  for (const auto& [id, error] : options.participant_measurement_errors)
    traffic::requireValidMeasurementError(error, "--participant-error " + std::to_string(id));

  if (options.algorithm != TrafficAlgorithm::Anytime) {
    result.traditional = traffic::verifyScenario(
        result.scenario, *result.trajectory,
        verificationOptions(options, result, traffic::VerificationAlgorithm::Traditional));
  }
  if (options.algorithm != TrafficAlgorithm::Traditional) {
    result.anytime = traffic::verifyScenario(result.scenario, *result.trajectory,
                                             verificationOptions(options, result, traffic::VerificationAlgorithm::Anytime));
  }
  // Bounds so large that the plan is unsafe from the start: k = 0 unsafe, but safe with exact states.
  const traffic::ScenarioVerification& first = result.anytime ? *result.anytime : *result.traditional;
  const bool has_error = !result.measurement_error.exact() || !options.participant_measurement_errors.empty();
  if (has_error && !first.steps.empty() && !first.steps.front().safe) {
    TrafficJobOptions exact = options;
    exact.steps = 1;
    traffic::ScenarioVerificationOptions v = verificationOptions(
        exact, result, result.anytime ? traffic::VerificationAlgorithm::Anytime : traffic::VerificationAlgorithm::Traditional);
    v.measurement_error = {};
    v.participant_measurement_errors.clear();
    result.unsafe_from_start_by_measurement_error =
        traffic::verifyScenario(result.scenario, *result.trajectory, v).steps.front().safe;
  }
  result.total_seconds = start.seconds();
  return result;
}

}  // namespace safeset
