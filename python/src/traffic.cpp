// safeset.traffic: the `safeset traffic` job (Chapter 6, jobs/traffic_job.hpp) from Python. The
// keyword arguments are the CLI's options with '_' for '-'; they are checked as the CLI checks
// them, with the keyword in the message. The ego trajectory is None (the centre-line planner),
// a CSV path (as --trajectory) or an array with one sample t, x, y, theta[, v] per row.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/traffic_result.hpp"
#include "safeset/jobs/traffic_job.hpp"

namespace safeset::python {
namespace {

/// "M1,M2" or ["M1", "M2"] -> the CLI's comma-separated list.
std::string modelList(const py::object& models, const char* name) {
  if (py::isinstance<py::str>(models)) return models.cast<std::string>();
  std::string list;
  for (const py::handle item : models) {
    if (!py::isinstance<py::str>(item)) throw py::type_error(std::string(name) + ": expected 'M1,M2' or a list of names");
    if (!list.empty()) list += ',';
    list += item.cast<std::string>();
  }
  return list;
}

/// "P,H,V" or (P, H, V) -> the CLI's text form.
std::string boundsText(const py::handle& bounds, const std::string& name) {
  if (py::isinstance<py::str>(bounds)) return bounds.cast<std::string>();
  std::vector<double> values;
  try {
    values = bounds.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw py::type_error(name + ": expected 'P,H,V' or three numbers (m, rad, m/s)");
  }
  require(values.size() == 3, name + ": expected three bounds P, H, V (m, rad, m/s), got " + std::to_string(values.size()));
  std::string text;
  for (const double v : values) {
    if (!text.empty()) text += ',';
    text += py::str(py::float_(v)).cast<std::string>();
  }
  return text;
}

traffic::EgoTrajectory trajectoryFromArray(const py::object& array) {
  Matrix rows;
  try {
    rows = array.cast<Matrix>();
  } catch (const py::cast_error&) {
    throw py::type_error("trajectory: expected None, a CSV path or an array with rows t, x, y, theta[, v]");
  }
  require(rows.cols() == 4 || rows.cols() == 5,
          "trajectory: expected 4 or 5 columns (t, x, y, theta[, v]), got " + std::to_string(rows.cols()));
  std::vector<traffic::TrajectorySample> samples(static_cast<std::size_t>(rows.rows()));
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    traffic::TrajectorySample& s = samples[static_cast<std::size_t>(i)];
    s.t = rows(i, 0);
    s.position = traffic::Point(rows(i, 1), rows(i, 2));
    s.theta = rows(i, 3);
    s.v = rows.cols() == 5 ? rows(i, 4) : 0.0;
  }
  return traffic::EgoTrajectory(std::move(samples));
}

void requireRange(double value, double low, double high, const std::string& name) {
  require(std::isfinite(value) && value >= low && value <= high,
          name + ": " + py::str(py::float_(value)).cast<std::string>() + " is not in [" +
              py::str(py::float_(low)).cast<std::string>() + ", " + py::str(py::float_(high)).cast<std::string>() + "]");
}

void requirePositive(double value, const std::string& name) {
  require(std::isfinite(value) && value > 0.0, name + ": must be a positive number");
}

py::object runTraffic(const py::object& scenario, const py::object& trajectory, int steps, int horizon,
                      const std::string& algorithm, std::optional<double> deadline_ms, const py::object& models,
                      const py::object& traditional_models, bool refine, bool parallel, const py::object& measurement_error,
                      const py::object& participant_errors, bool broad_phase, std::optional<int> planning_problem,
                      double ego_length, double ego_width, double tracking_margin, double lane_change_s,
                      std::optional<double> ego_speed, const std::string& figure_data) {
  if (!isPathLike(scenario)) throw py::type_error("scenario: expected the path of a CommonRoad XML file");
  TrafficJobOptions options;
  options.scenario_path = fsPath(scenario);
  if (isPathLike(trajectory)) {
    options.trajectory_path = fsPath(trajectory);
  } else if (!trajectory.is_none()) {
    options.trajectory = trajectoryFromArray(trajectory);
  }
  require(steps >= 1 && steps <= kMaxTrafficSteps, "steps: " + std::to_string(steps) + " is not in [1, " +
                                                       std::to_string(kMaxTrafficSteps) + "]");
  require(horizon >= 1 && horizon <= kMaxTrafficHorizon, "horizon: " + std::to_string(horizon) + " is not in [1, " +
                                                             std::to_string(kMaxTrafficHorizon) + "]");
  options.steps = steps;
  options.horizon = horizon;
  options.algorithm = parseTrafficAlgorithm(algorithm);
  if (deadline_ms) {
    requireRange(*deadline_ms, 0.0, 1e9, "deadline_ms");
    options.deadline_ms = *deadline_ms;
  }
  if (!models.is_none()) options.anytime_models = parseModelList(modelList(models, "models"), "models");
  if (!traditional_models.is_none()) {
    options.traditional_models = parseModelList(modelList(traditional_models, "traditional_models"), "traditional_models");
  }
  options.refine = refine;
  options.parallel = parallel;
  options.broad_phase = broad_phase;
  if (!(py::isinstance<py::str>(measurement_error) && measurement_error.cast<std::string>() == "auto")) {
    options.measurement_error =
        parseMeasurementError(boundsText(measurement_error, "measurement_error"), "measurement_error");
  }
  if (!participant_errors.is_none()) {
    if (!py::isinstance<py::dict>(participant_errors)) {
      throw py::type_error("participant_errors: expected a dict {participant id: (P, H, V)}");
    }
    for (const auto& item : participant_errors.cast<py::dict>()) {
      const int id = item.first.cast<int>();
      const std::string name = "participant_errors[" + std::to_string(id) + "]";
      const auto parsed = parseParticipantError(std::to_string(id) + ":" + boundsText(item.second, name), name);
      options.participant_measurement_errors.emplace(parsed.first, parsed.second);
    }
  }
  if (planning_problem) options.planning_problem_id = *planning_problem;
  requirePositive(ego_length, "ego_length");
  requirePositive(ego_width, "ego_width");
  require(std::isfinite(tracking_margin) && tracking_margin >= 0.0, "tracking_margin: must be a number >= 0");
  requirePositive(lane_change_s, "lane_change_s");
  options.ego.length = ego_length;
  options.ego.width = ego_width;
  options.ego.tracking_margin = tracking_margin;
  options.planner.lane_change_duration = lane_change_s;
  if (ego_speed) {
    requirePositive(*ego_speed, "ego_speed");
    options.planner.speed = *ego_speed;
  }
  options.figure_data = parseTrafficFigureData(figure_data);
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    j = trafficResultToJson(options, runTrafficJob(options));
  }
  return fromJson(j);
}

}  // namespace

