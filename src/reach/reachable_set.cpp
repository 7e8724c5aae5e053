#include "safeset/reach/reachable_set.hpp"

#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

void requireAugmented(const SampledModel& model, const Zonotope& z, const char* what) {
  require(z.dim() == model.naug(), std::string(what) + ": augmented set has dimension " +
                                       std::to_string(z.dim()) + ", expected n_x + n_u = " +
                                       std::to_string(model.naug()));
}

void requireGain(const SampledModel& model, const Matrix& K, const char* what) {
  require(K.rows() == model.nu() && K.cols() == model.nx(),
          std::string(what) + ": K must be " + std::to_string(model.nu()) + "x" +
              std::to_string(model.nx()) + ", got " + std::to_string(K.rows()) + "x" +
              std::to_string(K.cols()));
  requireFinite(K, std::string(what) + ": K");
}

/// [{0}; −K E] for the estimation error E of output feedback (DisturbanceReachOptions).
Zonotope inputError(const SampledModel& model, const Matrix& K, const DisturbanceReachOptions& options) {
  return Zonotope::origin(model.nx()).cartesianProduct(Matrix(-K) * options.estimation_error);
}

/// Π_x e^{Ã dt} Z~ (⊕ Π_x W~ if with_disturbance), re-augmented with the new input u = K x:
/// one step of (3.5b) followed by (3.5a) with zero correction.
Zonotope stepUnchecked(const SampledModel& model, const Matrix& K, const Zonotope& augmented,
                       bool with_disturbance, const DisturbanceReachOptions& options) {
  const Index nx = model.nx();
  const Matrix step = model.exp_A_aug.topRows(nx);  // Π_x e^{Ã dt} = [A_D, B_D]
  Zonotope state = step * augmented;
  if (with_disturbance) {
    state = state + model.W_D();
    if (options.max_generators > 0 && state.numGenerators() > options.max_generators)
      state = reduce(state, static_cast<double>(options.max_generators) / static_cast<double>(nx),
                     options.reduction);
  }
  Zonotope next = augmentWithFeedback(state, K);
  if (with_disturbance && options.estimation_error.dim() > 0) next = next + inputError(model, K, options);
  return next;
}

void requireEstimationError(const SampledModel& model, const DisturbanceReachOptions& options, const char* what) {
  require(options.estimation_error.dim() == 0 || options.estimation_error.dim() == model.nx(),
          std::string(what) + ": the estimation error set has dimension " +
              std::to_string(options.estimation_error.dim()) + ", expected 0 or n_x = " + std::to_string(model.nx()));
}

}  // namespace

Zonotope disturbanceStart(const SampledModel& model, const Matrix& K, const DisturbanceReachOptions& options) {
  requireGain(model, K, "disturbanceStart");
  requireEstimationError(model, options, "disturbanceStart");
  const Zonotope origin = Zonotope::origin(model.naug());
  if (options.estimation_error.dim() == 0) return origin;
  if (options.initial_set_of == InitialSetOf::Estimates)
    return options.estimation_error.cartesianProduct(Zonotope::origin(model.nu()));  // (4.6a)
  return origin + inputError(model, K, options);
}

Zonotope reachTimePoint(const SampledModel& model, const Zonotope& augmented_initial) {
  requireAugmented(model, augmented_initial, "reachTimePoint");
  return model.exp_A_aug * augmented_initial + model.W_aug;  // (2.22a)
}

Zonotope reachTimeIntervalHomogeneous(const SampledModel& model, const Zonotope& augmented_initial) {
  requireAugmented(model, augmented_initial, "reachTimeInterval");
  if (!model.continuous()) return augmented_initial;
  // (2.22b) without W~: conv_over (2.12) of both ends plus the curvature term F ⊗ Z~0 (2.13).
  return convexHullOver(augmented_initial, model.exp_A_aug * augmented_initial) +
         multiplyOver(model.F, augmented_initial);
}

