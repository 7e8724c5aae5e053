#pragma once
/// The sampled-data model of Section 2.3 (docs/numerics.md §1): augmented system (2.21), its matrix
/// exponential (2.26), the DT matrices (2.27), the augmented reachable disturbance set W~ and
/// the correction interval matrix F used by (2.22). Computed once per (plant, W, dt) and shared
/// read-only by reachability, synthesis, MPC and the safety filter.
#include "safeset/reach/linear_system.hpp"
#include "safeset/sets/interval_matrix.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

struct DiscretizationOptions {
  /// Taylor order η; 0 chooses the smallest η whose remainder bound ||Φ||_∞ is below
  /// `remainder_tolerance` (docs/numerics.md §1.2), capped at `max_taylor_order`.
  int taylor_order = 0;
  double remainder_tolerance = 1e-12;
  int max_taylor_order = 40;
  /// Generators of W~ whose ∞-norm is at most this (relative to the largest) are merged into
  /// one box together with the remainder term E(dt) ⊗ dt W_aug (sound: it only enlarges W~;
  /// docs/numerics.md §3.7 "Conditioning"). 0 keeps every nonzero generator.
  ///
  /// W~ is not reduced further here: with the separation of Theorem 3.6 its generators enter
  /// only the disturbance part, which is computed once (reach/reachable_set.hpp,
  /// disturbanceReach) and never becomes a decision variable; callers that need a smaller W~
  /// reduce it with sets/ order reduction (sound: enlarges).
  double negligible_generator_ratio = 1e-9;
};

struct SampledModel {
  LinearSystem system;
  Zonotope disturbance;        ///< W ⊂ R^{n_w}, must contain 0 for CT models (Section 2.3)
  Matrix A_aug;                ///< Ã (2.21), n~ × n~, n~ = n_x + n_u
  Matrix exp_A_aug;            ///< e^{Ã dt} = [[A_D, B_D], [0, I]] (2.26)
  Matrix A_D;                  ///< (2.27a)
  Matrix B_D;                  ///< (2.27b)
  Zonotope W_aug;              ///< W~ ⊂ R^{n~} (docs/numerics.md §1.3); for DT models [E W; 0]
  IntervalMatrix F;            ///< correction matrix for [0, dt] (docs/numerics.md §1.4); zero for DT
  int taylor_order = 0;        ///< η actually used
  double remainder_norm = 0.0; ///< ||Φ||_∞ of the truncated series at η

  [[nodiscard]] Index nx() const { return system.nx(); }
  [[nodiscard]] Index nu() const { return system.nu(); }
  [[nodiscard]] Index naug() const { return system.nx() + system.nu(); }
  [[nodiscard]] bool continuous() const { return system.time == TimeDomain::Continuous; }
  /// W_D = Π_x W~ (2.28).
  [[nodiscard]] Zonotope W_D() const { return W_aug.project(0, nx()); }
};

/// Builds the sampled-data model. Throws InvalidInput on shape mismatches (W must have
/// dimension E.cols()), NaN/Inf, dt <= 0, invalid options, a too large ||Ã|| dt, or a CT
/// disturbance set that does not contain the origin (checked as documented in
/// sampled_model.cpp: interval-hull test, minimum-norm parameter, then an exact LP via Clp).
/// Throws SolverFailure if that LP fails. W~ and F have zero rows for the input part (u is constant between samples).
/// DT models: e^{Ã dt} = [[A, B], [0, I]], A_D = A, B_D = B, W~ = [E W; 0], F = 0, η = 0.
SampledModel discretize(const LinearSystem& system, const Zonotope& disturbance,
                        const DiscretizationOptions& options = {});

}  // namespace safeset
