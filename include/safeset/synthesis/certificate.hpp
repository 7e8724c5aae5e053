#pragma once
/// A-posteriori verification of a safe set with its controller, from the final numbers only
/// (issue 3 "certificate"). Independent of how the set was computed: the reachable sets of the
/// exported controller are recomputed with the reach/ operators ((3.5), (3.8), (3.11), with the
/// separation of Theorem 3.6 for state feedback) and every containment condition is checked —
/// with the exact test (2.14) where the outer set is a polytope (X × U) and by re-solving (2.15)
/// where it is a zonotope (return into the safe set or the terminal set).
///
/// Conditions, L = controller.correction.size(), k_r = result.return_step:
///   every controller:  R~([t_k, t_{k+1})) ⊆ X × U for k < L (CT; DT: time points), and
///                      safe_set ⊆ X;
///   after Restart:     L = k_r and Π_x R~(t_L) ⊆ safe_set                        (2.15)
///   after Terminal:    Π_x R~(t_L) ⊆ terminal->safe_set (2.15), terminal certified recursively
///   after StateFeedback, L = 0 (recurrent set, Lemma 3.8): (3.14b,c) for k < k_r and
///                      (3.14a) Π_x R~(t_{k_r}) ⊆ safe_set — by (2.15) directly, or, if that
///                      sufficient test fails, by the chain of Prop. 3.9:
///                      safe_set ⊆ box(X) (2.14) and Π_x R~(t_{k_r}, box(X)) ⊆ safe_set (2.15);
///   after StateFeedback, L > 0 ((3.21)): Π_x R~(t_L) ⊆ recurrent->safe_set (2.15) and
///                      `recurrent` certified as above (Prop. 3.12 needs a safe set S_Kx of u = K x).
/// Output feedback (problem.estimation_error = E, state feedback only): u = K x̂ with x − x̂ ∈ E,
/// so every disturbance part carries [{0}; −K E] in its input rows (DisturbanceReachOptions), and
/// every condition above is checked with those sets.
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct CertifyOptions {
  /// (2.15) tests; the certificate needs verdicts only and always runs them with
  /// minimize_scaling = false (a closed-form witness that certifies skips the LP).
  ContainmentOptions containment;
  /// Generator cap for the disturbance part over long horizons (0 = exact; sound either way,
  /// see DisturbanceReachOptions).
  Index max_disturbance_generators = 0;
};

/// Certifies `result` for `problem`. `recurrent` (may be null) is the safe set S_Kx of u = K x
/// that a StateFeedback controller with a correction sequence hands over to (cop3.20).
/// Never throws for a failed condition (it is reported in the certificate); throws
/// InvalidInput on inconsistent dimensions and SolverFailure if an LP back-end fails.
[[nodiscard]] Certificate certifySafeSet(const SafeSetProblem& problem, const SafeSetResult& result,
                                         const SafeSetResult* recurrent = nullptr,
                                         const CertifyOptions& options = {});

/// The augmented reachable sets of the exported controller from the whole safe set:
/// time_point[k] = R~(t_k) for k = 0..steps, time_interval[k] = R~([t_k, t_{k+1})) for k < steps.
/// Beyond the correction sequence the "after" rule applies with u = K x (StateFeedback) —
/// Restart/Terminal sequences are not followed (steps <= L for those; the input rows of
/// time_point[L] are then {0} for disturbance feedback, K x for state feedback — the next input
/// belongs to the restarted or terminal controller). Used by the certificate
/// and by the plots of issue 4.
[[nodiscard]] ReachSequence controllerReach(const SafeSetProblem& problem, const SafeSetResult& result,
                                            int steps, Index max_disturbance_generators = 0);

}  // namespace safeset
