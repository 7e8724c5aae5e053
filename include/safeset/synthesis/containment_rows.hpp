#pragma once
/// Containment conditions with a variable outer set, as rows of a sparse LinearProgram
/// (docs/numerics.md §3.1-§3.4), for the synthesis programs. The polytope case with a constant polytope is
/// addContainmentRows (reach/affine_reach.hpp).
#include <optional>
#include <string_view>

#include "safeset/reach/affine_reach.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

/// The outer zonotope <c_o, G_o diag(s)> of (2.15) as program data:
///   c_o = center_offset (+ the variables `center`, n × 1, if center.rows > 0),
///   G_o constant n × m, s = the variables `scaling` (m × 1) if scaling.rows > 0, else s = 1.
/// This covers a constant outer set (terminal set of (3.22c)) and the generator-scaled initial
/// set Z_x(t_0) = <c, G_fixed diag(s)> of (3.16d), (3.23c) and the box cost of 3.5.4.
struct ScaledZonotopeVariables {
  Vector center_offset;
  VariableMatrix center;    ///< rows == 0: no variable part
  Matrix generators;        ///< G_o
  VariableMatrix scaling;   ///< rows == 0: s = 1
};

/// (2.15) for inner ⊆ outer with the substitution Γ' = diag(s) Γ, γ' = diag(s) γ (docs/numerics.md
/// §3.4 "point in a generator-scaled zonotope"), which keeps it linear:
///   G_o Γ' = G_inner,  G_o γ' = c_o - c_inner,  Σ_j |Γ'_ij| + |γ'_i| <= (1 - backoff) s_i,
/// with |.| split into nonnegative parts. Sufficient for containment (exact if G_o is square
/// and invertible). `inner` may have constant generators and a box block (each a column).
/// Returns the variables of the split [Γ' γ'] = P - N (P, N >= 0) for inspection, as one
/// gen_o × 2(gen(inner) + 1) block [P N]: columns 0..g-1 of each half are Γ' (inner columns in
/// the order of AffineZonotope::evaluate), column g is γ' (g = gen(inner)).
VariableMatrix addZonotopeContainmentRows(LinearProgram& lp, const AffineZonotope& inner,
                                          const ScaledZonotopeVariables& outer, double backoff);

/// inner ⊆ scalePolytope(P, s_X, x̂) = {y : H (y - x̂) <= s_X (h - H x̂)} with s_X the variable
/// `scale_variable` ((3.15c), (3.16f), (3.17c)); exact by (2.14). Rows are tightened by
/// backoff · (1 + |h_i - H_i x̂|). Precondition: x̂ ∈ P.
void addScaledPolytopeContainmentRows(LinearProgram& lp, const AffineZonotope& inner, const HPolytope& polytope,
                                      const Vector& scaling_point, Index scale_variable, double backoff);

/// The scaling point x̂ of (3.15c), (3.16f), (3.17c): `given`, or the Chebyshev centre of X if
/// none is given. InvalidInput "<method>: scaling_point must have n_x finite entries" or
/// "<method>: scaling_point must lie in X" otherwise.
[[nodiscard]] Vector scalingPointIn(const HPolytope& X, const std::optional<Vector>& given, std::string_view method);

}  // namespace safeset
