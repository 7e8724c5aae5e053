#include "safeset/synthesis/containment_rows.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

void requireConsistent(const AffineZonotope& z, const char* what) {
  require(z.center_offset.size() == z.dim && z.constant_generators.rows() == z.dim &&
              z.box_weights.rows() == z.dim && z.box_weights.cols() == z.box_vars.rows,
          std::string(what) + ": inconsistent affine zonotope");
  for (const MappedVariables& b : z.center)
    require(b.map.rows() == z.dim && b.map.cols() == b.vars.rows && b.vars.cols == 1,
            std::string(what) + ": inconsistent centre block");
  for (const MappedVariables& b : z.generators)
    require(b.map.rows() == z.dim && b.map.cols() == b.vars.rows,
            std::string(what) + ": inconsistent generator block");
  require((z.box_weights.array() >= 0.0).all(), std::string(what) + ": box weights must be >= 0");
  requireFinite(z.center_offset, std::string(what) + ": centre offset");
  requireFinite(z.constant_generators, std::string(what) + ": constant generators");
  requireFinite(z.box_weights, std::string(what) + ": box weights");
}

Index generatorCount(const AffineZonotope& z) {
  Index count = z.constant_generators.cols() + (z.box_weights.cols() > 0 ? z.dim : 0);
  for (const MappedVariables& b : z.generators) count += b.vars.cols;
  return count;
}

/// Appends  sign · (row r of map · vars(:, col))  to `row`.
void appendMapped(std::vector<Term>& row, const MappedVariables& b, Index r, Index col, double sign) {
  for (Index l = 0; l < b.vars.rows; ++l)
    if (b.map(r, l) != 0.0) row.push_back({b.vars(l, col), sign * b.map(r, l)});
}

}  // namespace

VariableMatrix addZonotopeContainmentRows(LinearProgram& lp, const AffineZonotope& inner,
                                          const ScaledZonotopeVariables& outer, double backoff) {
  const char* what = "addZonotopeContainmentRows";
  requireConsistent(inner, what);
  const Index n = inner.dim, m = outer.generators.cols();
  require(outer.generators.rows() == n && outer.center_offset.size() == n,
          "addZonotopeContainmentRows: outer set dimension differs from the inner set");
  require(m >= 1, "addZonotopeContainmentRows: outer set needs at least one generator");
  require(outer.center.rows == 0 || (outer.center.rows == n && outer.center.cols == 1),
          "addZonotopeContainmentRows: outer centre variables must be n x 1");
  require(outer.scaling.rows == 0 || (outer.scaling.rows == m && outer.scaling.cols == 1),
          "addZonotopeContainmentRows: outer scaling variables must be gen(outer) x 1");
  requireFinite(outer.generators, "addZonotopeContainmentRows: outer generators");
  requireFinite(outer.center_offset, "addZonotopeContainmentRows: outer centre");
  require(backoff >= 0.0 && backoff < 1.0, "addZonotopeContainmentRows: backoff must be in [0, 1)");

  // [Γ' γ'] = P - N with P, N >= 0 (docs/numerics.md §5.2: the split beats the epigraph form), stored as
  // one m × 2(g + 1) block [P N]; column g of each half is γ'.
  const Index g = generatorCount(inner);
  const VariableMatrix split = addVariableMatrix(lp, m, 2 * (g + 1), 0.0, kInf);
  const VariableMatrix positive = split.middleCols(0, g + 1), negative = split.middleCols(g + 1, g + 1);
  const Matrix& Go = outer.generators;
  std::vector<Term> row;
  auto appendOuterTimes = [&](Index r, Index col) {  // + row r of G_o · (P - N)(:, col)
    for (Index i = 0; i < m; ++i) {
      if (Go(r, i) == 0.0) continue;
      row.push_back({positive(i, col), Go(r, i)});
      row.push_back({negative(i, col), -Go(r, i)});
    }
  };

  // G_o Γ' = G_inner, column by column in the order of AffineZonotope::evaluate.
  Index col = 0;
  for (const MappedVariables& b : inner.generators) {
    for (Index j = 0; j < b.vars.cols; ++j, ++col)
      for (Index r = 0; r < n; ++r) {
        row.clear();
        appendOuterTimes(r, col);
        appendMapped(row, b, r, j, -1.0);
        lp.addRow(row, 0.0, 0.0);
      }
  }
  for (Index j = 0; j < inner.constant_generators.cols(); ++j, ++col)
    for (Index r = 0; r < n; ++r) {
      row.clear();
      appendOuterTimes(r, col);
      lp.addRow(row, inner.constant_generators(r, j), inner.constant_generators(r, j));
    }
  if (inner.box_weights.cols() > 0) {
    for (Index j = 0; j < n; ++j, ++col)  // box column j = e_j (W s)_j
      for (Index r = 0; r < n; ++r) {
        row.clear();
        appendOuterTimes(r, col);
        if (r == j)
          for (Index l = 0; l < inner.box_vars.rows; ++l)
            if (inner.box_weights(j, l) != 0.0) row.push_back({inner.box_vars(l, 0), -inner.box_weights(j, l)});
        lp.addRow(row, 0.0, 0.0);
      }
  }
  // G_o γ' = c_o - c_inner.
  for (Index r = 0; r < n; ++r) {
    row.clear();
    appendOuterTimes(r, g);
    if (outer.center.rows > 0) row.push_back({outer.center(r, 0), -1.0});
    for (const MappedVariables& b : inner.center) appendMapped(row, b, r, 0, 1.0);
    const double rhs = outer.center_offset(r) - inner.center_offset(r);
    lp.addRow(row, rhs, rhs);
  }
  // Σ_j |Γ'_ij| + |γ'_i| <= (1 - backoff) s_i: sums over all inner columns, the linking rows of
  // the block-angular layout (the equality rows above belong to one inner column each).
  const Index first_sum = lp.numRows();
  for (Index i = 0; i < m; ++i) {
    row.clear();
    for (Index j = 0; j <= g; ++j) {
      row.push_back({positive(i, j), 1.0});
      row.push_back({negative(i, j), 1.0});
    }
    if (outer.scaling.rows > 0) {
      row.push_back({outer.scaling(i, 0), -(1.0 - backoff)});
      lp.addRow(row, -kInf, 0.0);
    } else {
      lp.addRow(row, -kInf, 1.0 - backoff);
    }
  }
  lp.markLinking(first_sum, m);
  return split;
}

