#pragma once
/// The terminal safe set Z*(t_N) of Sec. 4.3.3 with the estimation error E = (1 + β*) E_∞
/// (mpc/error_sets.hpp), which bounds x − x̂ at every t >= t_N (k_∞ = N, Sec. 4.4.4; CH4_CH5.md
/// §1.4 [interp]). The synthesis layer carries E as SafeSetProblem::estimation_error and the
/// certificate checks every set with it. Two methods (TerminalSetMethod):
///   Scaled  output-feedback Alg. 3.1, then Alg. 3.3 (the quadrotor, Sec. 4.5.2): a set of
///           states with mode 2 u = K x̂ (−K E joins the input rows of every disturbance part).
///           Guarantee: x(t_k) ∈ Z* for some k >= N, hence x̂(t_k) ∈ Z* ⊕ (−E) (4.4b), and u = K x̂
///           keep x in X and u in U forever.
///   Large   additionally (3.22) into that set (the platoon, Sec. 4.5.1: k_x0 = 35, geometric
///           mean, G_fixed = the generators of reduce(S*_Kx̂(t_N), 2)): a set of estimates Z*_x̂
///           ((4.6a), synthesis/reach_program.hpp) with the correction sequence of mode 2.
///           Guarantee: x̂(t_k) ∈ Z*_x̂ for some k >= N, then u = K x̂ + c_u + G_u λ for k_x0
///           steps and u = K x̂ afterwards keep x in X and u in U forever. The MPC's terminal
///           constraint (4.13c) is then on the estimate: Π_x R~(t_N) ⊕ (−E) ⊆ Z*_x̂ (mpc_design).
#include <optional>

#include "safeset/mpc/error_sets.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace safeset {

enum class TerminalSetMethod { Scaled, Large };

/// Sec. 4.5.1's (3.22): k_x0 = 35, the geometric mean, and a primal-feasible answer accepted
/// without proven optimality (LargeSafeSetOptions::accept_feasible): on the platoon program the
/// structured interior point method stalls at a dual residual of 3e-7 (scaled) with a feasible
/// point and Ipopt's restoration fails or runs for > 20 min (docs/numerics.md §10.7). The set is
/// certified either way.
inline LargeSafeSetOptions largeTerminalDefaults() {
  LargeSafeSetOptions o;
  o.steps = 35;
  o.cost = VolumeCost::GeometricMean;
  o.accept_feasible = true;
  // The structured method ends within ~1 min on the platoon; its Ipopt fallback (MUMPS on the
  // KKT system) ran > 20 min under load: a budget for both, after which the checked point is kept.
  o.solver.log_sum.time_limit_seconds = 150.0;
  return o;
}

struct OutputFeedbackTerminalOptions {
  TerminalSetMethod method = TerminalSetMethod::Scaled;
  SmallStateFeedbackOptions small;    ///< Alg. 3.1 (ε = 0.01 default; the quadrotor uses 0.1)
  ScaledStateFeedbackOptions scaled;  ///< Alg. 3.3
  /// Large: (3.22) into the Alg. 3.3 set. steps = k_x0, cost and the solver as given;
  /// fixed_generators (if empty) = the generators of reduce(S*, generator_order, PCA); the
  /// controller is always state feedback (4.5).
  LargeSafeSetOptions large = largeTerminalDefaults();
  double generator_order = 2.0;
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
  std::optional<SafeSetResult> large;  ///< Large: (3.22) into `scaled`, a set of estimates, certified

  /// Z*(t_N) with its controller: `large` if computed, else `scaled`.
  [[nodiscard]] const SafeSetResult& set() const { return large ? *large : scaled; }
};

/// Throws InvalidInput if error_order or generator_order is negative or not finite, and as
/// smallStateFeedback, scaledStateFeedback and largeTerminal (InvalidInput on bad shapes, a K that
/// is not stabilizing, X or U without 0; NotCertified if no set passes or a certificate fails;
/// Infeasible or SolverFailure from (3.22)).
[[nodiscard]] OutputFeedbackTerminal outputFeedbackTerminalSet(const SampledModel& model, const HPolytope& X,
                                                               const HPolytope& U, const Matrix& K,
                                                               const ErrorSets& errors,
                                                               const OutputFeedbackTerminalOptions& options = {});

}  // namespace safeset
