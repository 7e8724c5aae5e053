#pragma once
/// Sparse linear-program builder, solved by a back-end (COIN-OR Clp, see lp_solver.hpp).
///   minimize   c^T x + c0
///   subject to row_lower <= A x <= row_upper,   col_lower <= x <= col_upper.
/// Rows are built directly as sparse triplets (no modelling layer; docs/numerics.md §3.6). The builder is a
/// value type; it holds no solver state and is safe to use from several threads on separate
/// instances.
///
/// Block-angular layout. The synthesis programs are many independent blocks (one per generator
/// column of a reachable set, a chain in time) coupled only by a few row sums ((2.14), (2.15c)).
/// A builder states that by marking the coupling rows as *linking* (markLinking). The blocks are
/// then the connected components of the variables through the other rows; the structured
/// interior-point solver (opt/interior_point.hpp) factors each block on its own and a Schur
/// complement on the linking rows. Marking is only a hint about speed: any marking (or none)
/// describes the same program, and the other back-ends ignore it.
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "safeset/core/linalg.hpp"

namespace safeset {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A contiguous block of variables [start, start + size).
struct VariableBlock {
  Index start = 0;
  Index size = 0;
  [[nodiscard]] Index operator[](Index i) const { return start + i; }
};

/// One linear term coefficient * x[variable].
struct Term {
  Index variable;
  double coefficient;
};

class LinearProgram {
 public:
  /// Adds `count` variables with common bounds and zero cost; returns their block.
  VariableBlock addVariables(Index count, double lower = -kInf, double upper = kInf);
  /// Adds one variable; returns its index.
  Index addVariable(double lower = -kInf, double upper = kInf, double cost = 0.0);
  void setCost(Index variable, double cost);
  void addCost(Index variable, double cost);
  void setObjectiveOffset(double offset) { objective_offset_ = offset; }
  void setBounds(Index variable, double lower, double upper);

  /// Adds lower <= sum(terms) <= upper; returns the row index. Duplicate variables add up.
  Index addRow(std::span<const Term> terms, double lower, double upper);
  Index addRow(std::initializer_list<Term> terms, double lower, double upper) {
    return addRow(std::span<const Term>(terms.begin(), terms.size()), lower, upper);
  }
  /// Adds rows lower <= M x[vars] <= upper for a dense block M (M.cols() == vars.size());
  /// entries with |m| <= drop_tol are skipped. Returns the index of the first row.
  Index addDenseRows(const Eigen::Ref<const Matrix>& m, std::span<const Index> vars,
                     const Eigen::Ref<const Vector>& lower, const Eigen::Ref<const Vector>& upper,
                     double drop_tol = 0.0);
  /// Replaces the bounds of an existing row (a program re-solved with new right-hand sides).
  void setRowBounds(Index row, double lower, double upper);
  /// Appends one term to an existing row (for building rows incrementally).
  void addToRow(Index row, Index variable, double coefficient);

  /// Marks rows [first, first + count) as linking rows of the block-angular layout (see above).
  void markLinking(Index first, Index count = 1);
  [[nodiscard]] bool isLinking(Index row) const {
    return row >= 0 && static_cast<std::size_t>(row) < linking_.size() && linking_[static_cast<std::size_t>(row)];
  }
  [[nodiscard]] Index numLinkingRows() const { return linking_count_; }

  /// Epigraph of |.|: adds t >= 0 with t >= e and t >= -e for the affine expression
  /// e = sum(terms) + offset, i.e. t >= |e|. Returns t's index.
  Index addAbsEpigraph(std::span<const Term> terms, double offset = 0.0);

  [[nodiscard]] Index numVariables() const { return static_cast<Index>(col_lower_.size()); }
  [[nodiscard]] Index numRows() const { return static_cast<Index>(row_lower_.size()); }
  [[nodiscard]] Index numNonzeros() const { return static_cast<Index>(triplets_.size()); }

  [[nodiscard]] const std::vector<double>& colLower() const { return col_lower_; }
  [[nodiscard]] const std::vector<double>& colUpper() const { return col_upper_; }
  [[nodiscard]] const std::vector<double>& cost() const { return cost_; }
  [[nodiscard]] double objectiveOffset() const { return objective_offset_; }
  [[nodiscard]] const std::vector<double>& rowLower() const { return row_lower_; }
  [[nodiscard]] const std::vector<double>& rowUpper() const { return row_upper_; }
  /// Constraint matrix (numRows × numVariables), duplicates summed.
  [[nodiscard]] SparseMatrix constraintMatrix() const;

 private:
  std::vector<double> col_lower_, col_upper_, cost_;
  std::vector<double> row_lower_, row_upper_;
  std::vector<Triplet> triplets_;
  std::vector<bool> linking_;  ///< per row; may be shorter than numRows() (missing = not linking)
  Index linking_count_ = 0;
  double objective_offset_ = 0.0;
};

}  // namespace safeset
