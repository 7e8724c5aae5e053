#pragma once
/// The offline design of the robust safety filter (Sec. 5.4.1, 5.4.2 and the settings of
/// Sec. 5.5) for an identified DT model M* = (Â_D, B̂_D, Ŵ_D):
///   1. Alg. 3.1 for K: a small safe set S_Kx must exist (Prop. 3.12's hypothesis); computed
///      for Ŵ_D enlarged by recurrent_margin and re-certified for Ŵ_D;
///   2. (3.20) with cost 1ᵀs and the k_{x,0} search of Sec. 5.5 (k_{x,0} = 1, 2, .. until the
///      cost is unchanged, or max_steps = 50); the final k_{x,0} is kept for all updates;
///   3. the columns of G_fixed with s*_i < 0.05 are erased and (3.20) is re-solved at that
///      k_{x,0} with the rest (an erased column only shrinks the set; the re-solve keeps the
///      optimum of the smaller program and certifies it);
///   4. <c_P, G_P> = reduce(Â Ŵ ⊕ Ŵ, 1) (PCA), (5.9d): G_P does not depend on the step, so it
///      and G_P⁻¹ are computed once for (5.9)/(5.10) (Lemma 5.5).
/// Every set is certified by the synthesis layer (certificate.hpp).
#include <memory>
#include <optional>

#include "safeset/opt/lp_solver.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/safe_set_result.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace safeset {

struct FilterDesignOptions {
  Matrix fixed_generators;           ///< G_fixed of (3.20), n_x × p, nonzero columns
  int max_steps = 50;                ///< last k_{x,0} of the search (Sec. 5.5)
  /// "Unchanged" cost of the search: |J_k − J_{k−1}| < cost_tolerance (the auto_steps rule of
  /// LargeSafeSetOptions; the thesis gives no tolerance, CH4_CH5.md §5 item 20).
  double cost_tolerance = 1e-6;
  double erase_below = 0.05;         ///< erase G_fixed columns with s*_i below this (Sec. 5.5)
  SmallStateFeedbackOptions small;   ///< Alg. 3.1 (ε = 0.01, CH4_CH5.md §5 item 21)
  /// Alg. 3.1 runs for Ŵ ⊕ [-δ, δ]^n_w with δ = recurrent_margin (0 = for Ŵ itself), so that
  /// S_Kx is not a near-point for noise-free data (docs/numerics.md §11.4).
  double recurrent_margin = 1e-6;
  ProgressSink progress;
  /// redesignSafetyFilter: the (3.20) program of the previous re-design with its simplex basis,
  /// shared by the copies of these options (ZeroTerminalProgramCache). The box updates re-solve
  /// one program with new constant parts of the rows: the kept program is re-posed for the new
  /// Ŵ_D (only the right-hand sides of (3.20d,e) change) and the dual simplex restarts from the
  /// last basis. UpdatingSafetyFilter sets one for its box rule. designSafetyFilter with one
  /// solves its final (3.20) at the fixed k_{x,0} into it (once more if nothing was erased), so
  /// that the first update is warm too. Null: every re-design builds (3.20) and solves it cold.
  std::shared_ptr<ZeroTerminalProgramCache> warm_start;
};

struct FilterDesign {
  SafeSetResult recurrent;      ///< S_Kx of Alg. 3.1
  SafeSetResult safe_set;       ///< (3.20): Z_x*(t_0) and Z_u^{*,o}(·) (3.21), after erasing
  int steps = 0;                ///< the final k_{x,0}
  Matrix fixed_generators;      ///< G_fixed after erasing (the directions of updates)
  Index erased_generators = 0;
  Vector c_P_offset;            ///< centre of Â Ŵ ⊕ Ŵ (c_P = Â²x + ÂB̂u + B̂ū + this)
  Matrix G_P;                   ///< (5.9d), n_x × n_x
  /// G_P⁻¹ if G_P is invertible (condition < 1e10); empty when Â Ŵ ⊕ Ŵ is (nearly) flat,
  /// e.g. W_D = {0}: then P is a point and (5.10) reduces to λ_{x,0} = −γ.
  std::optional<Matrix> G_P_inverse;
};

/// Runs the design. `problem` is the identified DT model with X, U and K (requireProblemShape
/// with K). Throws what smallStateFeedback and largeZeroTerminal throw (no S_Kx: NotCertified
/// or Infeasible), InvalidInput on bad options or a CT model.
[[nodiscard]] FilterDesign designSafetyFilter(const SafeSetProblem& problem, const FilterDesignOptions& options);

/// The re-design of an online model update (Sec. 5.4.4) for `problem`, the model with the
/// enlarged Ŵ_D (same Â_D, B̂_D, X, U, K): Alg. 3.1 again (S_Kx must still exist), (3.20) at the
/// k_{x,0} of `previous` with its G_fixed (after erasing; no search, no further erasing, as
/// Sec. 5.5 keeps the final k_{x,0} for all updates), its Z_u (3.21), G_P and G_P⁻¹ of the new
/// ÂŴ ⊕ Ŵ. options.fixed_generators, max_steps and erase_below are not used. With
/// options.warm_start the (3.20) program of the previous re-design is re-posed for the new Ŵ_D
/// and warm-started (ZeroTerminalProgramCache), otherwise built and solved cold. Throws what designSafetyFilter throws (NotCertified or Infeasible when no safe
/// set exists for the enlarged Ŵ_D).
[[nodiscard]] FilterDesign redesignSafetyFilter(const SafeSetProblem& problem, const FilterDesign& previous,
                                                const FilterDesignOptions& options);

/// Step 1 of the design alone (Alg. 3.1 with the recurrent margin), for the updates that do not
/// re-solve (3.20) (scaled_update.hpp). Throws what smallStateFeedback throws.
[[nodiscard]] SafeSetResult recurrentSafeSet(const SafeSetProblem& problem, const FilterDesignOptions& options);

/// Step 4 of the design alone: sets design.c_P_offset, G_P and G_P⁻¹ for the model of `problem`.
void setTwoStepParallelotopeOf(const SafeSetProblem& problem, FilterDesign& design);

}  // namespace safeset
