#pragma once
/// Alg. 3.2 with (3.16)–(3.18), Lemma 3.11: small safe set of fixed zonotope order o_{x,0}
/// under the disturbance feedback (3.10), returning into itself after k_{x,0} steps.
#include <optional>

#include "safeset/core/progress.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct SmallDisturbanceFeedbackOptions {
  Index order = 1;     ///< o_{x,0}: gen(Z_x(t_0)) = n_x · order
  int steps = 1;       ///< k_{x,0} of (3.16) (and of (3.17))
  std::optional<Vector> scaling_point;  ///< x̂ (default: Chebyshev centre of X)
  ReductionMethod reduction = ReductionMethod::Pca;  ///< reduce() of (3.18)
  int max_iterations = 20;  ///< lines 3–9 of Alg. 3.2
  Index disturbance_order = 1;
  LpOptions lp;
  SynthesisTolerances tolerances;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Result: method "alg3.2", controller DisturbanceFeedback with k_{x,0} corrections, after
/// Restart, return_step = k_{x,0}, cost = s_X*, values {"iterations", "s_X", "order",
/// "generators", "backoff"}, notes {"reduction"}. If the certificate fails, (3.16) is
/// re-solved with a 10x and a 100x larger backoff ("backoff" is the one used). Throws
/// Infeasible if (3.17) is infeasible or (3.16) stays infeasible for max_iterations G_fixed
/// updates (message: raise order or steps, or move the scaling point), NotCertified if the
/// certificate still fails.
[[nodiscard]] SafeSetResult smallDisturbanceFeedback(const SafeSetProblem& problem,
                                                            const SmallDisturbanceFeedbackOptions& options = {});

}  // namespace safeset
