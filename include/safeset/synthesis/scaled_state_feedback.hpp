#pragma once
/// Alg. 3.3 ((3.19)): large safe set by uniformly scaling the generators of a recurrent safe
/// set S_Kx of u = K x(t_k) about its centre, binary search on α.
#include "safeset/core/progress.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct ScaledStateFeedbackOptions {
  double epsilon = 0.01;  ///< maximum radius of the final interval I
  Index max_disturbance_generators = 0;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Output feedback (problem.estimation_error) as in Alg. 3.1 (small_state_feedback.hpp); `small`
/// must have been computed for the same problem.
/// Runs Alg. 3.3 on `small` (an alg3.1 result: StateFeedback, no correction, return_step =
/// k_Kx). Result: method "alg3.3", safe_set = <c, min(I) G>, scaling = min(I), controller as
/// `small`, return_step = k_Kx, cost = min(I), values {"alpha_upper", "bisections"}.
/// Line 1's upper end max{α : <c, α G> ⊆ X} is exact by (2.14). Throws InvalidInput if
/// `small` is not of that form, NotCertified if the certificate of the scaled set fails.
[[nodiscard]] SafeSetResult scaledStateFeedback(const SafeSetProblem& problem, const SafeSetResult& small,
                                         const ScaledStateFeedbackOptions& options = {});

}  // namespace safeset