Zonotope reachTimeInterval(const SampledModel& model, const Zonotope& augmented_initial) {
  if (!model.continuous()) {
    requireAugmented(model, augmented_initial, "reachTimeInterval");
    return augmented_initial;
  }
  return reachTimeIntervalHomogeneous(model, augmented_initial) + model.W_aug;  // (2.22b)
}

Zonotope augmentWithFeedback(const Zonotope& state_set, const Matrix& K) {
  require(K.cols() == state_set.dim(), "augmentWithFeedback: K has " + std::to_string(K.cols()) +
                                           " columns, the state set dimension " +
                                           std::to_string(state_set.dim()));
  requireFinite(K, "augmentWithFeedback: K");
  return state_set.stack(K * state_set);  // (3.5a), Z_u = {0}
}

Zonotope nextClosedLoopTimePoint(const SampledModel& model, const Matrix& K, const Zonotope& augmented,
                                 bool with_disturbance, const DisturbanceReachOptions& options) {
  requireGain(model, K, "nextClosedLoopTimePoint");
  requireAugmented(model, augmented, "nextClosedLoopTimePoint");
  require(options.max_generators == 0 || options.max_generators >= model.nx(),
          "nextClosedLoopTimePoint: options.max_generators must be 0 or >= n_x");
  requireEstimationError(model, options, "nextClosedLoopTimePoint");
  return stepUnchecked(model, K, augmented, with_disturbance, options);
}

ReachSequence disturbanceReach(const SampledModel& model, const Matrix& K, int steps,
                               const DisturbanceReachOptions& options) {
  requireGain(model, K, "disturbanceReach");
  require(steps >= 0, "disturbanceReach: steps must be >= 0");
  require(options.max_generators == 0 || options.max_generators >= model.nx(),
          "disturbanceReach: options.max_generators must be 0 or >= n_x");
  requireEstimationError(model, options, "disturbanceReach");
  ReachSequence seq;
  seq.time_point.reserve(static_cast<size_t>(steps) + 1);
  seq.time_interval.reserve(static_cast<size_t>(steps));
  seq.time_point.push_back(disturbanceStart(model, K, options));
  for (int k = 0; k < steps; ++k) {
    const Zonotope& current = seq.time_point.back();
    // Exactly zero columns (e.g. conv_over's centre difference at k = 0) carry no set.
    seq.time_interval.push_back(reachTimeInterval(model, current).withoutZeroGenerators());
    seq.time_point.push_back(stepUnchecked(model, K, current, true, options));
  }
  return seq;
}

ReachSequence reachClosedLoop(const SampledModel& model, const Matrix& K, const Zonotope& initial_state,
                              int steps, const DisturbanceReachOptions& options) {
  requireGain(model, K, "reachClosedLoop");
  require(initial_state.dim() == model.nx(),
          "reachClosedLoop: initial state set has dimension " + std::to_string(initial_state.dim()) +
              ", expected n_x = " + std::to_string(model.nx()));
  const ReachSequence disturbance = disturbanceReach(model, K, steps, options);

  // Theorem 3.6: homogeneous part (model with W = {0}) ⊕ disturbance part.
  ReachSequence seq;
  seq.time_point.reserve(static_cast<size_t>(steps) + 1);
  seq.time_interval.reserve(static_cast<size_t>(steps));
  Zonotope homogeneous = augmentWithFeedback(initial_state, K);
  for (int k = 0; k <= steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    seq.time_point.push_back(homogeneous + disturbance.time_point[kk]);
    if (k == steps) break;
    // Prop. 3.4/3.5: conv_over and F ⊗ are applied to each part separately; W~ is already in
    // the disturbance part's interval set.
    seq.time_interval.push_back(reachTimeIntervalHomogeneous(model, homogeneous) +
                                disturbance.time_interval[kk]);
    homogeneous = stepUnchecked(model, K, homogeneous, false, options);
  }
  return seq;
}

}  // namespace safeset