void addScaledPolytopeContainmentRows(LinearProgram& lp, const AffineZonotope& inner, const HPolytope& polytope,
                                      const Vector& scaling_point, Index scale_variable, double backoff) {
  requireConsistent(inner, "addScaledPolytopeContainmentRows");
  require(polytope.dim() == inner.dim && scaling_point.size() == inner.dim,
          "addScaledPolytopeContainmentRows: polytope, scaling point and inner set dimensions differ");
  require(scale_variable >= 0 && scale_variable < lp.numVariables(),
          "addScaledPolytopeContainmentRows: scale_variable is not a variable of the program");
  require(backoff >= 0.0, "addScaledPolytopeContainmentRows: backoff must be >= 0");
  requireFinite(scaling_point, "addScaledPolytopeContainmentRows: scaling point");
  const Matrix& H = polytope.H();
  const Vector anchor = H * scaling_point;
  const Vector distance = polytope.h() - anchor;  // h - H x̂ >= 0 for x̂ ∈ P
  require((distance.array() >= 0.0).all(), "addScaledPolytopeContainmentRows: scaling point is not in the polytope");
  // (2.14) for H y <= H x̂ + s_X (h - H x̂): faces with rhs H x̂ - backoff, then - (h - H x̂) s_X.
  const Vector rhs = anchor - backoff * (Vector::Ones(distance.size()) + distance);
  const Index first = addContainmentRows(lp, inner, HPolytope(H, rhs));
  for (Index i = 0; i < H.rows(); ++i)
    if (distance(i) != 0.0) lp.addToRow(first + i, scale_variable, -distance(i));
}

Vector scalingPointIn(const HPolytope& X, const std::optional<Vector>& given, std::string_view method) {
  const std::string id(method);
  const Vector scaling_point = given ? *given : X.chebyshevBall().center;
  require(scaling_point.size() == X.dim() && scaling_point.allFinite(), id + ": scaling_point must have n_x finite entries");
  require(X.contains(scaling_point, 1e-12), id + ": scaling_point must lie in X");
  return scaling_point;
}

}  // namespace safeset
