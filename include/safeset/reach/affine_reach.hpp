#pragma once
/// Reachable sets as affine functions of decision variables, for the synthesis programs of
/// Sections 3.4-3.5 built with the sparse LinearProgram builder (docs/numerics.md §3.6).
///
/// Design (sparse, not condensed). Every sampling step k gets its own variables for the
/// homogeneous part of the augmented set (Theorem 3.6)
///     R~(t_k) = <a_k, H_k>,  a_k = [c_x(t_k); c_u(t_k)~],  H_k = [G_x(t_k); G_u(t_k)~]
/// (n~ = n_x + n_u rows; the input rows hold the total input: K c_x + c_u for (3.4), c_u for
/// (3.10)), and the steps are linked column by column by equality rows:
///   (3.5b)/(3.11b)  [c_x(t_{k+1}) G_x(t_{k+1})] = [A_D B_D] [a_k H_k]        addTimePointRows
///   (3.5a)          input rows = K · state rows + correction (optional)        addFeedbackRows
/// The disturbance part R~(t_k, {0}, {0}) does not depend on variables: compute it once with
/// disturbanceReach() and shrink the constraint sets by it (tightenByDisturbance, Prop. 4.5).
///
/// Time intervals (2.22b) of the homogeneous part, with e = e^{Ã dt}, F = C_F ± R_F:
///   conv_over(Z, e Z) ⊕ F ⊗ Z
///     = < (½(I + e) + C_F) a,  [ ½(I + e) H,  ½(I - e) a,  ½(I - e) H,  C_F H,  diag(R_F |[a H]| 1) ] >
/// Everything is linear in (a, H) except the last block. Since R_F >= 0 and enlarging a box
/// generator only enlarges the set (3.9b), replace |[a H]| 1 by epigraph variables
/// s >= |a| + |H| 1 (addAbsRowSumBound): the set for any feasible s contains the exact one.
/// In a polytope constraint (2.14) that block contributes |h_i^T| R_F s per row, which is linear
/// (docs/numerics.md §3.1, §3.2); addContainmentRows does this, with epigraph variables for |h_i^T G_j| of every
/// variable generator column.
#include <vector>

#include "safeset/opt/linear_program.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/hpolytope.hpp"

namespace safeset {

/// LP variables viewed as a matrix: element (i, j) is variable start + j * stride + i
/// (column-major; sub-views share the storage of their parent).
struct VariableMatrix {
  Index start = 0;
  Index rows = 0;
  Index cols = 0;
  Index stride = 0;  ///< distance between consecutive columns (>= rows)

  [[nodiscard]] Index operator()(Index i, Index j) const { return start + j * stride + i; }
  [[nodiscard]] VariableMatrix middleRows(Index first, Index count) const;
  [[nodiscard]] VariableMatrix middleCols(Index first, Index count) const;
  [[nodiscard]] VariableMatrix col(Index j) const { return middleCols(j, 1); }
  /// The values of these variables in a primal point x (rows × cols).
  [[nodiscard]] Matrix valueIn(const Eigen::Ref<const Vector>& x) const;
};

/// Adds rows·cols variables with common bounds, column-major.
VariableMatrix addVariableMatrix(LinearProgram& lp, Index rows, Index cols, double lower = -kInf,
                                 double upper = kInf);

/// map · vars, one linear block of an AffineZonotope (map: dim × vars.rows).
struct MappedVariables {
  Matrix map;
  VariableMatrix vars;
};

/// A zonotope whose centre and generators are linear in LP variables:
///   c = center_offset + Σ_b center[b].map · center[b].vars           (each vars: n_b × 1)
///   G = [ generators[0].map · generators[0].vars, ..., constant_generators,
///         diag(box_weights · box_vars) ]
/// box_weights >= 0 (dim × p) and box_vars (p × 1) must be >= 0 in the program (epigraph
/// variables), so the box block is a set of nonnegative axis-aligned generators.
struct AffineZonotope {
  Index dim = 0;
  Vector center_offset;
  std::vector<MappedVariables> center;
  std::vector<MappedVariables> generators;
  Matrix constant_generators;  ///< dim × (any), may have 0 columns
  Matrix box_weights;          ///< dim × p, p = box_vars.rows (0 columns: no box block)
  VariableMatrix box_vars;

