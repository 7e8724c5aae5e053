#include "safeset/synthesis/small_state_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "certify_retry.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "reach_margins.hpp"

namespace safeset {
namespace {

using detail::rowSupport;
using detail::stateInputPolytope;

void validate(const SafeSetProblem& problem, const SmallStateFeedbackOptions& options) {
  const SampledModel& model = problem.model;
  requireProblemShape(problem, "alg3.1", true, true);
  require(problem.state_constraints.contains(Vector::Zero(model.nx())), "alg3.1: 0 must lie in X (Lemma 3.8)");
  require(problem.input_constraints.contains(Vector::Zero(model.nu())), "alg3.1: 0 must lie in U (Lemma 3.8)");
  const double rho = spectralRadius(model.A_D + model.B_D * problem.K);
  require(rho < 1.0, "alg3.1: K is not stabilizing, spectral radius of A_D + B_D K is " + std::to_string(rho));
  require(std::isfinite(options.epsilon) && options.epsilon > 0.0, "alg3.1: epsilon must be finite and > 0");
  require(options.max_steps >= 1, "alg3.1: max_steps must be >= 1");
  require(!options.reduction_methods.empty(), "alg3.1: reduction_methods must not be empty");
  require(options.max_disturbance_generators == 0 || options.max_disturbance_generators >= model.nx(),
          "alg3.1: max_disturbance_generators must be 0 or >= n_x");
}

/// Per step k < k_Kx of the disturbance part R~([t_k, t_{k+1}), {0}, {0}) (time point for DT
/// models): its support in every row of X × U, H c_D + |H G_D| 1, so that (3.14b,c) for a
/// candidate S reduces to the homogeneous part of S (Theorem 3.6, tightenByDisturbance).
struct DisturbanceTightening {
  std::vector<Vector> row_support;
};

/// Interval hull (2.7) of the state part Π_x Z without copying the generators.
Interval stateHull(const Zonotope& augmented, Index nx) {
  const Vector c = augmented.center().head(nx);
  const Vector r = augmented.generators().topRows(nx).cwiseAbs().rowwise().sum();
  return Interval(c - r, c + r);
}

/// Smallest (2.14) margin of (3.14b,c) for the candidate S over k < k_Kx, stopping at the first
/// violation (the value is then the violated margin, < 0).
double recurrenceMargin(const SampledModel& model, const Matrix& K, const Zonotope& candidate,
                        const HPolytope& state_input, const DisturbanceTightening& tightening) {
  Zonotope homogeneous = augmentWithFeedback(candidate, K);
  double margin = kInf;
  const size_t steps = tightening.row_support.size();
  for (size_t k = 0; k < steps; ++k) {
    const Vector slack = state_input.h() - tightening.row_support[k] -
                         detail::intervalRowSupport(model, state_input, homogeneous, false);
    margin = std::min(margin, slack.minCoeff());
    if (margin < 0.0) return margin;
    if (k + 1 < steps) homogeneous = nextClosedLoopTimePoint(model, K, homogeneous, false);
  }
  return margin;
}

}  // namespace

SafeSetResult smallStateFeedback(const SafeSetProblem& problem, const SmallStateFeedbackOptions& options) {
  const Stopwatch start;
  validate(problem, options);
  const SampledModel& model = problem.model;
  const Matrix& K = problem.K;
  const Index nx = model.nx();
  const HPolytope state_input = stateInputPolytope(problem.state_constraints, problem.input_constraints);
  DisturbanceReachOptions dist_options;
  dist_options.max_generators = options.max_disturbance_generators;
  dist_options.estimation_error = problem.estimation_error;

  // Line 1: interval(X) in generator representation (2.5).
  const Zonotope box = problem.state_constraints.boxEnclosure().toZonotope();
  // Lines 2-9: Z_{0,k} (disturbance part, Theorem 3.6) and Z_{X,k} = homogeneous part of
  // interval(X) ⊕ Z_{0,k}, one step at a time. The tightening of (3.14b,c) by the disturbance
  // interval sets is recorded on the way (k < k_Kx).
  Zonotope disturbance = disturbanceStart(model, K, dist_options);
  Zonotope homogeneous = augmentWithFeedback(box, K);
  DisturbanceTightening tightening;
  int k = 0;
  double distance = kInf;
  while (true) {
    if (model.continuous()) {
      tightening.row_support.push_back(detail::intervalRowSupport(model, state_input, disturbance, true));
    } else {
      tightening.row_support.push_back(rowSupport(state_input, disturbance));
    }
    disturbance = nextClosedLoopTimePoint(model, K, disturbance, true, dist_options);
    homogeneous = nextClosedLoopTimePoint(model, K, homogeneous, false);
    ++k;
    // Line 5, box norm (2.8g). The distance depends on interval hulls only, and the hull of
    // Z_X,k = Π_x(homogeneous ⊕ disturbance) is the sum of both hulls.
    const Interval hull_0 = stateHull(disturbance, nx);
    distance = hausdorffDistance((stateHull(homogeneous, nx) + hull_0).toZonotope(), hull_0);
    if (k % 50 == 0) {
      std::ostringstream s;
      s << "alg3.1: k = " << k << ", dist = " << distance;
      reportProgress(options.progress, s.str());
    }
    if (distance < options.epsilon) break;
    if (k >= options.max_steps)
      throw Error(ErrorCode::NotCertified,
                  "alg3.1: dist(Z_X,k, interval(Z_0,k)) = " + std::to_string(distance) + " still >= epsilon after " +
                      std::to_string(k) + " steps (max_steps); raise max_steps or epsilon");
  }
  const int k_Kx = k;
  const Zonotope z_x = (homogeneous + disturbance).project(0, nx);
  {
    std::ostringstream s;
    s << "alg3.1: k_Kx = " << k_Kx << ", dist = " << distance << ", order(Z_X,k) = " << z_x.order();
    reportProgress(options.progress, s.str());
  }

  // Lines 13-21: smallest order (and the first method at that order) passing (3.14b,c).
  const int max_order = static_cast<int>(std::ceil(z_x.order() - 1e-12));
  for (int order = 1; order <= max_order; ++order) {
    for (ReductionMethod method : options.reduction_methods) {
      const Zonotope candidate = reduce(z_x, static_cast<double>(order), method);
      const double margin = recurrenceMargin(model, K, candidate, state_input, tightening);
      if (margin < 0.0) continue;
      std::ostringstream s;
      s << "alg3.1: order " << order << " (" << toString(method) << ") passes (3.14b,c), margin " << margin;
      reportProgress(options.progress, s.str());

      SafeSetResult result;
      result.method = "alg3.1";
      result.safe_set = candidate;
      result.controller.kind = ControllerKind::StateFeedback;
      result.controller.K = K;
      result.controller.after = AfterSequence::StateFeedback;
      result.disturbance_set = model.W_aug;
      result.return_step = k_Kx;
      result.cost = distance;
      result.values["k_Kx"] = k_Kx;
      result.values["order"] = order;
      result.values["distance"] = distance;
      result.values["generators"] = static_cast<double>(candidate.numGenerators());
      result.notes["reduction"] = toString(method);
      result.timing.model_seconds = start.seconds();

      detail::certifyTimed(problem, result, nullptr, options.certify);
      result.timing.total_seconds = start.seconds();
      if (!result.certificate.holds)
        throw Error(ErrorCode::NotCertified, "alg3.1: the certificate of S_Kx failed: " + result.certificate.summary);
      return result;
    }
  }
  throw Error(ErrorCode::NotCertified,
              "alg3.1: no reduction of Z_X,k (k_Kx = " + std::to_string(k_Kx) +
                  ") up to its own order satisfies (3.14b,c); try another K or a smaller epsilon");
}

}  // namespace safeset
