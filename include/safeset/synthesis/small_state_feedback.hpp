#pragma once
/// Alg. 3.1 (Lemma 3.8, Prop. 3.9): small safe set S_Kx of the simplified controller
/// u = K x(t_k) (3.13), recurrent after k_Kx steps. No optimisation program is solved.
#include <vector>

#include "safeset/core/progress.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct SmallStateFeedbackOptions {
  double epsilon = 0.01;  ///< convergence tolerance ε of line 5 (box-norm distance)
  int max_steps = 5000;   ///< give up (NotCertified) if line 5 has not converged by then
  /// Lines 13–21: at each order o = 1, 2, .. every method listed is tried in this order and
  /// the first S_Kx = reduce(Z_X,k, o) passing (3.14b,c) is returned (docs/numerics.md §4.6: methods differ
  /// sharply, so try each). Must not be empty.
  std::vector<ReductionMethod> reduction_methods{ReductionMethod::Pca, ReductionMethod::Girard,
                                                 ReductionMethod::Combastel};
  /// Disturbance part over k_Kx steps (0 = exact).
  Index max_disturbance_generators = 0;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Runs Alg. 3.1 for problem.K. With problem.estimation_error = E (output feedback, Sec. 4.3.3)
/// the controller is u = K x̂, x − x̂ ∈ E, and Z_{0,k} carries −K E in its input rows; S_Kx is
/// then a set of true states x(t_k). Result: method "alg3.1", safe_set = S_Kx, controller
/// StateFeedback with no correction and after = StateFeedback, return_step = k_Kx,
/// cost = dist at k_Kx, values {"k_Kx", "order", "distance"}, notes {"reduction"}.
/// Throws InvalidInput if 0 ∉ X or 0 ∉ U or K is missing/not stabilizing, NotCertified if no
/// order up to order(Z_X,k_Kx) passes (3.14b,c) (the message suggests another K or a smaller ε)
/// or if the certificate fails.
[[nodiscard]] SafeSetResult smallStateFeedback(const SafeSetProblem& problem,
                                                      const SmallStateFeedbackOptions& options = {});

}  // namespace safeset
