#pragma once
/// Estimation-error sets of Sec. 4.3.1 and (4.20):
///   E(t_{k+1}) = (A_D − L C_D) E(t_k) ⊕ W_D ⊕ (−L V_D),  E(t_0) ∋ 0 given            (4.3b)
///   E_∞ ⊇ E(t_∞): RPI outer bound of the mRPI set of (4.3a) by Alg. 2.1 (Sec. 4.5: ε = 0.01)
///   β* = min{β >= 0 : E(t_N) ⊆ (1 + β) E_∞} by (2.15)                                  (4.20)
/// Then x(t_k) ∈ {x̂(t_k)} ⊕ E(t_k) (4.4a) for every k, with E(t_k) := (1 + β*) E_∞ for k > N.
#include <vector>

#include "safeset/mpc/observer.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"

namespace safeset {

/// (4.3b) for k = 0..steps: returns E(t_0), ..., E(t_steps) (exact, no order reduction: gen(E(t_k))
/// = gen(E(t_0)) + k gen(W_D ⊕ (−L V_D))). Throws InvalidInput if dim(E(t_0)) != n_x, steps < 0,
/// or E(t_0) does not contain the origin (LP (2.1); Sec. 4.3.1 requires it).
[[nodiscard]] std::vector<Zonotope> errorSequence(const LuenbergerObserver& observer, const Zonotope& initial_error,
                                                  int steps);

struct ErrorSetOptions {
  /// Alg. 2.1 on (A_D − L C_D, W_D ⊕ (−L V_D)); ε = 0.01 as in Sec. 4.5 (the default).
  RpiBoundOptions rpi;
  /// The (4.20) LP and the re-checks (2.15).
  ContainmentOptions containment;
  /// Alg. 2.1 needs a full-dimensional disturbance; W_D ⊕ (−L V_D) is not when n_w + n_y < n_x
  /// (the platoon: one disturbance and six outputs for nine states). It is then run on
  /// W_D ⊕ (−L V_D) ⊕ η <0, diag(r)>, r the radius of its interval hull (sound: an RPI set of a
  /// larger disturbance set is RPI for the smaller one). η = box_enlargement > 0. It also sets
  /// β*: E_∞ is only about η thick in the directions D lacks, while E(t_N) still carries a rest
  /// of E(t_0) there. Platoon, N = 20: η = 1e-3 gave β* = 108.7 and a (1 + β*) E_∞ wider than X
  /// (33 ms^-1 in ė_1), η = 0.1 gives β* = 0 with E_∞ within 0.33 per coordinate (19 instead of
  /// 33 Alg. 2.1 iterations).
  double box_enlargement = 0.1;
  /// E_∞ = (1 + δ) · Alg. 2.1's set, δ = invariant_inflation >= 0. Alg. 2.1's own factor
  /// 1/(1 − α) makes the RPI condition hold with a relative margin of ~1e-9, below the
  /// accuracy of the (2.15) LP that re-checks it (it returned scaling 1.000000 on a random
  /// plant); scaling an RPI set by 1 + δ keeps it RPI (W ⊆ (1 + δ) W as 0 ∈ W) and leaves a
  /// margin of about δ (1 − α).
  double invariant_inflation = 1e-6;
  /// Alg. 2.1's set has i · gen(W_D ⊕ (−L V_D)) generators (494 on the platoon), which every
  /// later program carries. If invariant_order > 0 and E_∞ has more than invariant_order · n_x
  /// generators, its reduction (sets/reduce.hpp, `reduction`; an enclosure) replaces it when
  /// the RPI condition of the reduced set itself is certified by (2.15) — RPI is all the bound
  /// (1 + β*) E_∞ ⊇ E(t_{N+i}) needs. Otherwise the unreduced set is kept. 0 keeps it always.
  double invariant_order = 0.0;
  ReductionMethod reduction = ReductionMethod::Girard;
};

struct ErrorSets {
  std::vector<Zonotope> transient;  ///< E(t_0), ..., E(t_N) by (4.3b)
  /// E_∞ = (1 + δ) · Alg. 2.1 of the error dynamics, centre 0; certified RPI:
  /// (A_D − L C_D) E_∞ ⊕ W_D ⊕ (−L V_D) ⊆ E_∞ by (2.15).
  Zonotope invariant;
  RpiOuterBound rpi;                ///< Alg. 2.1's diagnostics (iterations, α, β)
  bool reduced = false;             ///< E_∞ is the certified reduction (ErrorSetOptions::invariant_order)
  /// β* of (4.20): max(0, s* (1 + 1e-6) − 1) with s* the minimal (2.15) scaling of E(t_N) in
  /// E_∞ (the factor leaves the re-check below the LP's accuracy a margin).
  double beta = 0.0;
  /// (1 + β*) E_∞ ⊇ E(t_N), certified by (2.15) with these numbers; RPI (scaling an RPI set
  /// of a disturbance set containing 0 by 1 + β* >= 1 keeps it RPI), hence ⊇ E(t_{N+i}) ∀ i.
  Zonotope bound;

  [[nodiscard]] int horizon() const { return static_cast<int>(transient.size()) - 1; }
  /// E(t_k): transient[k] for k <= N, `bound` beyond (Sec. 4.4.4). Precondition k >= 0.
  [[nodiscard]] const Zonotope& at(int k) const;
};

/// E(t_0..t_N), E_∞ and β* for the horizon N (k_∞ = N, Sec. 4.5). Throws as errorSequence and
/// rpiOuterBound (e.g. NotCertified if Alg. 2.1 reaches max_iterations), InvalidInput if
/// horizon < 0 or an option is out of range, NotCertified if the RPI condition of E_∞ or
/// E(t_N) ⊆ (1 + β*) E_∞ cannot be certified by (2.15), SolverFailure if an LP fails. Cost: the
/// (2.15) LPs grow with gen(E_∞) (platoon: 494 generators, 45 s in all).
[[nodiscard]] ErrorSets computeErrorSets(const LuenbergerObserver& observer, const Zonotope& initial_error,
                                         int horizon, const ErrorSetOptions& options = {});

}  // namespace safeset
