// The reach result file: writing (with the exact (2.14) constraint check of every set) and reading.
#include "safeset/formats/reach_result.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>

#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/version.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {

namespace {

/// Exact (2.14) check of every set against one constraint polytope.
struct ConstraintCheck {
  double min_margin = kInf;
  std::string worst_set;
  void add(const HPolytope& outer, const Zonotope& set, const std::string& label) {
    const double margin = containmentMargin(outer, set);
    if (margin < min_margin) {
      min_margin = margin;
      worst_set = label;
    }
  }
  [[nodiscard]] nlohmann::json toJson() const {
    return {{"satisfied", min_margin >= 0.0},
            {"min_margin", std::isfinite(min_margin) ? nlohmann::json(min_margin) : nlohmann::json(nullptr)},
            {"worst_set", worst_set}};
  }
};

std::string indexed(const char* name, std::size_t k) { return std::string(name) + "[" + std::to_string(k) + "]"; }


}  // namespace

nlohmann::json reachResultToJson(const ProblemSpec& spec, const ReachJobResult& result) {
  const SampledModel& model = result.model;
  const Index nx = model.nx(), nu = model.nu();
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "reach";
  j["spec"] = spec.source;
  if (spec.name) j["name"] = *spec.name;
  j["steps"] = result.sets.time_interval.size();
  j["system"] = {{"time", model.continuous() ? "continuous" : "discrete"},
                 {"dt", model.system.dt},
                 {"A_D", matrixToJson(model.A_D)},
                 {"B_D", matrixToJson(model.B_D)}};
  j["taylor_order"] = model.taylor_order;
  j["remainder_norm"] = model.remainder_norm;
  j["disturbance_set_dt"] = zonotopeToJson(model.W_D());
  j["disturbance_set_dt_definition"] = "W_D = Pi_x W~ (2.28)";
  j["K"] = matrixToJson(result.K);
  j["feedback"] = result.K_from_lqr ? "lqr" : "given";
  j["closed_loop_spectral_radius"] = result.closed_loop_spectral_radius;
  j["initial_set"] = zonotopeToJson(result.initial_set);

  std::optional<ConstraintCheck> state_check, input_check;
  if (spec.state_constraints) state_check.emplace();
  if (spec.input_constraints) input_check.emplace();

  nlohmann::json time_point = nlohmann::json::array();
  nlohmann::json input = nlohmann::json::array();
  const auto& points = result.sets.time_point;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Zonotope x = points[k].project(0, nx);
    if (state_check) state_check->add(*spec.state_constraints, x, indexed("time_point", k));
    time_point.push_back(zonotopeToJson(x));
    if (k + 1 < points.size()) {
      const Zonotope u = points[k].project(nx, nu);
      if (input_check) input_check->add(*spec.input_constraints, u, indexed("input", k));
      input.push_back(zonotopeToJson(u));
    }
  }
  nlohmann::json time_interval = nlohmann::json::array();
  const auto& intervals = result.sets.time_interval;
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const Zonotope x = intervals[k].project(0, nx);
    if (state_check) state_check->add(*spec.state_constraints, x, indexed("time_interval", k));
    time_interval.push_back(zonotopeToJson(x));
  }
  j["time_point"] = std::move(time_point);
  j["time_interval"] = std::move(time_interval);
  j["input"] = std::move(input);

  nlohmann::json constraints = nlohmann::json::object();
  if (state_check) constraints["state"] = state_check->toJson();
  if (input_check) constraints["input"] = input_check->toJson();
  j["constraints"] = std::move(constraints);

  if (spec.state_names || spec.input_names) {
    nlohmann::json names = nlohmann::json::object();
    if (spec.state_names) names["states"] = *spec.state_names;
    if (spec.input_names) names["inputs"] = *spec.input_names;
    j["names"] = std::move(names);
  }
  j["timing"] = {{"discretize_s", result.discretize_seconds},
                 {"feedback_s", result.feedback_seconds},
                 {"reach_s", result.reach_seconds},
                 {"total_s", result.total_seconds}};
  return j;
}

ReachResultSets reachResultFromJson(const nlohmann::json& j, const std::string& source) {
  const std::string p = source.empty() ? std::string() : source + ": ";
  if (!j.is_object()) throw Error(ErrorCode::InvalidInput, p + "expected a JSON object (a reach result)");
  auto field = [&](const char* key) -> const nlohmann::json& {
    const auto it = j.find(key);
    if (it == j.end()) throw Error(ErrorCode::InvalidInput, p + key + ": missing field");
    return *it;
  };
  ReachResultSets out;
  const nlohmann::json& system = field("system");
  if (!system.is_object()) throw Error(ErrorCode::InvalidInput, p + "system: expected an object");
  const auto time = system.find("time");
  const std::string time_name = time != system.end() && time->is_string() ? time->get<std::string>() : std::string();
  if (time_name != "continuous" && time_name != "discrete") {
    throw Error(ErrorCode::InvalidInput, p + "system.time: expected \"continuous\" or \"discrete\"");
  }
  out.time = time_name == "continuous" ? TimeDomain::Continuous : TimeDomain::Discrete;
  const auto dt = system.find("dt");
  if (dt == system.end() || !dt->is_number() || !std::isfinite(dt->get<double>()) || dt->get<double>() <= 0.0) {
    throw Error(ErrorCode::InvalidInput, p + "system.dt: expected a positive number");
  }
  out.dt = dt->get<double>();
  out.initial_set = zonotopeFromJson(field("initial_set"), p + "initial_set");
  const Index nx = out.initial_set.dim();
  out.K = matrixFromJson(field("K"), p + "K", -1, nx);
  auto readList = [&](const char* key, std::vector<Zonotope>& sets) {
    const nlohmann::json& list = field(key);
    if (!list.is_array()) throw Error(ErrorCode::InvalidInput, p + key + ": expected a list of zonotopes");
    for (std::size_t k = 0; k < list.size(); ++k) sets.push_back(zonotopeFromJson(list[k], p + indexed(key, k), nx));
  };
  readList("time_point", out.time_point);
  readList("time_interval", out.time_interval);
  if (out.time_point.size() < 2 || out.time_interval.size() + 1 != out.time_point.size()) {
    throw Error(ErrorCode::InvalidInput, p + "time_interval: expected one set fewer than time_point (N and N + 1), got " +
                                             std::to_string(out.time_interval.size()) + " and " +
                                             std::to_string(out.time_point.size()));
  }
  return out;
}

}  // namespace safeset