void bindTraffic(py::module_& m) {
  const TrafficJobOptions defaults;
  m.def("traffic", &runTraffic, py::arg("scenario"), py::arg("trajectory") = py::none(), py::kw_only(),
        py::arg("steps") = defaults.steps, py::arg("horizon") = defaults.horizon, py::arg("algorithm") = "anytime",
        py::arg("deadline_ms") = py::none(), py::arg("models") = py::none(),
        py::arg("traditional_models") = py::none(), py::arg("refine") = defaults.refine,
        py::arg("parallel") = defaults.parallel, py::arg("measurement_error") = "auto",
        py::arg("participant_errors") = py::none(), py::arg("broad_phase") = defaults.broad_phase,
        py::arg("planning_problem") = py::none(), py::arg("ego_length") = defaults.ego.length,
        py::arg("ego_width") = defaults.ego.width, py::arg("tracking_margin") = defaults.ego.tracking_margin,
        py::arg("lane_change_s") = defaults.planner.lane_change_duration, py::arg("ego_speed") = py::none(),
        py::arg("figure_data") = "none",
        "Verifies the ego trajectory of a CommonRoad scenario with Alg. 6.1/6.2 (`safeset traffic`); returns the "
        "result dict (docs/results.md#traffic). trajectory: None (plan along the lanelet centre lines), a CSV path, "
        "or an array with rows t, x, y, theta[, v]. The keywords are the CLI's options ('_' for '-'; refine=False "
        "is --no-refine, broad_phase=False --no-broad-phase); models: 'M1,M2,M3' or a list; measurement_error: "
        "'auto', 'P,H,V' or three numbers; participant_errors: {id: (P, H, V)}; figure_data: 'none' or 'all'. "
        "Errors are the CLI's (InvalidInputError for a malformed scenario or option, IoError for a missing file).");
}

}  // namespace safeset::python