  /// The zonotope at a primal point x (box generators of zero length are kept).
  [[nodiscard]] Zonotope evaluate(const Eigen::Ref<const Vector>& x) const;
  /// Rows first..first+count-1 of every block (Π_x, Π_u of an augmented set, (2.19)); the box
  /// block keeps its variables with the rows of its weights, so the projection is exact.
  [[nodiscard]] AffineZonotope project(Index first, Index count) const;
  /// Z ⊕ D for a constant zonotope D: centres add, D's generators join the constant ones.
  [[nodiscard]] AffineZonotope operator+(const Zonotope& constant) const;
};

/// The augmented set <a, H> itself, a: n × 1, H: n × m.
AffineZonotope affineZonotope(const VariableMatrix& center, const VariableMatrix& generators);

/// (3.5b)/(3.11b) for the homogeneous part: equality rows
///   next_center = [A_D B_D] center (+ next_center_offset),
///   next_generators(:, j) = [A_D B_D] generators(:, j)
/// where center/generators are augmented (n~ rows) and next_* are state parts (n_x rows, e.g.
/// the first n_x rows of the next step's augmented variables). Generator counts must agree.
/// next_center_offset (n_x, or empty for zero) is the centre Π_x c_W~ that (3.11b) adds when
/// the disturbance is carried in the variables (disturbance feedback).
void addTimePointRows(LinearProgram& lp, const SampledModel& model, const VariableMatrix& center,
                      const VariableMatrix& generators, const VariableMatrix& next_center,
                      const VariableMatrix& next_generators, const Vector& next_center_offset = {});

/// (3.5a): equality rows input = K · state (+ correction, if given), column by column; all
/// arguments have the same number of columns, input/correction n_u rows, state n_x rows.
void addFeedbackRows(LinearProgram& lp, const Matrix& K, const VariableMatrix& state,
                     const VariableMatrix& input, const VariableMatrix* correction = nullptr);

/// Epigraph variables s (n × 1, s >= 0) with s >= |a| + |H| 1 row-wise: 2 rows per entry of
/// [a H] for the entry epigraphs t >= ±[a H]_ij and one row s_i >= Σ_j t_ij.
VariableMatrix addAbsRowSumBound(LinearProgram& lp, const VariableMatrix& center,
                                 const VariableMatrix& generators);

/// (2.22b) of the homogeneous part (W = {0}) as an affine zonotope of (a, H, s), see the top of
/// this file; `abs_row_sum` must be the s of addAbsRowSumBound(center, generators) (or any
/// variables constrained to s >= |a| + |H| 1). DT models: the set <a, H> itself.
AffineZonotope timeIntervalHomogeneous(const SampledModel& model, const VariableMatrix& center,
                                       const VariableMatrix& generators,
                                       const VariableMatrix& abs_row_sum);

/// Rows enforcing Z ⊆ P = {y : H y <= h} by (2.14): for each face i,
///   h_i^T c + Σ_j t_ij + Σ_j |h_i^T g_j| (constant) + |h_i|^T W s <= h_i,
/// with epigraph variables t_ij >= |h_i^T g_j| for every variable generator column j (the box
/// block is exact without epigraphs because W s >= 0). Since (2.14) is exact, for fixed
/// zonotope variables the rows are feasible iff Z ⊆ P (box weights below 1e-13 of a row's
/// largest coefficient are dropped — below its rounding error, but harmful to solver scaling;
/// synthesis results are re-certified with the exact sets anyway). Constraints on the state only are
/// imposed with the lifted polytope <H_x Π_x, h_x> (Π_x = [I 0], (2.19)). Returns the index of
/// the first of the numHalfspaces(P) face rows (consecutive).
Index addContainmentRows(LinearProgram& lp, const AffineZonotope& z, const HPolytope& polytope);

/// P ⊖ D = {y : H y <= h - (H c_D + |H G_D| 1)} (exact for a polytope minus a zonotope): the
/// constraint tightening by the disturbance part of Theorem 3.6 / Prop. 4.5. May be empty.
HPolytope tightenByDisturbance(const HPolytope& polytope, const Zonotope& disturbance_part);

}  // namespace safeset
