#include "safeset/io/reach_job.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/io/json_format.hpp"
#include "safeset/io/version.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string prefixed(const ProblemSpec& spec, const std::string& message) {
  return spec.source.empty() ? message : spec.source + ": " + message;
}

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

double estimateReachSetNumbers(int steps, Index n_aug, Index initial_generators, Index disturbance_generators,
                               Index max_generators) {
  double total = 0.0;
  for (int k = 0; k <= steps; ++k) {
    double disturbance = static_cast<double>(k) * static_cast<double>(disturbance_generators);
    if (max_generators > 0) disturbance = std::min(disturbance, static_cast<double>(max_generators));
    const auto g0 = static_cast<double>(initial_generators);
    total += g0 + disturbance;                                                       // time point k
    if (k < steps) total += 2.0 * g0 + 1.0 + static_cast<double>(n_aug) + 3.0 * disturbance;  // interval k
  }
  return total * static_cast<double>(n_aug);
}

Matrix resolveFeedback(const ProblemSpec& spec, const SampledModel& model) {
  if (spec.feedback.K) return *spec.feedback.K;
  require(spec.feedback.lqr.has_value(), prefixed(spec, "feedback: neither K nor lqr given"));
  if (!isStabilizable(model.A_D, model.B_D)) {
    throw Error(ErrorCode::InvalidInput,
                prefixed(spec, "feedback.lqr: the sampled pair (A_D, B_D) is not stabilizable, so no LQR gain "
                               "exists; give a gain feedback.K instead"));
  }
  try {
    return dlqr(model.A_D, model.B_D, spec.feedback.lqr->Q, spec.feedback.lqr->R);
  } catch (const Error& e) {
    throw Error(e.code(), prefixed(spec, std::string("feedback.lqr: ") + e.what()));
  }
}

ReachJobResult computeReachJob(const ProblemSpec& spec, const ReachJobOptions& options) {
  const auto start = Clock::now();
  require(options.steps >= 1 && options.steps <= kMaxReachSteps,
          "steps: must be between 1 and " + std::to_string(kMaxReachSteps) + ", got " + std::to_string(options.steps));
  require(options.max_generators >= 0, "max-generators: must be >= 0");
  require(options.max_generators == 0 || options.max_generators >= spec.system.nx(),
          "max-generators: must be 0 or at least n_x = " + std::to_string(spec.system.nx()));
  if (!spec.initial_set) {
    throw Error(ErrorCode::InvalidInput, prefixed(spec, "initial_set: missing required field (needed by reach)"));
  }

  ReachJobResult result;
  result.initial_set = *spec.initial_set;
  auto t = Clock::now();
  try {
    result.model = discretize(spec.system, spec.disturbance, options.discretization);
  } catch (const Error& e) {
    throw Error(e.code(), prefixed(spec, e.what()));  // its messages name the spec field
  }
  result.discretize_seconds = secondsSince(t);
  const double numbers =
      estimateReachSetNumbers(options.steps, result.model.naug(), result.initial_set.numGenerators(),
                              result.model.W_aug.numGenerators(), options.max_generators);
  if (numbers > kMaxReachSetNumbers) {
    char estimate[32];
    std::snprintf(estimate, sizeof estimate, "%.1e", numbers);
    throw Error(ErrorCode::InvalidInput,
                "steps: " + std::to_string(options.steps) + " steps would store about " + estimate +
                    " numbers in the reachable sets (limit " + std::to_string(static_cast<long long>(kMaxReachSetNumbers)) +
                    "; W~ has " + std::to_string(result.model.W_aug.numGenerators()) +
                    " generators and exact sets grow by that many per step): use fewer steps or a generator limit "
                    "(--max-generators)");
  }

  t = Clock::now();
  result.K = resolveFeedback(spec, result.model);
  result.K_from_lqr = !spec.feedback.K.has_value();
  result.closed_loop_spectral_radius = spectralRadius(result.model.A_D + result.model.B_D * result.K);
  result.feedback_seconds = secondsSince(t);

  t = Clock::now();
  DisturbanceReachOptions reach_options;
  reach_options.max_generators = options.max_generators;
  try {
    result.sets = reachClosedLoop(result.model, result.K, result.initial_set, options.steps, reach_options);
  } catch (const Error& e) {
    std::string hint;
    if (result.closed_loop_spectral_radius >= 1.0) {
      char radius[32];
      std::snprintf(radius, sizeof radius, "%.4g", result.closed_loop_spectral_radius);
      hint = std::string(" (A_D + B_D K has spectral radius ") + radius +
             ", so the sets grow geometrically; use fewer steps or a stabilizing K)";
    }
    throw Error(e.code(), prefixed(spec, std::string("reach: ") + e.what() + hint));
  }
  result.reach_seconds = secondsSince(t);
  const auto n_sets = static_cast<std::size_t>(options.steps);
  if (result.sets.time_point.size() != n_sets + 1 || result.sets.time_interval.size() != n_sets) {
    throw Error(ErrorCode::Internal, "reach: reachClosedLoop returned a sequence of the wrong length");
  }
  result.total_seconds = secondsSince(start);
  return result;
}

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

nlohmann::json runReachJob(const ProblemSpec& spec, const ReachJobOptions& options) {
  const auto start = Clock::now();
  const ReachJobResult result = computeReachJob(spec, options);
  nlohmann::json j = reachResultToJson(spec, result);
  j["timing"]["total_s"] = secondsSince(start);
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
  if (time == system.end() || !time->is_string() || (*time != "continuous" && *time != "discrete")) {
    throw Error(ErrorCode::InvalidInput, p + "system.time: expected \"continuous\" or \"discrete\"");
  }
  out.time = *time == "continuous" ? TimeDomain::Continuous : TimeDomain::Discrete;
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
