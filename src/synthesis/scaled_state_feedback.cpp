#include "safeset/synthesis/scaled_state_feedback.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "certify_retry.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/sets/containment.hpp"
#include "reach_margins.hpp"

namespace safeset {
namespace {

void validate(const SafeSetProblem& problem, const SafeSetResult& small, const ScaledStateFeedbackOptions& options) {
  const SampledModel& model = problem.model;
  const SafeSetController& ctl = small.controller;
  requireProblemShape(problem, "alg3.3", false, true);  // K: the small set's controller.K, below
  require(small.safe_set.dim() == model.nx(), "alg3.3: the small safe set has dimension " +
                                                  std::to_string(small.safe_set.dim()) + ", expected n_x = " +
                                                  std::to_string(model.nx()));
  require(small.safe_set.numGenerators() > 0, "alg3.3: the small safe set has no generators");
  require(ctl.kind == ControllerKind::StateFeedback && ctl.correction.empty() &&
              ctl.after == AfterSequence::StateFeedback && small.return_step >= 1,
          "alg3.3: the small safe set must be an alg3.1 result (u = K x without corrections, return_step = "
          "k_Kx >= 1)");
  require(ctl.K.rows() == model.nu() && ctl.K.cols() == model.nx(),
          "alg3.3: controller.K of the small safe set must be " + std::to_string(model.nu()) + "x" +
              std::to_string(model.nx()));
  requireFinite(ctl.K, "alg3.3: controller.K");
  require(std::isfinite(options.epsilon) && options.epsilon > 0.0, "alg3.3: epsilon must be finite and > 0");
  require(options.max_disturbance_generators == 0 || options.max_disturbance_generators >= model.nx(),
          "alg3.3: max_disturbance_generators must be 0 or >= n_x");
}

/// (3.14b,c) for <c, α G> as affine functions of α. The time-interval set of the homogeneous
/// part of <c, α G> is that of {c} ⊕ α times that of <0, G> (Prop. 3.4/3.5 hold with equality
/// because <0, G> has a zero centre, and (2.12), (2.13) are positively homogeneous in a
/// zero-centred set), so the (2.14) slack of row i at step k is base(i, k) - α spread(i, k).
struct ScaledConditions {
  std::vector<Vector> base;    ///< slack of {c}'s part ⊕ the disturbance part
  std::vector<Vector> spread;  ///< |H G_k| 1 of <0, G>'s part

  [[nodiscard]] bool satisfied(double alpha) const {
    for (size_t k = 0; k < base.size(); ++k)
      if (((base[k] - alpha * spread[k]).array() < 0.0).any()) return false;
    return true;
  }
};

ScaledConditions scaledConditions(const SafeSetProblem& problem, const SafeSetResult& small,
                                  const ScaledStateFeedbackOptions& options) {
  const SampledModel& model = problem.model;
  const Matrix& K = small.controller.K;
  const int steps = small.return_step;
  const HPolytope state_input = detail::stateInputPolytope(problem.state_constraints, problem.input_constraints);
  DisturbanceReachOptions dist_options;
  dist_options.max_generators = options.max_disturbance_generators;
  dist_options.estimation_error = problem.estimation_error;

  // The disturbance part (computed once, step by step as disturbanceReach does), the part of
  // the centre and the part of the generators.
  const Zonotope& S = small.safe_set;
  Zonotope disturbance = disturbanceStart(model, K, dist_options);
  Zonotope center_part = augmentWithFeedback(Zonotope::point(S.center()), K);
  Zonotope generator_part = augmentWithFeedback(Zonotope(Vector::Zero(S.dim()), S.generators()), K);
  ScaledConditions conditions;
  for (int k = 0; k < steps; ++k) {
    conditions.base.push_back(state_input.h() -
                              detail::intervalRowSupport(model, state_input, center_part, false) -
                              detail::intervalRowSupport(model, state_input, disturbance, true));
    conditions.spread.push_back(detail::intervalRowSupport(model, state_input, generator_part, false));
    disturbance = nextClosedLoopTimePoint(model, K, disturbance, true, dist_options);
    center_part = nextClosedLoopTimePoint(model, K, center_part, false);
    generator_part = nextClosedLoopTimePoint(model, K, generator_part, false);
  }
  return conditions;
}

}  // namespace

SafeSetResult scaledStateFeedback(const SafeSetProblem& problem, const SafeSetResult& small,
                           const ScaledStateFeedbackOptions& options) {
  const Stopwatch start;
  validate(problem, small, options);
  const HPolytope& X = problem.state_constraints;
  const Zonotope& S = small.safe_set;

  // Line 1: max{α : <c, α G> ⊆ X} by (2.14): H c + α |H G| 1 <= h row by row.
  const Vector center_slack = X.h() - X.H() * S.center();
  const Vector spread = (X.H() * S.generators()).cwiseAbs().rowwise().sum();
  require((center_slack.array() >= 0.0).all(), "alg3.3: the centre of the small safe set is not in X");
  double alpha_upper = kInf;
  for (Index i = 0; i < spread.size(); ++i)
    if (spread(i) > 0.0) alpha_upper = std::min(alpha_upper, center_slack(i) / spread(i));
  require(std::isfinite(alpha_upper), "alg3.3: X is unbounded along the generators of the small safe set");
  require(alpha_upper >= 1.0, "alg3.3: the small safe set is not contained in X (max scaling " +
                                  std::to_string(alpha_upper) + " < 1)");

  const ScaledConditions conditions = scaledConditions(problem, small, options);
  const double model_seconds = start.seconds();
  // Lines 2-8: binary search; the lower end always satisfies (3.14b,c).
  double lower = 1.0;
  double upper = alpha_upper;
  int bisections = 0;
  while (options.epsilon < 0.5 * (upper - lower)) {
    const double mid = 0.5 * (lower + upper);
    if (conditions.satisfied(mid)) {
      lower = mid;
    } else {
      upper = mid;
    }
    ++bisections;
    std::ostringstream s;
    s << "alg3.3: I = [" << lower << ", " << upper << "]";
    reportProgress(options.progress, s.str());
  }

  SafeSetResult result = small;  // controller, disturbance set and k_Kx as `small`
  result.method = "alg3.3";
  result.safe_set = Zonotope(S.center(), lower * S.generators());  // line 9
  result.scaling = lower;
  result.cost = lower;
  result.values.clear();
  result.series.clear();
  result.values["alpha_upper"] = alpha_upper;
  result.values["bisections"] = bisections;
  result.values["k_Kx"] = small.return_step;
  if (small.values.count("order") > 0) result.values["order"] = small.values.at("order");
  result.solver = {};
  result.timing = {};
  result.timing.model_seconds = model_seconds;
  detail::certifyTimed(problem, result, nullptr, options.certify);
  result.timing.total_seconds = start.seconds();
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, "alg3.3: the certificate of the scaled safe set failed: " +
                                             result.certificate.summary);
  return result;
}

}  // namespace safeset
