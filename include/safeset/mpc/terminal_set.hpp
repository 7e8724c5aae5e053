#pragma once
/// The terminal safe set Z*(t_N) of Sec. 4.3.3 for the simplified mode 2 u = K x̂ (used directly
/// as Z*(t_N) for the quadrotor, Sec. 4.5.2): output-feedback Alg. 3.1, then Alg. 3.3, with the
/// estimation error E = (1 + β*) E_∞ (mpc/error_sets.hpp), which bounds x − x̂ at every t >= t_N
/// (k_∞ = N, Sec. 4.4.4; CH4_CH5.md §1.4 [interp]). The synthesis layer carries E as
/// SafeSetProblem::estimation_error: −K E joins the input rows of every disturbance part, and the
/// certificate checks the sets with it. Guarantee: x(t_k) ∈ Z* for some k >= N, hence by (4.4b)
/// x̂(t_k) ∈ Z* ⊕ (−E), and u = K x̂ keep x in X and u in U forever.
#include "safeset/mpc/error_sets.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace safeset {

struct OutputFeedbackTerminalOptions {
  SmallStateFeedbackOptions small;    ///< Alg. 3.1 (ε = 0.01 default; the quadrotor uses 0.1)
  ScaledStateFeedbackOptions scaled;  ///< Alg. 3.3
  /// If > 0 and E has more generators, E is replaced by reduce(E, error_order, error_reduction)
  /// (an enclosure, so still a bound of x − x̂): every step of Alg. 3.1 adds gen(E) generators
  /// to the disturbance part (494 for the platoon's E_∞). 0 keeps E.
  double error_order = 0.0;
  ReductionMethod error_reduction = ReductionMethod::Girard;
};

struct OutputFeedbackTerminal {
  SafeSetProblem problem;  ///< the problem with estimation_error = (1 + β*) E_∞ (or its reduction)
  SafeSetResult small;     ///< Alg. 3.1: S_Kx̂, certified
  SafeSetResult scaled;    ///< Alg. 3.3: S*_Kx̂(t_N), certified
};

/// Throws InvalidInput if error_order is negative or not finite, and as smallStateFeedback and
/// scaledStateFeedback (InvalidInput on bad shapes, a K that
/// is not stabilizing, X or U without 0; NotCertified if no set passes or a certificate fails).
[[nodiscard]] OutputFeedbackTerminal outputFeedbackTerminalSet(const SampledModel& model, const HPolytope& X,
                                                               const HPolytope& U, const Matrix& K,
                                                               const ErrorSets& errors,
                                                               const OutputFeedbackTerminalOptions& options = {});

}  // namespace safeset
