#include "safeset/jobs/reach_job.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/reach/lqr.hpp"

namespace safeset {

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

ReachJobResult computeReachJob(const ProblemSpec& spec, const ReachJobOptions& options) {
  const Stopwatch start;
  require(options.steps >= 1 && options.steps <= kMaxReachSteps,
          "steps: must be between 1 and " + std::to_string(kMaxReachSteps) + ", got " + std::to_string(options.steps));
  require(options.max_generators >= 0, "max-generators: must be >= 0");
  require(options.max_generators == 0 || options.max_generators >= spec.system.nx(),
          "max-generators: must be 0 or at least n_x = " + std::to_string(spec.system.nx()));
  if (!spec.initial_set) {
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "initial_set: missing required field (needed by reach)"));
  }

  ReachJobResult result;
  result.initial_set = *spec.initial_set;
  Stopwatch t;
  try {
    result.model = discretize(spec.system, spec.disturbance, options.discretization);
  } catch (const Error& e) {
    throw Error(e.code(), sourcePrefixed(spec, e.what()));  // its messages name the spec field
  }
  result.discretize_seconds = t.seconds();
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

  t.restart();
  result.K = resolveFeedback(spec, result.model);
  result.K_from_lqr = !spec.feedback.K.has_value();
  result.closed_loop_spectral_radius = spectralRadius(result.model.A_D + result.model.B_D * result.K);
  result.feedback_seconds = t.seconds();

  t.restart();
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
    throw Error(e.code(), sourcePrefixed(spec, std::string("reach: ") + e.what() + hint));
  }
  result.reach_seconds = t.seconds();
  const auto n_sets = static_cast<std::size_t>(options.steps);
  if (result.sets.time_point.size() != n_sets + 1 || result.sets.time_interval.size() != n_sets) {
    throw Error(ErrorCode::Internal, "reach: reachClosedLoop returned a sequence of the wrong length");
  }
  result.total_seconds = start.seconds();
  return result;
}

nlohmann::json runReachJob(const ProblemSpec& spec, const ReachJobOptions& options) {
  const Stopwatch start;
  const ReachJobResult result = computeReachJob(spec, options);
  nlohmann::json j = reachResultToJson(spec, result);
  j["timing"]["total_s"] = start.seconds();
  return j;
}

}  // namespace safeset
