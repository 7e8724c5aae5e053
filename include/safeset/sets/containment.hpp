#pragma once
/// Zonotope containment (Section 2.2.4), the directed Hausdorff distance (2.8g) and the
/// parameter vector of a point (2.1)/(2.2).
///
/// (2.14) is exact (necessary and sufficient) but needs the half-space representation of the
/// outer set; (2.15) works on generator representations via a linear program and is
/// sufficient only: "contained" from (2.15) is a proof, "not contained" is not.
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

// ---- (2.14): zonotope in polytope / interval ---------------------------------------------

/// Slack of (2.14) per half-space: h - H c - |H G| 1. Z ⊆ P iff every entry is >= 0; entry i
/// is the distance (in units of ||H_i||) by which the i-th face could move inwards.
[[nodiscard]] Vector containmentSlack(const HPolytope& outer, const Zonotope& inner);
/// min of containmentSlack (+inf for a polytope without rows, i.e. R^n).
[[nodiscard]] double containmentMargin(const HPolytope& outer, const Zonotope& inner);
/// Z ⊆ P per (2.14), accepting slack >= -tol.
[[nodiscard]] bool isContained(const Zonotope& inner, const HPolytope& outer, double tol = 0.0);

/// Interval special case of (2.14): [upper - (c + |G|1); (c - |G|1) - lower] (2n entries, the
/// order of the rows of Interval::toPolytope()).
[[nodiscard]] Vector containmentSlack(const Interval& outer, const Zonotope& inner);
[[nodiscard]] double containmentMargin(const Interval& outer, const Zonotope& inner);
[[nodiscard]] bool isContained(const Zonotope& inner, const Interval& outer, double tol = 0.0);

// ---- (2.15): zonotope in zonotope by a linear program ------------------------------------

struct ContainmentOptions {
  LpOptions lp;
  /// Acceptance tolerance of the certificate check on the unscaled data: the equality
  /// residuals max|G1 - G2 Γ| and max|c2 - c1 - G2 γ| must be <= tol · (1 + data scale), and
  /// the recomputed scaling max_k sum |[Γ γ]|_k <= 1 + tol.
  double tol = 1e-7;
};

struct ZonotopeContainment {
  /// (2.15) certifies inner ⊆ outer: the LP is feasible with scaling <= 1 and the certificate
  /// passed the check on the unscaled data.
  bool contained = false;
  /// s* = min_{Γ, γ} max_k (|[Γ γ]| 1)_k: the smallest uniform scaling with which (2.15)
  /// certifies inner ⊆ <c2, s* G2>; +inf if G1 or c2 - c1 is not in the range of G2. Values
  /// below 1 are a margin, values above 1 say how much outer would have to grow (about c2).
  double scaling = kInf;
  Matrix gamma_matrix;   ///< Γ, gen(outer) × gen(inner); empty if infeasible
  Vector gamma_vector;   ///< γ, gen(outer); empty if infeasible
  double generator_residual = kInf;  ///< max |G1 - G2 Γ| (unscaled data)
  double center_residual = kInf;     ///< max |c2 - c1 - G2 γ|
  SolveInfo info;
};

/// (2.15) with the split |[Γ γ]| = P + N, [Γ γ] = P - N, P, N >= 0 (docs/numerics.md §5.2), minimising the
/// scalar t with (P + N) 1 <= t 1. Throws InvalidInput on a dimension mismatch and
/// SolverFailure if the LP back-end fails (an infeasible LP is a regular "not contained").
[[nodiscard]] ZonotopeContainment containedIn(const Zonotope& inner, const Zonotope& outer,
                                              const ContainmentOptions& options = {});

// ---- directed Hausdorff distance (2.8g) --------------------------------------------------

/// dist(inner, outer) = min {δ >= 0 : inner ⊆ outer ⊕ δ <0, diag(w)>} with the box norm
/// (w = 1) or a diagonal-weighted box norm (weights w > 0, same length as the dimension).
/// Exact, closed form: max_i max(0, upper(inner)_i - upper_i, lower_i - lower(inner)_i) / w_i
/// with the interval hull (2.7) of inner.
[[nodiscard]] double hausdorffDistance(const Zonotope& inner, const Interval& outer,
                                       const Vector* weights = nullptr);

/// Upper bound of dist(inner, outer) for a zonotope outer set: the smallest δ with which (2.15)
/// certifies inner ⊆ <c2, [G2, δ diag(w)]>. Sufficient only — the exact distance can be
/// smaller (it is exact whenever (2.15) is exact, e.g. for parallelotope outer sets).
/// Throws SolverFailure if the LP fails; never infeasible (diag(w) spans R^n).
[[nodiscard]] double hausdorffDistanceUpperBound(const Zonotope& inner, const Zonotope& outer,
                                                 const Vector* weights = nullptr,
                                                 const ContainmentOptions& options = {});

// ---- parameter vector (2.1), (2.2) --------------------------------------------------------

enum class ParameterCost {
  InfNorm,      ///< J = ||λ||_inf (used for random trajectories, docs/numerics.md §4.1)
  OneNorm,      ///< J = ||λ||_1
  Feasibility,  ///< J = 0: any λ with |λ| <= 1
};

/// A λ with point = c + G λ, |λ| <= 1, minimising `cost` by an LP (2.1). For a parallelotope
/// (square G with condition number below 1e10) λ is unique and given in closed form (2.2),
/// whatever the cost; it is accepted if ||λ||_inf <= 1 + 1e-9. Otherwise points within the
/// LP's acceptance tolerance (LpOptions::residual_tolerance, relative) of Z are accepted.
/// Throws Infeasible if the point is not in Z, InvalidInput on a dimension mismatch or
/// non-finite point, SolverFailure if the LP back-end fails. The returned λ is clipped to
/// [-1, 1], so point ≈ c + G λ up to that tolerance.
[[nodiscard]] Vector parameterVector(const Zonotope& z, const Vector& point,
                                     ParameterCost cost = ParameterCost::InfNorm,
                                     const LpOptions& lp_options = {});

/// The LP of (2.1) for G λ = d: variables λ first (m columns with bounds [-bound, bound];
/// kInf for the unbounded form that also measures how far outside Z the point lies), then the
/// auxiliary variables of J (InfNorm: one t with |λ_j| <= t; OneNorm: e_j >= |λ_j|).
/// slack > 0 relaxes the rows to |G λ - d| <= slack (n slack columns after λ): the points
/// within that ∞-distance of Z.
[[nodiscard]] LinearProgram parameterProgram(const Matrix& g, const Vector& d, ParameterCost cost,
                                             double bound = 1.0, double slack = 0.0);

/// Point membership p ∈ Z by (2.1) with J = 0 (same tolerances as parameterVector).
[[nodiscard]] bool containsPoint(const Zonotope& z, const Vector& point,
                                 const LpOptions& lp_options = {});

}  // namespace safeset
