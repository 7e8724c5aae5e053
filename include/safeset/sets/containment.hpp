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
  /// true: `scaling` is the minimum s* of (2.15), so the LP is solved (unless the closed-form
  /// witness is the only candidate, see containedIn). false: for callers that need the verdict
  /// only (the certificate): a closed-form witness that passes verifyContainmentWitness is
  /// returned without the LP, and `scaling` is then that witness's, an upper bound of s*.
  /// The verdict `contained` is rigorous either way (unless within_tolerance).
  bool minimize_scaling = true;
  /// Used only for a flat outer set, one thinner than tol relative to its extent (σ_min <=
  /// tol σ_max for G2 without its zero rows, e.g. a set that spans 1e-17 in some directions):
  /// the rounding of the inner set alone can poke out of it, so the rigorous check cannot
  /// confirm what the geometry means. There a witness that fails verifyContainmentWitness but
  /// has equality residuals max|G1 - G2 Γ|, max|c2 - c1 - G2 γ| <= tol · (1 + data scale) and
  /// row sums <= 1 (no tolerance) is accepted with within_tolerance = true — not a proof.
  /// 0 accepts rigorous answers only.
  double tol = 1e-7;
};

struct ZonotopeContainment {
  /// (2.15) certifies inner ⊆ outer for the real sets the floating-point data describe: a
  /// witness passed verifyContainmentWitness (no tolerance), unless within_tolerance. false is
  /// no proof of the contrary.
  bool contained = false;
  /// Upper bound of max_k (|[Γ γ]| 1)_k over an exact witness of the equality rows of (2.15):
  /// the row sums of the returned Γ, γ rounded upwards plus correction_bound. With the LP
  /// (minimize_scaling) this is s* = min_{Γ, γ} max_k (|[Γ γ]| 1)_k up to the LP's accuracy,
  /// i.e. inner ⊆ <c2, s G2> for this s. +inf if G1 or c2 - c1 is not in the range of G2.
  /// Values below 1 are a margin, values above 1 say how much outer would have to grow
  /// (about c2). If correction_bound is +inf (no bound: outer generators without full row
  /// rank and a residual that is not provably zero) it is the witness's row sums only.
  double scaling = kInf;
  Matrix gamma_matrix;   ///< Γ, gen(outer) × gen(inner), after the repair; empty if infeasible
  Vector gamma_vector;   ///< γ, gen(outer); empty if infeasible
  double generator_residual = kInf;  ///< max |G1 - G2 Γ| (floating point, compensated)
  double center_residual = kInf;     ///< max |c2 - c1 - G2 γ|
  /// Γ, γ were corrected by Γ += G2⁺ (G1 - G2 Γ), γ += G2⁺ (c2 - c1 - G2 γ) (witness repair).
  bool repaired = false;
  /// Rigorous upper bound of the row sums of the exact correction X with G2 (Γ + X) = G1,
  /// G2 (γ + x) = c2 - c1 that the floating-point residual of Γ, γ still needs; 0 if that
  /// residual is provably zero, +inf if it cannot be bounded (see verifyContainmentWitness).
  double correction_bound = kInf;
  /// contained holds only within ContainmentOptions::tol (a flat outer set, see there); the
  /// fields then describe the witness as found, unrepaired. false for every rigorous answer.
  bool within_tolerance = false;
  /// How the witness was found: the LP's diagnostics, or solver "closed form (...)".
  SolveInfo info;
};

/// Rigorous check of any approximate (2.15) witness Γ (gen(outer) × gen(inner)), γ
/// (gen(outer)) for inner = <c1, G1> ⊆ outer = <c2, G2>, independent of how it was computed
/// (docs/numerics.md §9.6):
///  1. Repair: where G2 (its rows scaled by powers of two, restricted to the outer generators
///     whose row sum is below 1) has full row rank, Γ += Y R and γ += Y r with Y ≈ G2⁺ from one
///     SVD, R = G1 - G2 Γ, r = c2 - c1 - G2 γ; two passes.
///  2. Bound: the residual of the repaired witness is evaluated with error-free
///     transformations, so |R|, |r| are bounded rigorously (exactly 0 where the arithmetic was
///     exact). With α >= ||I - G2 Y||_∞ < 1 (also bounded rigorously), Z = Y (G2 Y)^{-1} is an
///     exact right inverse of G2, X = Z [R r] an exact correction, and its row sums are at most
///     correction_bound = ||Y||_∞ ||[R r]||_∞ / (1 - α), every operation rounded upwards.
///  3. Verdict: contained iff (|[Γ γ]| 1)_k (summed with upward rounding) + correction_bound
///     <= 1 for every k — no tolerance.
/// Dimensions where G2 is zero must have G1 = 0 and c1 = c2 exactly (else scaling = +inf: no
/// witness exists). Without full row rank elsewhere, the witness certifies only if its
/// residual is provably zero (else correction_bound = +inf). Throws InvalidInput on mismatched
/// dimensions or non-finite entries.
[[nodiscard]] ZonotopeContainment verifyContainmentWitness(const Zonotope& inner, const Zonotope& outer,
                                                           const Matrix& gamma_matrix,
                                                           const Vector& gamma_vector);

/// inner ⊆ outer by (2.15), every accepted answer checked by verifyContainmentWitness (or,
/// for a flat outer set, within ContainmentOptions::tol):
///  - closed-form witnesses first: inner generators that are columns of outer map to those
///    columns, the rest is solved in the remaining outer columns if they have full column rank
///    (without matched columns this Γ is the only candidate and decides, no LP); with
///    minimize_scaling off also inner generators parallel to outer columns mapped to them, the
///    rest by least norm, and the least-norm witness G2⁺ [G1, c2 - c1]; one that certifies
///    skips the LP (minimize_scaling off), and so does, next, the LP below for the inner set
///    with all but its 2 gen(outer) + n largest generators boxed (its witness composed back);
///  - otherwise the LP with the split |[Γ γ]| = P + N, [Γ γ] = P - N, P, N >= 0
///    (docs/numerics.md §5.2), minimising the scalar t with (P + N) 1 <= t 1. If the LP ends
///    without optimality (numerical failure, a limit) but with a point, that point is repaired
///    and checked instead. If the LP's witness does not certify, a closed-form one that does
///    is returned.
/// Throws InvalidInput on a dimension mismatch and SolverFailure if the LP back-end fails
/// without a point, or with a point that does not certify (an infeasible LP is a regular "not
/// contained").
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
